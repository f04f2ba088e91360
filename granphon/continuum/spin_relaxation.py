"""Relaxation of the rotation gradients at the spin frequency: the optical-branch curvature.

The static relaxation of :mod:`granphon.continuum.relaxation` makes the long-wave sound
speeds exact.  The ``k^2`` curvature of the rotational (optical) branches is a
different limit: those branches start at the spin frequency ``omega_0`` (``J omega_0^2 =
K``, ``K`` the spin stiffness), and a rotation gradient ``d w_m / d x_l`` drives the
internal coordinates of the cell (forces ``Y_w``, (6n, 9)) *at that frequency*.
Second-order perturbation theory of ``D(k)`` about the spin mode gives the exact
``k^2`` term of the rotation-rotation block,

    dH_WW(k)_im = -(1/V_cell) k_j k_l Y_w[i j]^T (K_II - omega_0^2 M_II)^{-1} Y_w[m l],

a dynamic (frequency-dependent) condensation, with ``K_II``, ``M_II`` the stiffness and
mass on the internal subspace.  Its static counterpart (``omega = 0``) has the wrong
sign whenever the coupled internal modes lie below ``omega_0``: for HCP they are at
``omega^2 = 0.375 omega_0^2`` and static condensation makes the curvature error worse
(0.22 instead of 0.083 in ``320 beta`` along x).  In the enhanced micropolar model the
``k^2`` rotation-rotation term is ``k_j k_l Q_jikl``, so the correction enters as
``dQ_jikl`` (N): the couple stress of a rotation gradient, relaxed at the spin
frequency.  When the spin frequencies split (an anisotropic cell), each eigen-direction
``e_a`` of ``K`` is relaxed at its own ``omega_a``.

This is applied only where it is well defined:

* the uniform rotation must be an eigenmode at ``k = 0`` (it exerts no force on the
  internal coordinates, as in HCP by site symmetry); otherwise the continuum's
  ``omega_0`` is not the lattice's anyway (a disordered supercell);
* no internal mode that couples to the rotation gradient may be resonant with
  ``omega_0``;
* cells of up to :data:`SPIN_MAX_BEADS` beads (a dense generalised eigenproblem).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .relaxation import _constraints, gamma_stiffness

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = ["SpinRelaxation", "spin_relaxation", "rotation_gradient_forces", "SPIN_MAX_BEADS"]

#: Largest cell (beads) for which the spin-frequency relaxation is computed.
SPIN_MAX_BEADS = 200
#: Relative distance |omega^2 - omega_0^2| / omega_0^2 below which a coupled mode is resonant.
RESONANCE = 1e-6


@dataclass(frozen=True)
class SpinRelaxation:
    """The spin-frequency relaxation of the couple-stress tensor ``Q``.

    Attributes
    ----------
    dQ : ndarray (3, 3, 3, 3)
        Change of ``Q_jikl`` (N); zero when not applied.
    omega0 : ndarray (3,)
        Spin frequencies ``sqrt(eig(K) / J)`` (rad/s) at which it is evaluated.
    applied : bool
        False when it is not well defined (see ``reason``).
    reason : str
        Why it was not applied (empty when applied).
    """

    dQ: np.ndarray
    omega0: np.ndarray
    applied: bool
    reason: str = ""


def rotation_gradient_forces(crystal: GranularCrystal) -> np.ndarray:
    """Generalised forces on every bead (N, N m) per unit rotation gradient: (6n, 9),
    column ``3 m + l`` for the affine rotation field ``w = x_l e_m`` (rad/m)."""
    n = crystal.n_beads
    c = crystal.contacts
    out = np.zeros((n, 6, 3, 3))
    np.add.at(out, c.i, crystal.offsite[:, :, 3:, None] * c.vector[:, None, None, :])
    return out.reshape(6 * n, 9)


def _clusters(lam: np.ndarray, rtol: float = 1e-8) -> list[list[int]]:
    """Indices of equal (to ``rtol``) ascending eigenvalues, grouped."""
    groups = [[0]]
    for a in range(1, len(lam)):
        if lam[a] - lam[groups[-1][-1]] > rtol * abs(lam[-1]):
            groups.append([])
        groups[-1].append(a)
    return groups


def _not_applied(omega0: np.ndarray, reason: str) -> SpinRelaxation:
    return SpinRelaxation(np.zeros((3, 3, 3, 3)), omega0, False, reason)


def spin_relaxation(crystal: GranularCrystal, K_spin: np.ndarray, J: float) -> SpinRelaxation:
    """The correction ``dQ`` (module docstring) for the spin stiffness ``K_spin`` (3, 3)
    in Pa and the inertia density ``J`` in kg/m."""
    from scipy.linalg import eigh

    lam_s, e_s = np.linalg.eigh(0.5 * (K_spin + K_spin.T))
    omega0 = np.sqrt(np.clip(lam_s, 0.0, None) / J)
    n = crystal.n_beads
    if n == 1:
        return SpinRelaxation(np.zeros((3, 3, 3, 3)), omega0, True)
    if n > SPIN_MAX_BEADS:
        return _not_applied(omega0, f"cell of {n} > {SPIN_MAX_BEADS} beads")
    if not np.all(lam_s > 0):
        return _not_applied(omega0, "the spin stiffness is not positive")
    q, _ = np.linalg.qr(_constraints(crystal), mode="complete")
    B = q[:, 6:]  # internal subspace
    K0 = gamma_stiffness(crystal, sparse=False)
    rot = _constraints(crystal)[:, 3:] / np.repeat(crystal.inertia, 6)[:, None]
    push = B.T @ (K0 @ rot)
    if np.abs(push).max() > 1e-9 * np.abs(rot.T @ K0 @ rot).max():
        return _not_applied(
            omega0, "a uniform rotation pushes the internal coordinates (no spin eigenmode)"
        )
    Kb = B.T @ K0 @ B
    Mb = B.T @ (crystal.mass_vector[:, None] * B)
    w2, V = eigh(0.5 * (Kb + Kb.T), 0.5 * (Mb + Mb.T))  # V^T Mb V = 1
    y = V.T @ (B.T @ rotation_gradient_forces(crystal))  # (n_int, 9)
    weight = np.abs(y).max(axis=1)
    coupled = weight > 1e-10 * max(float(weight.max(initial=0.0)), 1e-300)
    dQ = np.zeros((3, 3, 3, 3))
    yc = y[coupled]
    for cluster in _clusters(lam_s):
        w02 = float(np.mean(omega0[cluster] ** 2))
        gap = w2[coupled] - w02
        if np.any(np.abs(gap) < RESONANCE * w02):
            return _not_applied(omega0, "an internal mode is resonant with the spin frequency")
        X = -(yc.T @ (yc / gap[:, None])).reshape(3, 3, 3, 3) / crystal.volume  # (m l, m' l')
        proj = e_s[:, cluster] @ e_s[:, cluster].T
        dQ += np.einsum("ip,pjql,qk->jikl", proj, X, proj)
    return SpinRelaxation(dQ, omega0, True)
