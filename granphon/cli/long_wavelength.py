"""``granphon long-wavelength``: discrete vs continuum limits as k -> 0."""

from __future__ import annotations

import argparse

from .common import add_crystal_arguments, contact_summary, crystal_from_args, model_names
from .options import positive, vector3

__all__ = ["Command"]


class Command:
    name = "long-wavelength"
    help = "k -> 0 comparison table: discrete vs classical/Cosserat/enhanced/second-gradient"
    description = (
        "For one propagation direction, fit the discrete and continuum dispersion at small k: "
        "acoustic phase speeds c (m/s) and dispersion gamma (omega ~ c k (1 + gamma (ka)^2)), "
        "and for the rotational branches omega_0 (rad/s) and 320 beta, where beta is the "
        "curvature of omega = omega_0 (1 + beta (k a)^2) (a: bead diameter) and 320 beta "
        "the paper's normalisation of it (FCC along x: 320 beta = -11 for RT, -10 for R). "
        "Default: the paper's FCC glass-bead crystal along x. An asterisk marks an unstable "
        "model."
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        add_crystal_arguments(parser)
        g = parser.add_argument_group("comparison")
        which = g.add_mutually_exclusive_group()
        which.add_argument(
            "--direction",
            default=None,
            type=vector3,
            help="Cartesian propagation direction in the packing's own frame, e.g. 1,0,0 "
            "(any length; default 1,0,0). For fcc ('layers' orientation: x normal to the "
            "square layers) Cartesian 1,1,1 is not the crystal's [111]: use --miller",
        )
        which.add_argument(
            "--miller",
            default=None,
            help="crystal direction [uvw] of the conventional cell, e.g. 1,1,1 or 1,-1,0 "
            "(hexagonal cells also [uvtw], e.g. 2,-1,-1,0); exclusive with --direction",
        )
        g.add_argument(
            "--models",
            default="classical,cosserat,enhanced,second-gradient",
            help="comma-separated continuum models",
        )
        g.add_argument(
            "--ka-max",
            type=positive(),
            default=0.04,
            help="largest sampled k a (dimensionless) of the fits",
        )
        g.add_argument(
            "--relaxed",
            action="store_true",
            help="continuum tensors with the internal relaxation of a multi-bead cell (Born's "
            "method of long waves; exact long-wave sound speeds for HCP and supercells); "
            "default: the paper's affine lattice sums",
        )
        g.add_argument("--markdown", action="store_true", help="print a Markdown table")

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        import warnings

        from granphon.continuum import long_wavelength
        from granphon.errors import LongWaveWarning

        crystal = crystal_from_args(args)
        names = model_names(args.models, none=False)
        direction = args.direction if args.direction or args.miller else "1,0,0"
        with warnings.catch_warnings():  # the table carries the note
            warnings.simplefilter("ignore", LongWaveWarning)
            lw = long_wavelength(
                crystal,
                direction,
                models=names,
                ka_max=args.ka_max,
                miller=args.miller,
                relaxed=args.relaxed,
            )
        tensors = "relaxed" if args.relaxed else "affine"
        print(
            f"# {args.lattice}, direction {lw.description}, a = {lw.diameter:.4g} m, "
            + contact_summary(crystal, tex=False)
            + f", {tensors} tensors"
        )
        print(lw.table("markdown" if args.markdown else "text"))
        return 0
