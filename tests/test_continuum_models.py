"""Continuum models: closed forms along x, discrete long-wave limits in every direction."""

import warnings

import numpy as np
import pytest
from conftest import KN, KS, PAPER_LAW, RHO, A

import granphon as gp
from granphon.analytic.continuum import (
    cosserat_fcc_x,
    cosserat_tr_cutoff,
    enhanced_fcc_x,
    fcc_x_components,
    tr_rt_from_components,
)
from granphon.continuum import (
    MODELS,
    Classical,
    ContinuumInstabilityWarning,
    Cosserat,
    EnhancedMicropolar,
    SecondGradient,
    long_wavelength,
    model,
    tensors,
)

RHO_B = RHO
LAW = PAPER_LAW
CASES = {
    "frictional": (0.0, 0.0),
    "rolling": (KN * A**2 / 10, KS * A**2 / 10),
    "stiff-rolling": (KN * A**2, KS * A**2),
}


def crystal(lattice="fcc", g_b=0.0, g_t=0.0):
    return gp.GranularCrystal(gp.lattice(lattice, A, RHO_B), gp.LinearContact(KN, KS, g_b, g_t))


CRYSTALS = {name: crystal(name) for name in ("fcc", "bcc", "sc", "hcp")}
FCC_G = {case: crystal("fcc", *g) for case, g in CASES.items()}


def along_x(ka):
    k = np.zeros((len(ka), 3))
    k[:, 0] = np.asarray(ka) / A
    return k


def closed_form_sorted(d):
    return np.sort(np.stack([d["TR"], d["TR"], d["L"], d["RT"], d["RT"], d["R"]], 1), axis=1)


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize(
    "cls, form", [(Cosserat, cosserat_fcc_x), (EnhancedMicropolar, enhanced_fcc_x)]
)
def test_model_matches_its_corrected_closed_form_along_x(case, cls, form):
    ka = np.linspace(0.02, np.pi * np.sqrt(2), 40)  # Gamma to X
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ContinuumInstabilityWarning)
        omega = cls(FCC_G[case]).omega(along_x(ka))
    ref = closed_form_sorted(form(ka / A, KN, KS, A, RHO_B, *CASES[case]))
    np.testing.assert_allclose(omega, ref, rtol=1e-10, atol=1e-10 * ref.max())


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("enhanced", [False, True])
def test_characteristic_equation_in_tensor_components_matches_solver(case, enhanced):
    g_b, g_t = CASES[case]
    c = fcc_x_components(KN, KS, A, RHO_B, g_b, g_t)
    ka = np.linspace(0.05, 3.0, 25)
    p = (c["P12311"], c["P21311"]) if enhanced else (0.0, 0.0)
    # s = S_13121 - S_13211 = 2 S_13121 (the defining sum), which equals Q_1331
    s = 2 * c["S13121"]
    tr, rt = tr_rt_from_components(ka / A, c["rho"], c["J"], c["C44"], c["M213"], *p, c["Q1331"], s)
    cls = EnhancedMicropolar if enhanced else Cosserat
    sol = cls(FCC_G[case]).solve(along_x(ka), warn=False)
    # the (u_y, Pi_z) pair: the branches with U_y or W_z content
    vec = sol.eigenvectors
    weight = np.abs(vec[:, 1]) ** 2 + np.abs(vec[:, 5]) ** 2
    pair = np.sort(np.argsort(-weight, axis=1)[:, :2], axis=1)
    got = np.take_along_axis(sol.omega, pair, axis=1)
    np.testing.assert_allclose(got, np.stack([tr, rt], 1), rtol=1e-9)


def test_cosserat_tr_cutoff_is_the_large_k_limit():
    k = np.array([[1e3 / A, 0, 0]])
    omega = Cosserat(FCC_G["frictional"]).omega(k)
    assert omega[0, 0] == pytest.approx(cosserat_tr_cutoff(KN, KS, A, RHO_B), rel=1e-4)
    # ... and it exceeds the discrete longitudinal cut-off, as the paper says
    omega_l_cutoff = np.sqrt(8 * (KN + KS) / FCC_G["frictional"].mass[0])
    assert cosserat_tr_cutoff(KN, KS, A, RHO_B) > omega_l_cutoff


def random_directions(n, seed):
    d = np.random.default_rng(seed).normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("lattice", ["fcc", "bcc", "sc"])
def test_acoustic_speeds_of_every_model_equal_the_discrete_ones(lattice):
    cr = CRYSTALS[lattice]
    for d in random_directions(3, seed=hash(lattice) % 1000):
        lw = long_wavelength(cr, d, ka_max=0.02, npoints=5)
        ref = [b.speed for b in lw.branches["discrete"][:3]]
        for name in MODELS:
            got = [b.speed for b in lw.branches[name][:3]]
            np.testing.assert_allclose(got, ref, rtol=1e-7, err_msg=f"{lattice} {name} {d}")


