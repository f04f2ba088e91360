"""Force constants of a contact list: the contact law's blocks plus the prestress.

:func:`contact_force_constants` is the one assembly that both routes to a
:class:`~granphon.GranularCrystal` share (a contact law,
``GranularCrystal(atoms, law)``, and an explicit table,
``GranularCrystal.from_contacts``): the 6x6 blocks of
:func:`granphon.contacts.contact_blocks` with the lever arms of the contact point
(:func:`granphon.contact_list.lever_arms`), plus the geometric stiffness of each
contact's normal force (:func:`geometric_stiffness`).

Geometric stiffness (derivation)
--------------------------------
The normal force of two elastic spheres depends on their overlap
``delta = r_i + r_j - |D|`` only, i.e. on the centre distance: a pair energy
``V(|D|)`` with ``V' = dV/d|D| = -f`` (``f`` the compressive normal force, N; for Hertz
``f = 4/3 E* sqrt(R*) delta^(3/2)``) and ``V'' = k_n``.  Its Hessian in the relative
displacement ``u_j - u_i`` of the centres is::

    d^2 V / dD dD = V'' n n + (V' / |D|) (I - n n) = k_n n n - (f / |D|) (I - n n),

the first term the law's normal spring (paper, eq. ``eqforce``), the second the
geometric stiffness ``-(f/|D|)(I - n n)``: a compressed contact softens against
transverse relative displacements (rotating the branch vector turns the force), a
tensile one (``f < 0``) stiffens.

Rotations: ``V`` does not depend on the bead rotations at any order (rotating a sphere
about its centre leaves its surface, hence the overlap, where it was), and the normal
force acts along the current line of centres, so it exerts no torque about either
centre at any order.  A material point of bead ``i`` at the contact moves by
``1/2 w_i x (w_i x l_i n)`` at second order, which would couple ``f`` to the
rotations if the normal spring acted on material points; it does not (a sphere that
rolls presents a new surface point at the same distance).  The tangential and rolling
springs carry no force in the reference state, so the second-order terms of their
kinematics are multiplied by zero.  Hence ``f`` adds nothing to the rotational rows
and columns: the blocks are :func:`~granphon.contacts.contact_blocks`' with the lever
arms ``l_i, l_j`` plus ``-(f/|D|)(I - n n)`` on the translations.

A rigid rotation ``u_i = W x x_i``, ``w_i = W`` of a finite packing costs: nothing in
the springs (the contact-point slip is ``W x D - W x n (l_i + l_j) = 0`` because
``l_i + l_j = |D|``; ``theta = 0``), and ``-1/2 W.(tr(S) I - S).W`` in the geometric
term, with ``S = sum_contacts f D D / |D|`` the virial; a free packing in static
equilibrium has ``S = 0`` (every bead's forces balance), so the rotation costs no
energy, as it must (the second-order displacement ``1/2 W x (W x x)`` of the exact
rotation does no work on balanced beads).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .contacts import contact_blocks

if TYPE_CHECKING:
    import granphon.contact_list

__all__ = ["geometric_stiffness", "contact_force_constants"]


def geometric_stiffness(vector: ArrayLike, force: ArrayLike) -> np.ndarray:
    """The geometric stiffness ``-(f/|D|)(I - n n)`` of contacts carrying normal force.

    Parameters
    ----------
    vector : array_like, shape (E, 3)
        Branch vectors ``D`` (m), from bead ``i`` to bead ``j``.
    force : array_like, shape (E,)
        Compressive normal force ``f`` (N; > 0 pushes the beads apart, < 0 is tension).

    Returns
    -------
    ndarray, shape (E, 3, 3)
        N/m, acting on the relative displacement ``u_j - u_i`` of the centres (module
        docstring: the Hessian of the pair energy ``V(|D|)`` less its normal spring).
    """
    D = np.asarray(vector, float)
    f = np.asarray(force, float)
    length = np.linalg.norm(D, axis=1)
    n = D / length[:, None]
    transverse = np.eye(3) - n[:, :, None] * n[:, None, :]
    return -(f / length)[:, None, None] * transverse


def contact_force_constants(contacts: granphon.contact_list.Contacts) -> tuple[np.ndarray, ...]:
    """The 6x6 blocks of every directed contact: the law with lever arms, plus prestress.

    Parameters
    ----------
    contacts : granphon.contact_list.Contacts
        Directed contact list: its ``arm_i``, ``arm_j`` are the lever arms (m), its
        ``force`` the normal force (N) whose geometric stiffness is added
        (:func:`geometric_stiffness`; zero for a crystal built from a contact law).

    Returns
    -------
    H_ii, H_ij : ndarray, shape (E, 6, 6)
        As in :func:`granphon.contacts.contact_blocks` (N/m, N, N m/rad): the force on
        bead ``i`` from the contact is ``-(H_ii q_i + H_ij q_j)``.
    """
    c = contacts
    H_ii, H_ij = contact_blocks(c.normal, c.arm_i, c.arm_j, c.k_n, c.k_s, c.g_b, c.g_t)
    if np.any(c.force != 0):
        P = geometric_stiffness(c.vector, c.force)
        H_ii[:, :3, :3] += P
        H_ij[:, :3, :3] -= P
    return H_ii, H_ij
