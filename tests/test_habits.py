"""Command-line and API habits (issue 13): short reprs, the long-wavelength table as
what print() shows, --data CSV with its special points, default paths from Gamma,
--help without "(default: None)", and ASE's band plot showing the bands."""

from __future__ import annotations

import numpy as np
import pytest

import granphon as gp
from granphon.bands import gamma_first
from granphon.cli import main
from granphon.cli.app import build_parser
from granphon.lowdim import chain, monolayer

LAW = gp.LinearContact(2.051e5, 1.689e5, 1e-4, 1e-4)


@pytest.fixture(scope="module")
def crystal():
    return gp.paper_crystal()


def test_long_wavelength_prints_its_table_and_has_a_short_repr(crystal):
    from granphon.continuum import long_wavelength

    lw = long_wavelength(crystal, miller="1,1,1")
    text = str(lw)
    assert lw.table() in text  # print() shows the table itself
    assert "320 beta" in text and "omega0 (1 + beta (q a)^2)" in text
    assert "array(" not in text and "BranchLimit(" not in text
    r = repr(lw)
    assert len(r) < 400 and r.startswith("LongWavelength(") and "[111]" in r


def test_results_print_short_summaries_not_arrays(crystal):
    k = np.linspace(0, 1500, 50)[:, None] * [1.0, 0.0, 0.0]
    modes = crystal.modes(k)
    bs = crystal.band_structure("GXWKGLUWLK", 300)
    dos = crystal.density_of_states((4, 4, 4))
    # a dataclass dump of these is 10-100 kB; a summary fits a few lines
    for obj, name, needs in [
        (modes, "Modes", ["(50, 3) rad/m", "6 bands", "rad/s"]),
        (bs, "BandStructure", ["'GXWKGLUWLK'", "300 k-points", "6 bands", "Hz"]),
        (dos, "DensityOfStates", ["(4, 4, 4)", "rad/s", "integral 6"]),
    ]:
        r = repr(obj)
        assert r.startswith(name + "(") and len(r) < 400, r
        assert "array(" not in r and "\n" not in r
        assert all(n in r for n in needs), r
    top = f"{bs.omega.max():.4g} rad/s"
    assert top in repr(bs)


def test_wave_propagation_repr_is_a_summary(crystal):
    from granphon.simulate import wave_propagation

    res = wave_propagation(crystal, "T", n_layers=8, n_samples=32)
    r = repr(res)
    assert r.startswith("WavePropagation(") and len(r) < 400
    assert "'T'" in r and "8 layers" in r and "32 samples" in r and "array(" not in r


def test_gamma_first_rotates_default_paths_to_start_at_gamma():
    special = {"G": (0, 0, 0), "X": (0, 0.5, 0), "M": (0.5, 0.5, 0)}
    assert gamma_first("MGXM", special) == "GXMG"
    assert gamma_first("MGXM,XY", special) == "GXMG,XY"
    assert gamma_first("XG", special) == "GX"
    assert gamma_first("GXWKGLUWLK,UX", special) == "GXWKGLUWLK,UX"
    assert gamma_first("XM", special) == "XM"
    # the loop's sense: the first step goes forward (first non-zero component > 0)
    rec = np.diag([1.0, -1.0, 1.0])  # X lands on -y: go to M (+x) first instead
    assert gamma_first("MGXM", special, rec) == "GMXG"


@pytest.mark.parametrize("kind", ["square", "triangular"])
def test_auto_band_structure_of_a_monolayer_starts_at_gamma(kind):
    c = gp.GranularCrystal(monolayer(kind, 2e-3, 2000.0), LAW)
    bs = c.band_structure("auto", 40)
    assert bs.tick_labels[0] == "G" and bs.tick_labels[-1] == "G"
    assert np.allclose(bs.kpts[0], 0.0)
    step = bs.kpts[1] - bs.kpts[0]
    big = np.abs(step) > 1e-9 * np.abs(step).max()
    if kind == "square":  # ASE's "MGXM" -> "GXMG": same points, same sense
        assert bs.path.path == "GXMG" and step[np.argmax(big)] > 0
    # the same wave vectors as the path ASE gives, read from Gamma
    ase_bp = gp.bands.band_path(c, "auto", 40)
    names = set(ase_bp.path.replace(",", ""))
    assert set(bs.path.path.replace(",", "")) == names


