"""BehaviorTree.CPP XML (format 4): export a tree document, import one back.

Two dialects share one reader:

* ``btcpp`` (the default) speaks BehaviorTree.CPP's own control nodes, so the file opens in
  Groot2 and loads in BT.CPP: Sequence/ReactiveSequence, Fallback/ReactiveFallback,
  RetryUntilSuccessful, KeepRunningUntilFailure, ForceSuccess. BT.CPP rejects attributes a
  node does not declare, so memory is carried by the choice of node, not by an attribute.
* ``py_trees`` writes py_trees' spelling (``<Sequence memory="false">``, ``<Retry
  num_failures="6">``), which ``py_trees.parsers.behaviour_tree_xml`` builds as it is.

Both carry a ``<TreeNodesModel>`` declaring every node type used (with ports, types,
defaults and descriptions) and every subtree's ports. Descriptions travel as the XML comment
just before the element they describe. Importing converts the XML into the YAML data model
and runs the same validation as a YAML file, with the XML's line numbers.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable
from pathlib import Path
from typing import Any
from xml.parsers import expat

import yaml

from ..errors import TreeError
from ..yamlio import Located
from . import catalogue, loader
from .model import FORMAT_VERSION, NodeSpec, TreeDocument, is_ports_class, is_reference, node_types

DIALECTS = ("btcpp", "py_trees")
BTCPP_FORMAT = "4"

_BTCPP_BUILTINS = {
    "AlwaysFailure",
    "AlwaysSuccess",
    "Delay",
    "IfThenElse",
    "ManualSelector",
    "ParallelAll",
    "Precondition",
    "RunOnce",
    "Script",
    "ScriptCondition",
    "SequenceWithMemory",
    "SetBlackboard",
    "Sleep",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
    "Timeout",
    "WhileDoElse",
    "ForceFailure",
    "LoopDouble",
    "LoopString",
    "UnsetBlackboard",
    "WasEntryUpdated",
    "SkipUnlessUpdated",
    "WaitValueUpdate",
}
"""BT.CPP built-ins without an equivalent here (importing one is an unknown-type error)."""

_BTCPP_DECORATORS = {
    "Inverter": "Inverter",
    "SuccessIsRunning": "KeepRunningUntilFailure",
    "FailureIsSuccess": "ForceSuccess",
}
_BTCPP_CONTROLS = {
    "Sequence",
    "ReactiveSequence",
    "Fallback",
    "ReactiveFallback",
    "Parallel",
    "RetryUntilSuccessful",
    "Repeat",
    *_BTCPP_DECORATORS.values(),
}
"""BT.CPP's own names for py_trees' control nodes: Groot2 knows them, so no model is written."""
_BTCPP_NAMES = {"Sequence", "Selector", "Parallel", "Retry", "Repeat", *_BTCPP_DECORATORS}
"""Our names of the node types exported under one of BT.CPP's own names."""
_MODEL_TAGS = {"action": "Action", "condition": "Condition", "control": "Control"}
_MODEL_TAGS |= {"decorator": "Decorator"}
_PORT_TAGS = {"in": "input_port", "out": "output_port", "inout": "inout_port"}
_EXPLICIT = {"Action", "Condition", "Control", "Decorator"}


# ---------------------------------------------------------------------------------- export


def export_xml(doc: TreeDocument, *, dialect: str = "btcpp") -> str:
    """The document as BehaviorTree.CPP XML format 4, with a TreeNodesModel."""
    if dialect not in DIALECTS:
        raise TreeError(f"unknown XML dialect '{dialect}'", fix=f"use one of {', '.join(DIALECTS)}")
    root = ET.Element("root", {"BTCPP_format": BTCPP_FORMAT, "main_tree_to_execute": doc.main})
    used: dict[str, None] = {}
    for tname in _tree_order(doc):
        spec = doc.trees[tname]
        _comment(root, doc.tree_descriptions.get(tname, ""))
        bt = ET.SubElement(root, "BehaviorTree", {"ID": tname})
        _export_node(spec, bt, dialect, used, doc.path)
    root.append(node_models(used, doc=doc, dialect=dialect))
    ET.indent(root, space="  ")
    body = ET.tostring(root, encoding="unicode")
    head = '<?xml version="1.0" encoding="UTF-8"?>\n'
    if doc.description:
        head += f"<!-- {_comment_text(doc.description)} -->\n"
    return head + body + "\n"


