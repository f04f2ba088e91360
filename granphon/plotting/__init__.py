"""matplotlib figures: band structures (with continuum overlays), DOS, FFT maps.

Frequencies are converted from rad/s only here, at the edge: ``unit`` is one of
``"kHz"``, ``"Hz"``, ``"rad/s"`` or ``"normalized"`` (divided by the longitudinal
cut-off, as in the paper's figures).
"""

from .bands import frequency_axis, plot_bands

__all__ = ["frequency_axis", "plot_bands"]
