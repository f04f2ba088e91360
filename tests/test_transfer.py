"""Complex band structure (granphon.transfer.complex_k) against independent routes.

* the real roots lie on the band structure: ``crystal.omega(k_par + k d)`` (the
  dynamical matrix eigensolver) contains omega;
* the number of roots is 2 x (DOF per layer) minus the singular ones, counted by hand
  for a simple cubic crystal along x (one contact per neighbouring plane cannot twist
  it: ``w_x`` does not couple across planes without twisting stiffness);
* along the paper's FCC x every root -- propagating or evanescent, in every gap --
  is a root of the characteristic equation of the closed-form 6x6 blocks of
  :mod:`granphon.analytic.discrete` continued to complex ``kappa``: ``sin^2 kappa``
  solves ``omega^2 = 8 (k_n + k_s) s2 / m`` (L), the R equation, or the quadratic
  ``det([[A - w, iB], [-iB, C - w]]) = 0`` (TR/RT), each derived from the closed forms.
"""

import warnings

import numpy as np
import pytest
from conftest import KN, KS, RHO, A

import granphon as gp
from granphon.analytic.discrete import DiscreteFCC

CASES = {"frictional": (0.0, 0.0), "rolling_a": (KN * A**2 / 10, KS * A**2 / 10)}


@pytest.fixture(scope="module", params=list(CASES))
def fcc(request):
    return gp.paper_crystal(*CASES[request.param])


def _omega_grid(crystal, n=40):
    top = crystal.omega(np.array([[np.pi * np.sqrt(2) / A, 0, 0], [0, 0, 0]])).max()
    return np.linspace(0.01, 1.3, n) * top


def _check_real_roots(crystal, direction, omega, k_par=None):
    cb = crystal.complex_k(omega, direction, k_par)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    kp = np.zeros(3) if k_par is None else np.asarray(k_par, float)
    found = 0
    for i, w in enumerate(cb.omega):
        real = cb.k[i][cb.propagating[i]].real
        if not len(real):
            continue
        bands = crystal.omega(kp + real[:, None] * d)
        err = np.min(np.abs(bands - w), axis=1) / w
        assert np.all(err < 1e-8), (w, real, err)
        found += len(real)
    assert found > 0
    return cb


def test_real_roots_are_the_band_structure(fcc):
    _check_real_roots(fcc, (1, 0, 0), _omega_grid(fcc))


def test_real_roots_oblique_incidence_and_other_directions(fcc, hcp_crystal):
    kp = np.array([0.0, 0.37, -0.21]) / A
    _check_real_roots(fcc, (1, 0, 0), _omega_grid(fcc, 15), k_par=kp)
    cb = _check_real_roots(fcc, (0, 1, 0), _omega_grid(fcc, 10))
    # planes a/2 apart, the neighbour along y two planes away: one frictional contact,
    # whose force depends only on the 3 components of its contact-point displacement
    # (rolling and twisting springs make it full rank)
    singular = 0 if fcc.contacts.g_b[0] > 0 else 3
    assert cb.layers.reach == 2 and cb.k.shape[1] == 4 * 6 - 2 * singular
    slab = gp.GranularCrystal(gp.build.slab(gp.fcc(A, RHO), (0, 0, 1), 4), fcc.contact)
    _check_real_roots(slab, (1, 0, 0), _omega_grid(fcc, 8))  # in the plane of a slab
    cb = _check_real_roots(hcp_crystal, (0, 0, 1), _omega_grid(hcp_crystal, 15))
    # a primitive plane holds the A and B sub-layers (12 DOF); only B touches the next
    # plane's A: rank 6 of 12, as for a chain of 6-DOF sub-layers: 2 x 6 roots
    assert cb.k.shape[1] == 2 * 12 - 2 * 6


