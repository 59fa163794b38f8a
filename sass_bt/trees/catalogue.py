"""The catalogue of node types: kind, ports, parameters and descriptions.

Read from the node classes themselves (py_trees ``PortsMixin`` declarations and
``DESCRIPTION``), so ``sass nodes``, the BehaviorTree.CPP TreeNodesModel and the docs never
disagree with what the loader accepts.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from py_trees.ports import PortInformation

from . import model

KINDS = ("action", "condition", "control", "decorator")

_CONTROL_DESCRIPTIONS = {
    "Sequence": "Ticks its children in order until one fails or runs. memory: true resumes "
    "at the running child (BT.CPP Sequence); false starts again from the first child every "
    "tick (BT.CPP ReactiveSequence).",
    "Selector": "Ticks its children in order until one succeeds or runs. memory: true resumes "
    "at the running child (BT.CPP Fallback); false starts again from the first child every "
    "tick (BT.CPP ReactiveFallback).",
    "Parallel": "Ticks every child each tick. policy SuccessOnAll (default) or SuccessOnOne; "
    "any failure fails it.",
    "Retry": "Ticks its child again after a failure, up to num_failures failures in all "
    "(BT.CPP RetryUntilSuccessful num_attempts).",
    "Repeat": "Ticks its child again after a success until it succeeded num_success times "
    "(-1: for ever); a failure fails it (BT.CPP Repeat num_cycles).",
    "Inverter": "Swaps SUCCESS and FAILURE of its child.",
    "SuccessIsRunning": "Reports a success of its child as RUNNING, so it is ticked again "
    "(BT.CPP KeepRunningUntilFailure).",
    "FailureIsSuccess": "Reports a failure of its child as SUCCESS (BT.CPP ForceSuccess).",
    "FailureIsRunning": "Reports a failure of its child as RUNNING.",
    "RunningIsFailure": "Reports a RUNNING child as FAILURE.",
}


@dataclasses.dataclass(frozen=True)
class PortDoc:
    name: str
    direction: str
    """``input`` or ``output``."""
    type: str
    default: Any
    """The declared default, or ``None``."""
    required: bool
    description: str


@dataclasses.dataclass(frozen=True)
class ParamDoc:
    name: str
    type: str
    required: bool


@dataclasses.dataclass(frozen=True)
class NodeTypeDoc:
    name: str
    kind: str
    description: str
    ports: tuple[PortDoc, ...]
    params: tuple[ParamDoc, ...]
    module: str
    planner_kind: str | None = None
    origin: str = ""
    """For a plugin's node type: the distribution and entry point it comes from."""

    def port(self, name: str) -> PortDoc | None:
        for p in self.ports:
            if p.name == name:
                return p
        return None


def type_name(t: Any) -> str:
    """A port type as tools show it: ``int``, ``tuple``, ``RobotInfo``."""
    return getattr(t, "__name__", None) or str(t).replace("typing.", "")


def format_literal(value: Any) -> str:
    """A literal as XML and diagrams write it (BT.CPP spelling of booleans)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def kind_of(name: str, cls: Any) -> str:
    if model.is_composite(cls):
        return "control"
    if model.is_decorator(cls):
        return "decorator"
    if name.startswith(("Is", "Has")) or name == "ScriptCondition":
        return "condition"
    return "action"


def describe(name: str, cls: Any) -> NodeTypeDoc:
    ports: list[PortDoc] = []
    if model.is_ports_class(cls):
        for direction, table in (("input", cls.INPUT_PORTS), ("output", cls.OUTPUT_PORTS)):
            for pname, info in table.items():
                assert isinstance(info, PortInformation)
                ports.append(
                    PortDoc(
                        name=pname,
                        direction=direction,
                        type=type_name(info.data_type),
                        default=info.default_value,
                        required=direction == "input" and info.required and not info.has_default,
                        description=info.description,
                    )
                )
    params = tuple(
        ParamDoc(p, t.__name__, p in model.REQUIRED_PARAMS.get(name, ()))
        for p, t in model.CONTROL_PARAMS.get(name, {}).items()
    )
    text = getattr(cls, "DESCRIPTION", "") or _CONTROL_DESCRIPTIONS.get(name, "")
    if not text:
        doc = (cls.__doc__ or "").strip()
        text = doc.splitlines()[0] if doc else ""
    return NodeTypeDoc(
        name=name,
        kind=kind_of(name, cls),
        description=text,
        ports=tuple(ports),
        params=params,
        module=cls.__module__,
        planner_kind=model.planner_kind(name, cls)
        if any(p.name == "planner" for p in ports)
        else None,
        origin=model.plugin_nodes().origins.get(name, ""),
    )


def planner_ids(kind: str) -> list[str]:
    from ..errors import SassError
    from ..planning import registry

    try:
        return sorted(registry.available(kind))
    except SassError:
        return []


def catalogue() -> dict[str, NodeTypeDoc]:
    """Every node type a tree file may name, by name (sorted), plus ``SubTree``."""
    types = model.node_types()
    return {name: describe(name, types[name]) for name in sorted(types)}


def _default_cell(value: Any) -> str:
    if value is None:
        return ""
    text = format_literal(value)
    return f"default {text}" if text and " " not in text else f"default {text!r}"


def format_catalogue(entries: dict[str, NodeTypeDoc]) -> str:
    """The text ``sass nodes`` prints."""
    out: list[str] = []
    for doc in entries.values():
        out.append(f"{doc.name}  ({doc.kind})")
        if doc.origin:
            out.append(f"    from {doc.origin}")
        if doc.description:
            out.append(f"    {doc.description}")
        rows = [
            (
                "in" if p.direction == "input" else "out",
                p.name,
                p.type,
                "required" if p.required else _default_cell(p.default),
                p.description,
            )
            for p in doc.ports
        ]
        rows += [
            ("param", p.name, p.type, "required" if p.required else "", "") for p in doc.params
        ]
        if rows:
            widths = [max(len(r[i]) for r in rows) for i in range(4)]
            for r in rows:
                cells = [r[i].ljust(widths[i]) for i in range(4)]
                out.append(("    " + "  ".join(cells) + "  " + r[4]).rstrip())
        if doc.planner_kind:
            ids = ", ".join(planner_ids(doc.planner_kind)) or "none installed"
            out.append(f"    {doc.planner_kind} planner ids for 'planner': {ids}")
        out.append("")
    out.append("SubTree  (subtree)")
    out.append(
        "    Runs the tree named by 'tree' in its own namespace; 'remap' binds its ports to "
        "keys or literals."
    )
    problems = model.plugin_nodes().problems
    if problems:
        out.append("")
        out.append(f"Broken node plugins (entry-point group {model.NODE_GROUP}):")
        out += [f"    {name}: {problem}" for name, problem in problems.items()]
    return "\n".join(out) + "\n"
