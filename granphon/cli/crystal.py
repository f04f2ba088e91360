"""The crystal of the command line: a built-in lattice or a structure file, and its
contact law from the options (per contact: Hertz-Mindlin uses each pair's radii).

``--g-b-rel``/``--g-t-rel`` follow :func:`granphon.paper.paper_contact`'s relative
resistance ``G_B = r K_N a^2``, ``G_T = r K_S a^2``, taken per contact: ``K_N``,
``K_S`` are that contact's own stiffnesses and ``a = r_i + r_j`` its two radii
(the bead diameter for equal beads), see :class:`RelativeResistance`.
"""

from __future__ import annotations

import argparse
import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..contacts import ContactLaw, HertzMindlin, LinearContact
from ..errors import GranphonError

if TYPE_CHECKING:
    from ase import Atoms

    from ..crystal import GranularCrystal

__all__ = [
    "RelativeResistance",
    "packing_from_args",
    "contact_law_from_args",
    "crystal_from_args",
    "hertz_law",
    "contact_summary",
    "format_range",
]


@dataclass(frozen=True)
class RelativeResistance(ContactLaw):
    """``law``'s ``k_n``, ``k_s`` with rolling/twisting stiffness relative to each
    contact's own: ``g_b = g_b_rel k_n (r_i + r_j)^2``, ``g_t = g_t_rel k_s (r_i + r_j)^2``
    (dimensionless factors; ``None`` keeps ``law``'s own ``g_b`` or ``g_t``)."""

    law: ContactLaw
    g_b_rel: float | None = None
    g_t_rel: float | None = None

    def stiffness(self, r_i, r_j):
        k_n, k_s, g_b, g_t = (np.asarray(v, float) for v in self.law.stiffness(r_i, r_j))
        a2 = (np.asarray(r_i, float) + np.asarray(r_j, float)) ** 2
        if self.g_b_rel is not None:
            g_b = self.g_b_rel * k_n * a2
        if self.g_t_rel is not None:
            g_t = self.g_t_rel * k_s * a2
        return k_n, k_s, g_b, g_t


def _looks_like_file(name: str) -> bool:
    return bool(os.path.splitext(name)[1]) or os.sep in name or "/" in name


def packing_from_args(args: argparse.Namespace) -> Atoms:
    """The packing of the ``lattice`` argument: a built-in lattice by name, else a
    structure file (``--diameter``/``--density`` for beads the file does not size)."""
    from ..build import LATTICES, lattice
    from ..io.ase import read_structure

    name = str(args.lattice)
    orientation = getattr(args, "orientation", None)
    if orientation is not None and name.lower() != "fcc":
        raise GranphonError(
            f"--orientation applies to the built-in fcc lattice only, not to {name!r}: drop it"
        )
    if name.lower() in LATTICES:
        kwargs = {"orientation": orientation or "layers"} if name.lower() == "fcc" else {}
        return lattice(name, args.diameter, args.density, **kwargs)
    if os.path.exists(name) or _looks_like_file(name):
        return read_structure(name, args.diameter, args.density)
    raise GranphonError(
        f"unknown lattice {name!r}: choose one of {', '.join(LATTICES)}, or give the path "
        "of a structure file (any format ase.io.read reads: .extxyz, .cif, POSCAR, ...)"
    )


def contact_law_from_args(args: argparse.Namespace) -> ContactLaw:
    """The contact law of the options: Hertz-Mindlin of ``--young``, ``--poisson``,
    ``--normal-force`` per pair of radii, or constant ``--k-n``/``--k-s``; with
    ``--g-b``/``--g-t`` (N m/rad) or ``--g-b-rel``/``--g-t-rel`` (per contact)."""
    for absolute, rel in (("g_b", "g_b_rel"), ("g_t", "g_t_rel")):
        if getattr(args, absolute) is not None and getattr(args, rel) is not None:
            opt = absolute.replace("_", "-")
            raise GranphonError(f"give either --{opt} (N m/rad) or --{opt}-rel, not both")
    g_b, g_t = args.g_b or 0.0, args.g_t or 0.0
    if args.k_n is None:
        if args.k_s is not None:
            raise GranphonError("--k-s needs --k-n as well (or neither, to use the material)")
        law = HertzMindlin(args.young, args.poisson, args.static_force, g_b, g_t)
    else:
        hertz = HertzMindlin(args.young, args.poisson, args.static_force)
        k_s = hertz.shear_ratio * args.k_n if args.k_s is None else args.k_s
        law = LinearContact(args.k_n, k_s, g_b, g_t)
    if args.g_b_rel is None and args.g_t_rel is None:
        return law
    return RelativeResistance(law, args.g_b_rel, args.g_t_rel)


