"""Relaxed (non-affine) constitutive tensors: Born's method of long waves.

Independent routes: the lattice's long-wave speeds (perturbation theory of D(k) with
every non-translational mode eliminated, granphon.velocity.sound_speeds) against the
continuum's (Schur complement of the model's own plane-wave operator); the
equilibrium and minimality of the internal response; Bravais cells (FCC, and an FCC
supercell, whose beads all have centrosymmetric stars) where nothing relaxes.
"""

import warnings

import numpy as np
import pytest
from conftest import KN, KS, RHO, A

import granphon as gp
from granphon.contacts import ContactLaw
from granphon.continuum import long_wavelength, model, tensors
from granphon.continuum.relaxation import (
    affine_forces,
    gamma_stiffness,
    internal_relaxation,
)
from granphon.continuum.sound import _coefficients, continuum_sound_speeds
from granphon.longwave import long_wave_expansion
from granphon.spacegroup import miller_direction
from granphon.velocity import sound_speeds

CASES = {"frictional": (0.0, 0.0), "rolling": (KN * A**2 / 10, KS * A**2 / 10)}
MICROPOLAR = ("cosserat", "enhanced", "second-gradient")


def _directions(n=50, seed=4, atoms=None):
    """``n`` random unit vectors, the Cartesian axes and (for HCP ``atoms``) the
    hexagonal high-symmetry directions."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    sym = ("0001", "2,-1,-1,0", "1,0,-1,0", "1,0,-1,1") if atoms is not None else ()
    sym = [miller_direction(atoms, m) for m in sym]
    return np.vstack([d / np.linalg.norm(d, axis=1)[:, None], np.eye(3), *sym])


def _speeds(source, names, dirs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # odd-tensor note of non-centrosymmetric cells
        return {name: continuum_sound_speeds(model(name, source), dirs) for name in names}


@pytest.fixture(scope="module", params=list(CASES))
def hcp(request):
    return gp.GranularCrystal(gp.hcp(A, RHO), gp.LinearContact(KN, KS, *CASES[request.param]))


def test_hcp_relaxed_sound_speeds_equal_the_lattice_in_every_direction(hcp):
    dirs = _directions(atoms=hcp.atoms)
    discrete = sound_speeds(hcp, dirs)  # (n_dirs, 3): all three acoustic branches
    relaxed = _speeds(tensors(hcp, relaxed=True), ("classical",) + MICROPOLAR, dirs)
    for name, c in relaxed.items():
        np.testing.assert_allclose(c, discrete, rtol=1e-8, err_msg=name)
    affine = _speeds(hcp, ("enhanced",), dirs)["enhanced"]
    assert 1e-4 < np.max(affine / discrete - 1) < 2e-4  # the 1.4e-4, now removed


def test_hcp_relaxation_softens_c_and_relaxes_q_at_the_spin_frequency(hcp):
    affine, relaxed = tensors(hcp), tensors(hcp, relaxed=True)
    scale = np.abs(affine.M).max()
    # by D3h site symmetry a uniform rotation pushes neither bead: M is not relaxed
    np.testing.assert_allclose(relaxed.M, affine.M, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(relaxed.C_antisym, 0.0, atol=1e-12 * scale)
    for name in ("P", "S", "E", "F"):
        np.testing.assert_array_equal(getattr(relaxed, name), getattr(affine, name))
    dV = relaxed.voigt("standard") - affine.voigt("standard")
    assert np.abs(dV).max() > 1e-5 * np.abs(affine.voigt()).max()
    assert np.abs(relaxed.Q - affine.Q).max() > 1e-3 * KS * A  # the couple stress relaxes
    assert relaxed.relaxed and relaxed.spin_relaxed and not affine.relaxed


def _discrete_spin_curvature(crystal, dirs):
    """Exact second-order degenerate perturbation theory of D(q n) about the three
    spin modes (in-phase rotation, an eigenmode of D(0) at omega_0^2): eigenvalues of
    the q^2 coefficient of omega^2 ((rad/s)^2 m^2) per direction, ascending; omega_0^2."""
    exp = long_wave_expansion(crystal)
    lam, vec = np.linalg.eigh(exp.d0)
    inphase = np.zeros((crystal.n_beads, 6))
    inphase[:, 3] = np.sqrt(crystal.inertia)
    inphase = inphase.ravel() / np.linalg.norm(inphase)
    w02 = inphase @ exp.d0 @ inphase
    spin = np.abs(lam - w02) < 1e-8 * w02
    P, Q = vec[:, spin], vec[:, ~spin]
    out = []
    for n in dirs:
        R = np.einsum("c,cxy->xy", n, exp.r)
        S = np.einsum("c,d,cdxy->xy", n, n, exp.s)
        RP = Q.T @ R @ P
        m = -0.5 * P.T @ S @ P + RP.T @ (RP / (w02 - lam[~spin])[:, None])
        out.append(np.linalg.eigvalsh(0.5 * (m + m.T)))
    return np.array(out), w02


def _continuum_spin_curvature(mod, dirs):
    """The same for a continuum model, from the exact polynomial coefficients of its
    plane-wave operator (translations at 0, spin block at omega_0^2)."""
    H = _coefficients(mod, dirs, 1.0 / A)
    w02 = np.linalg.eigvals(H[0][:, 3:, 3:]).real.mean(axis=-1)
    H1 = H[1]
    m = H[2][:, 3:, 3:] + H1[:, 3:, :3] @ H1[:, :3, 3:] / w02[:, None, None]
    return np.sort(np.linalg.eigvals(m).real, axis=-1), w02


def test_hcp_relaxed_spin_curvature_equals_the_lattice_in_every_direction(hcp):
    """320 beta of the three rotational branches: enhanced (relaxed) = lattice, from
    perturbation theory on both sides (no fit); affine and static differ."""
    dirs = _directions(atoms=hcp.atoms)
    disc, w02 = _discrete_spin_curvature(hcp, dirs)
    beta = 320 / (2 * w02 * A**2)  # omega = omega_0 (1 + beta (q a)^2)
    rel, w02c = _continuum_spin_curvature(model("enhanced", hcp, relaxed=True), dirs)
    np.testing.assert_allclose(w02c, w02, rtol=1e-10)
    np.testing.assert_allclose(rel * beta, disc * beta, rtol=0, atol=1e-8)
    aff, _ = _continuum_spin_curvature(model("enhanced", hcp), dirs)
    err = np.abs(aff - disc).max() * beta
    assert 0.08 < err < 0.17  # the 0.16/320 (rolling), 0.083/320 (frictional)


def test_long_wavelength_relaxed_matches_the_lattice_speeds(hcp):
    lw = long_wavelength(hcp, (1.0, 0.3, 0.2), models=("enhanced",), relaxed=True)
    disc = [b.speed for b in lw.branches["discrete"][:3]]
    cont = [b.speed for b in lw.branches["enhanced"][:3]]
    np.testing.assert_allclose(cont, disc, rtol=1e-8)


@pytest.mark.parametrize("cells", [(2, 1, 1), (1, 1, 3), (2, 2, 2)])
def test_hcp_supercells_give_the_primitive_cells_relaxed_tensors(cells):
    """A supercell of HCP describes the same medium: its relaxed tensors (C, M and the
    spin-relaxed Q; folded internal modes do not couple) equal the primitive cell's."""
    law = gp.LinearContact(KN, KS, KN * A**2 / 10, KS * A**2 / 10)
    ref = tensors(gp.GranularCrystal(gp.hcp(A, RHO), law), relaxed=True)
    sup = tensors(gp.GranularCrystal(gp.hcp(A, RHO).repeat(cells), law), relaxed=True)
    assert sup.spin_relaxed
    for name in ("C", "M", "Q", "C_antisym"):
        scale = np.abs(ref.C if name == "C_antisym" else getattr(ref, name)).max()
        np.testing.assert_allclose(getattr(sup, name), getattr(ref, name), atol=1e-12 * scale)


