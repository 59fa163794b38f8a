"""The simulator's side of :class:`~sass_bt.behaviours.protocol.RobotProtocol`.

A robot's tree gets this object through ``tree.setup(robot=...)`` (the py_trees way to
hand a node its hardware) and never touches the world or another robot directly. What
the tree tells the world back it writes to its robot ports, which the simulator reads.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any, Protocol

import numpy as np

from ..behaviours.protocol import Delivery
from ..comm.radio import Medium
from ..negotiation import SortKey, law_keys, plan_digest
from ..planning.api import Point, RobotInfo, TaskInfo
from ..scenario.schema import Scenario
from .metrics import Metrics
from .world import World


class Host(Protocol):
    """The simulator's services a robot handle uses (a :class:`~.simulation.Simulation`)."""

    scenario: Scenario
    world: World
    medium: Medium
    metrics: Metrics
    epoch: int
    task_rank: dict[int, int]
    commands: np.ndarray
    plan_of: dict[int, int]

    def task_infos(self) -> tuple[TaskInfo, ...]: ...

    def clearance(self, k: int) -> tuple[float, np.ndarray]: ...

    def static_near(
        self, points: tuple[Point, ...], reach: float, exclude: int = -1
    ) -> tuple[tuple[float, float, float], ...]: ...

    def wrecks(self) -> tuple[Point, ...]: ...

    def bump_epoch(self, reason: str) -> None: ...

    def call_planner(self, kind: str, request: Hashable, planner: str = "") -> Any: ...

    def shared(self, key: Hashable, compute: Callable[[], Any]) -> Any: ...


