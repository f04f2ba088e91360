"""Long-wavelength limits: discrete lattice vs continuum models, any direction.

For a direction ``n`` the dispersion of the discrete model
(:meth:`GranularCrystal.omega`) and of each continuum model is sampled at several
small ``k = q n`` (``q a`` up to ``ka_max``) and fitted by polynomials in ``q^2``:

* acoustic branches: ``omega / q = c + c_2 q^2 + c_4 q^4``  -> phase speed ``c`` (m/s);
* optical (rotational) branches: ``omega = omega_0 + w_2 q^2 + w_4 q^4`` -> ``omega_0``
  (rad/s) and the paper's normalised curvature ``beta = w_2 / (omega_0 a^2)``, i.e.
  ``omega ~ omega_0 (1 + beta (q a)^2)`` (eqs. ``eqdispdiscRT``, ``eqdispdiscR``,
  ``eqLWenhRT``, ``eqLWenhR``: FCC along x has ``beta_RT = -11/320``,
  ``beta_R = -10/320``).

The discrete branches that leave ``omega = 0`` are those of the null-space analysis
:func:`granphon.longwave.long_wave_branches`: the three translations and, in a
frictional packing whose contacts join two sublattices (diamond, rock salt of two
sizes), three gear modes (touching beads counter-rotate).  The continuum models know
three acoustic branches only, so the discrete branches are ordered

* 0-2: the three long-wave branches with the largest in-phase translation (the
  counterparts of the continuum's acoustic branches), by ascending speed;
* 3-5: among the other (optical) branches, the three with the largest in-phase
  rotation (the counterparts of the micropolar spin branches);
* 6 onwards: further long-wave branches (gear modes), which no continuum model has:
  they are listed in :attr:`LongWavelength.unmatched`, noted under the table, and a
  :class:`granphon.errors.LongWaveWarning` says so.

Branches are followed by sorting within each group (no crossings at these small
``k``) and each continuum branch is paired with a discrete one by the overlap of
their mass-weighted polarisations ``(sqrt(rho) U, sqrt(J) W)`` at the smallest ``k``
(for a cell of several beads, the discrete polarisation is projected on the in-phase
motion of the beads).  A discrete long-wave branch of zero initial slope (it starts
quadratically, as some gear branches do along symmetry axes) has ``speed = 0`` exactly
and ``beta = nan``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GranphonError, LongWaveWarning, check_int, check_positive
from ..longwave import long_wave_branches
from ..spacegroup import read_components, resolve_direction
from .models import ContinuumInstabilityWarning, model
from .tensors import tensors

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = ["BranchLimit", "LongWavelength", "long_wavelength", "parse_direction", "DEFAULT_MODELS"]

DEFAULT_MODELS = ("classical", "cosserat", "enhanced", "second-gradient")


def parse_direction(direction: str | ArrayLike) -> np.ndarray:
    """A propagation direction: array-like (3,) or a string ``"1,0,0"`` / ``"110"``
    (Cartesian components) -> unit vector (3,).  Zero length raises GranphonError."""
    try:
        d = np.asarray(read_components(direction), dtype=float)
    except (TypeError, ValueError):
        d = np.empty(0)
    if d.shape != (3,) or not np.all(np.isfinite(d)):
        raise GranphonError(
            f"direction must be one vector of 3 finite Cartesian components (any length), "
            f"e.g. (1, 0, 0) or '1,1,1', got {direction!r}"
        )
    norm = float(np.linalg.norm(d))
    if norm == 0.0:
        raise GranphonError(
            "direction has zero length, so the propagation direction is undefined: give a "
            "non-zero vector such as (1, 0, 0)"
        )
    return d / norm


@dataclass
class BranchLimit:
    """k -> 0 behaviour of one branch of one model.

    Attributes
    ----------
    kind : {"acoustic", "optical"}
    label : str
        Mode label at the smallest k (L, TR, RT, R).
    speed : float
        Phase speed (m/s) of an acoustic branch (NaN for optical).
    omega0 : float
        ``omega(k = 0)`` of an optical branch, rad/s (0 for acoustic).
    curvature : float
        ``w_2`` in ``omega = omega_0 + w_2 q^2``, rad/s m^2 (optical; for acoustic the
        dispersion coefficient ``c_2`` of ``omega / q``, m^3/s).
    beta : float
        ``w_2 / (omega_0 a^2)`` (optical), dimensionless; for acoustic branches the
        dispersion ``gamma = c_2 / (c a^2)`` of ``omega ~ c q (1 + gamma (q a)^2)``.
    unstable : bool
        True if the model had omega^2 < 0 for this branch anywhere on the sampled k.
    """

    kind: str
    label: str
    speed: float
    omega0: float
    curvature: float
    beta: float
    unstable: bool = False


@dataclass
class LongWavelength:
    """Discrete vs continuum long-wavelength limits along one direction.

    Attributes
    ----------
    direction : ndarray (3,)
        Unit propagation direction (Cartesian).
    diameter : float
        Bead diameter ``a`` (m) used to normalise ``beta``.
    branches : dict
        ``{"discrete": [BranchLimit x (3 + n_long_wave)], model_name: [BranchLimit x 6
        or 3], ...}``; entry ``b`` of every model is paired with discrete branch ``b``
        (acoustic 0-2 by ascending speed, optical 3-5 by ascending discrete ``omega``);
        discrete entries 6 onwards are long-wave branches without a continuum
        counterpart (gear modes; module docstring).
    ka : ndarray
        The sampled ``q a`` values.
    description : str
        Which direction is meant: ``"Cartesian (...)"`` or ``"[uvw] (conventional
        cell) = Cartesian (...)"``.
    n_long_wave : int
        Number of discrete branches leaving ``omega = 0`` (3, or 6 with gear modes);
        the continuum models have 3.
    unmatched : tuple of int
        Indices in ``branches["discrete"]`` of the long-wave branches that no
        continuum model has (empty for an ordinary crystal).
    """

    direction: np.ndarray
    diameter: float
    branches: dict
    ka: np.ndarray
    lattice: str = ""
    extra: dict = field(default_factory=dict)
    description: str = ""
    n_long_wave: int = 3
    unmatched: tuple[int, ...] = ()

    def note(self) -> str:
        """One sentence on discrete long-wave branches without continuum counterpart
        (empty when there are none)."""
        if not self.unmatched:
            return ""
        idx = ", ".join(str(b) for b in self.unmatched)
        return (
            f"note: {self.n_long_wave} lattice branches leave omega = 0 but the continuum "
            f"models have 3 acoustic branches: discrete branch(es) {idx} (gear modes, touching "
            "beads counter-rotating) have no continuum counterpart"
        )

    @property
    def models(self) -> list[str]:
        """The continuum models compared (in order)."""
        return [m for m in self.branches if m != "discrete"]

    def __str__(self) -> str:
        """The header line and :meth:`table`: what ``print`` shows."""
        what = self.description or f"direction {np.round(self.direction, 6).tolist()}"
        legend = (
            "acoustic: omega = c q (1 + gamma (q a)^2); optical: omega = omega0 (1 + beta "
            "(q a)^2), 320 beta in the paper's normalisation (FCC along x: RT -11, R -10)"
        )
        head = f"{self.lattice or 'crystal'} along {what}, a = {self.diameter:.4g} m"
        return f"{head}\n{self.table()}\n{legend}"

    def __repr__(self) -> str:
        what = self.description or f"direction {np.round(self.direction, 6).tolist()}"
        return (
            f"LongWavelength({what}, a = {self.diameter:.4g} m, "
            f"{len(self.branches['discrete'])} discrete branches, models {self.models}, "
            f"q a {self.ka.min():.3g} ... {self.ka.max():.3g}; print() it for the table)"
        )

    def table(self, fmt: str = "text") -> str:
        """The comparison table: acoustic speeds ``c`` (m/s) and dispersion ``gamma``
        (``omega ~ c q (1 + gamma (q a)^2)``), optical ``omega_0`` (rad/s) and
        ``320 beta`` (``omega ~ omega_0 (1 + beta (q a)^2)``, the paper's unit; FCC along x:
        -11 for RT, -10 for R).  ``fmt`` is ``"text"`` or ``"markdown"``; an asterisk
        marks a model unstable on the sampled k."""
        names = ["discrete"] + self.models
        head = ["branch", "quantity"] + names
        rows = []
        for b, d in enumerate(self.branches["discrete"]):

            def cell(name, attr, scale=1.0, b=b):
                lst = self.branches[name]
                if b >= len(lst):
                    return "-"
                v = getattr(lst[b], attr) * scale
                flag = "*" if lst[b].unstable else ""
                if not np.isfinite(v):
                    return "-"
                if attr == "beta" and abs(v) < 1e-7:  # fit round-off of an exact zero
                    v = 0.0
                return f"{v:.6g}{flag}"

            tag = f"{b} {d.label}" + (" (gear)" if b in self.unmatched else "")
            if d.kind == "acoustic":
                rows.append([tag, "c (m/s)"] + [cell(n, "speed") for n in names])
                rows.append([tag, "gamma"] + [cell(n, "beta") for n in names])
            else:
                rows.append([tag, "omega0 (rad/s)"] + [cell(n, "omega0") for n in names])
                rows.append([tag, "320 beta"] + [cell(n, "beta", 320.0) for n in names])
        note = [self.note()] if self.unmatched else []
        if fmt == "markdown":
            lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            lines += ["| " + " | ".join(r) + " |" for r in rows]
            return "\n".join(lines + ["", *note] if note else lines)
        widths = [max(len(str(x)) for x in col) for col in zip(head, *rows, strict=True)]
        line = "  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True))
        out = [line, "-" * len(line)]
        out += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
        return "\n".join(out + note)


def _fit(q, y, deg=2):
    """Least-squares fit of y(q) = sum_i c_i q^(2i), i <= deg, with q scaled to O(1)."""
    x = (q / q.max()) ** 2
    V = np.vander(x, deg + 1, increasing=True)
    c, *_ = np.linalg.lstsq(V, y, rcond=None)
    return c[0], c[1] / q.max() ** 2


def _in_phase(vec: np.ndarray, n: int) -> np.ndarray:
    """Project mass-weighted discrete eigenvectors (6n, nb) on in-phase motion (6, nb)."""
    return vec.reshape(n, 6, -1).sum(axis=0) / np.sqrt(n)


def _limits(
    q: np.ndarray,
    omega: np.ndarray,
    labels: np.ndarray,
    a: float,
    unstable: np.ndarray | None = None,
    n_acoustic: int = 3,
    flat: np.ndarray | None = None,
) -> list[BranchLimit]:
    """BranchLimit list for sampled omega (nq, nb): the first ``n_acoustic`` columns and
    those from 6 on leave omega = 0 (acoustic), the others are optical; ``flat`` marks
    branches of exactly zero initial slope."""
    out = []
    nb = omega.shape[1]
    for b in range(nb):
        bad = bool(unstable[:, b].any()) if unstable is not None else False
        if b < n_acoustic or b >= 6:
            c, c2 = _fit(q, omega[:, b] / q)
            gamma = c2 / (c * a * a) if c != 0 else float("nan")
            if flat is not None and flat[b]:
                c, gamma = 0.0, float("nan")
            out.append(
                BranchLimit("acoustic", str(labels[b]), float(c), 0.0, float(c2), gamma, bad)
            )
        else:
            w0, w2 = _fit(q, omega[:, b])
            beta = w2 / (w0 * a * a) if w0 != 0 else float("nan")
            out.append(
                BranchLimit(
                    "optical", str(labels[b]), float("nan"), float(w0), float(w2), float(beta), bad
                )
            )
    return out


def _discrete(crystal: GranularCrystal, q: np.ndarray, n_hat: np.ndarray, a: float):
    """Discrete branches in the order of the module docstring: (omega (nq, nb),
    in-phase polarisations at the smallest k (6, nb), labels, flat mask, unmatched)."""
    lwb = long_wave_branches(crystal, n_hat)
    n0 = lwb.n_zero
    dm = crystal.modes(q[:, None] * n_hat[None, :])
    n = crystal.n_beads
    inphase = np.stack([_in_phase(dm.eigenvectors[i], n) for i in range(len(q))])
    weight = np.abs(inphase[0]) ** 2  # (6, 6n)
    # long-wave branches = the n0 lowest (they start at 0); acoustic = the 3 most translational
    acoustic = np.sort(np.argsort(-weight[:3, :n0].sum(axis=0))[:3])
    extra = np.setdiff1d(np.arange(n0), acoustic)
    rotw = (np.abs(inphase[:, 3:]) ** 2).sum(axis=1)  # (nq, 6n)
    rotw[:, :n0] = -1.0
    opt = np.sort(np.argsort(-rotw, axis=1)[:, :3], axis=1)
    nq = len(q)
    sel = np.concatenate([np.tile(acoustic, (nq, 1)), opt, np.tile(extra, (nq, 1))], axis=1)
    omega = np.take_along_axis(dm.omega, sel, axis=1)
    speed = np.concatenate([lwb.speed[acoustic], np.zeros(3), lwb.speed[extra]])
    top = max(float(lwb.speed.max()), 1e-300)
    flat = (speed <= 1e-6 * top) & ~np.isin(np.arange(len(speed)), [3, 4, 5])
    ref6 = inphase[0][:, sel[0]]
    unmatched = tuple(range(6, 6 + len(extra)))
    return omega, ref6, dm.labels[0][sel[0]], flat, unmatched


def _pair(ref6: np.ndarray, vec6: np.ndarray, groups) -> np.ndarray:
    """Permutation p with continuum branch p[b] paired to discrete branch b, by maximal
    polarisation overlap within each group."""
    from scipy.optimize import linear_sum_assignment

    nb = vec6.shape[1]
    perm = np.arange(nb)
    for g in groups:
        g = [b for b in g if b < nb]
        if not g:
            continue
        ov = np.abs(np.conj(ref6[:, g]).T @ vec6[:, g]) ** 2
        rows, cols = linear_sum_assignment(-ov)
        perm[np.array(g)[rows]] = np.array(g)[cols]
    return perm


def _model_names(models: Any) -> list[str]:
    """Model names from a sequence, one name, or a comma-separated string."""
    if isinstance(models, str):
        return [m.strip() for m in models.split(",") if m.strip()]
    try:
        return list(models)
    except TypeError:
        raise GranphonError(
            f"models must be a model name, a comma-separated string or a sequence of names "
            f"(e.g. models='enhanced' or models=('cosserat', 'enhanced')), got {models!r}"
        ) from None


def _check_arguments(crystal, direction, models, ka_max, npoints, miller):
    """Validated ``(n_hat, description, ka_max, npoints, models)`` of :func:`long_wavelength`."""
    if not hasattr(crystal, "contacts"):
        raise GranphonError(
            f"long_wavelength needs a GranularCrystal, got {type(crystal).__name__}: build one "
            "with granphon.GranularCrystal(atoms, contact)"
        )
    if direction is None and miller is None:
        direction = (1.0, 0.0, 0.0)
    npoints = check_int("npoints (number of q samples for the fits)", npoints, 4)
    models = _model_names(models)
    if len(crystal.contacts) == 0:
        raise GranphonError(
            "the crystal has no contacts, so its continuum limit is undefined: build a "
            "GranularCrystal whose beads touch"
        )
    direction, described = resolve_direction(crystal.atoms, direction, miller)
    n_hat = parse_direction(direction)
    ka_max = check_positive("ka_max (largest sampled k a, dimensionless)", ka_max)
    if ka_max > 0.5:
        raise GranphonError(
            f"ka_max must be in (0, 0.5] (a long-wavelength fit; default 0.04), got {ka_max!r}"
        )
    from .models import Cosserat

    spin0 = Cosserat(crystal).omega(np.zeros(3), warn=False)[3:]
    if not np.min(spin0) > 1e-6 * np.max(np.abs(spin0)) or np.max(spin0) <= 0:
        raise GranphonError(
            "the rotational branches are not optical (omega(k=0) of the particle spin is "
            f"{np.min(spin0):.3g} rad/s): free rotations need a sliding stiffness k_s > 0 "
            "for a long-wavelength comparison of optical branches"
        )
    return n_hat, described, ka_max, npoints, models


def long_wavelength(
    crystal: GranularCrystal,
    direction: str | ArrayLike | None = None,
    models: str | tuple[str, ...] | list[str] = DEFAULT_MODELS,
    ka_max: float = 0.04,
    npoints: int = 8,
    *,
    miller: str | ArrayLike | None = None,
    relaxed: bool = False,
) -> LongWavelength:
    """Compare the k -> 0 behaviour of the discrete model and continuum models.

    Parameters
    ----------
    crystal : GranularCrystal
    direction : array-like (3,) or str
        Cartesian propagation direction (any length > 0) in the packing's own frame,
        e.g. ``(1, 1, 0)`` or ``"1,1,1"``.  For the paper's FCC orientation ("layers",
        x normal to the square layers) the Cartesian ``(1, 1, 1)`` is *not* the
        crystal's [111]: use ``miller``.
    models : str or sequence of str
        Continuum model names (see :data:`granphon.continuum.MODELS`): a sequence, one
        name (``"enhanced"``) or a comma-separated string (``"cosserat,enhanced"``).
    ka_max : float
        Largest sampled ``q a`` (dimensionless); the samples are
        ``q a = ka_max * linspace(0.25, 1, npoints)``.
    npoints : int
        Number of samples (>= 4).
    miller : str or 3 (or 4) ints, keyword only
        Instead of ``direction``: the crystal direction ``[uvw]`` of the conventional
        cell, e.g. ``"1,1,1"`` (:func:`granphon.spacegroup.miller_direction`).

    Returns
    -------
    LongWavelength
        Its ``description`` says which direction was meant.

    Warns
    -----
    LongWaveWarning
        The lattice has more branches leaving ``omega = 0`` than the continuum models
        (gear modes); they are listed in ``unmatched`` and noted under the table.
    """
    n_hat, described, ka_max, npoints, models = _check_arguments(
        crystal, direction, models, ka_max, npoints, miller
    )
    a = float(np.mean(crystal.diameter))
    ka = ka_max * np.linspace(0.25, 1.0, npoints)
    q = ka / a
    k = q[:, None] * n_hat[None, :]
    om_d, inphase6, labels_d, flat, unmatched = _discrete(crystal, q, n_hat, a)
    ref6 = inphase6 / np.maximum(np.linalg.norm(inphase6, axis=0, keepdims=True), 1e-300)
    branches = {"discrete": _limits(q, om_d, labels_d, a, flat=flat)}
    extra = {"discrete_in_phase_weight": np.linalg.norm(inphase6, axis=0) ** 2}
    source = tensors(crystal, relaxed=True) if relaxed else crystal
    for name in models:
        mod = model(name, source)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ContinuumInstabilityWarning)
            sol = mod.solve(k, direction=n_hat)
        vec = sol.eigenvectors[0]
        if vec.shape[0] == 3:
            vec = np.concatenate([vec, np.zeros_like(vec)], axis=0)
        perm = _pair(ref6[:, :6], vec, [range(3), range(3, 6)])
        om = sol.omega[:, perm]
        branches[mod.name] = _limits(q, om, sol.labels[0][perm], a, sol.unstable[:, perm])
    out = LongWavelength(
        n_hat,
        a,
        branches,
        ka,
        extra=extra,
        description=described,
        n_long_wave=3 + len(unmatched),
        unmatched=unmatched,
    )
    if unmatched and models:
        warnings.warn(out.note(), LongWaveWarning, stacklevel=2)
    return out
