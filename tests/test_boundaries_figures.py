"""Bands coloured by weights, and the figures of docs/boundaries.md (issue 10).

Independent routes: the weights recomputed from ``crystal.modes`` at each point and
matched by frequency (band connection must not scramble them); the monolayer-on-a-flat
resonances against their closed forms (granphon.figures.boundaries.substrate_resonances,
derived in its docstring); slab levels against the bulk bands projected on the surface
zone.
"""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from conftest import RHO, A
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba

import granphon as gp
from granphon.figures.boundaries import (
    KIND_COLORS,
    monolayer_crystal,
    plot_dominant_kind,
    projected_bulk,
    substrate_resonances,
)
from granphon.localisation import DOF_KINDS, dof_weights, surface_weight
from granphon.lowdim import slab, slab_bulk
from granphon.paper import paper_glass
from granphon.plotting import plot_bands

LAW = paper_glass().linearize(A)
M = RHO * np.pi * A**3 / 6


@pytest.fixture(scope="module")
def slab8():
    crystal = gp.GranularCrystal(slab(gp.fcc(A, RHO), (0, 0, 1), 8), LAW)
    return crystal, crystal.band_structure("GXMG", 60)


def test_weights_follow_the_connected_bands(slab8):
    """surface_weight of the band structure's own eigenvectors, band b at point p, equals
    the weight of the mode of crystal.modes(k_p) with the same frequency (checked at
    points where that frequency is non-degenerate)."""
    crystal, bs = slab8
    w = surface_weight(crystal, bs, n_planes=2)
    assert w.shape == bs.omega.shape
    modes = crystal.modes(bs.kpts)
    direct = surface_weight(crystal, modes, n_planes=2)
    checked = 0
    for p in range(len(bs.kpts)):
        for b in range(bs.n_bands):
            gap = np.abs(modes.omega[p] - bs.omega[p, b])
            near = gap < 1e-6 * bs.omega.max()
            if near.sum() == 1 and np.sort(gap)[1] > 1e-3 * bs.omega.max():
                assert w[p, b] == pytest.approx(direct[p][near][0], abs=1e-9)
                checked += 1
    assert checked > 0.5 * bs.omega.size
    assert np.any(np.diff(np.argsort(bs.omega, axis=1), axis=0))  # bands do cross


def test_plot_bands_colours_by_an_array_of_weights(slab8):
    crystal, bs = slab8
    w = surface_weight(crystal, bs, n_planes=2)
    fig, ax = plt.subplots()
    plot_bands(bs, ax, color_by=w, color_label="surface weight (2 outer planes)")
    lines = [c for c in ax.collections if isinstance(c, LineCollection)]
    assert len(lines) == bs.n_bands
    joined = np.diff(bs.distance) > 0
    for b, lc in enumerate(lines):
        np.testing.assert_allclose(lc.get_array(), 0.5 * (w[:-1, b] + w[1:, b])[joined])
        assert lc.norm.vmin == 0 and lc.norm.vmax == 1
    labels = [a.get_ylabel() for a in fig.axes if a is not ax]
    assert labels == ["surface weight (2 outer planes)"]
    plt.close(fig)


def test_plot_bands_refuses_bad_weights(slab8):
    _, bs = slab8
    w = np.full(bs.omega.shape, 0.5)
    with pytest.raises(gp.GranphonError, match="color_by weights must have"):
        plot_bands(bs, color_by=w[:, :-1], color_label="x")
    with pytest.raises(gp.GranphonError, match=r"in \[0, 1\]"):
        plot_bands(bs, color_by=2 * w + 0.1, color_label="x")
    with pytest.raises(gp.GranphonError, match="color_label"):
        plot_bands(bs, color_by=w)
    with pytest.raises(gp.GranphonError, match="color_by"):
        plot_bands(bs, color_by="surface")
    plt.close("all")


