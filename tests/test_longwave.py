"""The long-wave limit on the whole null space of D(0): gear modes included.

Independent route: the slopes omega(q n) / q of the general solver at small q.
"""

import numpy as np
import pytest
from ase import Atoms
from ase.build import bulk
from conftest import PAPER_LAW, RHO, A

import granphon as gp
from granphon.longwave import long_wave_branches, zero_modes


def diamond_crystal(law=PAPER_LAW):
    atoms = gp.make_packing(bulk("C", "diamond", a=4 * A / np.sqrt(3)), diameter=A, density=RHO)
    return gp.GranularCrystal(atoms, law)


def rocksalt_crystal(d1=2e-3, d2=1e-3, law=None):
    a = (d1 + d2) / 2  # centre distance of touching unlike beads
    cell = np.array([[0, a, a], [a, 0, a], [a, a, 0]])
    atoms = Atoms("NaCl", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
    atoms = gp.make_packing(atoms, diameter=np.array([d1, d2]), density=RHO)
    return gp.GranularCrystal(atoms, law or gp.HertzMindlin(69e9, 0.3, 2e-3))


def slopes(crystal, n, qa=4e-3):
    """omega(q n)/q at q and q/2, Richardson-extrapolated to q -> 0 (error O(q^4))."""
    n = np.asarray(n, float) / np.linalg.norm(n)
    n0 = zero_modes(crystal).shape[1]
    s1, s2 = (np.sort(crystal.omega(q / A * n))[:n0] / (q / A) for q in (qa, qa / 2))
    return (4 * s2 - s1) / 3


@pytest.mark.parametrize("direction", [(0.3, -0.5, 0.8), (1, 0, 0), (1, 1, 1)])
def test_diamond_gear_modes_give_six_long_wave_branches(direction):
    crystal = diamond_crystal()
    lw = long_wave_branches(crystal, direction)
    assert lw.n_zero == 6
    # along symmetry axes some gear branches start quadratically (zero slope); there the
    # finite-difference reference is itself off by O(q) (omega = b q^2 extrapolates to
    # b q / 3, 4e-3 m/s along (1, 1, 1) here, 1.3e-5 of the fastest branch)
    ref = slopes(crystal, direction)
    np.testing.assert_allclose(lw.speed, ref, rtol=1e-6, atol=3e-5 * ref.max())
    # three branches mainly rotational (gear), three mainly translational
    assert np.sum(lw.translational >= 0.5) >= 2
    assert np.sum(lw.translational < 0.5) >= 2


def test_rocksalt_two_sizes_gear_modes():
    crystal = rocksalt_crystal()
    lw = long_wave_branches(crystal, (0.2, 0.5, -0.7))
    assert lw.n_zero == 6
    np.testing.assert_allclose(lw.speed, slopes(crystal, (0.2, 0.5, -0.7)), rtol=1e-6)
    assert np.all(lw.speed > 0)


def test_gear_mode_counter_rotates_touching_beads():
    """The extra zero modes at Gamma: r_1 w_1 = -r_2 w_2 (no contact slides)."""
    crystal = rocksalt_crystal(2e-3, 1e-3)
    P = zero_modes(crystal)
    assert P.shape[1] == 6
    amp = (P / np.sqrt(crystal.mass_vector)[:, None]).reshape(2, 6, 6)  # bead, dof, mode
    rot = amp[:, 3:, :]  # rotations of each bead
    r = crystal.diameter / 2
    # in the rotational part of the null space, r1 w1 + r2 w2 vanishes
    rotational = np.linalg.norm(rot, axis=(0, 1)) > 1e-6 * np.linalg.norm(amp, axis=(0, 1))
    gear = r[0] * rot[0][:, rotational] + r[1] * rot[1][:, rotational]
    assert np.abs(gear).max() < 1e-8 * np.abs(rot).max() * r.max()


def test_rolling_resistance_lifts_gear_modes():
    law = gp.LinearContact(PAPER_LAW.k_n, PAPER_LAW.k_s, 0.1 * PAPER_LAW.k_n * A**2, 0.0)
    crystal = diamond_crystal(law)
    lw = long_wave_branches(crystal, (0.3, -0.5, 0.8))
    assert lw.n_zero == 3
    assert list(lw.labels).count("L") == 1


@pytest.mark.parametrize("name", ["fcc", "hcp", "bcc", "sc"])
def test_ordinary_crystals_have_three_acoustic_branches(name):
    crystal = gp.GranularCrystal(gp.lattice(name, A, RHO), PAPER_LAW)
    n = (0.3, -0.5, 0.8)
    lw = long_wave_branches(crystal, n)
    assert lw.n_zero == 3
    assert np.all(lw.translational > 0.99)
    np.testing.assert_allclose(lw.speed, slopes(crystal, n), rtol=1e-6)


def test_fcc_x_speeds_equal_the_paper_closed_forms():
    """c_L = a sqrt((k_n + k_s)/m), c_TR = a sqrt((k_n + k_s)/(2 m)) (eqdispdiscL/TR),
    written here from the stiffnesses, not from granphon's output."""
    crystal = gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW)
    m = RHO * np.pi * A**3 / 6
    k = PAPER_LAW.k_n + PAPER_LAW.k_s
    lw = long_wave_branches(crystal, (1, 0, 0))
    np.testing.assert_allclose(lw.speed, A * np.sqrt(k / m) * np.array([0.5**0.5, 0.5**0.5, 1]))
    assert list(lw.labels) == ["TR", "TR", "L"]


