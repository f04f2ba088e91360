"""The relaxation procedure of :func:`granphon.statics.relax`, step by step.

1. *Settle* (:func:`settle`): L-BFGS-B on every bead and the cell
   (:func:`granphon.minimise.lbfgs`); beads left on a saddle (squeezed between opposite
   contacts, or in a plane of contacts, :func:`granphon.rattlers.saddle_beads`) are
   moved off it by :data:`~granphon.rattlers.KICK` overlaps and, with their neighbours
   (everything else fixed, :func:`settle_near`), settle again, until none is left.
2. *Rattlers out* (:func:`relax_network`): the beads that are not held
   (:func:`granphon.rattlers.held_beads`) leave the network (``"keep"``, ``"remove"``)
   or are pinned where they are (``"pin"``: they keep their contacts, which push on the
   others like walls), and their neighbours settle again (:func:`settle_near`), until
   every moving bead is held;
   or, when the last Newton polish had brought the forces within :data:`NEAR` of the
   mean contact force, the rest is polished again at once (a few rattlers leaving a
   nearly balanced network disturb it locally: Newton needs a handful of steps where
   L-BFGS would start over).
3. *Polish*: Newton steps (:func:`granphon.minimise.newton`) on the held beads and the
   cell, to a residual force of ``1e-12`` of the mean contact force; while a bead is not
   held (frozen along its free directions, its force cannot balance) only to
   :data:`~granphon.minimise.LOOSE_TOL`, then step 2 again.  A polish that stalls (a
   contact opening and closing from step to step) is followed by :func:`untangle` (the
   beads that carry the residual settle on their own) and, if that is not enough, a
   settle of all, each with a second polish.
4. *Rattlers back* (``"keep"``): the rattlers return and each minimises the energy of
   its own contacts with everything else fixed (its cage): in a cage with room the
   minimum is zero, no overlap, so the rattler carries no force and the balance of the
   others is untouched.  A rattler squeezed in a cage narrower than itself keeps an
   overlap; :func:`granphon.statics.relax` leaves such contacts out of the network and
   reports their largest force (``Equilibrium.dropped_force``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import GranphonError
from .hertz_network import enthalpy_gradient
from .minimise import NeighbourCache, Problem, lbfgs, newton
from .rattlers import KICK, held_beads, saddle_beads

__all__ = ["Outcome", "settle", "settle_near", "untangle", "relax_network", "MAX_ROUNDS"]

#: Most rounds of "take the rattlers out, settle (or polish) again".
MAX_ROUNDS = 20
#: Residual (of the mean contact force) below which a Newton polish has converged;
#: above it, the polish is repeated after an L-BFGS settling.
CONVERGED = 1e-11
#: Largest fraction of the free beads that :func:`settle_near` settles alone; above it,
#: or with at most :data:`SMALL` free beads (where settling all costs little), all of
#: them settle.
LOCAL = 0.25
SMALL = 1000
#: Most L-BFGS iterations of a local settling (it only needs to come near: held at its
#: rim, it creeps on for thousands of iterations before its enthalpy stalls).
LOCAL_ITERATIONS = 300
#: Residual of a Newton polish below which, once the rattlers it leaves are taken out,
#: the rest is polished again at once; above it, the rest settles (L-BFGS) first.
NEAR = 1e-4
#: Most rounds of "kick the beads on saddles, settle again" (first settling, and when
#: the rattlers are put back; once after each removal of rattlers).
KICKS = 3


@dataclass(frozen=True)
class Outcome:
    """SI variables of the equilibrium, the beads in the network (``present``), the
    pinned ones, the rattlers (not held) and the cache of candidate contacts."""

    x: np.ndarray
    present: np.ndarray
    pinned: np.ndarray
    rattlers: np.ndarray
    cache: NeighbourCache


def settle(
    problem: Problem,
    cache: NeighbourCache,
    x: np.ndarray,
    free: np.ndarray,
    rng: np.random.Generator,
    progress: bool = False,
    cell: bool = True,
    gtol: float = 1e-9,
    kicks: int = 0,
    around: np.ndarray | None = None,
) -> np.ndarray:
    """L-BFGS-B on the ``free`` beads (and the cell if ``cell``), or only ``around``
    (bool (n,)) the given beads (:func:`settle_near`), kicking beads off saddles up to
    ``kicks`` times (after each kick, the kicked beads and their neighbours settle
    again)."""
    if around is None:
        x = lbfgs(problem, cache, x, free, cell=cell, gtol=gtol, progress=progress)
    else:
        x = settle_near(problem, cache, x, around, free, gtol, progress, cell)
    for attempt in range(kicks + 1):
        u, eps = problem.split(x)
        net = cache.get(x)
        loose = free & ~held_beads(net, u, eps, pinned=~free & cache.present)
        saddle, direction = saddle_beads(net, u, eps, loose)
        if not saddle.any():
            return x
        sign = rng.choice([-1.0, 1.0], int(saddle.sum()))
        moves = x[: 3 * problem.n_beads].reshape(-1, 3)
        moves[saddle] += KICK * problem.length * sign[:, None] * direction[saddle]
        if attempt < kicks:
            x = settle_near(problem, cache, x, saddle, free, gtol, progress, cell)
    return x


def settle_near(
    problem: Problem,
    cache: NeighbourCache,
    x: np.ndarray,
    beads: np.ndarray,
    free: np.ndarray,
    gtol: float = 1e-9,
    progress: bool = False,
    cell: bool = True,
) -> np.ndarray:
    """L-BFGS-B on ``beads`` (bool (n,)) and their candidate-contact partners, of the
    ``free`` ones, everything else (and the cell) fixed: after a local change (beads
    kicked off saddles, rattlers taken out) only the neighbourhood moves much, and the
    Newton polish that follows moves the rest.  Where the neighbourhood is more than
    :data:`LOCAL` of the free beads, or the packing small (:data:`SMALL`), every free bead
    settles (and the cell if ``cell``), as it costs little more."""
    local = neighbourhood(cache, x, beads) & free
    if free.sum() <= SMALL or local.sum() > LOCAL * free.sum():
        return lbfgs(problem, cache, x, free, cell=cell, gtol=gtol, progress=progress)
    return _settle_local(problem, cache, x, local, gtol, LOCAL_ITERATIONS, progress)


def _settle_local(problem, cache, x, local, gtol, maxiter, progress):
    """L-BFGS-B on the ``local`` beads alone (their contacts only; the rest and the cell
    fixed)."""
    if not local.any():
        return x
    present, focus = cache.present, cache.focus
    cache.select(present, focus=local)
    x = lbfgs(problem, cache, x, local, False, gtol, maxiter, progress)
    cache.select(present, focus)
    return x


def untangle(
    problem: Problem, cache: NeighbourCache, x: np.ndarray, free: np.ndarray, progress: bool
) -> np.ndarray:
    """After a Newton polish that stalled (a contact on the verge, opening and closing
    from step to step): the beads that carry the residual force (above ``1e-2`` of the
    largest) and their neighbours settle on their own to ``1e-13`` of the mean contact
    force.  A small local enthalpy keeps its digits where the whole packing's is lost in
    round-off, and quasi-Newton steps do not cycle at the contact's kink."""
    net = cache.get(x)
    u, eps = problem.split(x)
    _, gu, _ = enthalpy_gradient(net, u, eps, problem.pressure or 0.0)
    force = np.linalg.norm(gu, axis=1) * free
    worst = force > 1e-2 * force.max()
    local = neighbourhood(cache, x, worst) & free
    return _settle_local(problem, cache, x, local, 1e-13, 10 * LOCAL_ITERATIONS, progress)


