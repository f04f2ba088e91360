"""Interchange with the tools granphon's users live in.

* :mod:`granphon.io.phonopy`: a :class:`phonopy.Phonopy` holding a granular crystal
  (each bead as two pseudo-atoms), and phonopy's ``band.yaml`` written directly
  from a granphon band structure;
* :mod:`granphon.io.ase`: packings through extended XYZ with their per-bead arrays;
* :mod:`granphon.io.output`: the one check every writer makes before writing
  (:func:`check_output_path`, :func:`check_output_paths`).

The submodules import phonopy and ASE lazily, so ``import granphon.io`` is cheap.
Writers never overwrite an existing file unless ``force=True``, and refuse a
directory that does not exist.
"""

from .output import check_output_path, check_output_paths

__all__ = ["check_output_path", "check_output_paths"]
