"""``granphon transmission`` and the transmission figures."""

import numpy as np

import granphon as gp
from granphon.cli import main


def test_transmission_command_writes_figure_and_data(tmp_path, capsys):
    out, data = tmp_path / "t.png", tmp_path / "t.npz"
    args = [
        "transmission",
        "fcc",
        "--layers",
        "4",
        "8",
        "--points",
        "60",
        "--excitation",
        "L",
        "R",
        "--out",
        str(out),
        "--data",
        str(data),
    ]
    assert main(args) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    saved = np.load(data)
    assert set(saved.files) == {"omega", "T_L_4", "T_L_8", "T_R_4", "T_R_8"}
    ref = gp.transmission(gp.paper_crystal(), (1, 0, 0), 8, saved["omega"], "R")
    np.testing.assert_allclose(saved["T_R_8"], ref.transmission, rtol=1e-12)
    assert "wrote" in capsys.readouterr().out


def test_transmission_command_options(tmp_path):
    out = tmp_path / "t.png"
    args = [
        "transmission",
        "sc",
        "--layers",
        "3",
        "--points",
        "30",
        "--leads",
        "rigid-free",
        "--fmin",
        "1000",
        "--fmax",
        "90000",
        "--excitation",
        "T",
        "--out",
        str(out),
    ]
    assert main(args) == 0 and out.exists()


def test_transmission_command_with_dashpots(tmp_path):
    out, data = tmp_path / "t.png", tmp_path / "t.npz"
    args = [
        "transmission",
        "--layers",
        "6",
        "--points",
        "40",
        "--excitation",
        "L",
        "--eta-n",
        "0.05",
        "--eta-s",
        "0.05",
        "--out",
        str(out),
        "--data",
        str(data),
    ]
    assert main(args) == 0
    saved = np.load(data)
    lossless = gp.transmission(gp.paper_crystal(), (1, 0, 0), 6, saved["omega"], "L")
    band = saved["omega"] < 0.95 * 2 * np.pi * 95.1e3  # the L pass band: the dashpots absorb
    assert np.all(saved["T_L_6"][band] < lossless.transmission[band])
    assert np.any(saved["T_L_6"][band] < 0.99)
    assert main(["transmission", "--eta-n", "-1", "--out", str(out)]) == 2


def test_transmission_command_refuses_bad_values(tmp_path, capsys):
    out = str(tmp_path / "t.png")
    assert main(["transmission", "--layers", "0", "--out", out]) == 2
    assert "--layers must be an integer >= 1" in capsys.readouterr().err
    assert main(["transmission", "--direction", "1", "3.14159", "0", "--out", out]) == 2
    assert "--direction" in capsys.readouterr().err
    assert main(["transmission", "--fmin", "5e5", "--fmax", "1e5", "--out", out]) == 2
    assert "--fmin" in capsys.readouterr().err
    assert main(["transmission", "--leads", "open", "--out", out]) == 2
    assert main(["transmission", "--excitation", "X", "--out", out]) == 2


def test_transmission_figures(tmp_path):
    from granphon.figures.transmission import TRANSMISSION_FIGURES, transmission_figures

    paths = transmission_figures(tmp_path, points=60)
    assert [p.rsplit("/", 1)[-1] for p in paths] == list(TRANSMISSION_FIGURES)
    assert all((tmp_path / n).stat().st_size > 20_000 for n in TRANSMISSION_FIGURES)
