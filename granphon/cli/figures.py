"""``granphon figures``: every figure of the paper and a summary table."""

from __future__ import annotations

import argparse

__all__ = ["Command"]


class Command:
    name = "figures"
    help = "regenerate every figure of the paper and a table of its numbers (docs/figures)"
    description = (
        "Regenerate the paper's figures (discrete dispersion with approximations, frictional "
        "and both rolling/twisting cases; simulation 2D-FFT maps at the paper's size; "
        "Cosserat and enhanced micropolar comparisons) and summary.md, a table of the "
        "cut-off frequencies and long-wavelength coefficients: paper's printed value, "
        "granphon's value, status. Frequencies normalised by the longitudinal cut-off."
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        parser.add_argument(
            "--out",
            default="docs/figures",
            help="existing directory to write the PNG files and summary.md",
        )
        parser.add_argument(
            "--no-simulation",
            action="store_true",
            help="skip the time-domain simulation maps (the slow part)",
        )
        parser.add_argument(
            "--no-disorder",
            action="store_true",
            help="skip the disorder study (S(k, omega) of polydisperse supercells, ~4 min)",
        )
        parser.add_argument(
            "--force",
            action="store_true",
            help="accepted for compatibility: existing figures are always overwritten",
        )

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        import os

        from granphon.errors import GranphonError
        from granphon.figures import make_all

        if not os.path.isdir(args.out):
            what = "is a file" if os.path.exists(args.out) else "does not exist"
            raise GranphonError(
                f"--out {args.out!r} {what}: give an existing directory (mkdir -p {args.out})"
            )
        paths = make_all(
            args.out,
            force=args.force,
            simulation=not args.no_simulation,
            disorder=False if args.no_disorder else None,
        )
        for p in paths:
            print(f"wrote {p}")
        return 0
