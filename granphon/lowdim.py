"""Bounded and low-dimensional packings: monolayers, chains and slabs as ase.Atoms.

A packing's ``pbc`` says which cell vectors are periodic (DESIGN.md): a monolayer
or a slab is periodic along ``a1, a2`` (``pbc = (True, True, False)``), a chain along
``a1`` only (``(True, False, False)``).  The non-periodic cell vectors are kept
non-zero and normal to the periodic ones (they carry no physics; ASE's tools want
a full cell), their length is the packing's extent plus one diameter.

* :func:`monolayer` -- one layer of touching beads: ``"triangular"`` (each bead six
  neighbours, ASE's 2D hexagonal lattice, path Gamma-M-K-Gamma), ``"square"`` (four)
  or ``"honeycomb"`` (three, two beads per cell);
* :func:`chain` -- a straight chain of touching beads along x;
* :func:`slab` -- a 3D packing cut into ``n_layers`` lattice planes normal to the
  Miller indices ``(h k l)`` of its conventional cell, periodic in-plane, free on both
  faces; the surface normal is along z (ASE's :func:`ase.build.surface` convention),
  the bottom plane at z = 0.
"""

from __future__ import annotations

from math import gcd

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .errors import GranphonError, check_int, check_positive
from .packing import DEFAULT_DENSITY, DEFAULT_DIAMETER, make_packing

__all__ = ["MONOLAYERS", "monolayer", "chain", "slab", "slab_bulk", "plane_heights"]

#: The monolayer kinds and their coordination numbers.
MONOLAYERS = {"triangular": 6, "square": 4, "honeycomb": 3}


def _layer_cell(a1: ArrayLike, a2: ArrayLike, height: float) -> np.ndarray:
    a1, a2 = np.asarray(a1, float), np.asarray(a2, float)
    normal = np.cross(a1, a2)
    return np.array([a1, a2, height * normal / np.linalg.norm(normal)])


def _beads(positions: ArrayLike, cell: ArrayLike, pbc, diameter: float, density: float) -> Atoms:
    positions = np.asarray(positions, float)
    atoms = Atoms(f"X{len(positions)}", positions=positions, cell=cell, pbc=pbc)
    return make_packing(atoms, diameter=diameter, density=density)


def monolayer(
    kind: str = "triangular",
    diameter: float = DEFAULT_DIAMETER,
    density: float = DEFAULT_DENSITY,
) -> Atoms:
    """One layer of touching beads in the xy plane (centres at z = 0).

    Parameters
    ----------
    kind : {"triangular", "square", "honeycomb"}
        Lattice of the layer: nearest-neighbour distance equals ``diameter``.
    diameter : float
        Bead diameter (m).
    density : float
        Bead density (kg/m^3).

    Returns
    -------
    ase.Atoms
        ``pbc = (True, True, False)``; cell ``[a1, a2, a z]``.
    """
    d = check_positive("diameter (m)", diameter)
    key = str(kind).strip().lower()
    if key == "triangular":
        a1, a2, basis = [d, 0, 0], [d / 2, d * np.sqrt(3) / 2, 0], [[0, 0, 0]]
    elif key == "square":
        a1, a2, basis = [d, 0, 0], [0, d, 0], [[0, 0, 0]]
    elif key == "honeycomb":
        a = d * np.sqrt(3)  # lattice constant; bond length d
        a1, a2 = [a, 0, 0], [a / 2, a * np.sqrt(3) / 2, 0]
        basis = [[0, 0, 0], (np.asarray(a1) + np.asarray(a2)) / 3]
    else:
        raise GranphonError(
            f"unknown monolayer kind {kind!r}: choose one of {', '.join(MONOLAYERS)}"
        )
    return _beads(basis, _layer_cell(a1, a2, d), (True, True, False), d, density)


def chain(diameter: float = DEFAULT_DIAMETER, density: float = DEFAULT_DENSITY) -> Atoms:
    """A straight chain of touching beads along x: ``pbc = (True, False, False)``."""
    d = check_positive("diameter (m)", diameter)
    cell = np.diag([d, d, d])
    return _beads([[0, 0, 0]], cell, (True, False, False), d, density)


def _miller(miller: ArrayLike) -> np.ndarray:
    try:
        hkl = np.asarray(miller, float)
    except (TypeError, ValueError):
        hkl = np.zeros(0)
    if hkl.shape != (3,) or not np.all(np.isfinite(hkl)) or np.any(hkl != np.round(hkl)):
        raise GranphonError(
            f"miller must be three integers (h, k, l) of a lattice plane, got {miller!r}"
        )
    hkl = hkl.astype(int)
    if not np.any(hkl):
        raise GranphonError("miller (0, 0, 0) is not a lattice plane: give e.g. (0, 0, 1)")
    g = gcd(gcd(abs(hkl[0]), abs(hkl[1])), abs(hkl[2]))
    return hkl // g


def _primitive_miller(atoms: Atoms, hkl: np.ndarray) -> np.ndarray:
    """Miller indices of the plane ``(hkl)`` of the conventional cell, in the basis of the
    packing's own cell (the plane's reciprocal vector expressed in that basis)."""
    from .spacegroup import conventional_cell

    conv = conventional_cell(atoms)
    g = hkl @ np.linalg.inv(conv).T  # reciprocal vector / 2 pi, Cartesian
    own = g @ np.asarray(atoms.cell).T  # its components on the packing's reciprocal basis
    # centred lattices: (001) of the cube is (002) of the primitive reciprocal lattice
    for multiple in range(1, 13):
        rounded = np.round(multiple * own)
        if np.allclose(multiple * own, rounded, atol=1e-6) and np.any(rounded):
            break
    else:
        raise GranphonError(
            f"({' '.join(map(str, hkl))}) is not a lattice plane of this packing's cell"
        )
    out = rounded.astype(int)
    g = gcd(gcd(abs(out[0]), abs(out[1])), abs(out[2]))
    return out // g


