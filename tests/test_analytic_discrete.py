"""The closed forms of Sec. III (granphon.analytic.discrete) against the general solver.

Every expected value comes from ``GranularCrystal.omega`` / ``.modes`` (numerical
eigenvalues of the 6x6 dynamical matrix built from the contact law), never from the
printed formulas.  Branches are identified by eigenvector character: L is pure ``u_x``,
R pure ``w_x``, TR/RT live in ``{u_y, u_z, w_y, w_z}``; inside that subspace the TR
branch is the one connected (by eigenvector overlap) to the translational mode at Gamma.
"""

import numpy as np
import pytest
from conftest import KN, KS, RHO, A
from hypothesis import given, settings
from hypothesis import strategies as st

import granphon
from granphon import GranphonError, GranularCrystal, LinearContact, fcc
from granphon.analytic.discrete import DiscreteFCC

KX_X = np.pi * np.sqrt(2) / A  # X point, kappa = pi/2 (rad/m)

#: The paper's three cases: frictional, Fig. figdiscretedispersionCOH (a) and (b).
CASES = {
    "frictional": (0.0, 0.0),
    "rolling_a": (KN * A**2 / 10, KS * A**2 / 10),
    "rolling_b": (KN * A**2, KS * A**2),
}


@pytest.fixture(scope="module", params=list(CASES))
def crystal(request):
    return granphon.paper_crystal(*CASES[request.param])


def numerical_branches(crystal, kx):
    """Numerical omega (rad/s) of L, R, TR, RT at ``k = (kx, 0, 0)`` by eigenvector
    character; TR and RT arrays have shape (N, 2) (the two degenerate polarisations)."""
    kx = np.asarray(kx, float)
    k = np.stack([kx, 0 * kx, 0 * kx], axis=-1)
    modes = crystal.modes(k, direction=[1.0, 0.0, 0.0])
    p = np.abs(modes.eigenvectors) ** 2  # (N, 6, 6): dof, mode
    weight = {"L": p[:, 0], "R": p[:, 3], "pair": p[:, [1, 2, 4, 5]].sum(axis=1)}
    out = {}
    for name in ("L", "R"):
        sel = weight[name] > 0.999
        assert np.all(sel.sum(axis=1) == 1), f"no unique pure {name} mode"
        out[name] = modes.omega[sel]
        assert np.all(modes.labels[sel] == name)
    sel = weight["pair"] > 0.999
    assert np.all(sel.sum(axis=1) == 4)
    pair_omega = modes.omega[sel].reshape(len(kx), 4)  # ascending (omega is sorted)
    pair_vecs = np.moveaxis(modes.eigenvectors, -1, 1)[sel].reshape(len(kx), 4, 6)
    out["TR"], out["RT"] = pair_omega[:, :2], pair_omega[:, 2:]
    out["pair_vectors"] = pair_vecs
    out["labels"] = modes.labels[sel].reshape(len(kx), 4)
    return out


def close(closed, numeric, scale):
    """Agreement to round-off: numerical omega near zero carries sqrt(eps) * scale."""
    closed = np.broadcast_to(closed, np.shape(numeric))
    np.testing.assert_allclose(closed, numeric, rtol=1e-9, atol=1e-7 * scale)


def assert_closed_forms_match(model, crystal, kx):
    """All four closed forms of ``model`` equal the numerical branches at ``kx``."""
    num = numerical_branches(crystal, kx)
    scale = num["RT"].max()
    for name, w in model.dispersion(kx).items():
        close(w[:, None] if name in ("TR", "RT") else w, num[name], scale)


def gamma_x(n=61):
    return np.linspace(0.0, KX_X, n)


# --- closed forms along Gamma-X ---------------------------------------------------------
def test_closed_forms_match_numerics_along_gamma_x(crystal):
    assert_closed_forms_match(DiscreteFCC.from_crystal(crystal), crystal, gamma_x()[1:])


