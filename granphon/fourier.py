"""Bloch sums of real-space blocks: the k-assembly shared by ``D(k)`` and ``C(k)``.

A set of real-space 6x6 blocks of a crystal -- one on-site block per bead and one
block per directed contact, as :attr:`~granphon.GranularCrystal.onsite` and
:attr:`~granphon.GranularCrystal.offsite` (force constants) or
:attr:`~granphon.GranularCrystal.damping_onsite` and
:attr:`~granphon.GranularCrystal.damping_offsite` (dashpots) -- becomes the
mass-scaled Hermitian matrix

    X_ab(k) = (M_a M_b)^(-1/2) [ delta_ab sum_{e from a} X_ii(e)
                                 + sum_{e: a -> b} X_ij(e) exp(i k.b_e) ]

(``b_e`` the branch vector of contact ``e``; phonopy's phase convention; module
:mod:`granphon.dynamics`).  :class:`BlochSum` computes it for N wave vectors as two
real products, ``cos(k.b) @ Re`` and ``sin(k.b) @ Im``, of (N, U) phases with
(U, (6n)^2) block matrices (U undirected contacts), and its k-derivatives with the
derivatives of the phases.  Force constants give ``D(k)`` in (rad/s)^2, dashpots the
damping matrix ``C(k)`` in rad/s.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = ["BlochSum"]

#: Largest dense block matrix (entries U (6n)^2) before a sparse one is used.
DENSE_ENTRIES = 4_000_000


class BlochSum:
    """Mass-scaled Bloch sum of a crystal's real-space blocks (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        Its contact list and masses are read.
    onsite : ndarray (n, 6, 6)
        On-site blocks (e.g. N/m, N, N m/rad for force constants; N s/m ... for
        dashpots).
    offsite : ndarray (E, 6, 6)
        Block of each directed contact ``i -> j`` (same units).

    Attributes
    ----------
    onsite : ndarray (n, 6, 6)
        The mass-scaled on-site blocks (units over kg).
    real, imag : ndarray or scipy.sparse array, (U, (6n)^2)
        The flattened matrices multiplying ``cos(k.b)`` and ``sin(k.b)``.
    onsite_flat : ndarray ((6n)^2,)
        The flattened on-site matrix.
    vectors : ndarray (U, 3)
        Branch vectors (m) of the U undirected contacts.
    dense : bool
        Whether ``real`` and ``imag`` are dense arrays.
    """

    def __init__(self, crystal: GranularCrystal, onsite: np.ndarray, offsite: np.ndarray) -> None:
        c = crystal.contacts
        n = crystal.n_beads
        s = 1.0 / np.sqrt(crystal.mass_vector.reshape(n, 6))
        self.n_beads = n
        self.onsite = onsite * s[:, :, None] * s[:, None, :]
        blocks = offsite * s[c.i][:, :, None] * s[c.j][:, None, :]
        # each contact once ("forward" half of the directed list): the block at (i, j) is
        # exp(i k.b) H and at (j, i) its Hermitian conjugate, so with exp(i k.b) = cos + i sin
        #   Re X += cos (H at (i, j), H^T at (j, i)),  Im X += sin (H at (i, j), -H^T at (j, i))
        fwd = np.flatnonzero(np.arange(len(c.i)) < c.reverse)
        i, j, H = c.i[fwd], c.j[fwd], blocks[fwd]
        U, size = len(fwd), 6 * n
        a, b = np.divmod(np.arange(36), 6)

        def dest(row_bead, col_bead):  # flat positions in the (6n, 6n) matrix, (len, 36)
            return (6 * row_bead[:, None] + a) * size + 6 * col_bead[:, None] + b

        self.onsite_flat = np.zeros(size * size)
        self.onsite_flat[dest(np.arange(n), np.arange(n)).ravel()] = self.onsite.reshape(-1)
        rows = np.repeat(np.arange(U), 36)
        r = np.concatenate([rows, rows])
        cols = np.concatenate([dest(i, j).ravel(), dest(j, i).ravel()])
        Ht = H.transpose(0, 2, 1).reshape(-1)
        self.dense = U * size * size <= DENSE_ENTRIES
        mats = []
        for sign in (1.0, -1.0):
            data = np.concatenate([H.reshape(-1), sign * Ht])
            if self.dense:
                m = np.zeros((U, size * size))
                np.add.at(m, (r, cols), data)
            else:
                import scipy.sparse as sp

                m = sp.csr_array((data, (r, cols)), shape=(U, size * size))
            mats.append(m)
        self.real, self.imag = mats
        self.vectors = c.vector[fwd]

    @property
    def size(self) -> int:
        """Matrix dimension ``6 n``."""
        return 6 * self.n_beads

    def weights(self, k: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
        """Weights of the cos and sin block matrices in the ``order``-th k-derivative:
        ``d^n/dk^n`` of ``cos(k.b)``, ``sin(k.b)`` (``b`` branch vectors, m), for k
        (N, 3) rad/m -> two (N * 3**order, U) arrays (rows: k, then Cartesian components)."""
        b = self.vectors
        # k . b written out: BLAS is slow for these skinny products
        theta = k[:, 0:1] * b[:, 0] + k[:, 1:2] * b[:, 1] + k[:, 2:3] * b[:, 2]
        cos, sin = np.cos(theta), np.sin(theta)
        cos, sin = ((cos, sin), (-sin, cos), (-cos, -sin))[order]
        if order == 0:
            return cos, sin
        moment = b.T if order == 1 else (b.T[:, None, :] * b.T[None, :, :]).reshape(9, -1)
        U = len(b)
        return (cos[:, None] * moment).reshape(-1, U), (sin[:, None] * moment).reshape(-1, U)

    @staticmethod
    def times(weights: np.ndarray, blocks: object) -> np.ndarray:
        """``weights @ blocks``: (R, U) with a dense or sparse (U, size^2) -> (R, size^2)."""
        if isinstance(blocks, np.ndarray):
            return weights @ blocks
        return np.asarray((blocks.T @ weights.T).T)

    def build(self, k: np.ndarray, order: int = 0) -> np.ndarray:
        """The ``order``-th k-derivative of the Hermitian matrix for k (N, 3) rad/m ->
        complex (N, 3 (order times), 6n, 6n) (units of the blocks over kg, times
        m^order)."""
        cos, sin = self.weights(k, order)
        re = self.times(cos, self.real)
        if order == 0:
            re += self.onsite_flat
        out = np.empty(re.shape, complex)
        out.real = re
        out.imag = self.times(sin, self.imag)
        return out.reshape((len(k),) + (3,) * order + (self.size, self.size))
