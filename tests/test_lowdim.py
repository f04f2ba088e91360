"""Monolayers, chains and slabs; rigid walls (issue 10).

Independent routes: closed forms derived in the docstrings from the contact energy,
the same packing built as a 3D crystal with vacuum, the bulk crystal's bands.
"""

import numpy as np
import pytest
from ase import Atoms
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.lowdim import chain, monolayer, plane_heights, slab
from granphon.walls import Wall

# frictional layers, chains and beads on a flat have true mechanisms (flexure, rolling):
# the warning is tested below and in test_mechanisms.py
pytestmark = pytest.mark.filterwarnings("ignore::granphon.errors.MechanismWarning")

KN, KS = PAPER_LAW.k_n, PAPER_LAW.k_s
M = RHO * np.pi * A**3 / 6
INERTIA = M * A**2 / 10


@pytest.mark.parametrize("kind, z", [("triangular", 6), ("square", 4), ("honeycomb", 3)])
def test_monolayer_geometry(kind, z):
    atoms = monolayer(kind, A, RHO)
    assert tuple(atoms.pbc) == (True, True, False)
    crystal = gp.GranularCrystal(atoms, PAPER_LAW)
    assert np.all(crystal.contacts.coordination(len(atoms)) == z)
    np.testing.assert_allclose(np.linalg.norm(crystal.contacts.vector, axis=1), A)
    assert np.allclose(crystal.contacts.shift[:, 2], 0)


def test_chain_geometry():
    crystal = gp.GranularCrystal(chain(A, RHO), PAPER_LAW)
    assert np.all(crystal.contacts.coordination(1) == 2)


@pytest.mark.parametrize(
    "atoms, miller, n, spacing",
    [
        (gp.fcc(A, RHO), (0, 0, 1), 6, A / np.sqrt(2)),
        (gp.fcc(A, RHO, orientation="cubic"), (0, 0, 1), 6, A / np.sqrt(2)),
        (gp.fcc(A, RHO), (1, 1, 1), 5, A * np.sqrt(2 / 3)),
        (gp.hcp(A, RHO), (0, 0, 1), 4, A * np.sqrt(2 / 3)),
        (gp.bcc(A, RHO), (1, 1, 0), 3, A * np.sqrt(2 / 3)),
    ],
)
def test_slab_has_n_planes_of_the_right_spacing(atoms, miller, n, spacing):
    s = slab(atoms, miller, n)
    z = plane_heights(s)
    assert len(z) == n
    np.testing.assert_allclose(np.diff(z), spacing, rtol=1e-9)
    assert tuple(s.pbc) == (True, True, False)


def test_slab_bad_miller():
    with pytest.raises(gp.GranphonError, match="miller"):
        slab(gp.fcc(A, RHO), (0, 0, 0), 5)
    with pytest.raises(gp.GranphonError, match="miller"):
        slab(gp.fcc(A, RHO), (0.5, 0, 1), 5)
    with pytest.raises(gp.GranphonError, match="n_layers"):
        slab(gp.fcc(A, RHO), (0, 0, 1), 1)


# --- closed forms ---------------------------------------------------------------------
def test_single_bead_on_a_rigid_flat():
    """One bead (periodic cell far larger than the bead, so no bead-bead contact) on a
    frictional flat: energy 1/2 k_n u_z^2 + 1/2 k_s (u_x - r w_y)^2 + 1/2 k_s (u_y +
    r w_x)^2 + 1/2 g_t w_z^2 + 1/2 g_b (w_x^2 + w_y^2).  Without g: vertical
    sqrt(k_n/m); each horizontal-rotational pair 0 and sqrt(k_s (1/m + r^2/I)) =
    sqrt(3.5 k_s/m); spin 0."""
    atoms = Atoms("X", positions=[[0, 0, 0]], cell=np.diag([3 * A, 3 * A, 3 * A]))
    atoms.pbc = (True, True, False)
    atoms = gp.make_packing(atoms, diameter=A, density=RHO)
    wall = Wall(point=(0, 0, -A / 2), normal=(0, 0, 1))
    crystal = gp.GranularCrystal(atoms, PAPER_LAW, walls=[wall])
    omega = np.sort(crystal.omega(np.zeros(3)))
    r = A / 2
    expected = np.sort([0, 0, 0, np.sqrt(KN / M), *2 * [np.sqrt(KS * (1 / M + r**2 / INERTIA))]])
    np.testing.assert_allclose(omega, expected, atol=1e-6 * expected.max())
    np.testing.assert_allclose(expected[-1], np.sqrt(3.5 * KS / M))


