"""The 6-DOF dynamical matrix: invariants and independent routes."""

import numpy as np
import pytest
from conftest import RHO, A, random_rotation

import granphon as gp


def _random_k(rng, n, scale=np.pi / A):
    return rng.uniform(-scale, scale, size=(n, 3))


@pytest.mark.parametrize("name", ["fcc_crystal", "fcc_rolling", "hcp_crystal"])
def test_dynamical_matrix_is_hermitian(name, request, rng):
    crystal = request.getfixturevalue(name)
    D = crystal.dynamical_matrix(_random_k(rng, 50))
    scale = np.abs(D).max()
    assert np.abs(D - np.conj(np.swapaxes(D, -1, -2))).max() < 1e-13 * scale


@pytest.mark.parametrize("name", ["fcc_crystal", "fcc_rolling", "hcp_crystal"])
def test_gamma_has_three_rigid_translations(name, request):
    crystal = request.getfixturevalue(name)
    w = crystal.omega(np.zeros(3))
    top = w.max()
    assert np.all(w[:3] < 1e-6 * top)
    assert np.all(w[3:] > 1e-3 * top)
    modes = crystal.modes(np.zeros(3))
    assert np.allclose(modes.translational[:3], 1.0)


@pytest.mark.parametrize("name", ["fcc_crystal", "fcc_rolling"])
def test_fcc_rotational_gamma_modes_at_sqrt_40_ks_over_m(name, request):
    crystal = request.getfixturevalue(name)
    m, k_s = crystal.mass[0], crystal.contact.k_s
    w = crystal.omega(np.zeros(3))
    assert np.allclose(w[3:], np.sqrt(40 * k_s / m), rtol=1e-12)


def test_hcp_has_twelve_branches(hcp_crystal, rng):
    assert hcp_crystal.omega(_random_k(rng, 7)).shape == (7, 12)


def test_fcc_along_x_pure_longitudinal_and_rotational_modes(fcc_crystal):
    # eq. eqdispnormal and the R mode of Sec. III, verified here only through their
    # eigenvectors: L is pure u_x, R is pure w_x (the values are tested in
    # test_analytic_discrete.py)
    k = np.array([[0.3 * np.pi * np.sqrt(2) / A, 0, 0]])
    modes = fcc_crystal.modes(k)
    labels = list(modes.labels[0])
    assert labels.count("L") == 1 and labels.count("R") == 1
    vec = modes.eigenvectors[0]
    L = vec[:, labels.index("L")]
    R = vec[:, labels.index("R")]
    assert abs(L[0]) == pytest.approx(1.0, abs=1e-12)
    assert abs(R[3]) == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("name", ["fcc_crystal", "fcc_rolling", "hcp_crystal"])
def test_rotating_the_packing_rotates_the_answer(name, request, rng):
    crystal = request.getfixturevalue(name)
    R = random_rotation(7)
    atoms = crystal.atoms.copy()
    atoms.set_cell(atoms.cell @ R.T, scale_atoms=False)
    atoms.positions = atoms.positions @ R.T
    rotated = gp.GranularCrystal(atoms, crystal.contact)
    k = _random_k(rng, 20)
    assert np.allclose(rotated.omega(k @ R.T), crystal.omega(k), rtol=1e-10, atol=1e-6)


def test_supercell_gamma_contains_folded_primitive_frequencies(fcc_crystal, paper_contact):
    supercell = gp.GranularCrystal(fcc_crystal.atoms.repeat((2, 2, 2)), paper_contact)
    w_super = supercell.omega(np.zeros(3))
    frac = np.array(np.meshgrid([0, 0.5], [0, 0.5], [0, 0.5], indexing="ij")).reshape(3, -1).T
    k = frac @ fcc_crystal.reciprocal_cell
    w_prim = np.sort(fcc_crystal.omega(k).ravel())
    assert w_super.shape == (48,)
    assert np.allclose(w_super**2, w_prim**2, rtol=1e-9, atol=1e-12 * w_prim.max() ** 2)


