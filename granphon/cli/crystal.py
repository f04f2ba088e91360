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
from numpy.typing import ArrayLike

from ..contacts import ContactLaw, HertzMindlin, LinearContact
from ..errors import GranphonError
from .damping import damped_law

if TYPE_CHECKING:
    from ase import Atoms

    from ..crystal import GranularCrystal

__all__ = [
    "RelativeResistance",
    "add_boundary_arguments",
    "substrate_walls",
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

    def dashpots(self, r_i, r_j, m_i, m_j):
        """The law's own dashpots (N s/m, N m s/rad)."""
        return self.law.dashpots(r_i, r_j, m_i, m_j)

    def wall_dashpots(self, r_i, m_i):
        """The law's own dashpots on a flat."""
        return self.law.wall_dashpots(r_i, m_i)

    def wall_stiffness(self, r_i: ArrayLike) -> tuple[np.ndarray, ...]:
        """On a flat: the law's own wall stiffness, rolling/twisting relative to it with
        ``a = 2 r_i`` (the bead diameter)."""
        k_n, k_s, g_b, g_t = (np.asarray(v, float) for v in self.law.wall_stiffness(r_i))
        a2 = (2 * np.asarray(r_i, float)) ** 2
        if self.g_b_rel is not None:
            g_b = self.g_b_rel * k_n * a2
        if self.g_t_rel is not None:
            g_t = self.g_t_rel * k_s * a2
        return k_n, k_s, g_b, g_t


@dataclass(frozen=True)
class _ScaledWall(ContactLaw):
    """A wall law: ``factor`` times ``law``'s stiffness on a flat (``--substrate-rel``)."""

    law: ContactLaw
    factor: float

    def stiffness(self, r_i: ArrayLike, r_j: ArrayLike) -> tuple[np.ndarray, ...]:
        return tuple(self.factor * np.asarray(v, float) for v in self.law.stiffness(r_i, r_j))

    def wall_stiffness(self, r_i: ArrayLike) -> tuple[np.ndarray, ...]:
        return tuple(self.factor * np.asarray(v, float) for v in self.law.wall_stiffness(r_i))


#: Packings of the ``lattice`` argument that :mod:`granphon.lowdim` builds.
LOW_DIMENSIONAL = ("monolayer", "chain", "slab")


def add_boundary_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the low-dimensional packings (``monolayer``, ``chain``, ``slab``) and
    of a rigid substrate under the bottom layer."""
    from ..lowdim import MONOLAYERS

    g = parser.add_argument_group(
        "monolayers, chains, slabs and substrates",
        "lattice 'monolayer', 'chain' or 'slab' (granphon.build.monolayer/chain/slab), "
        "periodic in-plane and free normal to it",
    )
    g.add_argument("--kind", default="triangular", choices=list(MONOLAYERS), help="monolayer")
    g.add_argument("--bulk", default="fcc", help="slab: the 3D lattice it is cut from")
    g.add_argument(
        "--miller",
        default="0,0,1",
        help="slab: Miller indices h,k,l of the surface, in the conventional cell",
    )
    g.add_argument("--layers", type=int, default=10, help="slab: number of lattice planes")
    g.add_argument(
        "--substrate",
        default="none",
        choices=["none", "rigid", "elastic"],
        help="a wall touching the bottom layer of a monolayer or slab: rigid, or an elastic "
        "half-space (--substrate-young/-poisson/-density; 'bands' then plots the bound "
        "surface waves over the surface response, other commands use the rigid limit)",
    )
    for name, unit in (("young", "Pa"), ("poisson", "dimensionless"), ("density", "kg/m^3")):
        g.add_argument(
            f"--substrate-{name}",
            type=float,
            default=None,
            help=f"--substrate elastic: the half-space's {name} ({unit})",
        )
    g.add_argument(
        "--substrate-k-n",
        type=float,
        default=None,
        help="bead-substrate normal stiffness (N/m); k_s from the material's shear ratio; "
        "default: the bead law on a flat of the same material (R* = r)",
    )
    g.add_argument(
        "--substrate-rel",
        type=float,
        default=None,
        help="bead-substrate stiffness relative to the bead law on a flat (dimensionless)",
    )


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
    if name.lower() in LOW_DIMENSIONAL:
        return _low_dimensional(name.lower(), args)
    if name.lower() in LATTICES:
        kwargs = {"orientation": orientation or "layers"} if name.lower() == "fcc" else {}
        return lattice(name, args.diameter, args.density, **kwargs)
    if os.path.exists(name) or _looks_like_file(name):
        return read_structure(name, args.diameter, args.density)
    raise GranphonError(
        f"unknown lattice {name!r}: choose one of {', '.join(LATTICES)}, or give the path "
        "of a structure file (any format ase.io.read reads: .extxyz, .cif, POSCAR, ...)"
    )


def _low_dimensional(name: str, args: argparse.Namespace) -> Atoms:
    from ..build import lattice
    from ..lowdim import chain, monolayer, slab
    from ..spacegroup import read_components

    if name == "monolayer":
        return monolayer(getattr(args, "kind", "triangular"), args.diameter, args.density)
    if name == "chain":
        return chain(args.diameter, args.density)
    bulk = lattice(getattr(args, "bulk", "fcc"), args.diameter, args.density)
    miller = read_components(getattr(args, "miller", "0,0,1"))
    return slab(bulk, miller, getattr(args, "layers", 10))


def substrate_walls(atoms: Atoms, args: argparse.Namespace, law: ContactLaw) -> list:
    """The walls of ``--substrate``: none, or a rigid wall (or one on an elastic half-space,
    ``--substrate elastic``) touching the bottom layer of a 2D-periodic packing (its
    plane one radius below the lowest bead centres)."""
    from ..walls import Wall

    kind = getattr(args, "substrate", "none")
    if kind == "none":
        for opt in ("substrate_k_n", "substrate_rel"):
            if getattr(args, opt, None) is not None:
                raise GranphonError(f"--{opt.replace('_', '-')} needs --substrate rigid")
    half_space = _half_space(args, kind)
    if kind == "none":
        return []
    if sum(atoms.pbc) != 2:
        raise GranphonError(
            "--substrate needs a monolayer or a slab (periodic in two directions): use "
            "'monolayer' or 'slab' as the lattice, or a 2D-periodic structure file"
        )
    if args.substrate_k_n is not None and args.substrate_rel is not None:
        raise GranphonError("give either --substrate-k-n (N/m) or --substrate-rel, not both")
    a1, a2 = np.asarray(atoms.cell)[atoms.pbc]
    normal = np.cross(a1, a2)
    normal = normal / np.linalg.norm(normal)
    height = atoms.positions @ normal
    bottom = int(np.argmin(height))
    radius = float(atoms.arrays["diameter"][bottom]) / 2
    point = atoms.positions[bottom] - radius * normal
    wall_law = None
    if args.substrate_k_n is not None:
        hertz = HertzMindlin(args.young, args.poisson, args.static_force)
        wall_law = LinearContact(args.substrate_k_n, hertz.shear_ratio * args.substrate_k_n)
    elif args.substrate_rel is not None:
        if not args.substrate_rel > 0:
            raise GranphonError(f"--substrate-rel must be positive, got {args.substrate_rel!r}")
        wall_law = _ScaledWall(law, float(args.substrate_rel))
    elif half_space is not None and isinstance(law, RelativeResistance):
        from ..substrate import substrate_partner

        wall_law = RelativeResistance(
            substrate_partner(law.law, half_space), law.g_b_rel, law.g_t_rel
        )
    return [Wall(point, normal, contact=wall_law, substrate=half_space)]


def _half_space(args: argparse.Namespace, kind: str):
    """The :class:`~granphon.ElasticHalfSpace` of ``--substrate elastic`` (None else)."""
    from ..substrate import ElasticHalfSpace

    names = ("substrate_young", "substrate_poisson", "substrate_density")
    given = [getattr(args, n, None) for n in names]
    if kind != "elastic":
        if any(v is not None for v in given):
            raise GranphonError("--substrate-young/-poisson/-density need --substrate elastic")
        return None
    if any(v is None for v in given):
        raise GranphonError(
            "--substrate elastic needs --substrate-young (Pa), --substrate-poisson and "
            "--substrate-density (kg/m^3), e.g. 73e9, 0.17, 2200 for silica"
        )
    return ElasticHalfSpace(*given)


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
    law = damped_law(law, args)  # --eta-n ... / --restitution (granphon bands)
    if args.g_b_rel is None and args.g_t_rel is None:
        return law
    return RelativeResistance(law, args.g_b_rel, args.g_t_rel)


def crystal_from_args(args: argparse.Namespace) -> GranularCrystal:
    """Build the :class:`~granphon.GranularCrystal` the options describe."""
    from ..build import LATTICES
    from ..crystal import GranularCrystal

    law = contact_law_from_args(args)
    atoms = packing_from_args(args)
    walls = substrate_walls(atoms, args, law)
    try:
        return GranularCrystal(atoms, law, tolerance=args.tolerance, walls=walls)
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
