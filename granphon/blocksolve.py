"""Solvers of the block-tridiagonal system of a finite stack of layers, vectorised over
the frequencies (:class:`granphon.transmission.StackSystem`, blocks of ``s`` degrees of
freedom per layer, normalised and mass-scaled).

* :func:`solve_stack`: block Gaussian elimination (Thomas) from the driven face;
* :func:`solve_rgf`: the recursive Green's function, right-connected Green's functions
  ``g_l = (A_l - Z_1 g_{l+1} Z_{-1})^-1`` from the far face, then the response column;
* :func:`solve_sparse`: scipy.sparse.linalg.spsolve (LU with partial pivoting) of the
  assembled stack, one frequency at a time: the reference, and the fallback of the two
  others where one of their pivot blocks is ill-conditioned (the partial stack they pass
  through resonates at that frequency), see :data:`PIVOT_CONDITION`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .transmission import StackSystem

__all__ = ["PIVOT_CONDITION", "solve_stack", "solve_rgf", "solve_sparse"]


def _apply(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    return np.einsum("wab,wb->wa", A, x)


#: A pivot block whose condition estimate ``max|A| max|A^-1|`` exceeds this (a
#: resonance of the partial stack the elimination passes through) sends its frequency to
#: scipy.sparse's LU with partial pivoting (:func:`solve_sparse`).
PIVOT_CONDITION = 1e7


def _inverse(A: np.ndarray, bad: np.ndarray) -> np.ndarray:
    """Inverses of the blocks ``A`` (n_omega, s, s); ``bad`` (n_omega,) is set where a
    block is singular or ill-conditioned (its inverse is then not used)."""
    try:
        inv = np.linalg.inv(A)
    except np.linalg.LinAlgError:  # an exactly singular block: invert the others
        sv = np.linalg.svd(A, compute_uv=False)
        singular = ~(sv[:, -1] > 1e-14 * sv[:, 0])
        A = np.where(singular[:, None, None], np.eye(A.shape[-1]), A)
        inv = np.linalg.inv(A)
        bad |= singular
    size = np.abs(A).max(axis=(1, 2)) * np.abs(inv).max(axis=(1, 2))
    bad |= ~(size < PIVOT_CONDITION)
    return inv


def solve_sparse(system: StackSystem, which: np.ndarray) -> np.ndarray:
    """The stack at the frequencies ``which`` (indices) by scipy.sparse.linalg.spsolve
    (LU with partial pivoting): ``q~`` (N, len(which), s)."""
    import scipy.sparse.linalg as spla

    N, s = system.n_layers, system.rhs.shape[1]
    out = np.empty((N, len(which), s), complex)
    for col, i in enumerate(which):
        rhs = np.zeros(N * s, complex)
        rhs[:s] = system.rhs[i]
        out[:, col] = spla.spsolve(system.matrix(i), rhs).reshape(N, s)
    return out


def _with_fallback(system: StackSystem, q: np.ndarray, bad: np.ndarray) -> np.ndarray:
    which = np.flatnonzero(bad)
    if len(which):
        q[:, which] = solve_sparse(system, which)
    return q


def solve_stack(system: StackSystem) -> np.ndarray:
    """Block Thomas elimination, vectorised over omega: ``q~`` (N, n_omega, s).  The
    pivots ``A_l - Z_{-1} A'_{l-1}^-1 Z_1`` are inverted once each (blocks of ``s``);
    frequencies with an ill-conditioned pivot (:data:`PIVOT_CONDITION`) are solved by
    :func:`solve_sparse` instead."""
    N, U, L = system.n_layers, system.upper, system.lower
    bad = np.zeros(len(system.rhs), bool)
    inverse = [_inverse(system.diagonal(1), bad)]
    rhs = [system.rhs]
    for n in range(2, N + 1):
        X = L @ inverse[-1]
        inverse.append(_inverse(system.diagonal(n) - X @ U, bad))
        rhs.append(-_apply(X, rhs[-1]))
    q = [_apply(inverse[-1], rhs[-1])]
    for n in range(N - 2, -1, -1):
        q.append(_apply(inverse[n], rhs[n] - _apply(U, q[-1])))
    return _with_fallback(system, np.stack(q[::-1]), bad)


def solve_rgf(system: StackSystem) -> np.ndarray:
    """Recursive Green's function: right-connected ``g_l`` from the far face, then the
    response column ``q_{l+1} = -g_{l+1} Z_{-1} q_l``; ``q~`` (N, n_omega, s).  As in
    :func:`solve_stack`, frequencies with an ill-conditioned block go to
    :func:`solve_sparse`."""
    N, U, L = system.n_layers, system.upper, system.lower
    bad = np.zeros(len(system.rhs), bool)
    g = [None] * (N + 1)
    g[N] = _inverse(system.diagonal(N), bad)
    for n in range(N - 1, 0, -1):
        g[n] = _inverse(system.diagonal(n) - U @ g[n + 1] @ L, bad)
    q = [_apply(g[1], system.rhs)]
    for n in range(2, N + 1):
        q.append(-np.einsum("wab,wbc,wc->wa", g[n], L, q[-1]))
    return _with_fallback(system, np.stack(q), bad)
