"""Contact kinematics: the 6x6 stiffness blocks of contacts, the one place they are written.

For a contact from bead ``i`` to bead ``j`` with unit normal ``n`` and lever arms
``r_i``, ``r_j`` (distances of the contact point from the centres), the relative
displacement of the contact point is ``delta = u_j - u_i + n x (r_i w_i + r_j w_j)`` and
the relative rotation ``theta = w_j - w_i`` (paper, eqs. ``eqforce``, ``eqmoment``,
``eqmotrot``; :mod:`granphon.contacts` for the laws and the whole derivation).  The same
blocks serve the springs (``k_n, k_s, g_b, g_t``) and the dashpots (``eta_*``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["contact_blocks", "contact_kinematics", "contact_matrices", "cross_matrix"]


# --- contact kinematics: the 6x6 blocks of the law ---------------------------------------
def cross_matrix(v: ArrayLike) -> np.ndarray:
    """Matrices ``[v]_x`` with ``[v]_x w = v x w``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Vectors (any unit).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Antisymmetric matrices in the unit of ``v``.
    """
    v = np.asarray(v, float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def contact_matrices(
    normal: ArrayLike, k_n: ArrayLike, k_s: ArrayLike, g_b: ArrayLike, g_t: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """The force and moment stiffness tensors of contacts (paper, eqs. ``eqforce``,
    ``eqmoment``): ``K = k_n n n + k_s (1 - n n)``, ``G = g_t n n + g_b (1 - n n)``.

    Parameters
    ----------
    normal : array_like, shape (E, 3)
        Unit contact normals.
    k_n, k_s : array_like, shape (E,)
        Normal and sliding stiffness (N/m).
    g_b, g_t : array_like, shape (E,)
        Rolling and twisting stiffness (N m/rad).

    Returns
    -------
    K : ndarray, shape (E, 3, 3)
        Force stiffness, N/m.
    G : ndarray, shape (E, 3, 3)
        Moment stiffness, N m/rad.
    """
    n = np.asarray(normal, float)
    nn = n[:, :, None] * n[:, None, :]
    tangential = np.eye(3) - nn
    k_n, k_s, g_b, g_t = (np.asarray(v, float)[:, None, None] for v in (k_n, k_s, g_b, g_t))
    return k_n * nn + k_s * tangential, g_t * nn + g_b * tangential


def contact_kinematics(
    normal: ArrayLike, r_i: ArrayLike, r_j: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """The contact-point kinematics (module docstring): ``delta = B_i q_i + B_j q_j``.

    Parameters
    ----------
    normal : array_like, shape (E, 3)
        Unit normals from bead ``i`` to bead ``j``.
    r_i, r_j : array_like, shape (E,)
        Lever arms (m): distances of the contact point from the two centres.

    Returns
    -------
    B_i, B_j : ndarray, shape (E, 3, 6)
        ``B_i = (-1, r_i [n]_x)``, ``B_j = (1, r_j [n]_x)`` (dimensionless and m).
    """
    n = np.asarray(normal, float)
    r_i, r_j = np.asarray(r_i, float), np.asarray(r_j, float)
    N = cross_matrix(n)
    B_i = np.zeros((len(n), 3, 6))
    B_j = np.zeros((len(n), 3, 6))
    B_i[:, :, :3] = -np.eye(3)
    B_i[:, :, 3:] = r_i[:, None, None] * N
    B_j[:, :, :3] = np.eye(3)
    B_j[:, :, 3:] = r_j[:, None, None] * N
    return B_i, B_j


def contact_blocks(
    normal: ArrayLike,
    r_i: ArrayLike,
    r_j: ArrayLike,
    k_n: ArrayLike,
    k_s: ArrayLike,
    g_b: ArrayLike,
    g_t: ArrayLike,
) -> tuple[np.ndarray, np.ndarray]:
    """The 6x6 stiffness blocks of contacts, the one place the contact law is written
    (module docstring: kinematics of eqs. ``eqforce``, ``eqmoment``, ``eqmotrot``).

    Parameters
    ----------
    normal : array_like, shape (E, 3)
        Unit normals from bead ``i`` to bead ``j``.
    r_i, r_j : array_like, shape (E,)
        Lever arms (m) to the contact point: the radii for beads that just touch
        (:func:`granphon.contact_list.lever_arms` with overlap).
    k_n, k_s, g_b, g_t : array_like, shape (E,)
        Normal, sliding (N/m), rolling and twisting (N m/rad) stiffness, as in
        :func:`contact_matrices`.

    Returns
    -------
    H_ii, H_ij : ndarray, shape (E, 6, 6)
        With ``q = (u, w)`` of each bead, the generalised force on bead ``i`` from
        this contact is ``-(H_ii q_i + H_ij q_j)`` (N and N m).  The blocks of bead
        ``j`` follow from the reversed contact: ``H_jj = H_ii(-n, r_j, r_i)`` and
        ``H_ji = H_ij^T``.
    """
    n = np.asarray(normal, float)
    K, G = contact_matrices(n, k_n, k_s, g_b, g_t)
    B_i, B_j = contact_kinematics(n, r_i, r_j)
    Bt_i = B_i.transpose(0, 2, 1)
    H_ii = Bt_i @ (K @ B_i)
    H_ij = Bt_i @ (K @ B_j)
    H_ii[:, 3:, 3:] += G
    H_ij[:, 3:, 3:] -= G
    return H_ii, H_ij
