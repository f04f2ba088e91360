"""Figures of bounded packings (issue 10, docs/boundaries.md).

* ``boundaries_monolayer_bands.png`` -- a triangular monolayer of the paper's beads
  along Gamma-M-K-Gamma, free and on a rigid substrate, each point coloured by its
  dominant kind of motion (:func:`granphon.localisation.dof_weights`);
* ``boundaries_substrate_resonances.png`` -- the contact resonances of the monolayer on
  the substrate at Gamma against a factor on the bead-bead stiffness (1e-3 ... 1, the
  bead-substrate law fixed), with the isolated bead's closed forms and the coupled
  closed forms of :func:`substrate_resonances`;
* ``boundaries_fcc001_slab.png`` -- a 20-layer FCC (001) slab along the surface path,
  coloured by the surface weight of its two outer planes, over the bulk bands projected
  on the surface Brillouin zone (:func:`projected_bulk`).

The beads and contacts are the paper's (a = 2 mm glass, Hertz-Mindlin at 2 mN); the
substrate is a flat of the same glass under the same static force
(:meth:`granphon.contacts.HertzMindlin.wall_stiffness`).
"""

from __future__ import annotations

import os
import warnings
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..contacts import LinearContact
from ..errors import MechanismWarning
from ..io.output import check_output_paths
from ..paper import DENSITY, DIAMETER, paper_glass

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..bands import BandStructure
    from ..crystal import GranularCrystal

__all__ = [
    "BOUNDARY_FIGURES",
    "KIND_COLORS",
    "boundary_figures",
    "monolayer_crystal",
    "substrate_resonances",
    "projected_bulk",
    "plot_dominant_kind",
]

#: Files written by :func:`boundary_figures`.
BOUNDARY_FIGURES = (
    "boundaries_monolayer_bands.png",
    "boundaries_substrate_resonances.png",
    "boundaries_fcc001_slab.png",
)

#: Colours of the kinds of motion of :data:`granphon.localisation.DOF_KINDS` (Okabe-Ito).
KIND_COLORS = {
    "vertical": "#0072B2",
    "in-plane": "#E69F00",
    "rolling": "#009E73",
    "twisting": "#CC79A7",
}


def _mass() -> float:
    return DENSITY * np.pi * DIAMETER**3 / 6


def _substrate(bead_law=None):
    from ..walls import Wall

    return Wall((0.0, 0.0, -DIAMETER / 2), (0.0, 0.0, 1.0), contact=bead_law)


def monolayer_crystal(substrate: bool = False, factor: float = 1.0) -> GranularCrystal:
    """The paper's beads as a triangular monolayer, optionally on a rigid flat of the same
    glass; ``factor`` scales the bead-bead ``k_n, k_s`` (N/m) at a fixed bead-substrate
    law."""
    from ..crystal import GranularCrystal
    from ..lowdim import monolayer

    glass = paper_glass()
    law = glass.linearize(DIAMETER)
    law = LinearContact(factor * law.k_n, factor * law.k_s)
    walls = []
    if substrate:
        k_n, k_s, _, _ = (float(v[0]) for v in glass.wall_stiffness(np.array([DIAMETER / 2])))
        walls = [_substrate(LinearContact(k_n, k_s))]
    with warnings.catch_warnings():  # the free frictional layer has no bending stiffness
        warnings.simplefilter("ignore", MechanismWarning)
        return GranularCrystal(monolayer("triangular", DIAMETER, DENSITY), law, walls=walls)


def substrate_resonances(
    k_n_wall: float, k_s_wall: float, k_s: float, mass: float, radius: float
) -> dict[str, np.ndarray]:
    """Closed-form Gamma frequencies (rad/s) of a triangular monolayer on a rigid flat.

    A uniform motion deforms no bead-bead contact except through rotation: a uniform
    rotation ``w`` slides contact ``e`` by ``2 r n_e x w`` (both beads turn the same
    way), energy ``1/2 sum_e 4 r^2 k_s |n_e x w|^2`` over the cell's three undirected
    contacts: ``6 r^2 k_s`` about an in-plane axis (``sum sin^2 = 3/2``), ``12 r^2 k_s``
    about the normal.  With the flat (``k_n^w, k_s^w``, contact at ``-r z``):

    * vertical: ``sqrt(k_n^w / m)``, independent of ``k_s``;
    * twisting: ``sqrt(12 r^2 k_s / I) = sqrt(30 k_s / m)`` (``I = m a^2 / 10``);
    * horizontal-rotational (twice): the eigenvalues of ``M^-1 K`` with
      ``K = [[k_s^w, -k_s^w r], [-k_s^w r, k_s^w r^2 + 6 r^2 k_s]]``, ``M = diag(m, I)``;
      at ``k_s = 0`` they are 0 and ``sqrt(k_s^w (1/m + r^2/I)) = sqrt(3.5 k_s^w / m)``.

    Parameters
    ----------
    k_n_wall, k_s_wall : float
        Bead-substrate stiffnesses (N/m).
    k_s : array_like
        Bead-bead sliding stiffness(es) (N/m).
    mass : float
        Bead mass (kg).
    radius : float
        Bead radius (m).

    Returns
    -------
    dict of ndarray, shape of ``k_s``
        ``vertical``, ``twisting``, ``horizontal low``, ``horizontal high``.
    """
    k_s = np.asarray(k_s, float)
    inertia = mass * (2 * radius) ** 2 / 10
    a = k_s_wall / mass
    d = (k_s_wall * radius**2 + 6 * radius**2 * k_s) / inertia
    b = (k_s_wall * radius) ** 2 / (mass * inertia)  # product of the off-diagonal terms
    tr, det = a + d, a * d - b
    root = np.sqrt(np.maximum(tr**2 / 4 - det, 0.0))
    return {
        "vertical": np.full(k_s.shape, np.sqrt(k_n_wall / mass)),
        "twisting": np.sqrt(12 * radius**2 * k_s / inertia),
        "horizontal low": np.sqrt(np.maximum(tr / 2 - root, 0.0)),
        "horizontal high": np.sqrt(tr / 2 + root),
    }


