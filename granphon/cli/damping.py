"""The damping options of the command line (``granphon bands ... --eta-n ...``).

``--eta-n``, ``--eta-s`` (N s/m), ``--eta-b``, ``--eta-t`` (N m s/rad): constant
dashpots in parallel with every contact's springs (:class:`granphon.damping.WithDashpots`
over the material's Hertz-Mindlin law, or added to ``--k-n``'s linear law);
``--restitution e`` with ``--tangential-damping x``: LAMMPS's ``coeff_restitution``
damping of the Hertz-Mindlin law (:mod:`granphon.restitution`).  Bad values are usage
errors naming the option (argparse types of :mod:`granphon.cli.options`).
"""

from __future__ import annotations

import argparse
import dataclasses

from ..contacts import ContactLaw, HertzMindlin, LinearContact
from ..damping import WithDashpots
from ..errors import GranphonError
from ..restitution import check_restitution
from .options import nonnegative

__all__ = ["add_damping_arguments", "damped_law", "DASHPOT_OPTIONS"]

#: The dashpot options: (attribute, unit, meaning).
DASHPOT_OPTIONS = (
    ("eta_n", "N s/m", "normal dashpot"),
    ("eta_s", "N s/m", "sliding dashpot"),
    ("eta_b", "N m s/rad", "rolling dashpot"),
    ("eta_t", "N m s/rad", "twisting dashpot"),
)


def _restitution(text: str) -> float:
    try:
        return check_restitution(text)
    except GranphonError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_damping_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the dashpot and restitution options to ``parser``."""
    g = parser.add_argument_group(
        "damping",
        "Viscous dashpots in parallel with the springs (the bands are then coloured by "
        "their quality factor Q): constant --eta-n/--eta-s/--eta-b/--eta-t, or LAMMPS's "
        "coeff_restitution damping of the Hertz-Mindlin law (--restitution).",
    )
    for name, unit, meaning in DASHPOT_OPTIONS:
        g.add_argument(
            f"--{name.replace('_', '-')}",
            type=nonnegative(unit),
            default=None,
            help=f"{meaning} of every contact ({unit})",
        )
    g.add_argument(
        "--restitution",
        type=_restitution,
        default=None,
        help="coefficient of restitution e in (0, 1] of the Hertz-Mindlin contacts "
        "(LAMMPS damping coeff_restitution; 1 = lossless)",
    )
    g.add_argument(
        "--tangential-damping",
        type=nonnegative(),
        default=1.0,
        help="with --restitution: sliding dashpot in units of the normal one (LAMMPS's "
        "tangential x_gamma_t; default 1)",
    )


def damped_law(law: ContactLaw, args: argparse.Namespace) -> ContactLaw:
    """``law`` with the damping the options ask for (none: ``law`` itself)."""
    eta = {name: getattr(args, name, None) for name, _, _ in DASHPOT_OPTIONS}
    restitution = getattr(args, "restitution", None)
    given = {k: v for k, v in eta.items() if v is not None}
    if restitution is not None:
        if given:
            raise GranphonError(
                "give either --restitution (Hertz-Mindlin damping) or the dashpots --eta-n "
                "... (N s/m, N m s/rad), not both"
            )
        if not isinstance(law, HertzMindlin):
            raise GranphonError(
                "--restitution sets the damping of the Hertz-Mindlin law: drop --k-n/--k-s, or "
                "give linear contacts their dashpots with --eta-n/--eta-s"
            )
        x_gamma_t = getattr(args, "tangential_damping", 1.0)
        return dataclasses.replace(law, restitution=restitution, tangential_damping=x_gamma_t)
    if not given:
        return law
    if isinstance(law, LinearContact):
        return dataclasses.replace(law, **given)
    return WithDashpots(law, **given)
