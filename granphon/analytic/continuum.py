"""The paper's continuum closed forms for FCC along x (Secs. VI and VII), corrected.

Every function here is checked against the general plane-wave solvers of
:mod:`granphon.continuum` (``tests/test_continuum_analytic.py``); the printed forms
and their typos are listed in ``docs/paper-notes.md``.  Units: SI throughout, ``kx``
in rad/m, results in rad/s.  Notation of the paper: ``K_N = k_n``, ``K_S = k_s``,
``G_B = g_b``, ``G_T = g_t``, bead diameter ``a`` (m), bead density ``rho_b``
(kg/m^3); the continuum densities are ``rho = pi sqrt2 rho_b / 6`` and
``J = sqrt2 I_b / a^3``.

Tensor components (FCC, "layers" orientation, defining sums of Sec. V, by hand):
``C44 = (K_N + K_S) / (a sqrt2)``, ``M213 = 2 sqrt2 K_S / a``,
``P12311 = -sqrt2 K_S a / 4``, ``P21311 = sqrt2 K_S a / 8``,
``P23111 - P32111 = -K_S a / (2 sqrt2)``, ``Q1111 = sqrt2 (G_B + G_T) / a``,
``Q1331 = (G_T + 3 G_B) / (a sqrt2)``, ``S13121 = (G_T + 3 G_B) / (2 sqrt2 a)``.

The TR/RT pair ``(u_2, Pi_3)`` obeys (plane waves ``exp(i(omega t - k x))``)

    (rho w^2 - C44 k^2)(J w^2 - 2 M - (Q + p1 - p2) k^2)
        + (k^2 / 2)(M + p1 k^2)(s k^2 - J w^2) = 0

with ``M = M213``, ``p1 = P12311``, ``p2 = P21311``, ``Q = Q1331`` and
``s = S13121 - S13211 = 2 S13121 = Q1331``; Cosserat: ``p1 = p2 = 0``.  The paper's
printed characteristic equation of the enhanced rolling/twisting case (after eq.
``eqmotrotSCOH``) drops the ``s p1 k^6`` term kept here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "fcc_x_components",
    "tr_rt_from_components",
    "cosserat_fcc_x",
    "enhanced_fcc_x",
    "cosserat_fcc_x_long_wave",
    "enhanced_fcc_x_long_wave",
    "cosserat_tr_cutoff",
    "omega_rotational_zero",
]

SQ2 = np.sqrt(2.0)


def fcc_x_components(
    k_n: float, k_s: float, a: float, rho_b: float, g_b: float = 0.0, g_t: float = 0.0
) -> dict:
    """Hand-derived FCC tensor components used along x (SI units, see module doc)."""
    return {
        "C11": SQ2 * (k_n + k_s) / a,
        "C44": (k_n + k_s) / (a * SQ2),
        "M213": 2 * SQ2 * k_s / a,
        "P12311": -SQ2 * k_s * a / 4,
        "P21311": SQ2 * k_s * a / 8,
        "P23111-P32111": -k_s * a / (2 * SQ2),
        "Q1111": SQ2 * (g_b + g_t) / a,
        "Q1331": (g_t + 3 * g_b) / (a * SQ2),
        "S13121": (g_t + 3 * g_b) / (2 * SQ2 * a),
        "rho": np.pi * SQ2 * rho_b / 6,
        "J": SQ2 * (np.pi * rho_b * a**3 / 6) * a**2 / 10 / a**3,
    }


def tr_rt_from_components(
    kx: ArrayLike,
    rho: float,
    J: float,
    C44: float,
    M: float,
    p1: float = 0.0,
    p2: float = 0.0,
    Q: float = 0.0,
    s: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """TR and RT angular frequencies (rad/s) from the characteristic equation in
    tensor components (module docstring); ``kx`` rad/m (array) -> (TR, RT), signed
    (negative where ``omega^2 < 0``)."""
    k2 = np.asarray(kx, float) ** 2
    a4 = 2 * rho * J
    b = 2 * rho * (2 * M + (Q + p1 - p2) * k2) + 2 * C44 * J * k2 + J * k2 * (M + p1 * k2)
    c = 2 * C44 * k2 * (2 * M + (Q + p1 - p2) * k2) + k2**2 * s * (M + p1 * k2)
    disc = np.sqrt(np.maximum(b * b - 4 * a4 * c, 0.0))
    lo, hi = (b - disc) / (2 * a4), (b + disc) / (2 * a4)
    return _signed_sqrt(lo), _signed_sqrt(hi)


def _signed_sqrt(x):
    return np.sign(x) * np.sqrt(np.abs(x))


def cosserat_fcc_x(
    kx: ArrayLike,
    k_n: float,
    k_s: float,
    a: float,
    rho_b: float,
    g_b: float = 0.0,
    g_t: float = 0.0,
) -> dict:
    """Cosserat dispersion of FCC along x (eqs. ``eqdispCossTRRT``,
    ``eqdispCossTRRTCOH``, ``eqpurerotCOH``), explicit in the stiffnesses.

    Returns ``{"L", "TR", "RT", "R"}`` angular frequencies in rad/s for ``kx`` (rad/m).
    """
    k = np.asarray(kx, float)
    k2 = k * k
    pr = np.pi * rho_b
    A = (
        120 * k_s / (pr * a**3)
        + (3 * (k_n + 3 * k_s) / (2 * pr * a) + 15 * (3 * g_b + g_t) / (pr * a**3)) * k2
    )
    disc = (
        A * A
        - 720 * (k_n + k_s) * k_s / (pr**2 * a**4) * k2
        - 90 * (3 * g_b + g_t) * (k_n + 3 * k_s) / (pr**2 * a**4) * k2 * k2
    )
    root = np.sqrt(np.maximum(disc, 0.0))
    return {
        "L": np.sqrt(6 * (k_n + k_s) / (pr * a)) * np.abs(k),
        "TR": np.sqrt(np.maximum(A - root, 0.0)),
        "RT": np.sqrt(A + root),
        "R": np.sqrt(240 * k_s / (pr * a**3) + 60 * (g_b + g_t) / (pr * a**3) * k2),
    }


def enhanced_fcc_x(
    kx: ArrayLike,
    k_n: float,
    k_s: float,
    a: float,
    rho_b: float,
    g_b: float = 0.0,
    g_t: float = 0.0,
) -> dict:
    """Enhanced micropolar dispersion of FCC along x (eqs. ``eqdispTRRTenh``,
    ``eqdispTRRTenhCOH`` and the R-mode relations of Sec. VII), corrected: ``135/2``
    for the printed ``145/2``, the powers of ``a`` and the sign of the
    ``(K_N+K_S) K_S`` term of the rolling/twisting case, and the ``k^6`` term the paper
    drops.  ``R`` is returned signed (negative where ``omega_R^2 < 0``: the frictional
    enhanced R mode is unstable for ``kx a > 4``, inside the zone since X is at
    ``kx a = pi sqrt2``).  Returns ``{"L", "TR", "RT", "R"}`` in rad/s.
    """
    k = np.asarray(kx, float)
    k2 = k * k
    pr = np.pi * rho_b
    G = 3 * g_b + g_t
    A = (
        120 * k_s / (pr * a**3)
        + ((6 * k_n - 27 * k_s) / (4 * pr * a) + 15 * G / (pr * a**3)) * k2
        - 3 * k_s * a / (8 * pr) * k2 * k2
    )
    disc = (
        A * A
        + (k_n + k_s) * k_s / (pr**2 * a**2) * (135 / 2 * k2 * k2 - 720 * k2 / a**2)
        - 90 * G * (k_n + 3 * k_s) / (pr**2 * a**4) * k2 * k2
        + 22.5 * k_s * G / (pr**2 * a**2) * k2**3
    )
    root = np.sqrt(np.maximum(disc, 0.0))
    w2R = 240 * k_s / (pr * a**3) - 15 * k_s / (pr * a) * k2 + 60 * (g_b + g_t) / (pr * a**3) * k2
    return {
        "L": np.sqrt(6 * (k_n + k_s) / (pr * a)) * np.abs(k),
        "TR": _signed_sqrt(A - root),
        "RT": _signed_sqrt(A + root),
        "R": _signed_sqrt(w2R),
    }


def omega_rotational_zero(k_s: float, a: float, rho_b: float) -> float:
    """``omega_RT(0) = omega_R(0) = sqrt(240 K_S / (pi rho_b a^3))`` (rad/s), the same in
    the discrete, Cosserat and enhanced models (eq. ``eqcutoffkzerocoh``)."""
    return float(np.sqrt(240 * k_s / (np.pi * rho_b * a**3)))


def cosserat_fcc_x_long_wave(
    kx: ArrayLike,
    k_n: float,
    k_s: float,
    a: float,
    rho_b: float,
    g_b: float = 0.0,
    g_t: float = 0.0,
) -> dict:
    """Long-wavelength forms of the Cosserat model along x (Sec. VI): ``TR ~ sqrt(C44 /
    rho) k``, ``RT ~ w0 (1 + (a^2/80 + (3 G_B + G_T)/(16 K_S)) k^2)`` (eq.
    ``eqRTcossCOH``), ``R ~ w0 (1 + (G_B + G_T)/(8 K_S) k^2)`` (eq. ``eqRcossCOH``)."""
    k = np.asarray(kx, float)
    w0 = omega_rotational_zero(k_s, a, rho_b)
    return {
        "L": np.sqrt(6 * (k_n + k_s) / (np.pi * rho_b * a)) * np.abs(k),
        "TR": np.sqrt(3 * (k_n + k_s) / (np.pi * rho_b * a)) * np.abs(k),
        "RT": w0 * (1 + (a**2 / 80 + (3 * g_b + g_t) / (16 * k_s)) * k * k),
        "R": w0 * (1 + (g_b + g_t) / (8 * k_s) * k * k),
    }


def enhanced_fcc_x_long_wave(
    kx: ArrayLike,
    k_n: float,
    k_s: float,
    a: float,
    rho_b: float,
    g_b: float = 0.0,
    g_t: float = 0.0,
) -> dict:
    """Long-wavelength forms of the enhanced model along x (eqs. ``eqLWenhTR``,
    ``eqLWenhRT``, ``eqLWenhR``, ``eqLWenhRCOH``, ``eqLWenhRTCOH``): equal to the
    discrete ones, ``RT ~ w0 (1 + ((3 G_B + G_T)/(16 K_S) - 11 a^2/320) k^2)``,
    ``R ~ w0 (1 + ((G_B + G_T)/(8 K_S) - a^2/32) k^2)``."""
    k = np.asarray(kx, float)
    w0 = omega_rotational_zero(k_s, a, rho_b)
    return {
        "L": np.sqrt(6 * (k_n + k_s) / (np.pi * rho_b * a)) * np.abs(k),
        "TR": np.sqrt(3 * (k_n + k_s) / (np.pi * rho_b * a)) * np.abs(k),
        "RT": w0 * (1 + ((3 * g_b + g_t) / (16 * k_s) - 11 * a**2 / 320) * k * k),
        "R": w0 * (1 + ((g_b + g_t) / (8 * k_s) - a**2 / 32) * k * k),
    }


def cosserat_tr_cutoff(k_n: float, k_s: float, a: float, rho_b: float) -> float:
    """Large-k limit of the frictional Cosserat TR mode (Sec. VI),
    ``2 sqrt(M213 C44 / (J (M213 + 2 C44))) = sqrt(240 (K_N+K_S) K_S / (pi rho_b a^3
    (K_N + 3 K_S)))`` rad/s (the paper prints ``4/a sqrt(240 ... / (pi rho_b a ...))``,
    4 times too large)."""
    return float(np.sqrt(240 * (k_n + k_s) * k_s / (np.pi * rho_b * a**3 * (k_n + 3 * k_s))))
