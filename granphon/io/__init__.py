"""Interchange with the tools granphon's users live in.

* :mod:`granphon.io.phonopy`: a :class:`phonopy.Phonopy` holding a granular crystal
  (each bead as two pseudo-atoms), and phonopy's ``band.yaml`` written directly
  from a granphon band structure;
* :mod:`granphon.io.ase`: packings through extended XYZ with their per-bead arrays;
* :mod:`granphon.io.lammps`: LAMMPS runs of a crystal (``pair_style granular``), run
  in-process or with ``mpirun``, and their per-layer samples read back (also importable
  as ``granphon.lammps``).

The submodules import phonopy, ASE and LAMMPS lazily, so ``import granphon.io`` is
cheap.
Writers never overwrite an existing file unless ``force=True``, and refuse a
directory that does not exist (:func:`check_output_path`).
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import GranphonError

__all__ = ["check_output_path"]


def check_output_path(filename, force: bool = False) -> Path:
    """Validate a file to be written and return it as a :class:`~pathlib.Path`.

    Raises
    ------
    GranphonError
        The parent directory does not exist, the path is a directory, or the file
        exists and ``force`` is false.
    """
    try:
        path = Path(os.fspath(filename))
    except TypeError:
        raise GranphonError(
            f"output file name must be a string or path, got {type(filename).__name__}"
        ) from None
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise GranphonError(
            f"cannot write {str(path)!r}: directory {str(parent)!r} does not exist; create it "
            "first (mkdir -p) or choose another location"
        )
    if path.is_dir():
        raise GranphonError(f"cannot write {str(path)!r}: it is a directory; give a file name")
    if path.exists() and not force:
        raise GranphonError(
            f"{str(path)!r} already exists and would be overwritten: pass force=True "
            "(--force on the command line) or choose another file name"
        )
    return path
