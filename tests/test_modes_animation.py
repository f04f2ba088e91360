"""Mode visualisation (issue 13): the motion of a normal mode on a supercell, its
animation (GIF/MP4), still frames and extxyz trajectories, and ``granphon mode``.

Expected motions are computed here from ``crystal.modes(k)`` directly:
``u_b(R, t) = Re(c v_b exp(i (k.(R + x_b) - omega t)))`` with ``v = e / sqrt(mass)``
and one complex constant ``c`` (the mode's free amplitude and phase)."""

import ase.io
import matplotlib.pyplot as plt
import numpy as np
import pytest
from ase import Atoms
from conftest import RHO, A

import granphon as gp
from granphon.build import lattice
from granphon.cli import main
from granphon.errors import GranphonError
from granphon.modeshape import default_repeats, mode_shape, mode_vector
from granphon.plotting.animation import save_mode
from granphon.plotting.modes import MARKER_COLOR, draw_mode

GENERIC_K = np.array([700.0, 300.0, 100.0])  # rad/m, no symmetry: non-degenerate modes


def rock_salt():
    d_big, d_small = 2.4e-3, 1.6e-3
    a = (d_big + d_small) / 2
    cell = a * np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]])
    atoms = Atoms("NaCl", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
    packing = gp.make_packing(atoms, diameter=[d_big, d_small], density=2500.0)
    return gp.GranularCrystal(packing, gp.HertzMindlin(69e9, 0.3, 2e-3, g_b=1e-2, g_t=1e-2))


def crystal_of(name, law):
    return rock_salt() if name == "rocksalt" else gp.GranularCrystal(lattice(name, A, RHO), law)


def fit_constant(model, data):
    """Least-squares complex c with Re(c model) = data; returns c and the residual."""
    basis = np.stack([model.real.ravel(), -model.imag.ravel()], 1)
    (re, im), *_ = np.linalg.lstsq(basis, data.ravel(), rcond=None)
    c = re + 1j * im
    return c, np.abs((c * model).real - data).max()


def test_trajectory_frames_are_re_v_exp_minus_i_omega_t(fcc_crystal, tmp_path):
    crystal, branch, n_frames = fcc_crystal, 4, 8
    path = tmp_path / "mode.extxyz"
    shape = mode_shape(crystal, GENERIC_K, branch, repeats=(3, 2, 2))
    save_mode(shape, path, n_frames=n_frames)
    images = ase.io.read(path, index=":")
    assert len(images) == n_frames and all(len(im) == 12 for im in images)
    # independent expectation: the crystal's own mode, rest positions by ase's repeat
    modes = crystal.modes(GENERIC_K)
    v = modes.eigenvectors[:, branch] / np.sqrt(crystal.mass_vector)
    omega = modes.omega[branch]
    rest = crystal.atoms.repeat((3, 2, 2)).get_positions()
    times = np.array([im.info["time"] for im in images])
    np.testing.assert_allclose(times, np.arange(n_frames) * 2 * np.pi / omega / n_frames)
    bloch = np.exp(1j * (rest @ GENERIC_K)[None, :, None] - 1j * omega * times[:, None, None])
    model = np.concatenate([bloch * v[:3], bloch * v[3:]], axis=2)  # (frames, beads, 6)
    data = np.stack(
        [np.hstack([im.arrays["displacement"], im.arrays["rotation"]]) for im in images]
    )
    c, residual = fit_constant(model, data)
    assert abs(c) > 0 and residual <= 1e-12 * np.abs(data).max()
    for im in images:  # positions are the rest positions moved by the displacement
        np.testing.assert_allclose(im.positions, rest + im.arrays["displacement"], atol=1e-15)
        np.testing.assert_allclose(im.arrays["diameter"], A)
        np.testing.assert_allclose(im.arrays["density"], RHO)


def test_gif_has_every_frame_and_png_is_one_frame(fcc_crystal, tmp_path):
    from PIL import Image

    shape = mode_shape(fcc_crystal, "X", "TR")
    save_mode(shape, tmp_path / "tr.gif", n_frames=4, name="fcc")
    save_mode(shape, tmp_path / "tr.png", n_frames=4, name="fcc")
    with Image.open(tmp_path / "tr.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == 4
    assert (tmp_path / "tr.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("scaling", ["joint", "independent"])
def test_exaggeration_reaches_its_limits(fcc_crystal, scaling):
    """A transverse mode near Gamma mixes translation and rotation: joint scaling keeps
    their ratio (one limit reached), independent scaling reaches both."""
    fraction, angle, n = 0.1, np.radians(20.0), 360
    shape = mode_shape(
        fcc_crystal, np.array([600.0, 0, 0]), "TR", (8, 1, 1), fraction, angle, scaling
    )
    frames = [shape.motion(j, n) for j in range(n)]
    max_u = max(np.linalg.norm(u, axis=1).max() for u, _ in frames) / A
    max_w = max(np.linalg.norm(w, axis=1).max() for _, w in frames)
    assert max_u == pytest.approx(fraction, rel=1e-4)
    if scaling == "independent":
        assert max_w == pytest.approx(angle, rel=1e-4)
    else:  # the physical ratio: |w| a / |u| from the crystal's own eigenvector
        v = mode_vector(fcc_crystal.modes(np.array([600.0, 0, 0])), shape.branch)
        v = v / np.sqrt(fcc_crystal.mass_vector)
        ratio = np.linalg.norm(v[3:]) / np.linalg.norm(v[:3])
        assert max_w < angle and max_w == pytest.approx(ratio * fraction * A, rel=1e-4)
    assert shape.max_displacement / A == pytest.approx(max_u, rel=1e-4)


def test_pure_rotation_reaches_the_angle_and_has_no_displacement(fcc_crystal):
    shape = mode_shape(fcc_crystal, "X", "RT", max_angle=np.radians(30.0))
    assert shape.label == "RT" and shape.scale_u == 0.0
    assert np.all(shape.amplitude[:, :3] == 0)
    assert shape.max_angle == pytest.approx(np.radians(30.0))


def test_degenerate_pair_does_not_depend_on_the_eigensolver_basis(fcc_crystal):
    k = fcc_crystal.modes(np.array([1500.0, 0, 0]))
    pair = np.flatnonzero(k.labels == "TR")
    assert len(pair) == 2 and np.isclose(*k.omega[pair], rtol=1e-9)
    mixed = k.eigenvectors.copy()
    theta, phase = 0.7, np.exp(0.4j)
    U = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]]) * phase
    mixed[:, pair] = mixed[:, pair] @ U
    other = type(k)(**{**k.__dict__, "eigenvectors": mixed})
    D = fcc_crystal.dynamical_matrix(k.k)
    for b in pair:
        v = mode_vector(k, b)
        np.testing.assert_allclose(mode_vector(other, b), v, atol=1e-12)
        np.testing.assert_allclose(D @ v, k.omega[b] ** 2 * v, rtol=1e-9, atol=1e-3)
    first, second = (mode_vector(k, b) for b in pair)
    assert abs(np.vdot(first, second)) < 1e-12
    assert np.argmax(np.abs(first)) == 1 and np.argmax(np.abs(second)) == 2  # u_y, then u_z


