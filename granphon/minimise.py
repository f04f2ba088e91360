"""Minimising the Hertz enthalpy of a packing: L-BFGS-B, then a Newton polish.

The enthalpy and its derivatives are :mod:`granphon.hertz_network`'s.  Two stages,
each on a chosen set of *free* beads (the others stay where they are):

1. :func:`lbfgs`: :func:`scipy.optimize.minimize` (L-BFGS-B, analytic gradient) in
   well-scaled variables (displacements in units of the typical overlap ``ell``, strain
   in units of ``ell / (a sqrt(n))`` so that its curvature matches a bead's, enthalpy in
   units of ``f ell``).  Far from the minimum a quasi-Newton method is robust: contacts
   close and open as they like.  It stops where the enthalpy change is lost in
   round-off.
2. :func:`newton`: Newton steps with the exact sparse Hessian
   (:func:`scipy.sparse.linalg.spsolve`, or conjugate gradients with a Jacobi
   preconditioner for large packings) and a backtracking line search (on the enthalpy
   while its change is resolvable, then on the residual force), to a residual force of
   ``1e-12`` of the mean contact force (``1e-4`` while a bead is not held).  One free
   bead is fixed (a periodic packing can translate freely); a bead that is not held
   (:mod:`granphon.rattlers`) does not move along its free directions.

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
from .rattlers import held_beads

__all__ = ["Problem", "NeighbourCache", "lbfgs", "newton", "residual"]

#: Curvature (in units of a typical bead stiffness) below which a direction of a bead
#: that is not held counts as free: the Newton step does not move the bead along it.
LOOSE = 1e-4
#: Residual force (of the mean contact force) to which :func:`newton` polishes.
TOL = 1e-12
#: Residual to which :func:`newton` polishes while some free bead is not held: the
#: caller then takes such beads out (their contacts no longer push on the others) and
#: polishes again.
LOOSE_TOL = 1e-4
#: Number of variables above which the Newton step uses conjugate gradients.
DIRECT_MAX = 2000


@dataclass
class Problem:
    """The reference packing, the material, the pressure and the variable scales.

    ``pressure`` None: fixed cell (variables ``u`` only); else the cell strain is a
    variable too.  ``length`` (m) and ``force`` (N) are the typical overlap and
    contact force that scale the variables; ``start`` the starting SI variables.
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

    def dofs(self, free: np.ndarray, cell: bool = True) -> np.ndarray:
        """Indices of the variables of the ``free`` beads (bool (n,)), and of the strain
        if ``cell`` and the cell relaxes."""
        mask = np.repeat(free, 3)
        if self.pressure is not None:
            mask = np.concatenate([mask, np.full(6, cell)])
        return np.flatnonzero(mask)


class NeighbourCache:
    """The candidate contacts, rebuilt when the beads may have left the margin.

    ``present`` (bool (n,)): beads in the packing (pairs need both); ``focus`` (bool
    (n,) or None): if set, only pairs with at least one bead in it.
    """

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.built_at: np.ndarray | None = None
        self.network: Network | None = None
        self.present = np.ones(problem.n_beads, bool)
        self.focus: np.ndarray | None = None

    def select(self, present: np.ndarray, focus: np.ndarray | None = None) -> None:
        """Use only the pairs of ``present`` beads (touching ``focus`` if given)."""
        self.present, self.focus, self.built_at = present.copy(), focus, None

    def get(self, x: np.ndarray) -> Network:
        """A network holding every selected pair that may touch at SI variables ``x``."""
        pb = self.problem
        if self.built_at is None or self._moved(x) > pb.margin:
            u, eps = pb.split(x)
            F = np.eye(3) if eps is None else np.eye(3) + strain_matrix(eps)
            now = (pb.positions + u) @ F.T
            built = make_network(now, pb.cell @ F.T, pb.radius, pb.modulus, pb.margin)
            keep = self.present[built.i] & self.present[built.j]
            if self.focus is not None:
                keep &= self.focus[built.i] | self.focus[built.j]
            i, j, shift = built.i[keep], built.j[keep], built.shift[keep]
            # the same pairs, with their branch vectors in the reference frame
            ref = pb.positions[j] + shift @ pb.cell - pb.positions[i]
            volume = abs(float(np.linalg.det(pb.cell)))
            self.network = Network(
                i, j, shift, ref, built.reach[keep], built.prefactor[keep], pb.n_beads, volume
            )
            self.built_at = x.copy()
        return self.network

    def _moved(self, x: np.ndarray) -> float:
        """Bound (m) on how much any pair's surface gap changed since the build."""
        pb = self.problem
        du, de = pb.split(x - self.built_at)
        move = 2.0 * float(np.sqrt(np.einsum("na,na->n", du, du).max()))
        if de is not None:
            move += float(np.abs(de).sum()) * 2.0 * (4.0 * pb.radius.max() + pb.margin)
        return 2.0 * move  # and the strain itself stretches the displacements a little


