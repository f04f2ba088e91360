"""A granular crystal inside phonopy, and phonopy's ``band.yaml`` from granphon.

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
diagonal supercell with that property, and :func:`to_phonopy` checks phonopy's
own multiplicities for every non-zero force-constant block.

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
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np
from phonopy import Phonopy

from ..build import _species, length_scale
from ..errors import GranphonError
from . import check_output_path

__all__ = [
    "HZ_FACTOR",
    "GranularPhonopy",
    "to_phonopy",
    "pseudo_atoms",
    "minimal_supercell",
    "supercell_force_constants",
    "k_to_q",
    "q_to_k",
    "write_band_yaml",
    "read_band_yaml",
]

#: phonopy's unit conversion factor for SI input: ``sqrt(eigenvalue [(rad/s)^2]) / 2 pi``
#: = frequency in Hz.  Group velocities then come out in m/s.
HZ_FACTOR = 1.0 / (2.0 * np.pi)

#: Element symbols of the (translation, rotation) pseudo-atoms of the first species.
PSEUDO_SYMBOLS = ("U", "W")

#: Relative symmetry tolerance (fraction of the bead diameter) handed to phonopy.
SYMPREC = 1e-5


def _symbol_pairs(n: int) -> list[tuple[str, str]]:
    from ase.data import chemical_symbols

    pairs = [PSEUDO_SYMBOLS]
    pool = [s for s in chemical_symbols[1:] if s not in PSEUDO_SYMBOLS]
    for s in range(n - 1):
        pairs.append((pool[2 * s], pool[2 * s + 1]))
    return pairs


def pseudo_atoms(crystal):
    """The crystal's cell as a :class:`phonopy.structure.atoms.PhonopyAtoms` of 2 n
    pseudo-atoms: ``2 b`` carries the translations of bead ``b`` (mass ``m``, kg),
    ``2 b + 1`` its rotations ("mass" ``I``, kg m^2); positions and cell in m."""
    from phonopy.structure.atoms import PhonopyAtoms

    species = _species(crystal.atoms) - 1  # same species as granphon.symmetry
    pairs = _symbol_pairs(int(species.max()) + 1)
    symbols = [s for sp in species for s in pairs[sp]]
    masses = np.stack([crystal.mass, crystal.inertia], axis=1).ravel()
    frac = np.repeat(crystal.atoms.get_scaled_positions(wrap=False), 2, axis=0)
    return PhonopyAtoms(symbols=symbols, cell=crystal.cell, scaled_positions=frac, masses=masses)


def _is_exact(vectors: np.ndarray, lattice: np.ndarray, rtol: float = 1e-6) -> bool:
    """True if every vector (rows, m) is the unique shortest of its class modulo the
    lattice (rows, m)."""
    from ase.geometry import minkowski_reduce

    reduced, _ = minkowski_reduce(lattice)
    coeffs = np.array([c for c in itertools.product(range(-2, 3), repeat=3) if any(c)])
    L = coeffs @ reduced  # (124, 3)
    d2 = np.einsum("ec,ec->e", vectors, vectors)
    shifted = vectors[:, None, :] + L[None, :, :]
    s2 = np.einsum("elc,elc->el", shifted, shifted)
    scale = max(float(np.max(d2)), float(np.min(np.einsum("lc,lc->l", L, L))))
    return bool(np.all(s2 > d2[:, None] + rtol * scale))


def minimal_supercell(crystal, max_size: int = 8) -> np.ndarray:
    """The smallest diagonal supercell matrix (3, 3) in which phonopy's folding of
    the force constants is exact: every contact vector is the unique shortest
    vector between its two beads under the supercell periodicity.

    Raises
    ------
    GranphonError
        No diagonal supercell up to ``max_size`` along each axis works.
    """
    vectors = crystal.contacts.vector
    cell = crystal.cell
    candidates = sorted(
        itertools.product(range(1, max_size + 1), repeat=3),
        key=lambda n: (n[0] * n[1] * n[2], max(n), n),
    )
    for n in candidates:
        if _is_exact(vectors, np.diag(n) @ cell):
            return np.diag(n).astype(int)
    raise GranphonError(
        f"no diagonal supercell up to {max_size}^3 cells represents the contacts exactly in "
        "phonopy; pass an explicit supercell=(3, 3) integer matrix"
    )


def _supercell_matrix(supercell) -> np.ndarray:
    try:
        S = np.asarray(supercell)
        if S.ndim == 0:
            S = np.eye(3) * S
        elif S.shape == (3,):
            S = np.diag(S)
        if S.shape != (3, 3) or not np.allclose(S, np.round(S)):
            raise ValueError
        S = np.round(S).astype(int)
    except (TypeError, ValueError):
        raise GranphonError(
            f"supercell must be an integer, three integers or an integer (3, 3) matrix, got "
            f"{supercell!r}"
        ) from None
    if round(abs(np.linalg.det(S))) < 1:
        raise GranphonError(f"supercell matrix {S.tolist()} is singular: give a non-zero volume")
    return S


def supercell_force_constants(crystal, supercell, compact: bool = True) -> np.ndarray:
    """Force constants of a phonopy supercell, from the crystal's contact blocks.

    Parameters
    ----------
    crystal : GranularCrystal
    supercell : phonopy Supercell
        ``ph.supercell`` of a phonopy object built from :func:`pseudo_atoms` with the
        crystal's cell as primitive cell (translation pseudo-atoms have even unit-cell
        index, rotations odd).
    compact : bool
        phonopy's compact form ``(2 n, 2 N_s, 3, 3)`` (rows: the pseudo-atoms of the
        primitive cell), or the full ``(2 N_s, 2 N_s, 3, 3)``.

    Returns
    -------
    ndarray
        ``fc[s, t, a, b]`` = d^2 E / d q_s^a d q_t^b in SI (N/m, N, N m/rad); the force
        on pseudo-atom ``s`` is ``-sum_t fc[s, t] q_t``.
    """
    c = crystal.contacts
    cell = crystal.cell
    n = crystal.n_beads
    unit_frac = crystal.atoms.get_scaled_positions(wrap=False)
    s2u = np.asarray(supercell.s2u_map)
    u2s = np.asarray(supercell.u2s_map)
    unit_index = np.searchsorted(u2s, s2u)  # pseudo-atom index in the unit cell
    sc_frac_unit = supercell.positions @ np.linalg.inv(cell)  # in unit-cell coordinates
    bead = unit_index // 2
    R = np.round(sc_frac_unit - unit_frac[bead]).astype(int)  # cell translation of each
    # supercell vectors (rows) in unit-cell coordinates
    S = np.round(np.asarray(supercell.cell) @ np.linalg.inv(cell)).astype(int)

    def reduce(T):
        # integer translations modulo the supercell lattice S Z^3 (rows of S are the
        # supercell vectors in unit-cell coordinates)
        f = T @ np.linalg.inv(S)
        f = f - np.floor(f + 1e-9)
        return np.round(f @ S).astype(int)

    Rm = reduce(R)
    span = int(np.abs(S).sum()) + 1

    def key(u, T):
        T = T + span
        return ((u * (2 * span + 1) + T[:, 0]) * (2 * span + 1) + T[:, 1]) * (2 * span + 1) + T[
            :, 2
        ]

    keys = key(unit_index, Rm)
    order = np.argsort(keys)
    sorted_keys = keys[order]

    def lookup(u, T):
        k = key(u, reduce(T))
        pos = np.searchsorted(sorted_keys, k)
        if np.any(pos >= len(sorted_keys)) or np.any(
            sorted_keys[np.minimum(pos, len(keys) - 1)] != k
        ):
            raise GranphonError("internal error: a contact image is missing from the supercell")
        return order[pos]

    Ns = len(supercell)
    if compact:  # rows: the primitive (= unit) cell's own pseudo-atoms
        trans = u2s[0::2]
        row = np.full(Ns, -1)
        row[u2s] = np.arange(len(u2s))
        fc = np.zeros((len(u2s), Ns, 3, 3))
    else:  # every translation pseudo-atom of the supercell
        trans = np.flatnonzero(unit_index % 2 == 0)
        row = np.arange(Ns)
        fc = np.zeros((Ns, Ns, 3, 3))
    b_img, R_img = bead[trans], R[trans]
    # on-site blocks
    T_c, W_c = trans, lookup(2 * b_img + 1, R_img)
    T_i, W_i = row[T_c], row[W_c]
    H = crystal.onsite[b_img]
    for (rows, cols), (a, b) in (
        ((T_i, T_c), (0, 0)),
        ((T_i, W_c), (0, 1)),
        ((W_i, T_c), (1, 0)),
        ((W_i, W_c), (1, 1)),
    ):
        np.add.at(fc, (rows, cols), H[:, 3 * a : 3 * a + 3, 3 * b : 3 * b + 3])
    # contact blocks: every image of bead i_e couples to the image of j_e at R + shift_e
    images = np.argsort(b_img, kind="stable").reshape(n, -1)  # (bead, image) -> position
    img_of_contact = images[c.i].ravel()
    edge = np.repeat(np.arange(len(c.i)), images.shape[1])
    Ri = R_img[img_of_contact]
    Rj = Ri + c.shift[edge]
    j = c.j[edge]
    T_i = row[trans[img_of_contact]]
    W_i = row[lookup(2 * b_img[img_of_contact] + 1, Ri)]
    T_j = lookup(2 * j, Rj)
    W_j = lookup(2 * j + 1, Rj)
    H = crystal.offsite[edge]
    for (rows, cols), (a, b) in (
        ((T_i, T_j), (0, 0)),
        ((T_i, W_j), (0, 1)),
        ((W_i, T_j), (1, 0)),
        ((W_i, W_j), (1, 1)),
    ):
        np.add.at(fc, (rows, cols), H[:, 3 * a : 3 * a + 3, 3 * b : 3 * b + 3])
    return fc


def _refuse(what: str, why: str, instead: str):
    def method(self, *args, **kwargs):
        raise GranphonError(f"{what} is disabled for a granular crystal: {why}; {instead}")

    method.__name__ = what
    method.__doc__ = f"Disabled: {why}."
    return method


_NO_SYM = (
    "the force constants are exact from the contact law, and phonopy's symmetrisation "
    "imposes a translational sum rule on the rotation pseudo-atoms and treats rotations "
    "as polar vectors (they are axial)"
)
_THZ = (
    "phonopy's thermal and amplitude routines assume THz, eV and Angstrom, while this "
    "object works in SI with frequencies in Hz"
)


class GranularPhonopy(Phonopy):
    """A :class:`phonopy.Phonopy` holding a granular crystal (SI in, Hz out).

    Built by :func:`to_phonopy`; methods that would silently give wrong answers for
    6-DOF beads raise :class:`GranphonError`.  See :mod:`granphon.io.phonopy`.
    """

    symmetrize_force_constants = _refuse(
        "symmetrize_force_constants", _NO_SYM, "use the force constants as set"
    )
    symmetrize_force_constants_by_space_group = _refuse(
        "symmetrize_force_constants_by_space_group", _NO_SYM, "use the force constants as set"
    )
    produce_force_constants = _refuse(
        "produce_force_constants",
        "the force constants come from the contact law",
        "build the object with granphon.io.phonopy.to_phonopy(crystal)",
    )
    generate_displacements = _refuse(
        "generate_displacements",
        "the force constants come from the contact law, no displaced supercells are needed",
        "use ph.force_constants as set",
    )
    auto_band_structure = _refuse(
        "auto_band_structure",
        "seekpath standardises (re-orients) the pseudo-atom cell, "
        "so its labels do not match the crystal's orientation",
        "use crystal.band_structure(path) or ph.run_band_structure with paths from "
        "granphon.io.phonopy.k_to_q",
    )
    run_irreps = _refuse(
        "run_irreps",
        "phonopy's characters treat the rotation pseudo-atoms as polar "
        "vectors, but rotations are axial",
        "classify modes with crystal.modes(k)",
    )
    set_irreps = run_irreps
    run_thermal_properties = _refuse("run_thermal_properties", _THZ, "not available")
    run_thermal_displacements = _refuse("run_thermal_displacements", _THZ, "not available")
    run_thermal_displacement_matrices = _refuse(
        "run_thermal_displacement_matrices", _THZ, "not available"
    )
    run_modulations = _refuse("run_modulations", _THZ, "use crystal.modes(k)")
    init_random_displacements = _refuse("init_random_displacements", _THZ, "not available")
    init_dynamic_structure_factor = _refuse("init_dynamic_structure_factor", _THZ, "not available")
    save = _refuse(
        "save",
        "phonopy.yaml would not keep the SI unit factor nor these guards "
        "(phonopy.load would reload a plain Phonopy)",
        "save the packing with granphon.io.ase.write_extxyz and rebuild with to_phonopy",
    )

    def _search_symmetry(self) -> None:
        # The supercell's space group only serves force-constant symmetrisation and
        # displacements, both refused; spglib on the whole supercell costs seconds.
        saved = self._is_symmetry
        self._is_symmetry = False
        try:
            super()._search_symmetry()
        finally:
            self._is_symmetry = saved

    def _search_primitive_symmetry(self) -> None:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*Point group symmetries of supercell")
            super()._search_primitive_symmetry()

    @property
    def unit_conversion_factor(self) -> float:
        """``1 / (2 pi)``: frequencies in Hz, group velocities in m/s (fixed)."""
        return self._unit_conversion_factor

    @unit_conversion_factor.setter
    def unit_conversion_factor(self, value: float) -> None:
        if getattr(self, "_granphon_ready", False):
            raise GranphonError(
                "the unit factor of a granular phonopy object is fixed to 1/(2 pi) (SI in, "
                "Hz out); convert the results instead"
            )
        Phonopy.unit_conversion_factor.fset(self, value)

    def init_mesh(self, mesh=None, *args, **kwargs):
        if mesh is None or np.ndim(mesh) == 0:
            raise GranphonError(
                "give the mesh as three integers: phonopy's length-based mesh assumes "
                "Angstrom, and on a cell in metres it would create billions of q-points"
            )
        return super().init_mesh(mesh, *args, **kwargs)

    def run_mesh(self, mesh=None, *args, **kwargs):
        if mesh is None or np.ndim(mesh) == 0:
            self.init_mesh(mesh)
        return super().run_mesh(mesh, *args, **kwargs)


def to_phonopy(crystal, supercell=None, log_level: int = 0):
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
    from ..crystal import GranularCrystal

    if not isinstance(crystal, GranularCrystal):
        raise GranphonError(
            f"to_phonopy needs a GranularCrystal, got {type(crystal).__name__}: build one with "
            "granphon.GranularCrystal(atoms, contact)"
        )
    S = minimal_supercell(crystal) if supercell is None else _supercell_matrix(supercell)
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
    return ph


def _check_multiplicity(ph, fc: np.ndarray, S: np.ndarray) -> None:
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


def k_to_q(ph, k) -> np.ndarray:
    """Cartesian wave vectors ``k`` (..., 3) in rad/m -> phonopy's fractional q-points
    (..., 3) in the basis of ``ph.primitive`` (``q_i = k . a_i / 2 pi``)."""
    from ..dynamics import as_kpoints

    return as_kpoints(k) @ np.asarray(ph.primitive.cell).T / (2 * np.pi)


def q_to_k(ph, q) -> np.ndarray:
    """phonopy's fractional q-points (..., 3) -> Cartesian wave vectors in rad/m."""
    q = np.asarray(q, float)
    return 2 * np.pi * q @ np.linalg.inv(np.asarray(ph.primitive.cell)).T


