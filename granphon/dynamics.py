"""Dynamical matrix ``D(k)`` of a granular crystal, batched over wave vectors,
and its eigenvalues, eigenvectors and mode character.

Plane waves ``q_b(R) = Q_b exp(i k.(R + x_b))`` of the 6-DOF equations of motion
(paper, eqs. ``eqmottrans``, ``eqmotrot``) give ``omega^2 Q = D(k) Q`` with

    D_ab(k) = (M_a M_b)^(-1/2) [ delta_ab sum_{e from a} H_ii(e)
                                 + sum_{e: a -> b} H_ij(e) exp(i k.D_e) ]

where ``M = diag(m, m, m, I, I, I)`` and ``D_e`` is the branch vector of the
directed contact ``e`` (phonopy's phase convention).  ``D(k)`` is Hermitian and its
eigenvalues are ``omega^2`` in (rad/s)^2.  The paper writes waves as
``exp(i(omega t - k.x))``; that is ``k -> -k``, which leaves ``omega`` unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import GranphonError
from .spacegroup import inversion_permutation

__all__ = ["DynamicalMatrix", "Modes", "as_kpoints", "mode_labels", "mode_character"]

#: Relative size of a negative omega^2 (against the largest diagonal element of D)
#: that is accepted as round-off and clipped to zero.
NEGATIVE_TOLERANCE = 1e-9

_MATRIX_BYTES = 64 * 2**20  # memory per chunk of k-points


def as_kpoints(k, name: str = "k") -> np.ndarray:
    """Validate wave vectors: array-like (..., 3) of finite real numbers (rad/m)."""
    try:
        arr = np.asarray(k, dtype=float)
    except (TypeError, ValueError):
        raise GranphonError(
            f"{name} must be real numbers of shape (..., 3) in rad/m, got {k!r}"
        ) from None
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise GranphonError(
            f"{name} must have shape (..., 3) (Cartesian wave vectors in rad/m), got shape "
            f"{arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise GranphonError(f"{name} contains NaN or infinite values: give finite rad/m")
    return arr


@dataclass
class Modes:
    """Normal modes at a batch of wave vectors (shapes for k of shape (..., 3)).

    Attributes
    ----------
    k : ndarray (..., 3)
        Wave vectors, rad/m.
    omega : ndarray (..., nb)
        Angular frequencies, rad/s, ascending.
    eigenvectors : ndarray (..., 6n, nb)
        Mass-weighted eigenvectors (columns, unit norm), DOF order
        ``(u_x, u_y, u_z, w_x, w_y, w_z)`` per bead.  Physical amplitudes are
        ``eigenvectors / sqrt(mass_vector)``.
    translational : ndarray (..., nb)
        Fraction of each mode's kinetic energy in translation (1 - rotational).
    longitudinal : ndarray (..., nb)
        Fraction of the translational part polarised along ``k`` (NaN where the
        direction is undefined).
    axial : ndarray (..., nb)
        Fraction of the rotational part about ``k`` (NaN where undefined).
    labels : ndarray of str (..., nb)
        The paper's labels: ``L`` (translational, longitudinal), ``TR``
        (translational, transverse), ``RT`` (rotational, about a transverse axis),
        ``R`` (rotational about ``k``); where the direction is undefined (k = 0 with
        no ``direction``): ``T`` or ``W`` (translational or rotational).
    """

    k: np.ndarray
    omega: np.ndarray
    eigenvectors: np.ndarray
    translational: np.ndarray
    longitudinal: np.ndarray
    axial: np.ndarray
    labels: np.ndarray

    @property
    def rotational(self) -> np.ndarray:
        """Fraction of the kinetic energy in rotation, (..., nb)."""
        return 1.0 - self.translational


def mode_character(eigenvectors: np.ndarray, direction: np.ndarray):
    """Translational, longitudinal and axial weights of mass-weighted eigenvectors.

    Parameters
    ----------
    eigenvectors : ndarray (N, 6n, nb)
    direction : ndarray (N, 3)
        Propagation directions (any length; zero rows give NaN directional weights).

    Returns
    -------
    translational, longitudinal, axial : ndarray (N, nb)
    """
    N, dof, nb = eigenvectors.shape
    e = eigenvectors.reshape(N, dof // 6, 2, 3, nb)
    p = np.abs(e) ** 2
    trans = p[:, :, 0].sum(axis=(1, 2))
    rot = p[:, :, 1].sum(axis=(1, 2))
    norm = np.linalg.norm(direction, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        khat = direction / norm[:, None]
        along = np.abs(np.einsum("nc,nbcm->nbm", khat, e[:, :, 0])) ** 2
        about = np.abs(np.einsum("nc,nbcm->nbm", khat, e[:, :, 1])) ** 2
        tiny = 1e-300
        longitudinal = along.sum(1) / np.maximum(trans, tiny)
        axial = about.sum(1) / np.maximum(rot, tiny)
    total = trans + rot
    trans = trans / total
    undefined = norm == 0
    longitudinal[undefined] = np.nan
    axial[undefined] = np.nan
    return trans, np.clip(longitudinal, 0, 1), np.clip(axial, 0, 1)


def mode_labels(translational, longitudinal, axial) -> np.ndarray:
    """The paper's labels (L, TR, RT, R; T or W without a direction) from the weights."""
    translational = np.asarray(translational)
    known = np.isfinite(longitudinal)
    with np.errstate(invalid="ignore"):
        labels = np.where(
            translational >= 0.5,
            np.where(known, np.where(longitudinal >= 0.5, "L", "TR"), "T"),
            np.where(known, np.where(axial >= 0.5, "R", "RT"), "W"),
        )
    return labels.astype("<U2")


