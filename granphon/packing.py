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
    "reduced_cell",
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
        A copy with validated per-bead arrays.

    Raises
    ------
    GranphonError
        Not an ``ase.Atoms``; a diameter or density that is not a positive number (or one
        per bead); a packing :func:`validate_packing` refuses.
    """
    _check_atoms(atoms)
    out = atoms.copy()
    n = len(out)
    for name, value in (("diameter", diameter), ("density", density)):
        if value is not None:
            out.set_array(name, _per_bead(name, value, n))
    validate_packing(out)
    return out


#: SI units of the per-bead arrays, for messages.
_UNITS = {"diameter": "m", "density": "kg/m^3"}

#: Smallest packing fraction (bead volume / cell volume) taken for a packing: below it
#: the beads are thousands of diameters apart, a unit mix-up (positions and cell in
#: other units than the diameters), and ASE's neighbour search would bin ~1e9 cells.
MIN_PACKING_FRACTION = 1e-6

#: Largest overlap of a bead with its own periodic image that any contact tolerance
#: (< 0.5, :func:`granphon.crystal.find_contacts`) could accept.
_MAX_TOLERANCE = 0.5

_UNIT_HINT = "diameters and positions are both in metres"


def _check_atoms(atoms: object) -> None:
    if not isinstance(atoms, Atoms):
        raise GranphonError(
            f"expected an ase.Atoms packing, got {type(atoms).__name__}: build one with "
            "granphon.fcc(), granphon.lattice(name) or granphon.make_packing(ase.Atoms(...), "
            "diameter=..., density=...)"
        )


def _per_bead(name: str, value: ArrayLike, n: int) -> np.ndarray:
    """``value`` as a float array of shape (n,), or a GranphonError naming ``name``."""
    unit = _UNITS[name]
    arr = np.asarray(value)
    if arr.dtype.kind not in "biuf":  # text, objects, complex numbers
        try:
            arr = np.asarray(value, dtype=float) if arr.dtype.kind in "US" else None
        except (TypeError, ValueError):
            arr = None
        if arr is None:
            raise GranphonError(
                f"{name} must be real numbers in {unit} (one number, or one per bead), got "
                f"{value!r}"
            )
    if arr.ndim > 1 or (arr.ndim == 1 and len(arr) != n):
        raise GranphonError(
            f"{name} must be one number or one per bead: the packing has {n} bead(s), got "
            f"shape {arr.shape} ({name} in {unit})"
        )
    return np.broadcast_to(arr.astype(float), (n,)).copy()


def validate_packing(atoms: Atoms) -> None:
    """Raise :class:`GranphonError` unless ``atoms`` is a usable packing.

    Usable: an ``ase.Atoms`` with beads, independent periodic cell vectors (``pbc``
    says which; a monolayer or slab is periodic along two, a chain along one),
    positive finite per-bead ``diameter`` (m) and ``density`` (kg/m^3), finite
    positions, no bead larger than the shortest lattice period (it would overlap its
    own image: a unit mix-up) and, in a 3D-periodic cell, beads filling at least
    :data:`MIN_PACKING_FRACTION` of it (else they are lost in it: a unit mix-up).
    """
    _check_atoms(atoms)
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
        arr = atoms.arrays[name]
        ok = arr.dtype.kind in "biuf" and arr.shape == (len(atoms),)
        if not ok or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
            raise GranphonError(
                f"'{name}' must be positive and finite for every bead (SI units: diameter in m, "
                f"density in kg/m^3); got {arr!r}"
            )
    pos = atoms.get_positions()
    if not np.all(np.isfinite(pos)):
        raise GranphonError("bead positions must be finite numbers (m)")
    _check_sizes(atoms, _MAX_TOLERANCE)


def _degenerate(cell: np.ndarray) -> bool:
    """Whether the cell vectors (rows) are linearly dependent (to round-off)."""
    norms = np.linalg.norm(cell, axis=1)
    return bool(np.any(norms == 0) or abs(np.linalg.det(cell)) <= 1e-12 * np.prod(norms))


def reduced_cell(atoms: Atoms) -> tuple[np.ndarray, np.ndarray]:
    """The Minkowski-reduced cell of a packing (shortest cell vectors, same lattice).

    Returns
    -------
    cell : ndarray, shape (3, 3)
        Reduced cell vectors as rows, m (``cell = op @ atoms.cell``).
    op : ndarray of int, shape (3, 3)
        The unimodular matrix: a shift ``S`` in reduced-cell units is ``S @ op`` in units
        of ``atoms.cell``.
    """
    from ase.geometry import minkowski_reduce

    scale = length_scale(atoms)
    rcell, op = minkowski_reduce(np.asarray(atoms.cell, float) / scale, pbc=atoms.pbc)
    return np.asarray(rcell) * scale, np.asarray(op, int)


def _check_sizes(atoms: Atoms, tolerance: float) -> None:
    """Refuse beads larger than the lattice period (a bead would overlap its own periodic
    image by more than ``tolerance``) or beads lost in a huge cell: both are unit mix-ups,
    checked before any neighbour search (which they make hang or overflow)."""
    d = np.asarray(atoms.arrays["diameter"], float)
    rcell, _ = reduced_cell(atoms)
    periodic = rcell[np.asarray(atoms.pbc, bool)]
    if not len(periodic):
        return  # a cluster: no period
    period = float(np.min(np.linalg.norm(periodic, axis=1)))  # the shortest lattice vector
    big = int(np.argmax(d))
    if d[big] * (1.0 - tolerance) > period:
        raise GranphonError(
            f"bead {big} (diameter {d[big]:.6g} m) is larger than the shortest period of the "
            f"cell ({period:.6g} m; {d[big] / period:.3g} times larger): it would overlap its "
            f"own periodic image; check the units: {_UNIT_HINT} (SI), e.g. 2 mm = 2e-3"
        )
    if not np.all(atoms.pbc):
        return  # the extent along free directions is not a volume
    volume = abs(float(np.linalg.det(np.asarray(atoms.cell, float))))
    fraction = float(np.sum(np.pi * d**3 / 6.0)) / volume
    if fraction < MIN_PACKING_FRACTION:
        raise GranphonError(
            f"the beads fill only {fraction:.3g} of the cell volume ({len(d)} bead(s) of mean "
            f"diameter {np.mean(d):.6g} m in {volume:.6g} m^3): they are far too small for "
            f"the cell, a unit mix-up; check the units: {_UNIT_HINT} (SI), e.g. 2 mm = 2e-3"
        )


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