# --- band.yaml ---------------------------------------------------------------------------

_FREQ_UNITS = {"Hz": 1.0 / (2 * np.pi), "kHz": 1e-3 / (2 * np.pi), "THz": 1e-12 / (2 * np.pi)}


def _segments(bs) -> list[tuple[np.ndarray, str, str]]:
    """Split a band structure into phonopy segments: (indices, start label, end label).

    A jump is a change of k-point without a change of distance (ASE's convention for
    ``","`` in a path); within a jump-free run, segments end at the special points,
    whose k-point is shared by the two segments (as in phonopy's files).
    """
    d = np.asarray(bs.distance, float)
    k = np.asarray(bs.kpts, float)
    ticks = np.asarray(bs.ticks, float)
    labels = [str(x) for x in bs.tick_labels]
    N = len(d)
    tol = 1e-9 * max(1.0, float(np.max(np.abs(d))) if N else 1.0)
    ktol = 1e-9 * max(1.0, float(np.max(np.abs(k))) if N else 1.0)
    jumps = [
        i
        for i in range(1, N)
        if abs(d[i] - d[i - 1]) <= tol and np.linalg.norm(k[i] - k[i - 1]) > ktol
    ]
    bounds = [0, *jumps, N]
    segs = []
    t = 0
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        run = np.arange(lo, hi)
        mine = []
        if t < len(ticks) and abs(ticks[t] - d[lo]) > tol and t > 0:
            mine.append(t - 1)  # a single "X|U" tick shared by two runs
        while t < len(ticks) and ticks[t] <= d[hi - 1] + tol:
            mine.append(t)
            t += 1
            if abs(ticks[t - 1] - d[hi - 1]) <= tol:
                break
        if len(mine) < 2:
            first = labels[mine[0]] if mine else ""
            segs.append((run, first.split("|")[-1], first.split("|")[-1]))
            continue
        for a, b in zip(mine[:-1], mine[1:], strict=True):
            ia = lo + int(np.argmin(np.abs(d[run] - ticks[a])))
            ib = lo + int(np.argmin(np.abs(d[run] - ticks[b])))
            if ib <= ia:
                continue
            segs.append((np.arange(ia, ib + 1), labels[a].split("|")[-1], labels[b].split("|")[0]))
    return segs


