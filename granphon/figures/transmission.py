"""Figures of finite samples: the complex band structure along the paper's FCC x and
the transmission through N layers (docs/losses.md).

* ``transmission_complex_bands.png`` -- propagating (real k) and evanescent (complex k)
  waves of the paper's frictional FCC along x at real frequency
  (:func:`granphon.transfer.complex_k`), frequency normalised by the L cut-off
  ``omega_L^c`` (eq. ``eqcutoffL``), wavenumber as ``k h / pi`` (h = a / sqrt 2);
* ``transmission_spectra.png`` -- transmission through N = 5, 10, 20, 40 layers
  driven by a rigid plate (L, T, R) with a matched absorbing end
  (:func:`granphon.transmission.transmission`): pass bands at T = 1, exponential
  decay in the gaps.
"""

from __future__ import annotations

import os

import numpy as np

from ..io.output import check_output_paths
from ..paper import paper_crystal

__all__ = ["transmission_figures", "TRANSMISSION_FIGURES", "SPECTRA_LAYERS"]

#: Files written by :func:`transmission_figures`.
TRANSMISSION_FIGURES = ("transmission_complex_bands.png", "transmission_spectra.png")

#: Numbers of layers of the spectra.
SPECTRA_LAYERS = (5, 10, 20, 40)

_EXCITATIONS = {
    "L": "L drive (translation along x)",
    "T": "T drive (translation along y)",
    "R": "R drive (rotation about x)",
}


def transmission_figures(
    outdir: str | os.PathLike, force: bool = False, points: int = 800
) -> list[str]:
    """Write :data:`TRANSMISSION_FIGURES` into ``outdir`` (an existing directory) with
    ``points`` frequencies; ``force`` is accepted and ignored (files are overwritten,
    names checked first).  Returns the written paths."""
    import matplotlib.pyplot as plt

    from ..analytic import DiscreteFCC
    from ..plotting import save_figure
    from ..plotting.transmission import plot_complex_bands, plot_transmission
    from ..transmission import transmission

    bands_path, spectra_path = check_output_paths(
        [os.path.join(outdir, n) for n in TRANSMISSION_FIGURES], force
    )
    crystal = paper_crystal()
    ref = DiscreteFCC.from_crystal(crystal).cutoffs()["L"]
    omega = np.linspace(0.002, 2.0, points) * ref
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.8), sharey=True)
    plot_complex_bands(crystal.complex_k(omega), axes, omega_ref=ref, max_decay=1.0)
    axes[1].set_ylabel("")
    fig.suptitle(
        "Complex band structure of the paper's FCC along x (frictional glass beads)",
        fontsize="medium",
    )
    paths = [save_figure(fig, bands_path)]
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 9.6), sharex=True)
    for ax, (exc, title) in zip(axes, _EXCITATIONS.items(), strict=True):
        results = [
            transmission(crystal, (1, 0, 0), n, omega, exc, "rigid-absorbing")
            for n in SPECTRA_LAYERS
        ]
        plot_transmission(results, ax, omega_ref=ref, title=title, legend=ax is axes[0])
        if ax is not axes[-1]:
            ax.set_xlabel("")
    fig.suptitle(
        "Transmission through N layers of FCC along x: rigid plate drive, matched absorbing end",
        fontsize="medium",
    )
    fig.tight_layout()
    paths.append(save_figure(fig, spectra_path))
    return paths