@pytest.mark.parametrize("cells", [(1, 1, 1), (2, 2, 1)])
def test_bravais_cells_do_not_relax(cells):
    """FCC (one bead, or a 4-bead supercell whose stars are all centrosymmetric): the
    affine forces have no internal component, relaxed = affine to round-off."""
    law = gp.LinearContact(KN, KS, KN * A**2 / 10, KS * A**2 / 10)
    cr = gp.GranularCrystal(gp.fcc(A, RHO).repeat(cells), law)
    affine, relaxed = tensors(cr), tensors(cr, relaxed=True)
    for name in ("C", "C_raw", "M"):
        ref = getattr(affine, name)
        np.testing.assert_allclose(getattr(relaxed, name), ref, atol=1e-12 * np.abs(ref).max())
    np.testing.assert_allclose(relaxed.C_antisym, 0.0, atol=1e-12 * np.abs(affine.M).max())
    assert np.abs(internal_relaxation(cr).response).max() < 1e-12 * A


class KeyedLaw(ContactLaw):
    """Contact stiffness that varies by +-40 % from contact to contact, keyed to radius
    differences of 1e-11 (so the geometry is that of touching beads to 1e-11)."""

    def __init__(self, g_b=0.0, g_t=0.0):
        self.g_b, self.g_t = g_b, g_t

    def stiffness(self, r_i, r_j):
        f = 1.0 + 0.4 * np.tanh(((np.asarray(r_i) + np.asarray(r_j)) / A - 1.0) / 1e-11)
        return KN * f, KS * f, self.g_b * f, self.g_t * f


