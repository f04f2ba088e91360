"""Packings through extxyz, and the output-file guards shared by the writers."""

from __future__ import annotations

import ase.io
import numpy as np
import pytest

import granphon
from granphon import GranphonError, GranularCrystal
from granphon.io import check_output_path
from granphon.io.ase import LENGTH_UNIT_KEY, read_extxyz, write_extxyz


@pytest.fixture
def packing():
    atoms = granphon.hcp(1.234567891e-3, 2500.0).repeat((2, 1, 1))
    atoms.arrays["density"][1] = 7812.345678
    atoms.set_array("batch", np.arange(len(atoms)))
    return atoms


def test_extxyz_round_trip_keeps_positions_and_per_bead_arrays(packing, tmp_path):
    path = tmp_path / "packing.extxyz"
    write_extxyz(packing, path)
    back = read_extxyz(path)
    a = 1.234567891e-3
    np.testing.assert_allclose(back.cell, packing.cell, rtol=0, atol=1e-15 * a)
    # lengths are written in units of the bead diameter: 8 decimals -> 1e-8 a
    np.testing.assert_allclose(back.positions, packing.positions, rtol=0, atol=1e-8 * a)
    np.testing.assert_allclose(back.arrays["diameter"], packing.arrays["diameter"], rtol=1e-9)
    np.testing.assert_allclose(back.arrays["density"], packing.arrays["density"], rtol=1e-12)
    np.testing.assert_array_equal(back.arrays["batch"], packing.arrays["batch"])
    assert LENGTH_UNIT_KEY not in back.info
    # the dynamics of the packing survive the trip
    law = granphon.LinearContact(2e5, 1.6e5, 1e-4, 1e-4)
    k = np.random.default_rng(0).normal(size=(4, 3)) * 1e3
    w0 = GranularCrystal(packing, law).omega(k)
    w1 = GranularCrystal(back, law).omega(k)
    assert np.max(np.abs(w1 - w0)) / np.max(w0) < 1e-7


def test_plain_ase_sees_the_arrays_and_the_length_unit(packing, tmp_path):
    path = tmp_path / "packing.extxyz"
    write_extxyz(packing, path)
    plain = ase.io.read(path, format="extxyz")
    assert {"diameter", "density", "batch"} <= set(plain.arrays)
    unit = plain.info[LENGTH_UNIT_KEY]
    np.testing.assert_allclose(plain.positions * unit, packing.positions, atol=1e-8 * unit)


def test_plain_ase_extxyz_in_metres_reads_back(tmp_path):
    atoms = granphon.fcc(2e-3, 2000.0)
    path = tmp_path / "plain.xyz"
    ase.io.write(path, atoms, format="extxyz")
    back = read_extxyz(path)
    np.testing.assert_allclose(back.cell, atoms.cell, atol=1e-15)
    np.testing.assert_allclose(back.arrays["diameter"], 2e-3)


def test_several_packings_in_one_file(packing, tmp_path):
    path = tmp_path / "many.extxyz"
    other = granphon.fcc(3e-3, 1000.0)
    write_extxyz([packing, other], path)
    both = read_extxyz(path, index=":")
    assert len(both) == 2
    np.testing.assert_allclose(both[1].arrays["diameter"], 3e-3, rtol=1e-9)
    np.testing.assert_allclose(read_extxyz(path).cell, other.cell, rtol=1e-12)


def test_existing_file_is_not_overwritten_without_force(packing, tmp_path):
    path = tmp_path / "p.extxyz"
    write_extxyz(packing, path)
    with pytest.raises(GranphonError, match="force=True"):
        write_extxyz(packing, path)
    write_extxyz(granphon.sc(), path, force=True)
    assert len(read_extxyz(path)) == 1


def test_missing_directory_and_directory_as_file_are_refused(packing, tmp_path):
    with pytest.raises(GranphonError, match="does not exist"):
        write_extxyz(packing, tmp_path / "nope" / "p.extxyz")
    with pytest.raises(GranphonError, match="directory"):
        check_output_path(tmp_path)


def test_reading_what_is_not_a_packing_names_the_fix(tmp_path):
    with pytest.raises(GranphonError, match="no such file"):
        read_extxyz(tmp_path / "absent.extxyz")
    path = tmp_path / "atoms.xyz"
    ase.io.write(path, ase.Atoms("Cu", cell=np.eye(3), pbc=True), format="extxyz")
    with pytest.raises(GranphonError, match="make_packing"):
        read_extxyz(path)
    with pytest.raises(GranphonError, match="packing"):
        write_extxyz(ase.Atoms("Cu", cell=np.eye(3), pbc=True), tmp_path / "x.extxyz")


def test_one_output_check_for_every_writer(tmp_path):
    from granphon.io import check_output_paths

    ok = check_output_path(str(tmp_path / "a.PNG"), suffixes=("png", ".pdf"))
    assert ok == tmp_path / "a.PNG"
    with pytest.raises(GranphonError, match=r"end with one of \.png, \.pdf"):
        check_output_path(tmp_path / "a.txt", suffixes=("png", "pdf"))
    with pytest.raises(GranphonError, match="string or path"):
        check_output_path(3)
    (tmp_path / "b.csv").write_text("keep")
    (tmp_path / "c.csv").write_text("keep")
    with pytest.raises(GranphonError, match="b.csv'.*c.csv'.*already exist.*force=True"):
        check_output_paths([tmp_path / "b.csv", tmp_path / "c.csv", tmp_path / "d.csv"])
    paths = check_output_paths([tmp_path / "b.csv", tmp_path / "d.csv"], force=True)
    assert paths == [tmp_path / "b.csv", tmp_path / "d.csv"]
    assert (tmp_path / "b.csv").read_text() == "keep"
