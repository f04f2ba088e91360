"""Supercell force constants for phonopy, from the crystal's contact blocks.

phonopy folds force constants into a supercell and, for every pair, uses the
shortest vectors between the two atoms under the supercell's periodicity; the
result is exact only if every contact vector is the *unique* shortest vector of
its class (:func:`minimal_supercell`).  :func:`supercell_force_constants` spreads
the 6-DOF blocks :attr:`GranularCrystal.onsite` and :attr:`GranularCrystal.offsite`
(paper, eqs. ``eqforce``, ``eqmoment``) over the translation (``2 b``) and
rotation (``2 b + 1``) pseudo-atoms of :mod:`granphon.io.pseudo`.  Needs only numpy
and ASE; the supercell argument is phonopy's, but phonopy is not imported here.
"""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ...errors import GranphonError, check_int

if TYPE_CHECKING:
    from phonopy.structure.cells import Supercell

    from ...crystal import GranularCrystal

__all__ = ["minimal_supercell", "supercell_force_constants", "check_supercell"]


def _is_exact(vectors: np.ndarray, lattice: np.ndarray, rtol: float = 1e-6) -> bool:
    """True if every vector (rows, m) is the unique shortest of its class modulo the
    lattice (rows, m)."""
    from ase.geometry import minkowski_reduce

    reduced, _ = minkowski_reduce(lattice)
    coeffs = np.array([c for c in itertools.product(range(-2, 3), repeat=3) if any(c)])
    L = coeffs @ reduced  # (124, 3)
    d2 = np.einsum("ec,ec->e", vectors, vectors)
    shifted = vectors[:, None, :] + L[None, :, :]
    s2 = np.einsum("elc,elc->el", shifted, shifted)
    scale = max(float(np.max(d2)), float(np.min(np.einsum("lc,lc->l", L, L))))
    return bool(np.all(s2 > d2[:, None] + rtol * scale))


def minimal_supercell(crystal: GranularCrystal, max_size: int = 8) -> np.ndarray:
    """The smallest diagonal supercell matrix (3, 3) in which phonopy's folding of
    the force constants is exact: every contact vector is the unique shortest
    vector between its two beads under the supercell periodicity.

    Raises
    ------
    GranphonError
        No diagonal supercell up to ``max_size`` along each axis works.
    """
    max_size = check_int("max_size", max_size, 1)
    vectors = crystal.contacts.vector
    cell = crystal.cell
    candidates = sorted(
        itertools.product(range(1, max_size + 1), repeat=3),
        key=lambda n: (n[0] * n[1] * n[2], max(n), n),
    )
    for n in candidates:
        if _is_exact(vectors, np.diag(n) @ cell):
            return np.diag(n).astype(int)
    raise GranphonError(
        f"no diagonal supercell up to {max_size}^3 cells represents the contacts exactly in "
        "phonopy; pass an explicit supercell=(3, 3) integer matrix"
    )


def _supercell_matrix(supercell: int | ArrayLike) -> np.ndarray:
    """``supercell`` as a (3, 3) integer matrix: an integer n >= 1 (n x n x n), three
    integers >= 1 (a diagonal supercell) or a (3, 3) integer matrix with positive
    determinant; integral floats (2.0) are accepted."""
    usage = (
        "give an integer >= 1, three integers >= 1 or a (3, 3) integer matrix with positive "
        "determinant, e.g. supercell=3 or supercell=(3, 3, 3), or supercell=None for the "
        "smallest exact one"
    )
    try:
        S = np.asarray(supercell, dtype=float)
    except (TypeError, ValueError):
        raise GranphonError(f"supercell={supercell!r} is not numbers: {usage}") from None
    if S.shape not in ((), (3,), (3, 3)):
        raise GranphonError(f"supercell has shape {S.shape}: {usage}")
    if not (np.all(np.isfinite(S)) and np.array_equal(S, np.round(S))):
        raise GranphonError(f"supercell={supercell!r} has non-integer entries: {usage}")
    if S.ndim < 2 and np.any(S < 1):
        raise GranphonError(f"supercell={supercell!r} has entries below 1: {usage}")
    S = np.round(np.eye(3) * S if S.ndim == 0 else np.diag(S) if S.ndim == 1 else S).astype(int)
    if round(np.linalg.det(S)) < 1:
        raise GranphonError(
            f"supercell matrix {S.tolist()} has determinant {round(np.linalg.det(S))} "
            f"(it must hold a positive number of cells, right-handed): {usage}"
        )
    return S


def check_supercell(crystal: GranularCrystal, supercell: int | ArrayLike) -> np.ndarray:
    """``supercell`` as a (3, 3) integer matrix, or a :class:`GranphonError` unless
    phonopy's folding is exact in it: every directed contact maps to its own pair of
    supercell atoms (no contact folds onto a bead's own image, no two contacts of a
    bead land on the same pair) and is the unique shortest vector of that pair, so
    phonopy's minimum-image convention reproduces the branch vector."""
    S = _supercell_matrix(supercell)
    if not _is_exact(crystal.contacts.vector, S @ crystal.cell):
        best = minimal_supercell(crystal)
        raise GranphonError(
            f"supercell {S.tolist()} is too small for phonopy (not exact): a contact folds "
            "onto a bead's own image or onto another contact of the same bead (phonopy would "
            "sum them and give wrong frequencies); the smallest exact diagonal supercell is "
            f"supercell={tuple(int(n) for n in np.diag(best))} (or supercell=None)"
        )
    return S


