"""Every figure of the paper, regenerated: ``granphon figures --out DIR``.

* ``paper_fig2_discrete_frictional.png`` -- figdiscretedispersion: discrete FCC bands
  along Gamma-X (frictional) with the long-wavelength approximations;
* ``paper_fig3_discrete_rolling.png`` -- figdiscretedispersionCOH (a, b): rolling and
  twisting resistant cases, with approximations and the frictional bands;
* ``paper_fig4_simulation_*.png``, ``paper_fig5_simulation_rolling_T.png`` --
  figSimNonCoh (a-c) and figSimCoh: 2D-FFT maps of simulated waves with the branches;
* ``continuum_cosserat_fcc_x.png`` -- figCossdispersion and figcosseratdispersionCOH;
* ``continuum_enhanced_fcc_x.png`` -- the enhanced micropolar comparison (Sec. VII);
* ``continuum_models_fcc_path.png``, ``continuum_curvature_directions.png`` -- beyond
  the paper;
* ``summary.md`` -- cut-off frequencies and long-wavelength coefficients: the paper's
  printed value, granphon's value, status.

Frequencies are normalised by the longitudinal cut-off ``omega_L^c = sqrt(8 (K_N +
K_S) / m)`` as in the paper.  The paper's glass beads: a = 2 mm, rho_b = 2000 kg/m^3,
E = 69 GPa, nu = 0.3, F_N^0 = 2 mN.
"""

from __future__ import annotations

import os

import numpy as np

from .errors import GranphonError

__all__ = ["make_all", "discrete_figures", "simulation_figures", "summary_table"]

A, RHO_B = 2e-3, 2000.0
#: The paper's rolling/twisting cases: G_B = r K_N a^2, G_T = r K_S a^2.
ROLLING = (("a", 0.1), ("b", 1.0))


def _crystal(rel: float = 0.0):
    from . import GranularCrystal, LinearContact, fcc, paper_glass

    law = paper_glass().linearize(A)
    return GranularCrystal(
        fcc(A, RHO_B), LinearContact(law.k_n, law.k_s, rel * law.k_n * A**2, rel * law.k_s * A**2)
    )


def _discrete_panel(ax, crystal, omega_ref, approx_style, frictional=None):
    from .analytic import DiscreteFCC
    from .plotting import plot_bands

    bs = crystal.band_structure("GX", 300)
    plot_bands(bs, ax, unit="normalized", omega_ref=omega_ref, color_by=None, linewidth=1.5)
    ax.plot([], [], "k-", label="discrete model")
    kx = np.abs(bs.kpts[:, 0])
    cf = DiscreteFCC.from_crystal(crystal)
    approx = cf.long_wave_dispersion(kx)
    keep = kx * A < 2.2
    for i, (lab, w) in enumerate(approx.items()):
        ax.plot(
            bs.distance[keep],
            w[keep] / omega_ref,
            **approx_style,
            label="long-wavelength approximation" if i == 0 else None,
        )
        ax.annotate(
            lab,
            (bs.distance[keep][-1], w[keep][-1] / omega_ref),
            fontsize=8,
            color=approx_style["color"],
            xytext=(3, 0),
            textcoords="offset points",
        )
    if frictional is not None:
        fb = frictional.band_structure("GX", 300)
        for b in range(fb.n_bands):
            ax.plot(
                fb.distance,
                fb.omega[:, b] / omega_ref,
                "--",
                color="#0072B2",
                lw=1.0,
                zorder=1,
                label="frictional (discrete)" if b == 0 else None,
            )
    ax.set_xticks([0, bs.distance[-1]], [r"$\Gamma$", "X"])
    ax.set_xlabel(r"wave vector $k_x$, $\Gamma$ ($k_x = 0$) to X ($k_x = \pi\sqrt{2}/a$)")
    ax.set_ylim(0, None)
    return bs


def discrete_figures(outdir: str) -> list[str]:
    """The paper's Figs. figdiscretedispersion and figdiscretedispersionCOH (a, b)."""
    import matplotlib.pyplot as plt

    from .analytic import DiscreteFCC

    friction = _crystal(0.0)
    ref = DiscreteFCC.from_crystal(friction).cutoffs()["L"]
    paths = []
    fig, ax = plt.subplots(figsize=(6.2, 4.6))
    _discrete_panel(ax, friction, ref, {"color": "#CC0000", "ls": "--", "lw": 1.2})
    ax.set_title(
        r"FCC along x, frictional, $\nu = 0.3$ ($\Delta_K \simeq 0.82$)", fontsize="medium"
    )
    ax.legend(loc="lower right", fontsize="small")
    paths.append(_save(fig, outdir, "paper_fig2_discrete_frictional.png"))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for ax, (tag, rel) in zip(axes, ROLLING, strict=True):
        _discrete_panel(
            ax, _crystal(rel), ref, {"color": "#CC0000", "ls": ":", "lw": 1.6}, frictional=friction
        )
        frac = "/10" if rel == 0.1 else ""
        ax.set_title(f"({tag}) $G_B = K_N a^2{frac}$, $G_T = K_S a^2{frac}$", fontsize="medium")
    axes[0].legend(loc="lower right", fontsize="small")
    fig.tight_layout()
    paths.append(_save(fig, outdir, "paper_fig3_discrete_rolling.png"))
    return paths


