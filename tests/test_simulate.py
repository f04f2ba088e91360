"""Time-domain wave propagation: supercells, forces, integrator, FFT maps, ridges.

Every expected value comes from an independent route: the supercell's own contact
detection and dynamical matrix, the crystal's eigenmodes, a synthetic plane wave,
exact invariants of the leapfrog scheme.
"""

import numpy as np
import pytest
from conftest import RHO, A

import granphon as gp
from granphon.simulate import (
    InitialState,
    dispersion_map,
    find_ridges,
    initial_state,
    layered_supercell,
    supercell_omega_max,
    wave_propagation,
)
from granphon.simulate.integrate import HertzKernel, LinearKernel

X = np.array([1.0, 0.0, 0.0])

# small but honest runs: 2x2 cross section, 64 layers, 512 samples of 1 us
SMALL = dict(n_layers=64, cross_section=(2, 2), n_samples=512)


def _supercell_stiffness_from_own_contacts(sc, contact):
    """-force/q on the supercell from an independent GranularCrystal of the supercell:
    K = M^1/2 D(Gamma) M^1/2 (supercell folding)."""
    big = gp.GranularCrystal(sc.to_atoms(), contact)
    D = big.dynamical_matrix(np.zeros(3)).real
    s = np.sqrt(big.mass_vector)
    return s[:, None] * D * s[None, :], big


# --- supercells --------------------------------------------------------------------------
def test_paper_box_is_200_square_layers_of_16_beads():
    sc = layered_supercell(gp.paper_crystal())
    assert sc.n_beads == 3200
    assert np.all(sc.beads_per_layer == 16)
    assert sc.layer_spacing == pytest.approx(A / np.sqrt(2), rel=1e-12)
    # rectangular box 4a x 4a x 200 a/sqrt2, as the paper's
    assert np.allclose(sc.cell @ sc.cell.T, np.diag(np.diag(sc.cell @ sc.cell.T)))
    lengths = sorted(np.linalg.norm(sc.cell, axis=1))
    assert np.allclose(lengths, [4 * A, 4 * A, 200 * A / np.sqrt(2)], rtol=1e-12)
    assert abs(np.linalg.det(sc.cell)) == pytest.approx(3200 * gp.paper_crystal().volume)
    # layer index is the position along x in units of the spacing (mod the box)
    x = sc.positions @ X
    phase = np.mod(x / sc.layer_spacing - sc.layer, sc.n_layers)
    assert np.allclose(np.minimum(phase, sc.n_layers - phase), 0, atol=1e-9)


def test_supercell_contacts_agree_with_independent_detection(paper_contact):
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), paper_contact)
    sc = layered_supercell(crystal, 8, (2, 3))
    big = gp.GranularCrystal(sc.to_atoms(), paper_contact)
    # every bead keeps 12 contacts, and the neighbour table reaches the same beads
    assert np.all(big.contacts.coordination(sc.n_beads) == 12)
    mine = np.sort(sc.neighbours[0][:, 1:], axis=1)
    order = np.argsort(big.contacts.i, kind="stable")
    theirs = np.sort(big.contacts.j[order].reshape(sc.n_beads, 12), axis=1)
    assert np.array_equal(mine, theirs)


@pytest.mark.parametrize(
    "fixture, n_layers, direction",
    [
        ("fcc_crystal", 8, (1, 0, 0)),
        ("fcc_rolling", 8, (1, 0, 0)),
        ("hcp_crystal", 8, (0, 0, 1)),
        ("hcp_crystal", 4, (1, 0, 0)),
    ],
)
def test_kernel_force_equals_supercell_dynamical_matrix_at_gamma(
    fixture, n_layers, direction, request, rng
):
    crystal = request.getfixturevalue(fixture)
    sc = layered_supercell(crystal, n_layers, (2, 2), direction)
    K, big = _supercell_stiffness_from_own_contacts(sc, crystal.contact)
    q = rng.normal(size=(sc.n_beads, 6)) * np.array([1e-9] * 3 + [1e-6] * 3)
    acc = LinearKernel(sc)(q, np.empty_like(q))
    expected = -(K @ q.ravel()) / sc.mass_vector.ravel()
    assert np.max(np.abs(acc.ravel() - expected)) < 1e-11 * np.max(np.abs(expected))


