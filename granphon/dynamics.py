"""Dynamical matrix ``D(k)`` of a granular crystal, batched over wave vectors, its
exact k-derivatives, and its eigenvalues and eigenvectors (mode character:
:mod:`granphon.character`).

Plane waves ``q_b(R) = Q_b exp(i k.(R + x_b))`` of the 6-DOF equations of motion
(paper, eqs. ``eqmottrans``, ``eqmotrot``) give ``omega^2 Q = D(k) Q`` with

    D_ab(k) = (M_a M_b)^(-1/2) [ delta_ab sum_{e from a} H_ii(e)
                                 + sum_{e: a -> b} H_ij(e) exp(i k.b_e) ]

where ``M = diag(m, m, m, I, I, I)``, ``H`` the contact blocks of
:func:`granphon.contacts.contact_blocks` and ``b_e`` the branch vector of the directed
contact ``e`` (the paper's ``D``; phonopy's phase convention).  ``D(k)`` is Hermitian
and its eigenvalues are ``omega^2`` in (rad/s)^2.  The paper writes waves as
``exp(i(omega t - k.x))``; that is ``k -> -k``, which leaves ``omega`` unchanged.
:meth:`DynamicalMatrix.derivative` gives ``dD/dk`` (group velocities,
:mod:`granphon.velocity`) and ``d^2 D/dk^2`` (long-wave limit) from the same blocks.
"""

from __future__ import annotations

import reprlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .character import classify, mode_character, mode_directions, mode_labels
from .errors import GranphonError
from .fourier import BlochSum
from .spacegroup import inversion_permutation

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = ["DynamicalMatrix", "Modes", "as_kpoints", "mode_labels", "mode_character"]

#: The forms of the matrix: ``"complex"`` Hermitian ``D(k)`` in phonopy's phase
#: convention, or ``"solver"``, the form the eigensolver uses (the real symmetric
#: ``V^H D V`` where :attr:`DynamicalMatrix.real_form`, else ``D`` itself).
FORMS = ("complex", "solver")

#: Relative size of a negative omega^2 (against the largest diagonal element of D)
#: that is accepted as round-off and clipped to zero.
NEGATIVE_TOLERANCE = 1e-9

_MATRIX_BYTES = 64 * 2**20  # memory per chunk of k-points


