"""``granphon mode``: one normal mode (k, branch) of a packing, animated or as a
trajectory."""

from __future__ import annotations

import argparse

from .common import add_crystal_arguments, add_output_arguments, crystal_from_args
from .crystal import add_boundary_arguments

__all__ = ["Command", "parse_triple"]


def parse_triple(option: str, text: str, kind: type = float) -> tuple:
    """Three comma-separated numbers (``"0.5,0,0.5"``) for ``option``, or a
    :class:`~granphon.GranphonError` naming it."""
    from granphon.errors import GranphonError

    parts = text.replace(" ", "").split(",")
    try:
        values = tuple(kind(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != 3:
        raise GranphonError(
            f"{option} {text!r}: give three comma-separated {kind.__name__}s, e.g. "
            f"{'0.5,0,0.5' if kind is float else '4,4,1'}"
        )
    return values


def _wave_vector(crystal, args: argparse.Namespace):
    """``--k`` (special point or fractional) or ``--k-cartesian`` -> k for mode_shape."""
    import numpy as np

    from granphon.errors import GranphonError

    if args.k_cartesian is not None:
        if args.k is not None:
            raise GranphonError("give either --k or --k-cartesian, not both")
        return np.array(parse_triple("--k-cartesian", args.k_cartesian))
    spec = "X" if args.k is None else args.k.strip()
    if "," not in spec:
        return spec  # a special-point name, resolved by mode_shape
    return np.array(parse_triple("--k", spec)) @ crystal.reciprocal_cell


class Command:
    name = "mode"
    help = "animate one normal mode (k, branch): GIF/MP4, a still PNG/PDF/SVG, or extxyz"
    description = (
        "Show how the beads move in one normal mode: circles of the bead diameter displaced "
        "by the exaggerated displacement u, with a radius painted on each bead turned by "
        "its rotation w, over one period (frame j at t = j T / frames). The format follows "
        "the extension of --out: .gif (Pillow), .mp4 (needs ffmpeg), .png/.pdf/.svg (one "
        "frame), .extxyz (trajectory in metres for ASE/OVITO: 'displacement' (m), "
        "'rotation' (rad), 'diameter', 'density' per bead). Example: granphon mode fcc "
        "--k X --branch TR --out tr.gif"
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        add_crystal_arguments(parser)
        add_boundary_arguments(parser)
        m = parser.add_argument_group("mode")
        m.add_argument(
            "--k",
            default=None,
            help="wave vector: a special point of the lattice as in 'granphon bands --path' "
            "(ASE's points in your orientation, e.g. X, L, G) or fractional reciprocal "
            "coordinates of the crystal's cell, '0.5,0,0.5'; default X",
        )
        m.add_argument(
            "--k-cartesian",
            default=None,
            metavar="KX,KY,KZ",
            help="wave vector in Cartesian rad/m instead of --k, e.g. '1000,0,0'",
        )
        m.add_argument(
            "--branch",
            default="0",
            help="branch index (0-based, ascending frequency) or label L, TR, RT, R (T, W "
            "at Gamma); a label that occurs twice takes the lowest, TR:1 the next",
        )
        m.add_argument("--frames", type=int, default=30, help="frames per period")
        m.add_argument("--fps", type=float, default=15.0, help="frames per second (GIF/MP4)")
        m.add_argument("--frame", type=int, default=0, help="frame of a still .png/.pdf/.svg")
        m.add_argument(
            "--exaggerate",
            type=float,
            default=0.25,
            help="largest displacement as a fraction of the bead diameter",
        )
        m.add_argument(
            "--max-angle", type=float, default=30.0, help="largest rotation angle (degrees)"
        )
        m.add_argument(
            "--scaling",
            default="joint",
            choices=["joint", "independent"],
            help="joint: one factor for u and w (physical ratio; the smaller of the two "
            "limits); independent: u and w each reach their limit",
        )
        m.add_argument(
            "--supercell",
            default=None,
            metavar="N1,N2,N3",
            help="repeats of the cell (periodic directions only) for the trajectory and "
            "the picture; default: the mode's period, at least 4 bead diameters (the "
            "picture then shows a rectangular block of whole wavelengths)",
        )
        m.add_argument(
            "--projection",
            default="auto",
            choices=["auto", "x", "y", "z", "3d"],
            help="project onto the plane normal to x, y or z (auto: the plane containing "
            "k), or a 3D view",
        )
        add_output_arguments(m, "mode.gif", "also write the trajectory as .extxyz")
        for action in parser._actions:  # the shared help names figure formats only
            if action.dest == "out":
                action.help = "output: .gif, .mp4, .png, .pdf, .svg or .extxyz"

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        import numpy as np

        from granphon.errors import GranphonError, check_int
        from granphon.io.output import check_output_path
        from granphon.modeshape import mode_shape
        from granphon.plotting.animation import check_mode_output, save_mode

        try:
            check_mode_output(args.out, args.overwrite)
        except GranphonError as exc:
            raise GranphonError(f"--out: {exc}") from None
        check_int("--frames", args.frames, 1)
        if not 0 <= args.frame < args.frames:
            raise GranphonError(f"--frame must be in 0 ... {args.frames - 1}, got {args.frame}")
        if args.data:
            try:
                check_output_path(args.data, args.overwrite, ("extxyz", "xyz"))
            except GranphonError as exc:
                raise GranphonError(f"--data: {exc}") from None
        crystal = crystal_from_args(args)
        k = _wave_vector(crystal, args)
        repeats = (
            None if args.supercell is None else parse_triple("--supercell", args.supercell, int)
        )
        try:
            shape = mode_shape(
                crystal,
                k,
                _branch(args.branch),
                repeats=repeats,
                fraction=args.exaggerate,
                max_angle=np.radians(args.max_angle),
                scaling=args.scaling,
            )
        except GranphonError as exc:  # name the option, not the Python parameter
            word = str(exc).split(" ", 1)[0]
            raise GranphonError(f"{_OPTIONS.get(word, '--k')}: {exc}") from None
        if shape.note:
            print(f"note: {shape.note}")
        hidden = _out_of_plane(shape, args.projection)
        if hidden:
            print(f"note: {hidden}")
        options = dict(n_frames=args.frames, projection=args.projection, name=args.lattice)
        region = "box" if args.supercell is None else "supercell"
        save_mode(
            shape, args.out, fps=args.fps, frame=args.frame, force=True, region=region, **options
        )
        print(
            f"wrote {args.out}: branch {shape.branch} ({shape.label}), "
            f"f = {shape.frequency / 1e3:.4g} kHz"
        )
        if args.data:
            save_mode(shape, args.data, force=True, **options)
            print(f"wrote {args.data}")
        return 0


#: First word of mode_shape's error messages -> the option that sets it.
_OPTIONS = {
    "branch": "--branch",
    "supercell": "--supercell",
    "fraction": "--exaggerate",
    "max_angle": "--max-angle",
}


def _out_of_plane(shape, projection: str) -> str:
    """A note when most of the displacement is along the viewing axis (invisible)."""
    import numpy as np

    from granphon.plotting.modes import view_axes

    if projection == "3d" or shape.scale_u == 0:
        return ""
    depth = view_axes(shape, projection)[2]
    u = np.abs(shape.cell_amplitude[:, :3]) ** 2
    if u[:, depth].sum() <= 0.5 * u.sum():
        return ""
    axis = "xyz"[depth]
    return (
        f"the displacement is mostly along {axis}, the viewing axis: it hardly shows; "
        f"try --projection {'z' if axis != 'z' else 'y'} or 3d"
    )


def _branch(text: str):
    """``--branch``: an int if it is one, else the label."""
    stripped = text.strip()
    return int(stripped) if stripped.lstrip("-").isdigit() else stripped
