"""Layered periodic supercells of a granular crystal, and their neighbour tables.

A propagation direction ``d`` defines lattice planes normal to it (Miller indices
``hkl`` in the primitive reciprocal basis, ``G = hkl @ reciprocal_cell``).  The
supercell is spanned by ``c1 m1``, ``c2 m2`` (two in-plane primitive lattice vectors,
the cross section) and a stacking vector along ``d`` repeated until the box holds
``n_layers`` layers.  The paper's box (Sec. ``secsimu``): FCC "layers" orientation,
``m1 = a y``, ``m2 = a z``, cross section 4 x 4, stacking vector ``a sqrt2 x`` (an
A and a B layer), 200 layers, 3200 beads, periodic in all directions.

Bead ``I`` of the supercell is ``(cell, b)`` with ``I = cell * n_basis + b``; cells
are ordered by (plane, in-plane index 1, in-plane index 2), so layers are
contiguous for one-bead lattices.

A slab (``pbc = (True, True, False)``) propagates in its plane: its free cell vector
is ``m2``, with cross section 1 and no periodicity (:attr:`LayeredSupercell.pbc`).
Walls act through the crystal's on-site blocks, which the kernels read.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..crystal import GranularCrystal
from ..errors import GranphonError, check_int

if TYPE_CHECKING:
    from ase import Atoms

__all__ = ["LayeredSupercell", "layered_supercell"]

_SEARCH = 6  # range of integer coefficients searched for lattice vectors

#: Largest supercell built (beads): beyond it the arrays alone outgrow a machine's
#: memory; run such boxes with :mod:`granphon.lammps` on a cluster.
MAX_BEADS = 10**8


def _as_direction(direction: ArrayLike) -> np.ndarray:
    try:
        d = np.asarray(direction, float).reshape(3)
    except (TypeError, ValueError):
        raise GranphonError(
            f"direction must be a Cartesian 3-vector (e.g. (1, 0, 0)), got {direction!r}"
        ) from None
    norm = np.linalg.norm(d)
    if not np.isfinite(norm) or norm == 0:
        raise GranphonError(f"direction must be a finite non-zero 3-vector, got {direction!r}")
    return d / norm


def _miller(cell: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Smallest integers ``hkl`` with ``hkl @ reciprocal`` parallel to ``d`` (or raise)."""
    v = cell @ d  # hkl is proportional to A d
    v = v / np.max(np.abs(v))
    for s in range(1, 25):
        w = v * s
        r = np.round(w)
        if np.all(np.abs(w - r) < 1e-6):
            h = r.astype(int)
            g = np.gcd.reduce(np.abs(h[h != 0]))
            return h // g
    raise GranphonError(
        f"direction {d.round(6).tolist()} is not normal to a lattice plane with small Miller "
        "indices (|h|, |k|, |l| <= 24): layers are not defined along it; choose a direction "
        "normal to a lattice plane, e.g. the paper's (1, 0, 0) for the FCC 'layers' orientation"
    )


def _small_vectors():
    r = range(-_SEARCH, _SEARCH + 1)
    return np.array([v for v in itertools.product(r, r, r) if any(v)], int)


def _in_plane_basis(cell: np.ndarray, hkl: np.ndarray):
    """Integer rows m1, m2 spanning the in-plane lattice (m1 x m2 = hkl), and m3 with
    hkl . m3 = 1 (so that [m1; m2; m3] is unimodular)."""
    vecs = _small_vectors()
    lengths = np.linalg.norm(vecs @ cell, axis=1) / np.max(np.linalg.norm(cell, axis=1))
    order = sorted(range(len(vecs)), key=lambda i: (round(lengths[i], 9), tuple(-vecs[i])))
    vecs = vecs[order]
    plane = vecs[vecs @ hkl == 0]
    for a, b in itertools.combinations(range(len(plane)), 2):
        m1, m2 = plane[a], plane[b]
        cr = np.cross(m1, m2)
        if np.array_equal(cr, hkl):
            break
        if np.array_equal(cr, -hkl):
            m2 = -m2
            break
    else:  # pragma: no cover - the search range always contains a basis for small hkl
        raise GranphonError(f"no in-plane lattice basis found for Miller indices {hkl.tolist()}")
    m3 = vecs[vecs @ hkl == 1][0]
    return m1, m2, m3


