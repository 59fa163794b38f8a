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
from typing import Any
from xml.parsers import expat

from .. import limits
from ..errors import SassError, TreeError
from ..yamlio import Located, parse_yaml
from . import catalogue
from .model import (
    CONTROL_PARAMS,
    FORMAT_VERSION,
    POST_CONDITIONS,
    PRE_CONDITIONS,
    SWITCH_SIZES,
    NodeSpec,
    TreeDocument,
    is_ports_class,
    is_reference,
    node_types,
    reference_key,
    script_keys,
)

DIALECTS = ("btcpp", "py_trees")
BTCPP_FORMAT = "4"

BTCPP_BUILTINS = {
    "IfThenElse": "",
    "ManualSelector": "",
    "ParallelAll": "",
    "SetBlackboard": "write a Script: key := value",
    "UnsetBlackboard": "",
    "Sleep": "use Delay delay_msec around AlwaysSuccess",
    "WhileDoElse": "",
    "ForceFailure": "use Inverter around ForceSuccess",
    "LoopDouble": "",
    "LoopString": "",
    "LoopInt": "",
    "LoopBool": "",
    "WasEntryUpdated": "",
    "SkipUnlessUpdated": "",
    "WaitValueUpdate": "",
    "EntryUpdated": "",
    "TryCatch": "",
    "AsyncSequence": "",
    "AsyncFallback": "",
}
"""BT.CPP built-ins without an equivalent here (an unknown-type error), with what to write
instead where there is a way."""
_BUILTINS = {
    "Script",
    "ScriptCondition",
    "Precondition",
    "Timeout",
    "Delay",
    "RunOnce",
    "SequenceWithMemory",
    "AlwaysSuccess",
    "AlwaysFailure",
    *(f"Switch{n}" for n in SWITCH_SIZES),
}
"""BT.CPP built-ins implemented here (sass_bt/behaviours/builtins.py), by BT.CPP's name."""
_CONDITION_ATTRS = (*PRE_CONDITIONS, *POST_CONDITIONS)
_CPP_TYPES = {"int": "int", "float": "double", "str": "std::string", "bool": "bool"}
"""Port types as BT.CPP names them, where a C++ equivalent exists."""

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
    *_BUILTINS,
}
"""BT.CPP's own names for py_trees' control nodes: Groot2 knows them, so no model is written."""
_BTCPP_NAMES = {
    "Sequence",
    "Selector",
    "Parallel",
    "Retry",
    "Repeat",
    "PrePostConditions",
    *_BTCPP_DECORATORS,
    *_BUILTINS,
}
"""Our names of the node types exported under one of BT.CPP's own names."""
_MODEL_TAGS = {"action": "Action", "condition": "Condition", "control": "Control"}
_MODEL_TAGS |= {"decorator": "Decorator"}
_PORT_TAGS = {"in": "input_port", "out": "output_port", "inout": "inout_port"}
_EXPLICIT = {"Action", "Condition", "Control", "Decorator"}
_AUTOREMAP = "\0autoremap"
_BOOKKEEPING = ("_uid", "_fullpath")
"""Groot2's attributes of every node: not kept (Groot2 regenerates them)."""
_META = tuple(
    dict.fromkeys((*_BOOKKEEPING, "_description", *_CONDITION_ATTRS, "_skipIf", "_while"))
)
"""Marks a SubTree with ``_autoremap`` until :func:`_expand_autoremap` has remapped it."""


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
    if spec.type == "RunOnce":
        return "RunOnce", {"then_skip": "false"}
    return _BTCPP_DECORATORS.get(spec.type, spec.type), {k: _attr(v) for k, v in p.items()}


def _export_node(
    spec: NodeSpec,
    parent: ET.Element,
    dialect: str,
    used: dict[str, None],
    path: str,
    conditions: dict[str, str] | None = None,
) -> None:
    if spec.type == "PrePostConditions":  # BT.CPP writes them as attributes of the node
        extra = {k: str(v) for k, v in spec.params.items()}
        if spec.description:
            extra["_description"] = spec.description
        _export_node(spec.children[0], parent, dialect, used, path, {**extra, **(conditions or {})})
        return
    meta = dict(conditions or {})
    if spec.description and "_description" not in meta:
        meta["_description"] = spec.description
    if spec.type == "SubTree":
        attrs = {"ID": spec.tree or "", "name": spec.name}
        attrs.update({k: _attr(v) for k, v in spec.remap.items()})
        ET.SubElement(parent, "SubTree", {**attrs, **meta})
        return
    if not is_ports_class(node_types().get(spec.type)):
        tag, attrs = _control(spec, dialect, path)
        if tag not in _BTCPP_CONTROLS:
            used[spec.type] = None  # a py_trees node BT.CPP does not know: declare it
        elem = ET.SubElement(parent, tag, {"name": spec.name, **attrs, **meta})
    else:
        used[spec.type] = None
        attrs = {"name": spec.name}
        attrs.update({k: _attr(v) for k, v in spec.ports.items()})
        elem = ET.SubElement(parent, spec.type, {**attrs, **meta})
    for child in spec.children:
        _export_node(child, elem, dialect, used, path)


