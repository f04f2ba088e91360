"""A monolayer (or slab) on an elastic half-space: bound surface waves and the spectral
response of the loaded surface (docs/substrates.md).

The beads' DOF ``q`` (6 per bead, phase ``exp(i k.(R + x_b))`` as in
:mod:`granphon.dynamics`) and the surface displacement ``U exp(i k.x)`` of the
substrate (:class:`~granphon.ElasticHalfSpace`) behind the wall.  The bead-substrate
spring of bead ``b`` (contact point ``r_b n`` from the centre, ``n = -normal``) acts on::

    delta_b = U - u_b + r_b n x w_b,        theta_b = -w_b,

that is, on the moving surface for the force and on a non-rotating surface for the
rolling and twisting moments (docs/substrates.md says why).  The springs' forces,
smeared over the cell area ``A`` (the effective-medium coupling), load the surface at
the monolayer's wave vector: ``A Z(k, omega) U = -sum_b K_b delta_b`` with ``Z = G^-1``
the surface stiffness of :mod:`granphon.substrate`.  Bead and surface equations
together are ``F(omega) (q, U) = 0`` with the Hermitian (below the transverse sound
line ``omega < c_t |k|``)::

    F(omega) = [[H - omega^2 M,   W^T            ],
                [W,               K + A Z(k, omega)]],   W = [K_b B_b],  K = sum_b K_b,

where ``H`` holds the rigid-wall force constants of the crystal (``D(k)`` unscaled),
``B_b`` the ``delta_b = U + B_b q_b`` kinematics of
:func:`granphon.contacts.contact_blocks` and ``K_b`` the contact's force stiffness.
``dF/d(omega^2) = -diag(M, A rho integral |u|^2 dz)`` is negative definite (Foster's
theorem for the half-space, :meth:`ElasticHalfSpace.depth_norm_local`), so every sorted
eigenvalue of ``F`` decreases with ``omega`` and crosses zero at most once: the bound
waves are those crossings, counted by the number of negative eigenvalues (a
Wittrick-Williams count), and each is bracketed and bisected on its own monotone
eigenvalue, so that no root is missed near an avoided crossing.  The local substrate
compliance is already in the Hertz contact stiffness, so only the wave vector ``k``
itself loads the surface (no sum over reciprocal vectors).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .contacts import contact_kinematics, contact_matrices
from .dynamics import as_kpoints
from .errors import GranphonError
from .substrate import ElasticHalfSpace, surface_frame

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "SubstrateCoupling",
    "SurfaceWaves",
    "SurfaceResponse",
    "substrate_coupling",
    "surface_waves",
    "surface_response",
]

#: Bound waves are searched below ``c_t |k| sqrt(1 - SOUND_LINE_MARGIN)``.
SOUND_LINE_MARGIN = 1e-10
#: Static eigenvalues of ``F(0)`` below this fraction of the largest are free motions.
ZERO_TOLERANCE = 1e-9


@dataclass(frozen=True)
class SubstrateCoupling:
    """The bead-substrate springs of a crystal's elastic wall, mass-scaled.

    Attributes
    ----------
    substrate : ElasticHalfSpace
    normal : ndarray (3,)
        Wall normal (into the packing, out of the substrate).
    area : float
        Cell area ``A`` (m^2).
    coupling : ndarray (3, 6n)
        ``W M^-1/2``: the force stiffness times the contact kinematics, mass-scaled
        (N/m per sqrt(kg) on translations, N per sqrt(kg m^2) on rotations).
    stiffness : ndarray (3, 3)
        ``K = sum_b K_b``, N/m.
    """

    substrate: ElasticHalfSpace
    normal: np.ndarray
    area: float
    coupling: np.ndarray
    stiffness: np.ndarray


def substrate_coupling(crystal: GranularCrystal) -> SubstrateCoupling:
    """The :class:`SubstrateCoupling` of the crystal's one wall with an elastic substrate
    (:class:`GranphonError` if it has none or several)."""
    elastic = [w for w, wall in enumerate(crystal.walls) if wall.substrate is not None]
    if len(elastic) != 1:
        raise GranphonError(
            "surface waves need exactly one wall with an elastic substrate, found "
            f"{len(elastic)}: give walls=[Wall(point, normal, substrate=ElasticHalfSpace(young, "
            "poisson, density))]"
        )
    wall = crystal.walls[elastic[0]]
    wc = crystal.wall_contacts
    sel = wc.wall == elastic[0]
    K, _ = contact_matrices(wc.normal[sel], wc.k_n[sel], wc.k_s[sel], wc.g_b[sel], wc.g_t[sel])
    B, _ = contact_kinematics(wc.normal[sel], wc.r_i[sel], wc.r_i[sel])
    W = np.zeros((crystal.n_beads, 3, 6))
    np.add.at(W, wc.bead[sel], K @ B)
    W = W.transpose(1, 0, 2).reshape(3, -1) / np.sqrt(crystal.mass_vector)
    a1, a2 = crystal.cell[crystal.pbc]
    area = float(np.linalg.norm(np.cross(a1, a2)))
    return SubstrateCoupling(wall.substrate, wall.normal, area, W, K.sum(axis=0))


@dataclass(frozen=True)
class SurfaceWaves:
    """Bound surface waves at a batch of in-plane wave vectors (shapes for ``k`` (..., 3)).

    Attributes
    ----------
    k : ndarray (..., 3)
        Wave vectors, rad/m.
    omega : ndarray (..., R)
        Angular frequencies (rad/s) of the bound waves, ascending, NaN-padded to the
        largest count ``R``; none at ``k = 0`` (no frequency lies below ``c_t |k| = 0``).
    count : int ndarray (...)
        Number of bound waves at each ``k``.
    vertical, in_plane, rotational : ndarray (..., R)
        Shares of the beads' kinetic energy in translation along the wall normal, in
        translation in the plane and in rotation (they sum to one).
    substrate : ndarray (..., R)
        Fraction of the wave's kinetic energy in the substrate
        (``A rho integral |u|^2 dz`` against ``q^H M q``).
    sound_line : ndarray (...)
        ``c_t |k|`` (rad/s), the upper limit of bound waves.
    """

    k: np.ndarray
    omega: np.ndarray
    count: np.ndarray
    vertical: np.ndarray
    in_plane: np.ndarray
    rotational: np.ndarray
    substrate: np.ndarray
    sound_line: np.ndarray


class _Problem:
    """``F(omega)`` of the module docstring, congruence-scaled (which keeps its inertia
    and its monotony): beads by ``M^-1/2``, the surface by ``sigma`` with
    ``sigma^2 |K + A Z(k, 0)| = max |D_ii(k)|``, so both blocks are of one size, in
    (rad/s)^2."""

    def __init__(self, crystal: GranularCrystal, k: np.ndarray) -> None:
        c = substrate_coupling(crystal)
        self.c = c
        self.n = crystal.n_branches
        self.kmag = np.linalg.norm(k, axis=-1)
        self.frame = surface_frame(k, c.normal)
        self.D = crystal.dynamics.matrix(k)
        live = self.kmag > 0
        static = c.substrate.surface_stiffness_local(np.where(live, self.kmag, 1.0), 0.0)
        surface = np.abs(c.stiffness).max() + c.area * np.abs(static).max(axis=(-1, -2))
        beads = np.abs(np.diagonal(self.D, axis1=-2, axis2=-1)).max(axis=-1)
        self.sigma = np.sqrt(np.where(live, beads, 1.0) / surface)

    def matrix(self, index: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """``F`` at wave vectors ``index`` (P,) and frequencies ``omega`` (P,) rad/s."""
        n, c = self.n, self.c
        s = self.sigma[index][:, None, None]
        F = np.zeros((len(index), n + 3, n + 3), complex)
        F[:, :n, :n] = self.D[index]
        F[:, :n, :n] -= (omega**2)[:, None, None] * np.eye(n)
        F[:, n:, :n] = s * c.coupling
        F[:, :n, n:] = s * c.coupling.T
        Z = c.substrate.surface_stiffness_local(self.kmag[index], omega)
        R = self.frame[index]
        F[:, n:, n:] = s**2 * (c.stiffness + c.area * (R @ Z @ np.swapaxes(R, -1, -2)))
        return F


def _chunks(count: int, size: int) -> list[slice]:
    """Slices of ``count`` matrices of ``size`` x ``size`` in batches of about 64 MB."""
    step = max(1, 2**22 // size**2)
    return [slice(start, start + step) for start in range(0, count, step)]


def _eigvalsh(problem: _Problem, index: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Sorted eigenvalues of ``F`` at the pairs ``(index, omega)``, in batches."""
    out = np.empty((len(index), problem.n + 3))
    for part in _chunks(len(index), problem.n + 3):
        out[part] = np.linalg.eigvalsh(problem.matrix(index[part], omega[part]))
    return out


