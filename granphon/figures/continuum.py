"""The continuum figures of docs/: the paper's Cosserat and enhanced micropolar
comparisons (figCossdispersion, figcosseratdispersionCOH, Sec. VII), and beyond.

Written by :func:`make_figures` (and ``granphon figures``).
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from ..io.output import check_output_paths
from ..paper import paper_crystal

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["make_figures", "CONTINUUM_FIGURES"]

#: The paper's contact cases: frictional, and G_B = K_N a^2 r, G_T = K_S a^2 r.
CASES = (
    ("frictional", 0.0),
    (r"$G_B = K_N a^2/10$, $G_T = K_S a^2/10$", 0.1),
    (r"$G_B = K_N a^2$, $G_T = K_S a^2$", 1.0),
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
        plot_bands(bs, ax, unit="normalized", omega_ref=ref, color_by=None, linewidth=1.4)
        overlay_models(ax, bs, [model(name, cr)], unit="normalized", omega_ref=ref, legend=False)
        overlay_long_wave(
            ax, bs, cr, names=("discrete", name), unit="normalized", omega_ref=ref, legend=False
        )
        ax.plot([], [], "k-", label="discrete")
        ax.set_title(title, fontsize="medium")
        ax.set_xticks(ax.get_xticks(), [r"$\Gamma$", r"X  ($k_x a = \pi\sqrt{2}$)"])
        ax.set_ylim(0, 1.05 * max(ax.get_ylim()[1], 1.6))
        ax.set_xlabel(r"wave vector $k_x$ along $\Gamma$-X")
    axes[0].legend(loc="lower right", fontsize="small")
    fig.suptitle(
        f"FCC along x: discrete (black) vs {model(name, paper_crystal()).title} model; "
        r"frequencies normalised by $\omega_L^c = \sqrt{8(K_N+K_S)/m}$",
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
    fig, ax = plt.subplots(figsize=(10, 5))
    plot_bands(bs, ax, unit="normalized", color_by=None, linewidth=1.3)
    overlay_models(
        ax, bs, [model(n, cr) for n in MODELS if n != "classical"], unit="normalized", legend=False
    )
    ax.plot([], [], "k-", label="discrete")
    ax.legend(loc="upper right", fontsize="small")
    ax.set_ylim(0, 2.0)
    ax.set_title(
        r"FCC, $G_B = K_N a^2/10$, $G_T = K_S a^2/10$: discrete bands and the "
        "micropolar models on the full path",
        fontsize="medium",
    )
    fig.tight_layout()
    return fig


def _directions_figure() -> Figure:
    import matplotlib.pyplot as plt

    from ..continuum import long_wavelength

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    setups = (
        (
            "fcc",
            "FCC: x (normal to square layers) to y (in-layer neighbour)",
            lambda t: (np.cos(t), np.sin(t), 0.0),
        ),
        ("bcc", "BCC: [100] to [110]", lambda t: (np.cos(t), np.sin(t), 0.0)),
        ("hcp", "HCP: a axis (x) to c axis (z)", lambda t: (np.cos(t), 0.0, np.sin(t))),
    )
    theta = np.linspace(0, np.pi / 2, 31)
    for ax, (lat, title, d) in zip(axes, setups, strict=True):
        cr = paper_crystal(lattice=lat)
        rows = {m: [] for m in ("discrete", "enhanced", "cosserat")}
        for t in theta:
            lw = long_wavelength(cr, d(t), models=("enhanced", "cosserat"))
            for m in rows:
                rows[m].append([320 * b.beta for b in lw.branches[m][3:]])
        deg = np.degrees(theta)
        for b in range(3):
            ax.plot(
                deg,
                np.array(rows["discrete"])[:, b],
                "k-",
                lw=1.5,
                label="discrete" if b == 0 else None,
            )
            ax.plot(
                deg[::2],
                np.array(rows["enhanced"])[::2, b],
                "o",
                color="#D55E00",
                ms=4,
                mfc="none",
                label="enhanced micropolar" if b == 0 else None,
            )
            ax.plot(
                deg,
                np.array(rows["cosserat"])[:, b],
                "--",
                color="#0072B2",
                label="Cosserat" if b == 0 else None,
            )
        ax.set_title(title, fontsize="medium")
        ax.set_xlabel("direction angle (degrees)")
        ax.set_ylabel(r"$320\,\beta$ in $\omega \approx \omega_0 (1 + \beta (ka)^2)$")
        ax.axhline(0, color="0.8", lw=0.8, zorder=0)
    axes[0].legend(loc="best", fontsize="small")
    fig.suptitle(
        "Curvature of the three rotational branches at k -> 0 (frictional, paper's glass beads)",
        y=1.0,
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
