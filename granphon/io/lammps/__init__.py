"""LAMMPS for runs beyond one machine: input writer, runner and per-layer read-back.

granphon's own time-domain simulation is for one machine; large or disordered
packings belong on a distributed DEM engine.  This package writes a granphon
crystal as a LAMMPS run (``atom_style sphere``, ``units si``, ``pair_style
granular``) whose contact law is granphon's linear law (paper, eqs. ``eqforce``,
``eqmoment``), runs it (in-process through the ``lammps`` Python module, or
``mpirun -np N`` on the ``lmp`` binary), reads the per-layer averages of the
velocities and angular velocities back, and hands them to the same 2D-FFT code as
granphon's own simulation (:func:`granphon.simulate.dispersion_map`).

* :mod:`~granphon.io.lammps.runtime`: finding and importing the optional ``lammps``
  package and its MPI (:func:`lammps_available`, :data:`INSTALL_HINT`);
* :mod:`~granphon.io.lammps.coefficients`: the contact law as ``pair_coeff`` lines
  (:class:`GranularCoefficients`, :func:`granular_coefficients`);
* :mod:`~granphon.io.lammps.box`: the pre-compressed orthogonal box and its data file;
* :mod:`~granphon.io.lammps.job`: :class:`LammpsJob`, the pure :func:`input_script`,
  :func:`write_lammps`;
* :mod:`~granphon.io.lammps.run`: :func:`run_lammps`;
* :mod:`~granphon.io.lammps.readback`: :class:`LayerSamples`, :func:`read_layer_samples`.

``granphon.lammps`` is the same API under its former name.  Install the optional
extra with ``pip install "granphon[lammps]"`` (the PyPI ``lammps`` wheel with the
GRANULAR package, plus ``mpich``).  See docs/lammps.md.

The contact-law mapping (derived from LAMMPS's ``granular_model.cpp`` and its
hooke / linear_history / sds sub-models, checked by re-implementing their kinematics
against :func:`granphon.crystal.contact_blocks` and by LAMMPS 2025-07-22 runs whose
ridges lie on granphon's branches; tests/test_lammps.py, docs/lammps.md)::

    granphon                         LAMMPS pair_coeff (pair_style granular)
    k_n (N/m)                        hooke  k_n  eta_n=0
    k_s (N/m)                        tangential linear_history  k_t=k_s  x_gamma_t=0  mu
    g_b (N m/rad)                    rolling sds  k_roll = g_b / R_eff^2  gamma_r=0  mu
    g_t (N m/rad)                    twisting sds  k_twist = g_t  gamma_tw=0  mu
    (no dissipation)                 damping velocity   (with eta_n = 0)

with ``R_eff = r_i r_j / (r_i + r_j)`` (``a/4`` for equal beads of diameter ``a``,
so ``k_roll = 16 g_b / a^2``) and ``mu`` a friction coefficient so large that no
contact ever slides, rolls or twists plastically.
"""

from __future__ import annotations

from .coefficients import NO_SLIP_FRICTION, GranularCoefficients, granular_coefficients
from .job import (
    COMPONENTS,
    DEFAULT_PRECOMPRESSION,
    LammpsJob,
    input_script,
    read_job,
    write_lammps,
)
from .readback import LayerSamples, read_layer_samples
from .run import run_lammps
from .runtime import INSTALL_HINT, lammps_available

__all__ = [
    "INSTALL_HINT",
    "DEFAULT_PRECOMPRESSION",
    "NO_SLIP_FRICTION",
    "COMPONENTS",
    "GranularCoefficients",
    "LammpsJob",
    "LayerSamples",
    "lammps_available",
    "granular_coefficients",
    "write_lammps",
    "run_lammps",
    "read_layer_samples",
    "input_script",
    "read_job",
]
