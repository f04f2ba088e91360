"""Zero-frequency branches away from Gamma: mechanisms of a packing, found and explained.

A stable 3D crystal has zero frequencies only at ``k = 0`` (the rigid translations,
and gear modes in some frictional packings).  A whole branch at ``omega = 0`` for
``k != 0`` is a mechanism: a motion that deforms no contact.  Typical causes:

* frictionless contacts (``k_s = 0``) without rolling and twisting resistance: a
  bead's rotation loads no contact, so every rotation is free (three zero branches
  per bead);
* a bead held by too few contacts: with one contact it rolls on its partner and
  spins about the contact normal unless ``g_b, g_t > 0`` (three zero branches);
* parts of the packing that do not touch each other (layers, chains): the contact
  network does not span every periodic direction, so waves whose wave vector is
  normal to the parts (rigid motions of each part) have zero frequency.

:func:`zero_mode_report` counts the zero frequencies at a few generic wave vectors
(pseudo-random points of the Brillouin zone, fixed seed, so the answer is
reproducible) relative to the largest frequency there, says which beads and which
degrees of freedom move in them, and checks that the contact network is connected
and spans the periodic directions (:func:`network_span`), which catches the
mechanisms that live on planes or lines of the Brillouin zone only.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .errors import GranphonError, MechanismWarning, check_int, check_positive

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "ZeroModeReport",
    "zero_mode_report",
    "network_span",
    "warn_mechanisms",
    "MECHANISM_TOLERANCE",
    "CHECK_MAX_BEADS",
]

#: A frequency below this fraction of the largest one at the same k counts as zero.
MECHANISM_TOLERANCE = 1e-6

#: Crystals of at most this many beads are checked for mechanisms when built.
CHECK_MAX_BEADS = 200

#: Degrees of freedom of a bead, in granphon's order.
DOF_NAMES = ("u_x", "u_y", "u_z", "w_x", "w_y", "w_z")


@dataclass(frozen=True)
class ZeroModeReport:
    """Zero-frequency modes at generic wave vectors (mechanisms).

    Attributes
    ----------
    n_zero : int
        Number of zero-frequency branches (the smallest count over the sampled k).
    k : ndarray (n_samples, 3)
        The generic wave vectors sampled, Cartesian rad/m.
    bead_weight : ndarray (n_beads,)
        Share of the zero modes' weight on each bead (sums to 1; empty if none).
    dof_weight : ndarray (6,)
        Share on each degree of freedom ``u_x, u_y, u_z, w_x, w_y, w_z`` (sums to 1).
    causes : tuple of str
        Likely causes, in words.
    n_components : int
        Connected parts of the contact network (1 for a connected packing).
    span : int
        Number of independent periodic directions the network connects (3 for a
        3D-connected crystal, 2 for layers that do not touch, 1 for chains).
    """

    n_zero: int
    k: np.ndarray
    bead_weight: np.ndarray
    dof_weight: np.ndarray
    causes: tuple[str, ...]
    n_components: int = 1
    span: int = 3
    dimension: int = 3
    anchored: bool = False

    @property
    def connected(self) -> bool:
        """The contact network is one part spanning every periodic direction, or every
        part is held by a wall."""
        return self.anchored or (self.n_components == 1 and self.span == self.dimension)

    @property
    def ok(self) -> bool:
        """True when there is no mechanism: no zero branch and a connected network."""
        return self.n_zero == 0 and self.connected

    @property
    def rotational(self) -> float:
        """Fraction of the zero modes' weight in rotations."""
        return float(self.dof_weight[3:].sum()) if self.n_zero else 0.0

    @property
    def beads(self) -> np.ndarray:
        """Indices of the beads that carry the zero modes (weight above 1e-6)."""
        return np.flatnonzero(self.bead_weight > 1e-6)

    def message(self) -> str:
        """One paragraph for a warning or an error."""
        if self.ok:
            return "no zero-frequency branch away from k = 0"
        if not self.n_zero:
            return (
                f"the contact network has {self.n_components} separate part(s) spanning "
                f"{self.span} of {self.dimension} periodic directions: parts of the packing do "
                "not touch (layers or chains), so waves with k normal to them have zero frequency "
                "(rigid motion of each part). Check the cell, the diameters and the contact "
                "tolerance."
            )
        dof = ", ".join(
            f"{name} {w:.0%}"
            for name, w in zip(DOF_NAMES, self.dof_weight, strict=True)
            if w > 0.01
        )
        beads = self.beads
        shown = ", ".join(map(str, beads[:10])) + (" ..." if len(beads) > 10 else "")
        return (
            f"{self.n_zero} zero-frequency branch(es) at generic k != 0 (mechanisms: motions "
            f"that deform no contact), on bead(s) {shown} ({dof}). Likely cause: "
            + "; ".join(self.causes)
            + ". Frequencies of these branches are exactly zero, not a numerical artefact; "
            "see crystal.zero_mode_report() for the beads and degrees of freedom."
        )

    def __repr__(self) -> str:
        return f"ZeroModeReport(n_zero={self.n_zero}: {self.message()})"


