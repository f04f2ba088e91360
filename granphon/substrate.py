"""An isotropic elastic half-space behind a wall: its sound speeds, Rayleigh wave and
surface Green's tensor (Lamb's problem), the partner of a monolayer's beads in
:mod:`granphon.surface_waves` (docs/substrates.md).

Conventions: waves ``exp(i (k.x - omega t))`` with ``k`` in the surface plane; the
solid fills the side of the plane opposite to the wall's ``normal`` (which points into
the packing, out of the solid); in the frame ``e1 = k / |k|``, ``e3 = normal``,
``e2 = e3 x e1`` the surface displacement ``U`` answers a surface traction ``T`` (force
per area on the solid, Pa) by ``U = G(k, omega) T``.  Potentials
``phi = A exp(alpha z)``, ``psi = B exp(beta z)`` (z < 0 in the solid) with::

    alpha = sqrt(k^2 - omega^2 / c_l^2),   beta = sqrt(k^2 - omega^2 / c_t^2),

decaying (``Re >= 0``) and, above a sound line, outgoing (``omega -> omega + i0``:
``alpha = -i sqrt(omega^2/c_l^2 - k^2)``), give the surface stiffness ``Z = G^-1``
(Pa/m) in that frame::

    Z_11 = mu alpha r,   Z_33 = mu beta r,   Z_13 = -Z_31 = i mu k (2 - r),
    Z_22 = mu beta,      r = k_t^2 / (k^2 - alpha beta) = (k^2 + alpha beta) /
                             (k^2 (1 + g) - g k_t^2)

(``k_t = omega / c_t``, ``g = c_t^2 / c_l^2``; the second form of ``r`` is the one used
near ``omega = 0``).  ``det`` of the sagittal block is
``mu^2 k_t^4 R / (k^2 - alpha beta)^2`` with Rayleigh's function
``R = (2 k^2 - k_t^2)^2 - 4 k^2 alpha beta``: the poles of ``G`` are the Rayleigh wave.
At ``omega -> 0`` this is the Boussinesq-Cerruti compliance in Fourier space,
``G_33 = G_11 = (1 - nu) / (mu k)``, ``G_22 = 1 / (mu k)``,
``G_13 = -i (1 - 2 nu) / (2 mu k)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError, check_positive

if TYPE_CHECKING:
    from .contacts import ContactLaw
    from .walls import Wall

__all__ = [
    "ElasticHalfSpace",
    "rayleigh_ratio",
    "surface_frame",
    "check_substrate_wall",
    "substrate_partner",
]


def rayleigh_ratio(poisson: float) -> float:
    """``c_R / c_t`` of an isotropic solid of Poisson's ratio ``nu`` in (-1, 0.5): the
    root in (0, 1) of Rayleigh's cubic ``x^3 - 8 x^2 + (24 - 16 g) x - 16 (1 - g) = 0``
    in ``x = c_R^2 / c_t^2`` (``g = c_t^2 / c_l^2 = (1 - 2 nu) / (2 (1 - nu))``), which
    is negative at 0 and 1 at 1 and has a single root there; 0.919402 for nu = 0.25."""
    from scipy.optimize import brentq

    g = (1 - 2 * poisson) / (2 * (1 - poisson))

    def cubic(x):
        return x**3 - 8 * x**2 + (24 - 16 * g) * x - 16 * (1 - g)

    return float(np.sqrt(brentq(cubic, 0.0, 1.0, xtol=1e-15, rtol=1e-15)))


@dataclass(frozen=True)
class ElasticHalfSpace:
    """An isotropic, homogeneous elastic half-space (the substrate behind a
    :class:`~granphon.Wall`).

    Parameters
    ----------
    young : float
        Young's modulus ``E`` in Pa (> 0).
    poisson : float
        Poisson's ratio ``nu`` in (-1, 0.5).
    density : float
        Mass density ``rho`` in kg/m^3 (> 0).
    """

    young: float
    poisson: float
    density: float

    def __post_init__(self) -> None:
        from .contacts import _poisson

        object.__setattr__(self, "young", check_positive("substrate young (Pa)", self.young))
        object.__setattr__(self, "poisson", _poisson(self.poisson))
        density = check_positive("substrate density (kg/m^3)", self.density)
        object.__setattr__(self, "density", density)

    @property
    def shear_modulus(self) -> float:
        """``mu = E / (2 (1 + nu))`` in Pa."""
        return self.young / (2 * (1 + self.poisson))

    @property
    def c_t(self) -> float:
        """Transverse (shear) sound speed ``sqrt(mu / rho)``, m/s."""
        return float(np.sqrt(self.shear_modulus / self.density))

    @property
    def c_l(self) -> float:
        """Longitudinal sound speed ``c_t sqrt(2 (1 - nu) / (1 - 2 nu))``, m/s."""
        nu = self.poisson
        return self.c_t * float(np.sqrt(2 * (1 - nu) / (1 - 2 * nu)))

    @property
    def c_R(self) -> float:
        """Rayleigh wave speed (m/s), from Rayleigh's equation (:func:`rayleigh_ratio`)."""
        return self.c_t * rayleigh_ratio(self.poisson)

    def _decay(self, k2: np.ndarray, w2: np.ndarray, c: float) -> np.ndarray:
        """``sqrt(k^2 - omega^2 / c^2)`` on the decaying, outgoing branch (Re >= 0,
        Im <= 0 for omega > 0): ``-i sqrt(omega^2/c^2 - k^2)`` with the argument's
        imaginary part taken >= +0."""
        s = w2 / c**2 - k2
        s = s.real + 1j * np.abs(s.imag)
        return -1j * np.sqrt(s)

    def surface_stiffness_local(
        self, k: ArrayLike, omega: ArrayLike, loss: float = 0.0
    ) -> np.ndarray:
        """Surface stiffness ``Z = G^-1`` (Pa/m) in the frame ``(e1 = k/|k|, e2, e3 =
        normal)`` (module docstring), for wavenumbers ``|k|`` (rad/m, >= 0) and angular
        frequencies ``omega`` (rad/s, >= 0) broadcast together -> (..., 3, 3) complex.
        ``loss`` (dimensionless, >= 0) evaluates at ``omega (1 + i loss)``."""
        kk, w = np.broadcast_arrays(np.asarray(k, float), np.asarray(omega, float))
        w = w * (1 + 1j * loss)
        k2, w2 = kk**2, w**2
        mu, g = self.shear_modulus, (self.c_t / self.c_l) ** 2
        alpha, beta = self._decay(k2, w2, self.c_l), self._decay(k2, w2, self.c_t)
        kt2 = w2 / self.c_t**2
        ab = alpha * beta
        near_static = np.abs(kt2) < 0.5 * k2
        with np.errstate(divide="ignore", invalid="ignore"):
            direct = kt2 / (k2 - ab)
            stable = (k2 + ab) / (k2 * (1 + g) - g * kt2)
        r = np.where(near_static, stable, direct)
        Z = np.zeros(kk.shape + (3, 3), complex)
        Z[..., 0, 0] = mu * alpha * r
        Z[..., 2, 2] = mu * beta * r
        Z[..., 0, 2] = 1j * mu * kk * (2 - r)
        Z[..., 2, 0] = -Z[..., 0, 2]
        Z[..., 1, 1] = mu * beta
        return Z

    def surface_stiffness(
        self, k: ArrayLike, omega: ArrayLike, normal: ArrayLike = (0, 0, 1), loss: float = 0.0
    ) -> np.ndarray:
        """Surface stiffness ``Z(k, omega) = G^-1`` in Cartesian axes (Pa/m): traction
        per surface displacement; ``k`` (..., 3) rad/m in the plane normal to
        ``normal``, ``omega`` (...) rad/s broadcast with ``k[..., 0]`` -> (..., 3, 3)
        complex, Hermitian for ``omega < c_t |k|`` and ``loss = 0``."""
        k = np.asarray(k, float)
        frame = surface_frame(k, normal)
        local = self.surface_stiffness_local(np.linalg.norm(k, axis=-1), omega, loss)
        return frame @ local @ np.swapaxes(frame, -1, -2)

    def surface_green(
        self, k: ArrayLike, omega: ArrayLike, normal: ArrayLike = (0, 0, 1), loss: float = 0.0
    ) -> np.ndarray:
        """Surface Green's tensor ``G(k, omega)`` (m/Pa: displacement per unit surface
        traction), ``exp(i (k.x - omega t))``, Cartesian; shapes as
        :meth:`surface_stiffness`.  Above the sound lines the outgoing branch
        (``omega + i0``); ``loss > 0`` evaluates at ``omega (1 + i loss)``, which keeps
        ``G`` finite on the Rayleigh pole ``omega = c_R |k|``.  At ``k = 0`` it is the
        plane-wave radiation compliance ``i / (rho c omega)`` (c_l normal, c_t
        in-plane)."""
        return np.linalg.inv(self.surface_stiffness(k, omega, normal, loss))

    def depth_norm_local(self, k: ArrayLike, omega: ArrayLike, U: ArrayLike) -> np.ndarray:
        """``rho * integral over depth of |u(z)|^2`` (kg/m^2 times the unit of ``U``
        squared) of the field under a surface displacement ``U`` (..., 3) in the local
        frame, for bound waves ``0 < omega < c_t |k|``: ``omega^2 / 2`` times it is the
        substrate's kinetic energy per area.  It equals ``-U^H dZ/d(omega^2) U``
        (Foster's theorem; tests/test_substrate.py checks it)."""
        kk, w = np.asarray(k, float), np.asarray(omega, float)
        U = np.asarray(U, complex)
        alpha = np.sqrt(kk**2 - w**2 / self.c_l**2)
        beta = np.sqrt(kk**2 - w**2 / self.c_t**2)
        # (U_1, U_3) = P (A, B), P = [[i k, -beta], [alpha, i k]]
        det = (alpha * beta - kk**2) + 0j
        A = (1j * kk * U[..., 0] + beta * U[..., 2]) / det
        B = (-alpha * U[..., 0] + 1j * kk * U[..., 2]) / det
        total = np.abs(U[..., 1]) ** 2 / (2 * beta)
        for c1, c2 in ((1j * kk * A, -beta * B), (alpha * A, 1j * kk * B)):
            total = total + (
                np.abs(c1) ** 2 / (2 * alpha)
                + np.abs(c2) ** 2 / (2 * beta)
                + 2 * np.real(c1 * np.conj(c2)) / (alpha + beta)
            )
        return self.density * total


