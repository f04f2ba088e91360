"""Saving figures: the one place that fixes resolution and margins."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["save_figure"]


def save_figure(fig: Figure, path: str | os.PathLike, dpi: int = 200) -> str:
    """Save a figure (PNG at ``dpi``, or PDF/SVG by the file's suffix), close it, and
    return the path as a string.

    The path is not checked here: writers call
    :func:`granphon.io.check_output_path` before doing any work.
    """
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return os.fspath(path)