def projected_bulk(bulk: GranularCrystal, kpts: ArrayLike, n_perp: int = 61) -> np.ndarray:
    """Range of each bulk branch over ``k_perp``: ``omega(k_par + s b_3)``, ``s`` in
    [-1/2, 1/2], with ``b_3`` the bulk's reciprocal vector along the slab normal.

    Parameters
    ----------
    bulk : GranularCrystal
        :func:`granphon.lowdim.slab_bulk` of the slab's crystal (same in-plane cell).
    kpts : array_like (n_k, 3)
        In-plane wave vectors (rad/m).

    Returns
    -------
    ndarray (2, n_k, n_branches)
        Minimum and maximum (rad/s) of each sorted bulk branch.
    """
    kpts = np.asarray(kpts, float)
    s = np.linspace(-0.5, 0.5, n_perp)
    k = kpts[:, None, :] + s[None, :, None] * bulk.reciprocal_cell[2]
    omega = bulk.omega(k.reshape(-1, 3)).reshape(len(kpts), n_perp, -1)
    return np.stack([omega.min(axis=1), omega.max(axis=1)])


def plot_dominant_kind(
    ax: Axes, bs: BandStructure, crystal: GranularCrystal, linewidth: float = 1.8
) -> Axes:
    """Draw ``bs`` (kHz) with each segment coloured by the dominant kind of motion of its
    mode (:data:`KIND_COLORS`), computed from the band structure's own eigenvectors."""
    from matplotlib.collections import LineCollection

    from ..localisation import DOF_KINDS, dof_weights
    from ..plotting.bands import plot_bands

    plot_bands(bs, ax, unit="kHz", color_by=None, linewidth=0.0, legend=False)
    weights = dof_weights(crystal, bs)
    dominant = np.argmax(np.stack([weights[kind] for kind in DOF_KINDS]), axis=0)
    y = bs.omega / (2e3 * np.pi)
    x = bs.distance
    joined = np.diff(x) > 0
    colors = np.array([KIND_COLORS[kind] for kind in DOF_KINDS])
    for b in range(y.shape[1]):
        seg = np.stack([np.stack([x[:-1], y[:-1, b]], 1), np.stack([x[1:], y[1:, b]], 1)], 1)
        lc = LineCollection(seg[joined], colors=colors[dominant[:-1, b][joined]], lw=linewidth)
        ax.add_collection(lc)
    for kind in DOF_KINDS:
        ax.plot([], [], color=KIND_COLORS[kind], lw=2.5, label=f"mostly {kind}")
    return ax


def _monolayer_figure(path: str) -> str:
    import matplotlib.pyplot as plt

    from ..plotting.output import save_figure

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4), sharey=True)
    for ax, substrate, title in zip(
        axes, (False, True), ("(a) free", "(b) on a rigid glass substrate"), strict=True
    ):
        crystal = monolayer_crystal(substrate)
        plot_dominant_kind(ax, crystal.band_structure("GMKG", 240), crystal)
        ax.set_title(title, fontsize="medium")
    fig.suptitle(
        "triangular monolayer of 2 mm glass beads (Hertz-Mindlin at 2 mN), colour: dominant "
        "kind of motion",
        fontsize="medium",
    )
    top = max(ax.get_ylim()[1] for ax in axes)
    axes[0].set_ylim(0, top)
    axes[1].set_ylabel("")
    handles, labels = axes[0].get_legend_handles_labels()
    keep = [i for i, label in enumerate(labels) if label.startswith("mostly")]
    handles, labels = [handles[i] for i in keep], [labels[i] for i in keep]
    fig.legend(handles, labels, loc="lower center", ncol=4, frameon=False, fontsize="small")
    fig.subplots_adjust(bottom=0.2, wspace=0.06)
    return save_figure(fig, path)


