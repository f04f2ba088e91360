"""matplotlib figures: band structures (with continuum overlays), DOS, FFT maps.

Frequencies are converted from rad/s only here, at the edge: ``unit`` is one of
:data:`granphon.units.FREQUENCY_UNITS` (``"kHz"``, ``"Hz"``, ``"rad/s"``, ``"THz"``)
or ``"normalized"`` (divided by the longitudinal cut-off, as in the paper's figures).
:func:`save_figure` writes every figure granphon saves.
"""

from .bands import frequency_axis, plot_bands
from .continuum import overlay_long_wave, overlay_models
from .dos import plot_dos, plot_slowness
from .maps import plot_dispersion_map, plot_simulation
from .output import save_figure

__all__ = [
    "frequency_axis",
    "plot_bands",
    "overlay_models",
    "overlay_long_wave",
    "plot_dos",
    "plot_slowness",
    "plot_dispersion_map",
    "plot_simulation",
    "save_figure",
]