def _free_in_plane_basis(cell: np.ndarray, hkl: np.ndarray, free: np.ndarray):
    """:func:`_in_plane_basis` with the free cell vectors ``free`` as ``m2`` (and ``m1``
    for a chain), ``m3`` without free component."""
    vecs = _small_vectors()
    vecs = vecs[np.all(vecs[:, free] == 0, axis=1)]
    lengths = np.linalg.norm(vecs @ cell, axis=1)
    vecs = vecs[np.argsort(np.round(lengths / lengths.max(), 9), kind="stable")]
    unit = np.eye(3, dtype=int)
    if len(free) == 2:
        m1, m2 = unit[free[0]], unit[free[1]]
    else:
        m2 = unit[free[0]]
        plane = vecs[vecs @ hkl == 0]
        m1 = next(v for v in plane if abs(np.cross(v, m2) @ hkl) == hkl @ hkl)
    if np.array_equal(np.cross(m1, m2), -hkl):
        m1 = -m1
    m3 = vecs[vecs @ hkl == 1][0]
    return m1, m2, m3


def _stacking_vector(cell: np.ndarray, hkl: np.ndarray, m3: np.ndarray, free=()):
    """Shortest lattice vector (no free component) normal to the planes, else m3."""
    G = hkl @ np.linalg.inv(cell).T
    G = G / np.linalg.norm(G)
    vecs = _small_vectors()
    vecs = vecs[np.all(vecs[:, list(free)] == 0, axis=1)]
    cart = vecs @ cell
    cross = np.linalg.norm(np.cross(cart, G), axis=1) / np.linalg.norm(cart, axis=1)
    ok = (cross < 1e-9) & (vecs @ hkl > 0)
    if np.any(ok):
        cand = vecs[ok]
        return cand[np.argmin(cand @ hkl)]
    return m3


@dataclass(frozen=True, eq=False)
class LayeredSupercell:
    """A periodic supercell made of lattice layers normal to the propagation direction.

    Attributes
    ----------
    crystal : GranularCrystal
        The primitive crystal the supercell repeats.
    direction : ndarray (3,)
        Unit propagation direction (normal to the layers), Cartesian.
    transverse : ndarray (2, 3)
        Unit in-plane directions ``t1`` (along the first in-plane lattice vector) and
        ``t2 = direction x t1``.
    miller : ndarray (3,) int
        Miller indices of the layers in the primitive reciprocal basis.
    n_layers : int
        Number of layers in the box.
    cross_section : tuple of int
        Repetitions ``(c1, c2)`` of the two in-plane primitive lattice vectors.
    layer_spacing : float
        Distance between consecutive layers, m.
    cell : ndarray (3, 3)
        Supercell vectors as rows, m.
    positions : ndarray (N, 3)
        Bead centres, m.
    basis : ndarray (N,) int
        Index of each bead in the primitive cell.
    layer : ndarray (N,) int
        Layer of each bead, 0 ... n_layers - 1 along ``direction``.
    n_cells : int
        Number of primitive cells.
    neighbours : list of ndarray (n_cells, 1 + C_b) int
        For each basis bead ``b``: supercell index of the bead itself (column 0) and of
        the partner of each of its ``C_b`` contacts (columns 1...), for every cell.
    contact_ids : list of ndarray (C_b,) int
        The primitive crystal's directed contacts from basis bead ``b``.
    kpoints : ndarray (n_cells, 3)
        The Bloch wave vectors (rad/m) the supercell folds onto Gamma: its normal modes
        are the crystal's modes at these wave vectors.
    pbc : ndarray (3,) bool
        Periodicity of the rows of ``cell`` (False along a slab's normal).
    """

    crystal: GranularCrystal
    direction: np.ndarray
    transverse: np.ndarray
    miller: np.ndarray
    n_layers: int
    cross_section: tuple
    layer_spacing: float
    cell: np.ndarray
    positions: np.ndarray
    basis: np.ndarray
    layer: np.ndarray
    n_cells: int
    neighbours: list
    contact_ids: list
    kpoints: np.ndarray
    pbc: np.ndarray = field(default_factory=lambda: np.ones(3, bool))

    @property
    def n_beads(self) -> int:
        """Number of beads in the supercell."""
        return len(self.basis)

    @property
    def beads_per_layer(self) -> np.ndarray:
        """Number of beads in each layer, shape (n_layers,)."""
        return np.bincount(self.layer, minlength=self.n_layers)

    @property
    def mass_vector(self) -> np.ndarray:
        """``(m, m, m, I, I, I)`` of every bead, shape (N, 6), kg and kg m^2."""
        mv = self.crystal.mass_vector.reshape(-1, 6)
        return mv[self.basis]

    @property
    def length(self) -> float:
        """Length of the box along the propagation direction, m."""
        return self.n_layers * self.layer_spacing

    def to_atoms(self) -> Atoms:
        """The supercell as a packing (:class:`ase.Atoms`, positions in m), e.g. to build
        an independent :class:`~granphon.GranularCrystal` of it (with the crystal's
        ``walls`` for a walled packing)."""
        from ase import Atoms

        atoms = Atoms("X" * self.n_beads, positions=self.positions, cell=self.cell, pbc=self.pbc)
        for name in ("diameter", "density"):
            atoms.set_array(name, self.crystal.atoms.arrays[name][self.basis])
        return atoms


