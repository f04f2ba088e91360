"""Transmission through N layers (granphon.transmission) against independent routes.

* the block Thomas solve, the recursive Green's function and scipy.sparse's LU of the
  assembled stack agree;
* the lead's self-energy solves its Dyson equation ``S = -P_1 (P_0 + S)^-1 P_-1``;
* energy balance: lossless, the power into the sample leaves through the lead (or
  nothing enters a free sample);
* a rigid drive on a sample ending in a semi-infinite crystal launches the crystal's
  forward Bloch wave, ``q_N = lambda^N q_0``: T = 1 in a pass band and, above the L
  cut-off of FCC x, T = exp(-4 N arccosh(omega / omega_L)) (closed form continued to
  complex k, :mod:`granphon.analytic.discrete`);
* semi-infinite leads around a lossless sample: T = 1 where the excitation's branch
  propagates, 0 where it does not (the closed-form cut-off);
* in gaps, the slope of log T(N) equals -2 Im k h from complex_k (free end too).
"""

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from conftest import KN, KS, A

import granphon as gp
from granphon.analytic.discrete import DiscreteFCC
from granphon.layers import layer_blocks
from granphon.leads import lead_modes
from granphon.transfer import scaled_polynomial
from granphon.transmission import solve_stack, stack_system


@pytest.fixture(scope="module")
def fcc():
    return gp.paper_crystal(KN * A**2 / 10, KS * A**2 / 10)


@pytest.fixture(scope="module")
def w_L(fcc):
    return DiscreteFCC.from_crystal(fcc).cutoffs()["L"]


@pytest.mark.parametrize("leads", ["rigid-free", "rigid-absorbing", "semi-infinite"])
@pytest.mark.parametrize("excitation", ["L", "T", "R"])
def test_stack_and_recursive_greens_function_agree(fcc, w_L, leads, excitation):
    w = np.linspace(0.03, 2.4, 120) * w_L
    a = gp.transmission(fcc, (1, 0, 0), 12, w, excitation, leads)
    b = gp.transmission(fcc, (1, 0, 0), 12, w, excitation, leads, method="rgf")
    scale = np.abs(a.far_face).max(axis=1, keepdims=True)
    np.testing.assert_allclose(b.far_face, a.far_face, rtol=0, atol=1e-8 * scale.max())
    big = a.transmission > 1e-20
    np.testing.assert_allclose(b.transmission[big], a.transmission[big], rtol=1e-8)


