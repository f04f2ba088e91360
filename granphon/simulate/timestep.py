"""The integration step of a wave-propagation run.

Velocity Verlet is stable for ``dt omega_max < 2`` and shifts a mode of frequency
``omega`` to ``(2/dt) arcsin(omega dt / 2)``; :func:`choose_time_step` keeps that
shift at the supercell's highest frequency :func:`supercell_omega_max` below a
fraction of a frequency bin of the dispersion map, and :func:`time_step` also
checks a user-given step.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING

import numpy as np

from ..errors import GranphonError, check_positive
from .integrate import max_stable_step

if TYPE_CHECKING:
    from .supercell import LayeredSupercell

__all__ = ["choose_time_step", "supercell_omega_max", "time_step"]


def supercell_omega_max(sc: LayeredSupercell) -> float:
    """Highest angular frequency (rad/s) of the supercell: the crystal's modes at the
    Bloch vectors the supercell folds onto its Gamma point (exact, no mesh)."""
    return float(np.max(sc.crystal.omega(sc.kpoints)))


def choose_time_step(
    omega_max: float, sample_dt: float, n_samples: int, accuracy: float = 0.5
) -> tuple[float, int]:
    """Verlet step (s) and steps per sample for an accurate dispersion map.

    The step divides ``sample_dt`` and keeps the Verlet frequency shift of the fastest
    mode, ``(2/dt) arcsin(omega_max dt / 2) - omega_max``, below ``accuracy`` times the
    frequency bin ``2 pi / (n_samples sample_dt)``.

    Parameters
    ----------
    omega_max : float
        Highest angular frequency, rad/s.
    sample_dt : float
        Sampling interval, s.
    n_samples : int
        Number of samples of the map.
    accuracy : float
        Largest shift at ``omega_max``, in frequency bins.

    Returns
    -------
    dt : float
        Time step, s.
    substeps : int
        ``sample_dt / dt``.
    """
    try:
        ok = float(accuracy) > 0  # NaN compares False
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise GranphonError(f"accuracy must be a positive number of bins, got {accuracy!r}")
    tol = accuracy * 2 * np.pi / (n_samples * sample_dt)
    n = max(1, math.ceil(sample_dt * omega_max / 1.9))
    while True:
        dt = sample_dt / n
        shift = 2 / dt * np.arcsin(min(1.0, omega_max * dt / 2)) - omega_max
        if shift <= tol:
            return dt, n
        n += 1


def _given_step(dt: float, omega_max: float, sample_dt: float) -> tuple[float, int]:
    """A user's ``dt`` (s), checked stable and dividing ``sample_dt``."""
    dt = check_positive("dt (s)", dt)
    if dt * omega_max >= 2.0:
        raise GranphonError(
            f"time step dt = {dt:.4g} s is unstable: velocity Verlet needs dt * omega_max "
            f"< 2, and the highest frequency of this supercell is omega_max = "
            f"{omega_max:.4g} rad/s (dt * omega_max = {dt * omega_max:.3g}); use dt < "
            f"{max_stable_step(omega_max):.4g} s, or leave dt=None to choose it from "
            "omega_max"
        )
    ratio = sample_dt / dt
    substeps = int(round(ratio))
    if substeps < 1 or abs(ratio - substeps) > 1e-9 * ratio:
        raise GranphonError(
            f"dt = {dt:.6g} s must divide sample_dt = {sample_dt:.6g} s (ratio {ratio:.6g}): "
            f"use e.g. dt = {sample_dt / max(1, math.ceil(ratio)):.6g} s"
        )
    return sample_dt / substeps, substeps


#: Largest undersampling ``sample_dt omega_max / pi`` accepted (with a warning): beyond
#: it the map is pure aliasing and every sample costs hundreds of steps (likely a unit
#: mix-up: ``sample_dt`` is in s).
MAX_UNDERSAMPLING = 100.0


def _check_sampling(omega_max: float, sample_dt: float, n_samples: int) -> None:
    """Refuse a sampling that cannot show the dispersion: a record too short to resolve
    the highest frequency, or a hopelessly undersampled one (both unit mix-ups)."""
    record = n_samples * sample_dt
    if 2 * np.pi / record > omega_max:
        raise GranphonError(
            f"the record (n_samples * sample_dt = {record:.4g} s) is shorter than one period "
            f"of the fastest mode (2 pi / omega_max = {2 * np.pi / omega_max:.4g} s): the map "
            "would hold every branch in its first frequency bin; sample_dt is in seconds (the "
            "paper's is 1e-6 s with 2048 samples)"
        )
    if sample_dt * omega_max / np.pi > MAX_UNDERSAMPLING:
        raise GranphonError(
            f"sample_dt = {sample_dt:.4g} s undersamples the fastest mode (omega_max = "
            f"{omega_max:.4g} rad/s) by a factor {sample_dt * omega_max / np.pi:.3g}: the map "
            "would be pure aliasing; sample_dt is in seconds, use sample_dt < pi / omega_max "
            f"= {np.pi / omega_max:.4g} s (the paper's is 1e-6 s)"
        )


def time_step(
    dt: float | None,
    omega_max: float,
    sample_dt: float,
    n_samples: int,
    accuracy: float = 0.5,
) -> tuple[float, int]:
    """The step of a run: ``dt`` checked, or :func:`choose_time_step` when None.

    Warns (``UserWarning``) when ``sample_dt`` undersamples ``omega_max`` (the map
    aliases above the Nyquist frequency ``pi / sample_dt``).

    Parameters
    ----------
    dt : float or None
        Integration step, s; must divide ``sample_dt`` and satisfy
        ``dt omega_max < 2``.
    omega_max, sample_dt, n_samples, accuracy
        As in :func:`choose_time_step` (rad/s, s, count, bins).

    Returns
    -------
    dt : float
        Time step, s (``sample_dt / substeps`` exactly).
    substeps : int
        Integration steps per sample.

    Raises
    ------
    GranphonError
        An unstable step, or one that does not divide ``sample_dt``.
    """
    _check_sampling(omega_max, sample_dt, n_samples)
    if dt is None:
        dt, substeps = choose_time_step(omega_max, sample_dt, n_samples, accuracy)
    else:
        dt, substeps = _given_step(dt, omega_max, sample_dt)
    if sample_dt * omega_max >= np.pi:
        warnings.warn(
            f"sample_dt = {sample_dt:.4g} s undersamples the highest frequency "
            f"(omega_max = {omega_max:.4g} rad/s > Nyquist {np.pi / sample_dt:.4g} rad/s): the "
            "map will alias; use sample_dt < pi / omega_max",
            stacklevel=3,
        )
    return dt, substeps
