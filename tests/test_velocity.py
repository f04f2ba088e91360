"""Group and phase velocities, sound speeds and slowness surfaces, against finite
differences of omega(k) and the closed forms of the FCC lattice sums."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import A

import granphon
from granphon import GranphonError, GranularCrystal
from granphon.velocity import (
    acoustic_tensor,
    group_velocity,
    phase_velocity,
    slowness_surface,
    sound_speeds,
)


@pytest.fixture(scope="module")
def fcc():
    return granphon.paper_crystal()


@pytest.fixture(scope="module")
def fcc_g():
    # the paper's G_B = K_N a^2 / 10, G_T = K_S a^2 / 10
    return granphon.paper_crystal(g_b=2.051e5 * A**2 / 10, g_t=1.689e5 * A**2 / 10)


@pytest.fixture(scope="module")
def hcp():
    return GranularCrystal(granphon.hcp(A), granphon.paper_glass(1e-4, 1e-4).linearize(A))


def fd_gradient(crystal, k, h):
    return np.stack(
        [(crystal.omega(k + h * e) - crystal.omega(k - h * e)) / (2 * h) for e in np.eye(3)],
        axis=-1,
    )


def long_wave_fd(crystal, n, s):
    """omega(s n)/s extrapolated to s -> 0 (Richardson: the error is O(s^2))."""
    c1 = crystal.omega(np.asarray(n) * s)[..., :3] / s
    c2 = crystal.omega(np.asarray(n) * s / 2)[..., :3] / (s / 2)
    return (4 * c2 - c1) / 3


def test_fcc_sound_speeds_along_x_are_the_lattice_sum_closed_forms(fcc):
    """x normal to the square layers: the 8 out-of-plane contacts have n_x^2 = 1/2 and
    D_x = +-a/sqrt2, so m omega^2 = 4 (k_n + k_s)(1 - cos(k a/sqrt2)) for L, i.e.
    c_L = a sqrt((k_n+k_s)/m).  For TR the bare lattice sum gives (k_n + 3 k_s)/2, and
    the coupling to the rotations removes k_s: c_TR = a sqrt((k_n+k_s)/(2m))."""
    k_n, k_s, m = fcc.contact.k_n, fcc.contact.k_s, fcc.mass[0]
    c = sound_speeds(fcc, [1.0, 0.0, 0.0])
    expected = A * np.sqrt((k_n + k_s) / m * np.array([0.5, 0.5, 1.0]))
    np.testing.assert_allclose(c, expected, rtol=1e-12)
    # the finite difference of omega agrees (independent of the long-wave algebra)
    np.testing.assert_allclose(
        long_wave_fd(fcc, [1.0, 0, 0], 1e-3 * 2 * np.pi / A), expected, rtol=1e-8
    )


@pytest.mark.parametrize("name", ["fcc", "fcc_g", "hcp"])
def test_sound_speeds_are_the_long_wave_limit_of_omega_over_k(name, request):
    crystal = request.getfixturevalue(name)
    n = np.random.default_rng(4).normal(size=(6, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    c = sound_speeds(crystal, n)
    fd = long_wave_fd(crystal, n, 1e-3 * 2 * np.pi / A)
    np.testing.assert_allclose(c, fd, rtol=1e-8)
    np.testing.assert_allclose(phase_velocity(crystal, 5 * n), c, rtol=1e-14)


def test_rolling_and_twisting_stiffness_leave_sound_speeds_unchanged(fcc, fcc_g):
    """A uniform rotation twists no contact, so g_b, g_t do not enter the long-wave
    condensation (while they do change the optical branches)."""
    n = [[1, 0, 0], [0, 1, 1], [1, 2, 3]]
    np.testing.assert_allclose(sound_speeds(fcc_g, n), sound_speeds(fcc, n), rtol=1e-12)
    k = [[0.3 * 2 * np.pi / A, 0, 0]]
    assert not np.allclose(fcc_g.omega(k)[0, 3:], fcc.omega(k)[0, 3:], rtol=1e-3)


@pytest.mark.parametrize("name", ["fcc_g", "hcp"])
def test_group_velocity_is_the_gradient_of_omega(name, request):
    crystal = request.getfixturevalue(name)
    k = np.random.default_rng(2).uniform(-1, 1, (6, 3)) * 2 * np.pi / A
    v = group_velocity(crystal, k)
    fd = fd_gradient(crystal, k, 1e-3)  # h in rad/m: 3e-7 of the zone
    assert v.shape == (6, crystal.n_branches, 3)
    assert np.max(np.abs(v - fd)) / np.max(np.abs(v)) < 1e-7


def test_degenerate_branches_along_x_get_their_own_velocity(fcc):
    """On the four-fold axis the two TR branches are degenerate at every k: resolved
    along the path, each has v = d omega/dk_x (one-sided finite difference along x)."""
    kx = 0.37 * 2 * np.pi / A
    v = group_velocity(fcc, [kx, 0.0, 0.0])
    h = 1e-4 * 2 * np.pi / A
    fd = (fcc.omega([kx + h, 0, 0]) - fcc.omega([kx - h, 0, 0])) / (2 * h)
    np.testing.assert_allclose(v[:, 0], fd, rtol=1e-6, atol=1e-9 * np.max(np.abs(fd)))
    np.testing.assert_allclose(v[:, 1:], 0.0, atol=1e-9 * np.max(np.abs(fd)))


def test_group_velocity_at_gamma_needs_a_direction_and_gives_sound_speeds(fcc):
    with pytest.raises(GranphonError, match="direction"):
        group_velocity(fcc, [0.0, 0.0, 0.0])
    v = group_velocity(fcc, [0.0, 0.0, 0.0], direction=[2.0, 0.0, 0.0])
    np.testing.assert_allclose(v[:3, 0], sound_speeds(fcc, [1, 0, 0]), rtol=1e-12)
    # optical modes at Gamma do not move energy
    assert np.max(np.abs(v[3:])) < 1e-9 * np.max(np.abs(v[:3]))


def test_phase_velocity_at_finite_wavenumber_is_omega_over_k(fcc):
    q = 0.2 * 2 * np.pi / A
    n = np.array([0.0, 1.0, 1.0])
    vp = phase_velocity(fcc, n, wavenumber=q)
    np.testing.assert_allclose(vp, fcc.omega(q * n / np.sqrt(2)) / q, rtol=1e-14)
    with pytest.raises(GranphonError, match="wavenumber"):
        phase_velocity(fcc, n, wavenumber=-1.0)


def test_wave_surface_projects_onto_the_slowness_direction(fcc, hcp):
    """omega(k) = c(n)|k| is homogeneous of degree one, so n . v_g = c (Euler)."""
    for crystal in (fcc, hcp):
        s = slowness_surface(crystal, plane=[1.0, 1.0, 0.3], npoints=73)
        proj = np.einsum("nc,nbc->nb", s.directions, s.group_velocity)
        np.testing.assert_allclose(proj, s.phase_speed, rtol=1e-10)
        np.testing.assert_allclose(
            np.einsum("nbc,nc->nb", s.slowness, s.directions) * s.phase_speed, 1.0, rtol=1e-12
        )


def test_fcc_slowness_has_fourfold_symmetry_about_the_layer_normal(fcc):
    s = slowness_surface(fcc, plane="yz", npoints=361)  # x is the four-fold axis
    quarter = 90
    np.testing.assert_allclose(
        s.phase_speed[:quarter], s.phase_speed[quarter : 2 * quarter], rtol=1e-10
    )
    assert np.ptp(s.phase_speed[:, 2]) > 1e-3 * s.phase_speed[:, 2].mean()  # anisotropic


def test_hcp_is_transversely_isotropic_in_the_basal_plane(hcp):
    """Any fourth-rank tensor with six-fold symmetry is isotropic about the axis."""
    s = slowness_surface(hcp, plane="xy", npoints=50)
    assert np.max(np.ptp(s.phase_speed, axis=0) / s.phase_speed.mean(axis=0)) < 1e-10
    assert np.all(s.longitudinal[:, 2] > 0.999)  # fastest branch is longitudinal


def test_acoustic_tensor_is_symmetric_and_positive(hcp):
    g = acoustic_tensor(hcp)
    np.testing.assert_allclose(g, g.transpose(1, 0, 2, 3), atol=1e-12 * np.abs(g).max())
    np.testing.assert_allclose(g, g.transpose(0, 1, 3, 2), atol=1e-12 * np.abs(g).max())
    n = np.random.default_rng(0).normal(size=(20, 3))
    lam = np.linalg.eigvalsh(np.einsum("nc,nd,cdij->nij", n, n, g))
    assert np.all(lam > 0)


@pytest.mark.parametrize("plane", ["ab", [0, 0, 0], [[1, 0, 0], [2, 0, 0]]])
def test_bad_slowness_plane_names_the_fix(fcc, plane):
    with pytest.raises(GranphonError, match="plane|axes"):
        slowness_surface(fcc, plane=plane)


def test_zero_direction_is_refused(fcc):
    with pytest.raises(GranphonError, match="non-zero"):
        sound_speeds(fcc, [0.0, 0.0, 0.0])


@pytest.mark.parametrize("kind", ["slowness", "wave", "speed"])
def test_slowness_plot_draws_three_acoustic_branches_with_units(fcc, kind):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from granphon.plotting.dos import plot_slowness

    s = slowness_surface(fcc, "yz", npoints=37)
    fig, ax = plt.subplots()
    plot_slowness(s, ax, kind)
    lines = ax.get_lines()[:3]
    radius = [np.hypot(line.get_xdata(), line.get_ydata()) for line in lines]
    if kind == "slowness":  # ms/m
        np.testing.assert_allclose(radius, 1e3 / s.phase_speed.T, rtol=1e-12)
        assert "ms/m" in ax.get_xlabel()
    elif kind == "speed":
        np.testing.assert_allclose(radius, s.phase_speed.T, rtol=1e-12)
        assert "m/s" in ax.get_xlabel()
    plt.close(fig)
    with pytest.raises(GranphonError, match="kind"):
        plot_slowness(s, kind="ray")


def test_supercell_group_velocity_is_the_gradient_of_omega(fcc):
    """A 32-bead supercell (the complex solver, 192 branches, folded bands): exact
    velocities equal central differences of omega.  The cost (a few eigensolves, never
    the former nb^4 projection) is measured by benchmarks/bench_velocity.py."""
    big = GranularCrystal(fcc.atoms.repeat((2, 4, 4)), fcc.contact)
    assert big.n_branches == 192
    k = np.random.default_rng(5).uniform(-1, 1, (2, 3)) * np.pi / A
    v = group_velocity(big, k)
    fd = fd_gradient(big, k, 1e-3)
    assert np.max(np.abs(v - fd)) / np.max(np.abs(v)) < 1e-6


# --- gear modes (issue 9): every branch leaving omega = 0, not only the translations ----
def _diamond():
    from ase.build import bulk
    from conftest import PAPER_LAW, RHO

    atoms = bulk("C", "diamond", a=4 * A / np.sqrt(3))
    return GranularCrystal(granphon.make_packing(atoms, diameter=A, density=RHO), PAPER_LAW)


def _rocksalt_two_sizes():
    from ase import Atoms

    d1, d2 = 2e-3, 1e-3
    a = (d1 + d2) / 2
    cell = np.array([[0, a, a], [a, 0, a], [a, a, 0]])
    atoms = Atoms("NaCl", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
    atoms = granphon.make_packing(atoms, diameter=[d1, d2], density=2500.0)
    return GranularCrystal(atoms, granphon.HertzMindlin(69e9, 0.3, 2e-3))


@pytest.fixture(scope="module")
def gear_crystals():
    return {"diamond": _diamond(), "rocksalt": _rocksalt_two_sizes()}


def _zero_count_at_gamma(crystal):
    """Zero frequencies at k = 0 from the general solver (independent of granphon.longwave)."""
    w = crystal.omega(np.zeros(3))
    return int(np.sum(w < 1e-6 * w.max()))


def _slopes(crystal, n, nz, qa=4e-3):
    """omega(q n)/q of the nz lowest branches at q and q/2, Richardson-extrapolated."""
    n = np.asarray(n, float) / np.linalg.norm(n)
    s1, s2 = (crystal.omega(q / A * n)[:nz] / (q / A) for q in (qa, qa / 2))
    return (4 * s2 - s1) / 3


@pytest.mark.parametrize("name", ["diamond", "rocksalt"])
def test_gear_mode_crystals_report_every_long_wave_branch(name, gear_crystals):
    """Frictional diamond along (0.3, -0.5, 0.8): the six branch slopes are 46.18,
    74.47, 122.0, 200.7, 281.6, 341.7 m/s (omega(qn)/q of the general solver); the
    former projection on the translations gave three speeds of about 166-247 m/s."""
    crystal = gear_crystals[name]
    nz = _zero_count_at_gamma(crystal)
    assert nz == 6
    dirs = np.array([[0.3, -0.5, 0.8], [1.0, 0.2, 0.1], [0.2, 0.5, -0.7]])
    c = sound_speeds(crystal, dirs)
    assert c.shape == (3, 6)
    ref = np.stack([_slopes(crystal, d, nz) for d in dirs])
    np.testing.assert_allclose(c, ref, rtol=1e-6)
    np.testing.assert_allclose(phase_velocity(crystal, dirs), c, rtol=1e-14)
    if name == "diamond":
        np.testing.assert_allclose(c[0], [46.18, 74.47, 122.0, 200.7, 281.6, 341.7], rtol=5e-4)


def test_gear_mode_group_velocity_at_gamma_is_the_limit_of_small_k(gear_crystals):
    crystal = gear_crystals["diamond"]
    n = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    v0 = group_velocity(crystal, np.zeros(3), direction=n)
    # Hellmann-Feynman velocities of the general solver at k = q n, q -> 0 (error O(q^2))
    v1, v2 = (group_velocity(crystal, q / A * n) for q in (2e-3, 1e-3))
    ref = (4 * v2 - v1) / 3
    np.testing.assert_allclose(v0[:6], ref[:6], rtol=0, atol=2e-6 * np.abs(ref[:6]).max())
    # optical modes at Gamma carry no energy
    assert np.abs(v0[6:]).max() < 1e-9 * np.abs(v0[:6]).max()


def test_gear_mode_slowness_surface_has_all_branches(gear_crystals):
    crystal = gear_crystals["rocksalt"]
    s = slowness_surface(crystal, plane=[0.2, 0.3, 1.0], npoints=7)
    assert s.phase_speed.shape == (7, 6) and s.group_velocity.shape == (7, 6, 3)
    for d, c in zip(s.directions[:3], s.phase_speed[:3], strict=True):
        np.testing.assert_allclose(c, _slopes(crystal, d, 6), rtol=1e-6)
    # rock salt: three pure gear branches (rotations) and three translational ones
    np.testing.assert_allclose(np.sort(s.translational, axis=1), [[0] * 3 + [1] * 3] * 7, atol=1e-9)
    proj = np.einsum("nc,nbc->nb", s.directions, s.group_velocity)
    np.testing.assert_allclose(proj, s.phase_speed, rtol=1e-10)


def test_acoustic_tensor_refuses_gear_modes_and_names_the_alternative(gear_crystals):
    with pytest.raises(GranphonError, match="gear modes.*sound_speeds"):
        acoustic_tensor(gear_crystals["diamond"])
