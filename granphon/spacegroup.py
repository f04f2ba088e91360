"""Symmetry of a packing: one home for spglib and seekpath.

Beads of different diameter or density are different species (:func:`species`);
spglib sees the cell in units of the mean bead diameter (:func:`spglib_cell`),
because its tolerances assume lengths of order one.  Built on that cell:

* :func:`symmetry`: the space group (:class:`SymmetryReport`), also
  ``granphon.symmetry``;
* :func:`irreducible_mesh`: irreducible points of a Gamma-centred k-mesh, for the DOS
  (with the mesh checks :func:`as_mesh` and the folding :func:`grid_kpoints`);
* :func:`seekpath_points`: seekpath's suggested band path in the user's orientation;
* :func:`inversion_permutation`: the bead permutation of an inversion centre, which
  lets :class:`granphon.dynamics.DynamicalMatrix` use the real eigensolver;
* :func:`conventional_cell` and :func:`miller_direction`: crystal directions
  ``[uvw]`` (or hexagonal ``[uvtw]``) of the conventional cell as Cartesian vectors
  in the user's own frame (:func:`resolve_direction` for the ``direction=`` /
  ``miller=`` pair of the long-wave functions).

Rotations of the beads are axial vectors while spglib's operations act on polar
ones; the frequencies and the translational/rotational weights are invariant under
both, so reducing a mesh is exact (see :mod:`granphon.dos`).

spglib is never configured globally: it reports a failure by returning ``None``
(its old error handling, the default of spglib 2.x, with a deprecation warning on
every call) or by raising ``spglib.error.SpglibError`` (the new one, which other
packages such as phonopy switch on); :func:`_call_spglib` turns both into a
:class:`GranphonError` and silences the deprecation warning locally.  Every
argument is validated before it reaches spglib's C code (a negative or NaN
tolerance would crash it).

The module is named ``spacegroup`` because ``granphon.symmetry`` is the function.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .errors import GranphonError, check_positive
from .packing import length_scale, validate_packing

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "species",
    "spglib_cell",
    "SymmetryReport",
    "symmetry",
    "as_mesh",
    "grid_kpoints",
    "irreducible_mesh",
    "seekpath_points",
    "inversion_permutation",
    "conventional_cell",
    "miller_direction",
    "parse_miller",
    "resolve_direction",
]


def species(atoms: Atoms) -> np.ndarray:
    """Species numbers (n,) of int, from 1: beads of equal diameter and density (to 1e-9
    relative) share a number."""
    validate_packing(atoms)
    key = np.stack([atoms.arrays["diameter"], atoms.arrays["density"]], axis=1)
    key = np.round(key / key.max(axis=0), 9)
    _, numbers = np.unique(key, axis=0, return_inverse=True)
    return numbers.ravel() + 1


def spglib_cell(atoms: Atoms) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """spglib's ``(lattice, positions, numbers)`` of a packing: cell rows (3, 3) in units
    of the mean bead diameter, fractional positions (n, 3) wrapped into the cell,
    :func:`species` numbers (n,)."""
    numbers = species(atoms)  # validates the packing
    lattice = np.asarray(atoms.cell, float) / length_scale(atoms)
    return lattice, atoms.get_scaled_positions(), numbers


def _spglib_error_types() -> tuple[type[BaseException], ...]:
    import spglib

    error = getattr(getattr(spglib, "error", None), "SpglibError", None)
    return (error,) if isinstance(error, type) else ()


def _call_spglib(
    function: Callable[..., Any],
    *args: Any,
    what: str,
    fix: str,
    errors: tuple[type[BaseException], ...] = (),
    **kwargs: Any,
) -> Any:
    """``function(*args, **kwargs)`` (spglib's, or seekpath's, which calls spglib), with
    either of spglib's failure modes -- a ``None`` return or ``SpglibError`` -- and the
    given further ``errors`` raised as :class:`GranphonError` "spglib could not
    {what}: ...; {fix}"."""
    import spglib

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", ".*OLD_ERROR_HANDLING", DeprecationWarning)
        try:
            out = function(*args, **kwargs)
        except (*_spglib_error_types(), *errors) as exc:
            raise GranphonError(f"spglib could not {what}: {exc}; {fix}") from None
        if out is None:
            message = getattr(spglib, "get_error_message", lambda: "")() or "it returned no result"
            raise GranphonError(f"spglib could not {what}: {message}; {fix}")
    return out


def _tolerance(name: str, value: float) -> float:
    return check_positive(f"{name} (relative to the bead diameter)", value)