class _ImageIndex:
    """The supercell's pseudo-atoms by (unit-cell pseudo-atom, cell translation).

    ``unit_index`` (N_s,): pseudo-atom index in the unit cell; ``bead`` (N_s,): its
    bead; ``R`` (N_s, 3) ints: the translation of its unit cell; calling the index
    with unit-cell pseudo-atoms ``u`` (E,) and translations ``T`` (E, 3) returns the
    supercell pseudo-atoms (E,) at ``T`` modulo the supercell lattice.
    """

    def __init__(self, crystal: GranularCrystal, supercell: Supercell) -> None:
        cell = crystal.cell
        unit_frac = crystal.atoms.get_scaled_positions(wrap=False)
        s2u = np.asarray(supercell.s2u_map)
        u2s = np.asarray(supercell.u2s_map)
        self.unit_index = np.searchsorted(u2s, s2u)
        self.bead = self.unit_index // 2
        sc_frac_unit = supercell.positions @ np.linalg.inv(cell)  # in unit-cell coordinates
        self.R = np.round(sc_frac_unit - unit_frac[self.bead]).astype(int)
        # supercell vectors (rows) in unit-cell coordinates
        self.S = np.round(np.asarray(supercell.cell) @ np.linalg.inv(cell)).astype(int)
        self._span = int(np.abs(self.S).sum()) + 1
        keys = self._key(self.unit_index, self.R)
        self._order = np.argsort(keys)
        self._sorted = keys[self._order]

    def _reduce(self, T: np.ndarray) -> np.ndarray:
        """Integer translations (E, 3) modulo the supercell lattice ``S Z^3``."""
        f = T @ np.linalg.inv(self.S)
        f = f - np.floor(f + 1e-9)
        return np.round(f @ self.S).astype(int)

    def _key(self, u: np.ndarray, T: np.ndarray) -> np.ndarray:
        T = self._reduce(T) + self._span
        base = 2 * self._span + 1
        return ((u * base + T[:, 0]) * base + T[:, 1]) * base + T[:, 2]

    def __call__(self, u: np.ndarray, T: np.ndarray) -> np.ndarray:
        k = self._key(u, T)
        pos = np.searchsorted(self._sorted, k)
        n = len(self._sorted)
        if np.any(pos >= n) or np.any(self._sorted[np.minimum(pos, n - 1)] != k):
            raise GranphonError("internal error: a contact image is missing from the supercell")
        return self._order[pos]


def _scatter(
    fc: np.ndarray,
    H: np.ndarray,
    rows: tuple[np.ndarray, np.ndarray],
    cols: tuple[np.ndarray, np.ndarray],
) -> None:
    """Add the 6x6 blocks ``H`` (E, 6, 6) to ``fc`` (.., .., 3, 3): the (a, b) 3x3 part
    of block e (a, b = 0 for translations, 1 for rotations) goes to
    ``fc[rows[a][e], cols[b][e]]``."""
    for a in (0, 1):
        for b in (0, 1):
            np.add.at(fc, (rows[a], cols[b]), H[:, 3 * a : 3 * a + 3, 3 * b : 3 * b + 3])


def supercell_force_constants(
    crystal: GranularCrystal, supercell: Supercell, compact: bool = True
) -> np.ndarray:
    """Force constants of a phonopy supercell, from the crystal's contact blocks.

    Parameters
    ----------
    crystal : GranularCrystal
    supercell : phonopy Supercell
        ``ph.supercell`` of a phonopy object built from :func:`pseudo_atoms` with the
        crystal's cell as primitive cell (translation pseudo-atoms have even unit-cell
        index, rotations odd).
    compact : bool
        phonopy's compact form ``(2 n, 2 N_s, 3, 3)`` (rows: the pseudo-atoms of the
        primitive cell), or the full ``(2 N_s, 2 N_s, 3, 3)``.

    Returns
    -------
    ndarray
        ``fc[s, t, a, b]`` = d^2 E / d q_s^a d q_t^b in SI (N/m, N, N m/rad); the force
        on pseudo-atom ``s`` is ``-sum_t fc[s, t] q_t``.
    """
    index = _ImageIndex(crystal, supercell)
    u2s = np.asarray(supercell.u2s_map)
    Ns = len(supercell)
    if compact:  # rows: the primitive (= unit) cell's own pseudo-atoms
        trans = u2s[0::2]
        row = np.full(Ns, -1)
        row[u2s] = np.arange(len(u2s))
        fc = np.zeros((len(u2s), Ns, 3, 3))
    else:  # every translation pseudo-atom of the supercell
        trans = np.flatnonzero(index.unit_index % 2 == 0)
        row = np.arange(Ns)
        fc = np.zeros((Ns, Ns, 3, 3))
    b_img, R_img = index.bead[trans], index.R[trans]
    # on-site blocks
    rot = index(2 * b_img + 1, R_img)
    _scatter(fc, crystal.onsite[b_img], (row[trans], row[rot]), (trans, rot))
    # contact blocks: every image of bead i_e couples to the image of j_e at R + shift_e
    c = crystal.contacts
    images = np.argsort(b_img, kind="stable").reshape(crystal.n_beads, -1)  # (bead, image)
    img_of_contact = images[c.i].ravel()
    edge = np.repeat(np.arange(len(c.i)), images.shape[1])
    Ri = R_img[img_of_contact]
    Rj = Ri + c.shift[edge]
    j = c.j[edge]
    rows = (row[trans[img_of_contact]], row[index(2 * b_img[img_of_contact] + 1, Ri)])
    cols = (index(2 * j, Rj), index(2 * j + 1, Rj))
    _scatter(fc, crystal.offsite[edge], rows, cols)
    return fc
