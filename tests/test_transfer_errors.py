"""Bad input to complex_k and transmission: a GranphonError naming the fix."""

import numpy as np
import pytest

import granphon as gp
from granphon import GranphonError


@pytest.fixture(scope="module")
def fcc():
    return gp.paper_crystal()


def test_complex_k_direction_not_normal_to_lattice_planes(fcc):
    with pytest.raises(GranphonError, match="not normal to a lattice plane.*choose a direction"):
        fcc.complex_k(1e5, (1.0, np.pi, 0.0))
    with pytest.raises(GranphonError, match="direction must be a finite non-zero"):
        fcc.complex_k(1e5, (0, 0, 0))
    with pytest.raises(GranphonError, match="not normal to a lattice plane"):
        gp.transmission(fcc, (1.0, 0.1234567, 0.0), 5, 1e5)


@pytest.mark.parametrize("omega", [0.0, -1e5, np.nan, np.inf, [1e5, 0.0], [], "fast", [[1e5]]])
def test_bad_frequencies(fcc, omega):
    with pytest.raises(GranphonError, match="omega must be"):
        fcc.complex_k(omega)
    with pytest.raises(GranphonError, match="omega must be"):
        gp.transmission(fcc, (1, 0, 0), 5, omega)


@pytest.mark.parametrize("n_layers", [0, -3, 2.5, "ten", None])
def test_bad_layer_count(fcc, n_layers):
    with pytest.raises(GranphonError, match="n_layers must be an integer >= 1"):
        gp.transmission(fcc, (1, 0, 0), n_layers, 1e5)


@pytest.mark.parametrize("excitation", ["X", "l", [0] * 6, [1, 0, 0], [np.nan] * 6, "LT"])
def test_bad_excitation(fcc, excitation):
    with pytest.raises(GranphonError, match="excitation"):
        gp.transmission(fcc, (1, 0, 0), 5, 1e5, excitation)


@pytest.mark.parametrize("leads", ["free", "absorbing", None, 3])
def test_unknown_leads(fcc, leads):
    with pytest.raises(GranphonError, match="unknown leads.*'semi-infinite', 'rigid-free'"):
        gp.transmission(fcc, (1, 0, 0), 5, 1e5, leads=leads)


def test_unknown_method(fcc):
    with pytest.raises(GranphonError, match="unknown method"):
        gp.transmission(fcc, (1, 0, 0), 5, 1e5, method="lu")


def test_k_par_must_lie_in_the_layers(fcc):
    with pytest.raises(GranphonError, match="k_par .* component .* along the direction"):
        fcc.complex_k(1e5, (1, 0, 0), k_par=(100.0, 0, 0))
    with pytest.raises(GranphonError, match="k_par must be one Cartesian 3-vector"):
        fcc.complex_k(1e5, (1, 0, 0), k_par=[[0, 1.0, 0], [0, 2.0, 0]])
    with pytest.raises(GranphonError, match="complex components"):
        fcc.complex_k(1e5, (1, 0, 0), k_par=(0, 1j, 0))
