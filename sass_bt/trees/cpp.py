"""C++ declarations of a tree's node types, for running the exported XML in BehaviorTree.CPP.

BT.CPP loads a tree only when every node type it names is registered with the same ports
(``static BT::PortsList providedPorts()``). The exported XML names our own node types; this
module writes the header a BT.CPP user fills in: one class per such type, on the base class
BT.CPP uses for its kind, with every port's direction, C++ type, default and description
from the catalogue, so the header never disagrees with ``sass nodes`` or the TreeNodesModel.
"""

from __future__ import annotations

import ast
import inspect
import re
import textwrap
from typing import Any

from ..errors import TreeError
from . import catalogue, xml
from .model import TreeDocument, is_reference, node_types

BASES = {
    "condition": "BT::ConditionNode",
    "control": "BT::ControlNode",
    "decorator": "BT::DecoratorNode",
    "sync": "BT::SyncActionNode",
    "stateful": "BT::StatefulActionNode",
}
"""BT.CPP's base class per kind; an action that can return RUNNING is stateful."""

ANY_TYPES = {"tuple", "object", "list", "dict", "Any"}
"""Python types without one C++ counterpart: BT.CPP's type-agnostic port (``AnyTypeAllowed``)."""
_SCALARS = {"int", "float", "bool", "str"}
_METHODS = {
    "BT::ConditionNode": ("BT::NodeStatus tick() override;",),
    "BT::ControlNode": ("BT::NodeStatus tick() override;", "void halt() override;"),
    "BT::DecoratorNode": ("BT::NodeStatus tick() override;",),
    "BT::SyncActionNode": ("BT::NodeStatus tick() override;",),
    "BT::StatefulActionNode": (
        "BT::NodeStatus onStart() override;",
        "BT::NodeStatus onRunning() override;",
        "void onHalted() override;",
    ),
}
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def may_run(cls: type) -> bool:
    """Whether a leaf can return RUNNING: its own code (not py_trees') names ``RUNNING``.

    A class may say it outright with ``BTCPP_STATEFUL = True`` or ``False``; a class whose
    source cannot be read counts as stateful, the base that fits every action.
    """
    said = getattr(cls, "BTCPP_STATEFUL", None)
    if isinstance(said, bool):
        return said
    for klass in cls.__mro__:
        if klass is object or klass.__module__.split(".")[0] == "py_trees":
            continue
        try:
            source = textwrap.dedent(inspect.getsource(klass))
        except (OSError, TypeError):
            return True
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Attribute) and node.attr == "RUNNING":
                return True
    return False


def base_class(entry: catalogue.NodeTypeDoc, cls: type) -> str:
    if entry.kind == "action":
        return BASES["stateful" if may_run(cls) else "sync"]
    return BASES[entry.kind]


def port_type(name: str) -> str:
    """A port type in C++: BT.CPP's scalar types, ``AnyTypeAllowed``, else ``sass::Name``."""
    if name in _SCALARS:
        return xml.cpp_type(name)
    if name in ANY_TYPES or not _IDENT.match(name):
        return "BT::AnyTypeAllowed"
    return f"sass::{name}"


def cpp_string(text: str) -> str:
    """A C++ string literal of ``text``."""
    out = []
    for ch in text:
        if ch in '\\"':
            out.append("\\" + ch)
        elif ch == "\n":
            out.append("\\n")
        elif ord(ch) < 0x20:
            out.append(f"\\{ord(ch):03o}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _default(port: catalogue.PortDoc, ctype: str) -> str | None:
    """The C++ default of a port, or None: scalars on inputs, ``{key}`` on outputs (BT.CPP)."""
    value: Any = port.default
    if value is None:
        return None
    if port.direction == "output":
        return cpp_string(value) if is_reference(value) else None
    if port.type not in _SCALARS:
        return None
    if port.type == "str":
        return f"std::string({cpp_string(value)})"
    if port.type == "float":
        return repr(float(value))
    return catalogue.format_literal(value)


def port_line(port: catalogue.PortDoc) -> str:
    """One ``BT::InputPort<T>(name, [default,] description)`` of ``providedPorts()``."""
    ctype = port_type(port.type)
    func = "BT::InputPort" if port.direction == "input" else "BT::OutputPort"
    args = [cpp_string(port.name)]
    default = _default(port, ctype)
    if default is not None:
        args.append(default)
    args.append(cpp_string(port.description))
    return f"{func}<{ctype}>({', '.join(args)})"


def _class(entry: catalogue.NodeTypeDoc, base: str) -> list[str]:
    lines: list[str] = []
    if entry.description:
        lines.append(f"/// {entry.description}")
    lines += [
        f"class {entry.name} : public {base}",
        "{",
        "public:",
        f"  {entry.name}(const std::string& name, const BT::NodeConfig& config)",
        f"    : {base}(name, config)",
        "  {}",
        "",
        "  static BT::PortsList providedPorts()",
        "  {",
    ]
    if entry.ports:
        lines.append("    return {")
        lines += [f"      {port_line(p)}," for p in entry.ports]
        lines.append("    };")
    else:
        lines.append("    return {};")
    lines += ["  }", ""]
    lines += [f"  {m}" for m in _METHODS[base]]
    lines += ["};", ""]
    return lines


def cpp_header(doc: TreeDocument) -> str:
    """The C++ header declaring every node type of ``doc``'s XML that BT.CPP lacks."""
    entries = catalogue.catalogue()
    types = node_types()
    names = [n for n in xml.custom_node_types(doc) if n in entries]
    for n in names:
        if not _IDENT.match(n):
            raise TreeError(
                f"node type '{n}' is not a C++ identifier",
                file=doc.path,
                fix="register the node type under a name of letters, digits and '_'",
            )
    classes: list[tuple[catalogue.NodeTypeDoc, str]] = [
        (entries[n], base_class(entries[n], types[n])) for n in names
    ]
    domain = sorted(
        {
            port_type(p.type).removeprefix("sass::")
            for entry, _ in classes
            for p in entry.ports
            if port_type(p.type).startswith("sass::")
        }
    )
    out = [
        f"// Node types of {doc.main} ({doc.path}) for BehaviorTree.CPP 4.",
        "// Written by `sass tree export --cpp-header`: one class per node type the tree's XML",
        "// names that BT.CPP does not have, with the ports sass-bt declares. Implement tick()",
        "// (or onStart/onRunning/onHalted) in your own source file and call",
        "// sass::registerNodes(factory) before factory.createTreeFromFile(...).",
        "#pragma once",
        "",
        "#include <string>",
        "",
        "#include <behaviortree_cpp/bt_factory.h>",
        "",
        "namespace sass",
        "{",
        "",
    ]
    if domain:
        out += [
            "// Port types without a C++ equivalent: define them (before including this header,",
            "// with SASS_DOMAIN_TYPES defined) as your robot's data; these are placeholders.",
            "#ifndef SASS_DOMAIN_TYPES",
            *[f"struct {name}\n{{\n}};" for name in domain],
            "#endif",
            "",
        ]
    for entry, base in classes:
        out += _class(entry, base)
    out += [
        "/// Registers every class above under the name the tree's XML uses.",
        "inline void registerNodes(BT::BehaviorTreeFactory& factory)",
        "{",
        *[
            f"  factory.registerNodeType<{entry.name}>({cpp_string(entry.name)});"
            for entry, _ in classes
        ],
        "}",
        "",
        "}  // namespace sass",
        "",
    ]
    return "\n".join(out)
