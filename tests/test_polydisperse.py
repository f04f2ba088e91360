"""Polydisperse packings: diameters of a given relative spread, positions unchanged."""

import numpy as np
import pytest
from conftest import RHO, A

import granphon as gp
from granphon.build import polydisperse
from granphon.polydisperse import MAX_SPREAD


@pytest.fixture(scope="module")
def lattice():
    return gp.fcc(A, RHO).repeat((30, 30, 30))  # 27000 beads: moments to ~1 %


@pytest.mark.parametrize("distribution", ["normal", "lognormal", "uniform"])
def test_mean_and_relative_spread(lattice, distribution):
    spread = 0.05
    d = polydisperse(lattice, spread, distribution, seed=1).arrays["diameter"]
    n = len(d)
    # sampling errors of the mean and the standard deviation: ~ 1/sqrt(n)
    assert abs(d.mean() / A - 1) < 5 * spread / np.sqrt(n)
    assert abs(d.std() / A / spread - 1) < 5 / np.sqrt(2 * n) + 0.02 * (distribution == "normal")
    assert np.all(d > 0)


def test_positions_cell_and_density_unchanged(lattice):
    out = polydisperse(lattice, 1e-4, seed=2)
    assert np.array_equal(out.positions, lattice.positions)
    assert np.array_equal(out.cell, lattice.cell)
    assert np.array_equal(out.arrays["density"], lattice.arrays["density"])
    assert np.array_equal(lattice.arrays["diameter"], np.full(len(lattice), A))  # not in place


def test_same_seed_same_diameters_and_zero_spread_is_the_lattice(lattice):
    one = polydisperse(lattice, 1e-3, "lognormal", seed=7).arrays["diameter"]
    two = polydisperse(lattice, 1e-3, "lognormal", seed=np.random.default_rng(7))
    assert np.array_equal(one, two.arrays["diameter"])
    assert not np.array_equal(
        one, polydisperse(lattice, 1e-3, "lognormal", seed=8).arrays["diameter"]
    )
    assert np.array_equal(polydisperse(lattice, 0.0).arrays["diameter"], lattice.arrays["diameter"])


def test_largest_spread_never_gives_a_non_positive_diameter(lattice):
    for distribution in ("normal", "uniform", "lognormal"):
        d = polydisperse(lattice, MAX_SPREAD * 0.999, distribution, seed=3).arrays["diameter"]
        assert d.min() > 0.05 * A


def test_normal_draws_are_truncated_at_three_sigma(lattice):
    d = polydisperse(lattice, 0.1, "normal", seed=4).arrays["diameter"]
    xi = (d / A - 1) / 0.1
    assert np.abs(xi).max() <= 3.0 / 0.98658 + 1e-9


@pytest.mark.parametrize("spread", [-1e-3, float("nan"), float("inf"), 0.3, 1.0, "big", None])
def test_bad_spread_is_refused(spread):
    with pytest.raises(gp.GranphonError, match="spread"):
        polydisperse(gp.fcc(A, RHO), spread)


def test_bad_distribution_and_packing_are_refused():
    with pytest.raises(gp.GranphonError, match="distribution"):
        polydisperse(gp.fcc(A, RHO), 1e-3, "gamma")
    with pytest.raises(gp.GranphonError, match="ase.Atoms"):
        polydisperse("fcc", 1e-3)
