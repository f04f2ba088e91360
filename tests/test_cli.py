"""The granphon command line."""

import json
import subprocess
import sys

import numpy as np
import pytest

import granphon as gp
from granphon.cli import main


def test_bands_default_writes_a_non_empty_png(tmp_path):
    out = tmp_path / "fcc.png"
    assert main(["bands", "fcc", "--out", str(out), "--points", "60"]) == 0
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_bands_writes_data_and_vector_formats(tmp_path):
    out, data = tmp_path / "hcp.pdf", tmp_path / "hcp.json"
    args = [
        "bands",
        "hcp",
        "--path",
        "GMKGA",
        "--points",
        "40",
        "--models",
        "none",
        "--unit",
        "kHz",
        "--g-b-rel",
        "0.1",
        "--g-t-rel",
        "0.1",
        "--out",
        str(out),
        "--data",
        str(data),
    ]
    assert main(args) == 0
    assert out.read_bytes()[:4] == b"%PDF"
    table = json.loads(data.read_text())
    assert len(table["omega"]) == 40 and len(table["omega"][0]) == 12
    assert table["units"]["omega"] == "rad/s"


def test_bands_csv_in_si_units(tmp_path):
    import numpy as np

    data = tmp_path / "sc.csv"
    assert (
        main(
            [
                "bands",
                "sc",
                "--points",
                "20",
                "--models",
                "none",
                "--k-n",
                "1e5",
                "--out",
                str(tmp_path / "sc.svg"),
                "--data",
                str(data),
            ]
        )
        == 0
    )
    table = _read_csv(data)
    assert table.shape == (20, 4 + 12)
    assert np.allclose(table[:, 4:10] / (2 * np.pi), table[:, 10:])


def test_quick_start_runs_twice_in_the_same_directory(tmp_path, monkeypatch):
    # README quick start: `granphon bands fcc --out fcc.png`, then again (phonopy and
    # ASE overwrite their outputs too); --force stays accepted
    monkeypatch.chdir(tmp_path)
    png = b"\x89PNG\r\n\x1a\n"
    for _ in range(2):
        assert main(["bands", "fcc", "--out", "fcc.png"]) == 0
        assert (tmp_path / "fcc.png").read_bytes()[:8] == png
    (tmp_path / "fcc.png").write_bytes(b"old")
    assert main(["bands", "fcc", "--out", "fcc.png", "--force"]) == 0
    assert (tmp_path / "fcc.png").read_bytes()[:8] == png
    data = ["--points", "20", "--models", "none", "--data", "b.csv"]
    for _ in range(2):
        assert main(["bands", "fcc", "--out", "b.png", *data]) == 0
    assert (tmp_path / "b.csv").stat().st_size > 1000


def test_the_input_structure_file_is_never_overwritten(tmp_path, capsys):
    from granphon.io.ase import write_extxyz

    src = tmp_path / "crystal.extxyz"
    write_extxyz(src, gp.fcc(2e-3, 2000.0))
    before = src.read_bytes()
    for extra in (["--data", str(src)], ["--out", str(src)], ["--data", str(src), "--force"]):
        argv = ["bands", str(src), "--out", str(tmp_path / "x.png"), *extra]
        assert main(argv) == 2
        assert "input file" in capsys.readouterr().err
    assert src.read_bytes() == before
    assert not (tmp_path / "x.png").exists()


