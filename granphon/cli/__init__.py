"""The ``granphon`` command: one subcommand per task (ASE style).

The parser and entry point live in :mod:`granphon.cli.app`; each subcommand in its
own module ``granphon.cli.<name>``; options shared by several subcommands in
:mod:`granphon.cli.common`.  ``granphon`` (the console script) and
``python -m granphon`` both call :func:`main`.
"""

from .app import SUBCOMMANDS, build_parser, main

__all__ = ["SUBCOMMANDS", "build_parser", "main"]
