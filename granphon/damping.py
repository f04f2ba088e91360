"""Damped contacts: the real-space damping blocks of a crystal.

Each contact carries viscous dashpots in parallel with its springs (the contact law's
:meth:`~granphon.contacts.ContactLaw.dashpots`): ``eta_n, eta_s`` (N s/m) on the
normal and tangential parts of the contact-point relative velocity ``d delta/dt``,
``eta_b, eta_t`` (N m s/rad) on the rolling and twisting parts of the relative angular
velocity ``d theta/dt``.  The dashpots see the same kinematics as the springs (paper,
eqs. ``eqforce``, ``eqmoment``, ``eqmotrot``), so their 6x6 blocks are
:func:`granphon.contacts.contact_blocks` with the dashpots in place of the stiffnesses,
and a bead on a wall (infinite mass) gets the on-site block only
(:mod:`granphon.walls`).  The equation of motion in real space is

    M q'' + C q' + K q = 0,

with ``C`` assembled from these blocks as ``K`` from the force constants; plane waves
``q ~ exp(i (k.x - omega t))`` give ``(-omega^2 - i omega C(k) + D(k)) Q = 0`` in
mass-scaled form (:meth:`granphon.dynamics.DynamicalMatrix.damping_matrix`,
:mod:`granphon.complex_modes`).  A decaying wave has ``Im omega < 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .contact_list import Contacts
from .contacts import ContactLaw, LinearContact, contact_blocks
from .errors import GranphonError
from .walls import WallContacts, wall_blocks

__all__ = ["WithDashpots", "damping_blocks", "wall_damping_blocks"]


@dataclass(frozen=True)
class WithDashpots(ContactLaw):
    """Any contact law's springs with constant dashpots in parallel, e.g.
    ``WithDashpots(HertzMindlin(...), eta_n=0.05, eta_s=0.05)`` (the springs of ``law``,
    on bead pairs and walls; its own dashpots replaced).

    Parameters
    ----------
    law : ContactLaw
        The law of the springs.
    eta_n, eta_s : float
        Normal and sliding dashpots, N s/m (``>= 0``).
    eta_b, eta_t : float
        Rolling and twisting dashpots, N m s/rad (``>= 0``).
    """

    law: ContactLaw
    eta_n: float = 0.0
    eta_s: float = 0.0
    eta_b: float = 0.0
    eta_t: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.law, ContactLaw):
            raise GranphonError(
                f"law must be a granphon contact law, got {type(self.law).__name__}"
            )
        # the dashpots are validated as LinearContact's own
        LinearContact(1.0, 0.0, 0.0, 0.0, self.eta_n, self.eta_s, self.eta_b, self.eta_t)

    def stiffness(self, r_i: ArrayLike, r_j: ArrayLike) -> tuple[np.ndarray, ...]:
        return self.law.stiffness(r_i, r_j)

    def wall_stiffness(self, r_i: ArrayLike) -> tuple[np.ndarray, ...]:
        return self.law.wall_stiffness(r_i)

    def dashpots(
        self, r_i: ArrayLike, r_j: ArrayLike, m_i: ArrayLike, m_j: ArrayLike
    ) -> tuple[np.ndarray, ...]:
        """The constant dashpots (N s/m, N m s/rad), of the arguments' broadcast shape."""
        shape = np.broadcast(*(np.asarray(v) for v in (r_i, r_j, m_i, m_j))).shape
        return tuple(np.full(shape, v) for v in (self.eta_n, self.eta_s, self.eta_b, self.eta_t))


def damping_blocks(
    n_beads: int, contacts: Contacts, wall_contacts: WallContacts
) -> tuple[np.ndarray, np.ndarray]:
    """Real-space damping blocks of a crystal (module docstring).

    Parameters
    ----------
    n_beads : int
        Number of beads in the cell.
    contacts : granphon.contact_list.Contacts
        Directed contact list with its dashpots ``eta_n, eta_s, eta_b, eta_t``.
    wall_contacts : granphon.walls.WallContacts
        Bead-wall contacts with their dashpots.

    Returns
    -------
    onsite : ndarray (n_beads, 6, 6)
        Damping of each bead with itself (N s/m, N s, N m s/rad).
    offsite : ndarray (E, 6, 6)
        Damping block of each directed contact ``i -> j``: the generalised force on
        ``i`` is ``-(C_ii q_i' + C_ij q_j')``.  Both zero when lossless.
    """
    c = contacts
    C_ii, C_ij = contact_blocks(c.normal, c.arm_i, c.arm_j, c.eta_n, c.eta_s, c.eta_b, c.eta_t)
    onsite = np.zeros((n_beads, 6, 6))
    np.add.at(onsite, c.i, C_ii)
    np.add.at(onsite, wall_contacts.bead, wall_damping_blocks(wall_contacts))
    return onsite, C_ij


def wall_damping_blocks(wc: WallContacts) -> np.ndarray:
    """On-site damping blocks (W, 6, 6) of bead-wall contacts (N s/m, N s, N m s/rad):
    :func:`granphon.walls.wall_blocks` with the dashpots."""
    return wall_blocks(wc, damping=True)
