"""``py_trees.display`` draws our trees as py_trees users expect: NeedsPriority is a composite.

py_trees' renderers pick a node's symbol and shape from its class (Sequence, Selector,
Parallel, Decorator, else a leaf), so these tests draw built trees with py_trees' own
functions and read what they drew.
"""

from __future__ import annotations

from pathlib import Path

import py_trees
import pydot
import pytest

from sass_bt.behaviours import needs
from sass_bt.trees import build, loader

ROOT = Path(__file__).resolve().parents[1]
LEVELS = ["safety", "basic", "capability", "teaming", "upgrade"]


def _tree() -> py_trees.behaviour.Behaviour:
    return build.build_tree(loader.load_tree_file(ROOT / "trees" / "sass.yaml"), namespace="/d")


def _plain() -> py_trees.behaviour.Behaviour:
    """The stock class (not the builder's lean twin), children of each kind."""
    kids = [
        py_trees.behaviours.Success(name="safety"),
        py_trees.composites.Sequence(
            name="basic", memory=True, children=[py_trees.behaviours.Running(name="charge")]
        ),
    ]
    return needs.NeedsPriority(name="needs", children=kids)


def _line(text: str, name: str) -> tuple[int, str]:
    for i, line in enumerate(text.splitlines()):
        if line.strip().endswith(f" {name}"):
            return i, line
    raise AssertionError(f"{name} not drawn:\n{text}")


@pytest.mark.parametrize(
    ("draw", "symbols"),
    [
        (py_trees.display.ascii_tree, py_trees.display.ascii_symbols),
        (py_trees.display.unicode_tree, py_trees.display.unicode_symbols),
    ],
    ids=["ascii", "unicode"],
)
def test_text_trees_draw_needs_priority_as_a_composite(draw, symbols) -> None:  # type: ignore[no-untyped-def]
    text = draw(_tree())
    i, line = _line(text, "needs")
    leaf = symbols["behaviour"]
    assert not line.strip().startswith(leaf), line
    assert line.strip().startswith(symbols["selector_without_memory"]), line
    indent = len(line) - len(line.lstrip())
    under = []
    for ln in text.splitlines()[i + 1 :]:
        depth = len(ln) - len(ln.lstrip())
        if depth <= indent:
            break
        if depth == indent + 4:
            under.append(ln.strip().split(" ", 1)[1])
    assert under == LEVELS  # its five children, one level deeper
    text = draw(_plain())
    assert text.splitlines()[0].startswith(symbols["selector_without_memory"])
    assert text.splitlines()[2].strip() == f"{symbols['sequence_with_memory']} basic"


def test_dot_tree_draws_needs_priority_as_a_composite_with_its_children() -> None:
    graph = py_trees.display.dot_tree(_tree())
    node = graph.get_node('"needs"') or graph.get_node("needs")
    assert node, "needs not drawn"
    leaf = graph.get_node("perceive")[0]
    assert node[0].get("shape") == "octagon" != leaf.get("shape")
    assert node[0].get("fillcolor") == "cyan"
    edges = {(e.get_source(), e.get_destination()) for e in graph.get_edges()}
    targets = [d.strip('"') for s, d in edges if s.strip('"') == "needs"]
    assert sorted(targets) == sorted(LEVELS)


def test_render_dot_tree_writes_needs_priority_as_a_composite(tmp_path: Path) -> None:
    files = py_trees.display.render_dot_tree(_plain(), target_directory=str(tmp_path))
    (graph,) = pydot.graph_from_dot_file(files["dot"])
    root = graph.get_node("needs")[0]
    assert root.get("shape") == "octagon"
    edges = {(e.get_source().strip('"'), e.get_destination().strip('"')) for e in graph.get_edges()}
    assert edges == {("needs", "safety"), ("needs", "basic"), ("basic", "charge")}
