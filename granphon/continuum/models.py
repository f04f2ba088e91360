"""The four continuum models of the paper, for any lattice and any wave vector.

Field equations (paper, Secs. V-VII), fields ``u`` (m) and particle spin ``Pi`` (rad),
bead rotation ``w = Pi + Gamma`` with vorticity ``Gamma = curl(u) / 2`` (eqs.
``eqidw``, ``eqsolidrot``):

* stress (eq. ``eqSGstress``)
  ``sigma_ij = C_ijkl eps_kl + E_ijklmn d_m d_n eps_kl + F_ijklmn d_m d_n u_[k,l]
  + M_ijm Pi_m + P_ijmpq d_p d_q Pi_m``
* couple stress (eq. ``eqSGcouplestress``)
  ``mu_ij = Q_ijkl d_l Pi_k + S_ijnml d_l u_[m,n]``
* translation (eqs. ``eqmottransCoss``, ``eqmottransCossCOHEM``)
  ``rho d^2 u_i / dt^2 = d_j sigma_ji``
* rotation (eqs. ``eqmotrotCoss``, ``eqmotrotCossCOHEM``)
  ``J d^2 w_i / dt^2 = d_j mu_ji + eps_ipq sigma_pq`` with ``w = Pi + Gamma``.

Which tensors each model keeps (the odd-order D, N, R, T are dropped by all, as in
the paper; they vanish per cell for every centrosymmetric packing):

=================  =====================  ============
model              stress                 couple stress
=================  =====================  ============
classical          C                      (no rotations)
Cosserat           C, M                   Q, S
enhanced           C, M, P                Q, S
second gradient    C, E, F, M, P          Q, S
=================  =====================  ============

Plane waves ``(u, Pi) = (U, P) exp(i(omega t - k.x))`` (so ``d_j -> -i k_j``) give
``omega^2 B(k) q = A(k) q`` for ``q = (U, P)``, where the mass operator
``B = [[rho 1, 0], [J G(k), J 1]]`` (``G U = Gamma``) carries the rotational inertia of
``w = Pi + Gamma`` exactly as the paper writes it.  With the change of variables
``W = P + G U`` (the bead rotation amplitude) ``B`` becomes ``diag(rho, J)`` and the
problem is the ordinary eigenproblem of
``H = diag(rho, J)^(-1/2) A T diag(rho, J)^(-1/2)``, ``T = [[1, 0], [-G, 1]]``.
For the classical and Cosserat models ``H`` is Hermitian (they derive from an energy);
the enhanced and second-gradient models are not variational (the ``P`` term of the
stress has no energy partner in the couple stress), so ``H`` is in general not
Hermitian and a general eigensolver is used: an ``omega^2`` that is negative or complex
marks an unstable (or non-propagating) mode, reported in ``unstable``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..character import classify, mode_directions
from ..dynamics import as_kpoints
from ..errors import GranphonError
from .tensors import ConstitutiveTensors, levi_civita, tensors

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = [
    "ContinuumModel",
    "Classical",
    "Cosserat",
    "EnhancedMicropolar",
    "SecondGradient",
    "ContinuumModes",
    "ContinuumInstabilityWarning",
    "MODELS",
    "model",
]

_EPS = levi_civita()
#: Relative size (against the largest |eigenvalue| of the batch) of a negative or
#: imaginary omega^2 accepted as round-off.
TOLERANCE = 1e-9


class ContinuumInstabilityWarning(UserWarning):
    """A continuum model has omega^2 < 0 (or complex) at some of the requested k."""


@dataclass
class ContinuumModes:
    """Plane-wave solutions of a continuum model (shapes for k of shape (..., 3)).

    Attributes
    ----------
    k : ndarray (..., 3)
        Wave vectors, rad/m.
    omega : ndarray (..., nb)
        Signed angular frequency, rad/s: ``sqrt(omega2)`` where ``omega2 >= 0``,
        ``-sqrt(-omega2)`` where it is negative (unstable); ascending.
    omega2 : ndarray (..., nb)
        Real part of ``omega^2``, (rad/s)^2, ascending.
    unstable : ndarray of bool (..., nb)
        True where ``omega^2`` is negative or has an imaginary part beyond round-off.
    eigenvectors : ndarray (..., d, nb) complex
        Columns ``(sqrt(rho) U, sqrt(J) W)`` (``d = 6``; ``sqrt(rho) U`` for the classical
        model, ``d = 3``), unit norm; ``W = P + Gamma`` is the bead rotation.
    spin : ndarray (..., 3, nb) complex or None
        Particle-spin amplitudes ``P = W - Gamma`` of each column (rad per unit of the
        mass-weighted column), None for the classical model.
    translational, longitudinal, axial : ndarray (..., nb)
        Kinetic-energy fraction in translation; fraction of translation along k;
        fraction of rotation about k (NaN at k = 0).
    labels : ndarray of str (..., nb)
        The paper's mode labels L, TR, RT, R (see :func:`granphon.character.mode_labels`).
    """

    k: np.ndarray
    omega: np.ndarray
    omega2: np.ndarray
    unstable: np.ndarray
    eigenvectors: np.ndarray
    spin: np.ndarray | None
    translational: np.ndarray
    longitudinal: np.ndarray
    axial: np.ndarray
    labels: np.ndarray


def _as_tensors(source, relaxed: bool = False) -> ConstitutiveTensors:
    if isinstance(source, ConstitutiveTensors):
        if relaxed and not source.relaxed:
            raise GranphonError(
                "relaxed=True needs the crystal (or tensors(crystal, relaxed=True)), not "
                "affine ConstitutiveTensors: the relaxation is computed from the crystal"
            )
        return source
    if hasattr(source, "contacts"):
        return tensors(source, relaxed=relaxed)
    raise GranphonError(
        f"a continuum model needs a GranularCrystal or ConstitutiveTensors, got "
        f"{type(source).__name__}: build one with granphon.GranularCrystal(atoms, contact)"
    )


class ContinuumModel:
    """Base class: a continuum model built from a crystal or its tensors.

    Parameters
    ----------
    source : GranularCrystal or ConstitutiveTensors
        The crystal (its contact list is read by :func:`granphon.continuum.tensors`)
        or precomputed tensors (which carry ``rho`` in kg/m^3 and ``J`` in kg/m).
    relaxed : bool
        Include the internal relaxation of a multi-bead cell in the tensors
        (:mod:`granphon.continuum.relaxation`); default False, the paper's affine tensors.
    """

    #: Short name used by :data:`MODELS`.
    name = "base"
    #: Human-readable name for legends.
    title = "continuum"
    #: Tensors kept in the stress and couple stress.
    keeps: frozenset = frozenset()
    #: Whether the model has rotational fields (6 branches) or not (3).
    micropolar = True

    def __init__(self, source, relaxed: bool = False):
        self.tensors = _as_tensors(source, relaxed)
        t = self.tensors
        if not (np.isfinite(t.rho) and t.rho > 0):
            raise GranphonError(f"mass density rho must be positive, got {t.rho!r} kg/m^3")
        if self.micropolar and not (np.isfinite(t.J) and t.J > 0):
            raise GranphonError(f"inertia density J must be positive, got {t.J!r} kg/m")
        dropped = [n for n in ("D", "N", "R", "T") if not t.vanishes(n, 1e-8)]
        if dropped:
            warnings.warn(
                f"the per-cell odd-order tensors {dropped} do not vanish (non-centrosymmetric "
                f"cell); the {self.title} model drops them as the paper does",
                stacklevel=2,
            )

    @property
    def n_branches(self) -> int:
        """6 for the micropolar models, 3 for the classical one."""
        return 6 if self.micropolar else 3

    def __repr__(self) -> str:
        return f"{type(self).__name__}(rho={self.tensors.rho:.6g} kg/m^3)"

    # --- the plane-wave operators --------------------------------------------------------
    def stiffness(self, k: ArrayLike) -> np.ndarray:
        """Plane-wave stiffness ``A(k)`` acting on ``q = (U, P)``: ``k`` (N, 3) rad/m ->
        (N, 6, 6) complex (N/m^3 ... SI), rows (translation eq., rotation eq.)."""
        t = self.tensors
        k = np.asarray(k, float)
        s = -1j * k  # d_j -> -i k_j for exp(i(omega t - k.x))
        eye = np.eye(3)
        # strain and antisymmetric-gradient operators acting on U: eps_kl = Eps_klc U_c
        Eps = 0.5 * (np.einsum("nl,kc->nklc", s, eye) + np.einsum("nk,lc->nklc", s, eye))
        Ub = 0.5 * (np.einsum("nl,kc->nklc", s, eye) - np.einsum("nk,lc->nklc", s, eye))
        keep = self.keeps
        C = t.C if t.C_antisym is None else t.C + t.C_antisym
        if not self.micropolar and t.C_classical is not None:
            C = t.C_classical
        sig_U = np.einsum("ijkl,nklc->nijc", C, Eps)
        if "E" in keep:
            sig_U = sig_U + np.einsum("ijklmn,Nm,Nn,Nklc->Nijc", t.E, s, s, Eps, optimize=True)
        if "F" in keep:
            sig_U = sig_U + np.einsum("ijklmn,Nm,Nn,Nklc->Nijc", t.F, s, s, Ub, optimize=True)
        out = np.zeros((len(k), 6, 6), complex)
        out[:, :3, :3] = -np.einsum("nj,njic->nic", s, sig_U)
        if not self.micropolar:
            return out
        sig_P = np.broadcast_to(t.M, (len(k), 3, 3, 3)).astype(complex)
        if "P" in keep:
            sig_P = sig_P + np.einsum("ijmpq,np,nq->nijm", t.P, s, s, optimize=True)
        mu_P = np.einsum("ijkl,nl->nijk", t.Q, s)
        mu_U = np.einsum("ijabl,Nl,Nbac->Nijc", t.S, s, Ub, optimize=True)
        out[:, :3, 3:] = -np.einsum("nj,njim->nim", s, sig_P)
        out[:, 3:, :3] = -np.einsum("nj,njic->nic", s, mu_U) - np.einsum(
            "ipq,npqc->nic", _EPS, sig_U
        )
        out[:, 3:, 3:] = -np.einsum("nj,njik->nik", s, mu_P) - np.einsum(
            "ipq,npqm->nim", _EPS, sig_P
        )
        return out

    def vorticity_operator(self, k: ArrayLike) -> np.ndarray:
        """``G(k)`` with ``Gamma = G U`` (eq. ``eqsolidrot``): (N, 3) -> (N, 3, 3) complex."""
        s = -1j * np.asarray(k, float)
        return 0.5 * np.einsum("ijc,nj->nic", _EPS, s)

    def matrix(self, k: ArrayLike) -> np.ndarray:
        """Mass-scaled operator ``H(k)`` whose eigenvalues are ``omega^2`` (rad/s)^2:
        ``k`` (..., 3) rad/m -> (..., nb, nb) complex, in variables
        ``(sqrt(rho) U, sqrt(J) W)``."""
        k = as_kpoints(k)
        flat = k.reshape(-1, 3)
        A = self.stiffness(flat)
        t = self.tensors
        if not self.micropolar:
            H = A[:, :3, :3] / t.rho
            return H.reshape(k.shape[:-1] + (3, 3))
        G = self.vorticity_operator(flat)
        AT = A.copy()
        AT[:, :, :3] = A[:, :, :3] - A[:, :, 3:] @ G
        m = np.array([t.rho] * 3 + [t.J] * 3) ** -0.5
        H = AT * m[None, :, None] * m[None, None, :]
        return H.reshape(k.shape[:-1] + (6, 6))

    # --- solutions -----------------------------------------------------------------------
    def solve(
        self, k: ArrayLike, direction: ArrayLike | None = None, warn: bool = True
    ) -> ContinuumModes:
        """Plane-wave frequencies and polarisations at ``k`` (..., 3) rad/m.

        ``direction`` (3,) is used for the mode character where ``k = 0``.  Unstable
        modes (``omega^2 < 0`` or complex) are flagged in ``unstable`` and, if ``warn``,
        a :class:`ContinuumInstabilityWarning` is issued; the result is NaN-free.
        """
        k = as_kpoints(k)
        flat = k.reshape(-1, 3)
        H = self.matrix(flat)
        nb = H.shape[-1]
        herm_err = np.abs(H - np.conj(np.swapaxes(H, -1, -2))).max(axis=(-1, -2))
        scale = np.abs(H).max(axis=(-1, -2))
        herm = herm_err <= 1e-12 * np.maximum(scale, 1e-300)
        w2 = np.empty((len(flat), nb), complex)
        vec = np.empty((len(flat), nb, nb), complex)
        if np.any(herm):
            a, b = np.linalg.eigh(H[herm])
            w2[herm], vec[herm] = a, b
        if np.any(~herm):
            a, b = np.linalg.eig(H[~herm])
            w2[~herm], vec[~herm] = a, b / np.linalg.norm(b, axis=-2, keepdims=True)
        order = np.argsort(w2.real, axis=-1)
        w2 = np.take_along_axis(w2, order, axis=-1)
        vec = np.take_along_axis(vec, order[:, None, :], axis=-1)
        tol = TOLERANCE * np.maximum(np.abs(w2).max(axis=-1, keepdims=True), 1e-300)
        unstable = (w2.real < -tol) | (np.abs(w2.imag) > tol)
        re = np.where(np.abs(w2.real) <= tol, 0.0, w2.real)
        omega = np.sign(re) * np.sqrt(np.abs(re))
        if warn and np.any(unstable):
            idx = np.argwhere(unstable)[0]
            warnings.warn(
                f"{self.title} model unstable: omega^2 = {w2[tuple(idx)]:.4g} (rad/s)^2 at k = "
                f"{flat[idx[0]]} rad/m ({int(unstable.any(axis=-1).sum())} of {len(flat)} "
                "k-points); such modes are returned with negative (signed) omega and "
                "flagged in `unstable`",
                ContinuumInstabilityWarning,
                stacklevel=2,
            )
        d = None if direction is None else as_kpoints(direction, "direction")
        trans, long_, axial, labels = classify(vec, mode_directions(flat, d))
        t = self.tensors
        spin = None
        if self.micropolar:  # spin P = W - Gamma(U), from the physical amplitudes
            U = vec[:, :3] / np.sqrt(t.rho)
            W = vec[:, 3:] / np.sqrt(t.J)
            spin = W - self.vorticity_operator(flat) @ U
        shp = k.shape[:-1]

        def r(a, *tail):
            return a.reshape(shp + tail)

        return ContinuumModes(
            k=k,
            omega=r(omega, nb),
            omega2=r(re, nb),
            unstable=r(unstable, nb),
            eigenvectors=r(vec, nb, nb),
            spin=None if spin is None else r(spin, 3, nb),
            translational=r(trans, nb),
            longitudinal=r(long_, nb),
            axial=r(axial, nb),
            labels=r(labels, nb),
        )

    def omega(self, k: ArrayLike, warn: bool = True) -> np.ndarray:
        """Angular frequencies in rad/s, ascending: ``k`` (..., 3) rad/m -> (..., nb)
        (``nb`` = 6, or 3 for the classical model).  Unstable modes come out negative
        (``-sqrt(-omega^2)``) with a :class:`ContinuumInstabilityWarning`; see
        :meth:`solve` for the ``unstable`` mask."""
        return self.solve(k, warn=warn).omega

    def modes(self, k: ArrayLike, direction: ArrayLike | None = None) -> ContinuumModes:
        """Frequencies and polarisations; alias of :meth:`solve`."""
        return self.solve(k, direction=direction)


class Classical(ContinuumModel):
    """Classical elasticity (translations only), ``sigma = C eps`` (eq. ``eqC2``):
    the Christoffel problem ``rho omega^2 U_i = C_jikl k_j k_l U_k``; 3 branches."""

    name = "classical"
    title = "classical"
    keeps = frozenset({"C"})
    micropolar = False


class Cosserat(ContinuumModel):
    """Cosserat (micropolar) model, ``sigma = C eps + M Pi`` (eq. ``eqstresscoss``),
    ``mu = Q grad Pi + S grad u_[,]`` (eq. ``eqcouplestresscoss``); equations of motion
    ``eqmottransCoss``, ``eqmotrotCoss``; 6 branches."""

    name = "cosserat"
    title = "Cosserat"
    keeps = frozenset({"C", "M", "Q", "S"})


class EnhancedMicropolar(ContinuumModel):
    """Enhanced micropolar model (Sec. VII): ``sigma = C eps + M Pi + P d d Pi``
    (eq. ``eqEMstress``), Cosserat couple stress; equations ``eqmottransCossCOHEM``,
    ``eqmotrotCossCOHEM``; 6 branches."""

    name = "enhanced"
    title = "enhanced micropolar"
    keeps = frozenset({"C", "M", "P", "Q", "S"})


class SecondGradient(ContinuumModel):
    """Second-order gradient micropolar model (Sec. V, eqs. ``eqSGstress``,
    ``eqSGcouplestress``): the enhanced model plus the E and F tensors; 6 branches."""

    name = "second-gradient"
    title = "second-gradient micropolar"
    keeps = frozenset({"C", "E", "F", "M", "P", "Q", "S"})


#: Continuum models by name (used by ``granphon bands --models``).
MODELS: dict[str, type[ContinuumModel]] = {
    cls.name: cls for cls in (Classical, Cosserat, EnhancedMicropolar, SecondGradient)
}


def model(name: str, crystal: GranularCrystal, relaxed: bool = False) -> ContinuumModel:
    """Build the continuum model ``name`` ("classical", "cosserat", "enhanced",
    "second-gradient") of ``crystal`` (a GranularCrystal or ConstitutiveTensors);
    ``relaxed=True`` includes the internal relaxation of the cell
    (:mod:`granphon.continuum.relaxation`)."""
    key = name.strip().lower() if isinstance(name, str) else name
    aliases = {
        "enhanced-micropolar": "enhanced",
        "second_gradient": "second-gradient",
        "secondgradient": "second-gradient",
        "sg": "second-gradient",
    }
    key = aliases.get(key, key)
    if key not in MODELS:
        raise GranphonError(f"unknown continuum model {name!r}: choose one of {', '.join(MODELS)}")
    return MODELS[key](crystal, relaxed=relaxed)
