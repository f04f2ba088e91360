"""The elastic half-space of issue 14 (granphon.substrate): Lamb's problem.

Independent routes: the textbook form of the Green's tensor written out here from the
potentials (``G = P S^-1 / mu``, a different algebraic route from the library's
``Z = mu S adj(P) / det P`` with its stable rewriting), Rayleigh's equation solved by
numpy's polynomial roots, the Boussinesq-Cerruti static compliance, reciprocity, and
Foster's theorem checked by finite differences.
"""

import numpy as np
import pytest

import granphon as gp
from granphon.substrate import ElasticHalfSpace, rayleigh_ratio

SILICA = ElasticHalfSpace(73e9, 0.17, 2200.0)


def textbook_green(s, k, omega):
    """``G`` in the frame (k, n x k, n) from potentials phi = A e^{alpha z},
    psi = B e^{beta z}: U = P (A, B), T = mu S (A, B) (module docstring of
    granphon.substrate), so G = P S^-1 / mu; the SH part 1 / (mu beta)."""
    mu = s.shear_modulus
    a = np.sqrt(k**2 - omega**2 / s.c_l**2 + 0j)
    b = np.sqrt(k**2 - omega**2 / s.c_t**2 + 0j)
    P = np.array([[1j * k, -b], [a, 1j * k]])
    S = np.array([[2j * k * a, -(k**2 + b**2)], [k**2 + b**2, 2j * k * b]])
    sag = P @ np.linalg.inv(S) / mu
    G = np.zeros((3, 3), complex)
    G[np.ix_([0, 2], [0, 2])] = sag
    G[1, 1] = 1 / (mu * b)
    return G


def test_rayleigh_speed_from_rayleighs_equation():
    assert rayleigh_ratio(0.25) == pytest.approx(0.919402, abs=1e-6)
    for nu in (-0.5, 0.0, 0.17, 0.3, 0.45):
        g = (1 - 2 * nu) / (2 * (1 - nu))
        roots = np.roots([1, -8, 24 - 16 * g, -16 * (1 - g)])
        real = roots[(abs(roots.imag) < 1e-12) & (roots.real > 0) & (roots.real < 1)].real
        assert len(real) == 1
        assert rayleigh_ratio(nu) == pytest.approx(np.sqrt(real[0]), rel=1e-12)


@pytest.mark.parametrize("x", [0.2, 0.6, 0.95, 0.999])
def test_green_tensor_matches_the_textbook_form_below_the_sound_line(x):
    k = 3e5
    w = x * SILICA.c_t * k
    G = SILICA.surface_green(np.array([k, 0, 0]), w)
    np.testing.assert_allclose(G, textbook_green(SILICA, k, w), rtol=1e-9, atol=0)
    np.testing.assert_allclose(G, G.conj().T, rtol=1e-12, atol=1e-12 * np.abs(G).max())


def test_poles_are_the_rayleigh_wave():
    k = 2e5
    mu = SILICA.shear_modulus
    x = np.linspace(0.5, 0.9999, 4001)
    Z = SILICA.surface_stiffness_local(k, x * SILICA.c_t * k)
    det = np.linalg.det(Z[:, [0, 2]][:, :, [0, 2]]).real / (mu * k) ** 2
    sign = np.flatnonzero(np.diff(np.sign(det)))
    assert len(sign) == 1  # one zero of det Z (one pole of G) below c_t k
    assert x[sign[0]] == pytest.approx(SILICA.c_R / SILICA.c_t, abs=3e-4)
    G = SILICA.surface_green(np.array([k, 0, 0]), SILICA.c_R * k * (1 + 1e-9))
    assert abs(G[2, 2]) * mu * k > 1e6


