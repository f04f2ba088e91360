"""The long-wave limit on the whole zero-frequency space of ``D(0)`` (method of long waves).

Expanding the mass-scaled dynamical matrix of :mod:`granphon.dynamics` (phase
``exp(i k.D_e)``, the branch vectors of the contacts) about ``k = 0`` along a unit
direction ``n``, ``k = q n``,

    D(q n) = D_0 + i q R(n) - q^2 S(n) / 2 + O(q^3),
    R(n) = sum_e (n.D_e) H_e / sqrt(M_i M_j),   S(n) = sum_e (n.D_e)^2 H_e / sqrt(M_i M_j),

every eigenvector of ``D_0`` with eigenvalue zero starts a branch.  The rigid
translations always do; a frictional packing whose contacts join two sublattices
(diamond, zinc blende, rock salt of two sizes) has three more: "gear" modes in which
touching beads counter-rotate (``r_i w_i = -r_j w_j``), so that no contact slides.
With ``P`` an orthonormal basis of the null space and ``G`` the pseudo-inverse of
``D_0`` on its complement, second-order degenerate perturbation theory (static
condensation of every other mode) gives ``omega^2 = q^2 eig Gamma(n) + O(q^3)``,

    Gamma(n) = P^T [-S(n)/2 + R(n) G R(n)] P       ((m/s)^2, n0 x n0),

provided the first-order term ``P^T R(n) P`` vanishes (it must, in a stable packing:
it would make ``omega^2`` negative for one sign of ``q``).  The square roots of the
eigenvalues of ``Gamma`` are the initial slopes ``d omega / d q`` of every branch
that leaves ``omega = 0``; their eigenvectors, ``P`` times those of ``Gamma``, carry the
character (translational / rotational, longitudinal / axial) of each branch.  With
only the three translations in the null space this is the acoustic (Christoffel)
tensor of :func:`granphon.velocity.acoustic_tensor`; projecting onto the
translations alone when gear modes exist (as a pseudo-inverse of ``D_0`` would do)
gives wrong speeds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .dynamics import as_kpoints, mode_character, mode_labels
from .errors import GranphonError, check_positive

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "LongWaveBranches",
    "LongWaveTensor",
    "long_wave_branches",
    "long_wave_expansion",
    "long_wave_tensor",
    "zero_modes",
]

#: Eigenvalues of ``D(0)`` below this fraction of its largest one count as zero.
ZERO_TOLERANCE = 1e-10


@dataclass(frozen=True)
class LongWaveExpansion:
    """``D(q n) = D_0 + i q R(n) - q^2 S(n)/2`` in Cartesian components.

    Attributes
    ----------
    d0 : ndarray (6n, 6n)
        ``D(0)``, real symmetric, (rad/s)^2.
    r : ndarray (3, 6n, 6n)
        ``R_c``, real antisymmetric, (rad/s)^2 m; ``R(n) = sum_c n_c R_c``.
    s : ndarray (3, 3, 6n, 6n)
        ``S_cd``, real symmetric, (rad/s)^2 m^2; ``S(n) = sum_cd n_c n_d S_cd``.
    """

    d0: np.ndarray
    r: np.ndarray
    s: np.ndarray


def _scatter(crystal: GranularCrystal, weights: np.ndarray) -> np.ndarray:
    """``sum_e weights[m, e] H_e / sqrt(M_i M_j)`` placed at bead pair (i_e, j_e).

    ``weights`` (m, E) -> (m, 6n, 6n).
    """
    c = crystal.contacts
    n = crystal.n_beads
    inv = 1.0 / np.sqrt(crystal.mass_vector.reshape(n, 6))
    blocks = crystal.offsite * inv[c.i][:, :, None] * inv[c.j][:, None, :]
    out = np.zeros((len(weights), n, n, 6, 6))
    for m, w in enumerate(weights):  # at most 10 weight rows (1 + 3 + 6 components)
        np.add.at(out[m], (c.i, c.j), w[:, None, None] * blocks)
    return out.transpose(0, 1, 3, 2, 4).reshape(len(weights), 6 * n, 6 * n)


def long_wave_expansion(crystal: GranularCrystal) -> LongWaveExpansion:
    """The Taylor coefficients of ``D(k)`` about ``k = 0`` (module docstring)."""
    n = crystal.n_beads
    vec = crystal.contacts.vector
    inv = 1.0 / np.sqrt(crystal.mass_vector.reshape(n, 6))
    onsite = crystal.onsite * inv[:, :, None] * inv[:, None, :]
    weights = np.concatenate(
        [
            np.ones((1, len(vec))),
            vec.T,
            (vec[:, :, None] * vec[:, None, :]).reshape(-1, 9).T,
        ]
    )
    parts = _scatter(crystal, weights)
    d0 = parts[0].copy()
    idx = np.arange(n)
    d0.reshape(n, 6, n, 6)[idx, :, idx, :] += onsite
    d0 = 0.5 * (d0 + d0.T)
    return LongWaveExpansion(d0, parts[1:4], parts[4:].reshape(3, 3, 6 * n, 6 * n))


def zero_modes(crystal: GranularCrystal, tolerance: float = ZERO_TOLERANCE) -> np.ndarray:
    """Orthonormal basis of the null space of ``D(0)``: (6n, n0) mass-weighted columns.

    ``n0 = 3`` for an ordinary crystal (the rigid translations); gear modes and
    mechanisms add columns.  Zero means below ``tolerance`` times the largest
    eigenvalue.
    """
    require_crystal(crystal, "zero_modes")
    tolerance = _tolerance(tolerance)
    lam, vec = np.linalg.eigh(long_wave_expansion(crystal).d0)
    return vec[:, _is_zero(lam, tolerance)]


def require_crystal(crystal: object, what: str) -> None:
    """A :class:`GranularCrystal` or a :class:`GranphonError` saying how to build one
    (``what`` names the function, e.g. ``"sound_speeds"``)."""
    from .crystal import GranularCrystal

    if not isinstance(crystal, GranularCrystal):
        raise GranphonError(
            f"{what} needs a granphon.GranularCrystal, got {type(crystal).__name__}: build "
            "one from the packing and a contact law, e.g. GranularCrystal(atoms, law)"
        )


def _tolerance(tolerance: float) -> float:
    tolerance = check_positive(
        "tolerance (relative eigenvalue of D(0) that counts as zero)", tolerance
    )
    if tolerance >= 1:
        raise GranphonError(
            f"tolerance must be below 1 (relative to the largest eigenvalue), got {tolerance!r}"
        )
    return tolerance


def _is_zero(lam: np.ndarray, tolerance: float) -> np.ndarray:
    return np.abs(lam) <= tolerance * max(float(np.abs(lam).max()), 1e-300)


@dataclass(frozen=True)
class LongWaveTensor:
    """``omega^2 = q^2 eig Gamma(n) + O(q^3)`` on a basis ``P`` of zero modes of ``D(0)``.

    Attributes
    ----------
    basis : ndarray (6n, n0)
        ``P``: orthonormal mass-weighted zero modes (columns).
    gamma : ndarray (3, 3, n0, n0)
        ``Gamma_cd`` in (m/s)^2, symmetric in ``(c, d)`` and in the last two axes;
        ``Gamma(n) = sum_cd n_c n_d Gamma_cd`` (module docstring).
    """

    basis: np.ndarray
    gamma: np.ndarray

    def matrix(self, directions: np.ndarray) -> np.ndarray:
        """``Gamma(n)`` for unit directions (N, 3) -> (N, n0, n0)."""
        return np.einsum("nc,nd,cdij->nij", directions, directions, self.gamma)


def long_wave_tensor(
    crystal: GranularCrystal,
    tolerance: float = ZERO_TOLERANCE,
    basis: np.ndarray | None = None,
) -> LongWaveTensor:
    """The long-wave tensor ``Gamma_cd`` on the zero modes of ``D(0)`` (or on ``basis``,
    an orthonormal set of them, e.g. the rigid translations).

    Raises
    ------
    GranphonError
        The zero modes couple at first order in ``k`` (an unstable packing).
    """
    require_crystal(crystal, "long_wave_tensor")
    tolerance = _tolerance(tolerance)
    exp = long_wave_expansion(crystal)
    lam0, vec0 = np.linalg.eigh(exp.d0)
    zero = _is_zero(lam0, tolerance)
    P = vec0[:, zero] if basis is None else basis
    first = np.einsum("xi,cxy,yj->cij", P, exp.r, P)
    second = np.einsum("xi,cdxy,yj->cdij", P, exp.s, P)
    scale = max(float(np.abs(second).max()), 1e-300)
    if np.abs(first).max(initial=0.0) > 1e-6 * np.sqrt(scale * np.abs(exp.d0).max()):
        raise GranphonError(
            "the zero modes of D(0) couple at first order in k: the packing is unstable at "
            "long wavelengths (check the contacts and stiffnesses)"
        )
    G = (vec0[:, ~zero] / lam0[~zero]) @ vec0[:, ~zero].T
    RP = np.einsum("cxy,yj->cxj", exp.r, P)  # R_c P; R_c^T = -R_c
    coupling = -np.einsum("cxi,xy,dyj->cdij", RP, G, RP)  # P^T R_c G R_d P
    gamma = -0.5 * second + coupling
    gamma = 0.5 * (gamma + gamma.transpose(1, 0, 2, 3))
    gamma = 0.5 * (gamma + gamma.transpose(0, 1, 3, 2))
    return LongWaveTensor(P, gamma)


def eig_long_wave(tensor: LongWaveTensor, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Squared slopes ``c^2`` (N, n0) ascending and eigenvectors (N, n0, n0) of
    ``Gamma(n)`` for unit ``directions`` (N, 3); a clearly negative eigenvalue (an
    unstable packing) raises :class:`GranphonError`."""
    lam, vec = np.linalg.eigh(tensor.matrix(directions))
    scale = np.maximum(np.abs(lam).max(axis=1, initial=0.0, keepdims=True), 1e-300)
    if np.any(lam < -1e-8 * scale):
        raise GranphonError(
            "the long-wave matrix on the zero modes of D(0) is not positive: the packing is "
            "unstable against some long-wavelength deformation; check the contacts"
        )
    return np.clip(lam, 0.0, None), vec