def test_tr_branch_is_the_one_connected_to_the_gamma_translation(crystal):
    """The minus sign of eqdispcohRTTR follows the branch that starts translational:
    tracked by eigenvector overlap from near Gamma to X it stays the lower pair."""
    kx = gamma_x(401)[1:]
    num = numerical_branches(crystal, kx)
    assert np.all(num["labels"][0, :2] == "TR") and np.all(num["labels"][0, 2:] == "RT")
    v = num["pair_vectors"]
    # overlap of the lower (TR) 2-dim subspace at step i with the lower one at step i+1
    ov = np.abs(np.einsum("nad,nbd->nab", v[:-1, :2].conj(), v[1:, :2])) ** 2
    assert np.all(ov.sum(axis=(1, 2)) > 2 - 1e-3)
    assert np.all(num["RT"][:, 0] - num["TR"][:, 1] > 0)  # the two branches never touch


def test_x_point_character_follows_the_discrimination_rule(crystal):
    """eqcutoffRTTR1 is a pure rotation w_z, eqcutoffRTTR2 a pure translation u_y; the
    larger one ends the RT branch (paper's rule after eqcutoffRTTR2)."""
    model = DiscreteFCC.from_crystal(crystal)
    num = numerical_branches(crystal, [KX_X])
    rt_label = num["labels"][0, 3]
    assert rt_label == ("TR" if model.rt_is_translational_at_x else "RT")
    c = model.cutoffs()
    close(c["RT"], num["RT"][0], c["RT"])
    close(c["TR"], num["TR"][0], c["RT"])
    close(c["L"], num["L"][0], c["RT"])
    close(c["R"], num["R"][0], c["RT"])


def test_frictional_rt_branch_ends_translational_and_rolling_cases_do_not():
    models = {name: DiscreteFCC.from_density(A, RHO, KN, KS, *g) for name, g in CASES.items()}
    assert models["frictional"].rt_is_translational_at_x
    assert not models["rolling_a"].rt_is_translational_at_x
    assert not models["rolling_b"].rt_is_translational_at_x


def test_gamma_has_three_rigid_translations_and_rotations_at_sqrt_40ks_over_m(crystal):
    w = crystal.omega(np.zeros(3))
    model = DiscreteFCC.from_crystal(crystal)
    g = model.gamma_frequencies()
    np.testing.assert_allclose(w[:3], 0.0, atol=1e-6 * w[-1])
    np.testing.assert_allclose(w[3:], g["RT"], rtol=1e-12)
    assert g["R"] == g["RT"]


def test_rt_and_r_cutoffs_below_gamma_in_case_a_above_in_case_b():
    """Sec. III, text after eqdispdiscRCOH, from numerics at Gamma and X."""
    for case, below in (("rolling_a", True), ("rolling_b", False)):
        c = granphon.paper_crystal(*CASES[case])
        nx, w_gamma = numerical_branches(c, [KX_X]), c.omega(np.zeros(3))[-1]
        for name in ("R", "RT"):
            assert (np.max(nx[name]) < w_gamma) == below, (case, name)


def test_rolling_resistance_leaves_L_and_gamma_rotations_unchanged():
    """Sec. III: L of the rolling/twisting case "identical to eqdispnormal"; and
    eqcutoffkzerocoh does not depend on g_b, g_t."""
    kx = gamma_x(21)[1:]
    base = numerical_branches(granphon.paper_crystal(), kx)
    for g in (CASES["rolling_a"], CASES["rolling_b"]):
        c = granphon.paper_crystal(*g)
        np.testing.assert_allclose(numerical_branches(c, kx)["L"], base["L"], rtol=1e-12)
        w0 = granphon.paper_crystal().omega(np.zeros(3))
        close(c.omega(np.zeros(3)), w0, w0.max())


def test_r_mode_is_almost_flat_in_rolling_case_a():
    """Caption of figSimCoh: "the R mode is very slowly propagating (almost flat)"."""
    kx = gamma_x(41)[1:]
    spread = {}
    for case in ("frictional", "rolling_a"):
        w = numerical_branches(granphon.paper_crystal(*CASES[case]), kx)["R"]
        spread[case] = (w.max() - w.min()) / w.max()
    assert spread["rolling_a"] < 0.05 < 0.25 < spread["frictional"]


