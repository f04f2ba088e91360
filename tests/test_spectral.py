"""S(k, omega) of plane-wave probes by Lanczos: on the bands of the ordered crystal, unit
weight, equal to the exact eigen-decomposition on a disordered supercell, and the
coherent peak analysis on line shapes of known width and weight."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RHO, A

import granphon
from granphon import GranphonError, GranularCrystal
from granphon.coherent import peak_analysis
from granphon.lanczos import lanczos_measure
from granphon.paper import paper_contact
from granphon.sparse import sparse_dynamical_matrix
from granphon.spectral import (
    coherent_dispersion,
    lattice_wavevectors,
    plane_wave_probes,
    spectral_measure,
    structure_factor,
)

LAW = paper_contact(rel=0.1)


@pytest.fixture(scope="module")
def ordered():
    """The paper's FCC (rolling case a) as 8 x 3 x 3 layer cells (72 beads)."""
    primitive = GranularCrystal(granphon.fcc(A, RHO), LAW)
    return primitive, GranularCrystal(granphon.fcc(A, RHO).repeat((8, 3, 3)), LAW)


@pytest.fixture(scope="module")
def mass_disordered():
    """The same supercell with bead densities spread by 30 % (mass disorder)."""
    atoms = granphon.fcc(A, RHO).repeat((8, 3, 3))
    rng = np.random.default_rng(7)
    atoms.set_array("density", RHO * (1 + 0.3 * rng.uniform(-1, 1, len(atoms))))
    return GranularCrystal(atoms, LAW)


def test_wavevectors_of_the_supercell_along_x(ordered):
    _, sup = ordered
    k = lattice_wavevectors(sup, [1, 0, 0], 4)
    np.testing.assert_allclose(k[:, 0], np.arange(1, 5) * 2 * np.pi * np.sqrt(2) / (8 * A))
    assert np.abs(k[:, 1:]).max() < 1e-12 * k[0, 0]


@pytest.mark.parametrize("direction", [(1, 0, 0), (0, 1, 1)])
def test_ordered_supercell_peaks_sit_on_the_bands(ordered, direction):
    """Every Ritz value carrying weight is a band of the primitive crystal at the same k,
    and the maximum of S lies within the broadening of a band, at every k tested."""
    primitive, sup = ordered
    k = lattice_wavevectors(sup, direction, 6)
    measure = spectral_measure(sup, k, ["L", "T", "R", "RT"], steps=40)
    bands = primitive.omega(k)  # (n_k, 6), the independent (dense, primitive) route
    top = bands.max()
    eta = 2e-3 * top
    grid = np.linspace(0, 1.1 * top, 3000)
    S = measure.evaluate(grid, eta)
    for p in range(4):
        for i in range(len(k)):
            carry = measure.weights[p, i] > 1e-8
            # in omega^2, where Lanczos is exact to round-off of |D| (omega = sqrt(theta)
            # of a zero mode is round-off^(1/2), 1e-9 of the top band or more)
            theta = measure.omega[p, i][carry] ** 2
            dist = np.abs(theta[:, None] - bands[i][None, :] ** 2).min(axis=1)
            assert dist.max() <= 1e-9 * top**2
            peak = grid[np.argmax(S[p, i])]
            assert np.abs(bands[i] - peak).min() <= eta


def test_longitudinal_probe_is_one_band_along_x(ordered):
    """Along x the L branch of FCC is pure: its probe is an eigenvector (one peak,
    weight 1), and the Lanczos run stops after one step."""
    primitive, sup = ordered
    k = lattice_wavevectors(sup, [1, 0, 0], 3)
    measure = spectral_measure(sup, k, "L", steps=10)
    assert np.all(measure.weights.max(axis=-1) > 1 - 1e-12)
    fit = coherent_dispersion(sup, k, "L", steps=10)
    np.testing.assert_allclose(fit.weight, 1.0, rtol=1e-2)  # grid: 10 points per FWHM
    assert np.all(fit.width < 1e-3 * fit.omega) and np.isnan(fit.cutoff)


