"""``sass tree export --cpp-header``: the C++ node declarations a BT.CPP user compiles.

Checked here: the header of every shipped tree and BT.CPP-style tree declares exactly the
node types of its XML that BT.CPP itself does not know (asked of BT.CPP's own factory through
``behaviortreepy``), each on the base class of its kind, with every port of the catalogue and
every port attribute the XML gives that node; no blackboard key is bound to two C++ types
(BT.CPP refuses such a tree when it loads); and it compiles with ``g++ -fsyntax-only``.

BT.CPP's C++ headers are not on this machine (no Debian package; the Python bindings ship the
compiled library only), so the compile runs against a stand-in of the part of BT.CPP 4's API
the header uses (``tests/bt_cpp/standin/``, with BT.CPP's signatures and its compile-time
checks of a node type). Where the real headers are found (``BTCPP_INCLUDE``, or the usual
install prefixes), the header is compiled against them too; that test is skipped otherwise.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sass_bt.trees import catalogue, cpp, loader, model, xml
from sass_bt.trees.model import TreeDocument

ROOT = Path(__file__).resolve().parents[1]
TREES = sorted((ROOT / "trees").glob("*.yaml")) + sorted((ROOT / "tests" / "bt_cpp").glob("*.xml"))
STANDIN = ROOT / "tests" / "bt_cpp" / "standin"
CXX = shutil.which("g++") or shutil.which("c++") or shutil.which("clang++")
CLASS = re.compile(r"^class (\w+) : public (BT::\w+)$", re.MULTILINE)


def _doc(path: Path) -> TreeDocument:
    return loader.import_xml(str(path)) if path.suffix == ".xml" else loader.load_tree_file(path)


def _classes(header: str) -> dict[str, tuple[str, str]]:
    """Per class of the header: its base class and the body of its providedPorts()."""
    out = {}
    for m in CLASS.finditer(header):
        body = header[m.end() : header.index("\n};", m.end())]
        ports = body[body.index("providedPorts()") : body.index("\n  }\n")]
        out[m.group(1)] = (m.group(2), ports)
    return out


def _ports(body: str) -> dict[str, tuple[str, str]]:
    """Port name -> (direction, C++ type) of a providedPorts() body."""
    found = re.findall(r'BT::(Input|Output)Port<([\w:]+)>\("(\w+)"', body)
    return {name: (direction, ctype) for direction, ctype, name in found}


def _tags(xml_text: str) -> list[ET.Element]:
    root = ET.fromstring(xml_text)
    return [e for bt in root.iter("BehaviorTree") for e in bt.iter() if e.tag != "BehaviorTree"]


@pytest.mark.parametrize("path", TREES, ids=lambda p: p.name)
def test_header_declares_the_node_types_btcpp_lacks(path: Path) -> None:
    bt = pytest.importorskip("behaviortreepy")
    doc = _doc(path)
    header = cpp.cpp_header(doc)
    classes = _classes(header)
    tags = {e.tag for e in _tags(xml.export_xml(doc))} - {"SubTree"}
    unknown_to_btcpp = set()
    for tag in tags:  # BT.CPP's own factory says which names it has
        text = f'<root BTCPP_format="4"><BehaviorTree ID="T"><{tag}/></BehaviorTree></root>'
        try:
            bt.BehaviorTreeFactory().create_tree_from_text(text)
        except RuntimeError as exc:
            if "Node not recognized" in str(exc):
                unknown_to_btcpp.add(tag)
    if path.suffix == ".yaml":
        assert unknown_to_btcpp, "a shipped tree uses node types of its own"
    assert set(classes) == unknown_to_btcpp
    for name in classes:
        assert f'factory.registerNodeType<{name}>("{name}");' in header


@pytest.mark.parametrize("path", TREES, ids=lambda p: p.name)
def test_header_ports_and_bases_follow_the_catalogue(path: Path) -> None:
    doc = _doc(path)
    classes = _classes(cpp.cpp_header(doc))
    entries = catalogue.catalogue()
    for name, (base, body) in classes.items():
        entry = entries[name]
        ports = _ports(body)
        assert set(ports) == {p.name for p in entry.ports}, name
        for p in entry.ports:
            want = "Input" if p.direction == "input" else "Output"
            assert ports[p.name] == (want, cpp.port_type(p.type)), (name, p.name)
            assert cpp.cpp_string(p.description) in body
        kind = entry.kind if entry.kind != "action" else None
        expected = cpp.BASES[kind] if kind else base
        assert base == expected, name
        if entry.kind == "action":
            assert base in (cpp.BASES["sync"], cpp.BASES["stateful"])
    for elem in _tags(xml.export_xml(doc)):
        if elem.tag in classes:  # every attribute the XML gives is a declared port
            declared = _ports(classes[elem.tag][1])
            given = {k for k in elem.attrib if k != "name" and not k.startswith("_")}
            assert given <= set(declared), (elem.tag, given - set(declared))


def test_actions_that_can_run_are_stateful() -> None:
    types = model.node_types()
    assert cpp.may_run(types["CommunicateState"])  # returns RUNNING while it waits
    assert cpp.may_run(types["HoldPosition"])
    assert not cpp.may_run(types["PerceiveWorld"])  # always SUCCESS
    assert not cpp.may_run(types["PlanRoute"])


@pytest.mark.parametrize("path", TREES, ids=lambda p: p.name)
def test_no_key_is_bound_to_two_cpp_types(path: Path) -> None:
    """BT.CPP refuses to load a tree in which one blackboard key has ports of two types."""
    doc = _doc(path)
    classes = _classes(cpp.cpp_header(doc))
    root = ET.fromstring(xml.export_xml(doc))
    typed = 0
    for tree in root.iter("BehaviorTree"):
        seen: dict[str, set[str]] = {}
        for elem in tree.iter():
            declared = _ports(classes[elem.tag][1]) if elem.tag in classes else {}
            for attr, value in elem.attrib.items():
                if attr in declared and model.is_reference(value):
                    ctype = declared[attr][1]
                    if ctype != "BT::AnyTypeAllowed":
                        seen.setdefault(model.reference_key(value), set()).add(ctype)
        clashes = {k: v for k, v in seen.items() if len(v) > 1}
        assert not clashes, (tree.get("ID"), clashes)
        typed += len(seen)
    if classes:
        assert typed, "the tree binds typed ports to keys"


def _compile(header: Path, include: Path, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    assert CXX is not None
    main = tmp_path / "use.cpp"
    main.write_text(
        f'#include "{header}"\n'
        "void use(BT::BehaviorTreeFactory& factory) { sass::registerNodes(factory); }\n"
    )
    cmd = [CXX, "-std=c++17", "-fsyntax-only", "-Wall", "-Werror", f"-I{include}", str(main)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)


@pytest.mark.skipif(CXX is None, reason="no C++ compiler")
@pytest.mark.parametrize("path", TREES, ids=lambda p: p.name)
def test_header_compiles(path: Path, tmp_path: Path) -> None:
    header = tmp_path / "nodes.hpp"
    header.write_text(cpp.cpp_header(_doc(path)))
    done = _compile(header, STANDIN, tmp_path)
    assert done.returncode == 0, done.stderr


@pytest.mark.skipif(CXX is None, reason="no C++ compiler")
def test_the_compile_check_catches_a_missing_method(tmp_path: Path) -> None:
    text = cpp.cpp_header(loader.load_tree_file(ROOT / "trees" / "sass.yaml"))
    broken = text.replace("  void onHalted() override;\n", "", 1)
    assert broken != text
    header = tmp_path / "nodes.hpp"
    header.write_text(broken)
    done = _compile(header, STANDIN, tmp_path)
    assert done.returncode != 0
    assert "abstract" in done.stderr


def _real_btcpp() -> Path | None:
    candidates = [os.environ.get("BTCPP_INCLUDE", ""), "/usr/include", "/usr/local/include"]
    candidates += sorted(str(p) for p in Path("/opt/ros").glob("*/include"))
    for base in candidates:
        if base and (Path(base) / "behaviortree_cpp" / "bt_factory.h").is_file():
            return Path(base)
    return None


@pytest.mark.skipif(
    CXX is None or _real_btcpp() is None, reason="BT.CPP's C++ headers are not installed"
)
def test_header_compiles_against_real_btcpp(tmp_path: Path) -> None:
    include = _real_btcpp()
    assert include is not None
    header = tmp_path / "nodes.hpp"
    header.write_text(cpp.cpp_header(loader.load_tree_file(ROOT / "trees" / "sass.yaml")))
    done = _compile(header, include, tmp_path)
    assert done.returncode == 0, done.stderr


def test_cli_writes_the_header_and_says_so(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from sass_bt.cli.app import main

    out = tmp_path / "sass_nodes.hpp"
    assert (
        main(["tree", "export", str(ROOT / "trees" / "sass.yaml"), "--cpp-header", "-o", str(out)])
        == 0
    )
    assert f"wrote {out}" in capsys.readouterr().out
    assert "class NeedsPriority : public BT::ControlNode" in out.read_text()


def test_cpp_strings_escape() -> None:
    assert cpp.cpp_string('a "b" \\ c\nd') == '"a \\"b\\" \\\\ c\\nd"'
