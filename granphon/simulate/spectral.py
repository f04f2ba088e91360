"""Two-dimensional FFT of layer-resolved time signals, and ridge extraction.

The paper (Sec. ``secsimu``) reads the dispersion relation off the magnitude of a
2D FFT "in time and space using the velocities and angles per layer".  A signal
``s(t_n, x_l)`` sampled at ``t_n = n dt`` and ``x_l = l d`` is transformed as

    S(omega_p, k_q) = sum_n sum_l w(t_n) s(t_n, x_l) exp(-i (omega_p t_n + k_q x_l))

with ``omega_p = 2 pi p / (N_t dt)`` and ``k_q = 2 pi q / (N_l d)``.  A real signal
holds each plane wave twice, at ``(omega, -k)`` and ``(-omega, k)`` for a wave
travelling towards +x, at ``(omega, k)`` for one travelling towards -x; the map is
folded onto ``omega >= 0, k >= 0`` by adding the powers of ``(omega, k)`` and
``(omega, -k)``, so both directions of propagation count.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GranphonError, check_positive

__all__ = ["dispersion_map", "find_ridges", "as_map", "Ridges", "WINDOWS", "MIN_SAMPLES"]


def as_map(
    k: ArrayLike, omega: ArrayLike, magnitude: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Validate a dispersion map: ``k`` (n_k,) rad/m, ``omega`` (n_w,) rad/s and
    ``magnitude`` (n_w, n_k) as float arrays, or a :class:`GranphonError`."""
    k = np.asarray(k, float)
    omega = np.asarray(omega, float)
    mag = np.asarray(magnitude, float)
    if mag.shape != (len(omega), len(k)):
        raise GranphonError(
            f"magnitude must have shape (len(omega), len(k)) = {(len(omega), len(k))}, got "
            f"{mag.shape}"
        )
    return k, omega, mag


#: Time windows applied before the FFT (``None`` or ``"boxcar"``: no window).
WINDOWS = ("hann", "boxcar", None)

#: Fewest time samples / layers accepted for an FFT.
MIN_SAMPLES = 16
MIN_LAYERS = 4


def _window(n: int, window) -> np.ndarray:
    if window in (None, "boxcar"):
        return np.ones(n)
    if window == "hann":
        return 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)  # periodic Hann
    raise GranphonError(f"unknown window {window!r}: use 'hann', 'boxcar' or None")


