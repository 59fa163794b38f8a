"""The package's import graph: arrows one way.

Every ``import`` and ``from ... import`` of every module of ``sass_bt`` counts, including
imports inside functions and under ``TYPE_CHECKING``: a cycle that only type checkers see
is still a knot a reader has to untie.
"""

from __future__ import annotations

import ast
from pathlib import Path

import sass_bt

PACKAGE = Path(sass_bt.__file__).resolve().parent


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _resolve(target: str, known: dict[str, Path]) -> str | None:
    """The module of ``sass_bt`` that ``target`` names (a module, or a name in one)."""
    while target and target not in known:
        target = target.rpartition(".")[0]
    return target or None


def import_graph() -> dict[str, set[str]]:
    """``module -> modules of sass_bt it imports`` (package ``__init__`` imports counted)."""
    known = _modules()
    graph: dict[str, set[str]] = {name: set() for name in known}
    for name, path in known.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = package.split(".")
                    anchor = anchor[: len(anchor) - node.level + 1]
                    base = ".".join([*anchor, base] if base else anchor)
                # ``from pkg import mod`` imports the module ``pkg.mod``; ``from pkg import
                # name`` the package ``pkg`` (resolved by walking up the dotted name)
                targets = [f"{base}.{a.name}" for a in node.names]
            for target in targets:
                if not target.startswith("sass_bt"):
                    continue
                found = _resolve(target, known)
                if found and found != name:
                    graph[name].add(found)
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle per strongly connected component with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _is_package_of(package: str, module: str) -> bool:
    return module == package or module.startswith(package + ".")


def test_the_import_graph_sees_known_edges() -> None:
    graph = import_graph()
    assert "sass_bt.behaviours.protocol" in graph["sass_bt.behaviours.base"]
    assert "sass_bt.planning.api" in graph["sass_bt.negotiation"]


def test_no_import_cycle_inside_the_package() -> None:
    cycles = _cycles(import_graph())
    assert cycles == [], "import cycles: " + "; ".join(" <-> ".join(c) for c in cycles)


def test_behaviours_import_nothing_of_the_simulator_or_the_radio() -> None:
    graph = import_graph()
    bad = {
        (module, target)
        for module, targets in graph.items()
        if _is_package_of("sass_bt.behaviours", module)
        for target in targets
        if _is_package_of("sass_bt.sim", target)
        or _is_package_of("sass_bt.comm", target)
        or _is_package_of("sass_bt.experiments", target)
        or _is_package_of("sass_bt.cli", target)
    }
    assert bad == set()


def test_a_cycle_is_found_when_there_is_one() -> None:
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
