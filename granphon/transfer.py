"""Complex band structure: the wavenumbers of a layered packing at a real frequency.

Along a direction normal to lattice planes the crystal is a chain of layers
(:mod:`granphon.layers`).  A Bloch wave ``q_l = lambda^l q_0`` of frequency
``omega`` (time dependence ``exp(-i omega t)``) solves the polynomial eigenproblem

    P(lambda) q_0 = [ sum_{m=-R}^{R} (K_m - i omega C_m) lambda^m - omega^2 M ] q_0 = 0

(``K_m, C_m`` the stiffness and dashpot blocks coupling a layer to the one ``m``
further, paper eqs. ``eqmottrans``, ``eqmotrot``).  Multiplied by ``lambda^R`` and
mass-scaled it is linearised as the ``2 R s`` companion pencil ``A z = lambda B z``,
``z = (q, lambda q, ..., lambda^{2R-1} q)``, solved by the QZ algorithm
(:func:`scipy.linalg.eig` of the pencil, batched over ``omega``), better conditioned
than products of layer transfer matrices.  When the outermost coupling ``K_R`` is
rank deficient (``r`` = dimension of the common null space of ``K_R`` and ``C_R``,
e.g. a simple cubic crystal without rolling resistance along x: one contact per
neighbouring plane, which cannot twist it), the pencil has ``r`` infinite and ``r``
zero eigenvalues -- "waves" that vanish within one layer -- which are discarded:
``2 R s - 2 r`` roots remain at every frequency.

Each root gives ``k = -i log(lambda) / h`` (``h`` the layer spacing, m) with
``Re k`` in the first Brillouin zone ``(-pi/h, pi/h]``: propagating waves have real
``k`` (``|lambda| = 1``) and lie on the band structure, ``omega in
crystal.omega(k_par + k d)``; evanescent ones decay by ``Im k h`` nepers per layer
(decay length ``1 / |Im k|``).  Roots are reported ``forward`` (decaying along
``+d``, or propagating with group velocity along ``+d``) first, then ``backward``,
each half sorted by decay and then by ``Re k``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike

from .errors import GranphonError
from .layers import LayerBlocks, layer_blocks

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "ComplexBands",
    "complex_k",
    "check_frequencies",
    "bloch_velocity",
    "forward_half",
    "pencil_roots",
    "scaled_polynomial",
    "PROPAGATING_TOLERANCE",
]

#: A root is propagating when it decays by less than this many nepers per layer.
PROPAGATING_TOLERANCE = 1e-7


def check_frequencies(omega: ArrayLike) -> np.ndarray:
    """``omega`` (rad/s) as a 1D float array, or a GranphonError unless every value is a
    finite real number > 0."""
    try:
        w = np.atleast_1d(np.asarray(omega, dtype=float))
    except (TypeError, ValueError):
        raise GranphonError(
            f"omega must be real angular frequencies in rad/s, got {omega!r}"
        ) from None
    if w.ndim != 1 or w.size == 0:
        raise GranphonError(
            f"omega must be a number or a 1D array of angular frequencies (rad/s), got shape "
            f"{w.shape}"
        )
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise GranphonError(
            "omega must be finite angular frequencies > 0 (rad/s); got "
            f"{w[~(np.isfinite(w) & (w > 0))][:3].tolist()} (a static load, omega = 0, is "
            "granphon.statics' problem, not a wave's)"
        )
    return w


@dataclass(frozen=True, eq=False)
class ComplexBands:
    """Complex wavenumbers at real frequencies (shapes for ``n_omega`` frequencies and
    ``n_roots`` roots per frequency).

    Attributes
    ----------
    omega : ndarray (n_omega,)
        Angular frequencies, rad/s.
    k : ndarray (n_omega, n_roots) complex
        Wavenumbers along ``direction`` (rad/m), ``Re k`` in ``(-pi/h, pi/h]``.
    forward : ndarray (n_omega, n_roots) bool
        Decaying along ``+direction`` (``Im k > 0``), or propagating with a group
        velocity along it; the first ``n_roots / 2`` roots.
    group_velocity : ndarray (n_omega, n_roots)
        ``d omega / d k`` (m/s) of the propagating roots, NaN for evanescent ones.
    vectors : ndarray (n_omega, s, n_roots) complex
        Mass-weighted layer amplitude ``M^(1/2) q_0`` of each root, unit norm.
    layers : LayerBlocks
        The layer blocks (direction, ``k_par``, spacing ``h``, ...).
    """

    omega: np.ndarray
    k: np.ndarray
    forward: np.ndarray
    group_velocity: np.ndarray
    vectors: np.ndarray
    layers: LayerBlocks

    @property
    def spacing(self) -> float:
        """Layer spacing ``h`` (m)."""
        return self.layers.spacing

    @property
    def multiplier(self) -> np.ndarray:
        """``lambda = exp(i k h)``: the factor from one layer to the next."""
        return np.exp(1j * self.k * self.spacing)

    @property
    def decay_per_layer(self) -> np.ndarray:
        """``|Im k| h``: nepers of amplitude lost per layer (0 when propagating)."""
        return np.abs(self.k.imag) * self.spacing

    @property
    def decay_length(self) -> np.ndarray:
        """``1 / |Im k|`` (m), ``inf`` for propagating roots."""
        with np.errstate(divide="ignore"):
            return 1.0 / np.abs(self.k.imag)

    @property
    def propagating(self) -> np.ndarray:
        """Roots that decay by less than :data:`PROPAGATING_TOLERANCE` nepers per layer."""
        return self.decay_per_layer < PROPAGATING_TOLERANCE

    def _fractions(self, at: int, along: np.ndarray | None) -> np.ndarray:
        n = self.layers.size // 6
        v = self.vectors.reshape(len(self.omega), n, 2, 3, -1)[:, :, at]  # (w, n, 3, roots)
        total = np.sum(np.abs(v) ** 2, axis=(1, 2))
        if along is None:
            return total
        with np.errstate(divide="ignore", invalid="ignore"):  # NaN: no such motion at all
            return np.sum(np.abs(np.einsum("wnir,i->wnr", v, along)) ** 2, axis=1) / total

    @property
    def translational(self) -> np.ndarray:
        """Fraction of each root's (mass-weighted) amplitude in translations."""
        return self._fractions(0, None)

    @property
    def longitudinal(self) -> np.ndarray:
        """Fraction of the translational part along ``direction``."""
        return self._fractions(0, self.layers.direction)

    @property
    def axial(self) -> np.ndarray:
        """Fraction of the rotational part about ``direction``."""
        return self._fractions(1, self.layers.direction)

    @property
    def labels(self) -> np.ndarray:
        """The paper's labels of each root, (n_omega, n_roots) str, from its layer
        amplitude: ``L`` (translation along the direction), ``TR`` (transverse
        translation), ``R`` (rotation about the direction), ``RT`` (transverse rotation)."""
        trans = self.translational
        longi, axial = np.nan_to_num(self.longitudinal), np.nan_to_num(self.axial)
        return np.where(
            trans >= 0.5, np.where(longi >= 0.5, "L", "TR"), np.where(axial >= 0.5, "R", "RT")
        )

    def __repr__(self) -> str:
        prop = self.propagating.sum(axis=1)
        return (
            f"ComplexBands({len(self.omega)} frequencies, {self.k.shape[1]} roots each, "
            f"propagating {prop.min()} ... {prop.max()}, layer spacing {self.spacing:.4g} m)"
        )