@pytest.mark.parametrize("fixture", ["fcc_crystal", "hcp_crystal"])
def test_supercell_modes_are_crystal_modes_at_folded_wave_vectors(fixture, request):
    crystal = request.getfixturevalue(fixture)
    direction = (1, 0, 0) if fixture == "fcc_crystal" else (0, 0, 1)
    sc = layered_supercell(crystal, 8, (2, 2), direction)
    K, big = _supercell_stiffness_from_own_contacts(sc, crystal.contact)
    s = 1 / np.sqrt(sc.mass_vector.ravel())
    w2 = np.linalg.eigvalsh(s[:, None] * K * s[None, :])
    folded = np.sort(crystal.omega(sc.kpoints).ravel())
    assert np.allclose(np.sqrt(np.clip(w2, 0, None)), folded, atol=1e-6 * folded.max())
    assert supercell_omega_max(sc) == pytest.approx(np.sqrt(w2.max()), rel=1e-10)


def test_hcp_basal_layers_are_two_per_cell(hcp_crystal):
    sc = layered_supercell(hcp_crystal, 8, (2, 2), (0, 0, 1))
    c = hcp_crystal.cell[2, 2]
    assert sc.layer_spacing == pytest.approx(c / 2)
    assert np.all(sc.beads_per_layer == 4)
    assert set(sc.basis[sc.layer % 2 == 0]) == {int(sc.basis[sc.layer == 0][0])}


# --- bad input ------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(n_layers=63), "multiple of 2"),
        (dict(n_layers=2), "n_layers"),
        (dict(cross_section=(0, 2)), "cross_section"),
        (dict(cross_section=(2.5, 2)), "cross_section"),
        (dict(cross_section=(2,)), "cross_section"),
        (dict(n_samples=8), "too few"),
        (dict(excitation="S"), "unknown excitation"),
        (dict(excitation=3), "unknown excitation"),
        (dict(sample_dt=-1e-6), "sample_dt"),
        (dict(direction=(1, 0.3, 0)), "lattice plane"),
        (dict(direction=(0, 0, 0)), "non-zero"),
        (dict(dt=3e-7), "divide"),
        (dict(nonlinear=True), "HertzMindlin"),
        (dict(nonlinear=gp.HertzMindlin(69e9, 0.3, 1e-2)), "does not match"),
    ],
)
def test_bad_input_raises_granphon_error(fcc_crystal, kwargs, match):
    args = dict(SMALL, excitation="L")
    args.update(kwargs)
    exc = args.pop("excitation")
    with pytest.raises(gp.GranphonError, match=match):
        wave_propagation(fcc_crystal, exc, **args)


def test_initial_state_of_wrong_shape_raises(fcc_crystal):
    with pytest.raises(gp.GranphonError, match="shape"):
        wave_propagation(fcc_crystal, InitialState(velocity=np.ones((5, 6))), **SMALL)


def test_fcc_close_packed_stacking_needs_a_multiple_of_three_layers(paper_contact):
    crystal = gp.GranularCrystal(gp.fcc(A, RHO, orientation="cubic"), paper_contact)
    with pytest.raises(gp.GranphonError, match="multiple of 3"):
        layered_supercell(crystal, 32, (2, 2), (1, 1, 1))
    sc = layered_supercell(crystal, 33, (2, 2), (1, 1, 1))
    assert sc.layer_spacing == pytest.approx(A * np.sqrt(2 / 3))  # close-packed planes


def test_hcp_layers_along_an_unequal_spacing_direction_are_rejected(hcp_crystal):
    # along y the two hcp beads sit on planes 1/3 and 2/3 apart: no equal layers
    with pytest.raises(gp.GranphonError, match="equally spaced|lattice plane"):
        layered_supercell(hcp_crystal, 8, (2, 2), (0, 1, 0))


