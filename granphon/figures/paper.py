"""The paper's discrete-model and simulation figures (Figs. 2-5).

* ``paper_fig2_discrete_frictional.png`` -- figdiscretedispersion: discrete FCC bands
  along Gamma-X (frictional) with the long-wavelength approximations;
* ``paper_fig3_discrete_rolling.png`` -- figdiscretedispersionCOH (a, b): rolling and
  twisting resistant cases, with approximations and the frictional bands;
* ``paper_fig4{a,b,c}_simulation_{L,T,R}.png``, ``paper_fig5_simulation_rolling_T.png``
  -- figSimNonCoh (a-c) and figSimCoh: 2D-FFT maps of simulated waves with the
  branches.

Frequencies are normalised by the longitudinal cut-off ``omega_L^c = sqrt(8 (K_N +
K_S) / m)`` (eq. ``eqcutoffL``) in Figs. 2-3.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from ..io.output import check_output_paths
from ..paper import DIAMETER, ROLLING, paper_crystal

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..bands import BandStructure
    from ..crystal import GranularCrystal

__all__ = [
    "discrete_figures",
    "simulation_figures",
    "hertz_figure",
    "DISCRETE_FIGURES",
    "SIMULATION_FIGURES",
    "HERTZ_FIGURE",
]

#: Files written by :func:`discrete_figures`.
DISCRETE_FIGURES = ("paper_fig2_discrete_frictional.png", "paper_fig3_discrete_rolling.png")

#: Files written by :func:`simulation_figures`: (file, r of G_B = r K_N a^2, kick).
_SIMULATIONS = (
    ("paper_fig4a_simulation_L.png", 0.0, "L"),
    ("paper_fig4b_simulation_T.png", 0.0, "T"),
    ("paper_fig4c_simulation_R.png", 0.0, "R"),
    ("paper_fig5_simulation_rolling_T.png", 0.1, "T"),
)
SIMULATION_FIGURES = tuple(name for name, _, _ in _SIMULATIONS)

#: The large-amplitude Hertz run of docs/simulation.md (L kick of 3 cm/s, contacts open).
HERTZ_FIGURE = "simulation_hertz_L.png"


def _discrete_panel(
    ax: Axes,
    crystal: GranularCrystal,
    omega_ref: float,
    approx_style: dict,
    frictional: GranularCrystal | None = None,
) -> BandStructure:
    from ..analytic import DiscreteFCC
    from ..plotting import plot_bands
    from ..plotting.maps import spread

    bs = crystal.band_structure("GX", 300)
    plot_bands(
        bs, ax, unit="normalized", omega_ref=omega_ref, color_by=None, linewidth=1.5, legend=False
    )
    kx = np.abs(bs.kpts[:, 0])
    cf = DiscreteFCC.from_crystal(crystal)
    approx = cf.long_wave_dispersion(kx)
    keep = kx * DIAMETER < 2.2
    ends = []
    for i, (lab, w) in enumerate(approx.items()):
        ax.plot(
            bs.distance[keep],
            w[keep] / omega_ref,
            **approx_style,
            label="long-wavelength approximation" if i == 0 else None,
        )
        ends.append((lab, w[keep][-1] / omega_ref))
    # the branch names, pushed apart where approximations end close together (R, RT)
    top = max(ax.get_ylim()[1], max(y for _, y in ends))
    placed = spread([y for _, y in ends], 0.06 * top)
    for (lab, _), y in zip(ends, placed, strict=True):
        ax.annotate(
            lab,
            (bs.distance[keep][-1], y),
            fontsize=8,
            color=approx_style["color"],
            xytext=(5, 0),
            textcoords="offset points",
            va="center",
        )
    if frictional is not None:
        fb = frictional.band_structure("GX", 300)
        for b in range(fb.n_bands):
            ax.plot(
                fb.distance,
                fb.omega[:, b] / omega_ref,
                "--",
                color="#0072B2",
                lw=1.0,
                zorder=1,
                label="frictional (discrete)" if b == 0 else None,
            )
    ax.set_xticks([0, bs.distance[-1]], [r"$\Gamma$", "X"])
    ax.set_xlabel(r"wave vector $k_x$, $\Gamma$ ($k_x = 0$) to X ($k_x = \pi\sqrt{2}/a$)")
    ax.set_ylim(0, None)
    return bs


def discrete_figures(outdir: str | os.PathLike, force: bool = False) -> list[str]:
    """The paper's Figs. figdiscretedispersion and figdiscretedispersionCOH (a, b).

    Parameters
    ----------
    outdir : str or path
        Existing directory; the files are :data:`DISCRETE_FIGURES`.
    force : bool
        Overwrite existing files (checked before any work).

    Returns
    -------
    list of str
        The written paths.
    """
    import matplotlib.pyplot as plt

    from ..analytic import DiscreteFCC
    from ..plotting import save_figure
    from ..plotting.bands import place_legend
    from .continuum import figure_legend

    fig2, fig3 = check_output_paths([os.path.join(outdir, n) for n in DISCRETE_FIGURES], force)
    friction = paper_crystal()
    ref = DiscreteFCC.from_crystal(friction).cutoffs()["L"]
    fig, ax = plt.subplots(figsize=(6.2, 4.6))
    _discrete_panel(ax, friction, ref, {"color": "#CC0000", "ls": "--", "lw": 1.2})
    ax.set_title(
        r"FCC along x, frictional, $\nu = 0.3$: $\Delta_K = K_S/K_N \simeq 0.82$",
        fontsize="medium",
    )
    place_legend(ax)
    paths = [save_figure(fig, fig2)]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for ax, (tag, rel) in zip(axes, ROLLING, strict=True):
        _discrete_panel(
            ax,
            paper_crystal(rel=rel),
            ref,
            {"color": "#CC0000", "ls": ":", "lw": 1.6},
            frictional=friction,
        )
        frac = "/10" if rel == 0.1 else ""
        ax.set_title(f"({tag}) $G_B = K_N a^2{frac}$, $G_T = K_S a^2{frac}$", fontsize="medium")
    figure_legend(fig, axes, ncol=3, y=0.0)
    fig.suptitle(
        r"FCC along x, rolling and twisting resistant contacts ($\Delta_K = K_S/K_N \simeq "
        r"0.82$, $a$ the bead diameter)",
        fontsize="medium",
    )
    fig.tight_layout()
    paths.append(save_figure(fig, fig3))
    return paths


def simulation_figures(
    outdir: str | os.PathLike, n_layers: int = 200, n_samples: int = 2048, force: bool = False
) -> list[str]:
    """The paper's simulation maps figSimNonCoh (a-c) and figSimCoh, by default at the
    paper's size (200 layers of 4x4 beads, 2048 samples every 1e-6 s).

    Parameters
    ----------
    outdir : str or path
        Existing directory; the files are :data:`SIMULATION_FIGURES`.
    n_layers, n_samples : int
        Supercell length (layers) and number of time samples.
    force : bool
        Overwrite existing files (checked before any work).

    Returns
    -------
    list of str
        The written paths.
    """
    import matplotlib.pyplot as plt

    from ..plotting import plot_simulation, save_figure
    from ..simulate import wave_propagation

    files = check_output_paths([os.path.join(outdir, n) for n in SIMULATION_FIGURES], force)
    paths = []
    for path, (_, rel, excitation) in zip(files, _SIMULATIONS, strict=True):
        result = wave_propagation(
            paper_crystal(rel=rel),
            excitation,
            n_layers=n_layers,
            n_samples=n_samples,
            sample_dt=1e-6,
        )
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        case = "frictional" if rel == 0 else r"$G_B = K_N a^2/10$, $G_T = K_S a^2/10$"
        plot_simulation(
            result,
            ax=ax,
            title=f"FCC along x, {excitation} kick, {result.supercell.n_beads} beads, {case}",
        )
        paths.append(save_figure(fig, path))
    return paths


def hertz_figure(
    outdir: str | os.PathLike, n_layers: int = 200, n_samples: int = 2048, force: bool = False
) -> list[str]:
    """``simulation_hertz_L.png`` (docs/simulation.md): the paper's crystal with the
    Hertz normal force around the static overlap, L kick of 3 cm/s (the contacts open),
    its 2D-FFT map averaged over 2x2 bins (the broadband map's side lobes otherwise
    alternate bin by bin, a moire).  Same as ``granphon simulate fcc --excitation L
    --nonlinear --amplitude 3e-2``.  Returns the written path in a list."""
    import matplotlib.pyplot as plt

    from ..contacts import HertzMindlin
    from ..paper import POISSON, STATIC_FORCE, YOUNG
    from ..plotting import plot_simulation, save_figure
    from ..simulate import wave_propagation

    (path,) = check_output_paths([os.path.join(outdir, HERTZ_FIGURE)], force)
    result = wave_propagation(
        paper_crystal(),
        "L",
        n_layers=n_layers,
        n_samples=n_samples,
        sample_dt=1e-6,
        amplitude=3e-2,
        nonlinear=HertzMindlin(YOUNG, POISSON, STATIC_FORCE),
        progress=False,
    )
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    title = f"FCC along x, Hertz contacts, L kick 3 cm/s, {result.supercell.n_beads} beads"
    plot_simulation(result, ax=ax, title=title, smooth=2)
    return [save_figure(fig, path)]
