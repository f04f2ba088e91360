"""One home for symmetry: species, the spglib cell, validated arguments, no global state."""

import subprocess
import sys
import warnings

import numpy as np
import pytest
from conftest import RHO, A

import granphon as gp
from granphon import spacegroup
from granphon.spacegroup import (
    inversion_permutation,
    irreducible_mesh,
    species,
    spglib_cell,
    symmetry,
)

BAD_TOLERANCES = [-1.0, 0.0, float("nan"), float("inf"), "tight", None]


def two_species():
    atoms = gp.make_packing(gp.sc(A, RHO).repeat((2, 1, 1)), diameter=A, density=[RHO, 2 * RHO])
    return atoms


def test_species_count_diameter_and_density():
    assert species(gp.hcp(A, RHO)).tolist() == [1, 1]
    assert species(two_species()).tolist() == [1, 2]
    atoms = gp.make_packing(gp.hcp(A, RHO), diameter=[A, 0.5 * A])
    assert len(set(species(atoms).tolist())) == 2


def test_spglib_cell_is_in_diameter_units():
    lattice, positions, numbers = spglib_cell(gp.fcc(2e-6, RHO))
    np.testing.assert_allclose(lattice, np.asarray(gp.fcc(1.0, RHO).cell), rtol=1e-12)
    assert positions.shape == (1, 3) and numbers.tolist() == [1]


def test_species_needs_a_packing():
    from ase import Atoms

    with pytest.raises(gp.GranphonError, match="diameter"):
        species(Atoms("Cu", cell=np.eye(3), pbc=True))


@pytest.mark.parametrize("tolerance", BAD_TOLERANCES)
def test_bad_symmetry_tolerance_raises_instead_of_crashing_spglib(tolerance):
    with pytest.raises(gp.GranphonError, match="tolerance"):
        gp.symmetry(gp.fcc(A, RHO), tolerance=tolerance)


@pytest.mark.parametrize("symprec", BAD_TOLERANCES)
def test_bad_mesh_tolerance_raises(fcc_crystal, symprec):
    with pytest.raises(gp.GranphonError, match="symprec"):
        irreducible_mesh(fcc_crystal, 4, symprec=symprec)


@pytest.mark.parametrize("mesh", [0, (2, 2), 2.5, "four"])
def test_bad_mesh_raises(fcc_crystal, mesh):
    with pytest.raises(gp.GranphonError, match="mesh"):
        irreducible_mesh(fcc_crystal, mesh)


@pytest.mark.parametrize("old_handling", ["1", "0"])
def test_spglib_failure_is_a_granphon_error_in_both_error_modes(
    monkeypatch, fcc_crystal, old_handling
):
    # spglib's old error handling returns None (and warns); the new one raises SpglibError
    monkeypatch.setenv("SPGLIB_OLD_ERROR_HANDLING", old_handling)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no deprecation warning may escape
        with pytest.raises(gp.GranphonError, match="spglib could not find the symmetry"):
            gp.symmetry(fcc_crystal.atoms, tolerance=1e300)
        assert gp.symmetry(fcc_crystal.atoms).number == 225
        k, w = irreducible_mesh(fcc_crystal, 4)
        assert w.sum() == 64
        assert fcc_crystal.band_structure("seekpath", 20).tick_labels[0] == "G"


def test_nothing_global_is_set_in_spglib():
    code = (
        "import spglib, granphon as gp\n"
        "before = spglib.error.OLD_ERROR_HANDLING\n"
        "c = gp.paper_crystal()\n"
        "gp.symmetry(c.atoms); c.density_of_states(mesh=4); c.band_structure('seekpath', 10)\n"
        "assert spglib.error.OLD_ERROR_HANDLING == before, 'changed'\n"
        "import sys; assert 'phonopy' not in sys.modules\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr


def test_inversion_permutation():
    assert inversion_permutation(gp.fcc(A, RHO)).tolist() == [0]
    perm = inversion_permutation(gp.hcp(A, RHO))
    assert sorted(perm.tolist()) == [0, 1]
    from ase.build import bulk

    zb = bulk("ZnS", "zincblende", a=4 * A / np.sqrt(3))
    atoms = gp.make_packing(zb, diameter=[1.2 * A, 0.8 * A], density=RHO)
    assert inversion_permutation(atoms) is None


def test_old_homes_still_export_the_moved_names():
    import granphon.bands
    import granphon.build
    import granphon.dos
    import granphon.dynamics

    assert gp.symmetry is granphon.build.symmetry is spacegroup.symmetry is symmetry
    assert granphon.build.SymmetryReport is spacegroup.SymmetryReport
    assert granphon.build._species is species
    assert granphon.dos.irreducible_mesh is irreducible_mesh
    assert granphon.bands.seekpath_points is spacegroup.seekpath_points
    for module in (granphon.bands, granphon.build, granphon.dos, granphon.dynamics):
        for name in module.__all__:
            assert hasattr(module, name), (module.__name__, name)