def _negligible(part, whole) -> bool:
    scale = np.abs(whole).max() if np.size(whole) else 0.0
    return not np.size(part) or np.abs(part).max() <= 1e-12 * scale


class DynamicalMatrix:
    """Batched ``D(k)`` of a :class:`~granphon.GranularCrystal`.

    The real-space blocks are mass-scaled once; ``D(k)`` for N wave vectors is two
    real products, ``cos(k.D) @ Re`` and ``sin(k.D) @ Im``, of (N, U) phases with
    (U, P*36) block matrices (U contacts, P bead pairs that carry a block), computed
    in chunks that bound memory.
    """

    def __init__(self, crystal):
        c = crystal.contacts
        n = crystal.n_beads
        s = 1.0 / np.sqrt(crystal.mass_vector.reshape(n, 6))
        self.n_beads = n
        self.onsite = crystal.onsite * s[:, :, None] * s[:, None, :]
        blocks = crystal.offsite * s[c.i][:, :, None] * s[c.j][:, None, :]
        # each contact once ("forward" half of the directed list): the block at (i, j) is
        # exp(i k.D) H and at (j, i) its Hermitian conjugate, so with exp(i k.D) = cos + i sin
        #   Re D += cos (H at (i, j), H^T at (j, i)),  Im D += sin (H at (i, j), -H^T at (j, i))
        fwd = np.flatnonzero(np.arange(len(c.i)) < c.reverse)
        i, j, H = c.i[fwd], c.j[fwd], blocks[fwd]
        U, size = len(fwd), 6 * n
        a, b = np.divmod(np.arange(36), 6)

        def dest(row_bead, col_bead):  # flat positions in the (6n, 6n) matrix, (len, 36)
            return (6 * row_bead[:, None] + a) * size + 6 * col_bead[:, None] + b

        self._onsite = np.zeros(size * size)
        self._onsite[dest(np.arange(n), np.arange(n)).ravel()] = self.onsite.reshape(-1)
        rows = np.repeat(np.arange(U), 36)
        r = np.concatenate([rows, rows])
        cols = np.concatenate([dest(i, j).ravel(), dest(j, i).ravel()])
        Ht = H.transpose(0, 2, 1).reshape(-1)
        self._dense = U * size * size <= 4_000_000
        mats = []
        for sign in (1.0, -1.0):
            data = np.concatenate([H.reshape(-1), sign * Ht])
            if self._dense:
                m = np.zeros((U, size * size))
                np.add.at(m, (r, cols), data)
            else:
                import scipy.sparse as sp

                m = sp.csr_array((data, (r, cols)), shape=(U, size * size))
            mats.append(m)
        self._real, self._imag = mats
        self._vectors = c.vector[fwd]
        # Inversion symmetry x -> -x + t maps bead i to pi(i) and turns u (polar) into -u,
        # w (axial) into w: D(k)^* = D(-k) = P D(k) P with P = perm (x) diag(-1, -1, -1, 1,
        # 1, 1), a real symmetric involution.  With P = Q diag(+-1) Q^T and
        # V = Q diag(1 or i), V^H D(k) V is real symmetric for every k (the antiunitary
        # P K squares to one), so the real eigensolver -- several times faster than the
        # complex one -- gives the same omega.  For a Bravais packing V = diag(i for u, 1
        # for w): rotations move a quarter period out of phase with displacements.
        self.real_form = False
        perm = inversion_permutation(crystal.atoms) if self._dense else None
        if perm is not None:
            R = np.diag([-1.0, -1.0, -1.0, 1.0, 1.0, 1.0])
            P = np.kron(np.eye(n)[perm], R)  # block (pi(i), i) = R
            evals, Q = np.linalg.eigh(P)
            V = Q * np.where(evals > 0, 1.0, 1j)

            def rotate(flat):  # Re(V^H M V) for rows of flattened (size, size) matrices
                M = flat.reshape(-1, size, size)
                return (V.conj().T @ M @ V).reshape(len(M), -1)

            real = rotate(self._real)
            sin = rotate(1j * self._imag)
            onsite = rotate(self._onsite[None])[0]
            # single terms may be complex; their sum is real for every k (checked here on
            # random k), so the real parts of the terms add up to the matrix
            probe = np.random.default_rng(0).normal(size=(8, 3)) @ crystal.reciprocal_cell
            th = probe @ self._vectors.T
            total = np.cos(th) @ real + np.sin(th) @ sin + onsite
            if _negligible(total.imag, total.real):
                self.real_form = True
                self._real_cos, self._real_sin = real.real.copy(), sin.real.copy()
                self._real_onsite = onsite.real.copy()
                self._V = V
        self.scale = float(np.max(np.abs(np.diagonal(self.onsite, axis1=1, axis2=2))))

    def _products(self, k: np.ndarray, sin_matrix) -> tuple[np.ndarray, np.ndarray]:
        """cos(k.D) @ Re + onsite and sin(k.D) @ sin_matrix, each (N, (6n)^2)."""
        d = self._vectors
        # k . D written out: BLAS is slow for these skinny products
        theta = k[:, 0:1] * d[:, 0] + k[:, 1:2] * d[:, 1] + k[:, 2:3] * d[:, 2]
        if self._dense:
            re = np.einsum("nu,ux->nx", np.cos(theta), self._real)
            im = np.einsum("nu,ux->nx", np.sin(theta), sin_matrix)
        else:
            re = np.asarray((self._real.T @ np.cos(theta).T).T)
            im = np.asarray((sin_matrix.T @ np.sin(theta).T).T)
        re += self._onsite
        return re, im

    @property
    def size(self) -> int:
        """Matrix dimension ``6 n``."""
        return 6 * self.n_beads

    def _chunk(self) -> int:
        return max(1, _MATRIX_BYTES // (16 * self.size**2 * 3))

    def _build(self, k: np.ndarray) -> np.ndarray:
        """D for k of shape (N, 3) -> (N, 6n, 6n) complex."""
        re, im = self._products(k, self._imag)
        out = np.empty(re.shape, complex)
        out.real = re
        out.imag = im
        return out.reshape(len(k), self.size, self.size)

    def _build_real(self, k: np.ndarray) -> np.ndarray:
        """The real symmetric ``V^H D V`` (see ``real_form``) for k (N, 3)."""
        d = self._vectors
        theta = k[:, 0:1] * d[:, 0] + k[:, 1:2] * d[:, 1] + k[:, 2:3] * d[:, 2]
        out = np.einsum("nu,ux->nx", np.cos(theta), self._real_cos)
        out += np.einsum("nu,ux->nx", np.sin(theta), self._real_sin)
        out += self._real_onsite
        return out.reshape(len(k), self.size, self.size)

    def matrix(self, k) -> np.ndarray:
        """``D(k)`` in (rad/s)^2: ``k`` (..., 3) Cartesian rad/m -> (..., 6n, 6n) complex
        Hermitian."""
        k = as_kpoints(k)
        flat = k.reshape(-1, 3)
        out = np.empty((len(flat), self.size, self.size), complex)
        step = self._chunk()
        for start in range(0, len(flat), step):
            out[start : start + step] = self._build(flat[start : start + step])
        return out.reshape(k.shape[:-1] + (self.size, self.size))

    def _check_stable(self, w2: np.ndarray, k: np.ndarray) -> np.ndarray:
        bad = w2 < -NEGATIVE_TOLERANCE * self.scale
        if np.any(bad):
            idx = np.argwhere(bad)[0]
            raise GranphonError(
                f"unstable packing: omega^2 = {w2[tuple(idx)]:.4g} (rad/s)^2 < 0 at k = "
                f"{k[idx[0]]} rad/m; a packing must resist every motion except rigid "
                "translations: check that every bead is held by enough contacts (k_s > 0 or "
                "more contacts) and that the stiffnesses are not negative"
            )
        return np.clip(w2, 0.0, None)

    def omega(self, k, progress: bool = False) -> np.ndarray:
        """Angular frequencies in rad/s: ``k`` (..., 3) rad/m -> (..., 6n), ascending.

        Round-off negatives of ``omega^2`` (at most ``NEGATIVE_TOLERANCE`` of the largest
        diagonal element) are clipped to zero; larger ones raise :class:`GranphonError`.
        """
        k = as_kpoints(k)
        flat = k.reshape(-1, 3)
        out = np.empty((len(flat), self.size))
        step = self._chunk()
        starts = range(0, len(flat), step)
        if progress:
            from tqdm.auto import tqdm

            starts = tqdm(starts, desc="omega(k)", unit="chunk")
        for start in starts:
            kk = flat[start : start + step]
            D = self._build_real(kk) if self.real_form else self._build(kk)
            w2 = np.linalg.eigvalsh(D)
            out[start : start + step] = np.sqrt(self._check_stable(w2, kk))
        return out.reshape(k.shape[:-1] + (self.size,))

    def modes(self, k, direction=None) -> Modes:
        """Normal modes with their character.

        Parameters
        ----------
        k : array (..., 3)
            Wave vectors, Cartesian rad/m.
        direction : array (3,) or (..., 3), optional
            Direction used for longitudinal/axial weights where ``k`` is zero (at Gamma).
            Defaults to ``k`` itself.

        Returns
        -------
        Modes
        """
        k = as_kpoints(k)
        flat = k.reshape(-1, 3)
        if direction is None:
            dirs = flat
        else:
            d = as_kpoints(direction, "direction")
            dirs = np.broadcast_to(d, k.shape).reshape(-1, 3)
            dirs = np.where(np.linalg.norm(flat, axis=1, keepdims=True) > 0, flat, dirs)
        if self.real_form:
            w2, real_vec = np.linalg.eigh(self._build_real(flat))
            vec = np.einsum("ij,njb->nib", self._V, real_vec)
        else:
            w2, vec = np.linalg.eigh(self.matrix(flat))
        w = np.sqrt(self._check_stable(w2, flat))
        trans, long_, axial = mode_character(vec, dirs)
        labels = mode_labels(trans, long_, axial)
        shp = k.shape[:-1]
        nb = self.size
        return Modes(
            k=k,
            omega=w.reshape(shp + (nb,)),
            eigenvectors=vec.reshape(shp + (nb, nb)),
            translational=trans.reshape(shp + (nb,)),
            longitudinal=long_.reshape(shp + (nb,)),
            axial=axial.reshape(shp + (nb,)),
            labels=labels.reshape(shp + (nb,)),
        )
