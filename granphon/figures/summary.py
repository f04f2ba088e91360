"""``summary.md``: the paper's printed cut-offs and long-wavelength coefficients
against granphon's general solvers.

Each row evaluates a printed formula in both of the paper's forms (with the bead
mass ``m_b`` and with ``pi rho_b a^3``) and compares it with the 6-DOF solver:
cut-offs are eigenvalues at X (eqs. ``eqcutoffL``, ``eqcutoffR``,
``eqcutoffRTTR1/2``, ``eqcutoffkzerocoh``), coefficients come from
:func:`granphon.continuum.long_wavelength` (eqs. ``eqdispdiscL``, ``eqdispdiscTR``,
``eqdispdiscRT(COH)``, ``eqdispdiscR(COH)``, ``eqLWenh*``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import GranphonError
from ..paper import DENSITY, DIAMETER, paper_crystal
from ..units import frequency_factor

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = ["summary_table", "SUMMARY"]

#: File name of the table written by :func:`granphon.figures.make_all`.
SUMMARY = "summary.md"

A = DIAMETER
#: The contact cases of the table: (name, r) with G_B = r K_N a^2, G_T = r K_S a^2.
CASES = (("frictional", 0.0), ("rolling (a)", 0.1), ("rolling (b)", 1.0))

_HEAD = (
    "| case | quantity | paper eq. | paper (m_b form) | paper (pi rho_b a^3 form) | "
    "granphon | status |\n|---|---|---|---|---|---|---|\n"
)

_INTRO = (
    "# The paper's cut-offs and long-wavelength coefficients, recomputed\n\n"
    "FCC along x, paper's glass beads (a = 2 mm, rho_b = 2000 kg/m^3, k_n = 2.051e5 N/m, "
    "k_s = 1.689e5 N/m); rolling (a): G_B = K_N a^2/10, G_T = K_S a^2/10; rolling (b): "
    "G_B = K_N a^2, G_T = K_S a^2. 'paper' columns evaluate the printed formulas; "
    "'granphon' is the general 6-DOF solver (cut-offs: eigenvalues at X; coefficients: "
    "polynomial fit of omega(k) at small k, `granphon.continuum.long_wavelength`). "
    "Status compares each printed form with granphon (relative 1e-3 for frequencies, "
    "1e-5 for coefficients); see docs/paper-notes.md for the corrected forms.\n\n"
    "Frequencies are cyclic, f = omega / 2 pi, in kHz.\n\n"
    "Regenerate: `granphon figures --out docs/figures --force`.\n\n"
)


def _status(paper: float, ours: float, rtol: float = 1e-3) -> str:
    if paper == 0:  # a printed zero: compare absolutely
        return "reproduced" if abs(ours) < 1e-8 else "typo"
    return "reproduced" if abs(paper - ours) <= rtol * abs(ours) else "typo"


def _row(
    case: str,
    quantity: str,
    label: str,
    printed: tuple[float, float | None],
    ours: float,
    fmt: str,
    scale: float = 1.0,
    rtol: float = 1e-3,
) -> tuple[str, ...]:
    """One table row: the printed value in the ``m_b`` form and (if not ``None``) the
    ``pi rho_b a^3`` form, granphon's value, and the status of each printed form."""
    p_m, p_rho = printed
    status = _status(p_m, ours, rtol)
    if p_rho is not None:
        status += " / " + _status(p_rho, ours, rtol)
    rho_text = "" if p_rho is None else format(p_rho * scale, fmt)
    return (
        case,
        quantity,
        label,
        format(p_m * scale, fmt),
        rho_text,
        format(ours * scale, fmt),
        status,
    )


def _stiffness(crystal: GranularCrystal) -> tuple[float, ...]:
    c = crystal.contact
    if c is None:  # pragma: no cover - the summary is of the paper's crystals
        raise GranphonError("the paper's closed forms need one contact law, not a table")
    return c.k_n, c.k_s, c.g_b, c.g_t, crystal.mass[0], np.pi * DENSITY * A**3


