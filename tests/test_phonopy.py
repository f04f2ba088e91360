"""phonopy holds a granular crystal (two pseudo-atoms per bead) and gives granphon's answer.

The two routes are independent: phonopy folds the supercell force constants with
its own shortest vectors, phases and masses; granphon sums the contact blocks in
reciprocal space directly.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from conftest import A

import granphon
from granphon import GranphonError, GranularCrystal
from granphon.dos import density_of_states
from granphon.io.phonopy import (
    HZ_FACTOR,
    k_to_q,
    minimal_supercell,
    pseudo_atoms,
    q_to_k,
    read_band_yaml,
    supercell_force_constants,
    to_phonopy,
    write_band_yaml,
)
from granphon.velocity import group_velocity


@pytest.fixture(scope="module")
def fcc():
    return granphon.paper_crystal(g_b=2e-4, g_t=1e-4)


@pytest.fixture(scope="module")
def fcc_ph(fcc):
    return to_phonopy(fcc)


@pytest.fixture(scope="module")
def hcp():
    return GranularCrystal(granphon.hcp(A, 2000.0), granphon.paper_glass(1e-4, 3e-4).linearize(A))


@pytest.fixture(scope="module")
def hcp_ph(hcp):
    return to_phonopy(hcp)


def random_k(n, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (n, 3)) * 2 * np.pi / A


@pytest.mark.parametrize("name", ["fcc", "hcp"])
def test_phonopy_frequencies_equal_granphon_at_random_k(name, request):
    crystal = request.getfixturevalue(name)
    ph = request.getfixturevalue(name + "_ph")
    k = random_k(40)
    ph.run_qpoints(k_to_q(ph, k))
    f_ph = ph.qpoints.frequencies  # Hz with HZ_FACTOR
    f_gp = crystal.omega(k) / (2 * np.pi)
    assert f_ph.shape == f_gp.shape == (40, crystal.n_branches)
    assert np.max(np.abs(f_ph - f_gp)) / np.max(f_gp) < 1e-12


def test_pseudo_atoms_carry_bead_mass_and_inertia(fcc, hcp):
    cell = pseudo_atoms(hcp)
    assert list(cell.symbols) == ["U", "W", "U", "W"]
    np.testing.assert_allclose(cell.masses[0::2], hcp.mass, rtol=1e-15)
    np.testing.assert_allclose(cell.masses[1::2], hcp.mass * A**2 / 10, rtol=1e-14)
    np.testing.assert_allclose(cell.scaled_positions[0], cell.scaled_positions[1])


@pytest.mark.parametrize("name", ["fcc", "hcp"])
def test_phonopy_finds_the_packing_point_group_on_the_pseudo_atom_cell(name, request):
    """Mesh reduction uses ph.primitive_symmetry: it must be the packing's own group
    (Fm-3m / P6_3/mmc: 48 / 24 point operations), not lowered by the co-located pairs."""
    crystal = request.getfixturevalue(name)
    ph = request.getfixturevalue(name + "_ph")
    report = granphon.symmetry(crystal.atoms)
    assert ph.primitive_symmetry.dataset.number == report.number
    assert len(ph.primitive_symmetry.pointgroup_operations) == {"fcc": 48, "hcp": 24}[name]


def test_two_bead_species_get_their_own_symbols_and_still_match():
    atoms = granphon.sc(A).repeat((2, 1, 1))
    atoms.arrays["density"][1] = 7800.0  # steel and glass beads alternate along x
    crystal = GranularCrystal(atoms, granphon.LinearContact(2e5, 1.6e5, 1e-4, 1e-4))
    cell = pseudo_atoms(crystal)
    assert len(set(cell.symbols)) == 4
    ph = to_phonopy(crystal)
    k = random_k(10, seed=3)
    ph.run_qpoints(k_to_q(ph, k))
    w = crystal.omega(k) / (2 * np.pi)
    assert np.max(np.abs(ph.qpoints.frequencies - w)) / np.max(w) < 1e-12


def test_automatic_supercell_is_exact_and_larger_one_agrees(fcc, fcc_ph):
    # a 2x2x2 supercell would fold each contact onto its opposite image
    assert np.all(np.diag(fcc_ph.supercell_matrix) >= 3)
    big = to_phonopy(fcc, supercell=4)
    q = k_to_q(big, random_k(5, seed=7))
    big.run_qpoints(q)
    fcc_ph.run_qpoints(q)
    np.testing.assert_allclose(big.qpoints.frequencies, fcc_ph.qpoints.frequencies, rtol=1e-12)


def test_full_and_compact_force_constants_agree_on_a_two_bead_cell():
    crystal = GranularCrystal(
        granphon.fcc(A).repeat((2, 1, 1)), granphon.paper_glass(1e-4, 1e-4).linearize(A)
    )
    ph = to_phonopy(crystal)
    full = supercell_force_constants(crystal, ph.supercell, compact=False)
    np.testing.assert_array_equal(full[ph.primitive.p2s_map], ph.force_constants)
    k = random_k(6, seed=5)
    ph.force_constants = full
    ph.run_qpoints(k_to_q(ph, k))
    w = crystal.omega(k) / (2 * np.pi)
    assert np.max(np.abs(ph.qpoints.frequencies - w)) / np.max(w) < 1e-12


def test_rigid_translation_is_free_but_uniform_rotation_is_not(fcc, fcc_ph):
    """The translational sum rule phonopy's symmetrisation imposes on every atom holds
    for the U pseudo-atoms only: a uniform rotation of all beads shears every contact
    (k_s > 0), so the W columns do not sum to zero -- symmetrising would be wrong."""
    fc = fcc_ph.force_constants  # compact (2, 2 N_s, 3, 3)
    sym = np.array(fcc_ph.supercell.symbols)
    on_u, on_w = sym == "U", sym == "W"
    scale = np.abs(fc).max()
    translate = fc[:, on_u].sum(axis=1)  # force and torque of a rigid translation
    rotate = fc[:, on_w].sum(axis=1)  # of a uniform rotation
    assert np.max(np.abs(translate)) < 1e-12 * scale
    # all beads rotated by w: each contact slips by delta = a n x w, the torque is
    # (a/2) n x K delta = -(a^2/2) k_s (1 - n n) w, and sum_12 (1 - n n) = 8: 4 k_s a^2
    np.testing.assert_allclose(
        rotate[1], 4 * fcc.contact.k_s * A**2 * np.eye(3), rtol=1e-12, atol=1e-12 * scale
    )
    np.testing.assert_allclose(rotate[0], 0.0, atol=1e-12 * scale)  # centrosymmetric


def test_beads_outside_the_cell_and_a_non_diagonal_supercell_still_match():
    atoms = granphon.hcp(A)
    atoms.positions += 1.3 * atoms.cell[0] - 0.7 * atoms.cell[2]
    crystal = GranularCrystal(atoms, granphon.paper_glass(1e-4, 1e-4).linearize(A))
    k = random_k(10, seed=9)
    w = crystal.omega(k) / (2 * np.pi)
    ph = to_phonopy(crystal, supercell=[[3, 1, 0], [0, 3, 0], [1, 0, 2]])
    ph.run_qpoints(k_to_q(ph, k))
    assert np.max(np.abs(ph.qpoints.frequencies - w)) / np.max(w) < 1e-12


def test_too_small_supercell_is_refused(fcc):
    with pytest.raises(GranphonError, match="too small"):
        to_phonopy(fcc, supercell=2)
    with pytest.raises(GranphonError, match="supercell"):
        to_phonopy(fcc, supercell="big")


def test_minimal_supercell_validates_its_size(fcc):
    with pytest.raises(GranphonError, match="max_size"):
        minimal_supercell(fcc, max_size="big")


def test_wave_vector_conversion_round_trips(fcc_ph):
    k = random_k(6)
    np.testing.assert_allclose(q_to_k(fcc_ph, k_to_q(fcc_ph, k)), k, rtol=1e-13, atol=1e-9)
    # a reciprocal vector of the primitive cell is an integer q
    b = 2 * np.pi * np.linalg.inv(np.asarray(fcc_ph.primitive.cell)).T
    np.testing.assert_allclose(k_to_q(fcc_ph, b), np.eye(3), atol=1e-12)


def test_phonopy_group_velocity_is_the_fcc_sound_speed_in_m_per_s(fcc, fcc_ph):
    """Along x (normal to the square layers): c_L = a sqrt((k_n+k_s)/m) from the lattice
    sum over the 8 out-of-plane contacts (n_x^2 = 1/2, D_x = a/sqrt2); c_TR =
    a sqrt((k_n+k_s)/(2m)) after the rotational condensation (checked against a finite
    difference of omega in test_velocity)."""
    k_n, k_s, m = fcc.contact.k_n, fcc.contact.k_s, fcc.mass[0]
    c_L = A * np.sqrt((k_n + k_s) / m)
    c_TR = A * np.sqrt((k_n + k_s) / (2 * m))
    k = np.array([[1e-4 * 2 * np.pi / A, 0.0, 0.0]])
    fcc_ph.run_qpoints(k_to_q(fcc_ph, k), with_group_velocities=True)
    v = fcc_ph.qpoints.group_velocities[0, :3]  # m/s: HZ_FACTOR and q in 1/m
    np.testing.assert_allclose(v[:, 0], [c_TR, c_TR, c_L], rtol=1e-7)
    np.testing.assert_allclose(v[:, 1:], 0.0, atol=1e-8 * c_L)
    assert HZ_FACTOR == pytest.approx(1 / (2 * np.pi))


@pytest.mark.parametrize("name", ["fcc", "hcp"])
def test_phonopy_group_velocities_equal_granphon(name, request):
    crystal = request.getfixturevalue(name)
    ph = request.getfixturevalue(name + "_ph")
    k = random_k(8, seed=11)
    ph.run_qpoints(k_to_q(ph, k), with_group_velocities=True)
    v_ph = ph.qpoints.group_velocities
    v_gp = group_velocity(crystal, k)
    scale = np.max(np.abs(v_gp))
    assert np.max(np.abs(v_ph - v_gp)) / scale < 1e-8


def test_phonopy_dos_integrates_to_six_per_bead_and_equals_granphon(hcp, hcp_ph):
    sigma_hz = 5000.0
    hcp_ph.run_mesh([6, 6, 4], is_gamma_center=True)
    top = float(hcp_ph.mesh.frequencies.max())
    hcp_ph.run_total_dos(
        sigma=sigma_hz,
        use_tetrahedron_method=False,
        freq_min=-6 * sigma_hz,
        freq_max=top + 6 * sigma_hz,
        freq_pitch=sigma_hz / 10,
    )
    f, g = hcp_ph.total_dos.frequency_points, hcp_ph.total_dos.dos
    assert np.trapezoid(g, f) == pytest.approx(6 * hcp.n_beads, rel=1e-6)
    ours = density_of_states(hcp, mesh=(6, 6, 4), sigma=2 * np.pi * sigma_hz)
    away = f > 10 * sigma_hz  # granphon reflects the Gaussians at omega = 0, phonopy does not
    mine = 2 * np.pi * ours.evaluate(2 * np.pi * f[away])
    assert np.max(np.abs(mine - g[away])) / np.max(g) < 1e-10


def test_phonopy_projected_dos_on_pseudo_atoms_is_the_translation_rotation_split(fcc, fcc_ph):
    sigma_hz = 3000.0
    fcc_ph.run_mesh([6, 6, 6], is_gamma_center=True, with_eigenvectors=True, is_mesh_symmetry=False)
    fcc_ph.run_projected_dos(
        sigma=sigma_hz,
        use_tetrahedron_method=False,
        freq_min=10 * sigma_hz,
        freq_max=3e5,
        freq_pitch=2000.0,
    )
    p = fcc_ph.projected_dos
    ours = density_of_states(fcc, mesh=6, sigma=2 * np.pi * sigma_hz)
    w = 2 * np.pi * p.frequency_points
    for atom, part in ((0, "translational"), (1, "rotational")):
        mine = 2 * np.pi * ours.evaluate(w, part)
        assert np.max(np.abs(mine - p.projected_dos[atom])) / np.max(mine) < 1e-10


@pytest.mark.parametrize(
    "method",
    [
        "symmetrize_force_constants",
        "symmetrize_force_constants_by_space_group",
        "produce_force_constants",
        "generate_displacements",
        "auto_band_structure",
        "run_irreps",
        "run_thermal_properties",
        "save",
    ],
)
def test_methods_wrong_for_rotations_or_units_are_refused(fcc_ph, method):
    with pytest.raises(GranphonError, match="disabled for a granular crystal"):
        getattr(fcc_ph, method)()


def test_unit_factor_and_length_based_mesh_are_guarded(fcc_ph):
    with pytest.raises(GranphonError, match="fixed"):
        fcc_ph.unit_conversion_factor = 15.633302
    assert fcc_ph.unit_conversion_factor == HZ_FACTOR
    with pytest.raises(GranphonError, match="three integers"):
        fcc_ph.run_mesh(100.0)


def test_to_phonopy_needs_a_crystal():
    with pytest.raises(GranphonError, match="GranularCrystal"):
        to_phonopy(granphon.fcc())


# --- band.yaml --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def bands(fcc):
    return fcc.band_structure("GX,KL", 24)


def test_phonopy_bandplot_reads_granphon_band_yaml(bands, fcc, tmp_path):
    out = tmp_path / "band.yaml"
    write_band_yaml(bands, out, crystal=fcc)
    run = subprocess.run(
        [
            sys.executable,
            "-c",
            "from phonopy.scripts.phonopy_bandplot import run; run()",
            "--gnuplot",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode in (0, 1) and not run.stderr, run.stderr  # --gnuplot exits with 1
    lines = run.stdout.splitlines()
    ends = [float(x) for x in lines[1].lstrip("#").split()]
    rows = [line.split() for line in lines if line.strip() and not line.startswith("#")]
    data = np.array(rows, float)  # (distance, frequency), band after band
    N, nb = bands.omega.shape
    assert len(data) == N * nb  # "GX,KL": two segments, no shared point
    dist = data[:, 0].reshape(nb, N)
    freq = data[:, 1].reshape(nb, N).T
    # phonopy's parser returns granphon's connected bands, in Hz, along 1/m (no 2 pi)
    np.testing.assert_allclose(freq, bands.omega / (2 * np.pi), rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(dist[0], bands.distance / (2 * np.pi), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(ends, np.unique(bands.ticks) / (2 * np.pi), rtol=1e-6)
    seg = read_band_yaml(out)
    assert seg["labels"] == [["G", "X"], ["K", "L"]]
    assert seg["frequency_unit"] == "Hz"
    # and its plotting mode (which also parses the segment labels) draws it
    pdf = tmp_path / "band.pdf"
    run = subprocess.run(
        [
            sys.executable,
            "-c",
            "from phonopy.scripts.phonopy_bandplot import run; run()",
            "-o",
            str(pdf),
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert pdf.stat().st_size > 1000


def test_band_yaml_matches_phonopy_own_band_yaml(bands, fcc, fcc_ph, tmp_path):
    ours = tmp_path / "ours.yaml"
    write_band_yaml(bands, ours, crystal=fcc)
    d = read_band_yaml(ours)
    starts = np.cumsum(np.concatenate([[0], d["segment_nqpoint"][:-1]]))
    paths = [d["qpoints"][s : s + n] for s, n in zip(starts, d["segment_nqpoint"], strict=True)]
    fcc_ph.run_band_structure(paths)
    theirs = tmp_path / "theirs.yaml"
    fcc_ph.write_yaml_band_structure(filename=str(theirs))
    p = read_band_yaml(theirs)
    # (phonopy writes round-off at Gamma as tiny negative "imaginary" frequencies)
    np.testing.assert_allclose(np.sort(d["frequency"], 1), p["frequency"], rtol=1e-9, atol=1e-2)
    # phonopy's distance (1/m without 2 pi) restarts nothing at the jump, like ASE's
    np.testing.assert_allclose(d["distance"], p["distance"], rtol=1e-6, atol=1e-6)


def test_band_yaml_eigenvectors_are_phonopys_for_the_pseudo_atoms(fcc, fcc_ph, tmp_path):
    bs = fcc.band_structure("GX", 12)
    ours = tmp_path / "ours.yaml"
    write_band_yaml(bs, ours, crystal=fcc, eigenvectors=True)
    d = read_band_yaml(ours)
    np.testing.assert_allclose(d["eigenvectors"], bs.eigenvectors, atol=1e-13)
    fcc_ph.run_band_structure([d["qpoints"]], with_eigenvectors=True)
    theirs = tmp_path / "theirs.yaml"
    fcc_ph.write_yaml_band_structure(filename=str(theirs))
    p = read_band_yaml(theirs)
    # away from Gamma, the L branch (non-degenerate) is the same vector up to a phase
    w = bs.omega[1:]
    for i in range(1, 12):
        b_ours = int(np.argmax(bs.labels[i] == "L"))
        b_ph = int(np.argmin(np.abs(p["frequency"][i] - w[i - 1, b_ours] / (2 * np.pi))))
        overlap = np.vdot(d["eigenvectors"][i, :, b_ours], p["eigenvectors"][i, :, b_ph])
        assert abs(overlap) == pytest.approx(1.0, abs=1e-9)


def test_band_yaml_segments_share_their_special_points(fcc, tmp_path):
    bs = fcc.band_structure("GXW", 30)
    out = tmp_path / "gxw.yaml"
    write_band_yaml(bs, out)
    d = read_band_yaml(out)
    assert d["labels"] == [["G", "X"], ["X", "W"]]
    assert d["segment_nqpoint"].sum() == 31  # X written at the end of one and start of next
    n0 = d["segment_nqpoint"][0]
    np.testing.assert_allclose(d["qpoints"][n0 - 1], d["qpoints"][n0])
    np.testing.assert_allclose(d["distance"][-1], bs.distance[-1] / (2 * np.pi), rtol=1e-9)


def test_band_yaml_overwrites_but_does_not_write_into_missing_directory(bands, tmp_path):
    out = tmp_path / "band.yaml"
    write_band_yaml(bands, out)
    write_band_yaml(bands, out, unit="Hz")
    assert read_band_yaml(out)["frequency_unit"] == "Hz"
    write_band_yaml(bands, out, force=True, unit="kHz")
    assert read_band_yaml(out)["frequency_unit"] == "kHz"
    with pytest.raises(GranphonError, match="does not exist"):
        write_band_yaml(bands, tmp_path / "missing" / "band.yaml")
    with pytest.raises(GranphonError, match="unit"):
        write_band_yaml(bands, tmp_path / "b2.yaml", unit="THz?")


def test_phonopy_eigenvalues_are_checked_even_past_the_exactness_test(fcc, monkeypatch):
    """The last guard of to_phonopy: with the exactness test switched off, supercell=1
    (every contact folds onto the bead's own image; its frequencies were up to 66 % of
    the top frequency off) is still refused, by phonopy's eigenvalues at a generic q."""
    import granphon.io.phonopy.force_constants as fcmod

    monkeypatch.setattr(fcmod, "_is_exact", lambda *args, **kwargs: True)
    with pytest.raises(GranphonError, match="shortest vectors do not reproduce"):
        to_phonopy(fcc, supercell=1)
