"""Mechanisms: zero-frequency branches at k != 0 are found, counted and explained."""

import numpy as np
from ase import Atoms
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.mechanisms import network_span, zero_mode_report


def tetragonal(c_over_a=1.0, b_over_a=1.0):
    atoms = Atoms("C", positions=[[0, 0, 0]], cell=[A, b_over_a * A, c_over_a * A], pbc=True)
    return gp.make_packing(atoms, diameter=A, density=RHO)


def test_paper_crystal_has_no_mechanism(fcc_crystal):
    report = zero_mode_report(fcc_crystal)
    assert report.ok and report.n_zero == 0
    assert network_span(fcc_crystal) == (1, 3)


def test_frictionless_beads_rotate_freely():
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), gp.LinearContact(PAPER_LAW.k_n, 0.0))
    report = zero_mode_report(crystal)
    assert report.n_zero == 3
    assert report.rotational > 0.999
    assert "k_s = 0" in report.message()
    # the general solver agrees: three zero branches at an arbitrary k
    omega = crystal.omega(np.array([310.0, -170.0, 520.0]))
    assert np.sum(omega < 1e-6 * omega.max()) == 3


def test_twisting_and_rolling_resistance_remove_frictionless_mechanism():
    law = gp.LinearContact(PAPER_LAW.k_n, 0.0, 1e-3, 1e-3)
    assert zero_mode_report(gp.GranularCrystal(gp.fcc(A, RHO), law)).ok


def test_layers_that_do_not_touch():
    """Square layers 1.5 a apart: the network spans two directions; waves along the
    stacking axis have three zero frequencies (each layer moves rigidly)."""
    crystal = gp.GranularCrystal(tetragonal(1.5), gp.LinearContact(1e5, 1e5))
    assert network_span(crystal) == (1, 2)
    report = zero_mode_report(crystal)
    assert not report.ok
    assert "2 of 3 periodic directions" in report.message()
    omega = crystal.omega(np.array([0, 0, 400.0]))
    assert np.sum(omega < 1e-9 * omega.max()) == 3


def test_chains_that_do_not_touch():
    crystal = gp.GranularCrystal(tetragonal(1.5, 1.5), gp.LinearContact(1e5, 1e5))
    assert network_span(crystal) == (1, 1)
    report = zero_mode_report(crystal)
    assert report.n_zero >= 1
    assert "fewer than 3 contacts" in report.message()


def test_two_separate_layers_in_one_cell_are_two_parts():
    cell = np.diag([A, A, 3 * A])
    atoms = Atoms("C2", positions=[[0, 0, 0], [A / 2, A / 2, 1.5 * A]], cell=cell, pbc=True)
    crystal = gp.GranularCrystal(gp.make_packing(atoms, diameter=A, density=RHO), PAPER_LAW)
    assert network_span(crystal) == (2, 2)
    assert "2 separate part(s)" in zero_mode_report(crystal).message()
