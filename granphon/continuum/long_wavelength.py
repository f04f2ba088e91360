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

Branches are followed by sorting within the acoustic and the optical groups (no
crossings at these small ``k``) and each continuum branch is paired with a discrete one
by the overlap of their mass-weighted polarisations ``(sqrt(rho) U, sqrt(J) W)`` at the
smallest ``k`` (for a cell of several beads, the discrete polarisation is projected on
the in-phase motion of the beads; its optical branches are the three with the largest
in-phase rotation).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import GranphonError, check_int, check_positive
from .models import ContinuumInstabilityWarning, model

__all__ = ["BranchLimit", "LongWavelength", "long_wavelength", "parse_direction", "DEFAULT_MODELS"]

DEFAULT_MODELS = ("classical", "cosserat", "enhanced", "second-gradient")


def parse_direction(direction: Any) -> np.ndarray:
    """A propagation direction: array-like (3,) or a string ``"1,0,0"`` / ``"110"``
    (Cartesian components) -> unit vector (3,).  Zero length raises GranphonError."""
    if isinstance(direction, str):
        text = direction.strip().strip("[]()")
        parts = text.replace(",", " ").split()
        if len(parts) == 1 and len(parts[0]) == 3 and parts[0].isdigit():
            parts = list(parts[0])
        try:
            direction = [float(p) for p in parts]
        except ValueError:
            raise GranphonError(
                f"cannot read direction {direction!r}: give three Cartesian components, "
                "e.g. '1,0,0' or '1,1,1'"
            ) from None
    try:
        d = np.asarray(direction, dtype=float)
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
        ``{"discrete": [BranchLimit x 6], model_name: [BranchLimit x 6 or 3], ...}``;
        entry ``b`` of every model is paired with discrete branch ``b`` (acoustic
        0-2 by ascending speed, optical 3-5 by ascending discrete ``omega``).
    ka : ndarray
        The sampled ``q a`` values.
    """

    direction: np.ndarray
    diameter: float
    branches: dict
    ka: np.ndarray
    lattice: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def models(self) -> list[str]:
        """The continuum models compared (in order)."""
        return [m for m in self.branches if m != "discrete"]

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

            tag = f"{b} {d.label}"
            if d.kind == "acoustic":
                rows.append([tag, "c (m/s)"] + [cell(n, "speed") for n in names])
                rows.append([tag, "gamma"] + [cell(n, "beta") for n in names])
            else:
                rows.append([tag, "omega0 (rad/s)"] + [cell(n, "omega0") for n in names])
                rows.append([tag, "320 beta"] + [cell(n, "beta", 320.0) for n in names])
        if fmt == "markdown":
            lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            lines += ["| " + " | ".join(r) + " |" for r in rows]
            return "\n".join(lines)
        widths = [max(len(str(x)) for x in col) for col in zip(head, *rows, strict=True)]
        line = "  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True))
        out = [line, "-" * len(line)]
        out += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
        return "\n".join(out)


def _fit(q, y, deg=2):
    """Least-squares fit of y(q) = sum_i c_i q^(2i), i <= deg, with q scaled to O(1)."""
    x = (q / q.max()) ** 2
    V = np.vander(x, deg + 1, increasing=True)
    c, *_ = np.linalg.lstsq(V, y, rcond=None)
    return c[0], c[1] / q.max() ** 2


def _in_phase(vec: np.ndarray, n: int) -> np.ndarray:
    """Project mass-weighted discrete eigenvectors (6n, nb) on in-phase motion (6, nb)."""
    return vec.reshape(n, 6, -1).sum(axis=0) / np.sqrt(n)


def _limits(q, omega, vec6, labels, rotational: bool, a: float, unstable=None):
    """BranchLimit list for sampled omega (nq, nb) with groups acoustic 0-2, optical 3-."""
    out = []
    nb = omega.shape[1]
    for b in range(nb):
        bad = bool(unstable[:, b].any()) if unstable is not None else False
        if b < 3:
            c, c2 = _fit(q, omega[:, b] / q)
            out.append(
                BranchLimit(
                    "acoustic",
                    str(labels[b]),
                    float(c),
                    0.0,
                    float(c2),
                    float(c2 / (c * a * a)) if c != 0 else float("nan"),
                    bad,
                )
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


def long_wavelength(
    crystal: Any,
    direction: Any,
    models: Any = DEFAULT_MODELS,
    ka_max: float = 0.04,
    npoints: int = 8,
) -> LongWavelength:
    """Compare the k -> 0 behaviour of the discrete model and continuum models.

    Parameters
    ----------
    crystal : GranularCrystal
    direction : array-like (3,) or str
        Cartesian propagation direction (any length > 0), e.g. ``(1, 1, 0)`` or ``"1,1,1"``.
    models : str or sequence of str
        Continuum model names (see :data:`granphon.continuum.MODELS`): a sequence, one
        name (``"enhanced"``) or a comma-separated string (``"cosserat,enhanced"``).
    ka_max : float
        Largest sampled ``q a`` (dimensionless); the samples are
        ``q a = ka_max * linspace(0.25, 1, npoints)``.
    npoints : int
        Number of samples (>= 4).

    Returns
    -------
    LongWavelength
    """
    if not hasattr(crystal, "contacts"):
        raise GranphonError(
            f"long_wavelength needs a GranularCrystal, got {type(crystal).__name__}: build one "
            "with granphon.GranularCrystal(atoms, contact)"
        )
    n_hat = parse_direction(direction)
    ka_max = check_positive("ka_max (largest q a, dimensionless)", ka_max)
    if ka_max > 0.5:
        raise GranphonError(
            f"ka_max (largest q a, dimensionless) must be at most 0.5 for a long-wavelength "
            f"fit, got {ka_max!r}: use e.g. ka_max=0.04"
        )
    npoints = check_int("npoints (number of q samples for the fits)", npoints, 4)
    models = _model_names(models)
    if len(crystal.contacts) == 0:
        raise GranphonError(
            "the crystal has no contacts, so its continuum limit is undefined: build a "
            "GranularCrystal whose beads touch"
        )
    from .models import Cosserat

    spin0 = Cosserat(crystal).omega(np.zeros(3), warn=False)[3:]
    if not np.min(spin0) > 1e-6 * np.max(np.abs(spin0)) or np.max(spin0) <= 0:
        raise GranphonError(
            "the rotational branches are not optical (omega(k=0) of the particle spin is "
            f"{np.min(spin0):.3g} rad/s): free rotations need a sliding stiffness k_s > 0 "
            "for a long-wavelength comparison of optical branches"
        )
    a = float(np.mean(crystal.diameter))
    ka = ka_max * np.linspace(0.25, 1.0, npoints)
    q = ka / a
    k = q[:, None] * n_hat[None, :]
    n = crystal.n_beads
    # --- discrete: acoustic = 3 lowest, optical = 3 with largest in-phase rotation
    dm = crystal.modes(k)
    inphase = np.stack([_in_phase(dm.eigenvectors[i], n) for i in range(len(q))])
    rotw = (np.abs(inphase[:, 3:]) ** 2).sum(axis=1)  # (nq, 6n)
    rotw[:, :3] = -1.0
    opt = np.sort(np.argsort(-rotw, axis=1)[:, :3], axis=1)
    sel = np.concatenate([np.tile(np.arange(3), (len(q), 1)), opt], axis=1)
    om_d = np.take_along_axis(dm.omega, sel, axis=1)
    ref6 = inphase[0][:, sel[0]]
    ref6 = ref6 / np.maximum(np.linalg.norm(ref6, axis=0, keepdims=True), 1e-300)
    labels_d = dm.labels[0][sel[0]]
    branches = {"discrete": _limits(q, om_d, ref6, labels_d, True, a)}
    extra = {"discrete_in_phase_weight": np.linalg.norm(inphase[0][:, sel[0]], axis=0) ** 2}
    for name in models:
        mod = model(name, crystal)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ContinuumInstabilityWarning)
            sol = mod.solve(k, direction=n_hat)
        vec = sol.eigenvectors[0]
        if vec.shape[0] == 3:
            vec = np.concatenate([vec, np.zeros_like(vec)], axis=0)
        perm = _pair(ref6, vec, [range(3), range(3, 6)])
        om = sol.omega[:, perm]
        branches[mod.name] = _limits(
            q, om, vec[:, perm], sol.labels[0][perm], mod.micropolar, a, sol.unstable[:, perm]
        )
    return LongWavelength(n_hat, a, branches, ka, extra=extra)