def _bisect(problem: _Problem, index, which, hi) -> np.ndarray:
    """Zero of the ``which``-th sorted eigenvalue of ``F`` in (0, hi) for each pair."""
    lo = np.zeros_like(hi)
    rows = np.arange(len(index))
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        mu = np.linalg.eigvalsh(problem.matrix(index, mid))[rows, which]
        above = mu > 0
        lo = np.where(above, mid, lo)
        hi = np.where(above, hi, mid)
        if np.all(hi - lo <= 4e-16 * hi):
            break
    return 0.5 * (lo + hi)


def _character(problem: _Problem, index, which, omega) -> tuple[np.ndarray, ...]:
    """Vertical, in-plane, rotational shares of the beads and substrate fraction."""
    _, vec = np.linalg.eigh(problem.matrix(index, omega))
    x = vec[np.arange(len(index)), :, which]
    n, c = problem.n, problem.c
    q = x[:, :n].reshape(len(index), -1, 6)
    u, w = q[:, :, :3], q[:, :, 3:]
    vertical = np.sum(np.abs(u @ c.normal) ** 2, axis=1)
    translation = np.sum(np.abs(u) ** 2, axis=(1, 2))
    rotation = np.sum(np.abs(w) ** 2, axis=(1, 2))
    beads = translation + rotation
    U = problem.sigma[index][:, None] * x[:, n:]
    local = np.einsum("pji,pj->pi", problem.frame[index], U)
    sub = c.area * c.substrate.depth_norm_local(problem.kmag[index], omega, local)
    return vertical / beads, (translation - vertical) / beads, rotation / beads, sub / (sub + beads)