def test_default_supercell_follows_the_period(fcc_crystal):
    """Gamma needs one cell, X (fractional -1/2 along a1) two; the default then adds
    whole periods up to MIN_EXTENT bead diameters."""
    X = np.array([-0.5, 0, 0]) @ fcc_crystal.reciprocal_cell
    assert default_repeats(fcc_crystal, np.zeros(3), min_extent=0) == ((1, 1, 1), True)
    assert default_repeats(fcc_crystal, X, min_extent=0) == ((2, 1, 1), True)
    reps, periodic = default_repeats(fcc_crystal, X)
    assert periodic and reps[0] % 2 == 0 and min(reps) * A >= 4 * A - 1e-12


@pytest.mark.parametrize("name", ["fcc", "hcp", "bcc", "sc", "rocksalt"])
def test_drawn_frame_has_beads_markers_units_and_title(name, paper_contact):
    crystal = crystal_of(name, paper_contact)
    shape = mode_shape(crystal, {"hcp": "A", "bcc": "H"}.get(name, "X"), 1)
    drawing = draw_mode(shape, name=name)
    ax = drawing.ax
    try:
        assert ax.get_xlabel().endswith("(mm)") and ax.get_ylabel().endswith("(mm)")
        title = ax.get_title()
        assert f"branch {shape.branch} ({shape.label})" in title and "kHz" in title
        assert "rad/m" in title and "exaggerated" in title
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        n_species = 2 if name == "rocksalt" else 1
        assert sum("mm" in t and "kg/m" in t for t in texts) == n_species
        assert "radius turned by w" in texts and "rest position" in texts
        circles = [p for p in ax.patches if type(p).__name__ == "Circle"]
        assert len(circles) == len(drawing.markers) > 4
        assert {line.get_color() for line in drawing.markers} == {MARKER_COLOR}
        colors = {tuple(c.get_facecolor()) for c in circles}
        assert len(colors) == n_species
        # the legend sits outside the data
        fig = ax.figure
        fig.canvas.draw()
        legend_box = ax.get_legend().get_window_extent()
        assert legend_box.x0 >= ax.get_window_extent().x1
    finally:
        plt.close(ax.figure)


