"""A catalogue of bad and edge-case inputs (issue 9).

Each bad input must raise :class:`granphon.GranphonError` (a ``ValueError``) whose
message names the parameter and the fix; each valid edge case must give the right
answer.  On the command line: a non-zero exit, one paragraph on stderr, no traceback.

Cases are grouped by area; each entry is ``(id, thunk, pattern)`` where ``thunk()``
must raise a GranphonError whose message matches the regular expression ``pattern``
(case-insensitive).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from conftest import PAPER_LAW, RHO, A

import granphon as gp
import granphon.continuum


def _paper():
    return gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW)


def _atoms(positions, cell, pbc=True):
    from ase import Atoms

    return Atoms(numbers=[0] * len(positions), positions=positions, cell=cell, pbc=pbc)


class _Law(gp.contacts.ContactLaw):
    """A user law returning the given stiffnesses (to test what granphon accepts)."""

    def __init__(self, *values):
        self.values = values

    def stiffness(self, r_i, r_j):
        return self.values


def _wave(**kwargs):
    from granphon.simulate import wave_propagation

    args = {"n_layers": 8, "cross_section": (1, 1), "n_samples": 32, **kwargs}
    return wave_propagation(_paper(), args.pop("excitation", "L"), **args)


# --- packings (granphon.build) ---------------------------------------------------------
PACKINGS = [
    ("fcc-negative-diameter", lambda: gp.fcc(-1e-3, RHO), r"diameter"),
    ("fcc-zero-density", lambda: gp.fcc(A, 0.0), r"density"),
    # a 2 m bead in a 2 mm cell: ASE's neighbour search used to hang over ~1e9 images
    (
        "packing-diameter-in-mm-numbers",
        lambda: gp.make_packing(gp.fcc(A), diameter=2.0),
        r"diameters and positions are both in metres",
    ),
    (
        "packing-diameter-10x-cell",
        lambda: gp.make_packing(gp.fcc(A), diameter=10 * A),
        r"period.*metres",
    ),
    (
        "packing-positions-in-mm-numbers",
        lambda: gp.make_packing(_atoms([[0, 0, 0]], 2.0 * np.eye(3)), A, RHO),
        r"diameters and positions are both in metres",
    ),
    (
        "packing-diameter-wrong-length",
        lambda: gp.make_packing(gp.hcp(A), diameter=[A] * 3),
        r"diameter must be one number or one per bead.*2 bead",
    ),
    (
        "packing-diameter-2d",
        lambda: gp.make_packing(gp.hcp(A), diameter=[[A, A]]),
        r"diameter must be one number or one per bead",
    ),
    (
        "packing-diameter-text",
        lambda: gp.make_packing(gp.fcc(A), diameter="2mm"),
        r"diameter must be real numbers in m",
    ),
    (
        "packing-diameter-complex",
        lambda: gp.make_packing(gp.fcc(A), diameter=A + 1j),
        r"diameter must be real numbers",
    ),
    (
        "packing-density-text",
        lambda: gp.make_packing(gp.fcc(A), density="glass"),
        r"density must be real numbers in kg/m\^3",
    ),
    (
        "packing-negative-density",
        lambda: gp.make_packing(gp.fcc(A), density=-RHO),
        r"density.*positive",
    ),
    (
        "packing-nan-diameter",
        lambda: gp.make_packing(gp.fcc(A), diameter=np.nan),
        r"diameter.*finite",
    ),
    ("packing-not-atoms", lambda: gp.make_packing(None, A, RHO), r"ase\.Atoms"),
    (
        "packing-zero-volume",
        lambda: gp.make_packing(_atoms([[0, 0, 0]], [[A, 0, 0], [0, A, 0], [A, A, 0]]), A, RHO),
        r"zero volume.*independent cell vectors",
    ),
    (
        "packing-pbc-partly-false",
        lambda: gp.make_packing(_atoms([[0, 0, 0]], A * np.eye(3), [True, True, False]), A, RHO),
        r"not yet supported.*3D-periodic.*pbc = True",
    ),
    (
        "lattice-hcp-orientation",
        lambda: gp.lattice("hcp", orientation="cubic"),
        r"orientation.*'fcc' only",
    ),
    (
        "lattice-unknown-option",
        lambda: gp.lattice("fcc", spacing=1.0),
        r"does not take spacing.*orientation",
    ),
]


# --- contact laws (granphon.contacts) ----------------------------------------------------
CONTACT_LAWS = [
    ("linear-negative-k_n", lambda: gp.LinearContact(-1.0, 1.0), r"k_n"),
    ("hertz-poisson-0.7", lambda: gp.HertzMindlin(69e9, 0.7, 1e-3), r"poisson"),
    ("hertz-poisson-0.5", lambda: gp.HertzMindlin(69e9, 0.5, 1e-3), r"poisson.*\(-1, 0\.5\)"),
    ("hertz-poisson-minus-1", lambda: gp.HertzMindlin(69e9, -1.0, 1e-3), r"poisson"),
    ("hertz-young-inf", lambda: gp.HertzMindlin(np.inf, 0.3, 1e-3), r"young \(Pa\).*finite"),
    (
        "hertz-force-negative-diameter",
        lambda: gp.HertzMindlin(69e9, 0.3, 1e-3).normal_force_at(1e-8, -A),
        r"diameter.*positive",
    ),
    (
        "hertz-force-nan-overlap",
        lambda: gp.HertzMindlin(69e9, 0.3, 1e-3).normal_force_at(np.nan, A),
        r"overlap.*finite",
    ),
    (
        "hertz-stiffness-negative-radius",
        lambda: gp.HertzMindlin(69e9, 0.3, 1e-3).stiffness(-A / 2, A / 2),
        r"radii r_i.*positive",
    ),
    ("linear-k_n-zero", lambda: gp.LinearContact(0.0, 1.0), r"k_n.*positive"),
    ("linear-k_s-negative", lambda: gp.LinearContact(1.0, -1.0), r"k_s.*negative"),
    ("linear-g_b-nan", lambda: gp.LinearContact(1.0, 1.0, np.nan), r"g_b.*finite"),
    (
        "linear-with-rotational-negative",
        lambda: gp.LinearContact(1.0, 1.0).with_rotational(-1.0, 0.0),
        r"g_b",
    ),
]


# --- crystals and contact detection (granphon.crystal) -----------------------------------
CRYSTALS = [
    ("crystal-contact-not-a-law", lambda: gp.GranularCrystal(gp.fcc(A, RHO), 1.0), r"contact"),
    ("crystal-atoms-none", lambda: gp.GranularCrystal(None, PAPER_LAW), r"ase\.Atoms.*NoneType"),
    ("crystal-atoms-list", lambda: gp.GranularCrystal([[0, 0, 0]], PAPER_LAW), r"ase\.Atoms"),
    (
        "crystal-tolerance-0.6",
        lambda: gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW, 0.6),
        r"tolerance.*\(0, 0\.5\)",
    ),
    (
        "crystal-tolerance-text",
        lambda: gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW, "loose"),
        r"tolerance.*\(0, 0\.5\)",
    ),
    (
        "crystal-two-beads-same-place",
        lambda: gp.GranularCrystal(
            gp.make_packing(_atoms([[0, 0, 0]] * 2, A * np.eye(3)), A, RHO), PAPER_LAW
        ),
        r"beads 0 and 1 overlap: centre distance 0 m",
    ),
    (
        "crystal-bead-larger-than-period",
        lambda: gp.GranularCrystal(gp.make_packing(gp.fcc(A), diameter=1.05 * A), PAPER_LAW),
        r"larger than the shortest period.*metres",
    ),
    (
        "crystal-lonely-bead",
        lambda: gp.GranularCrystal(gp.make_packing(gp.sc(A), diameter=0.5 * A), PAPER_LAW),
        r"touch no other bead.*nearest neighbour at 0\.002 m.*metres",
    ),
    (
        "crystal-law-nan",
        lambda: gp.GranularCrystal(gp.fcc(A, RHO), _Law(1e5, np.nan, 0, 0)),
        r"_Law\.stiffness returned k_s = nan",
    ),
    (
        "crystal-law-k_n-negative",
        lambda: gp.GranularCrystal(gp.fcc(A, RHO), _Law(-1e5, 1e5, 0, 0)),
        r"k_n = -100000.0 N/m.*positive",
    ),
    (
        "crystal-law-wrong-shape",
        lambda: gp.GranularCrystal(gp.fcc(A, RHO), _Law(np.ones(5), 1e5, 0, 0)),
        r"k_n of shape \(5,\) for 12 contacts",
    ),
    (
        "crystal-law-three-values",
        lambda: gp.GranularCrystal(gp.fcc(A, RHO), _Law(1e5, 1e5, 0)),
        r"four values \(k_n, k_s, g_b, g_t\), got 3",
    ),
]


# --- wave vectors, modes, velocities (granphon.dynamics, granphon.velocity) -------------
WAVE_VECTORS = [
    (
        "omega-k-complex",
        lambda: _paper().omega(np.array([1000 + 5j, 0, 0])),
        r"complex.*evanescent.*not supported by omega",
    ),
    ("omega-k-complex-list", lambda: _paper().omega([[1000, 0, 1j]]), r"evanescent"),
    ("omega-k-huge-int", lambda: _paper().omega([10**400, 0, 0]), r"k must be real numbers"),
    (
        "modes-direction-mismatched",
        lambda: _paper().modes(np.zeros((4, 3)), direction=np.ones((2, 3))),
        r"direction of shape \(2, 3\) does not match",
    ),
    (
        "modes-direction-zero",
        lambda: _paper().modes(np.zeros(3), direction=[0, 0, 0]),
        r"direction must be a non-zero",
    ),
    (
        "modes-direction-complex",
        lambda: _paper().modes(np.zeros(3), direction=[1j, 0, 0]),
        r"direction has complex",
    ),
    ("omega-k-shape-2", lambda: _paper().omega([1.0, 2.0]), r"shape"),
    ("omega-k-nan", lambda: _paper().omega([np.nan, 0, 0]), r"NaN"),
]


# --- k-paths and band structures (granphon.bands) ----------------------------------------
PATHS = [
    ("path-unknown-point", lambda: _paper().band_structure("GQ", 10), r"unknown special"),
]


# --- continuum models (granphon.continuum) -----------------------------------------------
CONTINUUM = [
    (
        "model-unknown",
        lambda: gp.continuum.model("cosserrat", _paper()),
        r"unknown continuum model",
    ),
]


# --- simulation (granphon.simulate) ------------------------------------------------------
SIMULATION = [
    (
        "simulate-unknown-excitation",
        lambda: __import__("granphon.simulate").simulate.wave_propagation(_paper(), "Q"),
        r"excitation",
    ),
    ("simulate-n_layers-1", lambda: _wave(n_layers=1), r"n_layers.*>= 4"),
    ("simulate-amplitude-0", lambda: _wave(amplitude=0.0), r"amplitude \(m/s\).*positive"),
    ("simulate-sample_dt-negative", lambda: _wave(sample_dt=-1e-6), r"sample_dt \(s\)"),
    (
        "simulate-direction-not-normal-to-planes",
        lambda: _wave(direction=(1, 0.3, 0.1)),
        r"not normal to a lattice plane",
    ),
    ("simulate-direction-zero", lambda: _wave(direction=(0, 0, 0)), r"direction.*non-zero"),
    ("simulate-cross-section-zero", lambda: _wave(cross_section=(0, 1)), r"cross_section"),
    ("simulate-accuracy-text", lambda: _wave(accuracy="fine"), r"accuracy.*positive"),
    (
        "simulate-not-a-crystal",
        lambda: __import__("granphon.simulate").simulate.wave_propagation(gp.fcc(A, RHO)),
        r"GranularCrystal.*got Atoms",
    ),
    (
        "simulate-sample_dt-in-us-numbers",
        lambda: _wave(sample_dt=1.0),
        r"undersamples.*sample_dt is in seconds",
    ),
    (
        "simulate-sample_dt-tiny",
        lambda: _wave(sample_dt=1e-300),
        r"shorter than one period.*sample_dt is in seconds",
    ),
    ("simulate-n_samples-huge", lambda: _wave(n_samples=10**12), r"GiB.*n_samples"),
    ("simulate-n_layers-huge", lambda: _wave(n_layers=10**9), r"beads.*fewer layers"),
]


# --- phonopy, files (granphon.io) --------------------------------------------------------
INTERCHANGE = [
    (
        "extxyz-missing-file",
        lambda: __import__("granphon.io.ase").io.ase.read_extxyz("/nonexistent/x.extxyz"),
        r"not found|does not exist|no such file",
    ),
]


CASES = PACKINGS + CONTACT_LAWS + CRYSTALS + WAVE_VECTORS + PATHS + CONTINUUM + SIMULATION
CASES += INTERCHANGE


@pytest.mark.parametrize("thunk, pattern", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_raises_granphon_error(thunk, pattern):
    with pytest.raises(gp.GranphonError) as info:
        thunk()
    assert re.search(pattern, str(info.value), re.IGNORECASE), str(info.value)


def test_case_ids_are_unique():
    ids = [c[0] for c in CASES]
    assert len(ids) == len(set(ids))


# --- the command line: non-zero exit, one paragraph, no traceback ------------------------
CLI = [
    ("cli-unknown-lattice", ["bands", "diamondx", "--out", "{tmp}/x.png"], r"lattice|file"),
]


@pytest.mark.parametrize("argv, pattern", [c[1:] for c in CLI], ids=[c[0] for c in CLI])
def test_cli_bad_input_exits_with_one_paragraph(argv, pattern, tmp_path, capsys):
    from granphon.cli import main

    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    err = capsys.readouterr().err
    assert code not in (0, None)
    assert "Traceback" not in err
    assert re.search(pattern, err, re.IGNORECASE), err
    assert "\n\n" not in err.strip()


# --- valid edge cases: the right answer ---------------------------------------------------
def test_edge_case_gamma_point_has_three_zero_frequencies():
    omega = _paper().omega(np.zeros(3))
    assert np.count_nonzero(omega < 1e-7 * omega.max()) == 3