def test_rolling_resistance_lifts_the_rolling_zero():
    g_b, g_t = 0.1 * KN * A**2, 0.05 * KS * A**2
    atoms = Atoms("X", positions=[[0, 0, 0]], cell=np.diag([3 * A, 3 * A, 3 * A]))
    atoms.pbc = (True, True, False)
    atoms = gp.make_packing(atoms, diameter=A, density=RHO)
    law = gp.LinearContact(KN, KS, g_b, g_t)
    crystal = gp.GranularCrystal(atoms, law, walls=[Wall((0, 0, -A / 2), (0, 0, 1))])
    r = A / 2
    K = np.array([[KS, -KS * r], [-KS * r, KS * r**2 + g_b]])
    Minv = np.diag([1 / M, 1 / INERTIA])
    pair = np.sqrt(np.sort(np.linalg.eigvals(Minv @ K).real))
    expected = np.sort([np.sqrt(KN / M), np.sqrt(g_t / INERTIA), *pair, *pair])
    np.testing.assert_allclose(np.sort(crystal.omega(np.zeros(3))), expected, rtol=1e-9)


@pytest.mark.parametrize(
    "builder, rotations",
    [
        # uniform rotation w: delta_e = 2 r n_e x w, energy 1/2 sum_e 4 r^2 k_s |n_e x w|^2
        (lambda: monolayer("triangular", A, RHO), [15, 15, 30]),  # sum sin^2 = 3/2, 3/2, 3
        (lambda: monolayer("square", A, RHO), [10, 10, 20]),  # 1, 1, 2
        (lambda: chain(A, RHO), [0, 10, 10]),  # 0, 1, 1
    ],
)
def test_free_layer_and_chain_rotations_at_gamma(builder, rotations):
    """omega^2 = 4 r^2 k_s S / I = 10 k_s S / m with S = sum_e |n_e x w_hat|^2 over the
    undirected contacts of a cell."""
    crystal = gp.GranularCrystal(builder(), PAPER_LAW)
    omega = np.sort(crystal.omega(np.zeros(3)))
    expected = np.sort([0, 0, 0, *np.sqrt(np.array(rotations) * KS / M)])
    np.testing.assert_allclose(omega, expected, atol=1e-6 * expected.max())


def test_interbead_coupling_shifts_horizontal_not_vertical_resonance():
    """Monolayer on a flat: at Gamma the vertical resonance stays sqrt(k_n^w/m) whatever
    the bead-bead stiffness (uniform u_z deforms no bead-bead contact), while the
    horizontal-rotational ones move."""
    atoms = monolayer("triangular", A, RHO)
    wall = Wall((0, 0, -A / 2), (0, 0, 1), contact=gp.LinearContact(KN, KS))
    soft = gp.GranularCrystal(atoms, gp.LinearContact(0.01 * KN, 0.01 * KS), walls=[wall])
    stiff = gp.GranularCrystal(atoms, gp.LinearContact(KN, KS), walls=[wall])
    w_soft, w_stiff = (np.sort(c.omega(np.zeros(3))) for c in (soft, stiff))
    vertical = np.sqrt(KN / M)
    assert np.min(np.abs(w_soft - vertical)) < 1e-9 * vertical
    assert np.min(np.abs(w_stiff - vertical)) < 1e-9 * vertical
    assert not np.allclose(w_soft, w_stiff)


# --- independent constructions ----------------------------------------------------------
def test_monolayer_equals_3d_crystal_with_vacuum_at_in_plane_k():
    layer = monolayer("triangular", A, RHO)
    vacuum = layer.copy()
    vacuum.set_cell(np.asarray(layer.cell) * [[1], [1], [3]], scale_atoms=False)
    vacuum.pbc = True
    rng = np.random.default_rng(3)
    k = np.c_[rng.uniform(-1500, 1500, (5, 2)), np.zeros(5)]
    a = gp.GranularCrystal(layer, PAPER_LAW).omega(k)
    b = gp.GranularCrystal(vacuum, PAPER_LAW).omega(k)
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9 * a.max())


def test_wave_vector_out_of_the_periodic_plane_is_refused():
    crystal = gp.GranularCrystal(monolayer("square", A, RHO), PAPER_LAW)
    with pytest.raises(gp.GranphonError, match="periodic"):
        crystal.omega([0.0, 0.0, 100.0])
    chain_crystal = gp.GranularCrystal(chain(A, RHO), PAPER_LAW)
    with pytest.raises(gp.GranphonError, match="periodic"):
        chain_crystal.omega([100.0, 100.0, 0.0])


