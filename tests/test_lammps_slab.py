"""LAMMPS runs of slabs (2D-periodic packings) with and without a rigid wall.

Independent routes: the small-motion kinematics of LAMMPS's ``fix wall/gran granular``
(flat wall: ``radj = 0``, ``R_eff = r_i``; granular_model.cpp) re-implemented against
granphon's wall blocks; Newton's third law for the static forces; and a LAMMPS run whose
per-layer velocities equal granphon's own simulation of the same slab, kick and step.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon import GranphonError, LinearContact, lammps
from granphon.io.lammps.box import _box_wall, static_forces
from granphon.io.lammps.coefficients import wall_coefficients
from granphon.simulate import InitialState, wave_propagation
from granphon.walls import wall_blocks

HAVE_LAMMPS = lammps.lammps_available()
needs_lammps = pytest.mark.skipif(not HAVE_LAMMPS, reason="LAMMPS extra not installed")
BOTTOM = gp.Wall((0.0, 0.0, -A / 2), (0.0, 0.0, 1.0))
ROLLING = LinearContact(PAPER_LAW.k_n, PAPER_LAW.k_s, PAPER_LAW.k_n * A**2 / 10, 0.05)


def _slab(walled: bool, law=PAPER_LAW) -> gp.GranularCrystal:
    atoms = gp.build.slab(gp.fcc(A, RHO), (0, 0, 1), 10)
    return gp.GranularCrystal(atoms, law, walls=[BOTTOM] if walled else None)


def _write(crystal, directory, **kw):
    kw = dict(n_layers=32, cross_section=(1, 1), n_samples=256, sample_every=10) | kw
    return lammps.write_lammps(crystal, directory, direction="y", excitation="L", **kw)


def lammps_wall_response(coef, r_i, n_to_wall, q_i):
    """Force and torque on a bead after its small motion q_i = (u, theta) against a
    flat LAMMPS wall (granular_model.cpp, contact_type WALL: radj = 0, Reff = radi; the
    wall at rest; one step dt = 1 from rest so velocities equal displacements)."""
    n = -np.asarray(n_to_wall, float)  # LAMMPS's nx points from the wall to the bead
    v, w = q_i[:3], q_i[3:]
    vt = v - (v @ n) * n
    vtr = vt - np.cross(r_i * w, n)
    fs = -coef.k_t * vtr
    torque = -np.cross(n, fs) * r_i
    fr = -coef.k_roll * r_i * np.cross(w, n)
    torque = torque + r_i * np.cross(n, fr) - coef.k_twist * (w @ n) * n
    return np.concatenate([-coef.k_n * (v @ n) * n + fs, torque])


def test_lammps_wall_kinematics_reproduce_granphon_wall_blocks():
    crystal = _slab(True, ROLLING)
    wc = crystal.wall_contacts
    ((w, coef),) = wall_coefficients(crystal)
    assert w == 0 and coef.effective_radius == pytest.approx(A / 2)
    assert coef.k_roll == pytest.approx(wc.g_b[0] / (A / 2) ** 2)
    H = wall_blocks(wc)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.normal(size=6) * 1e-9
        want = -H[0] @ q
        got = lammps_wall_response(coef, wc.r_i[0], wc.normal[0], q)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_slab_input_has_free_boundary_wall_fix_and_balancing_forces(tmp_path):
    crystal = _slab(True, ROLLING)
    job = _write(crystal, tmp_path)
    script = job.input_file.read_text()
    assert "boundary p p f" in script
    (line,) = [s for s in script.splitlines() if "wall/gran" in s]
    ((_, coef),) = wall_coefficients(crystal)
    assert line.startswith("fix wall0type1 walltype1 wall/gran granular hooke ")
    assert coef.model_args() in line and "rolling sds" in line and "twisting sds" in line
    # the wall plane lies one radius (pre-compressed) below the bottom beads
    z = np.loadtxt(tmp_path / "data.granphon", skiprows=10)[:, 6]
    plane = float(line.split("zplane")[1].split()[0])
    assert z.min() - plane == pytest.approx(A / 2 * (1 - job.precompression), rel=1e-9)
    assert "fix balance all addforce v_balancex v_balancey v_balancez" in script
    assert lammps.read_job(tmp_path) == job  # walls and forces survive the metadata


def test_bulk_input_has_no_wall_and_no_balancing_forces(tmp_path):
    job = lammps.write_lammps(gp.paper_crystal(), tmp_path, n_layers=8, n_samples=16)
    script = job.input_file.read_text()
    assert "boundary p p p" in script
    assert "wall/gran" not in script and "addforce" not in script


def test_static_forces_obey_newtons_third_law():
    eps = 1e-5
    free = static_forces(_slab(False), eps)
    assert np.allclose(free.sum(0), 0, atol=1e-9 * np.abs(free).max())  # overlap round-off
    assert np.count_nonzero(np.abs(free).sum(1)) == 2  # the two surface layers only
    assert free[0, 2] < 0 < free[-1, 2]  # pushed outwards
    walled = static_forces(_slab(True), eps)
    wc = _slab(True).wall_contacts
    push = wc.k_n[0] * wc.r_i[0] * eps  # the wall's force on the bottom beads
    assert walled.sum(0) == pytest.approx([0, 0, push], rel=1e-6)
    assert np.all(static_forces(gp.paper_crystal(), eps) == 0)


def test_walls_lammps_cannot_represent_are_refused():
    with pytest.raises(GranphonError, match="xplane, yplane and zplane"):
        _box_wall(gp.Wall((0, 0, 0), (1, 0, 1)), 0, 1.0, np.zeros(3), np.array([1, 1, 0], bool))
    with pytest.raises(GranphonError, match="free"):
        _box_wall(gp.Wall((0, 0, 0), (1, 0, 0)), 0, 1.0, np.zeros(3), np.array([1, 1, 0], bool))


def test_slab_with_repeats_along_its_normal_is_refused(tmp_path):
    with pytest.raises(GranphonError, match="cross_section"):
        _write(_slab(False), tmp_path, cross_section=(2, 2))


@needs_lammps
@pytest.mark.parametrize("walled", [False, True])
def test_lammps_slab_layer_signal_equals_granphon_simulation(walled, tmp_path):
    crystal = _slab(walled)
    job = _write(crystal, tmp_path)
    samples = lammps.run_lammps(job)
    assert samples.neighbor_builds == 0
    kick = np.zeros((job.n_layers, 6))
    kick[0, 1] = job.amplitude  # LAMMPS kicks layer 0 along y (L)
    res = wave_propagation(
        crystal,
        InitialState(velocity=kick),
        job.n_layers,
        (1, 1),
        job.n_samples,
        job.sample_dt,
        direction=(0, 1, 0),
        dt=job.timestep,
    )
    assert np.allclose(samples.time, res.time, rtol=1e-12)
    diff = np.abs(samples.velocity - res.velocity).max(axis=(0, 1)) / job.amplitude
    # measured: 1.6e-4 (vy), 5e-4 (vz), 1e-9 (vx); without the balancing forces 0.4 and 33
    assert np.all(diff < 2e-3), diff
    assert np.abs(res.velocity[..., 2]).max() > 0.05 * job.amplitude  # the sagittal motion
