"""A monolayer on an elastic half-space (issue 14, granphon.surface_waves).

Independent routes: Rayleigh's equation (beads of vanishing mass), the rigid wall of
issue 8 (a very stiff substrate), the closed-form dispersion relation of vertical
oscillators on a half-space derived in docs/substrates.md and solved here with
scipy's brentq, the Hellmann-Feynman mass derivative of the roots (energy fractions),
the closed forms of docs/boundaries.md for the resonances.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

import granphon as gp
from granphon.lowdim import monolayer

pytestmark = pytest.mark.filterwarnings("ignore::granphon.errors.MechanismWarning")

D = 1e-3  # bead diameter (m)
RHO = 2500.0  # bead density (kg/m^3)
SOFT = gp.ElasticHalfSpace(1e9, 0.25, 1000.0)
STIFF = gp.ElasticHalfSpace(1e12, 0.25, 1000.0)  # c_t = 2e4 m/s
FRICTIONLESS = gp.LinearContact(1e3, 0.0)
SHEAR = gp.LinearContact(1e3, 800.0, 2.5e-5, 1e-5)  # bead-substrate, rolling resistance
LAYER = gp.LinearContact(300.0, 240.0)  # bead-bead


def crystal(substrate, wall_law, bead_law=LAYER, kind="square", size=1.0, density=RHO):
    """Beads of ``size * D`` on a lattice of spacing D (``size < 1``: not touching)."""
    atoms = monolayer(kind, D, density)
    atoms.arrays["diameter"] = atoms.arrays["diameter"] * size
    wall = gp.Wall((0, 0, -size * D / 2), (0, 0, 1), contact=wall_law, substrate=substrate)
    return gp.GranularCrystal(atoms, bead_law, walls=[wall])


def along_x(values):
    return np.asarray(values, float)[:, None] * [1.0, 0.0, 0.0]


def test_beads_of_vanishing_mass_leave_the_rayleigh_wave():
    c = crystal(SOFT, SHEAR, size=0.8, density=1e-3)
    k = along_x([10.0, 300.0, 2000.0])
    sw = c.surface_waves(k)
    assert list(sw.count) == [1, 1, 1]
    np.testing.assert_allclose(sw.omega[:, 0], SOFT.c_R * k[:, 0], rtol=1e-6)
    assert SOFT.c_R / SOFT.c_t == pytest.approx(0.919402, abs=1e-6)
    np.testing.assert_allclose(sw.substrate[:, 0], 1, atol=1e-5)
    total = sw.vertical + sw.in_plane + sw.rotational
    np.testing.assert_allclose(total, 1, rtol=1e-12)


@pytest.mark.parametrize("kind", ["triangular", "honeycomb", "slab"])  # 1, 2, 6 beads per cell
def test_a_stiff_substrate_gives_the_rigid_wall(kind):
    huge = gp.ElasticHalfSpace(1e16, 0.25, 1000.0)
    if kind == "slab":  # three FCC (001) planes, the bottom one on the substrate
        atoms = gp.build.slab(gp.fcc(D, RHO), (0, 0, 1), 3)
        wall = gp.Wall((0, 0, -D / 2), (0, 0, 1), contact=SHEAR, substrate=huge)
        elastic = gp.GranularCrystal(atoms, LAYER, walls=[wall])
    else:
        elastic = crystal(huge, SHEAR, kind=kind)
    rigid = gp.GranularCrystal(
        elastic.atoms, LAYER, walls=[gp.Wall((0, 0, -D / 2), (0, 0, 1), contact=SHEAR)]
    )
    k = along_x([200.0, 1500.0, np.pi / D])
    sw = elastic.surface_waves(k)
    w = rigid.omega(k)
    for i in range(len(k)):
        expected = w[i][w[i] > 1e-6 * w[i].max()]
        roots = sw.omega[i, : sw.count[i]]
        # every rigid-wall mode, and one more: the (very fast) Rayleigh-like wave
        np.testing.assert_allclose(roots[:-1], expected, rtol=1e-6)
        assert roots[-1] == pytest.approx(huge.c_R * k[i, 0], rel=1e-3)


def vertical_oscillator_roots(s, k, m, area, k_n):
    """Roots in (0, c_t k) of Rayleigh's determinant with the oscillators' impedance,

        (w0^2 - w^2) R + m w^2 w0^2 alpha k_t^2 / (A mu) = 0,
        R = (2 k^2 - k_t^2)^2 - 4 k^2 alpha beta,

    (docs/substrates.md), by sign changes on a fine grid and brentq."""
    w0sq, mu = k_n / m, s.shear_modulus

    def f(w):
        kt2 = w**2 / s.c_t**2
        a, b = np.sqrt(k**2 - w**2 / s.c_l**2), np.sqrt(k**2 - kt2)
        R = (2 * k**2 - kt2) ** 2 - 4 * k**2 * a * b
        return (w0sq - w**2) * R + m * w**2 * w0sq * a * kt2 / (area * mu)

    grid = np.linspace(1e-4, 1 - 1e-11, 40001) * s.c_t * k
    v = f(grid)
    return [brentq(f, grid[i], grid[i + 1], xtol=1e-14) for i in np.flatnonzero(v[:-1] * v[1:] < 0)]


def test_vertical_oscillators_match_the_closed_form_dispersion_relation():
    c = crystal(SOFT, FRICTIONLESS, size=0.8)  # frictionless, beads apart
    assert c.contacts.n_undirected == 0
    m, area = float(c.mass[0]), D**2
    w0 = np.sqrt(FRICTIONLESS.k_n / m)
    kc = w0 / SOFT.c_R  # the crossing of the bare Rayleigh line with the resonance
    ks = kc * np.array([0.3, 0.8, 0.97, 1.0, 1.03, 1.2, 2.0, 6.0])
    sw = c.surface_waves(along_x(ks))
    found = 0
    for i, k in enumerate(ks):
        expected = vertical_oscillator_roots(SOFT, k, m, area, FRICTIONLESS.k_n)
        assert sw.count[i] == len(expected), (k, expected, sw.omega[i])
        np.testing.assert_allclose(sw.omega[i, : sw.count[i]], expected, rtol=1e-9)
        found += len(expected)
    assert found > len(ks)  # both branches of the avoided crossing appear
    # below the crossing the lower branch is Rayleigh-like, far above it the resonance
    assert sw.substrate[0, 0] > 0.9 and sw.omega[-1, 0] == pytest.approx(w0, rel=1e-2)
    np.testing.assert_allclose(sw.vertical[:, 0], 1, rtol=1e-9)


def test_energy_fractions_are_the_mass_derivative_of_the_roots():
    """Hellmann-Feynman on F(omega^2, rho) q = 0: d ln omega / d ln rho_beads is minus half
    the beads' share of the kinetic energy."""
    k = along_x([60.0])
    h = 1e-6
    base, up, down = (
        crystal(SOFT, SHEAR, density=RHO * f).surface_waves(k) for f in (1, 1 + h, 1 - h)
    )
    assert base.count[0] >= 3 and up.count[0] == base.count[0] == down.count[0]
    n = base.count[0]
    slope = (np.log(up.omega[0, :n]) - np.log(down.omega[0, :n])) / (np.log1p(h) - np.log1p(-h))
    np.testing.assert_allclose(slope, -(1 - base.substrate[0, :n]) / 2, atol=2e-6)
    assert np.ptp(base.substrate[0, :n]) > 0.1  # a mix of bead- and substrate-like waves


