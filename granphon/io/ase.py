"""Packings through extended XYZ (``ase.io.write/read(..., format="extxyz")``).

A packing is an ``ase.Atoms`` in metres with per-bead arrays ``diameter`` (m) and
``density`` (kg/m^3); extxyz keeps every per-atom array as a column, so a plain
``ase.io.write``/``ase.io.read`` already round-trips them.  But ASE writes the
columns with a fixed ``%16.8f``: in metres that keeps only 1e-8 m, a relative error
of 5e-6 on the positions and diameters of 2 mm beads (and total loss for
micrometre beads).  :func:`write_extxyz` therefore writes the same standard extxyz
(ASE's own comment line: ``Lattice``, ``Properties``, ``pbc``, ``info``) with every
real column in ``%.16e``, 17 significant digits: lengths stay in metres, exact to
the last bit, and a plain ``ase.io.read``, ``ase gui`` or OVITO open the file in
metres.  Files of earlier granphon versions wrote lengths in units of the mean
bead diameter, with that unit (m) as ``granphon_length_unit`` in the comment line;
:func:`read_extxyz` still scales them back.  Files without the key are metres.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..build import make_packing, validate_packing
from ..errors import GranphonError
from .output import check_output_path

if TYPE_CHECKING:
    from ase import Atoms

PathLike = str | os.PathLike

__all__ = ["write_extxyz", "read_extxyz", "read_structure", "LENGTH_UNIT_KEY"]

#: Key of the extxyz comment line of earlier granphon files: their length unit in m.
LENGTH_UNIT_KEY = "granphon_length_unit"

#: Per-bead arrays that are lengths (scaled with the positions).
LENGTH_ARRAYS = ("diameter",)

#: Columns ASE's writer leaves out or writes itself.
_SKIPPED = ("symbols", "positions", "numbers", "species", "pos")


def _is_images(obj) -> bool:
    from ase import Atoms

    return isinstance(obj, Atoms) or (
        isinstance(obj, (list, tuple)) and bool(obj) and isinstance(obj[0], Atoms)
    )


def _write_frame(fh, atoms: Atoms) -> None:
    """One extxyz frame: ASE's comment line and columns, reals in ``%.16e``."""
    from ase.io.extxyz import output_column_format

    columns = ["symbols", "positions"] + [k for k in atoms.arrays if k not in _SKIPPED]
    arrays = {k: atoms.arrays[k] for k in columns[2:]}
    arrays["symbols"] = np.array(atoms.get_chemical_symbols())
    arrays["positions"] = atoms.get_positions()
    comment, ncols, dtype, fmt = output_column_format(atoms, columns, arrays, True)
    fmt = fmt.replace("%16.8f", "%24.16e")
    data = np.zeros(len(atoms), dtype)
    for column, ncol in zip(columns, ncols, strict=True):
        value = arrays[column]
        if ncol == 1:
            data[column] = np.squeeze(value)
        else:
            for c in range(ncol):
                data[column + str(c)] = value[:, c]
    fh.write(f"{len(atoms)}\n{comment}\n")
    fh.writelines(fmt % tuple(row) for row in data)


def write_extxyz(
    filename: PathLike | Atoms | Sequence[Atoms],
    atoms: Atoms | Sequence[Atoms] | PathLike,
    force: bool = False,
) -> None:
    """Write a packing (or a list of packings) as extended XYZ, in metres.

    The argument order is ``ase.io.write``'s (file first); the older order
    ``write_extxyz(atoms, filename)`` still works, with a ``DeprecationWarning``.

    Parameters
    ----------
    filename : str or path
        Output file; its directory must exist; an existing file is overwritten.
    atoms : ase.Atoms or list of ase.Atoms
        Packings in metres with ``diameter``/``density`` arrays (any further
        per-bead arrays and ``info`` entries are written too).
    force : bool
        Accepted for compatibility and ignored.

    Raises
    ------
    GranphonError
        Not a valid packing, or the directory is missing.
    """
    if _is_images(filename) and not _is_images(atoms):
        warnings.warn(
            "write_extxyz(atoms, filename) is deprecated: write write_extxyz(filename, atoms), "
            "the order of ase.io.write",
            DeprecationWarning,
            stacklevel=2,
        )
        filename, atoms = atoms, filename
    images = [atoms] if not isinstance(atoms, (list, tuple)) else list(atoms)
    if not images:
        raise GranphonError("nothing to write: give at least one packing")
    path = check_output_path(filename, force)
    out = []
    for a in images:
        validate_packing(a)
        b = a.copy()
        b.calc = None
        b.info.pop(LENGTH_UNIT_KEY, None)
        out.append(b)
    with open(path, "w") as fh:
        for b in out:
            _write_frame(fh, b)