def test_supercell_bands_fold_at_general_k(hcp_crystal, paper_contact, rng):
    # k of a (2,1,1) supercell: primitive frequencies at k and k + b1/2
    supercell = gp.GranularCrystal(hcp_crystal.atoms.repeat((2, 1, 1)), paper_contact)
    k = _random_k(rng, 3)
    b1 = hcp_crystal.reciprocal_cell[0]
    expected = np.sort(np.concatenate([hcp_crystal.omega(k), hcp_crystal.omega(k + b1 / 2)], 1))
    assert np.allclose(
        supercell.omega(k) ** 2, expected**2, rtol=1e-9, atol=1e-12 * expected.max() ** 2
    )


def test_omega_is_periodic_in_the_reciprocal_lattice(hcp_crystal, rng):
    k = _random_k(rng, 5)
    G = np.array([1, -2, 1]) @ hcp_crystal.reciprocal_cell
    assert np.allclose(hcp_crystal.omega(k + G), hcp_crystal.omega(k), rtol=1e-9)


def test_batched_shapes_and_ascending_order(fcc_crystal, rng):
    k = _random_k(rng, 24).reshape(2, 3, 4, 3)
    w = fcc_crystal.omega(k)
    assert w.shape == (2, 3, 4, 6)
    assert np.all(np.diff(w, axis=-1) >= 0)
    flat = fcc_crystal.omega(k.reshape(-1, 3))
    assert np.array_equal(w.reshape(-1, 6), flat)


def test_simple_cubic_gear_modes_at_the_zone_corner(paper_contact):
    # frictional SC: at R = (pi, pi, pi)/a neighbouring beads counter-rotate without slip
    crystal = gp.GranularCrystal(gp.sc(A, RHO), paper_contact)
    w = crystal.omega(np.full(3, np.pi / A))
    assert np.sum(w < 1e-6 * w.max()) == 3
    rolling = gp.GranularCrystal(gp.sc(A, RHO), paper_contact.with_rotational(1e-2, 1e-2))
    assert np.all(rolling.omega(np.full(3, np.pi / A)) > 1e-3 * w.max())


def test_unequal_beads_rock_salt_packing(paper_contact, rng):
    # big and small beads touching along the cube edges; only unlike pairs touch
    d_big, d_small = 2.4e-3, 1.6e-3
    a = (d_big + d_small) / 2  # centre distance
    from ase import Atoms

    cell = a * np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]])
    atoms = Atoms("XX", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
    atoms = gp.make_packing(atoms, diameter=[d_big, d_small], density=RHO)
    crystal = gp.GranularCrystal(atoms, gp.HertzMindlin(69e9, 0.3, 2e-3))
    assert np.all(crystal.contacts.coordination(2) == 6)
    # Hertz-Mindlin uses the pair's effective radius
    r_eff = d_big * d_small / (2 * (d_big + d_small))
    law = gp.HertzMindlin(69e9, 0.3, 2e-3)
    assert np.allclose(crystal.contacts.k_n, np.cbrt(6 * 2e-3 * law.effective_modulus**2 * r_eff))
    # frictional bipartite packing: 3 translations and 3 "gear" modes at Gamma, where the
    # beads counter-rotate with r_big w_big = -r_small w_small so that no contact slips
    w = crystal.omega(np.zeros(3))
    assert np.all(w[:6] < 1e-6 * w.max()) and np.all(w[6:] > 1e-3 * w.max())
    gear = np.zeros(12)
    gear[3], gear[9] = 1 / d_big, -1 / d_small  # w_x of bead 0 and bead 1
    assert (
        np.abs(crystal.dynamical_matrix(np.zeros(3)) @ (gear * np.sqrt(crystal.mass_vector))).max()
        < 1e-6 * w.max() ** 2 * np.abs(gear).max()
    )
    # rolling resistance removes the gear modes
    rolling = gp.HertzMindlin(69e9, 0.3, 2e-3, g_b=1e-2, g_t=1e-2)
    w = gp.GranularCrystal(atoms, rolling).omega(np.zeros(3))
    assert np.all(w[:3] < 1e-6 * w.max()) and np.all(w[3:] > 1e-3 * w.max())
    k = _random_k(rng, 10, np.pi / a)
    D = crystal.dynamical_matrix(k)
    assert np.allclose(D, np.conj(np.swapaxes(D, -1, -2)), atol=1e-12 * np.abs(D).max())


# --- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "k", [np.zeros(2), np.zeros((4, 2)), [[np.nan, 0, 0]], [[np.inf, 0, 0]], "abc", 1.0]
)
def test_bad_wave_vectors_raise(fcc_crystal, k):
    with pytest.raises(gp.GranphonError, match="k"):
        fcc_crystal.omega(k)


