"""The effective dispersion of a (disordered) supercell: the spectral function S(k, omega).

A plane-wave probe of wave vector ``k`` and polarisation ``e = (e_u, e_w)`` on the beads
of a supercell is, in the mass-weighted coordinates of the dynamical matrix
(:mod:`granphon.dynamics`),

    p_i = (sqrt(m_i) e_u, sqrt(I_i) e_w) exp(i k.x_i) / norm        (bead i at x_i)

with polarisations ``"L"`` (``e_u = k^``, longitudinal), ``"T"`` (``e_u = t^``, a
transverse direction: ``z^ x k^`` normalised, i.e. y for k along x, or ``x^ x k^`` when k is
near z), ``"R"`` (``e_w = k^``, the paper's rotation about k), ``"RT"`` (``e_w = k^ x t^``,
rotation about the transverse axis coupled to T) or an explicit 3-vector ``e_u`` or
6-vector ``(e_u, e_w)``.  Its spectral function in angular frequency is::

    S(k, omega) = sum_n |<n|p>|^2 [L(omega - omega_n) + L(omega + omega_n)],
    L(x) = (eta / pi) / (x^2 + eta^2),

over the modes ``n`` of the supercell's Gamma-point matrix
(:func:`granphon.sparse.sparse_dynamical_matrix`), i.e. ``S = -(1/pi) Im[2 z
<p|(z^2 - D)^-1|p>]`` at ``z = omega + i eta``: each mode a Lorentzian of half-width
``eta`` (rad/s) in omega, its image at ``-omega_n`` folded back onto ``omega >= 0``, so that
``int_0^inf S d omega = <p|p> = 1`` exactly (the Lorentzian tails beyond a finite grid
hold ``~ 2 eta / (pi omega_max)``; ``kernel="gaussian"`` uses normal distributions of
standard deviation ``eta`` instead, whose integral on a grid that covers the spectrum is
1 to round-off).  The measure ``|<n|p>|^2`` comes from Lanczos Gauss quadrature
(:mod:`granphon.lanczos`; the continued fraction), all probes (``n_k x n_pol``)
advanced together, cost linear in the number of beads.

On an ordered supercell a probe whose ``k`` lies on the supercell's reciprocal lattice
(:func:`lattice_wavevectors`) is a Bloch wave of the primitive crystal, so S has its
peaks exactly on the primitive crystal's bands at that ``k``; disorder broadens them.
:func:`coherent_dispersion` reads the peak, width and weight per ``k``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .coherent import CoherentDispersion, from_measure
from .dynamics import as_kpoints
from .errors import GranphonError, check_int
from .lanczos import LanczosMeasure, lanczos_measure
from .sparse import sparse_dynamical_matrix

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "POLARIZATIONS",
    "SpectralMeasure",
    "coherent_dispersion",
    "lattice_wavevectors",
    "plane_wave_probes",
    "spectral_measure",
    "structure_factor",
]

#: Named probe polarisations (module docstring).
POLARIZATIONS = ("L", "T", "R", "RT")

#: Default number of Lanczos steps per probe.
DEFAULT_STEPS = 200


def lattice_wavevectors(
    crystal: GranularCrystal, direction: ArrayLike, count: int, max_denominator: int = 10_000
) -> np.ndarray:
    """The first ``count`` non-zero wave vectors along ``direction`` that lie on the
    crystal's (supercell's) reciprocal lattice, ``k_m = m g`` with ``g`` the shortest such
    vector, rad/m, shape (count, 3).  On a relaxed (slightly strained) cell ``g`` is the
    reciprocal lattice vector within 1e-3 (relative) of ``direction``.  For the paper's
    FCC supercell of ``Nx`` layer cells along x, ``g = 2 pi sqrt2 / (Nx a)`` along x.

    Raises
    ------
    GranphonError
        No reciprocal lattice vector along ``direction`` (an irrational direction).
    """
    count = check_int("count", count, minimum=1)
    d = as_kpoints(direction, "direction")
    if d.shape != (3,) or not np.any(d):
        raise GranphonError(f"direction must be one non-zero 3-vector, got {direction!r}")
    d = d / np.linalg.norm(d)
    B = crystal.reciprocal_cell  # rows, rad/m (zero rows for free directions)
    c = d @ np.linalg.pinv(B)  # d = c @ B: reciprocal-lattice coordinates of d
    big = np.abs(c).max()
    ratio = c / big
    for q in range(1, max_denominator + 1):
        n = np.round(ratio * q)
        if np.allclose(ratio * q, n, atol=1e-3 * q):  # a (relaxed, strained) cell: ~d
            g = n @ B
            return np.arange(1, count + 1)[:, None] * g
    raise GranphonError(
        f"no reciprocal lattice vector of this cell along {direction!r} (up to "
        f"{max_denominator} cells): choose a lattice direction"
    )


def _check_on_lattice(crystal: GranularCrystal, k: np.ndarray) -> None:
    phase = k @ crystal.cell[crystal.pbc].T / (2 * np.pi)
    off = np.abs(phase - np.round(phase)).max(initial=0.0)
    if off > 1e-6:
        raise GranphonError(
            f"wave vector(s) not on the reciprocal lattice of the supercell (k.a / 2 pi off an "
            f"integer by {off:.3g}): a plane-wave probe must be periodic on the supercell; "
            "use granphon.spectral.lattice_wavevectors(crystal, direction, count)"
        )


def _polarization(name, k_hat: np.ndarray) -> np.ndarray:
    """The 6-vector ``(e_u, e_w)`` of one polarisation at unit wave vector ``k_hat``."""
    if isinstance(name, str):
        if name not in POLARIZATIONS:
            raise GranphonError(
                f"unknown polarization {name!r}: use one of {', '.join(POLARIZATIONS)} or a "
                "3-vector (translation) / 6-vector (translation, rotation)"
            )
        if not np.any(k_hat):
            raise GranphonError(
                f"polarization {name!r} needs k != 0 (it is defined relative to k); give an "
                "explicit vector at k = 0"
            )
        axis = np.array([1.0, 0, 0]) if abs(k_hat[2]) > 0.9 else np.array([0, 0, 1.0])
        t = np.cross(axis, k_hat)
        t /= np.linalg.norm(t)
        e = np.zeros(6)
        part, vec = {"L": (0, k_hat), "T": (0, t), "R": (3, k_hat), "RT": (3, np.cross(k_hat, t))}[
            name
        ]
        e[part : part + 3] = vec
        return e
    e = np.asarray(name, float).ravel()
    if e.shape not in ((3,), (6,)) or not np.any(e) or not np.all(np.isfinite(e)):
        raise GranphonError(
            f"a polarization vector must be a finite non-zero 3-vector (translation) or "
            f"6-vector (translation, rotation), got {name!r}"
        )
    return np.concatenate([e, np.zeros(6 - len(e))])


def _as_polarizations(polarization) -> tuple[list, bool]:
    """A list of polarisations and whether one was given alone."""
    if isinstance(polarization, str):
        return [polarization], True
    if isinstance(polarization, Sequence) and all(isinstance(p, str) for p in polarization):
        return list(polarization), False
    arr = np.asarray(polarization, float) if not isinstance(polarization, Sequence) else None
    if arr is None:
        try:
            arr = np.asarray(polarization, float)
        except (TypeError, ValueError):
            return list(polarization), False
    if arr.ndim == 1:
        return [arr], True
    return list(arr), False


def plane_wave_probes(
    crystal: GranularCrystal, k: ArrayLike, polarization: str | ArrayLike = "L"
) -> np.ndarray:
    """Normalised mass-weighted plane-wave probes (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        The (super)cell.
    k : array_like, shape (n_k, 3) or (3,)
        Cartesian wave vectors, rad/m, on the supercell's reciprocal lattice.
    polarization : str, vector, or a sequence of them
        ``"L"``, ``"T"``, ``"R"``, ``"RT"``, a 3-vector or a 6-vector (or several).

    Returns
    -------
    ndarray (6n, n_pol * n_k), complex
        Columns ordered polarisation-major (``column = pol * n_k + k``).
    """
    k = np.atleast_2d(crystal.check_wave_vectors(as_kpoints(k)))
    _check_on_lattice(crystal, k)
    pols, _ = _as_polarizations(polarization)
    norm = np.linalg.norm(k, axis=1, keepdims=True)
    k_hat = np.divide(k, norm, out=np.zeros_like(k), where=norm > 0)
    e = np.array([[_polarization(p, kh) for kh in k_hat] for p in pols])  # (pol, nk, 6)
    weight = np.sqrt(crystal.mass_vector).reshape(-1, 6)  # (n, 6): sqrt(m, m, m, I, I, I)
    phase = np.exp(1j * (crystal.atoms.get_positions() @ k.T))  # (n, nk)
    probes = weight[None, None] * e[:, :, None, :] * phase.T[None, :, :, None]  # (pol,nk,n,6)
    probes = probes.reshape(len(pols) * len(k), -1).T
    return probes / np.linalg.norm(probes, axis=0)


@dataclass
class SpectralMeasure:
    """Spectral measures of plane-wave probes on a supercell (Gauss quadrature).

    Attributes
    ----------
    k : ndarray (n_k, 3)
        Wave vectors, rad/m.
    polarizations : list
        The polarisations (names or vectors), ``n_pol`` of them.
    omega : ndarray (n_pol, n_k, m)
        Ritz frequencies, rad/s.
    weights : ndarray (n_pol, n_k, m)
        Their spectral weights (each (pol, k) summing to 1).
    """

    k: np.ndarray
    polarizations: list
    omega: np.ndarray
    weights: np.ndarray

    def evaluate(
        self, omega: ArrayLike, broadening: float | None = None, kernel: str = "lorentzian"
    ) -> np.ndarray:
        """S(k, omega) on the grid ``omega`` (rad/s) in 1/(rad/s), shape
        (n_pol, n_k, n_omega); ``broadening`` ``eta`` in rad/s (default: twice the mean grid
        spacing); ``kernel`` ``"lorentzian"`` (half-width ``eta``) or ``"gaussian"``
        (standard deviation ``eta``)."""
        w = np.asarray(omega, float)
        if w.ndim != 1 or len(w) < 2 or np.any(w < 0) or not np.all(np.isfinite(w)):
            raise GranphonError(
                "omega must be a 1D grid of at least two finite angular frequencies >= 0 (rad/s)"
            )
        eta = 2.0 * (w.max() - w.min()) / (len(w) - 1) if broadening is None else broadening
        if not np.isfinite(eta) or eta <= 0:
            raise GranphonError(f"broadening must be a positive width in rad/s, got {eta!r}")
        if kernel == "lorentzian":

            def line(x):
                return (eta / np.pi) / (x**2 + eta**2)
        elif kernel == "gaussian":

            def line(x):
                return np.exp(-0.5 * (x / eta) ** 2) / (eta * np.sqrt(2 * np.pi))
        else:
            raise GranphonError(f"unknown kernel {kernel!r}: use 'lorentzian' or 'gaussian'")
        out = np.zeros(self.omega.shape[:2] + (len(w),))
        for p in range(self.omega.shape[0]):  # chunks bound the (n_k, m, n_omega) temporary
            th, wt = self.omega[p][..., None], self.weights[p][..., None]
            out[p] = np.sum(wt * (line(w - th) + line(w + th)), axis=1)
        return out


def spectral_measure(
    crystal: GranularCrystal,
    k: ArrayLike,
    polarization: str | ArrayLike = "L",
    *,
    steps: int = DEFAULT_STEPS,
    matrix: object | None = None,
    progress: bool = False,
) -> SpectralMeasure:
    """Lanczos spectral measures of all probes (``n_k x n_pol``) at once.

    Parameters
    ----------
    crystal : GranularCrystal
        The supercell.
    k : array_like (n_k, 3) or (3,)
        Wave vectors on the supercell's reciprocal lattice, rad/m.
    polarization : str, vector, or a sequence of them
        As :func:`plane_wave_probes`.
    steps : int
        Lanczos steps per probe (resolution ~ spectral width / steps).
    matrix : scipy.sparse matrix, optional
        The crystal's Gamma-point :func:`~granphon.sparse.sparse_dynamical_matrix`.
    progress : bool
        tqdm bar over the Lanczos steps.

    Returns
    -------
    SpectralMeasure
    """
    probes = plane_wave_probes(crystal, k, polarization)
    kk = np.atleast_2d(np.asarray(k, float))
    pols, _ = _as_polarizations(polarization)
    D = sparse_dynamical_matrix(crystal) if matrix is None else matrix
    m: LanczosMeasure = lanczos_measure(D, probes, steps, progress=progress)
    shape = (len(pols), len(kk), -1)
    return SpectralMeasure(kk, pols, m.omega.reshape(shape), m.weights.reshape(shape))


def structure_factor(
    crystal: GranularCrystal,
    k: ArrayLike,
    omega: ArrayLike,
    polarization: str | ArrayLike = "L",
    broadening: float | None = None,
    *,
    kernel: str = "lorentzian",
    steps: int = DEFAULT_STEPS,
    matrix: object | None = None,
    progress: bool = False,
) -> np.ndarray:
    """The spectral function S(k, omega) of plane-wave probes (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        The supercell (ordered or disordered; 10^5 beads is fine).
    k : array_like, shape (3,) or (n_k, 3)
        Wave vectors on the supercell's reciprocal lattice, rad/m
        (:func:`lattice_wavevectors`).
    omega : array_like (n_omega,)
        Angular-frequency grid, rad/s (>= 0).
    polarization : {"L", "T", "R", "RT"}, 3- or 6-vector, or a sequence of them
        Probe polarisation(s); a sequence adds a leading axis.
    broadening : float, optional
        ``eta``, rad/s (default: twice the grid spacing).
    kernel : {"lorentzian", "gaussian"}
        Line shape of each mode.
    steps, matrix, progress
        As :func:`spectral_measure`.

    Returns
    -------
    ndarray
        S in 1/(rad/s), ``int_0^inf S d omega = 1``: shape (n_omega,) for one k and one
        polarisation, (n_k, n_omega) for several k, with a leading (n_pol,) axis for a
        sequence of polarisations.
    """
    k_arr = as_kpoints(k)
    measure = spectral_measure(
        crystal, k_arr, polarization, steps=steps, matrix=matrix, progress=progress
    )
    S = measure.evaluate(omega, broadening, kernel)
    _, single = _as_polarizations(polarization)
    if single:
        S = S[0]
    if k_arr.ndim == 1:
        S = S[..., 0, :]
    return S


def coherent_dispersion(
    crystal: GranularCrystal,
    k: ArrayLike,
    polarization: str | ArrayLike = "L",
    *,
    omega: ArrayLike | None = None,
    broadening: float | None = None,
    steps: int = DEFAULT_STEPS,
    matrix: object | None = None,
    measure: SpectralMeasure | None = None,
    reference: CoherentDispersion | None = None,
) -> CoherentDispersion:
    """Peak frequency, width (attenuation, mean free path), coherent weight and the
    cut-off wavenumber of the coherent wave per k (:mod:`granphon.coherent`).

    Parameters
    ----------
    crystal : GranularCrystal
        The supercell.
    k : array_like (n_k, 3)
        Wave vectors on the supercell's reciprocal lattice along one line, rad/m.
    polarization : {"L", "T", "R", "RT"} or a 3-/6-vector
        One probe polarisation (the first one of ``measure``'s if that is given).
    omega : array_like, optional
        Frequency grid, rad/s (default 4000 points up to 1.05 x the highest Ritz value).
    broadening : float, optional
        Lorentzian half-width ``eta``, rad/s (default 5 grid spacings).
    steps, matrix
        As :func:`spectral_measure`.
    measure : SpectralMeasure, optional
        A measure already computed for these ``k``: no new Lanczos run.
    reference : CoherentDispersion, optional
        The same probe on the ordered crystal at the same k: its group velocity and
        weight set the cut-off criteria (:mod:`granphon.coherent`).

    Returns
    -------
    CoherentDispersion
    """
    k = np.atleast_2d(as_kpoints(k))
    if measure is None:
        measure = spectral_measure(crystal, k, polarization, steps=steps, matrix=matrix)
        index = 0
    else:
        if measure.k.shape != k.shape or not np.allclose(measure.k, k):
            raise GranphonError("measure was computed for other wave vectors than k")
        names = [p if isinstance(p, str) else None for p in measure.polarizations]
        index = (
            names.index(polarization)
            if isinstance(polarization, str) and polarization in names
            else 0
        )
    return from_measure(measure, index, omega, broadening, reference)
