"""Contact laws and contact kinematics: the stiffness of one bead-bead contact.

The force and torque of a contact (paper, eqs. ``eqforce`` and ``eqmoment``) are

    F = K . delta,   K = k_n n n + k_s (1 - n n)
    M = G . theta,   G = g_t n n + g_b (1 - n n)

with ``delta`` the relative displacement of the contact point and ``theta`` the
relative rotation.  A contact law (:class:`LinearContact`, :class:`HertzMindlin`)
supplies ``k_n, k_s`` (N/m) and ``g_b, g_t`` (N m/rad) for each contact, possibly
depending on the radii of the two beads; :func:`~granphon.kinematics.contact_matrices`
writes ``K`` and ``G`` and :func:`~granphon.kinematics.contact_blocks` the 6x6 stiffness
blocks every other module reads (homed in :mod:`granphon.kinematics`, re-exported here).

Contact kinematics (general form of the paper's eqs. ``eqforce``, ``eqmoment``,
``eqmotrot``): degrees of freedom of a bead are ``q = (u_x, u_y, u_z, w_x, w_y, w_z)``
(displacement in m, rotation in rad).  For a contact from bead ``i`` (radius ``r_i``)
to bead ``j`` (radius ``r_j``) with unit normal ``n`` (from ``i`` to ``j``), the
contact point lies at ``r_i n`` from bead ``i`` and

* relative displacement ``delta = u_j - u_i + n x (r_i w_i + r_j w_j)``,
* relative rotation ``theta = w_j - w_i``,
* force on ``i``: ``F = K delta``; torque on ``i``: ``G theta + r_i n x F``.

(``r_i``, ``r_j``: the lever arms, radii for beads that just touch; with overlap,
:func:`granphon.contact_list.lever_arms`; the prestress: :mod:`granphon.prestress`.)
For equal beads (``r_i = r_j = a/2``, branch vector ``D = a n``) this is exactly the
paper's law with ``delta = u_j - u_i + 1/2 D x (w_i + w_j)``.  The law derives from
the contact energy ``1/2 delta.K.delta + 1/2 theta.G.theta``, so the 12x12 contact
stiffness is ``B^T K B + A^T G A`` with ``delta = B q``, ``theta = A q``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError, check_nonnegative, check_positive
from .kinematics import contact_blocks, contact_kinematics, contact_matrices, cross_matrix
from .restitution import check_restitution, restitution_eta_n

__all__ = [
    "ContactLaw",
    "LinearContact",
    "HertzMindlin",
    "contact_blocks",
    "contact_kinematics",
    "contact_matrices",
    "cross_matrix",
]


class ContactLaw:
    """Base class: a law that gives the four stiffnesses of each contact."""

    def stiffness(self, r_i: ArrayLike, r_j: ArrayLike) -> tuple[np.ndarray, ...]:
        """Stiffnesses of contacts between beads of radii ``r_i``, ``r_j`` (m).

        Returns
        -------
        k_n, k_s : ndarray
            Normal and tangential (sliding) stiffness in N/m, broadcast shape of the radii.
        g_b, g_t : ndarray
            Rolling (bending) and twisting (torsion) stiffness in N m/rad.
        """
        raise NotImplementedError

    def wall_stiffness(self, r_i: ArrayLike) -> tuple[np.ndarray, ...]:
        """Stiffnesses of contacts between beads of radii ``r_i`` (m) and a flat wall
        (:mod:`granphon.walls`), same return as :meth:`stiffness`.  Default: the law's
        stiffness with a partner of the same radius (right for laws that do not depend
        on the radii, such as :class:`LinearContact`)."""
        return self.stiffness(r_i, r_i)

    def dashpots(
        self, r_i: ArrayLike, r_j: ArrayLike, m_i: ArrayLike, m_j: ArrayLike
    ) -> tuple[np.ndarray, ...]:
        """Viscous dashpots in parallel with the springs (:mod:`granphon.damping`) of
        contacts between beads of radii ``r_i``, ``r_j`` (m), masses ``m_i``, ``m_j`` (kg;
        ``inf`` for a wall): ``eta_n, eta_s`` (N s/m), ``eta_b, eta_t`` (N m s/rad), of the
        broadcast shape of the arguments.  Default: all zero (lossless)."""
        shape = np.broadcast(*(np.asarray(v) for v in (r_i, r_j, m_i, m_j))).shape
        return tuple(np.zeros(shape) for _ in range(4))

    def wall_dashpots(self, r_i: ArrayLike, m_i: ArrayLike) -> tuple[np.ndarray, ...]:
        """Dashpots of beads of radii ``r_i`` (m) and masses ``m_i`` (kg) on a rigid flat
        wall (infinite mass), same return as :meth:`dashpots`."""
        return self.dashpots(r_i, r_i, m_i, np.inf)


@dataclass(frozen=True)
class LinearContact(ContactLaw):
    """Linear contact with constant stiffnesses (paper, eqs. ``eqforce``, ``eqmoment``).

    Parameters
    ----------
    k_n, k_s : float
        Normal and sliding stiffness in N/m (``k_n > 0``, ``k_s >= 0``).
    g_b, g_t : float
        Rolling and twisting stiffness in N m/rad (``>= 0``; zero is the paper's
        "frictional" case).
    eta_n, eta_s : float
        Normal and sliding viscous dashpots in N s/m (``>= 0``), in parallel with
        ``k_n`` and ``k_s``: the force ``eta . d delta/dt`` of the contact-point
        relative velocity (:mod:`granphon.damping`).
    eta_b, eta_t : float
        Rolling and twisting dashpots in N m s/rad (``>= 0``), on the relative angular
        velocity.  All zero (default): lossless.
    """

    k_n: float
    k_s: float
    g_b: float = 0.0
    g_t: float = 0.0
    eta_n: float = 0.0
    eta_s: float = 0.0
    eta_b: float = 0.0
    eta_t: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "k_n", check_positive("k_n", self.k_n))
        object.__setattr__(self, "k_s", check_nonnegative("k_s", self.k_s))
        object.__setattr__(self, "g_b", check_nonnegative("g_b", self.g_b))
        object.__setattr__(self, "g_t", check_nonnegative("g_t", self.g_t))
        units = dict(eta_n="N s/m", eta_s="N s/m", eta_b="N m s/rad", eta_t="N m s/rad")
        for name, unit in units.items():
            value = check_nonnegative(f"{name} ({unit})", getattr(self, name))
            object.__setattr__(self, name, value)

    def stiffness(self, r_i: ArrayLike, r_j: ArrayLike) -> tuple[np.ndarray, ...]:
        shape = np.broadcast(np.asarray(r_i), np.asarray(r_j)).shape
        return tuple(np.full(shape, v) for v in (self.k_n, self.k_s, self.g_b, self.g_t))

    def dashpots(
        self, r_i: ArrayLike, r_j: ArrayLike, m_i: ArrayLike, m_j: ArrayLike
    ) -> tuple[np.ndarray, ...]:
        """The constant dashpots ``eta_n, eta_s`` (N s/m), ``eta_b, eta_t`` (N m s/rad),
        broadcast to the shape of the arguments (radii in m, masses in kg)."""
        shape = np.broadcast(*(np.asarray(v) for v in (r_i, r_j, m_i, m_j))).shape
        return tuple(np.full(shape, v) for v in (self.eta_n, self.eta_s, self.eta_b, self.eta_t))

    @property
    def damped(self) -> bool:
        """True when any dashpot is non-zero."""
        return any(v > 0 for v in (self.eta_n, self.eta_s, self.eta_b, self.eta_t))

    @property
    def shear_ratio(self) -> float:
        """``Delta_K = k_s / k_n`` (dimensionless)."""
        return self.k_s / self.k_n

    @property
    def frictional(self) -> bool:
        """True when there is no rolling or twisting resistance (``g_b = g_t = 0``)."""
        return self.g_b == 0.0 and self.g_t == 0.0

    def with_rotational(self, g_b: float, g_t: float) -> LinearContact:
        """A copy with rolling/twisting stiffnesses ``g_b, g_t`` in N m/rad."""
        return replace(self, g_b=g_b, g_t=g_t)


def _poisson(value: float) -> float:
    try:
        nu = float(value)
    except (TypeError, ValueError):
        nu = float("nan")
    if not np.isfinite(nu) or not (-1.0 < nu < 0.5):
        raise GranphonError(f"poisson must lie in (-1, 0.5) for an elastic solid, got {value!r}")
    return nu


@dataclass(frozen=True)
class HertzMindlin(ContactLaw):
    """Hertz-Mindlin contact linearised around a static normal force.

    For two beads of the same material (Young's modulus ``E``, Poisson's ratio
    ``nu``) with effective radius ``R* = r_i r_j / (r_i + r_j)`` pressed by a static
    force ``F0``, the effective modulus is ``E* = E / (2 (1 - nu^2))`` and

    * ``k_n = (6 F0 E*^2 R*)^(1/3)``, which for equal beads of diameter ``a`` is the
      paper's ``K_N = (3 a F0 / 8)^(1/3) E^(2/3) (1 - nu^2)^(-2/3)`` (Sec. IV);
    * ``k_s = 2 (1 - nu) / (2 - nu) k_n`` (Mindlin, no slip);
    * static overlap ``delta_0 = (3 F0 / (4 E* sqrt(R*)))^(2/3)``, the paper's
      ``delta_0 = 2 [3 (1 - nu^2) F0 / (4 E sqrt(a/2))]^(2/3)``.

    Parameters
    ----------
    young : float
        Young's modulus ``E`` in Pa.
    poisson : float
        Poisson's ratio ``nu`` in (-1, 0.5).
    normal_force : float
        Static normal contact force ``F0`` in N.
    g_b, g_t : float
        Rolling and twisting stiffness in N m/rad (not given by Hertz-Mindlin).
    partner_young, partner_poisson : float, optional
        The other body's material when it differs (a bead of another material, or a
        substrate under a wall): then ``1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2``
        and, for Mindlin's no-slip shear stiffness ``k_s = 8 G* a`` (``k_n = 2 E* a``,
        ``a`` the contact radius), ``1/G* = (2 - nu_1)/G_1 + (2 - nu_2)/G_2`` with
        ``G = E / (2 (1 + nu))``; so ``k_s / k_n = 4 G* / E*``, which is
        ``2 (1 - nu)/(2 - nu)`` for one material.  For a wall
        (:mod:`granphon.walls`) the partner is a flat, ``R* = r_i``
        (:meth:`wall_stiffness`).
    restitution : float, optional
        Coefficient of restitution ``e`` in (0, 1] of LAMMPS's ``damping
        coeff_restitution`` for the Hertz model: normal dashpot ``eta_n = sqrt(5) zeta
        sqrt(2/3 m* k_n)`` (N s/m) with ``zeta = -ln e / sqrt(pi^2 + ln^2 e)`` and
        ``m* = m_i m_j / (m_i + m_j)`` (``m_i`` on a wall); see
        :mod:`granphon.restitution`.  ``None`` (default) or 1: lossless.
    tangential_damping : float
        LAMMPS's ``tangential ... x_gamma_t``: the sliding dashpot is
        ``eta_s = tangential_damping * eta_n`` (dimensionless, ``>= 0``; default 1).
    """

    young: float
    poisson: float
    normal_force: float
    g_b: float = 0.0
    g_t: float = 0.0
    partner_young: float | None = None
    partner_poisson: float | None = None
    restitution: float | None = None
    tangential_damping: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "young", check_positive("young (Pa)", self.young))
        object.__setattr__(self, "poisson", _poisson(self.poisson))
        object.__setattr__(
            self, "normal_force", check_positive("normal_force (N)", self.normal_force)
        )
        object.__setattr__(self, "g_b", check_nonnegative("g_b", self.g_b))
        object.__setattr__(self, "g_t", check_nonnegative("g_t", self.g_t))
        if (self.partner_young is None) != (self.partner_poisson is None):
            raise GranphonError(
                "give both partner_young (Pa) and partner_poisson for a contact of two "
                "materials, or neither for one material"
            )
        if self.partner_young is not None:
            young = check_positive("partner_young (Pa)", self.partner_young)
            object.__setattr__(self, "partner_young", young)
            object.__setattr__(self, "partner_poisson", _poisson(self.partner_poisson))
        if self.restitution is not None:
            object.__setattr__(self, "restitution", check_restitution(self.restitution))
        x_gamma_t = check_nonnegative("tangential_damping", self.tangential_damping)
        object.__setattr__(self, "tangential_damping", x_gamma_t)

    def _materials(self) -> tuple[tuple[float, float], tuple[float, float]]:
        one = (self.young, self.poisson)
        two = one if self.partner_young is None else (self.partner_young, self.partner_poisson)
        return one, two

    @property
    def effective_modulus(self) -> float:
        """``E*`` in Pa: ``1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2``, which is
        ``E / (2 (1 - nu^2))`` for two bodies of the same material."""
        return 1.0 / sum((1.0 - nu**2) / E for E, nu in self._materials())

    @property
    def effective_shear_modulus(self) -> float:
        """``G*`` in Pa: ``1/G* = (2 - nu_1)/G_1 + (2 - nu_2)/G_2``, ``G = E/(2(1+nu))``."""
        return 1.0 / sum((2.0 - nu) * 2.0 * (1.0 + nu) / E for E, nu in self._materials())

    @property
    def shear_ratio(self) -> float:
        """``Delta_K = k_s / k_n = 4 G* / E*``; ``2 (1 - nu) / (2 - nu)`` for one material."""
        return 4.0 * self.effective_shear_modulus / self.effective_modulus

    def wall_stiffness(self, r_i: ArrayLike) -> tuple[np.ndarray, ...]:
        """Stiffnesses of beads of radii ``r_i`` (m) on a flat (``R* = r_i``) pressed by
        the static force ``normal_force``; the flat's material is the partner's."""
        k_n = self._k_n(np.asarray(r_i, float))
        return k_n, self.shear_ratio * k_n, np.full_like(k_n, self.g_b), np.full_like(k_n, self.g_t)

    @staticmethod
    def effective_radius(r_i: ArrayLike, r_j: ArrayLike) -> np.ndarray:
        """``R* = r_i r_j / (r_i + r_j)`` in m."""
        r_i, r_j = np.asarray(r_i, float), np.asarray(r_j, float)
        return r_i * r_j / (r_i + r_j)

    def _k_n(self, r_eff):
        return np.cbrt(6.0 * self.normal_force * self.effective_modulus**2 * r_eff)

    def stiffness(self, r_i: ArrayLike, r_j: ArrayLike) -> tuple[np.ndarray, ...]:
        for name, r in (("r_i", r_i), ("r_j", r_j)):
            r = _finite_array(r)
            if r is None or np.any(r <= 0):
                raise GranphonError(f"bead radii {name} must be positive finite numbers (m)")
        k_n = self._k_n(self.effective_radius(r_i, r_j))
        return k_n, self.shear_ratio * k_n, np.full_like(k_n, self.g_b), np.full_like(k_n, self.g_t)

    def dashpots(
        self, r_i: ArrayLike, r_j: ArrayLike, m_i: ArrayLike, m_j: ArrayLike
    ) -> tuple[np.ndarray, ...]:
        """LAMMPS's ``coeff_restitution`` dashpots of the linearised contacts (class
        docstring): ``eta_n, eta_s`` in N s/m, no rolling or twisting dashpot."""
        k_n = self.stiffness(r_i, r_j)[0]
        return self._dashpots(k_n, m_i, m_j)

    def wall_dashpots(self, r_i: ArrayLike, m_i: ArrayLike) -> tuple[np.ndarray, ...]:
        """The dashpots of beads on a rigid flat (``R* = r_i``, ``m* = m_i``)."""
        return self._dashpots(self.wall_stiffness(r_i)[0], m_i, np.inf)

    def _dashpots(self, k_n, m_i, m_j):
        shape = np.broadcast(*(np.asarray(v) for v in (k_n, m_i, m_j))).shape
        zero = np.zeros(shape)
        if self.restitution is None:
            return zero, zero, zero, zero
        eta_n = np.broadcast_to(restitution_eta_n(self.restitution, k_n, m_i, m_j), shape)
        return eta_n.copy(), self.tangential_damping * eta_n, zero, zero

    def linearize(self, diameter: float) -> LinearContact:
        """The (lossless) :class:`LinearContact` of two equal beads of ``diameter`` (m)."""
        r = check_positive("diameter", diameter) / 2
        k_n, k_s, g_b, g_t = (float(v) for v in self.stiffness(r, r))
        return LinearContact(k_n, k_s, g_b, g_t)

    def overlap(self, diameter: float, other_diameter: float | None = None) -> float:
        """Static overlap ``delta_0`` (m) of two beads of the given diameters (m)."""
        d1 = check_positive("diameter", diameter)
        d2 = d1 if other_diameter is None else check_positive("diameter", other_diameter)
        r_eff = float(self.effective_radius(d1 / 2, d2 / 2))
        return (3.0 * self.normal_force / (4.0 * self.effective_modulus * np.sqrt(r_eff))) ** (
            2.0 / 3.0
        )

    def normal_force_at(self, overlap: ArrayLike, diameter: ArrayLike) -> np.ndarray:
        """Hertz normal force ``F(delta) = 4/3 E* sqrt(R*) delta^(3/2)`` (N) for an
        overlap ``delta`` (m, clipped at 0: beads apart carry no force) between equal beads
        of ``diameter`` (m, > 0)."""
        d, delta = (_finite_array(v) for v in (diameter, overlap))
        if d is None or np.any(d <= 0):
            raise GranphonError(f"diameter must be positive finite numbers (m), got {diameter!r}")
        if delta is None:
            raise GranphonError(
                f"overlap must be finite numbers in m (negative: beads apart, no force), got "
                f"{overlap!r}"
            )
        r_eff = d / 4.0
        delta = np.clip(delta, 0.0, None)
        return 4.0 / 3.0 * self.effective_modulus * np.sqrt(r_eff) * delta**1.5


def _finite_array(values: ArrayLike) -> np.ndarray | None:
    """``values`` as a float array, or None unless they are all finite real numbers."""
    try:
        arr = np.asarray(values, float)
    except (TypeError, ValueError):
        return None
    return arr if np.all(np.isfinite(arr)) else None