def test_overlapping_beads_raise(paper_contact):
    atoms = gp.sc(A, RHO)
    atoms.arrays["diameter"][:] = 1.01 * A
    with pytest.raises(gp.GranphonError, match="overlap"):
        gp.GranularCrystal(atoms, paper_contact)


def test_beads_with_no_contact_raise(paper_contact):
    atoms = gp.sc(A, RHO)
    atoms.arrays["diameter"][:] = 0.9 * A
    with pytest.raises(gp.GranphonError, match="touch no other bead"):
        gp.GranularCrystal(atoms, paper_contact)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(k_n=-1.0, k_s=1.0),
        dict(k_n=1.0, k_s=-1.0),
        dict(k_n=float("nan"), k_s=1.0),
        dict(k_n=1.0, k_s=1.0, g_b=-1.0),
        dict(k_n=1.0, k_s=1.0, g_t=float("nan")),
        dict(k_n=0.0, k_s=1.0),
    ],
)
def test_bad_stiffness_raises(kwargs):
    with pytest.raises(gp.GranphonError):
        gp.LinearContact(**kwargs)


def test_not_a_contact_law_raises():
    with pytest.raises(gp.GranphonError, match="contact law"):
        gp.GranularCrystal(gp.sc(A, RHO), {"k_n": 1.0})


class _Tensile(gp.contacts.ContactLaw):
    """A user law with negative tangential stiffness (a contact under tension)."""

    def stiffness(self, r_i, r_j):
        shape = np.shape(r_i)
        return np.full(shape, 1e5), np.full(shape, -2e4), np.zeros(shape), np.zeros(shape)


def test_unstable_packing_raises_instead_of_nan():
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), _Tensile())
    with pytest.raises(gp.GranphonError, match="unstable"):
        crystal.omega(np.array([[1.0, 2.0, 3.0]]) * 100)


@pytest.mark.parametrize(
    "atoms",
    [
        gp.fcc(A, RHO),
        gp.bcc(A, RHO),
        gp.sc(A, RHO),
        gp.hcp(A, RHO),
        gp.hcp(A, RHO).repeat((2, 1, 1)),
        gp.fcc(A, RHO, "cubic").repeat((1, 2, 1)),
    ],
    ids=["fcc", "bcc", "sc", "hcp", "hcp-211", "fcc-121"],
)
def test_real_form_gives_the_complex_eigenvalues(atoms, paper_contact, rng):
    # centrosymmetric packings are solved through the real symmetric V^H D V
    law = paper_contact.with_rotational(0.05, 0.02)
    crystal = gp.GranularCrystal(atoms, law)
    assert crystal.dynamics.real_form
    k = _random_k(rng, 30)
    w2 = np.linalg.eigvalsh(crystal.dynamical_matrix(k))
    w = crystal.omega(k)
    assert np.allclose(w**2, np.clip(w2, 0, None), rtol=1e-10, atol=1e-12 * w2.max())
    modes = crystal.modes(k)
    D = crystal.dynamical_matrix(k)
    resid = D @ modes.eigenvectors - modes.eigenvectors * modes.omega[:, None, :] ** 2
    assert np.abs(resid).max() < 1e-9 * w2.max()


