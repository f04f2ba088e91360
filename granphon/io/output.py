"""The one answer to "may I write this file?".

Every writer of granphon (figures, the command line, extended XYZ, phonopy's
``band.yaml``, LAMMPS inputs) asks :func:`check_output_path` (one file) or
:func:`check_output_paths` (several files, reported together) *before* it does any
work.  The policy lives here only: the parent directory must exist, a directory is
not a file, an existing file is not overwritten unless ``force`` is true, and the
file name ends with one of the allowed suffixes when the writer has a choice of
formats.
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


def check_output_paths(
    filenames: Iterable[str | os.PathLike],
    force: bool = False,
    suffixes: str | Iterable[str] | None = None,
) -> list[Path]:
    """Validate several files to be written; return them as :class:`~pathlib.Path`.

    Parameters
    ----------
    filenames : iterable of str or path-like
        The files a writer is about to create.
    force : bool
        Allow replacing existing files.
    suffixes : str or iterable of str, optional
        Allowed file-name endings, with or without the dot (``"png"``, ``".csv"``),
        compared case-insensitively; ``None`` allows any name.

    Returns
    -------
    list of pathlib.Path

    Raises
    ------
    GranphonError
        A name is not a string or path, its directory does not exist, it is a
        directory, its suffix is not allowed, or (naming every such file at once)
        files exist and ``force`` is false.
    """
    allowed = _normalized_suffixes(suffixes)
    paths = [_as_path(f) for f in filenames]
    for path in paths:
        _check_one(path, allowed)
    existing = [str(p) for p in paths if p.exists()]
    if existing and not force:
        names = ", ".join(repr(p) for p in existing)
        verb = "already exists" if len(existing) == 1 else "already exist"
        raise GranphonError(
            f"{names} {verb} and would be overwritten: pass force=True "
            "(--force on the command line) or choose another file name"
        )
    return paths


def check_output_path(
    filename: str | os.PathLike,
    force: bool = False,
    suffixes: str | Iterable[str] | None = None,
) -> Path:
    """Validate a file to be written and return it as a :class:`~pathlib.Path`.

    Parameters
    ----------
    filename : str or path-like
        The file a writer is about to create.
    force : bool
        Allow replacing an existing file.
    suffixes : str or iterable of str, optional
        Allowed file-name endings (e.g. ``("png", "pdf", "svg")``); ``None`` allows
        any name.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    GranphonError
        The name is not a string or path, the parent directory does not exist, the
        path is a directory, its suffix is not one of ``suffixes``, or the file
        exists and ``force`` is false.
    """
    return check_output_paths([filename], force, suffixes)[0]
