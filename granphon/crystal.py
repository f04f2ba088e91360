"""The granular crystal: contacts of a packing and its 6-DOF force constants.

Degrees of freedom of bead ``i`` are ``(u_x, u_y, u_z, w_x, w_y, w_z)`` at rows
``6 i ... 6 i + 5`` (displacement in m, rotation in rad).  The force constants are
the contact law's 6x6 blocks (:func:`granphon.contacts.contact_blocks`, paper's eqs.
``eqforce``, ``eqmoment``, ``eqmotrot``) summed over the contact list.

A :class:`GranularCrystal` is immutable: its arrays are read-only, its attributes
cannot be rebound and :attr:`GranularCrystal.atoms` is a copy, so that the cached
dynamical matrix always describes it.  To change a packing or a law, build a new
crystal.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .build import bead_inertia, bead_mass, length_scale, validate_packing
from .contacts import ContactLaw, contact_blocks, cross_matrix
from .errors import GranphonError, ReadOnlyError
from .packing import _UNIT_HINT, _check_sizes, reduced_cell

if TYPE_CHECKING:
    from phonopy import Phonopy

    from .bands import BandStructure
    from .dos import DensityOfStates
    from .dynamics import DynamicalMatrix, Modes

__all__ = ["Contacts", "GranularCrystal", "cross_matrix", "contact_blocks", "find_contacts"]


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

    def __post_init__(self) -> None:
        # read-only copies: the crystal caches its dynamical matrix from these arrays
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


def find_contacts(atoms: Atoms, contact: ContactLaw, tolerance: float = 1e-3) -> Contacts:
    """Detect the contacts of a packing with ASE's neighbour list.

    Two beads touch when their centre distance is ``(d_i + d_j) / 2`` within
    ``tolerance`` (relative).  The search runs on positions scaled by the mean bead
    diameter (ASE's binning assumes lengths of order one) in the Minkowski-reduced cell
    (:func:`granphon.packing.reduced_cell`; ASE's search is slow on skewed cells); the
    shifts are expressed in the packing's own cell.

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
        pbc=True,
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
    reverse = np.concatenate([np.arange(m, 2 * m), np.arange(m)])
    return Contacts(ii, jj, shift, vector, normal, r_i, r_j, k_n, k_s, g_b, g_t, reverse)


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


class GranularCrystal:
    """A periodic bead packing with its contact law: the object everything reads.

    The crystal is immutable (its dynamical matrix is cached): arrays are read-only,
    attributes cannot be rebound, and :attr:`atoms` returns a copy.  To change the
    packing or the law, build a new crystal.

    Parameters
    ----------
    atoms : ase.Atoms
        A packing (positions and cell in m, ``pbc=True``, arrays ``diameter`` in m
        and ``density`` in kg/m^3); see :mod:`granphon.build`.  It is copied.
    contact : ContactLaw
        :class:`~granphon.LinearContact` or :class:`~granphon.HertzMindlin`.
    tolerance : float
        Relative tolerance of contact detection (default 1e-3).

    Attributes
    ----------
    contact : ContactLaw
        The contact law.
    tolerance : float
        Relative tolerance of contact detection.
    contacts : Contacts
        Directed contact list (read-only arrays).
    mass, inertia : ndarray (n,)
        Bead masses (kg) and moments of inertia (kg m^2), read-only.
    onsite : ndarray (n, 6, 6)
        Real-space force constants of each bead with itself (N/m, N, N m/rad),
        read-only.
    offsite : ndarray (E, 6, 6)
        Force-constant block of each directed contact ``i -> j``, read-only.
    """

    def __init__(self, atoms: Atoms, contact: ContactLaw, tolerance: float = 1e-3):
        if not isinstance(contact, ContactLaw):
            raise GranphonError(
                f"contact must be a granphon contact law (LinearContact or HertzMindlin), got "
                f"{type(contact).__name__}"
            )
        validate_packing(atoms)
        tolerance = _check_tolerance(tolerance)
        own = atoms.copy()
        contacts = find_contacts(own, contact, tolerance)
        c = contacts
        H_ii, H_ij = contact_blocks(c.normal, c.r_i, c.r_j, c.k_n, c.k_s, c.g_b, c.g_t)
        onsite = np.zeros((len(own), 6, 6))
        np.add.at(onsite, c.i, H_ii)
        init = object.__setattr__
        init(self, "_atoms", own)
        init(self, "contact", contact)
        init(self, "tolerance", tolerance)
        init(self, "contacts", contacts)
        init(self, "mass", _read_only(bead_mass(own)))
        init(self, "inertia", _read_only(bead_inertia(own)))
        init(self, "onsite", _read_only(onsite))
        init(self, "offsite", _read_only(H_ij))
        init(self, "_dyn", None)

    def __setattr__(self, name: str, value) -> None:
        raise ReadOnlyError(
            f"a GranularCrystal is immutable (it caches its dynamical matrix): cannot set "
            f"{name!r}; build a new crystal, e.g. GranularCrystal(atoms, contact)"
        )

    def __setstate__(self, state: dict) -> None:  # copies and pickles stay read-only
        for name, value in state.items():
            if isinstance(value, np.ndarray):
                value = _read_only(value)
            object.__setattr__(self, name, value)

    def __delattr__(self, name: str) -> None:
        raise ReadOnlyError(
            f"a GranularCrystal is immutable: cannot delete {name!r}; build a new crystal"
        )

    # --- plain properties -------------------------------------------------------------
    @property
    def atoms(self) -> Atoms:
        """The packing as :class:`ase.Atoms`: a copy (changing it leaves the crystal as it
        is; build a new crystal from the changed copy)."""
        return self._atoms.copy()

    @property
    def n_beads(self) -> int:
        """Number of beads in the cell."""
        return len(self._atoms)

    @property
    def n_branches(self) -> int:
        """Number of dispersion branches, ``6 n_beads``."""
        return 6 * len(self._atoms)

    @property
    def cell(self) -> np.ndarray:
        """Cell vectors as rows, m, shape (3, 3) (a copy)."""
        return np.array(self._atoms.cell)

    @property
    def reciprocal_cell(self) -> np.ndarray:
        """Reciprocal vectors as rows including 2 pi (rad/m), shape (3, 3)."""
        return 2 * np.pi * np.asarray(self._atoms.cell.reciprocal())

    @property
    def volume(self) -> float:
        """Cell volume in m^3."""
        return float(abs(self._atoms.cell.volume))

    @property
    def mass_vector(self) -> np.ndarray:
        """Diagonal of the mass matrix ``(m, m, m, I, I, I)`` per bead, shape (6n,)."""
        return np.repeat(np.stack([self.mass, self.inertia], 1), 3, axis=1).ravel()

    @property
    def diameter(self) -> np.ndarray:
        """Bead diameters in m, shape (n,)."""
        return self._atoms.arrays["diameter"].copy()

    def __repr__(self) -> str:
        return (
            f"GranularCrystal({self._atoms.get_chemical_formula()}, n_beads={self.n_beads}, "
            f"contacts={self.contacts.n_undirected}, contact={self.contact!r})"
        )

    # --- the dynamical matrix and its answers (granphon.dynamics) ------------------------
    @property
    def dynamics(self) -> DynamicalMatrix:
        """The :class:`~granphon.dynamics.DynamicalMatrix` of this crystal (cached)."""
        if self._dyn is None:
            from .dynamics import DynamicalMatrix

            object.__setattr__(self, "_dyn", DynamicalMatrix(self))
        return self._dyn

    def dynamical_matrix(self, k: ArrayLike) -> np.ndarray:
        """Mass-scaled dynamical matrix; ``k`` (..., 3) Cartesian rad/m -> (..., 6n, 6n)
        complex Hermitian, in (rad/s)^2.  See :meth:`DynamicalMatrix.matrix`."""
        return self.dynamics.matrix(k)

    def omega(self, k: ArrayLike, progress: bool = False) -> np.ndarray:
        """Angular frequencies (rad/s), ascending; ``k`` (..., 3) rad/m -> (..., 6n)."""
        return self.dynamics.omega(k, progress=progress)

    def modes(self, k: ArrayLike, direction: ArrayLike | None = None) -> Modes:
        """Frequencies, eigenvectors and mode character at ``k`` (..., 3) rad/m; see
        :func:`granphon.dynamics.DynamicalMatrix.modes`."""
        return self.dynamics.modes(k, direction=direction)

    def band_structure(self, path="auto", npoints: int = 200, **kwargs) -> BandStructure:
        """Band structure along a k-path; see :func:`granphon.bands.band_structure`."""
        from .bands import band_structure

        return band_structure(self, path, npoints, **kwargs)

    # --- one-line conveniences to the modules that read a crystal ---------------------
    def to_phonopy(self, supercell: ArrayLike | None = None) -> Phonopy:
        """This crystal as a :class:`phonopy.Phonopy` (two pseudo-atoms per bead, SI in,
        Hz out); see :func:`granphon.io.phonopy.to_phonopy`."""
        from .io.phonopy import to_phonopy

        return to_phonopy(self, supercell)

    def density_of_states(self, mesh: ArrayLike = (20, 20, 20), **kwargs) -> DensityOfStates:
        """Density of states on a k-mesh (per rad/s per cell); see
        :func:`granphon.dos.density_of_states`."""
        from .dos import density_of_states

        return density_of_states(self, mesh, **kwargs)

    def group_velocity(self, k: ArrayLike, direction: ArrayLike | None = None) -> np.ndarray:
        """Group velocities (m/s) at ``k`` (..., 3) rad/m; see
        :func:`granphon.velocity.group_velocity`."""
        from .velocity import group_velocity

        return group_velocity(self, k, direction)

    def phase_velocity(
        self, direction: ArrayLike, wavenumber: ArrayLike | None = None
    ) -> np.ndarray:
        """Phase velocities (m/s) along ``direction``; see
        :func:`granphon.velocity.phase_velocity`."""
        from .velocity import phase_velocity

        return phase_velocity(self, direction, wavenumber)