@dataclass(frozen=True)
class LongWaveBranches:
    """Every branch that leaves ``omega = 0`` at ``k = 0`` along one direction.

    ``n0`` is the dimension of the null space of ``D(0)``.

    Attributes
    ----------
    direction : ndarray (3,)
        Unit propagation direction (Cartesian).
    speed : ndarray (n0,)
        Initial slopes ``d omega / d|k|`` (m/s), ascending; phase and group speed
        along ``direction`` as ``k -> 0``.  Zero for a mechanism (a branch that stays
        at zero frequency to this order).
    polarization : ndarray (6n, n0)
        Mass-weighted unit eigenvectors at ``k -> 0`` (columns).
    translational, longitudinal, axial : ndarray (n0,)
        Mode character as in :class:`granphon.dynamics.Modes`.
    labels : ndarray of str (n0,)
        ``L``, ``TR``, ``RT`` or ``R``.
    n_rigid : int
        Rigid translations among them (3 in a 3D-periodic packing).
    description : str
        Which direction is meant: ``"Cartesian (...)"`` or ``"[uvw] (conventional
        cell) = Cartesian (...)"``.
    """

    direction: np.ndarray
    speed: np.ndarray
    polarization: np.ndarray
    translational: np.ndarray
    longitudinal: np.ndarray
    axial: np.ndarray
    labels: np.ndarray
    n_rigid: int = 3
    description: str = ""

    @property
    def n_zero(self) -> int:
        """Number of zero-frequency modes at ``k = 0`` (dimension of the null space)."""
        return len(self.speed)

    @property
    def acoustic(self) -> np.ndarray:
        """Mask of the branches whose character is mainly translational."""
        return self.translational >= 0.5

    def __repr__(self) -> str:
        where = self.description or f"Cartesian {np.round(self.direction, 4).tolist()}"
        rows = [f"long-wave branches along {where}:"]
        rows += [
            f"  {lab:<2}  {c:12.5g} m/s  translational {t:.3f}"
            for lab, c, t in zip(self.labels, self.speed, self.translational, strict=True)
        ]
        return "\n".join(rows)


