"""A catalogue of bad and edge-case inputs (issue 9).

Each bad input must raise :class:`granphon.GranphonError` (a ``ValueError``) whose
message names the parameter and the fix; each valid edge case must give the right
answer.  On the command line: a non-zero exit, one paragraph on stderr, no traceback.

Cases are grouped by area; each entry is ``(id, thunk, pattern)`` where ``thunk()``
must raise a GranphonError whose message matches the regular expression ``pattern``
(case-insensitive).
"""

from __future__ import annotations

import functools
import os
import re
import tempfile

import numpy as np
import pytest
from conftest import PAPER_LAW, RHO, A

import granphon as gp
import granphon.continuum


def _paper():
    return gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW)


@functools.lru_cache(maxsize=1)
def _paper_ph():
    return _paper().to_phonopy()


def _bandpath(cell, spec="GX", npoints=5):
    """ASE's BandPath for ``cell`` (m): ASE cannot classify a cell in metres, so the
    path is made on the cell in bead diameters and given back the cell in metres."""
    from ase.cell import Cell
    from ase.dft.kpoints import BandPath

    bp = Cell(np.asarray(cell) / A).bandpath(spec, npoints=npoints)
    return BandPath(np.asarray(cell), bp.kpts, bp.special_points, bp.path)


def _text_file(text, name="band.yaml", mode="w"):
    path = os.path.join(tempfile.mkdtemp(), name)
    with open(path, mode) as fh:
        fh.write(text)
    return path


@functools.lru_cache(maxsize=1)
def _band_yaml_text():
    path = os.path.join(tempfile.mkdtemp(), "band.yaml")
    _paper().band_structure("GX", 4).write_band_yaml(path)
    with open(path) as fh:
        return fh.read()


def _read_yaml(text, mode="w"):
    from granphon.io.band_yaml import read_band_yaml

    return read_band_yaml(_text_file(text, mode=mode))