def surface_frame(k: ArrayLike, normal: ArrayLike) -> np.ndarray:
    """Columns ``(e1, e2, e3)``: ``e1 = k/|k|`` (any in-plane axis at ``k = 0``),
    ``e3 = normal`` (unit), ``e2 = e3 x e1``; ``k`` (..., 3) -> (..., 3, 3)."""
    k = np.asarray(k, float)
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    seed = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    default = np.cross(n, np.cross(seed, n))
    default /= np.linalg.norm(default)
    kin = k - (k @ n)[..., None] * n
    norm = np.linalg.norm(kin, axis=-1, keepdims=True)
    scale = np.max(norm, initial=0.0)
    small = norm <= 1e-14 * max(scale, 1e-300)
    e1 = np.where(small, default, kin / np.where(small, 1.0, norm))
    e2 = np.cross(n, e1)
    return np.stack([e1, e2, np.broadcast_to(n, e1.shape)], axis=-1)


def check_substrate_wall(wall: Wall, pbc: ArrayLike, cell: ArrayLike, index: int) -> None:
    """A wall with an elastic substrate must be a plane of a monolayer or slab: the
    packing periodic in two directions, the wall normal to both (else
    :class:`GranphonError`)."""
    pbc = np.asarray(pbc, bool)
    if pbc.sum() != 2:
        raise GranphonError(
            f"wall {index} has an elastic substrate, which needs a monolayer or slab "
            f"(periodic in two directions); this packing is {int(pbc.sum())}D-periodic: use "
            "granphon.build.monolayer or slab, or a rigid wall (substrate=None)"
        )
    a1, a2 = np.asarray(cell, float)[pbc]
    plane = np.cross(a1, a2)
    plane /= np.linalg.norm(plane)
    if abs(abs(float(plane @ wall.normal)) - 1.0) > 1e-9:
        raise GranphonError(
            f"wall {index} has an elastic substrate but its normal {wall.normal} is not normal "
            f"to the packing's periodic plane (normal {plane}): the substrate surface must be "
            "a plane of the monolayer; give the wall normal along a1 x a2"
        )


def substrate_partner(law: ContactLaw, substrate: ElasticHalfSpace | None) -> ContactLaw:
    """The bead-wall law when the wall gives none: ``law`` itself, or for a
    :class:`~granphon.HertzMindlin` without a partner material on an elastic
    ``substrate``, the same law with the substrate's ``young``, ``poisson`` as partner."""
    from dataclasses import replace

    from .contacts import HertzMindlin

    if substrate is None or not isinstance(law, HertzMindlin) or law.partner_young is not None:
        return law
    return replace(law, partner_young=substrate.young, partner_poisson=substrate.poisson)