def _resonance_figure(path: str) -> str:
    import matplotlib.pyplot as plt

    from ..localisation import DOF_KINDS, dof_weights
    from ..plotting.output import save_figure

    factors = np.logspace(-3, 0, 31)
    glass = paper_glass()
    k_n_w, k_s_w, _, _ = (float(v[0]) for v in glass.wall_stiffness(np.array([DIAMETER / 2])))
    k_s = glass.linearize(DIAMETER).k_s
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    to_khz = 1 / (2e3 * np.pi)
    for f in factors:
        crystal = monolayer_crystal(True, f)
        modes = crystal.modes(np.zeros(3))
        w = dof_weights(crystal, modes)
        dominant = np.argmax(np.stack([w[kind] for kind in DOF_KINDS]), axis=0)
        colors = [KIND_COLORS[DOF_KINDS[i]] for i in dominant]
        ax.scatter(np.full(6, f), modes.omega * to_khz, c=colors, s=22, zorder=3)
    closed = substrate_resonances(k_n_w, k_s_w, factors * k_s, _mass(), DIAMETER / 2)
    for key in ("vertical", "twisting", "horizontal low", "horizontal high"):
        ax.plot(factors, closed[key] * to_khz, color="0.3", lw=0.9, zorder=2)
    isolated = {
        r"isolated bead, vertical $\sqrt{k_n^w/m}$": np.sqrt(k_n_w / _mass()),
        r"isolated bead, horizontal-rotational $\sqrt{3.5\,k_s^w/m}$": np.sqrt(
            3.5 * k_s_w / _mass()
        ),
    }
    for (label, value), color in zip(isolated.items(), ("#0072B2", "#E69F00"), strict=True):
        ax.axhline(value * to_khz, color=color, ls="--", lw=1.3, label=label, zorder=1)
    ax.plot([], [], color="0.3", lw=0.9, label="coupled closed forms (docs/boundaries.md)")
    for kind in DOF_KINDS:
        ax.scatter([], [], color=KIND_COLORS[kind], s=22, label=f"granphon, mostly {kind}")
    ax.set_xscale("log")
    ax.set_xlim(factors[0], factors[-1])
    ax.set_ylim(bottom=0)
    ax.set_xlabel(r"bead-bead stiffness factor ($k_n, k_s$ times; substrate law fixed)")
    ax.set_ylabel(r"frequency $f$ at $\Gamma$ (kHz)")
    ax.set_title("monolayer on a rigid substrate: contact resonances", fontsize="medium")
    ax.legend(
        loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False, fontsize="small"
    )
    return save_figure(fig, path)


def _slab_figure(path: str) -> str:
    import matplotlib.pyplot as plt

    from ..build import fcc
    from ..crystal import GranularCrystal
    from ..localisation import surface_weight
    from ..lowdim import slab, slab_bulk
    from ..plotting.bands import place_legend, plot_bands
    from ..plotting.output import save_figure

    law = paper_glass().linearize(DIAMETER)
    crystal = GranularCrystal(slab(fcc(DIAMETER, DENSITY), (0, 0, 1), 20), law)
    bulk = GranularCrystal(slab_bulk(fcc(DIAMETER, DENSITY), (0, 0, 1)), law)
    bs = crystal.band_structure("GXMG", 200)
    fig, ax = plt.subplots(figsize=(7, 5))
    low, high = projected_bulk(bulk, bs.kpts) / (2e3 * np.pi)
    for b in range(low.shape[1]):
        ax.fill_between(bs.distance, low[:, b], high[:, b], color="0.78", lw=0, zorder=0)
    ax.fill_between([], [], [], color="0.78", label="bulk bands projected on the surface zone")
    weight = surface_weight(crystal, bs, n_planes=2)
    plot_bands(
        bs,
        ax,
        unit="kHz",
        color_by=weight,
        color_label="surface weight (2 outer planes per face)",
        cmap="YlOrRd",
        linewidth=0.8,
        legend=False,
    )
    ax.set_title("FCC (001) slab, 20 layers of 2 mm glass beads, free faces", fontsize="medium")
    place_legend(ax)
    return save_figure(fig, path)


def boundary_figures(outdir: str | os.PathLike, force: bool = False) -> list[str]:
    """Write :data:`BOUNDARY_FIGURES` into ``outdir`` (checked before any work)."""
    paths = check_output_paths([os.path.join(outdir, n) for n in BOUNDARY_FIGURES], force)
    makers = (_monolayer_figure, _resonance_figure, _slab_figure)
    return [make(os.fspath(p)) for make, p in zip(makers, paths, strict=True)]
