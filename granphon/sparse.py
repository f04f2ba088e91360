"""The dynamical matrix of a large (super)cell as a sparse matrix, and its lowest modes.

For a supercell of 10^4-10^5 beads the dense ``D(k)`` of
:class:`granphon.dynamics.DynamicalMatrix` (``(6n)^2`` entries) does not fit in memory;
it has only ``1 + z`` non-zero 6x6 blocks per block row (``z`` contacts per bead).
:func:`sparse_dynamical_matrix` builds it as a ``scipy.sparse`` matrix (assembled as
BSR with 6x6 blocks, returned as CSR by default), vectorised over contacts, from the
crystal's force-constant blocks (``onsite``, ``offsite``, ``contacts``) with exactly the
mass scaling and phase convention of :meth:`DynamicalMatrix.matrix`
(:mod:`granphon.dynamics`):

    D_ab(k) = (M_a M_b)^(-1/2) [ delta_ab H_onsite(a) + sum_{e: a -> b} H_ij(e) exp(i k.b_e) ]

in (rad/s)^2 (paper, eqs. ``eqmottrans``, ``eqmotrot``).  At ``k = 0`` (the Gamma
point of the supercell, the matrix the disorder tools use) it is real symmetric, else
complex Hermitian.

:func:`lowest_modes` finds the lowest frequencies by shift-invert Lanczos
(``scipy.sparse.linalg.eigsh`` with a shift ``sigma`` just below zero, so that the
factorised ``D - sigma`` is positive definite even with the three zero-frequency rigid
translations at ``k = 0``, which it can drop).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from .dynamics import as_kpoints
from .errors import GranphonError, check_int

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = ["sparse_dynamical_matrix", "lowest_modes", "spectral_bounds"]


def _scaled_blocks(crystal: GranularCrystal) -> tuple[np.ndarray, np.ndarray]:
    """Mass-scaled on-site (n, 6, 6) and contact (E, 6, 6) blocks, (rad/s)^2."""
    c = crystal.contacts
    s = 1.0 / np.sqrt(crystal.mass_vector.reshape(crystal.n_beads, 6))
    onsite = crystal.onsite * s[:, :, None] * s[:, None, :]
    offsite = crystal.offsite * s[c.i][:, :, None] * s[c.j][:, None, :]
    return onsite, offsite


def sparse_dynamical_matrix(
    crystal: GranularCrystal, k: ArrayLike | None = None, format: str = "csr"
) -> sp.sparray:
    """The mass-scaled dynamical matrix ``D(k)`` of a crystal as a block-sparse matrix.

    Equal (to round-off) to the dense :meth:`GranularCrystal.dynamical_matrix` at the
    same ``k`` (module docstring), built without it: memory grows linearly with the
    number of beads (``36 (n + E)`` numbers, ``E`` directed contacts).

    Parameters
    ----------
    crystal : GranularCrystal
        Any crystal (a supercell of 10^5 beads is fine).
    k : array_like, shape (3,), optional
        One Cartesian wave vector in rad/m; default 0 (Gamma).
    format : {"csr", "bsr"}
        ``"csr"`` (default; its products with blocks of vectors are 2-3 times faster than
        BSR's in scipy) or ``"bsr"`` (6x6 blocks, less index memory).

    Returns
    -------
    scipy.sparse.csr_array or bsr_array, shape (6n, 6n)
        In (rad/s)^2; real symmetric (float) at ``k = 0``, complex
        Hermitian otherwise.  DOF order ``(u_x, u_y, u_z, w_x, w_y, w_z)`` per bead.

    Raises
    ------
    GranphonError
        ``k`` not a single finite 3-vector, or out of the periodic directions.
    """
    if format not in ("csr", "bsr"):
        raise GranphonError(f"unknown sparse format {format!r}: use 'csr' or 'bsr'")
    n = crystal.n_beads
    onsite, offsite = _scaled_blocks(crystal)
    c = crystal.contacts
    if k is not None:
        k = crystal.check_wave_vectors(as_kpoints(k))
        if k.shape != (3,):
            raise GranphonError(
                f"k must be one wave vector of shape (3,) (rad/m), got shape {k.shape}; build "
                "one sparse matrix per k"
            )
    if k is not None and np.any(k != 0):
        offsite = offsite * np.exp(1j * (c.vector @ k))[:, None, None]
        onsite = onsite.astype(complex)
    rows = np.concatenate([np.arange(n), c.i])
    cols = np.concatenate([np.arange(n), c.j])
    blocks = np.concatenate([onsite, offsite])
    # sort the blocks by (row, column) and add those at the same place (a bead that
    # touches another through several images, or its own image)
    key = rows.astype(np.int64) * n + cols
    order = np.argsort(key, kind="stable")
    key, blocks = key[order], blocks[order]
    first = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    if len(first) < len(key):
        blocks = np.add.reduceat(blocks, first, axis=0)
    key = key[first]
    indptr = np.searchsorted(key // n, np.arange(n + 1)).astype(np.int64)
    indices = (key % n).astype(np.int64)
    out = sp.bsr_array((blocks, indices, indptr), shape=(6 * n, 6 * n))
    return out.tocsr() if format == "csr" else out


def spectral_bounds(matrix: sp.sparray) -> tuple[float, float]:
    """Gershgorin bounds ``(lower, upper)`` of the eigenvalues of a Hermitian sparse
    matrix, in its units ((rad/s)^2 for a dynamical matrix): every eigenvalue lies in
    ``[min_i (A_ii - R_i), max_i (A_ii + R_i)]`` with ``R_i`` the off-diagonal absolute
    row sum."""
    m = sp.csr_array(matrix)
    diag = np.real(m.diagonal())
    radius = np.asarray(abs(m).sum(axis=1)).ravel() - np.abs(diag)
    return float(np.min(diag - radius)), float(np.max(diag + radius))


def lowest_modes(
    crystal: GranularCrystal,
    n_modes: int = 6,
    k: ArrayLike | None = None,
    *,
    translations: bool = True,
    tol: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """The lowest ``n_modes`` frequencies and modes of a (large) crystal by shift-invert.

    ``scipy.sparse.linalg.eigsh`` on :func:`sparse_dynamical_matrix` with shift
    ``sigma = -1e-9 lambda_max`` (``lambda_max`` the Gershgorin bound): just below the
    spectrum, so the factorisation of ``D - sigma`` never meets the singular rigid
    translations.

    Parameters
    ----------
    crystal : GranularCrystal
        The crystal.
    n_modes : int
        Number of modes wanted.
    k : array_like, shape (3,), optional
        Wave vector, rad/m (default Gamma).
    translations : bool
        At ``k = 0`` of a 3D-periodic crystal: keep (default) or drop the three
        zero-frequency rigid translations (``False``: the ``n_modes`` lowest above them).
    tol : float
        Relative accuracy of ``eigsh`` (0: machine precision).

    Returns
    -------
    omega : ndarray (n_modes,)
        Angular frequencies, rad/s, ascending (round-off negatives of ``omega^2``
        clipped to 0).
    vectors : ndarray (6n, n_modes)
        Mass-weighted unit eigenvectors as columns (as
        :meth:`DynamicalMatrix.eigh`; physical amplitudes ``vectors /
        sqrt(mass_vector)``).

    Raises
    ------
    GranphonError
        ``n_modes`` not a positive integer below ``6n - 3``; an unstable crystal
        (an eigenvalue clearly below 0).
    """
    from scipy.sparse.linalg import eigsh

    n_modes = check_int("n_modes", n_modes, minimum=1)
    D = sparse_dynamical_matrix(crystal, k).tocsc()
    at_gamma = k is None or not np.any(np.asarray(k, float))
    drop = 3 if (at_gamma and not translations and crystal.dimension == 3) else 0
    want = n_modes + drop
    if want >= D.shape[0] - 1:
        raise GranphonError(
            f"n_modes = {n_modes} is too many for a matrix of size {D.shape[0]}: shift-invert "
            "finds a few of the lowest modes; use crystal.omega (dense) for all of them"
        )
    top = spectral_bounds(D)[1]
    # a fixed start vector (reproducible) and a wide Krylov space: a k that cuts a
    # degenerate multiplet (cubic supercells) can stall ARPACK's default iteration
    v0 = np.random.default_rng(0).normal(size=D.shape[0])
    ncv = min(D.shape[0] - 1, max(2 * want + 1, 64))
    w2, vec = eigsh(D, k=want, sigma=-1e-9 * top, which="LM", tol=tol, v0=v0, ncv=ncv)
    order = np.argsort(w2)
    w2, vec = w2[order][drop:], vec[:, order][:, drop:]
    if np.any(w2 < -1e-8 * top):
        raise GranphonError(
            f"unstable crystal: omega^2 = {w2.min():.4g} (rad/s)^2 < 0; every bead must be held "
            "by enough contacts and no stiffness may be negative"
        )
    return np.sqrt(np.clip(w2, 0.0, None)), vec
