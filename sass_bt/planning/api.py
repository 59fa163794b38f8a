"""Planner contracts: one ``typing.Protocol`` per atomic operation.

A planner is pure: a frozen request in, a frozen plan (or a typed :class:`Infeasible`) out,
deterministic given the ``numpy.random.Generator`` it is handed. It never sees a blackboard,
the world or a file. Parameters are declared on the class (``PARAMETERS``) and passed to
``__init__`` as keyword arguments, which only stores them.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

Point = tuple[float, float]


@dataclasses.dataclass(frozen=True)
class Parameter:
    """A planner parameter as tools list it and scenario files set it."""

    name: str
    type: type
    default: Any
    description: str

    @property
    def type_name(self) -> str:
        """``float``, or ``float or None`` when ``None`` is the default."""
        name = getattr(self.type, "__name__", str(self.type))
        return f"{name} or None" if self.default is None else name

    def convert(self, value: Any, *, owner: str) -> Any:
        """``value`` as this parameter's type, converted where nothing is lost: an ``int``
        where a ``float`` is declared, a list (as YAML writes it) where a ``tuple`` is;
        ``None`` where it is the default. A ``bool`` is never a number."""
        want = self.type
        is_number = isinstance(value, int | float) and not isinstance(value, bool)
        if value is None and self.default is None:
            return None  # "derive it from the request", where the parameter says so
        if want is float and is_number:
            return float(value)
        if want is tuple and isinstance(value, list):
            return tuple(value)
        if isinstance(value, want) and (is_number or want not in (int, float)):
            return value
        raise ParameterError(
            f"{owner}: parameter '{self.name}' must be {self.type_name}, got "
            f"{type(value).__name__} {value!r}",
            fix=f"{self.name}: {self.description}",
        )


class ParameterError(TypeError):
    """A planner parameter that the planner does not declare, or of the wrong type."""

    def __init__(self, problem: str, *, fix: str | None = None) -> None:
        self.problem = problem
        self.fix = fix
        super().__init__(problem if fix is None else f"{problem} ({fix})")


def check_parameters(
    owner: str, declared: tuple[Parameter, ...], params: dict[str, Any] | None
) -> dict[str, Any]:
    """``params`` checked against ``declared``: names known, values converted by
    :meth:`Parameter.convert`. The one check of planner parameters: the registry (scenario
    files, ``--param``, experiment files) and a planner's own ``__init__`` both call it."""
    from ..errors import did_you_mean

    by_name = {p.name: p for p in declared}
    out: dict[str, Any] = {}
    for key, value in (params or {}).items():
        if key not in by_name:
            fix = did_you_mean(str(key), by_name) if by_name else "it takes no parameters"
            raise ParameterError(f"{owner} has no parameter '{key}'", fix=fix)
        out[key] = by_name[key].convert(value, owner=owner)
    return out


@dataclasses.dataclass(frozen=True)
class RobotInfo:
    """What one robot knows of another (its DCM datum)."""

    id: int
    position: Point
    battery: float
    capabilities: frozenset[str] = frozenset()
    task: int | None = None
    radius: float = 10.0
    stalled: int = 0
    """Ticks this robot has been held still short of its goal (its time need)."""


@dataclasses.dataclass(frozen=True)
class TaskInfo:
    """A released, unfinished task."""

    id: int
    center: Point
    radius: float
    min_robots: int = 1
    priority: int = 1
    capabilities: frozenset[str] = frozenset()


@dataclasses.dataclass(frozen=True)
class Infeasible:
    """The typed answer to a request no plan can satisfy."""

    reason: str


# --------------------------------------------------------------------------- selection


@dataclasses.dataclass(frozen=True)
class SelectionRequest:
    """Split ``robots`` (in agreed priority-queue order) into one group per task.

    ``tasks`` are sorted by priority (most urgent first).
    """

    robots: tuple[RobotInfo, ...]
    tasks: tuple[TaskInfo, ...]


@dataclasses.dataclass(frozen=True)
class SelectionPlan:
    """``groups[k]`` is the tuple of robot ids of ``tasks[k]`` of the request."""

    groups: tuple[tuple[int, ...], ...]
    task_ids: tuple[int, ...]

    def task_of(self, robot_id: int) -> int | None:
        for task_id, group in zip(self.task_ids, self.groups, strict=True):
            if robot_id in group:
                return task_id
        return None


