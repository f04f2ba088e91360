"""Valid edge cases of packings, contact laws and contact detection (issue 9): the
right answer, not an error."""

from __future__ import annotations

import time

import numpy as np
import pytest
from conftest import PAPER_LAW, RHO, A

import granphon as gp


def _skewed_fcc():
    """The 1-bead FCC of the paper given by the strongly skewed (but valid) basis
    a1, a2 + 5 a1, a3 + 7 a2 - 4 a1 of the same lattice."""
    atoms = gp.fcc(A, RHO)
    a1, a2, a3 = np.asarray(atoms.cell)
    atoms.set_cell(np.array([a1, a2 + 5 * a1, a3 + 7 * a2 - 4 * a1]), scale_atoms=False)
    return atoms


def test_skewed_cell_gives_the_same_crystal_quickly(rng):
    # ASE's neighbour search took 5-60 s on this cell; the search now runs in the
    # Minkowski-reduced cell and the shifts are expressed in the user's cell
    atoms = _skewed_fcc()
    t0 = time.perf_counter()
    skewed = gp.GranularCrystal(atoms, PAPER_LAW)
    elapsed = time.perf_counter() - t0
    assert elapsed < 2.0, elapsed
    np.testing.assert_array_equal(skewed.cell, np.asarray(atoms.cell))  # the user's cell
    c = skewed.contacts
    branch = c.shift @ np.asarray(atoms.cell)  # one bead: D = shift @ cell
    np.testing.assert_allclose(c.vector, branch, atol=1e-15)
    assert len(c) == 12 and np.allclose(np.linalg.norm(c.vector, axis=1), A)
    plain = gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW)
    k = rng.normal(size=(50, 3)) * 2000.0
    w, w0 = skewed.omega(k), plain.omega(k)
    np.testing.assert_allclose(w, w0, rtol=1e-10, atol=1e-10 * w0.max())


def test_thousand_bead_supercell_has_three_zero_modes_at_gamma():
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import eigsh

    crystal = gp.GranularCrystal(gp.fcc(A, RHO).repeat((10, 10, 10)), PAPER_LAW)
    assert crystal.n_beads == 1000
    assert np.all(crystal.contacts.coordination(1000) == 12)
    # D(0) assembled here from the real-space blocks (independent of granphon.dynamics)
    c, n = crystal.contacts, crystal.n_beads
    a, b = np.divmod(np.arange(36), 6)
    rows = np.concatenate([6 * np.arange(n)[:, None] + a, 6 * c.i[:, None] + a]).ravel()
    cols = np.concatenate([6 * np.arange(n)[:, None] + b, 6 * c.j[:, None] + b]).ravel()
    data = np.concatenate([crystal.onsite.reshape(n, 36), crystal.offsite.reshape(-1, 36)])
    s = 1 / np.sqrt(crystal.mass_vector)
    K = coo_matrix((data.ravel() * s[rows] * s[cols], (rows, cols)), shape=(6 * n, 6 * n))
    scale = K.diagonal().max()
    # a fixed start vector and a wide Krylov space: the lowest non-zero level is a
    # degenerate multiplet that k = 8 cuts, on which ARPACK's random start could stall
    v0 = np.random.default_rng(0).normal(size=6 * n)
    w2 = eigsh(K.tocsc(), k=8, sigma=-1e-3 * scale, v0=v0, ncv=64, return_eigenvectors=False)
    w2 = np.sort(w2)
    assert np.count_nonzero(np.abs(w2) < 1e-9 * scale) == 3, w2 / scale


def test_contact_law_returning_scalars_is_broadcast():
    class Scalars(gp.contacts.ContactLaw):
        def stiffness(self, r_i, r_j):
            return PAPER_LAW.k_n, PAPER_LAW.k_s, 0.0, 0.0

    k = np.array([[1000.0, 300.0, -200.0]])
    ours = gp.GranularCrystal(gp.fcc(A, RHO), Scalars()).omega(k)
    np.testing.assert_allclose(ours, gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW).omega(k))


def test_make_packing_takes_one_value_per_bead_and_numeric_text():
    atoms = gp.make_packing(gp.hcp(A, RHO), diameter=[A, A], density="2000")
    np.testing.assert_array_equal(atoms.arrays["diameter"], [A, A])
    np.testing.assert_array_equal(atoms.arrays["density"], [2000.0, 2000.0])


def test_hertz_force_is_zero_for_beads_apart():
    law = gp.HertzMindlin(69e9, 0.3, 1e-3)
    np.testing.assert_array_equal(law.normal_force_at([-1e-8, 0.0], A), [0.0, 0.0])
    # at its own static overlap the Hertz force is the static force
    assert law.normal_force_at(law.overlap(A), A) == pytest.approx(1e-3, rel=1e-12)


def test_bead_touching_its_own_image_is_a_contact():
    # the largest bead just fits its period: the size check must not refuse it
    crystal = gp.GranularCrystal(gp.sc(A, RHO), PAPER_LAW)
    assert crystal.contacts.n_undirected == 3
