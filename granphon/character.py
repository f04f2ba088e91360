"""Mode character: how a normal mode moves the beads, for the discrete crystal
(:mod:`granphon.dynamics`) and the continuum models (:mod:`granphon.continuum`).

A mass-weighted mode ``e`` (per bead ``(sqrt(m) u, sqrt(I) w)``) splits its kinetic
energy into translation and rotation; the translational part is longitudinal along
the propagation direction ``n`` or transverse, the rotational part is about ``n``
(axial) or about a transverse axis.  The paper's labels (Sec. VI) follow from the
larger fraction: ``L`` (longitudinal translation), ``TR`` (transverse translation),
``RT`` (rotation about a transverse axis), ``R`` (rotation about ``n``).  Where the
direction is undefined (``k = 0`` with no ``direction``) only ``T`` or ``W``
(translational or rotational) can be told.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError

__all__ = ["mode_character", "mode_labels", "mode_directions", "classify"]


def mode_directions(k: np.ndarray, direction: np.ndarray | None = None) -> np.ndarray:
    """Directions for the mode character: ``k`` itself, or ``direction`` where ``k = 0``.

    Parameters
    ----------
    k : ndarray, shape (..., 3)
        Wave vectors, rad/m.
    direction : ndarray, shape (3,) or (..., 3), optional
        Direction of approach used where ``k = 0`` (any length), validated (e.g. by
        :func:`granphon.dynamics.as_kpoints`) and broadcastable to ``k``; without it the
        directional weights at ``k = 0`` are undefined (NaN).

    Returns
    -------
    ndarray, shape (N, 3)
        Un-normalised directions for the N flattened wave vectors (zero rows where
        undefined).
    """
    flat = k.reshape(-1, 3)
    if direction is None:
        return flat
    try:
        dirs = np.broadcast_to(direction, k.shape).reshape(-1, 3)
    except ValueError:
        raise GranphonError(
            f"direction of shape {np.shape(direction)} does not match wave vectors of shape "
            f"{k.shape}: give one direction (3,) or one per wave vector"
        ) from None
    return np.where(np.linalg.norm(flat, axis=1, keepdims=True) > 0, flat, dirs)


def mode_character(
    eigenvectors: np.ndarray, direction: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Translational, longitudinal and axial weights of mass-weighted eigenvectors.

    Parameters
    ----------
    eigenvectors : ndarray, shape (N, 6n, nb) or (N, 3, nb)
        Mass-weighted mode columns, DOF order ``(u_x, u_y, u_z, w_x, w_y, w_z)`` per
        bead; three rows are a translations-only model (the classical continuum).
    direction : ndarray, shape (N, 3)
        Propagation directions (any length; zero rows give NaN directional weights).

    Returns
    -------
    translational, longitudinal, axial : ndarray, shape (N, nb)
        Fractions (dimensionless): kinetic energy in translation, translation along
        ``direction``, rotation about ``direction``.
    """
    N, dof, nb = eigenvectors.shape
    if dof == 3:  # translations only: no rotational part
        full = np.zeros((N, 6, nb), eigenvectors.dtype)
        full[:, :3] = eigenvectors
        eigenvectors, dof = full, 6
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


def mode_labels(translational: ArrayLike, longitudinal: ArrayLike, axial: ArrayLike) -> np.ndarray:
    """The paper's labels (L, TR, RT, R; T or W without a direction) from the weights
    of :func:`mode_character` (arrays of one shape) -> str array of that shape."""
    translational = np.asarray(translational)
    known = np.isfinite(longitudinal)
    with np.errstate(invalid="ignore"):
        labels = np.where(
            translational >= 0.5,
            np.where(known, np.where(np.asarray(longitudinal) >= 0.5, "L", "TR"), "T"),
            np.where(known, np.where(np.asarray(axial) >= 0.5, "R", "RT"), "W"),
        )
    return labels.astype("<U2")


def classify(
    eigenvectors: np.ndarray, directions: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Weights and labels of modes: :func:`mode_character` and :func:`mode_labels`.

    Parameters
    ----------
    eigenvectors : ndarray, shape (N, 6n, nb) or (N, 3, nb)
        Mass-weighted mode columns (see :func:`mode_character`).
    directions : ndarray, shape (N, 3)
        Propagation directions, e.g. from :func:`mode_directions`.

    Returns
    -------
    translational, longitudinal, axial : ndarray, shape (N, nb)
        As :func:`mode_character`.
    labels : ndarray of str, shape (N, nb)
        As :func:`mode_labels`.
    """
    trans, long_, axial = mode_character(eigenvectors, directions)
    return trans, long_, axial, mode_labels(trans, long_, axial)


def character_fields(
    eigenvectors: np.ndarray, k: np.ndarray, direction: np.ndarray | None, shape: tuple
) -> dict[str, np.ndarray]:
    """The character fields of a modes object (``translational``, ``longitudinal``,
    ``axial``, ``labels``), each reshaped to ``shape + (nb,)``: :func:`classify` of the
    mode columns along :func:`mode_directions`.

    Parameters
    ----------
    eigenvectors : ndarray, shape (N, 6n, nb) or (N, 3, nb)
        Mass-weighted mode columns, one set per wave vector.
    k : ndarray, shape (..., 3)
        Wave vectors (rad/m), N of them.
    direction : ndarray (3,) or (..., 3), or None
        Direction for k = 0 (see :func:`mode_directions`).
    shape : tuple
        Leading shape of the caller's k array.
    """
    trans, long_, axial, labels = classify(eigenvectors, mode_directions(k, direction))
    nb = trans.shape[-1]
    names = ("translational", "longitudinal", "axial", "labels")
    return {
        n: a.reshape(tuple(shape) + (nb,))
        for n, a in zip(names, (trans, long_, axial, labels), strict=True)
    }
