"""Options shared by the subcommands: the packing and its contact law, the output
files (checked by :func:`granphon.io.check_output_path` before any work)."""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

from .. import paper
from ..io.output import check_output_path
from ..io.output import check_output_path as check_output
from ..units import FREQUENCY_UNITS

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = [
    "FIGURE_SUFFIXES",
    "add_unit_argument",
    "add_crystal_arguments",
    "add_output_arguments",
    "check_outputs",
    "crystal_from_args",
    "check_output",
    "save_figure",
]


def add_crystal_arguments(parser: argparse.ArgumentParser, default_lattice: str = "fcc") -> None:
    """Add the lattice, bead and contact-law options (SI units) to ``parser``."""
    parser.add_argument(
        "lattice",
        nargs="?",
        default=default_lattice,
        help="packing: fcc, hcp, bcc, sc, or a structure file readable by ase.io.read "
        "(positions in m; per-bead arrays 'diameter'/'density' if present)",
    )
    g = parser.add_argument_group("beads")
    g.add_argument("--diameter", type=float, default=paper.DIAMETER, help="bead diameter a (m)")
    g.add_argument(
        "--density", type=float, default=paper.DENSITY, help="bead density rho_b (kg/m^3)"
    )
    g.add_argument(
        "--orientation",
        default="layers",
        choices=["layers", "cubic"],
        help="FCC orientation: 'layers' (paper: x normal to the square layers) or "
        "'cubic' (cube edges along x, y, z)",
    )
    c = parser.add_argument_group(
        "contact law",
        "Hertz-Mindlin linearised from the material (default: the paper's glass beads), or "
        "explicit k_n/k_s. Rolling/twisting stiffness g_b/g_t in N m/rad, or relative to "
        "k_n a^2 and k_s a^2 (paper: --g-b-rel 0.1 --g-t-rel 0.1 is G_B = K_N a^2/10, "
        "G_T = K_S a^2/10).",
    )
    c.add_argument("--young", type=float, default=paper.YOUNG, help="Young's modulus E (Pa)")
    c.add_argument(
        "--poisson", type=float, default=paper.POISSON, help="Poisson's ratio nu, in (-1, 0.5)"
    )
    c.add_argument(
        "--normal-force",
        dest="static_force",
        type=float,
        default=paper.STATIC_FORCE,
        help="static normal contact force F_N^0 (N)",
    )
    c.add_argument(
        "--k-n", type=float, default=None, help="normal stiffness k_n (N/m); overrides the material"
    )
    c.add_argument(
        "--k-s",
        type=float,
        default=None,
        help="sliding stiffness k_s (N/m); default 2(1-nu)/(2-nu) k_n",
    )
    c.add_argument("--g-b", type=float, default=None, help="rolling stiffness g_b (N m/rad)")
    c.add_argument("--g-t", type=float, default=None, help="twisting stiffness g_t (N m/rad)")
    c.add_argument(
        "--g-b-rel",
        type=float,
        default=None,
        help="rolling stiffness in units of k_n a^2 (dimensionless)",
    )
    c.add_argument(
        "--g-t-rel",
        type=float,
        default=None,
        help="twisting stiffness in units of k_s a^2 (dimensionless)",
    )


def crystal_from_args(args: argparse.Namespace) -> GranularCrystal:
    """Build the :class:`~granphon.GranularCrystal` the options describe."""
    from granphon import GranularCrystal, HertzMindlin, LinearContact
    from granphon.build import lattice, make_packing
    from granphon.errors import GranphonError

    name = args.lattice
    if os.path.exists(name):
        if name.lower().endswith((".extxyz", ".xyz")):
            from granphon.io.ase import read_extxyz  # granphon's own extxyz keeps units

            atoms = read_extxyz(name)
        else:
            import ase.io

            atoms = ase.io.read(name)
        atoms = make_packing(
            atoms,
            diameter=None if "diameter" in atoms.arrays else args.diameter,
            density=None if "density" in atoms.arrays else args.density,
        )
    else:
        kwargs = {"orientation": args.orientation} if name.lower() == "fcc" else {}
        atoms = lattice(name, args.diameter, args.density, **kwargs)
    a = args.diameter
    hertz = HertzMindlin(args.young, args.poisson, args.static_force)
    if args.k_n is None:
        if args.k_s is not None:
            raise GranphonError("--k-s needs --k-n as well (or neither, to use the material)")
        base = hertz.linearize(a)
    else:
        k_s = hertz.shear_ratio * args.k_n if args.k_s is None else args.k_s
        base = LinearContact(args.k_n, k_s)
    if args.g_b is not None and args.g_b_rel is not None:
        raise GranphonError("give either --g-b (N m/rad) or --g-b-rel (units of k_n a^2), not both")
    if args.g_t is not None and args.g_t_rel is not None:
        raise GranphonError("give either --g-t (N m/rad) or --g-t-rel (units of k_s a^2), not both")
    g_b = args.g_b if args.g_b is not None else (args.g_b_rel or 0.0) * base.k_n * a**2
    g_t = args.g_t if args.g_t is not None else (args.g_t_rel or 0.0) * base.k_s * a**2
    return GranularCrystal(atoms, LinearContact(base.k_n, base.k_s, g_b, g_t))


#: File formats of a figure (matplotlib picks the format from the suffix).
FIGURE_SUFFIXES = ("png", "pdf", "svg")


def add_unit_argument(group, default: str, help: str = "frequency axis") -> None:
    """``--unit``: a unit of :data:`granphon.units.FREQUENCY_UNITS` or ``normalized``."""
    group.add_argument(
        "--unit", default=default, choices=[*FREQUENCY_UNITS, "normalized"], help=help
    )


def add_output_arguments(group, out_default: str, data_help: str) -> None:
    """``--out`` (a figure), ``--data`` (described by ``data_help``) and ``--force``."""
    group.add_argument("--out", default=out_default, help="figure file (.png, .pdf or .svg)")
    group.add_argument("--data", default=None, help=data_help)
    group.add_argument(
        "--force", action="store_true", dest="overwrite", help="overwrite existing output files"
    )


def check_outputs(args: argparse.Namespace, data_suffixes: Iterable[str]) -> None:
    """Check ``args.out`` and ``args.data`` (see :func:`add_output_arguments`) before work."""
    check_output_path(args.out, args.overwrite, FIGURE_SUFFIXES)
    if args.data:
        check_output_path(args.data, args.overwrite, data_suffixes)


def save_figure(fig, path: str) -> None:
    """Save a figure and close it: :func:`granphon.plotting.save_figure` (imported
    here on use, so that ``granphon --help`` does not load the plotting modules)."""
    from ..plotting.output import save_figure as save

    save(fig, path)
