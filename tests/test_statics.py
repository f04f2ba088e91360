"""Static equilibrium of Hertz packings (granphon.statics), checked by independent routes:
finite differences of the energy, the closed-form affine compression of a lattice, the
virial, and the force balance itself."""

import numpy as np
import pytest
from ase.build import make_supercell
from conftest import RHO, A

import granphon as gp
from granphon import statics
from granphon.build import polydisperse
from granphon.hertz_network import enthalpy_gradient, hessian, make_network
from granphon.statics import pressure_for_force, relax

LAW = gp.paper_glass()  # E = 69 GPa, nu = 0.3; 2 mN


def conventional(n: int):
    """n x n x n conventional FCC cubes of the paper's beads (4 n^3 beads)."""
    primitive = gp.fcc(A, RHO, orientation="cubic")
    return make_supercell(primitive, np.array([[-1, 1, 1], [1, -1, 1], [1, 1, -1]])).repeat(n)


@pytest.fixture(scope="module")
def fcc108():
    return conventional(3)


@pytest.fixture(scope="module")
def paper_pressure(fcc108):
    return pressure_for_force(fcc108, LAW)


@pytest.fixture(scope="module")
def pinned_1e4(fcc108, paper_pressure):
    atoms = polydisperse(fcc108, 1e-4, seed=3)
    return atoms, relax(atoms, LAW, paper_pressure, rattlers="pin")


def net_forces(eq):
    """Net contact force on every bead (N), from the contact table and the packing alone."""
    c, atoms = eq.contacts, eq.atoms
    D = atoms.positions[c["j"]] + c["shift"] @ np.asarray(atoms.cell) - atoms.positions[c["i"]]
    fn = c["force"][:, None] * D / np.linalg.norm(D, axis=1, keepdims=True)
    out = np.zeros((len(atoms), 3))
    np.add.at(out, c["j"], fn)
    np.add.at(out, c["i"], -fn)
    return out


def check_balance(eq, beads=None, tol=1e-9):
    f = np.linalg.norm(net_forces(eq), axis=1)
    f = f if beads is None else f[beads]
    assert f.max() < tol * eq.contacts["force"].mean()


def check_table(eq):
    """The table's overlaps and forces follow from the packing and the Hertz law."""
    c, atoms = eq.contacts, eq.atoms
    D = atoms.positions[c["j"]] + c["shift"] @ np.asarray(atoms.cell) - atoms.positions[c["i"]]
    r = atoms.arrays["diameter"] / 2
    overlap = r[c["i"]] + r[c["j"]] - np.linalg.norm(D, axis=1)
    assert np.allclose(overlap, c["overlap"], rtol=1e-6, atol=0)
    r_eff = r[c["i"]] * r[c["j"]] / (r[c["i"]] + r[c["j"]])
    hertz = 4 / 3 * LAW.effective_modulus * np.sqrt(r_eff) * c["overlap"] ** 1.5
    assert np.allclose(c["force"], hertz, rtol=1e-12)
    assert np.allclose(c["k_n"], (6 * c["force"] * LAW.effective_modulus**2 * r_eff) ** (1 / 3))


# --- the derivatives the minimiser uses ---------------------------------------------------
@pytest.fixture(scope="module")
def random_state():
    atoms = polydisperse(conventional(1).repeat(2), 1e-4, seed=1)  # 32 beads
    r = atoms.arrays["diameter"] / 2
    net = make_network(atoms.positions, np.array(atoms.cell), r, LAW.effective_modulus, 2e-4)
    rng = np.random.default_rng(0)
    u = rng.normal(0, 2e-8, (len(atoms), 3))
    eps = rng.normal(0, 3e-6, 6) - 1e-5 * np.r_[1, 1, 1, 0, 0, 0]
    return net, u, eps, 1400.0


def test_gradient_is_the_finite_difference_of_the_enthalpy(random_state):
    net, u, eps, p = random_state
    _, gu, ge = enthalpy_gradient(net, u, eps, p)
    h_u, h_e = 1e-12, 1e-9
    for b, a in [(0, 0), (5, 1), (17, 2), (31, 0)]:
        up, um = u.copy(), u.copy()
        up[b, a] += h_u
        um[b, a] -= h_u
        fd = (enthalpy_gradient(net, up, eps, p)[0] - enthalpy_gradient(net, um, eps, p)[0]) / (
            2 * h_u
        )
        assert fd == pytest.approx(gu[b, a], rel=1e-5, abs=1e-6 * np.abs(gu).max())
    for k in range(6):
        ep, em = eps.copy(), eps.copy()
        ep[k] += h_e
        em[k] -= h_e
        fd = (enthalpy_gradient(net, u, ep, p)[0] - enthalpy_gradient(net, u, em, p)[0]) / (2 * h_e)
        assert fd == pytest.approx(ge[k], rel=1e-5, abs=1e-6 * np.abs(ge).max())