@pytest.fixture(scope="module")
def disordered():
    """27-bead FCC supercell, stiffness disorder +-40 %, mass disorder +-30 %."""
    rng = np.random.default_rng(3)
    atoms = gp.fcc(A, RHO).repeat((3, 3, 3))
    n = len(atoms)
    atoms.set_array("diameter", A * (1 + 1e-11 * rng.normal(size=n)))
    atoms.set_array("density", RHO * (1 + 0.3 * rng.uniform(-1, 1, size=n)))
    return gp.GranularCrystal(atoms, KeyedLaw(KN * A**2 / 10, KS * A**2 / 10))


def test_disordered_supercell_effective_medium(disordered):
    affine, relaxed = tensors(disordered), tensors(disordered, relaxed=True)
    V = relaxed.voigt("standard")
    assert np.all(np.isfinite(V))
    np.testing.assert_allclose(V, V.T, atol=1e-12 * np.abs(V).max())
    assert np.linalg.eigvalsh(V).min() > 0.1 * np.abs(V).max()  # positive definite
    # relaxation can only lower the energy of every strain: C_affine - C_relaxed >= 0
    soft = (affine.C - relaxed.C).reshape(9, 9)
    lam = np.linalg.eigvalsh(0.5 * (soft + soft.T))
    assert lam.min() > -1e-12 * np.abs(affine.C).max() and lam.max() > 1e-3 * np.abs(V).max()
    # a disordered cell couples strain and spin: here C_antisym and the relaxed M matter
    assert np.abs(relaxed.C_antisym).max() > 1e-4 * np.abs(affine.M).max()
    # a uniform rotation pushes the beads: no spin eigenmode, Q stays affine
    assert not relaxed.spin_relaxed
    np.testing.assert_array_equal(relaxed.Q, affine.Q)
    dirs = _directions(n=20, seed=8)
    discrete = sound_speeds(disordered, dirs)
    for name, c in _speeds(relaxed, ("classical",) + MICROPOLAR, dirs).items():
        np.testing.assert_allclose(c, discrete, rtol=1e-9, err_msg=name)
    assert np.max(np.abs(_speeds(affine, ("enhanced",), dirs)["enhanced"] / discrete - 1)) > 1e-3


