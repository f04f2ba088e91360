"""Rattlers: beads that the contact network does not hold.

A bead is *held* when it has at least four compressed contacts with held (or pinned)
beads and their stiffness on it, ``K_b = sum_c k_c n_c n_c - (f_c / |D_c|) (1 - n_c n_c)``,
is positive definite (smallest eigenvalue above ``1e-6`` of the largest).  Four is
``d + 1`` in 3D: frictionless normal forces ``f > 0`` balance only if the normals do not
all lie in one half-space, which needs at least four of them.  Two opposite contacts,
or three or four in one plane through the centre, balance too, but leave the bead free
across the line or plane, even unstable there (the geometric term ``-f/|D|``): the
positive-definite test catches them.  Held-ness is iterated, since a bead that leans
only on rattlers is a rattler too.

:func:`kick_saddles` moves the beads that sit on such a saddle off it: there the force
across the line or plane vanishes by symmetry, and no gradient method leaves.
"""

from __future__ import annotations

import numpy as np

from .hertz_network import Network, contact_state

__all__ = ["held_beads", "saddle_beads", "KICK"]

#: How far a bead on a saddle is moved off it, in typical overlaps.
KICK = 2.0


def contact_blocks(net: Network, u: np.ndarray, eps: np.ndarray | None) -> tuple:
    """Compressed contacts at displacements ``u`` (m) and strain ``eps``: bead indices
    ``i``, ``j`` and each one's stiffness on a bead, ``k n n - (f/|D|)(1 - n n)``,
    flattened to (C, 9) (N/m)."""
    s = contact_state(net, *net.branch(u, eps)[1:])
    on = s.overlap > 0
    n = s.normal[on]
    nn = n[:, :, None] * n[:, None, :]
    geometric = (s.force[on] / s.distance[on])[:, None, None] * (np.eye(3) - nn)
    A = s.stiffness[on, None, None] * nn - geometric
    return net.i[on], net.j[on], A.reshape(-1, 9)


def bead_blocks(
    n_beads: int, i: np.ndarray, j: np.ndarray, A: np.ndarray, use: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Each bead's own stiffness (n, 3, 3) in N/m from the contacts ``use`` (bool (C,))
    of :func:`contact_blocks`, and how many they are per bead."""
    i, j, A = i[use], j[use], A[use]
    count = np.bincount(i, minlength=n_beads) + np.bincount(j, minlength=n_beads)
    local = np.zeros((n_beads, 9))
    for c in range(9):
        local[:, c] = np.bincount(i, A[:, c], n_beads) + np.bincount(j, A[:, c], n_beads)
    return local.reshape(-1, 3, 3), count


def held_beads(
    net: Network,
    u: np.ndarray,
    eps: np.ndarray | None,
    pinned: np.ndarray | None = None,
) -> np.ndarray:
    """Which beads are held (bool (n,)), module docstring; ``pinned`` beads (fixed, like
    walls) count as held and hold their partners."""
    i, j, A = contact_blocks(net, u, eps)
    pinned = np.zeros(net.n_beads, bool) if pinned is None else pinned
    held = np.ones(net.n_beads, bool)
    while True:
        local, count = bead_blocks(net.n_beads, i, j, A, held[i] & held[j])
        w = np.linalg.eigvalsh(local)
        now = held & (((count >= 4) & (w[:, 0] > 1e-6 * np.abs(w[:, 2]))) | pinned)
        if np.array_equal(now, held):
            return held
        held = now


def saddle_beads(
    net: Network, u: np.ndarray, eps: np.ndarray | None, candidates: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Beads of ``candidates`` (bool (n,)) whose own stiffness has a negative eigenvalue
    (they sit on a saddle), and that eigenvector of each bead (n, 3)."""
    i, j, A = contact_blocks(net, u, eps)
    local, _ = bead_blocks(net.n_beads, i, j, A, i != j)
    w, v = np.linalg.eigh(local)
    scale = np.abs(w[:, 2]).max(initial=0.0)
    return candidates & (w[:, 0] < -1e-9 * scale), v[:, :, 0]
