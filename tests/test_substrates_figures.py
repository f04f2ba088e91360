"""The CLI, the figure helpers and the page of issue 14 (docs/substrates.md).

Independent routes: the CLI's crystal against one built with the API (and the
bead-substrate stiffness against Hertz-Mindlin written out with the two materials),
the page's code blocks run as written.
"""

import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

import granphon as gp
from granphon.cli import main
from granphon.cli.app import build_parser
from granphon.cli.crystal import crystal_from_args

pytestmark = pytest.mark.filterwarnings("ignore::granphon.errors.MechanismWarning")

ELASTIC = ["--substrate", "elastic", "--substrate-young", "1e9", "--substrate-poisson",
           "0.25", "--substrate-density", "1000"]  # fmt: skip


def test_cli_crystal_on_an_elastic_substrate_is_the_apis():
    args = build_parser().parse_args(["bands", "monolayer", *ELASTIC])
    crystal = crystal_from_args(args)
    (wall,) = crystal.walls
    assert wall.substrate == gp.ElasticHalfSpace(1e9, 0.25, 1000.0)
    r = crystal.diameter[0] / 2
    np.testing.assert_allclose(wall.point[2], -r)
    # Hertz-Mindlin of the beads (69 GPa, 0.3, 2 mN) on a flat of the substrate's material
    E_star = 1 / ((1 - 0.3**2) / 69e9 + (1 - 0.25**2) / 1e9)
    np.testing.assert_allclose(crystal.wall_contacts.k_n, np.cbrt(6 * 2e-3 * E_star**2 * r))
    k = np.array([[200.0, 0, 0]])
    sw = crystal.surface_waves(k)
    assert sw.count[0] > 0 and np.all(sw.omega[0, : sw.count[0]] < 200.0 * wall.substrate.c_t)


def test_cli_bands_monolayer_elastic_writes_the_figure(tmp_path, capsys):
    out = tmp_path / "saw.png"
    assert main(["bands", "monolayer", *ELASTIC, "--points", "20", "--out", str(out)]) == 0
    assert out.stat().st_size > 0 and "bound surface waves" in capsys.readouterr().out
    never = str(tmp_path / "never.png")
    assert main(["bands", "monolayer", "--substrate", "elastic", "--out", never]) == 2
    assert "--substrate-density" in capsys.readouterr().err
    assert main(["bands", "monolayer", "--substrate-young", "1e9", "--out", never]) == 2
    assert "--substrate elastic" in capsys.readouterr().err
    bad = [*ELASTIC[:-1], "-5"]
    assert main(["bands", "monolayer", *bad, "--out", never]) == 2
    assert "density" in capsys.readouterr().err
    data = str(tmp_path / "x.csv")
    assert main(["bands", "monolayer", *ELASTIC, "--data", data, "--out", never]) == 2
    assert "--data" in capsys.readouterr().err


def test_plot_surface_waves_draws_every_bound_wave():
    from granphon.figures.substrates import microsphere_monolayer, plot_surface_waves

    crystal = microsphere_monolayer()
    k = np.linspace(0, 0.1, 12)[:, None] * crystal.reciprocal_cell[0] / 2
    fig, ax = plt.subplots()
    out = plot_surface_waves(ax, crystal, k, np.linalg.norm(k, axis=1), 6e9, n_omega=40)
    dots = [c for c in ax.collections if c.get_offsets().shape[0] == out["waves"].omega.size]
    assert len(dots) == 1 and out["unit"] == "MHz"
    assert ax.get_xlabel() and ax.get_ylabel().endswith("(MHz)")
    assert {t.get_text() for t in ax.get_legend().get_texts()} >= {"bound surface waves"}
    plt.close(fig)


def test_the_page_code_runs():
    page = Path(__file__).resolve().parents[1] / "docs" / "substrates.md"
    blocks = re.findall(r"^```python\n(.*?)^```", page.read_text(), re.S | re.M)
    assert blocks
    for i, body in enumerate(blocks):
        exec(compile(body, f"docs/substrates.md, block {i + 1}", "exec"), {})