def test_direction_must_be_one_nonzero_vector():
    crystal = diamond_crystal()
    with pytest.raises(gp.GranphonError, match="non-zero"):
        long_wave_branches(crystal, (0, 0, 0))
    with pytest.raises(gp.GranphonError, match="one 3-vector"):
        long_wave_branches(crystal, np.ones((2, 3)))


# --- continuum.long_wavelength pairs by the null-space analysis (issue 9) ---------------
def _richardson_slopes(crystal, n, count, qa=4e-3):
    n = np.asarray(n, float) / np.linalg.norm(n)
    s1, s2 = (crystal.omega(q / A * n)[:count] / (q / A) for q in (qa, qa / 2))
    return (4 * s2 - s1) / 3


@pytest.mark.parametrize("direction", [(1, 0, 0), (0.2, 0.5, -0.7)])
def test_long_wavelength_of_rocksalt_two_sizes_pairs_gear_modes(direction):
    """Frictional rock salt of 2 mm and 1 mm beads: six branches leave omega = 0; the
    three translational ones are paired with the continuum's acoustic branches, the
    three gear branches have no counterpart (formerly a gear branch was reported as
    an "acoustic" speed ~0 labelled R and the L branch was dropped)."""
    from granphon.continuum import long_wavelength
    from granphon.errors import LongWaveWarning

    crystal = rocksalt_crystal()
    w0 = crystal.omega(np.zeros(3))
    assert np.sum(w0 < 1e-6 * w0.max()) == 6  # general solver: 6 zero modes at Gamma
    with pytest.warns(LongWaveWarning, match="no continuum counterpart"):
        lw = long_wavelength(crystal, direction, models=("classical", "enhanced"))
    disc = lw.branches["discrete"]
    assert lw.n_long_wave == 6 and lw.unmatched == (6, 7, 8)
    assert [b.kind for b in disc] == ["acoustic"] * 3 + ["optical"] * 3 + ["acoustic"] * 3
    speeds = np.array([b.speed for b in disc[:3] + disc[6:]])
    assert np.all(speeds >= 0)
    ref = _richardson_slopes(crystal, direction, 6)
    # (a gear branch of zero slope starts as omega ~ q^2: its omega/q tends to 0 as q)
    np.testing.assert_allclose(np.sort(speeds), ref, rtol=1e-4, atol=1e-4 * ref.max())
    # the paired acoustic branches are the translational ones: the classical model
    # (translations only) has the same speeds
    np.testing.assert_allclose(
        [b.speed for b in disc[:3]], [b.speed for b in lw.branches["classical"]], rtol=1e-6
    )
    # optical branches start at a non-zero frequency of the lattice at k = 0
    for b in disc[3:6]:
        assert np.min(np.abs(w0[6:] - b.omega0)) < 1e-6 * b.omega0
    assert "no continuum counterpart" in lw.table()
    assert "(gear)" in lw.table("markdown")


