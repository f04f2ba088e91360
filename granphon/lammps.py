"""Former home of the LAMMPS interface, kept as an alias: see :mod:`granphon.io.lammps`.

``from granphon import lammps`` and ``from granphon.lammps import write_lammps, ...``
give the same objects as ``granphon.io.lammps``.
"""

from __future__ import annotations

from .io.lammps import (
    COMPONENTS,
    DEFAULT_PRECOMPRESSION,
    INSTALL_HINT,
    NO_SLIP_FRICTION,
    GranularCoefficients,
    LammpsJob,
    LayerSamples,
    granular_coefficients,
    input_script,
    lammps_available,
    read_job,
    read_layer_samples,
    run_lammps,
    write_lammps,
)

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