def _tree_order(doc: TreeDocument) -> list[str]:
    return [doc.main, *[t for t in doc.trees if t != doc.main]]


def _comment(parent: ET.Element, text: str) -> None:
    if text:
        parent.append(ET.Comment(f" {_comment_text(text)} "))


def _comment_text(text: str) -> str:
    return " ".join(text.split()).replace("--", "- -")


def _attr(value: Any) -> str:
    return catalogue.format_literal(value)


def _control(spec: NodeSpec, dialect: str, path: str) -> tuple[str, dict[str, str]]:
    """The XML tag and attributes of a py_trees composite or decorator."""
    p = spec.params
    if dialect == "py_trees":
        if spec.type in ("Sequence", "Selector"):
            return spec.type, {"memory": _attr(p["memory"])}
        if spec.type == "Parallel":
            policy = "success_on_one" if p.get("policy") == "SuccessOnOne" else "success_on_all"
            return "Parallel", {"policy": policy}
        return spec.type, {k: _attr(v) for k, v in p.items()}
    if spec.type == "Sequence":
        return ("Sequence" if p["memory"] else "ReactiveSequence"), {}
    if spec.type == "Selector":
        return ("Fallback" if p["memory"] else "ReactiveFallback"), {}
    if spec.type == "Parallel":
        if p.get("policy", "SuccessOnAll") == "SuccessOnAll" and not p.get("synchronise", True):
            raise TreeError(
                "BT.CPP's Parallel always keeps finished children finished (synchronise)",
                file=path,
                line=spec.line,
                place=spec.path,
                fix="use synchronise: true, or export with --dialect py_trees",
            )
        one = p.get("policy") == "SuccessOnOne"
        return "Parallel", {"success_count": "1" if one else "-1", "failure_count": "1"}
    if spec.type == "Retry":
        return "RetryUntilSuccessful", {"num_attempts": _attr(p["num_failures"])}
    if spec.type == "Repeat":
        return "Repeat", {"num_cycles": _attr(p["num_success"])}
    return _BTCPP_DECORATORS.get(spec.type, spec.type), {}


def _export_node(
    spec: NodeSpec, parent: ET.Element, dialect: str, used: dict[str, None], path: str
) -> None:
    _comment(parent, spec.description)
    if spec.type == "SubTree":
        attrs = {"ID": spec.tree or "", "name": spec.name}
        attrs.update({k: _attr(v) for k, v in spec.remap.items()})
        ET.SubElement(parent, "SubTree", attrs)
        return
    if not is_ports_class(node_types().get(spec.type)):
        tag, attrs = _control(spec, dialect, path)
        if tag not in _BTCPP_CONTROLS:
            used[spec.type] = None  # a py_trees node BT.CPP does not know: declare it
        elem = ET.SubElement(parent, tag, {"name": spec.name, **attrs})
    else:
        used[spec.type] = None
        attrs = {"name": spec.name}
        attrs.update({k: _attr(v) for k, v in spec.ports.items()})
        elem = ET.SubElement(parent, spec.type, attrs)
    for child in spec.children:
        _export_node(child, elem, dialect, used, path)


