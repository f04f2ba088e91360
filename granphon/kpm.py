"""Density of states of a large supercell by the stochastic kernel-polynomial method.

For a supercell of 10^5 beads (6 x 10^5 DOF) the DOS cannot come from diagonalisation;
the kernel-polynomial method (Weisse, Wellein, Alvermann and Fehske, Rev. Mod. Phys.
78, 275 (2006)) expands the spectral density of the mass-scaled dynamical matrix ``D``
at Gamma (:func:`granphon.sparse.sparse_dynamical_matrix`) in Chebyshev polynomials of
``X = (D - c) / h``, mapped into ``[-1, 1]`` by the Gershgorin bounds
(:func:`granphon.sparse.spectral_bounds`, ``c`` the centre and ``h`` 1.01 x the
half-width):

    rho(x) = [g_0 mu_0 + 2 sum_{n>=1} g_n mu_n T_n(x)] / (pi sqrt(1 - x^2)),
    mu_n = tr(P T_n(X)),

with the Jackson kernel ``g_n`` and the traces estimated with ``R`` Rademacher
probes (random +-1 on the DOF of the part ``P``: all DOF, the translations or the
rotations), ``mu_n ~ (dim P / R) sum_r <r|T_n(X)|r>``; ``mu_n`` for all ``n <= N`` from
``N/2`` products with ``D`` (the doubling ``T_{2n} = 2 T_n^2 - 1``, ``T_{2n+1} = 2 T_{n+1}
T_n - T_1``).  In angular frequency ``omega = sqrt(lambda)`` the DOS is
``g(omega) = rho(x) 2 omega / h`` (per rad/s); it integrates to the number of DOF of the
part (``6 n`` for the total, ``3 n`` for each of the translational and rotational
parts), the normalisation of :mod:`granphon.dos` for a single (super)cell at Gamma.
The statistical error of each moment is the standard error of the mean over probes,
returned with the moments (:attr:`KPMDensity.moment_error`).  The energy resolution is
``~ pi h / N`` in ``lambda``, i.e. ``pi h / (2 N omega)`` in ``omega``: poor at the lowest
frequencies, where :func:`granphon.sparse.lowest_modes` is the tool.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError, check_int
from .sparse import sparse_dynamical_matrix, spectral_bounds

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = ["KPMDensity", "kpm_density_of_states", "chebyshev_moments", "jackson_kernel"]

_PARTS = {"total": slice(0, 6), "translational": slice(0, 3), "rotational": slice(3, 6)}


def jackson_kernel(n_moments: int) -> np.ndarray:
    """The Jackson damping factors ``g_n``, ``n = 0 ... N-1`` (Weisse et al. eq. 71)."""
    N = n_moments + 1
    n = np.arange(n_moments)
    q = np.pi / N
    return ((N - n) * np.cos(q * n) + np.sin(q * n) / np.tan(q)) / N


def chebyshev_moments(apply: Callable, probes: np.ndarray, n_moments: int) -> np.ndarray:
    """``<r|T_n(X)|r>`` for each probe column ``r`` of ``probes`` (dim, R) and
    ``n < n_moments``, shape (n_moments, R), by the doubling recursion (about
    ``n_moments / 2`` products ``apply(V) = X @ V``, ``X`` with spectrum in [-1, 1])."""
    n_moments = check_int("n_moments", n_moments, minimum=2)
    mu = np.zeros((n_moments, probes.shape[1]))
    t0, t1 = probes, apply(probes)
    mu[0] = np.einsum("ij,ij->j", t0, t0)
    mu[1] = np.einsum("ij,ij->j", t1, t0)
    for n in range(1, (n_moments + 1) // 2):
        t2 = 2.0 * apply(t1) - t0  # T_{n+1}
        if 2 * n < n_moments:
            mu[2 * n] = 2.0 * np.einsum("ij,ij->j", t1, t1) - mu[0]
        if 2 * n + 1 < n_moments:
            mu[2 * n + 1] = 2.0 * np.einsum("ij,ij->j", t2, t1) - mu[1]
        t0, t1 = t1, t2
    return mu


@dataclass
class KPMDensity:
    """A stochastic KPM density of states of a supercell (per rad/s per supercell).

    Attributes
    ----------
    omega : ndarray (M,)
        Angular-frequency grid, rad/s.
    dos : ndarray (M,)
        ``g(omega)`` of the part, states per rad/s; ``int g d omega`` = dimension of the
        part (6n, 3n or 3n).
    part : str
        ``"total"``, ``"translational"`` or ``"rotational"``.
    moments, moment_error : ndarray (N,)
        Estimated ``tr(P T_n(X)) / dim P`` and their standard errors.
    center, half_width : float
        The map ``X = (D - center) / half_width``, (rad/s)^2.
    dimension : int
        ``dim P``.
    """

    omega: np.ndarray
    dos: np.ndarray
    part: str
    moments: np.ndarray = field(repr=False)
    moment_error: np.ndarray = field(repr=False)
    center: float
    half_width: float
    dimension: int

    def evaluate(self, omega: ArrayLike) -> np.ndarray:
        """The Jackson-damped series at other frequencies ``omega`` (rad/s), per rad/s."""
        w = np.asarray(omega, float)
        x = (w**2 - self.center) / self.half_width
        inside = np.abs(x) < 1.0
        xc = np.clip(x, -1 + 1e-12, 1 - 1e-12)
        g = jackson_kernel(len(self.moments)) * self.moments
        g[1:] *= 2.0
        series = np.polynomial.chebyshev.chebval(xc, g)
        rho = series / (np.pi * np.sqrt(1.0 - xc**2))
        return np.where(inside, rho * 2.0 * w / self.half_width, 0.0) * self.dimension

    def integrated(self, omega: ArrayLike) -> np.ndarray:
        """Number of states below ``omega`` (rad/s), from the damped series integrated in
        closed form: ``int_{-1}^{x} T_n / (pi sqrt(1 - t^2)) dt`` is ``(pi - acos x) / pi``
        for ``n = 0`` and ``-sin(n acos x) / (n pi)`` for ``n >= 1``."""
        w = np.asarray(omega, float)
        x = np.clip((w**2 - self.center) / self.half_width, -1.0, 1.0)
        theta = np.arccos(x)[..., None]
        n = np.arange(1, len(self.moments))
        g = jackson_kernel(len(self.moments)) * self.moments
        count = g[0] * (np.pi - theta[..., 0]) / np.pi - 2.0 * np.sum(
            g[1:] * np.sin(n * theta) / (n * np.pi), axis=-1
        )
        return count * self.dimension


def kpm_density_of_states(
    crystal: GranularCrystal,
    omega: ArrayLike | None = None,
    *,
    part: str = "total",
    n_moments: int = 256,
    n_probes: int = 16,
    seed: int | None = 0,
    matrix: object | None = None,
) -> KPMDensity:
    """The DOS of a (large) crystal at Gamma by the stochastic KPM (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        A supercell (any size; 10^5 beads take about a minute for 256 moments and
        16 probes on one core).
    omega : array_like, optional
        Frequency grid, rad/s; default 400 points up to the spectral bound.
    part : {"total", "translational", "rotational"}
        Which DOF the trace runs over (the DOS weighted by the kinetic-energy fraction
        in that part, as :class:`granphon.dos.DensityOfStates`).
    n_moments, n_probes : int
        Chebyshev moments ``N`` and Rademacher probes ``R``.
    seed : int or None
        Random seed of the probes.
    matrix : scipy.sparse matrix, optional
        The crystal's :func:`~granphon.sparse.sparse_dynamical_matrix` if already built.

    Returns
    -------
    KPMDensity
    """
    if part not in _PARTS:
        raise GranphonError(f"unknown part {part!r}: use one of {', '.join(_PARTS)}")
    n_probes = check_int("n_probes", n_probes, minimum=1)
    D = sparse_dynamical_matrix(crystal) if matrix is None else matrix
    low, high = spectral_bounds(D)
    low = min(low, 0.0)
    center, half = 0.5 * (high + low), 0.505 * (high - low)

    def apply(v):
        return (D @ v - center * v) / half

    mask = np.zeros((crystal.n_beads, 6), bool)
    mask[:, _PARTS[part]] = True
    mask = mask.ravel()
    rng = np.random.default_rng(seed)
    probes = np.zeros((D.shape[0], n_probes))
    probes[mask] = rng.choice((-1.0, 1.0), size=(int(mask.sum()), n_probes))
    dim = int(mask.sum())
    mu = chebyshev_moments(apply, probes, n_moments) / dim
    error = mu.std(axis=1, ddof=1) / np.sqrt(n_probes) if n_probes > 1 else np.full(len(mu), np.inf)
    if omega is None:
        omega = np.linspace(0.0, np.sqrt(high), 400)
    out = KPMDensity(
        np.asarray(omega, float), np.empty(0), part, mu.mean(axis=1), error, center, half, dim
    )
    out.dos = out.evaluate(out.omega)
    return out