def neighbourhood(cache: NeighbourCache, x: np.ndarray, beads: np.ndarray) -> np.ndarray:
    """``beads`` (bool (n,)) and their partners in the candidate contacts at ``x``."""
    net = cache.get(x)
    touch = beads[net.i] | beads[net.j]
    near = beads.copy()
    near[net.i[touch]] = near[net.j[touch]] = True
    return near


def _unheld(problem, cache, x, present, pinned) -> np.ndarray:
    """The beads of the packing, not pinned, that the network at ``x`` does not hold."""
    u, eps = problem.split(x)
    return present & ~pinned & ~held_beads(cache.get(x), u, eps, pinned=pinned)


def relax_network(problem: Problem, policy: str, progress: bool = False) -> Outcome:
    """Steps 1-4 of the module docstring for the rattler policy ``policy``."""
    n = problem.n_beads
    cache = NeighbourCache(problem)
    rng = np.random.default_rng(0)
    present, pinned = np.ones(n, bool), np.zeros(n, bool)
    x = settle(problem, cache, problem.start, present, rng, progress, kicks=KICKS)
    settled = True  # x comes from L-BFGS since the last change of the network
    untangled = False  # the beads of a stalled polish settled since that change
    res = np.inf  # residual of the last Newton polish
    for _ in range(MAX_ROUNDS):
        out = _unheld(problem, cache, x, present, pinned)
        if not out.any():
            x, res = newton(problem, cache, x, present & ~pinned, progress=progress)
            out = _unheld(problem, cache, x, present, pinned)
            if not out.any() and res >= CONVERGED and not untangled:
                x, untangled = untangle(problem, cache, x, present & ~pinned, progress), True
                continue  # and polish again
            if not out.any() and (res < CONVERGED or settled):
                break  # balanced (or as balanced as the minimisers get)
            if not out.any():  # Newton stalled: settle, then polish again
                x = settle(problem, cache, x, present & ~pinned, rng, progress, kicks=0)
                settled = True
                continue
        around = neighbourhood(cache, x, out)  # before the rattlers' contacts go
        if policy == "pin":
            pinned |= out
        else:
            present &= ~out
            cache.select(present)
        if not (present & ~pinned).any():
            raise GranphonError(
                "the packing does not hold together: every bead became a rattler (too few "
                "compressed contacts to hold any bead); raise the pressure, compress the "
                "cell, or lower the size spread"
            )
        untangled = False
        settled = res >= NEAR  # near a balance: the rest is polished again at once
        if settled:  # far from it: the rattlers' neighbours settle first
            x = settle(problem, cache, x, present & ~pinned, rng, progress, around=around)
        res = np.inf
    rattlers = pinned if policy == "pin" else ~present
    if policy == "keep" and rattlers.any():
        x = _place_rattlers(problem, cache, x, rattlers, rng, progress)
        present = np.ones(n, bool)
    cache.select(present)
    return Outcome(x, present, pinned, rattlers, cache)


def _place_rattlers(
    problem: Problem,
    cache: NeighbourCache,
    x: np.ndarray,
    rattlers: np.ndarray,
    rng: np.random.Generator,
    progress: bool,
) -> np.ndarray:
    """Step 4: the rattlers minimise the energy of their own contacts, everything else
    fixed (kicked off saddles: squeezed between two opposite neighbours a rattler
    slides out sideways)."""
    cache.select(np.ones(problem.n_beads, bool), focus=rattlers)
    return settle(problem, cache, x, rattlers, rng, progress, cell=False, gtol=1e-12, kicks=KICKS)
