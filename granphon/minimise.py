"""Minimising the Hertz enthalpy of a packing: L-BFGS-B, then a Newton polish.

The enthalpy and its derivatives are :mod:`granphon.hertz_network`'s.  Two stages:

1. :func:`lbfgs`: :func:`scipy.optimize.minimize` (L-BFGS-B, analytic gradient) in
   well-scaled variables (displacements in units of the typical overlap ``ell``, strain
   in units of ``ell / (a sqrt(n))`` so that its curvature matches a bead's, enthalpy in
   units of ``f ell``) until the largest residual force is ``1e-3`` of the typical
   contact force.  Far from the minimum a quasi-Newton method is robust: contacts close
   and open as they like.
2. :func:`newton`: full Newton steps with the exact sparse Hessian
   (:func:`scipy.sparse.linalg.spsolve`, or conjugate gradients with a block-Jacobi
   preconditioner for large packings), a backtracking line search on the residual
   force (the enthalpy change near the minimum, ``1e-20`` of it, is below round-off)
   and a Levenberg shift on the beads that are not held (rattlers), down to a residual
   force of ``1e-11`` of the mean contact force.  One held bead is fixed: a periodic
   packing can translate freely.

Candidate contacts come from :class:`NeighbourCache`, a Verlet list (surface gap below
``margin``) rebuilt whenever the beads may have moved by more than the margin allows.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.optimize import minimize
from scipy.sparse.linalg import LinearOperator, cg, spsolve
from tqdm.auto import tqdm

from .hertz_network import (
    Network,
    contact_state,
    enthalpy_gradient,
    hessian,
    make_network,
    strain_matrix,
)

__all__ = ["Problem", "NeighbourCache", "lbfgs", "newton", "held_beads", "kick_saddles"]

#: Curvature (in units of a typical bead stiffness) below which a direction of a bead
#: that is not held counts as free (:func:`_loose_correction`).
LOOSE = 1e-4
#: Curvature given to those free directions: the step does not move along them.
FROZEN = 1e8
#: How far a bead on a saddle is moved off it, in typical overlaps (:func:`kick_saddles`).
KICK = 2.0
#: Number of degrees of freedom above which the Newton step uses conjugate gradients.
DIRECT_MAX = 60000


@dataclass
class Problem:
    """The reference packing, the material, the pressure and the variable scales.

    ``pressure`` None: fixed cell (variables ``u`` only); else the cell strain is a
    variable too.  ``length`` (m) and ``force`` (N) are the typical overlap and
    contact force that scale the variables.
    """

    positions: np.ndarray
    cell: np.ndarray
    radius: np.ndarray
    modulus: float
    pressure: float | None
    margin: float
    length: float
    force: float
    strain_scale: float = field(init=False)
    start: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        n = len(self.positions)
        self.strain_scale = self.length / (2 * self.radius.mean() * np.sqrt(n))
        self.start = np.zeros(self.size)

    @property
    def n_beads(self) -> int:
        return len(self.positions)

    @property
    def size(self) -> int:
        return 3 * self.n_beads + (0 if self.pressure is None else 6)

    @property
    def scale(self) -> np.ndarray:
        """SI variable = ``scale`` x scaled variable, (size,)."""
        s = np.full(self.size, self.length)
        s[3 * self.n_beads :] = self.strain_scale
        return s

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """SI variables ``x`` -> displacements (n, 3) m and strain (6,) or None."""
        n3 = 3 * self.n_beads
        return x[:n3].reshape(-1, 3), (None if self.pressure is None else x[n3:])


class NeighbourCache:
    """The candidate contacts, rebuilt when the beads may have left the margin."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.built_at: np.ndarray | None = None
        self.network: Network | None = None
        self.rebuilds = 0

    def get(self, x: np.ndarray) -> Network:
        """A network holding every pair that touches at SI variables ``x``."""
        pb = self.problem
        if self.built_at is None or self._moved(x) > pb.margin:
            u, eps = pb.split(x)
            F = np.eye(3) if eps is None else np.eye(3) + strain_matrix(eps)
            now = (pb.positions + u) @ F.T
            built = make_network(now, pb.cell @ F.T, pb.radius, pb.modulus, pb.margin)
            # the same pairs, with their branch vectors in the reference frame
            ref = pb.positions[built.j] + built.shift @ pb.cell - pb.positions[built.i]
            self.network = Network(
                built.i,
                built.j,
                built.shift,
                ref,
                built.reach,
                built.prefactor,
                pb.n_beads,
                abs(float(np.linalg.det(pb.cell))),
            )
            self.built_at = x.copy()
            self.rebuilds += 1
        return self.network

    def _moved(self, x: np.ndarray) -> float:
        """Bound (m) on how much any pair's surface gap changed since the build."""
        pb = self.problem
        du, de = pb.split(x - self.built_at)
        move = 2.0 * float(np.sqrt(np.einsum("na,na->n", du, du).max()))
        if de is not None:
            move += float(np.abs(de).sum()) * 2.0 * (4.0 * pb.radius.max() + pb.margin)
        return 2.0 * move  # and the strain itself stretches the displacements a little