def test_hcp_acoustic_speeds_match_along_c_and_deviate_slightly_elsewhere():
    cr = CRYSTALS["hcp"]
    lw = long_wavelength(cr, (0, 0, 1), ka_max=0.02, npoints=5)
    ref = [b.speed for b in lw.branches["discrete"][:3]]
    for name in MODELS:
        np.testing.assert_allclose([b.speed for b in lw.branches[name][:3]], ref, rtol=1e-7)
    # off the c axis the discrete HCP lattice relaxes internally (per-bead odd tensors do
    # not vanish), which the one-field continuum cannot: speeds agree to ~1e-4 only
    worst = 0.0
    for d in random_directions(3, seed=7):
        lw = long_wavelength(cr, d, ka_max=0.02, npoints=5)
        ref = np.array([b.speed for b in lw.branches["discrete"][:3]])
        for name in MODELS:
            got = np.array([b.speed for b in lw.branches[name][:3]])
            assert np.all(got >= ref * (1 - 1e-9))  # relaxation only softens
            worst = max(worst, np.max(got / ref - 1))
    assert 1e-6 < worst < 1e-3


@pytest.mark.parametrize("lattice", ["fcc", "bcc", "hcp"])
def test_classical_is_the_acoustic_limit_of_cosserat(lattice):
    cr = CRYSTALS[lattice]
    k = random_directions(4, seed=3) * (1e-3 / A)
    w_c = Classical(cr).omega(k)
    w_m = Cosserat(cr).omega(k)[:, :3]
    np.testing.assert_allclose(w_m, w_c, rtol=1e-5)


@pytest.mark.parametrize("case", ["frictional", "rolling"])
def test_enhanced_k2_coefficients_equal_discrete_fcc_x(case):
    g_b, g_t = CASES[case]
    lw = long_wavelength(FCC_G[case], (1, 0, 0), models=("enhanced", "cosserat"))
    disc, enh, cos = (lw.branches[n][3:] for n in ("discrete", "enhanced", "cosserat"))
    # hand-derived expectations (paper eqs. eqdispdiscRTCOH, eqdispdiscRCOH)
    beta_rt = -11 / 320 + (3 * g_b + g_t) / (16 * KS * A**2)
    beta_r = -10 / 320 + (g_b + g_t) / (8 * KS * A**2)
    np.testing.assert_allclose([b.beta for b in disc], [beta_rt, beta_rt, beta_r], rtol=1e-6)
    np.testing.assert_allclose([b.beta for b in enh], [b.beta for b in disc], rtol=1e-6)
    # Cosserat: +a^2/80 for RT and no K_S dispersion for R (eqs. eqRTcossCOH, eqRcossCOH)
    np.testing.assert_allclose(
        [b.beta for b in cos],
        [1 / 80 + (3 * g_b + g_t) / (16 * KS * A**2)] * 2 + [(g_b + g_t) / (8 * KS * A**2)],
        rtol=1e-6,
        atol=1e-9,
    )
    assert [b.label for b in disc] == ["RT", "RT", "R"]


def test_enhanced_k2_coefficients_equal_discrete_in_random_directions_fcc_bcc_sc():
    for lattice in ("fcc", "bcc", "sc"):
        for d in random_directions(2, seed=11):
            lw = long_wavelength(CRYSTALS[lattice], d, models=("enhanced",))
            np.testing.assert_allclose(
                [b.beta for b in lw.branches["enhanced"][3:]],
                [b.beta for b in lw.branches["discrete"][3:]],
                rtol=1e-5,
                atol=1e-8,
            )


def test_cosserat_and_classical_are_hermitian_enhanced_is_not():
    k = random_directions(3, seed=5) * (0.7 / A)
    for cls, herm in ((Classical, True), (Cosserat, True), (EnhancedMicropolar, False)):
        H = cls(FCC_G["rolling"]).matrix(k)
        err = np.abs(H - np.conj(np.swapaxes(H, -1, -2))).max() / np.abs(H).max()
        assert (err < 1e-13) == herm, cls.__name__


def test_gamma_has_three_rigid_translations_and_three_spin_modes():
    cr = FCC_G["rolling"]
    w0 = np.sqrt(40 * KS / cr.mass[0])
    for name in ("cosserat", "enhanced", "second-gradient"):
        omega = model(name, cr).omega(np.zeros(3))
        np.testing.assert_allclose(omega[:3], 0, atol=1e-9 * w0)
        np.testing.assert_allclose(omega[3:], w0, rtol=1e-12)


