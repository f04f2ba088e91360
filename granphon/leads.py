"""Semi-infinite leads: the outgoing Bloch waves of a lossless crystal and the surface
reaction (self-energy) they exert on the layer they touch.

For a chain of layers with nearest-layer couplings (:func:`granphon.layers.
layer_blocks` with ``nearest=True``), mass-scaled and divided by ``scale``:
``P_{-1} q_{l-1} + P_0 q_l + P_1 q_{l+1} = 0`` in the lead.  Its ``2 s`` Bloch roots
(:func:`granphon.transfer.pencil_roots`, QZ, infinite and zero roots included) split
into ``s`` forward roots (``|lambda| < 1``, ``lambda = 0`` included, or propagating
with positive group velocity: the retarded, outgoing choice) and ``s`` backward ones.
A semi-infinite lead on the right of layer ``N`` carries only forward waves,
``q_{l+1} = F_R q_l`` with ``F_R = U diag(lambda) U^-1``; the lead then acts on layer
``N`` as the extra block ``Sigma_R = P_1 F_R``.  Likewise on the left of layer 1,
``q_{l-1} = F_L q_l`` with the backward roots (``F_L = U diag(1/lambda) U^-1``,
``1/lambda = 0`` for the infinite roots) and ``Sigma_L = P_{-1} F_L``.  ``Sigma``
satisfies its own Dyson equation ``Sigma_R = -P_1 (P_0 + Sigma_R)^-1 P_{-1}``; its
anti-Hermitian part is the matched dashpot that absorbs the outgoing waves without
reflection, ``-(omega/2) Im(q^H Sigma q)`` the power they carry away (times
``scale``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .layers import LayerBlocks
from .transfer import PROPAGATING_TOLERANCE, bloch_velocity, forward_half, pencil_roots

__all__ = ["LeadModes", "lead_modes", "EDGE_CONDITION", "EDGE_DAMPING"]


@dataclass(frozen=True, eq=False)
class LeadModes:
    """Bloch waves of a lossless semi-infinite lead, mass-scaled (shapes for
    ``n_omega`` frequencies and ``s`` degrees of freedom per layer).

    Attributes
    ----------
    forward_multiplier : ndarray (n_omega, s) complex
        ``lambda`` of the forward waves (``q_{l+1} = lambda q_l``).
    forward_vectors : ndarray (n_omega, s, s) complex
        Their mass-weighted layer amplitudes (columns).
    backward_inverse : ndarray (n_omega, s) complex
        ``1 / lambda`` of the backward waves (``q_{l-1} = lambda^-1 q_l``).
    backward_vectors : ndarray (n_omega, s, s) complex
        Their layer amplitudes.
    propagating : ndarray (n_omega, s) bool
        Which forward waves propagate (``|lambda| = 1``).
    sigma_right, sigma_left : ndarray (n_omega, s, s) complex
        ``Sigma_R = P_1 F_R`` and ``Sigma_L = P_{-1} F_L`` (module docstring), in the
        normalised units of :func:`granphon.transfer.scaled_polynomial`.
    left_transfer : ndarray (n_omega, s, s) complex
        ``F_L``: ``q_{l-1} = F_L q_l`` in the left lead.
    """

    forward_multiplier: np.ndarray
    forward_vectors: np.ndarray
    backward_inverse: np.ndarray
    backward_vectors: np.ndarray
    propagating: np.ndarray
    sigma_right: np.ndarray
    sigma_left: np.ndarray
    left_transfer: np.ndarray


#: Condition number of the Bloch-wave matrix beyond which two waves are taken to
#: coalesce (a band edge, zero group velocity) and the lead is evaluated at
#: ``omega (1 + i EDGE_DAMPING)`` instead: the causal limit from above.
EDGE_CONDITION = 1e7
EDGE_DAMPING = 1e-9


def _split(P: np.ndarray, omega: np.ndarray, scale: float, spacing: float):
    """Forward and backward waves: ``lambda``, vectors, ``1/lambda``, vectors, and which
    forward waves propagate."""
    s = P.shape[-1]
    alpha, beta, z = pencil_roots(P)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_size = np.log(np.abs(alpha)) - np.log(np.abs(beta))  # ln |lambda|
    decay = -log_size  # Im k h; +inf at lambda = 0, -inf at infinity
    prop = np.abs(decay) < PROPAGATING_TOLERANCE
    lam = np.where(prop, alpha / np.where(beta == 0, 1, beta), 1.0)
    head = z[:, :s] / np.linalg.norm(z[:, :s], axis=1, keepdims=True).clip(1e-300)
    vg = bloch_velocity(P, lam, head, omega, scale, spacing)
    fwd = forward_half(decay, np.where(prop, vg, 0.0))
    order = np.argsort(~fwd, axis=1, kind="stable")  # forward first
    f, b = order[:, :s], order[:, s:]
    take = lambda a, i: np.take_along_axis(a, i, 1)  # noqa: E731
    U_f = np.take_along_axis(z[:, :s], f[:, None, :], 2)  # first block: fine for |lambda| <= 1
    U_b = np.take_along_axis(z[:, -s:], b[:, None, :], 2)  # last block: fine for |lambda| >= 1
    lam_f = take(alpha, f) / take(beta, f)
    inv_b = take(beta, b) / take(alpha, b)
    return [lam_f, U_f, inv_b, U_b, take(prop, f)]


def lead_modes(layers: LayerBlocks, P: np.ndarray, omega: np.ndarray, scale: float) -> LeadModes:
    """The lead's waves and self-energies from the normalised lossless blocks ``P``
    (n_omega, 3, s, s) of :func:`granphon.transfer.scaled_polynomial` at ``omega``
    (rad/s), ``scale`` in (rad/s)^2.  Where two waves coalesce (a band edge), the lead is
    evaluated at ``omega (1 + i EDGE_DAMPING)`` (:data:`EDGE_CONDITION`)."""
    parts = _split(P, omega, scale, layers.spacing)
    cond = np.maximum(np.linalg.cond(parts[1]), np.linalg.cond(parts[3]))
    edge = ~(cond < EDGE_CONDITION)
    if np.any(edge):
        shifted = P[edge].copy()
        w = omega[edge]
        extra = w**2 * ((1 + 1j * EDGE_DAMPING) ** 2 - 1) / scale  # mass-scaled omega^2 M
        shifted[:, 1] -= extra[:, None, None] * np.eye(P.shape[-1])
        again = _split(shifted, w, scale, layers.spacing)
        for whole, part in zip(parts, again, strict=True):
            whole[edge] = part
    lam_f, U_f, inv_b, U_b, prop = parts
    F_R = U_f * lam_f[:, None, :] @ np.linalg.inv(U_f)
    F_L = U_b * inv_b[:, None, :] @ np.linalg.inv(U_b)
    return LeadModes(
        forward_multiplier=lam_f,
        forward_vectors=U_f,
        backward_inverse=inv_b,
        backward_vectors=U_b,
        propagating=prop,
        sigma_right=P[:, 2] @ F_R,
        sigma_left=P[:, 0] @ F_L,
        left_transfer=F_L,
    )
