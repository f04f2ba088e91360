"""The shared excitation vocabulary (granphon.simulate.excitation)."""

import numpy as np
import pytest

import granphon as gp
from granphon.simulate import EXCITATIONS, initial_state, layered_supercell, resolve_excitation

# the LAMMPS names of the kicks for propagation along x (t1 = y, t2 = z)
ALONG_X = {"L": "vx", "T": "vy", "T2": "vz", "R": "wx", "RT": "wz"}
CARTESIAN = ("vx", "vy", "vz", "wx", "wy", "wz")


def test_vocabulary_is_the_five_kicks():
    assert list(EXCITATIONS) == ["L", "T", "T2", "R", "RT"]


@pytest.mark.parametrize("name", sorted(ALONG_X))
def test_kick_along_x_is_the_lammps_component(name):
    exc = resolve_excitation(name.lower())
    assert exc.name == name
    vec = exc.vector(np.eye(3))
    assert np.flatnonzero(vec).tolist() == [CARTESIAN.index(ALONG_X[name])]
    assert CARTESIAN[exc.index] == ALONG_X[name]
    assert exc.rotational == ALONG_X[name].startswith("w")


@pytest.mark.parametrize("bad", ["S", "", 3, None])
def test_unknown_excitation_names_the_valid_ones(bad):
    with pytest.raises(gp.GranphonError, match="unknown excitation.*'T2'.*'RT'"):
        resolve_excitation(bad)


@pytest.mark.parametrize("name", sorted(ALONG_X))
def test_initial_state_kicks_the_second_layer_on_its_component(fcc_crystal, name):
    sc = layered_supercell(fcc_crystal, 8, (2, 2))
    q0, v0 = initial_state(name, sc, amplitude=2e-5, omega_max=1e5)
    i = CARTESIAN.index(ALONG_X[name])
    kicked = v0[sc.layer == 1]
    assert np.all(kicked[:, i] > 0)
    assert np.count_nonzero(v0) == np.count_nonzero(kicked[:, i])
    if i < 3:
        assert np.all(kicked[:, i] == 2e-5) and not np.any(q0)
    else:  # contact-point speed = amplitude, rotation angle = spin / omega_max
        radius = fcc_crystal.diameter[0] / 2
        np.testing.assert_allclose(kicked[:, i] * radius, 2e-5)
        np.testing.assert_allclose(q0[sc.layer == 1][:, i], kicked[:, i] / 1e5)