def _unit(direction: ArrayLike) -> np.ndarray:
    d = as_kpoints(direction, "direction")
    if d.shape != (3,):
        raise GranphonError(f"direction must be one 3-vector (Cartesian), got shape {d.shape}")
    norm = float(np.linalg.norm(d))
    if norm == 0:
        raise GranphonError("direction must be a non-zero vector (any length)")
    return d / norm


def long_wave_branches(
    crystal: GranularCrystal,
    direction: ArrayLike | None = None,
    tolerance: float = ZERO_TOLERANCE,
    *,
    miller: str | ArrayLike | None = None,
) -> LongWaveBranches:
    """Slopes and character of every branch leaving ``omega = 0`` along a direction.

    Parameters
    ----------
    crystal : GranularCrystal
    direction : array_like (3,)
        Cartesian propagation direction (any length), in the packing's own frame.
    tolerance : float
        Relative size of an eigenvalue of ``D(0)`` that counts as zero (in (0, 1)).
    miller : str or 3 (or 4) ints, keyword only
        Instead of ``direction``: the crystal direction ``[uvw]`` of the conventional
        cell (:func:`granphon.spacegroup.miller_direction`).

    Raises
    ------
    GranphonError
        The first-order term ``P^T R(n) P`` does not vanish or ``Gamma`` has a
        negative eigenvalue: the packing is unstable at long wavelengths.
    """
    from .spacegroup import resolve_direction

    require_crystal(crystal, "long_wave_branches")
    direction, described = resolve_direction(crystal.atoms, direction, miller)
    n = crystal.check_wave_vectors(_unit(direction))
    tensor = long_wave_tensor(crystal, tolerance)
    lam, vec = eig_long_wave(tensor, n[None])
    pol = tensor.basis @ vec[0]
    trans, longi, axial = (x[0] for x in mode_character(pol[None], n[None]))
    return LongWaveBranches(
        direction=n,
        speed=np.sqrt(lam[0]),
        polarization=pol,
        translational=trans,
        longitudinal=longi,
        axial=axial,
        labels=mode_labels(trans, longi, axial),
        description=described,
    )
