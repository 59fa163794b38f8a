"""The tree file's data model: documents, nodes, tree ports, and the node types they name."""

from __future__ import annotations

import dataclasses
import functools
import re
from importlib import metadata
from typing import Any

import py_trees
from py_trees.ports import PortsMixin

from ..behaviours.builtins import POST_CONDITIONS, PRE_CONDITIONS, REFUSED, SWITCH_SIZES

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

# BT.CPP's built-ins (sass_bt/behaviours/builtins.py): their parameters and what is refused.
STATUSES = ("SUCCESS", "FAILURE", "RUNNING")
SCRIPT_PARAMS = ("code", "if", *PRE_CONDITIONS, *POST_CONDITIONS)
CONDITION_PARAMS = ("if", "_failureIf", "_successIf", "_skipIf", "_while")

CONTROL_PARAMS |= {
    "Script": {"code": str},
    "ScriptCondition": {"code": str},
    "Precondition": {"if": str, "else": str},
    "PrePostConditions": {k: str for k in (*PRE_CONDITIONS, *POST_CONDITIONS)},
    "Timeout": {"msec": int},
    "Delay": {"delay_msec": int},
    "RunOnce": {"then_skip": bool},
    "SequenceWithMemory": {},
    **{
        f"Switch{n}": {"variable": str, **{f"case_{i}": str for i in range(1, n + 1)}}
        for n in SWITCH_SIZES
    },
}
REQUIRED_PARAMS |= {
    "Script": ("code",),
    "ScriptCondition": ("code",),
    "Precondition": ("if",),
    "Timeout": ("msec",),
    "Delay": ("delay_msec",),
    **{f"Switch{n}": ("variable",) for n in SWITCH_SIZES},
}


def param_problem(node_type: str, key: str, value: Any) -> str | None:
    """What is wrong with a built-in's parameter value (scripts parse), checked at load."""
    from ..behaviours import expr

    if node_type == "PrePostConditions" and key in REFUSED:
        return f"'{key}' is not supported: {REFUSED[key]}"
    if node_type == "RunOnce" and key == "then_skip" and value is True:
        return "'then_skip: true' is not supported: py_trees has no SKIPPED status"
    if node_type == "Precondition" and key == "else" and value not in STATUSES:
        extra = " (py_trees has no SKIPPED status)" if value == "SKIPPED" else ""
        return f"'else' must be one of {', '.join(STATUSES)}, got {value!r}{extra}"
    if key in SCRIPT_PARAMS and isinstance(value, str):
        condition = key in CONDITION_PARAMS or (key == "code" and node_type == "ScriptCondition")
        try:
            (expr.parse_condition if condition else expr.parse)(value)
        except expr.ScriptError as exc:
            return f"script {value!r} of '{key}': {exc}"
    if key in ("msec", "delay_msec") and isinstance(value, int) and value < 0:
        return f"'{key}' must be >= 0, got {value}"
    if key == "variable" and isinstance(value, str) and not is_reference(value):
        return f"'variable' names a blackboard key as '{{key}}', got {value!r}"
    return None


def children_problem(node_type: str, count: int) -> str | None:
    """A built-in that takes a fixed number of children (``SwitchN``: N cases + default)."""
    if node_type.startswith("Switch") and node_type[6:].isdigit():
        want = int(node_type[6:]) + 1
        if count != want:
            return (
                f"'{node_type}' takes {want} children (case_1..case_{want - 1}, then the "
                f"default), has {count}"
            )
    return None


def script_keys(params: dict[str, Any]) -> set[str]:
    """The blackboard keys a built-in's scripts and ``variable`` read or write."""
    from ..behaviours import expr

    keys: set[str] = set()
    for key, value in params.items():
        if key in SCRIPT_PARAMS and isinstance(value, str):
            try:
                keys |= expr.parse(value).keys()
            except expr.ScriptError:
                continue
        elif key == "variable" and is_reference(value):
            keys.add(reference_key(value))
    return keys


PLANNER_KINDS: dict[str, str] = {
    "ExecuteSelection": "selection",
    "ExecuteFormation": "formation",
    "ExecuteRoute": "routing",
}
"""Planner kind of the ``planner`` port of node types that do not say it (``PLANNER_KIND``)."""


# ------------------------------------------------------------------------------ node types


NODE_GROUP = "sass_bt.nodes"
"""Entry-point group of node types from installed distributions: ``Name = "module:Class"``."""


def _own_node_types() -> dict[str, type]:
    from .. import behaviours
    from ..behaviours import builtins, local  # noqa: F401  (registers its node types)

    table: dict[str, type] = dict(behaviours.CONTROL_NODES) | builtins.NODES
    for tag, cls in py_trees.ports.get_ports_registry().items():
        if cls.__module__.startswith("sass_bt"):
            table[tag] = cls
    return table


@dataclasses.dataclass(frozen=True)
class PluginNodes:
    """Node types of installed distributions: the loaded ones and what is wrong with others."""

    types: dict[str, type]
    origins: dict[str, str]
    """Per node type: ``distribution version (module:Class)``."""
    problems: dict[str, str]


@functools.cache
def plugin_nodes() -> PluginNodes:
    """Every entry point of :data:`NODE_GROUP`, imported once per process.

    Only installed distributions register node types (a tree file names types, never
    modules), as for planners. A plugin that does not import, is not a py_trees behaviour,
    shadows a built-in or is registered twice is a problem of that name, not of the others.
    """
    from ..planning import registry  # one scan of the installed metadata for every group

    own = _own_node_types()
    found: dict[str, list[Any]] = {}
    for ep in registry.installed_entry_points(NODE_GROUP):
        found.setdefault(ep.name, []).append(ep)
    types: dict[str, type] = {}
    origins: dict[str, str] = {}
    problems: dict[str, str] = {}
    for name, eps in sorted(found.items()):
        where = [
            f"{ep.distribution} {ep.version} ({ep.value})" if ep.distribution else ep.value
            for ep in eps
        ]
        if len(eps) > 1:
            problems[name] = f"registered more than once: {'; '.join(where)}"
            continue
        if name in own or name == "SubTree":
            problems[name] = f"{where[0]} shadows the built-in node type '{name}'"
            continue
        try:
            cls = metadata.EntryPoint(name, eps[0].value, NODE_GROUP).load()
        except Exception as exc:  # a broken plugin must not stop the others
            problems[name] = f"{where[0]} does not import: {type(exc).__name__}: {exc}"
            continue
        if not (isinstance(cls, type) and issubclass(cls, py_trees.behaviour.Behaviour)):
            problems[name] = f"{where[0]} is not a py_trees behaviour class"
            continue
        types[name] = cls
        origins[name] = where[0]
    return PluginNodes(types, origins, problems)


def node_types() -> dict[str, type]:
    """Every node type a tree may name: ours, py_trees' control nodes and plugins'."""
    return _own_node_types() | plugin_nodes().types


def unknown_type_fix(name: str) -> str | None:
    """Why a node type is unknown, when we know better than a did-you-mean."""
    problem = plugin_nodes().problems.get(name)
    if problem:
        return f"the node plugin '{name}' is broken: {problem}"
    if ":" in name or "." in name:
        return (
            "a tree names node types, not modules: install a package that registers the "
            f"class under the entry-point group '{NODE_GROUP}' (see docs/nodes.md)"
        )
    return None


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
