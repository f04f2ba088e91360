"""Packings and their symmetry."""

import numpy as np
import pytest
from ase import Atoms
from conftest import RHO, A

import granphon as gp
from granphon.build import bead_inertia, bead_mass, make_packing


@pytest.mark.parametrize(
    "builder, kwargs, symbol, number, n",
    [
        (gp.fcc, {"orientation": "layers"}, "Fm-3m", 225, 1),
        (gp.fcc, {"orientation": "cubic"}, "Fm-3m", 225, 1),
        (gp.hcp, {}, "P6_3/mmc", 194, 2),
        (gp.bcc, {}, "Im-3m", 229, 1),
        (gp.sc, {}, "Pm-3m", 221, 1),
    ],
)
def test_space_groups_of_built_in_packings(builder, kwargs, symbol, number, n):
    atoms = builder(A, RHO, **kwargs)
    assert len(atoms) == n and all(atoms.pbc)
    report = gp.symmetry(atoms)
    assert report.international == symbol
    assert report.number == number


@pytest.mark.parametrize("builder, z", [(gp.fcc, 12), (gp.hcp, 12), (gp.bcc, 8), (gp.sc, 6)])
def test_coordination_numbers(builder, z, paper_contact):
    crystal = gp.GranularCrystal(builder(A, RHO), paper_contact)
    assert np.all(crystal.contacts.coordination(crystal.n_beads) == z)
    # every branch vector has the length of a bead diameter
    assert np.allclose(np.linalg.norm(crystal.contacts.vector, axis=1), A, rtol=1e-12)


def test_paper_layers_orientation_positions():
    # eq. eqvecposition: beads at a [l/sqrt2, m + l/2, n + l/2]
    atoms = gp.fcc(A, RHO, orientation="layers").repeat((2, 2, 2))
    rng = np.random.default_rng(0)
    for l, m, n in rng.integers(-3, 4, size=(20, 3)):
        r = A * np.array([l / np.sqrt(2), m + l / 2, n + l / 2])
        frac = np.linalg.solve(atoms.cell.T, r - atoms.positions[0])
        assert np.allclose(frac * 2 - np.round(frac * 2), 0, atol=1e-9)


def test_mass_and_inertia_of_a_homogeneous_sphere():
    atoms = gp.sc(A, RHO)
    m = bead_mass(atoms)[0]
    assert m == pytest.approx(RHO * 4 / 3 * np.pi * (A / 2) ** 3, rel=1e-14)
    assert bead_inertia(atoms)[0] == pytest.approx(2 / 5 * m * (A / 2) ** 2, rel=1e-14)


def test_symmetry_is_scale_invariant():
    assert gp.symmetry(gp.fcc(2e-6, RHO)).number == gp.symmetry(gp.fcc(2.0, RHO)).number == 225


def test_make_packing_from_plain_atoms():
    atoms = Atoms("Cu", positions=[[0, 0, 0]], cell=A * np.eye(3), pbc=True)
    packing = make_packing(atoms, diameter=A, density=RHO)
    assert np.allclose(packing.arrays["diameter"], A)
    assert "diameter" not in atoms.arrays  # the input is not modified


def test_unknown_lattice_and_orientation_raise():
    with pytest.raises(gp.GranphonError, match="unknown lattice"):
        gp.lattice("diamond")
    with pytest.raises(gp.GranphonError, match="orientation"):
        gp.fcc(A, RHO, orientation="hexagonal")


@pytest.mark.parametrize("bad", [0.0, -1e-3, float("nan"), float("inf")])
def test_non_positive_diameter_or_density_raise(bad):
    with pytest.raises(gp.GranphonError, match="diameter"):
        gp.fcc(bad, RHO)
    with pytest.raises(gp.GranphonError, match="density"):
        gp.fcc(A, bad)
    atoms = gp.sc(A, RHO)
    with pytest.raises(gp.GranphonError, match="diameter"):
        make_packing(atoms, diameter=bad)


def test_missing_per_bead_arrays_raise(paper_contact):
    atoms = Atoms("X", positions=[[0, 0, 0]], cell=A * np.eye(3), pbc=True)
    with pytest.raises(gp.GranphonError, match="make_packing"):
        gp.GranularCrystal(atoms, paper_contact)


def test_partly_periodic_cell_is_a_layer(paper_contact):
    """pbc = (T, T, F) makes a simple-cubic cell a square monolayer: 4 contacts per bead
    (it used to be refused; issue 10), and k along z is refused."""
    atoms = gp.sc(A, RHO)
    atoms.pbc = [True, True, False]
    crystal = gp.GranularCrystal(atoms, paper_contact)
    assert crystal.dimension == 2
    assert crystal.contacts.coordination(1).tolist() == [4]
    with pytest.raises(gp.GranphonError, match="periodic"):
        crystal.omega([0, 0, 10.0])
