"""Band-structure plots coloured by mode character."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GranphonError
from ..units import FREQUENCY_UNITS, convert_frequency

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..bands import BandStructure
    from ..contacts import ContactLaw

__all__ = [
    "frequency_axis",
    "plot_bands",
    "tick_text",
    "place_legend",
    "contact_title",
    "LABEL_COLORS",
    "UNITS",
]

#: Units of a plotted frequency axis: the table of :mod:`granphon.units`, and
#: ``"normalized"`` (``omega / omega_L^c``).
UNITS = (*FREQUENCY_UNITS, "normalized")

#: Colours of the paper's mode labels (Okabe-Ito, colour-blind safe), disjoint from the
#: continuum overlays of :data:`granphon.plotting.continuum.MODEL_STYLES` (black, grey,
#: green, brown).
LABEL_COLORS = {
    "L": "#0072B2",
    "TR": "#E69F00",
    "RT": "#D55E00",
    "R": "#CC79A7",
    "T": "#E69F00",
    "W": "#D55E00",
}


def frequency_axis(
    omega: ArrayLike, unit: str = "kHz", omega_ref: float | None = None
) -> tuple[np.ndarray, str]:
    """Convert angular frequencies (rad/s) to a plotted quantity.

    Parameters
    ----------
    omega : array_like, any shape
        Angular frequencies, rad/s.
    unit : {"kHz", "Hz", "rad/s", "THz", "normalized"}
        A unit of :data:`granphon.units.FREQUENCY_UNITS` (cyclic units divide by
        ``2 pi``), or ``"normalized"``: divided by ``omega_ref`` (the longitudinal
        cut-off ``omega_L^c``, paper eq. ``eqcutoffL``).
    omega_ref : float, optional
        Reference angular frequency (rad/s), required for ``"normalized"``.

    Returns
    -------
    values : ndarray, same shape as ``omega``
    ylabel : str
    """
    if unit == "normalized":
        if omega_ref is None or not np.isfinite(omega_ref) or omega_ref <= 0:
            raise GranphonError("normalized frequencies need a positive omega_ref (rad/s)")
        return np.asarray(omega, float) / omega_ref, normalized_label(omega_ref)
    if unit not in FREQUENCY_UNITS:
        raise GranphonError(f"unknown frequency unit {unit!r}: use one of {', '.join(UNITS)}")
    if unit == "rad/s":
        return convert_frequency(omega, unit), r"angular frequency $\omega$ (rad/s)"
    return convert_frequency(omega, unit), f"frequency $f$ ({unit})"


def normalized_label(omega_ref: float) -> str:
    """Axis label of ``omega / omega_L^c`` that defines ``omega_L^c`` and gives its value."""
    khz = omega_ref / (2e3 * np.pi)
    return (
        r"$\omega / \omega_L^c$" + "\n"
        rf"($\omega_L^c$ = top of the L branch = $2\pi \times {khz:.1f}$ kHz)"
    )


def place_legend(ax: Axes, ncol: int = 2, **kwargs):
    """The legend of a granphon figure, outside the data: below the axes (clear of a
    colour bar on the right), collecting every labelled artist of ``ax``."""
    kwargs.setdefault("fontsize", "small")
    return ax.legend(
        loc="upper center",
        bbox_to_anchor=(0.5, -0.13),
        ncol=ncol,
        frameon=False,
        **kwargs,
    )


def contact_title(lattice: str, contact: ContactLaw) -> str:
    """A legible title for a packing and its contact law: ``fcc: k_n = 205.1 kN/m,
    ...`` (stiffnesses in kN/m, rolling/twisting in N m/rad in mathtext powers of ten)."""
    if not hasattr(contact, "k_n"):
        raise GranphonError(
            f"contact_title needs a law with k_n, k_s, g_b, g_t (a LinearContact), got "
            f"{type(contact).__name__}: a crystal built from a contact table (contact None) "
            "has per-contact stiffnesses; write its title from crystal.contacts.k_n etc."
        )

    def power(v: float) -> str:
        if v == 0:
            return "0"
        e = int(np.floor(np.log10(abs(v))))
        return rf"{v / 10**e:.3g} \times 10^{{{e}}}"

    return (
        rf"{lattice}: $k_n$ = {contact.k_n / 1e3:.1f} kN/m, $k_s$ = {contact.k_s / 1e3:.1f} kN/m,"
        rf" $g_b$ = ${power(contact.g_b)}$, $g_t$ = ${power(contact.g_t)}$ N m/rad"
    )


def tick_text(label: str) -> str:
    """Special-point label for an axis (``G`` -> Gamma)."""
    return "|".join(r"$\Gamma$" if p in ("G", "Gamma") else p for p in label.split("|"))


def _merged_ticks(ticks, labels):
    pos, text = [], []
    for x, lab in zip(ticks, labels, strict=True):
        if pos and abs(x - pos[-1]) < 1e-12 * max(1.0, abs(x)):
            if lab != text[-1].split("|")[-1]:
                text[-1] = text[-1] + "|" + lab
            continue
        pos.append(x)
        text.append(lab)
    return pos, [tick_text(t) for t in text]


def _weights(color_by, color_label, shape, norm=None) -> np.ndarray | None:
    """``color_by`` as an array of weights (n_k, n_bands) in [0, 1], or None for a name."""
    if color_by is None or isinstance(color_by, str):
        if color_by not in ("character", "label", None):
            raise GranphonError(
                f"unknown color_by {color_by!r}: use 'character', 'label', None or an array "
                "of weights (n_k, n_bands)"
            )
        return None
    try:
        w = np.asarray(color_by, float)
    except (TypeError, ValueError):
        w = np.zeros(0)
    if w.shape != shape:
        raise GranphonError(
            f"color_by weights must have the band structure's shape {shape} (n_k, n_bands), "
            f"got {np.shape(color_by)}: compute them from its own modes, e.g. "
            "surface_weight(crystal, bs)"
        )
    tol = 1e-9
    if norm is not None:  # values on the norm's own scale (e.g. quality factors, log)
        if not np.all(np.isfinite(w)):
            raise GranphonError("color_by values must be finite (clip them to the colour scale)")
    elif not np.all(np.isfinite(w)) or w.min() < -tol or w.max() > 1 + tol:
        raise GranphonError("color_by weights must be finite and in [0, 1]")
    if not color_label:
        raise GranphonError(
            "color_label is required with an array color_by: name the weight for the "
            "colour bar, e.g. color_label='surface weight (2 outer planes)'"
        )
    return w if norm is not None else np.clip(w, 0.0, 1.0)


def plot_bands(
    bs: BandStructure,
    ax: Axes | None = None,
    unit: str = "kHz",
    omega_ref: float | None = None,
    color_by: str | ArrayLike | None = "character",
    linewidth: float = 1.6,
    colorbar: bool = True,
    legend: bool = True,
    color: str = "k",
    color_label: str | None = None,
    cmap: str = "viridis",
    norm: object | None = None,
):
    """Draw a :class:`~granphon.bands.BandStructure`.

    Parameters
    ----------
    bs : BandStructure
    ax : matplotlib Axes, optional
    unit : {"kHz", "Hz", "rad/s", "normalized"}
        Frequency axis (see :func:`frequency_axis`); ``normalized`` uses
        ``omega_ref`` or, by default, ``bs.omega_ref`` (the longitudinal cut-off).
    color_by : {"character", "label", None} or array_like (n_k, n_bands)
        ``character`` colours each point by its rotational fraction of the kinetic
        energy (0 = pure translation, 1 = pure rotation); ``label`` by the paper's
        labels L, TR, RT, R; ``None`` draws plain lines in ``color``.  An array gives
        one weight in [0, 1] per point and band, in the band structure's own (connected)
        band order, e.g. ``granphon.localisation.surface_weight(crystal, bs)`` (the
        band structure carries its eigenvectors, so the weights follow the bands).
    color_label : str, optional
        Colour-bar label of an array ``color_by`` (required then), e.g.
        ``"surface weight (2 outer planes)"``.
    cmap : str
        Matplotlib colour map of an array ``color_by`` (default ``viridis``).
    norm : matplotlib.colors.Normalize, optional
        Colour scale of an array ``color_by`` whose values are not weights in [0, 1],
        e.g. ``LogNorm(1, 1e3)`` for quality factors (default: linear on [0, 1]).
    legend : bool
        Draw the legend below the axes (:func:`place_legend`): the discrete bands'
        entry (one per label with ``color_by="label"``) and every labelled artist
        already on ``ax``.  Overlays drawn later call :func:`place_legend` again.

    Returns
    -------
    ax : matplotlib Axes
    """
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4.5))
    ref = bs.omega_ref if omega_ref is None else omega_ref
    y, ylabel = frequency_axis(bs.omega, unit, ref)
    x = bs.distance
    # segment i joins point i and i+1, unless there is a jump (equal distance)
    joined = np.diff(x) > 0
    weights = _weights(color_by, color_label, y.shape, norm)
    scale = plt.Normalize(0, 1) if norm is None else norm
    if weights is not None:
        color_by = "weights"
    cmap = plt.get_cmap(cmap if weights is not None else "coolwarm")
    for b in range(y.shape[1]):
        seg = np.stack([np.stack([x[:-1], y[:-1, b]], 1), np.stack([x[1:], y[1:, b]], 1)], 1)
        seg = seg[joined]
        if color_by in ("character", "weights"):
            rot = weights[:, b] if weights is not None else 1.0 - bs.translational[:, b]
            c = 0.5 * (rot[:-1] + rot[1:])[joined]
            lc = LineCollection(seg, cmap=cmap, norm=scale, linewidth=linewidth)
            lc.set_array(c)
        elif color_by == "label":
            lab = bs.labels[:-1, b][joined]
            lc = LineCollection(
                seg, colors=[LABEL_COLORS.get(s, "k") for s in lab], linewidth=linewidth
            )
        else:
            lc = LineCollection(seg, colors=color, linewidth=linewidth)
        ax.add_collection(lc)
    ax.set_xlim(x[0], x[-1])
    top = np.nanmax(y) if np.isfinite(np.nanmax(y)) else 1.0
    ax.set_ylim(0, 1.05 * top)
    pos, text = _merged_ticks(bs.ticks, bs.tick_labels)
    ax.set_xticks(pos, text)
    for p in pos[1:-1]:
        ax.axvline(p, color="0.7", lw=0.8, zorder=0)
    ax.set_xlabel(r"wave vector $\mathbf{k}$ along the path")
    ax.set_ylabel(ylabel)
    if color_by in ("character", "weights") and colorbar:
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=scale)
        cb = ax.figure.colorbar(sm, ax=ax, pad=0.02)
        cb.set_label(
            color_label if weights is not None else "rotational fraction of kinetic energy"
        )
    _legend_entries(ax, bs, color_by, cmap, color, linewidth, color_label)
    if legend:
        place_legend(ax)
    return ax


def _legend_entries(ax, bs, color_by, cmap, color, linewidth, color_label) -> None:
    """The discrete bands' legend entries of :func:`plot_bands`."""
    if color_by == "label":
        for s in ("L", "TR", "RT", "R", "T", "W"):
            if np.any(bs.labels == s):
                ax.plot([], [], color=LABEL_COLORS[s], lw=2, label=f"discrete, {s} mode")
    elif color_by == "character":
        ax.plot([], [], color=cmap(0.0), lw=2, label="discrete (colour: rotational fraction)")
    elif color_by == "weights":
        ax.plot([], [], color=cmap(0.9), lw=2, label=f"discrete (colour: {color_label})")
    else:
        ax.plot([], [], color=color, lw=linewidth, label="discrete")
