"""The coherent part of the effective dispersion: peak, width, weight and cut-off per k
(the analysis behind :func:`granphon.spectral.coherent_dispersion`).

From S(k, omega) of one probe polarisation (:func:`granphon.spectral.structure_factor`,
Lorentzian kernel of half-width ``eta``), per wave vector:

- ``omega``: the frequency of the highest peak (rad/s), refined by a parabola through the
  three grid points around the maximum;
- ``width``: the intrinsic full width at half maximum (rad/s), the measured FWHM minus
  the ``2 eta`` of the kernel (the widths of a Lorentzian line convolved with the
  Lorentzian kernel add); widths below ``RESOLUTION = 0.5`` of ``eta`` are unresolved and
  reported as 0;
- ``weight``: the coherent weight, the area of the Lorentzian with the peak's height and
  measured FWHM, ``pi S_max FWHM / 2`` (1 for a single sharp mode carrying the whole
  probe; the rest of the probe's unit weight is in other peaks or the incoherent
  background);
- ``decay_rate = width / 2`` (1/s): the amplitude of the probe's coherent wave decays as
  ``exp(-t width / 2)`` (the Fourier transform of a Lorentzian); with the group velocity
  ``v_g = d omega / dk`` along the k list, the amplitude attenuation ``width / (2 v_g)``
  (1/m) and the mean free path of the energy ``v_g / width`` (m).

The coherent wave dies (the cut-off wavenumber) at the first k, in order of ``|k|``,
where

- the Ioffe-Regel criterion fails, ``k l < 1``: the mean free path ``l = |v_g| / width``
  is shorter than ``1/k = lambda / 2 pi`` (for an acoustic wave, ``v_g ~ omega / k``, this
  is ``width > omega``; an optical branch, whose ``v_g`` is small, dies as soon as it
  broadens); ``v_g`` is the reference's (the ordered crystal's, smooth) when a
  ``reference`` dispersion is given, else the peaks' own; a width of exactly 0 lives; or
- the coherent weight falls below half the reference's at the same k (below 1/2 without
  a reference): the peak has lost half of what the ordered crystal puts there (a probe
  shared by two ordered branches, T near the TR/RT mixing, has less than 1 already).

The cut-off is interpolated linearly between the last living and the first dead k.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .spectral import SpectralMeasure

__all__ = ["CoherentDispersion", "from_measure", "peak_analysis"]

#: Intrinsic widths below this fraction of the kernel's half-width are unresolved and
#: reported as 0 (a sharp line).
RESOLUTION = 0.5

#: Grid points of the default frequency grid.
GRID_POINTS = 4000


@dataclass
class CoherentDispersion:
    """The coherent dispersion of one probe polarisation (module docstring; n_k points).

    Attributes
    ----------
    k : ndarray (n_k, 3)
        Wave vectors, rad/m; ``wavenumber`` (n_k,) their norms.
    polarization : str or ndarray
        The probe polarisation.
    omega, width : ndarray (n_k,)
        Peak angular frequency and intrinsic FWHM, rad/s.
    weight : ndarray (n_k,)
        Coherent weight (dimensionless, at most about 1).
    group_velocity : ndarray (n_k,)
        ``d omega / d|k|`` along the list, m/s (NaN for a single k).
    decay_rate, attenuation, mean_free_path : ndarray (n_k,)
        ``width / 2`` (1/s), ``width / (2 v_g)`` (1/m), ``v_g / width`` (m).
    cutoff : float
        Wavenumber where the coherent wave dies (rad/m), NaN if it lives at every k.
    broadening : float
        The kernel's half-width ``eta``, rad/s.
    ioffe_regel : ndarray (n_k,)
        ``k l`` (inf where the width is 0).
    relative_weight : ndarray (n_k,)
        ``weight`` over the reference's (or ``weight`` itself without a reference).
    """

    k: np.ndarray
    wavenumber: np.ndarray
    polarization: object
    omega: np.ndarray
    width: np.ndarray
    weight: np.ndarray
    group_velocity: np.ndarray
    decay_rate: np.ndarray
    attenuation: np.ndarray
    mean_free_path: np.ndarray
    cutoff: float
    broadening: float
    ioffe_regel: np.ndarray
    relative_weight: np.ndarray

    @property
    def alive(self) -> np.ndarray:
        """Whether each k carries a coherent wave (``k l >= 1`` and relative weight >= 1/2)."""
        return (self.ioffe_regel >= 1) & (self.relative_weight >= 0.5)


def peak_analysis(
    omega: np.ndarray, S: np.ndarray, broadening: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Peak frequency, intrinsic FWHM and coherent weight of spectra ``S`` (n_k, n_omega)
    on the grid ``omega`` (rad/s) with a Lorentzian kernel of half-width ``broadening``
    (module docstring)."""
    n = len(omega)
    top = np.argmax(S, axis=1)
    rows = np.arange(len(S))
    mid = np.clip(top, 1, n - 2)
    y0, y1, y2 = S[rows, mid - 1], S[rows, mid], S[rows, mid + 1]
    denom = y0 - 2 * y1 + y2
    shift = np.where(denom < 0, 0.5 * (y0 - y2) / np.where(denom < 0, denom, 1.0), 0.0)
    step = omega[1] - omega[0]
    peak = omega[mid] + np.clip(shift, -1, 1) * step
    height = S[rows, top]
    half = height / 2
    fwhm = np.empty(len(S))
    for r in range(len(S)):  # per k: walk out from the maximum to the half-height points
        s, t = S[r], top[r]
        below_left = np.flatnonzero(s[:t] < half[r])
        below_right = np.flatnonzero(s[t:] < half[r])
        left = _crossing(omega, s, below_left[-1], half[r]) if len(below_left) else omega[0]
        if len(below_right):
            right = _crossing(omega, s, t + below_right[0] - 1, half[r])
        else:
            right = omega[-1]
        fwhm[r] = right - left
    width = fwhm - 2 * broadening
    width = np.where(width < RESOLUTION * broadening, 0.0, width)  # unresolved: sharp
    weight = np.pi * height * fwhm / 2
    return peak, width, weight


