"""The layered house: physics never imports presentation, and no package imports itself back.

The import graph is read from the source (every ``import`` statement, also those inside
functions), so it sees what runs lazily as well as what runs at import.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "singletrack"
PRESENTATION = {"cli", "report", "explore"}
PRESENTATION_LIBRARIES = {"typer", "rich", "matplotlib", "jinja2", "bokeh", "click"}


def _module_name(path: Path) -> str:
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = _module_name(path) if path.name == "__init__.py" else _module_name(path).rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                found.add(".".join([*base, node.module] if node.module else base))
            elif node.module:
                found.add(node.module)
    return found


def _graph() -> dict[str, set[str]]:
    return {_module_name(p): _imports(p) for p in SRC.rglob("*.py")}


def _package(module: str) -> str | None:
    """The capability package of a singletrack module (``singletrack.linear.eigen`` -> linear)."""
    parts = module.split(".")
    if parts[0] != "singletrack" or len(parts) < 2:
        return None
    return parts[1]


GRAPH = _graph()


def test_the_graph_is_read() -> None:
    # an independent sanity check of the walker: a module known to import another
    assert "singletrack.linear.matrices" in GRAPH["singletrack.linear.eigen"]
    assert len(GRAPH) > 40


@pytest.mark.parametrize("module", sorted(m for m in GRAPH if _package(m) not in PRESENTATION))
def test_physics_imports_no_presentation(module: str) -> None:
    bad = sorted(
        imp
        for imp in GRAPH[module]
        if _package(imp) in PRESENTATION or imp.split(".")[0] in PRESENTATION_LIBRARIES
    )
    assert not bad, f"{module} (physics) imports presentation: {bad}"


def test_no_package_cycles() -> None:
    """Between capability packages the imports form a DAG (modules inside one package may
    refer to each other; the top-level ``singletrack`` facade is excluded)."""
    edges: dict[str, set[str]] = {}
    for module, imports in GRAPH.items():
        src = _package(module)
        if src is None:
            continue
        for imp in imports:
            dst = _package(imp)
            if dst is not None and dst != src:
                edges.setdefault(src, set()).add(dst)
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                cycle = [*path[path.index(nxt):], nxt]
                raise AssertionError("import cycle between packages: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt)
        path.pop()
        state[node] = 2

    for node in sorted(edges):
        if node not in state:
            visit(node)
