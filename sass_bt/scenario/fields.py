"""Every field of a scenario file, stated once: type, range, default and meaning.

The loader (:mod:`sass_bt.scenario.schema`) reads each value through :func:`check`, so the
table below is what a file is validated against; ``docs/model.md`` and the error messages
quote it. A new field is one more :class:`Field` row (and, if it makes a new section, one
more entry of :data:`SECTIONS`). Composite fields (lists of points, the battery draw, the
task list) are rows too, of type ``list`` or ``dict``; their parts are rows of their own.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable
from typing import Any

from .. import limits
from ..errors import did_you_mean
from ..negotiation import LAWS


@dataclasses.dataclass(frozen=True)
class Field:
    """One field: ``lo``/``hi`` bound numbers (``open`` excludes them), ``choices`` words.

    ``limit``: ``hi`` is a safety limit (:mod:`sass_bt.limits`), not part of the meaning,
    and a value over it says so. ``pattern``: a regular expression that a text value
    matches in full. ``required``: absent is an error. ``nonempty``: an empty list or
    mapping is an error. ``example``: the fix shown for a value of the wrong shape.
    """

    type: type
    default: Any
    doc: str
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple[str, ...] = ()
    limit: bool = False
    pattern: str | None = None
    required: bool = False
    nonempty: bool = False
    example: str = ""

    def range_text(self) -> str:
        """``in (0, 100]``, ``>= 1``: the values the field takes."""
        lo, hi = self.lo, None if self.limit else self.hi
        if lo is not None and hi is not None:
            return f"in {'(' if self.lo_open else '['}{lo:g}, {hi:g}{')' if self.hi_open else ']'}"
        if lo is not None:
            return f"{'>' if self.lo_open else '>='} {lo:g}"
        if hi is not None:
            return f"{'<' if self.hi_open else '<='} {hi:g}"
        return "of any size"


def _num(
    default: Any,
    doc: str,
    *,
    lo: float | None = 0.0,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    integer: bool = False,
    positive: bool = False,
) -> Field:
    if positive:
        lo, lo_open = 0.0, True
    return Field(int if integer else float, default, doc, lo, hi, lo_open, hi_open)


#: Dotted name (``tasks.radius`` for the field of every task) to its row.
SCENARIO: dict[str, Field] = {
    "name": Field(str, None, "shown in summaries; default: the file name"),
    "description": Field(str, "", "free text"),
    "seed": _num(0, "seeds every random draw of the run", integer=True, hi=2**63 - 1),
    "tick_limit": _num(
        5000, "ticks before the run is stopped", lo=1, hi=limits.MAX_TICKS, integer=True
    ),
    "stall_ticks": _num(
        600,
        "end the run as 'stalled' after this many ticks in which nothing advances (0: never)",
        hi=limits.MAX_TICKS,
        integer=True,
    ),
    "law": Field(str, "T+Low_E", "priority law of the negotiation", choices=tuple(LAWS)),
    "task_order": Field(str, None, "re-rank the tasks, e.g. '231' or [2, 3, 1]"),
    "tree": Field(str, "trees/sass.yaml", "tree file, relative to the scenario or the project"),
    "planners": Field(dict, {}, "kind: planner id (sass planners list)"),
    "planner_params": Field(dict, {}, "kind: {parameter: value}"),
    "world": Field(dict, {}, "the canvas"),
    "world.width": _num(1500.0, "canvas width (px)", hi=limits.MAX_CANVAS, positive=True),
    "world.height": _num(900.0, "canvas height (px)", hi=limits.MAX_CANVAS, positive=True),
    "world.dt": _num(
        0.1, "seconds one tick stands for (the run summary gives the time)", positive=True
    ),
    "world.formation_gap": _num(
        3.0, "least gap between neighbours on a formation circle (px); wider only where needed"
    ),
    "robots": Field(dict, None, "the fleet"),
    "robots.count": _num(None, "number of robots", lo=1, hi=limits.MAX_ROBOTS, integer=True),
    "robots.positions": Field(list, None, "one [x, y] per robot"),
    "robots.layout": Field(dict, None, "{random: {x: [lo, hi], y: [lo, hi], spacing: s}}"),
    "robots.layout.random.spacing": _num(None, "least distance between robots (px)", positive=True),
    "robots.battery": Field(dict, None, "a list of percentages, or a distribution"),
    "robots.battery.distribution": Field(
        str, "normal", "how batteries are drawn", choices=("normal", "constant")
    ),
    "robots.battery.mean": _num(90.0, "mean of the normal draw (%)", hi=100.0),
    "robots.battery.std": _num(10.0, "std of the normal draw (%)", hi=100.0),
    "robots.battery.min": _num(1.0, "floor of the normal draw (%)", hi=100.0, positive=True),
    "robots.battery.value": _num(100.0, "every battery (%)", hi=100.0, positive=True),
    "robots.radius": _num(10.0, "robot disc radius (px)", hi=limits.MAX_CANVAS, positive=True),
    "robots.step": _num(
        10.0, "distance per tick at full speed (px)", hi=limits.MAX_CANVAS, positive=True
    ),
    "robots.comm_range": _num(None, "radio range (px); overrides comm.range", positive=True),
    "robots.capabilities": Field(list, None, "one list of capability names per robot"),
    "tasks": Field(list, None, "the tasks"),
    "tasks.id": _num(None, "task id (default: its place in the list)", lo=1, integer=True),
    "tasks.center": Field(list, None, "[x, y] on the canvas"),
    "tasks.radius": _num(100.0, "task disc radius (px)", hi=limits.MAX_CANVAS, positive=True),
    "tasks.duration": _num(
        100, "ticks the task takes once staffed", hi=limits.MAX_TICKS, integer=True
    ),
    "tasks.min_robots": _num(1, "robots the task needs", lo=1, integer=True),
    "tasks.priority": _num(None, "lower = more urgent (default: the id)", integer=True),
    "tasks.capabilities": Field(list, [], "capabilities every robot on it needs"),
    "tasks.release": Field(dict, {"tick": 0}, "{tick: N} or {after: TASK_ID}"),
    "tasks.release.tick": _num(None, "tick the task appears", hi=limits.MAX_TICKS, integer=True),
    "tasks.release.after": _num(None, "appears when this task is done", lo=1, integer=True),
    "energy": Field(dict, {}, "battery percent costs and charging"),
    "energy.move": _num(0.1, "% per tick moving a full step", hi=100.0),
    "energy.idle": _num(0.04, "% per tick standing", hi=100.0),
    "energy.comm_round": _num(0.01, "% per communication round", hi=100.0),
    "energy.performing": _num(0.0, "% per tick seated performing a task", hi=100.0),
    "energy.critical": _num(0.0, "at or below: stop working, recharge (%)", hi=100.0),
    "energy.resume": _num(90.0, "back to work at this battery (%)", hi=100.0),
    "energy.charge_rate": _num(0.5, "% per tick at a charger", hi=100.0),
    "comm": Field(dict, {}, "the radio"),
    "comm.range": _num(1500.0, "radio range (px)", positive=True),
    "comm.loss": _num(0.0, "probability a message is lost", hi=1.0, hi_open=True),
    "comm.max_rounds": _num(50, "rounds of one exchange", lo=1, hi=100_000, integer=True),
    "comm.patience": _num(3, "quiet rounds before an exchange ends", lo=1, integer=True),
    "comm.heartbeat_timeout": _num(3, "missed heartbeats before a loss is noticed", integer=True),
    "negotiation": Field(dict, {}, "the deliberation"),
    "negotiation.battery_resolution": _num(1.0, "battery % the laws round to"),
    "negotiation.rounds_per_tick": _num(16, "deliberation rounds per tick", lo=2, integer=True),
    "negotiation.stall_patience": _num(
        20, "ticks without progress before replanning", integer=True
    ),
    "negotiation.sort": Field(
        str,
        "stepwise",
        "joint: the law is one sort key; stepwise: a key per conflict",
        choices=("stepwise", "joint"),
    ),
    "negotiation.routing_round": Field(
        str,
        "local",
        "broadcast: the authors' routing round for every robot with a goal",
        choices=("local", "broadcast"),
    ),
    "failures": Field(list, [], "[{robot: id, tick: N}]"),
    "failures.robot": _num(None, "robot id (1-based)", lo=1, integer=True),
    "failures.tick": _num(None, "tick the robot fails", hi=limits.MAX_TICKS, integer=True),
    "chargers": Field(list, [], "[{position: [x, y], radius: r}]"),
    "chargers.position": Field(list, None, "[x, y] on the canvas"),
    "chargers.radius": _num(40.0, "charger disc radius (px)", hi=limits.MAX_CANVAS, positive=True),
}


Table = dict[str, Field]


def section(prefix: str, table: Table = SCENARIO) -> tuple[str, ...]:
    """The field names directly under ``prefix`` (``""`` for the top level)."""
    depth = prefix.count(".") + 1 if prefix else 0
    head = f"{prefix}." if prefix else ""
    return tuple(
        name[len(head) :] for name in table if name.startswith(head) and name.count(".") == depth
    )


Fail = Callable[[str, str], Exception]


def check(name: str, value: Any, fail: Fail, table: Table = SCENARIO) -> Any:
    """``value`` checked against the row ``name`` of ``table`` (absent: its default);
    numbers converted. The one checker of every file kind's field table.

    Words where numbers belong, NaN, infinities and out-of-range values are ``fail(problem,
    fix)``; the type is checked before anything is converted."""
    spec = table[name]
    if value is None:
        if spec.required:
            return _missing(spec, fail)
        return spec.default
    if spec.type in (int, float):
        return _number(spec, value, fail)
    if spec.type is str:
        if spec.choices:
            if not isinstance(value, str) or value not in spec.choices:
                raise fail(f"unknown value {value!r}", did_you_mean(str(value), spec.choices))
            return value
        if spec.pattern is not None:
            if not isinstance(value, str) or re.fullmatch(spec.pattern, value) is None:
                raise fail(f"bad value {value!r}", spec.example or spec.doc)
            return value
        if isinstance(value, (dict, list)):
            raise fail(f"expected text, got {type(value).__name__}", "write a plain value")
        return str(value)
    want = "a mapping" if spec.type is dict else "a list"
    if not isinstance(value, spec.type):
        raise fail(f"expected {want}, got {type(value).__name__}", spec.example or spec.doc)
    if spec.nonempty and not value:
        raise fail(f"expected a non-empty {want[2:]}", spec.example or spec.doc)
    return value


def _missing(spec: Field, fail: Fail) -> Any:
    if spec.type in (int, float):
        kind = "an integer" if spec.type is int else "a number"
        raise fail(f"expected {kind} {spec.range_text()}, got nothing", spec.example or spec.doc)
    raise fail("missing", spec.example or spec.doc)


def _number(spec: Field, value: Any, fail: Fail) -> Any:
    integer = spec.type is int
    kind = "an integer" if integer else "a number"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(f"expected {kind}, got {value!r}", f"write {kind}")
    if integer and not isinstance(value, int):
        if not (math.isfinite(value) and value == int(value)):
            raise fail(f"expected {kind}, got {value!r}", f"write {kind}")
        raise fail(f"expected {kind}, got {value!r}", f"write {int(value)}")
    if not math.isfinite(value):
        raise fail(f"{value!r} is not a finite number", f"use a value {spec.range_text()}")
    lo, hi = spec.lo, spec.hi
    bad_lo = lo is not None and (value <= lo if spec.lo_open else value < lo)
    bad_hi = hi is not None and (value >= hi if spec.hi_open else value > hi)
    if bad_hi and spec.limit and not bad_lo:
        raise fail(f"{value!r} is over the limit", f"the limit is {hi:g}")
    if bad_lo or bad_hi:
        raise fail(f"{value!r} is out of range", f"use a value {spec.range_text()}")
    return int(value) if integer else float(value)


def number(
    value: Any,
    fail: Fail,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    integer: bool = False,
) -> Any:
    """A number outside the table (a computed bound, e.g. ``failures.robot <= count``)."""
    spec = Field(int if integer else float, None, "", lo, hi, lo_open)
    return _number(spec, value, fail)