def crystal_from_args(args: argparse.Namespace) -> GranularCrystal:
    """Build the :class:`~granphon.GranularCrystal` the options describe."""
    from ..build import LATTICES
    from ..crystal import GranularCrystal

    law = contact_law_from_args(args)
    atoms = packing_from_args(args)
    try:
        return GranularCrystal(atoms, law, tolerance=args.tolerance)
    except GranphonError as exc:
        if "touch no other bead" not in str(exc) or str(args.lattice).lower() in LATTICES:
            raise
        d = _closest_centres(atoms)
        raise GranphonError(
            f"{exc}; in {args.lattice} the closest bead centres are {d:.4g} m apart for beads "
            f"of {float(np.max(atoms.arrays['diameter'])):.4g} m: lengths in a structure file "
            f"are metres (scale an Angstrom file to metres first), or give --diameter {d:.4g} "
            "for touching beads of that size"
        ) from None


def _closest_centres(atoms: Atoms, sample: int = 200) -> float:
    """The smallest distance (m) between bead centres, periodic images included (of the
    first ``sample`` beads to all others: a hint for messages, not for contacts)."""
    pos = atoms.get_positions()
    shifts = np.array(np.meshgrid(*[(-1, 0, 1)] * 3)).reshape(3, -1).T @ np.asarray(atoms.cell)
    images = (pos[None, :, :] + shifts[:, None, :]).reshape(-1, 3)
    d = np.linalg.norm(pos[:sample, None, :] - images[None, :, :], axis=-1)
    return float(np.min(d[d > 1e-12 * np.max(d)]))


def hertz_law(crystal: GranularCrystal) -> HertzMindlin:
    """The Hertz-Mindlin law under the crystal's contacts (for ``--nonlinear``)."""
    law = crystal.contact
    law = law.law if isinstance(law, RelativeResistance) else law
    if not isinstance(law, HertzMindlin):
        raise GranphonError(
            "--nonlinear uses the Hertz law of --young, --poisson and --normal-force: "
            "drop --k-n/--k-s"
        )
    return law


def format_range(values, unit: str, tex: bool = True) -> str:
    """``"1.620-2.051 x 10^5 N/m"``: the range of ``values`` (one number when they agree
    to 1e-9) with 4 significant digits and one power of ten (mathtext when ``tex``)."""
    v = np.asarray(values, float)
    lo, hi = float(v.min()), float(v.max())
    if hi == 0.0:
        return f"0 {unit}"
    exp = math.floor(math.log10(abs(hi)))
    body = f"{lo / 10**exp:.3f}"
    if not math.isclose(lo, hi, rel_tol=1e-9):
        body += f"-{hi / 10**exp:.3f}"
    if exp == 0:
        return f"{body} {unit}"
    power = f"$\\times 10^{{{exp}}}$" if tex else f"x 10^{exp}"
    return f"{body} {power} {unit}"


def contact_summary(
    crystal: GranularCrystal,
    names: tuple[str, ...] = ("k_n", "k_s", "g_b", "g_t"),
    tex: bool = True,
) -> str:
    """The stiffnesses of the crystal's contacts, a range where they differ per contact
    (for figure titles and table headers)."""
    units = {"k_n": "N/m", "k_s": "N/m", "g_b": "N m/rad", "g_t": "N m/rad"}
    parts = []
    for n in names:
        label = f"${n}$" if tex else n
        parts.append(f"{label} = {format_range(getattr(crystal.contacts, n), units[n], tex)}")
    return ", ".join(parts)
