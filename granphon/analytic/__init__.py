"""The paper's closed-form results, each verified against the general solvers.

* :mod:`granphon.analytic.discrete` -- FCC along x, discrete model (Sec. III).
* :mod:`granphon.analytic.continuum` -- FCC along x, Cosserat and enhanced
  micropolar models (Secs. VI and VII).

Only forms checked against :meth:`GranularCrystal.omega` (or the continuum
solvers) live here; printed typos and their corrections are recorded in
``docs/paper-notes.md``.
"""

from .discrete import DiscreteFCC, LongWave

__all__ = ["DiscreteFCC", "LongWave"]