def custom_node_types(doc: TreeDocument, *, dialect: str = "btcpp") -> list[str]:
    """The node types the exported XML names that BT.CPP does not have (its TreeNodesModel)."""
    used: dict[str, None] = {}
    scratch = ET.Element("root")
    for tname in _tree_order(doc):
        _export_node(doc.trees[tname], scratch, dialect, used, doc.path)
    return sorted(used)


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
            attrs = {"name": port.name, "type": cpp_type(port.type)}
            default = port.default
            if default is not None and catalogue.format_literal(default) != "":
                text = catalogue.format_literal(default)  # BT.CPP: "" = none
                if port.direction == "input" or is_reference(text):
                    attrs["default"] = text  # an output port's default is a {key} only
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
                attrs = {"name": tport.name}
                if tport.description:
                    attrs["description"] = tport.description  # as BT.CPP's subtree model
                ET.SubElement(elem, _PORT_TAGS[tport.direction], attrs)
            if desc:
                ET.SubElement(elem, "description").text = desc
    return model


def cpp_type(name: str) -> str:
    """A port type as BT.CPP names it (``float`` is ``double``), else as we do."""
    return _CPP_TYPES.get(name, name)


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
        if len(stack) >= limits.MAX_DEPTH:  # the conversion below recurses once per level
            raise TreeError(
                f"elements nested more than {limits.MAX_DEPTH} levels deep",
                file=path,
                line=parser.CurrentLineNumber,
                fix=f"the limit is {limits.MAX_DEPTH} levels",
            )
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
    for c in root.children:
        if c.tag not in ("BehaviorTree", "TreeNodesModel"):
            raise TreeError(
                f"<{c.tag}> is not supported",
                file=path,
                line=c.line,
                fix="merge included files into one (<include> is not supported)"
                if c.tag == "include"
                else "a file holds <BehaviorTree> and <TreeNodesModel> elements",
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
    defaults: dict[str, dict[str, str]] = {}
    """A subtree model's port defaults: what a SubTree that does not remap the port gets."""
    for tid, model in models.items():
        ports: dict[str, str] = {}
        for p in model.children:
            direction = {"input_port": "in", "output_port": "out", "inout_port": "inout"}.get(p.tag)
            if direction and "name" in p.attrib:
                text = p.attrib.get("description") or p.text
                ports[p.attrib["name"]] = f"{direction}: {' '.join(text.split())}".rstrip()
                if "default" in p.attrib:
                    defaults.setdefault(tid, {})[p.attrib["name"]] = p.attrib["default"]
        declared[tid] = ports
    types = catalogue.catalogue()
    for bt in bts:
        tid = bt.attrib.get("ID", "")
        where: tuple[str | int, ...] = ("trees", tid)
        lines[where] = bt.line
        body: dict[str, Any] = {}
        if bt.attrib.get("_description") or bt.note:
            body["description"] = " ".join((bt.attrib.get("_description") or bt.note).split())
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
        body["root"] = _node(bt.children[0], (*where, "root"), lines, types, declared, path)
        trees[tid] = body
    data["trees"] = trees
    lines[("trees",)] = bts[0].line
    _apply_defaults(data, defaults)
    _expand_autoremap(data)
    return data, lines


def _apply_defaults(data: dict[str, Any], defaults: dict[str, dict[str, str]]) -> None:
    """A SubTree that does not remap a port with a model default remaps it to the default."""

    def visit(node: dict[str, Any]) -> None:
        for child in node.get("children", []):
            if isinstance(child, dict):
                visit(child)
        if node.get("type") != "SubTree" or node.get(_AUTOREMAP):
            return
        for port, value in defaults.get(str(node.get("tree", "")), {}).items():
            remap = node.setdefault("remap", {})
            if port not in remap:
                remap[port] = _literal(value, None)

    for body in data.get("trees", {}).values():
        if isinstance(body, dict) and isinstance(body.get("root"), dict):
            visit(body["root"])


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
            parsed, _ = parse_yaml(value, path="<attribute>")  # bounded, plain values only
        except SassError:
            return value
        return parsed if isinstance(parsed, (bool, int, float)) else value
    return value


def _node(
    x: _X,
    where: tuple[str | int, ...],
    lines: Located,
    types: dict[str, catalogue.NodeTypeDoc],
    declared: dict[str, dict[str, str]],
    path: str,
) -> dict[str, Any]:
    attrib = dict(x.attrib)
    conditions = {k: attrib.pop(k) for k in _CONDITION_ATTRS if k in attrib}
    if conditions:  # BT.CPP's pre/post conditions: a PrePostConditions decorator around it
        wrapped = _X(x.tag, attrib, x.line, x.note)
        wrapped.children = x.children
        name = attrib.get("name") or (attrib.get("ID", x.tag) if x.tag in _EXPLICIT else x.tag)
        lines[where] = x.line
        lines[(*where, "type")] = x.line
        lines[(*where, "params")] = x.line
        for k in conditions:
            lines[(*where, "params", k)] = x.line
        lines[(*where, "children")] = x.line
        return {
            "type": "PrePostConditions",
            "name": name,
            "params": conditions,
            "children": [_node(wrapped, (*where, "children", 0), lines, types, declared, path)],
        }
    lines[where] = x.line
    tag = x.tag
    _refuse_unknown_meta(x, tag, path)
    if tag in _EXPLICIT and "ID" in attrib:  # <Action ID="X"> is <X>
        tag = attrib.pop("ID")
    out: dict[str, Any] = {}
    try:
        ntype, params = _control_from(tag, attrib)
    except ValueError as exc:
        problem, fix = exc.args
        raise TreeError(
            problem, file=path, line=x.line, place=attrib.get("name") or tag, fix=fix
        ) from None
    out["type"] = ntype
    lines[(*where, "type")] = x.line
    if "name" in attrib:
        out["name"] = attrib.pop("name")
        lines[(*where, "name")] = x.line
    description = attrib.pop("_description", "") or x.note
    if description:
        out["description"] = " ".join(description.split())
    if ntype == "SubTree":
        tid = attrib.pop("ID", "")
        out["tree"] = tid
        auto = attrib.pop("_autoremap", "false").strip().lower()
        if auto not in ("true", "1", "false", "0"):
            raise TreeError(
                f"'_autoremap' is true or false, got {auto!r}",
                file=path,
                line=x.line,
                place=out.get("name") or tag,
                fix='write _autoremap="true" or leave it out',
            )
        if auto in ("true", "1"):
            out[_AUTOREMAP] = True
        remap: dict[str, Any] = {}
        for k, v in attrib.items():
            if not k.startswith("_"):
                if v.strip() == "{=}":
                    v = f"{{{k}}}"
                _refuse_root_key(v, x, path=path, place=k)
                remap[k] = _literal(v, None)
                lines[(*where, "remap", k)] = x.line
        if remap:
            out["remap"] = remap
            lines[(*where, "remap")] = x.line
        return out
    if ntype in _BUILTINS or ntype == "PrePostConditions":
        params.update(_builtin_params(ntype, attrib))
        attrib.clear()
    if params:
        out["params"] = params
        lines[(*where, "params")] = x.line
        for k in params:
            lines[(*where, "params", k)] = x.line
    entry = types.get(ntype)
    ports: dict[str, Any] = {}
    for k, v in attrib.items():
        if k.startswith("_"):
            continue  # Groot2's bookkeeping (_uid, _fullpath); conditions are handled above
        if v.strip() == "{=}":  # BT.CPP 4: the key of the port's own name
            v = f"{{{k}}}"
        _refuse_root_key(v, x, path=path, place=k)
        ports[k] = _literal(v, entry.port(k) if entry else None)
        lines[(*where, "ports", k)] = x.line
    if ports:
        out["ports"] = ports
        lines[(*where, "ports")] = x.line
    if x.children:
        children = [
            _node(c, (*where, "children", i), lines, types, declared, path)
            for i, c in enumerate(x.children)
        ]
        _name_siblings(children)
        out["children"] = children
        lines[(*where, "children")] = x.children[0].line
    return out


def _name_siblings(children: list[dict[str, Any]]) -> None:
    """BT.CPP does not require names: an unnamed node is named after its type, numbered
    where siblings share it (``Script``, ``Script_2``)."""
    taken = {c["name"] for c in children if "name" in c}
    count: dict[str, int] = {}
    for child in children:
        if "name" in child:
            continue
        base = str(child.get("type", "node"))
        name = base
        while name in taken:
            count[base] = count.get(base, 1) + 1
            name = f"{base}_{count[base]}"
        if name != base or sum(1 for c in children if c.get("type") == base) > 1:
            child["name"] = name
        taken.add(name)


def _refuse_unknown_meta(x: _X, tag: str, path: str) -> None:
    """An attribute starting with ``_`` that BT.CPP does not define is refused, not dropped."""
    allowed = (*_META, "_autoremap") if tag in ("SubTree", "SubTreePlus") else _META
    for key in x.attrib:
        if key.startswith("_") and key not in allowed:
            where = "SubTree nodes only" if key == "_autoremap" else None
            raise TreeError(
                f"attribute '{key}' is not supported"
                + (f" here: '_autoremap' is for {where}" if where else ""),
                file=path,
                line=x.line,
                place=x.attrib.get("name") or tag,
                fix=f"BT.CPP's own are {', '.join((*_META, '_autoremap'))}",
            )


def _refuse_root_key(value: str, x: _X, *, path: str, place: str) -> None:
    if value.strip().startswith("{@"):
        raise TreeError(
            f"port '{place}': root-blackboard keys ('{{@key}}') are not supported",
            file=path,
            line=x.line,
            fix="remap the key through the SubTree nodes instead",
        )


def _builtin_params(ntype: str, attrib: dict[str, str]) -> dict[str, Any]:
    """A built-in's attributes as its parameters, typed as it declares them."""
    want = CONTROL_PARAMS.get(ntype, {})
    out: dict[str, Any] = {}
    if ntype == "RunOnce" and "then_skip" not in attrib:
        out["then_skip"] = True  # BT.CPP's default (refused by validation: no SKIPPED here)
    for k, v in attrib.items():
        if k.startswith("_") and k not in want:
            continue  # BT.CPP metadata (_uid, _fullpath)
        t = want.get(k, str)
        if t is bool:
            low = v.strip().lower()
            out[k] = low in ("true", "1") if low in ("true", "1", "false", "0") else v
        elif t is int:
            try:
                out[k] = int(v)
            except ValueError:
                out[k] = v
        else:
            out[k] = v
    return out


def _expand_autoremap(data: dict[str, Any]) -> None:
    """``_autoremap="true"``: every key of the subtree is the parent's key of that name.

    BT.CPP shares every key (not only declared ports) except those starting with ``_``; here
    the SubTree remaps each key its tree uses (ports, scripts, nested subtrees' remaps, and
    the keys of nested auto-remapped subtrees), declaring the undeclared ones ``inout``.
    """
    trees = data.get("trees", {})
    memo: dict[str, set[str]] = {}

    def keys_of(tid: str, stack: tuple[str, ...]) -> set[str]:
        if tid in memo:
            return memo[tid]
        if tid in stack or tid not in trees:
            return set()  # recursion and unknown trees are reported by validation
        found: set[str] = set()
        body = trees[tid]
        if isinstance(body, dict) and isinstance(body.get("root"), dict):
            _node_keys(body["root"], found, (*stack, tid))
        memo[tid] = found
        return found

    def _node_keys(node: dict[str, Any], found: set[str], stack: tuple[str, ...]) -> None:
        values = [*node.get("ports", {}).values(), *node.get("remap", {}).values()]
        found |= {reference_key(v) for v in values if is_reference(v)}
        found |= script_keys(node.get("params", {}))
        if node.get(_AUTOREMAP):
            inner = keys_of(str(node.get("tree", "")), stack)
            found |= inner - set(node.get("remap", {}))
        for child in node.get("children", []):
            if isinstance(child, dict):
                _node_keys(child, found, stack)

    def apply(node: dict[str, Any]) -> None:
        for child in node.get("children", []):
            if isinstance(child, dict):
                apply(child)
        if not node.pop(_AUTOREMAP, False):
            return
        tid = str(node.get("tree", ""))
        remap = node.setdefault("remap", {})
        body = trees.get(tid)
        if not isinstance(body, dict):
            return
        ports = body.setdefault("ports", {})
        for key in sorted(keys_of(tid, ()) | set(ports)):
            if key.startswith("_") or key in remap:
                continue
            remap[key] = f"{{{key}}}"
            ports.setdefault(key, "inout:")
        if not remap:
            node.pop("remap")

    for body in trees.values():
        if isinstance(body, dict) and isinstance(body.get("root"), dict):
            apply(body["root"])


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
        failures = attrib.pop("failure_count", "1").strip()
        if count not in ("1", "-1") or failures != "1":
            raise ValueError(
                f"Parallel success_count={count!r} failure_count={failures!r} is not "
                "supported: py_trees' Parallel succeeds on one child or on all, and fails on "
                "the first failure",
                "use success_count 1 or -1 and failure_count 1",
            )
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
