"""The phonopy object of a granular crystal: :func:`to_phonopy`, and wave vectors.

See :mod:`granphon.io.phonopy` for the representation (two pseudo-atoms per bead)
and the units (SI in, Hz out: ``factor = HZ_FACTOR = 1 / 2 pi``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ...crystal import GranularCrystal
from ...dynamics import as_kpoints
from ...errors import GranphonError
from ...packing import length_scale
from ..pseudo import pseudo_atom_arrays
from .force_constants import check_supercell, minimal_supercell, supercell_force_constants
from .guarded import GranularPhonopy

if TYPE_CHECKING:
    from phonopy import Phonopy
    from phonopy.structure.atoms import PhonopyAtoms

__all__ = ["HZ_FACTOR", "SYMPREC", "to_phonopy", "pseudo_atoms", "k_to_q", "q_to_k"]

#: phonopy's unit conversion factor for SI input: ``sqrt(eigenvalue [(rad/s)^2]) / 2 pi``
#: = frequency in Hz.  Group velocities then come out in m/s.
HZ_FACTOR = 1.0 / (2.0 * np.pi)

#: Relative symmetry tolerance (fraction of the bead diameter) handed to phonopy.
SYMPREC = 1e-5


def pseudo_atoms(crystal: GranularCrystal) -> PhonopyAtoms:
    """The crystal's cell as a :class:`phonopy.structure.atoms.PhonopyAtoms` of 2 n
    pseudo-atoms: ``2 b`` carries the translations of bead ``b`` (mass ``m``, kg),
    ``2 b + 1`` its rotations ("mass" ``I``, kg m^2); positions and cell in m
    (layout: :func:`granphon.io.pseudo.pseudo_atom_arrays`)."""
    from phonopy.structure.atoms import PhonopyAtoms

    symbols, frac, masses = pseudo_atom_arrays(crystal)
    return PhonopyAtoms(symbols=symbols, cell=crystal.cell, scaled_positions=frac, masses=masses)


def to_phonopy(
    crystal: GranularCrystal, supercell: int | ArrayLike | None = None, log_level: int = 0
) -> GranularPhonopy:
    """A :class:`phonopy.Phonopy` (:class:`GranularPhonopy`) whose machinery gives
    granphon's answer.

    Parameters
    ----------
    crystal : GranularCrystal
    supercell : int, (3,) or (3, 3) ints, optional
        Supercell for phonopy's folding of the force constants.  Default: the
        smallest exact diagonal one (:func:`minimal_supercell`).
    log_level : int
        phonopy's verbosity.

    Returns
    -------
    GranularPhonopy
        Pseudo-atom cell (``2 b``: translations of bead ``b``, ``2 b + 1``: its
        rotations), primitive cell = the crystal's cell, force constants set,
        ``unit_conversion_factor = HZ_FACTOR`` (frequencies in Hz, group velocities
        in m/s).  Convert wave vectors with :func:`k_to_q`.

    Raises
    ------
    GranphonError
        A given supercell in which some contact is not the unique shortest vector
        (phonopy would average it with an image and give wrong frequencies).
    """
    if not isinstance(crystal, GranularCrystal):
        raise GranphonError(
            f"to_phonopy needs a GranularCrystal, got {type(crystal).__name__}: build one with "
            "granphon.GranularCrystal(atoms, contact)"
        )
    S = minimal_supercell(crystal) if supercell is None else check_supercell(crystal, supercell)
    scale = length_scale(crystal.atoms)
    ph = GranularPhonopy(
        pseudo_atoms(crystal),
        supercell_matrix=S,
        primitive_matrix="P",
        symprec=SYMPREC * scale,
        log_level=log_level,
    )
    ph.unit_conversion_factor = HZ_FACTOR
    ph._granphon_ready = True
    fc = supercell_force_constants(crystal, ph.supercell, compact=True)
    _check_multiplicity(ph, fc, S)
    ph.force_constants = fc
    _check_branch_vectors(ph, crystal, S)
    return ph


def _check_branch_vectors(ph: GranularPhonopy, crystal: GranularCrystal, S: np.ndarray) -> None:
    """phonopy's minimum-image folding must reproduce every branch vector: its
    eigenvalues at a generic q equal granphon's omega^2 (1e-9 of the largest)."""
    q = np.array([0.1371, 0.2513, 0.3637]) * np.asarray(crystal.atoms.pbc, float)
    ph.dynamical_matrix.run(q)
    theirs = np.linalg.eigvalsh(ph.dynamical_matrix.dynamical_matrix)
    ours = crystal.omega(q_to_k(ph, q)) ** 2
    if not np.allclose(np.sort(theirs), ours, rtol=0.0, atol=1e-9 * float(np.max(ours))):
        raise GranphonError(
            f"supercell {S.tolist()}: phonopy's shortest vectors do not reproduce the contact "
            "branch vectors (wrong frequencies); use supercell=None (the smallest exact one) "
            "or a larger supercell"
        )


def _check_multiplicity(ph: GranularPhonopy, fc: np.ndarray, S: np.ndarray) -> None:
    """Every non-zero force-constant block from a primitive atom must have a unique
    shortest vector (phonopy's multiplicity 1), or phonopy's phases are averaged."""
    _, multi = ph.primitive.get_smallest_vectors()
    nonzero = np.any(fc != 0, axis=(2, 3))  # compact: (n_prim, n_super)
    counts = multi[:, :, 0].T  # (n_prim, n_super)
    bad = nonzero & (counts != 1)
    if np.any(bad):
        raise GranphonError(
            f"supercell {S.tolist()} is too small for phonopy: some contacts have "
            f"{int(counts[bad].max())} equally short images, and phonopy would average their "
            "phases (wrong frequencies); use supercell=None (automatic) or a larger supercell"
        )


def _primitive_cell(ph: Phonopy, what: str) -> np.ndarray:
    cell = getattr(getattr(ph, "primitive", None), "cell", None)
    if cell is None:
        raise GranphonError(
            f"{what} needs the phonopy object as first argument (ph = crystal.to_phonopy()), "
            f"got {type(ph).__name__}"
        )
    return np.asarray(cell, float)


def k_to_q(ph: Phonopy, k: ArrayLike) -> np.ndarray:
    """Cartesian wave vectors ``k`` (..., 3) in rad/m -> phonopy's fractional q-points
    (..., 3) in the basis of ``ph.primitive`` (``q_i = k . a_i / 2 pi``)."""
    cell = _primitive_cell(ph, "k_to_q")
    return as_kpoints(k) @ cell.T / (2 * np.pi)


def q_to_k(ph: Phonopy, q: ArrayLike) -> np.ndarray:
    """phonopy's fractional q-points (..., 3) -> Cartesian wave vectors in rad/m."""
    cell = _primitive_cell(ph, "q_to_k")
    try:
        q = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        q = np.empty(0)
    if q.ndim == 0 or q.shape[-1] != 3 or not np.all(np.isfinite(q)):
        raise GranphonError(
            "q must be finite fractional q-points of shape (..., 3) in the reciprocal basis "
            f"of ph.primitive, got shape {q.shape}"
        )
    return 2 * np.pi * q @ np.linalg.inv(cell).T
