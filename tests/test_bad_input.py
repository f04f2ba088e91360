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


# --- packings (granphon.build) ---------------------------------------------------------
PACKINGS = [
    ("fcc-negative-diameter", lambda: gp.fcc(-1e-3, RHO), r"diameter"),
    ("fcc-zero-density", lambda: gp.fcc(A, 0.0), r"density"),
]


# --- contact laws (granphon.contacts) ----------------------------------------------------
CONTACT_LAWS = [
    ("linear-negative-k_n", lambda: gp.LinearContact(-1.0, 1.0), r"k_n"),
    ("hertz-poisson-0.7", lambda: gp.HertzMindlin(69e9, 0.7, 1e-3), r"poisson"),
]


# --- crystals and contact detection (granphon.crystal) -----------------------------------
CRYSTALS = [
    ("crystal-contact-not-a-law", lambda: gp.GranularCrystal(gp.fcc(A, RHO), 1.0), r"contact"),
]


# --- wave vectors, modes, velocities (granphon.dynamics, granphon.velocity) -------------
WAVE_VECTORS = [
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
