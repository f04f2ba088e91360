"""LAMMPS interface: the contact-law mapping, the optional dependency, and LAMMPS's spectra
on granphon's branches (writing a run without LAMMPS: tests/test_lammps_job.py).

The mapping tests need no LAMMPS: they re-implement the small-motion kinematics of
LAMMPS's ``pair_style granular`` sub-models (hooke, linear_history, sds rolling, sds
twisting; from LAMMPS's granular_model.cpp and sub-model sources) and compare its forces and
torques with granphon's contact blocks.  The run tests are skipped when the
``granphon[lammps]`` extra is not installed.
"""

from __future__ import annotations

import shutil
import sys

import numpy as np
import pytest
from ase import Atoms
from conftest import A

import granphon
from granphon import GranphonError, LinearContact, lammps
from granphon.crystal import GranularCrystal, contact_blocks
from granphon.io.lammps.runtime import import_lammps
from granphon.simulate import find_ridges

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


def test_missing_lammps_extra_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "lammps", None)  # import lammps -> ImportError
    with pytest.raises(GranphonError, match=r'pip install "granphon\[lammps\]"'):
        import_lammps()
    assert not lammps.lammps_available()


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