def rigid_gamma(bead_law):
    """Closed forms at Gamma on a rigid flat (docs/boundaries.md, square layer: S = 1 for
    an in-plane rotation axis, 4 r^2 k_s S): vertical sqrt(k_n^w/m) and the two sagittal
    horizontal-rotational resonances of [[k_s^w, -k_s^w r], [-k_s^w r, k_s^w r^2 + g_b^w
    + 4 r^2 k_s]] against diag(m, I)."""
    m = RHO * np.pi * D**3 / 6
    inertia, r = m * D**2 / 10, D / 2
    ks = SHEAR.k_s
    K = np.array([[ks, -ks * r], [-ks * r, ks * r**2 + SHEAR.g_b + 4 * r**2 * bead_law.k_s]])
    hr = np.sqrt(np.linalg.eigvalsh(K / np.sqrt(np.outer([m, inertia], [m, inertia]))))
    return np.sqrt(SHEAR.k_n / m), hr


def test_touching_beads_shift_the_horizontal_rotational_resonances_not_the_vertical():
    apart = gp.LinearContact(300e-9, 240e-9)  # bead-bead contacts of no consequence
    k = along_x([0.1, 20.0])  # c_t k below, then well above every resonance (k D = 0.02)
    for law in (apart, LAYER):
        sw = crystal(STIFF, SHEAR, bead_law=law).surface_waves(k)
        # below the resonances: substrate waves only, the first the bare Rayleigh wave (the
        # second a shear-horizontal wave the beads' mass binds just under c_t k)
        assert np.all(sw.substrate[0, : sw.count[0]] > 0.99)
        assert sw.omega[0, 0] == pytest.approx(STIFF.c_R * k[0, 0], rel=1e-3)
        # far above: the six resonances of the rigid wall (bead-like), then substrate waves
        roots, sub = sw.omega[1, : sw.count[1]], sw.substrate[1, : sw.count[1]]
        beads = roots[sub < 0.01]
        assert len(beads) == 6 and np.all(sub[6:] > 0.99)
        v, (rh, hr) = rigid_gamma(law)
        vertical = roots[np.argmax(sw.vertical[1, : sw.count[1]])]
        assert vertical == pytest.approx(v, rel=1e-3)
        for w in (rh, hr):  # each sagittal horizontal-rotational resonance is a root
            assert np.min(np.abs(beads / w - 1)) < 1e-3
        if law is apart:
            v0, rh0, hr0 = vertical, rh, hr
    assert vertical == pytest.approx(v0, rel=1e-3)  # the vertical one stays
    assert rh > 2 * rh0 and hr > 1.2 * hr0  # both horizontal-rotational ones move


