"""The granphon command line."""

import json
import subprocess
import sys

import pytest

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
    table = np.loadtxt(data, delimiter=",", skiprows=1)
    assert table.shape == (20, 4 + 12)
    assert np.allclose(table[:, 4:10] / (2 * np.pi), table[:, 10:])


def test_existing_output_is_not_overwritten_without_force(tmp_path, capsys):
    out = tmp_path / "x.png"
    out.write_bytes(b"keep")
    assert main(["bands", "--out", str(out), "--models", "none"]) == 2
    assert "--force" in capsys.readouterr().err
    assert out.read_bytes() == b"keep"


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
