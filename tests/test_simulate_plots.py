"""Dispersion-map figures and the ``granphon simulate`` command."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import granphon as gp
from granphon.cli import main
from granphon.plotting.maps import plot_dispersion_map, plot_simulation
from granphon.simulate import wave_propagation


@pytest.fixture(scope="module")
def small_run():
    return wave_propagation(gp.paper_crystal(), "T", 32, (2, 2), 128)


def test_simulation_figure_has_log_map_branches_and_labelled_axes(small_run):
    fig, ax = plt.subplots()
    plot_simulation(small_run, ax=ax, unit="kHz")
    assert "kHz" in ax.get_ylabel() and "rad/m" in ax.get_xlabel()
    assert ax.collections[0].norm.__class__.__name__ == "LogNorm"
    # the dashed overlay is crystal.omega along x, in kHz
    lines = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert len(lines) == 6
    k = lines[0].get_xdata()
    expected = small_run.crystal.omega(k[:, None] * np.array([1.0, 0, 0])) / (2e3 * np.pi)
    # branches are connected by eigenvector overlap: at each k the same six values
    got = np.stack([ln.get_ydata() for ln in lines], 1)
    assert np.allclose(np.sort(got, axis=1), expected)
    assert len(fig.axes) == 2  # the colour bar
    plt.close(fig)


def test_normalised_axes_put_the_zone_edge_at_one(small_run):
    fig, ax = plt.subplots()
    plot_simulation(small_run, ax=ax, unit="normalized", k_unit="normalized")
    assert ax.get_xlim()[1] == pytest.approx(1.0)
    # normalised by the L cut-off sqrt(8 (k_n + k_s) / m) of the paper's FCC
    c, m = small_run.crystal.contact, small_run.crystal.mass[0]
    w_ref = np.sqrt(8 * (c.k_n + c.k_s) / m)
    line = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"][0]
    k = line.get_xdata() * np.pi / small_run.supercell.layer_spacing
    w = small_run.crystal.omega(k[:, None] * np.array([1.0, 0, 0]))[:, 0]
    assert np.allclose(line.get_ydata(), w / w_ref)
    plt.close(fig)


def test_map_plot_rejects_a_transposed_magnitude():
    k, w = np.linspace(0, 1, 5), np.linspace(0, 1, 7)
    with pytest.raises(gp.GranphonError, match="shape"):
        plot_dispersion_map(k, w, np.ones((5, 7)))


def test_cli_simulate_writes_the_map_and_its_data(tmp_path, capsys):
    out, data = tmp_path / "map.png", tmp_path / "map.npz"
    rc = main(
        [
            "simulate",
            "fcc",
            "--excitation",
            "T",
            "--layers",
            "16",
            "--cross-section",
            "1",
            "1",
            "--samples",
            "64",
            "--out",
            str(out),
            "--data",
            str(data),
            "--no-progress",
        ]
    )
    assert rc == 0 and out.stat().st_size > 0
    saved = np.load(data)
    res = wave_propagation(gp.paper_crystal(), "T", 16, (1, 1), 64)
    k, omega, mag = res.dispersion()
    assert np.allclose(saved["k"], k) and np.allclose(saved["omega"], omega)
    assert np.allclose(saved["magnitude"], mag)
    assert "16 beads" in capsys.readouterr().out


def test_cli_simulate_reports_bad_layer_count(tmp_path, capsys):
    rc = main(["simulate", "fcc", "--layers", "15", "--out", str(tmp_path / "m.png")])
    assert rc == 2
    assert "multiple of 2" in capsys.readouterr().err
