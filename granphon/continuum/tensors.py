"""Constitutive tensors of the micro-macro transition (paper, Sec. V).

Every tensor is a lattice sum over the crystal's own directed contact list
(:attr:`GranularCrystal.contacts`: each contact appears once from each bead), over
every bead of the cell, divided by **twice** the cell volume.  For one bead per cell
this is the paper's ``1 / V_cell`` with ``V_cell = 2 V_primitive`` (``sqrt(2) a^3``
for FCC, Sec. VI); for ``n`` beads it is Love's average over the cell.

Index order is the paper's (``K_jk = k_n n_j n_k + k_s (delta_jk - n_j n_k)``,
``G_jk = g_t n_j n_k + g_b (delta_jk - n_j n_k)``, ``D`` the branch vector):

==========  ==========================================================  ============
tensor      lattice sum (``V = 2 V_cell``)                               label
==========  ==========================================================  ============
C_ijkl      1/(4V) sum K_jk D_l D_i + K_ik D_l D_j + K_jl D_k D_i
            + K_il D_k D_j (symmetrised)                                 ``eqC2``
C_raw       1/V sum K_jk D_l D_i                                         ``eqC``
D_ijklm     1/(2V) sum K_jk D_l D_m D_i
E_ijklmn    1/(6V) sum K_jk D_l D_m D_n D_i
F_ijklmn    -1/(12V) sum K_jk D_l D_m D_n D_i
M_ijm       1/V sum K_jk eps_klm D_l D_i                                 ``eqM``
N_ijmp      1/(2V) sum K_jk eps_klm D_l D_p D_i
P_ijmpq     1/(4V) sum K_jk eps_klm D_l D_p D_q D_i                       ``eqP``
Q_ijkl      1/V sum G_jk D_l D_i                                         ``eqQtensorFCC``
R_ijklp     1/(2V) sum G_jk D_l D_p D_i
S_ijnml     1/(2V) sum G_jk eps_knm D_l D_i                              ``eqStensorFCC``
T_ijnmlp    1/(4V) sum G_jk eps_knm D_l D_p D_i
==========  ==========================================================  ============

Units (SI): C in N/m^2 (Pa), D in N/m, E and F in N, M in N/m^2, N in N/m,
P in N, Q, S in N (= N m / m), R, T in N m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..contacts import contact_matrices
from ..errors import GranphonError

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = [
    "ConstitutiveTensors",
    "tensors",
    "levi_civita",
    "voigt",
    "VOIGT_PAPER",
    "VOIGT_STANDARD",
    "central_symmetry_report",
]

#: The paper's Voigt pairs (I, J) in {11, 22, 33, 12, 13, 23} (zero-based).
VOIGT_PAPER = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
#: The standard Voigt pairs 11, 22, 33, 23, 13, 12 (zero-based).
VOIGT_STANDARD = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))

#: Names of the odd-order tensors, which vanish for a centrosymmetric contact star.
ODD_TENSORS = ("D", "N", "R", "T")
#: Number of branch-vector factors in each lattice sum (sets its natural magnitude).
_NDF = {"C": 2, "D": 3, "E": 4, "F": 4, "M": 2, "N": 3, "P": 4, "Q": 2, "R": 3, "S": 2, "T": 3}


def levi_civita() -> np.ndarray:
    """The permutation symbol ``eps_ijk``, shape (3, 3, 3)."""
    eps = np.zeros((3, 3, 3))
    eps[0, 1, 2] = eps[1, 2, 0] = eps[2, 0, 1] = 1.0
    eps[0, 2, 1] = eps[2, 1, 0] = eps[1, 0, 2] = -1.0
    return eps


def voigt(C: np.ndarray, order: str = "paper") -> np.ndarray:
    """6x6 Voigt matrix ``C_IJ = C_ijkl`` of a 4th-order tensor (no factors of 2).

    Parameters
    ----------
    C : ndarray (3, 3, 3, 3)
        Stiffness in Pa.
    order : {"paper", "standard"}
        ``"paper"``: (11, 22, 33, 12, 13, 23), the paper's ordering (Sec. VI);
        ``"standard"``: (11, 22, 33, 23, 13, 12).
    """
    pairs = {"paper": VOIGT_PAPER, "standard": VOIGT_STANDARD}.get(order)
    if pairs is None:
        raise GranphonError(f"unknown Voigt order {order!r}: use 'paper' or 'standard'")
    out = np.empty((6, 6))
    for a, (i, j) in enumerate(pairs):
        for b, (k, l) in enumerate(pairs):
            out[a, b] = C[i, j, k, l]
    return out


@dataclass(frozen=True)
class ConstitutiveTensors:
    """The constitutive tensors of one crystal (paper, Sec. V) and its densities.

    Attributes
    ----------
    C, C_raw, D, E, F, M, N, P, Q, R, S, T : ndarray
        See the module docstring (paper's index order, SI units).
    rho : float
        Mass per volume of the packing, kg/m^3 (``eta rho_b`` for equal beads).
    J : float
        Moment of inertia per volume, kg/m (``sqrt(2) I_b / a^3`` for FCC).
    volume : float
        Cell volume ``V_cell`` (m^3) of the crystal; the sums are divided by ``2 V_cell``.
    n_beads : int
        Beads per cell.
    per_bead : dict
        Odd-order tensors summed over the contacts of each bead separately:
        ``{"D": (n, 3,3,3,3,3), "N": ..., "R": ..., "T": ..., "force": (n,3,3,3)}`` where
        ``force`` is the first moment ``sum K_jk D_l`` (N), the coupling of a homogeneous
        strain to a bead's net force (internal strain).
    diameter : float
        Mean bead diameter, m (a length scale for reports).
    C_antisym : ndarray (3, 3, 3, 3) or None
        Antisymmetric (in ``ij``) part of ``d sigma_ij / d eps_kl`` (Pa): the torque a
        strain exerts through a strain-spin coupling.  None for the paper's (affine)
        tensors, which drop it (eq. ``eqC2``); set by ``relaxed=True``
        (:func:`granphon.continuum.relaxed.relaxed_tensors`).
    C_classical : ndarray (3, 3, 3, 3) or None
        Stiffness (Pa) of the classical model when it differs from ``C``: with
        ``relaxed=True`` the spin is condensed too (``C - L K^-1 L``, a Cauchy medium).
        None: the classical model uses ``C``.
    relaxed : bool
        True if the internal relaxation of the cell is included (C, C_raw, M; static).
    spin_relaxed : bool
        True if ``Q`` also includes the relaxation at the spin frequency (exact ``k^2``
        curvature of the rotational branches; :mod:`granphon.continuum.spin_relaxation`).
    """

    C: np.ndarray
    C_raw: np.ndarray
    D: np.ndarray
    E: np.ndarray
    F: np.ndarray
    M: np.ndarray
    N: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    S: np.ndarray
    T: np.ndarray
    rho: float
    J: float
    volume: float
    n_beads: int
    diameter: float
    k_scale: float = 1.0
    g_scale: float = 1.0
    per_bead: dict = field(default_factory=dict, repr=False)
    C_antisym: np.ndarray | None = field(default=None, repr=False)
    C_classical: np.ndarray | None = field(default=None, repr=False)
    relaxed: bool = False
    spin_relaxed: bool = False

    def voigt(self, order: str = "paper") -> np.ndarray:
        """Voigt 6x6 of the symmetrised ``C`` (Pa); ``order`` ``"paper"`` or ``"standard"``."""
        return voigt(self.C, order)

    def scale_of(self, name: str) -> float:
        """Natural magnitude of tensor ``name``: ``k a^p / V`` (or ``g a^p / V`` for the
        couple-stress tensors, with ``g >= k a^2``) for a sum with ``p`` branch vectors;
        used to decide what counts as zero."""
        base = self.g_scale if name in ("Q", "R", "S", "T") else self.k_scale
        return base * self.diameter ** _NDF[name] / (2 * self.volume)

    def vanishes(self, name: str, rtol: float = 1e-10) -> bool:
        """True if tensor ``name`` is zero to ``rtol`` of its natural magnitude."""
        return bool(np.max(np.abs(getattr(self, name))) <= rtol * self.scale_of(name))


def _sums(b, K, G, eps):
    """Unnormalised lattice sums over contacts: branch vectors ``b`` (E, 3) in m (the
    paper's ``D``, not the tensor ``D``), ``K``, ``G`` (E, 3, 3) -> dict of tensors."""
    KD = np.einsum("ejk,el->ejkl", K, b)  # K_jk D_l
    Ke = np.einsum("ejk,klm,el->ejm", K, eps, b)  # K_jk eps_klm D_l
    Ge = np.einsum("ejk,knm->ejnm", G, eps)  # G_jk eps_knm
    out = {
        "C_raw": np.einsum("ejkl,ei->ijkl", KD, b),
        "D": np.einsum("ejkl,em,ei->ijklm", KD, b, b) / 2,
        "E6": np.einsum("ejkl,em,en,ei->ijklmn", KD, b, b, b),
        "M": np.einsum("ejm,ei->ijm", Ke, b),
        "N": np.einsum("ejm,ep,ei->ijmp", Ke, b, b) / 2,
        "P": np.einsum("ejm,ep,eq,ei->ijmpq", Ke, b, b, b) / 4,
        "Q": np.einsum("ejk,el,ei->ijkl", G, b, b),
        "R": np.einsum("ejk,el,ep,ei->ijklp", G, b, b, b) / 2,
        "S": np.einsum("ejnm,el,ei->ijnml", Ge, b, b) / 2,
        "T": np.einsum("ejnm,el,ep,ei->ijnmlp", Ge, b, b, b) / 4,
    }
    return out


def tensors(crystal: GranularCrystal, relaxed: bool = False) -> ConstitutiveTensors:
    """Constitutive tensors of a :class:`~granphon.GranularCrystal` by the defining
    lattice sums (paper, eqs. ``eqC``, ``eqC2``, ``eqM``, ``eqP``, ``eqQtensorFCC``,
    ``eqStensorFCC`` and the unlabelled D, E, F, N, R, T of Sec. V).

    The sums run over ``crystal.contacts`` (every directed contact of every bead in the
    cell), divided by ``2 * crystal.volume``.  ``rho = sum m / V_cell`` (kg/m^3) and
    ``J = sum I / V_cell`` (kg/m).

    With ``relaxed=True`` the internal relaxation of a multi-bead cell (Born's method of
    long waves) is included in ``C``, ``C_raw`` and ``M`` (and ``C_antisym``,
    ``C_classical``), and where well defined in ``Q`` at the spin frequency, see
    :mod:`granphon.continuum.relaxed`: then the long-wave sound speeds of every model
    equal the lattice's (and, with ``spin_relaxed``, the curvature of the rotational
    branches).  For one bead per cell (FCC, BCC, SC) it changes nothing.

    Raises
    ------
    GranphonError
        If the crystal has no contacts (its continuum limit is undefined).
    """
    if not isinstance(relaxed, (bool, np.bool_)):
        raise GranphonError(f"relaxed must be True or False, got {relaxed!r}")
    c = getattr(crystal, "contacts", None)
    if c is None or len(c) == 0:
        raise GranphonError(
            "the crystal has no contacts, so its constitutive tensors (and continuum limit) "
            "are undefined: build a GranularCrystal whose beads touch"
        )
    eps = levi_civita()
    K, G = contact_matrices(c.normal, c.k_n, c.k_s, c.g_b, c.g_t)
    b = c.vector  # branch vectors (the paper's D), m
    V = 2.0 * crystal.volume
    s = _sums(b, K, G, eps)
    C_raw = s["C_raw"] / V
    # eqC2: C_ijkl = 1/(4V) sum K_jk D_l D_i + K_ik D_l D_j + K_jl D_k D_i + K_il D_k D_j
    C = 0.25 * (
        C_raw
        + C_raw.transpose(1, 0, 2, 3)
        + C_raw.transpose(0, 1, 3, 2)
        + C_raw.transpose(1, 0, 3, 2)
    )
    E6 = s["E6"] / V
    per_bead = {}
    nb = crystal.n_beads
    KD = np.einsum("ejk,el->ejkl", K, b)
    Ke = np.einsum("ejk,klm,el->ejm", K, eps, b)
    Ge = np.einsum("ejk,knm->ejnm", G, eps)
    per_contact = {
        "D": np.einsum("ejkl,em,ei->eijklm", KD, b, b) / (2 * V),
        "N": np.einsum("ejm,ep,ei->eijmp", Ke, b, b) / (2 * V),
        "R": np.einsum("ejk,el,ep,ei->eijklp", G, b, b, b) / (2 * V),
        "T": np.einsum("ejnm,el,ep,ei->eijnmlp", Ge, b, b, b) / (4 * V),
        "force": KD,
        "moment": Ke,
    }
    for name, arr in per_contact.items():
        acc = np.zeros((nb,) + arr.shape[1:])
        np.add.at(acc, c.i, arr)
        per_bead[name] = acc
    a = float(np.mean(crystal.diameter))
    kmax = float(max(np.max(np.abs(c.k_n)), np.max(np.abs(c.k_s))))
    gmax = float(max(np.max(np.abs(c.g_b)), np.max(np.abs(c.g_t))))
    mass = float(np.sum(crystal.mass))
    inertia = float(np.sum(crystal.inertia))
    affine = ConstitutiveTensors(
        C=C,
        C_raw=C_raw,
        D=s["D"] / V,
        E=E6 / 6.0,
        F=-E6 / 12.0,
        M=s["M"] / V,
        N=s["N"] / V,
        P=s["P"] / V,
        Q=s["Q"] / V,
        R=s["R"] / V,
        S=s["S"] / V,
        T=s["T"] / V,
        rho=mass / crystal.volume,
        J=inertia / crystal.volume,
        volume=crystal.volume,
        n_beads=nb,
        diameter=a,
        k_scale=kmax,
        g_scale=max(gmax, kmax * a**2),
        per_bead=per_bead,
    )
    if not relaxed:
        return affine
    from .relaxed import relaxed_tensors

    return relaxed_tensors(affine, crystal)


def central_symmetry_report(t: ConstitutiveTensors, rtol: float = 1e-10) -> dict:
    """Which odd-order tensors vanish, per cell and per bead.

    The odd-order tensors ``D, N, R, T`` (and the first moment ``sum K D`` that
    couples strain to a bead's net force) vanish when the contact star is
    centrosymmetric (``D -> -D``).  The paper sets ``D = N = R = T = 0`` on this
    ground (Sec. V).  For FCC, BCC and SC every bead's star is centrosymmetric; for
    HCP the per-bead stars are not (site symmetry -6m2) but the cell is (the
    inversion centre swaps the two beads), so the per-cell sums vanish while the
    per-bead ones do not.

    Returns
    -------
    dict
        ``{"per_cell": {name: bool}, "per_bead": {name: [bool per bead]},
        "per_bead_max": {name: [max |component| per bead]}}`` (True = vanishes).
    """
    per_cell = {name: t.vanishes(name, rtol) for name in ("D", "N", "R", "T")}
    per_bead, per_bead_max = {}, {}
    for name in ("D", "N", "R", "T"):
        scale = t.scale_of(name)
        mx = np.max(np.abs(t.per_bead[name]).reshape(t.n_beads, -1), axis=1)
        per_bead[name] = [bool(m <= rtol * scale) for m in mx]
        per_bead_max[name] = mx.tolist()
    f = t.per_bead["force"]
    fscale = t.k_scale * t.diameter
    mx = np.max(np.abs(f).reshape(t.n_beads, -1), axis=1)
    per_bead["force"] = [bool(m <= rtol * fscale) for m in mx]
    per_bead_max["force"] = mx.tolist()
    return {"per_cell": per_cell, "per_bead": per_bead, "per_bead_max": per_bead_max}
