"""Contact laws: the stiffnesses of one bead-bead contact.

The force and torque of a contact (paper, eqs. ``eqforce`` and ``eqmoment``) are

    F = K . delta,   K = k_n n n + k_s (1 - n n)
    M = G . theta,   G = g_t n n + g_b (1 - n n)

with ``delta`` the relative displacement of the contact point and ``theta`` the
relative rotation.  A contact law supplies ``k_n, k_s`` (N/m) and ``g_b, g_t``
(N m/rad) for each contact, possibly depending on the radii of the two beads.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import GranphonError, check_nonnegative, check_positive

__all__ = ["ContactLaw", "LinearContact", "HertzMindlin"]


class ContactLaw:
    """Base class: a law that gives the four stiffnesses of each contact."""

    def stiffness(self, r_i, r_j):
        """Stiffnesses of contacts between beads of radii ``r_i``, ``r_j`` (m).

        Returns
        -------
        k_n, k_s : ndarray
            Normal and tangential (sliding) stiffness in N/m, broadcast shape of the radii.
        g_b, g_t : ndarray
            Rolling (bending) and twisting (torsion) stiffness in N m/rad.
        """
        raise NotImplementedError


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
    """

    k_n: float
    k_s: float
    g_b: float = 0.0
    g_t: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "k_n", check_positive("k_n", self.k_n))
        object.__setattr__(self, "k_s", check_nonnegative("k_s", self.k_s))
        object.__setattr__(self, "g_b", check_nonnegative("g_b", self.g_b))
        object.__setattr__(self, "g_t", check_nonnegative("g_t", self.g_t))

    def stiffness(self, r_i, r_j):
        shape = np.broadcast(np.asarray(r_i), np.asarray(r_j)).shape
        return tuple(np.full(shape, v) for v in (self.k_n, self.k_s, self.g_b, self.g_t))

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
        return LinearContact(self.k_n, self.k_s, g_b, g_t)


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
    """

    young: float
    poisson: float
    normal_force: float
    g_b: float = 0.0
    g_t: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "young", check_positive("young (Pa)", self.young))
        try:
            nu = float(self.poisson)
        except (TypeError, ValueError):
            nu = float("nan")
        if not np.isfinite(nu) or not (-1.0 < nu < 0.5):
            raise GranphonError(
                f"poisson must lie in (-1, 0.5) for an elastic solid, got {self.poisson!r}"
            )
        object.__setattr__(self, "poisson", nu)
        object.__setattr__(
            self, "normal_force", check_positive("normal_force (N)", self.normal_force)
        )
        object.__setattr__(self, "g_b", check_nonnegative("g_b", self.g_b))
        object.__setattr__(self, "g_t", check_nonnegative("g_t", self.g_t))

    @property
    def effective_modulus(self) -> float:
        """``E* = E / (2 (1 - nu^2))`` in Pa (two beads of the same material)."""
        return self.young / (2.0 * (1.0 - self.poisson**2))

    @property
    def shear_ratio(self) -> float:
        """``Delta_K = k_s / k_n = 2 (1 - nu) / (2 - nu)``."""
        return 2.0 * (1.0 - self.poisson) / (2.0 - self.poisson)

    @staticmethod
    def effective_radius(r_i, r_j):
        """``R* = r_i r_j / (r_i + r_j)`` in m."""
        r_i, r_j = np.asarray(r_i, float), np.asarray(r_j, float)
        return r_i * r_j / (r_i + r_j)

    def _k_n(self, r_eff):
        return np.cbrt(6.0 * self.normal_force * self.effective_modulus**2 * r_eff)

    def stiffness(self, r_i, r_j):
        k_n = self._k_n(self.effective_radius(r_i, r_j))
        return k_n, self.shear_ratio * k_n, np.full_like(k_n, self.g_b), np.full_like(k_n, self.g_t)

    def linearize(self, diameter: float) -> LinearContact:
        """The :class:`LinearContact` of two equal beads of ``diameter`` (m)."""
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

    def normal_force_at(self, overlap, diameter: float):
        """Hertz normal force ``F(delta) = 4/3 E* sqrt(R*) delta^(3/2)`` (N) for an
        overlap ``delta`` (m, clipped at 0) between equal beads of ``diameter`` (m)."""
        r_eff = diameter / 4.0
        delta = np.clip(np.asarray(overlap, float), 0.0, None)
        return 4.0 / 3.0 * self.effective_modulus * np.sqrt(r_eff) * delta**1.5
