"""Where a mode lives: its weight near the faces of a slab, and per kind of motion.

Weights are fractions of a mode's kinetic energy, i.e. of ``|e|^2`` of its
mass-weighted eigenvector (:class:`granphon.dynamics.Modes`), so they sum to one.

* :func:`surface_weight` -- the share of each mode in the first and/or last ``m``
  lattice planes of a slab (planes normal to its non-periodic axis): a surface mode
  has a surface weight far above ``m / n_planes``;
* :func:`dof_weights` -- the share in vertical translation (along the layer normal),
  in-plane translation, rotation about in-plane axes and rotation about the normal:
  the language of monolayer contact resonances (vertical, horizontal-rotational,
  rotational-horizontal, twisting).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError, check_int

if TYPE_CHECKING:
    from .crystal import GranularCrystal
    from .dynamics import Modes

__all__ = ["DOF_KINDS", "layer_normal", "plane_index", "surface_weight", "dof_weights"]

#: The kinds of motion of :func:`dof_weights`, in order.
DOF_KINDS = ("vertical", "in-plane", "rolling", "twisting")


def layer_normal(crystal: GranularCrystal) -> np.ndarray:
    """Unit normal of a 2D-periodic packing's plane (the cross product of its periodic
    cell vectors), shape (3,)."""
    if crystal.dimension != 2:
        raise GranphonError(
            f"a layer normal needs a 2D-periodic packing (monolayer or slab); this one is "
            f"{crystal.dimension}D-periodic"
        )
    a1, a2 = crystal.cell[crystal.pbc]
    n = np.cross(a1, a2)
    return n / np.linalg.norm(n)


def plane_index(crystal: GranularCrystal, tolerance: float = 1e-6) -> np.ndarray:
    """Lattice-plane index of each bead (0 at the bottom face), shape (n_beads,) int,
    from the heights along :func:`layer_normal` merged within ``tolerance`` diameters."""
    height = crystal.atoms.get_positions() @ layer_normal(crystal)
    order = np.argsort(height)
    gap = np.diff(height[order]) > tolerance * float(np.mean(crystal.diameter))
    index = np.empty(len(height), int)
    index[order] = np.concatenate([[0], np.cumsum(gap)])
    return index


def _bead_weights(eigenvectors: np.ndarray, n_beads: int) -> np.ndarray:
    e = np.asarray(eigenvectors)
    p = np.abs(e) ** 2  # (..., 6n, nb)
    return p.reshape(p.shape[:-2] + (n_beads, 6, p.shape[-1])).sum(axis=-2)  # (..., n, nb)


def surface_weight(
    crystal: GranularCrystal,
    modes: Modes,
    n_planes: int = 1,
    side: str = "both",
) -> np.ndarray:
    """Share of each mode in the ``n_planes`` outermost lattice planes of a slab.

    Parameters
    ----------
    crystal : GranularCrystal
        A 2D-periodic packing (slab or monolayer).
    modes : Modes
        From ``crystal.modes(k)``; eigenvectors (..., 6n, nb).
    n_planes : int
        Number of planes counted at each face (>= 1).
    side : {"both", "bottom", "top"}
        Which face(s): bottom is the lowest plane along :func:`layer_normal`.

    Returns
    -------
    ndarray (..., nb)
        Fractions in [0, 1].
    """
    n_planes = check_int("n_planes", n_planes, 1)
    if side not in ("both", "bottom", "top"):
        raise GranphonError(f"side must be 'both', 'bottom' or 'top', got {side!r}")
    index = plane_index(crystal)
    top = index.max()
    select = np.zeros(len(index), bool)
    if side in ("both", "bottom"):
        select |= index < n_planes
    if side in ("both", "top"):
        select |= index > top - n_planes
    weights = _bead_weights(modes.eigenvectors, crystal.n_beads)
    return weights[..., select, :].sum(axis=-2)


def dof_weights(
    crystal: GranularCrystal, modes: Modes, normal: ArrayLike | None = None
) -> dict[str, np.ndarray]:
    """Share of each mode per kind of motion (:data:`DOF_KINDS`).

    Parameters
    ----------
    crystal : GranularCrystal
    modes : Modes
        From ``crystal.modes(k)``.
    normal : array_like (3,), optional
        The "vertical" axis; default the layer normal of a 2D-periodic packing.

    Returns
    -------
    dict of ndarray (..., nb)
        ``vertical`` (translation along the normal), ``in-plane`` (translation normal
        to it), ``rolling`` (rotation about in-plane axes), ``twisting`` (rotation
        about the normal); they sum to one.
    """
    if normal is None:
        n = layer_normal(crystal)
    else:
        n = np.asarray(normal, float)
        if n.shape != (3,) or not np.all(np.isfinite(n)) or not np.linalg.norm(n):
            raise GranphonError(f"normal must be a non-zero 3-vector, got {normal!r}")
        n = n / np.linalg.norm(n)
    e = np.asarray(modes.eigenvectors)
    e = e.reshape(e.shape[:-2] + (crystal.n_beads, 2, 3, e.shape[-1]))
    total = (np.abs(e) ** 2).sum(axis=(-4, -3, -2))
    along = np.abs(np.einsum("c,...bkcm->...bkm", n, e)) ** 2  # (..., n, 2, nb)
    along = along.sum(axis=-3)
    trans = (np.abs(e[..., 0, :, :]) ** 2).sum(axis=(-3, -2))
    rot = (np.abs(e[..., 1, :, :]) ** 2).sum(axis=(-3, -2))
    out = {
        "vertical": along[..., 0, :],
        "in-plane": trans - along[..., 0, :],
        "rolling": rot - along[..., 1, :],
        "twisting": along[..., 1, :],
    }
    return {key: value / total for key, value in out.items()}
