"""The ``granphon`` parser and entry point (:func:`main`, :func:`build_parser`).

Each subcommand lives in its own module ``granphon.cli.<name>`` with a ``Command``
class (``name``, ``help``, ``add_arguments(parser)``, ``run(args)``); heavy
imports happen inside ``run`` so that ``--help`` is instant.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
import warnings
from collections.abc import Iterator, Sequence

from .. import __version__
from ..errors import GranphonError

__all__ = ["SUBCOMMANDS", "HelpFormatter", "build_parser", "main"]

#: Subcommand modules, in the order ``granphon --help`` lists them.
SUBCOMMANDS = ["bands", "long_wavelength", "simulate", "dos", "mode", "transmission", "figures"]


def _commands() -> Iterator[type]:
    """The ``Command`` class of every subcommand module; an import error surfaces."""
    for mod in SUBCOMMANDS:
        yield importlib.import_module(f"granphon.cli.{mod}").Command


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """argparse's defaults in the help, except where there is nothing to show: no
    ``(default: None)``, no ``(default: False)`` after a flag, and nothing after a
    help text that states its own default."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if action.default in (None, False, argparse.SUPPRESS) or "default" in text.lower():
            return text
        return super()._get_help_string(action)


def build_parser() -> argparse.ArgumentParser:
    """The ``granphon`` argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="granphon",
        description="Lattice dynamics of granular crystals (6-DOF beads): band structures, "
        "continuum models and wave-propagation simulations. SI units throughout.",
    )
    parser.add_argument("--version", action="version", version=f"granphon {__version__}")
    parser.add_argument(
        "--debug",
        action="store_true",
        help="show the Python traceback of an error instead of a one-paragraph message",
    )
    sub = parser.add_subparsers(dest="command", metavar="command")
    for cmd in _commands():
        p = sub.add_parser(
            cmd.name,
            help=cmd.help,
            description=getattr(cmd, "description", cmd.help),
            formatter_class=HelpFormatter,
        )
        cmd.add_arguments(p)
        p.add_argument(  # also after the subcommand; SUPPRESS keeps a global --debug
            "--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS
        )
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


#: The leading parameter name of an API message (``"npoints must be ..."``) and the
#: command-line option it comes from.  Options checked at parsing time (the floats,
#: see :mod:`granphon.cli.options`) never reach the API with a bad value.
API_NAMES = {
    "npoints": "--points",
    "n_layers": "--layers",
    "n_samples": "--samples",
    "cross_section": "--cross-section",
    "mesh numbers": "--mesh values",
    "mesh": "--mesh",
    "direction": "--direction",
    "poisson": "--poisson",
    "diameter": "--diameter",
    "density": "--density",
    "dynamic_range": "--dynamic-range",
    "ka_max": "--ka-max",
    "contact tolerance": "--tolerance",
    "dt (s)": "--dt (s)",
    "sample_dt (s)": "--sample-dt (s)",
}

#: The leading phrase of an API message and the option it is about: the message is
#: shown as ``"<option>: <message>"``.
API_TOPICS = {
    "unknown special point": "--path",
    "cannot parse k-path": "--path",
    "no standard path is known": "--path",
    "unknown continuum model": "--models",
    "unknown excitation": "--excitation",
}

#: Python-API advice in a message and its command-line wording, as
#: ``(regular expression, replacement)``.
API_HINTS = [
    (r"pass force=True \(--force on the command line\)", "pass --force"),
    (r"force=True", "--force"),
    (
        r"use granphon\.make_packing\(atoms, (\w+)=\.\.\.\) or atoms\.set_array\([^)]*\)",
        r"give --\1 on the command line",
    ),
    (r"\(or give explicit fractional points\)", "(or --path auto for the standard path)"),
    (r"raise the contact tolerance", "raise --tolerance"),
    (
        r"set atoms\.pbc = True and give a full 3x3 cell",
        'give the file a full 3x3 periodic cell (extxyz: Lattice="..." pbc="T T T")',
    ),
]


def command_line_message(message: str) -> str:
    """An API error message in command-line terms: the leading parameter name as its
    option (:data:`API_NAMES`) and Python advice as options (:data:`API_HINTS`)."""
    message = "\n".join(line for line in message.splitlines() if line.strip())
    for name in sorted(API_NAMES, key=len, reverse=True):
        if message.startswith(name + " "):
            message = API_NAMES[name] + message[len(name) :]
            break
    for phrase, option in API_TOPICS.items():
        if message.startswith(phrase):
            message = f"{option}: {message}"
    for pattern, replacement in API_HINTS:
        message = re.sub(pattern, replacement, message)
    return message


def _warning_printer(prog: str):  # noqa: ANN202
    """``warnings.showwarning`` for the command line: granphon's own warnings as one
    paragraph without a file name or source line; others as Python prints them."""
    from ..errors import GranphonWarning

    default = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):  # noqa: ANN001, ANN202
        if isinstance(category, type) and issubclass(category, GranphonWarning):
            print(f"{prog}: warning: {message}", file=sys.stderr)
        else:
            default(message, category, filename, lineno, file, line)

    return show


def _run(args: argparse.Namespace) -> int:
    """Run the chosen subcommand: every failure becomes one paragraph on stderr, and
    granphon's warnings (mechanisms, long-wave notes) one ``warning:`` line each."""
    prog = f"granphon {args.command}"
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _warning_printer(prog)
            return args._run(args) or 0
    except KeyboardInterrupt:
        if args.debug:
            raise
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except GranphonError as exc:
        if args.debug:
            raise
        print(f"{prog}: error: {command_line_message(str(exc))}", file=sys.stderr)
        return 2
    except MemoryError:
        if args.debug:
            raise
        print(
            f"{prog}: error: out of memory: make the problem smaller (fewer --points, a "
            "coarser --mesh, fewer --layers, --samples or a smaller --cross-section)",
            file=sys.stderr,
        )
        return 2
    except Exception as exc:  # noqa: BLE001 - no traceback for a user, see --debug
        if args.debug:
            raise
        text = " ".join(str(exc).split())
        print(
            f"{prog}: internal error ({type(exc).__name__}: {text}); please report it with "
            "the command line; run with --debug for the traceback",
            file=sys.stderr,
        )
        return 3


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
        Exit status: 0 success, 1 no subcommand, 2 a usage error or a
        :class:`~granphon.GranphonError` (printed to stderr in command-line terms,
        see :func:`command_line_message`), 3 an internal error (one paragraph; the
        traceback with ``--debug``), 130 interrupted (Ctrl-C).
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version (0) or a usage error (2), printed
        return exc.code if isinstance(exc.code, int) else int(exc.code is not None)
    if not getattr(args, "_run", None):
        parser.print_help()
        return 1
    if argv is None:
        _file_backend()
    return _run(args)
