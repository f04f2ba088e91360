"""Group and phase velocities of a granular crystal; slowness and wave surfaces.

Group velocity (Hellmann-Feynman): with the mass-weighted dynamical matrix
``D(k)`` of :mod:`granphon.dynamics` (plane waves of eqs. ``eqmottrans``,
``eqmotrot``; phase ``exp(i k.b_e)`` with ``b_e`` the branch vector, the paper's
``D``) and its unit eigenvectors ``e_nu``,

    v_nu(k) = d omega_nu / d k = Re(e_nu^H (dD/dk) e_nu) / (2 omega_nu),
    dD/dk = sum_e i b_e H_e exp(i k.b_e) / sqrt(M_i M_j)

(:meth:`DynamicalMatrix.derivative`), exact (no finite difference).  In a degenerate
set the eigenvectors are first rotated to diagonalise the derivative along
``direction`` (default ``k``), so the velocity along the path is that of each
continuing branch.  The rotation works inside each degenerate subspace only, so the
cost is one eigensolve with eigenvectors (about 2.5 times :meth:`omega`'s) and three
matrix products per k-point.

Long-wavelength limit (the method of long waves, :mod:`granphon.longwave`): expanding
``D(k) = D_0 + D_1(k) + D_2(k)/2`` and eliminating every mode but the zero modes ``P``
of ``D_0`` (second-order degenerate perturbation theory, i.e. static condensation of
the rotations and of the optical modes) gives ``omega^2 = eig Gamma(k)`` with

    Gamma(k) = P^T [D_2(k)/2 - D_1(k) D_0^+ D_1(k)] P = sum_cd Gamma_cd k_c k_d.

For an ordinary crystal ``P`` are the three rigid translations and ``Gamma`` is the
Christoffel-like acoustic tensor returned by :func:`acoustic_tensor` in (m/s)^2.  A
frictional packing whose contacts join two sublattices (diamond, zinc blende, rock
salt of two sizes) has three more zero modes at ``k = 0``, "gear" modes in which
touching beads counter-rotate; they mix with the translations at small ``k``, so
:func:`sound_speeds`, :func:`phase_velocity` (long-wave limit),
:func:`slowness_surface` and :func:`group_velocity` at ``k = 0`` solve the long-wave
problem on the whole null space and report all ``n0`` branches that leave
``omega = 0`` (``n0 = 3`` for ordinary crystals, 6 with gear modes; a mechanism adds
branches of zero speed).  Projecting onto the translations alone, as a
pseudo-inverse of ``D_0`` would, gives wrong speeds there; :func:`acoustic_tensor`,
defined on the translations only, refuses such packings.

The eigenvalues of ``Gamma`` along a unit direction are the squared initial slopes
``d omega / d|k|`` (phase = group speed along ``k`` for ``k -> 0``); the rotational
coupling lowers the transverse speeds.  FCC in the paper's orientation along x:
``c_L = a sqrt((k_n + k_s)/m)`` (paper, eq. ``eqdispdiscL``) and
``c_TR = a sqrt((k_n + k_s)/(2 m))`` (eq. ``eqdispdiscTR``), instead of
``a sqrt((k_n + 3 k_s)/(2 m))`` without the coupling; both are reproduced to
round-off (``tests/test_velocity.py``).  Rolling and twisting stiffness do not enter
(eqs. ``eqdispdiscLCOH``, ``eqdispdiscTRCOH``) while only translations are zero
modes: a uniform rotation twists no contact.

Slowness surface: ``s(n) = n / c(n)`` (s/m) for the ``n0`` long-wave branches; wave
(ray) surface: their group velocities ``v(n)`` (m/s) in the long-wave limit.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .character import mode_character
from .dynamics import DynamicalMatrix, as_kpoints
from .errors import GranphonError, check_int
from .longwave import eig_long_wave, long_wave_tensor, require_crystal

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "group_velocity",
    "phase_velocity",
    "sound_speeds",
    "acoustic_tensor",
    "SlownessSurface",
    "slowness_surface",
]

#: Relative frequency difference below which two modes count as degenerate.
DEGENERACY_TOLERANCE = 1e-7


def _direction(direction, shape, name="direction") -> np.ndarray:
    d = as_kpoints(direction, name)
    d = np.broadcast_to(d, shape).reshape(-1, 3)
    norm = np.linalg.norm(d, axis=1)
    if np.any(norm == 0):
        raise GranphonError(f"{name} must be non-zero vectors (any length)")
    return d / norm[:, None]


def _broadcast(shape: tuple, other: tuple, name: str) -> tuple:
    """``np.broadcast_shapes(shape, other)`` or a GranphonError naming ``name``."""
    try:
        return np.broadcast_shapes(shape, other)
    except ValueError:
        raise GranphonError(
            f"{name} has shape {other}, which does not match the points' shape {shape}: give "
            "one value for all, or one per point"
        ) from None


def _resolve_degenerate(
    omega: np.ndarray,
    vec_kxn: np.ndarray,
    dvec_kcxn: np.ndarray,
    dirs: np.ndarray,
    diag: np.ndarray,
) -> None:
    """Replace ``diag`` (N, nb, 3) in each set of degenerate ``omega`` (N, nb, ascending)
    by the diagonal of ``e^H dD_c e`` in the basis of the set that diagonalises the
    derivative along ``dirs`` (N, 3); ``vec_kxn`` (N, 6n, nb) are the eigenvectors and
    ``dvec_kcxn`` (N, 3, 6n, nb) the derivatives applied to them.  Sets of equal size
    are done together, each with matrices of its own size only."""
    N, nb = omega.shape
    scale = np.maximum(omega[:, -1:], 1e-300)
    new = np.ones((N, nb), bool)
    new[:, 1:] = np.diff(omega, axis=1) > DEGENERACY_TOLERANCE * scale
    row, first = np.nonzero(new)  # every set: its k-point and first branch
    starts = row * nb + first
    sizes = np.diff(np.append(starts, N * nb))
    for m in np.unique(sizes[sizes > 1]):
        sel = sizes == m
        rows, cols = row[sel][:, None], first[sel][:, None] + np.arange(m)  # (G, 1), (G, m)
        e_gax = vec_kxn[rows, :, cols]  # (G, m, 6n)
        de_gbcx = dvec_kcxn[rows, :, :, cols]  # (G, m, 3, 6n)
        block_gcab = np.einsum("gax,gbcx->gcab", e_gax.conj(), de_gbcx)
        along = np.einsum("gc,gcab->gab", dirs[rows[:, 0]], block_gcab)
        _, U = np.linalg.eigh(along)
        rotated = U.conj().swapaxes(-1, -2)[:, None] @ block_gcab @ U[:, None]
        diag[rows, cols] = np.diagonal(rotated, axis1=-2, axis2=-1).real.swapaxes(1, 2)


def _hellmann_feynman(dyn: DynamicalMatrix, k: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Group velocities (N, nb, 3) in m/s at k (N, 3) rad/m, degenerate sets resolved
    along ``dirs`` (N, 3); eigenvectors and derivative in the solver's gauge."""
    omega, vec_kxn = dyn.eigh(k, form="solver")
    ddyn_kcxy = dyn.derivative(k, form="solver")
    dvec_kcxn = ddyn_kcxy @ vec_kxn[:, None]
    diag = np.einsum("kxn,kcxn->knc", vec_kxn.conj(), dvec_kcxn).real
    _resolve_degenerate(omega, vec_kxn, dvec_kcxn, dirs, diag)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(omega[:, :, None] > 0, diag / (2 * omega[:, :, None]), 0.0)


