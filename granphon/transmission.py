"""Steady-state transmission of a finite stack of ``N`` layers, driven at one face and
received at the other.

The sample is ``N`` layers of the crystal along ``direction`` (:mod:`granphon.layers`,
one primitive lattice plane per layer when contacts reach only the neighbouring
planes, as for the paper's FCC along x), at real angular frequency ``omega`` (time
dependence ``exp(-i omega t)``), with the in-plane phase ``exp(i k_par . x)``
(``k_par = 0``: a plane wave at normal incidence, every bead of a layer moving
alike).  The layers obey the block-tridiagonal system

    Z_{-1} q_{l-1} + Z_0 q_l + Z_1 q_{l+1} = f_l ,   Z_m = K_m - i omega C_m - delta omega^2 M

(dashpots ``C`` of the crystal included) with one of three ``leads``:

``"rigid-free"``
    A shaker and a free sample: layer 0 is a rigid plate of beads moving with the
    prescribed displacement ``q_0 = e`` (the excitation, unit amplitude), bonded to
    layer 1 by the crystal's own contacts; layer ``N`` is a free surface (its contacts
    to the missing layer ``N + 1`` are removed).  An accelerometer of negligible mass
    on the far face reads ``q_N``.  Resonances of the finite sample show as peaks.
``"rigid-absorbing"``
    The same shaker, and the far face bonded to a semi-infinite copy of the lossless
    crystal (a long sample or an anechoic backing): the exact matched termination, a
    frequency-dependent spring and dashpot (:mod:`granphon.leads`) that absorbs every
    outgoing wave without reflection.  Without losses the input power equals the
    transmitted power.
``"semi-infinite"``
    The textbook transmission coefficient: the sample between two semi-infinite lossless
    copies of the crystal; a Bloch wave of the left lead, the excitation's projection on
    its forward propagating waves (least squares, rotations weighted by the bead
    radius), falls on the sample, ``T`` = transmitted / incident power.  ``T = 1`` in
    the pass bands of a lossless sample (no interface); the losses of a damped sample
    show as ``exp(-2 Im k h (N - 1))`` (the contacts with the leads are lossless);
    ``T = 0`` where the excitation overlaps no propagating wave (less than 1e-6 of its
    norm) and at band edges, where the wave carries no power (zero group velocity).

For the rigid drives ``T = |e^H q_N|^2 / |e^H q_0|^2``: the far face's motion along the
drive's, squared; in a band gap it decays as ``exp(-2 Im k h N)`` with ``Im k`` of the
least-decaying evanescent root of :func:`granphon.transfer.complex_k`.

Two solvers: ``"stack"``, block Gaussian elimination (Thomas) of the whole stack
vectorised over ``omega``, and ``"rgf"``, the recursive Green's function (right-connected
Green's functions ``g_l = (A_l - Z_1 g_{l+1} Z_{-1})^-1`` from the far face, then
``q_{l+1} = -g_{l+1} Z_{-1} q_l`` from the driven one), both in
:mod:`granphon.blocksolve`, which hands the rare frequencies where a partial stack
resonates (an ill-conditioned pivot) to scipy.sparse's pivoting LU.  Powers in W for a unit
(1 m or 1 rad) drive: ``power_in`` (through the driven face), ``power_out`` (into the
right lead), ``power_dissipated = (omega^2/2) q^H C q`` (the sample's dashpots), with
``power_in = power_out + power_dissipated``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .blocksolve import PIVOT_CONDITION, _apply, solve_rgf, solve_sparse, solve_stack
from .errors import GranphonError, check_int
from .layers import LayerBlocks, layer_blocks
from .leads import lead_modes
from .transfer import check_frequencies, scaled_polynomial

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = [
    "LEADS",
    "METHODS",
    "PIVOT_CONDITION",
    "Transmission",
    "StackSystem",
    "stack_system",
    "solve_stack",
    "solve_rgf",
    "solve_sparse",
    "transmission",
]

#: The lead models (module docstring).
LEADS = ("semi-infinite", "rigid-free", "rigid-absorbing")
#: The solvers of the finite stack.
METHODS = ("stack", "rgf")

_NO_OVERLAP = 1e-6
_NO_FLUX = 1e-6  # incident power below this fraction of (omega/2) |q_in|^2 scale: none


@dataclass(frozen=True, eq=False)
class Transmission:
    """Transmission through ``n_layers`` layers at ``n_omega`` frequencies.

    Attributes
    ----------
    omega : ndarray (n_omega,)
        Angular frequencies, rad/s.
    transmission : ndarray (n_omega,)
        ``T`` (dimensionless; module docstring for each ``leads``).
    far_face, near_face : ndarray (n_omega, s) complex
        Displacements and rotations of layers ``N`` and 1 (m, rad) for a unit drive
        (rigid leads) or a unit incident wave at layer 0 (semi-infinite).
    power_in, power_out, power_dissipated : ndarray (n_omega,)
        Time-averaged powers (W) into the sample, into the right lead, and in the
        sample's dashpots.
    power_incident : ndarray (n_omega,)
        Power of the incident wave (semi-infinite leads; NaN otherwise), W.
    n_layers : int
    leads : str
    excitation : ndarray (s,) complex
        Unit polarisation of the drive over a layer's degrees of freedom.
    layers : LayerBlocks
    """

    omega: np.ndarray
    transmission: np.ndarray
    far_face: np.ndarray
    near_face: np.ndarray
    power_in: np.ndarray
    power_out: np.ndarray
    power_dissipated: np.ndarray
    power_incident: np.ndarray
    n_layers: int
    leads: str
    excitation: np.ndarray
    layers: LayerBlocks

    @property
    def decibels(self) -> np.ndarray:
        """``10 log10 T`` (dB)."""
        with np.errstate(divide="ignore"):
            return 10 * np.log10(self.transmission)

    def __repr__(self) -> str:
        return (
            f"Transmission({self.n_layers} layers, {self.leads}, {len(self.omega)} frequencies, "
            f"T {np.nanmin(self.transmission):.3g} ... {np.nanmax(self.transmission):.3g})"
        )


@dataclass(frozen=True, eq=False)
class StackSystem:
    """The normalised block-tridiagonal system of a stack (mass-scaled ``q~ = M^(1/2)
    q``, blocks divided by ``scale`` (rad/s)^2): diagonal ``first`` (layer 1), ``middle``,
    ``last`` (layer N) (n_omega, s, s), ``upper = P_1``, ``lower = P_{-1}``, the source
    ``rhs`` on layer 1 (n_omega, s), the damping blocks ``damping`` (first, middle and
    last diagonal, upper; in s, divided by ``scale``), ``scale``; with leads the
    right lead's ``sigma_right``, the left lead's ``left_transfer`` ``F_L``, the lossless
    ``lead_coupling`` ``P_1`` and the incident wave at layers 0 and 1, ``incident``
    (2, n_omega, s)."""

    first: np.ndarray
    middle: np.ndarray
    last: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    rhs: np.ndarray
    damping: tuple
    scale: float
    sigma_right: np.ndarray | None
    left_transfer: np.ndarray | None
    lead_coupling: np.ndarray
    incident: np.ndarray | None
    n_layers: int

    def diagonal(self, layer: int) -> np.ndarray:
        """Diagonal block of layer ``layer`` (1 ... N), (n_omega, s, s)."""
        if layer == self.n_layers:
            return self.last if self.n_layers > 1 else self.single
        return self.first if layer == 1 else self.middle

    @property
    def single(self) -> np.ndarray:
        """Diagonal block of a one-layer stack (both boundary terms)."""
        return self.first + self.last - self.middle

    def matrix(self, i: int):
        """The whole stack at frequency ``i`` as a scipy.sparse matrix (N s, N s)."""
        import scipy.sparse as sp

        N = self.n_layers
        diag = [self.diagonal(n)[i] for n in range(1, N + 1)]
        blocks = [[None] * N for _ in range(N)]
        for n in range(N):
            blocks[n][n] = diag[n]
            if n + 1 < N:
                blocks[n][n + 1] = self.upper[i]
                blocks[n + 1][n] = self.lower[i]
        return sp.bmat(blocks, format="csc")


def _check_choice(name: str, value: object, choices: tuple[str, ...]) -> str:
    if not isinstance(value, str) or value not in choices:
        raise GranphonError(
            f"unknown {name} {value!r}: use one of {', '.join(repr(c) for c in choices)}"
        )
    return value


def _incident(lead, e_phys: np.ndarray, root_mass: np.ndarray, metric: np.ndarray):
    """Incident wave (2, n_omega, s) at layers 0 and 1: the least-squares fit of ``e``
    (physical) by the forward propagating waves, rotations weighted by the bead radius
    (``metric``: 1 for u, r for w); zero where it overlaps none."""
    U = lead.forward_vectors / root_mass[None, :, None] * metric[None, :, None]
    U = np.where(lead.propagating[:, None, :], U, 0)
    target = metric * e_phys
    a = np.einsum("wrs,s->wr", np.linalg.pinv(U), target)
    fit = np.einsum("wsr,wr->ws", U, a)
    ok = np.linalg.norm(fit, axis=1) >= _NO_OVERLAP * np.linalg.norm(target)
    a = np.where(ok[:, None], a, 0)
    U0 = lead.forward_vectors
    q0 = np.einsum("wsr,wr->ws", U0, a)
    q1 = np.einsum("wsr,wr->ws", U0, a * lead.forward_multiplier)
    return np.stack([q0, q1])


def stack_system(
    layers: LayerBlocks, omega: np.ndarray, n_layers: int, leads: str, e: np.ndarray
) -> StackSystem:
    """The block-tridiagonal system of ``n_layers`` layers with ``leads`` driven along
    the unit layer vector ``e`` (s,) (m, rad) at ``omega`` (rad/s).  The dashpots act in
    the contacts between the sample's beads; the contacts with the plate and the
    leads are the lossless springs."""
    if layers.reach != 1:
        raise GranphonError(
            "the layers do not touch one another along this direction: there is nothing "
            "to transmit; choose a direction along which the beads of neighbouring "
            "planes are in contact"
        )
    P, scale = scaled_polynomial(layers, omega)
    lossless, _ = scaled_polynomial(layers, omega, lossless=True)
    root = np.sqrt(layers.mass)
    sc = 1.0 / (root[:, None] * root[None, :] * scale)
    iw = 1j * omega[:, None, None]
    c_back, c_front = layers.damping_self[0] * sc, layers.damping_self[2] * sc
    damping = layers.damping * sc
    first, last = P[:, 1] + iw * c_back, P[:, 1] + iw * c_front
    sigma_right = incident = sigma_left = None
    if leads == "rigid-free":
        last = last - layers.stiffness_self[2] * sc
    else:
        lead = lead_modes(layers, lossless, omega, scale)
        sigma_right, sigma_left = lead.sigma_right, lead.sigma_left
        last = last + sigma_right
    if leads == "semi-infinite":
        first = first + sigma_left
        incident = _incident(lead, e, root, layers.lever)
        inc0, inc1 = incident  # P_{-1} (q0_in - F_L q1_in) = P_{-1} q0_in - Sigma_L q1_in
        rhs = -(np.einsum("wab,wb->wa", lossless[:, 0], inc0) - _apply(sigma_left, inc1))
    else:
        rhs = -np.einsum("wab,b->wa", lossless[:, 0], root * e)
    return StackSystem(
        first=first,
        middle=P[:, 1],
        last=last,
        upper=P[:, 2],
        lower=P[:, 0],
        rhs=rhs,
        damping=(damping[1] - c_back, damping[1], damping[1] - c_front, damping[2]),
        scale=scale,
        sigma_right=sigma_right,
        left_transfer=None if sigma_left is None else lead.left_transfer,
        lead_coupling=lossless[:, 2],
        incident=incident,
        n_layers=n_layers,
    )


def _layer_damping(system: StackSystem, n: int) -> np.ndarray:
    first, middle, last, _ = system.damping
    if system.n_layers == 1:
        return first + last - middle
    return first if n == 0 else last if n == system.n_layers - 1 else middle


def _powers(system: StackSystem, q: np.ndarray, omega: np.ndarray):
    """power_in, power_out, power_dissipated, power_incident (W, unit drive)."""
    w, sc = omega, system.scale
    flux = lambda a, B, b: -0.5 * w * sc * np.einsum("wa,wab,wb->w", a.conj(), B, b).imag  # noqa: E731
    if system.incident is None:
        p_in = -0.5 * w * sc * np.einsum("wa,wa->w", q[0].conj(), system.rhs).imag
        p_inc = np.full(len(w), np.nan)
    else:
        inc0, inc1 = system.incident
        p_inc = flux(inc0, system.lead_coupling, inc1)
        ref1 = q[0] - inc1
        p_in = p_inc + flux(_apply(system.left_transfer, ref1), system.lead_coupling, ref1)
    p_out = (
        np.zeros(len(w)) if system.sigma_right is None else flux(q[-1], system.sigma_right, q[-1])
    )
    diag = sum(
        np.einsum("wa,ab,wb->w", q[n].conj(), _layer_damping(system, n), q[n]).real
        for n in range(system.n_layers)
    )
    off = 2 * np.einsum("nwa,ab,nwb->w", q[:-1].conj(), system.damping[3], q[1:]).real
    p_diss = 0.5 * w**2 * sc * (diag + off)
    return p_in, p_out, p_diss, p_inc


def transmission(
    crystal: GranularCrystal,
    direction: ArrayLike,
    n_layers: int,
    omega: ArrayLike,
    excitation: str | ArrayLike = "L",
    leads: str = "rigid-absorbing",
    k_par: ArrayLike | None = None,
    method: str = "stack",
) -> Transmission:
    """Steady-state transmission through ``n_layers`` layers (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
        The sample's crystal (its dashpots included; leads are its lossless copy).
    direction : array (3,)
        Cartesian stacking direction, normal to lattice planes.
    n_layers : int
        Number of layers ``N >= 1``.
    omega : float or array (n_omega,)
        Angular frequencies, rad/s, each > 0.
    excitation : {"L", "T", "R"} or array
        Drive polarisation: translation along ``direction`` (L), along the first
        in-plane direction (T), rotation about ``direction`` (R), or a 6-vector per bead
        (m, rad) or a vector of a layer's degrees of freedom; normalised to unit norm
        over the layer's degrees of freedom.
    leads : {"rigid-absorbing", "rigid-free", "semi-infinite"}
        Boundary conditions (module docstring).
    k_par : array (3,), optional
        In-plane wave vector (rad/m); default 0, normal incidence.
    method : {"stack", "rgf"}
        Block Thomas elimination or recursive Green's function (they agree).

    Returns
    -------
    Transmission
    """
    leads = _check_choice("leads", leads, LEADS)
    method = _check_choice("method", method, METHODS)
    n_layers = check_int("n_layers", n_layers, 1)
    w = check_frequencies(omega)
    layers = layer_blocks(crystal, direction, k_par, nearest=True)
    e = layers.polarisation(excitation)
    system = stack_system(layers, w, n_layers, leads, e)
    q = (solve_stack if method == "stack" else solve_rgf)(system)
    p_in, p_out, p_diss, p_inc = _powers(system, q, w)
    root = np.sqrt(layers.mass)
    far, near = q[-1] / root, q[0] / root
    if leads == "semi-infinite":
        # a wave at a band edge (zero group velocity) carries no power: T = 0 there
        carried = 0.5 * w * system.scale * np.sum(np.abs(system.incident[0]) ** 2, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            T = np.where(p_inc > _NO_FLUX * carried, p_out / p_inc, 0.0)
    else:
        T = np.abs(far @ e.conj()) ** 2
    return Transmission(
        omega=w,
        transmission=T,
        far_face=far,
        near_face=near,
        power_in=p_in,
        power_out=p_out,
        power_dissipated=p_diss,
        power_incident=p_inc,
        n_layers=n_layers,
        leads=leads,
        excitation=e,
        layers=layers,
    )