def test_frictional_normalised_dispersion_depends_only_on_shear_ratio():
    """Sec. III: omega / omega_L^c versus kappa depends only on Delta_K = k_s / k_n."""
    kappa = np.linspace(0.05, np.pi / 2, 12)
    curves = []
    for a, rho, k_n in ((A, RHO, KN), (5e-3, 7800.0, 3e6)):
        c = GranularCrystal(fcc(a, rho), LinearContact(k_n, 0.8 * k_n))
        kx = kappa * 2 * np.sqrt(2) / a
        w = c.omega(np.stack([kx, 0 * kx, 0 * kx], 1))
        curves.append(w / w.max())
    np.testing.assert_allclose(curves[0], curves[1], rtol=1e-9)


# --- long wavelength: coefficients fitted from the numerics --------------------------------
def _fit(kx, omega, powers):
    coef, *_ = np.linalg.lstsq(kx[:, None] ** np.array(powers)[None, :], omega, rcond=None)
    return coef


def test_long_wave_coefficients_equal_fits_of_the_numerical_branches(crystal):
    kx = np.linspace(0.01, 0.15, 25) / A
    num = numerical_branches(crystal, kx)
    lw = DiscreteFCC.from_crystal(crystal).long_wave()
    odd, even = [1, 3, 5, 7], [0, 2, 4, 6]
    np.testing.assert_allclose(_fit(kx, num["L"], odd)[0], lw.c_L, rtol=1e-7)
    np.testing.assert_allclose(_fit(kx, num["TR"][:, 0], odd)[0], lw.c_TR, rtol=1e-7)
    for name, w0, beta in (("RT", lw.omega_RT0, lw.beta_RT), ("R", lw.omega_R0, lw.beta_R)):
        c = _fit(kx, num[name].reshape(len(kx), -1)[:, 0], even)
        np.testing.assert_allclose(c[0], w0, rtol=1e-9)
        np.testing.assert_allclose(c[1] / c[0], beta, rtol=1e-5, atol=1e-6 * A**2)


def test_long_wave_approximations_converge_quadratically_or_better(crystal):
    """The approximation error of each branch falls at least like k_x^3 (L, TR:
    relative error ~ k^2; RT, R: relative error ~ k^4)."""
    model = DiscreteFCC.from_crystal(crystal)
    k1, k2 = 0.02 / A, 0.04 / A
    n = numerical_branches(crystal, [k1, k2])
    approx = model.long_wave_dispersion(np.array([k1, k2]))
    for name, order in (("L", 2), ("TR", 2), ("RT", 4), ("R", 4)):
        err = np.abs(approx[name] / n[name].reshape(2, -1)[:, 0] - 1)
        assert err[1] / err[0] == pytest.approx(2.0**order, rel=0.05), name


def test_rotational_stiffness_enters_as_g_over_a_squared():
    """Dimensions: scaling a -> 2a, g -> 4g, k_x -> k_x/2 at fixed m, k_n, k_s leaves
    every numerical frequency unchanged, so the g-terms of eqdispdiscRTCOH and
    eqdispdiscRCOH must appear as g k_x^2 / k_s (as printed) or g / a^2."""
    g_b, g_t = CASES["rolling_a"]
    kx = np.array([[0.3 / A, 0, 0], [2.0 / A, 0, 0]])
    c1 = GranularCrystal(fcc(A, RHO), LinearContact(KN, KS, g_b, g_t))
    c2 = GranularCrystal(fcc(2 * A, RHO / 8), LinearContact(KN, KS, 4 * g_b, 4 * g_t))
    np.testing.assert_allclose(c1.omega(kx), c2.omega(kx / 2), rtol=1e-10)
    m1, m2 = DiscreteFCC.from_crystal(c1).long_wave(), DiscreteFCC.from_crystal(c2).long_wave()
    np.testing.assert_allclose(m2.beta_RT, 4 * m1.beta_RT, rtol=1e-12)
    np.testing.assert_allclose(m2.beta_R, 4 * m1.beta_R, rtol=1e-12)


