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

__all__ = [
    "plot_dispersion_map",
    "plot_simulation",
    "overlay_branches",
    "branch_coupling",
    "spread",
    "K_UNITS",
]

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
    smooth: int = 1,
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
    smooth : int
        Average the magnitude over ``smooth x smooth`` neighbouring bins before
        drawing (1: none).  A broadband (e.g. Hertz, contacts opening) map has a
        bin-to-bin checkerboard of FFT side lobes that reads as a moire; ``2``
        removes it; the colour bar says so.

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
    if not (isinstance(smooth, int | np.integer) and smooth >= 1):
        raise GranphonError(f"smooth must be a positive number of bins, got {smooth!r}")
    if smooth > 1:
        from scipy.ndimage import uniform_filter

        mag = uniform_filter(mag, size=smooth, mode="nearest")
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
        antialiased=False,  # antialiased cell edges of a fine map alias (moire)
        linewidth=0,
    )
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(0, y[-1])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if colorbar:
        cb = ax.figure.colorbar(mesh, ax=ax, pad=0.08)
        avg = f", {smooth}x{smooth}-bin average" if smooth > 1 else ""
        cb.set_label(f"FFT magnitude (relative to its maximum{avg})")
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


def spread(y: ArrayLike, gap: float) -> np.ndarray:
    """Label positions near ``y`` (n,) with neighbours at least ``gap`` apart (same
    order, same mean): for text labels at the ends of curves that meet."""
    y = np.asarray(y, float)
    order = np.argsort(y)
    placed = y[order].copy()
    for i in range(1, len(placed)):
        placed[i] = max(placed[i], placed[i - 1] + gap)
    placed += np.mean(y[order] - placed).clip(max=0) if len(y) else 0.0
    for i in range(1, len(placed)):  # the shift may undo a gap at the bottom: redo
        placed[i] = max(placed[i], placed[i - 1] + gap)
    out = np.empty_like(y)
    out[order] = placed
    return out


def branch_coupling(result: WavePropagation, k: ArrayLike):
    """The discrete branches along the propagation direction, connected by
    eigenvector overlap, and how strongly the run's kick couples to each.

    Parameters
    ----------
    result : WavePropagation
    k : array (n,)
        Wave numbers, rad/m (ascending, from 0).

    Returns
    -------
    omega : ndarray (n, nb), rad/s, band-connected
    coupling : ndarray (nb,)
        Largest fraction, over ``k``, of a mode's kinetic energy that the kick's
        uniform velocity (or angular velocity) pattern carries: ``|<kick|mode>|^2``
        with both normalised (1 for a mode that is exactly the kick; all ones for a
        custom :class:`~granphon.simulate.InitialState`).
    labels : ndarray (nb,) of str
        Mode label (L, TR, RT, R) of each branch near ``k = 0`` (second point).
    """
    from ..bands import connect_bands
    from ..simulate.excitation import resolve_excitation

    sc = result.supercell
    k = np.asarray(k, float)
    modes = result.crystal.modes(k[:, None] * sc.direction, direction=sc.direction)
    order = connect_bands(modes.eigenvectors)
    # columns ascending near k = 0 (at k = 0 the acoustic triplet's basis is arbitrary)
    first = min(1, len(k) - 1)
    order = order[:, np.argsort(np.take(modes.omega[first], order[first]), kind="stable")]
    take = np.take_along_axis
    omega = take(modes.omega, order, 1)
    vec = take(modes.eigenvectors, order[:, None, :], 2)  # (n, 6 n_basis, nb)
    labels = take(modes.labels, order, 1)[first]
    nb = omega.shape[1]
    if not isinstance(result.excitation, str):
        return omega, np.ones(nb), labels
    kick = resolve_excitation(result.excitation).vector(np.vstack([sc.direction, sc.transverse]))
    n_basis = vec.shape[1] // 6
    pattern = np.tile(kick, n_basis) / np.sqrt(n_basis)
    coupling = np.max(np.abs(np.einsum("d,kdb->kb", pattern, vec)) ** 2, axis=0)
    # degenerate partners share their subspace's coupling (their basis is arbitrary)
    for b in range(nb):
        same = np.all(np.isclose(omega, omega[:, [b]], rtol=1e-9, atol=0), axis=0)
        coupling[same] = coupling[same].max()
    return omega, coupling, labels


def _labelled_branches(ax, result, k_fine, unit, k_unit, omega_ref, color="#00d27a"):
    """The branches over a map: coupled to the kick bold, the others faint; returns
    the branch ends and names for :func:`_name_branches`."""
    d = result.supercell.layer_spacing
    omega, coupling, labels = branch_coupling(result, k_fine)
    x, _ = _k_axis(k_fine, k_unit, d)
    y, _ = frequency_axis(omega, unit, omega_ref)
    strong = coupling > 0.05
    for b in range(omega.shape[1]):
        kw = {"lw": 1.4, "alpha": 1.0} if strong[b] else {"lw": 0.8, "alpha": 0.45}
        ax.plot(x, y[:, b], ls="--", color=color, **kw)
    ends, names, seen = [], [], set()
    for b in np.argsort(y[-1]):
        key = (labels[b], round(float(y[-1, b]), 6))
        if key not in seen:
            seen.add(key)
            ends.append(y[-1, b])
            names.append((labels[b], strong[b]))
    return ends, names


def _branch_keys(color="#00d27a"):
    """Legend keys (not drawn on the axes) of the two branch styles."""
    from matplotlib.lines import Line2D

    return [
        Line2D([], [], ls="--", color=color, lw=1.4, label="discrete branches the kick excites"),
        Line2D([], [], ls="--", color=color, lw=0.8, alpha=0.45, label="other discrete branches"),
    ]


def _name_branches(ax, ends, names, top, color="#00d27a"):
    placed = spread(np.asarray(ends), 0.045 * top)
    x_end = ax.get_xlim()[1]
    for y, (name, strong) in zip(placed, names, strict=True):
        ax.annotate(
            name,
            (x_end, y),
            xytext=(3, 0),
            textcoords="offset points",
            ha="left",
            va="center",
            fontsize=8,
            color="k" if strong else "0.45",
            fontweight="bold" if strong else "normal",
            annotation_clip=False,
        )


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
        Overlay the discrete branches (:func:`branch_coupling`): those the kick
        excites bold, the others faint, each named (L, TR, RT, R: its character near
        ``k = 0``) at the right edge.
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
    top = min(omega[-1], ylim_margin * float(w_fine.max()))
    top_plot = frequency_axis(np.array([top]), unit, omega_ref)[0][0]
    ax.set_ylim(0, top_plot)
    if branches:
        ends, names = _labelled_branches(ax, result, k_fine, unit, k_unit, omega_ref)
        _name_branches(ax, ends, names, top_plot)
        ax.legend(handles=_branch_keys(), loc="upper left", fontsize="small", framealpha=0.85)
    if title is not None:
        ax.set_title(title)
    return ax
