"""Overlays of continuum models (and long-wavelength approximations) on band plots.

Frequencies are converted with :func:`granphon.plotting.bands.frequency_axis`
(rad/s inside; kHz/Hz or ``omega / omega_L^c`` on the axis).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..errors import GranphonError
from .bands import frequency_axis, place_legend

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..bands import BandStructure
    from ..continuum import ContinuumModel, LongWavelength
    from ..crystal import GranularCrystal

__all__ = [
    "overlay_models",
    "overlay_long_wave",
    "MODEL_STYLES",
    "OVERLAY_COLORS",
    "long_wave_curves",
    "unstable_mask",
]

#: Line styles of the continuum models: colours outside the coolwarm map of the bands
#: and disjoint from :data:`granphon.plotting.bands.LABEL_COLORS`, each with its own
#: dash pattern.
MODEL_STYLES = {
    "classical": {"color": "#777777", "ls": (0, (1, 1.5)), "lw": 1.5},
    "cosserat": {"color": "#000000", "ls": (0, (5, 2.5)), "lw": 1.4},
    "enhanced": {"color": "#1B7F3B", "ls": (0, (7, 2, 1.5, 2)), "lw": 1.6},
    "second-gradient": {"color": "#8C510A", "ls": (0, (3, 1.5, 1, 1.5, 1, 1.5)), "lw": 1.6},
}

#: Colours of the continuum overlays (for checks against the band colours).
OVERLAY_COLORS = tuple(st["color"] for st in MODEL_STYLES.values())

#: A branch steeper than this (plotted units, relative to the axes' ranges) next to an
#: unstable point belongs to the instability (omega = sqrt(omega^2) as omega^2 -> 0).
_STEEP = 4.0


def unstable_mask(x: np.ndarray, y: np.ndarray, unstable: np.ndarray) -> np.ndarray:
    """Points of one branch drawn as "unstable": where ``omega^2 < 0`` (``unstable``)
    and the near-vertical runs next to them, where ``omega`` collapses to zero.

    ``x`` (N,), ``y`` (N,) plotted values; ``unstable`` (N,) bool.
    """
    mask = np.asarray(unstable, bool).copy()
    if not mask.any() or len(x) < 2:
        return mask
    ok = np.isfinite(y)
    span_y = np.ptp(y[ok]) if ok.any() else 1.0
    slope = np.abs(np.diff(y)) * np.ptp(x) / (np.abs(np.diff(x)) * span_y + 1e-300)
    steep = np.zeros(len(x), bool)
    steep[:-1] |= slope > _STEEP
    steep[1:] |= slope > _STEEP
    for _ in range(len(x)):  # grow the unstable set through adjacent steep points
        grown = mask | (steep & _neighbours(mask))
        if (grown == mask).all():
            break
        mask = grown
    return mask


def _neighbours(mask: np.ndarray) -> np.ndarray:
    """Points next to a True point of ``mask`` (no wrap-around)."""
    out = np.zeros_like(mask)
    out[1:] |= mask[:-1]
    out[:-1] |= mask[1:]
    return out


def overlay_models(
    ax: Axes,
    bs: BandStructure,
    models: Sequence[ContinuumModel],
    unit: str = "normalized",
    omega_ref: float | None = None,
    legend: bool = True,
    styles: dict | None = None,
):
    """Draw each continuum model's ``omega(bs.kpts)`` against ``bs.distance``.

    Parameters
    ----------
    ax : matplotlib Axes
        Existing axes (typically from :func:`granphon.plotting.plot_bands`).
    bs : granphon.bands.BandStructure
        Path (``kpts`` in rad/m, ``distance`` in rad/m, ``omega_ref`` in rad/s).
    models : sequence of ContinuumModel
        E.g. ``[granphon.continuum.model("cosserat", crystal)]``.
    unit : {"normalized", "kHz", "Hz", "rad/s"}
        Frequency axis; ``normalized`` divides by ``omega_ref`` (default
        ``bs.omega_ref``, the longitudinal cut-off).
    legend : bool
        Add a legend entry per model.
    styles : dict, optional
        Per-model matplotlib line properties overriding :data:`MODEL_STYLES`.

    Returns
    -------
    list of matplotlib Line2D, one per model (the first branch's line).

    Unstable branches are clipped where ``omega^2 < 0`` and drawn thin and dotted on
    the near-vertical fall of ``omega`` to zero next to it (:func:`unstable_mask`); the
    legend marks such a model with "(dotted: unstable ...)".  The
    legend goes below the axes (:func:`~granphon.plotting.bands.place_legend`).
    """
    from .. import continuum

    ref = getattr(bs, "omega_ref", None) if omega_ref is None else omega_ref
    handles = []
    x = np.asarray(bs.distance)
    breaks = np.flatnonzero(np.diff(x) <= 0) + 1  # path jumps: do not join across
    for mod in models:
        if not isinstance(mod, continuum.ContinuumModel):
            raise GranphonError(
                f"overlay_models needs continuum models (granphon.continuum.model(name, "
                f"crystal)), got {type(mod).__name__}"
            )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", continuum.ContinuumInstabilityWarning)
            sol = mod.solve(bs.kpts, warn=False)
        y, _ = frequency_axis(np.abs(sol.omega), unit, ref)
        style = dict(MODEL_STYLES.get(mod.name, {"color": "k", "ls": "--"}))
        style.update((styles or {}).get(mod.name, {}))
        handles.append(_draw_model(ax, x, y, sol.unstable, breaks, mod.title, style))
    if legend:
        place_legend(ax)
    return handles


def _draw_model(ax, x, y, unstable, breaks, title, style):
    """Each branch of one model: solid (in its style) where stable, nothing where
    ``omega^2 < 0``, thin and dotted where ``omega`` collapses to zero next to it;
    returns the legend handle."""
    masks = [unstable_mask(x, y[:, b], unstable[:, b]) for b in range(y.shape[1])]
    shaky = any(m.any() for m in masks)
    label = title + (" (dotted: near $\\omega^2 < 0$, unstable)" if shaky else "")
    faded = {"color": style.get("color", "k"), "ls": ":", "lw": 0.9, "alpha": 0.6}
    first = None
    for b, mask in enumerate(masks):
        for seg in np.split(np.arange(len(x)), breaks):
            stable = np.where(mask[seg], np.nan, y[seg, b])
            (line,) = ax.plot(x[seg], stable, **style, label=label if first is None else None)
            first = first or line
            if mask[seg].any():
                # the unstable run joined to its stable neighbours, dotted
                near = (mask[seg] | _neighbours(mask[seg])) & ~unstable[seg, b]
                ax.plot(x[seg], np.where(near, y[seg, b], np.nan), **faded)
    return first


def long_wave_curves(lw: LongWavelength, q: np.ndarray, name: str = "discrete") -> np.ndarray:
    """Long-wavelength approximations ``c q`` (acoustic) and ``omega_0 (1 + beta
    (q a)^2)`` (optical) of one model in a :class:`~granphon.continuum.LongWavelength`;
    ``q`` (N,) rad/m -> (N, nb) rad/s."""
    q = np.abs(np.asarray(q, float))
    a = lw.diameter
    cols = []
    for b in lw.branches[name]:
        if b.kind == "acoustic":
            cols.append(b.speed * q)
        else:
            cols.append(b.omega0 * (1 + b.beta * (q * a) ** 2))
    return np.stack(cols, axis=1)


def overlay_long_wave(
    ax: Axes,
    bs: BandStructure,
    crystal: GranularCrystal,
    names: Sequence[str] = ("discrete",),
    unit: str = "normalized",
    omega_ref: float | None = None,
    qa_max: float = 1.5,
    styles: dict | None = None,
    legend: bool = True,
):
    """Draw the long-wavelength approximations (phase speed, ``omega_0 (1 + beta (ka)^2)``)
    of the discrete model and/or continuum models on every path segment that starts or
    ends at Gamma, up to ``|k| a = qa_max``.

    The coefficients come from :func:`granphon.continuum.long_wavelength` along each
    segment's direction.  ``names`` are "discrete" and/or model names.
    """
    from ..continuum import MODELS, long_wavelength

    ref = getattr(bs, "omega_ref", None) if omega_ref is None else omega_ref
    a = float(np.mean(crystal.diameter))
    kn = np.linalg.norm(bs.kpts, axis=1)
    x = np.asarray(bs.distance)
    at_gamma = np.flatnonzero(kn < 1e-9 / a)
    default = {
        "discrete": {"color": "#CC0000", "ls": (0, (4, 2)), "lw": 1.4, "zorder": 4},
    }
    for name in names:  # a model's approximation: small open markers in its colour
        color = MODEL_STYLES.get(name, {"color": "k"})["color"]
        default.setdefault(
            name,
            {"color": color, "ls": "none", "marker": "o", "ms": 3.2, "mfc": "none", "mew": 0.8},
        )
    labelled = set()
    models = [n for n in names if n != "discrete"]
    for g in at_gamma:
        for side in (slice(g, None), slice(None, g + 1)):
            idx = np.arange(len(x))[side]
            if len(idx) < 3:
                continue
            # the straight piece next to Gamma
            step = 1 if idx[0] == g else -1
            piece = [g]
            i = g + step
            while (
                0 <= i < len(x)
                and kn[i] > 0
                and (
                    len(piece) < 2
                    or np.allclose(
                        np.cross(bs.kpts[i], bs.kpts[piece[1]]), 0, atol=1e-9 * kn[i] * kn[piece[1]]
                    )
                )
                and x[i] != x[i - step]
            ):
                piece.append(i)
                i += step
            piece = np.array(piece)
            if len(piece) < 3:
                continue
            lw = long_wavelength(crystal, bs.kpts[piece[-1]], models=models)
            sel = piece[kn[piece] * a <= qa_max]
            for name in names:
                y, _ = frequency_axis(long_wave_curves(lw, kn[sel], name), unit, ref)
                style = dict(default.get(name, {"color": "k", "ls": "--"}))
                style.update((styles or {}).get(name, {}))
                title = "discrete" if name == "discrete" else MODELS[name].title
                lab = f"{title} long-wave approx." if name not in labelled else None
                every = max(1, len(sel) // 12) if style.get("ls") == "none" else 1
                for b in range(y.shape[1]):
                    ax.plot(x[sel][::every], y[::every, b], **style, label=lab if b == 0 else None)
                labelled.add(name)
    if legend:
        place_legend(ax)
