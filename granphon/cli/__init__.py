"""The ``granphon`` command: one subcommand per task (ASE style).

Each subcommand lives in its own module ``granphon.cli.<name>`` with a ``Command``
class (``name``, ``help``, ``add_arguments(parser)``, ``run(args)``); heavy
imports happen inside ``run`` so that ``--help`` is instant.
"""

from __future__ import annotations

import argparse
import importlib
import sys

#: Subcommand modules, in the order ``granphon --help`` lists them.
SUBCOMMANDS = ["bands", "long_wavelength", "simulate", "dos", "figures"]


def _commands():
    for mod in SUBCOMMANDS:
        try:
            module = importlib.import_module(f"granphon.cli.{mod}")
        except ModuleNotFoundError as exc:
            if exc.name == f"granphon.cli.{mod}":
                continue
            raise
        yield module.Command


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="granphon",
        description="Lattice dynamics of granular crystals (6-DOF beads): band structures, "
        "continuum models and wave-propagation simulations. SI units throughout.",
    )
    from granphon import __version__

    parser.add_argument("--version", action="version", version=f"granphon {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="command")
    for cmd in _commands():
        p = sub.add_parser(
            cmd.name,
            help=cmd.help,
            description=getattr(cmd, "description", cmd.help),
            formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        )
        cmd.add_arguments(p)
        p.set_defaults(_run=cmd.run)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``granphon`` console script."""
    from granphon.errors import GranphonError

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_run", None):
        parser.print_help()
        return 1
    try:
        return args._run(args) or 0
    except GranphonError as exc:
        print(f"granphon {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