def test_bands_csv_carries_the_special_points(tmp_path):
    data = tmp_path / "b.csv"
    argv = ["bands", "fcc", "--path", "GXL", "--points", "30", "--models", "none"]
    assert main([*argv, "--out", str(tmp_path / "b.png"), "--data", str(data)]) == 0
    lines = data.read_text().splitlines()
    points = [
        ln.split(",") for ln in lines if ln.startswith("# special point,") and "label" not in ln
    ]
    assert [p[1] for p in points] == ["G", "X", "L"]
    header = next(ln for ln in lines if not ln.startswith("#"))
    table = np.loadtxt(lines[lines.index(header) + 1 :], delimiter=",")
    # each special point's distance and k are those of a row of the table
    c = gp.paper_crystal()
    bs = c.band_structure("GXL", 30)
    for p, x in zip(points, bs.ticks, strict=True):
        assert float(p[2]) == pytest.approx(x, rel=1e-12, abs=1e-9)
        row = table[np.argmin(np.abs(table[:, 0] - float(p[2])))]
        np.testing.assert_allclose(row[1:4], [float(v) for v in p[3:6]], atol=1e-9)
    X = gp.bands.band_path(c, "GX", 2).special_points["X"] @ c.reciprocal_cell
    np.testing.assert_allclose([float(v) for v in points[1][3:6]], X, rtol=1e-12)


def test_cli_explicit_points_give_the_named_path(tmp_path):
    out = tmp_path / "x.png"
    data = tmp_path / "x.csv"
    argv = ["bands", "fcc", "--path", "G=0,0,0;X=0,0.5,0.5", "--points", "12"]
    assert main([*argv, "--models", "none", "--out", str(out), "--data", str(data)]) == 0
    c = gp.paper_crystal()
    ref = c.band_structure([("G", (0, 0, 0)), ("X", (0, 0.5, 0.5))], 12)
    lines = [ln for ln in data.read_text().splitlines() if not ln.startswith("#")]
    table = np.loadtxt(lines[1:], delimiter=",")
    np.testing.assert_allclose(table[:, 4:10], ref.omega, rtol=1e-12)
    assert main(["bands", "--path", "G=0,0;X=1,0,0", "--out", str(out)]) == 2


def _help(command):
    parser = build_parser()
    sub = parser._subparsers._group_actions[0].choices[command]
    return sub.format_help()


@pytest.mark.parametrize("command", ["bands", "long-wavelength", "simulate", "dos", "mode"])
def test_help_has_no_empty_defaults(command):
    text = " ".join(_help(command).split())
    assert "(default: None)" not in text and "(default: False)" not in text
    assert "(default: 300)" in text if command == "bands" else True
    # a help that states its own default is not followed by argparse's
    assert "default cosserat,enhanced (default" not in text


def test_help_explains_320_beta_and_explicit_points():
    lw = " ".join(_help("long-wavelength").split())
    assert "omega = omega_0 (1 + beta (k a)^2)" in lw and "320 beta" in lw
    assert "-11 for RT, -10 for R" in lw
    bands = " ".join(_help("bands").split())
    assert "'G=0,0,0;X=0.5,0,0.5'" in bands
    assert "'0.5,0,0.5'" in " ".join(_help("mode").split())


def test_ase_band_plot_shows_every_band_with_no_arguments(crystal, tmp_path):
    import matplotlib.pyplot as plt
    from ase.spectrum.band_structure import BandStructure as AseBS

    bs = crystal.band_structure("GXWKGLUWLK", 100)
    ase_bs = bs.to_ase()
    assert isinstance(ase_bs, AseBS)
    ax = ase_bs.plot(filename=str(tmp_path / "bands.png"))
    lo, hi = ax.get_ylim()
    f = bs.frequency / 1e3
    assert lo <= f.min() and f.max() < hi < 1.2 * f.max()
    assert "kHz" in ax.get_ylabel()
    assert (tmp_path / "bands.png").stat().st_size > 10_000
    np.testing.assert_allclose(np.sort(ase_bs.energies[0], axis=1), np.sort(f, axis=1))
    ax2 = bs.to_ase("Hz").plot()
    assert ax2.get_ylim()[1] > bs.frequency.max() and "Hz" in ax2.get_ylabel()
    plt.close("all")


def test_chain_auto_path_is_unchanged():
    c = gp.GranularCrystal(chain(2e-3, 2000.0), LAW)
    assert c.band_structure("auto", 10).path.path == "GX"
