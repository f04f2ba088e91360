"""The documentation pages cannot rot: their code runs, their tables match the code.

* docs/from-phonopy.md: every ``python`` block runs, in order, in one namespace (the
  asserts in the blocks are the checks), the ``phonopy-bandplot`` command it shows reads
  the file the blocks wrote, and its table of refused phonopy methods names every method
  that :class:`granphon.io.phonopy.GranularPhonopy` refuses;
* docs/gallery.md shows every figure of docs/figures/ (and only those), each with the
  command that makes it;
* docs/equation-numbers.md: the numbering script follows LaTeX's rules, the table is
  consecutive, and every paper label the docs and docstrings cite is in it.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

from granphon.io.phonopy import GranularPhonopy

DOCS = Path(__file__).resolve().parents[1] / "docs"
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


def blocks(page: str, language: str) -> list[str]:
    """The fenced code blocks of ``page`` (a file in docs/) in ``language``, in order."""
    text = (DOCS / page).read_text()
    return [body for lang, body in FENCE.findall(text) if lang == language]


def test_from_phonopy_page_code_blocks_run_and_phonopy_bandplot_reads_their_band_yaml(
    tmp_path, monkeypatch
):
    code = blocks("from-phonopy.md", "python")
    assert len(code) >= 4, "the page lost its examples"
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for i, body in enumerate(code):
        exec(compile(body, f"docs/from-phonopy.md, python block {i + 1}", "exec"), namespace)
    assert (tmp_path / "band.yaml").is_file()
    (command,) = [b for b in blocks("from-phonopy.md", "") if b.startswith("phonopy-bandplot")]
    args = shlex.split(command)[1:]
    run = "import sys; from phonopy.scripts.phonopy_bandplot import run; sys.argv[1:] = "
    subprocess.run(
        [sys.executable, "-c", run + repr(args) + "; run()"],
        check=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
        capture_output=True,
    )
    assert (tmp_path / "band.pdf").stat().st_size > 0


def test_from_phonopy_page_names_every_method_granular_phonopy_refuses():
    text = (DOCS / "from-phonopy.md").read_text()
    refusals = text[text.index("## What phonopy is not allowed to do here") :]
    refused = [
        name
        for name, attr in vars(GranularPhonopy).items()
        if callable(attr) and (attr.__doc__ or "").startswith("Disabled")
    ]
    assert len(refused) >= 10
    missing = [name for name in refused if f"`{name}`" not in refusals]
    assert not missing, f"docs/from-phonopy.md does not list the refused {missing}"


def test_gallery_shows_every_figure_with_the_command_that_makes_it():
    text = (DOCS / "gallery.md").read_text()
    shown = re.findall(r"!\[[^\]]+\]\(figures/([\w.-]+\.png)\)", text)
    on_disk = sorted(p.name for p in (DOCS / "figures").glob("*.png"))
    assert sorted(shown) == on_disk, "docs/gallery.md and docs/figures/ disagree"
    sections = re.split(r"^### ", text, flags=re.M)[1:]
    for name in shown:
        (section,) = [s for s in sections if s.startswith(f"`{name}`")]
        assert "Made by `granphon " in " ".join(section.split()), f"{name}: no command"
        assert "![" in section and len(section.split("\n\n")) >= 3, f"{name}: no caption"


def _numbering():
    spec = importlib.util.spec_from_file_location(
        "equation_numbers", DOCS / "scripts" / "equation_numbers.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_equation_numbering_follows_latex_rules():
    tex = r"""
    \begin{equation} a \label{one} \end{equation}
    \begin{equation*} b \end{equation*}
    \begin{eqnarray} c & = & d \nonumber \\ & = & e \label{two} \\ f & = & g \end{eqnarray}
    % \begin{equation} commented out \end{equation}
    \begin{eqnarray} C = \left[\begin{array}{cc} 1 & 2 \\ 3 & 4 \end{array}\right] \end{eqnarray}
    \begin{eqnarray} h & = & i \nonumber \\ \end{eqnarray}
    \begin{align} j &= k \\ \end{align}
    """
    rows = _numbering().numbered_rows(tex)
    assert [(n, label) for n, _, label, _ in rows] == [
        (1, "one"),
        (2, "two"),
        (3, ""),  # f = g: every eqnarray row is numbered
        (4, ""),  # the array's rows are one equation
        (5, ""),  # an empty last eqnarray row is numbered, as LaTeX does
        (6, ""),  # align drops an empty last row
    ]


def test_equation_number_table_is_consecutive_and_holds_every_cited_label():
    text = (DOCS / "equation-numbers.md").read_text()
    rows = re.findall(r"^\| \((\d+)\) \| (`\w+`|\(unlabelled\)) \|", text, re.M)
    assert [int(n) for n, _ in rows] == list(range(1, len(rows) + 1))
    labels = [label.strip("`") for _, label in rows if label.startswith("`")]
    assert len(labels) == len(set(labels))
    assert {"eqforce": 6, "eqdispdiscRT": 19, "eqC": 49, "eqLWenhRTCOH": 129}.items() <= {
        label.strip("`"): int(n) for n, label in rows
    }.items()
    sources = list((DOCS.parent / "granphon").rglob("*.py")) + list(DOCS.glob("*.md"))
    words = {"equation", "equations", "eqnarray"}
    unknown = {
        (label, path.name)
        for path in sources
        for label in re.findall(r"`(eq[A-Za-z0-9]+)(?![*\w])", path.read_text())
        if label not in words and label not in labels
    }
    assert not unknown, f"labels cited but not in docs/equation-numbers.md: {sorted(unknown)}"
