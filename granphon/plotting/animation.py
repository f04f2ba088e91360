"""Animations of a normal mode (:func:`granphon.plotting.modes.draw_mode` moved over
one period) and the one writer of mode pictures (:func:`save_mode`), which picks the
format from the file name:

* ``.gif``: matplotlib's ``PillowWriter`` (Pillow is a dependency of matplotlib);
* ``.mp4``: ``FFMpegWriter``, which needs the ``ffmpeg`` program on the ``PATH``;
* ``.png``, ``.pdf``, ``.svg``: one frame (``frame``, default ``t = 0``);
* ``.extxyz``, ``.xyz``: the trajectory of :mod:`granphon.io.trajectory`.

Frame ``j`` of ``n_frames`` is at ``t = j T / n_frames``; the animation loops over one
period.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import GranphonError, check_int, check_positive

if TYPE_CHECKING:
    from matplotlib.animation import FuncAnimation

    from ..modeshape import ModeShape

__all__ = ["animate_mode", "save_mode", "check_mode_output", "MODE_SUFFIXES"]

#: File suffixes :func:`save_mode` writes, by kind.
ANIMATION_SUFFIXES = ("gif", "mp4")
STILL_SUFFIXES = ("png", "pdf", "svg")
TRAJECTORY_SUFFIXES = ("extxyz", "xyz")
MODE_SUFFIXES = ANIMATION_SUFFIXES + STILL_SUFFIXES + TRAJECTORY_SUFFIXES


def animate_mode(
    shape: ModeShape,
    n_frames: int = 30,
    projection: str = "auto",
    name: str = "",
    fps: float = 15.0,
    region: str = "box",
) -> FuncAnimation:
    """A ``matplotlib.animation.FuncAnimation`` of one period of the mode in
    ``n_frames`` frames, ``fps`` frames per second; its ``drawing`` attribute is the
    :class:`~granphon.plotting.modes.ModeDrawing` (``projection``, ``name``, ``region``:
    see :func:`~granphon.plotting.modes.draw_mode`)."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from .modes import draw_mode

    n_frames = check_int("n_frames", n_frames, 1)
    fps = check_positive("fps (frames per second)", fps)
    drawing = draw_mode(shape, None, 0, n_frames, projection, name, region)
    fig = drawing.ax.figure
    anim = FuncAnimation(
        fig,
        lambda j: drawing.update(j, n_frames),
        frames=n_frames,
        interval=1000.0 / fps,
        blit=False,
    )
    anim.drawing = drawing
    plt.close(fig)
    return anim


def _writer(suffix: str, fps: float):
    from matplotlib import animation

    if suffix == "gif":
        return animation.PillowWriter(fps=fps)
    if not animation.writers.is_available("ffmpeg"):
        raise GranphonError(
            "writing .mp4 needs the ffmpeg program, which is not on the PATH: install it "
            "(apt install ffmpeg, conda install ffmpeg, brew install ffmpeg) or write a "
            ".gif instead"
        )
    return animation.FFMpegWriter(fps=fps)


def check_mode_output(filename: str | os.PathLike, force: bool = False) -> str:
    """Check a mode output file before any work (:func:`granphon.io.check_output_path`,
    suffix one of :data:`MODE_SUFFIXES`, ffmpeg present for ``.mp4``); returns its
    suffix without the dot, lower case."""
    from ..io.output import check_output_path

    path = check_output_path(filename, force, MODE_SUFFIXES)
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix == "mp4":
        _writer(suffix, 1.0)
    return suffix


def save_mode(
    shape: ModeShape,
    filename: str | os.PathLike,
    n_frames: int = 30,
    projection: str = "auto",
    name: str = "",
    fps: float = 15.0,
    frame: int = 0,
    force: bool = False,
    region: str = "box",
) -> str:
    """Write a mode as an animation, a still frame or a trajectory, by the file's
    suffix (module docstring); returns the path.

    Parameters
    ----------
    shape : ModeShape
    filename : str or path
        ``.gif``, ``.mp4``, ``.png``, ``.pdf``, ``.svg``, ``.extxyz`` or ``.xyz``.
    n_frames : int
        Frames per period.
    projection : {"auto", "x", "y", "z", "3d"}
        See :mod:`granphon.plotting.modes`.
    name : str
        Crystal name for the title.
    fps : float
        Frames per second of an animation.
    frame : int
        The frame of a still picture (``t = frame T / n_frames``).
    force : bool
        Overwrite an existing file.
    region : {"box", "supercell"}
        Beads a picture shows (:func:`~granphon.plotting.modes.draw_mode`); a
        trajectory is always the supercell.

    Raises
    ------
    GranphonError
        Unknown suffix, missing directory, existing file, ``.mp4`` without ffmpeg,
        ``frame`` not in ``0 ... n_frames - 1``.
    """
    suffix = check_mode_output(filename, force)
    n_frames = check_int("n_frames", n_frames, 1)
    frame = check_int("frame", frame, 0)
    if frame >= n_frames:
        raise GranphonError(f"frame must be in 0 ... {n_frames - 1} (n_frames - 1), got {frame}")
    path = os.fspath(filename)
    if suffix in TRAJECTORY_SUFFIXES:
        from ..io.trajectory import write_mode_trajectory

        return write_mode_trajectory(shape, path, n_frames, force=True)
    if suffix in STILL_SUFFIXES:
        from .modes import draw_mode
        from .output import save_figure

        drawing = draw_mode(shape, None, frame, n_frames, projection, name, region)
        return save_figure(drawing.ax.figure, path)
    anim = animate_mode(shape, n_frames, projection, name, fps, region)
    anim.save(path, writer=_writer(suffix, fps), dpi=100)
    return path
