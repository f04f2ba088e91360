"""The granular crystal: contacts of a packing and its 6-DOF force constants.

Degrees of freedom of bead ``i`` are ``(u_x, u_y, u_z, w_x, w_y, w_z)`` at rows
``6 i ... 6 i + 5`` (displacement in m, rotation in rad).

Contact kinematics (general form of the paper's eqs. ``eqforce``, ``eqmoment``,
``eqmotrot``): for a contact from bead ``i`` (radius ``r_i``) to bead ``j``
(radius ``r_j``) with unit normal ``n`` (from ``i`` to ``j``), the contact point
lies at ``r_i n`` from bead ``i`` and

* relative displacement ``delta = u_j - u_i + n x (r_i w_i + r_j w_j)``,
* relative rotation ``theta = w_j - w_i``,
* force on ``i``: ``F = K delta``; torque on ``i``: ``G theta + r_i n x F``.

For equal beads (``r_i = r_j = a/2``, ``D = a n``) this is exactly the paper's
law with ``delta = u_j - u_i + 1/2 D x (w_i + w_j)``.  The law derives from the
contact energy ``1/2 delta.K.delta + 1/2 theta.G.theta``, so the 12x12 contact
stiffness is ``B^T K B + A^T G A`` with ``delta = B q``, ``theta = A q``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ase import Atoms

from .build import bead_inertia, bead_mass, length_scale, validate_packing
from .contacts import ContactLaw
from .errors import GranphonError

__all__ = ["Contacts", "GranularCrystal", "cross_matrix", "contact_blocks", "find_contacts"]


def cross_matrix(v: np.ndarray) -> np.ndarray:
    """Matrices ``[v]_x`` with ``[v]_x w = v x w``; ``v`` shape (..., 3) -> (..., 3, 3)."""
    v = np.asarray(v, float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def contact_blocks(normal, r_i, r_j, k_n, k_s, g_b, g_t):
    """The 6x6 stiffness blocks of contacts, the one place the contact law is written.

    Parameters
    ----------
    normal : ndarray, shape (E, 3)
        Unit normals from bead ``i`` to bead ``j``.
    r_i, r_j : ndarray, shape (E,)
        Radii (m) of the two beads.
    k_n, k_s : ndarray, shape (E,)
        Normal and sliding stiffness (N/m).
    g_b, g_t : ndarray, shape (E,)
        Rolling and twisting stiffness (N m/rad).

    Returns
    -------
    H_ii, H_ij : ndarray, shape (E, 6, 6)
        With ``q = (u, w)`` of each bead, the generalised force on bead ``i`` from
        this contact is ``-(H_ii q_i + H_ij q_j)`` (N and N m).  The blocks of bead
        ``j`` follow from the reversed contact: ``H_jj = H_ii(-n, r_j, r_i)`` and
        ``H_ji = H_ij^T``.
    """
    n = np.asarray(normal, float)
    nn = n[:, :, None] * n[:, None, :]
    eye = np.eye(3)
    K = k_n[:, None, None] * nn + k_s[:, None, None] * (eye - nn)
    G = g_t[:, None, None] * nn + g_b[:, None, None] * (eye - nn)
    N = cross_matrix(n)
    E = len(n)
    B_i = np.zeros((E, 3, 6))
    B_j = np.zeros((E, 3, 6))
    B_i[:, :, :3] = -eye
    B_i[:, :, 3:] = r_i[:, None, None] * N
    B_j[:, :, :3] = eye
    B_j[:, :, 3:] = r_j[:, None, None] * N
    KB_j = K @ B_j
    KB_i = K @ B_i
    Bt_i = B_i.transpose(0, 2, 1)
    H_ii = Bt_i @ KB_i
    H_ij = Bt_i @ KB_j
    H_ii[:, 3:, 3:] += G
    H_ij[:, 3:, 3:] -= G
    return H_ii, H_ij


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

    def __len__(self) -> int:
        return len(self.i)

    @property
    def n_undirected(self) -> int:
        """Number of distinct contacts per cell."""
        return len(self.i) // 2

    def coordination(self, n_beads: int) -> np.ndarray:
        """Number of contacts of each bead, shape (n_beads,)."""
        return np.bincount(self.i, minlength=n_beads)


def find_contacts(atoms: Atoms, contact: ContactLaw, tolerance: float = 1e-3) -> Contacts:
    """Detect the contacts of a packing with ASE's neighbour list.

    Two beads touch when their centre distance is ``(d_i + d_j) / 2`` within
    ``tolerance`` (relative).  The search runs on positions scaled by the mean bead
    diameter (ASE's binning assumes lengths of order one).

    Raises
    ------
    GranphonError
        Beads overlapping by more than the tolerance, or a bead with no contact.
    """
    from ase.neighborlist import neighbor_list

    validate_packing(atoms)
    if not np.isfinite(tolerance) or not 0 < tolerance < 0.5:
        raise GranphonError(f"contact tolerance must be in (0, 0.5), got {tolerance!r}")
    scale = length_scale(atoms)
    radius = atoms.arrays["diameter"] / 2.0
    scaled = Atoms(
        numbers=np.zeros(len(atoms), int),
        positions=atoms.get_positions() / scale,
        cell=np.asarray(atoms.cell) / scale,
        pbc=True,
    )
    cutoffs = radius / scale * (1.0 + tolerance)
    i, j, dist, S = neighbor_list("ijdS", scaled, cutoffs, self_interaction=False)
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
        raise GranphonError(
            f"bead(s) {lonely.tolist()} touch no other bead (no centre distance equals the sum "
            f"of radii within relative tolerance {tolerance:g}): fix the positions or diameters, "
            "or raise the contact tolerance"
        )
    # keep each contact once (i < j, or an image of itself with a positive shift), then
    # rebuild both directions exactly so that the dynamical matrix is exactly Hermitian
    key = S[:, 0] * 1_000_000 + S[:, 1] * 1_000 + S[:, 2]
    keep = (i < j) | ((i == j) & (key > 0))
    i, j, S = i[keep], j[keep], S[keep]
    cell = np.asarray(atoms.cell)
    pos = atoms.get_positions()
    D = pos[j] + S @ cell - pos[i]
    m = len(i)
    ii = np.concatenate([i, j])
    jj = np.concatenate([j, i])
    SS = np.concatenate([S, -S])
    DD = np.concatenate([D, -D])
    normal = DD / np.linalg.norm(DD, axis=1, keepdims=True)
    r_i, r_j = radius[ii], radius[jj]
    k_n, k_s, g_b, g_t = (np.asarray(v, float) for v in contact.stiffness(r_i, r_j))
    reverse = np.concatenate([np.arange(m, 2 * m), np.arange(m)])
    return Contacts(ii, jj, SS.astype(int), DD, normal, r_i, r_j, k_n, k_s, g_b, g_t, reverse)


class GranularCrystal:
    """A periodic bead packing with its contact law: the object everything reads.

    Parameters
    ----------
    atoms : ase.Atoms
        A packing (positions and cell in m, ``pbc=True``, arrays ``diameter`` in m
        and ``density`` in kg/m^3); see :mod:`granphon.build`.
    contact : ContactLaw
        :class:`~granphon.LinearContact` or :class:`~granphon.HertzMindlin`.
    tolerance : float
        Relative tolerance of contact detection (default 1e-3).

    Attributes
    ----------
    contacts : Contacts
        Directed contact list.
    mass, inertia : ndarray (n,)
        Bead masses (kg) and moments of inertia (kg m^2).
    onsite : ndarray (n, 6, 6)
        Real-space force constants of each bead with itself (N/m, N, N m/rad).
    offsite : ndarray (E, 6, 6)
        Force-constant block of each directed contact ``i -> j``.
    """

    def __init__(self, atoms: Atoms, contact: ContactLaw, tolerance: float = 1e-3):
        if not isinstance(contact, ContactLaw):
            raise GranphonError(
                f"contact must be a granphon contact law (LinearContact or HertzMindlin), got "
                f"{type(contact).__name__}"
            )
        self.atoms = atoms.copy()
        self.contact = contact
        self.tolerance = tolerance
        self.contacts = find_contacts(self.atoms, contact, tolerance)
        self.mass = bead_mass(self.atoms)
        self.inertia = bead_inertia(self.atoms)
        c = self.contacts
        H_ii, H_ij = contact_blocks(c.normal, c.r_i, c.r_j, c.k_n, c.k_s, c.g_b, c.g_t)
        n = len(self.atoms)
        self.onsite = np.zeros((n, 6, 6))
        np.add.at(self.onsite, c.i, H_ii)
        self.offsite = H_ij
        self._dyn = None

    # --- plain properties -------------------------------------------------------------
    @property
    def n_beads(self) -> int:
        """Number of beads in the cell."""
        return len(self.atoms)

    @property
    def n_branches(self) -> int:
        """Number of dispersion branches, ``6 n_beads``."""
        return 6 * len(self.atoms)

    @property
    def cell(self) -> np.ndarray:
        """Cell vectors as rows, m, shape (3, 3)."""
        return np.asarray(self.atoms.cell)

    @property
    def reciprocal_cell(self) -> np.ndarray:
        """Reciprocal vectors as rows including 2 pi (rad/m), shape (3, 3)."""
        return 2 * np.pi * np.asarray(self.atoms.cell.reciprocal())

    @property
    def volume(self) -> float:
        """Cell volume in m^3."""
        return float(abs(self.atoms.cell.volume))

    @property
    def mass_vector(self) -> np.ndarray:
        """Diagonal of the mass matrix ``(m, m, m, I, I, I)`` per bead, shape (6n,)."""
        return np.repeat(np.stack([self.mass, self.inertia], 1), 3, axis=1).ravel()

    @property
    def diameter(self) -> np.ndarray:
        """Bead diameters in m, shape (n,)."""
        return self.atoms.arrays["diameter"].copy()

    def __repr__(self) -> str:
        return (
            f"GranularCrystal({self.atoms.get_chemical_formula()}, n_beads={self.n_beads}, "
            f"contacts={self.contacts.n_undirected}, contact={self.contact!r})"
        )

    # --- the dynamical matrix and its answers (granphon.dynamics) ------------------------
    @property
    def dynamics(self):
        """The :class:`~granphon.dynamics.DynamicalMatrix` of this crystal (cached)."""
        if self._dyn is None:
            from .dynamics import DynamicalMatrix

            self._dyn = DynamicalMatrix(self)
        return self._dyn

    def dynamical_matrix(self, k) -> np.ndarray:
        """Mass-scaled dynamical matrix; ``k`` (..., 3) Cartesian rad/m -> (..., 6n, 6n)
        complex Hermitian, in (rad/s)^2.  See :meth:`DynamicalMatrix.matrix`."""
        return self.dynamics.matrix(k)

    def omega(self, k, progress: bool = False) -> np.ndarray:
        """Angular frequencies (rad/s), ascending; ``k`` (..., 3) rad/m -> (..., 6n)."""
        return self.dynamics.omega(k, progress=progress)

    def modes(self, k, direction=None):
        """Frequencies, eigenvectors and mode character at ``k`` (..., 3) rad/m; see
        :func:`granphon.dynamics.DynamicalMatrix.modes`."""
        return self.dynamics.modes(k, direction=direction)

    def band_structure(self, path="auto", npoints: int = 200, **kwargs):
        """Band structure along a k-path; see :func:`granphon.bands.band_structure`."""
        from .bands import band_structure

        return band_structure(self, path, npoints, **kwargs)

    # --- one-line conveniences to the modules that read a crystal ---------------------
    def to_phonopy(self, supercell=None):
        """This crystal as a :class:`phonopy.Phonopy` (two pseudo-atoms per bead, SI in,
        Hz out); see :func:`granphon.io.phonopy.to_phonopy`."""
        from .io.phonopy import to_phonopy

        return to_phonopy(self, supercell)

    def density_of_states(self, mesh=(20, 20, 20), **kwargs):
        """Density of states on a k-mesh (per rad/s per cell); see
        :func:`granphon.dos.density_of_states`."""
        from .dos import density_of_states

        return density_of_states(self, mesh, **kwargs)

    def group_velocity(self, k, direction=None):
        """Group velocities (m/s) at ``k`` (..., 3) rad/m; see
        :func:`granphon.velocity.group_velocity`."""
        from .velocity import group_velocity

        return group_velocity(self, k, direction)

    def phase_velocity(self, direction, wavenumber=None):
        """Phase velocities (m/s) along ``direction``; see
        :func:`granphon.velocity.phase_velocity`."""
        from .velocity import phase_velocity

        return phase_velocity(self, direction, wavenumber)
