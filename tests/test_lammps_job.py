"""Writing a LAMMPS run (granphon.io.lammps.job, .box, .components), without LAMMPS:
the data file and input script, the job's metadata, the kick names, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import A
from test_lammps import paper

import granphon
from granphon import GranphonError, LinearContact, lammps
from granphon.crystal import GranularCrystal
from granphon.io.lammps import components as lammps_components
from granphon.simulate import layered_supercell, supercell_omega_max


def test_written_run_is_precompressed_fcc_with_the_required_settings(tmp_path):
    crystal = paper(True)
    job = lammps.write_lammps(
        crystal, tmp_path, n_layers=16, cross_section=(2, 2), n_samples=64, sample_every=5
    )
    text = job.input_file.read_text()
    lines = [ln.strip() for ln in text.splitlines()]
    for required in (
        "units si",
        "atom_style sphere",
        "comm_modify vel yes",
        "pair_style granular",
        "fix integrate all nve/sphere",
    ):
        assert required in lines
    assert any(ln.startswith("velocity kick set") and ln.endswith("units box") for ln in lines)
    skin = float(next(ln for ln in lines if ln.startswith("neighbor")).split()[1])
    assert skin == pytest.approx(0.01 * A)  # not LAMMPS's SI default of 1 mm
    assert f"run {5 * 63}" in lines
    # the data file: 16 layers x 2 x 2 beads, every nearest pair overlapping by 1e-5 a
    data = (tmp_path / "data.granphon").read_text().splitlines()
    start = data.index("Atoms # sphere") + 2
    table = np.loadtxt(data[start:])
    assert table.shape == (64, 7)
    box = np.array([float(data[i].split()[1]) for i in (5, 6, 7)])
    np.testing.assert_allclose(box, np.array([8 * np.sqrt(2), 2, 2]) * A * (1 - 1e-5), rtol=1e-13)
    pos = table[:, 4:]
    diff = pos[:, None] - pos[None]
    diff -= box * np.round(diff / box)
    dist = np.linalg.norm(diff, axis=-1)
    np.fill_diagonal(dist, np.inf)
    near = dist < 1.01 * A
    overlap = 1 - dist[near] / A
    np.testing.assert_allclose(overlap, 1e-5, rtol=1e-6)
    # 12 contacts per bead; in the 2 x 2 cross section the in-plane partners at +-a y
    # are one bead (and those at +-a z), so 4 + 4 + 2 = 10 distinct partners
    assert np.all(near.sum(1) == 10)
    assert np.all(dist[~near] > 1.3 * A)
    # layer l at x = (l + 1/2) * spacing, in the middle of its bin
    spacing = A / np.sqrt(2) * (1 - 1e-5)
    assert job.layer_spacing == pytest.approx(spacing, rel=1e-14)
    frac = pos[:, 0] / spacing - 0.5
    np.testing.assert_allclose(frac, np.round(frac), atol=1e-9)
    assert np.all(np.bincount(np.round(frac).astype(int)) == 4)
    # the kick stays far below the static overlap: |u| ~ v / omega << 1e-5 a
    assert job.amplitude / 2e5 < 1e-5 * A * 0.1


def test_input_script_is_a_pure_function_of_the_job():
    """No file system: the script follows from the job's fields alone."""
    (coef,) = lammps.granular_coefficients(paper(True))
    job = lammps.LammpsJob(
        directory=Path("/nonexistent/run"),
        n_beads=64,
        n_layers=16,
        layer_spacing=1e-3,
        timestep=2e-8,
        sample_every=5,
        n_samples=64,
        precompression=1e-5,
        excitation="wz",
        amplitude=0.25,
        axis=2,
        coefficients=(coef,),
    )
    text = lammps.input_script(job, comment="my law")
    assert text == lammps.input_script(job, comment="my law")
    lines = text.splitlines()
    assert lines[0] == "# granphon -> LAMMPS: 64 beads, 16 layers along z"
    assert lines[1] == "# my law"
    assert coef.pair_coeff() in lines
    assert "timestep 2e-08" in lines
    assert "region kick block INF INF INF INF 0.0 0.001 units box" in lines
    assert "velocity kick set 0.0 0.0 0.0 sum no units box" in lines
    assert "set group kick omega 0.0 0.0 0.25" in lines
    assert "compute layer all chunk/atom bin/1d z 0.0 0.001 units box" in lines
    assert any(ln.startswith("fix samples all ave/chunk 5 1 5 layer") for ln in lines)
    assert lines[-1] == f"run {5 * 63}"
    assert float(next(ln for ln in lines if ln.startswith("neighbor")).split()[1]) == 0.01 * A
    assert lammps.input_script(job).splitlines()[1].startswith("# written by")


def test_job_round_trips_through_its_metadata(tmp_path):
    crystal = paper(True)
    job = lammps.write_lammps(crystal, tmp_path, n_layers=8, n_samples=16, excitation="R")
    assert lammps.read_job(tmp_path) == job
    assert lammps.read_job(tmp_path).coefficients == job.coefficients
    meta = json.loads((tmp_path / "granphon-lammps.json").read_text())
    assert meta["excitation"] == "wx" and meta["axis"] == 0
    # one omega_max: the simulation's exact maximum of the same layered supercell
    sc = layered_supercell(crystal, 8, (2, 2))
    assert meta["omega_max"] == supercell_omega_max(sc)
    assert job.timestep == pytest.approx(2 * np.pi / meta["omega_max"] / 40, rel=1e-15)
    assert job.input_file.read_text() == lammps.input_script(
        job, f"cross section 2x2, {crystal.contact!r}"
    )
    # the command that runs it, on one rank and through an MPI launcher
    assert job.command() == ["lmp", "-in", "in.granphon", *job.lammps_arguments()]
    assert job.command(4, lmp="/x/lmp", mpirun="/x/mpirun")[:4] == [
        "/x/mpirun",
        "-np",
        "4",
        "/x/lmp",
    ]


