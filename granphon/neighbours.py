"""Neighbour pairs of a large periodic packing with a k-d tree (scipy.spatial.cKDTree).

ASE's ``neighbor_list`` needs about 3 GB and 12 s for 10^4 beads (it grows linearly,
so 10^5 beads would not fit on a laptop).  For a cell wide enough that every contact
reaches at most the adjacent images (each perpendicular width of the cell larger than
the longest contact), the pairs come from a k-d tree of the beads and their 26
neighbouring images instead: the same pairs, in a few seconds and a few hundred MB for
10^5 beads.  :func:`granphon.contact_list.find_contacts` calls :func:`neighbour_pairs`,
which falls back to ASE for small cells.
"""

from __future__ import annotations

import numpy as np
from ase import Atoms

__all__ = ["neighbour_pairs", "KDTREE_MIN_BEADS"]

#: From this many beads on, a wide enough cell is searched with the k-d tree.
KDTREE_MIN_BEADS = 1000


def _widths(cell: np.ndarray) -> np.ndarray:
    """Perpendicular widths of a cell (distance between opposite faces), shape (3,)."""
    volume = abs(np.linalg.det(cell))
    faces = np.linalg.norm(np.cross(np.roll(cell, -1, 0), np.roll(cell, -2, 0)), axis=1)
    return volume / faces


def neighbour_pairs(
    atoms: Atoms, cutoffs: np.ndarray, method: str = "auto"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Pairs of beads closer than the sum of their cutoffs, as ASE's
    ``neighbor_list("ijdS", atoms, cutoffs, self_interaction=False)``.

    Parameters
    ----------
    atoms : ase.Atoms
        Positions and cell in any one unit (granphon passes diameter-scaled ones).
    cutoffs : ndarray (n,)
        Per-bead cutoff radius, same unit.
    method : {"auto", "kdtree", "ase"}
        ``"auto"``: the k-d tree for cells of at least :data:`KDTREE_MIN_BEADS` beads that
        are wide enough (module docstring), else ASE.

    Returns
    -------
    i, j : int arrays (P,)
        Directed pairs (each pair twice).
    dist : float array (P,)
        Centre distance.
    S : int array (P, 3)
        Image shift: ``positions[j] + S @ cell - positions[i]`` is the branch vector.
    """
    from ase.neighborlist import neighbor_list

    cell = np.asarray(atoms.cell, float)
    pbc = np.asarray(atoms.pbc, bool)
    reach = 2.0 * float(np.max(cutoffs)) if len(cutoffs) else 0.0
    periodic_widths = _widths(cell)[pbc] if pbc.all() else np.array([0.0])
    wide = bool(np.all(periodic_widths > 1.01 * reach))
    use_tree = method == "kdtree" or (method == "auto" and len(atoms) >= KDTREE_MIN_BEADS)
    if not (use_tree and wide and pbc.all()):
        return neighbor_list("ijdS", atoms, cutoffs, self_interaction=False)
    return _tree_pairs(atoms.get_positions(), cell, np.asarray(cutoffs, float), reach)


def _tree_pairs(pos: np.ndarray, cell: np.ndarray, cutoffs: np.ndarray, reach: float):
    """The k-d tree search of :func:`neighbour_pairs` on a fully periodic wide cell."""
    from scipy.spatial import cKDTree

    n = len(pos)
    floor = np.floor(pos @ np.linalg.inv(cell))
    wrapped = pos - floor @ cell
    images = np.array(np.meshgrid(*[(-1, 0, 1)] * 3, indexing="ij")).reshape(3, -1).T
    points = (wrapped[None, :, :] + (images @ cell)[:, None, :]).reshape(-1, 3)
    tree = cKDTree(points)
    pairs = tree.query_ball_point(wrapped, reach, return_sorted=True)
    counts = np.fromiter((len(p) for p in pairs), int, n)
    flat = np.fromiter((q for p in pairs for q in p), int, int(counts.sum()))
    i = np.repeat(np.arange(n), counts)
    image, j = np.divmod(flat, n)
    t = images[image]
    D = points[flat] - wrapped[i]
    dist = np.linalg.norm(D, axis=1)
    keep = (dist < cutoffs[i] + cutoffs[j]) & ~((i == j) & np.all(t == 0, axis=1))
    i, j, t, dist = i[keep], j[keep], t[keep], dist[keep]
    S = (t - floor[j] + floor[i]).astype(int)
    return i, j, dist, S
