"""What a robot's tree may ask of its world: the one boundary between behaviours and a world.

Behaviours get an object of this shape through ``tree.setup(robot=...)`` (the py_trees way
to hand a node its hardware). The simulator implements it (:class:`sass_bt.sim.robot.
RobotInterface`); so does a fake robot in the tests, and a robot process of a distributed
runtime. Behaviours import this protocol, the negotiation module and the planner API,
never a simulator.

Four groups of calls, as a robot has them: **sense** (its own state, discs near it, the
tasks it knows), **talk** (post on a topic, take what an exchange delivered), **plan** (call
a planner of a kind), **act** (command a step, take a goal, draw power). State that the
world needs back (what the robot is doing, its active need, the cycle it last offered a
route, its critical battery level) flows through the tree's output ports (see
:data:`sass_bt.behaviours.ports.ROBOT_PORTS`), not through this object.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Hashable
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ..negotiation import SortKey
from ..planning.api import Point, RobotInfo, TaskInfo

Disc = tuple[float, float, float]
"""``(x, y, radius)`` of a disc a robot can see."""


@dataclasses.dataclass(frozen=True)
class Delivery:
    """What one robot holds after an exchange: ``(robot_id, datum)`` pairs, itself first.

    ``group``, when the medium knows it, holds the same pairs in robot-id order, and robots
    that hold the same set share the very same tuple: a computation over what a robot holds
    can then be shared with every robot of its group by the tuple's identity, instead of
    hashing the whole set once per robot (a broadcast at N = 1000 is a million pairs).
    """

    items: tuple[tuple[int, Any], ...]
    complete: bool
    participants: int
    group: tuple[tuple[int, Any], ...] | None = None


@runtime_checkable
class RobotProtocol(Protocol):
    """Robot ``id`` (``index + 1``) as its own tree sees the world."""

    index: int
    id: int

    # ------------------------------------------------------------------ sense
    def sense(self, task: int = 0) -> RobotInfo: ...

    @property
    def position(self) -> np.ndarray: ...

    @property
    def battery(self) -> float: ...

    @property
    def step_length(self) -> float: ...

    @property
    def radius(self) -> float: ...

    @property
    def capabilities(self) -> frozenset[str]: ...

    def released_tasks(self) -> tuple[TaskInfo, ...]:
        """Tasks announced and not yet finished, most urgent first."""
        ...

    def now(self) -> int:
        """The robot's control cycle (the simulator's tick): one perception per cycle."""
        ...

    def epoch(self) -> int:
        """Changes whenever the set of tasks or of live robots this robot knows changes."""
        ...

    def nearest_clearance(self) -> tuple[float, np.ndarray]:
        """Gap to the nearest other disc (negative = overlap) and the direction away from it."""
        ...

    def static_neighbours(self, reach: float) -> tuple[Disc, ...]:
        """Discs within ``reach`` that are not routing this tick."""
        ...

    def static_near(self, points: tuple[Point, ...], reach: float) -> tuple[Disc, ...]:
        """Discs within ``reach`` of any of ``points`` that are not routing (own disc excluded)."""
        ...

    def wrecks(self) -> tuple[Point, ...]:
        """Where the robots this robot knows to be dead stand."""
        ...

    def priority_keys(self) -> list[SortKey]:
        """The negotiation law's sort keys, most important first."""
        ...

    @property
    def energy_policy(self) -> tuple[float, float]:
        """The (critical, resume) battery levels of the basic need."""
        ...

    @property
    def formation_gap(self) -> float:
        """Clearance (px) a formation circle keeps between seated discs (widened if less)."""
        ...

    @property
    def routing_round(self) -> str:
        """``broadcast``: every robot takes part in every routing round (the authors');
        ``local``: proposals go to the robots within collision reach."""
        ...

    def chargers(self) -> tuple[Disc, ...]: ...

    # ------------------------------------------------------------------ talk
    def post(self, topic: str, datum: Any, *, reach: float | None = None) -> None: ...

    def take(self, topic: str) -> Delivery | None: ...

    def request_round(self) -> None:
        """Ask to be ticked again in this tick's next deliberation round."""
        ...

    # ------------------------------------------------------------------ plan
    def plan(self, kind: str, request: Hashable, planner: str = "") -> Any:
        """Call this robot's planner of ``kind`` (pure: equal requests, equal answers)."""
        ...

    def shared(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        """A pure computation over data this robot holds (a world may compute it once)."""
        ...

    # ------------------------------------------------------------------ act
    def command(self, step: Point) -> None: ...

    def set_assignment(self, task: int, goal: Point | None) -> None: ...

    def adopt_plan(self, plan: Hashable) -> None:
        """Record which selection plan this robot acts on (to reconcile partitions)."""
        ...

    def charge(self) -> None:
        """Draw power this tick (works standing still inside a charger)."""
        ...

    def sleep(self) -> None:
        """Nothing changes for this robot until the epoch or a need does: stop ticking it."""
        ...

    def request_replan(self, reason: str = "") -> None:
        """Announce that this robot's assignment no longer holds."""
        ...

    # ------------------------------------------------------------------ measure
    def report(self, event: str, key: Hashable = None, count: int = 1) -> None: ...


__all__ = ["Delivery", "Disc", "RobotProtocol"]
