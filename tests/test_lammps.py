"""LAMMPS interface: the contact-law mapping, the written run, and LAMMPS's spectra
on granphon's branches.

The mapping tests need no LAMMPS: they re-implement the small-motion kinematics of
LAMMPS's ``pair_style granular`` sub-models (hooke, linear_history, sds rolling, sds
twisting; from LAMMPS's granular_model.cpp and sub-model sources) and compare its forces and
torques with granphon's contact blocks.  The run tests are skipped when the
``granphon[lammps]`` extra is not installed.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
from ase import Atoms
from conftest import A

import granphon
from granphon import GranphonError, LinearContact, lammps
from granphon.crystal import GranularCrystal, contact_blocks
from granphon.io.lammps import job as lammps_job
from granphon.io.lammps.runtime import import_lammps
from granphon.simulate import find_ridges, layered_supercell, supercell_omega_max

HAVE_LAMMPS = lammps.lammps_available()
needs_lammps = pytest.mark.skipif(
    not HAVE_LAMMPS, reason='LAMMPS extra not installed (pip install "granphon[lammps]")'
)


def paper(rolling: bool) -> GranularCrystal:
    """The paper's crystal; rolling case of Fig. figdiscretedispersionCOH(a):
    G_B = K_N a^2 / 10, G_T = K_S a^2 / 10."""
    base = granphon.paper_crystal()
    if not rolling:
        return base
    c = base.contact
    return granphon.paper_crystal(g_b=c.k_n * A**2 / 10, g_t=c.k_s * A**2 / 10)


def rocksalt_crystal(d1=2e-3, d2=1.5e-3) -> GranularCrystal:
    """Two bead sizes on a rock-salt lattice: every contact is between unequal beads."""
    L = d1 + d2
    fcc = np.array([[0, 0, 0], [0, 0.5, 0.5], [0.5, 0, 0.5], [0.5, 0.5, 0]])
    pos = np.concatenate([fcc, fcc + [0.5, 0, 0]]) * L
    atoms = Atoms("X8", positions=pos, cell=np.eye(3) * L, pbc=True)
    atoms.set_array("diameter", np.repeat([d1, d2], 4))
    atoms.set_array("density", np.full(8, 2000.0))
    return GranularCrystal(atoms, LinearContact(2.0e5, 1.6e5, 0.07, 0.05))


# --------------------------------------------------------------------------------------
# the mapping, without LAMMPS
# --------------------------------------------------------------------------------------
def lammps_contact_response(coef, r_i, r_j, n_ij, q_i, q_j):
    """Force and torque on bead i after the small motion q = (u, theta) of both beads,
    following LAMMPS's granular model: dx = x_i - x_j, n = dx/|dx|; the motion is
    integrated in one step dt = 1 from rest, so the velocities equal the displacements.

    hooke:           F_n = k_n * overlap, change -k_n (v_i - v_j).n dt along n
    linear_history:  xi_t += [v_t - (r_i w_i + r_j w_j) x n] dt,  f_s = -k_t xi_t,
                     torque_i = -(n x f_s) r_i
    sds rolling:     xi_r += R_eff (w_i - w_j) x n dt,  f_r = -k_roll xi_r,
                     torque_i += R_eff n x f_r
    sds twisting:    xi_w += (w_i - w_j).n dt,  torque_i += -k_twist xi_w n
    """
    n = -np.asarray(n_ij, float)  # LAMMPS's nx points from j to i
    v_i, w_i = q_i[:3], q_i[3:]
    v_j, w_j = q_j[:3], q_j[3:]
    vr = v_i - v_j
    vn = (vr @ n) * n
    vt = vr - vn
    wr = r_i * w_i + r_j * w_j
    vtr = vt - np.cross(wr, n)
    f_normal = -coef.k_n * (vr @ n) * n  # overlap grows when i approaches j
    fs = -coef.k_t * vtr
    torque = -np.cross(n, fs) * r_i
    r_eff = r_i * r_j / (r_i + r_j)
    relrot = w_i - w_j
    fr = -coef.k_roll * r_eff * np.cross(relrot, n)
    torque = torque + r_eff * np.cross(n, fr)
    torque = torque - coef.k_twist * (relrot @ n) * n
    return np.concatenate([f_normal + fs, torque])


@pytest.mark.parametrize("crystal_name", ["paper_rolling", "rocksalt"])
def test_lammps_contact_kinematics_reproduce_granphon_contact_blocks(crystal_name):
    crystal = paper(True) if crystal_name == "paper_rolling" else rocksalt_crystal()
    coeffs = {(c.type_i, c.type_j): c for c in lammps.granular_coefficients(crystal)}
    d = crystal.atoms.arrays["diameter"]
    types = np.searchsorted(np.unique(d), d) + 1
    con = crystal.contacts
    H_ii, H_ij = contact_blocks(con.normal, con.r_i, con.r_j, con.k_n, con.k_s, con.g_b, con.g_t)
    rng = np.random.default_rng(7)
    for e in range(len(con)):
        q_i, q_j = rng.normal(size=6) * 1e-9, rng.normal(size=6) * 1e-9
        ti, tj = sorted((types[con.i[e]], types[con.j[e]]))
        got = lammps_contact_response(
            coeffs[ti, tj], con.r_i[e], con.r_j[e], con.normal[e], q_i, q_j
        )
        want = -(H_ii[e] @ q_i + H_ij[e] @ q_j)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_rolling_stiffness_is_16_gb_over_a_squared_for_equal_beads():
    crystal = paper(True)
    (coef,) = lammps.granular_coefficients(crystal)
    c = crystal.contact
    assert coef.effective_radius == pytest.approx(A / 4, rel=1e-15)
    assert coef.k_roll == pytest.approx(16 * c.g_b / A**2, rel=1e-14)
    assert coef.k_roll == pytest.approx(1.6 * c.k_n, rel=1e-14)  # G_B = K_N a^2 / 10
    assert coef.k_twist == c.g_t
    assert (coef.k_n, coef.k_t) == (c.k_n, c.k_s)
    line = coef.pair_coeff().split()
    assert line[:6] == ["pair_coeff", "1", "1", "hooke", repr(c.k_n), "0.0"]
    i = line.index("linear_history")
    assert float(line[i + 1]) == c.k_s and float(line[i + 2]) == 0.0
    assert float(line[i + 3]) >= 1e6  # never slides
    i = line.index("rolling")
    assert line[i + 1] == "sds" and float(line[i + 2]) == coef.k_roll
    i = line.index("twisting")
    assert line[i + 1] == "sds" and float(line[i + 2]) == c.g_t
    assert line[-2:] == ["damping", "velocity"]


def test_frictional_contacts_write_no_rolling_or_twisting_model():
    (coef,) = lammps.granular_coefficients(paper(False))
    line = coef.pair_coeff()
    assert "rolling" not in line and "twisting" not in line
    assert line.endswith("damping velocity")


def test_polydisperse_pairs_get_their_own_effective_radius():
    crystal = rocksalt_crystal(2e-3, 1.5e-3)
    coeffs = {(c.type_i, c.type_j): c for c in lammps.granular_coefficients(crystal)}
    assert set(coeffs) == {(1, 1), (1, 2), (2, 2)}
    r1, r2 = 0.75e-3, 1.0e-3  # type 1 = the smaller diameter
    assert coeffs[1, 2].k_roll == pytest.approx(0.07 * (r1 + r2) ** 2 / (r1 * r2) ** 2, rel=1e-14)
    assert coeffs[1, 1].k_roll == pytest.approx(0.07 / (r1 / 2) ** 2, rel=1e-14)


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


def test_existing_run_is_not_overwritten_silently(tmp_path):
    lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16)
    with pytest.raises(GranphonError, match="force=True"):
        lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16)
    lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16, force=True)
    lammps.write_lammps(paper(False), tmp_path, n_layers=8, n_samples=16, overwrite=True)


def test_missing_lammps_extra_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "lammps", None)  # import lammps -> ImportError
    with pytest.raises(GranphonError, match=r'pip install "granphon\[lammps\]"'):
        import_lammps()
    assert not lammps.lammps_available()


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
        assert lammps_job.resolve_component(name, frame) == comp
        assert lammps_job.resolve_component(name.lower(), frame) == comp
    for comp in lammps.COMPONENTS:  # Cartesian components are taken as they are
        assert lammps_job.resolve_component(comp, frame) == comp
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
        lammps_job.resolve_component("T", frame)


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


# --------------------------------------------------------------------------------------
# LAMMPS runs: ridges on granphon's branches
# --------------------------------------------------------------------------------------
CASES = {
    # name: (rolling resistance, kicked component = analysed component, axis)
    "frictional-T": (False, "vy", "x"),
    "frictional-L": (False, "vx", "x"),
    "rolling-T": (True, "vy", "x"),
    "rolling-R": (True, "wx", "x"),
    # along z (an in-plane nearest-neighbour direction of the paper's orientation)
    "rolling-T-along-z": (True, "vx", "z"),
}
_RUNS: dict = {}


def lammps_run(name, tmp_path_factory):
    if name not in _RUNS:
        rolling, comp, axis = CASES[name]
        crystal = paper(rolling)
        directory = tmp_path_factory.mktemp(name)
        job = lammps.write_lammps(
            crystal,
            directory,
            n_layers=64,
            cross_section=(2, 2),
            n_samples=512,
            sample_every=10,
            excitation=comp,
            direction=axis,
        )
        _RUNS[name] = (crystal, job, lammps.run_lammps(job))
    return _RUNS[name]


def branches(crystal, job, k):
    """granphon's frequencies (rad/s) and weights of the kicked component at wave
    numbers k (rad/m) along the job's axis.  The LAMMPS layer spacing is pre-compressed
    by (1 - eps): the same stiffnesses on the shorter lattice give omega(k (1 - eps))."""
    kv = np.zeros((len(k), 3))
    kv[:, job.axis] = k * (1 - job.precompression)
    modes = crystal.modes(kv)
    i = lammps.COMPONENTS.index(job.excitation)
    weight = np.abs(modes.eigenvectors[:, i, :]) ** 2
    return modes.omega, weight


@needs_lammps
@pytest.mark.parametrize("name", list(CASES))
def test_lammps_ridges_lie_on_granphon_branches(name, tmp_path_factory):
    crystal, job, samples = lammps_run(name, tmp_path_factory)
    assert samples.neighbor_builds == 0  # contacts never change: a linear run
    assert 0 < samples.loop_time < samples.elapsed
    assert samples.velocity.shape == (512, 64, 3)
    k, omega, mag = samples.dispersion_map(job.excitation)
    ridges = find_ridges(k, omega, mag)
    w, weight = branches(crystal, job, k)
    colmax = mag.max(axis=0)
    live = colmax > 1e-3 * colmax[1:].max()  # columns the kick reaches (not decoupled)
    live[0] = False  # k = 0: the kick's uniform drift, at omega = 0
    assert live.sum() >= 30
    dw = ridges.resolution
    for q in np.flatnonzero(live):
        found = ridges.omega[q][np.isfinite(ridges.omega[q])]
        assert len(found) >= 1
        # every ridge lies on a branch, within one frequency bin
        miss = np.min(np.abs(found[:, None] - w[q][None, :]), axis=1)
        assert np.all(miss <= dw), (q, found, w[q])
        # every branch that carries the kicked component is seen
        strong = w[q][weight[q] > 0.1 * weight[q].max()]
        seen = np.min(np.abs(strong[:, None] - found[None, :]), axis=1)
        assert np.all(seen <= dw), (q, strong, found)


def _linear_prediction_frequencies(signals, order, sample_dt):
    """Frequencies (rad/s) of a sum of ``order`` complex exponentials shared by all the
    signals (columns), by least-squares linear prediction (Prony)."""
    rows, rhs = [], []
    for y in signals.T:
        rows.append(np.stack([y[i : len(y) - order + i] for i in range(order)], 1))
        rhs.append(y[order:])
    coef = np.linalg.lstsq(np.concatenate(rows), np.concatenate(rhs), rcond=None)[0]
    z = np.roots(np.concatenate([[1.0], -coef[::-1]]))
    return np.sort(np.abs(np.angle(z))) / sample_dt


@needs_lammps
@pytest.mark.parametrize("name", ["frictional-T", "rolling-T"])
def test_lammps_frequencies_match_verlet_corrected_branches_to_1e4(name, tmp_path_factory):
    """Far below one bin: the TR/RT pair at each k is two standing waves (4 complex
    exponentials in u_y and w_z); their frequencies, fitted by linear prediction, equal
    granphon's branches mapped through velocity Verlet's dispersion
    sin(omega_num dt / 2) = omega dt / 2 to O(precompression)."""
    crystal, job, samples = lammps_run(name, tmp_path_factory)
    n_l = samples.n_layers
    X = np.fft.fft(np.stack([samples.component("vy"), samples.component("wz") * A], -1), axis=1)
    k = 2 * np.pi * np.arange(1, n_l // 2) / (n_l * samples.layer_spacing)
    w, weight = branches(crystal, job, k)
    dt = job.timestep
    w_verlet = 2 / dt * np.arcsin(w * dt / 2)
    worst = 0.0
    for q in range(1, n_l // 2):
        fit = _linear_prediction_frequencies(X[:, q, :], 4, samples.sample_dt)[::2]
        rel = np.min(np.abs(fit[:, None] - w_verlet[q - 1][None]), axis=1) / fit
        worst = max(worst, rel.max())
    assert worst < 1e-4


@needs_lammps
@pytest.mark.skipif(shutil.which("mpirun") is None, reason="no mpirun on PATH")
def test_mpirun_two_ranks_reproduce_the_in_process_run(tmp_path):
    crystal = paper(True)
    runs = {}
    for ranks in (1, 2):
        directory = tmp_path / f"np{ranks}"
        directory.mkdir()
        job = lammps.write_lammps(
            crystal, directory, n_layers=32, n_samples=128, sample_every=10, excitation="vy"
        )
        runs[ranks] = lammps.run_lammps(job, ranks=ranks, timeout=120)
        assert runs[ranks].neighbor_builds == 0
    v1, v2 = runs[1].velocity, runs[2].velocity
    # rounding of the positions (1e-16 of the box against 1e-10 m waves) differs with
    # the domain decomposition: agreement to ~1e-6, not to the last bit
    assert np.abs(v1 - v2).max() < 1e-4 * np.abs(v1).max()
    assert np.abs(v1).max() > 0
