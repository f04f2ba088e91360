"""The polydisperse FCC study (granphon.disorder) and its figures, small."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import A

from granphon import GranphonError
from granphon.disorder import (
    PAPER_PRESSURE,
    AffineHertz,
    disorder_point,
    disordered_fcc,
    longitudinal_cutoff,
    longwave_fit,
)
from granphon.paper import STATIC_FORCE, paper_glass


def test_affine_hertz_is_hertz_mindlin_for_equal_beads_and_follows_the_overlap():
    law = paper_glass()
    affine = AffineHertz(law, A)
    r = np.array([A / 2])
    np.testing.assert_allclose(affine.stiffness(r, r)[0], law.stiffness(r, r)[0], rtol=1e-10)
    d0 = law.overlap(A)
    # twice the overlap: F ~ R*^(1/2) delta^(3/2) and k_n ~ (F R*)^(1/3) ~ (R* delta)^(1/2),
    # with R* grown by the factor 1 + d0 / a
    k2 = affine.stiffness(r + d0 / 2, r + d0 / 2)[0]
    expected = np.sqrt(2 * (1 + d0 / A)) * law.stiffness(r, r)[0]
    np.testing.assert_allclose(k2, expected, rtol=1e-10)
    # a gap: open, at the stiffness floor (1e-4 k_n0)
    k_open = affine.stiffness(r - d0, r - d0)[0]
    assert k_open[0] == pytest.approx(1e-4 * law.stiffness(r, r)[0][0], rel=1e-3)


def test_paper_pressure_and_cutoff():
    """p = 2 sqrt2 F / a^2 (12 contacts of force F per bead of volume a^3 / sqrt2) and
    omega_L^c = 2 pi x 95.1 kHz (the paper's)."""
    assert PAPER_PRESSURE == pytest.approx(12 * STATIC_FORCE * A / (6 * A**3 / np.sqrt(2)))
    assert longitudinal_cutoff() / (2 * np.pi) == pytest.approx(95.1e3, rel=1e-3)


def test_longwave_fit_recovers_speed_and_curvature():
    q = np.linspace(0.05, 0.4, 6) / A
    c, b = 300.0, 0.02 * A**2
    assert longwave_fit(q, c * q * (1 - b * q**2), points=4) == pytest.approx((c, b), rel=1e-10)


def test_ordered_point_lies_on_the_crystal_and_the_model():
    """Spread 0: the L and T peaks are the ordered bands; the long-wave speeds of the
    peaks and of the enhanced model (relaxed tensors) agree; nothing dies."""
    from granphon.paper import paper_crystal

    pt = disorder_point(0.0, (16, 2, 2), steps=40)
    bands = paper_crystal(orientation="layers").omega(pt.k)
    for p in "LT":
        gap = np.abs(pt.fits[p].omega[:, None] - bands).min(axis=1)
        assert gap.max() < 2e-3 * bands.max()
    assert all(np.isnan(pt.fits[p].cutoff) for p in "LTR")
    assert pt.longwave["L"][0] == pytest.approx(pt.model_speeds[2], rel=2e-3)
    assert pt.longwave["T"][0] == pytest.approx(pt.model_speeds[0], rel=2e-3)


def test_disordered_fcc_refuses_an_unknown_method():
    with pytest.raises(GranphonError, match="unknown method"):
        disordered_fcc(1e-5, (2, 2, 2), method="magic")


def test_disorder_figures_small(tmp_path):
    from granphon.figures.disorder import DISORDER_FIGURES, disorder_figures

    paths = disorder_figures(str(tmp_path), spreads=(0.0, 1e-5), cells=(8, 2, 2), steps=20)
    assert [p.split("/")[-1] for p in paths[:3]] == list(DISORDER_FIGURES)
    assert all((tmp_path / p.split("/")[-1]).stat().st_size > 1000 for p in paths[:3])
    assert "| 1e-05 |" in (tmp_path / "disorder_summary.md").read_text()