# --- the printed forms, transcribed as the thing under test (not as truth) ----------------
def test_printed_tr_rt_expanded_radicands_match_numerics(crystal):
    """eqdispcohRTTR and the frictional TR/RT equation, as printed, are correct."""
    g_b, g_t = crystal.contacts.g_b[0], crystal.contacts.g_t[0]
    kx = gamma_x(31)[1:]
    kap = kx * A / (2 * np.sqrt(2))
    m = crystal.mass[0]
    s, c = np.sin(kap), np.cos(kap)
    kn, ks, a = KN, KS, A
    half = ((60 * g_b + 20 * g_t) / a**2 + 2 * kn) * s**2 + 9 * ks * c**2 + 11 * ks
    rad = (
        4
        * (
            (900 * g_b**2 + 100 * g_t**2) / a**4
            + kn**2
            - 60 * kn * g_b / a**2
            + 600 * g_t * g_b / a**4
            - 20 * kn * g_t / a**2
        )
        * s**4
        + ks * ((630 * g_b + 210 * g_t) / a**2 - 21 * kn) * np.sin(2 * kap) ** 2
        + 4 * ks * (kn - (30 * g_b + 10 * g_t) / a**2) * s**2
        + ks**2 / 4 * (121 * np.cos(2 * kap) ** 2 + 798 * np.cos(2 * kap) + 681)
    )
    num = numerical_branches(crystal, kx)
    scale = num["RT"].max()
    close(np.sqrt((half + np.sqrt(rad)) / m), num["RT"][:, 0], scale)
    close(np.sqrt(np.clip(half - np.sqrt(rad), 0, None) / m), num["TR"][:, 0], scale)
    if g_b == 0 and g_t == 0:
        rad_f = (
            4 * kn**2 * s**4
            + c**2 * (399 * ks**2 - 4 * kn * ks)
            - np.sin(2 * kap) ** 2 * (121 * ks**2 / 4 + 21 * kn * ks)
            + ks**2
            + 4 * kn * ks
        )
        close(np.sqrt((half + np.sqrt(rad_f)) / m), num["RT"][:, 0], scale)


def test_printed_cutoff_L_constant_42_is_a_typo_48_is_right():
    """eqcutoffL: 8/m_b = 48/(pi rho_b a^3), not 42 (m_b = pi rho_b a^3 / 6)."""
    c = granphon.paper_crystal()
    w_x = numerical_branches(c, [KX_X])["L"][0]
    printed = np.sqrt(42 * (KS + KN) / (np.pi * RHO * A**3))
    corrected = np.sqrt(48 * (KS + KN) / (np.pi * RHO * A**3))
    assert abs(printed / w_x - 1) > 0.06
    np.testing.assert_allclose(corrected, w_x, rtol=1e-12)


def test_printed_pi_rho_a3_forms_other_than_eqcutoffL_match_numerics():
    """eqcutoffR, eqcutoffRTTR1, eqcutoffRTTR2, eqcutoffkzerocoh in their pi rho_b a^3 forms."""
    for g_b, g_t in CASES.values():
        c = granphon.paper_crystal(g_b, g_t)
        nx = numerical_branches(c, [KX_X])
        v = np.pi * RHO * A**3
        r = np.sqrt(120 * (KS + 4 * (g_t + g_b) / A**2) / v)
        rttr1 = np.sqrt(60 * (KS + (12 * g_b + 4 * g_t) / A**2) / v)
        rttr2 = 2 * np.sqrt(6 * (KN + 3 * KS) / v)
        np.testing.assert_allclose(r, nx["R"][0], rtol=1e-12)
        np.testing.assert_allclose(
            sorted([rttr1, rttr2]), [nx["TR"][0, 0], nx["RT"][0, 0]], rtol=1e-12
        )
        np.testing.assert_allclose(np.sqrt(240 * KS / v), c.omega(np.zeros(3))[-1], rtol=1e-12)