def _crossing(omega, s, i, level):
    """Where ``s`` crosses ``level`` between grid points ``i`` and ``i + 1``."""
    return omega[i] + (level - s[i]) / (s[i + 1] - s[i]) * (omega[i + 1] - omega[i])


def from_measure(
    measure: SpectralMeasure,
    polarization_index: int = 0,
    omega: ArrayLike | None = None,
    broadening: float | None = None,
    reference: CoherentDispersion | None = None,
) -> CoherentDispersion:
    """The coherent dispersion of one polarisation of a spectral measure (the work of
    :func:`granphon.spectral.coherent_dispersion`; module docstring).

    Parameters
    ----------
    measure : SpectralMeasure
        From :func:`granphon.spectral.spectral_measure`, k along one line.
    polarization_index : int
        Which of its polarisations.
    omega : array_like, optional
        Frequency grid, rad/s (default 4000 points up to 1.05 x the highest Ritz value).
    broadening : float, optional
        Lorentzian half-width ``eta``, rad/s (default 5 grid spacings).
    reference : CoherentDispersion, optional
        The same probe at the same k on the ordered crystal: its group velocity and
        weight for the cut-off criteria (module docstring).
    """
    grid = (
        np.linspace(0.0, 1.05 * measure.omega.max(), GRID_POINTS)
        if omega is None
        else np.asarray(omega, float)
    )
    eta = 5.0 * (grid[-1] - grid[0]) / (len(grid) - 1) if broadening is None else broadening
    S = measure.evaluate(grid, eta)[polarization_index]
    peak, width, weight = peak_analysis(grid, S, eta)
    k = measure.k
    q = np.linalg.norm(k, axis=1)
    v = np.gradient(peak, q) if len(q) > 1 else np.full(len(q), np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        attenuation = width / (2 * np.abs(v))
        mfp = np.abs(v) / width
        v_ref = np.abs(v if reference is None else reference.group_velocity)
        kl = np.where(width > 0, q * v_ref / width, np.inf)
        rel = weight if reference is None else weight / reference.weight
    return CoherentDispersion(
        k=k,
        wavenumber=q,
        polarization=measure.polarizations[polarization_index],
        omega=peak,
        width=width,
        weight=weight,
        group_velocity=v,
        decay_rate=width / 2,
        attenuation=attenuation,
        mean_free_path=mfp,
        cutoff=_cutoff(q, kl, rel),
        broadening=float(eta),
        ioffe_regel=kl,
        relative_weight=rel,
    )


def _cutoff(q, kl, rel) -> float:
    """First |k| where the wave dies, interpolated from the last living one."""
    order = np.argsort(q)
    q, kl, rel = q[order], kl[order], rel[order]
    # margin > 0 lives: the smaller of the two criteria, each scaled to its threshold
    with np.errstate(divide="ignore"):
        margin = np.minimum(1 - 1 / np.nan_to_num(kl, nan=0.0), 2 * rel - 1)
    dead = np.flatnonzero(~(margin > 0))
    if not len(dead):
        return float("nan")
    i = dead[0]
    if i == 0:
        return float(q[0])
    f = margin[i - 1] / (margin[i - 1] - margin[i]) if np.isfinite(margin[i]) else 1.0
    return float(q[i - 1] + min(max(f, 0.0), 1.0) * (q[i] - q[i - 1]))
