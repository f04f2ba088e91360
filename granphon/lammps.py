"""Former home of the LAMMPS interface, kept as an alias: see :mod:`granphon.io.lammps`.

``from granphon import lammps`` and ``from granphon.lammps import write_lammps, ...``
give the same objects as ``granphon.io.lammps`` (every name of its ``__all__``).
"""

from __future__ import annotations

from .io.lammps import *  # noqa: F403  (the alias: the package's whole public API)
from .io.lammps import __all__  # noqa: F401
