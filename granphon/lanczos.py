"""Block Lanczos recursions for the spectral measure of many probes at once.

For a real symmetric matrix ``D`` ((rad/s)^2, e.g. the Gamma-point matrix of a supercell,
:func:`granphon.sparse.sparse_dynamical_matrix`) and a unit probe ``|p>``, ``m`` Lanczos
steps give the tridiagonal ``T_m`` (diagonal ``alpha``, off-diagonal ``beta``) whose
continued fraction

    <p|(z - D)^-1|p> ~ 1 / (z - alpha_0 - beta_1^2 / (z - alpha_1 - beta_2^2 / ...))

is, by Gauss quadrature, ``sum_j w_j / (z - theta_j)`` with the Ritz values ``theta_j``
(eigenvalues of ``T_m``) and weights ``w_j`` (squared first components of its
eigenvectors, summing to ``<p|p> = 1``): the spectral measure ``sum_n |<n|p>|^2
delta(lambda - lambda_n)`` with its first ``2 m`` moments exact.  Cost: ``m`` sparse
products, linear in the number of beads.

All probes advance together, in blocks (one thread per core, each advancing its own
blocks): one product ``D @ V`` with ``V`` the (dim, P) block of current Lanczos vectors
per step (complex probes: their real and imaginary parts as
columns of one real block, since ``D`` is real).  A probe whose Krylov space is
exhausted (e.g. an exact eigenvector) stops (``beta`` below ``1e-10 |D p|``): its later
vectors are zero and carry no weight.  No re-orthogonalisation: the lost orthogonality
of long runs only duplicates converged Ritz values (ghosts), which share their weight,
so the measure stays right.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from .errors import GranphonError, check_int

__all__ = ["LanczosMeasure", "lanczos_measure", "BLOCK"]

#: Probes per sparse product in :func:`lanczos_measure`.
BLOCK = 8


@dataclass
class LanczosMeasure:
    """Gauss-quadrature spectral measures of a batch of probes (shapes for P probes).

    Attributes
    ----------
    eigenvalues : ndarray (P, m)
        Ritz values ``theta_j``, (rad/s)^2, ascending.
    weights : ndarray (P, m)
        Their weights ``w_j``, each row summing to 1.
    alpha, beta : ndarray (P, m), (P, m - 1)
        The Lanczos coefficients (the continued fraction), (rad/s)^2.
    """

    eigenvalues: np.ndarray
    weights: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray

    @property
    def omega(self) -> np.ndarray:
        """Ritz frequencies ``sqrt(theta_j)`` in rad/s (round-off negatives clipped)."""
        return np.sqrt(np.clip(self.eigenvalues, 0.0, None))


def _apply(matrix, block: np.ndarray) -> np.ndarray:
    """``matrix @ block`` for a real matrix and a complex (dim, P) block."""
    if np.iscomplexobj(block):
        flat = np.ascontiguousarray(block).view(float)  # (dim, 2P): re, im interleaved
        return np.ascontiguousarray(matrix @ flat).view(complex)
    return matrix @ block


def lanczos_measure(
    matrix: object,
    probes: np.ndarray,
    steps: int,
    progress: bool = False,
    block: int = BLOCK,
    workers: int | None = None,
) -> LanczosMeasure:
    """``steps`` Lanczos steps for every probe column, advanced together in blocks of
    ``block`` probes (module docstring).

    Parameters
    ----------
    matrix : scipy.sparse matrix or ndarray, shape (dim, dim)
        Real symmetric, (rad/s)^2.
    probes : ndarray (dim, P), real or complex
        Probe columns (normalised here).
    steps : int
        Number of Lanczos steps ``m`` (Ritz values per probe).
    progress : bool
        Show a tqdm bar over the steps.
    block : int
        Probes per sparse product (memory: three (dim, block) arrays; 8 complex probes,
        16 real columns, is where a CSR product is fastest per column).
    workers : int, optional
        Blocks advanced in parallel threads (default: the cores this process may use);
        each block's recursion is independent, so the result does not depend on it.

    Returns
    -------
    LanczosMeasure
    """
    steps = check_int("steps", steps, minimum=1)
    block = check_int("block", block, minimum=1)
    probes = np.asarray(probes)
    if probes.ndim != 2:
        raise GranphonError("probes must be a (dim, P) block of finite, non-zero columns")
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=steps * probes.shape[1], desc="Lanczos", unit="probe-step")
    starts = range(0, probes.shape[1], block)
    workers = _cores() if workers is None else check_int("workers", workers, minimum=1)
    workers = min(len(starts), workers)
    try:
        with ThreadPoolExecutor(workers) as pool:  # the sparse products release the GIL
            done = list(
                pool.map(
                    lambda start: _recursion(matrix, probes[:, start : start + block], steps, bar),
                    starts,
                )
            )
    finally:
        if bar is not None:
            bar.close()
    alpha = np.concatenate([a for a, _ in done])
    beta = np.concatenate([b for _, b in done])
    return _gauss_quadrature(alpha, beta[:, :-1])


def _cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _recursion(matrix, probes: np.ndarray, steps: int, bar) -> tuple[np.ndarray, np.ndarray]:
    """The Lanczos coefficients (P, steps) of one block of probes."""
    V = np.array(probes, dtype=complex if np.iscomplexobj(probes) else float)
    norm = np.linalg.norm(V, axis=0)
    if np.any(norm == 0) or not np.all(np.isfinite(norm)):
        raise GranphonError("probes must be a (dim, P) block of finite, non-zero columns")
    V /= norm
    P = V.shape[1]
    alpha, beta = np.zeros((P, steps)), np.zeros((P, steps))
    previous = np.zeros_like(V)
    scale = np.zeros(P)  # |D p| of the first step: the size of the spectrum each probe sees
    live = np.ones(P, bool)
    for n in range(steps):
        W = _apply(matrix, V)
        if n == 0:
            scale = np.linalg.norm(W, axis=0)
        alpha[:, n] = np.real(np.einsum("ij,ij->j", V.conj(), W)) * live
        W -= V * alpha[:, n] + previous * (beta[:, n - 1] if n else 0.0)
        b = np.linalg.norm(W, axis=0)
        live &= b > 1e-10 * scale
        beta[:, n] = np.where(live, b, 0.0)
        previous, V = V, W / np.where(live, b, 1.0) * live
        if bar is not None:
            bar.update(P)
    return alpha, beta


def _gauss_quadrature(alpha: np.ndarray, beta: np.ndarray) -> LanczosMeasure:
    """Ritz values and weights of the tridiagonals (P of them) at once."""
    P, m = alpha.shape
    T = np.zeros((P, m, m))
    idx = np.arange(m)
    T[:, idx, idx] = alpha
    T[:, idx[:-1], idx[1:]] = beta
    T[:, idx[1:], idx[:-1]] = beta
    theta, U = np.linalg.eigh(T)
    return LanczosMeasure(theta, U[:, 0, :] ** 2, alpha, beta)