def _objective(problem: Problem, cache: NeighbourCache, x0: np.ndarray, dof: np.ndarray):
    """Scaled enthalpy and gradient as a function of the scaled variables ``dof``, the
    others as in ``x0``.  The ``p V`` term counts only when the strain is free."""
    s = problem.scale[dof]
    unit = problem.force * problem.length
    cell_free = problem.pressure is not None and 3 * problem.n_beads in dof
    pressure = problem.pressure if cell_free else 0.0

    def fun(y: np.ndarray) -> tuple[float, np.ndarray]:
        x = x0.copy()
        x[dof] = y * s
        u, eps = problem.split(x)
        h, gu, ge = enthalpy_gradient(cache.get(x), u, eps, pressure)
        g = gu.ravel() if ge is None else np.concatenate([gu.ravel(), ge])
        return h / unit, g[dof] * s / unit

    return fun


def lbfgs(
    problem: Problem,
    cache: NeighbourCache,
    x0: np.ndarray,
    free: np.ndarray,
    cell: bool = True,
    gtol: float = 1e-9,
    maxiter: int = 5000,
    progress: bool = False,
) -> np.ndarray:
    """L-BFGS-B on the ``free`` beads (and the cell if ``cell``) from SI variables
    ``x0``, until the largest scaled gradient component (a residual force in units of
    ``problem.force``) is below ``gtol`` or the enthalpy stops decreasing."""
    dof = problem.dofs(free, cell)
    fun = _objective(problem, cache, x0, dof)
    bar = tqdm(total=maxiter, desc="relax (L-BFGS)", disable=not progress, leave=False)
    result = minimize(
        fun,
        x0[dof] / problem.scale[dof],
        jac=True,
        method="L-BFGS-B",
        callback=lambda *_: bar.update(1),
        options={
            "maxiter": maxiter,
            "maxfun": 2 * maxiter,
            "gtol": gtol,
            "ftol": 0.0,
            "maxcor": 30,
        },
    )
    bar.close()
    out = x0.copy()
    out[dof] = result.x * problem.scale[dof]
    return out


def residual(problem: Problem, net: Network, x: np.ndarray, free: np.ndarray) -> float:
    """Largest residual in units of the mean contact force: the net force on a free
    bead, or (cell) ``|p V I - sum f n D| / (sum |D|)``, a force per contact."""
    u, eps = problem.split(x)
    _, gu, ge = enthalpy_gradient(net, u, eps, problem.pressure or 0.0)
    state = contact_state(net, *net.branch(u, eps)[1:])
    on = state.force > 0
    mean = state.force[on].mean() if on.any() else problem.force
    res = float(np.abs(gu[free]).max(initial=0.0))
    if ge is not None and on.any():
        res = max(res, float(np.abs(ge).max()) / float(state.distance[on].sum()))
    return res / mean


def newton(
    problem: Problem,
    cache: NeighbourCache,
    x: np.ndarray,
    free: np.ndarray,
    tol: float = TOL,
    maxiter: int = 60,
    progress: bool = False,
) -> tuple[np.ndarray, float]:
    """Newton steps on the ``free`` beads (bool (n,)) and the cell, until the residual
    (:func:`residual`) of the held free beads is below ``tol``, or below
    :data:`LOOSE_TOL` while some free bead is not held (such a bead is frozen along its
    free directions and its force cannot balance: the caller takes it out and calls
    again), or until three steps in a row fail to lower the best residual by a tenth (a
    contact opening and closing from step to step; the best iterate is kept).  Returns
    the SI variables and their residual (of the held free beads)."""
    s = problem.scale
    best, stalled, kept = np.inf, 0, x
    bar = tqdm(total=maxiter, desc="relax (Newton)", disable=not progress, leave=False)
    for count in range(maxiter + 1):
        net = cache.get(x)
        u, eps = problem.split(x)
        held = held_beads(net, u, eps, pinned=~free) & free
        res = residual(problem, net, x, held)
        if res < (tol if held.sum() == free.sum() else max(tol, LOOSE_TOL)) or count == maxiter:
            break
        stalled = 0 if res < 0.9 * best else stalled + 1
        if res < best:
            best, kept = res, x
        if stalled >= 3:
            x, res = kept, best
            break
        # fix one held bead against the free translation, unless a pinned bead does
        anchor = np.flatnonzero(held)[:1] if not (cache.present & ~free).any() else []
        moving = free.copy()
        moving[anchor] = False
        dof = problem.dofs(moving)
        H = _scaled(problem, hessian(net, u, eps, problem.pressure or 0.0))
        if (free & ~held).any():
            H = H + _loose_correction(problem, H, free & ~held)
        fun = _objective(problem, cache, x, dof)
        h0, g = fun(x[dof] / s[dof])
        step = -_solve(H, dof, g, rtol=min(1e-3, 1e-2 * res))
        x = _line_search(problem, fun, cache, x, dof, step, (h0, g), held, res)[0]
        bar.update(1)
    bar.close()
    return x, res