def test_wall_onsite_block_equals_bead_bead_block_with_fixed_partner():
    """A bead on a wall vs the same bead touching a twin that is held fixed: the twin's
    block H_ii of the bead-bead contact (from contact_blocks, partner radius r) equals
    the wall's block when the twin's motion is dropped."""
    from granphon.contacts import contact_blocks
    from granphon.walls import WallContacts, wall_blocks

    n = np.array([[0.0, 0.0, -1.0]])
    r = np.array([A / 2])
    k = [np.array([v]) for v in (KN, KS, 1e-4, 2e-4)]
    H_ii, _ = contact_blocks(n, r, r, *k)
    wc = WallContacts(np.array([0]), np.array([0]), n, r, *k)
    np.testing.assert_allclose(wall_blocks(wc), H_ii)


def test_rigid_translations_parallel_to_a_wall_are_no_zero_modes():
    s = slab(gp.fcc(A, RHO), (0, 0, 1), 4)
    free = gp.GranularCrystal(s, PAPER_LAW)
    bottom = Wall((0, 0, -A / 2), (0, 0, 1))
    held = gp.GranularCrystal(s, PAPER_LAW, walls=[bottom])
    w_free = np.sort(free.omega(np.zeros(3)))
    w_held = np.sort(held.omega(np.zeros(3)))
    assert np.sum(w_free < 1e-6 * w_free.max()) == 3
    assert np.sum(w_held < 1e-6 * w_held.max()) == 0


def test_bad_walls():
    atoms = monolayer("square", A, RHO)
    with pytest.raises(gp.GranphonError, match="touches no bead"):
        gp.GranularCrystal(atoms, PAPER_LAW, walls=[Wall((0, 0, -A), (0, 0, 1))])
    with pytest.raises(gp.GranphonError, match="overlaps wall"):
        gp.GranularCrystal(atoms, PAPER_LAW, walls=[Wall((0, 0, -A / 4), (0, 0, 1))])
    with pytest.raises(gp.GranphonError, match="normal"):
        Wall((0, 0, 0), (0, 0, 0))


# --- slabs against the bulk, and where modes live ---------------------------------------
def _projected_bulk(kpar, n_perp=801):
    from granphon.lowdim import slab_bulk

    bulk = gp.GranularCrystal(slab_bulk(gp.fcc(A, RHO), (0, 0, 1)), PAPER_LAW)
    k_perp = np.linspace(-0.5, 0.5, n_perp)[:, None] * bulk.reciprocal_cell[2]
    return bulk.omega(kpar + k_perp).ravel()


def test_slab_bands_fill_the_projected_bulk_bands_as_the_slab_thickens():
    """Every bulk frequency omega(k_par + k_perp) has a slab level ever closer to it: the
    largest distance shrinks roughly as 1/N (measured 0.023, 0.009, 0.006, 0.003 of the
    top frequency for N = 8, 16, 32, 64)."""
    kpar = np.array([400.0, 900.0, 0.0])
    bulk = _projected_bulk(kpar)
    gaps = []
    for n in (8, 16, 32):
        omega = gp.GranularCrystal(slab(gp.fcc(A, RHO), (0, 0, 1), n), PAPER_LAW).omega(kpar)
        gaps.append(np.min(np.abs(bulk[:, None] - omega[None, :]), axis=1).max() / bulk.max())
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[2] < 0.01


def test_slab_surface_mode_lies_below_the_bulk_and_sits_on_the_faces():
    from granphon.localisation import surface_weight

    kpar = np.array([400.0, 900.0, 0.0])
    crystal = gp.GranularCrystal(slab(gp.fcc(A, RHO), (0, 0, 1), 20), PAPER_LAW)
    modes = crystal.modes(kpar)
    lowest = np.argsort(modes.omega)[:2]  # the two faces' surface waves
    assert np.all(modes.omega[lowest] < _projected_bulk(kpar).min())
    weight = surface_weight(crystal, modes, n_planes=2)
    assert np.all(weight[lowest] > 0.8)  # 4 of 20 planes would hold 0.2 if spread evenly
    np.testing.assert_allclose(surface_weight(crystal, modes, n_planes=10), 1.0, atol=1e-12)


