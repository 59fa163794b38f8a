"""The run's timeline: the scene, the fleet's energy books and every counted event, per tick.

The trace holds each robot's position, battery and stage; a replay also needs the canvas and
the tasks (the scene), how the fleet's energy splits into the ledger's categories over time,
and which robot reported which conflict or wait when. A :class:`TimelineRecorder` observes a
:class:`~sass_bt.sim.simulation.Simulation` and writes ``timeline.json.gz``::

    {"format": 1,
     "scene": {"name", "law", "seed", "width", "height", "dt", "tasks": [...], ...},
     "energy": {"categories": ["move", "idle", "comm", "charged"],
                "ticks": [0, 1, ...], "cumulative": [[fleet sum per category], ...]},
     "events": {"names": ["conflict.routing", ...], "rows": [[tick, name, robot, count]]}}

Energy categories are the ledger's float books (whatever they are: a ledger that splits idle
into held and performing is read as it stands), fleet sums, cumulative, in battery percent.
"""

from __future__ import annotations

import dataclasses
import gzip
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import SassError

if TYPE_CHECKING:
    from ..scenario.schema import Scenario
    from ..sim.simulation import Simulation

FILE_NAME = "timeline.json.gz"
FORMAT = 1
# Ledger books that are not energy spent or gained.
_NOT_ENERGY = frozenset({"distance", "comm_rounds"})


def scene(scenario: Scenario) -> dict[str, Any]:
    """What a picture of the run needs from the scenario: canvas, tasks, chargers, robots."""
    return {
        "name": scenario.name,
        "law": scenario.law,
        "seed": scenario.seed,
        "width": float(scenario.width),
        "height": float(scenario.height),
        "dt": float(scenario.dt),
        "planners": dict(scenario.planners),
        "robots": {
            "count": int(scenario.n_robots),
            "radius": [float(r) for r in scenario.radius.tolist()],
            "start": [[float(x), float(y)] for x, y in scenario.positions.tolist()],
        },
        "tasks": [
            {
                "id": t.id,
                "center": [float(t.center[0]), float(t.center[1])],
                "radius": float(t.radius),
                "duration": t.duration,
                "min_robots": t.min_robots,
                "priority": t.priority,
                "release_tick": t.release_tick,
                "release_after": t.release_after,
            }
            for t in scenario.tasks
        ],
        "chargers": [
            {"center": [float(c.position[0]), float(c.position[1])], "radius": float(c.radius)}
            for c in scenario.chargers
        ],
    }


def energy_books(ledger: object) -> list[str]:
    """The ledger's energy categories, in its field order."""
    return [
        f.name
        for f in dataclasses.fields(ledger)  # type: ignore[arg-type]
        if f.name not in _NOT_ENERGY
        and np.issubdtype(np.asarray(getattr(ledger, f.name)).dtype, np.floating)
    ]


class TimelineRecorder:
    """Observe a simulation: fleet energy per category and new events, once per tick."""

    def __init__(self, sim: Simulation) -> None:
        self._scene = scene(sim.scenario)
        self.categories = energy_books(sim.world.ledger)
        self.ticks: list[int] = []
        self.cumulative: list[list[float]] = []
        self._sim = sim
        sim.observers.append(self)

    def __call__(self, sim: Simulation) -> None:
        led = sim.world.ledger
        self.ticks.append(int(sim.world.tick))
        self.cumulative.append([float(getattr(led, c).sum()) for c in self.categories])

    def to_json(self) -> dict[str, Any]:
        names: dict[str, int] = {}
        rows = []
        for tick, event, robot, count in self._sim.metrics.log:
            idx = names.setdefault(event, len(names))
            rows.append([int(tick), idx, int(robot), int(count)])
        return {
            "format": FORMAT,
            "scene": self._scene,
            "energy": {
                "categories": self.categories,
                "ticks": self.ticks,
                "cumulative": self.cumulative,
            },
            "events": {"names": list(names), "rows": rows},
        }

    def write(self, path: str | Path) -> Path:
        """Write the timeline as gzip JSON (conventionally ``timeline.json.gz``)."""
        p = Path(path)
        data = json.dumps(self.to_json(), separators=(",", ":")).encode()
        with gzip.open(p, "wb", compresslevel=6) as fh:
            fh.write(data)
        return p


def read_timeline(path: str | Path) -> dict[str, Any]:
    """Read ``timeline.json.gz`` (or the one in a run directory)."""
    p = Path(path)
    if p.is_dir():
        p = p / FILE_NAME
    try:
        with gzip.open(p, "rb") as fh:
            data = json.loads(fh.read().decode())
    except FileNotFoundError:
        raise SassError(
            "no timeline", file=str(p), fix="re-run with `sass run SCENARIO --out DIR`"
        ) from None
    except (OSError, ValueError) as exc:
        raise SassError(f"not a run timeline: {exc}", file=str(p)) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        fmt = data.get("format") if isinstance(data, dict) else None
        raise SassError(f"unsupported timeline format {fmt!r}", file=str(p))
    for key in ("scene", "energy", "events"):
        if not isinstance(data.get(key), dict):
            raise SassError(f"timeline has no '{key}' section", file=str(p))
    return data
