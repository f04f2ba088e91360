"""Time-domain simulation of 2D-periodic packings (slabs) with and without a wall.

Independent routes: an independent GranularCrystal of the supercell (its own contact
and wall detection, its D(Gamma)); the slab's own band structure at the supercell's
wave vectors; the bulk bands projected on the slab's plane (granphon.lowdim.slab_bulk)
for the surface branch lying below the bulk continuum.
"""

import numpy as np
import pytest
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.errors import GranphonError
from granphon.lowdim import slab_bulk
from granphon.simulate import layered_supercell, wave_propagation
from granphon.simulate.integrate import LinearKernel

BOTTOM = gp.Wall((0.0, 0.0, -A / 2), (0.0, 0.0, 1.0))


@pytest.fixture(scope="module")
def slab_atoms():
    return gp.build.slab(gp.fcc(A, RHO), (0, 0, 1), 10)


def _crystal(slab_atoms, walled):
    return gp.GranularCrystal(slab_atoms, PAPER_LAW, walls=[BOTTOM] if walled else None)


@pytest.mark.parametrize("walled", [False, True])
def test_slab_kernel_force_equals_independent_supercell_dynamical_matrix(slab_atoms, walled):
    crystal = _crystal(slab_atoms, walled)
    sc = layered_supercell(crystal, 8, (2, 1), direction=crystal.cell[0])
    assert list(sc.pbc) == [True, False, True]  # not repeated along the slab normal
    assert np.allclose(sc.kpoints[:, 2], 0)
    big = gp.GranularCrystal(sc.to_atoms(), PAPER_LAW, walls=crystal.walls)
    assert big.n_beads == sc.n_beads == 8 * 10
    assert len(big.wall_contacts) == (8 if walled else 0)  # every bottom bead, once
    assert len(big.contacts) == sum(len(ids) for ids in sc.contact_ids) * sc.n_cells
    D = big.dynamical_matrix(np.zeros(3)).real
    s = np.sqrt(big.mass_vector)
    K = s[:, None] * D * s[None, :]
    q = np.random.default_rng(1).normal(size=(sc.n_beads, 6))
    out = np.empty_like(q)
    force = LinearKernel(sc)(q, out) * sc.mass_vector
    want = -(K @ q.ravel())
    assert np.abs(force.ravel() - want).max() < 1e-12 * np.abs(want).max()
    # the supercell's modes are the slab's modes at the folded wave vectors
    w2 = np.linalg.eigvalsh(D)
    folded = np.sort(crystal.omega(sc.kpoints).ravel())
    assert np.allclose(np.sqrt(np.clip(np.sort(w2), 0, None)), folded, atol=1e-6 * folded.max())


def _resolved(ridge, branches, bin_):
    """A ridge is checked unless two distinct branches (1/10 bin apart or more) lie
    within 3 bins of it: those merge into one peak at this resolution."""
    near = np.unique(np.round(branches[np.abs(branches - ridge) < 3 * bin_] / (0.1 * bin_)))
    return len(near) <= 1 or np.ptp(near) < 10


@pytest.mark.parametrize("walled", [False, True])
def test_slab_ridges_lie_on_slab_bands_including_the_surface_branch(slab_atoms, walled):
    crystal = _crystal(slab_atoms, walled)
    d = crystal.cell[0] / np.linalg.norm(crystal.cell[0])
    res = wave_propagation(crystal, "L", 64, (1, 1), 512, direction=d)
    rd = res.ridges(threshold=0.05, correct_verlet=True)
    k, omega = res.branches(rd.k)
    assert np.allclose(omega, crystal.omega(k[:, None] * d))
    bin_ = rd.resolution
    bulk = gp.GranularCrystal(slab_bulk(gp.fcc(A, RHO)), PAPER_LAW)
    kz = np.linspace(0, 1, 41)[:, None] * bulk.reciprocal_cell[2]
    checked, surface = 0, 0
    for q in range(1, len(k)):
        peaks = rd.omega[q][np.isfinite(rd.omega[q])]
        for p in peaks:
            if _resolved(p, omega[q], bin_):
                checked += 1
                assert np.min(np.abs(omega[q] - p)) < 0.5 * bin_
        bulk_min = bulk.omega(k[q] * d + kz)[:, 0].min()
        lowest = omega[q][omega[q] > 1.5 * bin_][0]
        first_zone = k[q] <= np.pi / np.linalg.norm(crystal.cell[0]) * (1 + 1e-9)
        if first_zone and lowest < bulk_min - 3 * bin_:  # surface branch below the bulk
            surface += 1
            assert np.min(np.abs(peaks - lowest)) < 0.5 * bin_
    assert checked >= 15  # measured: 21 ridges free, 17 walled (docs/simulation.md)
    assert surface >= 8


def test_slab_supercell_refuses_repeats_along_the_normal_and_out_of_plane_directions(
    slab_atoms,
):
    crystal = _crystal(slab_atoms, False)
    with pytest.raises(GranphonError, match=r"cross_section.*\(2, 1\)"):
        layered_supercell(crystal, 8, (2, 2), direction=crystal.cell[0])
    with pytest.raises(GranphonError, match="periodic direction"):
        layered_supercell(crystal, 8, (1, 1), direction=(0, 0, 1))
