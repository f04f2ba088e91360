"""Packings through extended XYZ (``ase.io.write/read(..., format="extxyz")``).

A packing is an ``ase.Atoms`` in metres with per-bead arrays ``diameter`` (m) and
``density`` (kg/m^3); extxyz keeps every per-atom array as a column, so a plain
``ase.io.write``/``ase.io.read`` already round-trips them.  But ASE writes the
columns with a fixed ``%16.8f``: in metres that keeps only 1e-8 m, a relative error
of 5e-6 on the positions and diameters of 2 mm beads (and total loss for
micrometre beads).  :func:`write_extxyz` therefore writes lengths (positions,
cell, ``diameter``) in units of the mean bead diameter, records that unit (m) in
the comment line as ``granphon_length_unit``, and :func:`read_extxyz` scales back;
the file stays a standard extxyz that any ASE tool reads (beads then look like
unit spheres in ``ase gui``).  Files without the key (plain ASE output in metres)
are read as metres.
"""

from __future__ import annotations

import numpy as np

from ..build import length_scale, validate_packing
from ..errors import GranphonError
from .output import check_output_path

__all__ = ["write_extxyz", "read_extxyz", "LENGTH_UNIT_KEY"]

#: Key of ``atoms.info`` (and of the extxyz comment line) holding the length unit in m.
LENGTH_UNIT_KEY = "granphon_length_unit"

#: Per-bead arrays that are lengths (scaled with the positions).
LENGTH_ARRAYS = ("diameter",)


def write_extxyz(atoms, filename, force: bool = False) -> None:
    """Write a packing (or a list of packings) as extended XYZ.

    Parameters
    ----------
    atoms : ase.Atoms or list of ase.Atoms
        Packings in metres with ``diameter``/``density`` arrays (any further
        per-bead arrays and ``info`` entries are written too).
    filename : str or path
        Output file; its directory must exist.
    force : bool
        Overwrite an existing file.

    Raises
    ------
    GranphonError
        Not a valid packing, missing directory, existing file without ``force``.
    """
    import ase.io

    images = [atoms] if not isinstance(atoms, (list, tuple)) else list(atoms)
    if not images:
        raise GranphonError("nothing to write: give at least one packing")
    path = check_output_path(filename, force)
    out = []
    for a in images:
        validate_packing(a)
        unit = length_scale(a)
        b = a.copy()
        b.calc = None
        b.set_cell(np.asarray(a.cell) / unit, scale_atoms=False)
        b.set_positions(a.get_positions() / unit)
        for name in LENGTH_ARRAYS:
            b.set_array(name, a.arrays[name] / unit)
        b.info[LENGTH_UNIT_KEY] = float(unit)
        out.append(b)
    ase.io.write(str(path), out, format="extxyz")


def read_extxyz(filename, index=None):
    """Read packings written by :func:`write_extxyz` (or plain extxyz in metres).

    Parameters
    ----------
    filename : str or path
    index : int, slice or str, optional
        As in ``ase.io.read``; default: the last image (a single ``Atoms``).

    Returns
    -------
    ase.Atoms or list of ase.Atoms
        In metres, with the per-bead arrays; validated as packings.

    Raises
    ------
    GranphonError
        Missing file, unreadable file, or a structure that is not a packing (no
        ``diameter``/``density``: add them with :func:`granphon.make_packing`).
    """
    import ase.io

    try:
        images = ase.io.read(str(filename), index=":" if index is None else index, format="extxyz")
    except FileNotFoundError:
        raise GranphonError(f"no such file: {str(filename)!r}") from None
    except Exception as exc:  # noqa: BLE001 - ASE's parser raises many types
        raise GranphonError(f"cannot read {str(filename)!r} as extxyz: {exc}") from None
    single = not isinstance(images, list)
    images = [images] if single else images
    out = []
    for a in images:
        unit = float(a.info.pop(LENGTH_UNIT_KEY, 1.0))
        if unit != 1.0:
            a.set_cell(np.asarray(a.cell) * unit, scale_atoms=False)
            a.set_positions(a.get_positions() * unit)
            for name in LENGTH_ARRAYS:
                if name in a.arrays:
                    a.set_array(name, a.arrays[name] * unit)
        a.calc = None
        validate_packing(a)
        out.append(a)
    if index is None:
        return out[-1]
    return out[0] if single else out
