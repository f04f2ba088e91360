"""Figures of a monolayer on an elastic substrate (issue 14, docs/substrates.md).

* ``substrates_microsphere_monolayer.png`` -- 1 um silica spheres (triangular monolayer)
  on a silica half-space along Gamma-M near Gamma: the bound surface waves
  (:func:`granphon.surface_waves.surface_waves`, coloured by their substrate share) over
  the response map of the loaded surface
  (:func:`granphon.surface_waves.surface_response`), with the rigid-substrate
  resonances, the bare Rayleigh line and the transverse sound line; (a) the touching
  layer, (b) the same beads with the bead-bead contacts switched off.

Materials: silica ``E = 73 GPa``, ``nu = 0.17``, ``rho = 2200 kg/m^3`` (handbook values
of fused silica) for the spheres and the substrate, the system of the microsphere
experiments (Boechler et al., PRL 111, 036103 (2013); Vega-Flick et al., PRB 96, 024303
(2017)).  Contact forces: the DMT adhesion force
``F = 2 pi w R*`` (Derjaguin, Muller & Toporov, J. Colloid Interface Sci. 53, 314
(1975)) with a work of adhesion ``w = 0.05 J/m^2`` (an assumption at the low end of
the 0.05-0.1 J/m^2 usually quoted for silica in air), ``R* = R`` on the flat and
``R / 2`` between two spheres; stiffnesses from
:class:`~granphon.HertzMindlin` (the wall's with the substrate as partner).
"""

from __future__ import annotations

import os
import warnings
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..contacts import HertzMindlin, LinearContact
from ..errors import MechanismWarning
from ..io.output import check_output_paths
from ..substrate import ElasticHalfSpace

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..bands import BandStructure
    from ..crystal import GranularCrystal

__all__ = [
    "SUBSTRATE_FIGURES",
    "SILICA",
    "MICROSPHERE_DIAMETER",
    "WORK_OF_ADHESION",
    "microsphere_monolayer",
    "rigid_twin",
    "plot_surface_waves",
    "surface_wave_bands",
    "substrate_figures",
]

#: Files written by :func:`substrate_figures`.
SUBSTRATE_FIGURES = ("substrates_microsphere_monolayer.png",)

#: Silica: E (Pa), nu, rho (kg/m^3).
SILICA = ElasticHalfSpace(73e9, 0.17, 2200.0)
#: Sphere diameter (m).
MICROSPHERE_DIAMETER = 1e-6
#: Work of adhesion w (J/m^2) of the DMT force ``F = 2 pi w R*``.
WORK_OF_ADHESION = 0.05


def microsphere_monolayer(touching: bool = True) -> GranularCrystal:
    """The triangular monolayer of 1 um silica spheres on silica (module docstring);
    ``touching=False`` scales the bead-bead stiffness by 1e-9 (contacts of no
    consequence), the bead-substrate law unchanged."""
    from ..crystal import GranularCrystal
    from ..lowdim import monolayer
    from ..walls import Wall

    r = MICROSPHERE_DIAMETER / 2
    E, nu = SILICA.young, SILICA.poisson
    bead_bead = HertzMindlin(E, nu, 2 * np.pi * WORK_OF_ADHESION * r / 2)
    if not touching:
        lin = bead_bead.linearize(MICROSPHERE_DIAMETER)
        bead_bead = LinearContact(1e-9 * lin.k_n, 1e-9 * lin.k_s)
    on_flat = HertzMindlin(
        E, nu, 2 * np.pi * WORK_OF_ADHESION * r, partner_young=E, partner_poisson=nu
    )
    wall = Wall((0.0, 0.0, -r), (0.0, 0.0, 1.0), contact=on_flat, substrate=SILICA)
    atoms = monolayer("triangular", MICROSPHERE_DIAMETER, SILICA.density)
    with warnings.catch_warnings():  # frictional beads: twisting is free without the layer
        warnings.simplefilter("ignore", MechanismWarning)
        return GranularCrystal(atoms, bead_bead, walls=[wall])


def rigid_twin(crystal: GranularCrystal) -> GranularCrystal:
    """The same crystal with its walls rigid (``substrate=None``)."""
    from dataclasses import replace

    from ..crystal import GranularCrystal

    walls = [replace(w, substrate=None) for w in crystal.walls]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MechanismWarning)
        return GranularCrystal(crystal.atoms, crystal.contact, crystal.tolerance, walls=walls)


def _cyclic(omega_max: float) -> tuple[float, str]:
    """Factor from rad/s and the name of a cyclic unit that suits ``omega_max``."""
    f = omega_max / (2 * np.pi)
    for scale, name in ((1e9, "GHz"), (1e6, "MHz"), (1e3, "kHz")):
        if f >= 3 * scale:
            return 1 / (2 * np.pi * scale), name
    return 1 / (2 * np.pi), "Hz"