def simulation_figures(outdir: str, n_layers: int = 200, n_samples: int = 2048) -> list[str]:
    """The paper's simulation maps figSimNonCoh (a-c) and figSimCoh, at the paper's size
    (200 layers of 4x4 beads, 2048 samples every 1e-6 s)."""
    import matplotlib.pyplot as plt

    from .plotting.maps import plot_simulation
    from .simulate import wave_propagation

    jobs = (
        ("paper_fig4a_simulation_L.png", 0.0, "L"),
        ("paper_fig4b_simulation_T.png", 0.0, "T"),
        ("paper_fig4c_simulation_R.png", 0.0, "R"),
        ("paper_fig5_simulation_rolling_T.png", 0.1, "T"),
    )
    paths = []
    for name, rel, excitation in jobs:
        result = wave_propagation(
            _crystal(rel), excitation, n_layers=n_layers, n_samples=n_samples, sample_dt=1e-6
        )
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        case = "frictional" if rel == 0 else r"$G_B = K_N a^2/10$, $G_T = K_S a^2/10$"
        plot_simulation(
            result,
            ax=ax,
            title=f"FCC along x, {excitation} kick, {result.supercell.n_beads} beads, {case}",
        )
        paths.append(_save(fig, outdir, name))
    return paths


def _status(paper, ours, rtol=1e-3):
    return "reproduced" if abs(paper - ours) <= rtol * abs(ours) else "typo"


