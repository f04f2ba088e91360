"""What a reader sees in granphon's figures: legend entries, axis labels that define the
normalisation, colours that do not mean two things, labels that do not overlap."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.colors import to_rgb

import granphon as gp
from granphon.continuum import model
from granphon.plotting import overlay_models, plot_bands, plot_dos
from granphon.plotting.bands import LABEL_COLORS, contact_title
from granphon.plotting.continuum import OVERLAY_COLORS
from granphon.plotting.maps import branch_coupling, plot_simulation, spread


@pytest.fixture(scope="module")
def crystal():
    return gp.paper_crystal()


@pytest.fixture(scope="module")
def bands(crystal):
    return crystal.band_structure("GX", 120)


def _legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def _quick_start(crystal, bs, color_by="character"):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    plot_bands(bs, ax, unit="normalized", color_by=color_by)
    overlay_models(ax, bs, [model("cosserat", crystal), model("enhanced", crystal)])
    return fig, ax


def test_band_legend_names_discrete_each_model_and_the_unstable_part(crystal, bands):
    fig, ax = _quick_start(crystal, bands)
    texts = _legend_texts(ax)
    assert any(t.startswith("discrete") for t in texts)
    assert "Cosserat" in texts
    enhanced = [t for t in texts if t.startswith("enhanced micropolar")]
    assert len(enhanced) == 1 and "unstable" in enhanced[0] and "dotted" in enhanced[0]
    plt.close(fig)


def test_band_legend_sits_outside_the_data(crystal, bands):
    fig, ax = _quick_start(crystal, bands)
    fig.canvas.draw()
    legend_box = ax.get_legend().get_window_extent()
    axes_box = ax.get_window_extent()
    assert legend_box.y1 <= axes_box.y0  # below the axes, not on the bands
    plt.close(fig)


def test_normalised_axis_label_defines_the_cutoff_and_gives_its_value(crystal, bands):
    fig, ax = _quick_start(crystal, bands)
    label = ax.get_ylabel()
    assert r"\omega / \omega_L^c" in label and "top of the L branch" in label
    f_khz = bands.omega_ref / (2e3 * np.pi)
    assert rf"2\pi \times {f_khz:.1f}$ kHz" in label
    plt.close(fig)


def test_unstable_branches_are_not_drawn_where_omega_squared_is_negative(crystal, bands):
    fig, ax = plt.subplots()
    mod = model("enhanced", crystal)
    overlay_models(ax, bands, [mod], unit="normalized")
    sol = mod.solve(bands.kpts, warn=False)
    assert sol.unstable.any()
    solid = [ln for ln in ax.get_lines() if ln.get_linestyle() != ":"]
    dotted = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
    assert dotted and all(ln.get_alpha() < 1 for ln in dotted)
    # every drawn point is a stable model frequency (none at omega^2 < 0)
    stable = np.where(sol.unstable, np.nan, np.abs(sol.omega) / bands.omega_ref)
    for ln in solid + dotted:
        y = np.asarray(ln.get_ydata(), float)
        drawn = np.isfinite(y)
        assert drawn.any()
        gap = np.nanmin(np.abs(stable[drawn] - y[drawn, None]), axis=1)
        assert np.all(gap < 1e-12)
    plt.close(fig)


def test_label_colouring_has_a_key_and_colours_disjoint_from_the_overlays(crystal, bands):
    fig, ax = _quick_start(crystal, bands, color_by="label")
    texts = _legend_texts(ax)
    for lab in ("L", "TR", "RT", "R"):
        assert f"discrete, {lab} mode" in texts
    band_colors = {tuple(np.round(c[:3], 3)) for lc in ax.collections for c in lc.get_colors()}
    overlay = {tuple(np.round(to_rgb(c), 3)) for c in OVERLAY_COLORS}
    assert band_colors and not band_colors & overlay
    labels = {tuple(np.round(to_rgb(c), 3)) for c in LABEL_COLORS.values()}
    assert not labels & overlay
    plt.close(fig)


def test_overlay_colours_lie_outside_the_coolwarm_map_of_the_bands():
    cmap = plt.get_cmap("coolwarm")
    samples = cmap(np.linspace(0, 1, 256))[:, :3]
    for c in OVERLAY_COLORS:
        distance = np.min(np.linalg.norm(samples - np.array(to_rgb(c)), axis=1))
        assert distance > 0.2, c


def test_title_reads_stiffness_in_kn_per_m_and_powers_of_ten():
    law = gp.LinearContact(2.051e5, 1.689e5, 8.2e-2, 6.76e-2)
    title = contact_title("fcc", law)
    assert "205.1 kN/m" in title and "168.9 kN/m" in title
    assert r"8.2 \times 10^{-2}" in title and "e+" not in title and "e-" not in title


def test_spread_keeps_order_and_separates_close_labels():
    y = np.array([1.30, 1.28, 0.5, 1.29])
    placed = spread(y, 0.05)
    assert np.all(np.argsort(placed, kind="stable") == np.argsort(y, kind="stable"))
    assert np.min(np.diff(np.sort(placed))) >= 0.05 - 1e-12
    assert abs(placed[2] - 0.5) < 0.05  # a label far from the others stays near its curve


def test_discrete_figure_branch_names_do_not_overlap(crystal):
    from granphon.analytic import DiscreteFCC
    from granphon.figures.paper import _discrete_panel

    fig, ax = plt.subplots(figsize=(6.2, 4.6))
    ref = DiscreteFCC.from_crystal(crystal).cutoffs()["L"]
    _discrete_panel(ax, crystal, ref, {"color": "#CC0000", "ls": "--", "lw": 1.2})
    fig.canvas.draw()
    names = [t for t in ax.texts if t.get_text() in ("L", "TR", "RT", "R")]
    assert sorted(t.get_text() for t in names) == ["L", "R", "RT", "TR"]
    boxes = [t.get_window_extent() for t in names]
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            assert not boxes[i].overlaps(boxes[j]), (names[i].get_text(), names[j].get_text())
    plt.close(fig)


@pytest.mark.parametrize("lattice", ["fcc", "bcc"])
def test_curvature_branches_followed_by_polarisation_do_not_jump(lattice):
    from granphon.figures.continuum import model_curvatures

    theta = np.linspace(0, np.pi / 2, 31)
    dirs = np.stack([np.cos(theta), np.sin(theta), 0 * theta], 1)
    beta, labels = model_curvatures(gp.paper_crystal(lattice=lattice), "cosserat", dirs)
    assert beta.shape == (31, 3) and labels.shape == (31, 3)
    # Cosserat's curvatures 320 beta = 0, 4, 4 (R, RT, RT) hardly change with direction;
    # sorting paired with the discrete branches made them jump by 4 at 15 and 75 degrees
    assert np.max(np.abs(np.diff(320 * beta, axis=0))) < 0.5


@pytest.fixture(scope="module")
def transverse_run():
    from granphon.simulate import wave_propagation

    return wave_propagation(gp.paper_crystal(), "T", 32, (2, 2), 128, progress=False)


def test_transverse_kick_couples_to_tr_and_rt_only(transverse_run):
    k = np.linspace(0, 2000.0, 60)
    omega, coupling, labels = branch_coupling(transverse_run, k)
    assert omega.shape == (60, 6)
    strong = {str(s) for s in labels[coupling > 0.05]}
    weak = {str(s) for s in labels[coupling <= 0.05]}
    assert strong == {"TR", "RT"} and weak == {"L", "R"}


def test_simulation_map_names_each_branch_and_fades_the_unexcited(transverse_run):
    fig, ax = plt.subplots()
    plot_simulation(transverse_run, ax=ax)
    names = {t.get_text() for t in ax.texts}
    assert {"L", "TR", "RT", "R"} <= names
    widths = sorted({ln.get_linewidth() for ln in ax.get_lines()})
    assert len(widths) == 2  # bold (excited) and faint (not excited)
    assert _legend_texts(ax) == ["discrete branches the kick excites", "other discrete branches"]
    plt.close(fig)


def test_dos_in_hz_has_short_tick_labels(crystal):
    from granphon.dos import density_of_states

    dos = density_of_states(crystal, mesh=(6, 6, 6), npoints=200)
    fig, ax = plt.subplots()
    plot_dos(dos, ax, unit="Hz")
    fig.canvas.draw()
    ticks = [t.get_text().replace(r"\mathdefault", "") for t in ax.get_yticklabels()]
    ticks = [t.strip("${}").replace("\u2212", "-") for t in ticks if t]
    assert ticks and all(len(t) <= 5 for t in ticks), ticks  # not 0.000025
    assert ax.yaxis.get_offset_text().get_text()  # the common power of ten
    plt.close(fig)


def test_summary_names_cyclic_cutoffs_as_f(tmp_path):
    from granphon.figures import summary_table

    table = summary_table()
    assert "f_L^c = omega_L^c / 2 pi (kHz)" in table
    assert "| omega_L^c (kHz)" not in table


def test_figures_command_also_owns_the_hertz_map(tmp_path):
    from granphon.errors import GranphonError
    from granphon.figures import make_all

    (tmp_path / "simulation_hertz_L.png").mkdir()  # checked before any work
    with pytest.raises(GranphonError, match="simulation_hertz_L.png.*is a directory"):
        make_all(tmp_path, force=False, progress=False)