def node_models(
    types: Iterable[str] | None = None,
    *,
    doc: TreeDocument | None = None,
    dialect: str = "btcpp",
) -> ET.Element:
    """A ``<TreeNodesModel>``: the given node types (default: all) and ``doc``'s subtrees."""
    entries = catalogue.catalogue()
    names = sorted(entries) if types is None else sorted(set(types))
    model = ET.Element("TreeNodesModel")
    for name in names:
        entry = entries.get(name)
        if entry is None:
            continue
        if types is None and dialect == "btcpp" and name in _BTCPP_NAMES:
            continue  # BT.CPP has its own, under its own names
        elem = ET.SubElement(model, _MODEL_TAGS[entry.kind], {"ID": name})
        for port in entry.ports:
            attrs = {"name": port.name, "type": port.type}
            if port.default is not None and catalogue.format_literal(port.default) != "":
                attrs["default"] = catalogue.format_literal(port.default)  # BT.CPP: "" = none
            tag = "input_port" if port.direction == "input" else "output_port"
            ET.SubElement(elem, tag, attrs).text = port.description or None
        if entry.description:
            ET.SubElement(elem, "description").text = entry.description
    if doc is not None:
        for tname in _tree_order(doc):
            ports = doc.tree_ports(tname)
            desc = doc.tree_descriptions.get(tname, "")
            if not ports and not desc:
                continue
            elem = ET.SubElement(model, "SubTree", {"ID": tname})
            for tport in ports.values():
                tag = _PORT_TAGS[tport.direction]
                ET.SubElement(elem, tag, {"name": tport.name}).text = tport.description or None
            if desc:
                ET.SubElement(elem, "description").text = desc
    return model


def tree_nodes_model_xml() -> str:
    """Every node type as a stand-alone BT.CPP TreeNodesModel document (``sass nodes --xml``)."""
    root = ET.Element("root", {"BTCPP_format": BTCPP_FORMAT})
    root.append(node_models())
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


# ---------------------------------------------------------------------------------- import


class _X:
    """An XML element with its line and the comment just before it."""

    def __init__(self, tag: str, attrib: dict[str, str], line: int, note: str) -> None:
        self.tag = tag
        self.attrib = attrib
        self.line = line
        self.note = note
        self.text = ""
        self.children: list[_X] = []


def _parse(text: str, path: str) -> tuple[_X, str]:
    parser = expat.ParserCreate()
    stack: list[_X] = []
    top: list[_X] = []
    pending = [""]
    head = [""]

    def start(tag: str, attrib: dict[str, str]) -> None:
        node = _X(tag, attrib, parser.CurrentLineNumber, pending[0])
        pending[0] = ""
        (stack[-1].children if stack else top).append(node)
        stack.append(node)

    def end(tag: str) -> None:
        stack.pop()
        pending[0] = ""

    def comment(data: str) -> None:
        if not stack and not top:
            head[0] = " ".join(data.split())
        else:
            pending[0] = " ".join(data.split())

    def chars(data: str) -> None:
        if stack:
            stack[-1].text += data

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CommentHandler = comment
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(text, True)
    except expat.ExpatError as exc:
        raise TreeError(
            f"XML syntax error: {expat.errors.messages.get(exc.code, str(exc))}",
            file=path,
            line=exc.lineno,
            fix="fix the XML at that line",
        ) from None
    if not top or top[0].tag != "root":
        raise TreeError(
            "a BehaviorTree.CPP file has a <root> element",
            file=path,
            line=top[0].line if top else None,
            fix='write <root BTCPP_format="4" main_tree_to_execute="...">',
        )
    return top[0], head[0]


def import_xml(path: str | Path) -> TreeDocument:
    """Read BehaviorTree.CPP XML (either dialect) into a validated tree document."""
    doc, errors = check_xml_file(path)
    if errors:
        raise errors[0]
    assert doc is not None
    return doc


