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
from .bands import frequency_axis

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..bands import BandStructure
    from ..continuum import ContinuumModel, LongWavelength
    from ..crystal import GranularCrystal

__all__ = ["overlay_models", "overlay_long_wave", "MODEL_STYLES", "long_wave_curves"]

#: Line styles of the continuum models (colour-blind safe).
MODEL_STYLES = {
    "classical": {"color": "#999999", "ls": (0, (1, 1)), "lw": 1.4},
    "cosserat": {"color": "#0072B2", "ls": "--", "lw": 1.5},
    "enhanced": {"color": "#D55E00", "ls": "-.", "lw": 1.5},
    "second-gradient": {"color": "#009E73", "ls": ":", "lw": 1.8},
}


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

    Unstable branches (``omega^2 < 0``) are not drawn where unstable; the legend marks
    such a model with "(unstable at large k)".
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
        omega = np.where(sol.unstable, np.nan, sol.omega)
        y, _ = frequency_axis(omega, unit, ref)
        style = dict(MODEL_STYLES.get(mod.name, {"color": "k", "ls": "--"}))
        style.update((styles or {}).get(mod.name, {}))
        label = mod.title + (" (unstable at large k)" if sol.unstable.any() else "")
        first = None
        for b in range(y.shape[1]):
            for seg in np.split(np.arange(len(x)), breaks):
                (line,) = ax.plot(
                    x[seg], y[seg, b], **style, label=label if first is None else None
                )
                first = first or line
        handles.append(first)
    if legend:
        ax.legend(loc="best", fontsize="small")
    return handles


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
        "discrete": {"color": "#CC0000", "ls": "--", "lw": 1.3},
        "cosserat": {"color": "#0072B2", "ls": "none", "marker": ".", "ms": 3},
        "enhanced": {"color": "#D55E00", "ls": "none", "marker": ".", "ms": 3},
    }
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
                for b in range(y.shape[1]):
                    ax.plot(x[sel], y[:, b], **style, label=lab if b == 0 else None)
                labelled.add(name)
    if legend:
        ax.legend(loc="best", fontsize="small")
