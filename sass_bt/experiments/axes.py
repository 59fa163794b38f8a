"""The axes an experiment can sweep: each one checks its values and edits a scenario mapping.

An axis works on the plain scenario mapping (the scenario-file schema), before
:func:`sass_bt.scenario.build_scenario` validates it, so every axis value ends up in a
scenario that passed the same checks as a hand-written file. ``set.<field>.<field>`` reaches
any scenario field that has no named axis.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from ..negotiation import LAWS

#: The tree of the paper's "conflict handling" case and of its "no conflict handling" case.
CONFLICT_TREES = {True: "trees/sass.yaml", False: "trees/sass-no-conflict.yaml"}

SET_PREFIX = "set."


class AxisValueError(ValueError):
    """A value an axis cannot take; ``fix`` says what it can."""

    def __init__(self, problem: str, fix: str) -> None:
        super().__init__(problem)
        self.problem = problem
        self.fix = fix


@dataclasses.dataclass(frozen=True)
class Axis:
    name: str
    description: str
    check: Callable[[Any], Any]
    apply: Callable[[dict[str, Any], Any], None]


def _number(lo: float | None = None, hi: float | None = None, *, integer: bool = False) -> Any:
    kind = "an integer" if integer else "a number"

    def check(value: Any) -> Any:
        ok_type = (int,) if integer else (int, float)
        if isinstance(value, bool) or not isinstance(value, ok_type):
            raise AxisValueError(f"expected {kind}, got {value!r}", f"write {kind}")
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            span = " and ".join(
                part
                for part in (
                    f">= {lo}" if lo is not None else "",
                    f"<= {hi}" if hi is not None else "",
                )
                if part
            )
            raise AxisValueError(f"{value!r} is out of range", f"use a value {span}")
        return int(value) if integer else float(value)

    return check


def _choice(known: tuple[str, ...]) -> Callable[[Any], str]:
    from ..errors import did_you_mean

    def check(value: Any) -> str:
        if not isinstance(value, str) or value not in known:
            raise AxisValueError(f"unknown value {value!r}", did_you_mean(str(value), known))
        return value

    return check


def _text(value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise AxisValueError(f"expected a non-empty string, got {value!r}", "write a name")
    return value


def _planner(kind: str) -> Callable[[Any], str]:
    def check(value: Any) -> str:
        from ..errors import SassError
        from ..planning import registry

        name = _text(value)
        try:
            registry.resolve(kind, name)
        except SassError as exc:
            raise AxisValueError(exc.problem, exc.fix or "") from None
        return name

    return check


def _task_order(value: Any) -> str:
    text = str(value) if isinstance(value, int) and not isinstance(value, bool) else value
    if not isinstance(text, str) or not text.isdigit():
        raise AxisValueError(
            f"expected a task order such as '231', got {value!r}",
            "quote it and list every task id once",
        )
    return text


def _flag(value: Any) -> bool:
    if not isinstance(value, bool):
        raise AxisValueError(f"expected true or false, got {value!r}", "write true or false")
    return value


def _section(data: dict[str, Any], key: str) -> dict[str, Any]:
    value = data.get(key)
    if not isinstance(value, dict):
        value = {}
        data[key] = value
    return value


def _set_planner(kind: str) -> Callable[[dict[str, Any], Any], None]:
    def apply(data: dict[str, Any], value: Any) -> None:
        _section(data, "planners")[kind] = value

    return apply


def _set_top(key: str) -> Callable[[dict[str, Any], Any], None]:
    def apply(data: dict[str, Any], value: Any) -> None:
        data[key] = value

    return apply


def _set_tree(data: dict[str, Any], value: bool) -> None:
    data["tree"] = CONFLICT_TREES[value]


def _set_battery(field: str) -> Callable[[dict[str, Any], Any], None]:
    def apply(data: dict[str, Any], value: Any) -> None:
        robots = _section(data, "robots")
        battery = robots.get("battery")
        if not isinstance(battery, dict) or battery.get("distribution", "normal") != "normal":
            battery = {"distribution": "normal", "mean": 90.0, "std": 10.0}
        battery = {**battery, field: value}
        robots["battery"] = battery

    return apply


def _set_loss(data: dict[str, Any], value: float) -> None:
    _section(data, "comm")["loss"] = value


def _set_comm_range(data: dict[str, Any], value: float) -> None:
    robots = _section(data, "robots")
    robots["comm_range"] = value


def _set_robots(data: dict[str, Any], value: int) -> None:
    robots = _section(data, "robots")
    positions = robots.get("positions")
    if isinstance(positions, list):
        if value > len(positions):
            raise AxisValueError(
                f"the scenario lists {len(positions)} robot positions, {value} asked",
                f"use at most {len(positions)}, or a scenario with a random layout",
            )
        robots["positions"] = positions[:value]
    battery = robots.get("battery")
    if isinstance(battery, list):
        robots["battery"] = battery[:value]
    robots["count"] = value


def _set_tasks(data: dict[str, Any], value: int) -> None:
    tasks = data.get("tasks")
    if not isinstance(tasks, list) or value > len(tasks):
        have = len(tasks) if isinstance(tasks, list) else 0
        raise AxisValueError(f"the scenario has {have} tasks, {value} asked", f"use at most {have}")
    data["tasks"] = tasks[:value]


def set_path(data: dict[str, Any], dotted: str, value: Any) -> None:
    """``set.comm.max_rounds: 20`` writes ``data['comm']['max_rounds'] = 20``."""
    keys = dotted.split(".")
    node = data
    for key in keys[:-1]:
        node = _section(node, key)
    node[keys[-1]] = value


# Applied in this order whatever the order in the file: counts before the things that
# depend on them (a task order is a permutation of the tasks that are left).
AXES: dict[str, Axis] = {
    axis.name: axis
    for axis in (
        Axis(
            "scenario",
            "the base scenario file of the cell (path relative to the experiment file or "
            "the project root)",
            _text,
            lambda data, value: None,
        ),
        Axis("robots", "keep the first N robots", _number(1, integer=True), _set_robots),
        Axis("tasks", "keep the first N tasks", _number(1, integer=True), _set_tasks),
        Axis("law", "priority law", _choice(LAWS), _set_top("law")),
        Axis("selection", "selection planner", _planner("selection"), _set_planner("selection")),
        Axis("formation", "formation planner", _planner("formation"), _set_planner("formation")),
        Axis("routing", "routing planner", _planner("routing"), _set_planner("routing")),
        Axis("task_order", "task priority order, e.g. '231'", _task_order, _set_top("task_order")),
        Axis(
            "conflict_handling",
            f"true: {CONFLICT_TREES[True]}, false: {CONFLICT_TREES[False]}",
            _flag,
            _set_tree,
        ),
        Axis("tree", "tree file", _text, _set_top("tree")),
        Axis(
            "battery_mean",
            "mean of the normal battery draw (%)",
            _number(0, 100),
            _set_battery("mean"),
        ),
        Axis("battery_std", "std of the normal battery draw (%)", _number(0), _set_battery("std")),
        Axis("message_loss", "probability that a message is lost", _number(0, 0.99), _set_loss),
        Axis("comm_range", "communication range (px)", _number(0), _set_comm_range),
        Axis(
            "tick_limit",
            "ticks before a run is stopped",
            _number(1, integer=True),
            _set_top("tick_limit"),
        ),
    )
}


def known_axis(name: str) -> bool:
    return name in AXES or (name.startswith(SET_PREFIX) and len(name) > len(SET_PREFIX))


def check_value(name: str, value: Any) -> Any:
    if name in AXES:
        return AXES[name].check(value)
    return value


def apply_axes(data: dict[str, Any], axes: dict[str, Any]) -> None:
    """Edit ``data`` in place: named axes in :data:`AXES` order, then ``set.`` axes."""
    for name, axis in AXES.items():
        if name in axes:
            axis.apply(data, axes[name])
    for name in sorted(a for a in axes if a.startswith(SET_PREFIX)):
        set_path(data, name[len(SET_PREFIX) :], axes[name])
