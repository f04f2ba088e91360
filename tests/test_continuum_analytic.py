"""The paper's printed continuum closed forms (Secs. VI, VII) against the general
solver: which printed forms hold and which carry typos (see docs/paper-notes.md)."""

import numpy as np
import pytest
from conftest import KN, KS, RHO, A

import granphon as gp
from granphon.analytic.continuum import (
    cosserat_fcc_x_long_wave,
    cosserat_tr_cutoff,
    enhanced_fcc_x,
    enhanced_fcc_x_long_wave,
)
from granphon.continuum import Cosserat, EnhancedMicropolar

RHO_B = RHO
GB, GT = KN * A**2 / 10, KS * A**2 / 10
PR = np.pi * RHO_B


def solver(cls, g_b, g_t, ka):
    cr = gp.GranularCrystal(gp.fcc(A, RHO_B), gp.LinearContact(KN, KS, g_b, g_t))
    k = np.zeros((len(ka), 3))
    k[:, 0] = np.asarray(ka) / A
    return cls(cr).solve(k, warn=False)


def rt_rt_printed_enhanced_frictional(k, coeff):
    """eq. eqdispTRRTenh as printed, with the k^4 coefficient of the discriminant free."""
    A_ = (
        120 * KS / (PR * A**3)
        + (6 * KN - 27 * KS) * k**2 / (4 * PR * A)
        - 3 * KS * k**4 * A / (8 * PR)
    )
    disc = A_**2 + (KN + KS) * KS / (PR**2 * A**2) * (coeff * k**4 - 720 * k**2 / A**2)
    return np.sqrt(A_ - np.sqrt(disc)), np.sqrt(A_ + np.sqrt(disc))


def test_printed_145_over_2_in_eqdispTRRTenh_is_a_typo_for_135_over_2():
    ka = np.array([1.0, 2.0])
    w = solver(EnhancedMicropolar, 0, 0, ka).omega
    ref = np.stack([w[:, 0], w[:, 3]], 1)  # TR (lowest) and RT (4th) along x at these k
    good = np.stack(rt_rt_printed_enhanced_frictional(ka / A, 135 / 2), 1)
    bad = np.stack(rt_rt_printed_enhanced_frictional(ka / A, 145 / 2), 1)
    np.testing.assert_allclose(good, ref, rtol=1e-10)
    assert np.max(np.abs(bad / ref - 1)) > 1e-3


def test_printed_cosserat_tr_cutoff_is_four_times_too_large():
    printed = 4 / A * np.sqrt(240 * (KN + KS) * KS / (PR * A * (KN + 3 * KS)))
    assert printed / cosserat_tr_cutoff(KN, KS, A, RHO_B) == pytest.approx(4.0, rel=1e-12)


def test_printed_enhanced_rolling_R_mode_needs_a_cubed():
    ka = np.array([0.0, 1.0])
    k = ka / A
    w = solver(EnhancedMicropolar, GB, GT, ka)
    axial = w.axial
    w_r = np.where(np.nan_to_num(axial[1]) > 0.5, w.omega[1], 0).max()
    rest = -15 * KS / (PR * A) * k**2 + 60 * (GB + GT) / (PR * A**3) * k**2
    corrected = 240 * KS / (PR * A**3) + rest
    printed = 240 * KS / (PR * A) + rest
    assert np.sqrt(corrected[1]) == pytest.approx(w_r, rel=1e-10)
    assert printed[1] / corrected[1] < 1e-3


def test_enhanced_rolling_characteristic_equation_needs_the_k6_term():
    ka = np.array([2.5])
    w = solver(EnhancedMicropolar, GB, GT, ka).omega[0]
    d = enhanced_fcc_x(ka / A, KN, KS, A, RHO_B, GB, GT)
    assert d["RT"][0] == pytest.approx(w[4], rel=1e-10)
    # dropping the s p1 k^6 term (the printed characteristic equation) changes omega_RT
    k2 = (ka[0] / A) ** 2
    Gs = 3 * GB + GT
    A_ = (
        120 * KS / (PR * A**3)
        + ((6 * KN - 27 * KS) / (4 * PR * A) + 15 * Gs / (PR * A**3)) * k2
        - 3 * KS * A / (8 * PR) * k2**2
    )
    disc = (
        A_**2
        + (KN + KS) * KS / (PR**2 * A**2) * (67.5 * k2**2 - 720 * k2 / A**2)
        - 90 * Gs * (KN + 3 * KS) / (PR**2 * A**4) * k2**2
    )
    assert abs(np.sqrt(A_ + np.sqrt(disc)) / w[4] - 1) > 1e-4


@pytest.mark.parametrize("g", [(0.0, 0.0), (GB, GT)])
def test_long_wave_forms_are_tangent_to_the_solvers(g):
    ka = np.array([0.003])
    for cls, form in (
        (Cosserat, cosserat_fcc_x_long_wave),
        (EnhancedMicropolar, enhanced_fcc_x_long_wave),
    ):
        w = solver(cls, *g, ka).omega[0]
        d = form(ka / A, KN, KS, A, RHO_B, *g)
        approx = np.sort([d["TR"][0], d["TR"][0], d["L"][0], d["RT"][0], d["RT"][0], d["R"][0]])
        # relative error: O((ka)^2) = 1e-5 * gamma for the acoustic branches (gamma = -1/80
        # for TR), O((ka)^4) for the optical ones
        np.testing.assert_allclose(w[:3], approx[:3], rtol=2e-7)
        np.testing.assert_allclose(w[3:], approx[3:], rtol=1e-9)