def summary_table() -> str:
    """Markdown table: the paper's printed cut-offs and long-wavelength coefficients
    (evaluated as printed, both the ``m_b`` and the ``pi rho_b a^3`` forms) against
    granphon's general solvers.  Frequencies in kHz (cyclic), coefficients as the
    paper's ``320 beta`` with ``omega ~ omega_0 (1 + beta (k_x a)^2)``."""
    from .continuum import long_wavelength

    rows = []
    kHz = 1 / (2e3 * np.pi)
    for case, rel in (("frictional", 0.0), ("rolling (a)", 0.1), ("rolling (b)", 1.0)):
        cr = _crystal(rel)
        k_n, k_s = cr.contact.k_n, cr.contact.k_s
        g_b, g_t = cr.contact.g_b, cr.contact.g_t
        m = cr.mass[0]
        prho = np.pi * RHO_B * A**3
        X = np.array([np.pi * np.sqrt(2) / A, 0.0, 0.0])
        modes = cr.modes(X, direction=[1, 0, 0])
        w, lab = modes.omega, modes.labels
        at_x = {"L": w[lab == "L"].max(), "R": w[lab == "R"].max()}
        # at X the TR/RT pair is a pure u_y (translation) and a pure w_z (rotation)
        pair = w[(lab == "TR") | (lab == "RT")]
        at_x["TR"], at_x["RT"] = pair.min(), pair.max()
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
        for name in ("L", "TR", "RT", "R"):
            p_m, p_rho, label = printed[name]
            ours = at_x[name]
            status = _status(p_m, ours) + (" / " + _status(p_rho, ours))
            rows.append(
                (
                    case,
                    f"omega_{name}^c (kHz)",
                    label,
                    f"{p_m * kHz:.3f}",
                    f"{p_rho * kHz:.3f}",
                    f"{ours * kHz:.3f}",
                    status,
                )
            )
        w0 = cr.omega(np.zeros(3))[3:]
        p0 = np.sqrt(40 * k_s / m), np.sqrt(240 * k_s / prho)
        rows.append(
            (
                case,
                "omega_RT,R(0) (kHz)",
                "eqcutoffkzerocoh",
                f"{p0[0] * kHz:.3f}",
                f"{p0[1] * kHz:.3f}",
                f"{w0.mean() * kHz:.3f}",
                _status(p0[0], w0.mean()) + " / " + _status(p0[1], w0.mean()),
            )
        )
        lw = long_wavelength(cr, (1, 0, 0), models=("cosserat", "enhanced"))
        disc = {b.label: b for b in lw.branches["discrete"]}
        enh = {b.label: b for b in lw.branches["enhanced"]}
        cos = {b.label: b for b in lw.branches["cosserat"]}
        c_L = np.sqrt((k_n + k_s) / m) * A
        c_TR = np.sqrt((k_n + k_s) / (2 * m)) * A
        speeds = (
            ("L", c_L, np.sqrt(6 * (k_n + k_s) / (np.pi * RHO_B * A)), "eqdispdiscL"),
            ("TR", c_TR, np.sqrt(3 * (k_n + k_s) / (np.pi * RHO_B * A)), "eqdispdiscTR"),
        )
        for name, p_m, p_rho, label in speeds:
            ours = disc[name].speed
            rows.append(
                (
                    case,
                    f"c_{name} (m/s)",
                    label,
                    f"{p_m:.2f}",
                    f"{p_rho:.2f}",
                    f"{ours:.2f}",
                    _status(p_m, ours) + " / " + _status(p_rho, ours),
                )
            )
        # printed beta: -11/320 + (3 G_B + G_T)/(16 K_S a^2), -10/320 + (G_B + G_T)/(8 K_S a^2)
        beta_p = {
            "RT": -11 / 320 + (3 * g_b + g_t) / (16 * k_s * A**2),
            "R": -10 / 320 + (g_b + g_t) / (8 * k_s * A**2),
        }
        label = {"RT": "eqdispdiscRT(COH)", "R": "eqdispdiscR(COH)"}
        for name in ("RT", "R"):
            ours = disc[name].beta
            rows.append(
                (
                    case,
                    f"320 beta_{name}",
                    label[name],
                    f"{320 * beta_p[name]:.4f}",
                    "",
                    f"{320 * ours:.4f}",
                    _status(beta_p[name], ours, 1e-5),
                )
            )
            rows.append(
                (
                    case,
                    f"320 beta_{name}, enhanced",
                    "eqLWenh" + name,
                    f"{320 * beta_p[name]:.4f}",
                    "",
                    f"{320 * enh[name].beta:.4f}",
                    _status(beta_p[name], enh[name].beta, 1e-5),
                )
            )
            cos_p = (
                {
                    "RT": 1 / 80 + (3 * g_b + g_t) / (16 * k_s * A**2),
                    "R": (g_b + g_t) / (8 * k_s * A**2),
                }
            )[name]
            rows.append(
                (
                    case,
                    f"320 beta_{name}, Cosserat",
                    "Cosserat " + name,
                    f"{320 * cos_p:.4f}",
                    "",
                    f"{320 * cos[name].beta:.4f}",
                    _status(cos_p, cos[name].beta, 1e-5)
                    if cos_p
                    else ("reproduced" if abs(cos[name].beta) < 1e-8 else "typo"),
                )
            )
    head = (
        "| case | quantity | paper eq. | paper (m_b form) | paper (pi rho_b a^3 form) | "
        "granphon | status |\n|---|---|---|---|---|---|---|\n"
    )
    body = "\n".join("| " + " | ".join(r) + " |" for r in rows)
    return (
        "# The paper's cut-offs and long-wavelength coefficients, recomputed\n\n"
        "FCC along x, paper's glass beads (a = 2 mm, rho_b = 2000 kg/m^3, k_n = 2.051e5 N/m, "
        "k_s = 1.689e5 N/m); rolling (a): G_B = K_N a^2/10, G_T = K_S a^2/10; rolling (b): "
        "G_B = K_N a^2, G_T = K_S a^2. 'paper' columns evaluate the printed formulas; "
        "'granphon' is the general 6-DOF solver (cut-offs: eigenvalues at X; coefficients: "
        "polynomial fit of omega(k) at small k, `granphon.continuum.long_wavelength`). "
        "Status compares each printed form with granphon (relative 1e-3 for frequencies, "
        "1e-5 for coefficients); see docs/paper-notes.md for the corrected forms.\n\n"
        "Regenerate: `granphon figures --out docs/figures --force`.\n\n" + head + body + "\n"
    )


def _save(fig, outdir, name):
    import matplotlib.pyplot as plt

    path = os.path.join(outdir, name)
    fig.savefig(path, dpi=200, bbox_inches="tight")
    plt.close(fig)
    return path


def make_all(
    outdir: str, force: bool = False, simulation: bool = True, progress: bool = True
) -> list[str]:
    """Write every figure and ``summary.md`` into ``outdir`` (which must exist).

    Existing files are not overwritten unless ``force``.  Returns the written paths.
    """
    import matplotlib

    matplotlib.use("Agg")
    from tqdm.auto import tqdm

    from .continuum.figures import make_figures

    if not os.path.isdir(outdir):
        raise GranphonError(f"output directory {outdir!r} does not exist: create it first")
    summary = os.path.join(outdir, "summary.md")
    if os.path.exists(summary) and not force:
        raise GranphonError(
            f"{summary!r} exists: pass --force (force=True) to overwrite the "
            "figures in this directory"
        )
    steps = [
        ("discrete", lambda: discrete_figures(outdir)),
        ("continuum", lambda: make_figures(outdir, progress=False)),
    ]
    if simulation:
        steps.append(("simulation", lambda: simulation_figures(outdir)))
    paths = []
    for _, step in tqdm(steps, desc="paper figures", disable=not progress):
        paths += step()
    with open(summary, "w") as fh:
        fh.write(summary_table())
    return paths + [summary]
