"""The paper's figures and summary table (``granphon figures``)."""

from granphon.cli import main
from granphon.figures import summary_table


def test_summary_table_flags_the_longitudinal_cutoff_typo_and_nothing_else_in_sec3():
    table = summary_table()
    rows = [r for r in table.splitlines() if r.startswith("| ") and "quantity" not in r]
    assert len(rows) == 3 * 13
    typo = [r for r in rows if "typo" in r]
    # only the pi rho_b a^3 form of eqcutoffL (42 instead of 48) disagrees
    assert len(typo) == 3 and all("eqcutoffL" in r and "reproduced / typo" in r for r in typo)


def test_figures_command_writes_discrete_and_continuum_figures(tmp_path, monkeypatch):
    assert main(["figures", "--out", str(tmp_path), "--no-simulation"]) == 0
    names = {p.name for p in tmp_path.iterdir()}
    assert {
        "paper_fig2_discrete_frictional.png",
        "paper_fig3_discrete_rolling.png",
        "continuum_cosserat_fcc_x.png",
        "continuum_enhanced_fcc_x.png",
        "summary.md",
    } <= names
    assert all((tmp_path / n).stat().st_size > 1000 for n in names)
    # a second run overwrites (with or without --force); its figure makers are stubbed
    # out (each has its own test), so that this checks the existing-file path only
    import granphon.figures.make as make

    for name in dir(make):
        if name.endswith("_figures") and callable(getattr(make, name)):
            monkeypatch.setattr(make, name, lambda *a, **k: [])
    (tmp_path / "summary.md").write_text("old")
    assert main(["figures", "--out", str(tmp_path), "--no-simulation"]) == 0
    assert (tmp_path / "summary.md").read_text() != "old"


def test_figures_into_a_missing_directory_is_a_clear_error(tmp_path, capsys):
    assert main(["figures", "--out", str(tmp_path / "missing")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_simulation_figures_small(tmp_path):
    from granphon.figures import simulation_figures

    paths = simulation_figures(str(tmp_path), n_layers=20, n_samples=256)
    assert len(paths) == 4
    assert all((tmp_path / p.split("/")[-1]).stat().st_size > 1000 for p in paths)


def test_continuum_figures_check_their_files_before_any_work(tmp_path):
    import pytest

    from granphon.errors import GranphonError
    from granphon.figures import make_figures
    from granphon.figures.continuum import CONTINUUM_FIGURES

    with pytest.raises(GranphonError, match="does not exist"):
        make_figures(tmp_path / "missing", progress=False)
    assert not (tmp_path / "missing").exists()
    (tmp_path / "adir").mkdir()
    (tmp_path / "adir" / CONTINUUM_FIGURES[0]).mkdir()  # a directory in the way
    with pytest.raises(GranphonError, match="is a directory"):
        make_figures(tmp_path / "adir", progress=False)
    assert sorted(p.name for p in (tmp_path / "adir").iterdir()) == [CONTINUUM_FIGURES[0]]


def test_figure_code_lives_in_granphon_figures_and_sets_no_backend():
    from pathlib import Path

    import granphon

    root = Path(granphon.__file__).parent
    for path in root.rglob("*.py"):
        text = path.read_text()
        if path != root / "cli" / "app.py":
            assert "matplotlib.use(" not in text, path
        if path.parent.name == "continuum":
            assert "plotting" not in text.replace("granphon.plotting.continuum", ""), path