def test_dispersion_map_rejects_bad_samples():
    with pytest.raises(gp.GranphonError, match="too few"):
        dispersion_map(np.zeros((8, 32)), A, 1e-6)
    with pytest.raises(gp.GranphonError, match="shape"):
        dispersion_map(np.zeros(64), A, 1e-6)
    with pytest.raises(gp.GranphonError, match="NaN"):
        dispersion_map(np.full((32, 8), np.nan), A, 1e-6)
    with pytest.raises(gp.GranphonError, match="layer_spacing"):
        dispersion_map(np.zeros((32, 8)), 0.0, 1e-6)


# --- time step guard --------------------------------------------------------------------------
def test_time_step_guard_rejects_unstable_step_and_accepts_stable_one(fcc_crystal):
    sc = layered_supercell(fcc_crystal, 16, (2, 2))
    w_max = supercell_omega_max(sc)
    unstable = 2.001 / w_max
    with pytest.raises(gp.GranphonError, match="unstable"):
        wave_propagation(fcc_crystal, "L", 16, (2, 2), 16, unstable, dt=unstable)
    stable = 1.99 / w_max
    res = wave_propagation(fcc_crystal, "L", 16, (2, 2), 64, stable, dt=stable)
    assert res.substeps == 1
    # bounded: the conserved quadratic form stays put right at the edge of stability
    assert res.energy.drift("shadow") < 1e-8


def test_automatic_step_keeps_verlet_shift_below_half_a_bin(fcc_crystal):
    res = wave_propagation(fcc_crystal, "L", 16, (2, 2), 256)
    bin_ = 2 * np.pi / (256 * res.sample_dt)
    w = res.omega_max
    shift = 2 / res.dt * np.arcsin(w * res.dt / 2) - w
    assert 0 < shift <= 0.5 * bin_
    assert res.dt * res.substeps == pytest.approx(res.sample_dt)


# --- energy -----------------------------------------------------------------------------------
@pytest.mark.parametrize("fixture", ["fcc_crystal", "fcc_rolling"])
def test_leapfrog_invariant_is_conserved_to_round_off(fixture, request):
    crystal = request.getfixturevalue(fixture)
    res = wave_propagation(crystal, "T", 32, (2, 2), 256)
    e = res.energy
    assert e.drift("shadow") < 1e-10
    # the synchronous energy oscillates, bounded by the Verlet error (omega_max dt)^2 / 4
    assert e.drift("total") < (res.omega_max * res.dt) ** 2 / 4
    # the initial energy is the kinetic energy of the kicked layer
    kicked = res.supercell.beads_per_layer[1]
    assert e.total[0] == pytest.approx(0.5 * kicked * crystal.mass[0] * 1e-5**2, rel=1e-12)


def test_total_energy_conserved_to_1e_6_with_a_small_step(fcc_crystal):
    # synchronous kinetic + potential energy, no shadow correction: |dE|/E <= (w dt)^2/4
    w_max = supercell_omega_max(layered_supercell(fcc_crystal, 16, (2, 2)))
    dt = 1e-6 / 600
    assert (w_max * dt) ** 2 / 4 < 1e-6
    res = wave_propagation(fcc_crystal, "R", 16, (2, 2), 16, 1e-6, dt=dt)
    assert res.energy.drift("total") < 1e-6


