"""The relaxed (non-affine) constitutive tensors: ``tensors(crystal, relaxed=True)``.

Assembles the affine lattice sums (:mod:`granphon.continuum.tensors`, paper Sec. V) and
the internal relaxation of the cell:

* static, Born-Huang (:mod:`granphon.continuum.relaxation`): ``C``, ``C_raw``, ``M``,
  and the antisymmetric strain stress ``C_antisym`` -- the long-wave sound speeds of
  every model become the lattice's, for any cell;
* at the spin frequency (:mod:`granphon.continuum.spin_relaxation`): ``Q``, where it is
  well defined -- the ``k^2`` curvature of the rotational branches becomes the
  lattice's (HCP).

From the energy density ``W(eps, Pi) = eps C eps / 2 + eps L Pi + Pi K Pi / 2`` of a
homogeneous strain ``eps`` and spin ``Pi`` (both relaxed), the Cauchy stress
``sigma_ij = dW/d eps_ij - eps_kij (dW/d Pi_k) / 2`` gives ``M_ijm = L_ijm - eps_kij
K_km / 2`` and ``C_antisym_ijkl = -eps_mij L_klm / 2`` (zero when ``L = 0``, e.g. HCP,
FCC).  The classical model, which has no rotation field, uses ``C_classical = C - L
K^-1 L`` (the spin condensed as well).  D, E, F, N, P, R, S, T and ``per_bead`` stay
affine.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from .relaxation import internal_relaxation
from .spin_relaxation import spin_relaxation

if TYPE_CHECKING:
    from ..crystal import GranularCrystal
    from .tensors import ConstitutiveTensors

__all__ = ["relaxed_tensors"]


def _levi_civita() -> np.ndarray:
    eps = np.zeros((3, 3, 3))
    eps[0, 1, 2] = eps[1, 2, 0] = eps[2, 0, 1] = 1.0
    eps[0, 2, 1] = eps[2, 1, 0] = eps[1, 0, 2] = -1.0
    return eps


def relaxed_tensors(
    affine: ConstitutiveTensors, crystal: GranularCrystal, method: str = "auto"
) -> ConstitutiveTensors:
    """The tensors ``affine`` of ``crystal`` with the internal relaxation included
    (module docstring); ``method`` as in
    :func:`granphon.continuum.relaxation.internal_relaxation`."""
    r = internal_relaxation(crystal, method)
    eps = _levi_civita()
    L = 0.5 * (affine.M + affine.M.transpose(1, 0, 2)) + r.dL
    K = r.K_affine + r.dK
    M = L - 0.5 * np.einsum("kij,km->ijm", eps, K)
    C = affine.C + r.dC
    C_classical = C - np.einsum("ijm,mn,kln->ijkl", L, np.linalg.pinv(K), L)
    spin = spin_relaxation(crystal, K, affine.J)
    return replace(
        affine,
        C=C,
        C_raw=affine.C_raw + r.dC,
        C_antisym=-0.5 * np.einsum("mij,klm->ijkl", eps, L),
        C_classical=0.5 * (C_classical + C_classical.transpose(2, 3, 0, 1)),
        M=M,
        Q=affine.Q + spin.dQ,
        relaxed=True,
        spin_relaxed=spin.applied,
    )