def _read_images(filename: PathLike, index, format: str | None) -> tuple[list, bool]:
    """The images ``ase.io.read`` finds in ``filename`` (lengths of granphon's extxyz
    scaled back to metres), not yet validated, and whether ``index`` picked a single
    one; a :class:`GranphonError` naming the file when it is missing, unreadable or
    empty."""
    import ase.io
    from ase.io.formats import UnknownFileTypeError

    name = str(filename)
    if not Path(name).exists():
        raise GranphonError(f"file not found: {name} (no such file or directory)")
    if Path(name).is_dir():
        raise GranphonError(f"{name} is a directory: give a structure file")
    try:
        images = ase.io.read(name, index=":" if index is None else index, format=format)
    except UnknownFileTypeError:
        raise GranphonError(
            f"cannot read {name}: unknown file type; give a structure file that ase.io.read "
            "understands, named by its format (e.g. .extxyz, .xyz, .cif, POSCAR or .vasp, "
            ".pdb; the list: ase info --formats)"
        ) from None
    except Exception as exc:  # noqa: BLE001 - ASE's parsers raise many types
        text = " ".join(str(exc).split()) or type(exc).__name__
        raise GranphonError(
            f"cannot read {name} as {format or 'a structure file'}: {text}; check that the "
            "file is complete and in the format its name says"
        ) from None
    single = not isinstance(images, list)
    images = [images] if single else images
    if not images:
        raise GranphonError(f"{name} holds no structure (an empty file?): give a packing")
    for a in images:
        unit = float(a.info.pop(LENGTH_UNIT_KEY, 1.0))
        if unit != 1.0:
            a.set_cell(np.asarray(a.cell) * unit, scale_atoms=False)
            a.set_positions(a.get_positions() * unit)
            for arr in LENGTH_ARRAYS:
                if arr in a.arrays:
                    a.set_array(arr, a.arrays[arr] * unit)
        a.calc = None
    return images, single


def read_extxyz(filename: PathLike, index: int | slice | str | None = None):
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
        Missing, unreadable or empty file, or a structure that is not a packing (no
        ``diameter``/``density``: add them with :func:`granphon.make_packing`).
    """
    images, single = _read_images(filename, index, "extxyz")
    for a in images:
        validate_packing(a)
    if index is None:
        return images[-1]
    return images[0] if single else images


def read_structure(filename: PathLike, diameter: float | None = None, density: float | None = None):
    """Read a packing from any structure file ``ase.io.read`` understands.

    The format follows the file name or content (``.extxyz`` and ``.xyz`` as
    :func:`read_extxyz`, so granphon's own files keep their units).  Positions and cell
    are in metres; per-bead ``diameter``/``density`` arrays of the file are kept, and
    ``diameter`` (m) / ``density`` (kg/m^3) fill in those the file lacks.

    Parameters
    ----------
    filename : str or path
    diameter, density : float, optional
        For files without the per-bead arrays.

    Returns
    -------
    ase.Atoms
        The last image of the file, as a validated packing.

    Raises
    ------
    GranphonError
        Missing, unreadable or empty file, unknown format, or no diameter/density.
    """
    fmt = "extxyz" if str(filename).lower().endswith((".extxyz", ".xyz")) else None
    atoms = _read_images(filename, None, fmt)[0][-1]
    return make_packing(
        atoms,
        diameter=None if "diameter" in atoms.arrays else diameter,
        density=None if "density" in atoms.arrays else density,
    )