# --- FFT map ------------------------------------------------------------------------------------
def test_dispersion_map_puts_a_plane_wave_on_its_bin_for_both_directions():
    n_t, n_l, d, dt = 256, 32, A, 1e-6
    t = np.arange(n_t)[:, None] * dt
    x = np.arange(n_l)[None, :] * d
    k0, w0 = 2 * np.pi * 5 / (n_l * d), 2 * np.pi * 40 / (n_t * dt)
    for sign in (1, -1):
        s = np.cos(sign * k0 * x - w0 * t)
        k, omega, mag = dispersion_map(s, d, dt, window=None)
        assert k.shape == (17,) and omega.shape == (129,) and mag.shape == (129, 17)
        assert np.all(k >= 0) and np.all(omega >= 0)
        p, q = np.unravel_index(np.argmax(mag), mag.shape)
        assert (omega[p], k[q]) == pytest.approx((w0, k0))
        # all the power is in that one bin: Parseval, n_t n_l / 2 for a unit cosine
        assert mag[p, q] == pytest.approx(n_t * n_l / 2)
        assert np.sum(mag > 1e-6 * mag.max()) == 1


def test_ridges_find_two_separated_tones_with_sub_bin_accuracy():
    n_t, n_l, d, dt = 512, 16, A, 1e-6
    t = np.arange(n_t)[:, None] * dt
    x = np.arange(n_l)[None, :] * d
    k0 = 2 * np.pi * 3 / (n_l * d)
    w1, w2 = 2 * np.pi * 20.3 / (n_t * dt), 2 * np.pi * 71.6 / (n_t * dt)
    s = np.cos(k0 * x - w1 * t) + 0.3 * np.cos(k0 * x - w2 * t)
    r = find_ridges(*dispersion_map(s, d, dt))
    peaks = r.omega[3][np.isfinite(r.omega[3])]
    assert len(peaks) == 2
    assert np.allclose(peaks, [w1, w2], atol=0.1 * r.resolution)
    assert r.peak[3] == pytest.approx(w1, abs=0.1 * r.resolution)


# --- ridges on the discrete branches ---------------------------------------------------------
_DOF = {"L": 0, "T": 1, "T2": 2, "R": 3, "RT": 5}  # Cartesian DOF of each kick along x


def _excited_branches(crystal, k, excitation):
    """Branches (rad/s) that the layer kick feeds: the excited DOF's weight in the
    crystal's mass-weighted eigenvectors, at least 1% of the strongest."""
    m = crystal.modes(k[:, None] * X, direction=X)
    weight = np.abs(m.eigenvectors[:, _DOF[excitation], :]) ** 2
    return m.omega, weight >= 0.01 * weight.max(axis=1, keepdims=True)


@pytest.mark.parametrize("fixture", ["fcc_crystal", "fcc_rolling"])
@pytest.mark.parametrize("excitation", ["L", "T", "T2", "R", "RT"])
def test_ridges_lie_on_discrete_branches_within_one_bin(fixture, excitation, request):
    crystal = request.getfixturevalue(fixture)
    res = wave_propagation(crystal, excitation, **SMALL)
    rd = res.ridges(threshold=0.05)
    omega, excited = _excited_branches(crystal, rd.k, excitation)
    bin_ = rd.resolution
    checked = 0
    for q in range(1, len(rd.k)):
        peaks = rd.omega[q][np.isfinite(rd.omega[q])]
        bins = rd.bin_omega[q][np.isfinite(rd.bin_omega[q])]
        want = np.unique(np.round(omega[q][excited[q]], 3))
        if len(want) > 1 and np.min(np.diff(want)) < 8 * bin_:
            continue  # branches too close to separate at this resolution
        checked += 1
        # every ridge is a branch, every fed branch has its ridge; the refined peak and
        # the raw FFT bin both within one bin
        for p in (peaks, bins):
            assert np.min(np.abs(p[:, None] - omega[q][None]), axis=1).max() < bin_
            assert np.min(np.abs(want[:, None] - p[None]), axis=1).max() < bin_
    assert checked >= 0.9 * (len(rd.k) - 1)


