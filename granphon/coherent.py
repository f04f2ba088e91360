"""The coherent part of the effective dispersion: peak, width, weight and cut-off per k
(the analysis behind :func:`granphon.spectral.coherent_dispersion`).

From S(k, omega) of one probe polarisation (:func:`granphon.spectral.structure_factor`,
Lorentzian kernel of half-width ``eta``), per wave vector:

- ``omega``: the frequency of the highest peak (rad/s), refined by a parabola through the
  three grid points around the maximum;
- ``width``: the intrinsic full width at half maximum (rad/s), the measured FWHM minus
  the ``2 eta`` of the kernel (the widths of a Lorentzian line convolved with the
  Lorentzian kernel add), clipped at 0;
- ``weight``: the coherent weight, the area of the Lorentzian with the peak's height and
  measured FWHM, ``pi S_max FWHM / 2`` (1 for a single sharp mode carrying the whole
  probe; the rest of the probe's unit weight is in other peaks or the incoherent
  background);
- ``decay_rate = width / 2`` (1/s): the amplitude of the probe's coherent wave decays as
  ``exp(-t width / 2)`` (the Fourier transform of a Lorentzian); with the group velocity
  ``v_g = d omega / dk`` along the k list, the amplitude attenuation ``width / (2 v_g)``
  (1/m) and the mean free path of the energy ``v_g / width`` (m).

The coherent wave dies (the cut-off wavenumber) at the first k, in order of ``|k|``,
where the wave is over-damped in the Ioffe-Regel sense, ``width >= omega / 2`` (the
amplitude decays within a period / pi), or its coherent weight falls below 1/2.  The
cut-off is interpolated linearly between the last living and the first dead k.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .spectral import SpectralMeasure

__all__ = ["CoherentDispersion", "from_measure", "peak_analysis"]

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

    @property
    def alive(self) -> np.ndarray:
        """Whether each k carries a coherent wave (``width < omega / 2`` and weight >= 1/2)."""
        return (self.width < self.omega / 2) & (self.weight >= 0.5)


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
    width = np.clip(fwhm - 2 * broadening, 0.0, None)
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
        cutoff=_cutoff(q, peak, width, weight),
        broadening=float(eta),
    )


def _cutoff(q, peak, width, weight) -> float:
    """First |k| where the wave dies, interpolated from the last living one."""
    order = np.argsort(q)
    q, peak, width, weight = q[order], peak[order], width[order], weight[order]
    # margin > 0 lives: the smaller of the two criteria, each scaled to its threshold
    margin = np.minimum(1 - 2 * width / np.maximum(peak, 1e-300), 2 * weight - 1)
    dead = np.flatnonzero(margin <= 0)
    if not len(dead):
        return float("nan")
    i = dead[0]
    if i == 0:
        return float(q[0])
    f = margin[i - 1] / (margin[i - 1] - margin[i])
    return float(q[i - 1] + f * (q[i] - q[i - 1]))
