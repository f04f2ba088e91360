"""The long-wave limit on the whole null space of D(0): gear modes included.

Independent route: the slopes omega(q n) / q of the general solver at small q.
"""

import numpy as np
import pytest
from ase import Atoms
from ase.build import bulk
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.longwave import long_wave_branches, zero_modes


def diamond_crystal(law=PAPER_LAW):
    atoms = gp.make_packing(bulk("C", "diamond", a=4 * A / np.sqrt(3)), diameter=A, density=RHO)
    return gp.GranularCrystal(atoms, law)


def rocksalt_crystal(d1=2e-3, d2=1e-3, law=None):
    a = (d1 + d2) / 2  # centre distance of touching unlike beads
    cell = np.array([[0, a, a], [a, 0, a], [a, a, 0]])
    atoms = Atoms("NaCl", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
    atoms = gp.make_packing(atoms, diameter=np.array([d1, d2]), density=RHO)
    return gp.GranularCrystal(atoms, law or gp.HertzMindlin(69e9, 0.3, 2e-3))


def slopes(crystal, n, qa=4e-3):
    """omega(q n)/q at q and q/2, Richardson-extrapolated to q -> 0 (error O(q^4))."""
    n = np.asarray(n, float) / np.linalg.norm(n)
    n0 = zero_modes(crystal).shape[1]
    s1, s2 = (np.sort(crystal.omega(q / A * n))[:n0] / (q / A) for q in (qa, qa / 2))
    return (4 * s2 - s1) / 3


@pytest.mark.parametrize("direction", [(0.3, -0.5, 0.8), (1, 0, 0), (1, 1, 1)])
def test_diamond_gear_modes_give_six_long_wave_branches(direction):
    crystal = diamond_crystal()
    lw = long_wave_branches(crystal, direction)
    assert lw.n_zero == 6
    # along symmetry axes some gear branches start quadratically (zero slope)
    ref = slopes(crystal, direction)
    np.testing.assert_allclose(lw.speed, ref, rtol=1e-6, atol=1e-5 * ref.max())
    # three branches mainly rotational (gear), three mainly translational
    assert np.sum(lw.translational >= 0.5) >= 2
    assert np.sum(lw.translational < 0.5) >= 2


def test_rocksalt_two_sizes_gear_modes():
    crystal = rocksalt_crystal()
    lw = long_wave_branches(crystal, (0.2, 0.5, -0.7))
    assert lw.n_zero == 6
    np.testing.assert_allclose(lw.speed, slopes(crystal, (0.2, 0.5, -0.7)), rtol=1e-6)
    assert np.all(lw.speed > 0)


def test_gear_mode_counter_rotates_touching_beads():
    """The extra zero modes at Gamma: r_1 w_1 = -r_2 w_2 (no contact slides)."""
    crystal = rocksalt_crystal(2e-3, 1e-3)
    P = zero_modes(crystal)
    assert P.shape[1] == 6
    amp = (P / np.sqrt(crystal.mass_vector)[:, None]).reshape(2, 6, 6)  # bead, dof, mode
    rot = amp[:, 3:, :]  # rotations of each bead
    r = crystal.diameter / 2
    # in the rotational part of the null space, r1 w1 + r2 w2 vanishes
    rotational = np.linalg.norm(rot, axis=(0, 1)) > 1e-6 * np.linalg.norm(amp, axis=(0, 1))
    gear = r[0] * rot[0][:, rotational] + r[1] * rot[1][:, rotational]
    assert np.abs(gear).max() < 1e-8 * np.abs(rot).max() * r.max()


def test_rolling_resistance_lifts_gear_modes():
    law = gp.LinearContact(PAPER_LAW.k_n, PAPER_LAW.k_s, 0.1 * PAPER_LAW.k_n * A**2, 0.0)
    crystal = diamond_crystal(law)
    lw = long_wave_branches(crystal, (0.3, -0.5, 0.8))
    assert lw.n_zero == 3
    assert list(lw.labels).count("L") == 1


@pytest.mark.parametrize("name", ["fcc", "hcp", "bcc", "sc"])
def test_ordinary_crystals_have_three_acoustic_branches(name):
    crystal = gp.GranularCrystal(gp.lattice(name, A, RHO), PAPER_LAW)
    n = (0.3, -0.5, 0.8)
    lw = long_wave_branches(crystal, n)
    assert lw.n_zero == 3
    assert np.all(lw.translational > 0.99)
    np.testing.assert_allclose(lw.speed, slopes(crystal, n), rtol=1e-6)


def test_fcc_x_speeds_equal_the_paper_closed_forms():
    """c_L = a sqrt((k_n + k_s)/m), c_TR = a sqrt((k_n + k_s)/(2 m)) (eqdispdiscL/TR),
    written here from the stiffnesses, not from granphon's output."""
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW)
    m = RHO * np.pi * A**3 / 6
    k = PAPER_LAW.k_n + PAPER_LAW.k_s
    lw = long_wave_branches(crystal, (1, 0, 0))
    np.testing.assert_allclose(lw.speed, A * np.sqrt(k / m) * np.array([0.5**0.5, 0.5**0.5, 1]))
    assert list(lw.labels) == ["TR", "TR", "L"]


def test_direction_must_be_one_nonzero_vector():
    crystal = diamond_crystal()
    with pytest.raises(gp.GranphonError, match="non-zero"):
        long_wave_branches(crystal, (0, 0, 0))
    with pytest.raises(gp.GranphonError, match="one 3-vector"):
        long_wave_branches(crystal, np.ones((2, 3)))