class RobotInterface:
    """Robot ``index`` (id ``index + 1``) as its own tree sees it."""

    def __init__(self, sim: Host, index: int) -> None:
        self._sim = sim
        self.index = index
        self.id = index + 1
        self.wants_round = False
        self.asleep = False
        self.slept_epoch = -1
        # A robot's disc and step are its own for the whole run: read once, not per call.
        self._radius = float(sim.world.radius[index])
        self._step = float(sim.world.step_length[index])
        self._routing_round = sim.scenario.negotiation.routing_round

    # -------------------------------------------------------------- perception

    def sense(self, task: int = 0) -> RobotInfo:
        w = self._sim.world
        k = self.index
        pos = w.position[k]
        return RobotInfo(
            id=self.id,
            position=(float(pos[0]), float(pos[1])),
            battery=float(w.battery[k]),
            capabilities=w.capabilities[k],
            task=task or None,
            radius=float(w.radius[k]),
            stalled=int(w.stalled[k]),
        )

    @property
    def position(self) -> np.ndarray:
        return self._sim.world.position[self.index]

    @property
    def battery(self) -> float:
        return float(self._sim.world.battery[self.index])

    @property
    def step_length(self) -> float:
        return self._step

    @property
    def radius(self) -> float:
        return self._radius

    @property
    def capabilities(self) -> frozenset[str]:
        return self._sim.world.capabilities[self.index]

    def released_tasks(self) -> tuple[TaskInfo, ...]:
        """Tasks announced and not yet finished, most urgent first."""
        return self._sim.task_infos()

    def now(self) -> int:
        """The simulator's tick: a robot perceives once per tick."""
        return self._sim.world.tick

    def epoch(self) -> int:
        """Changes whenever the set of tasks or of live robots this robot knows changes."""
        return self._sim.epoch

    def nearest_clearance(self) -> tuple[float, np.ndarray]:
        """Gap to the nearest other disc (negative = overlap) and the direction away from it."""
        return self._sim.clearance(self.index)

    def static_neighbours(self, reach: float) -> tuple[tuple[float, float, float], ...]:
        """Discs within ``reach`` that are not routing this tick (seen by the robot's sensors)."""
        here = self._sim.world.position[self.index]
        return self._sim.static_near(((float(here[0]), float(here[1])),), reach, self.index)

    def wrecks(self) -> tuple[tuple[float, float], ...]:
        """Where the robots this robot knows to be dead stand (their last heartbeats)."""
        return self._sim.wrecks()

    def static_near(
        self, points: tuple[Point, ...], reach: float
    ) -> tuple[tuple[float, float, float], ...]:
        """Discs within ``reach`` of any of ``points`` that are not routing this tick
        (this robot's own disc excluded)."""
        return self._sim.static_near(points, reach, exclude=self.index)

    @property
    def formation_gap(self) -> float:
        """Free robot radii kept between seated neighbours (the circle is widened for it)."""
        return self._sim.scenario.formation_gap

    @property
    def routing_round(self) -> str:
        """``broadcast`` (the authors' routing round) or ``local`` (proposals within reach)."""
        return self._routing_round

    def priority_keys(self) -> list[SortKey]:
        sc = self._sim.scenario
        return law_keys(
            sc.law,
            task_rank=self._sim.task_rank,
            battery_resolution=sc.negotiation.battery_resolution,
            stall_patience=sc.negotiation.stall_patience,
            joint=sc.negotiation.sort == "joint",
        )

    # -------------------------------------------------------------- radio

    def post(self, topic: str, datum: Any, *, reach: float | None = None) -> None:
        self._sim.medium.post(self.index, topic, datum, reach=reach)

    def take(self, topic: str) -> Delivery | None:
        return self._sim.medium.take(self.index, topic)

    def request_round(self) -> None:
        """Ask to be ticked again in this tick's next deliberation round."""
        self.wants_round = True

    @property
    def energy_policy(self) -> tuple[float, float]:
        """The scenario's (critical, resume) battery levels of the basic need."""
        e = self._sim.scenario.energy
        return e.critical, e.resume

    def chargers(self) -> tuple[tuple[float, float, float], ...]:
        """Charging stations as (x, y, radius)."""
        return tuple((c.position[0], c.position[1], c.radius) for c in self._sim.scenario.chargers)

    def charge(self) -> None:
        """Draw power this tick (only works standing still inside a charger)."""
        w = self._sim.world
        pos = w.position[self.index]
        for x, y, r in self.chargers():
            if (pos[0] - x) ** 2 + (pos[1] - y) ** 2 <= r * r:
                w.charging[self.index] = True
                return

    def sleep(self) -> None:
        """Nothing will change for this robot until the epoch or a need does: stop ticking
        it until then (event-driven ticking; it keeps paying for standing still)."""
        self.asleep = True
        self.slept_epoch = self._sim.epoch

    def request_replan(self, reason: str = "") -> None:
        """Announce that this robot's assignment no longer holds (a new epoch for all)."""
        self._sim.bump_epoch(reason=reason or f"robot {self.id} released its task")

    # -------------------------------------------------------------- planning

    def plan(self, kind: str, request: Hashable, planner: str = "") -> Any:
        """Call this robot's planner of ``kind`` (pure, so equal requests share one answer)."""
        return self._sim.call_planner(kind, request, planner)

    def shared(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        """A pure computation over data this robot holds; robots holding the same data
        would compute the same, so the simulator computes it once per tick."""
        return self._sim.shared(key, compute)

    # -------------------------------------------------------------- actuation

    def command(self, step: Point) -> None:
        self._sim.commands[self.index] = step

    def adopt_plan(self, plan: Hashable) -> None:
        """Record which selection plan this robot acts on (to reconcile partitions)."""
        # A group acts on one plan object: digest it once per tick, not once per member.
        digest, _ = self._sim.shared(("plan-digest", id(plan)), lambda: (plan_digest(plan), plan))
        self._sim.plan_of[self.index] = digest

    def set_assignment(self, task: int, goal: Point | None) -> None:
        w = self._sim.world
        w.assigned[self.index] = task
        w.goal[self.index] = goal if goal is not None else (np.nan, np.nan)

    # -------------------------------------------------------------- measurement

    def report(self, event: str, key: Hashable = None, count: int = 1) -> None:
        self._sim.metrics.report(event, key, count, robot=self.id)
