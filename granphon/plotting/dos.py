"""Density-of-states and slowness / wave-surface plots.

Frequencies are converted from rad/s only here (see
:func:`granphon.plotting.bands.frequency_axis`); the DOS is converted with them so
that its area stays the number of modes per cell (``6 n``) in the plotted unit.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import GranphonError
from .bands import LABEL_COLORS, frequency_axis

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..dos import DensityOfStates
    from ..velocity import SlownessSurface

__all__ = ["plot_dos", "plot_slowness", "SLOWNESS_KINDS"]

SLOWNESS_KINDS = ("slowness", "wave", "speed")


def _dos_label(unit: str) -> str:
    if unit == "normalized":
        return r"DOS (modes per cell per unit $\omega/\omega_L^c$)"
    return f"DOS (modes per cell per {unit})"


def plot_dos(
    dos: DensityOfStates,
    ax: Axes | None = None,
    unit: str = "kHz",
    omega_ref: float | None = None,
    split: bool = True,
    vertical: bool = False,
) -> Axes:
    """Plot a :class:`granphon.dos.DensityOfStates`.

    Parameters
    ----------
    dos : DensityOfStates
    ax : matplotlib Axes, optional
    unit : {"kHz", "Hz", "rad/s", "THz", "normalized"}
        Frequency axis (see :func:`~granphon.plotting.frequency_axis`);
        ``"normalized"`` divides by ``omega_ref`` (rad/s; the longitudinal cut-off
        ``omega_L^c = sqrt(8 (k_n + k_s) / m)`` must be given, e.g. ``bs.omega_ref``
        of the band structure).
    split : bool
        Also draw the translational and rotational parts.
    vertical : bool
        Frequency on the y axis (to stand beside a band plot).

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.0) if not vertical else (2.6, 4.8))
    x, label = frequency_axis(dos.omega, unit, omega_ref)
    top = np.max(x)
    if top <= 0:
        raise GranphonError("the DOS grid has no positive frequency to plot")
    per_unit = dos.omega[-1] / x[-1]  # d omega / d x
    curves = [("total", dos.total, "k", "-", 1.6)]
    if split:
        curves += [
            ("translational", dos.translational, LABEL_COLORS["L"], "--", 1.3),
            ("rotational", dos.rotational, LABEL_COLORS["RT"], ":", 1.6),
        ]
    for name, g, color, style, lw in curves:
        y = g * per_unit
        if vertical:
            ax.plot(y, x, style, color=color, lw=lw, label=name)
        else:
            ax.plot(x, y, style, color=color, lw=lw, label=name)
    dos_label = _dos_label(unit)
    if vertical:
        ax.set_ylabel(label)
        ax.set_xlabel(dos_label)
        ax.set_ylim(0, top)
        ax.set_xlim(left=0)
    else:
        ax.set_xlabel(label)
        ax.set_ylabel(dos_label)
        ax.set_xlim(0, top)
        ax.set_ylim(bottom=0)
    _clean_ticks(ax.xaxis)
    _clean_ticks(ax.yaxis)
    mesh = "x".join(str(m) for m in dos.mesh)
    ax.legend(title=f"{mesh} mesh, {dos.method}", fontsize="small", title_fontsize="small")
    return ax


def _clean_ticks(axis) -> None:
    """Tick labels of a DOS or frequency axis: a common power of ten (``x 10^-5``,
    ``x 10^5``) instead of ``0.000025`` or ``140000`` (Hz)."""
    from matplotlib.ticker import ScalarFormatter

    fmt = ScalarFormatter(useMathText=True)
    fmt.set_powerlimits((-2, 3))
    axis.set_major_formatter(fmt)


def plot_slowness(surface: SlownessSurface, ax: Axes | None = None, kind: str = "slowness"):
    """Polar plot of the acoustic slowness curves (or wave surface, or speeds) in the
    plane of a :class:`granphon.velocity.SlownessSurface`.

    Parameters
    ----------
    surface : SlownessSurface
    ax : matplotlib Axes, optional (Cartesian; the curves are drawn in the plane's
        coordinates ``(e1, e2)``)
    kind : {"slowness", "wave", "speed"}
        ``"slowness"``: ``n / c`` in ms/m; ``"wave"``: group-velocity (ray) surface in
        m/s (cusps show as folds); ``"speed"``: phase speed ``c(n) n`` in m/s.

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if kind not in SLOWNESS_KINDS:
        raise GranphonError(f"unknown kind {kind!r}: use one of {', '.join(SLOWNESS_KINDS)}")
    if ax is None:
        _, ax = plt.subplots(figsize=(5.2, 5.2))
    e1, e2 = surface.plane_axes
    nb = surface.phase_speed.shape[1]  # 3, or 6 with gear modes
    names = ("slow transverse", "fast transverse", "quasi-longitudinal")
    colors = (LABEL_COLORS["TR"], "#56B4E9", LABEL_COLORS["L"])
    if nb != 3:
        names = tuple(f"long-wave branch {b + 1}" for b in range(nb))
        colors = tuple(f"C{b}" for b in range(nb))
    for b in range(nb):
        if kind == "slowness":
            vec = surface.slowness[:, b] * 1e3  # ms/m
        elif kind == "wave":
            vec = surface.group_velocity[:, b]
        else:
            vec = surface.directions * surface.phase_speed[:, b, None]
        ax.plot(vec @ e1, vec @ e2, color=colors[b], lw=1.6, label=names[b])
    unit = "ms/m" if kind == "slowness" else "m/s"
    sym = {"slowness": "s", "wave": "v_g", "speed": "c"}[kind]
    ax.set_xlabel(f"${sym}$ along {_axis_name(e1)} ({unit})")
    ax.set_ylabel(f"${sym}$ along {_axis_name(e2)} ({unit})")
    ax.set_aspect("equal")
    ax.axhline(0, color="0.8", lw=0.6, zorder=0)
    ax.axvline(0, color="0.8", lw=0.6, zorder=0)
    title = {"slowness": "slowness curves", "wave": "wave (ray) surface", "speed": "phase speed"}[
        kind
    ]
    ax.set_title(f"acoustic {title}, long-wavelength limit", fontsize="medium")
    ax.legend(
        fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, frameon=False
    )
    return ax


def _axis_name(e) -> str:
    for name, ref in zip("xyz", np.eye(3), strict=True):
        if np.allclose(e, ref):
            return name
    return "(" + ", ".join(f"{v:.2f}" for v in e) + ")"