def _fold_power(samples: np.ndarray, window) -> np.ndarray:
    """Folded power |S|^2 for samples (n_t, n_l, ...) -> (n_w, n_k, ...)."""
    n_t, n_l = samples.shape[:2]
    w = _window(n_t, window).reshape((n_t,) + (1,) * (samples.ndim - 1))
    S = np.fft.fft2(samples * w, axes=(0, 1))
    P = np.abs(S) ** 2
    n_w = n_t // 2 + 1
    n_k = n_l // 2 + 1
    P = P[:n_w]
    out = P[:, :n_k].copy()
    # add the power of (omega, -k), k = 1 ... ceil(n_l/2) - 1 (k = 0 and Nyquist are their
    # own negatives)
    neg = np.arange(1, (n_l + 1) // 2)
    out[:, neg] += P[:, n_l - neg]
    return out


def dispersion_map(
    samples: ArrayLike, layer_spacing: float, sample_dt: float, window: str | None = "hann"
):
    """2D FFT magnitude of a layer-resolved signal, folded onto ``k, omega >= 0``.

    Parameters
    ----------
    samples : array, shape (n_samples, n_layers)
        The signal (any unit, e.g. m/s for a layer-averaged velocity) at times
        ``n * sample_dt`` and layer positions ``l * layer_spacing``, layers equally
        spaced and periodic (the box repeats after ``n_layers``).
    layer_spacing : float
        Distance between layers, m.
    sample_dt : float
        Time between samples, s.
    window : {"hann", "boxcar", None}
        Time window against spectral leakage (the layers are periodic and need none).

    Returns
    -------
    k : ndarray (n_layers // 2 + 1,)
        Wave numbers ``2 pi q / (n_layers layer_spacing)``, rad/m, from 0 to the edge
        ``pi / layer_spacing``.
    omega : ndarray (n_samples // 2 + 1,)
        Angular frequencies ``2 pi p / (n_samples sample_dt)``, rad/s, up to Nyquist.
    magnitude : ndarray (n_omega, n_k)
        ``sqrt(|S(omega, k)|^2 + |S(omega, -k)|^2)`` (unit of the signal times the
        number of samples).

    Raises
    ------
    GranphonError
        Wrong shape, too few samples or layers, non-finite data, bad spacing or step.
    """
    s = np.asarray(samples)
    if s.ndim != 2:
        raise GranphonError(
            f"samples must have shape (n_samples, n_layers), got shape {s.shape}: average the "
            "signal over each layer first"
        )
    if not np.issubdtype(s.dtype, np.number) or np.iscomplexobj(s):
        raise GranphonError("samples must be real numbers (one real signal per layer and time)")
    n_t, n_l = s.shape
    if n_t < MIN_SAMPLES:
        raise GranphonError(
            f"{n_t} time samples are too few for an FFT: record at least {MIN_SAMPLES} "
            "(the frequency resolution is 2 pi / (n_samples sample_dt))"
        )
    if n_l < MIN_LAYERS:
        raise GranphonError(
            f"{n_l} layers are too few for a spatial FFT: use at least {MIN_LAYERS}"
        )
    if not np.all(np.isfinite(s)):
        raise GranphonError(
            "samples contain NaN or infinite values: the simulation diverged or "
            "the data are corrupt"
        )
    d = check_positive("layer_spacing (m)", layer_spacing)
    dt = check_positive("sample_dt (s)", sample_dt)
    P = _fold_power(s.astype(float), window)
    k = 2 * np.pi * np.arange(P.shape[1]) / (n_l * d)
    omega = 2 * np.pi * np.arange(P.shape[0]) / (n_t * dt)
    return k, omega, np.sqrt(P)


@dataclass(frozen=True)
class Ridges:
    """Peaks of a dispersion map: the simulated dispersion branches.

    Attributes
    ----------
    k : ndarray (n_k,)
        Wave numbers, rad/m.
    omega : ndarray (n_k, n_max)
        Peak angular frequencies per wave number (rad/s), ascending, NaN-padded;
        refined below one bin by a parabola through the log-magnitude.
    bin_omega : ndarray (n_k, n_max)
        The same peaks at the frequency of their FFT bin (rad/s), NaN-padded.
    magnitude : ndarray (n_k, n_max)
        Map magnitude at each peak.
    resolution : float
        Frequency bin width, rad/s.
    """

    k: np.ndarray
    omega: np.ndarray
    bin_omega: np.ndarray
    magnitude: np.ndarray
    resolution: float

    @property
    def peak(self) -> np.ndarray:
        """Frequency (rad/s) of the strongest peak at each wave number, shape (n_k,)."""
        m = np.where(np.isfinite(self.magnitude), self.magnitude, -np.inf)
        idx = np.argmax(m, axis=1)
        return self.omega[np.arange(len(self.k)), idx]

    @property
    def count(self) -> np.ndarray:
        """Number of separated peaks at each wave number, shape (n_k,)."""
        return np.sum(np.isfinite(self.omega), axis=1)


def find_ridges(
    k: ArrayLike,
    omega: ArrayLike,
    magnitude: ArrayLike,
    threshold: float = 0.02,
    max_peaks: int = 6,
    min_separation: int = 3,
    omega_min: float = 0.0,
) -> Ridges:
    """Extract the ridges of a dispersion map: local maxima in frequency at each k.

    At each wave number, local maxima stronger than ``threshold`` times the strongest
    one are taken greedily by height, each excluding ``min_separation`` bins on either
    side (the main lobe of the Hann window is 2 bins wide); branches closer than that
    are not separable and give one peak.  Each peak is refined by a parabola through
    the log-magnitude of its bin and its two neighbours.

    Parameters
    ----------
    k, omega, magnitude : arrays (n_k,), (n_w,), (n_w, n_k)
        A map from :func:`dispersion_map` (rad/m, rad/s).
    threshold : float
        Relative height (against the column maximum) below which peaks are ignored; the
        first side lobe of the Hann window is at 0.027.
    max_peaks : int
        Most peaks kept per wave number.
    min_separation : int
        Exclusion half-width around a peak, in frequency bins.
    omega_min : float
        Ignore frequencies below this (rad/s), e.g. the static (omega = 0) content.

    Returns
    -------
    Ridges
    """
    k, omega, mag = as_map(k, omega, magnitude)
    if not 0 < threshold < 1:
        raise GranphonError(f"threshold must lie in (0, 1), got {threshold!r}")
    dw = float(omega[1] - omega[0])
    n_w, n_k = mag.shape
    valid = omega >= omega_min
    local = np.zeros_like(mag, bool)
    local[1:-1] = (mag[1:-1] > mag[:-2]) & (mag[1:-1] >= mag[2:])
    local &= valid[:, None]
    colmax = np.max(np.where(valid[:, None], mag, 0.0), axis=0)
    local &= mag >= threshold * colmax[None, :]
    out_w = np.full((n_k, max_peaks), np.nan)
    out_b = np.full((n_k, max_peaks), np.nan)
    out_m = np.full((n_k, max_peaks), np.nan)
    logm = np.log(np.maximum(mag, np.finfo(float).tiny))
    for q in range(n_k):  # n_k is small (<= a few hundred); candidates per column are few
        cand = np.flatnonzero(local[:, q])
        cand = cand[np.argsort(-mag[cand, q])]
        taken: list[int] = []
        for c in cand:
            if all(abs(c - t) > min_separation for t in taken):
                taken.append(int(c))
            if len(taken) == max_peaks:
                break
        taken.sort()
        for r, c in enumerate(taken):
            y0, y1, y2 = logm[c - 1, q], logm[c, q], logm[c + 1, q]
            den = y0 - 2 * y1 + y2
            shift = 0.5 * (y0 - y2) / den if den < 0 else 0.0
            out_w[q, r] = omega[c] + np.clip(shift, -0.5, 0.5) * dw
            out_b[q, r] = omega[c]
            out_m[q, r] = mag[c, q]
    return Ridges(k=k, omega=out_w, bin_omega=out_b, magnitude=out_m, resolution=dw)