def _lw(crystal=None, direction=(1, 0, 0), **kwargs):
    crystal = _paper() if crystal is None else crystal
    return gp.continuum.long_wavelength(crystal, direction, **kwargs)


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
        r"degenerate.*independent cell vectors",
    ),
    (
        "packing-layer-k-out-of-plane",
        lambda: gp.GranularCrystal(
            gp.make_packing(_atoms([[0, 0, 0]], A * np.eye(3), [True, True, False]), A, RHO),
            PAPER_LAW,
        ).omega([0, 0, 10.0]),
        r"out of the periodic directions.*drop the component",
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
    (
        "path-2d-name-on-3d-packing",
        lambda: _paper().band_structure("GMKG", 10),
        r"unknown special point.*'M'.*FCC",
    ),
    ("path-unknown-point", lambda: _paper().band_structure("GQ", 10), r"unknown special"),
    ("path-empty-string", lambda: _paper().band_structure("", 10), r"empty.*'GX'"),
    ("path-trailing-comma", lambda: _paper().band_structure("GX,", 10), r"empty segment"),
    ("path-leading-comma", lambda: _paper().band_structure(",GX", 10), r"empty segment"),
    ("path-double-comma", lambda: _paper().band_structure("GX,,KL", 10), r"empty segment"),
    ("path-one-point-string", lambda: _paper().band_structure("G", 10), r"single k-point"),
    ("path-zero-length", lambda: _paper().band_structure("GG", 10), r"single k-point"),
    (
        "path-one-point-explicit",
        lambda: _paper().band_structure([("G", (0, 0, 0))], 10),
        r"single k-point.*crystal\.modes",
    ),
    ("path-lone-point-segment", lambda: _paper().band_structure("GX,L", 10), r"'L'.*single"),
    (
        "path-explicit-lone-segment",
        lambda: _paper().band_structure(
            [("G", (0, 0, 0)), ("X", (0.5, 0, 0.5)), None, ("L", (0.5, 0.5, 0.5))], 10
        ),
        r"'L'.*single point",
    ),
    (
        "path-npoints-1e9",
        lambda: _paper().band_structure("GX", 10**9),
        r"npoints=1000000000.*GB.*MAX_BAND_BYTES.*npoints <=",
    ),
    ("path-npoints-2.5", lambda: _paper().band_structure("GX", 2.5), r"npoints.*integer"),
    ("path-npoints-0", lambda: _paper().band_structure("GX", 0), r"npoints.*>= 2"),
    ("path-npoints-string", lambda: _paper().band_structure("GX", "ten"), r"npoints"),
    (
        "path-label-not-string",
        lambda: _paper().band_structure([(1, (0, 0, 0)), ("X", (0.5, 0, 0.5))], 10),
        r"label 1 .*string",
    ),
    (
        "path-label-two-names",
        lambda: _paper().band_structure([("GX", (0, 0, 0)), ("X", (0.5, 0, 0.5))], 10),
        r"'GX'.*not one point name",
    ),
    (
        "path-label-with-comma",
        lambda: _paper().band_structure([("G,", (0, 0, 0)), ("X", (0.5, 0, 0.5))], 10),
        r"not one point name",
    ),
    (
        "path-point-two-coordinates",
        lambda: _paper().band_structure([("G", (0, 0)), ("X", (0.5, 0, 0.5))], 10),
        r"three finite fractional",
    ),
    (
        "path-point-nan",
        lambda: _paper().band_structure([("G", (np.nan, 0, 0)), ("X", (0.5, 0, 0.5))], 10),
        r"finite",
    ),
    ("path-not-a-path", lambda: _paper().band_structure(42, 10), r"explicit path must be"),
    ("path-lower-case", lambda: _paper().band_structure("gx", 10), r"unknown special.*known"),
    (
        "path-bandpath-other-orientation",
        lambda: _paper().band_structure(_bandpath(gp.fcc(A, RHO, orientation="cubic").cell)),
        r"another cell.*band_structure\('GX'\)",
    ),
    (
        "path-bandpath-other-size",
        lambda: _paper().band_structure(_bandpath(gp.fcc(A, RHO).cell[:] * 1e3)),
        r"another cell.*orientation or size",
    ),
    ("path-unit-khz", lambda: _paper().band_structure("GX", 5).to_ase("khz"), r"kHz"),
    (  # the cubic cell of FCC is a 4-bead supercell: ASE's X there is FCC's (1/2) X
        "path-bandpath-conventional-cell",
        lambda: gp.GranularCrystal(gp.fcc(A, RHO, orientation="cubic"), PAPER_LAW).band_structure(
            _bandpath(np.eye(3) * A * np.sqrt(2))
        ),
        r"another cell",
    ),
    (
        "path-atoms-not-crystal",
        lambda: __import__("granphon.bands").bands.band_structure(gp.fcc(A, RHO), "GX"),
        r"GranularCrystal\(atoms, contact\)",
    ),
]