def test_static_limit_is_boussinesq_cerruti():
    nu, mu = SILICA.poisson, SILICA.shear_modulus
    for k in (1e3, 1e6):
        G = SILICA.surface_green(np.array([0, k, 0]), 1e-9 * SILICA.c_t * k)
        # frame of k = y: e1 = y, e2 = z x y = -x
        np.testing.assert_allclose(G[1, 1] * mu * k, 1 - nu, rtol=1e-9)
        np.testing.assert_allclose(G[2, 2] * mu * k, 1 - nu, rtol=1e-9)
        np.testing.assert_allclose(G[0, 0] * mu * k, 1, rtol=1e-9)
        np.testing.assert_allclose(G[1, 2] * mu * k, -0.5j * (1 - 2 * nu), rtol=1e-9)


def test_reciprocity_and_any_normal():
    k = np.array([2e5, -1e5, 0])
    for w in (0.4 * SILICA.c_t * 2e5, 3 * SILICA.c_l * 3e5):  # bound and radiating
        G, Gm = (SILICA.surface_green(s * k, w, loss=1e-3) for s in (1, -1))
        np.testing.assert_allclose(G, Gm.T, rtol=1e-10, atol=1e-12 * np.abs(G).max())
    # the same tensor for a surface of another orientation, rotated
    from conftest import random_rotation

    R = random_rotation(3)
    w = 0.7 * SILICA.c_t * np.linalg.norm(k)
    G = SILICA.surface_green(k, w)
    Gr = SILICA.surface_green(R @ k, w, normal=R @ [0, 0, 1])
    np.testing.assert_allclose(Gr, R @ G @ R.T, rtol=1e-10, atol=1e-12 * np.abs(G).max())


def test_radiating_branch_at_normal_incidence_and_above_the_sound_lines():
    w = 1e9
    G = SILICA.surface_green(np.zeros(3), w)  # k = 0: plane waves leave the surface
    rho = SILICA.density
    np.testing.assert_allclose(
        np.diag(G), 1j / (rho * w * np.array([SILICA.c_t] * 2 + [SILICA.c_l]))
    )
    k = 1e5
    w = 2 * SILICA.c_l * k
    G = SILICA.surface_green(np.array([k, 0, 0]), w)
    # omega + i0: the power a normal force puts in is positive (Im G_zz > 0), and the
    # limit of a small loss from above
    assert G[2, 2].imag > 0 and G[1, 1].imag > 0
    np.testing.assert_allclose(
        G, SILICA.surface_green(np.array([k, 0, 0]), w, loss=1e-9), rtol=1e-6
    )


def test_depth_norm_is_foster_derivative_of_the_stiffness():
    k = 4e5
    rng = np.random.default_rng(2)
    for x in (0.3, 0.8, 0.97):
        w2 = (x * SILICA.c_t * k) ** 2
        h = 1e-5 * w2
        dZ = (
            SILICA.surface_stiffness_local(k, np.sqrt(w2 + h))
            - SILICA.surface_stiffness_local(k, np.sqrt(w2 - h))
        ) / (2 * h)
        assert np.all(np.linalg.eigvalsh(dZ) < 0)  # the stiffness softens with omega
        U = rng.normal(size=3) + 1j * rng.normal(size=3)
        np.testing.assert_allclose(
            SILICA.depth_norm_local(k, np.sqrt(w2), U), -(U.conj() @ dZ @ U).real, rtol=1e-6
        )


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"young": -1.0, "poisson": 0.2, "density": 1e3}, "young"),
        ({"young": 1e9, "poisson": 0.5, "density": 1e3}, "poisson"),
        ({"young": 1e9, "poisson": -1.2, "density": 1e3}, "poisson"),
        ({"young": 1e9, "poisson": 0.2, "density": 0.0}, "density"),
        ({"young": float("nan"), "poisson": 0.2, "density": 1e3}, "young"),
    ],
)
def test_non_physical_moduli(kwargs, match):
    with pytest.raises(gp.GranphonError, match=match):
        gp.ElasticHalfSpace(**kwargs)


def test_wall_substrate_must_be_a_half_space():
    with pytest.raises(gp.GranphonError, match="ElasticHalfSpace"):
        gp.Wall((0, 0, 0), (0, 0, 1), substrate="silica")
