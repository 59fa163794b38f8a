"""The per-tick trace: every robot's position, battery and stage at the end of every tick.

Written as ``trace.csv`` with one row per (tick, robot)::

    tick,robot,x,y,battery,stage,task,alive

``x``/``y`` in canvas units (y grows downwards), ``battery`` in percent, floats written
with ``repr`` so that the file round-trips bit for bit.
"""

from __future__ import annotations

import csv
import hashlib
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .world import World

HEADER = ("tick", "robot", "x", "y", "battery", "stage", "task", "alive")


class Trace:
    def __init__(self, n: int) -> None:
        self.n = n
        self.ticks: list[int] = []
        self.positions: list[np.ndarray] = []
        self.batteries: list[np.ndarray] = []
        self.stages: list[list[str]] = []
        self.tasks: list[np.ndarray] = []
        self.alive: list[np.ndarray] = []

    def record(self, world: World, stages: list[str]) -> None:
        self.ticks.append(world.tick)
        self.positions.append(world.position.copy())
        self.batteries.append(world.battery.copy())
        self.stages.append(stages)
        self.tasks.append(world.assigned.copy())
        self.alive.append(world.alive.copy())

    def position_array(self) -> np.ndarray:
        """(ticks, robots, 2)."""
        return np.array(self.positions) if self.positions else np.zeros((0, self.n, 2))

    def write_csv(self, path: str | Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            out = csv.writer(fh)
            out.writerow(HEADER)
            for i, tick in enumerate(self.ticks):
                pos, bat, stg = self.positions[i], self.batteries[i], self.stages[i]
                task, alive = self.tasks[i], self.alive[i]
                for k in range(self.n):
                    out.writerow(
                        (
                            tick,
                            k + 1,
                            repr(float(pos[k, 0])),
                            repr(float(pos[k, 1])),
                            repr(float(bat[k])),
                            stg[k],
                            int(task[k]),
                            int(alive[k]),
                        )
                    )

    def digest(self) -> str:
        """SHA-256 of the numeric trace: equal digests mean bit-identical runs."""
        h = hashlib.sha256()
        for i in range(len(self.ticks)):
            h.update(self.positions[i].tobytes())
            h.update(self.batteries[i].tobytes())
            h.update(self.tasks[i].tobytes())
            h.update(",".join(self.stages[i]).encode())
        return h.hexdigest()
