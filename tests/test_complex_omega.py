"""Complex frequencies of damped crystals (issue 12): ``crystal.complex_omega``.

Independent routes: the lossless limit (the Hermitian eigensolver of ``omega``),
first-order perturbation theory (decay = v^H C v / 2 with the lossless eigenvectors),
and the closed forms of a damped oscillator (one bead on a rigid wall), including
overdamping.
"""

import numpy as np
import pytest
from ase import Atoms
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.walls import Wall

pytestmark = pytest.mark.filterwarnings("ignore::granphon.errors.MechanismWarning")

KN, KS = PAPER_LAW.k_n, PAPER_LAW.k_s
M = RHO * np.pi * A**3 / 6
INERTIA = M * A**2 / 10
CRITICAL = 2 * np.sqrt(KN * M)  # critical normal dashpot of a bead on a wall (N s/m)


def _kpoints(crystal, n, seed=0):
    return np.random.default_rng(seed).uniform(-0.5, 0.5, (n, 3)) @ crystal.reciprocal_cell


def _bead_on_wall(law):
    atoms = Atoms("X", positions=[[0, 0, 0]], cell=np.diag([3 * A] * 3))
    atoms.pbc = (False, False, False)
    atoms = gp.make_packing(atoms, diameter=A, density=RHO)
    return gp.GranularCrystal(atoms, law, walls=[Wall((0, 0, -A / 2), (0, 0, 1))])


def test_lossless_limit_is_omega(fcc_rolling):
    k = _kpoints(fcc_rolling, 40)
    modes = fcc_rolling.complex_omega(k)
    omega = fcc_rolling.omega(k)
    np.testing.assert_allclose(modes.omega.real, omega, rtol=1e-10, atol=1e-10 * omega.max())
    assert not np.any(modes.omega.imag) and not np.any(modes.overdamped)
    assert np.all(np.isinf(modes.quality_factor))
    # the eigenvectors are those of D(k) (non-degenerate generic k): same mode character
    lossless = fcc_rolling.modes(k)
    np.testing.assert_allclose(modes.translational, lossless.translational, atol=1e-8)
    overlap = np.abs(np.einsum("nam,nam->nm", lossless.eigenvectors.conj(), modes.eigenvectors))
    np.testing.assert_allclose(overlap, 1, atol=1e-8)  # same gauge as crystal.modes


def test_lossless_limit_at_gamma_keeps_three_zeros(fcc_crystal):
    w = fcc_crystal.complex_omega(np.zeros(3)).omega
    np.testing.assert_array_equal(w[:3], 0)
    np.testing.assert_allclose(w[3:].real, fcc_crystal.omega(np.zeros(3))[3:], rtol=1e-10)


def test_light_damping_is_first_order_perturbation(fcc_rolling):
    """Decay rate of each mode = v^H C(k) v / 2 (mass-scaled, v the lossless unit
    eigenvector) to first order; dashpots of 1e-4 of critical leave a relative error
    of order 1e-8 at non-degenerate k, and the frequency shift is of second order."""
    law = fcc_rolling.contact
    eta = 1e-4 * CRITICAL
    damped = gp.GranularCrystal(
        fcc_rolling.atoms,
        gp.LinearContact(
            law.k_n, law.k_s, law.g_b, law.g_t, eta, 0.5 * eta, 3e-4 * eta * A**2, 2e-4 * eta * A**2
        ),
    )
    k = _kpoints(damped, 8, seed=1)
    modes = damped.complex_omega(k)
    omega, vec = fcc_rolling.dynamics.eigh(k)
    C = damped.damping_matrix(k)
    expected = np.einsum("nab,nbm,nam->nm", C, vec, vec.conj()).real / 2
    np.testing.assert_allclose(modes.decay_rate, expected, rtol=1e-5)
    np.testing.assert_allclose(modes.frequency, omega, rtol=1e-7)
    np.testing.assert_allclose(modes.quality_factor, omega / (2 * expected), rtol=1e-5)


