"""A normal mode drawn as beads (:class:`granphon.modeshape.ModeShape`): one frame,
which :mod:`granphon.plotting.animation` moves.

Beads are circles of their diameter, displaced by the exaggerated ``u`` and coloured
by species (symbol, diameter, density); the rotation ``w`` turns a radius painted on
each bead (at rest along ``(1, 1, 1)`` of the picture's horizontal, vertical and
viewing axes, so that a rotation about any axis shows; rotated by ``w`` about the
bead's centre and projected); crosses mark the rest positions.  Projections: ``"x"``, ``"y"`` or
``"z"`` project onto the plane normal to that axis (beads painted back to front),
``"auto"`` the one of these planes that contains ``k`` best (the horizontal axis is
the one more along ``k``), ``"3d"`` a matplotlib 3D view (bead sizes there are
approximate).  Axes in mm.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..errors import GranphonError

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..modeshape import ModeShape

__all__ = ["ModeDrawing", "draw_mode", "view_axes", "mode_title", "PROJECTIONS", "rotate"]

PROJECTIONS = ("auto", "x", "y", "z", "3d")
#: Colour-blind-safe colours of the bead species, in order of appearance.
SPECIES_COLORS = ("#56B4E9", "#E69F00", "#009E73", "#CC79A7", "#F0E442", "#0072B2")
MARKER_COLOR = "#1a1a1a"
REST_COLOR = "#c0392b"
_MM = 1e3
_AXES = "xyz"


def rotate(vectors: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Rotate vectors (N, 3) by rotation vectors ``w`` (N, 3) (angle ``|w|`` in rad
    about ``w / |w|``; Rodrigues' formula)."""
    angle = np.linalg.norm(w, axis=1, keepdims=True)
    axis = np.divide(w, angle, out=np.zeros_like(w), where=angle > 0)
    cos, sin = np.cos(angle), np.sin(angle)
    dot = (axis * vectors).sum(1, keepdims=True)
    return vectors * cos + np.cross(axis, vectors) * sin + axis * dot * (1 - cos)


def view_axes(shape: ModeShape, projection: str = "auto") -> tuple[int, int, int]:
    """(horizontal, vertical, depth) Cartesian axes of a projection (module docstring);
    for ``"auto"`` at ``k = 0`` the displacement takes the place of ``k``."""
    if projection not in PROJECTIONS or projection == "3d":
        raise GranphonError(
            f"projection {projection!r}: use one of auto, x, y, z (the axis the picture "
            "plane is normal to), or 3d"
        )
    along = np.abs(shape.k)
    if not along.any():
        peak = int(np.argmax(np.abs(shape.amplitude).sum(1)))
        along = np.abs(shape.amplitude[peak, :3]) + np.abs(shape.amplitude[peak, 3:]) * 1e-9
    along = along / max(along.max(), np.finfo(float).tiny)
    if projection == "auto":  # the axis least along k (ties: z, then y, then x)
        depth = min((2, 1, 0), key=lambda i: (round(along[i], 6), -i))
    else:
        depth = _AXES.index(projection)
    h, v = (i for i in range(3) if i != depth)
    if round(along[v], 6) > round(along[h], 6):
        h, v = v, h
    return h, v, depth


def _species(shape: ModeShape) -> tuple[np.ndarray, list[str]]:
    a = shape.atoms
    columns = a.get_chemical_symbols(), a.arrays["diameter"], a.arrays["density"]
    keys = list(zip(*columns, strict=True))
    unique = list(dict.fromkeys(keys))
    labels = [f"{s}: a = {d * _MM:.3g} mm, $\\rho$ = {r:.4g} kg/m$^3$" for s, d, r in unique]
    return np.array([unique.index(key) for key in keys]), labels


def _k_text(shape: ModeShape) -> str:
    k = np.where(np.abs(shape.k) > 1e-9 * np.abs(shape.k).max(initial=0), shape.k, 0.0)
    vec = ", ".join(f"{x:.4g}" for x in k + 0.0)
    name = {"G": "$\\Gamma$"}.get(shape.k_name, shape.k_name)
    return f"k = {name + ' = ' if name else ''}({vec}) rad/m"


def mode_title(shape: ModeShape, name: str = "") -> str:
    """Two title lines: crystal, k, branch and frequency; the exaggeration."""
    head = f"{name}: " if name else ""
    line1 = (
        f"{head}{_k_text(shape)}, branch {shape.branch} ({shape.label}), "
        f"f = {shape.frequency / 1e3:.4g} kHz"
    )
    a = shape.crystal_atoms.arrays["diameter"].max()
    parts = [
        f"max |u| = {shape.max_displacement / a:.3g} a" if shape.scale_u > 0 else "no displacement",
        f"max |w| = {np.degrees(shape.max_angle):.3g}$\\degree$"
        if shape.scale_w > 0
        else "no rotation",
    ]
    line2 = f"exaggerated ({shape.scaling} scaling): " + ", ".join(parts)
    return f"{line1}\n{line2}"


