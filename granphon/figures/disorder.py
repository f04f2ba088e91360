"""Figures of the paper's open question: does the enhanced model suffice for disordered
packings (issue 11, docs/disorder.md)?

* ``disorder_sk_maps.png`` -- S(k, omega) of L, T and R plane-wave probes along x on a
  polydisperse supercell of the paper's FCC at spreads 0, 1e-6, 1e-5, 3e-5, 1e-4, 1e-3, with
  the ordered crystal's bands (white) and the enhanced micropolar model with the
  supercell's relaxed tensors (cyan dashed) overlaid;
* ``disorder_cutoff.png`` -- the coherent cut-off wavenumber versus spread for L, T, R;
* ``disorder_longwave.png`` -- long-wave speeds and curvature of the disordered
  packing (fits to the S peaks) against the enhanced model's;
* ``disorder_summary.md`` -- the numbers behind them.

The supercell (default 64 x 4 x 4 layer cells, 1024 beads) and the Lanczos steps are
arguments: ``granphon figures`` uses the defaults (about four minutes on one core).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from ..disorder import SPREADS, STUDY_POLARIZATIONS, DisorderPoint, disorder_point
from ..disorder import longitudinal_cutoff as omega_c
from ..io.output import check_output_paths
from ..paper import DIAMETER

__all__ = ["DISORDER_FIGURES", "DISORDER_SUMMARY", "disorder_figures"]

#: Files written by :func:`disorder_figures`.
DISORDER_FIGURES = ("disorder_sk_maps.png", "disorder_cutoff.png", "disorder_longwave.png")
#: The table written with them.
DISORDER_SUMMARY = "disorder_summary.md"

_ZERO_AT = 1e-7  # where spread 0 sits on the log axes
_COLORS = {"L": "#0072B2", "T": "#E69F00", "R": "#009E73"}


def _k_x() -> float:
    """|k| of the X point along x of the paper's FCC, rad/m."""
    return np.pi * np.sqrt(2) / DIAMETER


def _ordered_bands(k: np.ndarray) -> np.ndarray:
    """The ordered crystal's six bands at ``k`` (n_k, 6), rad/s."""
    from ..build import fcc
    from ..crystal import GranularCrystal
    from ..paper import DENSITY, paper_glass

    return GranularCrystal(fcc(DIAMETER, DENSITY), paper_glass()).omega(k)


def _row_limits(bands: np.ndarray, pol: str) -> tuple[float, float]:
    """Frequency window (units of omega_L^c) of a row of maps."""
    b = bands / omega_c()
    if pol == "R":
        top = b[:, 3:]
        return 0.9 * top.min(), 1.03 * top.max()
    return 0.0, 1.15 * b[:, :3].max()