def test_packing_without_inversion_uses_the_complex_solver(paper_contact, rng):
    # a zinc-blende-like packing of two bead sizes has no inversion centre
    from ase.build import bulk

    a = 1.0
    zb = bulk("ZnS", "zincblende", a=4 * a / np.sqrt(3))
    atoms = gp.make_packing(zb, diameter=[1.2 * a, 0.8 * a], density=RHO)
    crystal = gp.GranularCrystal(atoms, paper_contact.with_rotational(1e-2, 1e-2))
    assert not crystal.dynamics.real_form
    k = _random_k(rng, 10, np.pi / a)
    w2 = np.linalg.eigvalsh(crystal.dynamical_matrix(k))
    assert np.allclose(
        crystal.omega(k) ** 2, np.clip(w2, 0, None), rtol=1e-10, atol=1e-12 * w2.max()
    )


def _central_difference(f, k, h):
    """(f(k + h e_c) - f(k - h e_c)) / 2h for c = x, y, z, stacked on axis 1."""
    return np.stack([(f(k + h * e) - f(k - h * e)) / (2 * h) for e in np.eye(3)], axis=1)


@pytest.mark.parametrize("form", ["complex", "solver"])
@pytest.mark.parametrize("name", ["hcp_crystal", "fcc_rolling"])
def test_derivative_is_the_gradient_of_the_matrix(name, form, request, rng):
    dyn = request.getfixturevalue(name).dynamics
    k = _random_k(rng, 4)
    h = 1e-4 * np.pi / A
    first = dyn.derivative(k, form=form)
    assert first.shape == (4, 3, dyn.size, dyn.size)
    fd = _central_difference(lambda q: dyn.matrix(q, form=form), k, h)
    assert np.abs(first - fd).max() < 1e-7 * np.abs(first).max()
    second = dyn.derivative(k, order=2, form=form)
    assert second.shape == (4, 3, 3, dyn.size, dyn.size)
    fd2 = _central_difference(lambda q: dyn.derivative(q, form=form), k, h)
    assert np.abs(second - fd2).max() < 1e-7 * np.abs(second).max()
    np.testing.assert_allclose(second, second.swapaxes(1, 2), atol=1e-14 * np.abs(second).max())
    # Hermitian (complex form) or real symmetric (the solver's real form)
    assert np.abs(first - np.conj(first.swapaxes(-1, -2))).max() < 1e-13 * np.abs(first).max()
    assert np.isrealobj(first) == (form == "solver" and dyn.real_form)


def test_solver_form_is_the_complex_matrix_in_the_eigenvector_gauge(hcp_crystal, rng):
    dyn = hcp_crystal.dynamics
    assert dyn.real_form
    k = _random_k(rng, 5)
    w, vec = dyn.eigh(k, form="solver")
    assert np.isrealobj(vec)
    np.testing.assert_allclose(w, hcp_crystal.omega(k), rtol=1e-10)
    real = dyn.matrix(k, form="solver")
    resid = real @ vec - vec * w[:, None, :] ** 2
    assert np.abs(resid).max() < 1e-9 * np.abs(real).max()
    # the same derivative elements in both gauges (non-degenerate modes)
    _, cvec = dyn.eigh(k)
    diag = np.einsum("kxn,kcxy,kyn->knc", vec, dyn.derivative(k, form="solver"), vec)
    cdiag = np.einsum("kxn,kcxy,kyn->knc", cvec.conj(), dyn.derivative(k), cvec).real
    np.testing.assert_allclose(diag, cdiag, atol=1e-9 * np.abs(diag).max())


def test_bad_form_and_order_raise(fcc_crystal):
    with pytest.raises(gp.GranphonError, match="form"):
        fcc_crystal.dynamics.matrix([0.0, 0.0, 0.0], form="real")
    with pytest.raises(gp.GranphonError, match="order"):
        fcc_crystal.dynamics.derivative([0.0, 0.0, 0.0], order=3)