def test_an_exact_eigenvector_gives_a_single_peak(mass_disordered):
    D = sparse_dynamical_matrix(mass_disordered)
    w2, vec = np.linalg.eigh(D.toarray())
    pick = vec[:, [10, 200, 400]]
    m = lanczos_measure(D, pick, 20)
    best = np.argmax(m.weights, axis=1)
    assert np.all(m.weights.max(axis=1) > 1 - 1e-10)
    np.testing.assert_allclose(m.eigenvalues[[0, 1, 2], best], w2[[10, 200, 400]], rtol=1e-9)


def test_parallel_blocks_give_the_serial_measure(mass_disordered):
    """Blocks advanced in two threads give the measure of one thread, probe by probe
    (each probe's recursion is its own; a mix-up of blocks would reorder them)."""
    D = sparse_dynamical_matrix(mass_disordered)
    k = lattice_wavevectors(mass_disordered, [1, 0, 0], 5)
    probes = plane_wave_probes(mass_disordered, k, ["L", "T", "R"])  # 15 probes: 4 blocks
    serial = lanczos_measure(D, probes, 30, block=4, workers=1)
    parallel = lanczos_measure(D, probes, 30, block=4, workers=2)
    np.testing.assert_array_equal(parallel.alpha, serial.alpha)
    np.testing.assert_array_equal(parallel.beta, serial.beta)
    single = lanczos_measure(D, probes[:, 13:14], 30)  # one probe on its own
    np.testing.assert_allclose(serial.alpha[13], single.alpha[0], rtol=1e-12)


def test_lanczos_equals_the_exact_spectral_function(mass_disordered):
    """On a disordered supercell: the Lanczos S equals the sum over the exact eigenmodes
    (numpy eigh) of |<n|p>|^2 times the two Lorentzians."""
    crystal = mass_disordered
    k = lattice_wavevectors(crystal, [1, 0, 0], 5)
    omega = np.linspace(0, 6e4, 800)
    eta = 300.0
    S = structure_factor(crystal, k, omega, ["L", "T", "R"], eta, steps=120)
    w2, vec = np.linalg.eigh(sparse_dynamical_matrix(crystal).toarray())
    wn = np.sqrt(np.clip(w2, 0, None))
    probes = plane_wave_probes(crystal, k, ["L", "T", "R"])
    weight = np.abs(vec.T @ probes) ** 2  # (modes, probes)

    def line(x):
        return eta / np.pi / (x**2 + eta**2)

    kernel = line(omega[None, :] - wn[:, None]) + line(omega[None, :] + wn[:, None])
    exact = (weight.T @ kernel).reshape(S.shape)
    assert np.abs(S - exact).max() <= 1e-6 * exact.max()


def test_spectral_function_integrates_to_one(mass_disordered):
    k = lattice_wavevectors(mass_disordered, [1, 0, 0], 4)
    measure = spectral_measure(mass_disordered, k, ["L", "T", "R", "RT"], steps=60)
    np.testing.assert_allclose(measure.weights.sum(axis=-1), 1.0, rtol=1e-12)
    top = measure.omega.max()
    grid = np.linspace(0, 1.2 * top, 6000)
    gauss = measure.evaluate(grid, 0.01 * top, "gaussian")
    np.testing.assert_allclose(np.trapezoid(gauss, grid, axis=-1), 1.0, atol=1e-9)
    wide = np.concatenate([np.linspace(0, 2 * top, 20_000), np.geomspace(2 * top, 1e4 * top, 4000)])
    eta = 0.01 * top
    lorentz = measure.evaluate(np.unique(wide), eta)
    tail = 2 * eta / (np.pi * 1e4 * top)  # the Lorentzian weight beyond the grid
    total = np.trapezoid(lorentz, np.unique(wide), axis=-1)
    np.testing.assert_allclose(total, 1.0 - tail, atol=2e-6)