def as_kpoints(k: ArrayLike, name: str = "k") -> np.ndarray:
    """Validate wave vectors: array-like (..., 3) of finite real numbers (rad/m).

    Complex numbers are refused (a complex wavenumber is an evanescent wave, which
    ``omega(k)`` of real k does not describe), as are text and ragged lists.
    """
    if _is_complex(k):
        raise GranphonError(
            f"{name} has complex components: a complex wavenumber describes an evanescent "
            "(decaying) wave, which is not supported by omega(k); give real Cartesian wave "
            "vectors in rad/m"
        )
    try:
        arr = np.asarray(k, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise GranphonError(
            f"{name} must be real numbers of shape (..., 3) in rad/m, got {reprlib.repr(k)}"
        ) from None
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise GranphonError(
            f"{name} must have shape (..., 3) (Cartesian wave vectors in rad/m), got shape "
            f"{arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise GranphonError(f"{name} contains NaN or infinite values: give finite rad/m")
    return arr


def _as_direction(direction: ArrayLike) -> np.ndarray:
    """Directions of approach to k = 0 for the mode character: (3,) or (..., 3), each
    finite, real and non-zero (any length)."""
    d = as_kpoints(direction, "direction")
    if np.any(np.all(d == 0, axis=-1)):
        raise GranphonError(
            f"direction must be a non-zero Cartesian vector (e.g. (1, 0, 0)), got {direction!r}: "
            "it says along which direction k approaches 0 for the mode labels"
        )
    return d


def _is_complex(values: ArrayLike) -> bool:
    """Whether ``values`` holds complex numbers (a complex array, or complex objects)."""
    try:
        arr = np.asarray(values)
    except (TypeError, ValueError):  # ragged: as_kpoints refuses it
        return False
    if arr.dtype.kind == "O":
        return any(isinstance(v, complex) for v in arr.ravel())
    return arr.dtype.kind == "c"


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

    def __repr__(self) -> str:
        w, (names, counts) = self.omega, np.unique(np.asarray(self.labels, str), return_counts=True)
        span = f"{w.min():.4g} ... {w.max():.4g} rad/s" if w.size else "none"
        labels = ", ".join(f"{n} {c}" for n, c in zip(names, counts, strict=True)) or "none"
        return (
            f"Modes(k {tuple(np.shape(self.k))} rad/m, {w.shape[-1]} bands, omega {span}, "
            f"eigenvectors {tuple(np.shape(self.eigenvectors))}, labels: {labels})"
        )


def _negligible(part, whole) -> bool:
    scale = np.abs(whole).max() if np.size(whole) else 0.0
    return not np.size(part) or np.abs(part).max() <= 1e-12 * scale


def _real_form(bloch: BlochSum, V: np.ndarray, probe: np.ndarray) -> tuple | None:
    """The flattened cos, sin and on-site matrices of the real symmetric ``V^H X(k) V``
    of a Bloch sum (:class:`DynamicalMatrix`), or None if it is not real at the
    ``probe`` wave vectors (rad/m)."""
    size = bloch.size

    def rotate(flat):  # V^H M V for rows of flattened (size, size) matrices
        M = flat.reshape(-1, size, size)
        return (V.conj().T @ M @ V).reshape(len(M), size * size)

    real, sin = rotate(bloch.real), rotate(1j * bloch.imag)
    onsite = rotate(bloch.onsite_flat[None])[0]
    # single terms may be complex; their sum is real for every k (checked here on
    # random k), so the real parts of the terms add up to the matrix
    th = probe @ bloch.vectors.T
    total = np.cos(th) @ real + np.sin(th) @ sin + onsite
    if not _negligible(total.imag, total.real):
        return None
    return real.real.copy(), sin.real.copy(), onsite.real.copy()


class DynamicalMatrix:
    """Batched ``D(k)`` of a :class:`~granphon.GranularCrystal`.

    The real-space blocks are mass-scaled once; ``D(k)`` for N wave vectors is two
    real products, ``cos(k.b) @ Re`` and ``sin(k.b) @ Im`` (``b`` branch vectors), of
    (N, U) phases with (U, (6n)^2) block matrices (U contacts), computed in chunks that
    bound memory; its k-derivatives are the same products with the derivatives of the
    phases (:meth:`derivative`).

    Parameters
    ----------
    crystal : GranularCrystal
        The crystal whose force constants (``onsite``, ``offsite``) and contact list
        are read once.
    """

    def __init__(self, crystal: GranularCrystal) -> None:
        self.n_beads = n = crystal.n_beads
        self.check_wave_vectors = crystal.check_wave_vectors
        self._sum = bloch = BlochSum(crystal, crystal.onsite, crystal.offsite)
        self.onsite, self._dense, self._vectors = bloch.onsite, bloch.dense, bloch.vectors
        self._real, self._imag, self._onsite = bloch.real, bloch.imag, bloch.onsite_flat
        self._damping = (
            BlochSum(crystal, crystal.damping_onsite, crystal.damping_offsite)
            if crystal.damped
            else None
        )
        # Inversion symmetry x -> -x + t maps bead i to pi(i) and turns u (polar) into -u,
        # w (axial) into w: D(k)^* = D(-k) = P D(k) P with P = perm (x) diag(-1, -1, -1, 1,
        # 1, 1), a real symmetric involution.  With P = Q diag(+-1) Q^T and
        # V = Q diag(1 or i), V^H D(k) V is real symmetric for every k (the antiunitary
        # P K squares to one), so the real eigensolver -- several times faster than the
        # complex one -- gives the same omega.  For a Bravais packing V = diag(i for u, 1
        # for w): rotations move a quarter period out of phase with displacements.  The
        # damping matrix C(k) has the same blocks structure, hence the same real form.
        self.real_form = False
        perm = inversion_permutation(crystal.atoms) if self._dense else None
        if perm is not None:
            R = np.diag([-1.0, -1.0, -1.0, 1.0, 1.0, 1.0])
            P = np.kron(np.eye(n)[perm], R)  # block (pi(i), i) = R
            evals, Q = np.linalg.eigh(P)
            V = Q * np.where(evals > 0, 1.0, 1j)
            probe = np.random.default_rng(0).normal(size=(8, 3)) @ crystal.reciprocal_cell
            forms = [_real_form(b, V, probe) for b in (bloch, self._damping) if b is not None]
            if all(f is not None for f in forms):
                self.real_form = True
                self._real_cos, self._real_sin, self._real_onsite = forms[0]
                self._damping_real = forms[1] if len(forms) > 1 else None
                self._V = V
        self.scale = float(np.max(np.abs(np.diagonal(self.onsite, axis1=1, axis2=2))))

    @property
    def size(self) -> int:
        """Matrix dimension ``6 n``."""
        return 6 * self.n_beads

    def _chunk(self) -> int:
        return max(1, _MATRIX_BYTES // (16 * self.size**2 * 3))

    def _real_solver(self, form: str) -> bool:
        """Whether ``form`` (one of :data:`FORMS`) means the real symmetric form."""
        if form not in FORMS:
            raise GranphonError(f"unknown form {form!r}: use one of {', '.join(FORMS)}")
        return form == "solver" and self.real_form

    def _build(
        self, k: np.ndarray, order: int = 0, real: bool = False, damping: bool = False
    ) -> np.ndarray:
        """The ``order``-th k-derivative of ``D`` (``damping``: of ``C``; ``real``: of the
        real symmetric form) for k (N, 3) -> (N, 3 (order times), 6n, 6n)."""
        bloch = self._damping if damping else self._sum
        if not real:
            return bloch.build(k, order)
        cos, sin = self._sum.weights(k, order)
        times = self._sum.times
        m_cos, m_sin, m_onsite = (
            self._damping_real if damping else (self._real_cos, self._real_sin, self._real_onsite)
        )
        out = times(cos, m_cos) + times(sin, m_sin)
        if order == 0:
            out += m_onsite
        return out.reshape((len(k),) + (3,) * order + (self.size, self.size))

    def _batched(self, k: ArrayLike, order: int, form: str, damping: bool = False) -> np.ndarray:
        real = self._real_solver(form)
        k = self.check_wave_vectors(as_kpoints(k))
        flat = k.reshape(-1, 3)
        tail = (3,) * order + (self.size, self.size)
        out = np.zeros((len(flat),) + tail, float if real else complex)
        if damping and self._damping is None:
            return out.reshape(k.shape[:-1] + tail)  # lossless: C = 0
        step = max(1, self._chunk() // 3**order)
        for start in range(0, len(flat), step):
            kk = flat[start : start + step]
            out[start : start + step] = self._build(kk, order, real, damping)
        return out.reshape(k.shape[:-1] + tail)

    def damping_matrix(self, k: ArrayLike, form: str = "complex") -> np.ndarray:
        """The mass-scaled damping matrix ``C(k)`` in rad/s (Hermitian, the Bloch sum
        of the dashpot blocks, :mod:`granphon.fourier`; zeros when lossless): the
        plane-wave equation of motion is ``(-omega^2 - i omega C(k) + D(k)) Q = 0``.
        ``k`` (..., 3) rad/m -> (..., 6n, 6n); ``form`` as in :meth:`matrix` (the same
        gauge ``V``)."""
        return self._batched(k, 0, form, damping=True)

    def matrix(self, k: ArrayLike, form: str = "complex") -> np.ndarray:
        """The dynamical matrix ``D(k)`` in (rad/s)^2 (module docstring).

        Parameters
        ----------
        k : array_like, shape (..., 3)
            Cartesian wave vectors, rad/m.
        form : {"complex", "solver"}
            ``"complex"``: Hermitian ``D(k)`` (phase ``exp(i k.b_e)``); ``"solver"``:
            the form :meth:`eigh` diagonalises (real symmetric ``V^H D(k) V`` if
            :attr:`real_form`).

        Returns
        -------
        ndarray, shape (..., 6n, 6n)
            Complex, or real for the real solver form.
        """
        return self._batched(k, 0, form)

    def derivative(self, k: ArrayLike, order: int = 1, form: str = "complex") -> np.ndarray:
        """k-derivatives of :meth:`matrix`, exactly (no finite difference).

        ``dD/dk_c = sum_e i b_ec H_e exp(i k.b_e) / sqrt(M_i M_j)`` (``b_e`` the branch
        vector of contact ``e``, ``H_e`` its block), and ``order=2`` multiplies by
        ``i b_ed`` once more.

        Parameters
        ----------
        k : array_like, shape (..., 3)
            Cartesian wave vectors, rad/m.
        order : {1, 2}
            First derivative ``dD/dk_c`` or second ``d^2 D/dk_c dk_d``.
        form : {"complex", "solver"}
            The gauge of :meth:`matrix` with the same ``form`` (the real symmetric one is
            the derivative of the real symmetric matrix).

        Returns
        -------
        ndarray, shape (..., 3, 6n, 6n) or (..., 3, 3, 6n, 6n)
            In (rad/s)^2 m (order 1) or (rad/s)^2 m^2 (order 2); Hermitian (complex
            form) or real symmetric (solver form) in the last two axes.
        """
        if order not in (1, 2):
            raise GranphonError(f"derivative order must be 1 or 2, got {order!r}")
        return self._batched(k, order, form)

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

    def omega(self, k: ArrayLike, progress: bool = False) -> np.ndarray:
        """Angular frequencies in rad/s: ``k`` (..., 3) rad/m -> (..., 6n), ascending.

        Round-off negatives of ``omega^2`` (at most ``NEGATIVE_TOLERANCE`` of the largest
        diagonal element) are clipped to zero; larger ones raise :class:`GranphonError`.
        """
        k = self.check_wave_vectors(as_kpoints(k))
        flat = k.reshape(-1, 3)
        out = np.empty((len(flat), self.size))
        step = self._chunk()
        starts = range(0, len(flat), step)
        if progress:
            from tqdm.auto import tqdm

            starts = tqdm(starts, desc="omega(k)", unit="chunk")
        for start in starts:
            kk = flat[start : start + step]
            dyn_kxy = self._build(kk, real=self.real_form)
            w2 = np.linalg.eigvalsh(dyn_kxy)
            out[start : start + step] = np.sqrt(self._check_stable(w2, kk))
        return out.reshape(k.shape[:-1] + (self.size,))

    def eigh(self, k: ArrayLike, form: str = "complex") -> tuple[np.ndarray, np.ndarray]:
        """Frequencies and unit eigenvectors of :meth:`matrix` (stability as :meth:`omega`).

        Parameters
        ----------
        k : array_like, shape (..., 3)
            Cartesian wave vectors, rad/m.
        form : {"complex", "solver"}
            Gauge of the eigenvectors: that of :meth:`matrix` and :meth:`derivative` with
            the same ``form`` (real eigenvectors for the real solver form).

        Returns
        -------
        omega : ndarray, shape (..., 6n)
            Angular frequencies, rad/s, ascending.
        eigenvectors : ndarray, shape (..., 6n, 6n)
            Mass-weighted eigenvectors as columns.
        """
        real = self._real_solver(form)
        k = self.check_wave_vectors(as_kpoints(k))
        flat = k.reshape(-1, 3)
        nb = self.size
        w2, vec = np.linalg.eigh(self._build(flat, real=self.real_form))
        if self.real_form and not real:
            vec = self._V @ vec  # back to the gauge of D(k)
        omega = np.sqrt(self._check_stable(w2, flat))
        return omega.reshape(k.shape[:-1] + (nb,)), vec.reshape(k.shape[:-1] + (nb, nb))

    def modes(self, k: ArrayLike, direction: ArrayLike | None = None) -> Modes:
        """Normal modes with their character.

        Parameters
        ----------
        k : array_like, shape (..., 3)
            Wave vectors, Cartesian rad/m.
        direction : array_like, shape (3,) or (..., 3), optional
            Direction used for longitudinal/axial weights where ``k`` is zero (at Gamma).
            Defaults to ``k`` itself.

        Returns
        -------
        Modes
        """
        k = self.check_wave_vectors(as_kpoints(k))
        d = None if direction is None else _as_direction(direction)
        omega, vec = self.eigh(k.reshape(-1, 3))
        trans, long_, axial, labels = classify(vec, mode_directions(k, d))
        shp = k.shape[:-1]
        nb = self.size
        return Modes(
            k=k,
            omega=omega.reshape(shp + (nb,)),
            eigenvectors=vec.reshape(shp + (nb, nb)),
            translational=trans.reshape(shp + (nb,)),
            longitudinal=long_.reshape(shp + (nb,)),
            axial=axial.reshape(shp + (nb,)),
            labels=labels.reshape(shp + (nb,)),
        )