def test_missing_output_directory_and_bad_input_are_clear_errors(tmp_path, capsys):
    assert main(["bands", "--out", str(tmp_path / "nope" / "x.png")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["bands", "diamond", "--out", str(tmp_path / "d.png")]) == 2
    assert "unknown lattice" in capsys.readouterr().err
    assert main(["bands", "--poisson", "0.7", "--out", str(tmp_path / "p.png")]) == 2
    assert "poisson" in capsys.readouterr().err
    assert main(["bands", "--path", "GQ", "--out", str(tmp_path / "q.png")]) == 2
    assert "special point" in capsys.readouterr().err


@pytest.mark.parametrize("sub", [[], ["bands"]])
def test_help_runs(sub):
    res = subprocess.run(
        [sys.executable, "-m", "granphon", *sub, "--help"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0 and "usage" in res.stdout


def test_a_broken_subcommand_module_is_an_error_not_a_missing_command(monkeypatch):
    from granphon.cli import app

    monkeypatch.setattr(app, "SUBCOMMANDS", [*app.SUBCOMMANDS, "no_such_command"])
    with pytest.raises(ModuleNotFoundError, match="no_such_command"):
        app.build_parser()


def test_cli_package_reexports_the_entry_point():
    import granphon.cli
    from granphon.cli import app

    assert granphon.cli.main is app.main and granphon.cli.build_parser is app.build_parser


def _rocksalt(d1=2e-3, d2=1e-3):
    """Rock salt of two bead sizes: only unlike beads touch (centre distance (d1+d2)/2)."""
    from ase import Atoms

    a = (d1 + d2) / 2
    cell = np.array([[0, a, a], [a, 0, a], [a, a, 0]])
    atoms = Atoms("NaCl", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
    return gp.make_packing(atoms, diameter=np.array([d1, d2]), density=2000.0)


def _gamma_hz(tmp_path, argv):
    data = tmp_path / "out.csv"
    out = tmp_path / "out.png"
    assert (
        main([*argv, "--models", "none", "--points", "4", "--out", str(out), "--data", str(data)])
        == 0
    )
    table = _read_csv(data)
    n = (table.shape[1] - 4) // 2
    return table[0, 4 + n :]


def test_structure_file_gets_per_pair_hertz_mindlin(tmp_path):
    """Beads of 2 mm and 1 mm: Hertz-Mindlin at each pair's effective radius (the API's
    160.7 / 200.4 kHz at Gamma), not linearised at --diameter (171.9 / 214.4 kHz)."""
    from granphon.io.ase import write_extxyz

    atoms = _rocksalt()
    write_extxyz(tmp_path / "rs.extxyz", atoms)
    f = _gamma_hz(tmp_path, ["bands", str(tmp_path / "rs.extxyz")])
    api = gp.GranularCrystal(atoms, gp.HertzMindlin(69e9, 0.3, 2e-3))
    ref = np.sort(api.omega(np.zeros(3))) / (2 * np.pi)
    np.testing.assert_allclose(f[6:], ref[6:], rtol=1e-6)
    assert abs(f[6] / 1e3 - 160.7) < 0.05 and abs(f[-1] / 1e3 - 200.4) < 0.05


def test_relative_rolling_is_per_contact(tmp_path):
    """--g-b-rel r: G_B = r k_n a^2 with each contact's own k_n and a = r_i + r_j."""
    from granphon.io.ase import write_extxyz

    atoms = _rocksalt()
    write_extxyz(tmp_path / "rs.extxyz", atoms)
    f = _gamma_hz(tmp_path, ["bands", str(tmp_path / "rs.extxyz"), "--g-b-rel", "0.1"])
    # Hertz by hand: R* = (1 mm * 0.5 mm) / 1.5 mm, E* = E / (2 (1 - nu^2))
    r_eff, e_star = 1e-3 * 0.5e-3 / 1.5e-3, 69e9 / (2 * (1 - 0.3**2))
    k_n = (6 * 2e-3 * e_star**2 * r_eff) ** (1 / 3)
    k_s = 2 * (1 - 0.3) / (2 - 0.3) * k_n
    law = gp.LinearContact(k_n, k_s, 0.1 * k_n * 1.5e-3**2, 0.0)
    ref = np.sort(gp.GranularCrystal(atoms, law).omega(np.zeros(3))) / (2 * np.pi)
    np.testing.assert_allclose(f[6:], ref[6:], rtol=1e-6)


def test_plain_extxyz_takes_diameter_and_density(tmp_path):
    """A plain extxyz (ASE's own, metres, no per-bead arrays) uses --diameter/--density."""
    import ase.io

    plain = gp.fcc(2e-3, 2000.0)
    del plain.arrays["diameter"], plain.arrays["density"]
    ase.io.write(tmp_path / "plain.extxyz", plain, format="extxyz")
    argv = ["bands", str(tmp_path / "plain.extxyz"), "--diameter", "2e-3", "--density", "2000"]
    f = _gamma_hz(tmp_path, argv)
    ref = np.sort(gp.paper_crystal().omega(np.zeros(3))) / (2 * np.pi)
    np.testing.assert_allclose(f, ref, rtol=1e-6, atol=1e-6 * ref.max())


def test_stiffness_range_in_titles():
    from granphon.cli.crystal import contact_summary, format_range

    assert format_range([1.62e5, 2.0512e5], "N/m", tex=False) == "1.620-2.051 x 10^5 N/m"
    assert format_range([2.0512e5] * 3, "N/m") == "2.051 $\\times 10^{5}$ N/m"
    assert format_range([0.0, 0.0], "N m/rad") == "0 N m/rad"
    text = contact_summary(gp.paper_crystal(), tex=False)
    assert text.startswith("k_n = 2.051 x 10^5 N/m, k_s = 1.689 x 10^5 N/m, g_b = 0")


def test_internal_error_is_one_paragraph_and_debug_re_raises(monkeypatch, tmp_path, capsys):
    from granphon.cli import bands

    def boom(args):
        raise RuntimeError("boom\n\nsecond line")

    monkeypatch.setattr(bands.Command, "run", staticmethod(boom))
    assert main(["bands", "--out", str(tmp_path / "x.png")]) == 3
    err = capsys.readouterr().err
    assert err.startswith("granphon bands: internal error (RuntimeError: boom second line)")
    assert "--debug" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    with pytest.raises(RuntimeError, match="boom"):
        main(["--debug", "bands"])
    with pytest.raises(RuntimeError, match="boom"):
        main(["bands", "--debug"])


def test_keyboard_interrupt_exits_130_quietly(monkeypatch, capsys):
    from granphon.cli import bands

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(bands.Command, "run", staticmethod(interrupted))
    assert main(["bands"]) == 130
    assert "Traceback" not in capsys.readouterr().err


def test_messages_speak_of_options_not_python():
    from granphon.cli.app import command_line_message
    from granphon.errors import GranphonError
    from granphon.io.output import check_output_path

    with pytest.raises(GranphonError) as info:
        gp.make_packing(_without_density())
    msg = command_line_message(str(info.value))
    assert "give --density on the command line" in msg and "make_packing" not in msg
    with pytest.raises(GranphonError) as info:
        check_output_path(__file__, inputs=[__file__])
    msg = command_line_message(str(info.value))
    assert "input file" in msg and "force" not in msg


def _read_csv(path):
    """The numbers of a ``--data`` CSV: ``#`` lines, then one header row."""
    lines = [line for line in open(path) if not line.startswith("#")]
    return np.loadtxt(lines[1:], delimiter=",", ndmin=2)


def _without_density():
    atoms = gp.fcc()
    del atoms.arrays["density"]
    return atoms


def test_cif_without_arrays_still_works(tmp_path):
    import ase.io

    plain = gp.fcc(2e-3, 2000.0)
    del plain.arrays["diameter"], plain.arrays["density"]
    ase.io.write(tmp_path / "p.cif", plain)
    f = _gamma_hz(tmp_path, ["bands", str(tmp_path / "p.cif")])
    assert np.count_nonzero(f < 1.0) == 3 and f.max() > 1e3


def test_title_gives_the_range_of_per_contact_stiffness(tmp_path, monkeypatch):
    """2 mm beads touching along y, z and 1 mm beads along x: two Hertz stiffnesses,
    k_n = (6 F E*^2 R*)^(1/3) with R* = 0.5 mm and 1/3 mm, shown as a range."""
    from ase import Atoms

    import granphon.plotting
    from granphon.io.ase import write_extxyz

    cell = np.diag([3e-3, 2e-3, 2e-3])
    atoms = Atoms("NaCl", positions=[[0, 0, 0], [1.5e-3, 0, 0]], cell=cell, pbc=True)
    atoms = gp.make_packing(atoms, diameter=np.array([2e-3, 1e-3]), density=2000.0)
    write_extxyz(tmp_path / "two.extxyz", atoms)
    titles = []
    monkeypatch.setattr(
        granphon.plotting, "save_figure", lambda fig, path: titles.append(fig.axes[0].get_title())
    )
    argv = ["bands", str(tmp_path / "two.extxyz"), "--path", "GX", "--models", "none"]
    assert main([*argv, "--out", str(tmp_path / "t.png")]) == 0
    e_star = 69e9 / (2 * (1 - 0.3**2))
    lo, hi = ((6 * 2e-3 * e_star**2 * r) ** (1 / 3) / 1e5 for r in (1e-3 / 3, 0.5e-3))
    assert f"$k_n$ = {lo:.3f}-{hi:.3f} $\\times 10^{{5}}$ N/m" in titles[0]


def test_out_of_memory_is_a_user_error_not_an_internal_one(monkeypatch, capsys):
    from granphon.cli import bands

    def huge(args):
        raise MemoryError

    monkeypatch.setattr(bands.Command, "run", staticmethod(huge))
    assert main(["bands"]) == 2
    err = capsys.readouterr().err
    assert "out of memory" in err and "--points" in err and "internal" not in err
