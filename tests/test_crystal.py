"""GranularCrystal as an immutable object; its contact list; where its names live."""

import dataclasses

import numpy as np
import pytest
from conftest import RHO, A

import granphon as gp
from granphon.contact_list import _positive_shifts
from granphon.errors import ReadOnlyError


@pytest.fixture
def crystal(paper_contact):
    # a fresh crystal per test: the tests below try to change it
    return gp.GranularCrystal(gp.hcp(A, RHO), paper_contact.with_rotational(1e-4, 1e-4))


K = np.array([[0.3, -0.2, 0.7], [0.0, 0.0, 0.0], [1.1, 0.4, -0.5]]) * np.pi / A

ARRAYS = ["onsite", "offsite", "mass", "inertia"]
CONTACT_ARRAYS = [f.name for f in dataclasses.fields(gp.crystal.Contacts)]


@pytest.mark.parametrize("name", ARRAYS)
def test_crystal_arrays_are_read_only(crystal, name):
    before = crystal.omega(K)
    with pytest.raises(ValueError, match="read-only"):
        getattr(crystal, name)[0] *= 2.0
    with pytest.raises(ValueError, match="read-only"):
        getattr(crystal, name).fill(0.0)
    np.testing.assert_array_equal(crystal.omega(K), before)


@pytest.mark.parametrize("name", CONTACT_ARRAYS)
def test_contact_list_is_frozen_and_read_only(crystal, name):
    before = crystal.omega(K)
    arr = getattr(crystal.contacts, name)
    assert not arr.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        arr[0] = arr[-1] + 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(crystal.contacts, name, arr.copy())
    np.testing.assert_array_equal(crystal.omega(K), before)


@pytest.mark.parametrize(
    "name", ARRAYS + ["contacts", "contact", "atoms", "tolerance", "cell", "dynamics", "_dyn"]
)
def test_crystal_attributes_cannot_be_rebound_or_deleted(crystal, name, paper_contact):
    before = crystal.omega(K)
    new = {"contact": paper_contact, "atoms": gp.fcc(A, RHO), "tolerance": 0.1}.get(name, None)
    with pytest.raises(ReadOnlyError, match="build a new crystal"):
        setattr(crystal, name, new)
    with pytest.raises(AttributeError, match="build a new crystal"):  # also an AttributeError
        delattr(crystal, name)
    with pytest.raises(gp.GranphonError, match="immutable"):  # and a GranphonError
        crystal.brand_new_attribute = 1
    np.testing.assert_array_equal(crystal.omega(K), before)


@pytest.mark.parametrize("how", ["deepcopy", "pickle"])
def test_copies_of_a_crystal_are_immutable_too(crystal, how):
    import copy
    import pickle

    before = crystal.omega(K)
    other = copy.deepcopy(crystal) if how == "deepcopy" else pickle.loads(pickle.dumps(crystal))
    for arr in [getattr(other, n) for n in ARRAYS] + [
        getattr(other.contacts, n) for n in CONTACT_ARRAYS
    ]:
        assert not arr.flags.writeable
    with pytest.raises(ReadOnlyError, match="build a new crystal"):
        other.onsite = None
    np.testing.assert_array_equal(other.omega(K), before)


def test_atoms_and_cell_are_copies(crystal):
    before = crystal.omega(K)
    atoms = crystal.atoms
    atoms.positions[0] += 0.1 * A
    atoms.arrays["diameter"][:] *= 2
    atoms.arrays["density"][:] *= 3
    atoms.set_cell(2 * atoms.cell, scale_atoms=False)
    crystal.cell[0, 0] = 1.0
    crystal.diameter[:] = 1.0
    assert np.allclose(crystal.atoms.arrays["diameter"], A)
    assert np.allclose(crystal.atoms.arrays["density"], RHO)
    np.testing.assert_array_equal(crystal.omega(K), before)
    # the way to change a crystal: build a new one from a changed copy
    denser = crystal.atoms
    denser.arrays["density"][:] *= 4
    heavier = gp.GranularCrystal(denser, crystal.contact)
    np.testing.assert_allclose(heavier.omega(K), before / 2, rtol=1e-10)
    np.testing.assert_array_equal(crystal.omega(K), before)


def test_contacts_dataclass_copies_its_input(crystal):
    c = crystal.contacts
    mine = np.array(c.k_n)
    built = gp.crystal.Contacts(
        *(getattr(c, f) for f in CONTACT_ARRAYS[:7]),
        mine,
        *(getattr(c, f) for f in CONTACT_ARRAYS[8:]),
    )
    mine[0] = -1.0  # the caller's array stays the caller's and stays writeable
    assert built.k_n[0] == c.k_n[0] and not built.k_n.flags.writeable


def test_positive_shifts_is_an_exact_lexicographic_order():
    shifts = np.array(
        [
            [0, 0, 1],
            [0, 0, -1],
            [0, 1, -5],
            [0, -1, 5],
            [1, -2000, -3000],
            [-1, 2000, 3000],
            [0, 1000, -1_000_000],
            [0, -1000, 1_000_000],
            [0, 0, 0],
            [1001, 0, 0],
            [-1001, 0, 0],
            [0, -1, 1000],  # the old key 1000 * s_y + s_z called this positive
            [2**40, -(2**41), 0],
        ]
    )
    expected = [True, False, True, False, True, False, True, False, False, True, False, False, True]
    np.testing.assert_array_equal(_positive_shifts(shifts), expected)
    nonzero = np.any(shifts != 0, axis=1)
    # exactly one of s and -s is kept, none of 0
    np.testing.assert_array_equal(_positive_shifts(shifts) ^ _positive_shifts(-shifts), nonzero)


def test_a_bead_touching_its_own_images_keeps_each_contact_once(paper_contact):
    # simple cubic: bead 0 touches its six images; the list holds each contact twice
    crystal = gp.GranularCrystal(gp.sc(A, RHO), paper_contact)
    c = crystal.contacts
    assert len(c) == 6 and c.n_undirected == 3
    np.testing.assert_array_equal(c.shift[c.reverse], -c.shift)
    assert _positive_shifts(c.shift[:3]).all() and not _positive_shifts(c.shift[3:]).any()


def test_contact_law_names_live_in_contacts_and_stay_importable_from_crystal():
    import granphon.contacts as contacts
    import granphon.crystal as crystal

    for name in ("contact_blocks", "cross_matrix"):
        assert getattr(crystal, name) is getattr(contacts, name)
        assert name in crystal.__all__ and name in contacts.__all__


def test_mode_character_is_shared_by_the_crystal_and_the_continuum():
    import granphon.character as character
    import granphon.continuum.models as models
    import granphon.dynamics as dynamics

    assert dynamics.mode_character is character.mode_character
    assert dynamics.mode_labels is character.mode_labels
    assert models.classify is character.classify


def test_direction_at_gamma_is_used_by_both_solvers(crystal):
    k = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.4 * np.pi / A]])
    modes = crystal.modes(k, direction=[0.0, 0.0, 2.0])
    cont = gp.continuum.Cosserat(crystal).solve(k, direction=[0.0, 0.0, 2.0])
    for m in (modes, cont):
        assert np.all(np.isfinite(m.longitudinal)) and np.all(np.isfinite(m.axial))
    assert np.isnan(crystal.modes(k).longitudinal[0]).all()
    with pytest.raises(gp.GranphonError, match="direction"):
        crystal.modes(k, direction=np.ones((3, 3)))
