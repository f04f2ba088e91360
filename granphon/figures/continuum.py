"""The continuum figures of docs/: the paper's Cosserat and enhanced micropolar
comparisons (figCossdispersion, figcosseratdispersionCOH, Sec. VII), and beyond.

Written by :func:`make_figures` (and ``granphon figures``).
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..io.output import check_output_paths
from ..paper import paper_crystal

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..crystal import GranularCrystal

__all__ = ["make_figures", "CONTINUUM_FIGURES"]

#: The paper's contact cases: frictional, and G_B = K_N a^2 r, G_T = K_S a^2 r.
CASES = (
    ("frictional", 0.0),
    (r"$G_B = K_N a^2/10$, $G_T = K_S a^2/10$", 0.1),
    (r"$G_B = K_N a^2$, $G_T = K_S a^2$", 1.0),
)


#: The discrete bands under the continuum overlays: thick, light, behind them.
BAND_STYLE = {"color": "0.62", "linewidth": 2.6}

#: Caption line defining the normalisation of every FCC-along-x figure.
NORMALISATION = (
    r"frequencies normalised by the longitudinal cut-off at X, "
    r"$\omega_L^c = \sqrt{8(K_N+K_S)/m}$"
)


def figure_legend(fig: Figure, axes: Sequence[Axes], ncol: int = 4, y: float = -0.02) -> None:
    """One legend below all panels, with every distinct label of ``axes``."""
    seen = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(lab, h)
    fig.legend(
        list(seen.values()),
        list(seen),
        loc="upper center",
        bbox_to_anchor=(0.5, y),
        ncol=ncol,
        frameon=False,
        fontsize="small",
    )


def _comparison(name: str, npoints: int = 200) -> Figure:
    import matplotlib.pyplot as plt

    from ..continuum import model
    from ..plotting import overlay_long_wave, overlay_models, plot_bands

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), sharey=False)
    ref = None
    for ax, (title, rel) in zip(axes, CASES, strict=True):
        cr = paper_crystal(rel=rel)
        bs = cr.band_structure("GX", npoints)
        ref = bs.omega_ref if ref is None else ref  # omega_L^c, the same in every case
        plot_bands(
            bs, ax, unit="normalized", omega_ref=ref, color_by=None, legend=False, **BAND_STYLE
        )
        overlay_models(ax, bs, [model(name, cr)], unit="normalized", omega_ref=ref, legend=False)
        overlay_long_wave(
            ax, bs, cr, names=("discrete", name), unit="normalized", omega_ref=ref, legend=False
        )
        ax.set_title(title, fontsize="medium")
        ax.set_xticks(ax.get_xticks(), [r"$\Gamma$", r"X  ($k_x a = \pi\sqrt{2}$)"])
        ax.set_ylim(0, 1.05 * max(ax.get_ylim()[1], 1.6))
        ax.set_xlabel(r"wave vector $k_x$ along $\Gamma$-X")
    figure_legend(fig, axes)
    fig.suptitle(
        f"FCC along x: discrete bands (grey) vs {model(name, paper_crystal()).title} model; "
        + NORMALISATION,
        y=1.0,
    )
    fig.tight_layout()
    return fig


def _path_figure() -> Figure:
    import matplotlib.pyplot as plt

    from ..continuum import MODELS, model
    from ..plotting import overlay_models, plot_bands

    cr = paper_crystal(rel=0.1)
    bs = cr.band_structure("GXWKGLUWLK", 300)
    fig, ax = plt.subplots(figsize=(10, 5.4))
    plot_bands(bs, ax, unit="normalized", color_by=None, legend=False, **BAND_STYLE)
    overlay_models(
        ax, bs, [model(n, cr) for n in MODELS if n != "classical"], unit="normalized", legend=False
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    ax.set_ylim(0, 2.0)
    ax.set_title(
        r"FCC, $G_B = K_N a^2/10$, $G_T = K_S a^2/10$: discrete bands (grey) and the "
        "micropolar models on the full path",
        fontsize="medium",
    )
    fig.tight_layout()
    return fig


def model_curvatures(
    crystal: GranularCrystal,
    name: str,
    directions: ArrayLike,
    qa: float = 0.02,
    relaxed: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """``beta`` of a continuum model's three optical branches (``omega ~ omega_0 (1 +
    beta (k a)^2)``) along consecutive ``directions`` (N, 3), each branch followed from
    one direction to the next by polarisation overlap (the band connection of
    :func:`granphon.bands.connect_bands`), not by sorting.

    ``beta`` is a Richardson extrapolation of ``(omega(q) - omega_0) / (omega_0 (q a)^2)``
    from ``q a`` and ``2 q a``.  Returns ``beta`` (N, 3) and the mode labels (N, 3) at
    ``q a``.  ``relaxed`` builds the model from the relaxed tensors
    (:mod:`granphon.continuum.relaxed`).
    """
    from ..bands import connect_bands
    from ..continuum import model

    mod = model(name, crystal, relaxed=relaxed)
    a = float(np.mean(crystal.diameter))
    d = np.asarray(directions, float)
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    w0 = mod.solve(np.zeros((1, 3)), warn=False).omega[0, 3:].mean()
    small, twice = (mod.solve(f * qa / a * d, warn=False) for f in (1.0, 2.0))
    order = connect_bands(small.eigenvectors[:, :, 3:])
    b1 = (small.omega[:, 3:] - w0) / (w0 * qa**2)
    b2 = (twice.omega[:, 3:] - w0) / (w0 * (2 * qa) ** 2)
    beta = (4 * b1 - b2) / 3
    take = np.take_along_axis
    return take(beta, order, 1), take(small.labels[:, 3:], order, 1)


def _end_labels(ax, x: float, ys, texts, colors, side: str = "right") -> None:
    """Branch names at one end of a panel, pushed apart so that none overlap."""
    from ..plotting.maps import spread

    unique = {}
    for y, t, c in zip(ys, texts, colors, strict=True):  # degenerate partners: one name
        unique.setdefault((t, round(float(y), 3)), (float(y), t, c))
    ys, texts, colors = zip(*unique.values(), strict=True)
    lo, hi = ax.get_ylim()
    placed = spread(np.asarray(ys, float), 0.06 * (hi - lo))
    for y, t, c in zip(placed, texts, colors, strict=True):
        ax.annotate(
            t,
            (x, y),
            xytext=(4 if side == "right" else -4, 0),
            textcoords="offset points",
            ha="left" if side == "right" else "right",
            va="center",
            fontsize=8,
            color=c,
        )


def _directions_panel(ax, lattice: str, title: str, direction) -> None:
    from ..continuum import long_wavelength
    from ..plotting.continuum import MODEL_STYLES

    theta = np.linspace(0, np.pi / 2, 31)
    deg = np.degrees(theta)
    dirs = np.array([direction(t) for t in theta])
    cr = paper_crystal(lattice=lattice)
    disc = np.array(
        [[320 * b.beta for b in long_wavelength(cr, d).branches["discrete"][3:6]] for d in dirs]
    )
    lw1 = long_wavelength(cr, dirs[-1]).branches["discrete"][3:6]
    ax.plot(deg, disc, "-", color="0.25", lw=2.2, label="discrete (sorted by value)")
    ends = [(deg[-1], disc[-1], [b.label for b in lw1], "right")]
    for name, marker in (("enhanced", "o"), ("cosserat", None)):
        beta, labels = model_curvatures(cr, name, dirs)
        st = MODEL_STYLES[name]
        title_m = "enhanced micropolar" if name == "enhanced" else "Cosserat"
        for b in range(3):
            kw = {"label": title_m if b == 0 else None, "color": st["color"]}
            if marker:
                ax.plot(deg[::2], 320 * beta[::2, b], marker, ms=4.5, mfc="none", **kw)
            else:
                ax.plot(deg, 320 * beta[:, b], ls=st["ls"], lw=st["lw"], **kw)
        if name == "cosserat":
            ends.append((deg[-1], 320 * beta[-1], [f"{s}" for s in labels[-1]], "right"))
    if lattice == "hcp":  # two beads per cell: the affine tensors miss the relaxation
        beta, _ = model_curvatures(cr, "enhanced", dirs, relaxed=True)
        color = MODEL_STYLES["enhanced"]["color"]
        for b in range(3):
            label = "enhanced, relaxed tensors (HCP)" if b == 0 else None
            ax.plot(deg[1::2], 320 * beta[1::2, b], "x", ms=5, color=color, label=label)
    ax.set_title(title, fontsize="medium")
    ax.set_xlabel("direction angle (degrees)")
    ax.set_ylabel(r"$320\,\beta$")
    ax.set_xlim(0, 90)
    ax.axhline(0, color="0.8", lw=0.8, zorder=0)
    ax.margins(y=0.1)
    for i, (x, ys, texts, side) in enumerate(ends):
        color = MODEL_STYLES["cosserat"]["color"] if i else "0.25"
        names = [t + (" (Coss.)" if i else "") for t in texts]
        _end_labels(ax, x, ys, names, [color] * 3, side)


def _directions_figure() -> Figure:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15.5, 4.6))
    setups = (
        (
            "fcc",
            "FCC: x (normal to square layers) to y (in-layer neighbour)",
            lambda t: (np.cos(t), np.sin(t), 0.0),
        ),
        ("bcc", "BCC: [100] to [110]", lambda t: (np.cos(t), np.sin(t), 0.0)),
        ("hcp", "HCP: a axis (x) to c axis (z)", lambda t: (np.cos(t), 0.0, np.sin(t))),
    )
    for ax, (lat, title, d) in zip(axes, setups, strict=True):
        _directions_panel(ax, lat, title, d)
    figure_legend(fig, axes, ncol=3)
    fig.suptitle(
        "Curvature of the three rotational branches at k -> 0 (frictional, paper's glass "
        r"beads): $\omega \approx \omega_0\,(1 + \beta\,(k a)^2)$, $a$ the bead "
        r"diameter; $320\,\beta$ is the paper's unit (FCC along x: $-11$ (RT), $-10$ (R))."
        "\nModel branches are followed by polarisation overlap between neighbouring angles; "
        "labels: mode character at 90 degrees (R: rotation about k, RT: rotation normal to k)",
        y=1.02,
        fontsize="medium",
    )
    fig.tight_layout()
    return fig


#: Files written by :func:`make_figures`, and the function drawing each.
_JOBS = (
    ("continuum_cosserat_fcc_x.png", lambda: _comparison("cosserat")),
    ("continuum_enhanced_fcc_x.png", lambda: _comparison("enhanced")),
    ("continuum_models_fcc_path.png", _path_figure),
    ("continuum_curvature_directions.png", _directions_figure),
)
CONTINUUM_FIGURES = tuple(name for name, _ in _JOBS)


def make_figures(
    outdir: str | os.PathLike = "docs/figures", progress: bool = True, force: bool = False
) -> list[str]:
    """Write the continuum figures (PNG, 200 dpi) into ``outdir``; returns the paths.

    * ``continuum_cosserat_fcc_x.png`` -- the paper's Cosserat comparison figures
      (figCossdispersion, figcosseratdispersionCOH): three contact cases;
    * ``continuum_enhanced_fcc_x.png`` -- the same for the enhanced micropolar model;
    * ``continuum_models_fcc_path.png`` -- all micropolar models on the full FCC path;
    * ``continuum_curvature_directions.png`` -- optical k^2 curvature vs direction
      (FCC, BCC, HCP), discrete vs enhanced vs Cosserat.

    Parameters
    ----------
    outdir : str or path
        Existing directory.
    progress : bool
        Show a progress bar.
    force : bool
        Overwrite existing files (checked before any work).
    """
    from tqdm.auto import tqdm

    from ..plotting import save_figure

    paths = check_output_paths([os.path.join(outdir, n) for n in CONTINUUM_FIGURES], force)
    out = []
    for path, (_, job) in tqdm(
        list(zip(paths, _JOBS, strict=True)), desc="continuum figures", disable=not progress
    ):
        out.append(save_figure(job(), path))
    return out