@pytest.mark.parametrize("ratio", [0.1, 0.7, 1.5, 4.0])
def test_bead_on_a_wall_is_a_damped_oscillator(ratio):
    """Vertical mode m u'' + eta u' + k_n u = 0: omega = sqrt(w0^2 - g^2) - i g with
    w0 = sqrt(k_n/m), g = eta/(2m); overdamped (eta > 2 sqrt(k_n m)) the slower root
    -i (g - sqrt(g^2 - w0^2)) is reported and flagged."""
    eta = ratio * CRITICAL
    crystal = _bead_on_wall(gp.LinearContact(KN, KS, eta_n=eta))
    modes = crystal.complex_omega(np.zeros(3))
    w0, g = np.sqrt(KN / M), eta / (2 * M)
    if ratio < 1:
        expected = np.sqrt(w0**2 - g**2) - 1j * g
        hit = np.argmin(np.abs(modes.omega - expected))
        assert not modes.overdamped[hit]
        np.testing.assert_allclose(
            modes.quality_factor[hit], np.sqrt(w0**2 - g**2) / (2 * g), rtol=1e-9
        )
    else:
        expected = -1j * (g - np.sqrt(g**2 - w0**2))
        hit = np.argmin(np.abs(modes.omega - expected))
        assert modes.overdamped[hit] and modes.overdamped.sum() == 1
        assert modes.quality_factor[hit] == 0
    np.testing.assert_allclose(modes.omega[hit], expected, rtol=1e-9)
    assert modes.labels[hit] == "T" and modes.translational[hit] > 1 - 1e-12
    # the horizontal-rotational pair of the frictional flat carries no normal motion
    horizontal = np.sqrt(3.5 * KS / M)
    assert np.sum(np.isclose(modes.omega, horizontal, rtol=1e-9)) == 2
    assert modes.omega.shape == (6,)


@pytest.mark.parametrize("ratio", [0.2, 3.0])
def test_twisting_bead_on_a_wall(ratio):
    """Spin about the wall normal: I w'' + eta_t w' + g_t w = 0."""
    g_t = 0.05 * KS * A**2
    eta_t = ratio * 2 * np.sqrt(g_t * INERTIA)
    crystal = _bead_on_wall(gp.LinearContact(KN, KS, 0.1 * KN * A**2, g_t, eta_t=eta_t))
    modes = crystal.complex_omega(np.zeros(3))
    w0, g = np.sqrt(g_t / INERTIA), eta_t / (2 * INERTIA)
    expected = np.sqrt(complex(w0**2 - g**2)) - 1j * g
    if ratio > 1:
        expected = -1j * (g - np.sqrt(g**2 - w0**2))
    hit = np.argmin(np.abs(modes.omega - expected))
    np.testing.assert_allclose(modes.omega[hit], expected, rtol=1e-9)
    assert modes.overdamped[hit] == (ratio > 1)
    assert modes.labels[hit] == "W"


def test_shapes_and_batching(fcc_crystal):
    law = gp.LinearContact(KN, KS, eta_n=0.05, eta_s=0.05)
    crystal = gp.GranularCrystal(fcc_crystal.atoms, law)
    k = _kpoints(crystal, 12).reshape(3, 4, 3)
    modes = crystal.complex_omega(k)
    assert modes.omega.shape == (3, 4, 6) and modes.eigenvectors.shape == (3, 4, 6, 6)
    one = crystal.complex_omega(k[1, 2])
    np.testing.assert_allclose(modes.omega[1, 2], one.omega, rtol=1e-12)
    assert np.all(np.diff(modes.omega.real, axis=-1) >= 0)
    assert np.all(modes.decay_rate >= 0)
    np.testing.assert_allclose(np.linalg.norm(modes.eigenvectors, axis=-2), 1, rtol=1e-12)
    # each column solves the quadratic eigenproblem in the gauge of D(k)
    D, C = crystal.dynamical_matrix(k), crystal.damping_matrix(k)
    w = modes.omega[..., None, :]
    residual = (
        -(w**2) * modes.eigenvectors - 1j * w * (C @ modes.eigenvectors) + D @ modes.eigenvectors
    )
    assert np.abs(residual).max() < 1e-9 * np.abs(D).max()
    assert "ComplexModes" in repr(modes)


