"""Sparse supercell dynamical matrix, shift-invert lowest modes, KPM density of states,
and the k-d tree contact search: each against the dense / exact / ASE route."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from ase import Atoms
from conftest import RHO, A

import granphon
from granphon import GranphonError, GranularCrystal
from granphon.kpm import kpm_density_of_states
from granphon.neighbours import neighbour_pairs
from granphon.sparse import lowest_modes, sparse_dynamical_matrix, spectral_bounds


def polydisperse(atoms, spread, seed=0):
    """Diameters with relative standard deviation ``spread`` (positions unchanged)."""
    out = atoms.copy()
    d = out.arrays["diameter"]
    out.set_array("diameter", d * (1 + spread * np.random.default_rng(seed).normal(size=len(d))))
    return out


@pytest.fixture(scope="module")
def crystals():
    law = granphon.paper_glass(g_b=2e-5, g_t=1e-5)
    fcc = granphon.fcc(A, RHO)
    return {
        "fcc 2x2x2": GranularCrystal(fcc.repeat((2, 2, 2)), law.linearize(A)),
        "fcc 3x2x2 poly": GranularCrystal(
            polydisperse(fcc.repeat((3, 2, 2)), 1e-3), law, tolerance=0.01
        ),
        "hcp 2x2x1": GranularCrystal(granphon.hcp(A, RHO).repeat((2, 2, 1)), law.linearize(A)),
    }


@pytest.mark.parametrize("name", ["fcc 2x2x2", "fcc 3x2x2 poly", "hcp 2x2x1"])
def test_sparse_matrix_equals_the_dense_one(crystals, name):
    crystal = crystals[name]
    rng = np.random.default_rng(3)
    ks = [np.zeros(3)] + list(rng.normal(size=(3, 3)) @ crystal.reciprocal_cell)
    for k in ks:
        dense = crystal.dynamical_matrix(k)
        sparse = sparse_dynamical_matrix(crystal, k).toarray()
        scale = np.abs(dense).max()
        assert np.abs(sparse - dense).max() <= 1e-12 * scale
    gamma = sparse_dynamical_matrix(crystal)
    assert gamma.dtype == float and gamma.format == "csr"
    blocks = sparse_dynamical_matrix(crystal, format="bsr")
    assert blocks.blocksize == (6, 6) and abs(blocks - gamma).max() == 0
    assert abs(gamma - gamma.T).max() <= 1e-14 * abs(gamma).max()


def test_gershgorin_bounds_enclose_the_spectrum(crystals):
    crystal = crystals["fcc 3x2x2 poly"]
    low, high = spectral_bounds(sparse_dynamical_matrix(crystal))
    w2 = crystal.omega(np.zeros(3)) ** 2
    assert low <= w2.min() and w2.max() <= high < 10 * w2.max()


def test_shift_invert_lowest_modes_equal_dense():
    law = granphon.paper_glass(g_b=2e-5, g_t=1e-5)
    crystal = GranularCrystal(
        polydisperse(granphon.fcc(A, RHO).repeat((3, 3, 3)), 1e-3), law, tolerance=0.01
    )
    for k in (None, 0.3 * crystal.reciprocal_cell[0] + 0.2 * crystal.reciprocal_cell[2]):
        dense = crystal.omega(np.zeros(3) if k is None else k)
        omega, vec = lowest_modes(crystal, 8, k)
        np.testing.assert_allclose(omega[3:], dense[3:8], rtol=1e-9)
        assert np.abs(omega[:3]).max() <= 1e-6 * dense.max() if k is None else True
        D = sparse_dynamical_matrix(crystal, k)
        np.testing.assert_allclose(D @ vec, vec * omega**2, atol=1e-8 * dense.max() ** 2)
    above, _ = lowest_modes(crystal, 4, translations=False)
    np.testing.assert_allclose(above, crystal.omega(np.zeros(3))[3:7], rtol=1e-9)


def test_lowest_modes_refuses_too_many(crystals):
    with pytest.raises(GranphonError, match="n_modes"):
        lowest_modes(crystals["fcc 2x2x2"], 10_000)


def test_sparse_matrix_refuses_several_k(crystals):
    with pytest.raises(GranphonError, match="one wave vector"):
        sparse_dynamical_matrix(crystals["fcc 2x2x2"], np.zeros((2, 3)))


@pytest.fixture(scope="module")
def supercell_216():
    """216 beads of a polydisperse FCC (1296 DOF): exact diagonalisation is cheap."""
    law = granphon.paper_glass(g_b=2e-5, g_t=1e-5)
    atoms = polydisperse(granphon.fcc(A, RHO).repeat((6, 6, 6)), 1e-3, seed=5)
    crystal = GranularCrystal(atoms, law, tolerance=0.01)
    w2, vec = np.linalg.eigh(sparse_dynamical_matrix(crystal).toarray())
    return crystal, np.clip(w2, 0, None), vec


@pytest.mark.parametrize("part", ["total", "translational", "rotational"])
def test_kpm_moments_agree_with_exact_within_stated_error(supercell_216, part):
    crystal, w2, vec = supercell_216
    kpm = kpm_density_of_states(crystal, part=part, n_moments=64, n_probes=24, seed=1)
    x = (w2 - kpm.center) / kpm.half_width
    dof = {"total": slice(0, 6), "translational": slice(0, 3), "rotational": slice(3, 6)}[part]
    weight = (np.abs(vec.reshape(crystal.n_beads, 6, -1)[:, dof]) ** 2).sum(axis=(0, 1))
    n = np.arange(64)[:, None]
    exact = (np.cos(n * np.arccos(x)) * weight).sum(axis=1) / kpm.dimension
    assert kpm.moments[0] == pytest.approx(1.0, rel=1e-14)
    z = np.abs(kpm.moments[1:] - exact[1:]) / kpm.moment_error[1:]
    assert np.all(z < 5.0), z.max()  # 5 standard errors, 63 moments
    # the integrated DOS against the same Jackson series of the exact moments (the
    # stochastic error: 1 % of the states), and the exact count in the spectrum's gaps
    exact_kpm = dataclasses.replace(kpm, moments=exact)
    omega = np.linspace(0.0, np.sqrt(w2.max()), 50)
    np.testing.assert_allclose(
        kpm.integrated(omega), exact_kpm.integrated(omega), atol=0.01 * kpm.dimension
    )
    levels = np.sqrt(w2)
    gaps = np.argsort(np.diff(levels))[-3:]  # the three widest gaps
    middle = 0.5 * (levels[gaps] + levels[gaps + 1])
    count = [(weight * (levels < o)).sum() for o in middle]
    np.testing.assert_allclose(kpm.integrated(middle), count, atol=0.03 * kpm.dimension)
    assert kpm.integrated(np.sqrt(w2.max()) * 10) == pytest.approx(kpm.dimension, rel=1e-12)
    grid = np.linspace(0, np.sqrt(w2.max()) * 1.1, 4000)
    assert np.trapezoid(kpm.evaluate(grid), grid) == pytest.approx(kpm.dimension, rel=2e-2)


def test_kpm_refuses_an_unknown_part(supercell_216):
    with pytest.raises(GranphonError, match="unknown part"):
        kpm_density_of_states(supercell_216[0], part="spin")


def test_kdtree_search_finds_the_same_pairs_as_ase():
    atoms = polydisperse(granphon.fcc(A, RHO).repeat((6, 5, 5)), 1e-3)
    atoms.positions += np.random.default_rng(2).normal(scale=1e-3 * A, size=(len(atoms), 3))
    atoms.positions[:5] += 3 * atoms.cell[0] - atoms.cell[2]  # beads outside the cell
    scaled = Atoms(
        numbers=np.zeros(len(atoms), int),
        positions=atoms.positions / A,
        cell=atoms.cell / A,
        pbc=True,
    )
    cut = atoms.arrays["diameter"] / A / 2 * 1.01
    found = []
    for method in ("kdtree", "ase"):
        i, j, d, S = neighbour_pairs(scaled, cut, method)
        D = scaled.positions[j] + S @ scaled.cell - scaled.positions[i]
        np.testing.assert_allclose(np.linalg.norm(D, axis=1), d, rtol=1e-12)
        found.append(set(zip(i, j, map(tuple, S), strict=True)))
    assert found[0] == found[1] and len(found[0]) == 12 * len(atoms)
