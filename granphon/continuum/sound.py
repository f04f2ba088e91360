"""Exact long-wavelength sound speeds of a continuum model (no fit).

The plane-wave operator ``H(q n)`` of a micropolar model (:meth:`ContinuumModel.matrix`,
variables ``(sqrt(rho) U, sqrt(J) W)``) is a polynomial of degree <= 4 in ``q``; its
coefficients are recovered exactly by interpolation at five wavenumbers.  With
``H_UU = q^2 A_2 + ...``, ``H_UW = q B_1 + ...``, ``H_WU = q B_1' + ...`` and
``H_WW = H_0 + ...``, eliminating the spin at leading order (static condensation of the
optical rotations, as in :mod:`granphon.longwave` for the lattice) gives

    omega^2 = q^2 eig(A_2 - B_1 H_0^{-1} B_1') + O(q^4),

whose square roots are the acoustic phase speeds ``c`` (m/s) along ``n``.  For the
classical model ``c^2 = eig A_2``.  This is the continuum's counterpart of
:func:`granphon.velocity.sound_speeds`, with no fitting error.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..dynamics import as_kpoints
from ..errors import GranphonError

if TYPE_CHECKING:
    from .models import ContinuumModel

__all__ = ["continuum_sound_speeds"]


def _coefficients(mod: ContinuumModel, dirs: np.ndarray, scale: float) -> np.ndarray:
    """Polynomial coefficients ``H_p`` (p = 0..4) of ``H(q n) = sum_p H_p q^p``:
    (5, N, nb, nb) complex, ``q`` in rad/m."""
    nodes = np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) * scale
    H = mod.matrix(nodes[:, None, None] * dirs[None, :, :])  # (5, N, nb, nb)
    V = np.vander(nodes, 5, increasing=True)
    return np.einsum("pq,qnab->pnab", np.linalg.inv(V), H)


def continuum_sound_speeds(mod: ContinuumModel, directions: ArrayLike) -> np.ndarray:
    """Long-wave phase speeds (m/s) of the three acoustic branches of ``mod``, ascending.

    Parameters
    ----------
    mod : ContinuumModel
        Any model of :data:`granphon.continuum.MODELS`.
    directions : array (..., 3)
        Cartesian propagation directions (any non-zero length).

    Returns
    -------
    ndarray (..., 3)
    """
    d = as_kpoints(directions, "directions")
    flat = d.reshape(-1, 3)
    norm = np.linalg.norm(flat, axis=1)
    if np.any(norm == 0):
        raise GranphonError("directions must be non-zero vectors (any length)")
    dirs = flat / norm[:, None]
    scale = 1.0 / mod.tensors.diameter
    H = _coefficients(mod, dirs, scale)
    if H.shape[-1] == 3:
        gamma = H[2]
    else:
        B1, B1p = H[1][:, :3, 3:], H[1][:, 3:, :3]
        gamma = H[2][:, :3, :3] - B1 @ np.linalg.solve(H[0][:, 3:, 3:], B1p)
    lam = np.sort(np.linalg.eigvals(gamma).real, axis=-1)
    return np.sqrt(np.clip(lam, 0.0, None)).reshape(d.shape[:-1] + (3,))