def _generic_k(crystal: GranularCrystal, n_samples: int) -> np.ndarray:
    rng = np.random.default_rng(20240611)
    # away from the planes k_i = 0 and the zone faces, where extra modes may vanish
    frac = rng.uniform(0.11, 0.39, size=(n_samples, 3)) * rng.choice([-1, 1], (n_samples, 3))
    return frac @ crystal.reciprocal_cell


def _causes(
    crystal: GranularCrystal,
    bead_weight: np.ndarray,
    dof_weight: np.ndarray,
    n_parts: int,
    span: int,
) -> tuple[str, ...]:
    c = crystal.contacts
    out = []
    walls = crystal.wall_contacts
    if n_parts > 1 or span < crystal.dimension and not _anchored(crystal):
        out.append(
            f"the contact network has {n_parts} separate part(s) and connects only {span} of "
            f"{crystal.dimension} periodic directions (layers or chains that do not touch)"
        )
    rot = dof_weight[3:].sum()
    free_rot = (c.k_s == 0) & (c.g_b == 0)
    if rot > 0.5 and np.any(free_rot):
        out.append(
            f"{int(free_rot.sum()) // 2} contact(s) with k_s = 0 and g_b = 0 (frictionless) "
            "do not resist bead rotation: give them sliding or rolling stiffness"
        )
    if len(walls) and np.any(walls.g_b == 0):
        out.append(
            "beads on a wall without rolling resistance (g_b = 0) roll on it, and without "
            "twisting resistance (g_t = 0) spin about its normal: give the wall contact g_b, "
            "g_t > 0 to lift these branches"
        )
    if crystal.dimension == 2 and not len(walls) and np.all(c.g_b == 0):
        normal = np.cross(*crystal.cell[crystal.pbc])
        normal = np.abs(normal / np.linalg.norm(normal)) ** 2
        flexural = float(dof_weight[:3] @ normal + dof_weight[3:] @ (1 - normal))
        if flexural > 0.5:
            out.append(
                "a frictional layer (g_b = 0) has no bending stiffness: out-of-plane "
                "(flexural) motion combined with rolling deforms no contact; rolling "
                "resistance g_b > 0 lifts it"
            )
    coordination = c.coordination(crystal.n_beads)
    coordination = coordination + np.bincount(walls.bead, minlength=crystal.n_beads)
    weak = np.flatnonzero((coordination < 3) & (bead_weight > 1e-6))
    if len(weak):
        out.append(
            f"bead(s) {weak[:10].tolist()} have fewer than 3 contacts "
            f"({coordination[weak[:10]].tolist()}): they can move or spin freely"
        )
    if not out:
        out.append("the contact network does not constrain every degree of freedom")
    return tuple(out)