def test_omega_is_vectorised_and_ascending():
    k = np.random.default_rng(0).normal(size=(2, 5, 3)) * (0.3 / A)
    omega = Cosserat(CRYSTALS["bcc"]).omega(k)
    assert omega.shape == (2, 5, 6)
    assert np.all(np.diff(omega, axis=-1) >= 0)
    assert Classical(CRYSTALS["bcc"]).omega(k).shape == (2, 5, 3)


def test_model_from_tensors_equals_model_from_crystal():
    cr = CRYSTALS["sc"]
    k = random_directions(3, seed=2) * (0.5 / A)
    np.testing.assert_array_equal(SecondGradient(tensors(cr)).omega(k), SecondGradient(cr).omega(k))


def test_enhanced_instability_at_large_k_is_flagged_not_hidden():
    mod = EnhancedMicropolar(FCC_G["frictional"])
    k = along_x([1.0, 3.5, 4.3])
    with pytest.warns(ContinuumInstabilityWarning):
        sol = mod.solve(k)
    assert np.all(np.isfinite(sol.omega))
    assert not sol.unstable[0].any()
    # frictional enhanced TR goes soft at kx a ~ 3.27 and R at kx a = 4 (both < X)
    assert sol.unstable[1].sum() == 2 and sol.unstable[2].sum() == 3
    assert np.all(sol.omega[sol.unstable] < 0)


def test_mode_labels_along_x():
    sol = Cosserat(FCC_G["frictional"]).solve(along_x([0.3]))
    assert sorted(sol.labels[0]) == sorted(["TR", "TR", "L", "RT", "RT", "R"])


def test_unknown_model_name_raises():
    with pytest.raises(gp.GranphonError, match="unknown continuum model"):
        model("strain-gradient", CRYSTALS["fcc"])
    assert isinstance(model("Enhanced", CRYSTALS["fcc"]), EnhancedMicropolar)


def test_zero_length_direction_raises():
    with pytest.raises(gp.GranphonError, match="zero length"):
        long_wavelength(CRYSTALS["fcc"], (0, 0, 0))
    with pytest.raises(gp.GranphonError):
        long_wavelength(CRYSTALS["fcc"], "a,b,c")


def test_model_of_a_non_crystal_raises():
    with pytest.raises(gp.GranphonError):
        Cosserat("fcc")


def test_long_wavelength_needs_optical_rotations():
    with pytest.warns(gp.MechanismWarning, match="k_s = 0"):
        frictionless = gp.GranularCrystal(gp.fcc(A, RHO_B), gp.LinearContact(KN, 0.0))
    with pytest.raises(gp.GranphonError, match="k_s > 0"):
        long_wavelength(frictionless, (1, 0, 0))


def test_hcp_deviation_is_the_relaxation_of_the_two_sublattices():
    """Freeze the relative motion of HCP's two beads (project D(k) on in-phase motion,
    Q_1 = Q_2): the discrete acoustic speeds and rotational curvatures then equal the
    continuum ones; the full lattice's are lower (internal relaxation)."""
    cr = CRYSTALS["hcp"]
    q = np.array([0.001, 0.002, 0.004]) / A  # small enough that gamma (qa)^2 < 1e-6
    k = q[:, None] * np.array([1.0, 0.0, 0.0])
    proj = np.vstack([np.eye(6), np.eye(6)]) / np.sqrt(2)
    D = np.einsum("ia,kij,jb->kab", proj, cr.dynamical_matrix(k), proj)
    frozen = np.sqrt(np.abs(np.linalg.eigvalsh(D)))
    enhanced = EnhancedMicropolar(cr).omega(k)
    np.testing.assert_allclose(frozen, enhanced, rtol=1e-6)
    full = cr.omega(k)[:, :3]
    assert np.max(enhanced[:, :3] / full - 1) > 5e-5


def test_dispersion_rotates_with_the_packing():
    from scipy.spatial.transform import Rotation

    R = Rotation.random(random_state=9).as_matrix()
    atoms = gp.fcc(A, RHO_B)
    rot = atoms.copy()
    rot.set_cell(atoms.cell[:] @ R.T, scale_atoms=True)
    law = gp.LinearContact(KN, KS, KN * A**2 / 10, KS * A**2 / 10)
    k = random_directions(4, seed=1) * (1.3 / A)
    for name in MODELS:
        w0 = model(name, gp.GranularCrystal(atoms, law)).omega(k, warn=False)
        w1 = model(name, gp.GranularCrystal(rot, law)).omega(k @ R.T, warn=False)
        np.testing.assert_allclose(w1, w0, rtol=1e-9, atol=1e-9 * np.abs(w0).max(), err_msg=name)
