"""The result of a wave-propagation run: layer-averaged signals and their analysis.

:class:`WavePropagation` holds the recorded layer averages (a frozen dataclass) and
reads them as a dispersion map (:meth:`WavePropagation.dispersion`, the 2D FFT of
:func:`~granphon.simulate.spectral.dispersion_map`), its ridges and the discrete
model's branches to compare them with (Sec. ``secsimu``, figures ``figSimNonCoh``
and ``figSimCoh``); :class:`EnergyHistory` the energies at every sample.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GranphonError
from .spectral import Ridges, dispersion_map, find_ridges

if TYPE_CHECKING:
    from ..crystal import GranularCrystal
    from .excitation import InitialState
    from .supercell import LayeredSupercell

__all__ = ["WavePropagation", "EnergyHistory", "COMPONENTS"]

#: Signals recorded per layer: velocity ``v``, angular velocity ``w``, displacement ``u``,
#: rotation ``r``; along ``l`` (propagation), ``t1``, ``t2`` (transverse) or x, y, z.
COMPONENTS = tuple(f"{q}_{a}" for q in "vwur" for a in ("l", "t1", "t2", "x", "y", "z")) + (
    "kinetic",
)

_CARTESIAN = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}


@dataclass(frozen=True)
class EnergyHistory:
    """Energies of the supercell at every sample (J), shape (n_samples,) each.

    ``kinetic`` uses the synchronous velocity ``v_n`` of velocity Verlet and
    ``potential`` the exact contact energy ``1/2 q_n . K q_n`` (plus the Hertz
    correction in the nonlinear model); their sum ``total`` oscillates by a relative
    ``O((omega dt)^2)``.  ``shadow`` is the quadratic invariant that the scheme
    conserves exactly in the linear model (to round-off),
    ``1/2 v_{n-1/2} . M v_{n+1/2} + 1/2 q_n . K q_n = total - dt^2/8 a_n . M a_n``;
    NaN in the nonlinear model.
    """

    time: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    total: np.ndarray
    shadow: np.ndarray

    def drift(self, which: str = "shadow") -> float:
        """Largest relative deviation ``max |E_n - E_0| / E_0`` of ``which`` energy."""
        e = getattr(self, which)
        return float(np.max(np.abs(e - e[0])) / abs(e[0]))


@dataclass(frozen=True, eq=False)
class WavePropagation:
    """Result of :func:`wave_propagation`: layer-averaged signals and their analysis.

    Attributes
    ----------
    supercell : LayeredSupercell
    excitation : str or InitialState
    time : ndarray (n_samples,)
        Sample times, s (the first sample is the initial state).
    sample_dt, dt : float
        Sampling interval and integration step, s.
    substeps : int
        Integration steps per sample.
    omega_max : float
        Highest angular frequency of the supercell (rad/s), from the crystal's modes at
        the supercell's Bloch vectors.
    displacement, rotation : ndarray (n_samples, n_layers, 3)
        Layer averages of ``u`` (m) and ``w`` (rad), Cartesian.
    velocity, angular_velocity : ndarray (n_samples, n_layers, 3)
        Layer averages of ``du/dt`` (m/s) and ``dw/dt`` (rad/s), Cartesian.
    energy : EnergyHistory
    nonlinear : bool
    final_displacement, final_velocity : ndarray (N, 6)
        State of every bead at the last sample (m, rad; m/s, rad/s).
    elapsed : float
        Wall time of the integration, s.
    """

    supercell: LayeredSupercell
    excitation: str | InitialState
    time: np.ndarray
    sample_dt: float
    dt: float
    substeps: int
    omega_max: float
    displacement: np.ndarray
    rotation: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    energy: EnergyHistory
    nonlinear: bool
    final_displacement: np.ndarray
    final_velocity: np.ndarray
    elapsed: float

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return len(self.time)

    def __repr__(self) -> str:
        sc = self.supercell
        kick = self.excitation if isinstance(self.excitation, str) else "custom"
        return (
            f"WavePropagation(excitation {kick!r}, {sc.n_layers} layers, {sc.n_beads} "
            f"beads, {self.n_samples} samples every {self.sample_dt:.4g} s (dt "
            f"{self.dt:.4g} s), layer signals {self.displacement.shape} (m, rad), omega_max "
            f"{self.omega_max:.4g} rad/s, {'Hertz' if self.nonlinear else 'linear'}, "
            f"{self.elapsed:.3g} s wall time)"
        )

    @property
    def crystal(self) -> GranularCrystal:
        """The primitive crystal of the supercell."""
        return self.supercell.crystal

    @property
    def bead_steps_per_second(self) -> float:
        """Integration speed: beads times steps over wall time."""
        steps = (self.n_samples - 1) * self.substeps
        return self.supercell.n_beads * steps / self.elapsed

    def _frame(self, axis: str) -> np.ndarray:
        if axis in _CARTESIAN:
            return _CARTESIAN[axis]
        sc = self.supercell
        return {"l": sc.direction, "t1": sc.transverse[0], "t2": sc.transverse[1]}[axis]

    def signal(self, component: str) -> np.ndarray:
        """Layer-averaged signal ``component`` (see :data:`COMPONENTS`), shape
        (n_samples, n_layers): e.g. ``"v_l"`` the velocity along the propagation
        direction (m/s), ``"w_l"`` the angular velocity about it (rad/s), ``"r_t2"`` the
        rotation about the second transverse axis (rad), ``"u_x"`` (m)."""
        if component not in COMPONENTS or component == "kinetic":
            raise GranphonError(
                f"unknown signal {component!r}: use one of {', '.join(COMPONENTS[:-1])} "
                "(v velocity, w angular velocity, u displacement, r rotation; along l, t1, t2 "
                "or x, y, z)"
            )
        q, axis = component.split("_")
        data = {
            "v": self.velocity,
            "w": self.angular_velocity,
            "u": self.displacement,
            "r": self.rotation,
        }[q]
        return data @ self._frame(axis)

    def default_component(self) -> str:
        """The component shown by default: the kinetic-energy map."""
        return "kinetic"

    def verlet_to_physical(self, omega: ArrayLike) -> np.ndarray:
        """Undo Verlet's numerical dispersion: a linear mode of frequency ``w`` (rad/s)
        oscillates in the simulation at ``W = (2/dt) arcsin(w dt / 2)``; this returns
        ``w = (2/dt) sin(W dt / 2)`` for simulated frequencies ``W`` (rad/s, any
        shape).  Exact for the linear model, a small-amplitude approximation for the
        Hertz model."""
        W = np.asarray(omega, float)
        return 2.0 / self.dt * np.sin(np.clip(W * self.dt / 2, 0.0, np.pi / 2))

    def dispersion(
        self,
        component: str | None = None,
        window: str | None = "hann",
        correct_verlet: bool = False,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """2D-FFT dispersion map (see :func:`dispersion_map`).

        Parameters
        ----------
        component : str, optional
            A signal of :meth:`signal`, or ``"kinetic"`` (default): the kinetic-energy
            map ``sqrt(sum_c M_c |S_c|^2)`` over the three velocities (weight ``m``) and
            three angular velocities (weight ``I``), which shows every excited branch with
            its share of the kinetic energy (m/s kg^1/2 units).
        window : {"hann", "boxcar", None}
        correct_verlet : bool
            Map the frequency axis through :meth:`verlet_to_physical` (then slightly
            non-uniform), removing the integrator's frequency shift.

        Returns
        -------
        k : ndarray (n_k,), rad/m, >= 0
        omega : ndarray (n_w,), rad/s, >= 0
        magnitude : ndarray (n_w, n_k)
        """
        k, omega, mag = self._dispersion(component, window)
        if correct_verlet:
            omega = self.verlet_to_physical(omega)
        return k, omega, mag

    def _dispersion(
        self, component: str | None, window: str | None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        component = self.default_component() if component is None else component
        d = self.supercell.layer_spacing
        if component != "kinetic":
            return dispersion_map(self.signal(component), d, self.sample_dt, window)
        cr = self.crystal
        m = float(np.mean(cr.mass))
        inertia = float(np.mean(cr.inertia))
        total = None
        for data, weight in ((self.velocity, m), (self.angular_velocity, inertia)):
            for c in range(3):
                k, omega, mag = dispersion_map(data[:, :, c], d, self.sample_dt, window)
                total = weight * mag**2 if total is None else total + weight * mag**2
        return k, omega, np.sqrt(total)

    def ridges(
        self,
        component: str | None = None,
        window: str | None = "hann",
        correct_verlet: bool = False,
        **kwargs,
    ) -> Ridges:
        """Ridges of :meth:`dispersion` (peak frequencies per k, per branch where
        separable); keyword arguments go to :func:`find_ridges`.  The static content
        below 1.5 frequency bins is ignored.  ``correct_verlet`` maps the peak
        frequencies through :meth:`verlet_to_physical`."""
        k, omega, mag = self._dispersion(component, window)
        kwargs.setdefault("omega_min", 1.5 * omega[1])
        r = find_ridges(k, omega, mag, **kwargs)
        if correct_verlet:
            r = Ridges(
                k=r.k,
                omega=self.verlet_to_physical(r.omega),
                bin_omega=self.verlet_to_physical(r.bin_omega),
                magnitude=r.magnitude,
                resolution=r.resolution,
            )
        return r

    def branches(self, k: ArrayLike | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The discrete model's branches along the propagation direction.

        Parameters
        ----------
        k : array (n,), optional
            Wave numbers (rad/m); default the map's.

        Returns
        -------
        k : ndarray (n,), rad/m
        omega : ndarray (n, 6 n_basis), rad/s, ascending (``crystal.omega``)
        """
        if k is None:
            k = 2 * np.pi * np.arange(self.supercell.n_layers // 2 + 1) / self.supercell.length
        k = np.asarray(k, float)
        return k, self.crystal.omega(k[:, None] * self.supercell.direction)
