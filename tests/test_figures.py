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


def test_figures_command_writes_discrete_and_continuum_figures(tmp_path):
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
    # a second run without --force refuses to overwrite
    assert main(["figures", "--out", str(tmp_path), "--no-simulation"]) == 2


def test_figures_into_a_missing_directory_is_a_clear_error(tmp_path, capsys):
    assert main(["figures", "--out", str(tmp_path / "missing")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_simulation_figures_small(tmp_path):
    from granphon.figures import simulation_figures

    paths = simulation_figures(str(tmp_path), n_layers=20, n_samples=256)
    assert len(paths) == 4
    assert all((tmp_path / p.split("/")[-1]).stat().st_size > 1000 for p in paths)
