"""Every figure of the paper and ``summary.md`` in one call (``granphon figures``)."""

from __future__ import annotations

import os

from ..io.output import check_output_paths
from .boundaries import BOUNDARY_FIGURES, boundary_figures
from .continuum import CONTINUUM_FIGURES, make_figures
from .losses import LOSS_FIGURES, loss_figures
from .paper import (
    DISCRETE_FIGURES,
    HERTZ_FIGURE,
    SIMULATION_FIGURES,
    discrete_figures,
    hertz_figure,
    simulation_figures,
)
from .substrates import SUBSTRATE_FIGURES, substrate_figures
from .summary import SUMMARY, summary_table
from .transmission import TRANSMISSION_FIGURES, transmission_figures

__all__ = ["make_all"]


def make_all(
    outdir: str | os.PathLike, force: bool = False, simulation: bool = True, progress: bool = True
) -> list[str]:
    """Write every figure and ``summary.md`` into ``outdir`` (which must exist).

    Parameters
    ----------
    outdir : str or path
        Existing directory.
    force : bool
        Accepted for compatibility and ignored: existing files are overwritten (the
        output names are still checked before any work,
        :func:`granphon.io.check_output_paths`).
    simulation : bool
        Also run the time-domain simulations of Figs. 4-5 and the Hertz run of
        docs/simulation.md (the slow part).
    progress : bool
        Show a progress bar.

    Returns
    -------
    list of str
        The written paths.
    """
    from tqdm.auto import tqdm

    sims = (*SIMULATION_FIGURES, HERTZ_FIGURE) if simulation else ()
    groups = (DISCRETE_FIGURES, CONTINUUM_FIGURES, BOUNDARY_FIGURES, LOSS_FIGURES)
    groups += (SUBSTRATE_FIGURES,)
    groups += (TRANSMISSION_FIGURES,)
    names = tuple(name for group in groups for name in group) + tuple(sims)
    summary = check_output_paths([os.path.join(outdir, n) for n in (*names, SUMMARY)], force)[-1]
    steps = [
        lambda: discrete_figures(outdir, force=force),
        lambda: make_figures(outdir, force=force, progress=False),
        lambda: boundary_figures(outdir, force=force),
        lambda: loss_figures(outdir, force=force),
        lambda: substrate_figures(outdir, force=force),
        lambda: transmission_figures(outdir, force=force),
    ]
    if simulation:
        steps.append(lambda: simulation_figures(outdir, force=force))
        steps.append(lambda: hertz_figure(outdir, force=force))
    paths = []
    for step in tqdm(steps, desc="paper figures", disable=not progress):
        paths += step()
    summary.write_text(summary_table())
    return paths + [str(summary)]