def test_long_wavelength_of_an_ordinary_crystal_has_no_unmatched_branch(recwarn):
    from granphon.continuum import long_wavelength

    lw = long_wavelength(gp.paper_crystal(), (0.3, -0.5, 0.8), models=("enhanced",))
    assert lw.n_long_wave == 3 and lw.unmatched == () and len(lw.branches["discrete"]) == 6
    assert "counterpart" not in lw.table()
    assert not [w for w in recwarn if issubclass(w.category, gp.errors.GranphonWarning)]


# --- crystal directions: Miller indices of the conventional cell (issue 9) ------------------
def test_fcc_layers_miller_111_is_the_cube_diagonal_not_cartesian_111():
    """The paper's "layers" orientation: Cartesian (1,1,1) splits the transverse speeds
    (292.3 / 298.8 m/s); the crystal's [111] has a degenerate 293.9 m/s, as Cartesian
    (1,1,1) of the cubic orientation."""
    from granphon.velocity import sound_speeds

    layers = gp.GranularCrystal(gp.fcc(A, RHO), PAPER_LAW)
    cubic = gp.GranularCrystal(gp.fcc(A, RHO, orientation="cubic"), PAPER_LAW)
    cart = sound_speeds(layers, (1, 1, 1))
    assert abs(cart[1] - cart[0]) > 5.0  # split: not a three-fold axis
    true = sound_speeds(cubic, (1, 1, 1))
    np.testing.assert_allclose(true[0], true[1], rtol=1e-12)
    np.testing.assert_allclose(sound_speeds(layers, miller="1,1,1"), true, rtol=1e-12)
    np.testing.assert_allclose(true[:2], 293.93, rtol=1e-4)
    lw = long_wave_branches(layers, miller=[1, 1, 1])
    np.testing.assert_allclose(lw.speed, true, rtol=1e-12)
    # the direction itself: the cube diagonal of the layers frame, (sqrt2, 0, 2)/sqrt6
    # or an equivalent one: at 54.74 deg from x (the cube edge normal to the layers)
    assert abs(abs(lw.direction[0]) - 1 / np.sqrt(3)) < 1e-12
    assert lw.description.startswith("[111] (conventional cell) = Cartesian (")


def test_long_wavelength_says_which_direction_is_meant():
    from granphon.continuum import long_wavelength

    crystal = gp.paper_crystal()
    lw = long_wavelength(crystal, miller="1,1,1", models=("enhanced",))
    speeds = [b.speed for b in lw.branches["discrete"][:3]]
    np.testing.assert_allclose(speeds[0], speeds[1], rtol=1e-9)
    assert "[111] (conventional cell)" in lw.description
    assert long_wavelength(crystal, "1,1,1", models=()).description == "Cartesian (1, 1, 1)"


def test_hexagonal_four_index_directions():
    from granphon.spacegroup import conventional_cell, miller_direction

    atoms = gp.hcp(A, RHO)
    a1, a2, c = conventional_cell(atoms)
    # [2-1-10] = [u - t, v - t, w] = [3, 0, 0]: along a1; [0001] along c; [01-10] = [1, 2, 0]
    np.testing.assert_allclose(miller_direction(atoms, [2, -1, -1, 0]), a1 / np.linalg.norm(a1))
    np.testing.assert_allclose(miller_direction(atoms, "0001"), c / np.linalg.norm(c))
    v = a1 + 2 * a2
    np.testing.assert_allclose(miller_direction(atoms, "0,1,-1,0"), v / np.linalg.norm(v))
    assert abs(miller_direction(atoms, "0,1,-1,0") @ a1) < 1e-12  # [01-10] is normal to a1


def test_cli_long_wavelength_miller(capsys):
    from granphon.cli import main

    assert main(["long-wavelength", "fcc", "--miller", "1,1,1", "--models", "enhanced"]) == 0
    out = capsys.readouterr().out
    assert "direction [111] (conventional cell) = Cartesian (" in out
    rows = [r.split() for r in out.splitlines() if "c (m/s)" in r]
    assert rows[0][4] == rows[1][4] == "293.929"  # degenerate transverse speed
    assert main(["long-wavelength", "fcc", "--direction", "1,1,1", "--models", "enhanced"]) == 0
    assert "direction Cartesian (1, 1, 1)" in capsys.readouterr().out