@pytest.mark.parametrize("factor", [1e-3, 0.03, 1.0])
def test_substrate_resonances_match_the_closed_forms(factor):
    crystal = monolayer_crystal(substrate=True, factor=factor)
    k_n_w, k_s_w, _, _ = (float(v[0]) for v in paper_glass().wall_stiffness(np.array([A / 2])))
    closed = substrate_resonances(k_n_w, k_s_w, factor * LAW.k_s, M, A / 2)
    expected = np.sort(
        [closed["vertical"], closed["twisting"], *2 * [closed["horizontal low"]]]
        + 2 * [closed["horizontal high"]]
    )
    omega = np.sort(crystal.omega(np.zeros(3)))
    np.testing.assert_allclose(omega, expected, rtol=1e-9)
    if factor == 1e-3:  # nearly isolated beads: the dashed lines of the figure
        assert closed["horizontal high"] == pytest.approx(np.sqrt(3.5 * k_s_w / M), rel=2e-2)
        assert closed["horizontal high"] != pytest.approx(np.sqrt(3.5 * k_s_w / M), rel=1e-6)


def test_monolayer_bands_coloured_by_dominant_kind():
    """On the substrate at Gamma the band at sqrt(k_n^w/m) is drawn in the vertical colour
    and the highest band (the twist, sqrt(30 k_s/m)) in the twisting colour."""
    crystal = monolayer_crystal(substrate=True)
    bs = crystal.band_structure("GMKG", 40)
    fig, ax = plt.subplots()
    plot_dominant_kind(ax, bs, crystal)
    lines = [c for c in ax.collections if isinstance(c, LineCollection) and c.get_linewidth()[0]]
    assert len(lines) == bs.n_bands
    k_n_w = float(paper_glass().wall_stiffness(np.array([A / 2]))[0][0])
    vertical = np.argmin(np.abs(bs.omega[0] - np.sqrt(k_n_w / M)))
    assert np.allclose(lines[vertical].get_colors()[0], to_rgba(KIND_COLORS["vertical"]))
    top = np.argmax(bs.omega[0])
    assert bs.omega[0, top] == pytest.approx(np.sqrt(30 * LAW.k_s / M), rel=1e-9)
    assert np.allclose(lines[top].get_colors()[0], to_rgba(KIND_COLORS["twisting"]))
    w = dof_weights(crystal, bs)
    assert np.allclose(sum(w[k] for k in DOF_KINDS), 1.0)
    assert {t.get_label() for t in ax.get_lines()} >= {f"mostly {k}" for k in DOF_KINDS}
    plt.close(fig)


def test_slab_levels_lie_in_the_projected_bulk_unless_on_the_surface():
    kpar = np.array([[400.0, 900.0, 0.0], [1500.0, 0.0, 0.0]])
    crystal = gp.GranularCrystal(slab(gp.fcc(A, RHO), (0, 0, 1), 20), LAW)
    bulk = gp.GranularCrystal(slab_bulk(gp.fcc(A, RHO), (0, 0, 1)), LAW)
    low, high = projected_bulk(bulk, kpar, n_perp=201)
    modes = crystal.modes(kpar)
    weight = surface_weight(crystal, modes, n_planes=2)
    tol = 0.01 * high.max()
    for p in range(len(kpar)):
        inside = np.any(
            (modes.omega[p][:, None] >= low[p] - tol) & (modes.omega[p][:, None] <= high[p] + tol),
            axis=1,
        )
        assert np.all(inside[weight[p] < 0.3])
        assert np.any(~inside)  # the surface waves below the bulk, and gap states
        # outside the bulk: at least twice the share of 4 planes in 20 (0.2)
        assert np.all(weight[p][~inside] > 0.4)


@pytest.mark.filterwarnings("ignore::granphon.errors.MechanismWarning")
def test_boundaries_page_code_runs():
    import re
    from pathlib import Path

    page = Path(__file__).resolve().parents[1] / "docs" / "boundaries.md"
    (code,) = re.findall(r"^```python\n(.*?)^```", page.read_text(), re.S | re.M)
    exec(compile(code, "docs/boundaries.md", "exec"), {})
    plt.close("all")