def zero_mode_report(
    crystal: GranularCrystal,
    n_samples: int = 3,
    tolerance: float = MECHANISM_TOLERANCE,
) -> ZeroModeReport:
    """Count and describe the zero-frequency branches at generic wave vectors.

    Parameters
    ----------
    crystal : GranularCrystal
    n_samples : int
        Number of pseudo-random wave vectors (fixed seed) in the Brillouin zone.
    tolerance : float
        Relative frequency (against the largest at the same k) that counts as zero.
    """
    n_samples = check_int("n_samples (generic wave vectors)", n_samples, 1)
    tolerance = check_positive("tolerance (relative frequency that counts as zero)", tolerance)
    if tolerance >= 1:
        raise GranphonError(
            f"tolerance is relative to the largest frequency at the same k and must be below "
            f"1, got {tolerance!r}"
        )
    n_parts, span = network_span(crystal)
    extra = dict(dimension=crystal.dimension, anchored=_anchored(crystal))
    k = _generic_k(crystal, n_samples)
    omega = crystal.omega(k)  # eigenvalues only; eigenvectors if there is a zero branch
    zero = omega <= tolerance * omega.max(axis=1, keepdims=True)
    n_zero = int(zero.sum(axis=1).min())
    n = crystal.n_beads
    if n_zero == 0:
        return ZeroModeReport(0, k, np.zeros(n), np.zeros(6), (), n_parts, span, **extra)
    modes = crystal.modes(k)
    zero = modes.omega <= tolerance * modes.omega.max(axis=1, keepdims=True)
    p = np.einsum("sdm,sm->d", np.abs(modes.eigenvectors) ** 2, zero).reshape(n, 6)
    p = p / p.sum()
    bead_weight, dof_weight = p.sum(axis=1), p.sum(axis=0)
    causes = _causes(crystal, bead_weight, dof_weight, n_parts, span)
    return ZeroModeReport(n_zero, k, bead_weight, dof_weight, causes, n_parts, span, **extra)


def _components(crystal: GranularCrystal) -> np.ndarray:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    c = crystal.contacts
    n = crystal.n_beads
    adjacency = csr_matrix((np.ones(len(c.i)), (c.i, c.j)), shape=(n, n))
    return connected_components(adjacency, directed=False)[1]


def _anchored(crystal: GranularCrystal) -> bool:
    """Every part of the contact network touches a wall."""
    held = crystal.wall_contacts.bead
    if not len(held):
        return False
    label = _components(crystal)
    return bool(np.all(np.isin(label, label[held])))


def warn_mechanisms(crystal: GranularCrystal, stacklevel: int = 3) -> ZeroModeReport | None:
    """Emit one :class:`~granphon.errors.MechanismWarning` if the crystal has mechanisms
    (:func:`zero_mode_report`); the check of :class:`GranularCrystal` at construction.

    Skipped (returns None) above :data:`CHECK_MAX_BEADS` beads (it costs a few
    eigensolves), and for a packing whose dynamical matrix is not positive (its
    frequencies raise their own error when asked for).
    """
    if crystal.n_beads > CHECK_MAX_BEADS:
        return None
    try:
        report = zero_mode_report(crystal)
    except GranphonError:
        return None
    if not report.ok:
        warnings.warn(report.message(), MechanismWarning, stacklevel=stacklevel)
    return report


def network_span(crystal: GranularCrystal) -> tuple[int, int]:
    """Connected parts of the contact network and the periodic directions it spans.

    Each contact ``i -> j`` with cell shift ``S`` is an edge of the quotient graph; a
    closed loop of contacts has a net shift, and the rank of all loop shifts is the
    number of periodic directions along which the network is connected.  The loop
    shifts are the part of the edge shifts orthogonal to the cut space of the graph:
    ``S - B off`` with ``off`` the least-squares bead offsets (``B`` the incidence
    matrix), found by sparse LSQR, so the cost is linear in the number of contacts.

    Returns
    -------
    n_components, span : int
    """
    from scipy.sparse import csr_matrix
    from scipy.sparse.linalg import lsqr

    c = crystal.contacts
    n = crystal.n_beads
    one = np.ones(len(c.i))
    n_parts = int(_components(crystal).max(initial=-1)) + 1
    rows = np.arange(len(c.i))
    incidence = csr_matrix(
        (np.concatenate([one, -one]), (np.concatenate([rows, rows]), np.concatenate([c.j, c.i]))),
        shape=(len(c.i), n),
    )
    shift = c.shift.astype(float)
    loops = np.stack(
        [
            shift[:, a] - incidence @ lsqr(incidence, shift[:, a], atol=1e-12, btol=1e-12)[0]
            for a in range(3)
        ],
        axis=1,
    )
    sing = np.linalg.svd(loops, compute_uv=False)
    span = int(np.sum(sing > 1e-6 * max(float(sing.max(initial=0.0)), 1.0)))
    return int(n_parts), span
