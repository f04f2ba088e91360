"""The wave-propagation run of the paper's numerical check (Sec. ``secsimu``).

:func:`wave_propagation` builds the layered supercell, chooses the time step,
sets up the force kernel (linear, or Hertz's normal force), gives the second layer
its kick, integrates with velocity Verlet while a
:class:`~granphon.simulate.recorder.Recorder` samples the layer averages and
energies, and packages them as a :class:`~granphon.simulate.WavePropagation`.

Nonlinear runs, measured on the paper's glass (``delta_0 = 14.6 nm``, L kick,
docs/simulation.md): kicks up to 1 mm/s (overlap changes <= 0.1 delta_0) give the
linear ridges to 0.01 bin; 1 cm/s (~delta_0) shifts them by <= 0.2 bin with 1 % of
the map's power off the branches; 3 cm/s opens contacts: ridges move by 1-5 bins
(stiffer at small k, softer near the zone edge) and 19 % of the power leaves the
branches.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..contacts import HertzMindlin
from ..errors import GranphonError, check_int, check_positive
from .damped import DampedKernel
from .excitation import InitialState, check_excitation, initial_state
from .integrate import HertzKernel, LinearKernel
from .recorder import Recorder
from .result import WavePropagation
from .spectral import MIN_SAMPLES
from .supercell import LayeredSupercell, layered_supercell
from .timestep import supercell_omega_max, time_step

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = ["wave_propagation", "PROGRESS_BEAD_STEPS"]

#: Runs with more bead-steps than this show a progress bar by default.
PROGRESS_BEAD_STEPS = 5e7


def _check_samples(n_samples: int) -> int:
    n_samples = check_int("n_samples", n_samples, 1)
    if n_samples < MIN_SAMPLES:
        raise GranphonError(
            f"n_samples = {n_samples} is too few for an FFT: record at least {MIN_SAMPLES} "
            "samples (the paper uses 2048; the frequency resolution is "
            "2 pi / (n_samples sample_dt))"
        )
    return n_samples


def _hertz_law(crystal: GranularCrystal, nonlinear: bool | HertzMindlin) -> HertzMindlin | None:
    """The Hertz law of a nonlinear run (None for a linear one), checked against the
    crystal's contacts (their ``k_n`` must be its linearisation)."""
    if nonlinear in (False, None):
        return None
    if crystal.contact is None:
        raise GranphonError(
            "a nonlinear run needs a crystal built with one HertzMindlin law (its Hertz "
            "correction assumes every contact at that law's static force); this one comes from "
            "a contact table (GranularCrystal.from_contacts): run it with nonlinear=False"
        )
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
    else:
        raise GranphonError(
            f"nonlinear must be False, True or a HertzMindlin law, got {nonlinear!r}"
        )
    con = crystal.contacts
    k_n = np.asarray(hertz.stiffness(con.r_i, con.r_j)[0])
    if not np.allclose(k_n, con.k_n, rtol=1e-6):
        raise GranphonError(
            f"the Hertz law's normal stiffness ({k_n.min():.6g} N/m) does not match the "
            f"crystal's contacts ({con.k_n.min():.6g} N/m): build the crystal from that law "
            "(GranularCrystal(atoms, hertz) or its hertz.linearize(diameter))"
        )
    return hertz


def _start(kernel: LinearKernel, q0: np.ndarray, v0: np.ndarray, dt: float) -> np.ndarray:
    """The leapfrog state ``(q_0, s_{1/2} = dt v_{1/2}, a_0)``, shape (3, N, 6), from
    ``q0`` (m, rad) and ``v0`` (m/s, rad/s), shapes (N, 6)."""
    state = np.zeros((3, *q0.shape))
    q, s, a = state
    q[...] = q0
    kernel(q, a)
    s[...] = dt * v0 + 0.5 * a
    return state


