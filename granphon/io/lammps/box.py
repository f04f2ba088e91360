"""The pre-compressed orthogonal box of a LAMMPS run, and its data file.

The box is the layered supercell of granphon's own simulation
(:func:`granphon.simulate.layered_supercell`, layers normal to a box axis), scaled by
``1 - precompression`` so that every granphon contact overlaps; layer ``l`` is
centred at ``(l + 1/2) spacing`` along the axis, in the middle of its ``bin/1d``
chunk.  Along a free axis of the supercell (a slab's normal) the box is not periodic
(``boundary f``): the beads sit one diameter inside it, and the rigid walls are planes
normal to that axis.  The pre-compressed beads of a slab are not in static equilibrium
(its surfaces are pushed outwards); :func:`static_forces` gives the forces that the
input script cancels with constant external forces (``fix addforce``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ...crystal import GranularCrystal
from ...errors import GranphonError
from ...simulate import LayeredSupercell, layered_supercell
from .coefficients import bead_types, lammps_number

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["LammpsBox", "resolve_axis", "lammps_box", "static_forces", "write_data_file"]


@dataclass(frozen=True)
class LammpsBox:
    """Beads of a pre-compressed layered supercell in an orthogonal box (SI units).

    Attributes
    ----------
    supercell : LayeredSupercell
        The supercell before the pre-compression (granphon's simulation box).
    axis : int
        Propagation axis (0, 1, 2 for x, y, z), normal to the layers.
    lengths : ndarray, shape (3,)
        Box lengths along x, y, z, m.
    positions : ndarray, shape (N, 3)
        Bead centres inside ``[0, lengths)``, m.
    diameter, density : ndarray, shape (N,)
        m and kg/m^3.
    layer_spacing : float
        Pre-compressed layer spacing, m.
    boundary : str
        LAMMPS ``boundary`` (``"p p p"``; ``f`` along a free axis).
    walls : tuple of (int, str, float)
        Per wall of the crystal: box axis of its normal, ``"lo"`` (normal along +axis)
        or ``"hi"``, and the plane's coordinate in the box, m.
    """

    supercell: LayeredSupercell
    axis: int
    lengths: np.ndarray
    positions: np.ndarray
    diameter: np.ndarray
    density: np.ndarray
    layer_spacing: float
    boundary: str = "p p p"
    walls: tuple = ()


def resolve_axis(direction: str | ArrayLike) -> int:
    """Index 0, 1, 2 of a propagation direction along x, y or z.

    Parameters
    ----------
    direction : {"x", "y", "z"} or array_like, shape (3,)
        An axis name or a positive Cartesian axis vector.
    """
    if isinstance(direction, str) and direction.lower() in ("x", "y", "z"):
        return "xyz".index(direction.lower())
    try:
        d = np.asarray(direction, float).reshape(3)
    except (TypeError, ValueError):
        d = None
    if d is not None and np.all(np.isfinite(d)) and np.count_nonzero(np.abs(d) > 1e-12) == 1:
        if d[np.argmax(np.abs(d))] > 0:
            return int(np.argmax(np.abs(d)))
    raise GranphonError(
        f"direction must be 'x', 'y' or 'z' (or a positive Cartesian axis vector), got "
        f"{direction!r}: the LAMMPS layers are bins along a box axis; rotate the packing so "
        "that the propagation direction is a Cartesian axis"
    )


def _orthogonal_lengths(cell: np.ndarray, axis: int) -> np.ndarray:
    """Lengths along x, y, z (m) of a supercell cell (3, 3) whose rows lie along axes."""
    lengths = np.linalg.norm(cell, axis=1)
    dominant = np.argmax(np.abs(cell), axis=1)
    aligned = np.abs(cell[np.arange(3), dominant]) > lengths * (1 - 1e-12)
    if not np.all(aligned) or sorted(dominant) != [0, 1, 2]:
        raise GranphonError(
            f"the layered supercell along {'xyz'[axis]} is not an orthogonal box along x, y, z "
            f"(cell rows {np.round(cell / lengths[:, None], 6).tolist()}): LAMMPS bins the "
            "layers in an orthogonal box; rotate the packing so that lattice vectors lie "
            "along x, y and z"
        )
    box = np.empty(3)
    box[dominant] = lengths  # a row along -x spans the same periodic box as one along +x
    return box


def _check_contacts_close(crystal: GranularCrystal, precompression: float) -> None:
    """Every granphon contact must overlap after the pre-compression."""
    c = crystal.contacts
    dist = np.linalg.norm(c.vector, axis=1) * (1.0 - precompression)
    if np.any(dist >= c.r_i + c.r_j):
        k = int(np.argmax(dist - (c.r_i + c.r_j)))
        raise GranphonError(
            f"contact {c.i[k]}-{c.j[k]} stays open after the pre-compression (centre "
            f"distance {dist[k]:.9g} m >= sum of radii {c.r_i[k] + c.r_j[k]:.9g} m): LAMMPS "
            "only sees overlapping beads as touching; raise precompression or make the "
            "beads touch exactly"
        )


def _box_wall(wall, index: int, shrink: float, shift: np.ndarray, periodic: np.ndarray):
    """``(axis, side, coordinate)`` of a granphon wall in the box, or a GranphonError
    for a wall LAMMPS's ``fix wall/gran`` cannot represent."""
    axis = int(np.argmax(np.abs(wall.normal)))
    if abs(wall.normal[axis]) < 1 - 1e-12 or periodic[axis]:
        raise GranphonError(
            f"wall {index} (normal {np.round(wall.normal, 6).tolist()}) is not a plane normal "
            "to the free (non-periodic) box axis: LAMMPS's fix wall/gran has only xplane, "
            "yplane and zplane walls, and none along a periodic axis; use walls normal to "
            "the slab (e.g. granphon.Wall((0, 0, -r), (0, 0, 1)) under a granphon.build.slab)"
        )
    side = "lo" if wall.normal[axis] > 0 else "hi"
    return axis, side, float(wall.point[axis] * shrink + shift[axis])


def static_forces(crystal: GranularCrystal, precompression: float) -> np.ndarray:
    """Force (N) on each basis bead, shape (n_basis, 3), of the pre-compressed packing
    under LAMMPS's ``hooke`` normal force ``k_n * overlap`` (bead-bead and bead-wall);
    zero in a periodic bulk crystal, outward on a slab's surfaces."""
    shrink = 1.0 - precompression
    c = crystal.contacts
    length = np.linalg.norm(c.vector, axis=1)
    overlap = c.r_i + c.r_j - length * shrink
    force = np.zeros((crystal.n_beads, 3))
    np.add.at(force, c.i, -(c.k_n * overlap)[:, None] * c.vector / length[:, None])
    wc = crystal.wall_contacts
    pos = crystal.atoms.get_positions()
    for e in range(len(wc)):
        wall = crystal.walls[wc.wall[e]]
        gap = wc.r_i[e] - wall.distance(pos[wc.bead[e]]) * shrink
        force[wc.bead[e]] -= wc.k_n[e] * gap * wc.normal[e]
    scale = np.max(np.abs(c.k_n * overlap), initial=0.0)
    force[np.abs(force) < 1e-9 * scale] = 0.0
    return force


def lammps_box(
    crystal: GranularCrystal,
    n_layers: int,
    cross_section: tuple[int, int],
    axis: int,
    precompression: float,
) -> LammpsBox:
    """The pre-compressed orthogonal box of the layered supercell along ``axis``.

    Parameters
    ----------
    crystal : GranularCrystal
        The primitive crystal.
    n_layers, cross_section
        Supercell size (see :func:`granphon.simulate.layered_supercell`).
    axis : int
        Propagation axis 0, 1, 2 (x, y, z).
    precompression : float
        Relative static compression (dimensionless), e.g. 1e-5.

    Raises
    ------
    GranphonError
        The supercell is not an orthogonal box, a contact stays open after the
        pre-compression, or the beads of a layer do not share one plane.
    """
    sc = layered_supercell(crystal, n_layers, cross_section, direction=np.eye(3)[axis])
    box = _orthogonal_lengths(np.asarray(sc.cell), axis)
    atoms = sc.to_atoms()
    _check_contacts_close(crystal, precompression)
    shrink = 1.0 - precompression
    spacing = sc.layer_spacing * shrink
    box = box * shrink
    pos = atoms.get_positions() * shrink
    resid = pos[:, axis] - sc.layer * spacing
    resid -= box[axis] * np.round((resid - resid[0]) / box[axis])
    offset = np.mean(resid)
    if np.ptp(resid) > 1e-6 * spacing:
        raise GranphonError(
            "the beads of a layer do not share one plane normal to "
            f"{'xyz'[axis]}: the per-layer bins would mix layers"
        )
    pos[:, axis] += spacing / 2 - offset
    shift, periodic = np.zeros(3), np.ones(3, bool)
    for row in np.flatnonzero(~np.asarray(sc.pbc)):
        free = int(np.argmax(np.abs(sc.cell[row])))
        d_max = float(np.max(atoms.arrays["diameter"]))
        shift[free] = d_max - pos[:, free].min()
        box[free] = np.ptp(pos[:, free]) + 2 * d_max
        periodic[free] = False
    pos += shift
    walls = tuple(_box_wall(w, i, shrink, shift, periodic) for i, w in enumerate(crystal.walls))
    return LammpsBox(
        supercell=sc,
        axis=axis,
        lengths=box,
        positions=np.mod(pos, box),
        diameter=atoms.arrays["diameter"],
        density=atoms.arrays["density"],
        layer_spacing=float(spacing),
        boundary=" ".join("p" if p else "f" for p in periodic),
        walls=walls,
    )


def write_data_file(path: str | Path, box: LammpsBox) -> None:
    """Write the LAMMPS data file of ``box``, ``atom_style sphere``: per bead
    ``id type diameter density x y z`` (m, kg/m^3, m); one type per diameter."""
    types, type_d = bead_types(box.diameter)
    pos = box.positions
    n = len(pos)
    head = [
        "granphon packing (SI units: m, kg/m^3)",
        "",
        f"{n} atoms",
        f"{len(type_d)} atom types",
        "",
        *(f"0.0 {lammps_number(box.lengths[i])} {a}lo {a}hi" for i, a in enumerate("xyz")),
        "",
        "Atoms # sphere",
        "",
    ]
    table = np.column_stack([np.arange(1, n + 1), types, box.diameter, box.density, pos])
    with open(path, "w") as fh:
        fh.write("\n".join(head) + "\n")
        np.savetxt(fh, table, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g"])
