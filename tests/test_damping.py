"""Damped contacts (issue 12): dashpots, the restitution law and the damping blocks.

Independent routes: the dashpot blocks equal the stiffness blocks of a crystal whose
springs have the dashpots' values (the same kinematics, built through the stiffness
path); the restitution law against the closed-form rebound of a damped linear oscillator
and against the Hertz contact stiffness written from the overlap.
"""

import dataclasses

import numpy as np
import pytest
from ase import Atoms
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.restitution import damping_ratio, restitution_eta_n
from granphon.walls import Wall

pytestmark = pytest.mark.filterwarnings("ignore::granphon.errors.MechanismWarning")

KN, KS = PAPER_LAW.k_n, PAPER_LAW.k_s
M = RHO * np.pi * A**3 / 6
ETA = dict(eta_n=0.03, eta_s=0.02, eta_b=2e-9, eta_t=1e-9)


def _fcc():
    return gp.fcc(A, RHO)


@pytest.mark.parametrize("name", ["eta_n", "eta_s", "eta_b", "eta_t"])
@pytest.mark.parametrize("value", [-1e-3, float("nan"), float("inf"), "soft"])
def test_bad_dashpots_are_refused(name, value):
    with pytest.raises(gp.GranphonError, match=name):
        gp.LinearContact(KN, KS, **{name: value})


@pytest.mark.parametrize("e", [0.0, -0.5, 1.2, float("nan"), "x"])
def test_restitution_outside_0_1_is_refused(e):
    with pytest.raises(gp.GranphonError, match="restitution"):
        gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=e)


def test_negative_tangential_damping_is_refused():
    with pytest.raises(gp.GranphonError, match="tangential_damping"):
        gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=0.9, tangential_damping=-1)


def test_with_rotational_keeps_the_dashpots():
    law = gp.LinearContact(KN, KS, **ETA).with_rotational(1e-3, 2e-3)
    assert (law.g_b, law.g_t) == (1e-3, 2e-3)
    assert (law.eta_n, law.eta_s, law.eta_b, law.eta_t) == tuple(ETA.values())
    assert law.damped and not PAPER_LAW.damped


def test_lossless_crystal_has_zero_damping(fcc_crystal):
    assert not fcc_crystal.damped
    assert not np.any(fcc_crystal.damping_onsite) and not np.any(fcc_crystal.damping_offsite)
    assert fcc_crystal.damping_offsite.shape == fcc_crystal.offsite.shape
    assert not np.any(fcc_crystal.damping_matrix(np.ones(3)))
    assert not np.any(fcc_crystal.contacts.eta_n)


def test_contacts_without_dashpots_default_to_zeros(fcc_crystal):
    c = fcc_crystal.contacts
    names = [f.name for f in dataclasses.fields(c)][:12]
    plain = type(c)(*(getattr(c, n) for n in names))
    for name in ("eta_n", "eta_s", "eta_b", "eta_t"):
        assert getattr(plain, name).shape == (len(c),) and not np.any(getattr(plain, name))


def test_damping_blocks_are_the_stiffness_blocks_of_the_dashpots():
    """A dashpot is a spring acting on velocities: same kinematics, so the damping
    blocks of law (k, eta) equal the stiffness blocks of a law with k := eta."""
    damped = gp.GranularCrystal(_fcc(), gp.LinearContact(KN, KS, 1e-3, 2e-3, **ETA))
    as_springs = gp.GranularCrystal(_fcc(), gp.LinearContact(*ETA.values()))
    np.testing.assert_allclose(damped.damping_onsite, as_springs.onsite, rtol=1e-14)
    np.testing.assert_allclose(damped.damping_offsite, as_springs.offsite, rtol=1e-14)
    k = np.random.default_rng(2).normal(size=(4, 3)) @ damped.reciprocal_cell
    np.testing.assert_allclose(
        damped.damping_matrix(k), as_springs.dynamical_matrix(k), rtol=1e-12, atol=1e-12 * 1e6
    )
    # the spring path is untouched by the dashpots
    np.testing.assert_array_equal(
        damped.onsite, gp.GranularCrystal(_fcc(), gp.LinearContact(KN, KS, 1e-3, 2e-3)).onsite
    )


