"""The tree file's data model: documents, nodes, tree ports, and the node types they name."""

from __future__ import annotations

import dataclasses
import re
from typing import Any

import py_trees
from py_trees.ports import PortsMixin

FORMAT_VERSION = 1
DIRECTIONS = ("in", "out", "inout")
REFERENCE = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_/]*)\}$")
TREE_PORT = re.compile(r"^(in|out|inout):\s*(.*)$", re.DOTALL)

CONTROL_PARAMS: dict[str, dict[str, type]] = {
    "Sequence": {"memory": bool},
    "Selector": {"memory": bool},
    "Parallel": {"policy": str, "synchronise": bool},
    "Retry": {"num_failures": int},
    "Repeat": {"num_success": int},
}
"""Parameters of py_trees' own composites and decorators (they have no ports)."""

REQUIRED_PARAMS: dict[str, tuple[str, ...]] = {
    "Sequence": ("memory",),
    "Selector": ("memory",),
    "Retry": ("num_failures",),
    "Repeat": ("num_success",),
}
PARALLEL_POLICIES = ("SuccessOnAll", "SuccessOnOne")

PLANNER_KINDS: dict[str, str] = {
    "ExecuteSelection": "selection",
    "ExecuteFormation": "formation",
    "ExecuteRoute": "routing",
}
"""Planner kind of the ``planner`` port of node types that do not say it (``PLANNER_KIND``)."""


# ------------------------------------------------------------------------------ node types


def node_types() -> dict[str, type]:
    """Every node type a tree may name: ports-enabled classes and py_trees control nodes."""
    from .. import behaviours
    from ..behaviours import local  # noqa: F401  (registers its node types)

    table: dict[str, type] = dict(behaviours.CONTROL_NODES)
    for tag, cls in py_trees.ports.get_ports_registry().items():
        if cls.__module__.startswith("sass_bt") or tag not in table:
            table[tag] = cls
    return table


def is_ports_class(cls: Any) -> bool:
    return isinstance(cls, type) and issubclass(cls, PortsMixin)


def is_composite(cls: Any) -> bool:
    return isinstance(cls, type) and issubclass(cls, py_trees.composites.Composite)


def is_decorator(cls: Any) -> bool:
    return isinstance(cls, type) and issubclass(cls, py_trees.decorators.Decorator)


def planner_kind(type_name: str, cls: Any) -> str | None:
    """The planner kind a node's ``planner`` port selects from, if it has one."""
    kind = getattr(cls, "PLANNER_KIND", None) or PLANNER_KINDS.get(type_name)
    return str(kind) if kind else None


def is_reference(value: Any) -> bool:
    return isinstance(value, str) and REFERENCE.match(value) is not None


def reference_key(value: str) -> str:
    """``"{needs/safety}"`` -> ``"needs/safety"``."""
    m = REFERENCE.match(value)
    if m is None:
        raise ValueError(f"{value!r} is not a blackboard reference")
    return m.group(1)


# ------------------------------------------------------------------------------ documents


@dataclasses.dataclass(frozen=True)
class NodeSpec:
    """One node of a tree file, validated. ``line`` is the line of its ``type:``."""

    type: str
    name: str
    path: str
    line: int | None
    ports: dict[str, Any] = dataclasses.field(default_factory=dict)
    params: dict[str, Any] = dataclasses.field(default_factory=dict)
    children: tuple[NodeSpec, ...] = ()
    tree: str | None = None
    remap: dict[str, Any] = dataclasses.field(default_factory=dict)
    description: str = ""


@dataclasses.dataclass(frozen=True)
class TreePort:
    """A port a tree declares for the SubTree nodes that use it."""

    name: str
    direction: str
    description: str


@dataclasses.dataclass(frozen=True)
class TreeDocument:
    path: str
    main: str
    trees: dict[str, NodeSpec]
    ports: dict[str, dict[str, str]]
    """Per tree, each declared port as written: ``"in: robot datum"``."""
    description: str = ""
    tree_descriptions: dict[str, str] = dataclasses.field(default_factory=dict)
    sources: dict[str, str] = dataclasses.field(default_factory=dict)
    """The file each tree comes from, when it is not :attr:`path` (``include``)."""

    def source(self, tree: str) -> str:
        return self.sources.get(tree, self.path)

    def tree_ports(self, tree: str) -> dict[str, TreePort]:
        out: dict[str, TreePort] = {}
        for name, text in self.ports.get(tree, {}).items():
            m = TREE_PORT.match(text)
            direction, description = (m.group(1), m.group(2).strip()) if m else ("in", text)
            out[name] = TreePort(name, direction, description)
        return out
