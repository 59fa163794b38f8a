"""Our XML checked by BehaviorTree.CPP itself (4.8, through the ``behaviortreepy`` bindings).

What the bindings let us check: BT.CPP's XML parser reads every file (tags, subtrees,
remaps, ``_autoremap``, scripts, pre/post conditions, ``_description``, the
TreeNodesModel's subtree models), and ticking decides the order in which leaves run, so the
same tree with stand-in leaves visits the same leaves in the same order, with the same
result, in BT.CPP and in py_trees.

What they cannot check: the bindings register simple actions, conditions and decorators
without declared ports, and no custom control nodes. So the test-only copy drops our
leaves' port attributes (BT.CPP would refuse ports its stand-in does not declare: port
names, types and remaps of our own nodes are not checked by BT.CPP), and maps our one
custom control, ``NeedsPriority``, to ``ReactiveFallback`` on both sides. py_trees'
``Retry`` ticks its child again at the next tick, BT.CPP's ``RetryUntilSuccessful`` in the
same tick, so the stand-ins never fail inside a Retry.
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import Any

import py_trees
import pytest

from sass_bt.trees import build, catalogue, loader, model, xml
from sass_bt.trees.model import NodeSpec, TreeDocument

bt = pytest.importorskip("behaviortreepy")

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "trees").glob("*.yaml"))
BTCPP_STYLE = sorted((ROOT / "tests" / "bt_cpp").glob("*.xml"))
S = py_trees.common.Status
FAILING = {"safety", "basic", "capability"}
"""Stand-ins of these names fail, so ticking goes past the lower needs into the mission."""


# ----------------------------------------------------------------------- the test copy


def _map_custom_controls(spec: NodeSpec) -> NodeSpec:
    children = tuple(_map_custom_controls(c) for c in spec.children)
    if spec.type == "NeedsPriority":
        return dataclasses.replace(
            spec, type="Selector", ports={}, params={"memory": False}, children=children
        )
    return dataclasses.replace(spec, children=children)


def cpp_copy(doc: TreeDocument) -> TreeDocument:
    """The document with our custom controls as BT.CPP built-ins (for the bindings)."""
    trees = {name: _map_custom_controls(root) for name, root in doc.trees.items()}
    return dataclasses.replace(doc, trees=trees)


def _ours(types: dict[str, type]) -> set[str]:
    return {name for name, cls in types.items() if model.is_ports_class(cls)}


def strip_ports(text: str) -> str:
    """Drop the port attributes of our own node types (the stand-ins declare none), and map
    ``NeedsPriority`` to ``ReactiveFallback``."""
    ours = _ours(model.node_types())
    root = ET.fromstring(text)
    for elem in root.iter():
        if elem.tag == "NeedsPriority":  # no custom controls in the bindings
            elem.tag = "ReactiveFallback"
            elem.attrib = {k: v for k, v in elem.attrib.items() if k == "name"}
        if elem.tag in ours:
            for key in list(elem.attrib):
                if key != "name" and not key.startswith("_"):
                    del elem.attrib[key]
    return ET.tostring(root, encoding="unicode")


# ----------------------------------------------------------------------- both sides


@dataclasses.dataclass
class Run:
    visited: list[str]
    status: str


def _stand_in_status(name: str, kind: str, *, conditions_fail: bool) -> str:
    if name in FAILING or (conditions_fail and kind == "condition"):
        return "FAILURE"
    return "SUCCESS"


def run_cpp(
    text: str, *, conditions_fail: bool, ticks: int = 1, seed: dict[str, int] | None = None
) -> Run:
    factory = bt.BehaviorTreeFactory()
    cat = catalogue.catalogue()
    visited: list[str] = []
    for name in _ours(model.node_types()):
        kind = cat[name].kind

        def leaf(node: Any, kind: str = kind) -> Any:
            visited.append(node.name())
            status = _stand_in_status(node.name(), kind, conditions_fail=conditions_fail)
            return getattr(bt.NodeStatus, status)

        if kind == "condition":
            factory.register_simple_condition(name, leaf)
        elif kind == "action":
            factory.register_simple_action(name, leaf)
        elif kind == "decorator":
            factory.register_simple_decorator(name, lambda status, node: status)
    blackboard = bt.Blackboard.create()
    for key, value in (seed or {}).items():
        blackboard.set_int(key, value)
    tree = factory.create_tree_from_text(text, blackboard)
    status = "IDLE"
    for _ in range(ticks):
        status = str(tree.tick_once()).rsplit(".", 1)[-1]
    return Run(visited, status)


def run_py(
    doc: TreeDocument, *, conditions_fail: bool, ticks: int = 1, seed: dict[str, int] | None = None
) -> Run:
    visited: list[str] = []
    cat = catalogue.catalogue()

    def stand_in(kind: str) -> type:
        class Leaf(py_trees.behaviour.Behaviour):
            def update(self) -> S:
                visited.append(self.name)
                status = _stand_in_status(self.name, kind, conditions_fail=conditions_fail)
                return S.SUCCESS if status == "SUCCESS" else S.FAILURE

        return Leaf

    types = dict(model.node_types())
    for name in _ours(types):
        kind = cat[name].kind
        types[name] = py_trees.decorators.PassThrough if kind == "decorator" else stand_in(kind)
    py_trees.blackboard.Blackboard.storage.clear()
    for key, value in (seed or {}).items():
        py_trees.blackboard.Blackboard.storage[f"/{key}"] = value
    root = build._build(build.expand(doc), types, "/")
    for _ in range(ticks):
        root.tick_once()
    return Run(visited, root.status.name)


# ----------------------------------------------------------------------- shipped trees


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
@pytest.mark.parametrize(
    "conditions_fail", [False, True], ids=["conditions-succeed", "conditions-fail"]
)
def test_shipped_tree_parses_and_ticks_alike_in_btcpp(path: Path, conditions_fail: bool) -> None:
    doc = cpp_copy(loader.load_tree_file(path))
    text = strip_ports(xml.export_xml(doc))
    cpp = run_cpp(text, conditions_fail=conditions_fail, ticks=2)
    ours = run_py(doc, conditions_fail=conditions_fail, ticks=2)
    assert cpp.visited == ours.visited
    assert cpp.status == ours.status
    assert len(ours.visited) > 10  # got past the needs into the mission's subtrees


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_tree_round_trips_through_btcpp_xml(path: Path, tmp_path: Path) -> None:
    doc = loader.load_tree_file(path)
    out = tmp_path / "tree.xml"
    out.write_text(xml.export_xml(doc), encoding="utf-8")
    back = loader.import_xml(out)
    assert xml.export_xml(back) == xml.export_xml(doc)
    # and BT.CPP reads what we wrote (ports stripped: see the module docstring)
    run_cpp(strip_ports(xml.export_xml(cpp_copy(back))), conditions_fail=False)


# ----------------------------------------------------------------------- BT.CPP's dialect


@pytest.mark.parametrize("path", BTCPP_STYLE, ids=lambda p: p.name)
def test_btcpp_style_tree_parses_in_btcpp_and_here(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    cpp = run_cpp(strip_ports(text), conditions_fail=False, ticks=2)
    doc = loader.import_xml(path)  # validated like YAML
    assert doc.main
    ours = run_py(cpp_copy(doc), conditions_fail=False, ticks=2)
    assert cpp.visited == ours.visited
    assert cpp.status == ours.status


@pytest.mark.parametrize("path", BTCPP_STYLE, ids=lambda p: p.name)
def test_btcpp_style_tree_round_trips_back_into_btcpp(path: Path, tmp_path: Path) -> None:
    """BT.CPP's file, imported here and exported again, is the same tree to BT.CPP."""
    original = run_cpp(
        strip_ports(path.read_text(encoding="utf-8")), conditions_fail=False, ticks=2
    )
    doc = loader.import_xml(path)
    again = tmp_path / "again.xml"
    again.write_text(xml.export_xml(doc), encoding="utf-8")
    back = run_cpp(strip_ports(again.read_text(encoding="utf-8")), conditions_fail=False, ticks=2)
    assert back == original
    assert xml.export_xml(loader.import_xml(again)) == xml.export_xml(doc)