def test_hessian_is_the_finite_difference_of_the_gradient(random_state):
    net, u, eps, p = random_state
    H = hessian(net, u, eps, p).toarray()
    n3 = u.size
    x = np.concatenate([u.ravel(), eps])

    def grad(x):
        _, gu, ge = enthalpy_gradient(net, x[:n3].reshape(-1, 3), x[n3:], p)
        return np.concatenate([gu.ravel(), ge])

    fd = np.zeros_like(H)
    for q in range(len(x)):
        h = 1e-13 if q < n3 else 1e-10
        xp, xm = x.copy(), x.copy()
        xp[q] += h
        xm[q] -= h
        fd[:, q] = (grad(xp) - grad(xm)) / (2 * h)
    for block in (np.s_[:n3, :n3], np.s_[:n3, n3:], np.s_[n3:, n3:]):
        assert np.abs(fd[block] - H[block]).max() < 1e-5 * np.abs(H[block]).max()
    assert np.allclose(H, H.T, rtol=0, atol=1e-14 * np.abs(H).max())


# --- the ordered crystal: closed forms ----------------------------------------------------
def test_pressure_for_the_paper_force_is_the_fcc_virial(fcc108, paper_pressure):
    # FCC, every contact at f: p = (1/3V) sum f |D| = 2 sqrt2 f / (a - delta_0)^2
    delta = LAW.overlap(A)
    assert paper_pressure == pytest.approx(2 * np.sqrt(2) * 2e-3 / (A - delta) ** 2, rel=1e-12)
    assert pressure_for_force(fcc108, LAW, 4e-3) > paper_pressure


def test_spread_zero_reproduces_the_crystal_contact_forces(fcc108, paper_pressure):
    eq = relax(fcc108, LAW, paper_pressure)
    c = eq.contacts
    assert len(c["i"]) == 6 * len(fcc108) and len(eq.rattlers) == 0
    assert np.allclose(c["force"], 2e-3, rtol=1e-9)
    assert np.allclose(c["overlap"], LAW.overlap(A), rtol=1e-9)
    assert np.allclose(c["k_n"], gp.paper.paper_contact().k_n, rtol=1e-9)
    assert np.allclose(
        eq.pressure_tensor, paper_pressure * np.eye(3), rtol=0, atol=1e-8 * paper_pressure
    )
    check_balance(eq)
    check_table(eq)


def test_crystal_of_the_ordered_equilibrium_has_the_paper_bands():
    eq = relax(gp.fcc(A, RHO), LAW, pressure_for_force(gp.fcc(A, RHO), LAW))
    k = np.random.default_rng(3).uniform(-1, 1, (12, 3)) * np.pi / A
    paper = gp.paper_crystal(rel=0.1).omega(k)
    for prestress in (False, True):
        crystal = eq.crystal(g_b_rel=0.1, g_t_rel=0.1, prestress=prestress)
        # the equilibrium's contacts are shorter by the overlap (7e-6 of a diameter) and
        # carry their force: both change the bands by a few 1e-6
        assert np.allclose(crystal.omega(k), paper, rtol=1e-4, atol=1e-4 * paper.max())


# --- polydisperse packings: the force balance ----------------------------------------------
@pytest.mark.parametrize("rattlers", ["keep", "pin", "remove"])
def test_balance_under_pressure_spread_1e5(fcc108, paper_pressure, rattlers):
    eq = relax(polydisperse(fcc108, 1e-5, seed=3), LAW, paper_pressure, rattlers=rattlers)
    balanced = np.setdiff1d(np.arange(len(eq.atoms)), eq.rattlers) if rattlers == "pin" else None
    check_balance(eq, balanced)
    assert eq.balance < 1e-9
    assert np.allclose(
        eq.pressure_tensor, paper_pressure * np.eye(3), rtol=0, atol=1e-8 * paper_pressure
    )
    check_table(eq)
    assert len(eq.atoms) == len(fcc108) - (len(eq.rattlers) if rattlers == "remove" else 0)


def test_balance_in_a_fixed_cell_spread_1e5(fcc108):
    compressed = polydisperse(fcc108, 1e-5, seed=4)
    compressed.set_cell(np.asarray(fcc108.cell) * (1 - 1e-5), scale_atoms=True)
    eq = relax(compressed, LAW)
    check_balance(eq)
    assert np.array_equal(eq.atoms.cell, compressed.cell)
    check_table(eq)