def _check_size(n_layers: int, cross_section: tuple[int, int]) -> tuple[int, int, int]:
    """``n_layers, c1, c2`` as integers, or a GranphonError."""
    n_layers_i = check_int("n_layers", n_layers, 4)  # a wavelength needs several layers
    try:
        c1, c2 = (int(c) for c in cross_section)
        bad = (c1, c2) != tuple(cross_section) or c1 < 1 or c2 < 1
    except (TypeError, ValueError):
        bad = True
    if bad:
        raise GranphonError(
            f"cross_section must be two positive integers (repetitions of the in-plane lattice "
            f"vectors, the paper's is (4, 4)), got {cross_section!r}"
        )
    return n_layers_i, c1, c2


@dataclass(frozen=True)
class _Stacking:
    """The primitive lattice seen along a direction ``d``.

    ``hkl``: Miller indices of the planes; ``basis``: integer rows ``m1, m2, m3``
    (unimodular, ``m1, m2`` in-plane); ``stack``: the stacking vector in that basis,
    ``(alpha0, beta0, p)`` (it crosses ``p`` primitive planes); ``G``: the planes'
    reciprocal vector (rad/m); ``per_plane``: layers per primitive plane;
    ``sub``: sub-layer ``0 .. per_plane - 1`` of each basis bead.
    """

    hkl: np.ndarray
    basis: np.ndarray
    stack: np.ndarray
    G: np.ndarray
    per_plane: int
    sub: np.ndarray

    @property
    def period(self) -> int:
        """Layers after which the lattice repeats along ``d``."""
        return self.per_plane * int(self.stack[2])


def _stacking(crystal: GranularCrystal, d: np.ndarray) -> _Stacking:
    """The planes, in-plane basis, stacking vector and sub-layers along ``d``."""
    A = crystal.cell
    free = np.flatnonzero(~crystal.pbc)
    hkl = _miller(A, d)
    if len(free) == 3 or np.any(hkl[free] != 0):
        raise GranphonError(
            f"direction {d.round(6).tolist()} is not normal to the free cell vectors "
            f"{free.tolist()} of this {crystal.dimension}D-periodic packing: the layers "
            "must contain the non-periodic axes; propagate along a periodic direction "
            "(e.g. a slab's in-plane cell vector, granphon.build.slab)"
        )
    basis = _free_in_plane_basis(A, hkl, free) if len(free) else _in_plane_basis(A, hkl)
    m3 = basis[2]
    Mm = np.array(basis)
    stack = np.rint(_stacking_vector(A, hkl, m3, free) @ np.linalg.inv(Mm)).astype(int)
    G = hkl @ crystal.reciprocal_cell
    # sub-layers of the basis within one primitive plane
    s_b = crystal.atoms.get_positions() @ G / (2 * np.pi)
    s0 = s_b.min()
    frac = np.mod(s_b - s0, 1.0)
    frac[frac > 1 - 1e-6] = 0.0
    distinct = np.unique(np.round(frac, 6))
    m = len(distinct)
    if not np.allclose(distinct, np.arange(m) / m, atol=1e-6):
        raise GranphonError(
            f"the beads do not form equally spaced layers normal to {d.round(6).tolist()} "
            f"(plane positions {distinct.tolist()} of the period): the layer averages would be "
            "ill-defined; choose another direction"
        )
    sub = np.rint((s_b - s0) * m).astype(int)
    return _Stacking(hkl=hkl, basis=Mm, stack=stack, G=G, per_plane=m, sub=sub)