def test_dof_weights_of_a_bead_on_a_flat():
    """At Gamma the vertical resonance is pure vertical translation, the spin pure
    twisting; the weights of every mode sum to one."""
    from granphon.localisation import dof_weights

    atoms = Atoms("X", positions=[[0, 0, 0]], cell=np.diag([3 * A, 3 * A, 3 * A]))
    atoms.pbc = (True, True, False)
    atoms = gp.make_packing(atoms, diameter=A, density=RHO)
    law = gp.LinearContact(KN, KS, 0.1 * KN * A**2, 0.2 * KS * A**2)
    crystal = gp.GranularCrystal(atoms, law, walls=[Wall((0, 0, -A / 2), (0, 0, 1))])
    modes = crystal.modes(np.zeros(3))
    w = dof_weights(crystal, modes)
    np.testing.assert_allclose(sum(w.values()), 1.0)
    vertical = np.argmin(np.abs(modes.omega - np.sqrt(KN / M)))
    spin = np.argmin(np.abs(modes.omega - np.sqrt(0.2 * KS * A**2 / INERTIA)))
    assert w["vertical"][vertical] > 1 - 1e-9
    assert w["twisting"][spin] > 1 - 1e-9


def test_frictional_square_layer_warns_of_flexure_and_rolling_resistance_lifts_it():
    import warnings

    atoms = monolayer("square", A, RHO)
    with pytest.warns(gp.MechanismWarning, match="no bending stiffness"):
        gp.GranularCrystal(atoms, PAPER_LAW)
    law = gp.LinearContact(KN, KS, 0.01 * KN * A**2, 0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", gp.MechanismWarning)
        crystal = gp.GranularCrystal(atoms, law)
    omega = crystal.omega(np.array([300.0, 700.0, 0.0]))
    assert omega.min() > 1e-3 * omega.max()


# --- the command line ---------------------------------------------------------------------
def test_cli_bands_of_a_monolayer_on_a_substrate_matches_the_api(tmp_path):
    """`granphon bands monolayer --substrate rigid --data x.csv`: the CSV's Gamma
    frequencies equal the API's crystal with a wall one radius under the layer."""
    import csv

    from granphon.cli import main

    out, data = tmp_path / "m.png", tmp_path / "m.csv"
    code = main(["bands", "monolayer", "--substrate", "rigid", "--out", str(out),
                 "--data", str(data), "--points", "40"])  # fmt: skip
    assert code == 0 and out.stat().st_size > 0
    rows = [r for r in csv.reader(open(data)) if r and not r[0].startswith("#")]
    header = next(i for i, r in enumerate(rows) if any(c.startswith("omega") for c in r))
    columns = [i for i, c in enumerate(rows[header]) if c.endswith("rad_per_s") and "omega" in c]
    first = np.array([float(rows[header + 1][i]) for i in columns])
    law = gp.HertzMindlin(69e9, 0.3, 2e-3)
    crystal = gp.GranularCrystal(
        monolayer("triangular", A, RHO), law, walls=[Wall((0, 0, -A / 2), (0, 0, 1))]
    )
    expected = np.sort(crystal.omega(np.zeros(3)))
    np.testing.assert_allclose(np.sort(first), expected, rtol=1e-9, atol=1e-6 * expected.max())


def test_cli_slab_and_bad_substrates(tmp_path, capsys):
    from granphon.cli import main

    out = str(tmp_path / "s.png")
    assert main(["bands", "slab", "--miller", "0,0,1", "--layers", "6", "--out", out]) == 0
    out = str(tmp_path / "never-written.png")
    assert main(["bands", "fcc", "--substrate", "rigid", "--out", out]) == 2
    assert "monolayer or a slab" in capsys.readouterr().err
    assert main(["bands", "monolayer", "--substrate-k-n", "1e5", "--out", out]) == 2
    assert "--substrate rigid" in capsys.readouterr().err
    assert main(["bands", "slab", "--miller", "0,0,0", "--out", out]) == 2
    assert "miller" in capsys.readouterr().err


def test_dos_velocities_and_phonopy_of_a_monolayer():
    """DOS on an (n, n, 1) mesh integrates to 6n; an out-of-plane mesh or direction is
    refused; phonopy (the layer's cell with its height as a period, no contact across
    it) reproduces omega at in-plane q."""
    from granphon.io.phonopy import k_to_q
    from granphon.velocity import sound_speeds

    crystal = gp.GranularCrystal(monolayer("triangular", A, RHO), PAPER_LAW)
    dos = crystal.density_of_states(8)
    np.testing.assert_allclose(dos.integral(), 6.0, rtol=1e-6)
    with pytest.raises(gp.GranphonError, match="non-periodic direction"):
        crystal.density_of_states((8, 8, 8))
    with pytest.raises(gp.GranphonError, match="periodic directions"):
        sound_speeds(crystal, (0, 0, 1))
    speeds = sound_speeds(crystal, (1, 0, 0))
    q = 1e-3 / A
    slope = np.sort(crystal.omega([q, 0, 0]))[:3] / q
    np.testing.assert_allclose(speeds[1:], slope[1:], rtol=1e-5)  # flexural: zero slope
    ph = crystal.to_phonopy()
    k = np.array([[400.0, -700.0, 0.0]])
    ph.run_qpoints(k_to_q(ph, k))
    f = np.sort(ph.get_qpoints_dict()["frequencies"][0]) * 2 * np.pi
    np.testing.assert_allclose(f, np.sort(crystal.omega(k)[0]), rtol=1e-12, atol=1e-9 * f.max())


def test_cli_prints_mechanism_warning_as_one_line(tmp_path):
    """As a shell user sees it (a subprocess): one 'warning:' line, no file name."""
    import subprocess
    import sys

    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "granphon",
            "bands",
            "monolayer",
            "--kind",
            "square",
            "--out",
            str(tmp_path / "q.png"),
        ],  # fmt: skip
        capture_output=True,
        text=True,
        env={**__import__("os").environ, "MPLBACKEND": "Agg"},
    )
    assert run.returncode == 0, run.stderr
    err = run.stderr.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("granphon bands: warning: 1 zero-frequency")
    assert ".py:" not in err[0]