def test_balance_under_pressure_spread_1e4_pinned(pinned_1e4, paper_pressure):
    _, eq = pinned_1e4
    p = paper_pressure
    held = np.setdiff1d(np.arange(len(eq.atoms)), eq.rattlers)
    check_balance(eq, held)
    assert np.allclose(eq.pressure_tensor, p * np.eye(3), rtol=0, atol=1e-8 * p)
    assert len(eq.rattlers) > 0


def test_balance_under_pressure_spread_1e4_rattlers_removed(fcc108, paper_pressure):
    p = paper_pressure
    eq = relax(polydisperse(fcc108, 1e-4, seed=3), LAW, p, rattlers="remove")
    check_balance(eq)
    assert np.allclose(eq.pressure_tensor, p * np.eye(3), rtol=0, atol=1e-8 * p)
    # every bead left has at least four compressed contacts; the rattlers are gone
    count = np.bincount(np.r_[eq.contacts["i"], eq.contacts["j"]], minlength=len(eq.atoms))
    assert count.min() >= 4 and len(eq.rattlers) > 0
    assert len(eq.beads) + len(eq.rattlers) == len(fcc108)
    assert not np.isin(eq.rattlers, eq.beads).any()


def affine_closed(atoms, eq, lattice):
    """Lattice contacts that still overlap if the cell had deformed affinely (the
    relaxed cell's isotropic stretch), and the same count from the normal law of
    ``r_i + r_j`` (independent draws, standard deviation ``a spread / sqrt2``)."""
    shrink = 1 - (eq.atoms.get_volume() / atoms.get_volume()) ** (1 / 3)
    r = atoms.arrays["diameter"] / 2
    i, j = lattice.contacts["i"], lattice.contacts["j"]
    return int(np.sum(r[i] + r[j] - (1 - shrink) * A > 0)), shrink


def test_contacts_open_as_the_geometric_estimate_says(fcc108, paper_pressure, pinned_1e4):
    """Spread 1e-5 (1.4 static overlaps): the contacts that stay closed are those the
    affine deformation of the cell leaves overlapping, to 10 %.  Spread 1e-4 (14
    overlaps): half the contacts open, the cell expands (large beads push it open), and
    the relaxation closes twice as many contacts as the affine estimate."""
    from scipy.stats import norm

    lattice = relax(fcc108, LAW, paper_pressure)  # the 6 contacts per bead of the crystal
    n = len(lattice.contacts["i"])
    atoms = polydisperse(fcc108, 1e-5, seed=3)
    eq = relax(atoms, LAW, paper_pressure, rattlers="pin")
    estimate, shrink = affine_closed(atoms, eq, lattice)
    assert abs(len(eq.contacts["i"]) - estimate) < 0.1 * n
    assert estimate == pytest.approx(n * norm.cdf(shrink * np.sqrt(2) / 1e-5), rel=0.1)
    atoms, eq = pinned_1e4
    estimate, shrink = affine_closed(atoms, eq, lattice)
    closed = len(eq.contacts["i"])
    assert 0.3 < 1 - closed / n < 0.7 and shrink < 0
    assert 1.3 * estimate < closed < 3 * estimate


# --- bad input ----------------------------------------------------------------------------
def test_bad_input_is_refused():
    fcc = gp.fcc(A, RHO)
    with pytest.raises(gp.GranphonError, match="HertzMindlin"):
        relax(fcc, gp.paper.paper_contact(), 1e3)
    for p in (-1.0, 0.0, float("nan"), "high"):
        with pytest.raises(gp.GranphonError, match="pressure"):
            relax(fcc, LAW, p)
    with pytest.raises(gp.GranphonError, match="rattlers"):
        relax(fcc, LAW, 1e3, rattlers="drop")
    with pytest.raises(gp.GranphonError, match="3D-periodic"):
        relax(gp.build.monolayer("square", A, RHO), LAW, 1e3)
    with pytest.raises(gp.GranphonError, match="overlap"):
        relax(fcc, LAW)  # a touching lattice in a fixed cell: nothing holds the beads
    with pytest.raises(gp.GranphonError, match="HertzMindlin"):
        pressure_for_force(fcc, "glass")
    with pytest.raises(gp.GranphonError, match="force"):
        pressure_for_force(fcc, LAW, -1.0)
    assert statics.RATTLER_POLICIES == ("keep", "pin", "remove")
