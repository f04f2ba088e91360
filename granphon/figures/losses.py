"""Figures of damped crystals (issue 12, docs/losses.md).

* ``losses_damped_bands.png`` -- the paper's FCC crystal of 2 mm glass beads
  (Hertz-Mindlin at 2 mN) with LAMMPS's ``coeff_restitution`` damping at restitution
  ``e = 0.9`` and tangential damping ``x_gamma_t = 1`` (:mod:`granphon.restitution`),
  along Gamma-X-W-K-Gamma-L-U-W-L-K: the real part of ``complex_omega`` normalised by
  the longitudinal cut-off, coloured by the quality factor ``Q`` on a log scale.
"""

from __future__ import annotations

import os

from ..contacts import HertzMindlin
from ..io.output import check_output_paths
from ..paper import DENSITY, DIAMETER, POISSON, STATIC_FORCE, YOUNG

__all__ = ["LOSS_FIGURES", "RESTITUTION", "loss_figures", "damped_paper_crystal"]

#: Files written by :func:`loss_figures`.
LOSS_FIGURES = ("losses_damped_bands.png",)

#: Coefficient of restitution of the figure's glass beads (dimensionless).
RESTITUTION = 0.9

#: The figure's k-path (ASE's FCC points in the paper's orientation).
PATH = "GXWKGLUWLK"


def damped_paper_crystal(restitution: float = RESTITUTION, tangential_damping: float = 1.0):
    """The paper's FCC crystal of glass beads with LAMMPS's ``coeff_restitution``
    dashpots (restitution in (0, 1], ``x_gamma_t`` dimensionless)."""
    from ..build import fcc
    from ..crystal import GranularCrystal

    law = HertzMindlin(
        YOUNG,
        POISSON,
        STATIC_FORCE,
        restitution=restitution,
        tangential_damping=tangential_damping,
    )
    return GranularCrystal(fcc(DIAMETER, DENSITY), law)


def _damped_bands_figure(path: str) -> str:
    import matplotlib.pyplot as plt

    from ..plotting import save_figure
    from ..plotting.losses import plot_damped_bands

    crystal = damped_paper_crystal()
    bs = crystal.band_structure(PATH, 400)
    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    plot_damped_bands(crystal, bs, ax, unit="normalized")
    eta = crystal.contacts.eta_n[0]
    ax.set_title(
        f"FCC glass beads, restitution e = {RESTITUTION} (LAMMPS coeff_restitution): "
        f"$\\eta_n = \\eta_s$ = {eta:.3g} N s/m",
        fontsize="small",
    )
    save_figure(fig, path)
    return path


def loss_figures(outdir: str | os.PathLike, force: bool = False) -> list[str]:
    """Write :data:`LOSS_FIGURES` into ``outdir`` (checked before any work)."""
    paths = check_output_paths([os.path.join(outdir, n) for n in LOSS_FIGURES], force)
    return [_damped_bands_figure(os.fspath(p)) for p in paths]