def test_damping_matrix_is_hermitian_and_dissipative():
    crystal = gp.GranularCrystal(_fcc(), gp.LinearContact(KN, KS, **ETA))
    k = np.random.default_rng(3).normal(size=(6, 3)) @ crystal.reciprocal_cell
    C = crystal.damping_matrix(k)
    np.testing.assert_allclose(C, np.conj(np.swapaxes(C, -1, -2)), atol=1e-12 * np.abs(C).max())
    assert np.linalg.eigvalsh(C).min() > -1e-10 * np.abs(C).max()
    assert crystal.damped


def test_hooke_restitution_rebounds_with_e():
    """A linear oscillator with eta = 2 zeta sqrt(m k) leaves contact after half a
    damped period with velocity ratio exp(-pi zeta / sqrt(1 - zeta^2))."""
    for e in (0.3, 0.7, 0.95):
        zeta = damping_ratio(e)
        np.testing.assert_allclose(np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), e, rtol=1e-12)
        eta = restitution_eta_n(e, KN, M, M, model="hooke")
        np.testing.assert_allclose(eta, 2 * zeta * np.sqrt(M / 2 * KN), rtol=1e-12)
    assert damping_ratio(1.0) == 0.0


def test_hertz_restitution_dashpots_match_lammps_formula():
    """LAMMPS coeff_restitution (Hertz): eta_n = -2 sqrt(5/6) ln e / sqrt(pi^2 + ln^2 e)
    sqrt(S_n m*) with S_n = 2 E* sqrt(R* delta_0) written from the static overlap, and
    eta_s = x_gamma_t eta_n; on a wall m* = m (infinite wall mass), R* = r."""
    e = 0.9
    law = gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=e, tangential_damping=0.5)
    crystal = gp.GranularCrystal(_fcc(), law)
    estar = 69e9 / (2 * (1 - 0.3**2))
    s_n = 2 * estar * np.sqrt(A / 4 * law.overlap(A))
    beta = np.log(e) / np.sqrt(np.log(e) ** 2 + np.pi**2)
    eta_n = -2 * np.sqrt(5 / 6) * beta * np.sqrt(s_n * M / 2)
    np.testing.assert_allclose(crystal.contacts.eta_n, eta_n, rtol=1e-10)
    np.testing.assert_allclose(crystal.contacts.eta_s, 0.5 * eta_n, rtol=1e-10)
    assert not np.any(crystal.contacts.eta_b) and not np.any(crystal.contacts.eta_t)
    # one bead on a flat: R* = r, m* = m
    atoms = Atoms("X", positions=[[0, 0, 0]], cell=np.diag([3 * A] * 3))
    atoms.pbc = (True, True, False)
    bead = gp.GranularCrystal(
        gp.make_packing(atoms, diameter=A, density=RHO),
        law,
        walls=[Wall((0, 0, -A / 2), (0, 0, 1))],
    )
    delta = (3 * 2e-3 / (4 * estar * np.sqrt(A / 2))) ** (2 / 3)
    s_wall = 2 * estar * np.sqrt(A / 2 * delta)
    np.testing.assert_allclose(
        bead.wall_contacts.eta_n, -2 * np.sqrt(5 / 6) * beta * np.sqrt(s_wall * M), rtol=1e-10
    )
    lossless = gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=1.0)
    assert not gp.GranularCrystal(_fcc(), lossless).damped


# --- time domain: the simulator and the LAMMPS writer ---------------------------------
def _damped_paper_crystal():
    base = gp.paper.paper_contact(rel=0.1)
    law = gp.LinearContact(
        base.k_n, base.k_s, base.g_b, base.g_t, eta_n=0.1, eta_s=0.05, eta_b=1e-8, eta_t=1e-8
    )
    return gp.GranularCrystal(gp.paper_crystal().atoms, law)


