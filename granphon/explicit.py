"""An explicit contact table turned into a directed contact list (``from_contacts``).

:meth:`GranularCrystal.from_contacts <granphon.GranularCrystal.from_contacts>` builds
a crystal from a packing and a table of its contacts, each with its own stiffness and,
optionally, the normal force it carries in the reference state (a relaxed
polydisperse packing, :mod:`granphon.statics`, or a DEM packing read back from
LAMMPS, :mod:`granphon.io.lammps.packing`).  The table is a mapping of arrays, each
undirected contact once:

==========  ==========  =====================================================
key         shape       meaning
==========  ==========  =====================================================
``i, j``    (C,) int    bead indices
``shift``   (C, 3) int  cell shift: bead ``j``'s image is at
                        ``positions[j] + shift @ cell``; ``D`` = that minus
                        ``positions[i]``
``k_n``     (C,)        normal stiffness, N/m (finite, > 0)
``k_s``     (C,)        sliding stiffness, N/m (finite, >= 0)
``g_b``     (C,)        rolling stiffness, N m/rad (optional, default 0, >= 0)
``g_t``     (C,)        twisting stiffness, N m/rad (optional, default 0, >= 0)
``force``   (C,)        compressive normal force, N (optional, default 0;
                        > 0 pushes the beads apart, < 0 is tension)
``eta_n``,  (C,)        dashpots in parallel with the springs (optional,
``eta_s``,              default 0, >= 0; N s/m for ``eta_n, eta_s``, N m s/rad
``eta_b``,              for ``eta_b, eta_t``; :mod:`granphon.damping`)
``eta_t``
==========  ==========  =====================================================

Other keys (``"overlap"``, ...) are ignored.  :func:`explicit_contacts` checks the
table (shapes, indices, each contact once, finite stiffnesses of the right sign, beads
whose surfaces meet within :data:`GAP_TOLERANCE`) and returns the
:class:`~granphon.contact_list.Contacts` list with both directions of every contact,
its lever arms (:func:`~granphon.contact_list.lever_arms`) and its force (the
geometric stiffness of :mod:`granphon.prestress`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from ase import Atoms

from .contact_list import Contacts, _positive_shifts, lever_arms
from .errors import GranphonError
from .walls import Wall, WallContacts, find_wall_contacts

if TYPE_CHECKING:
    import granphon.contact_list

__all__ = ["GAP_TOLERANCE", "REQUIRED", "explicit_contacts", "explicit_wall_contacts"]

#: Largest relative gap or overlap ``| |D| - (r_i + r_j) | / (r_i + r_j)`` of a listed
#: contact (dimensionless): the surfaces of two beads in contact meet within the overlap
#: scale (Hertz overlaps of glass beads are ~1e-5 of a diameter, soft DEM packings
#: ~1e-2); a listed pair further apart is a wrong index or shift.
GAP_TOLERANCE = 0.05

#: Keys every contact table needs.
REQUIRED = ("i", "j", "shift", "k_n", "k_s")

_STIFFNESS = (("k_n", "N/m"), ("k_s", "N/m"), ("g_b", "N m/rad"), ("g_t", "N m/rad"))
_DASHPOTS = (("eta_n", "N s/m"), ("eta_s", "N s/m"), ("eta_b", "N m s/rad"), ("eta_t", "N m s/rad"))


def _column(table: Mapping, name: str, shape: tuple, default: float | None = None) -> np.ndarray:
    """``table[name]`` as a float array of ``shape``, or a GranphonError."""
    if name not in table:
        if default is None:
            raise GranphonError(
                f"the contact table has no {name!r}: give arrays {', '.join(REQUIRED)} (and "
                "optionally g_b, g_t, force), one entry per undirected contact"
            )
        return np.full(shape, float(default))
    try:
        values = np.asarray(table[name], float)
    except (TypeError, ValueError):
        raise GranphonError(
            f"contact table {name!r} must be real numbers, got {type(table[name]).__name__}"
        ) from None
    if values.shape != shape:
        raise GranphonError(
            f"contact table {name!r} has shape {values.shape}, expected {shape} (one entry per "
            f"contact, {shape[0]} contacts as in 'i')"
        )
    if not np.all(np.isfinite(values)):
        bad = int(np.flatnonzero(~np.isfinite(values).reshape(shape[0], -1).all(1))[0])
        raise GranphonError(f"contact table {name!r} is not finite at contact {bad}")
    return values


def _integers(table: Mapping, name: str, shape: tuple) -> np.ndarray:
    """``table[name]`` as an int array of ``shape`` (integer-valued floats accepted)."""
    values = _column(table, name, shape)
    rounded = np.rint(values)
    if np.any(rounded != values):
        bad = int(np.flatnonzero((rounded != values).reshape(shape[0], -1).any(1))[0])
        raise GranphonError(
            f"contact table {name!r} must hold integers, got "
            f"{values.reshape(shape[0], -1)[bad].tolist()} at contact {bad}"
        )
    return rounded.astype(int)


def _check_indices(i: np.ndarray, j: np.ndarray, shift: np.ndarray, atoms: Atoms) -> None:
    """Indices in range, shifts only along periodic axes, no bead touching itself."""
    n = len(atoms)
    for name, idx in (("i", i), ("j", j)):
        bad = (idx < 0) | (idx >= n)
        if np.any(bad):
            k = int(np.argmax(bad))
            raise GranphonError(
                f"contact {k}: bead index {name} = {idx[k]} is out of range for a packing of "
                f"{n} beads (indices 0 .. {n - 1})"
            )
    across = (shift != 0) & ~np.asarray(atoms.pbc, bool)
    if np.any(across):
        k = int(np.argmax(across.any(1)))
        raise GranphonError(
            f"contact {k} ({i[k]}-{j[k]}) has shift {shift[k].tolist()} along a non-periodic "
            f"direction (pbc {np.asarray(atoms.pbc).tolist()}): shifts must be 0 there"
        )
    itself = (i == j) & ~shift.any(1)
    if np.any(itself):
        k = int(np.argmax(itself))
        raise GranphonError(
            f"contact {k} joins bead {i[k]} to itself (shift 0): a bead touches only other "
            "beads or its own periodic images (a non-zero shift)"
        )


def _check_once(i: np.ndarray, j: np.ndarray, shift: np.ndarray) -> None:
    """Each undirected contact once: ``(i, j, S)`` and ``(j, i, -S)`` are the same."""
    flip = (i > j) | ((i == j) & ~_positive_shifts(shift))
    key = np.column_stack(
        [np.where(flip, j, i), np.where(flip, i, j), np.where(flip[:, None], -shift, shift)]
    )
    _, first, inverse, counts = np.unique(
        key, axis=0, return_index=True, return_inverse=True, return_counts=True
    )
    if np.any(counts > 1):
        group = int(np.argmax(counts > 1))
        rows = np.flatnonzero(inverse.ravel() == group)
        raise GranphonError(
            f"contacts {rows.tolist()} are the same contact ({i[rows[0]]}-{j[rows[0]]}, shift "
            f"{shift[rows[0]].tolist()}; a contact seen from the other bead has i, j swapped "
            "and the shift negated): list each undirected contact once"
        )


def _check_stiffness(values: dict[str, np.ndarray]) -> None:
    """``k_n > 0``; ``k_s, g_b, g_t`` and the dashpots ``>= 0``."""
    for name, unit in _STIFFNESS + _DASHPOTS:
        arr = values[name]
        bad = arr <= 0 if name == "k_n" else arr < 0
        if np.any(bad):
            k = int(np.argmax(bad))
            rule = "positive" if name == "k_n" else "non-negative"
            raise GranphonError(
                f"contact {k}: {name} = {arr[k]!r} {unit}, but every contact's {name} must be "
                f"{rule}"
            )


def _check_geometry(
    i: np.ndarray, j: np.ndarray, length: np.ndarray, r_i: np.ndarray, r_j: np.ndarray, tol: float
) -> None:
    """The surfaces meet: ``|D|`` within ``tol`` (relative) of ``r_i + r_j``, and the
    contact plane lies between the two centres."""
    touch = r_i + r_j
    gap = length - touch
    far = np.abs(gap) > tol * touch
    arm_i, arm_j = lever_arms(length, r_i, r_j)
    far |= (arm_i <= 0) | (arm_j <= 0)
    if np.any(far):
        k = int(np.argmax(far))
        kind = "gap" if gap[k] > 0 else "overlap"
        raise GranphonError(
            f"contact {k} ({i[k]}-{j[k]}): centre distance {length[k]:.6g} m but radii "
            f"{r_i[k]:.6g} + {r_j[k]:.6g} = {touch[k]:.6g} m, a {kind} of "
            f"{abs(gap[k]) / touch[k]:.3g} of the contact distance (tolerance {tol:g}): these "
            "beads do not touch; check the indices, the shift (bead j's image is at "
            "positions[j] + shift @ cell) and the diameters"
        )


def explicit_contacts(
    atoms: Atoms, table: Mapping, prestress: bool = True, tolerance: float = GAP_TOLERANCE
) -> granphon.contact_list.Contacts:
    """The directed :class:`~granphon.contact_list.Contacts` of an explicit table.

    Parameters
    ----------
    atoms : ase.Atoms
        A validated packing (positions, cell in m; ``diameter`` in m).
    table : Mapping of str to array_like
        The contact table (module docstring), each undirected contact once.
    prestress : bool
        Keep the table's ``force`` (N) as the contacts' prestress; False sets it to 0.
    tolerance : float
        Largest relative gap or overlap of a contact (:data:`GAP_TOLERANCE`).

    Returns
    -------
    granphon.contact_list.Contacts
        ``2 C`` directed contacts: the table's, then the reversed ones.

    Raises
    ------
    GranphonError
        Not a mapping; a missing key, a wrong shape, a non-finite or non-integer entry;
        an index out of range, a shift along a non-periodic axis, a bead touching itself,
        a contact listed twice; ``k_n <= 0`` or a negative ``k_s``, ``g_b``, ``g_t``;
        beads whose surfaces do not meet.
    """
    if not isinstance(table, Mapping):
        raise GranphonError(
            f"contacts must be a mapping of arrays (a dict with {', '.join(REQUIRED)}, ...), "
            f"got {type(table).__name__}"
        )
    try:
        tol = float(tolerance)
    except (TypeError, ValueError):
        tol = float("nan")
    if not 0 < tol < 0.5:
        raise GranphonError(f"tolerance must be a relative gap in (0, 0.5), got {tolerance!r}")
    C = int(np.size(table.get("i", [])))
    if C == 0:
        raise GranphonError("the contact table has no contacts: give at least one in 'i', 'j'")
    i, j = _integers(table, "i", (C,)), _integers(table, "j", (C,))
    shift = _integers(table, "shift", (C, 3))
    _check_indices(i, j, shift, atoms)
    _check_once(i, j, shift)
    stiff = {
        name: _column(table, name, (C,), None if name in REQUIRED else 0.0)
        for name, _ in _STIFFNESS + _DASHPOTS
    }
    _check_stiffness(stiff)
    force = _column(table, "force", (C,), 0.0) if prestress else np.zeros(C)
    pos = atoms.get_positions()
    radius = np.asarray(atoms.arrays["diameter"], float) / 2
    D = pos[j] + shift @ np.asarray(atoms.cell) - pos[i]
    length = np.linalg.norm(D, axis=1)
    _check_geometry(i, j, length, radius[i], radius[j], tol)
    arm_i, arm_j = lever_arms(length, radius[i], radius[j])
    vector = np.concatenate([D, -D])
    return Contacts(
        i=_both(i, j),
        j=_both(j, i),
        shift=_both(shift, -shift),
        vector=vector,
        normal=vector / _both(length, length)[:, None],
        r_i=_both(radius[i], radius[j]),
        r_j=_both(radius[j], radius[i]),
        **{name: _both(v, v) for name, v in stiff.items()},
        reverse=_both(np.arange(C, 2 * C), np.arange(C)),
        arm_i=_both(arm_i, arm_j),
        arm_j=_both(arm_j, arm_i),
        force=_both(force, force),
    )


def _both(forward: np.ndarray, reversed_: np.ndarray) -> np.ndarray:
    """The forward contacts' values followed by the reversed contacts'."""
    return np.concatenate([forward, reversed_])


def explicit_wall_contacts(atoms: Atoms, walls: Sequence[Wall] | None) -> WallContacts:
    """The bead-wall contacts of a crystal without a contact law: every wall must carry
    its own (``Wall(point, normal, contact=law)``); detected as for
    ``GranularCrystal(atoms, law, walls=walls)`` (tolerance 1e-3)."""
    for w, wall in enumerate(walls or ()):
        if isinstance(wall, Wall) and wall.contact is None:
            raise GranphonError(
                f"wall {w} has no contact law, and a crystal built from a contact table has "
                "none to lend it: give each wall its own, Wall(point, normal, contact=law)"
            )
    return find_wall_contacts(atoms, walls, None, 1e-3)
