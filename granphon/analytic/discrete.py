"""Closed forms of the discrete model: FCC, wave vector along x (paper, Sec. III).

The paper's FCC orientation (eq. ``eqvecposition``): x normal to the square
(100) layers.  Each bead has 12 contacts: 4 in its own layer (``a (0, +-1, 0)``,
``a (0, 0, +-1)``) and 4 in each neighbouring layer (``a (+-1/sqrt2, +-1/2, +-1/2)``).
With ``k = (k_x, 0, 0)`` and ``kappa = k_x a / (2 sqrt 2)`` the 6x6 dynamical matrix
of this star splits into ``u_x`` (mode L), ``w_x`` (mode R) and two identical 2x2
blocks ``(u_y, w_z)`` and ``(u_z, w_y)`` (modes TR and RT).  Derived from the contact
law of :func:`granphon.contacts.contact_blocks` (``m = m_b``, ``I = m a^2 / 10``)::

    omega_L^2 = 8 (k_n + k_s) sin^2 kappa / m                                 (eqdispnormal)
    omega_R^2 = 20 k_s (1 + cos^2 kappa) / m + 80 (g_b + g_t) sin^2 kappa / (m a^2)
    block [[A, i B], [-i B, C]] (rad/s)^2 with
        A   = 4 (k_n + 3 k_s) sin^2 kappa / m
        C   = [40 k_s - 30 k_s sin^2 kappa + (120 g_b + 40 g_t) sin^2 kappa / a^2] / m
        B^2 = 80 k_s^2 sin^2(2 kappa) / m^2
    omega_TR,RT^2 = (A + C)/2 -+ sqrt(((A - C)/2)^2 + B^2)                     (eqdispcohRTTR)

The expanded forms printed in the paper are algebraically identical to these
(checked symbolically and numerically); the one typo of Sec. III is the constant 42
(correct: 48) in the ``pi rho_b a^3`` form of ``eqcutoffL``.  See
``docs/paper-notes.md`` and ``tests/test_analytic_discrete.py``.

All inputs and outputs in SI units: ``k_x`` in rad/m, lengths in m, masses in kg,
``k_n, k_s`` in N/m, ``g_b, g_t`` in N m/rad, angular frequencies in rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ..contacts import LinearContact
from ..errors import GranphonError, check_positive

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = ["DiscreteFCC", "LongWave"]

SQRT2 = np.sqrt(2.0)

#: The 12 contact normals of the paper's FCC star (eq. ``eqvecposition``), shape (12, 3).
FCC_LAYERS_STAR = np.array(
    [[0, s, 0] for s in (1, -1)]
    + [[0, 0, s] for s in (1, -1)]
    + [[sx / SQRT2, sy / 2, sz / 2] for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)],
    float,
)


class LongWave(NamedTuple):
    """Long-wavelength limits (``kappa << pi/2``) of the four branches along x.

    ``omega_L ~ c_L k_x`` (eq. ``eqdispdiscL``), ``omega_TR ~ c_TR k_x``
    (``eqdispdiscTR``), ``omega_RT ~ omega_RT0 (1 + beta_RT k_x^2)`` (``eqdispdiscRT``,
    ``eqdispdiscRTCOH``), ``omega_R ~ omega_R0 (1 + beta_R k_x^2)`` (``eqdispdiscR``,
    ``eqdispdiscRCOH``).  Speeds in m/s, ``omega_*0`` in rad/s, ``beta_*`` in m^2.
    """

    c_L: float
    c_TR: float
    omega_RT0: float
    beta_RT: float
    omega_R0: float
    beta_R: float


@dataclass(frozen=True)
class DiscreteFCC:
    """The paper's FCC crystal along x: closed-form dispersion of Sec. III.

    Use :meth:`from_density` (``m_b = pi rho_b a^3 / 6``) or :meth:`from_crystal`.

    Parameters
    ----------
    diameter : float
        Bead diameter ``a`` in m (the nearest-neighbour distance).
    mass : float
        Bead mass ``m_b`` in kg (the moment of inertia is ``m_b a^2 / 10``).
    k_n, k_s : float
        Normal and sliding stiffness in N/m.
    g_b, g_t : float
        Rolling and twisting stiffness in N m/rad (0 in the frictional case).
    """

    diameter: float
    mass: float
    k_n: float
    k_s: float
    g_b: float = 0.0
    g_t: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "diameter", check_positive("diameter (m)", self.diameter))
        object.__setattr__(self, "mass", check_positive("mass (kg)", self.mass))
        law = LinearContact(self.k_n, self.k_s, self.g_b, self.g_t)  # validates stiffnesses
        for name in ("k_n", "k_s", "g_b", "g_t"):
            object.__setattr__(self, name, getattr(law, name))

    # --- construction ----------------------------------------------------------------
    @classmethod
    def from_density(
        cls,
        diameter: float,
        density: float,
        k_n: float,
        k_s: float,
        g_b: float = 0.0,
        g_t: float = 0.0,
    ) -> DiscreteFCC:
        """Parameters from the bead density ``rho_b`` (kg/m^3): ``m_b = pi rho_b a^3 / 6``."""
        a = check_positive("diameter (m)", diameter)
        rho = check_positive("density (kg/m^3)", density)
        return cls(a, np.pi * rho * a**3 / 6.0, k_n, k_s, g_b, g_t)

    @classmethod
    def from_crystal(cls, crystal: GranularCrystal) -> DiscreteFCC:
        """Parameters of a :class:`~granphon.GranularCrystal` that is the paper's FCC.

        Accepted: one bead per cell, 12 contacts of equal stiffness forming the FCC
        star with x along a four-fold axis (``fcc(..., orientation="layers")`` or
        ``"cubic"``, which differ by a rotation about x).  Anything else raises
        :class:`GranphonError`, because the closed forms do not apply.
        """
        c = crystal.contacts
        fix = "build it with granphon.fcc(diameter, density, orientation='layers')"
        if crystal.n_beads != 1 or len(c) != 12:
            raise GranphonError(
                f"the closed forms of Sec. III need a one-bead FCC cell with 12 contacts, got "
                f"{crystal.n_beads} bead(s) and {len(c)} directed contacts: {fix}"
            )
        if np.any(c.force != 0):
            raise GranphonError(
                "the contacts carry a normal force (prestress, GranularCrystal.from_contacts): "
                f"the closed forms of Sec. III have no geometric stiffness; {fix}"
            )
        stiff = np.stack([c.k_n, c.k_s, c.g_b, c.g_t])
        if not np.allclose(stiff, stiff[:, :1], rtol=1e-12, atol=0):
            raise GranphonError(
                f"the contacts have unequal stiffnesses: use one LinearContact; {fix}"
            )
        a = float(crystal.diameter[0])
        mass = float(crystal.mass[0])
        if not np.isclose(crystal.inertia[0], mass * a**2 / 10, rtol=1e-12):
            raise GranphonError("the bead inertia is not m a^2 / 10 (homogeneous sphere): " + fix)
        if not np.allclose(np.linalg.norm(c.vector, axis=1), a, rtol=1e-9):
            raise GranphonError(f"contact distances differ from the bead diameter: {fix}")
        if not _is_fcc_star_along_x(c.normal):
            raise GranphonError(
                "the contact star is not FCC with x along a four-fold axis (the paper's "
                f"orientation, x normal to the square layers): {fix}"
            )
        return cls(a, mass, float(c.k_n[0]), float(c.k_s[0]), float(c.g_b[0]), float(c.g_t[0]))

    # --- dispersion ------------------------------------------------------------------
    def kappa(self, k_x: ArrayLike) -> np.ndarray:
        """Normalised wavenumber ``kappa = k_x a / (2 sqrt 2)`` (dimensionless) of ``k_x``
        (rad/m, any shape); ``kappa = pi/2`` at the X point ``k_x = pi sqrt2 / a``."""
        try:
            k = np.asarray(k_x, dtype=float)
        except (TypeError, ValueError):
            raise GranphonError(f"k_x must be real numbers in rad/m, got {k_x!r}") from None
        if not np.all(np.isfinite(k)):
            raise GranphonError("k_x contains NaN or infinite values: give finite rad/m")
        return k * self.diameter / (2.0 * SQRT2)

    def omega_L(self, k_x: ArrayLike) -> np.ndarray:
        """Longitudinal mode ``(U_x, 0, 0, 0, 0, 0)``, eq. ``eqdispnormal`` (rad/s)."""
        s2 = np.sin(self.kappa(k_x)) ** 2
        return np.sqrt(8.0 * (self.k_n + self.k_s) * s2 / self.mass)

    def omega_R(self, k_x: ArrayLike) -> np.ndarray:
        """Rotational mode ``(0, 0, 0, W_x, 0, 0)`` (rad/s): the unlabelled R-mode
        equations after ``eqdispnormal`` (frictional) and before ``eqdispcohRTTR``."""
        kap = self.kappa(k_x)
        g = 80.0 * (self.g_b + self.g_t) / self.diameter**2
        return np.sqrt(
            (20.0 * self.k_s * (1 + np.cos(kap) ** 2) + g * np.sin(kap) ** 2) / self.mass
        )

    def tr_rt_block(self, k_x: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Entries ``A, B^2, C`` ((rad/s)^2, (rad/s)^4, (rad/s)^2) of the mass-weighted
        2x2 block ``[[A, i B], [-i B, C]]`` of ``(u_y, w_z)`` (module docstring)."""
        s2 = np.sin(self.kappa(k_x)) ** 2
        m, ks = self.mass, self.k_s
        g = (120.0 * self.g_b + 40.0 * self.g_t) / self.diameter**2
        A = 4.0 * (self.k_n + 3.0 * ks) * s2 / m
        C = (40.0 * ks + (g - 30.0 * ks) * s2) / m
        B2 = 320.0 * ks**2 * s2 * (1.0 - s2) / m**2  # 80 k_s^2 sin^2(2 kappa) / m^2
        return A, B2, C

    def _tr_rt_squared(self, k_x):
        A, B2, C = self.tr_rt_block(k_x)
        upper = 0.5 * (A + C) + np.sqrt(0.25 * (A - C) ** 2 + B2)
        det = np.clip(A * C - B2, 0.0, None)
        with np.errstate(invalid="ignore", divide="ignore"):
            lower = np.where(upper > 0, det / np.where(upper > 0, upper, 1.0), 0.0)
        return lower, upper

    def omega_TR(self, k_x: ArrayLike) -> np.ndarray:
        """Transverse-rotational mode (minus sign of ``eqdispcohRTTR``), rad/s: the
        acoustic branch of the ``(u_y, w_z)`` and ``(u_z, w_y)`` blocks (twice degenerate)."""
        return np.sqrt(self._tr_rt_squared(k_x)[0])

    def omega_RT(self, k_x: ArrayLike) -> np.ndarray:
        """Rotational-transverse mode (plus sign of ``eqdispcohRTTR``), rad/s: the
        optical branch of the ``(u_y, w_z)`` and ``(u_z, w_y)`` blocks (twice degenerate)."""
        return np.sqrt(self._tr_rt_squared(k_x)[1])

    def dispersion(self, k_x: ArrayLike) -> dict[str, np.ndarray]:
        """All four branches: ``{"L", "TR", "RT", "R"}`` -> omega (rad/s), shape of ``k_x``."""
        return {
            "L": self.omega_L(k_x),
            "TR": self.omega_TR(k_x),
            "RT": self.omega_RT(k_x),
            "R": self.omega_R(k_x),
        }

    # --- special points ------------------------------------------------------------
    def cutoffs(self) -> dict[str, float]:
        """Cut-off frequencies at ``kappa = pi/2`` (rad/s), eqs. ``eqcutoffL``,
        ``eqcutoffR``, ``eqcutoffRTTR1``, ``eqcutoffRTTR2``.

        At X the TR/RT block is diagonal: ``RTTR1 = sqrt(10 (k_s a^2 + 12 g_b + 4 g_t) /
        (a^2 m))`` (pure rotation ``w_z``) and ``RTTR2 = 2 sqrt((k_n + 3 k_s)/m)`` (pure
        translation ``u_y``).  The paper's rule (level repulsion): the larger one ends
        the RT branch, the smaller one the TR branch.  Keys ``L, R, TR, RT, RTTR1, RTTR2``.
        """
        a, m = self.diameter, self.mass
        rot = np.sqrt(10.0 * (self.k_s * a**2 + 12.0 * self.g_b + 4.0 * self.g_t) / (a**2 * m))
        trans = 2.0 * np.sqrt((self.k_n + 3.0 * self.k_s) / m)
        return {
            "L": float(np.sqrt(8.0 * (self.k_n + self.k_s) / m)),
            "R": float(np.sqrt(20.0 * (self.k_s + 4.0 * (self.g_t + self.g_b) / a**2) / m)),
            "TR": float(min(rot, trans)),
            "RT": float(max(rot, trans)),
            "RTTR1": float(rot),
            "RTTR2": float(trans),
        }

    @property
    def rt_is_translational_at_x(self) -> bool:
        """True when the RT branch ends at X as the pure translation ``u_y`` (eq.
        ``eqcutoffRTTR2`` > ``eqcutoffRTTR1``), as in the frictional case; then the TR
        branch ends as the pure rotation ``w_z``."""
        c = self.cutoffs()
        return c["RTTR2"] > c["RTTR1"]

    def gamma_frequencies(self) -> dict[str, float]:
        """Frequencies of the RT and R branches at ``kappa = 0`` (rad/s), eq.
        ``eqcutoffkzerocoh``: both ``sqrt(40 k_s / m)``, independent of ``g_b, g_t``."""
        w0 = float(np.sqrt(40.0 * self.k_s / self.mass))
        return {"RT": w0, "R": w0}

    def long_wave(self) -> LongWave:
        """Long-wavelength coefficients (SI), eqs. ``eqdispdiscL``-``eqdispdiscR`` and
        ``eqdispdiscLCOH``-``eqdispdiscRCOH``::

            c_L     = a sqrt((k_n + k_s) / m)             (m/s)
            c_TR    = a sqrt((k_n + k_s) / (2 m))         (m/s)
            beta_RT = (3 g_b + g_t) / (16 k_s) - 11 a^2 / 320   (m^2)
            beta_R  = (g_b + g_t) / (8 k_s) - a^2 / 32          (m^2)

        Raises :class:`GranphonError` for ``k_s = 0``, where RT and R start at zero
        frequency and have no expansion of this form.
        """
        if self.k_s == 0:
            raise GranphonError(
                "k_s = 0: the RT and R branches have no k_x^2 expansion about "
                "a finite omega(0); give k_s > 0"
            )
        a, m, ks = self.diameter, self.mass, self.k_s
        w0 = np.sqrt(40.0 * ks / m)
        return LongWave(
            c_L=float(a * np.sqrt((self.k_n + ks) / m)),
            c_TR=float(a * np.sqrt((self.k_n + ks) / (2.0 * m))),
            omega_RT0=float(w0),
            beta_RT=float((3.0 * self.g_b + self.g_t) / (16.0 * ks) - 11.0 * a**2 / 320.0),
            omega_R0=float(w0),
            beta_R=float((self.g_b + self.g_t) / (8.0 * ks) - a**2 / 32.0),
        )

    def long_wave_dispersion(self, k_x: ArrayLike) -> dict[str, np.ndarray]:
        """The long-wavelength approximations of :meth:`long_wave` evaluated at ``k_x``
        (rad/m): ``{"L", "TR", "RT", "R"}`` -> omega (rad/s)."""
        k = self.kappa(k_x) * 2.0 * SQRT2 / self.diameter
        lw = self.long_wave()
        return {
            "L": lw.c_L * np.abs(k),
            "TR": lw.c_TR * np.abs(k),
            "RT": lw.omega_RT0 * (1 + lw.beta_RT * k**2),
            "R": lw.omega_R0 * (1 + lw.beta_R * k**2),
        }


def _is_fcc_star_along_x(normals: np.ndarray, tol: float = 1e-6) -> bool:
    """True if the 12 unit normals are :data:`FCC_LAYERS_STAR` rotated about x."""
    n = np.asarray(normals, float)
    in_plane = np.flatnonzero(np.abs(n[:, 0]) < tol)
    if len(in_plane) != 4:
        return False
    phi = np.arctan2(n[in_plane[0], 2], n[in_plane[0], 1])
    c, s = np.cos(phi), np.sin(phi)
    rot = np.array([[1, 0, 0], [0, c, s], [0, -s, c]])  # rotation by -phi about x
    turned = n @ rot.T
    dist = np.linalg.norm(turned[:, None, :] - FCC_LAYERS_STAR[None, :, :], axis=-1)
    return bool(np.all(dist.min(axis=1) < tol) and np.all(dist.min(axis=0) < tol))
