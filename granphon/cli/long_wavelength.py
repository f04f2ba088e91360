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
        "and for the rotational branches omega_0 (rad/s) and 320 beta "
        "(omega ~ omega_0 (1 + beta (ka)^2); FCC along x: -11 (RT), -10 (R)). Default: the "
        "paper's FCC glass-bead crystal along x. An asterisk marks an unstable model."
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        add_crystal_arguments(parser)
        g = parser.add_argument_group("comparison")
        g.add_argument(
            "--direction",
            default="1,0,0",
            type=vector3,
            help="Cartesian propagation direction, e.g. 1,0,0 or 1,1,1 (any length)",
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
        g.add_argument("--markdown", action="store_true", help="print a Markdown table")

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        from granphon.continuum import long_wavelength

        crystal = crystal_from_args(args)
        names = model_names(args.models, none=False)
        lw = long_wavelength(crystal, args.direction, models=names, ka_max=args.ka_max)
        d = ", ".join(f"{x:.4g}" for x in lw.direction)
        print(
            f"# {args.lattice}, direction ({d}), a = {lw.diameter:.4g} m, "
            + contact_summary(crystal, tex=False)
        )
        print(lw.table("markdown" if args.markdown else "text"))
        return 0
