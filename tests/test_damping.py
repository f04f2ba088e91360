"""Damped contacts (issue 12): dashpots, the restitution law and the damping blocks.

Independent routes: the dashpot blocks equal the stiffness blocks of a crystal whose
springs have the dashpots' values (the same kinematics, built through the stiffness
path); the restitution law against the closed-form rebound of a damped linear oscillator
and against the Hertz contact stiffness written from the overlap.
"""

import dataclasses

import numpy as np
import pytest
from ase import Atoms
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.restitution import damping_ratio, restitution_eta_n
from granphon.walls import Wall

pytestmark = pytest.mark.filterwarnings("ignore::granphon.errors.MechanismWarning")

KN, KS = PAPER_LAW.k_n, PAPER_LAW.k_s
M = RHO * np.pi * A**3 / 6
ETA = dict(eta_n=0.03, eta_s=0.02, eta_b=2e-9, eta_t=1e-9)


def _fcc():
    return gp.fcc(A, RHO)


@pytest.mark.parametrize("name", ["eta_n", "eta_s", "eta_b", "eta_t"])
@pytest.mark.parametrize("value", [-1e-3, float("nan"), float("inf"), "soft"])
def test_bad_dashpots_are_refused(name, value):
    with pytest.raises(gp.GranphonError, match=name):
        gp.LinearContact(KN, KS, **{name: value})


@pytest.mark.parametrize("e", [0.0, -0.5, 1.2, float("nan"), "x"])
def test_restitution_outside_0_1_is_refused(e):
    with pytest.raises(gp.GranphonError, match="restitution"):
        gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=e)


def test_negative_tangential_damping_is_refused():
    with pytest.raises(gp.GranphonError, match="tangential_damping"):
        gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=0.9, tangential_damping=-1)


def test_with_rotational_keeps_the_dashpots():
    law = gp.LinearContact(KN, KS, **ETA).with_rotational(1e-3, 2e-3)
    assert (law.g_b, law.g_t) == (1e-3, 2e-3)
    assert (law.eta_n, law.eta_s, law.eta_b, law.eta_t) == tuple(ETA.values())
    assert law.damped and not PAPER_LAW.damped


def test_lossless_crystal_has_zero_damping(fcc_crystal):
    assert not fcc_crystal.damped
    assert not np.any(fcc_crystal.damping_onsite) and not np.any(fcc_crystal.damping_offsite)
    assert fcc_crystal.damping_offsite.shape == fcc_crystal.offsite.shape
    assert not np.any(fcc_crystal.damping_matrix(np.ones(3)))
    assert not np.any(fcc_crystal.contacts.eta_n)


def test_contacts_without_dashpots_default_to_zeros(fcc_crystal):
    c = fcc_crystal.contacts
    names = [f.name for f in dataclasses.fields(c)][:12]
    plain = type(c)(*(getattr(c, n) for n in names))
    for name in ("eta_n", "eta_s", "eta_b", "eta_t"):
        assert getattr(plain, name).shape == (len(c),) and not np.any(getattr(plain, name))


def test_damping_blocks_are_the_stiffness_blocks_of_the_dashpots():
    """A dashpot is a spring acting on velocities: same kinematics, so the damping
    blocks of law (k, eta) equal the stiffness blocks of a law with k := eta."""
    damped = gp.GranularCrystal(_fcc(), gp.LinearContact(KN, KS, 1e-3, 2e-3, **ETA))
    as_springs = gp.GranularCrystal(_fcc(), gp.LinearContact(*ETA.values()))
    np.testing.assert_allclose(damped.damping_onsite, as_springs.onsite, rtol=1e-14)
    np.testing.assert_allclose(damped.damping_offsite, as_springs.offsite, rtol=1e-14)
    k = np.random.default_rng(2).normal(size=(4, 3)) @ damped.reciprocal_cell
    np.testing.assert_allclose(
        damped.damping_matrix(k), as_springs.dynamical_matrix(k), rtol=1e-12, atol=1e-12 * 1e6
    )
    # the spring path is untouched by the dashpots
    np.testing.assert_array_equal(
        damped.onsite, gp.GranularCrystal(_fcc(), gp.LinearContact(KN, KS, 1e-3, 2e-3)).onsite
    )


def test_damping_matrix_is_hermitian_and_dissipative():
    crystal = gp.GranularCrystal(_fcc(), gp.LinearContact(KN, KS, **ETA))
    k = np.random.default_rng(3).normal(size=(6, 3)) @ crystal.reciprocal_cell
    C = crystal.damping_matrix(k)
    np.testing.assert_allclose(C, np.conj(np.swapaxes(C, -1, -2)), atol=1e-12 * np.abs(C).max())
    assert np.linalg.eigvalsh(C).min() > -1e-10 * np.abs(C).max()
    assert crystal.damped


def test_hooke_restitution_rebounds_with_e():
    """A linear oscillator with eta = 2 zeta sqrt(m k) leaves contact after half a
    damped period with velocity ratio exp(-pi zeta / sqrt(1 - zeta^2))."""
    for e in (0.3, 0.7, 0.95):
        zeta = damping_ratio(e)
        np.testing.assert_allclose(np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), e, rtol=1e-12)
        eta = restitution_eta_n(e, KN, M, M, model="hooke")
        np.testing.assert_allclose(eta, 2 * zeta * np.sqrt(M / 2 * KN), rtol=1e-12)
    assert damping_ratio(1.0) == 0.0


def test_hertz_restitution_dashpots_match_lammps_formula():
    """LAMMPS coeff_restitution (Hertz): eta_n = -2 sqrt(5/6) ln e / sqrt(pi^2 + ln^2 e)
    sqrt(S_n m*) with S_n = 2 E* sqrt(R* delta_0) written from the static overlap, and
    eta_s = x_gamma_t eta_n; on a wall m* = m (infinite wall mass), R* = r."""
    e = 0.9
    law = gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=e, tangential_damping=0.5)
    crystal = gp.GranularCrystal(_fcc(), law)
    estar = 69e9 / (2 * (1 - 0.3**2))
    s_n = 2 * estar * np.sqrt(A / 4 * law.overlap(A))
    beta = np.log(e) / np.sqrt(np.log(e) ** 2 + np.pi**2)
    eta_n = -2 * np.sqrt(5 / 6) * beta * np.sqrt(s_n * M / 2)
    np.testing.assert_allclose(crystal.contacts.eta_n, eta_n, rtol=1e-10)
    np.testing.assert_allclose(crystal.contacts.eta_s, 0.5 * eta_n, rtol=1e-10)
    assert not np.any(crystal.contacts.eta_b) and not np.any(crystal.contacts.eta_t)
    # one bead on a flat: R* = r, m* = m
    atoms = Atoms("X", positions=[[0, 0, 0]], cell=np.diag([3 * A] * 3))
    atoms.pbc = (True, True, False)
    bead = gp.GranularCrystal(
        gp.make_packing(atoms, diameter=A, density=RHO),
        law,
        walls=[Wall((0, 0, -A / 2), (0, 0, 1))],
    )
    delta = (3 * 2e-3 / (4 * estar * np.sqrt(A / 2))) ** (2 / 3)
    s_wall = 2 * estar * np.sqrt(A / 2 * delta)
    np.testing.assert_allclose(
        bead.wall_contacts.eta_n, -2 * np.sqrt(5 / 6) * beta * np.sqrt(s_wall * M), rtol=1e-10
    )
    lossless = gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=1.0)
    assert not gp.GranularCrystal(_fcc(), lossless).damped
