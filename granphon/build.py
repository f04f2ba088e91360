"""Bead packings as :class:`ase.Atoms`, and their symmetry.

A packing is an ``ase.Atoms`` with positions and cell in metres, ``pbc=True`` and
two per-bead arrays: ``diameter`` (m) and ``density`` (kg/m^3).  ASE's own
``masses`` (amu) are not used for the dynamics: each bead's mass
``m = pi rho d^3 / 6`` and moment of inertia ``I = m d^2 / 10`` come from its own
diameter and density (paper, Sec. II).

Geometry (neighbour search, symmetry) is done on positions scaled by the bead
diameter, because ASE's neighbour list and spglib assume lengths of order one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ase import Atoms

from .errors import GranphonError
from .errors import check_positive as _check_positive

__all__ = [
    "fcc",
    "hcp",
    "bcc",
    "sc",
    "make_packing",
    "validate_packing",
    "bead_mass",
    "bead_inertia",
    "length_scale",
    "symmetry",
    "SymmetryReport",
    "LATTICES",
    "lattice",
]

#: Glass beads of the paper's numerical section: diameter 2 mm, density 2000 kg/m^3.
DEFAULT_DIAMETER = 2.0e-3
DEFAULT_DENSITY = 2000.0


def _packing(symbols_n: int, cell, positions, diameter: float, density: float) -> Atoms:
    atoms = Atoms(
        "X" * symbols_n if symbols_n else "",
        positions=np.asarray(positions, float),
        cell=np.asarray(cell, float),
        pbc=True,
    )
    atoms.set_array("diameter", np.full(len(atoms), diameter))
    atoms.set_array("density", np.full(len(atoms), density))
    return atoms


def fcc(
    diameter: float = DEFAULT_DIAMETER,
    density: float = DEFAULT_DENSITY,
    orientation: str = "layers",
) -> Atoms:
    """Face-centred cubic packing of touching beads, one bead per primitive cell.

    Parameters
    ----------
    diameter : float
        Bead diameter ``a`` in m (also the nearest-neighbour distance).
    density : float
        Bead material density ``rho_b`` in kg/m^3.
    orientation : {"layers", "cubic"}
        ``"layers"`` is the paper's orientation (eq. ``eqvecposition``): x normal to
        the square (100) layers, y and z along the in-plane nearest-neighbour
        directions, beads at ``a [l/sqrt2, m + l/2, n + l/2]``.  ``"cubic"`` puts the
        conventional cube edges (length ``a sqrt2``) along x, y, z.

    Returns
    -------
    ase.Atoms
        Positions and cell in m, ``pbc=True``, arrays ``diameter`` and ``density``.
    """
    a = _check_positive("diameter", diameter)
    density = _check_positive("density", density)
    if orientation == "layers":
        cell = a * np.array([[1 / np.sqrt(2), 0.5, 0.5], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    elif orientation == "cubic":
        c = a / np.sqrt(2)
        cell = c * np.array([[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]])
    else:
        raise GranphonError(
            f"unknown FCC orientation {orientation!r}: use 'layers' (the paper's) or 'cubic'"
        )
    return _packing(1, cell, [[0.0, 0.0, 0.0]], a, density)


def hcp(diameter: float = DEFAULT_DIAMETER, density: float = DEFAULT_DENSITY) -> Atoms:
    """Hexagonal close-packed packing, ideal ``c/a = sqrt(8/3)``, c along z.

    Two beads per cell (``a1 = a x``, ``a2 = a (-1/2, sqrt3/2, 0)``), diameter
    ``a`` in m, density in kg/m^3.
    """
    a = _check_positive("diameter", diameter)
    density = _check_positive("density", density)
    c = a * np.sqrt(8.0 / 3.0)
    cell = np.array([[a, 0.0, 0.0], [-a / 2, a * np.sqrt(3) / 2, 0.0], [0.0, 0.0, c]])
    frac = np.array([[1 / 3, 2 / 3, 1 / 4], [2 / 3, 1 / 3, 3 / 4]])
    return _packing(2, cell, frac @ cell, a, density)


def bcc(diameter: float = DEFAULT_DIAMETER, density: float = DEFAULT_DENSITY) -> Atoms:
    """Body-centred cubic packing (8 contacts per bead), cube edges along x, y, z.

    Primitive cell of one bead; cube edge ``2 a / sqrt3``; diameter in m, density
    in kg/m^3.
    """
    a = _check_positive("diameter", diameter)
    density = _check_positive("density", density)
    c = 2 * a / np.sqrt(3)
    cell = c / 2 * np.array([[-1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, -1.0]])
    return _packing(1, cell, [[0.0, 0.0, 0.0]], a, density)


def sc(diameter: float = DEFAULT_DIAMETER, density: float = DEFAULT_DENSITY) -> Atoms:
    """Simple cubic packing (6 contacts per bead), edge ``a`` along x, y, z (m)."""
    a = _check_positive("diameter", diameter)
    density = _check_positive("density", density)
    return _packing(1, a * np.eye(3), [[0.0, 0.0, 0.0]], a, density)


#: Built-in lattices by name, for the command line and :func:`lattice`.
LATTICES = {"fcc": fcc, "hcp": hcp, "bcc": bcc, "sc": sc}


def lattice(
    name: str, diameter: float = DEFAULT_DIAMETER, density: float = DEFAULT_DENSITY, **kwargs
) -> Atoms:
    """Build a built-in packing by name (``"fcc"``, ``"hcp"``, ``"bcc"``, ``"sc"``)."""
    try:
        builder = LATTICES[name.lower()]
    except (KeyError, AttributeError):
        raise GranphonError(
            f"unknown lattice {name!r}: choose one of {', '.join(LATTICES)}"
        ) from None
    return builder(diameter, density, **kwargs)


def make_packing(atoms: Atoms, diameter=None, density=None) -> Atoms:
    """Turn any ``ase.Atoms`` (positions in m) into a packing.

    Parameters
    ----------
    atoms : ase.Atoms
        Periodic structure, positions and cell in metres.
    diameter, density : float or array of shape (n,), optional
        Bead diameters (m) and densities (kg/m^3).  When omitted, existing
        ``diameter``/``density`` arrays of ``atoms`` are kept.

    Returns
    -------
    ase.Atoms
        A copy with ``pbc=True`` and validated per-bead arrays.
    """
    out = atoms.copy()
    n = len(out)
    for name, value in (("diameter", diameter), ("density", density)):
        if value is not None:
            arr = np.broadcast_to(np.asarray(value, float), (n,)).copy()
            out.set_array(name, arr)
    validate_packing(out)
    return out


def validate_packing(atoms: Atoms) -> None:
    """Raise :class:`GranphonError` unless ``atoms`` is a usable packing."""
    if not isinstance(atoms, Atoms):
        raise GranphonError(f"expected an ase.Atoms packing, got {type(atoms).__name__}")
    if len(atoms) == 0:
        raise GranphonError("the packing has no beads: add at least one atom")
    if not np.all(atoms.pbc):
        raise GranphonError(
            "the packing must be periodic in all three directions: set atoms.pbc = True "
            "and give a full 3x3 cell"
        )
    if abs(atoms.cell.volume) <= 0 or not np.isfinite(atoms.cell.volume):
        raise GranphonError(
            "the cell is degenerate (zero volume): give three independent cell vectors in metres"
        )
    for name in ("diameter", "density"):
        if name not in atoms.arrays:
            raise GranphonError(
                f"the packing has no per-bead '{name}' array: use granphon.make_packing(atoms, "
                f"{name}=...) or atoms.set_array('{name}', values)"
            )
        arr = np.asarray(atoms.arrays[name], float)
        if arr.shape != (len(atoms),) or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
            raise GranphonError(
                f"'{name}' must be positive and finite for every bead (SI units: diameter in m, "
                f"density in kg/m^3); got {arr!r}"
            )
    pos = atoms.get_positions()
    if not np.all(np.isfinite(pos)):
        raise GranphonError("bead positions must be finite numbers (m)")


def bead_mass(atoms: Atoms) -> np.ndarray:
    """Bead masses ``m = pi rho d^3 / 6`` in kg, shape (n,)."""
    d = atoms.arrays["diameter"]
    return np.pi * atoms.arrays["density"] * d**3 / 6.0


def bead_inertia(atoms: Atoms) -> np.ndarray:
    """Bead moments of inertia ``I = m d^2 / 10`` in kg m^2, shape (n,)."""
    return bead_mass(atoms) * atoms.arrays["diameter"] ** 2 / 10.0


def length_scale(atoms: Atoms) -> float:
    """The length (m) by which geometry is scaled internally: the mean bead diameter."""
    return float(np.mean(atoms.arrays["diameter"]))


@dataclass(frozen=True)
class SymmetryReport:
    """Space group of a packing (spglib), with beads of different size or density
    counted as different species."""

    international: str
    number: int
    hall: str
    point_group: str
    n_operations: int
    tolerance: float  #: symmetry tolerance in m

    def __str__(self) -> str:
        return f"{self.international} ({self.number})"


def _species(atoms: Atoms) -> np.ndarray:
    key = np.stack([atoms.arrays["diameter"], atoms.arrays["density"]], axis=1)
    key = np.round(key / key.max(axis=0), 9)
    _, numbers = np.unique(key, axis=0, return_inverse=True)
    return numbers.ravel() + 1


def symmetry(atoms: Atoms, tolerance: float = 1e-4) -> SymmetryReport:
    """Space group of a packing through spglib.

    Parameters
    ----------
    atoms : ase.Atoms
        A packing (see :func:`validate_packing`).
    tolerance : float
        Position tolerance *relative to the bead diameter* (dimensionless).

    Returns
    -------
    SymmetryReport
        Symbol and number, e.g. FCC ``Fm-3m`` (225), HCP ``P6_3/mmc`` (194).
    """
    import spglib

    validate_packing(atoms)
    spglib.error.OLD_ERROR_HANDLING = False
    scale = length_scale(atoms)
    cell = (np.asarray(atoms.cell) / scale, atoms.get_scaled_positions(), _species(atoms))
    try:
        ds = spglib.get_symmetry_dataset(cell, symprec=tolerance)
    except Exception as exc:  # spglib.error.SpglibError
        raise GranphonError(
            f"spglib could not find the symmetry: {exc}; try a larger tolerance"
        ) from exc
    return SymmetryReport(
        international=ds.international,
        number=int(ds.number),
        hall=ds.hall,
        point_group=ds.pointgroup,
        n_operations=len(ds.rotations),
        tolerance=tolerance * scale,
    )