@dataclass
class ModeDrawing:
    """The artists of a drawn mode and how to move them to another frame."""

    shape: ModeShape
    ax: Axes
    axes: tuple[int, int, int] | None
    order: np.ndarray
    beads: list = field(default_factory=list)
    markers: list = field(default_factory=list)
    time_text: object = None

    def update(self, frame: int, n_frames: int) -> list:
        """Move beads and rotation markers to frame ``frame`` of ``n_frames``; returns
        the changed artists."""
        u, w = self.shape.motion(frame, n_frames)
        centre = (self.shape.positions + u)[self.order] * _MM
        radius = self.shape.atoms.arrays["diameter"][self.order] / 2 * _MM
        tip = centre + rotate(
            np.broadcast_to(self._rest_radius(), centre.shape) * radius[:, None], w[self.order]
        )
        if self.axes is None:
            self.beads[0]._offsets3d = tuple(centre.T)
            for line, c, t in zip(self.markers, centre, tip, strict=True):
                line.set_data_3d(*np.stack([c, t]).T)
        else:
            h, v, _ = self.axes
            for circle, line, c, t in zip(self.beads, self.markers, centre, tip, strict=True):
                circle.center = (c[h], c[v])
                line.set_data([c[h], t[h]], [c[v], t[v]])
        zero = self.shape.omega <= 0
        self.time_text.set_text(
            f"phase {frame}/{n_frames} of a cycle (zero frequency)"
            if zero
            else f"t = {frame}/{n_frames} T"
        )
        return [*self.beads, *self.markers, self.time_text]

    def _rest_radius(self) -> np.ndarray:
        """Unit direction of the painted radius at rest: ``(1, 1, 1) / sqrt(3)`` in the
        picture's (horizontal, vertical, towards the viewer) axes, so that a rotation
        about any axis moves its projection."""
        h, v, d = self.axes if self.axes is not None else (0, 2, 1)
        r = np.zeros(3)
        r[[h, v, d]] = 1 / np.sqrt(3)
        return r


def _new_axes(ax, three_d: bool):
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    fig = plt.figure(figsize=(8.0, 5.2), layout="constrained")
    return fig.add_subplot(projection="3d") if three_d else fig.add_subplot()


def _draw_2d(drawing: ModeDrawing, species: np.ndarray, colors: list) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    for rank, i in enumerate(drawing.order):
        d = drawing.shape.atoms.arrays["diameter"][i] * _MM
        circle = Circle(
            (0, 0), d / 2, fc=colors[species[i]], ec="#333333", lw=0.6, zorder=2 + 2 * rank
        )
        line = Line2D(
            [], [], color=MARKER_COLOR, lw=1.3, solid_capstyle="round", zorder=3 + 2 * rank
        )
        drawing.ax.add_patch(circle)
        drawing.ax.add_line(line)
        drawing.beads.append(circle)
        drawing.markers.append(line)
    h, v, _ = drawing.axes
    rest = drawing.shape.positions * _MM
    drawing.ax.scatter(
        rest[:, h],
        rest[:, v],
        marker="+",
        s=30,
        lw=0.9,
        c=REST_COLOR,
        zorder=4 + 2 * len(drawing.order),
    )


def display_box(shape: ModeShape, axes: tuple[int, int, int] | None) -> tuple[np.ndarray, ...]:
    """The box (lo, hi), m, of the beads a picture shows: along each picture axis whole
    wavelengths of ``k`` spanning at least ``MIN_EXTENT`` bead diameters (at most four
    times that), ``MIN_EXTENT`` diameters where ``k`` has no component; one bead
    diameter in depth (a 2D projection shows one slab)."""
    from ..modeshape import MIN_EXTENT

    a = float(shape.crystal_atoms.arrays["diameter"].max())
    ext = np.full(3, MIN_EXTENT * a)
    for c in range(3):
        if abs(shape.k[c]) * a > 1e-9:
            wavelength = 2 * np.pi / abs(shape.k[c])
            ext[c] = min(wavelength * np.ceil(MIN_EXTENT * a / wavelength), 4 * MIN_EXTENT * a)
    if axes is not None:
        ext[axes[2]] = a
    lo = np.full(3, -0.25 * a)
    return lo, lo + ext


