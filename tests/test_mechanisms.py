"""Mechanisms: zero-frequency branches at k != 0 are found, counted and explained."""

import numpy as np
import pytest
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
    with pytest.warns(gp.MechanismWarning, match="3 zero-frequency branch.*k_s = 0"):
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
    with pytest.warns(gp.MechanismWarning, match="2 of 3 periodic directions"):
        crystal = gp.GranularCrystal(tetragonal(1.5), gp.LinearContact(1e5, 1e5))
    assert network_span(crystal) == (1, 2)
    report = zero_mode_report(crystal)
    assert not report.ok
    assert "2 of 3 periodic directions" in report.message()
    omega = crystal.omega(np.array([0, 0, 400.0]))
    assert np.sum(omega < 1e-9 * omega.max()) == 3


def test_chains_that_do_not_touch():
    with pytest.warns(gp.MechanismWarning, match="fewer than 3 contacts"):
        crystal = gp.GranularCrystal(tetragonal(1.5, 1.5), gp.LinearContact(1e5, 1e5))
    assert network_span(crystal) == (1, 1)
    report = zero_mode_report(crystal)
    assert report.n_zero >= 1
    assert "fewer than 3 contacts" in report.message()


def test_two_separate_layers_in_one_cell_are_two_parts():
    cell = np.diag([A, A, 3 * A])
    atoms = Atoms("C2", positions=[[0, 0, 0], [A / 2, A / 2, 1.5 * A]], cell=cell, pbc=True)
    with pytest.warns(gp.MechanismWarning, match="2 separate part"):
        crystal = gp.GranularCrystal(gp.make_packing(atoms, diameter=A, density=RHO), PAPER_LAW)
    assert network_span(crystal) == (2, 2)
    assert "2 separate part(s)" in zero_mode_report(crystal).message()


# --- the warning when a crystal is built, and the convenience (issue 9) ------------------
def test_bead_held_by_one_contact_warns_when_the_crystal_is_built():
    """Simple cubic big beads plus a small bead touching one of them along the cube
    diagonal: held by one contact, it rolls on its partner and spins about the normal
    (3 zero branches at every k, the general solver's count below), and the builder
    says so."""
    d_small = 0.4 * A
    x = (A + d_small) / 2 / np.sqrt(3)  # contact with the big bead at the origin only
    atoms = Atoms("C2", positions=[[0, 0, 0], [x, x, x]], cell=np.eye(3) * A, pbc=True)
    atoms = gp.make_packing(atoms, diameter=[A, d_small], density=RHO)
    with pytest.warns(gp.MechanismWarning, match=r"3 zero-frequency branch\(es\).*bead\(s\) \[1\]"):
        crystal = gp.GranularCrystal(atoms, PAPER_LAW)
    omega = crystal.omega(np.array([310.0, -170.0, 520.0]))
    assert np.sum(omega < 1e-6 * omega.max()) == 3
    report = crystal.zero_mode_report()
    assert report.n_zero == 3 and report.beads.tolist() == [1]


def test_paper_crystals_build_silently(recwarn):
    gp.paper_crystal()
    gp.paper_crystal(rel=0.1)
    gp.GranularCrystal(gp.hcp(A, RHO), PAPER_LAW)
    assert not [w for w in recwarn if issubclass(w.category, gp.MechanismWarning)]


def test_large_crystals_skip_the_check(recwarn):
    """Above CHECK_MAX_BEADS beads the check is skipped (documented)."""
    from granphon.mechanisms import CHECK_MAX_BEADS

    frictionless = gp.LinearContact(PAPER_LAW.k_n, 0.0)
    atoms = gp.fcc(A, RHO).repeat((6, 6, 6))
    assert len(atoms) > CHECK_MAX_BEADS
    gp.GranularCrystal(atoms, frictionless)
    assert not [w for w in recwarn if issubclass(w.category, gp.MechanismWarning)]