def _dataset(atoms: Atoms, symprec: float, what: str, fix: str) -> Any:
    """spglib's symmetry dataset of a packing (``symprec`` relative to the diameter)."""
    import spglib

    return _call_spglib(
        spglib.get_symmetry_dataset, spglib_cell(atoms), symprec=symprec, what=what, fix=fix
    )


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


def symmetry(atoms: Atoms, tolerance: float = 1e-4) -> SymmetryReport:
    """Space group of a packing through spglib.

    Parameters
    ----------
    atoms : ase.Atoms
        A packing (see :func:`granphon.packing.validate_packing`).
    tolerance : float
        Position tolerance *relative to the bead diameter* (dimensionless, > 0).

    Returns
    -------
    SymmetryReport
        Symbol and number, e.g. FCC ``Fm-3m`` (225), HCP ``P6_3/mmc`` (194).

    Raises
    ------
    GranphonError
        Not a packing, tolerance not finite and positive, or spglib fails.
    """
    tolerance = _tolerance("tolerance", tolerance)
    ds = _dataset(atoms, tolerance, "find the symmetry", "try a larger tolerance")
    return SymmetryReport(
        international=ds.international,
        number=int(ds.number),
        hall=ds.hall,
        point_group=ds.pointgroup,
        n_operations=len(ds.rotations),
        tolerance=tolerance * length_scale(atoms),
    )


def as_mesh(mesh: int | ArrayLike, pbc: ArrayLike = (True, True, True)) -> tuple[int, int, int]:
    """A k-mesh ``(n1, n2, n3)`` (points along each reciprocal vector) from one integer
    or three, or a :class:`GranphonError`.  Along non-periodic cell vectors (``pbc``
    False: a monolayer's normal) the mesh has one point: one integer ``n`` gives
    ``(n, n, 1)`` for a monolayer, and more points there are refused."""
    pbc = np.asarray(pbc, bool)
    try:
        arr = np.asarray(mesh)
        if arr.ndim == 0:
            arr = np.where(pbc, arr, 1)
        if arr.shape != (3,) or not np.all(arr == np.round(arr)):
            raise ValueError
        arr = arr.astype(int)
    except (TypeError, ValueError):
        raise GranphonError(
            f"mesh must be an integer or three integers (k-points along each reciprocal "
            f"vector), got {mesh!r}"
        ) from None
    if np.any(arr < 1):
        raise GranphonError(f"mesh numbers must be at least 1, got {arr.tolist()}")
    if np.any(arr[~pbc] != 1):
        raise GranphonError(
            f"mesh {arr.tolist()} has more than one point along a non-periodic direction "
            f"(pbc = {pbc.tolist()}): wave vectors have no component there; give 1, e.g. "
            f"{np.where(pbc, arr, 1).tolist()}"
        )
    return tuple(int(x) for x in arr)


def grid_kpoints(
    crystal: GranularCrystal, grid: ArrayLike, mesh: tuple[int, int, int]
) -> np.ndarray:
    """Integer mesh addresses ``grid`` (N, 3) of an ``n1 x n2 x n3`` mesh as Cartesian
    wave vectors (N, 3) in rad/m, folded to fractional coordinates in ``[-1/2, 1/2)``."""
    frac = np.asarray(grid) / np.array(mesh)
    frac = frac - np.round(frac + 1e-12)  # fold into the first zone-like box
    return frac @ crystal.reciprocal_cell


def irreducible_mesh(
    crystal: GranularCrystal, mesh: int | ArrayLike, symprec: float = 1e-5
) -> tuple[np.ndarray, np.ndarray]:
    """Irreducible points of a Gamma-centred mesh (spglib, with time reversal).

    Parameters
    ----------
    crystal : GranularCrystal
    mesh : int or (3,) ints
    symprec : float
        Symmetry tolerance relative to the bead diameter (> 0).

    Returns
    -------
    k : ndarray (N_ir, 3)
        Cartesian wave vectors, rad/m.
    weights : ndarray (N_ir,) of int
        Number of mesh points each represents (sum = ``n1 n2 n3``).
    """
    import spglib

    mesh = as_mesh(mesh, crystal.pbc)
    cell = spglib_cell(crystal.atoms)
    symprec = _tolerance("symprec", symprec)
    mapping, grid = _call_spglib(
        spglib.get_ir_reciprocal_mesh,
        np.array(mesh, dtype="intc"),
        cell,
        is_shift=[0, 0, 0],
        symprec=symprec,
        what="reduce the mesh",
        fix="use symmetry=False",
    )
    ir, weights = np.unique(mapping, return_counts=True)
    return grid_kpoints(crystal, grid[ir], mesh), weights