def test_rt_equals_its_gamma_value_at_x_when_ks_is_kn_over_7():
    """Sec. III frictional remark: omega_RT(0) = omega_RT(pi/2) iff K_S = K_N / 7."""
    c = GranularCrystal(fcc(A, RHO), LinearContact(7.0, 1.0))
    n = numerical_branches(c, [KX_X, 0.5 * KX_X])
    w_gamma = c.omega(np.zeros(3))[-1]  # the three rotations at Gamma
    np.testing.assert_allclose(n["RT"][0], w_gamma, rtol=1e-9)
    assert abs(n["RT"][1, 0] / w_gamma - 1) > 1e-3  # not constant in between


# --- random stiffness -------------------------------------------------------------------
@settings(max_examples=8, deadline=None)
@given(
    a=st.floats(1e-4, 1e-2),
    rho=st.floats(500.0, 8000.0),
    k_n=st.floats(1e3, 1e7),
    ratio=st.floats(0.02, 2.0),
    gb=st.floats(0.0, 2.0),
    gt=st.floats(0.0, 2.0),
    kappa=st.lists(st.floats(0.01, np.pi / 2), min_size=3, max_size=3),
)
def test_closed_forms_match_numerics_for_random_stiffness(a, rho, k_n, ratio, gb, gt, kappa):
    k_s = ratio * k_n
    c = GranularCrystal(fcc(a, rho), LinearContact(k_n, k_s, gb * k_n * a**2, gt * k_s * a**2))
    kx = np.array(kappa) * 2 * np.sqrt(2) / a
    assert_closed_forms_match(DiscreteFCC.from_crystal(c), c, kx)


# --- construction and bad input ---------------------------------------------------------
def test_cubic_orientation_gives_the_same_closed_forms_as_layers():
    law = LinearContact(KN, KS, *CASES["rolling_a"])
    cub = GranularCrystal(fcc(A, RHO, orientation="cubic"), law)
    lay = GranularCrystal(fcc(A, RHO), law)
    assert DiscreteFCC.from_crystal(cub) == DiscreteFCC.from_crystal(lay)
    kx = gamma_x(9)
    k = np.stack([kx, 0 * kx, 0 * kx], 1)
    close(cub.omega(k), lay.omega(k), lay.omega(k).max())


def test_from_density_uses_bead_mass_pi_rho_a3_over_6():
    model = DiscreteFCC.from_density(A, RHO, KN, KS)
    assert model.mass == pytest.approx(granphon.paper_crystal().mass[0], rel=1e-14)


@pytest.mark.parametrize("packing", [granphon.bcc, granphon.sc, granphon.hcp])
def test_from_crystal_rejects_other_packings(packing):
    c = GranularCrystal(packing(A, RHO), LinearContact(KN, KS))
    with pytest.raises(GranphonError, match="fcc"):
        DiscreteFCC.from_crystal(c)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(diameter=-1.0),
        dict(diameter=np.nan),
        dict(mass=0.0),
        dict(k_n=-1.0),
        dict(k_s=np.nan),
        dict(g_b=-1e-3),
        dict(g_t=np.inf),
        dict(mass="heavy"),
    ],
)
def test_bad_parameters_raise_granphon_error(kwargs):
    base = dict(diameter=A, mass=1e-5, k_n=KN, k_s=KS, g_b=0.0, g_t=0.0)
    with pytest.raises(GranphonError):
        DiscreteFCC(**{**base, **kwargs})


@pytest.mark.parametrize("kx", [np.nan, [1.0, np.inf], "abc"])
def test_bad_wavenumber_raises_granphon_error(kx):
    with pytest.raises(GranphonError, match="k_x"):
        DiscreteFCC.from_density(A, RHO, KN, KS).omega_L(kx)


def test_long_wave_without_shear_stiffness_raises():
    with pytest.raises(GranphonError, match="k_s"):
        DiscreteFCC.from_density(A, RHO, KN, 0.0).long_wave()
