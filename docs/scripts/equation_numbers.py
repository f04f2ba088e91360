"""Number the seed paper's displayed equations as LaTeX does, and print the label table.

Usage: ``python docs/scripts/equation_numbers.py PAPER.tex > table.md``

The rules are LaTeX's (the paper is revtex4-1 with amsmath, no appendix, no
``subequations``): ``equation`` is one number unless it holds ``\\nonumber``;
``eqnarray`` and ``align`` number every row (rows split at ``\\\\`` outside nested
environments such as ``array``) unless the row holds ``\\nonumber`` or ``\\notag``.
An ``eqnarray`` whose last row is empty (a trailing ``\\\\`` before ``\\end``) still
numbers that empty row, as LaTeX does; ``align`` drops it.  Starred environments are
not numbered.
"""

import re
import sys

ENV = re.compile(r"\\begin\{(equation|eqnarray|align)(\*?)\}(.*?)\\end\{\1\2\}", re.S)
NESTED = re.compile(r"\\begin\{(array|matrix|pmatrix|bmatrix|cases)\}.*?\\end\{\1\}", re.S)
LABEL = re.compile(r"\\label\{([^}]*)\}")


def numbered_rows(tex: str) -> list[tuple[int, int, str, str]]:
    """``(number, line, label, row)`` for every numbered row of ``tex``, in order."""
    tex = "\n".join(re.sub(r"(?<!\\)%.*", "", line) for line in tex.split("\n"))
    rows_out = []
    number = 0
    for match in ENV.finditer(tex):
        name, star, body = match.groups()
        if star:
            continue
        line = tex[: match.start()].count("\n") + 1
        flat = NESTED.sub(lambda m: m.group(0).replace("\\\\", " "), body)
        rows = [flat] if name == "equation" else flat.split("\\\\")
        if name == "align" and not rows[-1].strip():
            rows = rows[:-1]
        for row in rows:
            if re.search(r"\\nonumber|\\notag", row):
                continue
            number += 1
            labels = LABEL.findall(row)
            text = " ".join(LABEL.sub("", row).split())
            rows_out.append((number, line, labels[0] if labels else "", text))
    return rows_out


def table(tex: str) -> str:
    """The Markdown table: eq. no., label, line of the ``\\begin``, start of the row."""
    lines = ["| eq. no. | label | line in .tex | row starts with |", "|---|---|---|---|"]
    for number, line, label, text in numbered_rows(tex):
        start = text[:48].replace("|", "\\|") + ("..." if len(text) > 48 else "")
        shown = f"`{label}`" if label else "(unlabelled)"
        lines.append(f"| ({number}) | {shown} | {line} | `{start or '(empty row)'}` |")
    return "\n".join(lines)


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        print(table(f.read()))
