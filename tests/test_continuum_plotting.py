"""Continuum overlays on band plots and the ``granphon long-wavelength`` command."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import granphon as gp
from granphon.cli import main
from granphon.continuum import model
from granphon.plotting.bands import frequency_axis
from granphon.plotting.continuum import long_wave_curves, overlay_long_wave, overlay_models


@pytest.fixture(scope="module")
def crystal():
    return gp.paper_crystal()


def test_overlay_models_draws_each_branch_at_the_model_frequencies(crystal):
    bs = crystal.band_structure("GX", 30)
    fig, ax = plt.subplots()
    mod = model("cosserat", crystal)
    overlay_models(ax, bs, [mod], unit="normalized")
    lines = ax.get_lines()
    assert len(lines) == 6
    y, _ = frequency_axis(mod.omega(bs.kpts), "normalized", bs.omega_ref)
    np.testing.assert_allclose(
        np.sort([ln.get_ydata() for ln in lines], axis=0), np.sort(y.T, axis=0)
    )
    assert ax.get_legend() is not None
    plt.close(fig)


def test_overlay_models_rejects_non_models(crystal):
    bs = crystal.band_structure("GX", 10)
    fig, ax = plt.subplots()
    with pytest.raises(gp.GranphonError):
        overlay_models(ax, bs, ["cosserat"])
    plt.close(fig)


def test_long_wave_overlay_is_tangent_to_the_bands_at_gamma(crystal):
    from granphon.continuum import long_wavelength

    bs = crystal.band_structure("GX", 400)
    lw = long_wavelength(crystal, (1, 0, 0))
    q = np.linalg.norm(bs.kpts[1:4], axis=1)
    # the approximations omit the acoustic dispersion gamma (ka)^2 ~ 2e-5 at ka = 0.033
    approx, exact = np.sort(long_wave_curves(lw, q), axis=1), np.sort(bs.omega[1:4], axis=1)
    np.testing.assert_allclose(approx[:, :3], exact[:, :3], rtol=5e-5)
    np.testing.assert_allclose(approx[:, 3:], exact[:, 3:], rtol=1e-8)
    fig, ax = plt.subplots()
    overlay_long_wave(ax, bs, crystal, names=("discrete", "enhanced"))
    assert len(ax.get_lines()) == 12
    plt.close(fig)


def test_cli_long_wavelength_prints_the_table(capsys):
    assert main(["long-wavelength", "sc", "--direction", "1,1,0", "--models", "enhanced"]) == 0
    out = capsys.readouterr().out
    assert "320 beta" in out and "enhanced" in out and "-16" in out


def test_cli_long_wavelength_zero_direction_is_an_error(capsys):
    assert main(["long-wavelength", "--direction", "0,0,0"]) != 0
    assert "zero length" in capsys.readouterr().err