@pytest.mark.parametrize("branch", [2, 5])  # L (Q ~ 9) and R (Q ~ 4) at k = 3 (2 pi / L)
def test_simulated_bloch_mode_decays_at_minus_im_omega(branch):
    """One damped Bloch mode of the layered supercell, started from its complex
    eigenvector (q = Re Q e^{ik.x}, v = Re -i omega Q e^{ik.x}), integrated by the
    damped leapfrog: the envelope of its layer-averaged Fourier component decays at
    -Im omega of complex_omega (2 % asked; the centred scheme gives ~1e-3)."""
    from granphon.simulate import InitialState, layered_supercell, wave_propagation

    crystal = _damped_paper_crystal()
    sc = layered_supercell(crystal, 20, (1, 1), (1, 0, 0))
    k = np.array([2 * np.pi * 3 / sc.length, 0, 0])
    modes = crystal.complex_omega(k, direction=(1, 0, 0))
    Q = modes.eigenvectors[:, branch] / np.sqrt(crystal.mass_vector)
    wave = Q[None, :] * np.exp(1j * sc.positions @ k)[:, None] * 1e-9
    start = InitialState((wave).real, (-1j * modes.omega[branch] * wave).real)
    run = wave_propagation(crystal, start, 20, (1, 1), n_samples=256, sample_dt=2e-7)
    layers = np.concatenate([run.displacement, run.rotation], -1)
    x = np.arange(20) * sc.layer_spacing
    amp = np.linalg.norm(np.einsum("tlc,l->tc", layers, np.exp(-1j * k[0] * x)), axis=1)
    keep = amp > 1e-6 * amp[0]
    decay = -np.polyfit(run.time[keep], np.log(amp[keep]), 1)[0]
    np.testing.assert_allclose(decay, modes.decay_rate[branch], rtol=0.02)
    energy = run.energy.total
    assert np.all(np.diff(energy) < 0)  # energy decays as exp(-2 decay t)
    np.testing.assert_allclose(
        np.log(energy[-1] / energy[0]), -2 * modes.decay_rate[branch] * run.time[-1], rtol=0.02
    )


def _lammps_response(coef, r_i, r_j, n_ij, v_i, v_j):
    """LAMMPS's damping forces (damping velocity, linear_history x_gamma_t, sds gamma)
    act on the relative velocities as its springs act on the displacements of one unit
    time step (tests/test_lammps.py), with the damping coefficients as stiffnesses."""
    from test_lammps import lammps_contact_response

    as_springs = dataclasses.replace(
        coef,
        k_n=coef.eta_n,
        k_t=coef.x_gamma_t * coef.eta_n,
        k_roll=coef.gamma_roll,
        k_twist=coef.gamma_twist,
    )
    return lammps_contact_response(as_springs, r_i, r_j, n_ij, v_i, v_j)


def test_lammps_damping_coefficients_reproduce_the_damping_blocks():
    from granphon import lammps

    crystal = _damped_paper_crystal()
    (coef,) = lammps.granular_coefficients(crystal)
    law = crystal.contact
    assert coef.eta_n == law.eta_n and coef.x_gamma_t == pytest.approx(law.eta_s / law.eta_n)
    assert coef.gamma_roll == pytest.approx(16 * law.eta_b / A**2, rel=1e-14)
    con = crystal.contacts
    C_ij = crystal.damping_offsite
    rng = np.random.default_rng(5)
    for e in range(len(con)):
        v_i, v_j = rng.normal(size=6), rng.normal(size=6)
        got = _lammps_response(coef, con.r_i[e], con.r_j[e], con.normal[e], v_i, v_j)
        # the on-site block of one contact: the crystal's on-site block is the sum
        want_ii = gp.contacts.contact_blocks(
            con.normal[e : e + 1],
            con.r_i[e : e + 1],
            con.r_j[e : e + 1],
            *(getattr(con, n)[e : e + 1] for n in ("eta_n", "eta_s", "eta_b", "eta_t")),
        )[0][0]
        want = -(want_ii @ v_i + C_ij[e] @ v_j)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_lammps_script_writes_the_damping_keyword(tmp_path):
    from granphon import lammps

    crystal = _damped_paper_crystal()
    lammps.write_lammps(crystal, tmp_path, n_layers=8, n_samples=16)
    script = (tmp_path / "in.granphon").read_text()
    (line,) = [ln for ln in script.splitlines() if ln.startswith("pair_coeff")]
    words = line.split()
    assert words[3:6] == ["hooke", repr(crystal.contact.k_n), repr(0.1)]
    i = words.index("linear_history")
    assert float(words[i + 2]) == pytest.approx(0.5)
    assert float(words[words.index("rolling") + 3]) == pytest.approx(16 * 1e-8 / A**2)
    assert float(words[words.index("twisting") + 3]) == pytest.approx(1e-8)
    assert words[-2:] == ["damping", "velocity"]
    # the restitution law: LAMMPS's coeff_restitution dashpot at the static overlap
    hertz = gp.HertzMindlin(69e9, 0.3, 2e-3, restitution=0.9)
    (coef,) = lammps.granular_coefficients(gp.GranularCrystal(_fcc(), hertz))
    assert coef.eta_n == pytest.approx(float(hertz.dashpots(A / 2, A / 2, M, M)[0]))
    assert coef.x_gamma_t == pytest.approx(1.0)