def test_rotation_turns_the_painted_radius(fcc_crystal):
    shape = mode_shape(fcc_crystal, "X", "RT")
    drawing = draw_mode(shape, n_frames=4)
    start = [np.array(line.get_xydata()) for line in drawing.markers]
    drawing.update(2, 4)  # half a period: the rotation has changed sign
    moved = [np.array(line.get_xydata()) for line in drawing.markers]
    plt.close(drawing.ax.figure)
    assert max(np.abs(a - b).max() for a, b in zip(start, moved, strict=True)) > 0.1  # mm


def test_auto_projection_contains_k(hcp_crystal):
    shape = mode_shape(hcp_crystal, "A", 0)  # k along z
    drawing = draw_mode(shape)
    try:
        assert drawing.axes[0] == 2 and drawing.ax.get_xlabel() == "z (mm)"
    finally:
        plt.close(drawing.ax.figure)


def test_mp4_without_ffmpeg_is_a_clear_error(fcc_crystal, tmp_path, monkeypatch):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    shape = mode_shape(fcc_crystal, "X", 0)
    with pytest.raises(GranphonError, match="ffmpeg.*gif"):
        save_mode(shape, tmp_path / "m.mp4")
    assert not (tmp_path / "m.mp4").exists()


def test_cli_writes_a_frame_and_says_which_label_it_took(tmp_path, capsys):
    out = tmp_path / "tr.png"
    assert main(["mode", "fcc", "--k", "X", "--branch", "TR", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    printed = capsys.readouterr().out
    assert "took the lowest" in printed and "TR:1" in printed


def test_cli_fractional_k_and_trajectory(tmp_path, fcc_crystal):
    out = tmp_path / "m.extxyz"
    args = ["mode", "fcc", "--k", "0.25,0,0", "--branch", "L", "--frames", "5"]
    assert main([*args, "--out", str(out)]) == 0
    images = ase.io.read(out, index=":")
    k = np.array([0.25, 0, 0]) @ fcc_crystal.reciprocal_cell
    assert len(images) == 5
    np.testing.assert_allclose(images[0].info["k"], k)
    assert images[0].info["mode"] == f"L (branch {images[0].info['branch']})"


def test_trajectory_at_gamma_keeps_the_label_and_a_nan_time(fcc_crystal, tmp_path):
    """Zero frequency: no period (time NaN), frames still sweep the phase; a label ``T``
    must not come back as a boolean."""
    shape = mode_shape(fcc_crystal, "G", "T")
    save_mode(shape, tmp_path / "g.extxyz", n_frames=4)
    images = ase.io.read(tmp_path / "g.extxyz", index=":")
    assert images[0].info["mode"] == "T (branch 0)" and np.isnan(images[1].info["time"])
    u = [im.arrays["displacement"][0] for im in images]
    np.testing.assert_allclose(u[0], -u[2], atol=1e-15)  # half a cycle apart
    assert np.linalg.norm(u[0]) == pytest.approx(0.25 * A)


@pytest.mark.parametrize(
    "extra, option",
    [
        (["--k", "Q"], "--k"),
        (["--branch", "12"], "--branch"),
        (["--branch", "XY"], "--branch"),
        (["--branch", "TR:5"], "--branch"),
        (["--out", "mode.avi"], "--out"),
        (["--supercell", "2,2"], "--supercell"),
        (["--exaggerate", "0"], "--exaggerate"),
        (["--frames", "0"], "--frames"),
    ],
)
def test_cli_bad_input_names_the_option(extra, option, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["mode", "fcc", "--out", "mode.png", *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"error: {option}" in err
    assert not (tmp_path / "mode.png").exists()


def test_api_bad_input(fcc_crystal):
    with pytest.raises(GranphonError, match="known points"):
        mode_shape(fcc_crystal, "Q", 0)
    with pytest.raises(GranphonError, match="0 ... 5"):
        mode_shape(fcc_crystal, "X", 6)
    with pytest.raises(GranphonError, match="scaling"):
        mode_shape(fcc_crystal, "X", 0, scaling="loud")
    with pytest.raises(GranphonError, match="projection"):
        draw_mode(mode_shape(fcc_crystal, "X", 0), projection="w")


def test_only_periodic_directions_are_repeated():
    """Slabs (issue 10): a direction with pbc false gets one cell, and asking for more
    is an error naming the supercell (a stand-in crystal: GranularCrystal is 3D-periodic
    for now)."""
    from types import SimpleNamespace

    from granphon.modeshape import _check_repeats

    cell = np.diag([A, A, 10 * A])
    slab = SimpleNamespace(
        cell=cell, diameter=np.array([A]), atoms=SimpleNamespace(pbc=np.array([1, 1, 0], bool))
    )
    k = np.array([np.pi / A, 0.0, 0.0])  # zone boundary along x
    reps, periodic = default_repeats(slab, k)
    assert reps[2] == 1 and reps[0] % 2 == 0 and reps[1] >= 4 and periodic
    with pytest.raises(GranphonError, match="supercell.*periodic"):
        _check_repeats(slab, k, (2, 2, 2))
