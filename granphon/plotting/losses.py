"""Damped band structures: the bands of a damped crystal coloured by quality factor.

The frequencies are the real parts of the roots of the damped crystal
(:func:`granphon.complex_modes.band_complex_omega`, matched to the connected lossless
bands of its springs), the colour the quality factor ``Q = Re omega / (2 decay)`` on a
logarithmic scale; lossless points (``Q`` infinite, e.g. the acoustic branches at
Gamma) take the top of the scale, overdamped ones (``Q = 0``) its bottom.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from ..complex_modes import band_complex_omega
from ..errors import GranphonError
from .bands import plot_bands

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..bands import BandStructure
    from ..crystal import GranularCrystal

__all__ = ["plot_damped_bands", "quality_range"]


def quality_range(q: np.ndarray) -> tuple[float, float]:
    """A logarithmic colour range for quality factors ``q`` (dimensionless): from the
    decade below the smallest positive finite value to the decade above the 95th
    percentile (at least one decade)."""
    finite = q[np.isfinite(q) & (q > 0)]
    if not finite.size:
        return 1.0, 10.0
    lo = np.floor(np.log10(finite.min()))
    hi = max(lo + 1, np.ceil(np.log10(np.percentile(finite, 95))))
    return float(10.0**lo), float(10.0**hi)


def plot_damped_bands(
    crystal: GranularCrystal,
    bs: BandStructure,
    ax: Axes | None = None,
    unit: str = "normalized",
    q_range: tuple[float, float] | None = None,
    **kwargs: object,
) -> Axes:
    """Draw the bands of a damped crystal coloured by quality factor (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        The damped crystal (:attr:`~granphon.GranularCrystal.damped`).
    bs : BandStructure
        Its band structure (``crystal.band_structure(...)``), giving the path and the
        connected band order.
    ax : matplotlib Axes, optional
    unit : str
        Frequency axis, as :func:`granphon.plotting.plot_bands` (default normalised by
        the longitudinal cut-off of ``bs``).
    q_range : (float, float), optional
        Colour range of ``Q`` (log scale); default :func:`quality_range`.
    **kwargs
        Passed on to :func:`granphon.plotting.plot_bands`.

    Returns
    -------
    matplotlib Axes
    """
    from matplotlib.colors import LogNorm

    if not crystal.damped:
        raise GranphonError(
            "the crystal has no dashpots (every quality factor is infinite): give its contact "
            "law eta_n/eta_s or a restitution coefficient"
        )
    omega = band_complex_omega(crystal, bs)
    decay = -omega.imag
    with np.errstate(divide="ignore", invalid="ignore"):
        q = np.where(decay > 0, omega.real / (2 * decay), np.inf)
    lo, hi = quality_range(q) if q_range is None else q_range
    damped = dataclasses.replace(bs, omega=omega.real)
    return plot_bands(
        damped,
        ax,
        unit=unit,
        omega_ref=bs.omega_ref,
        color_by=np.clip(q, lo, hi),
        color_label="quality factor Q",
        norm=LogNorm(lo, hi),
        cmap=kwargs.pop("cmap", "plasma"),
        **kwargs,
    )