def _limits(shape: ModeShape, axes) -> np.ndarray:
    pos = shape.positions * _MM
    pad = (shape.atoms.arrays["diameter"].max() / 2 + shape.max_displacement) * _MM * 1.05
    return np.stack([pos.min(0) - pad, pos.max(0) + pad])


def draw_mode(
    shape: ModeShape,
    ax: Axes | None = None,
    frame: int = 0,
    n_frames: int = 30,
    projection: str = "auto",
    name: str = "",
    region: str = "box",
) -> ModeDrawing:
    """Draw frame ``frame`` of ``n_frames`` of a mode (module docstring).

    Parameters
    ----------
    shape : ModeShape
        Drawn on the block of :func:`display_box` (``region="box"``) or on its own
        supercell (``region="supercell"``).
    ax : matplotlib Axes, optional
        A 2D axes (or a 3D one for ``projection="3d"``); default a new figure.
    frame, n_frames : int
        The frame (``t = frame T / n_frames``).
    projection : {"auto", "x", "y", "z", "3d"}
    name : str
        Crystal name for the title (e.g. ``"fcc"``).

    Returns
    -------
    ModeDrawing
        Its ``update(frame, n_frames)`` moves the beads (used by the animation).
    """
    three_d = projection == "3d"
    axes = None if three_d else view_axes(shape, projection)
    if region not in ("box", "supercell"):
        raise GranphonError(f"region must be 'box' or 'supercell', got {region!r}")
    if region == "box":
        shape = shape.block(*display_box(shape, axes))
    species, labels = _species(shape)
    colors = [SPECIES_COLORS[i % len(SPECIES_COLORS)] for i in range(len(labels))]
    ax = _new_axes(ax, three_d)
    depth = shape.positions[:, axes[2]] if axes else np.zeros(len(species))
    drawing = ModeDrawing(shape, ax, axes, np.argsort(depth, kind="stable"))
    lim = _limits(shape, axes)
    if three_d:
        _draw_3d(drawing, species, colors, lim)
    else:
        _draw_2d(drawing, species, colors)
        h, v, _ = axes
        ax.set_xlim(lim[:, h])
        ax.set_ylim(lim[:, v])
        ax.set_aspect("equal")
        ax.set_xlabel(f"{_AXES[h]} (mm)")
        ax.set_ylabel(f"{_AXES[v]} (mm)")
    drawing.time_text = (
        ax.text2D(0.0, -0.08, "", transform=ax.transAxes)
        if three_d
        else ax.text(0.0, 1.01, "", transform=ax.transAxes, fontsize="small", va="bottom")
    )
    ax.set_title(mode_title(shape, name), fontsize="small", pad=14)
    _legend(ax, labels, colors, rest=not three_d)
    drawing.update(frame, n_frames)
    return drawing


def _legend(ax, labels: list[str], colors: list[str], rest: bool) -> None:
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], ls="", marker="o", ms=11, mfc=c, mec="#333333", label=lab)
        for lab, c in zip(labels, colors, strict=True)
    ]
    handles.append(Line2D([], [], color=MARKER_COLOR, lw=1.3, label="radius turned by w"))
    if rest:
        handles.append(
            Line2D(
                [], [], ls="", marker="+", ms=7, mew=0.9, color=REST_COLOR, label="rest position"
            )
        )
    ax.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        fontsize="small",
        frameon=False,
        title="beads",
        title_fontsize="small",
    )


def _draw_3d(drawing: ModeDrawing, species: np.ndarray, colors: list, lim: np.ndarray) -> None:
    ax = drawing.ax
    order = drawing.order
    fig_pts = ax.figure.get_size_inches().min() * 72 * 0.6
    size = (
        fig_pts * drawing.shape.atoms.arrays["diameter"][order] * _MM / (lim[1] - lim[0]).max()
    ) ** 2
    rest = drawing.shape.positions[order] * _MM
    scat = ax.scatter(
        *rest.T,
        s=size,
        c=[colors[species[i]] for i in order],
        edgecolors="#333333",
        linewidths=0.5,
        depthshade=True,
    )
    drawing.beads.append(scat)
    for _ in order:
        (line,) = ax.plot([], [], [], color=MARKER_COLOR, lw=1.2)
        drawing.markers.append(line)
    for setter, i, name in ((ax.set_xlim, 0, "x"), (ax.set_ylim, 1, "y"), (ax.set_zlim, 2, "z")):
        setter(lim[:, i])
        getattr(ax, f"set_{name}label")(f"{name} (mm)")
    ax.set_box_aspect(lim[1] - lim[0])