def _join(values, fmt: str) -> str:
    return ", ".join(format(float(v), fmt) for v in values)


def write_band_yaml(
    band_structure,
    filename="band.yaml",
    force: bool = False,
    unit: str = "Hz",
    crystal=None,
    eigenvectors: bool = False,
) -> None:
    """Write a granphon band structure as phonopy's ``band.yaml``.

    ``phonopy-bandplot band.yaml`` (and ``phonopy-bandplot --gnuplot``) read it.

    Parameters
    ----------
    band_structure : granphon.bands.BandStructure
        ``kpts`` (N, 3) rad/m, ``distance`` (N,) rad/m, ``ticks``, ``tick_labels``,
        ``omega`` (N, nb) rad/s, and ``path`` (an ASE BandPath with the cell in m).
    filename : str or path
        Output file; its directory must exist.
    force : bool
        Overwrite an existing file.
    unit : {"Hz", "kHz", "THz"}
        Unit of the written frequencies (cyclic, ``omega / 2 pi``); phonopy-bandplot's
        axis label says THz regardless (use its ``--ylabel``).
    crystal : GranularCrystal, optional
        If given, the pseudo-atom cell (:func:`pseudo_atoms`) is written as the
        structure (``natom`` = 2 n, masses in kg and kg m^2).
    eigenvectors : bool
        Also write the mass-weighted eigenvectors (``band_structure.eigenvectors``):
        granphon's DOF order ``(u, w)`` per bead is phonopy's order for the pseudo-atoms
        ``(U_b, W_b)``, and the phase convention is the same, so phonopy tools read them
        as they are.

    Notes
    -----
    q-positions are fractional in the reciprocal basis of the cell; ``distance`` is
    phonopy's, in 1/m *without* the 2 pi (granphon's rad/m divided by 2 pi);
    ``reciprocal_lattice`` rows are in 1/m without 2 pi.  Segments are split at the
    special points; a jump (``"X|U"``) ends one segment and starts the next.

    Raises
    ------
    GranphonError
        Unknown unit, missing directory, existing file without ``force``.
    """
    if unit not in _FREQ_UNITS:
        raise GranphonError(f"unknown frequency unit {unit!r}: use one of {', '.join(_FREQ_UNITS)}")
    for attr in ("kpts", "distance", "ticks", "tick_labels", "omega"):
        if not hasattr(band_structure, attr):
            raise GranphonError(
                f"write_band_yaml needs a granphon BandStructure (missing {attr!r}); make one "
                "with crystal.band_structure(path)"
            )
    path = check_output_path(filename, force)
    bs = band_structure
    if crystal is not None:
        cell = crystal.cell
    elif getattr(bs, "path", None) is not None:
        cell = np.asarray(bs.path.cell)
    else:
        raise GranphonError("the band structure carries no cell: pass crystal=...")
    kpts = np.asarray(bs.kpts, float)
    freq = np.asarray(bs.omega, float) * _FREQ_UNITS[unit]
    frac = kpts @ cell.T / (2 * np.pi)
    dist = np.asarray(bs.distance, float) / (2 * np.pi)
    segs = _segments(bs)
    if eigenvectors:
        vecs = getattr(bs, "eigenvectors", None)
        if vecs is None:
            raise GranphonError(
                "this band structure carries no eigenvectors: pass eigenvectors=False"
            )
        vecs = np.asarray(vecs)
    rec = np.linalg.inv(cell).T  # rows: reciprocal vectors without 2 pi, 1/m
    nq = sum(len(s[0]) for s in segs)
    lines = [
        "# written by granphon: a granular crystal (each bead = 2 pseudo-atoms, 6 bands per bead)",
        f"# frequency unit: {unit} (cyclic, omega / 2 pi); distance and reciprocal_lattice in "
        "1/m without 2 pi; q-position fractional",
        "frequency_unit: " + unit,
        f"nqpoint: {nq}",
        f"npath: {len(segs)}",
        "segment_nqpoint:",
    ]
    lines += [f"- {len(s[0])}" for s in segs]
    lines.append("labels:")
    lines += [f"- [ '{s}', '{e}' ]" for _, s, e in segs]
    lines.append("reciprocal_lattice:")
    for vec, axis in zip(rec, ("a*", "b*", "c*"), strict=True):
        lines.append("- [ %.12e, %.12e, %.12e ] # %s" % (tuple(vec) + (axis,)))
    if crystal is not None:
        atoms = pseudo_atoms(crystal)
        lines.append(f"natom: {len(atoms)}")
        lines.append("lattice:")
        for vec, axis in zip(cell, "abc", strict=True):
            lines.append("- [ %.15e, %.15e, %.15e ] # %s" % (tuple(vec) + (axis,)))
        lines.append("points:")
        for i, (sym, pos, mass) in enumerate(
            zip(atoms.symbols, atoms.scaled_positions, atoms.masses, strict=True)
        ):
            lines.append(f"- symbol: {sym} # {i + 1}")
            lines.append("  coordinates: [ " + _join(pos, ".15f") + " ]")
            lines.append(f"  mass: {mass:.15e}")
    else:
        lines.append(f"natom: {freq.shape[1] // 3}")
        lines.append("lattice:")
        for vec, axis in zip(cell, "abc", strict=True):
            lines.append("- [ %.15e, %.15e, %.15e ] # %s" % (tuple(vec) + (axis,)))
    lines += ["", "phonon:"]
    for idx, _, _ in segs:
        for i in idx:
            lines.append("- q-position: [ " + _join(frac[i], ".10f") + " ]")
            lines.append(f"  distance: {dist[i]:.10e}")
            lines.append("  band:")
            for b, f in enumerate(freq[i]):
                lines.append(f"  - # {b + 1}")
                lines.append(f"    frequency: {f:.12e}")
                if eigenvectors:
                    lines.append("    eigenvector:")
                    for atom, e in enumerate(vecs[i, :, b].reshape(-1, 3)):
                        lines.append(f"    - # atom {atom + 1}")
                        lines += [f"      - [ {c.real:.14e}, {c.imag:.14e} ]" for c in e]
        lines.append("")
    path.write_text("\n".join(lines) + "\n")