def acoustic_tensor(crystal: GranularCrystal) -> np.ndarray:
    """Long-wavelength acoustic tensor ``Gamma[c, d, i, j]`` in (m/s)^2.

    ``omega^2 = eig_ij(sum_cd Gamma[c, d] k_c k_d) + O(k^4)`` for the three acoustic
    branches (``i, j``: Cartesian components of the uniform translation), including
    the condensation of rotations and optical modes (module docstring).  The sound
    speeds along a unit vector ``n`` are the square roots of the eigenvalues of
    ``sum_cd Gamma[c, d] n_c n_d``.

    Returns
    -------
    ndarray (3, 3, 3, 3), real, symmetric in (c, d) and in (i, j).

    Raises
    ------
    GranphonError
        ``D(0)`` has zero modes besides the three translations (gear modes of a
        frictional packing with two sublattices, or mechanisms): the tensor on the
        translations alone would give wrong speeds.  Use :func:`sound_speeds` or
        :func:`granphon.longwave.long_wave_branches`, which work on every zero mode.
    """
    n0 = long_wave_tensor(crystal).basis.shape[1]
    if n0 != 3:
        raise GranphonError(
            f"D(0) of this packing has {n0} zero modes, not only the 3 rigid translations "
            "(gear modes: touching beads counter-rotating without sliding, as in frictional "
            "diamond or rock salt of two sizes; or mechanisms), so no 3x3 acoustic tensor "
            f"describes its long waves: use granphon.velocity.sound_speeds (all {n0} "
            "branches) or granphon.longwave.long_wave_branches / long_wave_tensor"
        )
    n = crystal.n_beads
    mass = crystal.mass
    P = np.zeros((6 * n, 3))
    for a in range(3):
        P[6 * np.arange(n) + a, a] = np.sqrt(mass)
    P /= np.sqrt(mass.sum())
    return long_wave_tensor(crystal, basis=P).gamma


