"""granphon's linear contact law as LAMMPS ``pair_style granular`` coefficients.

The mapping (derived from LAMMPS's ``granular_model.cpp`` and its hooke /
linear_history / sds sub-models; paper, eqs. ``eqforce``, ``eqmoment``)::

    granphon                         LAMMPS pair_coeff (pair_style granular)
    k_n (N/m)                        hooke  k_n  eta_n=0
    k_s (N/m)                        tangential linear_history  k_t=k_s  x_gamma_t=0  mu
    g_b (N m/rad)                    rolling sds  k_roll = g_b / R_eff^2  gamma_r=0  mu
    g_t (N m/rad)                    twisting sds  k_twist = g_t  gamma_tw=0  mu
    (no dissipation)                 damping velocity   (with eta_n = 0)

and for damped contacts (:mod:`granphon.damping`; ``damping velocity`` makes LAMMPS's
normal damping prefactor the ``hooke`` coefficient itself, in N s/m, and the tangential
one ``x_gamma_t`` times it, gran_sub_mod_damping.cpp, gran_sub_mod_tangential.cpp)::

    eta_n (N s/m)                    hooke  k_n  eta_n        damping velocity
    eta_s (N s/m)                    linear_history  x_gamma_t = eta_s / eta_n
    eta_b (N m s/rad)                rolling sds  gamma_r = eta_b / R_eff^2
    eta_t (N m s/rad)                twisting sds  gamma_tw = eta_t

The dashpots are the linearised ones of the crystal's law, also for a
:class:`~granphon.HertzMindlin` with ``restitution`` (LAMMPS's ``coeff_restitution``
evaluated at the static overlap): the script runs the linearised model, as without loss.

with ``R_eff = r_i r_j / (r_i + r_j)`` and ``mu`` = :data:`NO_SLIP_FRICTION`.

A rigid wall (:mod:`granphon.walls`) maps onto ``fix wall/gran granular`` with the same
sub-models: LAMMPS's flat wall has ``radj = 0``, hence ``R_eff = r_i``, the contact
point at ``r_i`` from the centre and the slip ``v_t - r_i w_i x n`` (granular_model.cpp,
fix_wall_gran.cpp), exactly granphon's bead-wall kinematics, so ``k_roll = g_b / r_i^2``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ...crystal import GranularCrystal
from ...errors import GranphonError

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "NO_SLIP_FRICTION",
    "GranularCoefficients",
    "granular_coefficients",
    "wall_coefficients",
    "lammps_number",
]

#: Friction coefficient written for sliding, rolling and twisting: the Coulomb
#: limits ``mu F_n`` are then many orders of magnitude above any elastic force of a
#: small-amplitude wave, i.e. the contacts never slide (granphon's law).
NO_SLIP_FRICTION = 1e8


def lammps_number(x: float) -> str:
    """A float written so that LAMMPS reads back the same double."""
    return repr(float(x))


@dataclass(frozen=True)
class GranularCoefficients:
    """``pair_coeff`` of one pair of LAMMPS atom types (granphon's linear law).

    Attributes
    ----------
    type_i, type_j : int
        LAMMPS atom types (1-based), one type per distinct bead diameter.
    diameter_i, diameter_j : float
        Bead diameters of the two types, m.
    k_n : float
        ``hooke`` normal stiffness = granphon ``k_n`` (N/m): LAMMPS's normal force is
        ``k_n delta`` with ``delta`` the overlap.
    k_t : float
        ``linear_history`` tangential stiffness = granphon ``k_s`` (N/m): LAMMPS
        accumulates the contact-point slip ``int v_t - (r_i w_i + r_j w_j) x n dt``,
        which for small motions is granphon's tangential ``delta``.
    k_roll : float
        ``sds`` rolling stiffness = ``g_b / R_eff^2`` (N/m): LAMMPS's rolling
        displacement is ``R_eff (theta_i - theta_j) x n`` and its torque
        ``R_eff n x F_r``, so the torque is ``k_roll R_eff^2`` per radian.
    k_twist : float
        ``sds`` twisting stiffness = granphon ``g_t`` (N m/rad): the twisting torque
        is ``k_twist n.(theta_i - theta_j)``.
    friction : float
        Coulomb coefficient used for sliding, rolling and twisting (no slip).
    eta_n : float
        Normal damping (``hooke``'s second coefficient with ``damping velocity``), N s/m.
    x_gamma_t : float
        ``linear_history``'s tangential damping, a multiple of ``eta_n`` (dimensionless).
    gamma_roll : float
        ``sds`` rolling damping ``eta_b / R_eff^2`` (N s/m).
    gamma_twist : float
        ``sds`` twisting damping ``eta_t`` (N m s/rad).
    """

    type_i: int
    type_j: int
    diameter_i: float
    diameter_j: float
    k_n: float
    k_t: float
    k_roll: float
    k_twist: float
    friction: float = NO_SLIP_FRICTION
    eta_n: float = 0.0
    x_gamma_t: float = 0.0
    gamma_roll: float = 0.0
    gamma_twist: float = 0.0

    @property
    def effective_radius(self) -> float:
        """``R_eff = r_i r_j / (r_i + r_j)`` in m (LAMMPS's ``Reff``; ``r_i`` on a wall)."""
        r_i, r_j = self.diameter_i / 2, self.diameter_j / 2
        return r_i if np.isinf(r_j) else r_i * r_j / (r_i + r_j)

    def pair_coeff(self) -> str:
        """The LAMMPS ``pair_coeff`` line (zero damping, no-slip friction)."""
        return f"pair_coeff {self.type_i} {self.type_j} {self.model_args()}"

    def model_args(self) -> str:
        """The granular model's arguments (``hooke ... damping velocity``), as in
        ``pair_coeff`` and ``fix wall/gran granular``."""
        num = lammps_number
        mu = num(self.friction)
        line = (
            f"hooke {num(self.k_n)} {num(self.eta_n)} tangential linear_history "
            f"{num(self.k_t)} {num(self.x_gamma_t)} {mu}"
        )
        if self.k_roll > 0 or self.gamma_roll > 0:
            line += f" rolling sds {num(self.k_roll)} {num(self.gamma_roll)} {mu}"
        if self.k_twist > 0 or self.gamma_twist > 0:
            line += f" twisting sds {num(self.k_twist)} {num(self.gamma_twist)} {mu}"
        return line + " damping velocity"


def bead_types(diameter: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """LAMMPS atom types of beads: one type per distinct diameter.

    Parameters
    ----------
    diameter : array_like, shape (N,)
        Bead diameters, m.

    Returns
    -------
    types : ndarray of int, shape (N,)
        1-based type of every bead, in increasing diameter.
    type_diameter : ndarray, shape (n_types,)
        Diameter of each type, m.
    """
    d = np.asarray(diameter, float)
    key = np.round(d / d.max(), 12)
    _, first, types = np.unique(key, return_index=True, return_inverse=True)
    return types.ravel() + 1, d[first]


def check_crystal(crystal: object) -> None:
    """Raise a :class:`GranphonError` unless ``crystal`` is a granphon crystal with a
    contact law (``pair_coeff`` is written per pair of bead types, from the law)."""
    if not isinstance(crystal, GranularCrystal):
        raise GranphonError(
            f"expected a granphon GranularCrystal, got {type(crystal).__name__}: build one "
            "with granphon.GranularCrystal(atoms, contact)"
        )
    if crystal.contact is None:
        raise GranphonError(
            "this crystal was built from a contact table (GranularCrystal.from_contacts): its "
            "stiffnesses are per contact and may carry prestress, which LAMMPS's pair_coeff "
            "per pair of bead types cannot hold; write the packing itself for a LAMMPS "
            "relaxation (granphon.io.lammps.write_packing) or build the crystal from a "
            "contact law"
        )


def granular_coefficients(crystal: GranularCrystal) -> list[GranularCoefficients]:
    """The LAMMPS ``pair_coeff`` data of a crystal's contact law, per pair of types.

    One LAMMPS atom type per distinct bead diameter; the stiffnesses come from the
    crystal's own contact law (``contact.stiffness(r_i, r_j)``), so Hertz-Mindlin
    linearisations of polydisperse packings map pair by pair.

    Parameters
    ----------
    crystal : GranularCrystal
        Any granphon crystal.

    Returns
    -------
    list of GranularCoefficients
        For every type pair ``i <= j``; see :class:`GranularCoefficients` for the
        mapping ``k_n -> hooke``, ``k_s -> linear_history``,
        ``g_b -> sds rolling (g_b / R_eff^2)``, ``g_t -> sds twisting``.
    """
    check_crystal(crystal)
    types, type_d = bead_types(crystal.atoms.arrays["diameter"])
    type_m = crystal.mass[[int(np.argmax(types == t + 1)) for t in range(len(type_d))]]
    out = []
    for ti in range(len(type_d)):
        for tj in range(ti, len(type_d)):
            r_i, r_j = type_d[ti] / 2, type_d[tj] / 2
            k_n, k_s, g_b, g_t = (float(v) for v in crystal.contact.stiffness(r_i, r_j))
            r_eff = r_i * r_j / (r_i + r_j)
            eta = crystal.contact.dashpots(r_i, r_j, type_m[ti], type_m[tj])
            out.append(
                GranularCoefficients(
                    ti + 1,
                    tj + 1,
                    float(type_d[ti]),
                    float(type_d[tj]),
                    k_n=k_n,
                    k_t=k_s,
                    k_roll=g_b / r_eff**2,
                    k_twist=g_t,
                    **_damping(*(float(v) for v in eta), r_eff),
                )
            )
    return out


def _damping(eta_n: float, eta_s: float, eta_b: float, eta_t: float, r_eff: float) -> dict:
    """LAMMPS's damping coefficients of the dashpots (N s/m, N m s/rad; module
    docstring) with the effective radius ``r_eff`` (m)."""
    if eta_s > 0 and eta_n == 0:
        raise GranphonError(
            f"LAMMPS's tangential damping is a multiple x_gamma_t of the normal one: a sliding "
            f"dashpot eta_s = {eta_s:g} N s/m needs eta_n > 0 in the LAMMPS export"
        )
    return dict(
        eta_n=eta_n,
        x_gamma_t=eta_s / eta_n if eta_n > 0 else 0.0,
        gamma_roll=eta_b / r_eff**2,
        gamma_twist=eta_t,
    )


def wall_coefficients(crystal: GranularCrystal) -> list[tuple[int, GranularCoefficients]]:
    """``(wall index, coefficients)`` of every wall and bead type it touches: the
    bead-wall stiffnesses of ``crystal.wall_contacts`` with ``R_eff = r_i`` (a flat
    LAMMPS wall), ``type_i = type_j`` the bead's type and ``diameter_j = inf``."""
    check_crystal(crystal)
    types, _ = bead_types(crystal.atoms.arrays["diameter"])
    wc = crystal.wall_contacts
    out = {}
    for c in range(len(wc)):
        t = int(types[wc.bead[c]])
        r = float(wc.r_i[c])
        eta = (float(getattr(wc, name)[c]) for name in ("eta_n", "eta_s", "eta_b", "eta_t"))
        coef = GranularCoefficients(
            t,
            t,
            2 * r,
            float("inf"),
            k_n=float(wc.k_n[c]),
            k_t=float(wc.k_s[c]),
            k_roll=float(wc.g_b[c]) / r**2,
            k_twist=float(wc.g_t[c]),
            **_damping(*eta, r),
        )
        if out.setdefault((int(wc.wall[c]), t), coef) != coef:
            raise GranphonError(  # pragma: no cover - one law per wall, one radius per type
                f"wall {wc.wall[c]} has unequal contacts with beads of type {t}"
            )
    return [(w, coef) for (w, _), coef in sorted(out.items())]