def _objective(problem: Problem, cache: NeighbourCache):
    s = problem.scale
    unit = problem.force * problem.length

    def fun(y: np.ndarray) -> tuple[float, np.ndarray]:
        x = y * s
        u, eps = problem.split(x)
        net = cache.get(x)
        h, gu, ge = enthalpy_gradient(net, u, eps, problem.pressure or 0.0)
        g = gu.ravel() if ge is None else np.concatenate([gu.ravel(), ge])
        return h / unit, g * s / unit

    return fun


def lbfgs(
    problem: Problem,
    cache: NeighbourCache,
    x0: np.ndarray,
    gtol: float = 1e-3,
    maxiter: int = 20000,
    progress: bool = False,
) -> np.ndarray:
    """Stage 1: L-BFGS-B from SI variables ``x0`` until the largest scaled gradient
    component (a residual force in units of ``problem.force``) is below ``gtol``."""
    fun = _objective(problem, cache)
    bar = tqdm(total=maxiter, desc="relax (L-BFGS)", disable=not progress, leave=False)
    result = minimize(
        fun,
        x0 / problem.scale,
        jac=True,
        method="L-BFGS-B",
        callback=lambda *_: bar.update(1),
        options={"maxiter": maxiter, "gtol": gtol, "ftol": 0.0, "maxcor": 30},
    )
    bar.close()
    return result.x * problem.scale


def _contact_blocks(net: Network, x_u: np.ndarray, eps: np.ndarray | None) -> tuple:
    """Compressed contacts: bead indices, and each one's stiffness on a bead,
    ``k n n - (f/|D|)(1 - n n)`` flattened to (C, 9) (N/m)."""
    s = contact_state(net, *net.branch(x_u, eps)[1:])
    on = s.overlap > 0
    n = s.normal[on]
    nn = n[:, :, None] * n[:, None, :]
    A = s.stiffness[on, None, None] * nn - (s.force[on] / s.distance[on])[:, None, None] * (
        np.eye(3) - nn
    )
    return net.i[on], net.j[on], A.reshape(-1, 9)


def _bead_blocks(n_beads: int, i, j, A, use) -> tuple[np.ndarray, np.ndarray]:
    """Each bead's own 3x3 stiffness (n, 3, 3) from the contacts ``use``, and their count."""
    count = np.bincount(i[use], minlength=n_beads) + np.bincount(j[use], minlength=n_beads)
    local = np.zeros((n_beads, 9))
    for c in range(9):
        local[:, c] = np.bincount(i[use], A[use, c], n_beads) + np.bincount(
            j[use], A[use, c], n_beads
        )
    return local.reshape(-1, 3, 3), count


