"""Options shared by the subcommands: the packing and its contact law, the output
files (checked by :func:`granphon.io.check_output_path` before any work)."""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterable

from .. import paper
from ..io.output import check_output_path
from ..io.output import check_output_path as check_output
from ..units import FREQUENCY_UNITS
from .crystal import contact_summary, crystal_from_args
from .options import finite, nonnegative, positive

__all__ = [
    "FIGURE_SUFFIXES",
    "add_unit_argument",
    "add_crystal_arguments",
    "add_output_arguments",
    "check_outputs",
    "check_option_output",
    "input_files",
    "crystal_from_args",
    "contact_summary",
    "model_names",
    "check_output",
    "save_figure",
]


def add_crystal_arguments(parser: argparse.ArgumentParser, default_lattice: str = "fcc") -> None:
    """Add the lattice, bead and contact-law options (SI units) to ``parser``."""
    parser.add_argument(
        "lattice",
        nargs="?",
        default=default_lattice,
        help="packing: fcc, hcp, bcc, sc, or a structure file in any format ase.io.read "
        "reads (.extxyz, .cif, POSCAR, ...; positions in m; its per-bead arrays "
        "'diameter'/'density' if present, else --diameter/--density; write ./fcc for a "
        "file named like a lattice)",
    )
    g = parser.add_argument_group("beads")
    g.add_argument(
        "--diameter",
        type=positive("m"),
        default=paper.DIAMETER,
        help="bead diameter a (m), for a lattice and for beads a file does not size",
    )
    g.add_argument(
        "--density",
        type=positive("kg/m^3"),
        default=paper.DENSITY,
        help="bead density rho_b (kg/m^3), for a lattice and for beads a file does not give",
    )
    g.add_argument(
        "--tolerance",
        type=positive(),
        default=1e-3,
        help="contact detection: beads touch when their centre distance equals the sum of "
        "radii to this relative tolerance (dimensionless, < 0.5)",
    )
    g.add_argument(
        "--orientation",
        default=None,
        choices=["layers", "cubic"],
        help="FCC orientation: 'layers' (paper: x normal to the square layers; the default) "
        "or 'cubic' (cube edges along x, y, z)",
    )
    c = parser.add_argument_group(
        "contact law",
        "Hertz-Mindlin from the material (default: the paper's glass beads), linearised for "
        "each contact at its pair's effective radius (beads of unequal size get their own "
        "k_n, k_s), or explicit k_n/k_s for every contact. Rolling/twisting stiffness "
        "g_b/g_t in N m/rad, or relative to each contact's own k_n a^2 and k_s a^2 with a "
        "= r_i + r_j (the bead diameter for equal beads; paper: --g-b-rel 0.1 --g-t-rel "
        "0.1 is G_B = K_N a^2/10, G_T = K_S a^2/10).",
    )
    c.add_argument(
        "--young", type=positive("Pa"), default=paper.YOUNG, help="Young's modulus E (Pa)"
    )
    c.add_argument(
        "--poisson",
        type=finite(),
        default=paper.POISSON,
        help="Poisson's ratio nu, in (-1, 0.5)",
    )
    c.add_argument(
        "--normal-force",
        dest="static_force",
        type=positive("N"),
        default=paper.STATIC_FORCE,
        help="static normal contact force F_N^0 (N)",
    )
    c.add_argument(
        "--k-n",
        type=positive("N/m"),
        default=None,
        help="normal stiffness k_n (N/m) of every contact; overrides the material",
    )
    c.add_argument(
        "--k-s",
        type=nonnegative("N/m"),
        default=None,
        help="sliding stiffness k_s (N/m); default 2(1-nu)/(2-nu) k_n",
    )
    c.add_argument(
        "--g-b", type=nonnegative("N m/rad"), default=None, help="rolling stiffness g_b (N m/rad)"
    )
    c.add_argument(
        "--g-t", type=nonnegative("N m/rad"), default=None, help="twisting stiffness g_t (N m/rad)"
    )
    c.add_argument(
        "--g-b-rel",
        type=nonnegative(),
        default=None,
        help="rolling stiffness in units of each contact's k_n a^2 (dimensionless)",
    )
    c.add_argument(
        "--g-t-rel",
        type=nonnegative(),
        default=None,
        help="twisting stiffness in units of each contact's k_s a^2 (dimensionless)",
    )