def scaled_polynomial(layers: LayerBlocks, omega: np.ndarray, lossless: bool = False):
    """Mass-scaled ``M^(-1/2) Z_m M^(-1/2)`` divided by ``scale`` (the largest on-site
    entry, (rad/s)^2): (n_omega, 2R + 1, s, s) and ``scale``."""
    s = 1.0 / np.sqrt(layers.mass)
    Z = layers.dynamic_stiffness(omega, lossless) * s[:, None] * s[None, :]
    K0 = layers.stiffness[layers.reach] * s[:, None] * s[None, :]
    scale = float(np.max(np.abs(np.diagonal(K0))))
    if scale == 0:
        raise GranphonError("the layers carry no stiffness: the beads do not touch")
    return Z / scale, scale


def pencil_roots(P: np.ndarray):
    """Homogeneous eigenvalues ``(alpha, beta)`` (n_omega, 2) x (2Rs) and eigenvectors of
    the companion pencil of ``sum_{m=0}^{2R} P_m lambda^m`` (``P`` (n_omega, 2R + 1, s,
    s)); ``lambda = alpha / beta``."""
    n_w, deg1, s, _ = P.shape
    deg = deg1 - 1
    size = deg * s
    A = np.zeros((n_w, size, size), complex)
    B = np.zeros((n_w, size, size), complex)
    eye = np.eye(s)
    for i in range(deg - 1):
        A[:, i * s : (i + 1) * s, (i + 1) * s : (i + 2) * s] = eye
        B[:, i * s : (i + 1) * s, i * s : (i + 1) * s] = eye
    for m in range(deg):
        A[:, -s:, m * s : (m + 1) * s] = -P[:, m]
    B[:, -s:, -s:] = P[:, deg]
    w, z = scipy.linalg.eig(A, B, homogeneous_eigvals=True)
    return w[:, 0], w[:, 1], z


def _null_dimension(layers: LayerBlocks) -> int:
    """``r``: dimension of the common null space of ``K_R`` and ``C_R`` (mass-scaled)."""
    s = 1.0 / np.sqrt(layers.mass)
    top = [layers.stiffness[-1], layers.damping[-1]]
    stack = np.concatenate([t * s[:, None] * s[None, :] for t in top], axis=0)
    sv = np.linalg.svd(stack, compute_uv=False)
    if sv[0] == 0:  # pragma: no cover - reach >= 1 means some coupling
        return layers.size
    return int(np.sum(sv < 1e-10 * sv[0]))


