"""Hertz-Mindlin linearisation (granphon.contacts) and the numbers of the paper's Sec. IV.

Independent routes: the Hertz force law written out here, solved for the static
overlap with a root finder and differentiated numerically; and the paper's printed
formulas for K_N and delta_0, computed separately.  Printed numbers are checked to
the digits printed.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

import granphon
from granphon import GranphonError, HertzMindlin, LinearContact

E, NU, F0, A = 69e9, 0.3, 2e-3, 2e-3  # Sec. IV: glass, static force 2 mN, diameter 2 mm


def hertz_force(delta, r1, r2, young=E, nu=NU):
    """F(delta) = 4/3 E* sqrt(R*) delta^(3/2), E* = E / (2 (1 - nu^2)), R* = r1 r2/(r1 + r2)."""
    e_star = young / (2 * (1 - nu**2))
    r_star = r1 * r2 / (r1 + r2)
    return 4 / 3 * e_star * np.sqrt(r_star) * delta**1.5


def static_overlap(force, r1, r2, **kw):
    return brentq(lambda d: hertz_force(d, r1, r2, **kw) - force, 0.0, 1e-3, xtol=1e-22, rtol=1e-15)


def test_paper_hertz_numbers_sec_iv():
    """K_N = 2.051e5 N/m, K_S = Delta_K K_N = 1.689e5 N/m, delta_0 = 1.463e-8 m."""
    law = granphon.paper_glass()
    lin = law.linearize(A)
    assert lin.k_n == pytest.approx(2.051e5, abs=0.0005e5)
    assert lin.k_s == pytest.approx(1.689e5, abs=0.0005e5)
    assert law.overlap(A) == pytest.approx(1.463e-8, abs=0.0005e-8)
    assert lin.k_s / lin.k_n == pytest.approx(0.82, abs=0.005)  # Delta_K ~ 0.82 (Fig. captions)


def test_normal_stiffness_is_the_derivative_of_the_hertz_force_at_the_static_overlap():
    r = A / 2
    delta0 = static_overlap(F0, r, r)
    h = 1e-4 * delta0
    # five-point central difference of the force law written above
    dF = (
        -hertz_force(delta0 + 2 * h, r, r)
        + 8 * hertz_force(delta0 + h, r, r)
        - 8 * hertz_force(delta0 - h, r, r)
        + hertz_force(delta0 - 2 * h, r, r)
    ) / (12 * h)
    law = HertzMindlin(E, NU, F0)
    assert law.overlap(A) == pytest.approx(delta0, rel=1e-12)
    assert law.linearize(A).k_n == pytest.approx(dF, rel=1e-9)
    assert law.normal_force_at(delta0, A) == pytest.approx(F0, rel=1e-12)


def test_paper_printed_hertz_formulas_agree_with_the_contact_law():
    """Sec. IV: K_N = (3 a F/8)^(1/3) E^(2/3) (1 - nu^2)^(-2/3) and
    delta_0 = 2 [3 (1 - nu^2) F / (4 E sqrt(a/2))]^(2/3), as printed."""
    k_n_printed = (3 * A * F0 / 8) ** (1 / 3) * E ** (2 / 3) * (1 - NU**2) ** (-2 / 3)
    delta_printed = 2 * (0.75 * (1 - NU**2) * F0 / (E * np.sqrt(A / 2))) ** (2 / 3)
    law = HertzMindlin(E, NU, F0)
    assert law.linearize(A).k_n == pytest.approx(k_n_printed, rel=1e-12)
    assert law.overlap(A) == pytest.approx(delta_printed, rel=1e-12)
    assert law.linearize(A).k_s == pytest.approx(2 * (1 - NU) / (2 - NU) * k_n_printed, rel=1e-12)


def test_unequal_beads_use_the_effective_radius():
    r1, r2 = 1e-3, 3e-3
    delta0 = static_overlap(F0, r1, r2)
    h = 1e-4 * delta0
    dF = (hertz_force(delta0 + h, r1, r2) - hertz_force(delta0 - h, r1, r2)) / (2 * h)
    law = HertzMindlin(E, NU, F0)
    k_n, k_s, g_b, g_t = law.stiffness(np.array([r1]), np.array([r2]))
    assert law.overlap(2 * r1, 2 * r2) == pytest.approx(delta0, rel=1e-12)
    assert k_n[0] == pytest.approx(dF, rel=1e-7)
    assert (g_b[0], g_t[0]) == (0.0, 0.0)


def test_normal_stiffness_grows_as_force_to_the_one_third():
    forces = np.geomspace(1e-4, 1e-1, 7)
    k_n = [HertzMindlin(E, NU, f).linearize(A).k_n for f in forces]
    slope = np.polyfit(np.log(forces), np.log(k_n), 1)[0]
    assert slope == pytest.approx(1 / 3, rel=1e-10)


def test_paper_rolling_twisting_stiffness_numbers():
    """Caption of figSimCoh: G_B = K_N a^2/10 = 8.20e-2, G_T = K_S a^2/10 = 6.76e-2 N m/rad."""
    lin = granphon.paper_glass().linearize(A)
    assert lin.k_n * A**2 / 10 == pytest.approx(8.20e-2, abs=0.005e-2)
    assert lin.k_s * A**2 / 10 == pytest.approx(6.76e-2, abs=0.005e-2)


# --- bad input --------------------------------------------------------------------------
@pytest.mark.parametrize("nu", [-1.0, -1.5, 0.5, 0.7, np.nan, np.inf])
def test_poisson_outside_elastic_range_raises(nu):
    with pytest.raises(GranphonError, match="poisson"):
        HertzMindlin(E, nu, F0)


@pytest.mark.parametrize("nu", ["abc", None])
def test_non_numeric_poisson_raises_granphon_error(nu):
    with pytest.raises(GranphonError):
        HertzMindlin(E, nu, F0)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(young=-1.0),
        dict(young=np.nan),
        dict(young=0.0),
        dict(normal_force=0.0),
        dict(normal_force=-2e-3),
        dict(normal_force=np.nan),
        dict(g_b=-1.0),
        dict(g_t=np.nan),
    ],
)
def test_bad_hertz_parameters_raise(kwargs):
    with pytest.raises(GranphonError):
        HertzMindlin(**{**dict(young=E, poisson=NU, normal_force=F0), **kwargs})


@pytest.mark.parametrize("diameter", [0.0, -2e-3, np.nan, "2 mm"])
def test_bad_diameter_in_linearize_and_overlap_raises(diameter):
    law = HertzMindlin(E, NU, F0)
    with pytest.raises(GranphonError, match="diameter"):
        law.linearize(diameter)
    with pytest.raises(GranphonError, match="diameter"):
        law.overlap(diameter)


@pytest.mark.parametrize(
    "args",
    [
        (-1.0, 1.0),
        (0.0, 1.0),
        (np.nan, 1.0),
        (1.0, -1.0),
        (1.0, np.nan),
        (1.0, np.inf),
        (1.0, 1.0, -1.0, 0.0),
        (1.0, 1.0, 0.0, np.nan),
        ("stiff", 1.0),
    ],
)
def test_negative_or_nan_linear_stiffness_raises(args):
    with pytest.raises(GranphonError):
        LinearContact(*args)
