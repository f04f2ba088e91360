"""The Hertz energy of a contact network, its gradient and its sparse Hessian.

Variables: bead displacements ``u`` (n, 3) in m from reference positions ``x0``, and
(under pressure) a symmetric cell strain ``eps`` (Voigt order xx, yy, zz, yz, xz, xy)
with deformation gradient ``F = I + eps``: positions ``x = F (x0 + u)``, cell vectors
``F a_k``, volume ``V = V0 det F``.  The branch vector of a contact is
``D = F X`` with ``X = X0 + u_j - u_i`` and ``X0 = x0_j + shift @ cell0 - x0_i`` (kept
from the reference so that the overlap, ``1e-5`` of a diameter, keeps its digits).

Each contact of overlap ``delta = r_i + r_j - |D| > 0`` stores the Hertz energy

    U = (8/15) E* sqrt(R*) delta^(5/2),   f = -dU/d|D| = (4/3) E* sqrt(R*) delta^(3/2),

(``R* = r_i r_j / (r_i + r_j)``, ``E*`` of :class:`~granphon.HertzMindlin`; the force
``f`` of :meth:`~granphon.HertzMindlin.normal_force_at`) and the normal stiffness
``k = df/ddelta = 2 E* sqrt(R*) delta^(1/2)``.  The enthalpy is ``H = sum U + p V``.
With ``g = dU/dD = -f n`` and ``A = d2U/dD dD = k n n - (f/|D|)(I - n n)`` (the
second term is the prestress, geometric stiffness):

* ``dH/du_j = F^T g`` (``-F^T g`` for ``u_i``), ``dH/dF = sum g X^T + p V F^-T``;
* ``d2H/du_j du_j = F^T A F`` (and ``-F^T A F`` between ``u_i`` and ``u_j``),
  ``d2H/du_j deps_k = F^T A B_k X + B_k g``, ``d2H/deps_k deps_l = (B_k X).A.(B_l X)
  + p V [tr(F^-1 B_k) tr(F^-1 B_l) - tr(F^-1 B_k F^-1 B_l)]`` with ``B_k`` the strain
  basis (``eps = sum e_k B_k``).

Everything is vectorised over contacts; the Hessian is a :mod:`scipy.sparse` CSR
matrix of size ``3 n (+ 6)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .pair_search import candidate_pairs

__all__ = [
    "Network",
    "make_network",
    "STRAIN_BASIS",
    "strain_matrix",
    "ContactState",
    "contact_state",
    "enthalpy_gradient",
    "hessian",
]

#: Symmetric strain basis ``B_k`` (6, 3, 3), Voigt order xx, yy, zz, yz, xz, xy.
STRAIN_BASIS = np.zeros((6, 3, 3))
for _k, (_a, _b) in enumerate([(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)]):
    STRAIN_BASIS[_k, _a, _b] = STRAIN_BASIS[_k, _b, _a] = 1.0


def strain_matrix(eps: np.ndarray) -> np.ndarray:
    """The symmetric 3x3 strain of Voigt components ``eps`` (6,) (dimensionless)."""
    return np.einsum("k,kab->ab", eps, STRAIN_BASIS)


@dataclass(frozen=True)
class Network:
    """Candidate contacts with their reference geometry and Hertz prefactors.

    Attributes
    ----------
    i, j : int arrays (P,)
        Bead indices of each undirected candidate contact.
    shift : int array (P, 3)
        Cell offset of bead ``j``'s image.
    reference : float array (P, 3)
        Reference branch vector ``X0`` (m).
    reach : float array (P,)
        ``r_i + r_j`` (m): the centre distance at which the beads touch.
    prefactor : float array (P,)
        ``c = (4/3) E* sqrt(R*)`` (N/m^1.5): ``f = c delta^1.5``.
    n_beads : int
    volume : float
        Reference cell volume ``V0`` (m^3).
    """

    i: np.ndarray
    j: np.ndarray
    shift: np.ndarray
    reference: np.ndarray
    reach: np.ndarray
    prefactor: np.ndarray
    n_beads: int
    volume: float

    def branch(self, u: np.ndarray, eps: np.ndarray | None) -> tuple[np.ndarray, ...]:
        """Reference-frame branch ``X = X0 + u_j - u_i``, ``D = F X`` and the change
        ``D - X0`` computed from the small terms (m), each (P, 3)."""
        du = u[self.j] - u[self.i]
        X = self.reference + du
        if eps is None:
            return X, X, du
        stretch = X @ strain_matrix(eps)  # eps symmetric: (F X)^T = X^T F^T
        return X, X + stretch, du + stretch


def make_network(
    positions: np.ndarray, cell: np.ndarray, radius: np.ndarray, modulus: float, margin: float
) -> Network:
    """The candidate contacts (surface gap below ``margin``, m) of beads at reference
    ``positions`` (n, 3) m in ``cell`` (3, 3) m with radii ``radius`` (n,) m, for beads of
    effective modulus ``modulus`` = ``E*`` (Pa)."""
    pairs = candidate_pairs(positions, cell, radius, margin)
    i, j = pairs.i, pairs.j
    reference = positions[j] + pairs.shift @ cell - positions[i]
    r_eff = radius[i] * radius[j] / (radius[i] + radius[j])
    return Network(
        i=i,
        j=j,
        shift=pairs.shift,
        reference=reference,
        reach=radius[i] + radius[j],
        prefactor=4.0 / 3.0 * modulus * np.sqrt(r_eff),
        n_beads=len(positions),
        volume=abs(float(np.linalg.det(cell))),
    )


@dataclass(frozen=True)
class ContactState:
    """Per-contact overlap (m), centre distance (m), normal, force (N), stiffness (N/m);
    zero force and stiffness where the beads are apart (``overlap <= 0``)."""

    overlap: np.ndarray
    distance: np.ndarray
    normal: np.ndarray
    force: np.ndarray
    stiffness: np.ndarray
    energy: np.ndarray


def contact_state(net: Network, D: np.ndarray, change: np.ndarray) -> ContactState:
    """The Hertz force law on branch vectors ``D`` (P, 3) m (module docstring), given
    also ``change = D - X0`` (m): the overlap is ``(r_i + r_j - |X0|) - (|D| - |X0|)``
    with ``|D| - |X0| = (2 X0 + change).change / (|D| + |X0|)``, so that it keeps its
    digits (it is ``1e-5`` of ``|D|``) and the forces are smooth to round-off."""
    dist = np.sqrt(np.einsum("pa,pa->p", D, D))
    dist0 = np.sqrt(np.einsum("pa,pa->p", net.reference, net.reference))
    longer = np.einsum("pa,pa->p", 2.0 * net.reference + change, change) / (dist + dist0)
    overlap = (net.reach - dist0) - longer
    delta = np.clip(overlap, 0.0, None)
    root = np.sqrt(delta)
    force = net.prefactor * delta * root
    return ContactState(
        overlap=overlap,
        distance=dist,
        normal=D / dist[:, None],
        force=force,
        stiffness=1.5 * net.prefactor * root,
        energy=0.4 * force * delta,
    )


def _deformation(eps: np.ndarray | None) -> np.ndarray:
    return np.eye(3) if eps is None else np.eye(3) + strain_matrix(eps)


def enthalpy_gradient(
    net: Network, u: np.ndarray, eps: np.ndarray | None, pressure: float = 0.0
) -> tuple[float, np.ndarray, np.ndarray | None]:
    """Enthalpy ``H = sum U + p (V - V0)`` (J) and its gradient: ``dH/du`` (n, 3) in N and, if
    ``eps`` is given, ``dH/deps`` (6,) in J."""
    X, D, change = net.branch(u, eps)
    state = contact_state(net, D, change)
    g = -state.force[:, None] * state.normal  # dU/dD
    F = _deformation(eps)
    gF = g @ F  # rows F^T g
    grad_u = np.zeros((net.n_beads, 3))
    for a in range(3):
        grad_u[:, a] = np.bincount(net.j, gF[:, a], net.n_beads) - np.bincount(
            net.i, gF[:, a], net.n_beads
        )
    energy = float(state.energy.sum())
    if eps is None:
        return energy, grad_u, None
    E = F - np.eye(3)
    volume = net.volume * float(np.linalg.det(F))
    G = g.T @ X + pressure * volume * np.linalg.inv(F).T
    grad_eps = np.einsum("kab,ab->k", STRAIN_BASIS, G)
    # p (V - V0), with det(I + E) - 1 = tr E + (tr^2 E - tr E^2) / 2 + det E written out
    # so that the enthalpy keeps its digits (p V0 is 1e7 times the Hertz energy)
    trace = np.trace(E)
    growth = trace + (trace**2 - np.trace(E @ E)) / 2.0 + float(np.linalg.det(E))
    return energy + pressure * net.volume * growth, grad_u, grad_eps


def _volume_hessian(eps: np.ndarray, volume0: float) -> np.ndarray:
    """``d2V/deps_k deps_l`` (6, 6) in m^3."""
    F = _deformation(eps)
    Finv_B = np.einsum("ab,kbc->kac", np.linalg.inv(F), STRAIN_BASIS)
    tr = np.einsum("kaa->k", Finv_B)
    cross = np.einsum("kab,lba->kl", Finv_B, Finv_B)
    return volume0 * np.linalg.det(F) * (np.outer(tr, tr) - cross)


def hessian(
    net: Network, u: np.ndarray, eps: np.ndarray | None, pressure: float = 0.0
) -> sp.csr_matrix:
    """The sparse Hessian of :func:`enthalpy_gradient`'s enthalpy: ``(3n, 3n)`` in N/m for
    a fixed cell, ``(3n + 6, 3n + 6)`` with the strain rows (N and J) under pressure.
    Variable order: ``u`` flattened (bead-major), then ``eps``."""
    X, D, change = net.branch(u, eps)
    s = contact_state(net, D, change)
    on = s.overlap > 0
    i, j, X, n = net.i[on], net.j[on], X[on], s.normal[on]
    f, k, dist = s.force[on], s.stiffness[on], s.distance[on]
    nn = n[:, :, None] * n[:, None, :]
    A = k[:, None, None] * nn - (f / dist)[:, None, None] * (np.eye(3) - nn)
    F = _deformation(eps)
    M = F.T @ A @ F  # (C, 3, 3)
    nb = net.n_beads
    size = 3 * nb + (0 if eps is None else 6)
    diag = np.zeros((nb, 9))
    flat = M.reshape(-1, 9)
    for c in range(9):
        diag[:, c] = np.bincount(i, flat[:, c], nb) + np.bincount(j, flat[:, c], nb)
    a, b = np.divmod(np.arange(9), 3)
    beads = np.arange(nb)
    rows = [3 * beads[:, None] + a, 3 * i[:, None] + a, 3 * j[:, None] + a]
    cols = [3 * beads[:, None] + b, 3 * j[:, None] + b, 3 * i[:, None] + b]
    vals = [diag, -flat, -M.transpose(0, 2, 1).reshape(-1, 9)]
    if eps is not None:
        g = -f[:, None] * n
        BX = np.tensordot(X, STRAIN_BASIS, axes=([1], [2]))  # (C, 6, 3): B_k X
        FtA = np.matmul(F.T, A)  # (C, 3, 3)
        cross = np.matmul(BX, FtA.transpose(0, 2, 1))  # F^T A B_k X
        cross += np.tensordot(g, STRAIN_BASIS, axes=([1], [2]))  # + B_k g
        ue = np.zeros((nb, 6, 3))
        for kk in range(6):
            for aa in range(3):
                col = cross[:, kk, aa]
                ue[:, kk, aa] = np.bincount(j, col, nb) - np.bincount(i, col, nb)
        ABX = np.matmul(BX, A)  # (C, 6, 3); A symmetric
        ee = np.tensordot(ABX, BX, axes=([0, 2], [0, 2]))
        ee = ee + pressure * _volume_hessian(eps, net.volume)
        kk, aa = np.divmod(np.arange(18), 3)
        r_ue = 3 * beads[:, None] + aa  # (nb, 18)
        c_ue = np.broadcast_to(3 * nb + kk, r_ue.shape)
        v_ue = ue.reshape(nb, 18)
        e_rows, e_cols = np.divmod(np.arange(36), 6)
        rows += [r_ue, c_ue, 3 * nb + e_rows[None]]
        cols += [c_ue, r_ue, 3 * nb + e_cols[None]]
        vals += [v_ue, v_ue, ee.reshape(1, 36)]
    H = sp.coo_matrix(
        (
            np.concatenate([v.ravel() for v in vals]),
            (
                np.concatenate([r.ravel() for r in rows]),
                np.concatenate([c.ravel() for c in cols]),
            ),
        ),
        shape=(size, size),
    )
    return H.tocsr()