def _plot_maps(points: Sequence[DisorderPoint], path: str) -> None:
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    wc = omega_c()
    bands = _ordered_bands(points[0].k)
    fig, axes = plt.subplots(
        3, len(points), figsize=(3.2 * len(points), 9.0), squeeze=False, layout="constrained"
    )
    kk = points[0].k[:, 0] / _k_x()
    for row, pol in enumerate(STUDY_POLARIZATIONS):
        lo, hi = _row_limits(bands, pol)
        grid = np.linspace(lo, hi, 600)
        for col, pt in enumerate(points):
            ax = axes[row, col]
            S = pt.measure.evaluate(grid * wc, pt.fits[pol].broadening)[row] * wc
            top = S.max()
            mesh = ax.pcolormesh(
                kk, grid, S.T, norm=LogNorm(top * 1e-3, top), cmap="magma", shading="nearest"
            )
            for b in bands.T / wc:
                ax.plot(kk, b, color="white", lw=0.7, alpha=0.8)
            model = pt.model_omega / wc
            for b in model.T:
                stable = np.where(b > 0, b, np.nan)
                ax.plot(kk, stable, color="cyan", lw=1.0, ls="--")
            ax.set_ylim(lo, hi)
            ax.set_xlim(0, kk[-1] + 0.5 * kk[0])
            if row == 0:
                ax.set_title(f"spread {pt.spread:g} ({pt.method})", fontsize=10)
            if row == 2:
                ax.set_xlabel("k / k_X  (along x)")
            if col == 0:
                ax.set_ylabel(f"{pol} probe:  omega / omega_L^c")
        fig.colorbar(mesh, ax=axes[row, :].tolist(), label="S omega_L^c (log)", shrink=0.9)
    handles = [
        axes[0, 0].plot([], [], color="0.5", lw=1.0, label="ordered crystal's bands")[0],
        axes[0, 0].plot([], [], color="cyan", ls="--", label="enhanced model, relaxed tensors")[0],
    ]
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=9)
    fig.suptitle(
        f"S(k, omega) of plane-wave probes, polydisperse FCC of {points[0].n_beads} beads "
        f"(omega_L^c = {wc / (2 * np.pi) / 1e3:.1f} kHz)"
    )
    fig.get_layout_engine().set(rect=(0, 0.04, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _spread_axis(ax, points) -> np.ndarray:
    x = np.array([p.spread if p.spread > 0 else _ZERO_AT for p in points])
    ax.set_xscale("log")
    ax.set_xticks(x, ["0" if p.spread == 0 else f"{p.spread:g}" for p in points])
    ax.set_xlabel("spread of the diameters (relative standard deviation)")
    return x


def _plot_cutoff(points: Sequence[DisorderPoint], path: str) -> None:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    x = _spread_axis(ax, points)
    for pol in STUDY_POLARIZATIONS:
        kc = np.array([p.fits[pol].cutoff for p in points]) / _k_x()
        alive = np.isnan(kc)
        ax.plot(x, np.where(alive, 1.0, kc), "-", color=_COLORS[pol], label=pol)
        ax.plot(x[~alive], kc[~alive], "o", color=_COLORS[pol])
        ax.plot(x[alive], np.ones(alive.sum()), "^", mfc="none", color=_COLORS[pol])
    ax.plot([], [], "^", mfc="none", color="0.4", label="coherent up to X (no cut-off)")
    ax.set_ylim(0, 1.08)
    ax.set_ylabel("coherent cut-off k_c / k_X")
    ax.set_title(
        "where the coherent wave dies (k l < 1, or weight < 1/2 of the ordered)", fontsize=10
    )
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _plot_longwave(points: Sequence[DisorderPoint], path: str) -> None:
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    x = _spread_axis(ax1, points)
    _spread_axis(ax2, points)
    for pol, col in (("L", 2), ("T", 0)):
        c = _COLORS[pol]
        ax1.plot(x, [p.longwave[pol][0] for p in points], "o", color=c, label=f"{pol}: S peaks")
        ax1.plot(
            x,
            [p.model_speeds[col] for p in points],
            "-",
            color=c,
            label=f"{pol}: enhanced model (exact)",
        )
        ax2.plot(
            x,
            [p.longwave[pol][1] / DIAMETER**2 for p in points],
            "o",
            color=c,
            label=f"{pol}: S peaks",
        )
        ax2.plot(
            x,
            [p.longwave[f"model {pol}"][1] / DIAMETER**2 for p in points],
            "--",
            color=c,
            label=f"{pol}: enhanced model",
        )
    ax1.set_ylabel("long-wave speed c along x (m/s)")
    ax2.set_ylabel("curvature b / a^2 in omega / k = c (1 - b k^2)")
    ax1.legend(fontsize=8)
    ax2.legend(fontsize=8)
    ax1.set_title("speeds: fit on the 4 smallest k of the supercell", fontsize=10)
    ax2.set_title("curvature: same fit", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def summary_markdown(points: Sequence[DisorderPoint]) -> str:
    """The numbers of the figures as a Markdown table."""
    kx = _k_x()
    lines = [
        f"Polydisperse FCC along x, {points[0].n_beads} beads; cut-offs in units of k_X; "
        "speeds in m/s (S-peak fit / enhanced model exact); curvature b / a^2 "
        "(S-peak fit / model fit).",
        "",
        "| spread | method | k_c L | k_c T | k_c R | c_L | c_T | b_L / a^2 | b_T / a^2 |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for p in points:
        kc = [p.fits[q].cutoff / kx for q in STUDY_POLARIZATIONS]
        kc_s = ["none" if np.isnan(v) else f"{v:.3f}" for v in kc]
        cl, ct = p.longwave["L"][0], p.longwave["T"][0]
        bl, bt = (p.longwave[q][1] / DIAMETER**2 for q in ("L", "T"))
        ml, mt = (p.longwave[f"model {q}"][1] / DIAMETER**2 for q in ("L", "T"))
        lines.append(
            f"| {p.spread:g} | {p.method} | {' | '.join(kc_s)} | {cl:.1f} / "
            f"{p.model_speeds[2]:.1f} | {ct:.1f} / {p.model_speeds[0]:.1f} | {bl:.4f} / {ml:.4f} "
            f"| {bt:.4f} / {mt:.4f} |"
        )
    return "\n".join(lines) + "\n"


def disorder_figures(
    outdir: str | os.PathLike,
    force: bool = False,
    *,
    spreads: Sequence[float] = SPREADS,
    cells: tuple[int, int, int] = (64, 4, 4),
    steps: int = 150,
    progress: bool = False,
) -> list[str]:
    """Write :data:`DISORDER_FIGURES` and :data:`DISORDER_SUMMARY` into ``outdir``.

    Parameters
    ----------
    outdir : str or path
        Existing directory.
    force : bool
        Ignored (existing files are overwritten), as :func:`granphon.figures.make.make_all`.
    spreads : sequence of float
        Relative standard deviations of the diameters.
    cells : (int, int, int)
        Layer cells of the supercell along x, y, z (64 along x: 32 k up to X).
    steps : int
        Lanczos steps per probe.
    progress : bool
        tqdm bar over the spreads.

    Returns
    -------
    list of str
        The written paths.
    """
    from tqdm.auto import tqdm

    names = (*DISORDER_FIGURES, DISORDER_SUMMARY)
    paths = [str(p) for p in check_output_paths([os.path.join(outdir, n) for n in names], force)]
    ordered = disorder_point(0.0, cells, steps=steps)  # the reference of the cut-offs
    points = [
        ordered if s == 0 else disorder_point(s, cells, steps=steps, reference=ordered)
        for s in tqdm(spreads, desc="disorder spreads", disable=not progress)
    ]
    _plot_maps(points, paths[0])
    _plot_cutoff(points, paths[1])
    _plot_longwave(points, paths[2])
    with open(paths[3], "w") as fh:
        fh.write(summary_markdown(points))
    return paths
