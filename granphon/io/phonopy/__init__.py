"""A granular crystal inside phonopy (each bead as two pseudo-atoms), SI in, Hz out.

Representation
--------------
phonopy knows three degrees of freedom per atom.  Each bead becomes **two
pseudo-atoms on the same site** (phonopy >= 4.3 accepts co-located atoms of
different species):

* the *translation* pseudo-atom (element symbol ``U``, after the paper's ``u``)
  carries ``(u_x, u_y, u_z)`` with mass ``m`` (kg);
* the *rotation* pseudo-atom (element symbol ``W``, after ``w``) carries
  ``(w_x, w_y, w_z)`` with "mass" ``I`` (kg m^2).

Beads of a second, third ... species (different diameter or density) get further
pairs of element symbols, so phonopy's symmetry search never mixes them.  The
6-DOF real-space blocks :attr:`GranularCrystal.onsite` and
:attr:`GranularCrystal.offsite` (the contact law of
:func:`granphon.crystal.contact_blocks`, i.e. the paper's eqs. ``eqforce``,
``eqmoment``, never recomputed here) are split into
the ``(2 N_s, 2 N_s, 3, 3)`` supercell force constants phonopy expects
(``N_s`` beads in the supercell).  The blocks mix units (N/m, N, N m/rad), but
every element of phonopy's mass-weighted dynamical matrix is in (rad/s)^2, so the
eigenvalues are exactly granphon's ``omega^2``.

Units: SI in, Hz out
--------------------
Positions are in metres, masses in kg (kg m^2), force constants in SI.  phonopy
reports ``frequency = sqrt(eigenvalue) * factor`` with ``factor`` including the
``1 / 2 pi``; granphon sets

    ``factor = HZ_FACTOR = 1 / (2 pi)``

so that phonopy's "frequencies" are cyclic frequencies in **Hz** (phonopy's
labels still say THz: ignore them), its DOS is in states per Hz per cell, and its
group velocities ``d f / d q`` (``q`` without ``2 pi``, in 1/m) are
``d omega / d k`` in **m/s**.

Supercell
---------
phonopy folds the force constants into a supercell and, for every pair, uses the
shortest vectors between the two atoms under the supercell's periodicity.  The
result is exact only if every contact vector is the *unique* shortest vector of
its class (multiplicity 1): :func:`minimal_supercell` chooses the smallest
diagonal supercell with that property; a supercell given by the user passes the
same test (:func:`check_supercell`: integers >= 1, a positive determinant, and no
contact folding onto a bead's own image or onto another contact of the bead; the
message gives the smallest exact one).  :func:`to_phonopy` then checks phonopy's
own multiplicities for every non-zero force-constant block and phonopy's
eigenvalues at a generic q against granphon's ``omega^2``.

Guards
------
:class:`GranularPhonopy` refuses what would silently give wrong answers for a
granular crystal: force-constant symmetrisation (phonopy's translational sum rule
is wrong for rotations, and its space-group symmetrisation treats rotations as
polar vectors while they are axial), force constants from displacements, the
automatic seekpath band path (seekpath re-orients the cell), irreducible
representations (polar-vector characters), changing the unit factor, thermal
properties (they assume THz), and saving to phonopy.yaml (reloading would lose
the guards and the unit factor).  Frequencies, eigenvectors, band structures on
explicit paths, mesh sampling, total/projected DOS and group velocities are
correct: they depend only on the dynamical matrix, and the point group used to
reduce a mesh leaves the frequencies invariant whether rotations are axial or
polar.  ``ph.primitive_symmetry`` holds the packing's space group (used to reduce
meshes); ``ph.symmetry`` (the supercell's) is the identity on purpose: it serves
only the refused symmetrisation and displacements, and spglib on the whole
supercell would cost seconds.

phonopy may choose its own primitive basis; granphon passes ``primitive_matrix
="P"`` (the crystal's own cell), and :func:`k_to_q` / :func:`q_to_k` always use
``ph.primitive.cell``.

Layout
------
* :mod:`granphon.io.phonopy.bridge`: :func:`to_phonopy`, :func:`pseudo_atoms`,
  :func:`k_to_q`, :func:`q_to_k` and the constants;
* :mod:`granphon.io.phonopy.force_constants`: :func:`minimal_supercell` and
  :func:`supercell_force_constants` (numpy only);
* :mod:`granphon.io.phonopy.guarded`: the :class:`GranularPhonopy` subclass;
* ``band.yaml`` is written and read by :mod:`granphon.io.band_yaml` (no phonopy
  needed), re-exported here.
"""

from ..band_yaml import read_band_yaml, write_band_yaml
from ..pseudo import PSEUDO_SYMBOLS
from .bridge import HZ_FACTOR, SYMPREC, k_to_q, pseudo_atoms, q_to_k, to_phonopy
from .force_constants import check_supercell, minimal_supercell, supercell_force_constants
from .guarded import GranularPhonopy

__all__ = [
    "HZ_FACTOR",
    "GranularPhonopy",
    "to_phonopy",
    "pseudo_atoms",
    "minimal_supercell",
    "check_supercell",
    "supercell_force_constants",
    "k_to_q",
    "q_to_k",
    "write_band_yaml",
    "read_band_yaml",
    "PSEUDO_SYMBOLS",
    "SYMPREC",
]