def read_band_yaml(filename) -> dict:
    """Read a ``band.yaml`` (phonopy's or granphon's) into plain arrays: ``qpoints``
    (N, 3) fractional, ``distance`` (N,), ``frequency`` (N, nb) in the file's units,
    ``segment_nqpoint``, ``labels``, ``frequency_unit`` (None for phonopy's THz), and
    ``eigenvectors`` (N, 3 natom, nb) complex if the file has them (else None)."""
    import yaml

    try:
        with open(filename) as fh:
            data = yaml.load(fh, Loader=getattr(yaml, "CLoader", yaml.Loader))
    except OSError as exc:
        raise GranphonError(f"cannot read {filename!r}: {exc.strerror}") from None
    phonon = data["phonon"]
    vecs = None
    if phonon and "eigenvector" in phonon[0]["band"][0]:
        raw = np.array([[b["eigenvector"] for b in p["band"]] for p in phonon], float)
        # (N, nb, natom, 3, 2) -> (N, 3 natom, nb) complex
        vecs = (raw[..., 0] + 1j * raw[..., 1]).reshape(len(phonon), raw.shape[1], -1)
        vecs = vecs.transpose(0, 2, 1)
    return {
        "eigenvectors": vecs,
        "qpoints": np.array([p["q-position"] for p in phonon], float),
        "distance": np.array([p["distance"] for p in phonon], float),
        "frequency": np.array([[b["frequency"] for b in p["band"]] for p in phonon], float),
        "segment_nqpoint": np.array(data["segment_nqpoint"], int),
        "labels": data.get("labels", []),
        "frequency_unit": data.get("frequency_unit"),
    }