def seekpath_points(crystal: GranularCrystal) -> list[tuple[str, np.ndarray] | None]:
    """seekpath's suggested path (HPKOT convention) as explicit points in the crystal's
    own reciprocal basis, from ``seekpath.get_path_orig_cell`` (which, unlike
    ``seekpath.get_path``, keeps the user's orientation); ``None`` marks a jump.

    Returns
    -------
    list of (label, (3,) fractional point) or None
        Ready for :func:`granphon.bands.band_path`.
    """
    import seekpath
    from seekpath.hpkot import SymmetryDetectionError

    res = _call_spglib(
        seekpath.get_path_orig_cell,
        spglib_cell(crystal.atoms),
        with_time_reversal=True,
        what="find a seekpath path for this cell",
        fix="give the path explicitly",
        errors=(SymmetryDetectionError, ValueError),
    )
    coords = res["point_coords"]
    label = {"GAMMA": "G"}
    points = []
    for start, end in res["path"]:
        if points and points[-1][0] != label.get(start, start):
            points.append(None)
        if not points or points[-1] is None:
            points.append((label.get(start, start), coords[start]))
        points.append((label.get(end, end), coords[end]))
    return points


def inversion_permutation(atoms: Atoms) -> np.ndarray | None:
    """Bead permutation (n,) of an inversion symmetry ``x -> -x + t`` of the packing, or
    None.

    If bead 0 goes to bead j, then ``t = x_0 + x_j``: the n candidates are tried at once
    (beads of different diameter or density never map onto each other); positions
    match to 1e-6 of the smallest diameter.
    """
    frac = atoms.get_scaled_positions()
    numbers = species(atoms)
    cell = np.asarray(atoms.cell)
    tol = 1e-6 * float(np.min(atoms.arrays["diameter"]))
    t = frac[0] + frac  # (n_candidates, 3)
    image = t[:, None, :] - frac[None, :, :]  # image of bead i under candidate c
    diff = image[:, :, None, :] - frac[None, None, :, :]
    diff -= np.round(diff)
    dist = np.linalg.norm(diff @ cell, axis=-1)  # (c, i, j)
    dist[:, numbers[:, None] != numbers[None, :]] = np.inf
    perm = np.argmin(dist, axis=2)
    close = np.take_along_axis(dist, perm[:, :, None], 2)[:, :, 0] < tol
    for c in np.flatnonzero(close.all(axis=1)):
        if len(np.unique(perm[c])) == len(frac):
            return perm[c]
    return None


def _conventional(atoms: Atoms, tolerance: float) -> tuple[np.ndarray, int]:
    ds = _dataset(
        atoms,
        _tolerance("tolerance", tolerance),
        "find the conventional cell",
        "give the direction as a Cartesian vector (direction=) instead",
    )
    conv = np.linalg.inv(ds.transformation_matrix).T @ np.asarray(atoms.cell, float)
    return conv, int(ds.number)


def conventional_cell(atoms: Atoms, tolerance: float = 1e-4) -> np.ndarray:
    """The conventional cell of spglib's standardisation, as rows (3, 3) in m, expressed
    in the packing's own Cartesian frame (``inv(P)^T @ cell`` with spglib's
    transformation matrix ``P``; no rotation into spglib's standard orientation).

    For the paper's FCC "layers" orientation the rows are the cube edges
    ``a sqrt2 (1, 0, 0)``, ``a (0, 1, 1)``, ``a (0, -1, 1)`` (in some order); for HCP
    the hexagonal ``a1, a2, c``.  ``tolerance`` is relative to the bead diameter.
    """
    return _conventional(atoms, tolerance)[0]


def split_components(text: str) -> list[str]:
    """``"1,1,1"``, ``"1 -1 0"``, ``"[111]"``, ``"(0.3, 0.5, 1)"`` -> its components as
    strings (a run of 3 or 4 digits without separators is one digit each)."""
    parts = text.strip().strip("[]()<>").replace(",", " ").split()
    if len(parts) == 1 and parts[0].isdigit() and len(parts[0]) in (3, 4):
        parts = list(parts[0])
    return parts


def read_components(direction: str | ArrayLike) -> ArrayLike:
    """A direction given as text (``"1,1,1"``, ``"110"``, ``"0.3 0.5 0.8"``) as a list of
    floats; anything else unchanged."""
    if not isinstance(direction, str):
        return direction
    try:
        return [float(p) for p in split_components(direction)]
    except ValueError:
        raise GranphonError(
            f"cannot read direction {direction!r}: give three Cartesian components, "
            "e.g. '1,0,0' or '1,1,1'"
        ) from None