def test_root_count_with_a_singular_coupling():
    """Simple cubic along x: one contact per neighbouring plane.  A frictional contact
    couples only through its contact-point displacement u + D/2 x w (rank 3), a twisting
    spring adds w_x (rank 4), rolling springs w_y, w_z (rank 6); each missing rank is an
    infinite and a zero root."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gp.MechanismWarning)
        crystals = {
            12 - 2 * 3: gp.GranularCrystal(gp.sc(A, RHO), gp.LinearContact(KN, KS)),
            12 - 2 * 2: gp.GranularCrystal(gp.sc(A, RHO), gp.LinearContact(KN, KS, 0, KS * A**2)),
            12: gp.GranularCrystal(gp.sc(A, RHO), gp.LinearContact(KN, KS, KN * A**2, KS * A**2)),
        }
    w = np.linspace(0.1, 2.0, 7) * np.sqrt(KN / crystals[12].mass[0])
    for count, crystal in crystals.items():
        assert crystal.complex_k(w).k.shape == (7, count)
        _check_real_roots(crystal, (1, 0, 0), w)


def test_roots_pair_and_half_are_forward(fcc):
    cb = fcc.complex_k(_omega_grid(fcc, 25))
    n = cb.k.shape[1]
    assert np.all(cb.forward[:, : n // 2]) and not np.any(cb.forward[:, n // 2 :])
    ev = ~cb.propagating
    assert np.all(cb.k.imag[:, : n // 2][ev[:, : n // 2]] > 0)  # forward evanescent decay
    assert np.all(cb.group_velocity[cb.propagating & cb.forward] > 0)
    # inversion symmetry of FCC: the backward roots are minus the forward ones
    lam = cb.multiplier
    for i in range(len(cb.omega)):
        f, b = lam[i, : n // 2], lam[i, n // 2 :]
        dist = np.abs(f[:, None] - 1 / b[None, :])
        assert np.all(dist.min(axis=1) < 1e-8)
    np.testing.assert_allclose(cb.decay_length[ev], 1 / np.abs(cb.k.imag[ev]))
    assert "roots each" in repr(cb)


def _closed_form_s2(cf, w2):
    """sin^2 kappa of every branch at omega^2 = w2 (closed forms continued to complex
    kappa): L, R, and the two TR/RT roots of the 2x2 block's determinant."""
    m, ks, a = cf.mass, cf.k_s, cf.diameter
    s_L = w2 * m / (8 * (cf.k_n + ks))
    g = 80 * (cf.g_b + cf.g_t) / a**2
    s_R = (m * w2 - 40 * ks) / (g - 20 * ks)  # omega_R^2 m = 40 k_s + (g - 20 k_s) s2
    a1 = 4 * (cf.k_n + 3 * ks) / m
    c0 = 40 * ks / m
    c1 = ((120 * cf.g_b + 40 * cf.g_t) / a**2 - 30 * ks) / m
    b = 320 * ks**2 / m**2
    # (a1 s2 - w)(c0 + c1 s2 - w) - b s2 (1 - s2) = 0
    pair = np.roots([a1 * c1 + b, a1 * (c0 - w2) - w2 * c1 - b, -w2 * (c0 - w2)])
    return [s_L, s_R, *pair]


def test_fcc_x_roots_are_the_closed_form_continued_to_complex_k(fcc):
    cf = DiscreteFCC.from_crystal(fcc)
    omega = _omega_grid(fcc, 30)
    cb = fcc.complex_k(omega)
    s2 = np.sin(cb.k * cb.spacing / 2) ** 2  # kappa = k a / (2 sqrt 2) = k h / 2
    for i, w in enumerate(omega):
        expected = _closed_form_s2(cf, w**2)
        multiplicity = [2, 2, 4, 4]  # +-k; TR/RT twice degenerate (y and z)
        for value, count in zip(expected, multiplicity, strict=True):
            close = np.abs(s2[i] - value) < 1e-7 * max(1.0, abs(value))
            assert close.sum() == count, (w / cf.cutoffs()["L"], value, s2[i])


def test_decay_above_the_longitudinal_cutoff(fcc):
    """Above omega_L^c the L wave is evanescent with kappa = pi/2 + i arccosh(w / w_L)."""
    w_L = DiscreteFCC.from_crystal(fcc).cutoffs()["L"]
    ratio = np.array([1.01, 1.1, 1.5, 2.0])
    cb = fcc.complex_k(ratio * w_L)
    L = np.argmax(cb.longitudinal * cb.translational * cb.forward, axis=1)
    got = np.take_along_axis(cb.decay_per_layer, L[:, None], 1)[:, 0]
    np.testing.assert_allclose(got, 2 * np.arccosh(ratio), rtol=1e-9)
    re = np.take_along_axis(cb.k.real, L[:, None], 1)[:, 0] * cb.spacing
    np.testing.assert_allclose(re, np.pi, rtol=1e-9)  # the X point: alternating layers


def test_labels_of_the_propagating_roots(fcc):
    """Below the TR cut-off only L (one pair) and TR (two polarisations) propagate; the
    labels come from the layer amplitudes (u_x pure for L, (u_y, w_z) for TR)."""
    w_tr = DiscreteFCC.from_crystal(fcc).cutoffs()["TR"]
    cb = fcc.complex_k(np.array([0.2, 0.6]) * w_tr)
    for i in range(2):
        names, counts = np.unique(cb.labels[i][cb.propagating[i]], return_counts=True)
        assert dict(zip(names, counts, strict=True)) == {"L": 2, "TR": 4}
