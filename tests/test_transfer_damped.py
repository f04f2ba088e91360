"""complex_k and transmission with dashpots (granphon.damping), against independent
routes: the temporal decay rates of ``crystal.complex_omega`` (a different eigenproblem:
complex omega at real k) and the energy balance."""

import numpy as np
import pytest
from conftest import KN, KS, A

import granphon as gp
from granphon.analytic.discrete import DiscreteFCC

ETA = 2e-3  # N s/m: quality factors ~ 1e3 ... 1e4 on the paper's glass beads


@pytest.fixture(scope="module")
def pair():
    g_b, g_t = KN * A**2 / 10, KS * A**2 / 10
    lossless = gp.paper_crystal(g_b, g_t)
    law = gp.LinearContact(
        KN, KS, g_b, g_t, eta_n=ETA, eta_s=ETA, eta_b=ETA * A**2 / 10, eta_t=ETA * A**2 / 10
    )
    return lossless, gp.GranularCrystal(lossless.atoms, law)


def test_light_damping_attenuation_is_decay_rate_over_group_velocity(pair):
    """A weakly damped wave at real omega attenuates by Im k = gamma / v_g (first order
    in the dashpots), gamma = -Im omega of complex_omega at the lossless real k."""
    lossless, damped = pair
    w_L = DiscreteFCC.from_crystal(lossless).cutoffs()["L"]
    omega = np.array([0.15, 0.4, 0.7, 1.6]) * w_L
    ref = lossless.complex_k(omega)
    got = damped.complex_k(omega)
    checked = 0
    for i, w in enumerate(omega):
        real = ref.propagating[i] & ref.forward[i]
        for k0, vg in zip(ref.k[i, real].real, ref.group_velocity[i, real], strict=True):
            modes = damped.complex_omega(np.array([[k0, 0.0, 0.0]]))
            j = np.argmin(np.abs(modes.omega[0].real - w))
            expected = k0 + 1j * modes.decay_rate[0, j] / vg
            near = got.k[i, np.argmin(np.abs(got.k[i] - expected))]
            assert abs(near.real - k0) < 1e-4 * abs(k0)  # Re k shifts at second order
            assert abs(near.imag - expected.imag) < 1e-3 * expected.imag, (w / w_L, near, expected)
            checked += 1
    assert checked >= 8
    assert not np.any(got.propagating)  # every wave is attenuated


@pytest.mark.parametrize("leads", ["rigid-free", "rigid-absorbing", "semi-infinite"])
@pytest.mark.parametrize("excitation", ["L", "T", "R"])
def test_energy_balance_with_dashpots(pair, leads, excitation):
    _, damped = pair
    w_L = DiscreteFCC.from_crystal(pair[0]).cutoffs()["L"]
    w = np.linspace(0.03, 2.4, 120) * w_L
    t = gp.transmission(damped, (1, 0, 0), 8, w, excitation, leads)
    ref = np.abs(t.power_in).max()
    np.testing.assert_allclose(
        t.power_in, t.power_out + t.power_dissipated, rtol=0, atol=1e-8 * ref
    )
    assert np.all(t.power_dissipated >= -1e-12 * ref) and t.power_dissipated.max() > 1e-6 * ref
    r = gp.transmission(damped, (1, 0, 0), 8, w, excitation, leads, method="rgf")
    big = t.transmission > 1e-20
    np.testing.assert_allclose(r.transmission[big], t.transmission[big], rtol=1e-8)


def test_damped_sample_between_lossless_leads(pair):
    """Semi-infinite lossless leads around a damped sample: T = exp(-2 Im k h (N - 1)) up
    to the tiny reflection at the lossless-lossy interfaces (second order).  The
    contacts with the leads are lossless, so N layers hold N - 1 lossy sets of
    inter-layer contacts (the in-plane ones do not work in an L wave at normal
    incidence)."""
    lossless, damped = pair
    w_L = DiscreteFCC.from_crystal(lossless).cutoffs()["L"]
    omega = np.array([0.2, 0.5, 0.8]) * w_L
    cb = damped.complex_k(omega)
    L = np.argmax(cb.longitudinal * cb.translational * cb.forward, axis=1)
    decay = np.take_along_axis(cb.decay_per_layer, L[:, None], 1)[:, 0]
    for N in (10, 40):
        T = gp.transmission(damped, (1, 0, 0), N, omega, "L", "semi-infinite").transmission
        np.testing.assert_allclose(T, np.exp(-2 * decay * (N - 1)), rtol=1e-4)