# --------------------------------------------------------------------------- formation


@dataclasses.dataclass(frozen=True)
class FormationRequest:
    """Give each group member one vertex of the formation.

    ``robots`` are the group members in agreed priority-queue order; ``vertices`` the
    formation's slots (first North, then clockwise); ``speed`` the step length per tick.
    """

    task: TaskInfo
    robots: tuple[RobotInfo, ...]
    vertices: tuple[Point, ...]
    speed: float = 10.0


@dataclasses.dataclass(frozen=True)
class FormationPlan:
    """``assignment[k]`` is the vertex index of ``robots[k]`` of the request.

    ``conflicts`` counts the robots whose first choice was already taken by a robot ahead
    of them in the queue: each is one contested slot that the negotiation resolved.
    """

    assignment: tuple[int, ...]
    conflicts: int = 0


# --------------------------------------------------------------------------- routing


@dataclasses.dataclass(frozen=True)
class RouteAgent:
    """A robot of one conflict set: where it is, where it goes, how far it may step."""

    id: int
    position: Point
    goal: Point
    radius: float
    step: float


@dataclasses.dataclass(frozen=True)
class RoutingRequest:
    """One conflict set in agreed priority order, plus the discs that do not move this tick.

    ``obstacles`` are ``(x, y, radius)`` of robots outside the set that hold still (at
    their goal, dead, waiting) and of static obstacles.
    """

    agents: tuple[RouteAgent, ...]
    obstacles: tuple[tuple[float, float, float], ...] = ()
    moving: tuple[tuple[float, float, float, float, float], ...] = ()
    """Committed moves of robots outside the set: ``(x, y, dx, dy, radius)``."""


@dataclasses.dataclass(frozen=True)
class RoutingPlan:
    """``steps[k]`` is the displacement of ``agents[k]`` this tick; ``(0, 0)`` is a wait."""

    steps: tuple[Point, ...]
    waits: int = 0
    passes: int = 0
    """Agents that could not move and passed the turn to the next in the queue."""
    fallbacks: int = 0
    """Moves that left the planner's own rule for a fallback (a planner's documented rule)."""


# --------------------------------------------------------------------------- protocols


@runtime_checkable
class SelectionPlanner(Protocol):
    """A selection planner: ``__init__(**params)`` only stores its declared parameters."""

    ID: ClassVar[str]
    """Its registry id, lower-kebab (``cata-u``); the entry-point name."""
    KIND: ClassVar[str]
    """``"selection"``."""
    PARAMETERS: ClassVar[tuple[Parameter, ...]]

    def plan(
        self, request: SelectionRequest, *, rng: np.random.Generator
    ) -> SelectionPlan | Infeasible: ...


@runtime_checkable
class FormationPlanner(Protocol):
    """A formation planner: ``__init__(**params)`` only stores its declared parameters."""

    ID: ClassVar[str]
    """Its registry id, lower-kebab (``cata-u``); the entry-point name."""
    KIND: ClassVar[str]
    """``"formation"``."""
    PARAMETERS: ClassVar[tuple[Parameter, ...]]

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible: ...


@runtime_checkable
class RoutingPlanner(Protocol):
    """A routing planner: ``__init__(**params)`` only stores its declared parameters."""

    ID: ClassVar[str]
    """Its registry id, lower-kebab (``cata-u``); the entry-point name."""
    KIND: ClassVar[str]
    """``"routing"``."""
    PARAMETERS: ClassVar[tuple[Parameter, ...]]

    def plan(
        self, request: RoutingRequest, *, rng: np.random.Generator
    ) -> RoutingPlan | Infeasible: ...


KINDS = ("selection", "formation", "routing")

PROTOCOLS: dict[str, type] = {
    "selection": SelectionPlanner,
    "formation": FormationPlanner,
    "routing": RoutingPlanner,
}
"""The contract of each kind."""

REQUEST_TYPES: dict[str, type] = {
    "selection": SelectionRequest,
    "formation": FormationRequest,
    "routing": RoutingRequest,
}
PLAN_TYPES: dict[str, type] = {
    "selection": SelectionPlan,
    "formation": FormationPlan,
    "routing": RoutingPlan,
}