def _acoustic(crystal: GranularCrystal, directions: np.ndarray):
    """Long-wave limit along unit ``directions`` (N, 3) on every zero mode of ``D(0)``:
    speeds (N, n0) ascending, mass-weighted polarisations (N, 6n, n0) (columns),
    group velocities (N, n0, 3) [direction, branch, component]."""
    crystal.check_wave_vectors(directions)  # in the periodic span (monolayers, chains)
    tensor = long_wave_tensor(crystal)
    lam, vec = eig_long_wave(tensor, directions)
    c = np.sqrt(lam)
    # v_c = sum_d e^T Gamma_cd e n_d / c  (degenerate sets: rotate along n, diagonal anyway)
    num = np.einsum("nib,cdij,njb,nd->nbc", vec, tensor.gamma, vec, directions)
    with np.errstate(invalid="ignore", divide="ignore"):
        v = np.where(c[:, :, None] > 0, num / c[:, :, None], 0.0)
    return c, np.einsum("xi,nib->nxb", tensor.basis, vec), v


def sound_speeds(
    crystal: GranularCrystal,
    direction: ArrayLike | None = None,
    *,
    miller: str | ArrayLike | None = None,
) -> np.ndarray:
    """Long-wavelength speeds (m/s) of every branch leaving ``omega = 0``, ascending.

    Parameters
    ----------
    crystal : GranularCrystal
    direction : array (..., 3)
        Cartesian propagation directions (any length), in the packing's own frame.
    miller : str or 3 (or 4) ints, keyword only
        Instead of ``direction``: one crystal direction ``[uvw]`` of the conventional
        cell (:func:`granphon.spacegroup.miller_direction`).

    Returns
    -------
    ndarray (..., n0)
        ``n0`` = number of zero modes of ``D(0)``: 3 for an ordinary crystal (for FCC
        along a four-fold axis: TR, TR, L), 6 with gear modes (frictional diamond,
        rock salt of two sizes); see :func:`granphon.longwave.long_wave_branches` for
        the character of each branch.
    """
    from .spacegroup import resolve_direction

    require_crystal(crystal, "sound_speeds")
    direction, _ = resolve_direction(crystal.atoms, direction, miller)
    d = as_kpoints(direction, "direction")
    dirs = _direction(d, d.shape)
    c, _, _ = _acoustic(crystal, dirs)
    return c.reshape(d.shape[:-1] + (c.shape[1],))