def held_beads(
    net: Network, x_u: np.ndarray, eps: np.ndarray | None, pinned: np.ndarray | None = None
) -> np.ndarray:
    """Which beads are held (bool (n,)): at least 4 compressed contacts with held (or
    ``pinned``, fixed) beads whose stiffness on the bead, ``sum k n n - (f/|D|)(1 - n n)``,
    is positive definite (smallest eigenvalue above ``1e-6`` of the largest).  Iterated,
    since a bead that leans only on rattlers is a rattler too.  Pinned beads count as
    held."""
    i, j, A = _contact_blocks(net, x_u, eps)
    pinned = np.zeros(net.n_beads, bool) if pinned is None else pinned
    held = np.ones(net.n_beads, bool)
    while True:
        local, count = _bead_blocks(net.n_beads, i, j, A, held[i] & held[j] & (i != j))
        w = np.linalg.eigvalsh(local)
        now = held & (((count >= 4) & (w[:, 0] > 1e-6 * np.abs(w[:, 2]))) | pinned)
        if np.array_equal(now, held):
            return held
        held = now


def kick_saddles(
    problem: Problem, cache: NeighbourCache, x: np.ndarray, rng: np.random.Generator
) -> np.ndarray | None:
    """Beads that are not held and sit on a saddle (their own stiffness has a negative
    eigenvalue: squeezed between opposite contacts, or in a plane of contacts, where
    the transverse force vanishes by symmetry and no gradient method leaves) are moved
    by :data:`KICK` typical overlaps along that eigenvector (random sign).  Returns the
    kicked SI variables, or None when no bead sits on a saddle."""
    u, eps = problem.split(x)
    net = cache.get(x)
    i, j, A = _contact_blocks(net, u, eps)
    local, _ = _bead_blocks(net.n_beads, i, j, A, i != j)
    w, v = np.linalg.eigh(local)
    scale = np.abs(w[:, 2]).max(initial=0.0)
    saddle = ~held_beads(net, u, eps) & (w[:, 0] < -1e-9 * scale)
    if not saddle.any():
        return None
    sign = rng.choice([-1.0, 1.0], int(saddle.sum()))
    out = x.copy()
    moves = out[: 3 * net.n_beads].reshape(-1, 3)
    moves[saddle] += KICK * problem.length * sign[:, None] * v[saddle, :, 0]
    return out


def _solve(H: sp.csr_matrix, rhs: np.ndarray) -> np.ndarray:
    """``H^-1 rhs``: direct for small systems, block-Jacobi CG for large ones."""
    if H.shape[0] <= DIRECT_MAX:
        return spsolve(H.tocsc(), rhs)
    d = H.diagonal()
    pre = LinearOperator(H.shape, matvec=lambda v: v / d)
    out, _ = cg(H, rhs, M=pre, rtol=1e-10, maxiter=5000)
    return out


def _residual(problem: Problem, net: Network, x: np.ndarray, free: np.ndarray) -> float:
    """Largest residual (force on a free bead, or ``|P - p I| V / |D|`` for the cell) in
    units of the current mean contact force."""
    u, eps = problem.split(x)
    _, gu, ge = enthalpy_gradient(net, u, eps, problem.pressure or 0.0)
    f = contact_state(net, *net.branch(u, eps)[1:]).force
    mean = f[f > 0].mean() if np.any(f > 0) else problem.force
    res = float(np.abs(gu[free]).max(initial=0.0))
    if ge is not None:  # strain gradient ~ V (p - P): compare with (contacts) x |D| x force
        res = max(res, float(np.abs(ge).max()) / (len(f) * 2 * problem.radius.mean()))
    return res / mean


def newton(
    problem: Problem,
    cache: NeighbourCache,
    x: np.ndarray,
    free: np.ndarray,
    tol: float = 1e-12,
    maxiter: int = 60,
    progress: bool = False,
) -> tuple[np.ndarray, float]:
    """Stage 2: Newton steps on the beads marked ``free`` (bool (n,)) and the cell,
    until the residual (:func:`_residual`) is below ``tol``.  Returns the SI variables
    and the last residual."""
    s = problem.scale
    fun = _objective(problem, cache)
    net = cache.get(x)
    res = _residual(problem, net, x, free)
    bar = tqdm(total=maxiter, desc="relax (Newton)", disable=not progress, leave=False)
    for _ in range(maxiter):
        if res < tol:
            break
        net = cache.get(x)
        u, eps = problem.split(x)
        held = held_beads(net, u, eps, pinned=~free) & free
        dof = _free_dofs(problem, free, held)
        H = hessian(net, u, eps, problem.pressure or 0.0)
        H = (H.multiply(s[:, None]).multiply(s[None, :]) / (problem.force * problem.length)).tocsr()
        H = H + _loose_correction(problem, H, free & ~held)
        _, g = fun(x / s)
        step = np.zeros_like(x)
        step[dof] = -_solve(H[dof][:, dof], g[dof])
        x, res = _line_search(problem, fun, cache, x, _clip(problem, step), free, res)
        bar.update(1)
    bar.close()
    return x, res


