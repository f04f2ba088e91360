"""Candidate contacts of a 3D-periodic packing: every pair of beads (and periodic
images) whose surfaces are closer than a margin, found with a k-d tree.

The static relaxation (:mod:`granphon.statics`) needs the pairs that touch *or may
touch* as the beads move: :func:`candidate_pairs` returns each pair within
``r_i + r_j + margin`` once (a Verlet list with skin ``margin``).  Beads are wrapped
into the cell and the cell is padded with the periodic images within reach of its
faces; the search is :class:`scipy.spatial.cKDTree` (linear in the number of beads,
0.4 s for 1e5 beads; ASE's neighbour list takes minutes on such cells).  Shifts are
expressed in the packing's own cell: bead ``j``'s image is at
``positions[j] + shift @ cell``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial import cKDTree

from .contact_list import _positive_shifts
from .errors import GranphonError

__all__ = ["Pairs", "candidate_pairs"]


@dataclass(frozen=True)
class Pairs:
    """Undirected candidate pairs, each once.

    Attributes
    ----------
    i, j : int arrays (P,)
        Bead indices (``i < j``, or ``i == j`` for a bead and its own image).
    shift : int array (P, 3)
        Cell offset of bead ``j``'s image, in units of the cell vectors.
    """

    i: np.ndarray
    j: np.ndarray
    shift: np.ndarray

    def __len__(self) -> int:
        return len(self.i)


def _image_range(cell: np.ndarray, reach: float) -> np.ndarray:
    """Largest image index needed along each cell vector: ``ceil(reach / h_k)`` with
    ``h_k`` the spacing of the cell's faces normal to ``k``."""
    volume = abs(np.linalg.det(cell))
    spacing = volume / np.linalg.norm(np.cross(cell[[1, 2, 0]], cell[[2, 0, 1]]), axis=1)
    return np.ceil(reach / spacing).astype(int)


def _padded(frac: np.ndarray, cell: np.ndarray, reach: float) -> tuple[np.ndarray, ...]:
    """Images of the wrapped beads (fractional ``frac`` in [0, 1)) within ``reach`` (m,
    a bound) of the cell: Cartesian positions, owning bead, image shift."""
    volume = abs(np.linalg.det(cell))
    spacing = volume / np.linalg.norm(np.cross(cell[[1, 2, 0]], cell[[2, 0, 1]]), axis=1)
    width = reach / spacing  # reach in fractional units, per cell vector
    n = _image_range(cell, reach)
    grids = np.meshgrid(*[np.arange(-m, m + 1) for m in n], indexing="ij")
    shifts = np.stack([g.ravel() for g in grids], axis=1)
    owners, images = [], []
    for s in shifts:  # at most a few dozen shifts; vectorised over beads
        f = frac + s
        near = np.all((f > -width) & (f < 1.0 + width), axis=1)
        owners.append(np.nonzero(near)[0])
        images.append(np.broadcast_to(s, (int(near.sum()), 3)))
    owner = np.concatenate(owners)
    image = np.concatenate(images).astype(int)
    return (frac[owner] + image) @ cell, owner, image


def candidate_pairs(
    positions: ArrayLike, cell: ArrayLike, radius: ArrayLike, margin: float
) -> Pairs:
    """Pairs of beads of a 3D-periodic packing whose centre distance is below
    ``r_i + r_j + margin``.

    Parameters
    ----------
    positions : array_like, shape (n, 3)
        Bead centres (m), anywhere (they are wrapped into the cell for the search).
    cell : array_like, shape (3, 3)
        Cell vectors as rows (m), periodic along all three.
    radius : array_like, shape (n,)
        Bead radii (m).
    margin : float
        Skin (m): the largest surface gap of a candidate pair.

    Returns
    -------
    Pairs
        Each pair once, with the shift of ``j``'s image in the given cell.
    """
    pos = np.asarray(positions, float)
    cell = np.asarray(cell, float)
    radius = np.asarray(radius, float)
    reach = 2.0 * float(radius.max()) + margin
    frac = np.linalg.solve(cell.T, pos.T).T
    wrap = np.floor(frac)
    frac = frac - wrap
    if np.prod(2 * _image_range(cell, reach) + 1) * len(pos) > 5e7:
        raise GranphonError(
            "the cell is far smaller than a bead diameter plus the margin: relax a supercell "
            "of the packing (atoms.repeat(...)) instead"
        )
    image_pos, owner, image = _padded(frac, cell, reach)
    inside = frac @ cell
    found = cKDTree(inside).sparse_distance_matrix(cKDTree(image_pos), reach, output_type="ndarray")
    i, p, dist = found["i"], found["j"], found["v"]
    j = owner[p]
    shift = (image[p] - wrap[j] + wrap[i]).astype(int)
    keep = (dist < radius[i] + radius[j] + margin) & (
        (i < j) | ((i == j) & _positive_shifts(shift))
    )
    return Pairs(i[keep].astype(np.intp), j[keep].astype(np.intp), shift[keep])
