"""The contact law's kinematics (granphon.contacts): the 6x6 blocks against the
paper's force and torque written out independently, and their invariants."""

import numpy as np
from conftest import A

from granphon.contacts import contact_blocks, contact_matrices, cross_matrix


def _random_contact(rng, n=5, equal=False):
    normal = rng.normal(size=(n, 3))
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    r_i = np.full(n, A / 2) if equal else rng.uniform(0.5e-3, 2e-3, n)
    r_j = np.full(n, A / 2) if equal else rng.uniform(0.5e-3, 2e-3, n)
    k_n, k_s = rng.uniform(1e5, 3e5, n), rng.uniform(0.5e5, 2e5, n)
    g_b, g_t = rng.uniform(0, 0.1, n), rng.uniform(0, 0.1, n)
    return normal, r_i, r_j, k_n, k_s, g_b, g_t


def test_contact_blocks_reproduce_the_papers_force_and_torque_for_equal_beads(rng):
    # eqs. eqforce, eqmoment, eqmotrot with the branch vector D = a n, written out
    # independently here
    normal, r_i, r_j, k_n, k_s, g_b, g_t = _random_contact(rng, equal=True)
    H_ii, H_ij = contact_blocks(normal, r_i, r_j, k_n, k_s, g_b, g_t)
    for c in range(len(normal)):
        n = normal[c]
        branch = A * n
        P = np.outer(n, n)
        K = k_n[c] * P + k_s[c] * (np.eye(3) - P)
        G = g_t[c] * P + g_b[c] * (np.eye(3) - P)
        u_a, w_a, u_b, w_b = rng.normal(size=(4, 3))
        delta = u_b - u_a + 0.5 * np.cross(branch, w_a + w_b)
        F = K @ delta
        M = G @ (w_b - w_a) + 0.5 * np.cross(branch, F)
        gen = -(H_ii[c] @ np.r_[u_a, w_a] + H_ij[c] @ np.r_[u_b, w_b])
        assert np.allclose(gen, np.r_[F, M], rtol=1e-12, atol=1e-12 * np.abs(F).max())


def test_contact_stiffness_annihilates_rigid_motions_of_unequal_beads(rng):
    normal, r_i, r_j, k_n, k_s, g_b, g_t = _random_contact(rng)
    H_ii, H_ij = contact_blocks(normal, r_i, r_j, k_n, k_s, g_b, g_t)
    H_jj, H_ji = contact_blocks(-normal, r_j, r_i, k_n, k_s, g_b, g_t)
    for c in range(len(normal)):
        H = np.block([[H_ii[c], H_ij[c]], [H_ji[c], H_jj[c]]])
        assert np.allclose(H, H.T, atol=1e-9 * np.abs(H).max())
        assert np.allclose(H_ji[c], H_ij[c].T)
        branch = (r_i[c] + r_j[c]) * normal[c]
        rigid = []
        for e in np.eye(3):
            rigid.append(np.r_[e, 0, 0, 0, e, 0, 0, 0])  # translation
            # rotation by e about bead i: u_j = e x branch, both beads spin by e
            rigid.append(np.r_[0, 0, 0, e, np.cross(e, branch), e])
        rigid = np.array(rigid).T
        assert np.abs(H @ rigid).max() < 1e-9 * np.abs(H).max() * A
        eig = np.linalg.eigvalsh(H)
        assert np.all(eig > -1e-9 * eig.max())
        assert np.sum(eig > 1e-9 * eig.max()) == 6


def test_cross_matrix_is_the_cross_product(rng):
    v, w = rng.normal(size=(2, 4, 3))
    assert np.allclose(np.einsum("nij,nj->ni", cross_matrix(v), w), np.cross(v, w))


def test_contact_matrices_are_the_papers_k_and_g(rng):
    normal, _, _, k_n, k_s, g_b, g_t = _random_contact(rng)
    K, G = contact_matrices(normal, k_n, k_s, g_b, g_t)
    for c, n in enumerate(normal):
        # K n = k_n n and K t = k_s t for t normal to n; G likewise with g_t, g_b
        t = np.cross(n, rng.normal(size=3))
        np.testing.assert_allclose(K[c] @ n, k_n[c] * n, rtol=1e-12)
        np.testing.assert_allclose(K[c] @ t, k_s[c] * t, rtol=1e-12, atol=1e-9 * k_n[c])
        np.testing.assert_allclose(G[c] @ n, g_t[c] * n, rtol=1e-12)
        np.testing.assert_allclose(G[c] @ t, g_b[c] * t, rtol=1e-12, atol=1e-12)