@pytest.mark.parametrize("touching", [False, True])
def test_resonances_hybridise_with_the_rayleigh_wave_at_the_crossing(touching):
    """Where the bare Rayleigh line meets a sagittal resonance (both horizontal-rotational
    ones and the vertical), the Rayleigh wave splits into two mixed waves, one below and
    one above the resonance, that share the substrate's energy (two-level mixing: their
    substrate shares sum to about one)."""
    law = LAYER if touching else gp.LinearContact(300e-9, 240e-9)
    c = crystal(SOFT, SHEAR, bead_law=law)
    v, (rh, hr) = rigid_gamma(law)
    for w in (rh, v, hr):
        sw = c.surface_waves(along_x([w / SOFT.c_R]))
        roots, sub = sw.omega[0, : sw.count[0]], sw.substrate[0, : sw.count[0]]
        mixed = (sub > 0.2) & (sub < 0.8)
        assert mixed.sum() == 2, (w, roots, sub)
        low, high = roots[mixed]
        assert low < w < high
        assert sub[mixed].sum() == pytest.approx(1, abs=0.06)


def test_k_zero_has_no_bound_wave_and_the_shape_follows_k():
    c = crystal(SOFT, SHEAR)
    k = np.zeros((2, 3, 3))
    k[1, 2] = [100.0, 50.0, 0.0]
    sw = c.surface_waves(k)
    assert sw.count.shape == (2, 3) and sw.omega.shape[:2] == (2, 3)
    assert sw.count[0, 0] == 0 and np.all(np.isnan(sw.omega[0, 0]))
    assert sw.count[1, 2] > 0 and np.all(sw.omega[1, 2, : sw.count[1, 2]] < sw.sound_line[1, 2])


def test_response_has_a_pole_on_each_bound_wave_and_is_passive():
    c = crystal(SOFT, SHEAR)
    k = along_x([60.0])
    w = np.linspace(0.05, 2.0, 400) * SOFT.c_t * 60.0  # bound and leaky
    assert np.all(c.surface_response(k, w, loss=1e-3).spectral > 0)
    sw = c.surface_waves(k)
    moving = sw.omega[0, : sw.count[0]][sw.substrate[0, : sw.count[0]] > 1e-3]
    assert len(moving) >= 3
    for wr in moving:
        on, off = (
            np.linalg.norm(c.surface_response(k, [x], loss=1e-7).green[0, 0])
            for x in (wr, 1.02 * wr)
        )
        assert on > 1e3 * off
    # above the sound line the lossless response is finite (radiation) and positive
    above = c.surface_response(k, w[w > 1.1 * SOFT.c_t * 60.0], loss=0.0).spectral
    assert np.all(np.isfinite(above)) and np.all(above > 0)
    # with vanishing loss the loaded compliance is Hermitian below the sound line
    G = c.surface_response(k, [0.5 * SOFT.c_t * 60.0], loss=0.0).green[0, 0]
    np.testing.assert_allclose(G, G.conj().T, atol=1e-10 * np.abs(G).max())


def test_bad_input():
    with pytest.raises(gp.GranphonError, match="exactly one wall"):
        gp.GranularCrystal(
            monolayer("square", D, RHO), LAYER, walls=[gp.Wall((0, 0, -D / 2), (0, 0, 1))]
        ).surface_waves([[1.0, 0, 0]])
    tilted = gp.Wall((0, -D / 2, 0), (0, 1, 0), substrate=SOFT)  # a wall across the layer
    with pytest.raises(gp.GranphonError, match="plane of the monolayer"):
        gp.GranularCrystal(monolayer("square", D, RHO), LAYER, walls=[tilted])
    with pytest.raises(gp.GranphonError, match="monolayer or slab"):
        gp.GranularCrystal(
            gp.fcc(D, RHO), LAYER, walls=[gp.Wall((0, 0, -D / 2), (0, 0, 1), substrate=SOFT)]
        )
    c = crystal(SOFT, SHEAR)
    with pytest.raises(gp.GranphonError, match="periodic directions"):
        c.surface_waves([[0, 0, 1.0]])
    with pytest.raises(gp.GranphonError, match="omega"):
        c.surface_response([[1.0, 0, 0]], [-1.0])
    with pytest.raises(gp.GranphonError, match="loss"):
        c.surface_response([[1.0, 0, 0]], [1.0], loss=-1)


def test_hertz_mindlin_takes_the_substrate_as_partner():
    law = gp.HertzMindlin(73e9, 0.17, 1e-7)
    soft = gp.ElasticHalfSpace(1e9, 0.4, 1000.0)
    c = gp.GranularCrystal(
        monolayer("square", D, RHO), law, walls=[gp.Wall((0, 0, -D / 2), (0, 0, 1), substrate=soft)]
    )
    E_star = 1 / ((1 - 0.17**2) / 73e9 + (1 - 0.4**2) / 1e9)
    np.testing.assert_allclose(c.wall_contacts.k_n, np.cbrt(6 * 1e-7 * E_star**2 * D / 2))
