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
    write_extxyz(path, packing)
    back = read_extxyz(path)
    a = 1.234567891e-3
    # 17 significant digits: bit for bit
    np.testing.assert_array_equal(back.cell, packing.cell)
    np.testing.assert_array_equal(back.positions, packing.positions)
    np.testing.assert_array_equal(back.arrays["diameter"], packing.arrays["diameter"])
    np.testing.assert_array_equal(back.arrays["density"], packing.arrays["density"])
    assert a == back.arrays["diameter"][0]
    np.testing.assert_array_equal(back.arrays["batch"], packing.arrays["batch"])
    assert LENGTH_UNIT_KEY not in back.info
    # the dynamics of the packing survive the trip
    law = granphon.LinearContact(2e5, 1.6e5, 1e-4, 1e-4)
    k = np.random.default_rng(0).normal(size=(4, 3)) * 1e3
    w0 = GranularCrystal(packing, law).omega(k)
    w1 = GranularCrystal(back, law).omega(k)
    assert np.max(np.abs(w1 - w0)) / np.max(w0) < 1e-12


def test_plain_ase_read_gives_metres(packing, tmp_path):
    # rattled by 0.1 um: ASE's own %16.8f would keep 1e-8 m, a 1e-5 relative error
    packing.positions += np.random.default_rng(3).normal(0, 1e-7, packing.positions.shape)
    path = tmp_path / "packing.extxyz"
    write_extxyz(path, packing)
    plain = ase.io.read(path)  # no format, no unit: what ase gui and OVITO see
    assert {"diameter", "density", "batch"} <= set(plain.arrays)
    assert LENGTH_UNIT_KEY not in plain.info
    scale = np.abs(packing.positions).max()
    assert np.abs(plain.positions - packing.positions).max() <= 1e-12 * scale
    assert np.abs(plain.cell - packing.cell).max() <= 1e-12 * scale
    np.testing.assert_allclose(plain.arrays["diameter"], 1.234567891e-3, rtol=1e-15)
    assert tuple(plain.pbc) == (True, True, True)
    # ASE's own writer loses digits, granphon's does not
    ase.io.write(tmp_path / "ase.extxyz", packing, format="extxyz")
    lossy = ase.io.read(tmp_path / "ase.extxyz")
    assert np.abs(lossy.positions - packing.positions).max() > 1e-12 * scale


def test_old_argument_order_and_old_unit_files_still_work(packing, tmp_path):
    path = tmp_path / "old.extxyz"
    with pytest.warns(DeprecationWarning, match=r"write_extxyz\(filename, atoms\)"):
        write_extxyz(packing, path)
    np.testing.assert_array_equal(read_extxyz(path).positions, packing.positions)
    # earlier granphon files: lengths in units of the diameter, the unit in the comment
    unit = 1.234567891e-3
    scaled = packing.copy()
    scaled.set_cell(np.asarray(packing.cell) / unit, scale_atoms=False)
    scaled.set_positions(packing.positions / unit)
    scaled.set_array("diameter", packing.arrays["diameter"] / unit)
    scaled.info[LENGTH_UNIT_KEY] = unit
    ase.io.write(path, scaled, format="extxyz")
    back = read_extxyz(path)
    np.testing.assert_allclose(back.positions, packing.positions, rtol=0, atol=1e-8 * unit)
    np.testing.assert_allclose(back.arrays["diameter"], unit, rtol=1e-8)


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
    write_extxyz(path, [packing, other])
    both = read_extxyz(path, index=":")
    assert len(both) == 2
    np.testing.assert_allclose(both[1].arrays["diameter"], 3e-3, rtol=1e-9)
    np.testing.assert_allclose(read_extxyz(path).cell, other.cell, rtol=1e-12)


def test_existing_file_is_overwritten_as_ase_does(packing, tmp_path):
    path = tmp_path / "p.extxyz"
    write_extxyz(path, packing)
    write_extxyz(path, granphon.sc())
    assert len(read_extxyz(path)) == 1
    write_extxyz(path, packing, force=True)  # still accepted
    assert len(read_extxyz(path)) == len(packing)


def test_missing_directory_and_directory_as_file_are_refused(packing, tmp_path):
    with pytest.raises(GranphonError, match="does not exist"):
        write_extxyz(tmp_path / "nope" / "p.extxyz", packing)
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
        write_extxyz(tmp_path / "x.extxyz", ase.Atoms("Cu", cell=np.eye(3), pbc=True))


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
    paths = check_output_paths([tmp_path / "b.csv", tmp_path / "d.csv"])  # existing: fine
    assert paths == [tmp_path / "b.csv", tmp_path / "d.csv"]
    inputs = [tmp_path / "c.csv", str(tmp_path / "b.csv")]
    for force in (False, True):
        with pytest.raises(GranphonError, match="b.csv'.*input file"):
            check_output_paths([tmp_path / "b.csv", tmp_path / "d.csv"], force, inputs=inputs)
    # the same file through another spelling of its name is still the input
    with pytest.raises(GranphonError, match="input file"):
        check_output_path(tmp_path / "." / "c.csv", inputs=[tmp_path / "c.csv"])
    assert (tmp_path / "b.csv").read_text() == "keep"
