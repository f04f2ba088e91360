"""Continuum models of granular crystals (paper, Secs. V-VII).

* :func:`tensors` -- the constitutive tensors C, D, E, F, M, N, P, Q, R, S, T by the
  micro-macro lattice sums over the crystal's contact list, with ``rho`` and ``J``.
* :class:`Classical`, :class:`Cosserat`, :class:`EnhancedMicropolar`,
  :class:`SecondGradient` -- plane-wave dispersion for any wave vector; :data:`MODELS`
  and :func:`model` build them by name.
* :func:`long_wavelength` -- discrete vs continuum phase speeds and optical-branch
  curvatures as ``k -> 0``.
* :func:`internal_relaxation` -- the internal relaxation of a multi-bead cell (Born's method of
  long waves), used by ``tensors(crystal, relaxed=True)``;
  :func:`continuum_sound_speeds` -- a model's exact long-wave sound speeds.
"""

from .long_wavelength import BranchLimit, LongWavelength, long_wavelength
from .models import (
    MODELS,
    Classical,
    ContinuumInstabilityWarning,
    ContinuumModel,
    ContinuumModes,
    Cosserat,
    EnhancedMicropolar,
    SecondGradient,
    model,
)
from .relaxation import Relaxation, internal_relaxation
from .sound import continuum_sound_speeds
from .tensors import ConstitutiveTensors, central_symmetry_report, tensors, voigt

__all__ = [
    "BranchLimit",
    "Classical",
    "ConstitutiveTensors",
    "ContinuumInstabilityWarning",
    "ContinuumModel",
    "ContinuumModes",
    "Cosserat",
    "EnhancedMicropolar",
    "LongWavelength",
    "MODELS",
    "Relaxation",
    "SecondGradient",
    "central_symmetry_report",
    "continuum_sound_speeds",
    "long_wavelength",
    "model",
    "internal_relaxation",
    "tensors",
    "voigt",
]
