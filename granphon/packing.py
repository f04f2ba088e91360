"""What a packing is: an :class:`ase.Atoms` with per-bead diameter and density.

A packing has positions and cell in metres, ``pbc`` flags saying which cell vectors
are periodic (all three for a crystal; ``(True, True, False)`` for a monolayer or a
slab, ``(True, False, False)`` for a chain, none for a cluster) and two per-bead arrays:
``diameter`` (m) and ``density`` (kg/m^3).  ASE's own ``masses`` (amu) are not
used for the dynamics: each bead's mass ``m = pi rho d^3 / 6`` and moment of
inertia ``I = m d^2 / 10`` come from its own diameter and density (paper, Sec. II).

Geometry (neighbour search, symmetry) is done on positions scaled by the bead
diameter (:func:`length_scale`), because ASE's neighbour list and spglib assume
lengths of order one.  The built-in lattices are in :mod:`granphon.build`.
"""

from __future__ import annotations

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .errors import GranphonError

#: Glass beads of the paper's numerical section: diameter 2 mm, density 2000 kg/m^3.
DEFAULT_DIAMETER = 2.0e-3
DEFAULT_DENSITY = 2000.0

__all__ = [
    "make_packing",
    "validate_packing",
    "bead_mass",
    "bead_inertia",
    "length_scale",
    "periodic_reciprocal",
]


def make_packing(
    atoms: Atoms, diameter: ArrayLike | None = None, density: ArrayLike | None = None
) -> Atoms:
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
    periodic = np.asarray(atoms.cell)[atoms.pbc]
    if not np.all(np.isfinite(np.asarray(atoms.cell))):
        raise GranphonError("the cell vectors must be finite numbers (m)")
    if len(periodic) and np.linalg.matrix_rank(periodic, tol=1e-12 * np.abs(periodic).max()) < len(
        periodic
    ):
        raise GranphonError(
            "the periodic cell vectors are degenerate (not independent): give independent "
            "cell vectors in metres for every direction with pbc=True"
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


def periodic_reciprocal(atoms: Atoms) -> np.ndarray:
    """Reciprocal vectors of the periodic directions, including 2 pi (rad/m): rows
    (3, 3), zero for the non-periodic cell vectors.

    They lie in the span of the periodic cell vectors (``b_i . a_j = 2 pi delta_ij``
    for periodic ``i, j``), whatever the non-periodic vectors are: wave vectors of a
    monolayer lie in its plane, of a chain along it.
    """
    cell = np.asarray(atoms.cell, float)
    pbc = np.asarray(atoms.pbc, bool)
    out = np.zeros((3, 3))
    if pbc.any():
        out[pbc] = 2 * np.pi * np.linalg.pinv(cell[pbc]).T
    return out
