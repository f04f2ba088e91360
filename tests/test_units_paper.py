"""The frequency-unit table (granphon.units) and the paper's constants (granphon.paper)."""

import numpy as np
import pytest

import granphon as gp
from granphon import paper
from granphon.errors import GranphonError
from granphon.plotting import frequency_axis
from granphon.units import CYCLIC_UNITS, FREQUENCY_UNITS, convert_frequency, frequency_factor


def test_frequency_table_converts_rad_per_s():
    omega = np.array([0.0, 2 * np.pi * 1e3])
    np.testing.assert_allclose(convert_frequency(omega, "Hz"), [0.0, 1e3], rtol=1e-15)
    np.testing.assert_allclose(convert_frequency(omega, "kHz"), [0.0, 1.0], rtol=1e-15)
    np.testing.assert_allclose(convert_frequency(omega, "rad/s"), omega)
    assert frequency_factor("THz") == pytest.approx(1e-12 / (2 * np.pi), rel=1e-15)
    assert set(CYCLIC_UNITS) < set(FREQUENCY_UNITS)


def test_unknown_unit_names_the_valid_ones():
    with pytest.raises(GranphonError, match="rad/s, Hz, kHz, THz"):
        frequency_factor("MHz")
    with pytest.raises(GranphonError, match="use one of Hz, kHz, THz"):
        convert_frequency(1.0, "rad/s", CYCLIC_UNITS)
    with pytest.raises(GranphonError, match="normalized"):
        frequency_axis([1.0], "mHz")


def test_plots_and_band_structures_use_the_table(fcc_crystal):
    bs = fcc_crystal.band_structure("GX", 5)
    y, label = frequency_axis(bs.omega, "kHz")
    np.testing.assert_allclose(y, bs.omega * frequency_factor("kHz"))
    assert "kHz" in label
    np.testing.assert_allclose(bs.frequency, bs.omega / (2 * np.pi), rtol=1e-15)
    ase_bs = bs.to_ase("Hz")
    np.testing.assert_allclose(ase_bs.energies[0], np.sort(bs.frequency, axis=1), rtol=1e-15)
    with pytest.raises(GranphonError, match="unknown frequency unit"):
        bs.to_ase("eV")


def test_paper_constants_and_contact():
    assert (paper.DIAMETER, paper.DENSITY) == (2e-3, 2000.0)
    assert (paper.YOUNG, paper.POISSON, paper.STATIC_FORCE) == (69e9, 0.3, 2e-3)
    law = paper.paper_contact()
    assert law.k_n == pytest.approx(2.051e5, rel=1e-3)
    assert law.k_s == pytest.approx(1.689e5, rel=1e-3)
    assert gp.paper_glass is paper.paper_glass and gp.paper_crystal is paper.paper_crystal


@pytest.mark.parametrize("tag, rel", paper.ROLLING)
def test_paper_crystal_rolling_cases(tag, rel):
    c = gp.paper_crystal(rel=rel).contact
    a2 = paper.DIAMETER**2
    assert c.g_b == pytest.approx(rel * c.k_n * a2, rel=1e-15)
    assert c.g_t == pytest.approx(rel * c.k_s * a2, rel=1e-15)
    same = gp.paper_crystal(rel * c.k_n * a2, rel * c.k_s * a2).contact
    assert (same.g_b, same.g_t) == pytest.approx((c.g_b, c.g_t), rel=1e-15)


def test_paper_crystal_other_lattices_and_bad_input():
    hcp = gp.paper_crystal(lattice="hcp")
    assert hcp.n_beads == 2 and np.allclose(hcp.diameter, paper.DIAMETER)
    cubic = gp.fcc(paper.DIAMETER, paper.DENSITY, orientation="cubic")
    np.testing.assert_allclose(gp.paper_crystal(orientation="cubic").cell, cubic.cell)
    with pytest.raises(GranphonError, match="not both"):
        gp.paper_crystal(1e-3, rel=0.1)
    with pytest.raises(GranphonError, match="rel"):
        gp.paper_crystal(rel=-1.0)
    with pytest.raises(GranphonError, match="unknown lattice"):
        gp.paper_crystal(lattice="diamond")