def check_xml_file(path: str | Path) -> tuple[TreeDocument | None, list[TreeError]]:
    """Like :func:`loader.check_tree_file`, for a BehaviorTree.CPP XML file."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        return None, [TreeError("file not found", file=str(path), fix="check the path")]
    except OSError as exc:
        return None, [TreeError(f"cannot read file: {exc.strerror}", file=str(path))]
    except UnicodeDecodeError:
        return None, [TreeError("not a UTF-8 text file", file=str(path), fix="give an XML file")]
    try:
        data, lines = xml_to_data(text, path=str(path))
    except TreeError as exc:
        return None, [exc]
    doc, errors = loader.check_tree_document(data, lines=lines, path=str(path))
    for err in errors:
        for tag in _BTCPP_BUILTINS:
            if err.problem == f"unknown node type '{tag}'":
                err.fix = f"BT.CPP's {tag} has no equivalent in sass-bt; see 'sass nodes'"
    return doc, errors


def xml_to_data(text: str, *, path: str) -> tuple[dict[str, Any], Located]:
    """The XML as the YAML data model, with a line for every value (for validation)."""
    root, head = _parse(text, path)
    lines: Located = {(): root.line}
    fmt = root.attrib.get("BTCPP_format")
    if fmt not in (None, BTCPP_FORMAT):
        raise TreeError(
            f"BTCPP_format {fmt!r} is not supported",
            file=path,
            line=root.line,
            fix=f'export it as BTCPP_format="{BTCPP_FORMAT}" (Groot2 converts older files)',
        )
    bts = [c for c in root.children if c.tag == "BehaviorTree"]
    if not bts:
        raise TreeError("no <BehaviorTree>", file=path, line=root.line)
    models = {
        c.attrib.get("ID", ""): c
        for m in root.children
        if m.tag == "TreeNodesModel"
        for c in m.children
        if c.tag == "SubTree"
    }
    main = root.attrib.get("main_tree_to_execute") or bts[0].attrib.get("ID", "")
    data: dict[str, Any] = {"format": FORMAT_VERSION, "main": main}
    lines[("format",)] = root.line
    lines[("main",)] = root.line
    if head:
        data["description"] = head
    trees: dict[str, Any] = {}
    declared: dict[str, dict[str, str]] = {}
    for tid, model in models.items():
        ports: dict[str, str] = {}
        for p in model.children:
            direction = {"input_port": "in", "output_port": "out", "inout_port": "inout"}.get(p.tag)
            if direction and "name" in p.attrib:
                ports[p.attrib["name"]] = f"{direction}: {' '.join(p.text.split())}".rstrip()
        declared[tid] = ports
    types = catalogue.catalogue()
    for bt in bts:
        tid = bt.attrib.get("ID", "")
        where: tuple[str | int, ...] = ("trees", tid)
        lines[where] = bt.line
        body: dict[str, Any] = {}
        if bt.note:
            body["description"] = bt.note
        tmodel = models.get(tid)
        if tmodel is not None:
            desc = next((c for c in tmodel.children if c.tag == "description"), None)
            if desc is not None and "description" not in body:
                body["description"] = " ".join(desc.text.split())
        if declared.get(tid):
            body["ports"] = declared[tid]
            lines[(*where, "ports")] = (tmodel or bt).line
        if len(bt.children) != 1:
            raise TreeError(
                f'<BehaviorTree ID="{tid}"> must have exactly one root node, has '
                f"{len(bt.children)}",
                file=path,
                line=bt.line,
                place=tid,
            )
        body["root"] = _node(bt.children[0], (*where, "root"), lines, types, declared)
        trees[tid] = body
    data["trees"] = trees
    lines[("trees",)] = bts[0].line
    return data, lines


def _literal(value: str, port: catalogue.PortDoc | None) -> Any:
    if is_reference(value):
        return value
    want = port.type if port is not None else None
    if want == "bool":
        low = value.strip().lower()
        if low in ("true", "1"):
            return True
        if low in ("false", "0"):
            return False
        return value
    if want == "int":
        try:
            return int(value)
        except ValueError:
            return value
    if want == "float":
        try:
            return float(value)
        except ValueError:
            return value
    if want == "str":
        return value
    if port is None:  # a SubTree remap: the type is the subtree's business
        try:
            parsed = yaml.safe_load(value)
        except yaml.YAMLError:
            return value
        return parsed if isinstance(parsed, (bool, int, float)) else value
    return value


def _node(
    x: _X,
    where: tuple[str | int, ...],
    lines: Located,
    types: dict[str, catalogue.NodeTypeDoc],
    declared: dict[str, dict[str, str]],
) -> dict[str, Any]:
    lines[where] = x.line
    tag = x.tag
    attrib = dict(x.attrib)
    if tag in _EXPLICIT and "ID" in attrib:  # <Action ID="X"> is <X>
        tag = attrib.pop("ID")
    out: dict[str, Any] = {}
    ntype, params = _control_from(tag, attrib)
    out["type"] = ntype
    lines[(*where, "type")] = x.line
    if "name" in attrib:
        out["name"] = attrib.pop("name")
        lines[(*where, "name")] = x.line
    if x.note:
        out["description"] = x.note
    if ntype == "SubTree":
        tid = attrib.pop("ID", "")
        out["tree"] = tid
        auto = attrib.pop("_autoremap", "false").lower() == "true"
        remap: dict[str, Any] = {}
        if auto:
            for pname in declared.get(tid, {}):
                remap[pname] = f"{{{pname}}}"
        for k, v in attrib.items():
            if not k.startswith("_"):
                remap[k] = _literal(v, None)
                lines[(*where, "remap", k)] = x.line
        if remap:
            out["remap"] = remap
            lines[(*where, "remap")] = x.line
        return out
    if params:
        out["params"] = params
        lines[(*where, "params")] = x.line
        for k in params:
            lines[(*where, "params", k)] = x.line
    entry = types.get(ntype)
    ports: dict[str, Any] = {}
    for k, v in attrib.items():
        if k.startswith("_"):
            continue  # BT.CPP metadata (_uid, _fullpath, scripts)
        ports[k] = _literal(v, entry.port(k) if entry else None)
        lines[(*where, "ports", k)] = x.line
    if ports:
        out["ports"] = ports
        lines[(*where, "ports")] = x.line
    if x.children:
        out["children"] = [
            _node(c, (*where, "children", i), lines, types, declared)
            for i, c in enumerate(x.children)
        ]
        lines[(*where, "children")] = x.children[0].line
    return out


def _control_from(tag: str, attrib: dict[str, str]) -> tuple[str, dict[str, Any]]:
    """Map a BT.CPP or py_trees control tag to (type, params); pops the attributes used."""

    def flag(name: str, default: bool) -> bool:
        return attrib.pop(name, "true" if default else "false").strip().lower() == "true"

    def number(*names: str) -> int | str:
        for n in names:
            if n in attrib:
                text = attrib.pop(n)
                try:
                    return int(text)
                except ValueError:
                    return text
        return ""

    if tag == "Sequence":
        return "Sequence", {"memory": flag("memory", True)}
    if tag == "ReactiveSequence":
        return "Sequence", {"memory": False}
    if tag in ("Fallback", "Selector"):
        return "Selector", {"memory": flag("memory", True)}
    if tag == "ReactiveFallback":
        return "Selector", {"memory": False}
    if tag == "Parallel":
        policy = attrib.pop("policy", "")
        count = attrib.pop("success_count", "-1").strip()
        attrib.pop("failure_count", None)
        one = policy == "success_on_one" or (not policy and count == "1")
        return "Parallel", {"policy": "SuccessOnOne" if one else "SuccessOnAll"}
    if tag in ("RetryUntilSuccessful", "Retry"):
        return "Retry", {"num_failures": number("num_attempts", "num_failures")}
    if tag == "Repeat":
        return "Repeat", {"num_success": number("num_cycles", "num_success")}
    if tag == "SubTreePlus":
        return "SubTree", {}
    for ours, theirs in _BTCPP_DECORATORS.items():
        if tag == theirs:
            return ours, {}
    return tag, {}