def plot_surface_waves(
    ax: Axes,
    crystal: GranularCrystal,
    kpts: ArrayLike,
    distance: ArrayLike,
    omega_max: float,
    loss: float = 1e-2,
    n_omega: int = 300,
    legend: bool = True,
    ticks: tuple | None = None,
) -> dict:
    """Bound surface waves over the response map along a path, with the rigid-substrate
    bands (dashed), the bare Rayleigh line ``c_R |k|`` and the sound line ``c_t |k|``.

    Parameters
    ----------
    ax : matplotlib Axes
    crystal : GranularCrystal
        A monolayer with an elastic substrate (:func:`granphon.surface_waves.surface_waves`).
    kpts : array_like (N, 3)
        Wave vectors on the path, rad/m.
    distance : array_like (N,)
        Their distance along the path, rad/m (the horizontal axis, in rad/um).
    omega_max : float
        Top of the frequency axis, rad/s.
    loss, n_omega : float, int
        Loss of :func:`~granphon.surface_waves.surface_response` and number of
        frequencies of the map.
    ticks : tuple, optional
        Special points: their positions on ``distance`` (rad/m) and their labels; the
        axis then shows them.

    Returns
    -------
    dict
        ``waves`` (SurfaceWaves), ``unit`` (str), ``rigid`` (rad/s, (N, 6n)).
    """
    kpts, x = np.asarray(kpts, float), np.asarray(distance, float) * 1e-6
    scale, unit = _cyclic(omega_max)
    sub = next(w.substrate for w in crystal.walls if w.substrate is not None)
    w = np.linspace(omega_max / n_omega, omega_max, n_omega)
    spec = crystal.surface_response(kpts, w, loss=loss).spectral
    mesh = ax.pcolormesh(
        x,
        w * scale,
        np.log10(np.maximum(spec.T, 1e-6)),
        cmap="Greys",
        vmin=-3,
        vmax=2,
        shading="nearest",
        rasterized=True,
    )
    cbar = ax.figure.colorbar(mesh, ax=ax, pad=0.02)
    cbar.set_label(r"$\log_{10}\, \mu |k|\, \mathrm{Im}\, G_{zz}$ (loaded surface)")
    rigid = rigid_twin(crystal).omega(kpts)
    for b in range(rigid.shape[1]):
        ax.plot(
            x,
            rigid[:, b] * scale,
            "--",
            color="#0072B2",
            lw=0.9,
            label="rigid substrate" if b == 0 else None,
        )
    kk = np.linalg.norm(kpts, axis=1)
    ax.plot(x, sub.c_R * kk * scale, "-", color="#D55E00", lw=1.1, label=r"bare Rayleigh $c_R |k|$")
    ax.plot(x, sub.c_t * kk * scale, ":", color="k", lw=1.0, label=r"sound line $c_t |k|$")
    waves = crystal.surface_waves(kpts)
    xs = np.broadcast_to(x[:, None], waves.omega.shape)
    pts = ax.scatter(
        xs,
        waves.omega * scale,
        c=waves.substrate,
        cmap="viridis",
        vmin=0,
        vmax=1,
        s=3,
        lw=0,
        zorder=3,
    )
    ax.scatter([], [], color="#21918c", s=12, label="bound surface waves")
    cb2 = ax.figure.colorbar(pts, ax=ax, pad=0.01)
    cb2.set_label("energy share in the substrate")
    ax.set_xlim(x.min(), x.max())
    ax.set_ylim(0, omega_max * scale)
    if ticks is None:
        ax.set_xlabel(r"wavenumber along $\Gamma$-M, $|k|$ (rad/$\mu$m)")
    else:
        from ..plotting.bands import _merged_ticks

        pos, labels = _merged_ticks(*ticks)
        ax.set_xticks(np.asarray(pos) * 1e-6, labels)
        for p in pos:
            ax.axvline(p * 1e-6, color="0.6", lw=0.5)
        ax.set_xlabel(r"wave vector (path length in rad/$\mu$m)")
    ax.set_ylabel(f"frequency $f$ ({unit})")
    if legend:
        ax.legend(loc="upper left", fontsize="x-small", framealpha=0.9)
    return {"waves": waves, "unit": unit, "rigid": rigid}


def surface_wave_bands(crystal: GranularCrystal, bs: BandStructure, name: str = "monolayer"):
    """A figure of the bound surface waves along the path of a
    :class:`~granphon.bands.BandStructure` ``bs`` of ``crystal`` (its rigid-substrate
    bands), over the response map up to 1.3 times their top (``granphon bands ...
    --substrate elastic``)."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    top = 1.3 * float(np.nanmax(bs.omega))
    plot_surface_waves(ax, crystal, bs.kpts, bs.distance, top, ticks=(bs.ticks, bs.tick_labels))
    sub = next(w.substrate for w in crystal.walls if w.substrate is not None)
    ax.set_title(
        f"{name} on an elastic half-space: E = {sub.young:.3g} Pa, nu = {sub.poisson:.3g}, "
        f"rho = {sub.density:.4g} kg/m^3",
        fontsize="small",
    )
    return fig


def substrate_figures(outdir: str | os.PathLike, force: bool = False) -> list[str]:
    """Write :data:`SUBSTRATE_FIGURES` into ``outdir`` (module docstring)."""
    import matplotlib.pyplot as plt

    from ..plotting import save_figure

    (path,) = check_output_paths([os.path.join(outdir, SUBSTRATE_FIGURES[0])], force)
    touching, apart = microsphere_monolayer(True), microsphere_monolayer(False)
    cell = touching.reciprocal_cell
    m_point = cell[0] / 2  # M of the triangular layer
    s = np.linspace(0, 0.3, 151)[:, None]
    kpts = s * m_point
    distance = np.linalg.norm(kpts, axis=1)
    top = 1.6 * float(rigid_twin(touching).omega(np.zeros((1, 3))).max())
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2), constrained_layout=True)
    for ax, c, title in (
        (axes[0], touching, "(a) touching spheres (bead-bead Hertz-Mindlin)"),
        (axes[1], apart, "(b) bead-bead contacts off"),
    ):
        plot_surface_waves(ax, c, kpts, distance, top, legend=ax is axes[0])
        ax.set_title(title, fontsize="medium")
    fig.suptitle(
        r"1 $\mu$m silica spheres on silica, DMT adhesion $w$ = 0.05 J/m$^2$: "
        r"$\Gamma$ to 0.3 $\Gamma$M",
        fontsize="medium",
    )
    return [save_figure(fig, path)]