def test_lammps_export_refuses_sliding_damping_without_normal_damping():
    from granphon import lammps

    crystal = gp.GranularCrystal(_fcc(), gp.LinearContact(KN, KS, eta_s=0.1))
    with pytest.raises(gp.GranphonError, match="x_gamma_t"):
        lammps.granular_coefficients(crystal)


def test_losses_page_code_runs():
    """docs/losses.md: its python blocks run (their asserts are the checks)."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "losses.md").read_text()
    code = re.findall(r"^```python\n(.*?)^```", text, re.S | re.M)
    assert code, "docs/losses.md lost its example"
    for body in code:
        exec(compile(body, "docs/losses.md", "exec"), {"print": lambda *a: None})


def _prony_roots(y: np.ndarray, sample_dt: float) -> np.ndarray:
    """``-i omega`` (1/s) of a signal that is a sum of two complex exponentials, by
    least-squares linear prediction of order 2 (Prony)."""
    rows = np.stack([y[:-2], y[1:-1]], 1)
    coef = np.linalg.lstsq(rows, y[2:], rcond=None)[0]
    return np.log(np.roots([1.0, -coef[1], -coef[0]]).astype(complex)) / sample_dt


def test_lammps_run_decays_at_minus_im_omega(tmp_path):
    """A damped LAMMPS run (the L kick of one layer, frictional FCC along x with eta_n =
    eta_s = 0.02 N s/m): at each layer wave number the L standing wave of v_x decays at
    -Im omega of complex_omega (2 % asked; LAMMPS's half-step velocities give ~0.3 %)."""
    from granphon import lammps

    if not lammps.lammps_available():
        pytest.skip('LAMMPS extra not installed (pip install "granphon[lammps]")')
    base = gp.paper.paper_contact()
    law = gp.LinearContact(base.k_n, base.k_s, eta_n=0.02, eta_s=0.02)
    crystal = gp.GranularCrystal(gp.paper_crystal().atoms, law)
    job = lammps.write_lammps(
        crystal,
        tmp_path,
        n_layers=32,
        cross_section=(1, 1),
        n_samples=128,
        sample_every=10,
        excitation="vx",
        direction="x",
    )
    samples = lammps.run_lammps(job)
    X = np.fft.fft(samples.component("vx"), axis=1)
    q = np.arange(1, 16)
    k = 2 * np.pi * q / (32 * samples.layer_spacing) * (1 - job.precompression)
    modes = crystal.complex_omega(np.stack([k, 0 * k, 0 * k], 1), direction=(1, 0, 0))
    expected = modes.decay_rate[modes.labels == "L"]
    got = np.array([-_prony_roots(X[:, i], samples.sample_dt).real.mean() for i in q])
    np.testing.assert_allclose(got, expected, rtol=0.02)


def test_with_dashpots_and_custom_laws_are_checked():
    from granphon.damping import WithDashpots

    with pytest.raises(gp.GranphonError, match="eta_s"):
        WithDashpots(gp.paper_glass(), eta_s=-1.0)
    with pytest.raises(gp.GranphonError, match="contact law"):
        WithDashpots("glass", eta_n=1.0)
    law = WithDashpots(gp.paper_glass(), eta_n=0.01)
    crystal = gp.GranularCrystal(_fcc(), law)
    np.testing.assert_array_equal(crystal.onsite, gp.paper_crystal().onsite)
    np.testing.assert_array_equal(crystal.contacts.eta_n, 0.01)

    class Leaky(gp.LinearContact):
        def dashpots(self, r_i, r_j, m_i, m_j):
            return (np.full(np.shape(r_i), -1.0), 0.0, 0.0, 0.0)

    with pytest.raises(gp.GranphonError, match="eta_n = -1.0"):
        gp.GranularCrystal(_fcc(), Leaky(KN, KS))


def test_damped_bands_need_a_damped_crystal(fcc_crystal):
    from granphon.plotting.losses import plot_damped_bands

    bs = fcc_crystal.band_structure("GX", 10)
    with pytest.raises(gp.GranphonError, match="no dashpots"):
        plot_damped_bands(fcc_crystal, bs)
