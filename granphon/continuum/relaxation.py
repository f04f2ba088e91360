"""Internal relaxation of a multi-bead cell: Born's method of long waves (Born-Huang).

A homogeneous macroscopic deformation of a crystal with several beads per cell is not
followed affinely by every bead: a bead whose contact star is not centrosymmetric (HCP,
any disordered supercell) is pushed by the strain, and the cell relaxes internally.
The continuum fields are defined from the cell's 6n degrees of freedom as

* ``u``: the **mass-weighted** mean translation of the beads of the cell, and
* ``w = Pi + Gamma``: the **inertia-weighted** mean rotation of the beads (the
  micropolar rotation field; ``Pi`` the particle spin, ``Gamma = curl(u)/2``).

Every other combination, the *internal* coordinates (relative translations and
relative rotations of the beads, ``sum_b m_b xi_b = 0``, ``sum_b I_b phi_b = 0``), is
eliminated by static condensation on the Gamma-point stiffness ``K_0`` of the cell.
With these weights the kinetic energy does not couple the fields to the internal
coordinates, so ``rho`` and ``J`` are unchanged.  The rotation field is *kept*, not
condensed: at ``k = 0`` a uniform rotation costs energy (it makes the contacts slide)
and is the optical spin branch the micropolar models describe; condensing it as well
would leave the classical (Cauchy) medium.

For the macroscopic variables ``xi = (eps_kl, Pi_m)`` (the strain and the spin of a
homogeneous deformation, ``u = eps . x``, ``w = Pi``) the affine field exerts on the
beads the generalised forces ``F xi`` (``F``: (6n, 12), columns for the nine
displacement gradients ``d u_c / d x_l`` and the three rotations), and the internal
response ``x`` minimises ``x^T K_0 x / 2 + x^T F xi`` on the internal subspace::

    [K_0  C] [x     ]   [-F]
    [C^T  0] [lambda] = [ 0],      C = (m_b e_c on u_b, I_b e_m on w_b)   (6n, 6)

(a pseudo-inverse of ``K_0`` on the internal subspace: the rigid translations are
projected out by the constraints).  The energy density drops by
``-xi^T (F^T G F / V_cell) xi / 2 = xi^T X xi / 2``, ``X = F^T x / V_cell``: the Schur
complement of the internal block.  Translational invariance makes the columns of
``F`` for a rigid rotation (``u = theta x r``, ``w = theta``) vanish, so ``X`` depends
on the strain and the spin only.

Small cells (up to :data:`DENSE_MAX_BEADS` beads) are solved densely (eigenvalue
pseudo-inverse on the internal subspace, so that zero modes there, e.g. gear modes,
are dropped rather than inverted); larger ones by a sparse LU factorisation
(:func:`scipy.sparse.linalg.splu`, COLAMD) of the bordered system above (up to
:data:`SPARSE_MAX_BEADS`; a 2048-bead supercell takes seconds), and the largest by
conjugate gradients on the internal subspace (Jacobi-scaled, the constraint directions
projected out; memory and cost per iteration linear in the number of beads).  The
sparse path refuses degrees of freedom without any stiffness (free rotations with
``k_s = 0``); along other internal zero modes (mechanisms) the sparse and iterative
responses are arbitrary, but no force acts along them, so the tensors are unaffected.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import GranphonError

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = [
    "Relaxation",
    "internal_relaxation",
    "gamma_stiffness",
    "affine_forces",
    "DENSE_MAX_BEADS",
    "SPARSE_MAX_BEADS",
]

#: Cells with up to this many beads are condensed densely; larger ones sparsely.
DENSE_MAX_BEADS = 64
#: Up to this many beads the sparse LU is used by ``method="auto"``; above, conjugate
#: gradients (the LU's fill grows faster than linearly: 2048 beads ~5 s, 8112 ~400 s and
#: 3.7 GB, against ~13 s for conjugate gradients).
SPARSE_MAX_BEADS = 1024
#: Relative residual of the conjugate-gradient path (method="iterative").
ITERATIVE_RTOL = 1e-12
#: Eigenvalues of the internal stiffness below this fraction of the largest are zero.
ZERO_TOLERANCE = 1e-10


@dataclass(frozen=True)
class Relaxation:
    """The internal relaxation of a cell under homogeneous strain and spin.

    Attributes
    ----------
    dC : ndarray (3, 3, 3, 3)
        Change of the stiffness ``C_ijkl`` (Pa), negative semidefinite on strains.
    dL : ndarray (3, 3, 3)
        Change of the strain-spin coupling ``L_ijm = d^2 W / d eps_ij d Pi_m`` (Pa).
    dK : ndarray (3, 3)
        Change of the spin stiffness ``K_im = d^2 W / d Pi_i d Pi_m`` (Pa).
    K_affine : ndarray (3, 3)
        The affine spin stiffness (Pa): a uniform rotation of every bead, from the
        crystal's own force constants (``-eps_ipq M_pqm`` of the lattice sums).
    response : ndarray (6n, 12)
        Internal displacements and rotations (m and rad per unit macroscopic variable) of
        every bead: columns ``3 c + l`` per unit ``d u_c / d x_l`` (m), ``9 + m`` per unit
        rotation ``w_m`` (rad); mass- and inertia-weighted means are zero.
    method : str
        ``"dense"``, ``"sparse"`` or ``"iterative"``.
    """

    dC: np.ndarray
    dL: np.ndarray
    dK: np.ndarray
    K_affine: np.ndarray
    response: np.ndarray
    method: str


def gamma_stiffness(crystal: GranularCrystal, sparse: bool = True):
    """The Gamma-point stiffness ``K_0`` of the cell (not mass-scaled), (6n, 6n) in N/m,
    N/rad and N m/rad: scipy.sparse CSC matrix (``sparse=True``) or dense ndarray."""
    from scipy import sparse as sp

    n = crystal.n_beads
    c = crystal.contacts
    rows = np.concatenate([np.arange(n), c.i])
    cols = np.concatenate([np.arange(n), c.j])
    blocks = np.concatenate([crystal.onsite, crystal.offsite])
    r = (6 * rows[:, None, None] + np.arange(6)[None, :, None]) + 0 * np.arange(6)
    q = (6 * cols[:, None, None] + np.arange(6)[None, None, :]) + 0 * r
    K = sp.coo_matrix((blocks.ravel(), (r.ravel(), q.ravel())), shape=(6 * n, 6 * n)).tocsc()
    K = ((K + K.T) * 0.5).tocsc()
    return K if sparse else K.toarray()


def affine_forces(crystal: GranularCrystal) -> np.ndarray:
    """Generalised forces ``K q_affine`` on every bead (N, N m) per unit macroscopic
    variable: (6n, 12), columns ``3 c + l`` for ``u = x_l e_c`` (a unit displacement
    gradient ``d u_c / d x_l``) and ``9 + m`` for a uniform rotation ``w = e_m``."""
    n = crystal.n_beads
    c = crystal.contacts
    grad = np.zeros((n, 6, 3, 3))
    np.add.at(grad, c.i, crystal.offsite[:, :, :3, None] * c.vector[:, None, None, :])
    total = crystal.onsite.copy()
    np.add.at(total, c.i, crystal.offsite)
    return np.concatenate([grad.reshape(6 * n, 9), total[:, :, 3:].reshape(6 * n, 3)], axis=1)


def _constraints(crystal: GranularCrystal) -> np.ndarray:
    """``C`` (6n, 6): mass-weighted translations and inertia-weighted rotations."""
    n = crystal.n_beads
    C = np.zeros((n, 6, 6))
    C[:, :3, :3] = crystal.mass[:, None, None] * np.eye(3)
    C[:, 3:, 3:] = crystal.inertia[:, None, None] * np.eye(3)
    return C.reshape(6 * n, 6)


def _jacobi(K) -> np.ndarray:
    """Diagonal scaling ``1/sqrt(diag K_0)`` that makes translations (N/m) and rotations
    (N m/rad) commensurate (unit diagonal)."""
    d = np.abs(np.asarray(K.diagonal(), float))
    return 1.0 / np.sqrt(np.where(d > 0, d, max(float(d.max(initial=0.0)), 1e-300)))


def _solve_dense(crystal: GranularCrystal, F: np.ndarray) -> np.ndarray:
    """Minimiser of ``x K0 x / 2 + x F`` on the internal subspace (eigen pseudo-inverse),
    in Jacobi-scaled variables ``x = s y``."""
    K = gamma_stiffness(crystal, sparse=False)
    s = _jacobi(K)
    q, _ = np.linalg.qr(_constraints(crystal) * s[:, None], mode="complete")
    B = q[:, 6:]  # orthonormal basis of the internal subspace (C^T s y = 0)
    Kb = B.T @ (s[:, None] * K * s[None, :]) @ B
    lam, vec = np.linalg.eigh(0.5 * (Kb + Kb.T))
    keep = lam > ZERO_TOLERANCE * max(float(np.abs(lam).max()), 1e-300)
    G = (vec[:, keep] / lam[keep]) @ vec[:, keep].T
    return -s[:, None] * (B @ (G @ (B.T @ (s[:, None] * F))))


def _solve_sparse(crystal: GranularCrystal, F: np.ndarray) -> np.ndarray:
    """Same as :func:`_solve_dense` by a sparse LU of the bordered (KKT) system."""
    from scipy import sparse as sp
    from scipy.sparse.linalg import splu

    K = gamma_stiffness(crystal)
    free = np.flatnonzero(K.diagonal() <= 0)
    if len(free):
        raise GranphonError(
            f"{len(free)} degrees of freedom of the cell have no stiffness at all (e.g. bead "
            f"{free[0] // 6}: free rotations with k_s = 0, or a bead without contacts), so the "
            "sparse bordered system is singular: use method='dense' (a pseudo-inverse, for "
            f"cells of a few hundred beads) or remove the free beads"
        )
    s = _jacobi(K)
    S = sp.diags(s)
    C = _constraints(crystal) * s[:, None]
    C = C / np.linalg.norm(C, axis=0)
    kkt = sp.bmat([[S @ K @ S, sp.csc_matrix(C)], [sp.csc_matrix(C.T), None]], format="csc")
    try:
        lu = splu(kkt, permc_spec="COLAMD")
    except RuntimeError as err:
        raise GranphonError(
            f"the internal stiffness of the {crystal.n_beads}-bead cell is singular ({err}): "
            "beads held by too few contacts (rattlers, mechanisms) or zero modes other than "
            "the rigid translations; remove or pin rattlers before relaxing the tensors"
        ) from None
    rhs = np.zeros((kkt.shape[0], F.shape[1]))
    rhs[: len(F)] = -s[:, None] * F
    x = s[:, None] * lu.solve(rhs)[: len(F)]
    if not np.all(np.isfinite(x)):
        raise GranphonError(
            "the internal relaxation is not finite: the cell has internal zero modes "
            "(rattlers, mechanisms); remove or pin them"
        )
    return x


def _solve_iterative(
    crystal: GranularCrystal, F: np.ndarray, rtol: float = ITERATIVE_RTOL
) -> np.ndarray:
    """Same by conjugate gradients on the internal subspace (Jacobi-scaled, the six
    constraint directions projected out), all right-hand sides at once; memory and
    cost per iteration linear in the number of beads."""
    K = gamma_stiffness(crystal)
    s = _jacobi(K)
    A = (K.multiply(s[:, None]).multiply(s[None, :])).tocsr()
    Q, _ = np.linalg.qr(_constraints(crystal) * s[:, None])

    def proj(V):
        return V - Q @ (Q.T @ V)

    b = -proj(s[:, None] * F)
    y = np.zeros_like(b)
    r = b.copy()
    p = r.copy()
    rr = np.sum(r * r, axis=0)
    tol = (rtol * np.sqrt(rr.max(initial=0.0))) ** 2
    active = rr > tol
    for _ in range(max(1000, 20 * int(np.sqrt(len(b))))):
        if not active.any():
            break
        Ap = proj(A @ p[:, active])
        alpha = rr[active] / np.sum(p[:, active] * Ap, axis=0)
        y[:, active] += alpha * p[:, active]
        r[:, active] -= alpha * Ap
        rn = np.sum(r[:, active] ** 2, axis=0)
        p[:, active] = r[:, active] + (rn / rr[active]) * p[:, active]
        rr[active] = rn
        active[active] = rn > tol
    else:
        raise GranphonError(
            "conjugate gradients did not converge on the internal stiffness (a soft or "
            "singular cell: rattlers, mechanisms); use method='sparse' or 'dense'"
        )
    return s[:, None] * y


def internal_relaxation(crystal: GranularCrystal, method: str = "auto") -> Relaxation:
    """The internal relaxation of ``crystal`` (module docstring): the changes of ``C``,
    the strain-spin coupling and the spin stiffness (Pa) and the internal response.

    ``method`` is ``"dense"`` (eigen pseudo-inverse), ``"sparse"`` (LU of the bordered
    system), ``"iterative"`` (projected conjugate gradients) or ``"auto"``: dense up to
    :data:`DENSE_MAX_BEADS` beads, sparse up to :data:`SPARSE_MAX_BEADS`, iterative
    above.
    """
    solvers = {"dense": _solve_dense, "sparse": _solve_sparse, "iterative": _solve_iterative}
    if method != "auto" and method not in solvers:
        raise GranphonError(
            f"method must be 'auto', 'dense', 'sparse' or 'iterative', got {method!r}"
        )
    if method == "auto":
        n = crystal.n_beads
        method = (
            "dense" if n <= DENSE_MAX_BEADS else "sparse" if n <= SPARSE_MAX_BEADS else "iterative"
        )
    F = affine_forces(crystal)
    if crystal.n_beads == 1:  # one bead per cell: no internal coordinates
        x = np.zeros_like(F)
    else:
        x = solvers[method](crystal, F)
    V = crystal.volume
    # strain columns: symmetric part of the displacement gradient
    Fs = F[:, :9].reshape(-1, 3, 3)
    xs = x[:, :9].reshape(-1, 3, 3)
    Fe = 0.5 * (Fs + Fs.transpose(0, 2, 1))
    xe = 0.5 * (xs + xs.transpose(0, 2, 1))
    Fw, xw = F[:, 9:], x[:, 9:]
    dC = np.einsum("xij,xkl->ijkl", Fe, xe) / V
    dL = np.einsum("xij,xm->ijm", Fe, xw) / V
    dK = Fw.T @ xw / V
    dC = 0.5 * (dC + dC.transpose(2, 3, 0, 1))
    dK = 0.5 * (dK + dK.T)
    rot = _constraints(crystal)[:, 3:] / np.repeat(crystal.inertia, 6)[:, None]  # B_W
    K_aff = rot.T @ Fw / V
    return Relaxation(dC, dL, dK, 0.5 * (K_aff + K_aff.T), x, method)