def surface_waves(crystal: GranularCrystal, k: ArrayLike, progress: bool = False) -> SurfaceWaves:
    """Bound surface waves of a monolayer on an elastic substrate (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        A monolayer or slab with one :class:`~granphon.Wall` whose ``substrate`` is an
        :class:`~granphon.ElasticHalfSpace`.
    k : array_like (..., 3)
        In-plane wave vectors, rad/m.
    progress : bool
        Show the progress over batches of roots (about 64 MB of matrices each).

    Returns
    -------
    SurfaceWaves
        Every real root ``0 < omega < c_t |k|`` of ``det F(omega) = 0``, ascending, with
        its character; zero-frequency free motions (zero eigenvalues of the static
        ``F(0)``) are excluded; ``k = 0`` has none.
    """
    k = crystal.check_wave_vectors(as_kpoints(k))
    flat = k.reshape(-1, 3)
    problem = _Problem(crystal, flat)
    c_t = problem.c.substrate.c_t
    top = c_t * problem.kmag * np.sqrt(1 - SOUND_LINE_MARGIN)
    live = np.flatnonzero(problem.kmag > 0)  # k = 0: nothing lies below c_t |k| = 0
    static = _eigvalsh(problem, live, np.zeros(len(live)))
    scale = np.max(np.abs(static), axis=1, keepdims=True)  # both blocks of one size
    free = np.zeros(len(flat), int)
    free[live] = np.sum(static <= ZERO_TOLERANCE * scale, axis=1)
    count = np.zeros(len(flat), int)
    below = np.sum(_eigvalsh(problem, live, top[live]) < 0, axis=1)
    count[live] = np.clip(below - free[live], 0, None)
    everything = np.arange(len(flat))
    R = int(count.max(initial=0))
    index = np.repeat(everything, count)
    which = free[index] + (np.arange(len(index)) - np.repeat(np.cumsum(count) - count, count))
    shape = (len(flat), R)
    out = [np.full(shape, np.nan) for _ in range(5)]
    parts = _chunks(len(index), problem.n + 3)
    if progress:
        from tqdm.auto import tqdm

        parts = tqdm(parts, desc="surface waves", unit="batch")
    for part in parts:  # each batch: 60 bisection steps of batched eigensolves
        i, j = index[part], which[part]
        omega = _bisect(problem, i, j, top[i])
        values = (omega, *_character(problem, i, j, omega))
        for arr, v in zip(out, values, strict=True):
            arr[i, j - free[i]] = v
    lead = k.shape[:-1]
    return SurfaceWaves(
        k=k,
        omega=out[0].reshape(lead + (R,)),
        count=count.reshape(lead),
        vertical=out[1].reshape(lead + (R,)),
        in_plane=out[2].reshape(lead + (R,)),
        rotational=out[3].reshape(lead + (R,)),
        substrate=out[4].reshape(lead + (R,)),
        sound_line=(c_t * problem.kmag).reshape(lead),
    )


