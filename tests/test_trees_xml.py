"""BehaviorTree.CPP XML: export, import, round trip, py_trees' own parser, TreeNodesModel."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import py_trees
import pytest
from py_trees.parsers.behaviour_tree_xml import parse_behaviour_tree_xml
from py_trees.ports import PortsMixin

from sass_bt.behaviours.ports import ROBOT_PORTS
from sass_bt.cli.app import main
from sass_bt.trees import build_tree, catalogue, load_tree_file, loader, xml
from sass_bt.trees.model import NodeSpec, TreeDocument

ROOT = Path(__file__).resolve().parent.parent
TREES = sorted((ROOT / "trees").glob("*.yaml"))
IDS = [p.name for p in TREES]


def canonical(root: py_trees.behaviour.Behaviour, *, last_name: bool = False) -> list[Any]:
    """Structure, node types, names, parameters and resolved blackboard keys, pre-order.

    A port bound to a literal shows its value; one left unbound shows as ``<unbound>``
    (py_trees gives it a key with the node's uuid; our builder binds an unbound robot port,
    ``ROBOT_PORTS``, to the robot's own key).
    """
    storage = py_trees.blackboard.Blackboard.storage
    rows: list[Any] = []

    def walk(node: py_trees.behaviour.Behaviour, depth: int) -> None:
        name = node.name.rsplit(".", 1)[-1] if last_name else node.name
        params: dict[str, Any] = {}
        if isinstance(node, (py_trees.composites.Sequence, py_trees.composites.Selector)):
            params["memory"] = node.memory
        if isinstance(node, py_trees.decorators.Retry):
            params["num_failures"] = node.num_failures
        if isinstance(node, py_trees.decorators.Repeat):
            params["num_success"] = node.num_success
        ports: dict[str, Any] = {}
        if isinstance(node, PortsMixin):
            for port in (*node.input_ports(), *node.output_ports()):
                key = node._get_blackboard_key(port)
                if key.endswith("__const"):
                    ports[port] = ("literal", storage[key])
                elif str(node.id) in key or (port in ROBOT_PORTS and key.endswith(f"/{port}")):
                    ports[port] = "<unbound>"
                else:
                    ports[port] = key
        rows.append((depth, type(node).__name__, name, params, ports))
        for child in node.children:
            walk(child, depth + 1)

    walk(root, 0)
    return rows


def strip(spec: NodeSpec) -> tuple[Any, ...]:
    return (
        spec.type,
        spec.name,
        spec.path,
        spec.ports,
        spec.params,
        spec.tree,
        spec.remap,
        spec.description,
        tuple(strip(c) for c in spec.children),
    )


def same_document(a: TreeDocument, b: TreeDocument) -> None:
    assert a.main == b.main
    assert list(a.trees) == list(b.trees)
    for name in a.trees:
        assert strip(a.trees[name]) == strip(b.trees[name]), name
    assert a.ports == b.ports
    assert a.description == b.description
    assert a.tree_descriptions == b.tree_descriptions


# ------------------------------------------------------------------------ round trip


@pytest.mark.parametrize("dialect", xml.DIALECTS)
@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_round_trip_builds_the_same_tree(path: Path, dialect: str, tmp_path: Path) -> None:
    doc = load_tree_file(path)
    out = tmp_path / "tree.xml"
    out.write_text(xml.export_xml(doc, dialect=dialect), encoding="utf-8")
    back = loader.import_xml(out)
    same_document(doc, back)
    assert canonical(build_tree(back)) == canonical(build_tree(doc))


@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_round_trip_through_the_command_line(path: Path, tmp_path: Path) -> None:
    xml_file, yaml_file = tmp_path / "tree.xml", tmp_path / "tree.yaml"
    assert main(["tree", "export", str(path), "--xml", "-o", str(xml_file)]) == 0
    assert main(["tree", "import", str(xml_file), "-o", str(yaml_file)]) == 0
    assert main(["tree", "validate", str(yaml_file)]) == 0
    same_document(load_tree_file(path), load_tree_file(yaml_file))
    assert canonical(build_tree(load_tree_file(yaml_file), namespace="/a")) == canonical(
        build_tree(load_tree_file(path), namespace="/a")
    )


@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_py_trees_parser_builds_the_py_trees_dialect(path: Path, tmp_path: Path) -> None:
    """py_trees.parsers.behaviour_tree_xml builds our export as it is; only its node names
    differ (it prefixes each with its parents': ``tick.needs.safety``)."""
    doc = load_tree_file(path)
    out = tmp_path / "tree.xml"
    out.write_text(xml.export_xml(doc, dialect="py_trees"), encoding="utf-8")
    parsed = parse_behaviour_tree_xml(str(out))
    assert canonical(parsed, last_name=True) == canonical(build_tree(doc, namespace="/"))


def test_py_trees_parser_rejects_the_btcpp_dialect(tmp_path: Path) -> None:
    """Why there are two dialects: py_trees does not know BT.CPP's control nodes."""
    out = tmp_path / "tree.xml"
    out.write_text(xml.export_xml(load_tree_file(TREES[0])), encoding="utf-8")
    with pytest.raises(ValueError, match="Unsupported tag"):
        parse_behaviour_tree_xml(str(out))


# ------------------------------------------------------------------------ the XML itself


def test_btcpp_export_speaks_btcpp() -> None:
    doc = load_tree_file(ROOT / "trees" / "sass.yaml")
    root = ET.fromstring(xml.export_xml(doc))
    assert root.tag == "root"
    assert root.attrib == {"BTCPP_format": "4", "main_tree_to_execute": "Robot"}
    trees = root.findall("BehaviorTree")
    assert [t.attrib for t in trees] == [{"ID": t} for t in doc.trees]
    assert all(len(t) == 1 for t in trees)
    tags = {e.tag for t in trees for e in t.iter()}
    assert {"ReactiveSequence", "Sequence", "Fallback", "ReactiveFallback"} <= tags
    assert {"RetryUntilSuccessful", "KeepRunningUntilFailure", "SubTree"} <= tags
    assert not tags & {"Selector", "Retry", "SuccessIsRunning"}
    assert not [e for t in trees for e in t.iter() if "memory" in e.attrib]
    sub = root.find(".//SubTree[@ID='Formation']")
    assert sub is not None
    assert sub.attrib == {
        "ID": "Formation",
        "name": "formation",
        "self": "{self}",
        "tasks": "{tasks}",
        "epoch": "{epoch}",
        "task": "{task}",
        "goal": "{goal}",
    }
    leaf = root.find(".//AssessNeeds")
    literal = doc.trees["Robot"].children[1].ports["critical_battery"]
    assert leaf is not None and leaf.attrib["critical_battery"] == repr(float(literal))


def test_tree_nodes_model_declares_every_node_type_used() -> None:
    doc = load_tree_file(ROOT / "trees" / "sass.yaml")
    root = ET.fromstring(xml.export_xml(doc))
    (model,) = root.findall("TreeNodesModel")
    declared = {e.attrib["ID"]: e for e in model if e.tag != "SubTree"}
    used = {
        s.type
        for t in doc.trees.values()
        for s in _walk(t)
        if s.type not in ("SubTree", "Sequence", "Selector", "Retry", "SuccessIsRunning")
    }
    assert set(declared) == used
    cat = catalogue.catalogue()
    for name, elem in declared.items():
        entry = cat[name]
        assert elem.tag == {"action": "Action", "condition": "Condition"}.get(
            entry.kind, entry.kind.capitalize()
        )
        ports = [e for e in elem if e.tag.endswith("_port")]
        assert [(e.tag, e.attrib["name"], e.attrib["type"]) for e in ports] == [
            (
                "input_port" if p.direction == "input" else "output_port",
                p.name,
                xml.cpp_type(p.type),
            )
            for p in entry.ports
        ]
        for e, p in zip(ports, entry.ports, strict=True):
            assert (e.text or "") == p.description
            if p.default not in (None, "") and p.direction == "input":
                assert e.attrib["default"] == catalogue.format_literal(p.default)
            elif p.direction == "output":  # BT.CPP: an output port's default is a {key}
                assert "default" not in e.attrib or e.attrib["default"].startswith("{")
    assert declared["IsAtGoal"].tag == "Condition"
    assert declared["NeedsPriority"].tag == "Control"
    assert declared["RestartOnChange"].tag == "Decorator"
    subtrees = {e.attrib["ID"]: e for e in model if e.tag == "SubTree"}
    assert set(subtrees) == {"Selection", "Formation", "Routing"}
    goal = subtrees["Formation"].find("output_port[@name='goal']")
    assert goal is not None and goal.attrib["description"] == "formation vertex"


def _walk(spec: NodeSpec) -> list[NodeSpec]:
    out = [spec]
    for c in spec.children:
        out += _walk(c)
    return out


GROOT = """<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveFallback name="root">
      <Condition ID="IsAtGoal" name="there" goal="{goal}" tolerance="0.5" _uid="3"/>
      <KeepRunningUntilFailure>
        <SubTree ID="Go" name="go" _autoremap="true"/>
      </KeepRunningUntilFailure>
    </ReactiveFallback>
  </BehaviorTree>
  <!-- Walk there. -->
  <BehaviorTree ID="Go">
    <Sequence name="go">
      <Action ID="ExecuteRouteLocally" name="step" goal="{goal}" planner="priority-stop-go"/>
      <ForceSuccess name="anyway"><Idle name="rest"/></ForceSuccess>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="Go"><input_port name="goal">where to go</input_port></SubTree>
    <SubTree ID="Main"><input_port name="goal">set by the caller</input_port></SubTree>
  </TreeNodesModel>
</root>
"""


def test_import_reads_groot_style_xml(tmp_path: Path) -> None:
    path = tmp_path / "groot.xml"
    path.write_text(GROOT, encoding="utf-8")
    doc = loader.import_xml(path)
    main_root = doc.trees["Main"]
    assert (main_root.type, main_root.params) == ("Selector", {"memory": False})
    there, keep = main_root.children
    assert (there.type, there.name, there.ports) == (
        "IsAtGoal",
        "there",
        {"goal": "{goal}", "tolerance": 0.5},
    )
    assert (keep.type, keep.name) == ("SuccessIsRunning", "SuccessIsRunning")
    go = keep.children[0]
    assert (go.type, go.tree, go.remap) == ("SubTree", "Go", {"goal": "{goal}"})
    step, anyway = doc.trees["Go"].children
    assert step.ports == {"goal": "{goal}", "planner": "priority-stop-go"}
    assert (anyway.type, anyway.children[0].type) == ("FailureIsSuccess", "Idle")
    assert doc.tree_ports("Go")["goal"].direction == "in"
    assert doc.tree_descriptions == {"Go": "Walk there."}
    build_tree(doc)


def test_import_errors_name_the_xml_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.xml"
    path.write_text(
        GROOT.replace('tolerance="0.5"', 'tolerance="close"').replace("<Idle ", "<SetBlackboard "),
        encoding="utf-8",
    )
    errors = loader.check_xml_file(path)[1]
    assert [(e.line, e.place) for e in errors] == [
        (5, "Main/root/there"),
        (15, "Go/go/anyway/rest"),
    ]
    assert "port 'tolerance' expects float, got literal 'close'" in errors[0].problem
    assert errors[1].fix is not None and "BT.CPP's SetBlackboard has no equivalent" in errors[1].fix
    assert main(["tree", "validate", str(path)]) == 1


def test_import_reports_xml_syntax_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.xml"
    path.write_text('<root BTCPP_format="4">\n  <BehaviorTree ID="A">\n</root>\n', encoding="utf-8")
    assert main(["tree", "import", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"sass: error: {path}:3: XML syntax error: mismatched tag")
    assert "Traceback" not in err


# ------------------------------------------------------------------------ sass nodes


def test_nodes_lists_every_node_type(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nodes"]) == 0
    out = capsys.readouterr().out
    for name, entry in catalogue.catalogue().items():
        assert f"\n{name}  ({entry.kind})\n" in f"\n{out}"
        for port in entry.ports:
            assert port.name in out and port.description in out
    assert "ExecuteRouteLocally" in out and "planner" in out


def test_nodes_xml_is_a_tree_nodes_model(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nodes", "--xml"]) == 0
    root = ET.fromstring(capsys.readouterr().out)
    assert root.attrib == {"BTCPP_format": "4"}
    (model,) = root
    ids = {e.attrib["ID"] for e in model}
    expected = set(catalogue.catalogue()) - {
        "Sequence",
        "Selector",
        "Parallel",
        "Retry",
        "Repeat",
        "Inverter",
        "SuccessIsRunning",
        "FailureIsSuccess",
        # BT.CPP's own built-ins, and the pre/post conditions it writes as attributes
        *("Script", "ScriptCondition", "Precondition", "Timeout", "Delay", "RunOnce"),
        *("SequenceWithMemory", "AlwaysSuccess", "AlwaysFailure", "PrePostConditions"),
        *(f"Switch{n}" for n in range(2, 7)),
    }
    assert ids == expected
    assert model.find("Action[@ID='ExecuteFormation']/input_port[@name='planner']") is not None