def test_writing_to_a_missing_directory_names_the_fix(tmp_path):
    with pytest.raises(GranphonError, match="does not exist.*mkdir"):
        lammps.write_lammps(paper(False), tmp_path / "nope", n_layers=8)


def test_existing_run_is_overwritten(tmp_path):
    lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16)
    first = {p.name: p.stat().st_size for p in tmp_path.iterdir()}
    lammps.write_lammps(paper(False), tmp_path, n_layers=10, n_samples=16)
    assert {p.name: p.stat().st_size for p in tmp_path.iterdir()} != first
    lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16, force=True)
    lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16, overwrite=True)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"excitation": "spin"}, "unknown excitation"),
        ({"direction": (1, 1, 0)}, "direction must be"),
        ({"timestep": 1e-5}, "too large"),
        ({"n_layers": 7}, "multiple of 2"),
        ({"precompression": 0.0}, "precompression"),
        ({"precompression": 0.05}, r"precompression must be in \(0, 1e-2\)"),
        ({"n_samples": 4}, "n_samples"),
        ({"sample_every": 2.5}, "sample_every"),
        ({"amplitude": -1.0}, "amplitude"),
    ],
)
def test_bad_run_parameters_raise_granphon_errors(tmp_path, kwargs, match):
    args = {"n_layers": 8, "n_samples": 16, **kwargs}
    with pytest.raises(GranphonError, match=match):
        lammps.write_lammps(paper(False), tmp_path, **args)


@pytest.mark.parametrize(
    "axis, names",
    [
        ("x", {"L": "vx", "T": "vy", "T2": "vz", "R": "wx", "RT": "wz"}),
        # the paper's supercell along z: t1 = y, t2 = -x (a kick along -x is along x)
        ("z", {"L": "vz", "T": "vy", "T2": "vx", "R": "wz", "RT": "wx"}),
    ],
)
def test_excitation_names_are_the_simulations_in_the_supercell_frame(tmp_path, axis, names):
    sc = layered_supercell(paper(False), 8, (2, 2), direction=np.eye(3)["xyz".index(axis)])
    frame = np.array([sc.direction, *sc.transverse])
    for name, comp in names.items():
        assert lammps_components.resolve_component(name, frame) == comp
        assert lammps_components.resolve_component(name.lower(), frame) == comp
    for comp in lammps.COMPONENTS:  # Cartesian components are taken as they are
        assert lammps_components.resolve_component(comp, frame) == comp
    job = lammps.write_lammps(
        paper(False), tmp_path, n_layers=8, n_samples=16, direction=axis, excitation="T2"
    )
    assert job.excitation == names["T2"]
    np.testing.assert_array_equal(job.frame, frame)
    assert lammps.read_job(tmp_path) == job
    data = np.arange(16 * 8 * 3.0).reshape(16, 8, 3)
    samples = lammps.LayerSamples(np.arange(16.0), data, -data, 1e-3, 1e-6, frame=job.frame)
    for name, comp in names.items():
        i = lammps.COMPONENTS.index(comp)
        want = data[:, :, i] if i < 3 else -data[:, :, i - 3]
        np.testing.assert_array_equal(samples.component(name), want)


def test_kicks_off_the_box_axes_name_the_component():
    frame = np.array([[1.0, 0, 0], [0, 1, 1] / np.sqrt(2), [0, -1, 1] / np.sqrt(2)])
    with pytest.raises(GranphonError, match="not along a box axis.*vx"):
        lammps_components.resolve_component("T", frame)


def test_metadata_of_earlier_versions_still_reads(tmp_path):
    old = {  # granphon.lammps before the io/lammps package: axis by name, no coefficients
        "n_beads": 32,
        "n_layers": 8,
        "layer_spacing": 1e-3,
        "timestep": 1e-8,
        "sample_every": 10,
        "n_samples": 16,
        "precompression": 1e-5,
        "axis": "z",
        "excitation": "vy",
        "amplitude": 1e-4,
        "omega_max": 1e6,
        "units": "SI: m, s, m/s, rad/s",
    }
    (tmp_path / "granphon-lammps.json").write_text(json.dumps(old))
    job = lammps.read_job(tmp_path)
    assert (job.axis, job.n_layers, job.sample_dt, job.coefficients) == (2, 8, 1e-7, ())


def test_bad_run_arguments_raise_before_running(tmp_path):
    job = lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16)
    with pytest.raises(GranphonError, match="ranks must be an integer >= 1"):
        lammps.run_lammps(job, ranks=0)
    with pytest.raises(GranphonError, match="in-process run uses one rank"):
        lammps.run_lammps(tmp_path, ranks=2, in_process=True)
    with pytest.raises(GranphonError, match="expected a granphon GranularCrystal"):
        lammps.write_lammps("fcc", tmp_path, force=True)


def test_beads_that_only_nearly_touch_are_refused(tmp_path):
    # granphon counts a gap of 1e-4 a as a contact (tolerance 1e-3); LAMMPS would not
    atoms = granphon.make_packing(granphon.fcc(A), diameter=A * (1 - 1e-4))
    crystal = GranularCrystal(atoms, LinearContact(2e5, 1.6e5))
    with pytest.raises(GranphonError, match="stays open after the pre-compression"):
        lammps.write_lammps(crystal, tmp_path, n_layers=8, n_samples=16)


def test_reading_a_directory_without_a_run_names_the_fix(tmp_path):
    with pytest.raises(GranphonError, match="write_lammps"):
        lammps.read_layer_samples(tmp_path)
