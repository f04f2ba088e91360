"""Interchange with the tools granphon's users live in.

* :mod:`granphon.io.phonopy`: a :class:`phonopy.Phonopy` holding a granular crystal
  (each bead as two pseudo-atoms, :mod:`granphon.io.pseudo`);
* :mod:`granphon.io.band_yaml`: phonopy's ``band.yaml`` written directly from a granphon
  band structure and read back (needs only PyYAML);
* :mod:`granphon.io.ase`: packings through extended XYZ with their per-bead arrays;
* :mod:`granphon.io.lammps`: LAMMPS runs of a crystal (``pair_style granular``), run
  in-process or with ``mpirun``, and their per-layer samples read back (also importable
  as ``granphon.lammps``).
* :mod:`granphon.io.output`: the one check every writer makes before writing
  (:func:`check_output_path`, :func:`check_output_paths`).

The submodules import phonopy, ASE and LAMMPS lazily, so ``import granphon.io`` is
cheap.
Writers overwrite an existing output file (never an input file they read), and refuse a
directory that does not exist.
"""

from .output import check_output_path, check_output_paths

__all__ = ["check_output_path", "check_output_paths"]
