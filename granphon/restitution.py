"""Contact damping from a coefficient of restitution, as LAMMPS sets it.

LAMMPS's ``pair_style granular`` with ``damping coeff_restitution`` (source
``src/GRANULAR/gran_sub_mod_damping.cpp``) gives a contact the normal damping force
``-eta_n v_n`` with

    eta_n = damp sqrt(m* F_n / delta),   m* = m_i m_j / (m_i + m_j)

(``F_n`` the elastic normal force, ``delta`` the overlap; a wall has infinite mass,
``m* = m_i``) and, from the restitution coefficient ``e`` in (0, 1],

* ``hooke`` (linear spring, ``F_n / delta = k_n``):
  ``damp = -2 ln e / sqrt(pi^2 + ln^2 e)``,
* Hertz (``F_n / delta = 2/3 k_n`` with ``k_n = dF_n/d delta`` the linearised
  stiffness): ``damp = -sqrt(3/2) 2 sqrt(5/6) ln e / sqrt(pi^2 + ln^2 e)``.

Linearised around a static overlap both are a constant dashpot ``eta_n`` in parallel
with ``k_n``; for the linear spring ``eta_n = 2 zeta sqrt(m* k_n)`` with damping ratio
``zeta = -ln e / sqrt(pi^2 + ln^2 e)``, so that an isolated binary collision rebounds
with exactly ``e``.  The tangential dashpot follows LAMMPS's ``tangential ... x_gamma_t``
convention: ``eta_s = x_gamma_t eta_n``.  ``e = 1`` is lossless.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError

__all__ = ["check_restitution", "damping_ratio", "restitution_eta_n"]

#: LAMMPS's normal contact models whose restitution prefactor is implemented here.
MODELS = ("hooke", "hertz")


def check_restitution(value: object) -> float:
    """The coefficient of restitution as a float in (0, 1], or a :class:`GranphonError`."""
    try:
        e = float(value)
    except (TypeError, ValueError):
        e = float("nan")
    if not np.isfinite(e) or not 0.0 < e <= 1.0:
        raise GranphonError(
            f"restitution must be a coefficient of restitution in (0, 1] (1: lossless, e.g. "
            f"0.9 for glass beads), got {value!r}"
        )
    return e


def damping_ratio(restitution: float) -> float:
    """``zeta = -ln e / sqrt(pi^2 + ln^2 e)`` (dimensionless): the damping ratio of a
    linear oscillator whose half-period rebound has restitution ``e`` in (0, 1]."""
    log_e = np.log(check_restitution(restitution))
    return float(-log_e / np.sqrt(np.pi**2 + log_e**2))


def restitution_eta_n(
    restitution: float, k_n: ArrayLike, m_i: ArrayLike, m_j: ArrayLike, model: str = "hertz"
) -> np.ndarray:
    """LAMMPS's ``coeff_restitution`` normal dashpot ``eta_n`` (N s/m), linearised.

    Parameters
    ----------
    restitution : float
        Coefficient of restitution ``e`` in (0, 1].
    k_n : array_like
        Linearised normal stiffness ``dF_n/d delta`` (N/m).
    m_i, m_j : array_like
        Masses of the two bodies (kg); ``inf`` for a wall.
    model : {"hertz", "hooke"}
        LAMMPS's normal model: ``"hertz"`` (``F_n/delta = 2/3 k_n``,
        ``damp = sqrt(5) zeta``) or ``"hooke"`` (``F_n/delta = k_n``, ``damp = 2 zeta``).

    Returns
    -------
    ndarray
        ``damp sqrt(m* F_n / delta)`` with ``m* = m_i m_j / (m_i + m_j)``, broadcast shape.
    """
    if model not in MODELS:
        raise GranphonError(f"unknown normal model {model!r}: use one of {', '.join(MODELS)}")
    m_i, m_j = np.asarray(m_i, float), np.asarray(m_j, float)
    with np.errstate(invalid="ignore"):
        m_eff = np.where(np.isinf(m_j), m_i, m_i * m_j / (m_i + m_j))
    zeta = damping_ratio(restitution)
    if model == "hooke":
        return 2.0 * zeta * np.sqrt(m_eff * np.asarray(k_n, float))
    # -sqrt(3/2) 2 sqrt(5/6) ln e / sqrt(pi^2 + ln^2 e) = sqrt(5) zeta
    return np.sqrt(5.0) * zeta * np.sqrt(m_eff * 2.0 / 3.0 * np.asarray(k_n, float))
