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

Modules, one concept each:

- :mod:`~granphon.simulate.supercell`: the layered periodic supercell;
- :mod:`~granphon.simulate.excitation`: the kick vocabulary :data:`EXCITATIONS`
  (shared with :mod:`granphon.lammps`) and the initial state;
- :mod:`~granphon.simulate.timestep`: ``omega_max`` of the supercell and the step;
- :mod:`~granphon.simulate.integrate`: force kernels and the leapfrog step;
- :mod:`~granphon.simulate.recorder`: layer averages and energies at every sample;
- :mod:`~granphon.simulate.result`: :class:`WavePropagation`, :class:`EnergyHistory`;
- :mod:`~granphon.simulate.spectral`: the 2D-FFT map and its ridges;
- :mod:`~granphon.simulate.run`: :func:`wave_propagation`, which ties them together.
"""

# ``X as X``: importable from here as before the split, but not in __all__
from .excitation import EXCITATIONS, Excitation, InitialState, initial_state, resolve_excitation
from .integrate import HertzKernel as HertzKernel
from .integrate import LinearKernel as LinearKernel
from .integrate import max_stable_step as max_stable_step
from .result import COMPONENTS, EnergyHistory, WavePropagation
from .run import PROGRESS_BEAD_STEPS as PROGRESS_BEAD_STEPS
from .run import wave_propagation
from .spectral import MIN_SAMPLES as MIN_SAMPLES
from .spectral import Ridges, dispersion_map, find_ridges
from .supercell import LayeredSupercell, layered_supercell
from .timestep import choose_time_step, supercell_omega_max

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