def _free_dofs(problem: Problem, free: np.ndarray, held: np.ndarray) -> np.ndarray:
    """Indices of the variables Newton moves: every free bead but one held bead (the
    translation gauge), and the strain."""
    mask = np.repeat(free, 3)
    anchor = np.flatnonzero(held)
    if len(anchor):
        mask[3 * anchor[0] : 3 * anchor[0] + 3] = False
    if problem.pressure is not None:
        mask = np.concatenate([mask, np.ones(6, bool)])
    return np.flatnonzero(mask)


def _loose_correction(problem: Problem, H: sp.csr_matrix, loose: np.ndarray) -> sp.csr_matrix:
    """Block-diagonal correction (scaled units) for the beads that are not held: in the
    eigenbasis of such a bead's own 3x3 block every eigenvalue ``lambda`` becomes
    ``max(|lambda|, LOOSE typical)`` (a saddle-free Newton step).  Along its stiff
    directions the bead takes a Newton step (a rattler leaving its last contacts);
    across a pair of opposite contacts, whose geometric stiffness ``-f/|D|`` makes the
    bead sit on a saddle, the step leaves the saddle instead of converging to it."""
    n = problem.n_beads
    beads = np.flatnonzero(loose)
    if not len(beads):
        return sp.csr_matrix(H.shape)
    a, b = np.divmod(np.arange(9), 3)
    rows = (3 * beads[:, None] + a[None]).ravel()
    cols = (3 * beads[:, None] + b[None]).ravel()
    blocks = np.asarray(H[rows, cols]).reshape(-1, 3, 3)
    d = H.diagonal()[: 3 * n]
    typical = float(np.median(d[d > 0])) if np.any(d > 0) else 1.0
    w, v = np.linalg.eigh(blocks)
    extra = np.where(w < LOOSE * typical, FROZEN * typical - w, 0.0)
    corr = np.einsum("bij,bj,bkj->bik", v, extra, v)
    return sp.coo_matrix((corr.ravel(), (rows, cols)), shape=H.shape).tocsr()


def _clip(problem: Problem, step: np.ndarray, cap: float = 1.0) -> np.ndarray:
    """The scaled Newton step with each bead's move (and each strain component) capped
    at ``cap`` typical overlaps: a bead that is not held has no curvature along its free
    directions, and must not jump into its neighbours."""
    n3 = 3 * problem.n_beads
    moves = step[:n3].reshape(-1, 3)
    norm = np.linalg.norm(moves, axis=1)
    factor = np.minimum(1.0, cap / np.maximum(norm, 1e-300))
    out = step.copy()
    out[:n3] = (moves * factor[:, None]).ravel()
    out[n3:] = np.clip(step[n3:], -cap, cap)
    return out


def _line_search(problem, fun, cache, x, step, free, res):
    """``x + alpha step`` (``step`` scaled), alpha halved from 1 to 1/64: while the
    predicted enthalpy decrease is resolvable (above ``1e-10`` of the enthalpy), the
    first that lowers the enthalpy (Armijo); below, the first that lowers the residual
    force (the enthalpy change is lost in round-off); else the trial of least residual."""
    s = problem.scale
    h0, g = fun(x / s)
    slope = float(g @ step)
    energy = -slope > 1e-10 * (abs(h0) + 1.0)
    best = (np.inf, x)
    for alpha in 2.0 ** -np.arange(7):
        trial = x + alpha * step * s
        new = _residual(problem, cache.get(trial), trial, free)
        if energy and fun(trial / s)[0] <= h0 + 1e-4 * alpha * slope:
            return trial, new
        if not energy and new < res:
            return trial, new
        best = min(best, (new, trial), key=lambda t: t[0])
    return best[1], best[0]
