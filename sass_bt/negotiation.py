"""Negotiation (Alg. 2) and agreement (Alg. 3): priority laws, queues and their comparison.

A law is the robot's hierarchical needs order queue ``q_n``: a list of sort keys, most
important first. Alg. 2 sorts the unsorted queue with ``q_n.first`` and, on every conflict,
again with one more key (``q_n.next``). The last key is the robot id, so once every key is
in use, robots holding the same data always agree.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from .planning import RobotInfo

SortKey = Callable[[RobotInfo], Any]


def _battery(resolution: float) -> Callable[[float], float]:
    if resolution <= 0:
        return lambda b: b
    return lambda b: float(int(b // resolution)) * resolution


def law_keys(
    law: str,
    *,
    task_rank: Mapping[int, int],
    battery_resolution: float,
    stall_patience: int = 0,
) -> list[SortKey]:
    """The needs-order keys of ``law``: basic need (energy), teaming need (task priority).

    With ``stall_patience`` > 0 the basic need also covers time: a robot held still short of
    its goal for that many ticks goes ahead of every robot that was not (longest first),
    whatever the law, so that no set waits on the same head for ever.
    """
    gauge = _battery(battery_resolution)
    last = len(task_rank) + 1

    def task(r: RobotInfo) -> float:
        return float(task_rank.get(r.task, last)) if r.task is not None else float(last)

    def low(r: RobotInfo) -> float:
        return gauge(r.battery)

    def high(r: RobotInfo) -> float:
        return -gauge(r.battery)

    def ident(r: RobotInfo) -> float:
        return float(r.id)

    table: dict[str, list[SortKey]] = {
        "Low_E": [low, ident],
        "High_E": [high, ident],
        "T+Low_E": [task, low, ident],
        "T+High_E": [task, high, ident],
        "ID": [ident],
    }
    keys = table[law]
    if stall_patience > 0:
        first = keys[0]

        def first_with_time(r: RobotInfo) -> Any:
            late = -float(r.stalled) if r.stalled >= stall_patience else 0.0
            return (late, first(r))

        keys = [first_with_time, *keys[1:]]
    return keys


LAWS = ("Low_E", "High_E", "T+Low_E", "T+High_E", "ID")


def sort_queue(
    unsorted: Sequence[RobotInfo], keys: Sequence[SortKey], level: int
) -> tuple[RobotInfo, ...]:
    """Stable sort of the robot's unsorted queue with the first ``level + 1`` keys.

    Robots that tie on the keys in use keep the order in which this robot lists them (itself
    first, then the others by id), which differs from robot to robot: that is what makes an
    under-specified sort a conflict for the agreement to find.
    """
    used = keys[: level + 1]
    return tuple(sorted(unsorted, key=lambda r: tuple(k(r) for k in used)))


def agreement(own: object, received: Sequence[object]) -> int:
    """Alg. 3: the number of received queues/plans that differ from the robot's own.

    Zero means "end": execute the atomic operation. Anything else is a conflict.
    """
    return sum(1 for item in received if item != own)


def task_ranks(priorities: Mapping[int, int]) -> dict[int, int]:
    """Rank of each task id (1 = most urgent) from its priority number, ties by id."""
    order = sorted(priorities, key=lambda tid: (priorities[tid], tid))
    return {tid: k + 1 for k, tid in enumerate(order)}
