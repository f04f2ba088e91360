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
from granphon.continuum.sound import continuum_sound_speeds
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


def test_hcp_relaxation_softens_only_the_elastic_tensor(hcp):
    affine, relaxed = tensors(hcp), tensors(hcp, relaxed=True)
    scale = np.abs(affine.M).max()
    # by D3h site symmetry a uniform rotation pushes neither bead: M is not relaxed
    np.testing.assert_allclose(relaxed.M, affine.M, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(relaxed.C_antisym, 0.0, atol=1e-12 * scale)
    for name in ("P", "Q", "S", "E", "F"):
        np.testing.assert_array_equal(getattr(relaxed, name), getattr(affine, name))
    dV = relaxed.voigt("standard") - affine.voigt("standard")
    assert np.abs(dV).max() > 1e-5 * np.abs(affine.voigt()).max()
    assert relaxed.relaxed and not affine.relaxed


def test_long_wavelength_relaxed_matches_the_lattice_speeds(hcp):
    lw = long_wavelength(hcp, (1.0, 0.3, 0.2), models=("enhanced",), relaxed=True)
    disc = [b.speed for b in lw.branches["discrete"][:3]]
    cont = [b.speed for b in lw.branches["enhanced"][:3]]
    np.testing.assert_allclose(cont, disc, rtol=1e-8)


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
    dirs = _directions(n=20, seed=8)
    discrete = sound_speeds(disordered, dirs)
    for name, c in _speeds(relaxed, ("classical",) + MICROPOLAR, dirs).items():
        np.testing.assert_allclose(c, discrete, rtol=1e-9, err_msg=name)
    assert np.max(np.abs(_speeds(affine, ("enhanced",), dirs)["enhanced"] / discrete - 1)) > 1e-3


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
    # dense (eigen pseudo-inverse) and sparse (bordered LU) solutions agree
    sparse = internal_relaxation(disordered, method="sparse")
    np.testing.assert_allclose(sparse.dC, r.dC, rtol=0, atol=1e-11 * np.abs(r.dC).max())
    np.testing.assert_allclose(sparse.response, x, rtol=0, atol=1e-10 * np.abs(x).max())


def test_relaxed_bad_input():
    cr = gp.GranularCrystal(gp.hcp(A, RHO), gp.LinearContact(KN, KS))
    with pytest.raises(gp.GranphonError, match="relaxed must be True or False"):
        tensors(cr, relaxed="yes")
    with pytest.raises(gp.GranphonError, match="relaxed=True needs the crystal"):
        model("enhanced", tensors(cr), relaxed=True)
    with pytest.raises(gp.GranphonError, match="method must be"):
        internal_relaxation(cr, method="cholesky")
    with pytest.raises(gp.GranphonError, match="non-zero"):
        continuum_sound_speeds(model("enhanced", cr), [0.0, 0.0, 0.0])


def test_cli_long_wavelength_relaxed(capsys):
    from granphon.cli.app import main

    assert main(["long-wavelength", "hcp", "--direction", "1,0,0", "--relaxed"]) == 0
    out = capsys.readouterr().out
    assert "relaxed tensors" in out
    rows = [line.split() for line in out.splitlines() if "c (m/s)" in line]
    assert rows and all(len(set(r[4:])) == 1 for r in rows)  # every model = discrete
