"""The one answer to "may I write this file?".

Every writer of granphon (figures, the command line, extended XYZ, phonopy's
``band.yaml``, LAMMPS inputs) asks :func:`check_output_path` (one file) or
:func:`check_output_paths` (several files, reported together) *before* it does any
work.  The policy lives here only: the parent directory must exist, a directory is
not a file, the file name ends with one of the allowed suffixes when the writer has
a choice of formats, and an output never replaces one of the writer's *input* files
(``inputs``: the structure file a command read, say).  An existing output file is
overwritten, as phonopy and ASE do, so that a command can be run again in the same
directory; ``force`` (``--force`` on the command line) is still accepted and changes
nothing.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from ..errors import GranphonError

__all__ = ["check_output_path", "check_output_paths"]


def _as_path(filename: str | os.PathLike) -> Path:
    try:
        return Path(os.fspath(filename))
    except TypeError:
        raise GranphonError(
            f"output file name must be a string or path, got {type(filename).__name__}"
        ) from None


def _normalized_suffixes(suffixes: str | Iterable[str] | None) -> tuple[str, ...] | None:
    if suffixes is None:
        return None
    if isinstance(suffixes, str):
        suffixes = (suffixes,)
    return tuple("." + str(s).lower().lstrip(".") for s in suffixes)


def _check_one(path: Path, suffixes: tuple[str, ...] | None) -> None:
    parent = path.parent if str(path.parent) else Path(".")
    if parent.exists() and not parent.is_dir():
        raise GranphonError(
            f"cannot write {str(path)!r}: {str(parent)!r} is a file, not a directory; "
            "choose another location"
        )
    if not parent.is_dir():
        raise GranphonError(
            f"cannot write {str(path)!r}: directory {str(parent)!r} does not exist; create it "
            f"first (mkdir -p {parent}) or choose another location"
        )
    if path.is_dir():
        raise GranphonError(f"cannot write {str(path)!r}: it is a directory; give a file name")
    if suffixes is not None and path.name.lower() in suffixes:
        raise GranphonError(
            f"cannot write {str(path)!r}: give a file name before the suffix, e.g. 'out{path.name}'"
        )
    if suffixes is not None and path.suffix.lower() not in suffixes:
        raise GranphonError(
            f"cannot write {str(path)!r}: the file name must end with one of {', '.join(suffixes)}"
        )


def _same_file(a: Path, b: Path) -> bool:
    if a.exists() and b.exists():
        return os.path.samefile(a, b)
    return os.path.abspath(a) == os.path.abspath(b)


def check_output_paths(
    filenames: Iterable[str | os.PathLike],
    force: bool = False,
    suffixes: str | Iterable[str] | None = None,
    inputs: Iterable[str | os.PathLike] = (),
) -> list[Path]:
    """Validate several files to be written; return them as :class:`~pathlib.Path`.

    Parameters
    ----------
    filenames : iterable of str or path-like
        The files a writer is about to create.
    force : bool
        Accepted for compatibility and ignored: existing output files are always
        overwritten (input files never are, see ``inputs``).
    suffixes : str or iterable of str, optional
        Allowed file-name endings, with or without the dot (``"png"``, ``".csv"``),
        compared case-insensitively; ``None`` allows any name.
    inputs : iterable of str or path-like
        Files the writer has read (a structure file): an output naming one of them
        is refused, with or without ``force``.

    Returns
    -------
    list of pathlib.Path

    Raises
    ------
    GranphonError
        A name is not a string or path, its directory does not exist, it is a
        directory, its suffix is not allowed, or (naming every such file at once)
        it is one of the ``inputs``.
    """
    del force  # outputs are overwritten; kept in the signature for compatibility
    allowed = _normalized_suffixes(suffixes)
    paths = [_as_path(f) for f in filenames]
    read = [_as_path(f) for f in inputs]
    clobbered = [str(p) for p in paths if any(_same_file(p, r) for r in read)]
    if clobbered:
        names = ", ".join(repr(p) for p in clobbered)
        raise GranphonError(
            f"cannot write {names}: it is an input file that would be overwritten; "
            "choose another output file name"
        )
    for path in paths:
        _check_one(path, allowed)
    return paths


def check_output_path(
    filename: str | os.PathLike,
    force: bool = False,
    suffixes: str | Iterable[str] | None = None,
    inputs: Iterable[str | os.PathLike] = (),
) -> Path:
    """Validate a file to be written and return it as a :class:`~pathlib.Path`.

    Parameters
    ----------
    filename : str or path-like
        The file a writer is about to create.
    force : bool
        Accepted for compatibility and ignored: an existing output file is
        overwritten.
    suffixes : str or iterable of str, optional
        Allowed file-name endings (e.g. ``("png", "pdf", "svg")``); ``None`` allows
        any name.
    inputs : iterable of str or path-like
        Files the writer has read: naming one of them as the output is refused.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    GranphonError
        The name is not a string or path, the parent directory does not exist, the
        path is a directory, its suffix is not one of ``suffixes``, or it is one of
        the ``inputs``.
    """
    return check_output_paths([filename], force, suffixes, inputs)[0]