def bloch_velocity(
    P: np.ndarray, lam: np.ndarray, v: np.ndarray, omega: np.ndarray, scale: float, h: float
) -> np.ndarray:
    """Group velocity (m/s) ``d omega/dk = Re(v^H dP/dk v) / (2 omega)`` of unit ``v``
    (n_omega, s, roots) at multipliers ``lam`` (n_omega, roots) (Hellmann-Feynman on the
    Hermitian ``D(k) = scale sum_m P_m e^{i m k h}`` at real ``k``; ``omega`` rad/s,
    ``scale`` (rad/s)^2, ``h`` m)."""
    R = (P.shape[1] - 1) // 2
    m = np.arange(-R, R + 1)
    weight = 1j * m * h * lam[..., None] ** m  # (w, roots, 2R + 1)
    dP = np.einsum("wrm,wmab->wrab", weight, P)
    num = np.einsum("war,wrab,wbr->wr", v.conj(), dP, v).real
    return scale * num / (2 * omega[:, None])


def forward_half(decay: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """The forward half of the roots (..., 2p) -> bool: decaying along ``+d``
    (``decay = Im k h > 0``, ``+inf`` for ``lambda = 0``), or propagating (``|decay| <``
    :data:`PROPAGATING_TOLERANCE`) with group velocity ``velocity > 0``.  Exactly half
    are forward, as time reversal pairs the roots (``lambda -> 1 / lambda^*``)."""
    prop = np.abs(decay) < PROPAGATING_TOLERANCE
    top = np.abs(velocity).max(axis=-1, keepdims=True) + 1e-300
    score = np.where(prop, PROPAGATING_TOLERANCE * np.tanh(velocity / top), decay)
    rank = np.argsort(-score, axis=-1, kind="stable")
    forward = np.zeros(score.shape, bool)
    np.put_along_axis(forward, rank[..., : score.shape[-1] // 2], True, axis=-1)
    return forward


def _roots(layers: LayerBlocks, omega: np.ndarray):
    """Finite non-zero roots: (k, forward, group velocity, vectors), unsorted."""
    Z, scale = scaled_polynomial(layers, omega)
    alpha, beta, z = pencil_roots(Z)
    s, h, r = layers.size, layers.spacing, _null_dimension(layers)
    ratio = np.abs(beta) / np.maximum(np.abs(alpha), 1e-300)  # 1 / |lambda|
    order = np.argsort(ratio, axis=1)  # first: infinite, last: zero
    keep = order[:, r : order.shape[1] - r]
    alpha = np.take_along_axis(alpha, keep, 1)
    beta = np.take_along_axis(beta, keep, 1)
    z = np.take_along_axis(z, keep[:, None, :], 2)
    lam = alpha / beta
    inside = np.abs(lam) <= 1
    v = np.where(inside[:, None, :], z[:, :s], z[:, -s:])
    v = v / np.linalg.norm(v, axis=1, keepdims=True)
    k = -1j * np.log(lam) / h
    k = np.where(k.real * h <= -np.pi + 1e-9, k + 2 * np.pi / h, k)  # (-pi/h, pi/h]
    decay = k.imag * h
    vg = bloch_velocity(Z, lam, v, omega, scale, h)
    prop = np.abs(decay) < PROPAGATING_TOLERANCE
    forward = forward_half(decay, np.where(prop, vg, 0.0))
    return k, forward, np.where(prop, vg, np.nan), v


def complex_k(
    crystal: GranularCrystal,
    omega: ArrayLike,
    direction: ArrayLike = (1.0, 0.0, 0.0),
    k_par: ArrayLike | None = None,
) -> ComplexBands:
    """Complex wavenumbers along ``direction`` at real angular frequencies ``omega``.

    Parameters
    ----------
    crystal : GranularCrystal
        Any lattice; with dashpots, the lossy roots of ``(K - i omega C)``.
    omega : float or array (n_omega,)
        Angular frequencies, rad/s, each > 0.
    direction : array (3,)
        Cartesian direction normal to lattice planes (default x: the paper's FCC
        layers).
    k_par : array (3,), optional
        In-plane wave vector (rad/m) normal to ``direction``; default 0 (normal
        incidence).

    Returns
    -------
    ComplexBands
        ``2 R s - 2 r`` roots per frequency (module docstring), forward ones first.

    Raises
    ------
    GranphonError
        ``direction`` not normal to lattice planes, ``k_par`` not in the plane, or a
        frequency that is not a finite positive number.
    """
    w = check_frequencies(omega)
    layers = layer_blocks(crystal, direction, k_par)
    k, forward, vg, v = _roots(layers, w)
    # forward first, then by decay, then by Re k
    key = np.stack(
        [np.round(np.abs(k.imag) * layers.spacing, 9), np.round(k.real * layers.spacing, 9)]
    )
    idx = np.lexsort((key[1], key[0], ~forward), axis=-1)
    take = lambda a: np.take_along_axis(a, idx, 1)  # noqa: E731
    return ComplexBands(
        omega=w,
        k=take(k),
        forward=take(forward),
        group_velocity=take(vg),
        vectors=np.take_along_axis(v, idx[:, None, :], 2),
        layers=layers,
    )
