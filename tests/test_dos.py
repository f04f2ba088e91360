"""Density of states on a k-mesh: normalisation, symmetry reduction, translation/rotation split."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import A

import granphon
from granphon import GranphonError, GranularCrystal
from granphon.dos import density_of_states, irreducible_mesh, mesh_kpoints


@pytest.fixture(scope="module")
def fcc():
    return granphon.paper_crystal(g_b=1e-4, g_t=1e-4)


@pytest.fixture(scope="module")
def hcp():
    return GranularCrystal(granphon.hcp(A), granphon.paper_glass(2e-4, 1e-4).linearize(A))


@pytest.mark.parametrize("name", ["fcc", "hcp"])
@pytest.mark.parametrize("method", ["gaussian", "histogram"])
def test_dos_integrates_to_six_modes_per_bead(name, method, request):
    crystal = request.getfixturevalue(name)
    dos = density_of_states(crystal, mesh=8, method=method, npoints=400)
    assert dos.integral() == pytest.approx(6 * crystal.n_beads, rel=1e-9)
    np.testing.assert_allclose(dos.total, dos.translational + dos.rotational, rtol=1e-14)
    assert np.all(dos.total >= 0)


@pytest.mark.parametrize("name", ["fcc", "hcp"])
def test_translational_and_rotational_parts_each_hold_three_modes_per_bead(name, request):
    """Completeness of the eigenvectors: at every k the translational weights of all
    modes sum to the dimension of the translation subspace, 3 n."""
    crystal = request.getfixturevalue(name)
    dos = density_of_states(crystal, mesh=6)
    assert dos.integral("translational") == pytest.approx(3 * crystal.n_beads, rel=1e-9)
    assert dos.integral("rotational") == pytest.approx(3 * crystal.n_beads, rel=1e-9)


@pytest.mark.parametrize("name", ["fcc", "hcp"])
def test_irreducible_mesh_gives_the_full_mesh_dos(name, request):
    """spglib's point group acts on rotations as on polar vectors, but omega and the
    translational weight are invariant, so the reduction must be exact."""
    crystal = request.getfixturevalue(name)
    mesh = (6, 6, 4) if name == "hcp" else 6
    sym = density_of_states(crystal, mesh=mesh, sigma=3e4)
    full = density_of_states(crystal, mesh=mesh, sigma=3e4, symmetry=False)
    assert sym.n_irreducible < full.n_irreducible == full.n_kpoints
    for part in ("total", "translational", "rotational"):
        a, b = getattr(sym, part), getattr(full, part)
        assert np.max(np.abs(a - b)) / np.max(b) < 1e-10


def test_irreducible_weights_cover_the_mesh(fcc):
    k, w = irreducible_mesh(fcc, (7, 7, 7))
    assert w.sum() == 7**3
    assert len(k) < 7**3 // 10  # O_h: 48 operations
    full = mesh_kpoints(fcc, 7)
    # every irreducible point is a mesh point
    frac = full @ fcc.cell.T / (2 * np.pi)
    ir = k @ fcc.cell.T / (2 * np.pi)
    d = np.abs(ir[:, None, :] - frac[None, :, :]).sum(-1).min(1)
    assert np.max(d) < 1e-12


def test_low_frequencies_are_translational(fcc):
    """Below the rotational branches the modes are acoustic: the rotational share of the
    DOS vanishes like (k a)^2 there."""
    dos = density_of_states(fcc, mesh=10, sigma=2e3)
    low = dos.omega < 0.15 * dos.omega[-1]
    rot = np.trapezoid(dos.rotational[low], dos.omega[low])
    tot = np.trapezoid(dos.total[low], dos.omega[low])
    assert tot > 0 and rot / tot < 0.02
    # the highest modes (rotations about the contact network) are mostly rotational
    high = dos.omega > 0.8 * dos.omega[-1]
    assert np.trapezoid(dos.rotational[high], dos.omega[high]) > np.trapezoid(
        dos.translational[high], dos.omega[high]
    )


def test_per_hz_and_evaluate_are_consistent(fcc):
    dos = density_of_states(fcc, mesh=5, npoints=300)
    assert np.trapezoid(dos.per_hz(), dos.frequency) == pytest.approx(6, rel=1e-9)
    np.testing.assert_allclose(dos.evaluate(dos.omega), dos.total, rtol=1e-12, atol=1e-30)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"mesh": 0}, "at least 1"),
        ({"mesh": (4, 4)}, "three integers"),
        ({"mesh": 2.5}, "integer"),
        ({"method": "tetrahedron"}, "gaussian"),
        ({"sigma": -1.0}, "sigma"),
        ({"npoints": 3}, "npoints"),
    ],
)
def test_bad_dos_input_names_the_fix(fcc, kwargs, match):
    args = {"mesh": 3, **kwargs}
    with pytest.raises(GranphonError, match=match):
        density_of_states(fcc, **args)


def test_dos_plot_keeps_six_modes_under_the_curve_in_khz(fcc):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from granphon.plotting.dos import plot_dos

    dos = density_of_states(fcc, mesh=6)
    fig, ax = plt.subplots()
    plot_dos(dos, ax, unit="kHz")
    total = ax.get_lines()[0]
    assert np.trapezoid(total.get_ydata(), total.get_xdata()) == pytest.approx(6, rel=1e-9)
    assert "kHz" in ax.get_xlabel() and "per kHz" in ax.get_ylabel()
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "total",
        "translational",
        "rotational",
    ]
    with pytest.raises(GranphonError, match="omega_ref"):
        plot_dos(dos, ax, unit="normalized")
    plt.close(fig)


def test_dos_command_writes_figure_and_data_and_runs_again(tmp_path, capsys):
    from granphon.cli import main

    out, data = tmp_path / "dos.png", tmp_path / "dos.csv"
    assert main(["dos", "fcc", "--mesh", "6", "--out", str(out), "--data", str(data)]) == 0
    assert out.stat().st_size > 1000
    table = np.loadtxt(data, delimiter=",", skiprows=1)
    assert np.trapezoid(table[:, 2], table[:, 1]) == pytest.approx(6, rel=1e-9)
    out.write_bytes(b"old")
    assert main(["dos", "fcc", "--mesh", "6", "--out", str(out)]) == 0
    assert out.stat().st_size > 1000
    assert main(["dos", "fcc", "--out", str(tmp_path / "no" / "dos.png")]) == 2
