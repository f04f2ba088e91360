"""Frequency units: the one table that converts granphon's angular frequencies.

granphon computes in SI angular frequency (rad/s) everywhere; conversion to what a
reader or another program wants happens only at the edge (plots, tables, files) and
only through :func:`convert_frequency` / :func:`frequency_factor`.  The cyclic units
divide by ``2 pi`` (``f = omega / 2 pi``).  The plots' ``"normalized"`` axis
(``omega / omega_L^c``, paper eq. ``eqcutoffL``) needs a reference frequency and is
handled by :func:`granphon.plotting.frequency_axis`.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError

__all__ = ["FREQUENCY_UNITS", "CYCLIC_UNITS", "frequency_factor", "convert_frequency"]

#: Factor from rad/s to each unit: ``value = omega * FREQUENCY_UNITS[unit]``.
#: THz is phonopy's native unit (``band.yaml``).
FREQUENCY_UNITS = {
    "rad/s": 1.0,
    "Hz": 1.0 / (2 * np.pi),
    "kHz": 1e-3 / (2 * np.pi),
    "THz": 1e-12 / (2 * np.pi),
}

#: The cyclic units (``omega / 2 pi`` scaled), for writers that store ``f``.
CYCLIC_UNITS = ("Hz", "kHz", "THz")


def frequency_factor(unit: str, units: Iterable[str] | None = None) -> float:
    """The factor that converts rad/s to ``unit``.

    Parameters
    ----------
    unit : {"rad/s", "Hz", "kHz", "THz"}
        Target unit.
    units : iterable of str, optional
        The subset of :data:`FREQUENCY_UNITS` the caller accepts (e.g.
        :data:`CYCLIC_UNITS` for a file that stores cyclic frequencies); default all.

    Returns
    -------
    float
        ``omega * factor`` is the frequency in ``unit``.

    Raises
    ------
    GranphonError
        ``unit`` is not one of the accepted units (the message lists them).
    """
    valid = tuple(FREQUENCY_UNITS if units is None else units)
    if unit not in valid or unit not in FREQUENCY_UNITS:
        raise GranphonError(f"unknown frequency unit {unit!r}: use one of {', '.join(valid)}")
    return FREQUENCY_UNITS[unit]


def convert_frequency(
    omega: ArrayLike, unit: str, units: Iterable[str] | None = None
) -> np.ndarray:
    """Convert angular frequencies to ``unit``.

    Parameters
    ----------
    omega : array_like, any shape
        Angular frequencies, rad/s.
    unit : {"rad/s", "Hz", "kHz", "THz"}
        Target unit (see :func:`frequency_factor`).
    units : iterable of str, optional
        The units the caller accepts (default all of :data:`FREQUENCY_UNITS`).

    Returns
    -------
    ndarray, same shape as ``omega``
        Frequencies in ``unit``.
    """
    return np.asarray(omega, float) * frequency_factor(unit, units)
