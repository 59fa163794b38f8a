"""The metrics a trial can keep: named scalars read from a run summary (``sass_bt.sim.summary``).

Most are fields of the summary, named by their dotted path. A few are derived, for the
paper's figures: the energy without the negotiation (communication) cost, the share of
communication energy, and communication energy per task.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from typing import Any

Value = int | float | str


@dataclasses.dataclass(frozen=True)
class Metric:
    name: str
    description: str
    unit: str
    read: Callable[[Mapping[str, Any]], Value]


def _field(path: str, cast: Callable[[Any], Value] = float) -> Callable[[Mapping[str, Any]], Value]:
    keys = path.split(".")

    def read(summary: Mapping[str, Any]) -> Value:
        node: Any = summary
        for key in keys:
            node = node[key]
        return cast(node)

    return read


def _ratio(num: str, den: str) -> Callable[[Mapping[str, Any]], Value]:
    top, bottom = _field(num), _field(den)

    def read(summary: Mapping[str, Any]) -> Value:
        d = float(bottom(summary))
        return float(top(summary)) / d if d > 0 else 0.0

    return read


def _without_communication(summary: Mapping[str, Any]) -> Value:
    e = summary["energy"]
    return float(e["total"]) - float(e["communication"])


_COUNTS = (
    ("ticks", "ticks simulated", "ticks"),
    ("tasks_completed", "tasks completed", "tasks"),
    ("tasks_total", "tasks in the scenario", "tasks"),
    ("conflicts.selection", "selection conflicts (disagreeing queues or plans)", "conflicts"),
    ("conflicts.formation", "formation conflicts (disagreeing queues or plans)", "conflicts"),
    ("conflicts.formation_contested", "formation vertices claimed by a robot ahead", "conflicts"),
    ("conflicts.routing", "routing conflicts (disagreeing queues)", "conflicts"),
    ("conflicts.routing_pairs", "potential collisions detected by routing", "conflicts"),
    ("conflicts.total", "all conflicts", "conflicts"),
    (
        "conflicts.paper",
        "conflicts, the paper's measure: robot-ticks held still short of the goal",
        "robot-ticks",
    ),
    ("routing_waits", "robot-ticks held still by routing (the authors' count)", "robot-ticks"),
    ("safety_holds", "safety stops", "robot-ticks"),
    ("routing_passes", "routing turns passed on by a first robot already at its goal", "count"),
    ("routing_fallbacks", "routing moves made by the planner's documented fallback rule", "moves"),
    ("unresolved.selection", "selection negotiations that ended without agreement", "count"),
    ("unresolved.formation", "formation negotiations that ended without agreement", "count"),
    ("unresolved.routing", "routing negotiations that ended without agreement", "count"),
    ("comm.exchanges", "DCM exchanges", "count"),
    ("comm.rounds", "DCM rounds", "rounds"),
    ("comm.robot_rounds", "communication rounds summed over robots", "rounds"),
    (
        "comm.routing_exchanges",
        "routing-round exchanges charged (the authors' 3 + 5 per round), summed over robots",
        "exchanges",
    ),
    ("comm.messages", "messages sent", "messages"),
    ("comm.lost", "messages lost", "messages"),
    ("comm.retried", "messages resent", "messages"),
)

_REALS = (
    ("energy.moving", "energy spent moving, all robots", "battery %"),
    ("energy.idle", "energy spent standing without a goal, all robots", "battery %"),
    ("energy.held", "energy spent held still short of the goal, all robots", "battery %"),
    ("energy.performing", "energy spent seated performing the task, all robots", "battery %"),
    ("energy.communication", "energy spent communicating (negotiation), all robots", "battery %"),
    ("energy.total", "energy consumed, all robots", "battery %"),
    ("consumed.max", "energy consumed by the robot that consumed most", "battery %"),
    ("consumed.min", "energy consumed by the robot that consumed least", "battery %"),
    ("consumed.mean", "energy consumed per robot, mean", "battery %"),
    ("distance.total", "distance travelled, all robots", "px"),
    ("formation_distance.planned", "planned distance to the formation vertices", "px"),
    ("formation_distance.optimal", "optimal (Hungarian) distance to the same vertices", "px"),
    ("formation_distance.ratio", "planned / optimal formation distance", "ratio"),
    ("battery.max", "battery left at the end, highest", "battery %"),
    ("battery.min", "battery left at the end, lowest", "battery %"),
    ("battery.mean", "battery left at the end, mean", "battery %"),
)

METRICS: dict[str, Metric] = {
    m.name: m
    for m in (
        *(Metric(n, d, u, _field(n, int)) for n, d, u in _COUNTS),
        *(Metric(n, d, u, _field(n)) for n, d, u in _REALS),
        Metric(
            "energy.without_communication",
            "energy consumed without the negotiation (communication) cost",
            "battery %",
            _without_communication,
        ),
        Metric(
            "energy.communication_share",
            "communication energy / energy consumed",
            "fraction",
            _ratio("energy.communication", "energy.total"),
        ),
        Metric(
            "energy.communication_per_task",
            "communication energy per task",
            "battery %",
            _ratio("energy.communication", "tasks_total"),
        ),
        Metric(
            "energy.communication_to_moving",
            "communication energy / moving energy",
            "ratio",
            _ratio("energy.communication", "energy.moving"),
        ),
        Metric("deaths", "robots whose battery ran out", "robots", lambda s: len(s["deaths"])),
        Metric("trace_sha256", "digest of the run's trace", "", _field("trace_sha256", str)),
    )
}


def measure(summary: Mapping[str, Any], names: tuple[str, ...]) -> dict[str, Value]:
    """The kept metrics of one run, in the order they are named."""
    return {name: METRICS[name].read(summary) for name in names}