def _cutoff_rows(case: str, crystal: GranularCrystal) -> list[tuple[str, ...]]:
    """The cut-off frequencies at X and the optical frequencies at Gamma (kHz)."""
    k_n, k_s, g_b, g_t, m, prho = _stiffness(crystal)
    modes = crystal.modes(np.array([np.pi * np.sqrt(2) / A, 0.0, 0.0]), direction=[1, 0, 0])
    w, lab = modes.omega, modes.labels
    # at X the TR/RT pair is a pure u_y (translation) and a pure w_z (rotation)
    pair = w[(lab == "TR") | (lab == "RT")]
    at_x = {"L": w[lab == "L"].max(), "R": w[lab == "R"].max(), "TR": pair.min()}
    at_x["RT"] = pair.max()
    printed = {
        "L": (np.sqrt(8 * (k_n + k_s) / m), np.sqrt(42 * (k_s + k_n) / prho), "eqcutoffL"),
        "R": (
            np.sqrt(20 * (k_s + 4 * (g_t + g_b) / A**2) / m),
            np.sqrt(120 * (k_s + 4 * (g_t + g_b) / A**2) / prho),
            "eqcutoffR",
        ),
    }
    rot = (
        np.sqrt(10 * (k_s * A**2 + 12 * g_b + 4 * g_t) / (A**2 * m)),
        np.sqrt(60 * (k_s + (12 * g_b + 4 * g_t) / A**2) / prho),
    )
    tra = (2 * np.sqrt((k_n + 3 * k_s) / m), 2 * np.sqrt(6 * (k_n + 3 * k_s) / prho))
    hi, lo = (rot, tra) if rot[0] > tra[0] else (tra, rot)
    printed["RT"] = (*hi, "eqcutoffRTTR1/2")
    printed["TR"] = (*lo, "eqcutoffRTTR1/2")
    khz = frequency_factor("kHz")
    rows = [
        _row(
            case,
            f"f_{n}^c = omega_{n}^c / 2 pi (kHz)",
            printed[n][2],
            printed[n][:2],
            at_x[n],
            ".3f",
            khz,
        )
        for n in ("L", "TR", "RT", "R")
    ]
    w0 = crystal.omega(np.zeros(3))[3:].mean()
    p0 = (np.sqrt(40 * k_s / m), np.sqrt(240 * k_s / prho))
    rows.append(
        _row(case, "f_RT,R(0) = omega_RT,R(0) / 2 pi (kHz)", "eqcutoffkzerocoh", p0, w0, ".3f", khz)
    )
    return rows


def _long_wave_rows(case: str, crystal: GranularCrystal) -> list[tuple[str, ...]]:
    """Acoustic speeds and the optical curvatures ``320 beta`` (discrete, enhanced,
    Cosserat), ``omega ~ omega_0 (1 + beta (k_x a)^2)``."""
    from ..continuum import long_wavelength

    k_n, k_s, g_b, g_t, m, _ = _stiffness(crystal)
    lw = long_wavelength(crystal, (1, 0, 0), models=("cosserat", "enhanced"))
    disc, enh, cos = (
        {b.label: b for b in lw.branches[n]} for n in ("discrete", "enhanced", "cosserat")
    )
    rows = []
    speeds = (
        ("L", np.sqrt((k_n + k_s) / m) * A, 6, "eqdispdiscL"),
        ("TR", np.sqrt((k_n + k_s) / (2 * m)) * A, 3, "eqdispdiscTR"),
    )
    for name, p_m, factor, label in speeds:
        p_rho = np.sqrt(factor * (k_n + k_s) / (np.pi * DENSITY * A))
        rows.append(_row(case, f"c_{name} (m/s)", label, (p_m, p_rho), disc[name].speed, ".2f"))
    ksa2 = k_s * A**2
    # printed beta: -11/320 + (3 G_B + G_T)/(16 K_S a^2), -10/320 + (G_B + G_T)/(8 K_S a^2)
    beta_p = {
        "RT": -11 / 320 + (3 * g_b + g_t) / (16 * ksa2),
        "R": -10 / 320 + (g_b + g_t) / (8 * ksa2),
    }
    cos_p = {"RT": 1 / 80 + (3 * g_b + g_t) / (16 * ksa2), "R": (g_b + g_t) / (8 * ksa2)}
    label = {"RT": "eqdispdiscRT(COH)", "R": "eqdispdiscR(COH)"}
    for name in ("RT", "R"):
        p = (beta_p[name], None)
        rows += [
            _row(case, f"320 beta_{name}", label[name], p, disc[name].beta, ".4f", 320, 1e-5),
            _row(
                case,
                f"320 beta_{name}, enhanced",
                "eqLWenh" + name,
                p,
                enh[name].beta,
                ".4f",
                320,
                1e-5,
            ),
            _row(
                case,
                f"320 beta_{name}, Cosserat",
                "Cosserat " + name,
                (cos_p[name], None),
                cos[name].beta,
                ".4f",
                320,
                1e-5,
            ),
        ]
    return rows


def summary_table() -> str:
    """Markdown table: the paper's printed cut-offs and long-wavelength coefficients
    (evaluated as printed, both the ``m_b`` and the ``pi rho_b a^3`` forms) against
    granphon's general solvers.  Frequencies in kHz (cyclic), coefficients as the
    paper's ``320 beta`` with ``omega ~ omega_0 (1 + beta (k_x a)^2)``."""
    rows = []
    for case, rel in CASES:
        crystal = paper_crystal(rel=rel)
        rows += _cutoff_rows(case, crystal) + _long_wave_rows(case, crystal)
    body = "\n".join("| " + " | ".join(r) + " |" for r in rows)
    return _INTRO + _HEAD + body + "\n"
