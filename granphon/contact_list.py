"""The contact list of a packing: which beads touch, through which periodic images.

:func:`find_contacts` detects the contacts with ASE's neighbour list (on positions
scaled by the bead diameter, in the Minkowski-reduced cell, images only along the
periodic directions) and returns a :class:`Contacts` list with every contact seen
from both beads and the law's stiffnesses of each; :class:`~granphon.GranularCrystal`
turns it into force constants.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .contacts import ContactLaw
from .errors import GranphonError
from .packing import (
    _UNIT_HINT,
    _check_sizes,
    bead_mass,
    length_scale,
    reduced_cell,
    validate_packing,
)

__all__ = ["Contacts", "find_contacts", "lever_arms"]


@dataclass(frozen=True)
class Contacts:
    """Directed contact list of a periodic packing: every contact appears twice,
    once from each bead (the paper's sum over beads ``beta`` touching ``alpha``).

    Attributes (E directed contacts)
    --------------------------------
    i, j : int arrays (E,)
        Bead indices in the cell (``j`` may equal ``i`` for a contact with an image).
    shift : int array (E, 3)
        Cell offset of bead ``j``: its position is ``x_j + shift @ cell``.
    vector : float array (E, 3)
        Branch vector ``D = x_j + shift @ cell - x_i`` in m (paper, eq. ``eqDab``).
    normal : float array (E, 3)
        ``D / |D|``.
    r_i, r_j : float arrays (E,)
        Radii (m).
    k_n, k_s, g_b, g_t : float arrays (E,)
        Stiffnesses (N/m, N m/rad).
    reverse : int array (E,)
        Index of the same contact seen from the other bead.
    eta_n, eta_s, eta_b, eta_t : float arrays (E,)
        Dashpots in parallel with the springs (N s/m, N m s/rad); zeros when omitted
        (lossless).
    arm_i, arm_j : float arrays (E,)
        Lever arms (m): distances from the centres of beads ``i`` and ``j`` to the
        contact point, ``arm_i = (|D|^2 + r_i^2 - r_j^2) / (2 |D|)``, ``arm_j = |D| -
        arm_i`` (:func:`lever_arms`); default ``r_i``, ``r_j`` (beads that just touch).
    force : float array (E,)
        Compressive normal force carried in the reference state, N (> 0 pushes the beads
        apart; default 0); read with ``prestress`` (:mod:`granphon.prestress`).
    """

    i: np.ndarray
    j: np.ndarray
    shift: np.ndarray
    vector: np.ndarray
    normal: np.ndarray
    r_i: np.ndarray
    r_j: np.ndarray
    k_n: np.ndarray
    k_s: np.ndarray
    g_b: np.ndarray
    g_t: np.ndarray
    reverse: np.ndarray
    eta_n: np.ndarray | None = None
    eta_s: np.ndarray | None = None
    eta_b: np.ndarray | None = None
    eta_t: np.ndarray | None = None
    arm_i: np.ndarray | None = None
    arm_j: np.ndarray | None = None
    force: np.ndarray | None = None

    def __post_init__(self) -> None:
        defaults = {"arm_i": self.r_i, "arm_j": self.r_j, "force": np.zeros(len(self.i))}
        for name, value in defaults.items():
            if getattr(self, name) is None:
                object.__setattr__(self, name, value)
        # read-only copies: the crystal caches its dynamical matrix from these arrays
        fill_dashpots(self, len(self.i))
        for f in fields(self):
            object.__setattr__(self, f.name, _read_only(getattr(self, f.name)))

    def __setstate__(self, state: dict) -> None:  # copies and pickles stay read-only
        for name, value in state.items():
            object.__setattr__(self, name, _read_only(value))

    def __len__(self) -> int:
        return len(self.i)

    @property
    def n_undirected(self) -> int:
        """Number of distinct contacts per cell."""
        return len(self.i) // 2

    def coordination(self, n_beads: int) -> np.ndarray:
        """Number of contacts of each bead, shape (n_beads,)."""
        return np.bincount(self.i, minlength=n_beads)


def lever_arms(length: ArrayLike, r_i: ArrayLike, r_j: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Distances (m) from the centres of beads ``i`` and ``j`` to their contact point.

    The contact point lies on the plane of the two spheres' overlap lens (the circle
    where their surfaces meet), ``l_i = (|D|^2 + r_i^2 - r_j^2) / (2 |D|)`` from bead
    ``i`` and ``l_j = |D| - l_i`` from bead ``j``: ``|D|/2`` for equal beads (the
    paper's ``D/2``, eq. ``eqforce``), ``r_i`` for beads that just touch.  Because
    ``l_i + l_j = |D|``, a rigid rotation of the pair makes the contact points of the
    two beads move together (no slip), whatever the overlap.

    Parameters
    ----------
    length : array_like, shape (E,)
        Centre distances ``|D|`` (m, > 0).
    r_i, r_j : array_like, shape (E,)
        Radii of the two beads (m).

    Returns
    -------
    arm_i, arm_j : ndarray, shape (E,)
        m.
    """
    d = np.asarray(length, float)
    r_i, r_j = np.asarray(r_i, float), np.asarray(r_j, float)
    arm_i = (d**2 + r_i**2 - r_j**2) / (2.0 * d)
    return arm_i, d - arm_i


def fill_dashpots(contacts: object, n: int) -> None:
    """Set the dashpot fields ``eta_n, eta_s, eta_b, eta_t`` of a frozen contact list
    that are None to zeros (n,) (lossless)."""
    for name in DASHPOTS:
        if getattr(contacts, name) is None:
            object.__setattr__(contacts, name, np.zeros(n))


def _read_only(values: ArrayLike) -> np.ndarray:
    """A read-only copy of ``values`` (any shape and dtype)."""
    out = np.array(values)
    out.flags.writeable = False
    return out


def _positive_shifts(shift: ArrayLike) -> np.ndarray:
    """Which integer cell shifts are lexicographically positive (their first non-zero
    component is positive), exactly for any integers: of ``s`` and ``-s`` exactly one
    is positive unless ``s = 0``.

    Parameters
    ----------
    shift : array_like of int, shape (E, 3)
        Cell offsets (in units of the cell vectors).

    Returns
    -------
    ndarray of bool, shape (E,)
    """
    s = np.asarray(shift)
    nonzero = s != 0
    first = np.argmax(nonzero, axis=1)  # index of the first non-zero component
    lead = np.take_along_axis(s, first[:, None], axis=1)[:, 0]
    return nonzero.any(axis=1) & (lead > 0)


def find_contacts(
    atoms: Atoms,
    contact: ContactLaw,
    tolerance: float = 1e-3,
    held: ArrayLike | None = None,
) -> Contacts:
    """Detect the contacts of a packing with ASE's neighbour list.

    Two beads touch when their centre distance is ``(d_i + d_j) / 2`` within
    ``tolerance`` (relative).  Images are searched only along the periodic cell
    vectors (``atoms.pbc``).  The search runs on positions scaled by the mean bead
    diameter (ASE's binning assumes lengths of order one) in the Minkowski-reduced cell
    (:func:`granphon.packing.reduced_cell`; ASE's search is slow on skewed cells); the
    shifts are expressed in the packing's own cell.

    Parameters
    ----------
    held : array of int, optional
        Beads held by something else (a wall), which may touch no other bead.

    Raises
    ------
    GranphonError
        A tolerance outside (0, 0.5); a bead larger than the lattice period; beads
        overlapping by more than the tolerance; a bead with no contact; a contact law
        whose stiffnesses are not finite, not of the radii's shape or a ``k_n <= 0``.
    """
    from ase.neighborlist import neighbor_list

    validate_packing(atoms)
    tolerance = _check_tolerance(tolerance)
    _check_sizes(atoms, tolerance)
    scale = length_scale(atoms)
    radius = atoms.arrays["diameter"] / 2.0
    # search in the Minkowski-reduced cell (ASE's search is slow on skewed cells), then
    # express the shifts in the user's cell: S_user = S_reduced @ op
    rcell, op = reduced_cell(atoms)
    scaled = Atoms(
        numbers=np.zeros(len(atoms), int),
        positions=atoms.get_positions() / scale,
        cell=rcell / scale,
        pbc=atoms.pbc,
    )
    cutoffs = radius / scale * (1.0 + tolerance)
    i, j, dist, S = neighbor_list("ijdS", scaled, cutoffs, self_interaction=False)
    S = S @ op
    dist = dist * scale
    contact_dist = radius[i] + radius[j]
    overlap = dist < contact_dist * (1.0 - tolerance)
    if np.any(overlap):
        k = int(np.argmax(overlap))
        raise GranphonError(
            f"beads {i[k]} and {j[k]} overlap: centre distance {dist[k]:.6g} m but diameters "
            f"imply contact at {contact_dist[k]:.6g} m (relative overlap "
            f"{1 - dist[k] / contact_dist[k]:.3g} > tolerance {tolerance:g}); fix the positions, "
            "the diameters, or raise the contact tolerance"
        )
    lonely = np.setdiff1d(np.arange(len(atoms)), i)
    if held is not None:
        lonely = np.setdiff1d(lonely, held)
    if len(lonely):
        near = _nearest_distance(atoms, rcell, int(lonely[0]))
        raise GranphonError(
            f"bead(s) {lonely.tolist()} touch no other bead (no centre distance equals the sum "
            f"of radii within relative tolerance {tolerance:g}; bead {lonely[0]} has diameter "
            f"{2 * radius[lonely[0]]:.6g} m and its nearest neighbour at {near:.6g} m): fix "
            f"the positions or diameters ({_UNIT_HINT}), or raise the contact tolerance"
        )
    # keep each contact once (i < j, or an image of itself with a positive shift), then
    # rebuild both directions exactly so that the dynamical matrix is exactly Hermitian
    keep = (i < j) | ((i == j) & _positive_shifts(S))
    i, j, S = i[keep], j[keep], S[keep]
    pos = atoms.get_positions()
    branch = pos[j] + S @ np.asarray(atoms.cell) - pos[i]
    m = len(i)
    ii = np.concatenate([i, j])
    jj = np.concatenate([j, i])
    shift = np.concatenate([S, -S]).astype(int)
    vector = np.concatenate([branch, -branch])
    normal = vector / np.linalg.norm(vector, axis=1, keepdims=True)
    r_i, r_j = radius[ii], radius[jj]
    k_n, k_s, g_b, g_t = _law_stiffness(contact, r_i, r_j)
    mass = bead_mass(atoms)
    eta = law_dashpots(contact, contact.dashpots(r_i, r_j, mass[ii], mass[jj]), len(ii))
    reverse = np.concatenate([np.arange(m, 2 * m), np.arange(m)])
    # the contact point at the contact plane (= r_i for beads that touch exactly); both
    # directions from the same numbers, so that H_ji = H_ij^T exactly
    a_i, a_j = lever_arms(np.linalg.norm(branch, axis=1), radius[i], radius[j])
    arm_i, arm_j = np.concatenate([a_i, a_j]), np.concatenate([a_j, a_i])
    return Contacts(
        ii, jj, shift, vector, normal, r_i, r_j, k_n, k_s, g_b, g_t, reverse, *eta,
        arm_i=arm_i, arm_j=arm_j,
    )  # fmt: skip


def _check_tolerance(tolerance: object) -> float:
    """The relative contact tolerance as a float in (0, 0.5), or a GranphonError."""
    try:
        tol = float(tolerance)
    except (TypeError, ValueError):
        tol = float("nan")
    if not np.isfinite(tol) or not 0 < tol < 0.5:
        raise GranphonError(
            f"contact tolerance must be a relative overlap in (0, 0.5) (default 1e-3: centre "
            f"distances within 0.1 % of the sum of radii touch), got {tolerance!r}"
        )
    return tol


def _nearest_distance(atoms: Atoms, rcell: np.ndarray, bead: int) -> float:
    """Distance (m) from ``bead`` to the nearest other bead or image (27 images of the
    reduced cell ``rcell``: exact or close for a reduced cell, enough for a message)."""
    pos = atoms.get_positions()
    images = np.array(np.meshgrid(*[(-1, 0, 1)] * 3, indexing="ij")).reshape(3, -1).T @ rcell
    d = np.linalg.norm(pos[None, :, :] + images[:, None, :] - pos[bead], axis=2)
    d[d == 0] = np.inf
    return float(d.min())


#: Names and units of the four stiffnesses a contact law returns, for messages.
_STIFFNESSES = (("k_n", "N/m"), ("k_s", "N/m"), ("g_b", "N m/rad"), ("g_t", "N m/rad"))


def _law_stiffness(contact: ContactLaw, r_i: np.ndarray, r_j: np.ndarray) -> list[np.ndarray]:
    """The law's four stiffnesses for every contact, each of shape (E,) (scalars are
    broadcast), checked: finite, and ``k_n > 0`` (negative ``k_s``, ``g_b``, ``g_t`` are a
    softening, e.g. under tension: the eigensolver then reports an unstable packing)."""
    law = type(contact).__name__
    values = contact.stiffness(r_i, r_j)
    try:
        values = list(values)
    except TypeError:
        values = None
    if values is None or len(values) != 4:
        raise GranphonError(
            f"{law}.stiffness(r_i, r_j) must return four values (k_n, k_s, g_b, g_t), got "
            f"{type(values).__name__ if values is None else len(values)}"
        )
    out = []
    for (name, unit), value in zip(_STIFFNESSES, values, strict=True):
        try:
            arr = np.broadcast_to(np.asarray(value, float), r_i.shape).copy()
        except (TypeError, ValueError):
            raise GranphonError(
                f"{law}.stiffness returned {name} of shape {np.shape(value)} for {len(r_i)} "
                f"contacts: return real numbers ({unit}), one or one per contact (the shape of "
                "the radii)"
            ) from None
        # negative k_s, g_b, g_t are a softening (a contact under tension, prestress):
        # allowed, the eigensolver reports an unstable packing; a contact needs k_n > 0
        low = (arr <= 0) if name == "k_n" else np.zeros(arr.shape, bool)
        if not np.all(np.isfinite(arr)) or np.any(low):
            bad = float(arr[~np.isfinite(arr) | low][0])
            rule = " and positive" if name == "k_n" else ""
            raise GranphonError(
                f"{law}.stiffness returned {name} = {bad!r} {unit}: every contact's {name} must "
                f"be finite{rule}; fix the contact law"
            )
        out.append(arr)
    return out


#: Names of the four dashpots of a contact (N s/m, N s/m, N m s/rad, N m s/rad).
DASHPOTS = ("eta_n", "eta_s", "eta_b", "eta_t")


def law_dashpots(contact: ContactLaw, values: object, n: int) -> list[np.ndarray]:
    """The four dashpots ``values`` a law returned (:meth:`ContactLaw.dashpots`), each
    broadcast to (n,) and checked: finite and ``>= 0``."""
    law = type(contact).__name__
    try:
        values = [np.broadcast_to(np.asarray(v, float), (n,)).copy() for v in values]
    except (TypeError, ValueError):
        values = []
    if len(values) != 4:
        raise GranphonError(
            f"{law}.dashpots must return four real values (eta_n, eta_s in N s/m, eta_b, eta_t "
            "in N m s/rad), one or one per contact"
        )
    for name, arr in zip(DASHPOTS, values, strict=True):
        if not np.all(np.isfinite(arr)) or np.any(arr < 0):
            bad = float(arr[~np.isfinite(arr) | (arr < 0)][0])
            raise GranphonError(
                f"{law}.dashpots returned {name} = {bad!r}: every dashpot must be finite and "
                ">= 0 (N s/m or N m s/rad); fix the contact law"
            )
    return values