# --- continuum models (granphon.continuum) -----------------------------------------------
CONTINUUM = [
    (
        "model-unknown",
        lambda: gp.continuum.model("cosserrat", _paper()),
        r"unknown continuum model",
    ),
    ("lw-npoints-4.7", lambda: _lw(npoints=4.7), r"npoints.*integer >= 4.*4\.7"),
    ("lw-npoints-string", lambda: _lw(npoints="abc"), r"npoints.*integer"),
    ("lw-npoints-3", lambda: _lw(npoints=3), r"npoints.*>= 4"),
    ("lw-ka-max-string", lambda: _lw(ka_max="x"), r"ka_max.*number"),
    ("lw-ka-max-zero", lambda: _lw(ka_max=0.0), r"ka_max.*positive"),
    ("lw-ka-max-large", lambda: _lw(ka_max=2.0), r"ka_max.*0\.5"),
    ("lw-direction-zero", lambda: _lw(direction=(0, 0, 0)), r"zero length.*non-zero"),
    ("lw-direction-2-components", lambda: _lw(direction=(1, 0)), r"direction.*3 finite"),
    ("lw-direction-nan", lambda: _lw(direction=(np.nan, 0, 0)), r"direction.*finite"),
    ("lw-direction-word", lambda: _lw(direction="x"), r"direction.*'1,0,0'"),
    ("lw-models-none", lambda: _lw(models=None), r"models must be.*models='enhanced'"),
    ("lw-models-typo-in-string", lambda: _lw(models="enhanced,cosserrat"), r"'cosserrat'"),
    ("lw-atoms-not-crystal", lambda: _lw(crystal=gp.fcc(A, RHO)), r"GranularCrystal\(atoms"),
    (
        "lw-free-rotations",
        lambda: _lw(crystal=gp.GranularCrystal(gp.fcc(A, RHO), gp.LinearContact(1e5, 0.0))),
        r"k_s > 0",
    ),
    (
        "model-atoms-not-crystal",
        lambda: gp.continuum.model("enhanced", gp.fcc(A, RHO)),
        r"GranularCrystal",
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
@functools.cache
def _files() -> str:
    """A directory of bad structure files (shared by INTERCHANGE and CLI): an empty
    extxyz, garbage with an extxyz and an unknown suffix, a plain extxyz of the paper's
    FCC in metres without per-bead arrays, an existing figure and a directory."""
    import ase.io

    root = tempfile.mkdtemp(prefix="granphon-bad-input-")
    open(os.path.join(root, "empty.extxyz"), "w").close()
    with open(os.path.join(root, "broken.extxyz"), "w") as fh:
        fh.write("2\nLattice=oops\nX 0 0\n")
    with open(os.path.join(root, "junk.foo"), "w") as fh:
        fh.write("not a structure\n")
    with open(os.path.join(root, "exists.png"), "w") as fh:
        fh.write("keep")
    os.mkdir(os.path.join(root, "adir"))
    plain = gp.fcc(A, RHO)
    del plain.arrays["diameter"], plain.arrays["density"]
    ase.io.write(os.path.join(root, "plain.extxyz"), plain, format="extxyz")
    angstrom = plain.copy()
    angstrom.set_cell(np.asarray(plain.cell) * 1e3 * 3.6, scale_atoms=True)  # 3.6 "m" cube
    ase.io.write(os.path.join(root, "angstrom.cif"), angstrom)
    slab = gp.fcc(A, RHO)
    slab.pbc = [True, True, False]
    ase.io.write(os.path.join(root, "slab.extxyz"), slab, format="extxyz")
    overlap = gp.fcc(A, RHO)
    overlap.arrays["diameter"][:] = 1.1 * A
    ase.io.write(os.path.join(root, "overlap.extxyz"), overlap, format="extxyz")
    return root


def _f(name: str) -> str:
    return os.path.join(_files(), name)


def _io_ase():
    import granphon.io.ase

    return granphon.io.ase


INTERCHANGE = [
    (
        "extxyz-missing-file",
        lambda: __import__("granphon.io.ase").io.ase.read_extxyz("/nonexistent/x.extxyz"),
        r"not found|does not exist|no such file",
    ),
    ("extxyz-empty-file", lambda: _io_ase().read_extxyz(_f("empty.extxyz")), r"empty.*no struct"),
    ("extxyz-is-directory", lambda: _io_ase().read_extxyz(_f("adir")), r"adir is a directory"),
    ("extxyz-garbage", lambda: _io_ase().read_extxyz(_f("broken.extxyz")), r"cannot read.*broken"),
    (
        "extxyz-plain-no-diameter",
        lambda: _io_ase().read_extxyz(_f("plain.extxyz")),
        r"'diameter'.*make_packing",
    ),
    (
        "structure-missing-file",
        lambda: _io_ase().read_structure("/nonexistent/x.cif"),
        r"file not found: /nonexistent/x.cif",
    ),
    (
        "structure-unknown-type",
        lambda: _io_ase().read_structure(_f("junk.foo")),
        r"junk.foo: unknown file type.*extxyz.*cif",
    ),
    (
        "structure-plain-no-density",
        lambda: _io_ase().read_structure(_f("plain.extxyz"), diameter=A),
        r"'density'",
    ),
    (
        "structure-plain-negative-diameter",
        lambda: _io_ase().read_structure(_f("plain.extxyz"), diameter=-A, density=RHO),
        r"'diameter' must be positive",
    ),
    (
        "extxyz-write-to-directory",
        lambda: _io_ase().write_extxyz(_f("adir"), gp.fcc(A, RHO)),
        r"is a directory",
    ),
    (
        "output-is-an-input",
        lambda: __import__("granphon.io").io.check_output_path(
            _f("plain.extxyz"), inputs=[_f("plain.extxyz")]
        ),
        r"plain.extxyz'.*input file.*another output",
    ),
    (
        "extxyz-write-under-a-file",
        lambda: _io_ase().write_extxyz(_f("junk.foo") + "/x.extxyz", gp.fcc(A, RHO)),
        r"is a file, not a directory",
    ),
    # FCC, paper's orientation: a_2 = (0, a, 0) is a contact, and in an n-fold supercell
    # along a_2 the contacts +a_2 and -a_2 differ by 2 a_2: they land on the same pair for
    # n = 1 (each onto the bead's own image) and n = 2, so n = 3 on every axis is smallest
    ("phonopy-supercell-1", lambda: _paper().to_phonopy(supercell=1), r"too small.*\(3, 3, 3\)"),
    (
        "phonopy-supercell-1-1-2",
        lambda: _paper().to_phonopy(supercell=(1, 1, 2)),
        r"too small.*supercell=\(3, 3, 3\)",
    ),
    ("phonopy-supercell-negative", lambda: _paper().to_phonopy(supercell=-3), r">= 1"),
    ("phonopy-supercell-zero-axis", lambda: _paper().to_phonopy(supercell=(3, 0, 3)), r">= 1"),
    ("phonopy-supercell-2.5", lambda: _paper().to_phonopy(supercell=2.5), r"non-integer"),
    (
        "phonopy-supercell-left-handed",
        lambda: _paper().to_phonopy(supercell=-3 * np.eye(3)),
        r"determinant -27.*positive",
    ),
    (
        "phonopy-supercell-singular",
        lambda: _paper().to_phonopy(supercell=[[3, 0, 0], [3, 0, 0], [0, 0, 3]]),
        r"determinant 0",
    ),
    (
        "phonopy-supercell-shape",
        lambda: _paper().to_phonopy(supercell=[[3, 0, 0], [0, 3, 0]]),
        r"shape \(2, 3\).*\(3, 3\)",
    ),
    ("phonopy-supercell-string", lambda: _paper().to_phonopy(supercell="big"), r"supercell="),
    (
        "phonopy-k-to-q-shape",
        lambda: __import__("granphon.io.phonopy").io.phonopy.k_to_q(_paper_ph(), [1.0, 2.0]),
        r"shape",
    ),
    (
        "phonopy-q-to-k-shape",
        lambda: __import__("granphon.io.phonopy").io.phonopy.q_to_k(_paper_ph(), [[0.1, 0.2]]),
        r"q must be.*\(\.\.\., 3\)",
    ),
    (
        "phonopy-q-to-k-nan",
        lambda: __import__("granphon.io.phonopy").io.phonopy.q_to_k(_paper_ph(), [np.nan, 0, 0]),
        r"finite",
    ),
    (
        "phonopy-k-to-q-not-phonopy",
        lambda: __import__("granphon.io.phonopy").io.phonopy.k_to_q(_paper(), [1.0, 0, 0]),
        r"to_phonopy\(\)",
    ),
    (
        "band-yaml-missing-file",
        lambda: __import__("granphon.io.band_yaml").io.band_yaml.read_band_yaml("/nonexist/b.yaml"),
        r"/nonexist/b\.yaml.*no such file",
    ),
    (
        "band-yaml-directory",
        lambda: __import__("granphon.io.band_yaml").io.band_yaml.read_band_yaml(
            tempfile.gettempdir()
        ),
        r"directory",
    ),
    ("band-yaml-empty", lambda: _read_yaml(""), r"band\.yaml.*empty"),
    ("band-yaml-garbage", lambda: _read_yaml("phonon: [unclosed"), r"not valid YAML"),
    ("band-yaml-binary", lambda: _read_yaml(bytes(range(256)), mode="wb"), r"not a text"),
    ("band-yaml-no-phonon", lambda: _read_yaml("nqpoint: 3\nnpath: 1\n"), r"no 'phonon'"),
    ("band-yaml-plain-text", lambda: _read_yaml("hello world"), r"not a band\.yaml"),
    (
        "band-yaml-missing-distance",
        lambda: _read_yaml(_band_yaml_text().replace("  distance:", "  dist:", 1)),
        r"distances.*missing 'distance'",
    ),
    (
        "band-yaml-segment-count",
        lambda: _read_yaml(
            _band_yaml_text().replace("segment_nqpoint:\n- 4", "segment_nqpoint:\n- 5")
        ),
        r"segment_nqpoint.*sum 5",
    ),
    (
        "band-yaml-ragged-bands",
        lambda: _read_yaml(_band_yaml_text().replace("  - # 6\n    frequency:", "    other:", 1)),
        r"band frequencies",
    ),
    (
        "band-yaml-read-file-descriptor",
        lambda: __import__("granphon.io.band_yaml").io.band_yaml.read_band_yaml(0),
        r"file name",
    ),
    (
        "band-yaml-write-unit-rad-s",
        lambda: (
            _paper().band_structure("GX", 4).write_band_yaml(_text_file(""), True, unit="rad/s")
        ),
        r"Hz, kHz, THz",
    ),
    (
        "band-yaml-write-crystal-is-atoms",
        lambda: (
            _paper()
            .band_structure("GX", 4)
            .write_band_yaml(_text_file(""), True, crystal=gp.fcc(A, RHO))
        ),
        r"crystal=.*GranularCrystal",
    ),
    (
        "band-yaml-write-to-directory",
        lambda: _paper().band_structure("GX", 4).write_band_yaml(tempfile.mkdtemp()),
        r"directory",
    ),
    (
        "band-yaml-write-unit-khz",
        lambda: (
            _paper()
            .band_structure("GX", 4)
            .write_band_yaml(_text_file("", "b.yaml"), True, unit="khz")
        ),
        r"kHz",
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
#: ``{tmp}`` is the test's own directory (outputs), ``{files}`` that of :func:`_files`.
_OUT = ["--out", "{tmp}/x.png"]
CLI = [
    ("cli-unknown-lattice", ["bands", "diamondx", *_OUT], r"lattice|file"),
    (
        "cli-unknown-lattice-lists-lattices-and-files",
        ["bands", "diamondx", *_OUT],
        r"fcc, hcp, bcc, sc, or give the path of a structure file",
    ),
    ("cli-missing-file", ["bands", "{tmp}/rs.extxyz", *_OUT], r"file not found: .*rs\.extxyz"),
    ("cli-missing-file-no-suffix", ["bands", "{tmp}/sub/rs", *_OUT], r"file not found"),
    ("cli-empty-extxyz", ["bands", "{files}/empty.extxyz", *_OUT], r"empty\.extxyz.*no struct"),
    ("cli-broken-extxyz", ["bands", "{files}/broken.extxyz", *_OUT], r"cannot read .*broken"),
    (
        "cli-unknown-file-type",
        ["bands", "{files}/junk.foo", *_OUT],
        r"junk\.foo: unknown file type.*ase info --formats",
    ),
    ("cli-structure-is-directory", ["bands", "{files}/adir", *_OUT], r"adir is a directory"),
    (
        "cli-angstrom-cif-says-metres",
        ["bands", "{files}/angstrom.cif", *_OUT],
        r"fill only .* of the cell.*metres",
    ),
    (
        "cli-file-not-periodic",
        ["bands", "{files}/slab.extxyz", "--models", "enhanced", *_OUT],
        r"2D-periodic packing has no cell volume.*need a 3D crystal",
    ),
    (
        "cli-overlapping-beads",
        ["bands", "{files}/overlap.extxyz", *_OUT],
        r"larger than the shortest period.*metres",
    ),
    (
        "cli-orientation-not-fcc",
        ["bands", "hcp", "--orientation", "cubic", *_OUT],
        r"--orientation applies to the built-in fcc lattice only",
    ),
    ("cli-tolerance-0.7", ["bands", "--tolerance", "0.7", *_OUT], r"--tolerance must be"),
    ("cli-diameter-negative", ["bands", "--diameter", "-1", *_OUT], r"--diameter.*positive"),
    ("cli-diameter-text", ["bands", "--diameter", "2mm", *_OUT], r"--diameter.*number"),
    ("cli-density-zero", ["bands", "--density", "0", *_OUT], r"--density.*positive"),
    ("cli-young-nan", ["bands", "--young", "nan", *_OUT], r"--young.*finite"),
    ("cli-poisson-0.6", ["bands", "--poisson", "0.6", *_OUT], r"--poisson.*\(-1, 0\.5\)"),
    ("cli-poisson-inf", ["bands", "--poisson", "inf", *_OUT], r"--poisson.*finite"),
    ("cli-normal-force-zero", ["bands", "--normal-force", "0", *_OUT], r"--normal-force"),
    ("cli-k-n-negative", ["bands", "--k-n", "-5", *_OUT], r"--k-n.*positive"),
    ("cli-k-s-without-k-n", ["bands", "--k-s", "1e5", *_OUT], r"--k-s needs --k-n"),
    ("cli-g-b-rel-negative", ["bands", "--g-b-rel", "-1", *_OUT], r"--g-b-rel.*negative"),
    ("cli-g-t-negative", ["bands", "--g-t=-1e-3", *_OUT], r"--g-t.*negative"),
    (
        "cli-g-b-and-g-b-rel",
        ["bands", "--g-b", "1", "--g-b-rel", "0.1", *_OUT],
        r"either --g-b .* or --g-b-rel",
    ),
    ("cli-points-zero", ["bands", "--points", "0", *_OUT], r"--points must be an integer >= 2"),
    ("cli-points-text", ["bands", "--points", "many", *_OUT], r"--points"),
    ("cli-path-unknown-point", ["bands", "--path", "GQ", *_OUT], r"--path: unknown special"),
    ("cli-path-empty", ["bands", "--path", "", *_OUT], r"--path '' has no special points"),
    ("cli-path-single-point", ["bands", "--path", "G", *_OUT], r"path.*(point|distance)"),
    ("cli-path-commas", ["bands", "--path", ",", *_OUT], r"--path.*auto"),
    ("cli-unit-lower-case", ["bands", "--unit", "khz", *_OUT], r"--unit.*kHz"),
    ("cli-models-unknown", ["bands", "--models", "foo", *_OUT], r"--models: unknown continuum"),
    ("cli-models-empty", ["bands", "--models", ",", *_OUT], r"--models ',' names no"),
    ("cli-color-by-unknown", ["bands", "--color-by", "mode", *_OUT], r"--color-by"),
    ("cli-out-directory", ["bands", "--out", "{files}/adir"], r"--out: .*is a directory"),
    ("cli-out-suffix", ["bands", "--out", "{tmp}/x.jpg2"], r"--out: .*\.png, \.pdf, \.svg"),
    ("cli-out-only-suffix", ["bands", "--out", "{tmp}/.png"], r"--out: .*file name before"),
    (
        "cli-data-is-the-input",
        ["bands", "{files}/plain.extxyz", *_OUT, "--data", "{files}/plain.extxyz"],
        r"--data: .*plain.extxyz'.*input file",
    ),
    (
        "cli-out-is-the-input",
        ["bands", "{files}/plain.extxyz", "--out", "{files}/plain.extxyz", "--force"],
        r"--out: .*plain.extxyz'.*input file",
    ),
    (
        "cli-out-under-a-file",
        ["bands", "--out", "{files}/exists.png/x.png"],
        r"--out: .*is a file, not a directory",
    ),
    (
        "cli-data-missing-directory",
        ["bands", *_OUT, "--data", "{tmp}/nope/x.csv"],
        r"--data: .*does not exist.*mkdir",
    ),
    ("cli-data-suffix", ["bands", *_OUT, "--data", "{tmp}/x.txt"], r"--data: .*\.csv, \.json"),
    ("cli-dos-mesh-zero", ["dos", "--mesh", "0", *_OUT], r"--mesh values must be at least 1"),
    ("cli-dos-mesh-two", ["dos", "--mesh", "2", "2", *_OUT], r"--mesh takes one or three"),
    ("cli-dos-sigma-negative", ["dos", "--sigma", "-1", *_OUT], r"--sigma.*\(Hz\).*positive"),
    ("cli-dos-points-zero", ["dos", "--mesh", "2", "--points", "0", *_OUT], r"--points"),
    (
        "cli-dos-slowness-directory",
        ["dos", "--mesh", "2", *_OUT, "--slowness", "{files}/adir"],
        r"--slowness: .*directory",
    ),
    ("cli-lw-direction-zero", ["long-wavelength", "--direction", "0,0,0"], r"--direction.*zero"),
    ("cli-lw-direction-two", ["long-wavelength", "--direction", "1,2"], r"--direction.*1,1,1"),
    ("cli-lw-direction-text", ["long-wavelength", "--direction", "x"], r"--direction.*number"),
    ("cli-lw-ka-max-nan", ["long-wavelength", "--ka-max", "nan"], r"--ka-max.*finite"),
    ("cli-lw-models-unknown", ["long-wavelength", "--models", "foo"], r"--models: unknown"),
    ("cli-lw-models-empty", ["long-wavelength", "--models", ","], r"--models.*cosserat"),
    ("cli-sim-layers-1", ["simulate", "--layers", "1", *_OUT], r"--layers must be.*>= 4"),
    ("cli-sim-samples-3", ["simulate", "--samples", "3", *_OUT], r"--samples = 3 is too few"),
    ("cli-sim-excitation-Q", ["simulate", "--excitation", "Q", *_OUT], r"--excitation.*'L'"),
    ("cli-sim-sample-dt-zero", ["simulate", "--sample-dt", "0", *_OUT], r"--sample-dt.*\(s\)"),
    ("cli-sim-dt-negative", ["simulate", "--dt=-1e-7", *_OUT], r"--dt.*positive"),
    ("cli-sim-amplitude-zero", ["simulate", "--amplitude", "0", *_OUT], r"--amplitude.*m/s"),
    (
        "cli-sim-cross-section-zero",
        ["simulate", "--cross-section", "0", "4", *_OUT],
        r"--cross-section must be two positive",
    ),
    ("cli-sim-direction-zero", ["simulate", "--direction", "0", "0", "0", *_OUT], r"--direction"),
    (
        "cli-sim-nonlinear-with-k-n",
        ["simulate", "--nonlinear", "--k-n", "1e5", *_OUT],
        r"--nonlinear uses .*drop --k-n",
    ),
    ("cli-sim-data-suffix", ["simulate", *_OUT, "--data", "{tmp}/x.csv"], r"--data: .*\.npz"),
    ("cli-figures-out-a-file", ["figures", "--out", "{files}/exists.png"], r"--out .* is a file"),
    ("cli-figures-out-missing", ["figures", "--out", "{tmp}/nope"], r"--out .*mkdir -p"),
    ("cli-unknown-option", ["bands", "--diamter", "1e-3", *_OUT], r"unrecognized.*--diamter"),
]


@pytest.mark.parametrize("argv, pattern", [c[1:] for c in CLI], ids=[c[0] for c in CLI])
def test_cli_bad_input_exits_with_one_paragraph(argv, pattern, tmp_path, capsys):
    from granphon.cli import main

    argv = [a.replace("{tmp}", str(tmp_path)).replace("{files}", _files()) for a in argv]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    err = capsys.readouterr().err
    assert code not in (0, None)
    assert "Traceback" not in err
    assert re.search(pattern, err, re.IGNORECASE), err
    assert "\n\n" not in err.strip()


def test_cli_case_ids_are_unique():
    ids = [c[0] for c in CLI]
    assert len(ids) == len(set(ids))


# --- valid edge cases: the right answer ---------------------------------------------------
def test_edge_case_gamma_point_has_three_zero_frequencies():
    omega = _paper().omega(np.zeros(3))
    assert np.count_nonzero(omega < 1e-7 * omega.max()) == 3


# --- valid edge cases of k-paths, continuum, phonopy (issue 9, paths/continuum/interchange) --
def test_edge_bandpath_of_another_basis_of_the_same_lattice_keeps_its_wave_vectors():
    crystal = _paper()
    a = np.asarray(crystal.cell)
    other = np.array([a[0], a[1], a[0] + a[1] + a[2]])  # same lattice, another basis
    bp = _bandpath(other, "GXL", 7)
    bs = crystal.band_structure(bp)
    # ASE's own Cartesian k-points of the path (1/m, no 2 pi), through the path's cell
    expected = 2 * np.pi * np.asarray(bp.kpts) @ np.linalg.inv(other).T
    assert np.allclose(bs.kpts, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    assert bs.tick_labels == ["G", "X", "L"]


def test_edge_bandpath_of_the_crystals_own_cell_is_used_as_it_is():
    crystal = _paper()
    bp = _bandpath(crystal.cell, "GXW", 9)
    assert np.array_equal(crystal.band_structure(bp).path.kpts, bp.kpts)


def test_edge_explicit_path_repeated_label_at_another_point_and_subscripts():
    crystal = _paper()
    X, X2 = (0.5, 0.0, 0.5), (0.0, 0.5, 0.5)
    bs = crystal.band_structure([("X", X), ("G", (0, 0, 0)), ("X", X2)], 11)
    assert bs.tick_labels == ["X", "G", "X2"]
    assert np.allclose(bs.path.kpts[-1], X2)
    assert crystal.band_structure([("G", (0, 0, 0)), ("X_1", X)], 5).tick_labels == ["G", "X1"]


def test_edge_phonopy_integral_float_and_nondiagonal_supercells_are_exact():
    from granphon.io.phonopy import k_to_q

    crystal = _paper()
    k = np.array([[812.0, -431.0, 265.0]])
    for supercell in (3.0, [[0, 3, 3], [3, 0, 3], [3, 3, 0]]):
        ph = crystal.to_phonopy(supercell=supercell)
        ph.run_qpoints(k_to_q(ph, k))
        hz = np.sort(ph.qpoints.frequencies[0])
        assert np.allclose(2 * np.pi * hz, crystal.omega(k)[0], rtol=1e-10)


def test_edge_long_wavelength_takes_one_model_name_or_a_comma_separated_string():
    one = _lw(models="enhanced")
    listed = _lw(models=("cosserat", "enhanced"))
    assert one.models == ["enhanced"]
    assert _lw(models="cosserat, enhanced").models == ["cosserat", "enhanced"]
    assert one.branches["enhanced"][3].omega0 == listed.branches["enhanced"][3].omega0


def test_edge_path_string_with_spaces_is_the_same_path():
    crystal = _paper()
    spaced = crystal.band_structure(" G X W ", 9)
    assert spaced.tick_labels == ["G", "X", "W"]
    assert np.array_equal(spaced.kpts, crystal.band_structure("GXW", 9).kpts)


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
