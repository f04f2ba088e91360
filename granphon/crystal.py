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

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .contact_list import Contacts, _check_tolerance, _read_only, find_contacts
from .contacts import ContactLaw, contact_blocks, cross_matrix
from .damping import damping_blocks
from .errors import GranphonError, ReadOnlyError
from .mechanisms import warn_mechanisms
from .packing import (
    bead_inertia,
    bead_mass,
    periodic_reciprocal,
    validate_packing,
)
from .prestress import contact_force_constants
from .walls import Wall, find_wall_contacts, wall_blocks

if TYPE_CHECKING:
    from phonopy import Phonopy

    from .bands import BandStructure
    from .complex_modes import ComplexModes
    from .dos import DensityOfStates
    from .dynamics import DynamicalMatrix, Modes
    from .mechanisms import ZeroModeReport
    from .surface_waves import SurfaceResponse, SurfaceWaves
    from .transfer import ComplexBands

__all__ = ["Contacts", "GranularCrystal", "cross_matrix", "contact_blocks", "find_contacts"]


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
    walls : sequence of Wall, optional
        Rigid planes touching beads (:mod:`granphon.walls`): each bead-wall contact
        adds its block to the bead's on-site force constants.

    Warns
    -----
    MechanismWarning
        The packing has mechanisms: zero-frequency branches at k != 0 (frictionless
        beads, beads held by too few contacts, parts that do not touch), with the
        number of zero branches and the likely cause (:meth:`zero_mode_report`).
        Checked for crystals of up to 200 beads
        (:data:`granphon.mechanisms.CHECK_MAX_BEADS`); larger ones skip the check
        (call :meth:`zero_mode_report` yourself).

    Attributes
    ----------
    contact : ContactLaw or None
        The contact law; None for a crystal built from a contact table
        (:meth:`from_contacts`), whose stiffnesses are per contact.
    tolerance : float
        Relative tolerance of contact detection (of a table's contact geometry for
        :meth:`from_contacts`).
    contacts : Contacts
        Directed contact list (read-only arrays).
    mass, inertia : ndarray (n,)
        Bead masses (kg) and moments of inertia (kg m^2), read-only.
    onsite : ndarray (n, 6, 6)
        Real-space force constants of each bead with itself (N/m, N, N m/rad),
        read-only.
    offsite : ndarray (E, 6, 6)
        Force-constant block of each directed contact ``i -> j``, read-only.
    damping_onsite, damping_offsite : ndarray (n, 6, 6), (E, 6, 6)
        The same blocks of the contacts' dashpots (N s/m, N s, N m s/rad; zeros when
        lossless; :mod:`granphon.damping`), read-only.
    """

    def __init__(
        self,
        atoms: Atoms,
        contact: ContactLaw,
        tolerance: float = 1e-3,
        walls: Sequence[Wall] | None = None,
    ) -> None:
        if not isinstance(contact, ContactLaw):
            raise GranphonError(
                f"contact must be a granphon contact law (LinearContact or HertzMindlin), got "
                f"{type(contact).__name__}"
            )
        validate_packing(atoms)
        tolerance = _check_tolerance(tolerance)
        own = atoms.copy()
        on_walls = find_wall_contacts(own, walls, contact, tolerance)
        contacts = find_contacts(own, contact, tolerance, held=on_walls.bead)
        self._assemble(own, contact, tolerance, contacts, walls, on_walls)

    @classmethod
    def from_contacts(
        cls,
        atoms: Atoms,
        contacts: Mapping[str, ArrayLike],
        prestress: bool = True,
        walls: Sequence[Wall] | None = None,
        *,
        tolerance: float = 0.05,
    ) -> GranularCrystal:
        """A crystal from an explicit contact table: per-contact stiffness and prestress.

        Parameters
        ----------
        atoms : ase.Atoms
            A packing (positions and cell in m, any ``pbc``, arrays ``diameter`` in m and
            ``density`` in kg/m^3); copied.
        contacts : Mapping of str to array_like
            Each undirected contact once (:mod:`granphon.explicit`): ``i``, ``j`` (C,)
            bead indices, ``shift`` (C, 3) cell shifts of bead ``j``, ``k_n``, ``k_s``
            (C,) N/m, optional ``g_b``, ``g_t`` (C,) N m/rad and ``force`` (C,) N (the
            compressive normal force of the reference state, > 0 pushes apart).
        prestress : bool
            Add each contact's geometric stiffness ``-(f/|D|)(I - n n)`` to its
            translational block (:mod:`granphon.prestress`: derived from the pair energy
            of the normal force; the normal force adds nothing to the rotations).
        walls : sequence of Wall, optional
            Rigid planes, each with its own contact law (``Wall(..., contact=law)``).
        tolerance : float
            Largest relative gap or overlap ``| |D| - (r_i + r_j) | / (r_i + r_j)`` of a
            listed contact (default 0.05, :data:`granphon.explicit.GAP_TOLERANCE`).

        Returns
        -------
        GranularCrystal
            An ordinary crystal whose :attr:`contact` is None (no single law: code that
            needs one refuses); the contact point of every contact at its lever arm
            ``(|D|^2 + r_i^2 - r_j^2) / (2|D|)`` from bead ``i``.
        """
        from .explicit import explicit_contacts, explicit_wall_contacts

        validate_packing(atoms)
        own = atoms.copy()
        table = explicit_contacts(own, contacts, prestress, tolerance)
        on_walls = explicit_wall_contacts(own, walls)
        crystal = cls.__new__(cls)
        crystal._assemble(own, None, float(tolerance), table, walls, on_walls)
        return crystal

    def _assemble(self, own, contact, tolerance, contacts, walls, on_walls) -> None:
        """Set every attribute from a packing and its contact lists (both routes)."""
        H_ii, H_ij = contact_force_constants(contacts)
        onsite = np.zeros((len(own), 6, 6))
        np.add.at(onsite, contacts.i, H_ii)
        np.add.at(onsite, on_walls.bead, wall_blocks(on_walls))
        init = object.__setattr__
        init(self, "_atoms", own)
        init(self, "contact", contact)
        init(self, "tolerance", tolerance)
        init(self, "contacts", contacts)
        init(self, "walls", tuple(walls) if walls is not None else ())
        init(self, "wall_contacts", on_walls)
        init(self, "mass", _read_only(bead_mass(own)))
        init(self, "inertia", _read_only(bead_inertia(own)))
        init(self, "onsite", _read_only(onsite))
        init(self, "offsite", _read_only(H_ij))
        damping_onsite, damping_offsite = damping_blocks(len(own), contacts, on_walls)
        init(self, "damping_onsite", _read_only(damping_onsite))
        init(self, "damping_offsite", _read_only(damping_offsite))
        init(self, "_dyn", None)
        warn_mechanisms(self, stacklevel=4)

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
    def pbc(self) -> np.ndarray:
        """Which cell vectors are periodic, bool (3,)."""
        return np.array(self._atoms.pbc, bool)

    @property
    def dimension(self) -> int:
        """Number of periodic directions: 3 crystal, 2 monolayer/slab, 1 chain, 0 cluster."""
        return int(self.pbc.sum())

    @property
    def reciprocal_cell(self) -> np.ndarray:
        """Reciprocal vectors as rows including 2 pi (rad/m), shape (3, 3); rows of
        non-periodic directions are zero (:func:`granphon.packing.periodic_reciprocal`)."""
        return periodic_reciprocal(self._atoms)

    @property
    def volume(self) -> float:
        """Cell volume in m^3 (3D-periodic crystals; a monolayer or a chain has no
        volume: see :attr:`dimension`)."""
        if self.dimension != 3:
            raise GranphonError(
                f"a {self.dimension}D-periodic packing has no cell volume: volume-based "
                "quantities (constitutive tensors, continuum models) need a 3D crystal"
            )
        return float(abs(self._atoms.cell.volume))

    def check_wave_vectors(self, k: np.ndarray) -> np.ndarray:
        """``k`` (..., 3) rad/m unchanged, or a :class:`GranphonError` if a wave vector has
        a component the periodicity cannot see (normal to a monolayer's plane, across a
        chain, any non-zero k of a cluster)."""
        if self.dimension == 3:
            return k
        b = self.reciprocal_cell[self.pbc]
        inplane = k @ np.linalg.pinv(b) @ b if len(b) else np.zeros_like(k)
        off = np.linalg.norm(k - inplane, axis=-1)
        scale = np.linalg.norm(k, axis=-1) + 1e-12 * np.abs(self.reciprocal_cell).max(initial=1.0)
        if np.any(off > 1e-9 * scale):
            where = (
                "k = 0 only (a cluster)" if not len(b) else "the span of the periodic directions"
            )
            raise GranphonError(
                f"wave vector(s) out of the periodic directions of this "
                f"{self.dimension}D-periodic packing (largest out-of-plane component "
                f"{off.max():.4g} rad/m): k must lie in {where}; drop the component along the "
                "non-periodic axes"
            )
        return k

    @property
    def mass_vector(self) -> np.ndarray:
        """Diagonal of the mass matrix ``(m, m, m, I, I, I)`` per bead, shape (6n,)."""
        return np.repeat(np.stack([self.mass, self.inertia], 1), 3, axis=1).ravel()

    @property
    def diameter(self) -> np.ndarray:
        """Bead diameters in m, shape (n,)."""
        return self._atoms.arrays["diameter"].copy()

    def __repr__(self) -> str:
        law = "None (contact table)" if self.contact is None else repr(self.contact)
        return (
            f"GranularCrystal({self._atoms.get_chemical_formula()}, n_beads={self.n_beads}, "
            f"contacts={self.contacts.n_undirected}, contact={law})"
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

    @property
    def damped(self) -> bool:
        """True when a contact has a non-zero dashpot (:mod:`granphon.damping`)."""
        return bool(np.any(self.damping_onsite))

    def damping_matrix(self, k: ArrayLike) -> np.ndarray:
        """Mass-scaled damping matrix ``C(k)`` in rad/s; ``k`` (..., 3) rad/m -> (..., 6n,
        6n) complex Hermitian.  See :meth:`DynamicalMatrix.damping_matrix`."""
        return self.dynamics.damping_matrix(k)

    def complex_omega(self, k: ArrayLike, direction: ArrayLike | None = None) -> ComplexModes:
        """Complex frequencies, decay rates, quality factors and modes of the damped
        crystal at ``k`` (..., 3) rad/m; see :func:`granphon.complex_modes.complex_modes`."""
        from .complex_modes import complex_modes

        return complex_modes(self, k, direction)

    def modes(self, k: ArrayLike, direction: ArrayLike | None = None) -> Modes:
        """Frequencies, eigenvectors and mode character at ``k`` (..., 3) rad/m; see
        :func:`granphon.dynamics.DynamicalMatrix.modes`."""
        return self.dynamics.modes(k, direction=direction)

    def band_structure(
        self, path: str | Sequence | object = "auto", npoints: int = 200, **kwargs: object
    ) -> BandStructure:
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

    def zero_mode_report(self) -> ZeroModeReport:
        """Zero-frequency branches at generic k (mechanisms) and their likely causes;
        see :func:`granphon.mechanisms.zero_mode_report`."""
        from .mechanisms import zero_mode_report

        return zero_mode_report(self)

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

    def surface_waves(self, k: ArrayLike, progress: bool = False) -> SurfaceWaves:
        """Bound surface waves (rad/s) at in-plane ``k`` (..., 3) rad/m of a monolayer on an
        elastic substrate; see :func:`granphon.surface_waves.surface_waves`."""
        from .surface_waves import surface_waves

        return surface_waves(self, k, progress)

    def surface_response(
        self, k: ArrayLike, omega: ArrayLike, loss: float = 1e-3
    ) -> SurfaceResponse:
        """Response of the loaded substrate surface at ``k`` (..., 3) rad/m and ``omega``
        (M,) rad/s; see :func:`granphon.surface_waves.surface_response`."""
        from .surface_waves import surface_response

        return surface_response(self, k, omega, loss)

    def complex_k(
        self,
        omega: ArrayLike,
        direction: ArrayLike = (1.0, 0.0, 0.0),
        k_par: ArrayLike | None = None,
    ) -> ComplexBands:
        """Complex wavenumbers (rad/m) along ``direction`` at real ``omega`` (rad/s): the
        complex band structure of the layered packing; see
        :func:`granphon.transfer.complex_k`."""
        from .transfer import complex_k

        return complex_k(self, omega, direction, k_par)