def test_structure_factor_shapes(ordered):
    _, sup = ordered
    k = lattice_wavevectors(sup, [1, 0, 0], 3)
    omega = np.linspace(0, 5e4, 50)
    assert structure_factor(sup, k[0], omega, steps=5).shape == (50,)
    assert structure_factor(sup, k, omega, "T", steps=5).shape == (3, 50)
    assert structure_factor(sup, k, omega, ["L", "R"], steps=5).shape == (2, 3, 50)
    assert structure_factor(sup, k, omega, [0, 1, 0], steps=5).shape == (3, 50)


def test_peak_analysis_reads_width_and_weight_of_a_lorentzian():
    """A mode of FWHM 2 gamma and weight W, seen through the kernel of half-width eta,
    is a Lorentzian of half-width gamma + eta: the analysis returns 2 gamma and W."""
    omega = np.linspace(0, 100, 20001)
    eta, gamma, W, w0 = 0.3, np.array([0.5, 2.0, 6.0]), np.array([1.0, 0.7, 0.4]), 40.0
    h = (gamma + eta)[:, None]
    S = W[:, None] * (h / np.pi) / ((omega - w0) ** 2 + h**2)
    peak, width, weight = peak_analysis(omega, S, eta)
    np.testing.assert_allclose(peak, w0, atol=1e-6)
    np.testing.assert_allclose(width, 2 * gamma, rtol=1e-5)
    np.testing.assert_allclose(weight, W, rtol=1e-5)


def test_mass_disorder_broadens_and_cuts_off_the_coherent_wave(ordered):
    """30 % mass disorder on 16 x 4 x 4 layer cells: the L peak broadens with k and the
    coherent wave dies before the zone boundary; the ordered one lives everywhere (the
    broadening, 3e3 rad/s, is above the level spacing of these 256 beads)."""
    atoms = granphon.fcc(A, RHO).repeat((16, 4, 4))
    rng = np.random.default_rng(7)
    atoms.set_array("density", RHO * (1 + 0.3 * rng.uniform(-1, 1, len(atoms))))
    crystal = GranularCrystal(atoms, LAW)
    k = lattice_wavevectors(crystal, [1, 0, 0], 8)
    fit = coherent_dispersion(crystal, k, "L", steps=150, broadening=3e3)
    assert fit.width[4] > 10 * fit.width[0] and fit.width[4] > 0
    assert np.isfinite(fit.cutoff) and fit.cutoff < k[-1, 0]
    assert np.all(fit.mean_free_path[:4] > 0) and not fit.alive[-1]
    sup = GranularCrystal(granphon.fcc(A, RHO).repeat((16, 4, 4)), LAW)
    ordered_fit = coherent_dispersion(sup, k, "L", steps=20, broadening=3e3)
    assert np.isnan(ordered_fit.cutoff) and np.all(ordered_fit.alive)


def test_bad_input(ordered):
    _, sup = ordered
    k = lattice_wavevectors(sup, [1, 0, 0], 1)
    omega = np.linspace(0, 5e4, 50)
    with pytest.raises(GranphonError, match="reciprocal lattice"):
        structure_factor(sup, 1.3 * k, omega)
    with pytest.raises(GranphonError, match="unknown polarization"):
        structure_factor(sup, k, omega, "X")
    with pytest.raises(GranphonError, match="needs k != 0"):
        structure_factor(sup, np.zeros(3), omega, "L")
    with pytest.raises(GranphonError, match="broadening"):
        structure_factor(sup, k, omega, "L", -1.0)
    with pytest.raises(GranphonError, match="omega"):
        structure_factor(sup, k, [1.0], "L")
    with pytest.raises(GranphonError, match="polarization vector"):
        structure_factor(sup, k, omega, [0, 0])
