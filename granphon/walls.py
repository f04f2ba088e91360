"""Rigid walls: planes the beads touch, contact partners that never move.

A :class:`Wall` is a plane through ``point`` with unit ``normal`` pointing into the
packing.  A bead of radius ``r_i`` whose centre lies at distance ``r_i`` from the
plane (within the contact tolerance) touches it.  The bead-wall contact has the
kinematics of a bead-bead contact whose partner is fixed (DESIGN.md): with ``n`` the
unit vector from the bead to the wall (``n = -normal``) the contact point lies at
``r_i n``, and

* relative displacement ``delta = -u_i + r_i n x w_i`` (the partner terms vanish),
* relative rotation ``theta = -w_i``,

so the force and torque on the bead are those of :func:`granphon.contacts.contact_blocks`
with only its on-site block ``H_ii``: the wall adds ``H_ii`` to the bead's on-site
force constants and nothing off-site.  Rigid translations parallel to a frictional
wall are therefore no zero modes any more, and rigid translations along free
directions (a slab's in-plane directions without a wall) still are.

The law of a wall contact is the wall's own ``contact`` when given, else the
crystal's; for :class:`~granphon.contacts.HertzMindlin` the partner is a flat
(``R* = r_i``), of the same material unless the law says otherwise
(:meth:`~granphon.contacts.ContactLaw.wall_stiffness`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .contact_list import fill_dashpots, law_dashpots
from .contacts import ContactLaw, contact_blocks
from .errors import GranphonError
from .packing import bead_mass
from .substrate import ElasticHalfSpace, check_substrate_wall, substrate_partner

__all__ = ["Wall", "WallContacts", "find_wall_contacts", "wall_blocks"]


def _vector(name: str, value: ArrayLike) -> np.ndarray:
    try:
        v = np.asarray(value, float)
    except (TypeError, ValueError):
        v = np.zeros(0)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise GranphonError(f"wall {name} must be three finite numbers, got {value!r}")
    return v


@dataclass(frozen=True)
class Wall:
    """A rigid plane wall.

    Parameters
    ----------
    point : array_like (3,)
        A point of the plane (m).
    normal : array_like (3,)
        Normal pointing into the packing (any length, normalised here).
    contact : ContactLaw, optional
        The law of the bead-wall contacts; default: the crystal's law with a flat
        partner of the same material.
    substrate : ElasticHalfSpace, optional
        An elastic half-space behind the wall (:mod:`granphon.substrate`); ``None`` is
        the rigid wall.  Its motion enters :meth:`GranularCrystal.surface_waves` and
        :meth:`GranularCrystal.surface_response` (:mod:`granphon.surface_waves`); ``omega``,
        ``modes`` and the bands treat the wall as rigid.  With the crystal's
        :class:`~granphon.HertzMindlin` law (no ``contact`` given, no partner set) the
        bead-wall contacts take the substrate's material as partner.
    """

    point: np.ndarray
    normal: np.ndarray
    contact: ContactLaw | None = None
    substrate: ElasticHalfSpace | None = field(default=None)

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", _vector("point (m)", self.point))
        n = _vector("normal", self.normal)
        norm = float(np.linalg.norm(n))
        if norm == 0:
            raise GranphonError("wall normal must be a non-zero vector pointing into the packing")
        object.__setattr__(self, "normal", n / norm)
        if self.contact is not None and not isinstance(self.contact, ContactLaw):
            raise GranphonError(
                f"wall contact must be a granphon contact law (LinearContact or HertzMindlin), "
                f"got {type(self.contact).__name__}"
            )
        if self.substrate is not None and not isinstance(self.substrate, ElasticHalfSpace):
            raise GranphonError(
                f"wall substrate must be a granphon.ElasticHalfSpace(young, poisson, density) "
                f"or None (rigid), got {type(self.substrate).__name__}"
            )
        for a in ("point", "normal"):
            getattr(self, a).flags.writeable = False

    def distance(self, positions: ArrayLike) -> np.ndarray:
        """Signed distance (m) of points (n, 3) from the plane, positive on the packing side."""
        return (np.asarray(positions, float) - self.point) @ self.normal


@dataclass(frozen=True)
class WallContacts:
    """Bead-wall contacts (W of them).

    Attributes
    ----------
    bead, wall : int arrays (W,)
        Bead index and wall index of each contact.
    normal : float array (W, 3)
        Unit vector from the bead to the wall (``-wall.normal``).
    r_i : float array (W,)
        Bead radii (m).
    k_n, k_s, g_b, g_t : float arrays (W,)
        Stiffnesses (N/m, N m/rad).
    eta_n, eta_s, eta_b, eta_t : float arrays (W,)
        Dashpots (N s/m, N m s/rad) of the law's :meth:`~ContactLaw.wall_dashpots` (the
        wall has infinite mass); zeros when omitted.
    """

    bead: np.ndarray
    wall: np.ndarray
    normal: np.ndarray
    r_i: np.ndarray
    k_n: np.ndarray
    k_s: np.ndarray
    g_b: np.ndarray
    g_t: np.ndarray
    eta_n: np.ndarray | None = None
    eta_s: np.ndarray | None = None
    eta_b: np.ndarray | None = None
    eta_t: np.ndarray | None = None

    def __post_init__(self) -> None:
        fill_dashpots(self, len(self.bead))

    def __len__(self) -> int:
        return len(self.bead)


def _check_walls(walls: Sequence[Wall] | None) -> tuple[Wall, ...]:
    if walls is None:
        return ()
    if isinstance(walls, Wall):
        return (walls,)
    walls = tuple(walls)
    bad = [type(w).__name__ for w in walls if not isinstance(w, Wall)]
    if bad:
        raise GranphonError(f"walls must be granphon.Wall objects, got {', '.join(bad)}")
    return walls


def find_wall_contacts(
    atoms: Atoms,
    walls: Sequence[Wall] | None,
    contact: ContactLaw,
    tolerance: float = 1e-3,
) -> WallContacts:
    """The beads touching each wall (centre at distance ``r_i`` within ``tolerance``).

    Raises
    ------
    GranphonError
        A wall that touches no bead, or a bead that overlaps a wall (its centre closer
        than ``r_i (1 - tolerance)``, or on the wrong side).
    """
    walls = _check_walls(walls)
    pos = atoms.get_positions()
    radius = np.asarray(atoms.arrays["diameter"], float) / 2
    beads, owners, laws = [], [], []
    for w, wall in enumerate(walls):  # a handful of walls: no per-bead loop
        dist = wall.distance(pos)
        gap = dist / radius - 1.0
        over = gap < -tolerance
        if np.any(over):
            b = int(np.flatnonzero(over)[0])
            raise GranphonError(
                f"bead {b} overlaps wall {w}: its centre is {dist[b]:.6g} m from the plane but "
                f"its radius is {radius[b]:.6g} m; move the wall (point) or the beads, or raise "
                "the contact tolerance"
            )
        touching = np.flatnonzero(np.abs(gap) <= tolerance)
        if not len(touching):
            raise GranphonError(
                f"wall {w} touches no bead (the nearest bead surface is {np.min(dist - radius):.6g}"
                " m away): put its point at one bead radius from the bead centres of the "
                "layer it supports"
            )
        if wall.substrate is not None:
            check_substrate_wall(wall, atoms.pbc, atoms.cell, w)
        beads.append(touching)
        owners.append(np.full(len(touching), w))
        laws.append(wall.contact or substrate_partner(contact, wall.substrate))
    if not walls:
        empty = np.zeros(0)
        return WallContacts(np.zeros(0, int), np.zeros(0, int), np.zeros((0, 3)), *(5 * [empty]))
    bead = np.concatenate(beads)
    wall = np.concatenate(owners)
    normal = -np.stack([walls[w].normal for w in wall])
    r_i = radius[bead]
    stiff = [np.zeros(len(bead)) for _ in range(8)]
    mass = bead_mass(atoms)[bead]
    for w, law in enumerate(laws):
        sel = wall == w
        eta = law_dashpots(law, law.wall_dashpots(r_i[sel], mass[sel]), int(sel.sum()))
        for out, value in zip(stiff, [*law.wall_stiffness(r_i[sel]), *eta], strict=True):
            out[sel] = value
    return WallContacts(bead, wall, normal, r_i, *stiff)


def wall_blocks(wc: WallContacts, damping: bool = False) -> np.ndarray:
    """On-site blocks (W, 6, 6) of the bead-wall contacts: the ``H_ii`` of
    :func:`granphon.contacts.contact_blocks` (which does not depend on the partner's
    radius), of the springs (force constants, N/m, N, N m/rad) or with ``damping`` of the
    dashpots (N s/m, N s, N m s/rad)."""
    names = ("eta_n", "eta_s", "eta_b", "eta_t") if damping else ("k_n", "k_s", "g_b", "g_t")
    H_ii, _ = contact_blocks(wc.normal, wc.r_i, wc.r_i, *(getattr(wc, n) for n in names))
    return H_ii
