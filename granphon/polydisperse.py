"""Polydisperse packings: per-bead diameters drawn around the lattice's diameter.

:func:`polydisperse` keeps every bead where it is and gives it a diameter
``d_i = d0_i (1 + spread xi_i)``-like, with ``xi`` of zero mean and unit standard
deviation (relative standard deviation ``spread`` of the diameters):

* ``"normal"``: ``d_i = d0_i (1 + spread xi_i)``, ``xi`` a standard normal truncated at
  :data:`TRUNCATION` (draws beyond are redrawn) and divided by the truncated
  distribution's standard deviation (0.98658), so that the relative standard deviation
  is exactly ``spread`` and no diameter is ever ``<= 0`` (``|xi| <= 3.041``);
* ``"lognormal"``: ``d_i = d0_i exp(s xi_i - s^2 / 2)`` with ``s^2 = ln(1 + spread^2)``:
  mean ``d0_i`` and relative standard deviation exactly ``spread``, always positive;
* ``"uniform"``: ``d_i = d0_i (1 + sqrt(3) spread xi_i)``, ``xi`` uniform in
  ``[-1, 1]``: relative standard deviation ``spread``, positive for
  ``spread < 1/sqrt(3)``.

The beads of a lattice touch; once they have different sizes the larger overlap their
neighbours and the smaller leave gaps: :func:`granphon.statics.relax` finds the static
equilibrium.  With the paper's glass beads at 2 mN the static overlap is ``7e-6`` of a
diameter, so a spread of ``1e-5`` already opens contacts.
"""

from __future__ import annotations

import math

import numpy as np
from ase import Atoms

from .errors import GranphonError
from .packing import validate_packing

__all__ = ["polydisperse", "DISTRIBUTIONS", "MAX_SPREAD", "TRUNCATION"]

#: The distributions :func:`polydisperse` draws from.
DISTRIBUTIONS = ("normal", "lognormal", "uniform")
#: Largest relative standard deviation accepted: beyond it a "lattice with different
#: beads" is no longer a perturbed lattice (beads overlap by a third of a diameter).
MAX_SPREAD = 0.3
#: Normal draws beyond this many standard deviations are redrawn (then rescaled to unit
#: standard deviation: 3.041 x 0.3 < 1, no diameter is <= 0).
TRUNCATION = 3.0


def _check_spread(spread: object) -> float:
    try:
        value = float(spread)
    except (TypeError, ValueError):
        value = float("nan")
    if not math.isfinite(value) or not 0.0 <= value < MAX_SPREAD:
        raise GranphonError(
            f"spread is the relative standard deviation of the diameters, a number in "
            f"[0, {MAX_SPREAD}) (e.g. 1e-4), got {spread!r}"
        )
    return value


def _standard_draws(distribution: str, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` draws of zero mean and unit standard deviation (normal: truncated)."""
    if distribution == "uniform":
        return math.sqrt(3.0) * rng.uniform(-1.0, 1.0, n)
    xi = rng.standard_normal(n)
    bad = np.abs(xi) > TRUNCATION
    while np.any(bad):  # redraw the far tails (probability 2.7e-3 per bead)
        xi[bad] = rng.standard_normal(int(bad.sum()))
        bad = np.abs(xi) > TRUNCATION
    return xi / _truncated_std(TRUNCATION)


def _truncated_std(c: float) -> float:
    """Standard deviation of a standard normal truncated to ``[-c, c]``."""
    density = math.exp(-c * c / 2.0) / math.sqrt(2.0 * math.pi)
    return math.sqrt(1.0 - 2.0 * c * density / math.erf(c / math.sqrt(2.0)))


def polydisperse(
    atoms: Atoms,
    spread: float,
    distribution: str = "normal",
    seed: int | np.random.Generator | None = None,
) -> Atoms:
    """A copy of a packing with per-bead diameters of relative standard deviation
    ``spread`` around each bead's diameter (positions, cell, densities unchanged).

    Parameters
    ----------
    atoms : ase.Atoms
        A packing (:mod:`granphon.build`; diameters in m).  Its diameters are the means.
    spread : float
        Relative standard deviation of the diameters, in ``[0, 0.3)``; 0 returns an
        unchanged copy.
    distribution : {"normal", "lognormal", "uniform"}
        Shape of the distribution (module docstring); all have mean ``d0`` and relative
        standard deviation ``spread``.
    seed : int, numpy.random.Generator or None
        Seed of :func:`numpy.random.default_rng` (or a generator): the same seed gives
        the same diameters.

    Returns
    -------
    ase.Atoms
        The packing with the new ``diameter`` array (m, all > 0).

    Raises
    ------
    GranphonError
        ``spread`` negative, not finite or ``>= 0.3``; an unknown ``distribution``; not a
        packing.
    """
    spread = _check_spread(spread)
    if distribution not in DISTRIBUTIONS:
        raise GranphonError(
            f"unknown distribution {distribution!r}: choose one of {', '.join(DISTRIBUTIONS)}"
        )
    validate_packing(atoms)
    rng = np.random.default_rng(seed)
    out = atoms.copy()
    d0 = np.asarray(atoms.arrays["diameter"], float)
    xi = _standard_draws(distribution, len(out), rng)
    if distribution == "lognormal":
        s = math.sqrt(math.log1p(spread**2))
        d = d0 * np.exp(s * xi - s**2 / 2.0)
    else:
        d = d0 * (1.0 + spread * xi)
    out.set_array("diameter", d)
    return out