@pytest.mark.parametrize("excitation", ["L", "T", "R"])
def test_ridges_sit_on_verlet_shifted_branches_to_a_twentieth_of_a_bin(excitation, fcc_rolling):
    # what is left of the ridge-branch distance is the integrator's own, known dispersion:
    # a mode at w runs at (2/dt) arcsin(w dt/2) under leapfrog
    res = wave_propagation(fcc_rolling, excitation, **SMALL)
    raw = res.ridges(threshold=0.05)
    fixed = res.ridges(threshold=0.05, correct_verlet=True)
    _, omega = res.branches(raw.k)
    shifted = 2 / res.dt * np.arcsin(omega * res.dt / 2)
    for q in range(1, len(raw.k)):
        p = raw.omega[q][np.isfinite(raw.omega[q])]
        assert np.min(np.abs(p[:, None] - shifted[q][None]), axis=1).max() < 0.05 * raw.resolution
        p = fixed.omega[q][np.isfinite(fixed.omega[q])]
        assert np.min(np.abs(p[:, None] - omega[q][None]), axis=1).max() < 0.05 * raw.resolution


def test_T_kick_feeds_two_branches_and_L_kick_one(fcc_crystal):
    rT = wave_propagation(fcc_crystal, "T", **SMALL).ridges(threshold=0.05)
    rL = wave_propagation(fcc_crystal, "L", **SMALL).ridges(threshold=0.05)
    inner = slice(4, 30)
    assert np.all(rT.count[inner] == 2)  # TR and RT
    assert np.all(rL.count[inner] == 1)


def test_hcp_basal_ridges_lie_on_hcp_branches_in_the_extended_zone(hcp_crystal):
    res = wave_propagation(hcp_crystal, "L", 32, (2, 2), 512, direction=(0, 0, 1))
    rd = res.ridges(threshold=0.05)
    k, omega = res.branches(rd.k)
    assert k[-1] == pytest.approx(2 * np.pi / hcp_crystal.cell[2, 2])  # beyond pi/c
    for q in range(1, len(k)):
        peaks = rd.omega[q][np.isfinite(rd.omega[q])]
        assert len(peaks) >= 1
        assert np.min(np.abs(peaks[:, None] - omega[q][None]), axis=1).max() < rd.resolution


@pytest.mark.parametrize(
    "name, direction, n_layers",
    [
        ("bcc", (1, 0, 0), 32),
        ("sc", (1, 1, 0), 32),
        ("fcc_cubic", (1, 1, 1), 30),  # ABC stacking of close-packed planes: period 3
    ],
)
def test_ridges_of_other_lattices_and_directions_lie_on_their_branches(
    name, direction, n_layers, paper_contact
):
    atoms = gp.fcc(A, RHO, orientation="cubic") if name == "fcc_cubic" else gp.lattice(name)
    crystal = gp.GranularCrystal(atoms, paper_contact)
    res = wave_propagation(crystal, "T", n_layers, (2, 2), 256, direction=direction)
    rd = res.ridges(threshold=0.05)
    k, omega = res.branches(rd.k)
    for q in range(1, len(k)):
        peaks = rd.omega[q][np.isfinite(rd.omega[q])]
        assert len(peaks) >= 1
        assert np.min(np.abs(peaks[:, None] - omega[q][None]), axis=1).max() < rd.resolution


def test_progress_bar_run_gives_the_same_result(fcc_crystal, capsys):
    quiet = wave_propagation(fcc_crystal, "L", 16, (2, 2), 32, progress=False)
    loud = wave_propagation(fcc_crystal, "L", 16, (2, 2), 32, progress=True)
    assert np.array_equal(quiet.velocity, loud.velocity)
    assert "wave propagation" in capsys.readouterr().err


def test_user_initial_state_per_layer_equals_builtin_kick(fcc_crystal):
    res = wave_propagation(fcc_crystal, "T", 32, (2, 2), 64)
    v = np.zeros((32, 6))
    v[1, 1] = 1e-5
    mine = wave_propagation(fcc_crystal, InitialState(velocity=v), 32, (2, 2), 64)
    assert np.array_equal(mine.velocity, res.velocity)
    assert np.array_equal(mine.rotation, res.rotation)


