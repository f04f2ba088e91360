"""Constitutive tensors (paper, Sec. V) against hand-derived FCC lattice sums.

Hand derivation (FCC, "layers" orientation, a = bead diameter): the 12 branch vectors
are a (+-1/sqrt2, +-1/2, +-1/2) (8 out-of-layer) and a (0, +-1, 0), a (0, 0, +-1)
(4 in-layer); the paper's normalisation is 1/V with V = sqrt2 a^3 (twice the
primitive volume a^3/sqrt2).  With K = k_s 1 + (k_n - k_s) n n, e.g.
C_1111 = 1/V sum K_11 D_1 D_1 = 1/V * 8 (k_s + (k_n - k_s)/2) a^2/2
       = sqrt2 (k_n + k_s) / a,
M_ijm = 1/V sum K_jk eps_klm D_l D_i = -eps_ijm k_s (sum D_1^2) / V = -eps_ijm 2 sqrt2 k_s / a
(sum_D D_i D_l = 4 a^2 delta_il, the n n part drops by eps symmetry).
"""

import types

import numpy as np
import pytest

import granphon as gp
from granphon.continuum import central_symmetry_report, tensors, voigt
from granphon.continuum.tensors import levi_civita

A = 2e-3
KN, KS, GB, GT = 1.0e5, 7.0e4, 0.03, 0.011
SQ2 = np.sqrt(2.0)


@pytest.fixture(scope="module")
def fcc_t():
    return tensors(gp.GranularCrystal(gp.fcc(A, 2000.0), gp.LinearContact(KN, KS, GB, GT)))


def test_fcc_voigt_matches_hand_derived_lattice_sums(fcc_t):
    s = 1 / (A * SQ2)
    off = (KN - KS) * s
    expected = np.array(
        [
            [2 * (KN + KS) * s, off, off, 0, 0, 0],
            [off, (5 * KN + 3 * KS) / 2 * s, off / 2, 0, 0, 0],
            [off, off / 2, (5 * KN + 3 * KS) / 2 * s, 0, 0, 0],
            [0, 0, 0, (KN + KS) * s, 0, 0],
            [0, 0, 0, 0, (KN + KS) * s, 0],
            [0, 0, 0, 0, 0, (KN + 3 * KS) / 2 * s],
        ]
    )
    np.testing.assert_allclose(fcc_t.voigt("paper"), expected, rtol=1e-12, atol=1e-6)


def test_voigt_standard_order_is_a_permutation_of_the_paper_order(fcc_t):
    p, s = fcc_t.voigt("paper"), fcc_t.voigt("standard")
    perm = [0, 1, 2, 5, 4, 3]  # standard (11,22,33,23,13,12) from paper (11,22,33,12,13,23)
    np.testing.assert_array_equal(s, p[np.ix_(perm, perm)])
    with pytest.raises(gp.GranphonError):
        voigt(fcc_t.C, "mandel")


def test_symmetrised_C_has_all_elastic_symmetries(fcc_t):
    C = fcc_t.C
    np.testing.assert_allclose(C, C.transpose(1, 0, 2, 3), atol=1e-9)
    np.testing.assert_allclose(C, C.transpose(0, 1, 3, 2), atol=1e-9)
    np.testing.assert_allclose(C, C.transpose(2, 3, 0, 1), atol=1e-9)


def test_fcc_M_is_minus_eps_times_2sqrt2_ks_over_a(fcc_t):
    np.testing.assert_allclose(fcc_t.M, -levi_civita() * 2 * SQ2 * KS / A, rtol=1e-12, atol=1e-6)


def test_fcc_P_components_quoted_by_the_paper_agree_with_the_sums(fcc_t):
    P = fcc_t.P
    # P_ij111 = eps_ji1 K_S a / (4 sqrt2)  (Sec. VII, before eq. eqLWenhR)
    np.testing.assert_allclose(
        P[:, :, 0, 0, 0], levi_civita()[:, :, 0].T * KS * A / (4 * SQ2), atol=1e-15
    )
    assert P[0, 1, 2, 0, 0] == pytest.approx(-SQ2 * KS * A / 4, rel=1e-12)  # P_12311
    assert P[1, 0, 2, 0, 0] == pytest.approx(SQ2 * KS * A / 8, rel=1e-12)  # P_21311


def test_fcc_Q_components_and_S_is_half_the_printed_value(fcc_t):
    assert fcc_t.Q[0, 0, 0, 0] == pytest.approx(SQ2 * (GB + GT) / A, rel=1e-12)  # Q_1111
    assert fcc_t.Q[0, 2, 2, 0] == pytest.approx((GT + 3 * GB) / (A * SQ2), rel=1e-12)  # Q_1331
    # the paper prints S_13121 = (G_T + 3 G_B)/(a sqrt2); its own sum (1/(2V)) gives half
    assert fcc_t.S[0, 2, 0, 1, 0] == pytest.approx((GT + 3 * GB) / (2 * SQ2 * A), rel=1e-12)
    assert fcc_t.S[0, 2, 1, 0, 0] == pytest.approx(-(GT + 3 * GB) / (2 * SQ2 * A), rel=1e-12)