def phase_velocity(
    crystal: GranularCrystal, direction: ArrayLike, wavenumber: ArrayLike | None = None
) -> np.ndarray:
    """Phase velocities ``omega / |k|`` (m/s).

    Parameters
    ----------
    crystal : GranularCrystal
    direction : array (..., 3)
        Propagation directions (any length).
    wavenumber : float or array (...), optional
        ``|k|`` in rad/m.  Omitted: the long-wavelength limit of every branch leaving
        ``omega = 0``, (..., n0) ascending (:func:`sound_speeds`; ``n0 = 3`` for an
        ordinary crystal, 6 with gear modes).

    Returns
    -------
    ndarray (..., n0) without ``wavenumber``; (..., 6n) with it (all branches, in
    ascending frequency).
    """
    if wavenumber is None:
        return sound_speeds(crystal, direction)
    d = as_kpoints(direction, "direction")
    try:
        q = np.asarray(wavenumber, float)
    except (TypeError, ValueError):
        q = np.array(np.nan)
    if not np.all(np.isfinite(q)) or np.any(q <= 0):
        raise GranphonError(f"wavenumber must be positive and finite (rad/m), got {wavenumber!r}")
    shape = _broadcast(d.shape[:-1], q.shape, "wavenumber")
    dirs = _direction(np.broadcast_to(d, shape + (3,)), shape + (3,))
    qq = np.broadcast_to(q, shape).reshape(-1)
    omega = crystal.omega(dirs * qq[:, None])
    return (omega / qq[:, None]).reshape(shape + (crystal.n_branches,))


