"""A packing seen as a stack of layers: the force-constant blocks between layers.

Along a direction ``d`` normal to lattice planes (Miller indices ``hkl``, the planes
of :func:`granphon.simulate.supercell.layered_supercell`), the crystal is a
one-dimensional chain of *layers*.  A layer holds the ``n`` basis beads of one
primitive lattice plane (``planes = 1``) or of ``planes`` consecutive ones, with
``s = 6 n planes`` degrees of freedom (``u_x, u_y, u_z, w_x, w_y, w_z`` per bead).
With the in-plane Bloch phase ``exp(i k_par . x)`` (``k_par`` normal to ``d``) the
equations of motion of layer ``l`` (paper, eqs. ``eqmottrans``, ``eqmotrot``; time
dependence ``exp(-i omega t)``) read

    sum_m [K_m - i omega C_m - delta_m0 omega^2 M] q_{l+m} = f_l ,   m = -R ... R

with ``K_m`` the sum of the contact blocks ``H_ij`` of
:func:`granphon.contacts.contact_blocks` (and the on-site ``H_ii`` in ``K_0``) of
the contacts reaching ``m`` layers further, each with its phase
``exp(i k_par . b_e)`` (``b_e`` the branch vector), ``C_m`` the same for the
dashpots, ``M = diag(m, m, m, I, I, I)``.  ``K_{-m} = K_m^H``.  A Bloch wave
``q_l = lambda^l q_0`` with ``lambda = exp(i k_perp h)`` (``h`` the layer spacing)
solves ``sum_m K_m lambda^m q_0 = omega^2 M q_0``: ``sum_m K_m lambda^m`` is the
dynamical matrix ``D(k_par + k_perp d)`` (unscaled, in a gauge where each bead's
phase is set by its layer; same eigenvalues as :meth:`GranularCrystal.omega`).

Each bead's on-site block is split by where its contacts go (:attr:`LayerBlocks.
stiffness_self`): a free surface removes the on-site part of the contacts to the
missing layers.  Units: N/m, N, N m/rad (stiffness), N s/m, N s, N m s/rad
(damping), kg and kg m^2 (mass), m, rad/m.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .contacts import contact_blocks
from .errors import GranphonError
from .prestress import contact_force_constants
from .simulate.supercell import _as_direction, _stacking

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = ["LayerBlocks", "layer_blocks"]


@dataclass(frozen=True, eq=False)
class LayerBlocks:
    """Force-constant, damping and mass blocks of a packing stacked in layers.

    Attributes
    ----------
    direction : ndarray (3,)
        Unit propagation direction ``d``, normal to the layers.
    transverse : ndarray (2, 3)
        Unit in-plane directions: ``t1`` along the first in-plane lattice vector and
        ``t2 = d x t1``.
    k_par : ndarray (3,)
        In-plane wave vector (rad/m), normal to ``d``.
    spacing : float
        Distance between consecutive layers along ``d`` (m): the period of the chain.
    planes : int
        Primitive lattice planes per layer.
    reach : int
        ``R``: the contacts of a layer reach layers ``l - R ... l + R``.
    bead : ndarray (s // 6,) int
        Basis bead (index in the crystal's cell) of each bead of a layer.
    radius : ndarray (s // 6,)
        Radius of each bead of a layer (m).
    mass : ndarray (s,)
        Diagonal of the mass matrix ``M`` (kg, kg m^2).
    stiffness, damping : ndarray (2R + 1, s, s) complex
        ``K_m`` and ``C_m`` for ``m = -R ... R`` (index ``m + R``), the dashpots'
        blocks zero for a lossless crystal.
    stiffness_self, damping_self : ndarray (2R + 1, s, s) complex
        The part of the on-site (``m = 0``) blocks due to contacts that reach layer
        ``l + m``: block-diagonal, ``sum_m stiffness_self[m]`` plus the walls' blocks
        is the bead-diagonal of ``K_0``.
    """

    direction: np.ndarray
    transverse: np.ndarray
    k_par: np.ndarray
    spacing: float
    planes: int
    reach: int
    bead: np.ndarray
    radius: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    stiffness_self: np.ndarray
    damping_self: np.ndarray

    @property
    def size(self) -> int:
        """Degrees of freedom per layer, ``s``."""
        return len(self.mass)

    @property
    def lever(self) -> np.ndarray:
        """(s,): 1 for the translations, the bead radius (m) for the rotations: turns a
        layer vector into contact-point displacements of comparable size (m)."""
        one = np.ones(len(self.radius))
        return np.stack([one, one, one, self.radius, self.radius, self.radius], 1).ravel()

    @property
    def damped(self) -> bool:
        """Whether any dashpot acts."""
        return bool(np.any(self.damping != 0))

    def dynamic_stiffness(self, omega: np.ndarray, lossless: bool = False) -> np.ndarray:
        """``Z_m(omega) = K_m - i omega C_m - delta_m0 omega^2 M``, shape (n_omega, 2R + 1,
        s, s), N/m (``omega`` in rad/s, shape (n_omega,)); ``lossless`` drops ``C``."""
        w = np.asarray(omega, float)[:, None, None, None]
        Z = self.stiffness[None] + 0j * w
        if not lossless:
            Z = Z - 1j * w * self.damping[None]
        Z[:, self.reach] -= w[:, 0] ** 2 * np.diag(self.mass)
        return Z

    def polarisation(self, excitation: str | ArrayLike) -> np.ndarray:
        """Unit vector (s,) of a layer motion: ``"L"`` every bead translated along ``d``,
        ``"T"`` along ``t1``, ``"R"`` rotated about ``d``; or a 6-vector applied to every
        bead (m and rad), or an (s,) vector.  Phases ``exp(i k_par . x)`` are implied."""
        n = self.size // 6
        shapes = {"L": (self.direction, 0), "T": (self.transverse[0], 0), "R": (self.direction, 3)}
        if isinstance(excitation, str):
            if excitation not in shapes:
                raise GranphonError(
                    f"unknown excitation {excitation!r}: use 'L' (translation along the "
                    "direction), 'T' (transverse translation), 'R' (rotation about the "
                    "direction), or a 6-vector (u_x, u_y, u_z, w_x, w_y, w_z) per bead"
                )
            vec, at = shapes[excitation]
            one = np.zeros(6)
            one[at : at + 3] = vec
            e = np.tile(one, n)
        else:
            try:
                e = np.asarray(excitation, dtype=complex).ravel()
            except (TypeError, ValueError):
                e = np.array([np.nan])
            if len(e) == 6:
                e = np.tile(e, n)
            if len(e) != self.size or not np.all(np.isfinite(e)) or not np.any(e != 0):
                raise GranphonError(
                    f"excitation must be 'L', 'T', 'R', a non-zero finite 6-vector per bead or "
                    f"a vector of the layer's {self.size} degrees of freedom, got "
                    f"{excitation!r}"
                )
        return e / np.linalg.norm(e)


def _check_k_par(crystal: GranularCrystal, d: np.ndarray, k_par: ArrayLike | None) -> np.ndarray:
    if k_par is None:
        return np.zeros(3)
    from .dynamics import as_kpoints

    k = as_kpoints(k_par, "k_par").reshape(-1)
    if k.shape != (3,):
        raise GranphonError(f"k_par must be one Cartesian 3-vector in rad/m, got {k_par!r}")
    scale = np.abs(crystal.reciprocal_cell).max()
    if abs(k @ d) > 1e-9 * max(np.linalg.norm(k), scale):
        raise GranphonError(
            f"k_par = {k.tolist()} rad/m has a component {k @ d:.4g} rad/m along the "
            "direction: k_par is the wave vector in the layers' plane; drop its normal part, "
            "k_par - (k_par . d) d"
        )
    return crystal.check_wave_vectors(k)


def _bead_blocks(crystal: GranularCrystal, damping: bool):
    """Per directed contact ``H_ii, H_ij`` and the walls' on-site blocks (n, 6, 6)."""
    c = crystal.contacts
    if damping:  # the dashpots' blocks (granphon.damping): same kinematics as the springs
        H_ii, H_ij = contact_blocks(c.normal, c.arm_i, c.arm_j, c.eta_n, c.eta_s, c.eta_b, c.eta_t)
        onsite = crystal.damping_onsite
    else:  # the crystal's own blocks: lever arms and prestress (granphon.prestress)
        H_ii, H_ij = contact_force_constants(c)
        onsite = crystal.onsite
    walls = np.array(onsite, float)
    np.add.at(walls, c.i, -H_ii)
    return H_ii, H_ij, walls


def _assemble(crystal, layout, k_par, damping):
    """(2R+1, s, s) blocks and self blocks of stiffness (or damping)."""
    H_ii, H_ij, walls = _bead_blocks(crystal, damping)
    c = crystal.contacts
    offset, row, col, reach, s = layout
    phase = np.exp(1j * (c.vector @ k_par))
    blocks = np.zeros((2 * reach + 1, s, s), complex)
    selfs = np.zeros((2 * reach + 1, s, s), complex)
    a, b = np.divmod(np.arange(36), 6)
    for m, r, q in zip(offset.T, row.T, col.T, strict=True):  # over the planes of a layer
        idx = (m[:, None] + reach, 6 * r[:, None] + a, 6 * q[:, None] + b)
        np.add.at(blocks, idx, (H_ij * phase[:, None, None]).reshape(-1, 36))
        diag = (m[:, None] + reach, 6 * r[:, None] + a, 6 * r[:, None] + b)
        np.add.at(selfs, diag, H_ii.reshape(-1, 36))
    n = crystal.n_beads
    for p in range(s // (6 * n)):
        for bead in range(n):
            sl = slice(6 * (p * n + bead), 6 * (p * n + bead) + 6)
            blocks[reach, sl, sl] += walls[bead]
    blocks[reach] += selfs.sum(axis=0)
    return blocks, selfs


def layer_blocks(
    crystal: GranularCrystal,
    direction: ArrayLike,
    k_par: ArrayLike | None = None,
    nearest: bool = False,
) -> LayerBlocks:
    """The layer blocks of ``crystal`` along ``direction`` (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        Any lattice and basis; with dashpots (``damping_onsite``) their blocks too.
    direction : array (3,)
        Cartesian direction normal to lattice planes (a Miller direction).
    k_par : array (3,), optional
        In-plane wave vector (rad/m), normal to ``direction``; default 0 (normal
        incidence).
    nearest : bool
        Group ``R`` primitive planes per layer so that contacts reach only the
        neighbouring layers (``reach = 1``), as the finite-stack solvers need;
        default one primitive plane per layer.

    Raises
    ------
    GranphonError
        ``direction`` not normal to lattice planes, or ``k_par`` not in the plane.
    """
    d = _as_direction(direction)
    st = _stacking(crystal, d)  # refuses directions that are not normal to lattice planes
    k = _check_k_par(crystal, d, k_par)
    c = crystal.contacts
    plane_of_bead = st.sub // st.per_plane
    delta = c.shift @ st.hkl + plane_of_bead[c.j] - plane_of_bead[c.i]
    planes = max(1, int(np.abs(delta).max(initial=0))) if nearest else 1
    n = crystal.n_beads
    p = np.arange(planes)[None, :]
    target = p + delta[:, None]  # (E, planes): plane of the partner
    offset = np.floor_divide(target, planes)
    row = p * n + c.i[:, None]
    col = (target - offset * planes) * n + c.j[:, None]
    reach = int(np.abs(offset).max(initial=0))
    s = 6 * n * planes
    layout = (offset, row, col, reach, s)
    K, K_self = _assemble(crystal, layout, k, damping=False)
    C, C_self = _assemble(crystal, layout, k, damping=True)
    t1 = st.basis[0] @ crystal.cell
    t1 = t1 - (t1 @ d) * d
    t1 = t1 / np.linalg.norm(t1)
    return LayerBlocks(
        direction=d,
        transverse=np.array([t1, np.cross(d, t1)]),
        k_par=k,
        spacing=float(planes * 2 * np.pi / np.linalg.norm(st.G)),
        planes=planes,
        reach=reach,
        bead=np.tile(np.arange(n), planes),
        radius=np.tile(crystal.diameter / 2, planes),
        mass=np.tile(crystal.mass_vector, planes),
        stiffness=K,
        damping=C,
        stiffness_self=K_self,
        damping_self=C_self,
    )