def _integrate(
    kernel: LinearKernel,
    recorder: Recorder,
    substeps: int,
    sample_dt: float,
    progress: bool,
) -> float:
    """Run ``substeps`` leapfrog steps between samples until the recorder is full;
    returns the wall time of the integration (s)."""
    n_samples = len(recorder.kinetic)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        n_beads = recorder.state.shape[1]
        bar = tqdm(total=n_samples - 1, desc=f"wave propagation ({n_beads} beads)", unit="sample")
    recorder.record(0)
    t0 = time.perf_counter()
    step = kernel.stepper(*recorder.state)
    try:
        for n in range(1, n_samples):
            for _ in range(substeps):
                step()
            kinetic = recorder.record(n)
            if bar is not None:
                bar.update(1)
            if not np.isfinite(kinetic):
                raise GranphonError(  # pragma: no cover - the step guard prevents it
                    f"the simulation diverged at t = {n * sample_dt:.4g} s: reduce dt"
                )
        return time.perf_counter() - t0
    finally:
        if bar is not None:
            bar.close()


def _result(
    sc: LayeredSupercell,
    excitation: str | InitialState,
    recorder: Recorder,
    sample_dt: float,
    substeps: int,
    omega_max: float,
    nonlinear: bool,
    elapsed: float,
) -> WavePropagation:
    """Package the recorded samples (see :class:`WavePropagation` for the fields)."""
    q, s, a = recorder.state
    dt = recorder.dt
    times = np.arange(len(recorder.kinetic)) * sample_dt
    rec_q, rec_v = recorder.layer_q, recorder.layer_v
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
        energy=recorder.energy_history(times),
        nonlinear=nonlinear,
        final_displacement=q.copy(),
        final_velocity=(s - 0.5 * a) / dt,
        elapsed=elapsed,
    )


def wave_propagation(
    crystal: GranularCrystal,
    excitation: str | InitialState = "L",
    n_layers: int = 200,
    cross_section: tuple[int, int] = (4, 4),
    n_samples: int = 2048,
    sample_dt: float = 1e-6,
    *,
    direction: ArrayLike = (1.0, 0.0, 0.0),
    amplitude: float = 1e-5,
    polarization: ArrayLike | None = None,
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
    excitation : {"L", "T", "T2", "R", "RT"} or InitialState
        A kick of every bead of the second layer (:data:`EXCITATIONS`): ``"L"`` the
        velocity ``amplitude`` along ``direction``; ``"T"`` along ``polarization``
        (default the first in-plane lattice direction, y for the paper's FCC), ``"T2"``
        along the second transverse axis; ``"R"`` (``"RT"``) the angular velocity
        ``amplitude / r`` (rad/s, r the bead radius) and the rotation angle
        ``amplitude / (r omega_max)`` (rad) about ``direction`` (the second transverse
        axis).  An :class:`InitialState` gives any displacements and velocities.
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
        ``True`` takes the law from ``crystal.contact``.  Its accuracy against the
        amplitude: :mod:`granphon.simulate.run`.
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
    n_samples = _check_samples(n_samples)
    sample_dt = check_positive("sample_dt (s)", sample_dt)
    amplitude = check_positive("amplitude (m/s)", amplitude)
    check_excitation(excitation)
    sc = layered_supercell(crystal, n_layers, cross_section, direction)
    omega_max = supercell_omega_max(sc)
    dt, substeps = time_step(dt, omega_max, sample_dt, n_samples, accuracy)
    hertz = _hertz_law(crystal, nonlinear)
    kernel = LinearKernel(sc, dt**2) if hertz is None else HertzKernel(sc, hertz, dt**2)
    q0, v0 = initial_state(excitation, sc, amplitude, polarization, omega_max)
    if crystal.damped:  # dashpots: granphon.simulate.damped (the lossless path is unchanged)
        elastic = kernel
        kernel = DampedKernel(elastic, sc, dt)
        state = kernel.start(q0, v0)
    else:
        elastic = None if hertz is None else kernel
        state = _start(kernel, q0, v0, dt)
    try:
        recorder = Recorder(sc, n_samples, dt, state, elastic)
    except MemoryError:
        gib = 2 * n_samples * sc.n_layers * 6 * 8 / 2**30
        raise GranphonError(
            f"recording {n_samples} samples of {sc.n_layers} layers needs {gib:.3g} GiB: use "
            "fewer samples (n_samples) or layers (n_layers)"
        ) from None
    if progress is None:
        progress = sc.n_beads * substeps * n_samples > PROGRESS_BEAD_STEPS
    elapsed = _integrate(kernel, recorder, substeps, sample_dt, progress)
    return _result(
        sc, excitation, recorder, sample_dt, substeps, omega_max, hertz is not None, elapsed
    )
