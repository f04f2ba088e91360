"""Polydisperse versions of the paper's FCC crystal and their effective dispersion.

:func:`disordered_fcc` draws bead diameters with relative standard deviation ``spread``
on a supercell of the paper's FCC ("layers" orientation, 2 mm glass, x normal to the
square layers) and linearises the contacts at the paper's mean contact force:

* ``"relaxed"``: the static equilibrium of the
  Hertz network under the isotropic pressure :data:`PAPER_PRESSURE` whose 12 contacts
  per bead carry ``F_N^0 = 2 mN`` on average, rattlers removed,
  ``statics.relax(..., rattlers="remove").crystal()`` (contacts
  opening and closing, prestress);
* ``"affine"`` (also where the relaxed packing falls apart, ``"affine: no
  equilibrium"``: at the paper's pressure every bead of a lattice packing with spread
  >= 1e-4 becomes a rattler): the beads stay on the lattice and each contact's overlap
  is the ordered crystal's ``delta_0 = 14.6 nm`` plus the diameter mismatch,
  ``delta = delta_0 + r_i + r_j - a``; its Hertz force ``F(delta)`` gives
  ``k_n = (6 F E*^2 R*)^(1/3)`` and ``k_s`` (:class:`AffineHertz`).  The forces do not
  balance (no relaxation), contacts with ``delta <= 0`` are open (a stiffness floor of
  1e-4 ``k_n`` keeps the matrix regular).  It is the first iterate of the relaxation
  and brackets its effect.

With the paper's beads a spread of ``1e-5`` changes overlaps by about their own size
(``delta_0 / a = 7.3e-6``), so contacts open from there on.

:func:`longwave_fit` reads the long-wave speed and curvature from peak frequencies at
small k: ``omega / k = c (1 - b k^2)`` fitted by least squares on the first wave vectors.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from ase import Atoms
from numpy.typing import ArrayLike

from .contacts import ContactLaw, HertzMindlin
from .errors import GranphonError, check_nonnegative
from .paper import DENSITY, DIAMETER, STATIC_FORCE, paper_glass

if TYPE_CHECKING:
    from .continuum.models import ContinuumModes

__all__ = [
    "AffineHertz",
    "DisorderPoint",
    "PAPER_PRESSURE",
    "SPREADS",
    "STUDY_POLARIZATIONS",
    "disorder_point",
    "longitudinal_cutoff",
    "model_branch",
    "disordered_fcc",
    "draw_diameters",
    "longwave_fit",
]

#: Isotropic pressure (Pa) of the paper's FCC when each of its 12 contacts per bead
#: carries ``F_N^0``: ``p = z F a / (6 V_bead)``, ``V_bead = a^3 / sqrt2``, i.e.
#: ``p = 2 sqrt2 F_N^0 / a^2`` = 1414 Pa.
PAPER_PRESSURE = 2 * np.sqrt(2) * STATIC_FORCE / DIAMETER**2

#: Lowest contact force of an open contact in :class:`AffineHertz`, relative to F_N^0
#: (k_n scales as F^(1/3): 1e-12 F_N^0 is 1e-4 k_n).
OPEN_FORCE = 1e-12


@dataclass(frozen=True)
class AffineHertz(ContactLaw):
    """Hertz-Mindlin contacts of beads kept on a lattice of contact distance
    ``distance`` (m), pressed so that equal beads of diameter ``distance`` carry
    ``hertz.normal_force`` (module docstring, ``"affine"``)."""

    hertz: HertzMindlin
    distance: float

    def stiffness(self, r_i: ArrayLike, r_j: ArrayLike) -> tuple[np.ndarray, ...]:
        r_i, r_j = np.asarray(r_i, float), np.asarray(r_j, float)
        delta0 = self.hertz.overlap(self.distance)
        delta = delta0 + r_i + r_j - self.distance
        r_eff = r_i * r_j / (r_i + r_j)
        closed = np.clip(delta, 0.0, None)
        force = 4.0 / 3.0 * self.hertz.effective_modulus * np.sqrt(r_eff) * closed**1.5
        force = np.maximum(force, OPEN_FORCE * self.hertz.normal_force)
        k_n = np.cbrt(6.0 * force * self.hertz.effective_modulus**2 * r_eff)
        k_s = self.hertz.shear_ratio * k_n
        return k_n, k_s, np.full_like(k_n, self.hertz.g_b), np.full_like(k_n, self.hertz.g_t)


def draw_diameters(atoms: Atoms, spread: float, seed: int | None = 0) -> Atoms:
    """A copy of ``atoms`` with diameters spread by ``spread`` (relative standard
    deviation, positions kept): :func:`granphon.build.polydisperse` (normal)."""
    from .polydisperse import polydisperse

    return polydisperse(atoms, check_nonnegative("spread", spread), seed=seed)


def disordered_fcc(
    spread: float,
    cells: tuple[int, int, int] = (64, 4, 4),
    *,
    method: str = "auto",
    seed: int | None = 0,
):
    """The paper's FCC as ``cells`` layer cells with diameters spread by ``spread``.

    Parameters
    ----------
    spread : float
        Relative standard deviation of the diameters (0: the ordered crystal).
    cells : (int, int, int)
        Repetitions of the "layers" cell along x, y, z.
    method : {"auto", "relaxed", "affine"}
        Module docstring; ``"auto"``: relaxed (:func:`granphon.statics.relax`), or the
        affine network where the lattice packing has no equilibrium.
    seed : int or None
        Random seed of the diameters.

    Returns
    -------
    (GranularCrystal, str)
        The crystal and the method used.
    """
    from .build import fcc
    from .crystal import GranularCrystal

    atoms = draw_diameters(fcc(DIAMETER, DENSITY).repeat(tuple(cells)), spread, seed)
    if method not in ("auto", "relaxed", "affine"):
        raise GranphonError(f"unknown method {method!r}: use 'auto', 'relaxed' or 'affine'")
    law = paper_glass()
    how = "affine"
    if method in ("auto", "relaxed"):
        from .statics import relax

        try:
            eq = relax(atoms, law, PAPER_PRESSURE, rattlers="remove")
            return eq.crystal(), "relaxed"
        except GranphonError as err:
            if method == "relaxed" or "does not hold together" not in str(err):
                raise
            how = "affine: no equilibrium"  # the lattice packing falls apart
    tolerance = min(0.4, max(1e-3, 8 * spread))
    return GranularCrystal(atoms, AffineHertz(law, DIAMETER), tolerance=tolerance), how


def longwave_fit(wavenumber: ArrayLike, omega: ArrayLike, points: int = 4) -> tuple[float, float]:
    """Long-wave speed ``c`` (m/s) and curvature ``b`` (m^2) of ``omega / k = c (1 - b
    k^2)``, least squares on the ``points`` smallest wavenumbers (rad/m, rad/s)."""
    q = np.asarray(wavenumber, float)
    w = np.asarray(omega, float)
    order = np.argsort(q)[:points]
    q, v = q[order], w[order] / q[order]
    A = np.stack([np.ones_like(q), -(q**2)], 1)
    (c, cb), *_ = np.linalg.lstsq(A, v, rcond=None)
    return float(c), float(cb / c)


#: The spreads of the paper's question (docs/disorder.md), and 3e-5 where contacts open.
SPREADS = (0.0, 1e-6, 1e-5, 3e-5, 1e-4, 1e-3)

#: The probe polarisations of the study.
STUDY_POLARIZATIONS = ("L", "T", "R")


@dataclass
class DisorderPoint:
    """The effective dispersion of one disordered supercell along x (n_k wave vectors).

    Attributes
    ----------
    spread : float
        Relative standard deviation of the diameters.
    method : str
        ``"relaxed"`` or ``"affine"`` (:func:`disordered_fcc`).
    n_beads : int
        Beads in the supercell.
    k : ndarray (n_k, 3)
        Wave vectors along x, rad/m (the supercell's reciprocal lattice, up to X).
    measure : SpectralMeasure
        Lanczos spectral measures of the L, T, R probes.
    fits : dict of CoherentDispersion
        Peak, width, weight and cut-off per polarisation.
    model_omega : ndarray (n_k, 6)
        The enhanced micropolar model with the supercell's relaxed tensors at ``k``,
        rad/s (negative: an unstable branch, ``-sqrt|omega^2|``).
    model_speeds : ndarray (3,)
        Its exact long-wave speeds along x, m/s (T, T, L for the paper's FCC).
    longwave : dict
        ``(c, b)`` of :func:`longwave_fit` for ``"L"``, ``"T"`` (the S peaks) and
        ``"model L"``, ``"model T"`` (the model's branches at the same k).
    """

    spread: float
    method: str
    n_beads: int
    k: np.ndarray
    measure: object
    fits: dict
    model_omega: np.ndarray
    model_speeds: np.ndarray
    longwave: dict


def disorder_point(
    spread: float,
    cells: tuple[int, int, int] = (64, 4, 4),
    *,
    steps: int = 150,
    broadening: float | None = None,
    method: str = "auto",
    seed: int | None = 0,
    reference: DisorderPoint | None = None,
) -> DisorderPoint:
    """:class:`DisorderPoint` of :func:`disordered_fcc` (``spread``, ``cells``, ``method``,
    ``seed``): S(k, omega) along x for L, T, R with ``steps`` Lanczos steps, the coherent
    fits with a Lorentzian kernel of half-width ``broadening`` (rad/s, default 1 % of
    the longitudinal cut-off ``sqrt(8 (k_n + k_s) / m)``) against the ordered
    ``reference`` point of the same ``cells`` (its group velocities and weights set the
    cut-off criteria, :mod:`granphon.coherent`), and the enhanced micropolar model with
    the supercell's relaxed tensors."""
    from .continuum import model
    from .continuum.models import ContinuumInstabilityWarning
    from .continuum.sound import continuum_sound_speeds
    from .spectral import coherent_dispersion, lattice_wavevectors, spectral_measure

    crystal, how = disordered_fcc(spread, cells, method=method, seed=seed)
    k = lattice_wavevectors(crystal, (1, 0, 0), cells[0] // 2)
    eta = 0.01 * longitudinal_cutoff() if broadening is None else broadening
    measure = spectral_measure(crystal, k, list(STUDY_POLARIZATIONS), steps=steps)
    fits = {
        p: coherent_dispersion(
            crystal,
            k,
            p,
            broadening=eta,
            measure=measure,
            reference=None if reference is None else reference.fits[p],
        )
        for p in STUDY_POLARIZATIONS
    }
    q = k[:, 0]
    longwave = {p: longwave_fit(q, fits[p].omega) for p in ("L", "T")}
    try:
        enhanced = model("enhanced", crystal, relaxed=True)
        with warnings.catch_warnings():  # unstable branches are kept, signed (model_omega)
            warnings.simplefilter("ignore", ContinuumInstabilityWarning)
            modes = enhanced.modes(k)
    except GranphonError:  # e.g. a singular cell (rattlers): no relaxed tensors
        model_omega, speeds = np.full((len(k), 6), np.nan), np.full(3, np.nan)
        longwave.update({"model L": (np.nan, np.nan), "model T": (np.nan, np.nan)})
    else:
        model_omega = modes.omega
        for p in ("L", "T"):
            longwave[f"model {p}"] = longwave_fit(q, model_branch(modes, p))
        speeds = continuum_sound_speeds(enhanced, (1.0, 0.0, 0.0))
    return DisorderPoint(
        spread, how, crystal.n_beads, k, measure, fits, model_omega, speeds, longwave
    )


def model_branch(modes: ContinuumModes, polarization: str) -> np.ndarray:
    """Per k, the frequency (rad/s) of a continuum model's branch with the most
    longitudinal (``"L"``) or transverse (``"T"``) translation (:class:`ContinuumModes`
    of k along one line; unstable branches excluded)."""
    trans = modes.translational * (
        modes.longitudinal if polarization == "L" else 1 - modes.longitudinal
    )
    trans = np.where(modes.unstable, -np.inf, trans)
    pick = np.argmax(trans, axis=-1)
    return np.take_along_axis(modes.omega, pick[..., None], axis=-1)[..., 0]


def longitudinal_cutoff() -> float:
    """The paper's ``omega_L^c = sqrt(8 (K_N + K_S) / m)`` of the ordered crystal, rad/s."""
    law = paper_glass().linearize(DIAMETER)
    mass = DENSITY * np.pi * DIAMETER**3 / 6
    return float(np.sqrt(8 * (law.k_n + law.k_s) / mass))