@pytest.mark.parametrize("leads", ["rigid-free", "rigid-absorbing", "semi-infinite"])
def test_thomas_equals_sparse_lu(fcc, w_L, leads):
    w = np.array([0.3, 0.9, 1.4]) * w_L
    layers = layer_blocks(fcc, (1, 0, 0), nearest=True)
    e = layers.polarisation("T")
    system = stack_system(layers, w, 7, leads, e)
    q = solve_stack(system)
    for i in range(len(w)):
        rhs = np.zeros(7 * layers.size, complex)
        rhs[: layers.size] = system.rhs[i]
        ref = spla.spsolve(system.matrix(i), rhs).reshape(7, -1)
        np.testing.assert_allclose(q[:, i], ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_one_layer(fcc, w_L):
    w = np.array([0.3, 0.6, 1.5]) * w_L  # (resonance at w_L / 2)
    a = gp.transmission(fcc, (1, 0, 0), 1, w, "L", "rigid-free")
    b = gp.transmission(fcc, (1, 0, 0), 1, w, "L", "rigid-free", method="rgf")
    np.testing.assert_allclose(a.transmission, b.transmission, rtol=1e-10)
    # one free layer on a plate, L: m u'' = -k (u - u_0) with the 4 contacts to the plate
    # at 45 degrees to x: k = 4 (k_n cos^2 + k_s sin^2) = 2 (k_n + k_s)
    k_eff = 2 * (KN + KS)
    m = fcc.mass[0]
    np.testing.assert_allclose(a.transmission, (k_eff / (k_eff - m * w**2)) ** 2, rtol=1e-10)


def test_lead_self_energy_solves_its_dyson_equation(fcc, w_L):
    w = np.linspace(0.05, 2.5, 50) * w_L
    layers = layer_blocks(fcc, (1, 0, 0), [0, 0.4 / A, 0.1 / A], nearest=True)
    P, scale = scaled_polynomial(layers, w, lossless=True)
    lead = lead_modes(layers, P, w, scale)
    S = lead.sigma_right
    residual = S + P[:, 2] @ np.linalg.solve(P[:, 1] + S, P[:, 0])
    assert np.abs(residual).max() < 1e-10 * np.abs(P).max()
    SL = lead.sigma_left
    residual = SL + P[:, 0] @ np.linalg.solve(P[:, 1] + SL, P[:, 2])
    assert np.abs(residual).max() < 1e-10 * np.abs(P).max()


@pytest.mark.parametrize("excitation", ["L", "T", "R", [0.3, 0.1, -0.2, 40.0, 0, 12.0]])
def test_energy_balance_lossless(fcc, w_L, excitation):
    w = np.linspace(0.03, 2.4, 100) * w_L
    for leads in ("rigid-absorbing", "semi-infinite", "rigid-free"):
        t = gp.transmission(fcc, (1, 0, 0), 9, w, excitation, leads)
        ref = np.abs(t.power_in).max()
        if leads == "rigid-free":
            ref = 0.5 * w * np.abs(t.near_face).max() ** 2 * KN  # power scale for unit drive
            assert np.all(np.abs(t.power_in) < 1e-8 * ref)
            continue
        assert np.all(t.power_out >= -1e-10 * ref)  # the lead only absorbs
        np.testing.assert_allclose(t.power_in, t.power_out, rtol=0, atol=1e-8 * ref)
        np.testing.assert_allclose(t.power_dissipated, 0, atol=1e-14 * ref)


def test_matched_end_launches_the_bloch_wave(fcc, w_L):
    ratio = np.array([0.2, 0.6, 0.95, 1.02, 1.2, 1.6])
    for N in (3, 10):
        t = gp.transmission(fcc, (1, 0, 0), N, ratio * w_L, "L", "rigid-absorbing")
        expected = np.where(ratio < 1, 1.0, np.exp(-4 * N * np.arccosh(np.maximum(ratio, 1))))
        np.testing.assert_allclose(t.transmission, expected, rtol=1e-8)


def test_semi_infinite_lossless_sample_is_transparent(fcc, w_L):
    ratio = np.array([0.1, 0.5, 0.9, 0.99, 1.01, 1.3, 2.0])
    t = gp.transmission(fcc, (1, 0, 0), 15, ratio * w_L, "L", "semi-infinite")
    np.testing.assert_allclose(t.transmission, np.where(ratio < 1, 1.0, 0.0), atol=1e-9)
    assert np.all(np.isnan(gp.transmission(fcc, (1, 0, 0), 2, w_L, "L").power_incident))


@pytest.mark.parametrize("leads", ["rigid-free", "rigid-absorbing"])
def test_gap_decay_equals_complex_k(fcc, w_L, leads):
    """log T(N) vs N in gaps: above the L cut-off (L drive) and outside the R band
    (R drive); slope -2 Im k h of the least-decaying root of that polarisation."""
    w_R = fcc.omega(np.array([[0, 0, 0], [np.pi * np.sqrt(2) / A, 0, 0]]))  # R band edges
    cases = {"L": 1.05 * w_L, "R": 1.05 * np.max(w_R)}
    for excitation, w in cases.items():
        cb = fcc.complex_k(w)
        weight = (
            cb.longitudinal * cb.translational
            if excitation == "L"
            else cb.axial * (1 - cb.translational)
        )
        mine = (weight > 0.99) & cb.forward
        assert np.any(mine) and not np.any(mine & cb.propagating)
        decay = cb.decay_per_layer[mine].min()
        T = [
            gp.transmission(fcc, (1, 0, 0), N, w, excitation, leads).transmission[0]
            for N in (10, 14)
        ]
        slope = np.log(T[1] / T[0]) / 4
        np.testing.assert_allclose(slope, -2 * decay, rtol=1e-5)


@pytest.mark.parametrize(
    "direction, k_par, planes", [((0, 1, 0), None, 2), ((1, 0, 0), (0, 300.0, 100.0), 1)]
)
def test_grouped_planes_and_oblique_incidence(fcc, w_L, direction, k_par, planes):
    """Along y the neighbour two planes away makes a layer of two planes; at oblique
    incidence the blocks carry in-plane phases: flux is still conserved."""
    w = np.linspace(0.05, 2.4, 60) * w_L
    for leads in ("semi-infinite", "rigid-absorbing"):
        a = gp.transmission(fcc, direction, 6, w, "T", leads, k_par=k_par)
        b = gp.transmission(fcc, direction, 6, w, "T", leads, k_par=k_par, method="rgf")
        assert a.layers.planes == planes
        ref = np.abs(a.power_in).max()
        np.testing.assert_allclose(a.power_in, a.power_out, rtol=0, atol=1e-8 * ref)
        big = a.transmission > 1e-20
        np.testing.assert_allclose(b.transmission[big], a.transmission[big], rtol=1e-8)
    assert np.all(a.transmission[:, None] >= 0)


def test_resonant_partial_stacks_are_solved_by_pivoting(fcc, w_L):
    """At omega_L/2 two clamped layers resonate (omega_L sin(pi/6)): the second Thomas
    pivot is singular; the frequency goes to scipy.sparse's pivoting LU and the energy
    balance and both solvers still hold."""
    from granphon.blocksolve import solve_sparse

    frictional = gp.paper_crystal()
    w_L0 = DiscreteFCC.from_crystal(frictional).cutoffs()["L"]
    w = np.array([0.3, 0.5, 0.7]) * w_L0
    for leads in ("rigid-absorbing", "semi-infinite"):
        a = gp.transmission(frictional, (1, 0, 0), 10, w, "L", leads)
        b = gp.transmission(frictional, (1, 0, 0), 10, w, "L", leads, method="rgf")
        np.testing.assert_allclose(a.power_in, a.power_out, rtol=1e-10)
        np.testing.assert_allclose(a.transmission, 1.0, rtol=1e-10)
        np.testing.assert_allclose(b.transmission, 1.0, rtol=1e-10)
    layers = layer_blocks(frictional, (1, 0, 0), nearest=True)
    system = stack_system(layers, w, 10, "rigid-absorbing", layers.polarisation("L"))
    np.testing.assert_allclose(solve_stack(system), solve_sparse(system, [0, 1, 2]), atol=1e-12)


def test_exact_band_edges_stay_finite(fcc, w_L):
    """At the band edges (zero group velocity, two Bloch waves coalescing) every lead
    model gives finite T, both solvers agree and the energy balances."""
    cf = DiscreteFCC.from_crystal(fcc)
    cut, top = cf.cutoffs(), cf.gamma_frequencies()["R"]
    w = np.array([cut["L"], cut["R"], cut["RTTR1"], cut["RTTR2"], top, 0.4 * w_L])
    for leads in ("rigid-absorbing", "semi-infinite", "rigid-free"):
        for excitation in "LTR":
            a = gp.transmission(fcc, (1, 0, 0), 8, w, excitation, leads)
            b = gp.transmission(fcc, (1, 0, 0), 8, w, excitation, leads, method="rgf")
            assert np.all(np.isfinite(a.transmission)) and np.all(a.transmission >= 0)
            scale = 0.5 * w * KN * np.abs(a.near_face).max() ** 2  # W for this motion
            assert np.all(np.abs(a.power_in - a.power_out) < 1e-8 * scale)
            np.testing.assert_allclose(b.far_face, a.far_face, atol=1e-8 * np.abs(a.far_face).max())
