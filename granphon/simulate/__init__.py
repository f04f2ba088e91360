"""Time-domain wave propagation in a periodic bead packing, read as a dispersion map.

The paper's numerical check of the discrete model (Sec. ``secsimu``, figures
``figSimNonCoh`` and ``figSimCoh``): a periodic supercell of square layers (4 x 4
beads, 200 layers, 3200 beads) is excited on its second layer -- a velocity along
the propagation direction for the L mode, a transverse velocity for the TR/RT
modes, an angular velocity and a rotation angle about the propagation direction for
the R mode -- and the layer-averaged velocities, angular velocities and rotations,
sampled every ``sample_dt``, are Fourier transformed in time and space.  The
ridges of the FFT magnitude are the dispersion branches of the discrete model
(eqs. ``eqmottrans``, ``eqmotrot``), computed here from the crystal's own
force-constant blocks, so they can be held against ``crystal.omega``.

>>> import granphon
>>> from granphon.simulate import wave_propagation
>>> res = wave_propagation(granphon.paper_crystal(), "T", n_layers=64, cross_section=(2, 2),
...                        n_samples=256)
>>> k, omega, magnitude = res.dispersion()          # rad/m, rad/s, (n_omega, n_k)

Integrator: velocity Verlet (symplectic, second order) for translations and
rotations; see :mod:`granphon.simulate.integrate` for the kernel.  Numerical
dispersion of Verlet: a mode of frequency ``omega`` oscillates at
``(2/dt) arcsin(omega dt / 2)``; the automatic step keeps that shift at the highest
frequency below ``accuracy`` frequency bins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..contacts import HertzMindlin
from ..errors import GranphonError, check_int, check_positive
from .excitation import (
    EXCITATIONS,
    Excitation,
    InitialState,
    check_excitation,
    initial_state,
    resolve_excitation,
)
from .integrate import HertzKernel, LinearKernel
from .spectral import MIN_SAMPLES, Ridges, dispersion_map, find_ridges
from .supercell import LayeredSupercell, layered_supercell
from .timestep import choose_time_step, supercell_omega_max, time_step

__all__ = [
    "wave_propagation",
    "WavePropagation",
    "InitialState",
    "EnergyHistory",
    "dispersion_map",
    "find_ridges",
    "Ridges",
    "LayeredSupercell",
    "layered_supercell",
    "choose_time_step",
    "initial_state",
    "supercell_omega_max",
    "EXCITATIONS",
    "Excitation",
    "resolve_excitation",
    "COMPONENTS",
]

#: Signals recorded per layer: velocity ``v``, angular velocity ``w``, displacement ``u``,
#: rotation ``r``; along ``l`` (propagation), ``t1``, ``t2`` (transverse) or x, y, z.
COMPONENTS = tuple(f"{q}_{a}" for q in "vwur" for a in ("l", "t1", "t2", "x", "y", "z")) + (
    "kinetic",
)

#: Runs with more bead-steps than this show a progress bar by default.
PROGRESS_BEAD_STEPS = 5e7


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

    def __init__(self, **kw):
        self.__dict__.update(kw)

    @property
    def n_samples(self) -> int:
        return len(self.time)

    @property
    def crystal(self):
        return self.supercell.crystal

    @property
    def bead_steps_per_second(self) -> float:
        """Integration speed: beads times steps over wall time."""
        steps = (self.n_samples - 1) * self.substeps
        return self.supercell.n_beads * steps / self.elapsed

    def _frame(self, axis: str) -> np.ndarray:
        frames = {
            "l": self.supercell.direction,
            "t1": self.supercell.transverse[0],
            "t2": self.supercell.transverse[1],
            "x": np.array([1.0, 0, 0]),
            "y": np.array([0, 1.0, 0]),
            "z": np.array([0, 0, 1.0]),
        }
        return frames[axis]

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

    def verlet_to_physical(self, omega) -> np.ndarray:
        """Undo Verlet's numerical dispersion: a linear mode of frequency ``w`` (rad/s)
        oscillates in the simulation at ``W = (2/dt) arcsin(w dt / 2)``; this returns
        ``w = (2/dt) sin(W dt / 2)`` for simulated frequencies ``W`` (rad/s).  Exact for
        the linear model, a small-amplitude approximation for the Hertz model."""
        W = np.asarray(omega, float)
        return 2.0 / self.dt * np.sin(np.clip(W * self.dt / 2, 0.0, np.pi / 2))

    def dispersion(self, component: str | None = None, window="hann", correct_verlet: bool = False):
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

    def _dispersion(self, component, window):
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
        self, component: str | None = None, window="hann", correct_verlet: bool = False, **kwargs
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

    def branches(self, k=None) -> tuple[np.ndarray, np.ndarray]:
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


def _layer_average(sc: LayeredSupercell):
    """``average(x, out)``: per-layer means of ``x`` (..., N, 6) into ``out``
    (..., n_layers, 6)."""
    counts = sc.beads_per_layer
    per = int(counts[0])
    if np.all(counts == per) and np.array_equal(sc.layer, np.arange(sc.n_beads) // per):
        # layers are contiguous blocks of equal size: one small product
        P = np.tile(np.eye(6), (per, 1)) / per  # (per * 6, 6)

        def average(x, out):  # x (..., N, 6) -> out (..., n_layers, 6), one 2D product
            np.matmul(x.reshape(-1, per * 6), P, out=out.reshape(-1, 6))

        return average
    import scipy.sparse as sp

    mat = sp.csr_array(
        (1.0 / counts[sc.layer], (sc.layer, np.arange(sc.n_beads))), shape=(sc.n_layers, sc.n_beads)
    )

    def average(x, out):  # x (..., N, 6) -> out (..., n_layers, 6)
        for i in np.ndindex(x.shape[:-2]):
            out[i] = mat @ x[i]

    return average


def wave_propagation(
    crystal,
    excitation="L",
    n_layers: int = 200,
    cross_section: tuple[int, int] = (4, 4),
    n_samples: int = 2048,
    sample_dt: float = 1e-6,
    *,
    direction=(1.0, 0.0, 0.0),
    amplitude: float = 1e-5,
    polarization=None,
    dt: float | None = None,
    accuracy: float = 0.5,
    nonlinear: bool | HertzMindlin = False,
    progress: bool | None = None,
) -> WavePropagation:
    """Simulate a wave excited on one layer of a periodic supercell (Sec. ``secsimu``).

    Parameters
    ----------
    crystal : GranularCrystal
        The primitive crystal (its ``onsite``/``offsite`` blocks are the model).
    excitation : {"L", "T", "R"} or InitialState
        ``"L"``: every bead of the second layer gets the velocity ``amplitude`` along
        ``direction``; ``"T"``: along ``polarization`` (default the first in-plane
        lattice direction, y for the paper's FCC); ``"R"``: the angular velocity
        ``amplitude / r`` (rad/s, r the bead radius) about ``direction`` and the rotation
        angle ``amplitude / (r omega_max)`` (rad).  An :class:`InitialState` gives any
        displacements and velocities.
    n_layers : int
        Layers along ``direction`` (paper: 200); a multiple of the stacking period.
    cross_section : (int, int)
        Repetitions of the in-plane lattice vectors (paper: (4, 4)).
    n_samples : int
        Number of samples (paper: 2048), at least 16.
    sample_dt : float
        Sampling interval, s (paper: 1e-6).
    direction : array (3,)
        Propagation direction (Cartesian), normal to lattice planes.
    amplitude : float
        Excitation velocity, m/s (matters only in the nonlinear model).
    polarization : array (3,), optional
        Direction of the ``"T"`` excitation (projected perpendicular to ``direction``).
    dt : float, optional
        Integration step, s; must divide ``sample_dt`` and be stable,
        ``dt omega_max < 2``.  Default: :func:`choose_time_step` with ``accuracy``.
    accuracy : float
        Largest Verlet frequency shift at ``omega_max``, in frequency bins, for the
        automatic step.
    nonlinear : bool or HertzMindlin
        ``True`` or a :class:`~granphon.HertzMindlin` law: Hertz's normal force around
        the static overlap (see :class:`~granphon.simulate.integrate.HertzKernel`);
        ``True`` takes the law from ``crystal.contact``.  Measured on the paper's glass
        (``delta_0 = 14.6 nm``, L kick, docs/simulation.md): kicks up to 1 mm/s (overlap
        changes <= 0.1 delta_0) give the linear ridges to 0.01 bin; 1 cm/s (~delta_0)
        shifts them by <= 0.2 bin with 1 % of the map's power off the branches; 3 cm/s
        opens contacts: ridges move by 1-5 bins (stiffer at small k, softer near the zone
        edge) and 19 % of the power leaves the branches.
    progress : bool, optional
        Show a tqdm bar; default for runs above 5e7 bead-steps.

    Returns
    -------
    WavePropagation

    Raises
    ------
    GranphonError
        Unstable or non-dividing ``dt``, too few samples, a supercell that does not fit
        the lattice, an unknown excitation, a Hertz law that does not match the crystal.
    """
    import time as _time

    n_samples = check_int("n_samples", n_samples, 1)
    if n_samples < MIN_SAMPLES:
        raise GranphonError(
            f"n_samples = {n_samples} is too few for an FFT: record at least {MIN_SAMPLES} "
            "samples (the paper uses 2048; the frequency resolution is "
            "2 pi / (n_samples sample_dt))"
        )
    sample_dt = check_positive("sample_dt (s)", sample_dt)
    amplitude = check_positive("amplitude (m/s)", amplitude)
    check_excitation(excitation)
    sc = layered_supercell(crystal, n_layers, cross_section, direction)
    omega_max = supercell_omega_max(sc)
    dt, substeps = time_step(dt, omega_max, sample_dt, n_samples, accuracy)
    hertz = None
    if nonlinear is True:
        hertz = crystal.contact
        if not isinstance(hertz, HertzMindlin):
            raise GranphonError(
                "nonlinear=True needs a crystal built with a HertzMindlin contact law; this one "
                f"has {type(hertz).__name__}: pass nonlinear=HertzMindlin(...) (the law the "
                "contacts linearise, e.g. granphon.paper_glass())"
            )
    elif isinstance(nonlinear, HertzMindlin):
        hertz = nonlinear
    elif nonlinear not in (False, None):
        raise GranphonError(
            f"nonlinear must be False, True or a HertzMindlin law, got {nonlinear!r}"
        )
    if hertz is not None:
        con = crystal.contacts
        k_n = np.asarray(hertz.stiffness(con.r_i, con.r_j)[0])
        if not np.allclose(k_n, con.k_n, rtol=1e-6):
            raise GranphonError(
                f"the Hertz law's normal stiffness ({k_n.min():.6g} N/m) does not match the "
                f"crystal's contacts ({con.k_n.min():.6g} N/m): build the crystal from that law "
                "(GranularCrystal(atoms, hertz) or its hertz.linearize(diameter))"
            )
        kernel = HertzKernel(sc, hertz, scale=dt**2)
        lin = LinearKernel(sc, scale=dt**2)
    else:
        kernel = LinearKernel(sc, scale=dt**2)
        lin = kernel
    q0, v0 = initial_state(excitation, sc, amplitude, polarization, omega_max)

    N, L = sc.n_beads, sc.n_layers
    M = sc.mass_vector
    average = _layer_average(sc)
    rec_q = np.empty((n_samples, L, 6))
    rec_v = np.empty((n_samples, L, 6))
    kin = np.empty(n_samples)
    pot = np.empty(n_samples)
    shadow = np.empty(n_samples)
    # q, s = dt v_{n+1/2} and a = dt^2 M^-1 f(q) side by side: one call averages or
    # squares all three
    state = np.zeros((3, N, 6))
    q, s, a = state
    q[...] = q0
    kernel(q, a)
    s[...] = dt * v0 + 0.5 * a  # s_{1/2} = dt v_{1/2}
    Mf = np.ascontiguousarray(M).reshape(-1)
    a_lin = np.empty((N, 6)) if hertz is not None else a
    dt2 = dt * dt
    flat = state.reshape(3, -1)
    weighted = np.empty((2, flat.shape[1]))
    gram = np.empty((2, 3))
    lay = np.empty((3, L, 6))

    def dot(x, y):  # np.dot would call a multi-threaded BLAS ddot: slow on a busy machine
        return float(np.einsum("i,i->", x, y))

    def record(n: int) -> None:
        # the synchronous velocity v_n = (s_{n+1/2} - a_n / 2) / dt is linear in s and a:
        # average and square it without forming it
        average(state, lay)
        rec_q[n] = lay[0]
        np.multiply(lay[2], -0.5, out=rec_v[n])
        rec_v[n] += lay[1]
        rec_v[n] /= dt
        np.multiply(flat[1:], Mf, out=weighted)
        np.matmul(weighted, flat.T, out=gram)  # sum M x y for x in (s, a), y in (q, s, a)
        ss, sa, aa, qa = gram[0, 1], gram[0, 2], gram[1, 2], gram[1, 0]
        kin[n] = 0.5 * (ss - sa + 0.25 * aa) / dt2
        if hertz is None:
            pot[n] = -0.5 * qa / dt2
            # 1/2 v_{n-1/2} M v_{n+1/2} with dt v_{n-1/2} = s - a
            shadow[n] = 0.5 * (ss - sa) / dt2 + pot[n]
        else:
            lin(q, a_lin)
            e = -0.5 * dot(Mf * a_lin.reshape(-1), q.reshape(-1)) / dt2
            for b in range(kernel.n_basis):
                x = kernel.overlap_change(b, lin.buffers[b], kernel.x[b])
                e += 0.5 * float(np.sum(kernel.correction_energy(b, x)))
            pot[n] = e
            shadow[n] = np.nan

    if progress is None:
        progress = N * substeps * n_samples > PROGRESS_BEAD_STEPS
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=n_samples - 1, desc=f"wave propagation ({N} beads)", unit="sample")
    record(0)
    t0 = _time.perf_counter()
    step = kernel.stepper(q, s, a)
    for n in range(1, n_samples):
        for _ in range(substeps):
            step()
        record(n)
        if bar is not None:
            bar.update(1)
        if not np.isfinite(kin[n]):
            raise GranphonError(  # pragma: no cover - the step guard prevents it
                f"the simulation diverged at t = {n * sample_dt:.4g} s: reduce dt"
            )
    elapsed = _time.perf_counter() - t0
    if bar is not None:
        bar.close()
    times = np.arange(n_samples) * sample_dt
    v_last = (s - 0.5 * a) / dt
    return WavePropagation(
        supercell=sc,
        excitation=excitation,
        time=times,
        sample_dt=sample_dt,
        dt=dt,
        substeps=substeps,
        omega_max=omega_max,
        displacement=rec_q[:, :, :3],
        rotation=rec_q[:, :, 3:],
        velocity=rec_v[:, :, :3],
        angular_velocity=rec_v[:, :, 3:],
        energy=EnergyHistory(times, kin, pot, kin + pot, shadow),
        nonlinear=hertz is not None,
        final_displacement=q.copy(),
        final_velocity=v_last,
        elapsed=elapsed,
    )