def test_btcpp_style_trees_exist() -> None:
    assert len(BTCPP_STYLE) >= 2


_: Callable[..., Any] = run_cpp


def test_btcpp_style_sass_tree_runs_the_mission_as_the_default_tree() -> None:
    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    scenario = load_scenario(ROOT / "scenarios" / "r5-t1.yaml")
    sim = Simulation(scenario, tree=ROOT / "tests" / "bt_cpp" / "sass-btcpp.xml")
    storage = py_trees.blackboard.Blackboard.storage
    while not sim.world.mission_done() and sim.world.tick < scenario.tick_limit:
        sim.step()
    counters = [
        (
            storage[f"{sim.namespace}/robot_{k}/ticks"],
            storage[f"{sim.namespace}/robot_{k}/arrivals"],
        )
        for k in range(1, len(sim.trees) + 1)
    ]
    sim.close()
    assert sim.world.mission_done()
    # the scripts ran: _post counted every perception, _onSuccess every arrival
    assert all(ticks >= 1 and arrivals >= 1 for ticks, arrivals in counters), counters
    default = Simulation(load_scenario(ROOT / "scenarios" / "r5-t1.yaml")).run()
    again = Simulation(scenario, tree=ROOT / "tests" / "bt_cpp" / "sass-btcpp.xml").run()
    assert again.summary == default.summary
