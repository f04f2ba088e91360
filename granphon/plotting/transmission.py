"""Plots of the complex band structure and of transmission spectra.

Frequencies are converted from rad/s here (``unit`` as in
:func:`granphon.plotting.bands.frequency_axis`, ``"normalized"``: ``omega /
omega_L^c``); wavenumbers are shown as ``k h / pi`` with ``h`` the layer spacing, as
the simulation maps do (``Re k h / pi = 1`` at the zone boundary, the X point of FCC
along x), and ``Im k h / pi`` (``pi`` times it is the decay in nepers per layer).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .bands import LABEL_COLORS, frequency_axis, place_legend

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes

    from ..transfer import ComplexBands
    from ..transmission import Transmission

__all__ = ["root_labels", "plot_complex_bands", "plot_transmission"]

_NAMES = {"L": "L", "TR": "TR", "RT": "RT", "R": "R"}


def root_labels(cb: ComplexBands) -> np.ndarray:
    """The paper's labels of each root (n_omega, n_roots): :attr:`ComplexBands.labels`."""
    return cb.labels


def plot_complex_bands(
    cb: ComplexBands,
    axes: Sequence[Axes],
    unit: str = "normalized",
    omega_ref: float | None = None,
    max_decay: float = 1.0,
) -> None:
    """Propagating roots (``|Re k| h / pi`` against frequency, left) and evanescent ones
    (``Im k h / pi`` up to ``max_decay``, right) of the forward waves, coloured by
    :func:`root_labels`; evanescent roots at the zone centre (``Re k = 0``), the zone
    boundary (``Re k h = pi``) and inside the zone get different markers."""
    f, ylabel = frequency_axis(cb.omega, unit, omega_ref)
    labels = root_labels(cb)
    F = np.broadcast_to(f[:, None], cb.k.shape)
    kh = cb.k * cb.spacing / np.pi
    prop, fwd = cb.propagating, cb.forward
    left, right = axes
    centre = np.abs(kh.real) < 1e-6
    edge = np.abs(np.abs(kh.real) - 1) < 1e-6
    for name, colour in LABEL_COLORS.items():
        if name not in _NAMES:
            continue
        mine = (labels == name) & fwd
        sel = mine & prop
        left.plot(np.abs(kh.real[sel]), F[sel], ".", ms=2.5, color=colour, label=name)
        ev = mine & ~prop & (kh.imag < max_decay)
        for where, marker in ((centre, "."), (edge, "x"), (~centre & ~edge, "+")):
            s = ev & where
            right.plot(
                kh.imag[s], F[s], marker, ms=1.5 if marker == "." else 2, mew=0.6, color=colour
            )
    shown = fwd & ~prop & (kh.imag < max_decay)
    kinds = ((centre, ".", "Re k = 0"), (edge, "x", "Re k h = pi"))
    for where, marker, text in (*kinds, (~centre & ~edge, "+", "0 < |Re k| h < pi")):
        if np.any(shown & where):  # a legend entry for the kinds present
            right.plot([], [], marker, color="0.3", label=f"evanescent, {text}")
    left.set_xlim(0, 1)
    right.set_xlim(0, max_decay)
    left.set_xlabel(r"propagating: $\mathrm{Re}\,k\,h/\pi$")
    right.set_xlabel(
        r"evanescent: $\mathrm{Im}\,k\,h/\pi$ (amplitude $\times\,e^{-\pi x}$ per layer)"
    )
    left.set_ylabel(ylabel)
    for ax in axes:
        ax.set_ylim(f.min(), f.max())
    place_legend(left, ncol=4, markerscale=3)
    place_legend(right, ncol=1, markerscale=1.5)


def plot_transmission(
    results: Sequence[Transmission],
    ax: Axes,
    unit: str = "normalized",
    omega_ref: float | None = None,
    floor: float = 1e-14,
    title: str | None = None,
    legend: bool = True,
) -> None:
    """Transmission ``T`` (log scale, clipped at ``floor``) against frequency, one line
    per result (e.g. one per number of layers); ``legend`` inside the axes, lower left."""
    import matplotlib.pyplot as plt

    colours = plt.get_cmap("viridis")(np.linspace(0, 0.85, max(1, len(results))))
    ylabel = ""
    for t, c in zip(results, colours, strict=True):
        x, ylabel = frequency_axis(t.omega, unit, omega_ref)
        ax.semilogy(
            x, np.clip(t.transmission, floor, None), color=c, lw=1.1, label=f"N = {t.n_layers}"
        )
    ax.set_xlabel(ylabel)
    ax.set_ylabel(r"transmission $T$")
    ax.set_ylim(floor, None)
    ax.grid(True, which="major", alpha=0.3)
    if title:
        ax.set_title(title, fontsize="medium")
    if legend:
        ax.legend(loc="lower left", fontsize="small", ncol=min(4, len(results)))