def _neighbour_tables(
    crystal: GranularCrystal, st: _Stacking, coords: np.ndarray, box: tuple[int, int, int]
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Per basis bead ``b``: the supercell indices of the bead and its contact partners
    in every cell (n_cells, 1 + C_b), and the contacts' ids (C_b,)."""
    c1, c2, P = box
    reps = P // int(st.stack[2])

    def cell_index(c):  # c (..., 3) integer m-coords -> cell index in the box
        a, b, g = c[..., 0], c[..., 1], c[..., 2]
        q = np.floor_divide(g, P)
        g = g - q * P
        a = np.mod(a - q * reps * st.stack[0], c1)
        b = np.mod(b - q * reps * st.stack[1], c2)
        return (g * c1 + a) * c2 + b

    con = crystal.contacts
    n_b = crystal.n_beads
    shift_m = np.rint(con.shift @ np.linalg.inv(st.basis)).astype(int)  # (E, 3) in m-basis
    cells = np.arange(len(coords))
    neighbours, contact_ids = [], []
    for b in range(n_b):
        ids = np.flatnonzero(con.i == b)
        target = cell_index(coords[:, None, :] + shift_m[ids][None])  # (n_cells, C_b)
        nb = np.empty((len(coords), 1 + len(ids)), np.intp)
        nb[:, 0] = cells * n_b + b
        nb[:, 1:] = target * n_b + con.j[ids][None]
        neighbours.append(nb)
        contact_ids.append(ids)
    return neighbours, contact_ids


def _check_free_cross_section(
    crystal: GranularCrystal, st: _Stacking, cross_section: tuple[int, int]
) -> tuple[bool, bool]:
    """Periodicity of ``m1, m2``; a GranphonError if a free one is repeated."""
    free = ~crystal.pbc
    periodic = tuple(not bool(np.any(free & (st.basis[i] != 0))) for i in range(2))
    if any(not p and c != 1 for p, c in zip(periodic, cross_section, strict=True)):
        fix = tuple(c if p else 1 for p, c in zip(periodic, cross_section, strict=True))
        raise GranphonError(
            f"cross_section = {tuple(cross_section)} repeats the packing along its free "
            f"(non-periodic) axis: for this {crystal.dimension}D-periodic packing the "
            f"cross section along it must be 1, e.g. cross_section = {fix}"
        )
    return periodic


def _folded_kpoints(A: np.ndarray, st: _Stacking, box: tuple[int, int, int]) -> np.ndarray:
    """The Bloch vectors (rad/m) the supercell folds onto its Gamma point, (n_cells, 3)."""
    c1, c2, P = box
    reps = P // int(st.stack[2])
    Bm = 2 * np.pi * np.linalg.inv(st.basis @ A).T  # dual of the m-basis, rows
    j1, j2, j3 = np.meshgrid(np.arange(c1), np.arange(c2), np.arange(P), indexing="ij")
    k1, k2 = j1.ravel() / c1, j2.ravel() / c2
    k3 = (j3.ravel() - reps * (k1 * st.stack[0] + k2 * st.stack[1])) / P
    return np.stack([k1, k2, k3], 1) @ Bm


def layered_supercell(
    crystal: GranularCrystal,
    n_layers: int = 200,
    cross_section: tuple[int, int] = (4, 4),
    direction: ArrayLike = (1.0, 0.0, 0.0),
) -> LayeredSupercell:
    """Build the periodic layered supercell of the paper's simulation (Sec. ``secsimu``).

    Parameters
    ----------
    crystal : GranularCrystal
        Primitive crystal (any lattice, any basis).
    n_layers : int
        Number of layers along ``direction``; must be a multiple of the number of
        layers after which the lattice repeats along it (2 for the paper's ABAB FCC
        stacking along x).
    cross_section : (int, int)
        Repetitions of the two shortest in-plane lattice vectors (paper: 4 x 4 beads,
        ``a y`` and ``a z``).
    direction : array (3,)
        Cartesian propagation direction, normal to the layers.

    Returns
    -------
    LayeredSupercell

    Raises
    ------
    GranphonError
        Layers not defined or not equally spaced along ``direction``; a layer count
        that does not fit the stacking period; a bad cross section.
    """
    if not isinstance(crystal, GranularCrystal):
        raise GranphonError(
            f"the simulation needs a granphon.GranularCrystal, got {type(crystal).__name__}: "
            "build one with granphon.GranularCrystal(atoms, contact_law)"
        )
    d = _as_direction(direction)
    n_layers, c1, c2 = _check_size(n_layers, cross_section)
    st = _stacking(crystal, d)
    n_beads = n_layers // st.per_plane * c1 * c2 * crystal.n_beads
    if n_beads > MAX_BEADS:
        raise GranphonError(
            f"a supercell of n_layers = {n_layers} with cross_section = {(c1, c2)} holds "
            f"{n_beads:.3g} beads, more than {MAX_BEADS:.0e} (memory): use fewer layers (the "
            "paper's box has 200 layers of 4 x 4 beads), or granphon.lammps on a cluster"
        )
    if n_layers % st.period:
        raise GranphonError(
            f"n_layers = {n_layers} does not fit the lattice: along {d.round(6).tolist()} the "
            f"stacking repeats every {st.period} layers, so n_layers must be a multiple of "
            f"{st.period} (e.g. {st.period * max(1, round(n_layers / st.period))})"
        )
    periodic = _check_free_cross_section(crystal, st, (c1, c2))
    A = crystal.cell
    P = n_layers // st.per_plane  # primitive planes in the box
    box = (c1, c2, P)
    n_cells = c1 * c2 * P
    # cells (gamma, alpha, beta) in the (m1, m2, m3) basis
    gam, alp, bet = np.meshgrid(np.arange(P), np.arange(c1), np.arange(c2), indexing="ij")
    coords = np.stack([alp.ravel(), bet.ravel(), gam.ravel()], 1)  # (n_cells, 3) in m-basis
    lattice_pts = (coords @ st.basis) @ A  # Cartesian
    positions = (lattice_pts[:, None, :] + crystal.atoms.get_positions()[None]).reshape(-1, 3)
    layer = np.mod(coords[:, 2][:, None] * st.per_plane + st.sub[None], n_layers).ravel()
    neighbours, contact_ids = _neighbour_tables(crystal, st, coords, box)
    stack = (P // int(st.stack[2])) * (st.stack @ st.basis)  # integer, primitive basis
    t1 = st.basis[0] @ A
    t1 = t1 - (t1 @ d) * d
    t1 = t1 / np.linalg.norm(t1)
    return LayeredSupercell(
        crystal=crystal,
        direction=d,
        transverse=np.array([t1, np.cross(d, t1)]),
        miller=st.hkl,
        n_layers=n_layers,
        cross_section=(c1, c2),
        layer_spacing=float(2 * np.pi / np.linalg.norm(st.G) / st.per_plane),
        cell=np.array([c1 * st.basis[0], c2 * st.basis[1], stack]) @ A,
        positions=positions,
        basis=np.tile(np.arange(crystal.n_beads), n_cells),
        layer=layer,
        n_cells=n_cells,
        neighbours=neighbours,
        contact_ids=contact_ids,
        kpoints=_folded_kpoints(A, st, box),
        pbc=np.array([*periodic, True]),
    )