def plane_heights(atoms: Atoms, tolerance: float = 1e-6) -> np.ndarray:
    """Distinct heights (m) of the bead centres along z, ascending (lattice planes of a
    slab), merged within ``tolerance`` times the mean diameter."""
    z = np.sort(atoms.positions[:, 2])
    tol = tolerance * float(np.mean(atoms.arrays["diameter"]))
    keep = np.concatenate([[True], np.diff(z) > tol])
    return z[keep]


def slab(atoms: Atoms, miller: ArrayLike = (0, 0, 1), n_layers: int = 10) -> Atoms:
    """Cut a 3D packing into ``n_layers`` lattice planes normal to ``miller``.

    Parameters
    ----------
    atoms : ase.Atoms
        A 3D-periodic packing (:mod:`granphon.build`).
    miller : three ints
        Miller indices ``(h k l)`` in the packing's conventional cell (cubic axes for
        FCC/BCC/SC whatever the orientation of ``atoms``; hexagonal axes for HCP).
    n_layers : int
        Number of lattice planes (>= 2; one plane is a monolayer: use
        :func:`monolayer`).

    Returns
    -------
    ase.Atoms
        ``pbc = (True, True, False)``, the in-plane cell primitive, the normal along
        +z, the bottom plane at z = 0, per-bead arrays carried over.
    """
    from ase.build import surface

    n_layers = check_int("n_layers", n_layers, 2)
    if not isinstance(atoms, Atoms) or not np.all(atoms.pbc):
        raise GranphonError("slab needs a 3D-periodic packing (ase.Atoms with pbc=True)")
    make_packing(atoms)  # validates
    hkl = _miller(miller)
    own = _primitive_miller(atoms, hkl)
    per_repeat = len(plane_heights(surface(atoms, tuple(own), 1, periodic=True)))
    repeats = -(-n_layers // per_repeat)
    cut = surface(atoms, tuple(own), repeats, periodic=True)
    heights = plane_heights(cut)
    tol = 1e-6 * float(np.mean(cut.arrays["diameter"]))
    keep = cut.positions[:, 2] <= heights[n_layers - 1] + tol
    out = cut[keep]
    out.positions[:, 2] -= heights[0]
    thickness = heights[n_layers - 1] - heights[0]
    d = float(np.max(out.arrays["diameter"]))
    cell = np.asarray(out.cell).copy()
    cell[2] = [0.0, 0.0, thickness + d]
    out.set_cell(cell, scale_atoms=False)
    out.pbc = (True, True, False)
    return _reduced_in_plane(out)


def slab_bulk(atoms: Atoms, miller: ArrayLike = (0, 0, 1)) -> Atoms:
    """The 3D crystal of :func:`slab` in the slab's own frame: one repeat along the
    normal (``pbc = True``), the same in-plane cell, so that ``k`` in the slab's plane
    means the same wave vector for both (bulk bands projected on the surface Brillouin
    zone: ``omega(k_par + k_perp)`` over ``k_perp``)."""
    from ase.build import surface

    if not isinstance(atoms, Atoms) or not np.all(atoms.pbc):
        raise GranphonError("slab_bulk needs a 3D-periodic packing (ase.Atoms with pbc=True)")
    make_packing(atoms)
    own = _primitive_miller(atoms, _miller(miller))
    per_bead = abs(atoms.cell.volume) / len(atoms)
    reference = _coordination(atoms)
    for repeats in range(1, 13):  # ASE's periodic c is a lattice vector only for whole stackings
        cut = surface(atoms, tuple(own), repeats, periodic=True)
        if np.isclose(abs(cut.cell.volume) / len(cut), per_bead, rtol=1e-9) and np.array_equal(
            np.sort(_coordination(cut)), np.sort(np.resize(reference, len(cut)))
        ):
            break
    else:
        raise GranphonError(
            f"no periodic repeat of the planes ({' '.join(map(str, _miller(miller)))}) found "
            "within 12 stacking periods"
        )
    cut.positions[:, 2] -= plane_heights(cut)[0]
    cut.pbc = (True, True, False)
    out = _reduced_in_plane(cut)
    out.pbc = True
    return out


def _coordination(atoms: Atoms) -> np.ndarray:
    """Number of touching neighbours of each bead (centre distance = sum of radii to
    1e-6), searched on positions scaled by the mean diameter."""
    from ase.neighborlist import neighbor_list

    d = float(np.mean(atoms.arrays["diameter"]))
    scaled = Atoms(
        numbers=np.zeros(len(atoms), int),
        positions=atoms.positions / d,
        cell=np.asarray(atoms.cell) / d,
        pbc=atoms.pbc,
    )
    r = atoms.arrays["diameter"] / d / 2
    i, j, dist = neighbor_list("ijd", scaled, r * (1 + 1e-6), self_interaction=False)
    touching = np.abs(dist - r[i] - r[j]) < 1e-6 * (r[i] + r[j])
    return np.bincount(i[touching], minlength=len(atoms))


def _reduced_in_plane(atoms: Atoms) -> Atoms:
    """The same slab with its in-plane cell Minkowski-reduced (shortest, most
    orthogonal vectors) and the beads wrapped into it; the normal vector unchanged."""
    from ase.geometry import minkowski_reduce

    cell = np.asarray(atoms.cell).copy()
    reduced, _ = minkowski_reduce(cell, pbc=atoms.pbc)
    cell[:2] = reduced[:2]
    atoms.set_cell(cell, scale_atoms=False)
    atoms.wrap()
    return atoms