def group_velocity(
    crystal: GranularCrystal, k: ArrayLike, direction: ArrayLike | None = None
) -> np.ndarray:
    """Group velocities ``d omega / d k`` (m/s) of every branch.

    Parameters
    ----------
    crystal : GranularCrystal
    k : array (..., 3)
        Cartesian wave vectors, rad/m.
    direction : array (3,) or (..., 3), optional
        Direction used to resolve degenerate branches (default ``k``); required where
        ``k = 0``, where the velocities of the ``n0`` branches leaving ``omega = 0``
        (3 translations, and gear modes if any) are the long-wavelength limit along it.

    Returns
    -------
    ndarray (..., 6n, 3)
        ``v[..., nu, c]`` for the branches in ascending frequency at each ``k`` (as
        :meth:`GranularCrystal.omega`).

    Raises
    ------
    GranphonError
        ``k = 0`` without a ``direction``.
    """
    k = as_kpoints(k)
    flat = k.reshape(-1, 3)
    N = len(flat)
    nb = crystal.n_branches
    knorm = np.linalg.norm(flat, axis=1)
    at_gamma = knorm == 0
    if direction is None:
        if np.any(at_gamma):
            raise GranphonError(
                "the acoustic group velocities at k = 0 depend on the direction of approach: "
                "pass direction=(dx, dy, dz)"
            )
        dirs = flat / knorm[:, None]
    else:
        d = as_kpoints(direction, "direction")
        _broadcast(k.shape[:-1], d.shape[:-1], "direction")
        dirs = _direction(d, k.shape)
    out = np.empty((N, nb, 3))
    step = max(1, 2**24 // (16 * 4 * nb * nb))
    for s in range(0, N, step):
        out[s : s + step] = _hellmann_feynman(
            crystal.dynamics, flat[s : s + step], dirs[s : s + step]
        )
    if np.any(at_gamma):
        _, _, v_ac = _acoustic(crystal, dirs[at_gamma])
        out[at_gamma, : v_ac.shape[1]] = v_ac
    return out.reshape(k.shape[:-1] + (nb, 3))


@dataclass
class SlownessSurface:
    """Long-wavelength slowness and wave surfaces of the ``n0`` branches leaving
    ``omega = 0`` (3 acoustic branches for an ordinary crystal; with gear modes 6).

    Attributes
    ----------
    directions : ndarray (N, 3)
        Unit propagation directions ``n``.
    angle : ndarray (N,)
        Angle in the plane (rad) from its first in-plane axis, if sampled in a plane.
    plane_axes : ndarray (2, 3)
        The two orthonormal in-plane axes.
    phase_speed : ndarray (N, n0)
        Sound speeds ``c(n)`` in m/s, ascending per direction.
    slowness : ndarray (N, n0, 3)
        Slowness vectors ``n / c`` (s/m), [direction, branch, component]; ``inf``
        where a branch has zero initial slope (it starts quadratically, as some gear
        branches do along symmetry axes, or is a mechanism).
    group_velocity : ndarray (N, n0, 3)
        Energy (ray) velocities in m/s, [direction, branch, component]: the wave surface.
    longitudinal : ndarray (N, n0)
        Share of the translation along ``n`` (1 for pure L, 0 for pure transverse).
    translational : ndarray (N, n0)
        Share of the kinetic energy in translation (1 for an acoustic branch of an
        ordinary crystal; gear branches are partly rotational).
    """

    directions: np.ndarray
    angle: np.ndarray
    plane_axes: np.ndarray
    phase_speed: np.ndarray
    slowness: np.ndarray
    group_velocity: np.ndarray
    longitudinal: np.ndarray
    translational: np.ndarray | None = None


_PLANES = {"xy": ((1, 0, 0), (0, 1, 0)), "xz": ((1, 0, 0), (0, 0, 1)), "yz": ((0, 1, 0), (0, 0, 1))}


def slowness_surface(
    crystal: GranularCrystal, plane: str | ArrayLike = "xy", npoints: int = 361
) -> SlownessSurface:
    """Slowness and wave surfaces of the long-wave branches in a plane of directions.

    Parameters
    ----------
    crystal : GranularCrystal
    plane : "xy", "xz", "yz", a normal vector (3,), or a (2, 3) pair of in-plane axes
        The directions ``n(theta) = cos(theta) e1 + sin(theta) e2`` are sampled in it.
    npoints : int
        Number of angles in ``[0, 2 pi]``.

    Returns
    -------
    SlownessSurface
    """
    npoints = check_int("npoints", npoints, 3)
    if isinstance(plane, str):
        if plane not in _PLANES:
            raise GranphonError(f"unknown plane {plane!r}: use 'xy', 'xz', 'yz' or a normal vector")
        e1, e2 = (np.asarray(v, float) for v in _PLANES[plane])
    else:
        arr = np.asarray(plane, float)
        if arr.shape == (3,) and np.all(np.isfinite(arr)) and np.linalg.norm(arr) > 0:
            nrm = arr / np.linalg.norm(arr)
            trial = np.eye(3)[int(np.argmin(np.abs(nrm)))]
            e1 = np.cross(nrm, trial)
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(nrm, e1)
        elif arr.shape == (2, 3) and np.all(np.isfinite(arr)) and np.linalg.norm(arr[0]) > 0:
            e1 = arr[0] / np.linalg.norm(arr[0])
            e2 = arr[1] - (arr[1] @ e1) * e1
            if np.linalg.norm(e2) < 1e-12 * max(np.linalg.norm(arr[1]), 1e-300):
                raise GranphonError(
                    "plane: the two in-plane axes are parallel (or the second is zero): give "
                    "two independent non-zero axes"
                )
            e2 /= np.linalg.norm(e2)
        else:
            raise GranphonError(
                f"plane must be 'xy', 'xz', 'yz', a non-zero normal (3,) or two axes (2, 3); "
                f"got {plane!r}"
            )
    theta = np.linspace(0, 2 * np.pi, npoints)
    n = np.cos(theta)[:, None] * e1 + np.sin(theta)[:, None] * e2
    c, pol, v = _acoustic(crystal, n)
    with np.errstate(divide="ignore", invalid="ignore"):
        slow = np.where(c[:, :, None] > 0, n[:, None, :] / c[:, :, None], np.inf)
    translational, longitudinal, _ = mode_character(pol, n)
    return SlownessSurface(
        directions=n,
        angle=theta,
        plane_axes=np.stack([e1, e2]),
        phase_speed=c,
        slowness=slow,
        group_velocity=v,
        longitudinal=longitudinal,
        translational=translational,
    )
