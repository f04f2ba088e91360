"""The ``granphon`` parser and entry point (:func:`main`, :func:`build_parser`).

Each subcommand lives in its own module ``granphon.cli.<name>`` with a ``Command``
class (``name``, ``help``, ``add_arguments(parser)``, ``run(args)``); heavy
imports happen inside ``run`` so that ``--help`` is instant.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Iterator, Sequence

from .. import __version__
from ..errors import GranphonError

__all__ = ["SUBCOMMANDS", "build_parser", "main"]

#: Subcommand modules, in the order ``granphon --help`` lists them.
SUBCOMMANDS = ["bands", "long_wavelength", "simulate", "dos", "mode", "figures"]


def _commands() -> Iterator[type]:
    """The ``Command`` class of every subcommand module; an import error surfaces."""
    for mod in SUBCOMMANDS:
        yield importlib.import_module(f"granphon.cli.{mod}").Command


def build_parser() -> argparse.ArgumentParser:
    """The ``granphon`` argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="granphon",
        description="Lattice dynamics of granular crystals (6-DOF beads): band structures, "
        "continuum models and wave-propagation simulations. SI units throughout.",
    )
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


def _file_backend() -> None:
    """Select matplotlib's non-interactive Agg backend: the command line only writes
    files.  Only when the user chose no backend (``MPLBACKEND`` unset) and pyplot is
    not imported yet, so that an interactive session keeps its own."""
    if os.environ.get("MPLBACKEND") or "matplotlib.pyplot" in sys.modules:
        return
    import matplotlib

    matplotlib.use("Agg")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``granphon`` console script and ``python -m granphon``.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments; default ``sys.argv[1:]`` (then, as a command run from a
        shell, matplotlib is switched to the file-only Agg backend, see
        :func:`_file_backend`).

    Returns
    -------
    int
        Exit status: 0 success, 1 no subcommand, 2 a :class:`~granphon.GranphonError`
        (printed to stderr).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_run", None):
        parser.print_help()
        return 1
    if argv is None:
        _file_backend()
    try:
        return args._run(args) or 0
    except GranphonError as exc:
        print(f"granphon {args.command}: error: {exc}", file=sys.stderr)
        return 2