def _scaled(problem: Problem, H: sp.csr_matrix) -> sp.csr_matrix:
    """The SI Hessian ``H`` in the scaled variables (``s_a s_b H_ab / (force length)``,
    :attr:`Problem.scale`), in place: ``length / force`` throughout, and the strain rows
    and columns once more by ``strain_scale / length`` each."""
    H = H.tocsr()
    H.data *= problem.length / problem.force
    if problem.pressure is not None:
        n3, ratio = 3 * problem.n_beads, problem.strain_scale / problem.length
        H.data[H.indptr[n3] :] *= ratio
        H.data[H.indices >= n3] *= ratio
    return H


def _solve(H: sp.csr_matrix, dof: np.ndarray, rhs: np.ndarray, rtol: float = 1e-12) -> np.ndarray:
    """``H_dd^-1 rhs`` on the variables ``dof`` of ``H`` (the others held fixed): direct
    for small systems, else conjugate gradients to relative residual ``rtol`` with a
    block-Jacobi preconditioner (the inverse 3x3 diagonal blocks: one per bead, and the
    strain's six rows, when present, as two more), on ``H`` itself with the fixed
    variables gathered out of each product (no sliced copy of ``H``)."""
    if len(dof) <= DIRECT_MAX:
        return spsolve(H[dof][:, dof].tocsc(), rhs)
    size = H.shape[0]  # 3 per bead (+ 6 strain rows): a multiple of 3
    idx = np.arange(size).reshape(-1, 3)
    blocks = np.asarray(H[np.repeat(idx, 3, axis=1).ravel(), np.tile(idx, 3).ravel()])
    blocks = blocks.reshape(-1, 3, 3)
    fixed = np.ones(size, bool)
    fixed[dof] = False
    blocks[fixed[::3]] = np.eye(3)  # (a pinned rattler's block may be singular)
    inv = np.linalg.inv(blocks + 1e-300 * np.eye(3))
    pre = sp.bsr_matrix((inv, np.arange(len(idx)), np.arange(len(idx) + 1)), shape=H.shape)

    def gathered(matrix):
        def product(v: np.ndarray) -> np.ndarray:
            full = np.zeros(size)
            full[dof] = np.ravel(v)
            return (matrix @ full)[dof]

        return LinearOperator((len(dof), len(dof)), matvec=product, dtype=float)

    out, _ = cg(gathered(H), rhs, M=gathered(pre), rtol=rtol, maxiter=20000)
    return out


def _loose_correction(problem: Problem, H: sp.csr_matrix, loose: np.ndarray) -> sp.csr_matrix:
    """Block-diagonal correction (scaled units) for the beads that are not held: in the
    eigenbasis of such a bead's own 3x3 block, every eigenvalue below :data:`LOOSE` of a
    typical stiffness (a free direction, or one softened by the geometric stiffness
    ``-f/|D|``) becomes ``1e8`` typical: the bead does not move along it, and takes a
    Newton step along its stiff directions (a rattler leaving its last contacts)."""
    beads = np.flatnonzero(loose)
    if not len(beads):
        return sp.csr_matrix(H.shape)
    a, b = np.divmod(np.arange(9), 3)
    rows = (3 * beads[:, None] + a[None]).ravel()
    cols = (3 * beads[:, None] + b[None]).ravel()
    blocks = np.asarray(H[rows, cols]).reshape(-1, 3, 3)
    d = H.diagonal()[: 3 * problem.n_beads]
    typical = float(np.median(d[d > 0])) if np.any(d > 0) else 1.0
    w, v = np.linalg.eigh(blocks)
    extra = np.where(w < LOOSE * typical, 1e8 * typical - w, 0.0)
    corr = np.einsum("bij,bj,bkj->bik", v, extra, v)
    return sp.coo_matrix((corr.ravel(), (rows, cols)), shape=H.shape).tocsr()


def _line_search(problem, fun, cache, x, dof, step, start, free, res):
    """``x + alpha step`` (scaled ``step`` on ``dof``), alpha halved from 1 to 1/64:
    while the predicted enthalpy decrease is resolvable (above ``1e-10`` of the
    enthalpy), the first that lowers it (Armijo); below, the first that lowers the
    residual force.  After a full step alpha = 3/2 is tried too and taken if it lowers
    the residual further: a contact that
    is opening (overlap to zero, force ``~ delta^(3/2)``) loses two thirds of its
    overlap per Newton step, and all of it with the step times 3/2.  Else the trial of
    least residual."""
    h0, g = start
    s = problem.scale[dof]
    slope = float(g @ step)
    energy = -slope > 1e-10 * (abs(h0) + 1.0)
    best = (np.inf, x)

    def trial_at(alpha: float) -> tuple[float, np.ndarray]:
        trial = x.copy()
        trial[dof] += alpha * step * s
        return residual(problem, cache.get(trial), trial, free), trial

    def armijo(trial: np.ndarray, alpha: float) -> bool:
        return fun(trial[dof] / s)[0] <= h0 + 1e-4 * alpha * slope

    for alpha in 2.0 ** -np.arange(7):
        new, trial = trial_at(alpha)
        if armijo(trial, alpha) if energy else new < res:
            if alpha == 1.0:
                longer, further = trial_at(1.5)
                if longer < new and (not energy or armijo(further, 1.5)):
                    return further, longer
            return trial, new
        best = min(best, (new, trial), key=lambda t: t[0])
    return best[1], best[0]
