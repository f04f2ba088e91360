"""The layout rules of granphon (issue 8), checked on the source tree itself.

* no import cycle among granphon's modules, counting imports inside functions, apart
  from the one-line conveniences on :class:`~granphon.GranularCrystal`;
* no module over 450 lines, no function over 100 lines;
* no package ``__init__.py`` with logic (docstring, imports, ``__all__`` only);
* ``py.typed`` ships, and every public function has type hints on its arguments.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "granphon"
MAX_MODULE_LINES = 450
MAX_FUNCTION_LINES = 100


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(ROOT.rglob("*.py")):
        parts = path.relative_to(ROOT.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


MODULES = _modules()


def _resolve(module: str, path: Path, node: ast.ImportFrom) -> list[str]:
    if node.level:
        package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
        base = package.split(".")[: len(package.split(".")) - node.level + 1]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    found = []
    for alias in node.names:
        full = f"{target}.{alias.name}"
        found.append(full if full in MODULES else target)
    return found


def _allowed(module: str, stack: list[ast.AST]) -> bool:
    """Imports inside methods of GranularCrystal: the conveniences STYLE.md allows."""
    return module == "granphon.crystal" and any(
        isinstance(n, ast.ClassDef) and n.name == "GranularCrystal" for n in stack
    )


def _imports(module: str, path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    deps: set[str] = set()

    def visit(node: ast.AST, stack: list[ast.AST]) -> None:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            return  # annotations only: never imported at run time
        if isinstance(node, ast.ImportFrom) and not _allowed(module, stack):
            deps.update(_resolve(module, path, node))
        elif isinstance(node, ast.Import) and not _allowed(module, stack):
            deps.update(a.name for a in node.names)
        for child in ast.iter_child_nodes(node):
            visit(child, [*stack, node])

    visit(tree, [])
    # importing a submodule also runs its packages' __init__: count those edges too
    closed = set()
    for d in deps:
        while d.startswith("granphon"):
            if d in MODULES:
                closed.add(d)
            d = d.rsplit(".", 1)[0] if "." in d else ""
    closed.discard(module)
    # a package's own submodules are not a cycle with the package (it re-exports them)
    return {d for d in closed if not module.startswith(d + ".") and d != "granphon"}


def _graph() -> dict[str, set[str]]:
    return {m: _imports(m, p) for m, p in MODULES.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    cycles, state = [], {}

    def dfs(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                cycles.append([*trail[trail.index(nxt) :], nxt])
            elif nxt not in state:
                dfs(nxt, [*trail, nxt])
        state[node] = 2

    for m in sorted(graph):
        if m not in state:
            dfs(m, [m])
    return cycles


def test_no_import_cycle_among_modules():
    assert _cycles(_graph()) == []


def test_cycle_finder_finds_a_cycle():
    """The finder is not vacuous: fake edges crystal -> bands -> crystal are reported."""
    graph = _graph()
    graph["granphon.bands"] = graph["granphon.bands"] | {"granphon.crystal"}
    graph["granphon.crystal"] = graph["granphon.crystal"] | {"granphon.bands"}
    assert any({"granphon.bands", "granphon.crystal"} <= set(c) for c in _cycles(graph))


def test_function_imports_count():
    """An import inside a function body is an edge (dos imports spglib-side code lazily)."""
    edges = _imports("granphon.crystal", MODULES["granphon.crystal"])
    assert "granphon.build" in edges or "granphon.contacts" in edges


@pytest.mark.parametrize("module", sorted(MODULES))
def test_module_and_functions_are_short(module):
    path = MODULES[module]
    lines = path.read_text().splitlines()
    assert len(lines) <= MAX_MODULE_LINES, f"{path} has {len(lines)} lines"
    long = [
        f"{node.name} ({node.end_lineno - node.lineno + 1} lines)"
        for node in ast.walk(ast.parse("\n".join(lines)))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
        and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES
    ]
    assert long == [], f"{path}: functions over {MAX_FUNCTION_LINES} lines: {long}"


@pytest.mark.parametrize("module", sorted(m for m, p in MODULES.items() if p.name == "__init__.py"))
def test_package_init_holds_no_logic(module):
    tree = ast.parse(MODULES[module].read_text())
    logic = []
    for i, node in enumerate(tree.body):
        if i == 0 and isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
            continue  # docstring
        if isinstance(node, ast.Import | ast.ImportFrom):
            continue
        if isinstance(node, ast.Assign | ast.AnnAssign) and all(
            isinstance(t, ast.Name) and t.id.startswith("__") for t in getattr(node, "targets", [])
        ):
            continue  # __all__, __version__
        logic.append(f"line {node.lineno}: {type(node).__name__}")
    assert logic == [], f"{MODULES[module]} holds logic: {logic}"


def test_py_typed_ships():
    assert (ROOT / "py.typed").exists()


def _public_functions():
    for module, path in sorted(MODULES.items()):
        if ".cli" in module:
            continue  # argparse plumbing: args is always an argparse.Namespace
        tree = ast.parse(path.read_text())
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
                yield module, node
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                for sub in node.body:
                    if isinstance(sub, ast.FunctionDef) and not sub.name.startswith("_"):
                        yield f"{module}.{node.name}", sub


def test_public_functions_have_type_hints():
    missing = []
    for where, fn in _public_functions():
        args = fn.args.posonlyargs + fn.args.args + fn.args.kwonlyargs
        unhinted = [a.arg for a in args if a.annotation is None and a.arg not in ("self", "cls")]
        if unhinted:
            missing.append(f"{where}.{fn.name}({', '.join(unhinted)})")
    assert missing == [], "public functions without type hints:\n" + "\n".join(missing)


def test_api_reference_covers_every_module():
    """Sphinx's API pages name every module of granphon (``__main__`` aside)."""
    api = Path(__file__).resolve().parents[1] / "docs" / "api"
    text = "\n".join(p.read_text() for p in api.glob("*.rst"))
    documented = set(re.findall(r"^\.\. automodule:: (\S+)", text, re.M))
    missing = sorted(m for m in MODULES if m not in documented and not m.endswith("__main__"))
    assert missing == []
