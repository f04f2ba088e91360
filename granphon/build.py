"""The built-in bead packings (FCC, HCP, BCC, SC) as :class:`ase.Atoms`; monolayers,
chains and slabs are homed in :mod:`granphon.lowdim` and re-exported here.

Each builder returns a packing (:mod:`granphon.packing`): positions and cell in
metres, ``pbc=True``, per-bead ``diameter`` (m) and ``density`` (kg/m^3).

For compatibility this module also re-exports the packing helpers
(:func:`make_packing`, :func:`validate_packing`, :func:`bead_mass`,
:func:`bead_inertia`, :func:`length_scale`, homed in :mod:`granphon.packing`) and
the symmetry report (:func:`symmetry`, :class:`SymmetryReport`, homed in
:mod:`granphon.spacegroup`), and :func:`polydisperse` (per-bead diameters of a given
spread, homed in :mod:`granphon.polydisperse`).
"""

from __future__ import annotations

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .errors import GranphonError
from .errors import check_positive as _check_positive
from .lowdim import MONOLAYERS, chain, monolayer, slab
from .packing import (
    DEFAULT_DENSITY,
    DEFAULT_DIAMETER,
    bead_inertia,
    bead_mass,
    length_scale,
    make_packing,
    validate_packing,
)
from .polydisperse import polydisperse
from .spacegroup import SymmetryReport, symmetry
from .spacegroup import species as _species  # noqa: F401 - old private name, kept for users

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
    "MONOLAYERS",
    "monolayer",
    "chain",
    "slab",
    "polydisperse",
]


def _packing(
    symbols_n: int, cell: ArrayLike, positions: ArrayLike, diameter: float, density: float
) -> Atoms:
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
    import inspect

    accepted = set(inspect.signature(builder).parameters) - {"diameter", "density"}
    unknown = sorted(set(kwargs) - accepted)
    if unknown:
        options = ", ".join(sorted(accepted)) or "none"
        hint = " (orientation is an option of 'fcc' only)" if "orientation" in unknown else ""
        raise GranphonError(
            f"lattice {name!r} does not take {', '.join(unknown)}: its options besides "
            f"diameter (m) and density (kg/m^3) are: {options}{hint}"
        )
    return builder(diameter, density, **kwargs)