@dataclass(frozen=True)
class SurfaceResponse:
    """Response of the loaded surface to a surface force at ``(k, omega)``.

    Attributes
    ----------
    k : ndarray (..., 3)
        Wave vectors, rad/m.
    omega : ndarray (M,)
        Angular frequencies, rad/s.
    green : ndarray (..., M, 3, 3)
        Loaded surface Green's tensor (m/Pa): surface displacement per unit surface
        traction applied to the substrate under the beads (Cartesian).
    spectral : ndarray (..., M)
        ``mu kappa Im G_nn`` (dimensionless), ``G_nn`` the normal-normal component,
        ``kappa = |k|`` (``omega / c_t`` at ``k = 0``): the normal displacement a
        transient grating or laser-ultrasonic probe sees, in units of the bare static
        compliance ``1 / (mu |k|)``; positive (the loaded surface absorbs power) and,
        with ``loss``, finite on the bound waves (peaks of width ~ ``loss omega``).
    """

    k: np.ndarray
    omega: np.ndarray
    green: np.ndarray
    spectral: np.ndarray


def surface_response(
    crystal: GranularCrystal, k: ArrayLike, omega: ArrayLike, loss: float = 1e-3
) -> SurfaceResponse:
    """Spectral response of the beads-loaded surface (module docstring).

    Eliminating the beads from ``F`` leaves the loaded surface stiffness
    ``Z + Z_b / A`` with the beads' surface impedance
    ``Z_b = K - W (H - omega^2 M)^-1 W^T``; its inverse is the loaded Green's tensor,
    evaluated at ``omega (1 + i loss)`` (beads and substrate alike), bound waves below the
    sound line and leaky ones above it.

    Parameters
    ----------
    crystal : GranularCrystal
        As :func:`surface_waves`.
    k : array_like (..., 3)
        In-plane wave vectors, rad/m.
    omega : array_like (M,)
        Angular frequencies, rad/s (> 0).
    loss : float
        Relative loss ``eta`` >= 0 (``omega -> omega (1 + i eta)``); 0 is the lossless
        limit, infinite on the bound waves.
    """
    k = crystal.check_wave_vectors(as_kpoints(k))
    w = np.atleast_1d(np.asarray(omega, float)).ravel()
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise GranphonError("omega must be positive finite angular frequencies (rad/s)")
    if not (np.isfinite(loss) and loss >= 0):
        raise GranphonError(f"loss must be a finite number >= 0 (dimensionless), got {loss!r}")
    flat = k.reshape(-1, 3)
    c = substrate_coupling(crystal)
    D = crystal.dynamics.matrix(flat)
    n = crystal.n_branches
    out = np.empty((len(flat), len(w), 3, 3), complex)
    step = max(1, 2**22 // (len(w) * n * n))
    wc = w * (1 + 1j * loss)
    for start in range(0, len(flat), step):
        kk, DD = flat[start : start + step], D[start : start + step]
        Zsub = c.substrate.surface_stiffness(kk[:, None, :], w[None, :], c.normal, loss)
        A = DD[:, None] - (wc**2)[None, :, None, None] * np.eye(n)
        try:
            rhs = np.broadcast_to(c.coupling.T, A.shape[:2] + (n, 3))
            beads = c.coupling @ np.linalg.solve(A, rhs)
            out[start : start + step] = np.linalg.inv(Zsub + (c.stiffness - beads) / c.area)
            if not np.all(np.isfinite(out[start : start + step])):
                raise np.linalg.LinAlgError
        except np.linalg.LinAlgError:
            raise GranphonError(
                "omega falls exactly on a bound wave or a bead resonance, where the lossless "
                "response is infinite: give loss > 0 (e.g. 1e-3) or shift omega"
            ) from None
    normal = c.normal
    g_nn = np.einsum("i,kmij,j->km", normal, out, normal)
    kmag = np.linalg.norm(flat, axis=-1)[:, None]
    kappa = np.where(kmag > 0, kmag, w[None, :] / c.substrate.c_t)
    spectral = c.substrate.shear_modulus * kappa * g_nn.imag
    lead = k.shape[:-1]
    return SurfaceResponse(
        k=k,
        omega=w,
        green=out.reshape(lead + (len(w), 3, 3)),
        spectral=spectral.reshape(lead + (len(w),)),
    )
