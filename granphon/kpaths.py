"""k-paths: an ASE special-point string, ``"auto"``, ``"seekpath"``, an ASE
:class:`~ase.dft.kpoints.BandPath` or explicit fractional points, as a BandPath in
the crystal's own cell (see :mod:`granphon.bands` for the forms a path takes).

Rules every path obeys: at least two distinct k-points, at least two points in every
segment between jumps (ASE would silently drop a lone point), point names that ASE's
path strings can hold, a BandPath only in the crystal's own cell or another basis of
the same lattice, and a memory estimate below :data:`MAX_BAND_BYTES`.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

import numpy as np
from ase.cell import Cell

from .errors import GranphonError, check_int
from .packing import length_scale
from .spacegroup import seekpath_points

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = ["band_path", "scaled_cell", "MAX_BAND_BYTES"]

#: The most memory (bytes) a band structure may take: k-points x branches x
#: eigenvectors (complex), with the dynamical matrices and overlaps built on the way.
#: :func:`band_path` refuses a larger ``npoints`` before computing anything.
MAX_BAND_BYTES = 2**33  # 8.6 GB: a third of a 24 GiB machine

#: A point name ASE's path strings can hold: a capital letter, then lower-case letters
#: or digits ("G", "X", "K1", "Gamma").
_POINT_NAME = re.compile(r"[A-Z][a-z0-9]*")


class _PeriodicCell(Cell):
    """An :class:`ase.cell.Cell` that knows which of its vectors are periodic, so that
    ASE's Bravais-lattice analysis and band paths are those of the 2D (hexagonal,
    square, ...) or 1D lattice of a monolayer, slab or chain."""

    def __init__(self, array: np.ndarray, pbc: np.ndarray) -> None:
        super().__init__(array)
        self.periodic = np.array(pbc, bool)

    def get_bravais_lattice(self, eps: float = 2e-4, *, pbc=None):  # noqa: ANN001, ANN201
        return super().get_bravais_lattice(eps, pbc=self.periodic if pbc is None else pbc)

    def bandpath(self, *args, pbc=None, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN201
        return super().bandpath(*args, pbc=self.periodic if pbc is None else pbc, **kwargs)


def scaled_cell(crystal: GranularCrystal) -> Cell:
    """The crystal's cell in units of the mean bead diameter, as an :class:`ase.cell.Cell`
    (ASE's Bravais-lattice analysis and special points fail on cells in metres) that
    analyses only the periodic directions (``crystal.pbc``)."""
    return _PeriodicCell(crystal.cell / length_scale(crystal.atoms), crystal.pbc)


def _bytes_per_kpoint(crystal) -> int:
    dof = 6 * crystal.n_beads
    return 4 * 16 * dof * dof + 8 * 8 * dof


def _check_memory(crystal, n_kpoints: int) -> None:
    per = _bytes_per_kpoint(crystal)
    need = n_kpoints * per
    if need > MAX_BAND_BYTES:
        dof = 6 * crystal.n_beads
        raise GranphonError(
            f"npoints={n_kpoints} would need about {need / 1e9:.3g} GB ({n_kpoints} k-points x "
            f"{dof} branches x {dof}-component complex eigenvectors), above the limit of "
            f"{MAX_BAND_BYTES / 1e9:.3g} GB (granphon.kpaths.MAX_BAND_BYTES): use "
            f"npoints <= {MAX_BAND_BYTES // per}"
        )


def _check_distinct(points, path) -> None:
    """A band structure needs a path through at least two distinct k-points."""
    points = np.asarray(points, float).reshape(-1, 3)
    if len(points) == 0 or np.all(np.abs(points - points[0]) < 1e-12):
        raise GranphonError(
            f"k-path {path!r} has a single k-point: a band structure needs at least two "
            "distinct points (e.g. 'GX'); for the modes at one wave vector use crystal.modes(k)"
        )


def _check_segments(segments, path) -> None:
    """Every segment between jumps needs two points (ASE silently drops a lone one)."""
    for seg in segments:
        if len(seg) < 2:
            raise GranphonError(
                f"segment {''.join(seg)!r} of k-path {path!r} has a single point: each "
                "segment between jumps needs two or more points, e.g. 'GX,LK'"
            )


def _bandpath_for_crystal(crystal, path):
    """An ASE BandPath made for some cell, in the crystal's own cell: as it is if the
    cells agree (1e-9 relative), converted through Cartesian k if its cell is another
    basis of the same lattice, refused otherwise (its fractional points would mean
    other wave vectors)."""
    from ase.dft.kpoints import BandPath

    own = np.asarray(crystal.cell, float)
    theirs = np.asarray(path.cell, float)
    size = float(np.max(np.linalg.norm(own, axis=1)))
    kpts, special = np.asarray(path.kpts, float), dict(path.special_points)
    if not np.allclose(theirs, own, rtol=0.0, atol=1e-9 * size):
        M = theirs @ np.linalg.pinv(own)
        same = (
            abs(np.linalg.det(theirs)) > 0
            and np.allclose(M, np.round(M), rtol=0.0, atol=1e-6)
            and round(abs(np.linalg.det(np.round(M)))) == 1
        )
        if not same:
            raise GranphonError(
                "this BandPath was made for another cell (another orientation or size; its "
                "fractional k-points would land on other wave vectors of this crystal): pass "
                "the path as a string, e.g. crystal.band_structure('GX'), or make it for this "
                "crystal with granphon.bands.band_path(crystal, 'GX')"
            )
        conv = np.linalg.inv(theirs).T @ own.T  # their fractional k -> Cartesian -> ours
        kpts = kpts @ conv
        special = {name: np.asarray(p, float) @ conv for name, p in special.items()}
    if len(kpts) == 0:
        raise GranphonError("this BandPath has no k-points: give it npoints >= 2")
    _check_distinct(kpts, path.path)
    return BandPath(crystal.atoms.cell, kpts, special, path.path)


def _lattice(cell):
    try:
        return cell.get_bravais_lattice()
    except Exception:  # noqa: BLE001 - ASE raises several types here
        return None


def _string_path(cell, path: str, npoints: int):
    """A BandPath (scaled cell) from an ASE special-point string or "auto"."""
    from ase.dft.kpoints import parse_path_string

    spec = "".join(path.split())  # "G X W" is "GXW"
    lat = _lattice(cell)
    if spec.lower() == "auto":
        if lat is None:
            raise GranphonError(
                "no standard path is known for this cell: give explicit points, e.g. "
                "[('G', (0, 0, 0)), ('X', (0.5, 0, 0))]"
            )
        return cell.bandpath(npoints=npoints)
    if not spec:
        raise GranphonError("the k-path is empty: give special points such as 'GX', or 'auto'")
    segments = parse_path_string(spec)
    if any(not seg for seg in segments):
        raise GranphonError(
            f"k-path {path!r} has an empty segment: separate segments by single commas, with "
            "none at either end, e.g. 'GX,KL'"
        )
    names = [p for seg in segments for p in seg]
    special = cell.bandpath(npoints=2).special_points if lat is not None else {}
    unknown = sorted(set(names) - set(special))
    if unknown:
        raise GranphonError(
            f"unknown special point(s) {unknown} in path {path!r} for this "
            f"{lat.name if lat is not None else 'cell'} lattice; known points: "
            f"{', '.join(sorted(special)) or 'none'} (or give explicit fractional points)"
        )
    _check_distinct([special[n] for n in names], path)
    _check_segments(segments, path)
    return cell.bandpath(spec, npoints=npoints)


def _point_label(label, index: int) -> str:
    """A user's label as one ASE point name ("X_1" -> "X1", "Γ" -> "G")."""
    if not isinstance(label, str):
        raise GranphonError(
            f"label {label!r} of point {index} of the explicit path must be a string, e.g. 'X'"
        )
    name = "G" if label in ("Γ", "GAMMA") else label.replace("_", "")
    if not _POINT_NAME.fullmatch(name):
        raise GranphonError(
            f"label {label!r} of point {index} of the explicit path is not one point name: use "
            "a capital letter followed by lower-case letters or digits, e.g. 'G', 'X', 'K1', "
            "'Gamma'"
        )
    return name


def _explicit_path(cell, path, npoints: int):
    """A BandPath (scaled cell) from (label, fractional point) pairs and None jumps."""
    special, names, current, seen = {}, [], [], 0
    try:
        for item in path:
            if item is None:
                if current:
                    names.append(current)
                current = []
                continue
            label, point = item
            label = _point_label(label, seen)
            seen += 1
            point = np.asarray(point, float)
            if point.shape != (3,) or not np.all(np.isfinite(point)):
                raise ValueError("each point needs three finite fractional coordinates")
            base, n = label, 1
            while label in special and not np.allclose(special[label], point):
                n += 1
                label = f"{base}{n}"
            special[label] = point
            current.append(label)
    except GranphonError:
        raise
    except (TypeError, ValueError) as exc:
        raise GranphonError(
            f"explicit path must be a sequence of (label, (f1, f2, f3)) pairs or None for a "
            f"jump: {exc}"
        ) from None
    if current:
        names.append(current)
    _check_distinct([special[n] for seg in names for n in seg], path)
    _check_segments(names, path)
    spec = ",".join("".join(s) for s in names)
    return cell.bandpath(spec, npoints=npoints, special_points=special)


def band_path(crystal: Any, path: Any = "auto", npoints: int = 200):
    """An :class:`ase.dft.kpoints.BandPath` in the crystal's own cell (metres).

    Parameters
    ----------
    crystal : GranularCrystal
    path : str, BandPath or sequence of (label, fractional point) / None
        See the module docstring; ``"seekpath"`` takes seekpath's suggested path in
        the user's orientation (:func:`granphon.spacegroup.seekpath_points`).  A
        BandPath made for another basis of the same lattice is converted through its
        Cartesian k-points; one made for another orientation or size is refused.  A
        path must pass through at least two distinct k-points (a single point, as a
        string ``"G"`` or explicit, is refused: use ``crystal.modes(k)``).
    npoints : int
        Total number of k-points along the path (>= 2; at most what
        :data:`MAX_BAND_BYTES` of memory allows).

    Raises
    ------
    GranphonError
        Unknown special point, unusable path specification, too few or too many points,
        a BandPath of another cell.
    """
    from ase.dft.kpoints import BandPath

    if not hasattr(crystal, "reciprocal_cell"):
        raise GranphonError(
            f"a band structure needs a GranularCrystal, got {type(crystal).__name__}: build one "
            "with granphon.GranularCrystal(atoms, contact)"
        )
    npoints = check_int("npoints", npoints, 2)
    if isinstance(path, BandPath):
        _check_memory(crystal, len(path.kpts))
        return _bandpath_for_crystal(crystal, path)
    _check_memory(crystal, npoints)
    if isinstance(path, str) and path.strip().lower() == "seekpath":
        path = seekpath_points(crystal)
    cell = scaled_cell(crystal)
    if isinstance(path, str):
        bp = _string_path(cell, path, npoints)
    else:
        bp = _explicit_path(cell, path, npoints)
    return BandPath(crystal.atoms.cell, bp.kpts, bp.special_points, bp.path)
