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


def _diamond():
    """Frictional diamond: six zero modes at k = 0 (three translations, three gear modes)."""
    from ase.build import bulk

    atoms = gp.make_packing(bulk("C", "diamond", a=4 * A / np.sqrt(3)), diameter=A, density=RHO)
    return gp.GranularCrystal(atoms, PAPER_LAW)


def _velocity():
    import granphon.velocity

    return granphon.velocity


def _longwave():
    import granphon.longwave

    return granphon.longwave


def _spacegroup():
    import granphon.spacegroup

    return granphon.spacegroup


def _mechanisms():
    import granphon.mechanisms

    return granphon.mechanisms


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
    # long-wave limit, velocities, Miller directions (granphon.velocity, granphon.longwave)
    (
        "velocity-acoustic-tensor-gear-modes",
        lambda: _velocity().acoustic_tensor(_diamond()),
        r"gear modes.*sound_speeds.*long_wave_branches",
    ),
    (
        "velocity-slowness-plane-zero-first-axis",
        lambda: _velocity().slowness_surface(_paper(), plane=[[0, 0, 0], [1, 0, 0]]),
        r"plane.*two axes",
    ),
    (
        "velocity-phase-wavenumber-shape",
        lambda: _paper().phase_velocity(np.ones((2, 3)), wavenumber=[1.0, 2.0, 3.0]),
        r"wavenumber has shape \(3,\).*one per point",
    ),
    (
        "velocity-phase-wavenumber-text",
        lambda: _paper().phase_velocity((1, 0, 0), wavenumber="fast"),
        r"wavenumber must be positive and finite \(rad/m\)",
    ),
    (
        "velocity-group-direction-shape",
        lambda: _paper().group_velocity(np.zeros((2, 3)), direction=np.ones((3, 3))),
        r"direction has shape \(3,\)",
    ),
    (
        "velocity-sound-speeds-of-atoms",
        lambda: _velocity().sound_speeds(gp.fcc(A, RHO), (1, 0, 0)),
        r"sound_speeds needs a granphon.GranularCrystal.*GranularCrystal\(atoms, law\)",
    ),
    (
        "velocity-sound-speeds-no-direction",
        lambda: _velocity().sound_speeds(_paper()),
        r"exactly one of direction=.*miller=",
    ),
    (
        "velocity-sound-speeds-direction-and-miller",
        lambda: _velocity().sound_speeds(_paper(), (1, 1, 1), miller="1,1,1"),
        r"exactly one of direction=.*--miller",
    ),
    (
        "longwave-branches-of-atoms",
        lambda: _longwave().long_wave_branches(gp.fcc(A, RHO), (1, 0, 0)),
        r"long_wave_branches needs a granphon.GranularCrystal",
    ),
    (
        "longwave-tolerance-negative",
        lambda: _longwave().long_wave_branches(_paper(), (1, 0, 0), tolerance=-1.0),
        r"tolerance .*positive",
    ),
    (
        "longwave-tolerance-nan",
        lambda: _longwave().long_wave_branches(_paper(), (1, 0, 0), tolerance=np.nan),
        r"tolerance .*finite",
    ),
    (
        "longwave-zero-modes-tolerance-zero",
        lambda: _longwave().zero_modes(_paper(), tolerance=0.0),
        r"tolerance .*positive",
    ),
    (
        "longwave-miller-non-integer",
        lambda: _longwave().long_wave_branches(_paper(), miller="1.5,1,1"),
        r"miller must be 3 integer indices \[uvw\]",
    ),
    (
        "longwave-miller-two-indices",
        lambda: _velocity().sound_speeds(_paper(), miller=[1, 1]),
        r"miller must be 3 integer indices.*e\.g\. '1,1,1'",
    ),
    (
        "longwave-miller-all-zero",
        lambda: _longwave().long_wave_branches(_paper(), miller="0,0,0"),
        r"miller indices .* all zero",
    ),
    (
        "longwave-miller-text",
        lambda: _spacegroup().miller_direction(gp.fcc(A, RHO), "x,y,z"),
        r"miller must be 3 integer",
    ),
    (
        "longwave-miller-four-index-on-cubic",
        lambda: _spacegroup().miller_direction(gp.fcc(A, RHO), [1, 1, -2, 0]),
        r"four-index miller .* hexagonal.*give three indices",
    ),
    (
        "longwave-miller-four-index-wrong-t",
        lambda: _spacegroup().miller_direction(gp.hcp(A, RHO), [1, 1, 1, 0]),
        r"t = -\(u \+ v\) = -2.*fix the third index",
    ),
    (
        "modes-zero-mode-report-no-samples",
        lambda: _mechanisms().zero_mode_report(_paper(), n_samples=0),
        r"n_samples .* integer >= 1",
    ),
    (
        "modes-zero-mode-report-tolerance-nan",
        lambda: _mechanisms().zero_mode_report(_paper(), tolerance=np.nan),
        r"tolerance .*finite",
    ),
    (
        "modes-zero-mode-report-tolerance-above-one",
        lambda: _mechanisms().zero_mode_report(_paper(), tolerance=2.0),
        r"tolerance .*below 1",
    ),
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
    # long-wavelength comparison (granphon.continuum.long_wavelength)
    (
        "longwave-continuum-ka-max-text",
        lambda: gp.continuum.long_wavelength(_paper(), (1, 0, 0), ka_max="big"),
        r"ka_max \(largest sampled k a, dimensionless\) must be a number",
    ),
    (
        "longwave-continuum-ka-max-none",
        lambda: gp.continuum.long_wavelength(_paper(), (1, 0, 0), ka_max=None),
        r"ka_max .* must be a number",
    ),
    (
        "longwave-continuum-direction-and-miller",
        lambda: gp.continuum.long_wavelength(_paper(), "1,1,1", miller="1,1,1"),
        r"exactly one of direction=.*miller=",
    ),
    (
        "longwave-continuum-miller-four-index-on-cubic",
        lambda: gp.continuum.long_wavelength(_paper(), miller="1,1,-2,0"),
        r"four-index miller .* hexagonal",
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


def test_cli_long_wavelength_direction_and_miller_are_exclusive(capsys):
    """--direction and --miller together, and a bad --miller: a non-zero exit and one
    paragraph naming the option, no traceback."""
    from granphon.cli import main

    for argv, pattern in (
        (
            ["--direction", "1,1,1", "--miller", "1,1,1"],
            r"--miller: not allowed with .*--direction",
        ),
        (["--miller", "1,1"], r"miller must be 3 integer indices"),
        (["--miller", "1,1,1,0"], r"four-index miller .* hexagonal"),
    ):
        try:
            code = main(["long-wavelength", "fcc", *argv])
        except SystemExit as exc:
            code = exc.code
        err = capsys.readouterr().err
        assert code not in (0, None) and "Traceback" not in err
        assert re.search(pattern, err), err


def test_edge_case_gear_modes_give_six_sound_speeds():
    """Valid edge case: frictional diamond has six branches leaving omega = 0 (three
    zero modes more than translations at Gamma, counted by the general solver)."""
    crystal = _diamond()
    w = crystal.omega(np.zeros(3))
    assert np.count_nonzero(w < 1e-6 * w.max()) == 6
    assert _velocity().sound_speeds(crystal, (0.3, -0.5, 0.8)).shape == (6,)