def test_R_kick_spins_and_twists_the_second_layer_only(fcc_crystal):
    sc = layered_supercell(fcc_crystal, 16, (2, 2))
    q0, v0 = initial_state("R", sc, 1e-5)
    kicked = sc.layer == 1
    assert np.allclose(v0[kicked, 3], 1e-5 / (A / 2))
    assert np.all(q0[kicked, 3] > 0) and np.all(q0[kicked, 4:] == 0)
    assert np.all(v0[~kicked] == 0) and np.all(q0[~kicked] == 0)


# --- nonlinear (Hertz) ----------------------------------------------------------------------
def test_hertz_correction_is_second_order_and_derives_from_its_energy(rng):
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), gp.paper_glass())
    sc = layered_supercell(crystal, 8, (2, 2))
    hertz = gp.paper_glass()
    lin, nl = LinearKernel(sc), HertzKernel(sc, hertz)
    delta0 = hertz.overlap(A)
    q = rng.normal(size=(sc.n_beads, 6)) * np.array([1.0] * 3 + [0.0] * 3)
    diffs = []
    for eps in (1e-3, 2e-3):
        qq = q * eps * delta0
        d = nl(qq, np.empty_like(qq)) - lin(qq, np.empty_like(qq))
        diffs.append(np.abs(d).max())
    assert diffs[1] / diffs[0] == pytest.approx(4.0, rel=0.02)  # O(x^2)
    # the correction force is minus the derivative of the correction energy
    x = np.linspace(-0.5, 0.5, 11)[:, None] * delta0 * np.ones(12)  # (11 cells, 12 contacts)
    h = 1e-6 * delta0
    E = nl.correction_energy(0, np.stack([x - h, x + h]))
    F = nl.correction_force(0, x)
    assert np.allclose((E[1] - E[0]) / (2 * h), F, rtol=1e-5, atol=1e-9 * hertz.normal_force)


def test_small_amplitude_hertz_run_has_the_linear_ridges():
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), gp.paper_glass())
    kw = dict(n_layers=32, cross_section=(2, 2), n_samples=256, amplitude=1e-6)
    lin = wave_propagation(crystal, "L", **kw)
    nl = wave_propagation(crystal, "L", nonlinear=True, **kw)
    assert nl.nonlinear and not lin.nonlinear
    rel = np.abs(nl.velocity - lin.velocity).max() / np.abs(lin.velocity).max()
    assert rel < 1e-3
    # k = 0 carries only the uniform drift of the kick (no wave): compare k > 0
    np.testing.assert_allclose(nl.ridges().omega[1:], lin.ridges().omega[1:], atol=1.0)
    # energy of the nonlinear run (no exact invariant): bounded like Verlet's
    assert nl.energy.drift("total") < (nl.omega_max * nl.dt) ** 2 / 4


def _off_branch_power(res):
    """Fraction of the v_l map's power farther than 3 bins from every linear branch."""
    k, w, mag = res.dispersion("v_l")
    _, branches = res.branches(k)
    dist = np.min(np.abs(w[:, None, None] - branches[None]), axis=2)
    power = mag**2
    return power[dist > 3 * (w[1] - w[0])].sum() / power.sum()


def test_large_amplitude_hertz_kick_opens_contacts_and_leaves_the_linear_branches():
    # the paper's static overlap is delta_0 = 14.6 nm; a 3 cm/s kick changes overlaps by
    # about 3 delta_0: contacts open (no tension in Hertz's law), power leaks off the
    # linear branches; a 1 mm/s kick (0.1 delta_0) stays on them
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), gp.paper_glass())
    delta0 = gp.paper_glass().overlap(A)
    kw = dict(n_layers=32, cross_section=(2, 2), n_samples=512, nonlinear=True)
    small = wave_propagation(crystal, "L", amplitude=1e-3, **kw)
    large = wave_propagation(crystal, "L", amplitude=3e-2, **kw)
    opening = np.abs(np.diff(large.displacement[:, :, 0], axis=1)).max() / np.sqrt(2)
    assert opening > delta0
    assert _off_branch_power(small) < 1e-3
    assert _off_branch_power(large) > 0.02