def test_S_is_Q_acting_on_the_vorticity(fcc_t):
    # S_ijnml d_l u_[m,n] = Q_ijkl d_l Gamma_k with Gamma_k = 1/2 eps_knm u_[m,n]
    rng = np.random.default_rng(1)
    grad = rng.normal(size=(3, 3))  # grad[m, n] = d_n u_m at fixed l
    ub = 0.5 * (grad - grad.T)
    gamma = 0.5 * np.einsum("knm,mn->k", levi_civita(), ub)
    lhs = np.einsum("ijnml,mn->ijl", fcc_t.S, ub)
    rhs = np.einsum("ijkl,k->ijl", fcc_t.Q, gamma)
    np.testing.assert_allclose(lhs, rhs, atol=1e-12 * np.abs(fcc_t.Q).max())


def test_fcc_densities_rho_eta_rho_b_and_J_sqrt2_I_over_a3(fcc_t):
    m = np.pi * 2000.0 * A**3 / 6
    assert fcc_t.rho == pytest.approx(np.pi * SQ2 / 6 * 2000.0, rel=1e-12)
    assert fcc_t.J == pytest.approx(SQ2 * (m * A**2 / 10) / A**3, rel=1e-12)


def test_F_is_minus_half_E(fcc_t):
    np.testing.assert_allclose(fcc_t.F, -fcc_t.E / 2, rtol=1e-14)


def test_tensors_of_a_supercell_equal_those_of_the_primitive_cell(fcc_t):
    atoms = gp.fcc(A, 2000.0).repeat((2, 1, 2))
    big = tensors(gp.GranularCrystal(atoms, gp.LinearContact(KN, KS, GB, GT)))
    for name in ("C", "E", "M", "P", "Q", "S"):
        np.testing.assert_allclose(
            getattr(big, name),
            getattr(fcc_t, name),
            atol=1e-10 * np.abs(getattr(fcc_t, name)).max(),
        )
    assert big.rho == pytest.approx(fcc_t.rho) and big.J == pytest.approx(fcc_t.J)


def test_fcc_odd_tensors_vanish_per_bead_and_per_cell(fcc_t):
    rep = central_symmetry_report(fcc_t)
    assert all(rep["per_cell"].values())
    assert all(all(v) for v in rep["per_bead"].values())


def test_hcp_odd_tensors_vanish_per_cell_but_not_per_bead():
    t = tensors(gp.GranularCrystal(gp.hcp(A, 2000.0), gp.LinearContact(KN, KS, GB, GT)))
    rep = central_symmetry_report(t)
    assert all(rep["per_cell"].values())
    for name in ("D", "N", "R", "T", "force"):
        assert not any(rep["per_bead"][name]), name
    # the two beads' odd sums are opposite (inversion swaps them)
    np.testing.assert_allclose(
        t.per_bead["D"][0], -t.per_bead["D"][1], atol=1e-9 * np.abs(t.per_bead["D"]).max()
    )


def test_crystal_without_contacts_raises():
    empty = types.SimpleNamespace(contacts=[])
    with pytest.raises(gp.GranphonError, match="no contacts"):
        tensors(empty)


def test_tensors_rotate_with_the_packing():
    from scipy.spatial.transform import Rotation

    R = Rotation.random(random_state=4).as_matrix()
    atoms = gp.bcc(A, 2000.0)
    rot = atoms.copy()
    rot.set_cell(atoms.cell[:] @ R.T, scale_atoms=True)
    law = gp.LinearContact(KN, KS, GB, GT)
    t0 = tensors(gp.GranularCrystal(atoms, law))
    t1 = tensors(gp.GranularCrystal(rot, law))
    for name, idx in (
        ("C", "abcd,ia,jb,kc,ld->ijkl"),
        ("M", "abc,ia,jb,kc->ijk"),
        ("Q", "abcd,ia,jb,kc,ld->ijkl"),
        ("S", "abcde,ia,jb,kc,ld,me->ijklm"),
        ("P", "abcde,ia,jb,kc,ld,me->ijklm"),
    ):
        # M, S, P carry one eps: a proper rotation (det +1) keeps them tensors
        rotated = np.einsum(idx, getattr(t0, name), *([R] * (len(idx.split(",")) - 1)))
        np.testing.assert_allclose(
            getattr(t1, name), rotated, atol=1e-10 * np.abs(getattr(t0, name)).max(), err_msg=name
        )
