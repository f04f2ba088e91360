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
* :mod:`~granphon.io.lammps.components`: the sampled components ``vx .. wz`` and the
  simulation's kick names ``L T T2 R RT`` resolved to them;
* :mod:`~granphon.io.lammps.box`: the pre-compressed orthogonal box and its data file;
* :mod:`~granphon.io.lammps.job`: :class:`LammpsJob`, the pure :func:`input_script`,
  :func:`write_lammps`;
* :mod:`~granphon.io.lammps.run`: :func:`run_lammps`;
* :mod:`~granphon.io.lammps.readback`: :class:`LayerSamples`, :func:`read_layer_samples`;
* :mod:`~granphon.io.lammps.packing`: a (polydisperse) packing compressed and relaxed
  in LAMMPS under Hertz contacts (:func:`write_packing`, :func:`run_packing`);
* :mod:`~granphon.io.lammps.packing_readback`: the relaxed packing and its contact table
  read back (:func:`read_packing`; all three steps: :func:`relax_with_lammps`), for
  ``GranularCrystal.from_contacts``.

``granphon.lammps`` is the same API under its former name.  Install the optional
extra with ``pip install "granphon[lammps]"`` (the PyPI ``lammps`` wheel with the
GRANULAR package, plus ``mpich``).  See docs/lammps.md.

The contact law maps onto ``pair_style granular`` (hooke, linear_history, sds rolling
and twisting; table in :mod:`~granphon.io.lammps.coefficients`), checked by
re-implementing the sub-models' kinematics against
:func:`granphon.contacts.contact_blocks` and by LAMMPS 2025-07-22 runs whose ridges lie
on granphon's branches (tests/test_lammps.py, docs/lammps.md).
"""

from __future__ import annotations

from .coefficients import NO_SLIP_FRICTION, GranularCoefficients, granular_coefficients
from .components import COMPONENTS
from .job import (
    DEFAULT_PRECOMPRESSION,
    LammpsJob,
    input_script,
    read_job,
    write_lammps,
)
from .packing import PackingJob, run_packing, write_packing
from .packing_readback import read_packing, relax_with_lammps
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
    "PackingJob",
    "write_packing",
    "run_packing",
    "read_packing",
    "relax_with_lammps",
]
