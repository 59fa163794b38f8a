"""Measurement, kept apart from behaviour: counts of events that robots report."""

from __future__ import annotations

from collections import Counter
from collections.abc import Hashable


class Metrics:
    """Event counts. A keyed event is counted once per (tick, event, key): when every
    member of a group detects the same conflict, it is one conflict."""

    def __init__(self) -> None:
        self.counts: Counter[str] = Counter()
        self.reasons: dict[str, set[str]] = {}
        self._seen: set[tuple[int, str, Hashable]] = set()
        # Every counted event as (tick, event, robot, count), for a timeline of the run.
        self.log: list[tuple[int, str, int, int]] = []
        self.tick = 0

    def new_tick(self, tick: int) -> None:
        self.tick = tick
        self._seen.clear()

    def report(self, event: str, key: Hashable, count: int, *, robot: int) -> None:
        if key is not None:
            mark = (self.tick, event, key)
            if mark in self._seen:
                return
            self._seen.add(mark)
        self.counts[event] += count
        self.log.append((self.tick, event, robot, count))
        if event.startswith("infeasible.") and isinstance(key, str):
            self.reasons.setdefault(event, set()).add(key)