def test_dimer_cluster_has_only_gamma_and_its_stretch_mode():
    """A 0D cluster of two touching beads: k = 0 only; the stretch mode of two masses m
    joined by k_n is sqrt(2 k_n / m), and six rigid-body motions are zero."""
    atoms = Atoms("X2", positions=[[0, 0, 0], [A, 0, 0]], cell=np.eye(3) * 5 * A, pbc=False)
    crystal = gp.GranularCrystal(gp.make_packing(atoms, diameter=A, density=RHO), PAPER_LAW)
    assert crystal.dimension == 0
    omega = np.sort(crystal.omega(np.zeros(3)))
    assert np.sum(omega < 1e-6 * omega.max()) >= 6
    assert np.min(np.abs(omega - np.sqrt(2 * KN / M))) < 1e-9 * omega.max()
    with pytest.raises(gp.GranphonError, match="cluster"):
        crystal.omega([1.0, 0, 0])


def test_two_material_hertz_mindlin():
    """1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2 and 1/G* = (2-nu1)/G1 + (2-nu2)/G2, written
    out here; one material gives the same law; on a flat R* = r."""
    glass, steel = (69e9, 0.3), (200e9, 0.29)
    law = gp.HertzMindlin(*glass, 2e-3, partner_young=steel[0], partner_poisson=steel[1])
    e_star = 1 / ((1 - 0.3**2) / 69e9 + (1 - 0.29**2) / 200e9)
    g1, g2 = 69e9 / (2 * 1.3), 200e9 / (2 * 1.29)
    g_star = 1 / ((2 - 0.3) / g1 + (2 - 0.29) / g2)
    np.testing.assert_allclose(law.effective_modulus, e_star, rtol=1e-14)
    np.testing.assert_allclose(law.shear_ratio, 4 * g_star / e_star, rtol=1e-14)
    same = gp.HertzMindlin(*glass, 2e-3, partner_young=glass[0], partner_poisson=glass[1])
    one = gp.HertzMindlin(*glass, 2e-3)
    np.testing.assert_allclose(same.stiffness(1e-3, 1e-3), one.stiffness(1e-3, 1e-3))
    np.testing.assert_allclose(one.shear_ratio, 2 * 0.7 / 1.7, rtol=1e-14)
    k_n = np.cbrt(6 * 2e-3 * e_star**2 * 1e-3)  # flat: R* = r = 1 mm
    np.testing.assert_allclose(law.wall_stiffness(np.array([1e-3]))[0], k_n, rtol=1e-12)
    with pytest.raises(gp.GranphonError, match="partner_poisson"):
        gp.HertzMindlin(*glass, 2e-3, partner_young=200e9)


def test_cli_mode_and_dos_take_low_dimensional_packings(tmp_path):
    import ase.io

    from granphon.cli import main

    traj = tmp_path / "m.extxyz"
    args = ["mode", "monolayer", "--substrate", "rigid", "--k", "M", "--branch", "0"]
    assert main([*args, "--frames", "4", "--out", str(traj)]) == 0
    frames = ase.io.read(traj, index=":")
    assert len(frames) == 4 and all(not f.pbc[2] for f in frames)
    assert main(["dos", "monolayer", "--mesh", "6", "--out", str(tmp_path / "d.png")]) == 0