def test_polydisperse_hertz_supercell_effective_medium_is_finite_symmetric_positive():
    """Diameters spread by 1e-3 (Hertz-Mindlin stiffness per contact), 32-bead HCP."""
    atoms = gp.hcp(A, RHO).repeat((2, 2, 4))
    rng = np.random.default_rng(11)
    atoms.set_array("diameter", A * (1 + 1e-3 * rng.normal(size=len(atoms))))
    cr = gp.GranularCrystal(atoms, gp.HertzMindlin(63e9, 0.2, 1.0), tolerance=1e-2)
    affine, relaxed = tensors(cr), tensors(cr, relaxed=True)
    V = relaxed.voigt("standard")
    assert np.all(np.isfinite(V)) and np.all(np.isfinite(relaxed.M))
    np.testing.assert_allclose(V, V.T, atol=1e-12 * np.abs(V).max())
    assert np.linalg.eigvalsh(V).min() > 0.1 * np.abs(V).max()
    soft = (affine.C - relaxed.C).reshape(9, 9)
    assert np.linalg.eigvalsh(0.5 * (soft + soft.T)).min() > -1e-12 * np.abs(V).max()


def test_internal_response_is_an_equilibrium_on_the_internal_subspace(disordered):
    """The response x: zero mass- (inertia-) weighted mean, K0 x + F has no internal
    component (it lies in the span of the constraints), and it lowers the energy."""
    r = internal_relaxation(disordered)
    x, F = r.response, affine_forces(disordered)
    n = disordered.n_beads
    xb = x.reshape(n, 6, 12)
    np.testing.assert_allclose(np.einsum("b,bcj->cj", disordered.mass, xb[:, :3]), 0, atol=1e-20)
    np.testing.assert_allclose(np.einsum("b,bcj->cj", disordered.inertia, xb[:, 3:]), 0, atol=1e-20)
    K = gamma_stiffness(disordered, sparse=False)
    res = (K @ x + F).reshape(n, 6, 12)
    # in the span of the constraints: per bead, residual / mass (or inertia) is uniform
    tr = res[:, :3] / disordered.mass[:, None, None]
    rot = res[:, 3:] / disordered.inertia[:, None, None]
    scale = np.abs(F).max()
    np.testing.assert_allclose(tr - tr.mean(axis=0), 0, atol=1e-9 * scale / disordered.mass.min())
    np.testing.assert_allclose(
        rot - rot.mean(axis=0), 0, atol=1e-9 * scale / disordered.inertia.min()
    )
    # dense (eigen pseudo-inverse), sparse (bordered LU) and iterative (projected
    # conjugate gradients) solutions agree
    for method in ("sparse", "iterative"):
        other = internal_relaxation(disordered, method=method)
        np.testing.assert_allclose(other.dC, r.dC, rtol=0, atol=1e-11 * np.abs(r.dC).max())
        np.testing.assert_allclose(other.response, x, rtol=0, atol=1e-9 * np.abs(x).max())


def test_relaxed_bad_input():
    cr = gp.GranularCrystal(gp.hcp(A, RHO), gp.LinearContact(KN, KS))
    with pytest.raises(gp.GranphonError, match="relaxed must be True or False"):
        tensors(cr, relaxed="yes")
    with pytest.raises(gp.GranphonError, match="relaxed=True needs the crystal"):
        model("enhanced", tensors(cr), relaxed=True)
    with pytest.raises(gp.GranphonError, match="method must be"):
        internal_relaxation(cr, method="cholesky")
    with pytest.warns(gp.MechanismWarning):
        frictionless = gp.GranularCrystal(gp.hcp(A, RHO), gp.LinearContact(KN, 0.0))
    with pytest.raises(gp.GranphonError, match="method='dense'"):
        internal_relaxation(frictionless, method="sparse")
    dense = tensors(frictionless, relaxed=True)  # the pseudo-inverse drops the free spins
    assert np.all(np.isfinite(dense.C)) and not dense.spin_relaxed
    with pytest.raises(gp.GranphonError, match="non-zero"):
        continuum_sound_speeds(model("enhanced", cr), [0.0, 0.0, 0.0])


def test_cli_long_wavelength_relaxed(capsys):
    from granphon.cli.app import main

    assert main(["long-wavelength", "hcp", "--direction", "1,0,0", "--relaxed"]) == 0
    out = capsys.readouterr().out
    assert "relaxed tensors" in out
    rows = [line.split() for line in out.splitlines() if "c (m/s)" in line]
    assert rows and all(len(set(r[4:])) == 1 for r in rows)  # every model = discrete
