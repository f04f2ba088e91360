"""Dispersion maps: the 2D-FFT magnitude of a simulation with the discrete branches.

The paper's figures ``figSimNonCoh`` (a-c) and ``figSimCoh``: the FFT magnitude in
log scale ("arbitrary reference") against wave number and frequency, with the
discrete model's dispersion curves drawn over it as dashed lines.  Frequencies are
converted from rad/s only here (see :func:`granphon.plotting.bands.frequency_axis`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GranphonError
from ..simulate.spectral import as_map
from .bands import frequency_axis

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..simulate import WavePropagation

__all__ = ["plot_dispersion_map", "plot_simulation", "overlay_branches", "K_UNITS"]

#: Wave-number axes: rad/m, or ``k d / pi`` (1 at the edge of the layers' zone, X for
#: the paper's FCC along x).
K_UNITS = ("rad/m", "normalized")


def _k_axis(k, k_unit: str, layer_spacing: float | None):
    k = np.asarray(k, float)
    if k_unit == "rad/m":
        return k, r"wave number $k$ (rad/m)"
    if k_unit == "normalized":
        if layer_spacing is None or not layer_spacing > 0:
            raise GranphonError("a normalized k axis needs the layer spacing (m)")
        return k * layer_spacing / np.pi, r"$k\,d/\pi$ (d: layer spacing)"
    raise GranphonError(f"unknown k unit {k_unit!r}: use one of {', '.join(K_UNITS)}")


def plot_dispersion_map(
    k: ArrayLike,
    omega: ArrayLike,
    magnitude: ArrayLike,
    ax: Axes | None = None,
    unit: str = "kHz",
    k_unit: str = "rad/m",
    layer_spacing: float | None = None,
    omega_ref: float | None = None,
    dynamic_range: float = 4.0,
    cmap: str = "magma",
    colorbar: bool = True,
):
    """Draw a dispersion map (from :func:`granphon.simulate.dispersion_map`) in log scale.

    Parameters
    ----------
    k : array (n_k,)
        Wave numbers, rad/m.
    omega : array (n_w,)
        Angular frequencies, rad/s.
    magnitude : array (n_w, n_k)
        FFT magnitude (any unit; shown relative to its maximum).
    ax : matplotlib Axes, optional
    unit : {"kHz", "Hz", "rad/s", "normalized"}
        Frequency axis; ``"normalized"`` divides by ``omega_ref`` (rad/s).
    k_unit : {"rad/m", "normalized"}
        ``"normalized"`` plots ``k d / pi`` with ``d = layer_spacing`` (m).
    dynamic_range : float
        Decades of magnitude shown below the maximum.
    cmap : str
        Matplotlib colour map.
    colorbar : bool
        Add a colour bar labelled in decades (log10 of the relative magnitude).

    Returns
    -------
    ax : matplotlib Axes
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    k, omega, mag = as_map(k, omega, magnitude)
    if not dynamic_range > 0:
        raise GranphonError(
            f"dynamic_range must be a positive number of decades, got {dynamic_range!r}"
        )
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4.5))
    x, xlabel = _k_axis(k, k_unit, layer_spacing)
    y, ylabel = frequency_axis(omega, unit, omega_ref)
    top = float(np.max(mag)) if np.max(mag) > 0 else 1.0
    rel = np.clip(mag / top, 10.0**-dynamic_range, None)
    mesh = ax.pcolormesh(
        x,
        y,
        rel,
        shading="nearest",
        cmap=cmap,
        norm=LogNorm(vmin=10.0**-dynamic_range, vmax=1.0),
        rasterized=True,
    )
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(0, y[-1])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if colorbar:
        cb = ax.figure.colorbar(mesh, ax=ax, pad=0.02)
        cb.set_label("FFT magnitude (relative to its maximum)")
    return ax


def overlay_branches(
    ax: Axes,
    k: ArrayLike,
    omega_branches: ArrayLike,
    unit: str = "kHz",
    k_unit: str = "rad/m",
    layer_spacing: float | None = None,
    omega_ref: float | None = None,
    label: str = "discrete model",
    color: str = "#00d27a",
    **kwargs,
):
    """Draw dispersion branches ``omega_branches`` (n_k, n_b) rad/s at ``k`` (n_k,) rad/m
    as dashed lines (the paper's green curves); returns the first line (for legends)."""
    x, _ = _k_axis(k, k_unit, layer_spacing)
    y, _ = frequency_axis(omega_branches, unit, omega_ref)
    kwargs.setdefault("lw", 1.0)
    kwargs.setdefault("ls", "--")
    lines = ax.plot(x, y, color=color, **kwargs)
    lines[0].set_label(label)
    return lines[0]


def plot_simulation(
    result: WavePropagation,
    component: str | None = None,
    ax: Axes | None = None,
    unit: str = "kHz",
    k_unit: str = "rad/m",
    branches: bool = True,
    dynamic_range: float = 4.0,
    ylim_margin: float = 1.15,
    title: str | None = None,
    **kwargs,
):
    """The paper's simulation figure for a :class:`~granphon.simulate.WavePropagation`.

    The 2D-FFT magnitude of ``component`` (default: the kinetic-energy map) in log
    scale, with the discrete model's branches ``crystal.omega(k d_hat)`` along the
    propagation direction drawn over it.  The frequency axis stops a little above the
    highest branch (``ylim_margin``), or at Nyquist.

    Parameters
    ----------
    result : WavePropagation
    component : str, optional
        See :meth:`WavePropagation.dispersion`.
    unit, k_unit, dynamic_range
        As in :func:`plot_dispersion_map`; ``unit="normalized"`` divides by the
        longitudinal cut-off along the direction (the highest L-labelled frequency).
    branches : bool
        Overlay the discrete branches.
    title : str, optional

    Returns
    -------
    ax : matplotlib Axes
    """
    k, omega, mag = result.dispersion(component)
    d = result.supercell.layer_spacing
    k_fine = np.linspace(0, k[-1], 301)
    _, w_fine = result.branches(k_fine)
    omega_ref = None
    if unit == "normalized":
        modes = result.crystal.modes(k_fine[1:, None] * result.supercell.direction)
        is_l = modes.labels == "L"
        omega_ref = float(np.max(np.where(is_l, modes.omega, 0.0)))
        if omega_ref <= 0:
            omega_ref = float(w_fine.max())
    ax = plot_dispersion_map(
        k,
        omega,
        mag,
        ax=ax,
        unit=unit,
        k_unit=k_unit,
        layer_spacing=d,
        omega_ref=omega_ref,
        dynamic_range=dynamic_range,
        **kwargs,
    )
    if branches:
        overlay_branches(
            ax, k_fine, w_fine, unit=unit, k_unit=k_unit, layer_spacing=d, omega_ref=omega_ref
        )
        ax.legend(loc="upper left", fontsize="small", framealpha=0.8)
    top = min(omega[-1], ylim_margin * float(w_fine.max()))
    ax.set_ylim(0, frequency_axis(np.array([top]), unit, omega_ref)[0][0])
    if title is not None:
        ax.set_title(title)
    return ax
