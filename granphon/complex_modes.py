"""Complex frequencies of a damped crystal: the quadratic eigenproblem at real k.

With dashpots (:mod:`granphon.damping`) a plane wave ``Q exp(i (k.x - omega t))``
solves ``(-omega^2 - i omega C(k) + D(k)) Q = 0`` (mass-scaled ``D`` in (rad/s)^2
and ``C`` in rad/s, :class:`~granphon.dynamics.DynamicalMatrix`).  Its 12n roots are
the eigenvalues ``lambda = -i omega`` of the companion matrix

    A = [[0, 1], [-D, -C]]   acting on (Q, Q'),   Q' = -i omega Q,

solved here for all k at once by a batched :func:`numpy.linalg.eig` (in units of the
frequency scale ``s = sqrt(max diag D)`` for balance; real matrices where the crystal
has the real form of :attr:`~granphon.dynamics.DynamicalMatrix.real_form`).

The roots come as pairs ``omega`` and ``-conj(omega)`` (``D``, ``C`` Hermitian): an
underdamped mode is reported once, by its root with ``Re omega > 0``; its partner,
the same wave running backwards in time's phase, is ``-conj(omega)`` with the conjugate
eigenvector.  An overdamped mode has two purely imaginary roots ``-i gamma_slow`` and
``-i gamma_fast``, which do not pair with each other; of all the purely imaginary roots
at a k (their number is even, 2p) the p slowest-decaying are reported, so that every k
has 6n roots; a zero root (a rigid motion or mechanism) is reported once per zero
eigenvalue of ``D(k)``.  Roots whose real part is below :data:`ROOT_TOLERANCE` of ``s``
count as purely imaginary, decay rates below :data:`DECAY_TOLERANCE` of ``s`` as zero.
Decay rate ``-Im omega`` (1/s), quality factor ``Q = Re omega / (2 decay)`` (infinite
without loss, 0 when overdamped).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .character import classify, mode_directions
from .dynamics import _as_direction, as_kpoints
from .errors import GranphonError

if TYPE_CHECKING:
    from .bands import BandStructure
    from .crystal import GranularCrystal

__all__ = ["ComplexModes", "complex_modes", "band_complex_omega", "ROOT_TOLERANCE"]

#: Roots with ``|Re omega|`` (and growth ``Im omega > 0``) below this fraction of the
#: frequency scale ``sqrt(max diag D)`` are round-off: set to zero (a double root at
#: zero, the rigid motions, splits by ~ sqrt(machine epsilon)).
ROOT_TOLERANCE = 1e-7

#: Decay rates below this fraction of the frequency scale are round-off (quality
#: factors above ~1e11): set to zero.
DECAY_TOLERANCE = 1e-12

_CHUNK_BYTES = 64 * 2**20


@dataclass(frozen=True)
class ComplexModes:
    """Damped normal modes at a batch of wave vectors (k of shape (..., 3)).

    Attributes
    ----------
    k : ndarray (..., 3)
        Wave vectors, rad/m.
    omega : complex ndarray (..., 6n)
        Complex angular frequencies, rad/s, sorted by real part (module docstring:
        ``Re omega >= 0``, one root per mode); ``exp(-i omega t)`` decays, ``Im omega <= 0``.
    eigenvectors : complex ndarray (..., 6n, 6n)
        Mass-weighted displacement part ``Q`` of each root (columns, unit norm), DOF order
        ``(u_x, u_y, u_z, w_x, w_y, w_z)`` per bead, in the gauge of ``crystal.modes``.
    translational, longitudinal, axial, labels : ndarray (..., 6n)
        Mode character of the eigenvectors, as :class:`granphon.dynamics.Modes`.
    overdamped : bool ndarray (..., 6n)
        Purely imaginary, decaying roots (no oscillation).
    """

    k: np.ndarray
    omega: np.ndarray
    eigenvectors: np.ndarray
    translational: np.ndarray
    longitudinal: np.ndarray
    axial: np.ndarray
    labels: np.ndarray
    overdamped: np.ndarray

    @property
    def frequency(self) -> np.ndarray:
        """``Re omega`` in rad/s."""
        return self.omega.real

    @property
    def decay_rate(self) -> np.ndarray:
        """``-Im omega`` in 1/s: amplitudes decay as ``exp(-decay t)``."""
        return -self.omega.imag

    @property
    def quality_factor(self) -> np.ndarray:
        """``Q = Re omega / (2 decay)`` (dimensionless; inf when lossless, 0 overdamped)."""
        decay = self.decay_rate
        with np.errstate(divide="ignore", invalid="ignore"):
            q = self.frequency / (2.0 * decay)
        return np.where(decay > 0, q, np.inf)

    def __repr__(self) -> str:
        w = self.omega
        return (
            f"ComplexModes(k {tuple(np.shape(self.k))} rad/m, {w.shape[-1]} roots, "
            f"max decay {self.decay_rate.max(initial=0):.4g} 1/s, "
            f"{int(self.overdamped.sum())} overdamped)"
        )


def complex_modes(
    crystal: GranularCrystal, k: ArrayLike, direction: ArrayLike | None = None
) -> ComplexModes:
    """Roots of ``(-omega^2 - i omega C(k) + D(k)) Q = 0`` with their modes.

    Parameters
    ----------
    crystal : GranularCrystal
        Any crystal; without dashpots the roots are the real ``crystal.omega(k)``.
    k : array_like, shape (..., 3)
        Cartesian wave vectors, rad/m.
    direction : array_like, shape (3,) or (..., 3), optional
        Direction for the mode character where ``k = 0`` (as ``crystal.modes``).

    Returns
    -------
    ComplexModes

    Raises
    ------
    GranphonError
        Bad wave vectors, or a growing root (an unstable packing).
    """
    dyn = crystal.dynamics
    k = dyn.check_wave_vectors(as_kpoints(k))
    d = None if direction is None else _as_direction(direction)
    flat = k.reshape(-1, 3)
    nb = dyn.size
    omega = np.empty((len(flat), nb), complex)
    vec = np.empty((len(flat), nb, nb), complex)
    step = max(1, _CHUNK_BYTES // (16 * (2 * nb) ** 2 * 4))
    for start in range(0, len(flat), step):
        sl = slice(start, start + step)
        omega[sl], vec[sl] = _roots(dyn, flat[sl])
    trans, long_, axial, labels = classify(vec, mode_directions(k, d))
    shp = k.shape[:-1]
    overdamped = (omega.real == 0) & (omega.imag < 0)
    return ComplexModes(
        k=k,
        omega=omega.reshape(shp + (nb,)),
        eigenvectors=vec.reshape(shp + (nb, nb)),
        translational=trans.reshape(shp + (nb,)),
        longitudinal=long_.reshape(shp + (nb,)),
        axial=axial.reshape(shp + (nb,)),
        labels=labels.reshape(shp + (nb,)),
        overdamped=overdamped.reshape(shp + (nb,)),
    )


def band_complex_omega(crystal: GranularCrystal, bs: BandStructure) -> np.ndarray:
    """Complex frequencies (rad/s) of the damped crystal along a lossless band structure
    ``bs`` of its springs, in ``bs``'s (connected) band order, shape (n_k, 6n).

    The roots at each k, sorted by real part, are matched by rank to the lossless bands
    sorted by frequency: right wherever the damping does not reorder the branches (its
    frequency shifts stay below the band spacings), as for the quality factors of
    lightly damped crystals.
    """
    omega = complex_modes(crystal, bs.kpts).omega
    rank = np.argsort(np.argsort(bs.omega, axis=1, kind="stable"), axis=1)
    return np.take_along_axis(omega, rank, axis=1)


def companion(D: np.ndarray, C: np.ndarray, scale: float) -> np.ndarray:
    """Companion matrices ``[[0, 1], [-D/s^2, -C/s]]`` (dimensionless) of mass-scaled
    ``D`` ((rad/s)^2) and ``C`` (rad/s), (N, 6n, 6n) each, with ``s = scale`` (rad/s):
    their eigenvalues are ``-i omega / s`` (module docstring)."""
    N, nb = D.shape[0], D.shape[-1]
    A = np.zeros((N, 2 * nb, 2 * nb), np.result_type(D, C))
    A[:, :nb, nb:] = np.eye(nb)
    A[:, nb:, :nb] = D * (-1.0 / scale**2)
    A[:, nb:, nb:] = C * (-1.0 / scale)
    return A


def _selection_key(D: np.ndarray, re: np.ndarray, im: np.ndarray, tol: float) -> np.ndarray:
    """Sort key (N, 12n) whose first 6n entries are the reported roots (module
    docstring): ``Re omega > 0`` first, then zero roots up to the nullity of ``D`` (a
    rigid or mechanism motion has a double root at zero if undamped, a simple one if
    damped), then the other purely imaginary roots slowest first; ``Re omega < 0`` and
    the excess zeros last."""
    zero = (re == 0) & (im == 0)
    nullity = np.zeros(len(D), int)
    rows = np.flatnonzero(zero.any(axis=1))
    if len(rows):
        nullity[rows] = (np.linalg.eigvalsh(D[rows]) <= tol**2).sum(axis=1)
    excess = zero & (np.cumsum(zero, axis=1) > nullity[:, None])
    key = np.where(re > 0, -2.0, np.where(zero, -1.0, -im))
    return np.where((re < 0) | excess, np.inf, key)


def _roots(dyn, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The 6n reported roots (rad/s) and unit mass-weighted eigenvectors at k (N, 3)."""
    nb = dyn.size
    real = dyn.real_form
    scale = np.sqrt(dyn.scale)
    D, C = dyn.matrix(k, form="solver"), dyn.damping_matrix(k, form="solver")
    lam, Z = np.linalg.eig(companion(D, C, scale))
    omega = 1j * lam * scale
    tol = ROOT_TOLERANCE * scale
    omega[np.abs(omega) <= tol] = 0.0
    re = np.where(np.abs(omega.real) <= tol, 0.0, omega.real)
    im = np.where(np.abs(omega.imag) <= DECAY_TOLERANCE * scale, 0.0, omega.imag)
    if np.any(im > tol):
        n, b = np.argwhere(im > tol)[0]
        raise GranphonError(
            f"unstable packing: a root omega = {omega[n, b]:.4g} rad/s grows at k = {k[n]} "
            "rad/m; check that the stiffnesses and dashpots are not negative"
        )
    im = np.minimum(im, 0.0) if np.any(C) else np.zeros_like(im)
    first = np.argsort(_selection_key(D, re, im, tol), axis=-1, kind="stable")[:, :nb]
    re, im = (np.take_along_axis(v, first, -1) for v in (re, im))
    order = np.lexsort((-im, re), axis=-1)
    pick = np.take_along_axis(first, order, -1)
    omega = np.take_along_axis(re, order, -1) + 1j * np.take_along_axis(im, order, -1)
    Q = np.take_along_axis(Z[:, :nb, :], pick[:, None, :], -1)
    Q /= np.linalg.norm(Q, axis=1, keepdims=True)
    if real:
        Q = dyn._V @ Q  # back to the gauge of D(k)
    return omega, Q