def model_names(text: str | None, none: bool = True) -> list[str]:
    """The continuum models of ``--models`` (comma-separated; ``None`` the default
    cosserat,enhanced; ``none`` no model when ``none`` allows it).  Unknown names are
    refused by :func:`granphon.continuum.model` when the models are built."""
    from ..errors import GranphonError

    if text is None:
        return ["cosserat", "enhanced"]
    if none and text.strip().lower() == "none":
        return []
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        fix = "e.g. --models cosserat,enhanced" + (" or --models none" if none else "")
        raise GranphonError(f"--models {text!r} names no continuum model: give {fix}")
    return names


#: File formats of a figure (matplotlib picks the format from the suffix).
FIGURE_SUFFIXES = ("png", "pdf", "svg")


def add_unit_argument(group, default: str, help: str = "frequency axis") -> None:
    """``--unit``: a unit of :data:`granphon.units.FREQUENCY_UNITS` or ``normalized``."""
    group.add_argument(
        "--unit", default=default, choices=[*FREQUENCY_UNITS, "normalized"], help=help
    )


def add_stacking_direction_argument(group, help: str) -> None:
    """``--direction X Y Z``: the Cartesian stacking direction of a layered run (normal to
    lattice planes), default 1 0 0."""
    group.add_argument(
        "--direction",
        type=finite(),
        nargs=3,
        default=(1.0, 0.0, 0.0),
        metavar=("X", "Y", "Z"),
        help=help,
    )


def add_output_arguments(group, out_default: str, data_help: str) -> None:
    """``--out`` (a figure), ``--data`` (described by ``data_help``) and ``--force``."""
    group.add_argument(
        "--out",
        default=out_default,
        help="figure file (.png, .pdf or .svg), overwritten if it exists",
    )
    group.add_argument("--data", default=None, help=data_help)
    group.add_argument(
        "--force",
        action="store_true",
        dest="overwrite",
        help="accepted for compatibility: output files are always overwritten "
        "(never the input structure file)",
    )


def input_files(args: argparse.Namespace) -> list[str]:
    """The files a command reads: the structure file of ``lattice``, if it is one."""
    name = getattr(args, "lattice", None)
    return [str(name)] if name is not None and os.path.isfile(str(name)) else []


def check_option_output(
    option: str,
    path: str,
    force: bool,
    suffixes: Iterable[str] | None = None,
    inputs: Iterable[str] = (),
) -> None:
    """:func:`granphon.io.check_output_path` for the file of ``option`` (``"--out"``):
    its message starts with the option."""
    from ..errors import GranphonError

    try:
        check_output_path(path, force, suffixes, inputs)
    except GranphonError as exc:
        raise GranphonError(f"{option}: {exc}") from None


def check_outputs(args: argparse.Namespace, data_suffixes: Iterable[str]) -> None:
    """Check ``args.out`` and ``args.data`` (see :func:`add_output_arguments`) before
    work: existing outputs are overwritten, the input structure file never is."""
    inputs = input_files(args)
    check_option_output("--out", args.out, args.overwrite, FIGURE_SUFFIXES, inputs)
    if args.data:
        check_option_output("--data", args.data, args.overwrite, data_suffixes, inputs)
        if os.path.abspath(args.data) == os.path.abspath(args.out):
            from ..errors import GranphonError

            raise GranphonError(f"--data and --out name the same file {args.out!r}: give two")


def save_figure(fig, path: str) -> None:
    """Save a figure and close it: :func:`granphon.plotting.save_figure` (imported
    here on use, so that ``granphon --help`` does not load the plotting modules)."""
    from ..plotting.output import save_figure as save

    save(fig, path)