def parse_miller(uvw: str | ArrayLike) -> np.ndarray:
    """Miller indices of a direction: 3 integers ``[uvw]`` or 4 ``[uvtw]`` (hexagonal),
    as a sequence or a string ``"1,1,1"``, ``"1 -1 0"``, ``"[111]"`` (separators are
    needed when an index is negative or has two digits)."""
    try:
        if isinstance(uvw, str):
            arr = np.array([float(p) for p in split_components(uvw)])
        else:
            arr = np.asarray(uvw, float)
    except (TypeError, ValueError):
        arr = np.zeros(0)
    if (
        arr.shape not in ((3,), (4,))
        or not np.all(np.isfinite(arr))
        or np.any(arr != np.round(arr))
    ):
        raise GranphonError(
            f"miller must be 3 integer indices [uvw] (or 4, [uvtw], for a hexagonal cell) of "
            f"a direction in the conventional cell, e.g. '1,1,1' or '1,-1,0'; got {uvw!r}"
        )
    if not np.any(arr):
        raise GranphonError(f"miller indices {uvw!r} are all zero: give a direction such as 1,0,0")
    return arr.astype(int)


def miller_label(uvw: ArrayLike) -> str:
    """``[111]`` for small non-negative indices, ``[1,-1,0]`` otherwise."""
    idx = [int(x) for x in np.asarray(uvw).ravel()]
    compact = all(0 <= x <= 9 for x in idx)
    return "[" + ("" if compact else ",").join(map(str, idx)) + "]"


def miller_direction(atoms: Atoms, uvw: str | ArrayLike, tolerance: float = 1e-4) -> np.ndarray:
    """Cartesian unit vector (3,) of the crystal direction ``[uvw]`` of the conventional
    cell (:func:`conventional_cell`), in the packing's own frame.

    ``uvw`` (see :func:`parse_miller`) may be four-index ``[uvtw]`` for a hexagonal or
    trigonal cell (``t = -(u + v)``; ``[uvtw] = [u - t, v - t, w]``).  Example: for the
    paper's FCC "layers" orientation ``[111]`` is ``(sqrt2, 1, 1)/2`` (or an equivalent
    body diagonal), not the Cartesian ``(1, 1, 1)``.
    """
    idx = parse_miller(uvw)
    conv, number = _conventional(atoms, tolerance)
    if len(idx) == 4:
        u, v, t, w = idx
        if not 143 <= number <= 194:
            raise GranphonError(
                f"four-index miller {uvw!r} is for hexagonal cells, but this packing's space "
                f"group is {number}: give three indices [uvw]"
            )
        if t != -(u + v):
            raise GranphonError(
                f"four-index miller [uvtw] = {uvw!r} needs t = -(u + v) = {-(u + v)}, got t = "
                f"{t}: fix the third index, or give three indices [uvw]"
            )
        idx = np.array([u - t, v - t, w])
    vec = idx @ conv
    return vec / np.linalg.norm(vec)


def resolve_direction(
    atoms: Atoms, direction: ArrayLike | None, miller: str | ArrayLike | None
) -> tuple[np.ndarray, str]:
    """The propagation direction of ``direction=`` (Cartesian components, any length)
    or ``miller=`` (conventional-cell indices, :func:`miller_direction`), exactly one
    of them: ``(vector (3,), description)``; the description says which one is
    meant, e.g. ``"Cartesian (1, 1, 1)"`` or
    ``"[111] (conventional cell) = Cartesian (0.7071, 0.5, 0.5)"``.  A Cartesian
    vector is returned as given (not normalised, not validated beyond its reading)."""
    if (direction is None) == (miller is None):
        raise GranphonError(
            "give exactly one of direction= (Cartesian components, e.g. (1, 1, 1)) and "
            "miller= (crystal indices [uvw] of the conventional cell, e.g. '1,1,1'; on the "
            "command line --direction or --miller)"
        )
    if miller is not None:
        unit = miller_direction(atoms, miller)
        cart = ", ".join(f"{x:.4g}" for x in unit)
        return (
            unit,
            f"{miller_label(parse_miller(miller))} (conventional cell) = Cartesian ({cart})",
        )
    d = np.asarray(read_components(direction))
    try:
        text = ", ".join(f"{float(x):.4g}" for x in np.ravel(d))
    except (TypeError, ValueError):
        text = repr(direction)
    return d, f"Cartesian ({text})"