def test_complex_omega_bad_input(fcc_crystal):
    with pytest.raises(gp.GranphonError, match="complex"):
        fcc_crystal.complex_omega(np.array([1j, 0, 0]))
    with pytest.raises(gp.GranphonError, match="shape"):
        fcc_crystal.complex_omega([1.0, 2.0])
    with pytest.raises(gp.GranphonError, match="direction"):
        fcc_crystal.complex_omega(np.zeros(3), direction=(0, 0, 0))


def test_stiffness_proportional_damping_has_exact_roots(fcc_rolling):
    """Dashpots proportional to the springs (eta = tau k for every spring) give C(k) =
    tau D(k): every lossless mode omega_0 becomes the oscillator
    omega = sqrt(omega_0^2 - g^2) - i g with g = tau omega_0^2 / 2, at every k; the
    fastest modes overdamp (omega_0 > 2 / tau) with the slow root -i (g - sqrt(g^2 -
    omega_0^2)).  An exact closed form for the whole band structure."""
    law = fcc_rolling.contact
    w_max = fcc_rolling.omega(np.zeros(3)).max()
    tau = 2.2 / w_max  # the top of the spectrum overdamps, the rest does not
    damped = gp.GranularCrystal(
        fcc_rolling.atoms,
        gp.LinearContact(
            law.k_n,
            law.k_s,
            law.g_b,
            law.g_t,
            tau * law.k_n,
            tau * law.k_s,
            tau * law.g_b,
            tau * law.g_t,
        ),
    )
    k = np.concatenate([_kpoints(damped, 30, seed=4), np.zeros((1, 3))])
    w0 = fcc_rolling.omega(k)
    g = tau * w0**2 / 2
    expected = np.where(
        w0 > 2 / tau,
        -1j * (g - np.sqrt(np.abs(g**2 - w0**2))),
        np.sqrt(np.abs(w0**2 - g**2)) - 1j * g,
    )
    got = damped.complex_omega(k).omega
    key = lambda w: np.lexsort((w.imag, w.real), axis=-1)  # noqa: E731
    expected = np.take_along_axis(expected, key(expected), -1)
    got = np.take_along_axis(got, key(got), -1)
    np.testing.assert_allclose(got, expected, rtol=1e-8, atol=1e-8 * w_max)
    assert damped.complex_omega(np.zeros(3)).overdamped.any()


def test_complex_solver_path_equals_the_real_form(fcc_rolling):
    """Crystals without inversion symmetry (a bead on a wall: the tests above) solve the
    complex companion matrices: forcing that path on a crystal with a real form gives
    the same roots and flags (the real-form roots are exactly real or conjugate pairs,
    the complex ones only to round-off, which ROOT_TOLERANCE absorbs), overdamped roots
    included."""
    law = fcc_rolling.contact
    tau = 2.2 / fcc_rolling.omega(np.zeros(3)).max()
    springs = (law.k_n, law.k_s, law.g_b, law.g_t)
    dashpots = tuple(tau * s for s in springs)
    real, cplx = (
        gp.GranularCrystal(fcc_rolling.atoms, gp.LinearContact(*springs, *dashpots))
        for _ in range(2)
    )
    assert real.dynamics.real_form
    cplx.dynamics.real_form = False  # the path of a crystal without inversion symmetry
    k = np.concatenate([_kpoints(fcc_rolling, 10, seed=5), np.zeros((1, 3))])
    a, b = real.complex_omega(k, direction=(1, 0, 0)), cplx.complex_omega(k, direction=(1, 0, 0))
    np.testing.assert_allclose(b.omega, a.omega, atol=1e-9 * np.abs(a.omega).max())
    np.testing.assert_array_equal(b.overdamped, a.overdamped)
    assert a.overdamped.any()
    assert not _bead_on_wall(PAPER_LAW).dynamics.real_form
