"""``granphon bands``: band structure of a packing, with continuum overlays."""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING

from .common import (
    add_crystal_arguments,
    add_output_arguments,
    add_unit_argument,
    check_outputs,
    contact_summary,
    crystal_from_args,
    model_names,
)
from .crystal import add_boundary_arguments, format_range
from .damping import DASHPOT_OPTIONS, add_damping_arguments

if TYPE_CHECKING:
    from ..bands import BandStructure

__all__ = ["Command"]


class Command:
    name = "bands"
    help = "band structure along a k-path, written to PNG/PDF/SVG (and CSV/JSON data)"
    description = (
        "Compute the 6-DOF band structure of a bead packing and plot it, coloured by mode "
        "character, with the continuum models overlaid. Default: the paper's FCC crystal of "
        "2 mm glass beads (E = 69 GPa, nu = 0.3, F = 2 mN) along Gamma-X, normalised by the "
        "longitudinal cut-off, with the Cosserat and enhanced micropolar models."
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        add_crystal_arguments(parser)
        add_boundary_arguments(parser)
        add_damping_arguments(parser)
        p = parser.add_argument_group("path and output")
        p.add_argument(
            "--path",
            default=None,
            help="k-path: special-point string ('GX', 'GXWKGLUWLK', ',' for a jump; "
            "ASE's points in your orientation), 'auto' (the lattice's standard path, "
            "starting at Gamma), or explicit points in fractional reciprocal coordinates "
            "of the crystal's cell, 'G=0,0,0;X=0.5,0,0.5' (';' between points, '|' for a "
            "jump); default: Gamma-X for fcc/sc, Gamma-H for bcc, Gamma-A for hcp",
        )
        p.add_argument("--points", type=int, default=300, help="number of k-points")
        add_unit_argument(
            p,
            "normalized",
            "frequency axis: normalised by the longitudinal cut-off omega_L^c "
            "(as in the paper's figures), or cyclic frequency in kHz/Hz/THz, or rad/s",
        )
        p.add_argument(
            "--models",
            default=None,
            help="comma-separated continuum models to overlay: classical, cosserat, "
            "enhanced, second-gradient, or 'none'; default cosserat,enhanced",
        )
        p.add_argument(
            "--color-by",
            default="character",
            choices=["character", "label", "none"],
            help="colour the bands by rotational fraction, by the paper's labels "
            "(L, TR, RT, R), or not at all (with dashpots the bands are coloured by their "
            "quality factor Q)",
        )
        add_output_arguments(
            p,
            "bands.png",
            "also write the bands as .csv (distance, k, frequency columns, SI; '#' lines "
            "first give the special points: label, distance, k) or .json",
        )

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        import matplotlib.pyplot as plt

        from granphon.bands import DEFAULT_PATHS
        from granphon.errors import GranphonError
        from granphon.plotting import plot_bands, save_figure

        check_outputs(args, ("csv", "json"))
        if args.path is not None and not args.path.strip(" ,"):
            raise GranphonError(
                f"--path {args.path!r} has no special points: give e.g. --path GX or "
                "--path GXWKGLUWLK, or --path auto for the lattice's standard path"
            )
        names = model_names(args.models)
        crystal = crystal_from_args(args)
        if crystal.dimension != 3 and args.models is None:
            names = []  # continuum models describe 3D crystals only
            print(f"no continuum overlay: the packing is {crystal.dimension}D-periodic")
        path = args.path or DEFAULT_PATHS.get(args.lattice.lower(), "auto")
        if "=" in path:
            path = explicit_points(path)
        bs = crystal.band_structure(path, args.points)
        if not bs.distance[-1] > 0:
            raise GranphonError(
                f"--path {path!r} with --points {args.points} spans no distance in k: give at "
                "least two special points (e.g. --path GX) and --points 10 or more"
            )
        if any(w.substrate is not None for w in crystal.walls):  # --substrate elastic
            from granphon.figures.substrates import surface_wave_bands

            if args.data:
                raise GranphonError("--data is not written for --substrate elastic: drop it")
            save_figure(surface_wave_bands(crystal, bs, args.lattice), args.out)
            print(f"wrote {args.out}: bound surface waves over the loaded-surface response")
            return 0
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        color_by = None if args.color_by == "none" else args.color_by
        if crystal.damped:  # dashpots: the damped bands coloured by quality factor
            from granphon.plotting.losses import plot_damped_bands

            plot_damped_bands(crystal, bs, ax, unit=args.unit)
        else:
            plot_bands(bs, ax, unit=args.unit, color_by=color_by)
        if names:
            from granphon.continuum import model
            from granphon.plotting.continuum import overlay_models

            models = [model(n, crystal) for n in names]
            overlay_models(ax, bs, models, unit=args.unit, omega_ref=bs.omega_ref)
        title = f"{args.lattice}: {contact_summary(crystal)}"
        if crystal.damped:
            title += "\n" + dashpot_summary(crystal.contacts)
        ax.set_title(title, fontsize="small")
        save_figure(fig, args.out)
        print(f"wrote {args.out}")
        if args.data:
            write_data(bs, args.data)
            print(f"wrote {args.data}")
        return 0


def dashpot_summary(contacts: object) -> str:
    """``"eta_n = ..., eta_s = ..."``: the non-zero dashpots of a contact list (ranges
    where they differ; mathtext), for the figure title."""
    parts = [
        f"$\\eta_{name[-1]}$ = {format_range(getattr(contacts, name), unit)}"
        for name, unit, _ in DASHPOT_OPTIONS
        if getattr(contacts, name).any()
    ]
    return "dashpots " + ", ".join(parts) + " (colour: quality factor)"


def explicit_points(text: str) -> list:
    """``--path 'G=0,0,0;X=0.5,0,0.5|L=0.5,0.5,0.5;G=0,0,0'`` as the explicit path of
    :func:`granphon.bands.band_path`: ``(label, fractional point)`` pairs, ``None``
    at a jump ``|``."""
    from granphon.errors import GranphonError

    out: list = []
    fix = "write --path 'G=0,0,0;X=0.5,0,0.5' (fractional reciprocal coordinates)"
    for j, segment in enumerate(text.split("|")):
        if j:
            out.append(None)
        for item in filter(None, (s.strip() for s in segment.split(";"))):
            label, sep, coords = item.partition("=")
            try:
                point = tuple(float(c) for c in coords.split(","))
            except ValueError:
                point = ()
            if not sep or not label.strip() or len(point) != 3:
                raise GranphonError(
                    f"--path: cannot read the point {item!r} of {text!r}: {fix}"
                ) from None
            out.append((label.strip(), point))
    return out


def special_point_lines(bs: BandStructure) -> list[str]:
    """``# special point,...`` lines: each tick's label, its ``distance`` and its
    Cartesian k (rad/m), so that a plot of the CSV can mark the path."""
    import numpy as np

    lines = [
        f"# granphon band structure along {bs.path.path!r}: k in rad/m, omega in rad/s, "
        "f in Hz; bands connected by eigenvector overlap",
        "# special point,label,distance_rad_per_m,kx_rad_per_m,ky_rad_per_m,kz_rad_per_m",
    ]
    for label, x in zip(bs.tick_labels, bs.ticks, strict=True):
        i = int(np.argmin(np.abs(bs.distance - x)))
        k = ",".join(f"{v:.17g}" for v in bs.kpts[i])
        lines.append(f"# special point,{label},{x:.17g},{k}")
    return lines


def write_data(bs: BandStructure, path: str) -> None:
    """Write a band structure as CSV (SI: rad/m, rad/s, plus Hz; ``#`` lines first
    name the path and its special points, :func:`special_point_lines`) or JSON (see
    :meth:`~granphon.bands.BandStructure.to_dict`); ``path`` is checked beforehand."""
    import numpy as np

    if path.lower().endswith(".json"):
        with open(path, "w") as fh:
            json.dump(bs.to_dict(), fh)
        return
    nb = bs.n_bands
    header = ["distance_rad_per_m", "kx_rad_per_m", "ky_rad_per_m", "kz_rad_per_m"]
    header += [f"omega{b}_rad_per_s" for b in range(nb)] + [f"f{b}_Hz" for b in range(nb)]
    table = np.column_stack([bs.distance, bs.kpts, bs.omega, bs.frequency])
    head = "\n".join([*special_point_lines(bs), ",".join(header)])
    np.savetxt(path, table, delimiter=",", header=head, comments="")
