"""Write a tree document as a YAML tree file, in the style of the hand-written ones.

Short nodes go on one line (``- {type: Idle, name: upgrade}``), ports and parameters are
flow mappings wrapped at 100 columns, and every scalar reads back as the value it was.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

from .model import FORMAT_VERSION, NodeSpec, TreeDocument

WIDTH = 100
_PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")
_RESERVED = {"true", "false", "yes", "no", "on", "off", "null", "y", "n"}


def scalar(value: Any) -> str:
    """A YAML scalar that PyYAML reads back as ``value``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        text = repr(value)
        if "e" in text:  # YAML 1.1 wants a dot in the mantissa and a signed exponent
            mant, exp = text.split("e")
            mant = mant if "." in mant else f"{mant}.0"
            exp = exp if exp[0] in "+-" else f"+{exp}"
            text = f"{mant}e{exp}"
        return text
    text = str(value)
    if _PLAIN.match(text) and text.lower() not in _RESERVED:
        return text
    return json.dumps(text, ensure_ascii=False)


def flow(mapping: dict[str, Any], indent: int) -> str:
    """``{a: 1, b: "{x}"}`` starting at column ``indent``, wrapped at :data:`WIDTH`."""
    items = [f"{scalar(k)}: {scalar(v)}" for k, v in mapping.items()]
    if not items:
        return "{}"
    lines: list[str] = []
    current = "{" + items[0]
    for item in items[1:]:
        if indent + len(current) + len(item) + 3 > WIDTH:
            lines.append(current + ",")
            current = " " + item
        else:
            current += ", " + item
    lines.append(current + "}")
    return ("\n" + " " * indent).join(lines)


def dump_yaml(doc: TreeDocument, *, header: str = "") -> str:
    """The document as a YAML tree file."""
    out: list[str] = []
    for line in header.splitlines():
        out.append(f"# {line}".rstrip())
    out.append(f"format: {FORMAT_VERSION}")
    out.append(f"main: {scalar(doc.main)}")
    if doc.description:
        out.append(f"description: {scalar(doc.description)}")
    out.append("trees:")
    order = [doc.main, *[t for t in doc.trees if t != doc.main]]
    for i, tname in enumerate(order):
        if i:
            out.append("")
        out.append(f"  {scalar(tname)}:")
        desc = doc.tree_descriptions.get(tname)
        if desc:
            out.append(f"    description: {scalar(desc)}")
        ports = doc.ports.get(tname)
        if ports:
            out.append(f"    ports: {flow(ports, 4 + len('ports: '))}")
        out.append("    root:")
        _node(doc.trees[tname], out, indent=6, first="")
    return "\n".join(out) + "\n"


def _fields(spec: NodeSpec) -> list[tuple[str, Any]]:
    fields: list[tuple[str, Any]] = [("type", spec.type), ("name", spec.name)]
    if spec.description:
        fields.append(("description", spec.description))
    if spec.type == "SubTree":
        fields.append(("tree", spec.tree))
        if spec.remap:
            fields.append(("remap", spec.remap))
    else:
        if spec.params:
            fields.append(("params", spec.params))
        if spec.ports:
            fields.append(("ports", spec.ports))
    return fields


def _node(spec: NodeSpec, out: list[str], *, indent: int, first: str) -> None:
    """Write ``spec`` at ``indent``; ``first`` is the list marker of its first line, if any."""
    pad = " " * indent
    fields = _fields(spec)
    if not spec.children:
        inline = (
            "{"
            + ", ".join(
                f"{k}: {flow(v, 0) if isinstance(v, dict) else scalar(v)}" for k, v in fields
            )
            + "}"
        )
        if "\n" not in inline and len(pad) + len(inline) <= WIDTH:
            out.append(f"{pad[: indent - len(first)]}{first}{inline}")
            return
    for j, (key, value) in enumerate(fields):
        lead = f"{pad[: indent - len(first)]}{first}" if j == 0 else pad
        if isinstance(value, dict):
            out.append(f"{lead}{key}: {flow(value, indent + len(key) + 2)}")
        else:
            out.append(f"{lead}{key}: {scalar(value)}")
    if spec.children:
        out.append(f"{pad}children:")
        for child in spec.children:
            _node(child, out, indent=indent + 4, first="- ")
