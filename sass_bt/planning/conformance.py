"""The planner conformance suite: one contract every planner passes, importable by anyone.

After scikit-learn's ``check_estimator``: :func:`check_planner` yields one named
:class:`Check` per clause of the contract (SPEC §6, STYLE 2 and 4), and
:func:`parametrize_with_checks` turns a list of planners into one pytest id per
(planner, check)::

    from sass_bt.testing import parametrize_with_checks
    from my_planners import MyFormation

    @parametrize_with_checks([MyFormation])
    def test_my_planner(check):
        check()

The checks, in order (:data:`CHECKS`):

``meets_protocol``
    An instance satisfies its kind's ``typing.Protocol``; ``ID`` is lower-kebab; ``KIND``
    is the kind; ``plan`` takes the request and a keyword ``rng``.
``builds_from_defaults``
    ``Planner()`` and ``Planner(**defaults)`` both build.
``declares_parameters``
    Every parameter has an identifier name, a type, a non-empty description and a default of
    its type (``None`` means "not set; the planner derives it"); ``__init__`` accepts each.
``deterministic``
    Equal requests and equally seeded generators give equal plans, from one instance called
    twice and from two instances.
``does_not_mutate_input``
    The request (and everything in it, arrays included) is deep-equal before and after.
``answers_infeasible``
    Impossible requests get an :class:`~sass_bt.planning.Infeasible` with a reason, not an
    exception.
``valid_plan``
    Feasible requests get a plan of the right type that is valid (:func:`plan_problems`).
``time_budget``
    A 50-robot request is planned within ``time_budget`` seconds.

Every request handed to a planner is a fresh deep copy, so a planner that breaks one clause
fails that check and no other.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import inspect
import math
import numbers
import re
import time
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import geometry
from .api import (
    KINDS,
    PLAN_TYPES,
    PROTOCOLS,
    FormationPlan,
    FormationRequest,
    Infeasible,
    Parameter,
    RobotInfo,
    RouteAgent,
    RoutingPlan,
    RoutingRequest,
    SelectionPlan,
    SelectionRequest,
    TaskInfo,
)

if TYPE_CHECKING:
    import pytest

CHECKS = (
    "meets_protocol",
    "builds_from_defaults",
    "declares_parameters",
    "deterministic",
    "does_not_mutate_input",
    "answers_infeasible",
    "valid_plan",
    "time_budget",
)
"""The names of the checks, in the order :func:`check_planner` yields them."""

TIME_BUDGET = 2.0
"""Seconds a planner may take for the 50-robot request of its kind (generous on purpose)."""

BUDGET_ROBOTS = 50
OVERLAP_TOL = 1e-6
"""Discs may come this much closer than touching before a route counts as an overlap."""

SEED = 20240611
"""Seed of the generators handed to planners."""

_KEBAB = re.compile(r"[a-z0-9]+(-[a-z0-9]+)*")

Sample = tuple[str, Any]
"""``(label, request)``."""


class PlannerCheckError(AssertionError):
    """A planner broke one clause of its contract; the message says which and on what."""


# --------------------------------------------------------------------------- the checks


@dataclasses.dataclass(frozen=True)
class Check:
    """One clause of the contract for one planner; call it to run it."""

    name: str
    kind: str
    planner_id: str
    run: Callable[[], None] = dataclasses.field(repr=False, compare=False)

    @property
    def id(self) -> str:
        """``kind/planner/check``, the pytest id."""
        return f"{self.kind}/{self.planner_id}/{self.name}"

    def __call__(self) -> None:
        self.run()


def check_planner(
    planner: Any,
    kind: str | None = None,
    *,
    time_budget: float = TIME_BUDGET,
    budget_robots: int = BUDGET_ROBOTS,
) -> Iterator[Check]:
    """Yield every :class:`Check` of the contract for ``planner``.

    ``planner`` is a planner class, an instance (checked with its own parameters), or a
    registry name (an id or ``module:Class``, which needs ``kind``; it is resolved when a
    check runs, so a planner that cannot be imported fails its checks instead of breaking
    test collection). ``kind`` defaults to the planner's ``KIND``.
    """
    subject = _Subject(planner, kind)
    for name in CHECKS:
        func = _CHECK_FUNCTIONS[name]
        run = functools.partial(func, subject, time_budget=time_budget, budget_robots=budget_robots)
        yield Check(name=name, kind=subject.kind, planner_id=subject.label, run=run)


def failures(planner: Any, kind: str | None = None, **options: Any) -> dict[str, str]:
    """Run every check; the failed ones by name, each with its message."""
    failed: dict[str, str] = {}
    for check in check_planner(planner, kind, **options):
        try:
            check()
        except AssertionError as exc:
            failed[check.name] = str(exc)
    return failed


def parametrize_with_checks(
    planners: Iterable[Any],
    *,
    time_budget: float = TIME_BUDGET,
    budget_robots: int = BUDGET_ROBOTS,
) -> pytest.MarkDecorator:
    """``pytest.mark.parametrize("check", ...)`` with one id per (planner, check).

    Each item of ``planners`` is what :func:`check_planner` takes, or a ``(planner, kind)``
    pair.
    """
    import pytest

    params = []
    for item in planners:
        planner, kind = item if isinstance(item, tuple) else (item, None)
        for check in check_planner(
            planner, kind, time_budget=time_budget, budget_robots=budget_robots
        ):
            params.append(pytest.param(check, id=check.id))
    return pytest.mark.parametrize("check", params)


class _Subject:
    """The planner under test: how to name it, build it and call it."""

    def __init__(self, planner: Any, kind: str | None) -> None:
        self.planner = planner
        if isinstance(planner, str):
            if kind is None:
                raise TypeError(f"check_planner({planner!r}) needs kind= to resolve a name")
            self.label = planner
        else:
            kind = kind or getattr(planner, "KIND", None)
            if kind is None:
                raise TypeError(f"{planner!r} has no KIND: pass kind= to check_planner")
            self.label = _label(planner)
        if kind not in KINDS:
            raise ValueError(f"unknown planner kind {kind!r}; known: {', '.join(KINDS)}")
        self.kind: str = kind

    @functools.cached_property
    def cls(self) -> type:
        if isinstance(self.planner, str):
            from ..errors import PlannerError
            from . import registry

            # Named in Python code by the person running the checks, not by a data file.
            module = self.planner.partition(":")[0].strip()
            try:
                with registry.allowing(*([module] if ":" in self.planner else [])):
                    return registry.resolve(self.kind, self.planner)
            except PlannerError as exc:
                raise self.fail(f"cannot be resolved: {exc}") from exc
        return self.planner if isinstance(self.planner, type) else type(self.planner)

    def instance(self) -> Any:
        """A planner to call: the given instance (a deep copy), else one built by default."""
        if not isinstance(self.planner, str | type):
            return copy.deepcopy(self.planner)
        try:
            return self.cls()
        except Exception as exc:
            raise self.fail(f"cannot be built from its defaults: {_exc(exc)}") from exc

    def call(self, planner: Any, label: str, request: Any, *, seed: int = SEED) -> Any:
        try:
            return planner.plan(copy.deepcopy(request), rng=np.random.default_rng(seed))
        except Exception as exc:
            raise self.fail(f"plan() raised {_exc(exc)} on request '{label}'") from exc

    def fail(self, message: str) -> PlannerCheckError:
        return PlannerCheckError(f"{self.kind} planner '{self.label}': {message}")


def _label(planner: Any) -> str:
    cls = planner if isinstance(planner, type) else type(planner)
    base = str(getattr(cls, "ID", cls.__name__))
    if isinstance(planner, type):
        return base
    changed = []
    stored = getattr(planner, "params", None)
    declared = getattr(cls, "PARAMETERS", ())
    for p in declared if isinstance(declared, tuple) else ():
        if not isinstance(p, Parameter):
            continue
        if isinstance(stored, dict) and p.name in stored:
            value = stored[p.name]
        else:
            value = getattr(planner, p.name, p.default)
        if not _same(value, p.default) and value != p.default:
            changed.append(f"{p.name}={value!r}")
    return f"{base}({', '.join(changed)})"


def _exc(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


def _check_meets_protocol(subject: _Subject, **_: Any) -> None:
    cls = subject.cls
    problems = []
    ident = getattr(cls, "ID", None)
    if not isinstance(ident, str) or not _KEBAB.fullmatch(ident):
        problems.append(f"ID must be a lower-kebab string like 'cata-u', got {ident!r}")
    own_kind = getattr(cls, "KIND", None)
    if own_kind != subject.kind:
        problems.append(f"KIND must be {subject.kind!r}, got {own_kind!r}")
    if not isinstance(getattr(cls, "PARAMETERS", None), tuple):
        problems.append("PARAMETERS must be a tuple of sass_bt.planning.Parameter")
    plan = getattr(cls, "plan", None)
    if not callable(plan):
        problems.append("it has no plan(request, *, rng) method")
    else:
        problems.extend(_signature_problems(plan))
    if not problems:
        planner = subject.instance()
        protocol = PROTOCOLS[subject.kind]
        if not isinstance(planner, protocol):
            problems.append(f"an instance does not satisfy {protocol.__name__}")
    if problems:
        raise subject.fail("; ".join(problems))


def _signature_problems(plan: Callable[..., Any]) -> list[str]:
    try:
        signature = inspect.signature(plan)
    except (TypeError, ValueError):
        return []
    params = list(signature.parameters.values())
    if params and params[0].name == "self":
        params = params[1:]
    kinds = inspect.Parameter
    positional = [
        p for p in params if p.kind in (kinds.POSITIONAL_ONLY, kinds.POSITIONAL_OR_KEYWORD)
    ]
    problems = []
    if not positional and not any(p.kind is kinds.VAR_POSITIONAL for p in params):
        problems.append("plan() must take the request as its first argument")
    names = {p.name for p in params}
    if "rng" not in names and not any(p.kind is kinds.VAR_KEYWORD for p in params):
        problems.append("plan() must take the generator as the keyword argument 'rng'")
    return problems


def _check_builds_from_defaults(subject: _Subject, **_: Any) -> None:
    cls = subject.cls
    declared = getattr(cls, "PARAMETERS", ())
    for args in ({}, {p.name: p.default for p in declared if isinstance(p, Parameter)}):
        try:
            cls(**args)
        except Exception as exc:
            call = ", ".join(f"{k}={v!r}" for k, v in args.items())
            raise subject.fail(f"{cls.__name__}({call}) raised {_exc(exc)}") from exc


def _check_declares_parameters(subject: _Subject, **_: Any) -> None:
    cls = subject.cls
    declared = getattr(cls, "PARAMETERS", None)
    if not isinstance(declared, tuple):
        raise subject.fail(f"PARAMETERS must be a tuple, got {type(declared).__name__}")
    problems: list[str] = []
    seen: set[str] = set()
    for p in declared:
        if not isinstance(p, Parameter):
            problems.append(f"{p!r} is not a sass_bt.planning.Parameter")
            continue
        if not (isinstance(p.name, str) and p.name.isidentifier()):
            problems.append(f"parameter name {p.name!r} is not an identifier")
        if p.name in seen:
            problems.append(f"parameter {p.name!r} is declared twice")
        seen.add(p.name)
        if not isinstance(p.type, type):
            problems.append(f"parameter {p.name!r}: type {p.type!r} is not a type")
        elif not _fits(p.default, p.type):
            problems.append(
                f"parameter {p.name!r}: default {p.default!r} is not a {p.type.__name__}"
            )
        if not (isinstance(p.description, str) and p.description.strip()):
            problems.append(f"parameter {p.name!r} has no description")
        else:
            try:
                cls(**{p.name: p.default})
            except Exception as exc:
                problems.append(f"{cls.__name__}({p.name}={p.default!r}) raised {_exc(exc)}")
    if problems:
        raise subject.fail("; ".join(problems))


def _fits(value: Any, kind: type) -> bool:
    if value is None:
        return True
    if kind in (int, float) and isinstance(value, bool):
        return False
    if kind is float and isinstance(value, int):
        return True
    return isinstance(value, kind)


def _check_deterministic(subject: _Subject, **_: Any) -> None:
    first, second = subject.instance(), subject.instance()
    for label, request in sample_requests(subject.kind):
        a = subject.call(first, label, request)
        b = subject.call(first, label, request)
        c = subject.call(second, label, request)
        if not (_same(a, b) and _same(a, c)):
            raise subject.fail(
                f"request '{label}' with equally seeded generators gave different answers: "
                f"{_short(a)} then {_short(b)}, and {_short(c)} from a second instance"
            )


def _check_does_not_mutate_input(subject: _Subject, **_: Any) -> None:
    planner = subject.instance()
    for label, request in (*sample_requests(subject.kind), *infeasible_requests(subject.kind)):
        original = copy.deepcopy(request)
        try:
            planner.plan(request, rng=np.random.default_rng(SEED))
        except Exception as exc:
            if not _same(request, original):
                raise subject.fail(f"plan() changed request '{label}'") from exc
            continue
        if not _same(request, original):
            raise subject.fail(f"plan() changed request '{label}': {_diff(original, request)}")


def _check_answers_infeasible(subject: _Subject, **_: Any) -> None:
    planner = subject.instance()
    for label, request in infeasible_requests(subject.kind):
        try:
            answer = planner.plan(copy.deepcopy(request), rng=np.random.default_rng(SEED))
        except Exception as exc:
            raise subject.fail(
                f"raised {_exc(exc)} on the impossible request '{label}' instead of "
                "returning sass_bt.planning.Infeasible"
            ) from exc
        if not isinstance(answer, Infeasible):
            raise subject.fail(
                f"answered the impossible request '{label}' with {_short(answer)}, not Infeasible"
            )
        if not (isinstance(answer.reason, str) and answer.reason.strip()):
            raise subject.fail(f"Infeasible for '{label}' gives no reason")


def _check_valid_plan(subject: _Subject, *, budget_robots: int, **_: Any) -> None:
    planner = subject.instance()
    samples = (*sample_requests(subject.kind), budget_request(subject.kind, budget_robots))
    for label, request in samples:
        plan = subject.call(planner, label, request)
        problems = plan_problems(request, plan)
        if problems:
            raise subject.fail(f"invalid plan for request '{label}': {'; '.join(problems)}")


def _check_time_budget(
    subject: _Subject, *, time_budget: float, budget_robots: int, **_: Any
) -> None:
    planner = subject.instance()
    label, request = budget_request(subject.kind, budget_robots)
    best = math.inf
    for _attempt in range(2):
        start = time.perf_counter()
        subject.call(planner, label, request)
        best = min(best, time.perf_counter() - start)
        if best <= time_budget:
            return
    raise subject.fail(f"took {best:.3f} s for request '{label}' (budget {time_budget:g} s)")


_CHECK_FUNCTIONS: dict[str, Callable[..., None]] = {
    "meets_protocol": _check_meets_protocol,
    "builds_from_defaults": _check_builds_from_defaults,
    "declares_parameters": _check_declares_parameters,
    "deterministic": _check_deterministic,
    "does_not_mutate_input": _check_does_not_mutate_input,
    "answers_infeasible": _check_answers_infeasible,
    "valid_plan": _check_valid_plan,
    "time_budget": _check_time_budget,
}


# --------------------------------------------------------------------------- validity


def plan_problems(request: Any, plan: Any) -> list[str]:
    """What is wrong with ``plan`` as an answer to the feasible ``request`` (empty: nothing).

    - selection: one group per task, in order; every member is a robot of the request, no
      robot is in two groups, every group meets its task's minimum size and capabilities;
    - formation: one vertex index per robot, every vertex taken at most once;
    - routing: one step per agent, none longer than the agent's step, and no two discs
      (agents, obstacles, committed outside moves) overlap at any instant of the tick.
    """
    if isinstance(request, SelectionRequest):
        return _selection_problems(request, plan)
    if isinstance(request, FormationRequest):
        return _formation_problems(request, plan)
    if isinstance(request, RoutingRequest):
        return _routing_problems(request, plan)
    raise TypeError(f"not a planner request: {type(request).__name__}")


def _wrong_type(plan: Any, kind: str) -> list[str]:
    want = PLAN_TYPES[kind]
    if isinstance(plan, want):
        return []
    return [f"expected a {want.__name__}, got {_short(plan)}"]


def _selection_problems(request: SelectionRequest, plan: Any) -> list[str]:
    problems = _wrong_type(plan, "selection")
    if problems:
        return problems
    assert isinstance(plan, SelectionPlan)
    task_ids = tuple(task.id for task in request.tasks)
    if tuple(plan.task_ids) != task_ids:
        problems.append(f"task_ids {plan.task_ids!r} are not the request's {task_ids!r}")
    if len(plan.groups) != len(request.tasks):
        return [*problems, f"{len(plan.groups)} groups for {len(request.tasks)} tasks"]
    robots = {robot.id: robot for robot in request.robots}
    owner: dict[Any, int] = {}
    for task, group in zip(request.tasks, plan.groups, strict=True):
        for member in group:
            if member not in robots:
                problems.append(f"task {task.id}: robot {member!r} is not in the request")
            elif member in owner:
                problems.append(
                    f"robot {member} is in the groups of tasks {owner[member]} and {task.id}"
                )
            else:
                owner[member] = task.id
                missing = task.capabilities - robots[member].capabilities
                if missing:
                    problems.append(
                        f"task {task.id}: robot {member} lacks capabilities {sorted(missing)}"
                    )
        if len(group) < task.min_robots:
            problems.append(
                f"task {task.id} needs at least {task.min_robots} robots, got {len(group)}"
            )
    return problems


def _formation_problems(request: FormationRequest, plan: Any) -> list[str]:
    problems = _wrong_type(plan, "formation")
    if problems:
        return problems
    assert isinstance(plan, FormationPlan)
    n_robots, n_vertices = len(request.robots), len(request.vertices)
    if len(plan.assignment) != n_robots:
        return [f"{len(plan.assignment)} vertex indices for {n_robots} robots"]
    holder: dict[int, int] = {}
    for k, vertex in enumerate(plan.assignment):
        robot = request.robots[k].id
        if not isinstance(vertex, numbers.Integral) or isinstance(vertex, bool):
            problems.append(f"robot {robot}: vertex index {vertex!r} is not an integer")
        elif not 0 <= int(vertex) < n_vertices:
            problems.append(f"robot {robot}: vertex {vertex} is not in 0..{n_vertices - 1}")
        elif int(vertex) in holder:
            problems.append(
                f"vertex {vertex} is assigned twice (robots {holder[int(vertex)]} and {robot})"
            )
        else:
            holder[int(vertex)] = robot
    if not isinstance(plan.conflicts, numbers.Integral) or plan.conflicts < 0:
        problems.append(f"conflicts must be a count >= 0, got {plan.conflicts!r}")
    return problems


def _routing_problems(request: RoutingRequest, plan: Any) -> list[str]:
    problems = _wrong_type(plan, "routing")
    if problems:
        return problems
    assert isinstance(plan, RoutingPlan)
    agents = request.agents
    if len(plan.steps) != len(agents):
        return [f"{len(plan.steps)} steps for {len(agents)} agents"]
    try:
        steps = np.array(plan.steps, dtype=float).reshape(len(agents), 2)
    except (TypeError, ValueError):
        return [f"steps must be (dx, dy) pairs, got {plan.steps!r}"]
    if not np.isfinite(steps).all():
        return ["steps must be finite"]
    if not isinstance(plan.waits, numbers.Integral) or plan.waits < 0:
        problems.append(f"waits must be a count >= 0, got {plan.waits!r}")
    pos = np.array([a.position for a in agents], dtype=float).reshape(-1, 2)
    rad = np.array([a.radius for a in agents], dtype=float)
    length = np.hypot(steps[:, 0], steps[:, 1])
    for k, agent in enumerate(agents):
        if length[k] > agent.step * (1.0 + 1e-9) + 1e-9:
            problems.append(
                f"agent {agent.id} moves {length[k]:.6g} in one tick, more than its step "
                f"{agent.step:g}"
            )
    if len(agents) > 1:
        i, j = np.triu_indices(len(agents), k=1)
        gap = np.atleast_1d(geometry.min_distance_during_motion(pos[i], steps[i], pos[j], steps[j]))
        for a, b, g in zip(i.tolist(), j.tolist(), gap.tolist(), strict=True):
            if g < rad[a] + rad[b] - OVERLAP_TOL:
                problems.append(
                    f"agents {agents[a].id} and {agents[b].id} overlap during the tick "
                    f"(closest {g:.6g} < {rad[a] + rad[b]:g})"
                )
    others = [(x, y, 0.0, 0.0, r, f"obstacle {n}") for n, (x, y, r) in enumerate(request.obstacles)]
    others += [
        (x, y, dx, dy, r, f"moving robot {n}") for n, (x, y, dx, dy, r) in enumerate(request.moving)
    ]
    for x, y, dx, dy, r, name in others:
        gap = np.atleast_1d(
            geometry.min_distance_during_motion(pos, steps, np.array([x, y]), np.array([dx, dy]))
        )
        for k in np.flatnonzero(gap < rad + r - OVERLAP_TOL).tolist():
            problems.append(
                f"agent {agents[k].id} overlaps {name} during the tick "
                f"(closest {gap[k]:.6g} < {rad[k] + r:g})"
            )
    return problems


# --------------------------------------------------------------------------- requests


def sample_requests(kind: str) -> tuple[Sample, ...]:
    """Feasible requests of ``kind`` (seeded, always the same), each with a label."""
    return _SAMPLES[kind]()


def infeasible_requests(kind: str) -> tuple[Sample, ...]:
    """Requests of ``kind`` that no plan can satisfy."""
    return _INFEASIBLE[kind]()


def budget_request(kind: str, n: int = BUDGET_ROBOTS) -> Sample:
    """The feasible ``n``-robot request of the time budget."""
    return _BUDGET[kind](n)


def _robots(
    positions: np.ndarray, rng: np.random.Generator, **caps: frozenset[str]
) -> tuple[RobotInfo, ...]:
    batteries = rng.uniform(40.0, 100.0, len(positions))
    return tuple(
        RobotInfo(
            id=k + 1,
            position=(float(x), float(y)),
            battery=float(round(b, 2)),
            capabilities=caps.get(f"r{k + 1}", frozenset()),
        )
        for k, ((x, y), b) in enumerate(zip(positions, batteries, strict=True))
    )


def _scatter(
    rng: np.random.Generator, n: int, box: tuple[float, float, float, float]
) -> np.ndarray:
    """``n`` disc centres in ``box`` (x0, y0, x1, y1), at least 25 apart (radius 10)."""
    x0, y0, x1, y1 = box
    points: list[np.ndarray] = []
    while len(points) < n:
        p = rng.uniform((x0, y0), (x1, y1))
        if all(np.hypot(*(p - q)) >= 25.0 for q in points):
            points.append(p)
    return np.array(points).reshape(n, 2)


@functools.cache
def _selection_samples() -> tuple[Sample, ...]:
    rng = np.random.default_rng(1)
    lift = frozenset({"lift"})

    def request(n: int, mins: list[int], **caps: Any) -> SelectionRequest:
        robots = _robots(_scatter(rng, n, (0, 0, 400, 400)), rng, **caps.get("robots", {}))
        tasks = tuple(
            TaskInfo(
                id=k + 1,
                center=(600.0 + 100 * k, 200.0),
                radius=60.0,
                min_robots=m,
                priority=k + 1,
                capabilities=caps.get("tasks", {}).get(k, frozenset()),
            )
            for k, m in enumerate(mins)
        )
        return SelectionRequest(robots=robots, tasks=tasks)

    return (
        ("one robot, one task", request(1, [1])),
        ("six robots, one task", request(6, [2])),
        ("twelve robots, three tasks", request(12, [2, 3, 1])),
        ("minimum sizes exactly", request(5, [2, 3])),
        ("a task without minimum", request(4, [0, 2])),
        (
            "capabilities",
            request(8, [1, 2], robots={"r3": lift, "r7": lift}, tasks={0: lift}),
        ),
    )


@functools.cache
def _selection_infeasible() -> tuple[Sample, ...]:
    rng = np.random.default_rng(2)
    robots = _robots(_scatter(rng, 3, (0, 0, 300, 300)), rng)
    two = tuple(
        TaskInfo(id=k + 1, center=(500.0, 100.0 * k), radius=50.0, min_robots=2) for k in range(2)
    )
    weld = (TaskInfo(id=1, center=(500.0, 0.0), radius=50.0, capabilities=frozenset({"weld"})),)
    return (
        ("three robots for two tasks of two", SelectionRequest(robots=robots, tasks=two)),
        ("a capability nobody has", SelectionRequest(robots=robots, tasks=weld)),
    )


def _formation(rng: np.random.Generator, n: int, n_vertices: int | None = None) -> FormationRequest:
    task = TaskInfo(id=1, center=(800.0, 450.0), radius=200.0, min_robots=1)
    m = n if n_vertices is None else n_vertices
    vertices = (
        geometry.polygon_vertices(task.center, max(200.0, 4.0 * m), m) if m else np.empty((0, 2))
    )
    robots = _robots(_scatter(rng, n, (0, 0, 500, 900)), rng)
    return FormationRequest(
        task=task,
        robots=robots,
        vertices=tuple((float(x), float(y)) for x, y in vertices),
        speed=10.0,
    )


@functools.cache
def _formation_samples() -> tuple[Sample, ...]:
    rng = np.random.default_rng(3)
    samples: list[Sample] = [(f"{n} robots", _formation(rng, n)) for n in (1, 2, 5, 12)]
    # Robots already on the circle (one on each vertex, shifted by one) and robots in a line.
    seated = _formation(rng, 6)
    shifted = tuple(
        dataclasses.replace(robot, position=seated.vertices[(k + 1) % 6])
        for k, robot in enumerate(seated.robots)
    )
    samples.append(("robots on the vertices", dataclasses.replace(seated, robots=shifted)))
    line = _formation(rng, 7)
    in_line = tuple(
        dataclasses.replace(robot, position=(100.0, 100.0 + 30.0 * k))
        for k, robot in enumerate(line.robots)
    )
    samples.append(("robots in a line", dataclasses.replace(line, robots=in_line)))
    return tuple(samples)


@functools.cache
def _formation_infeasible() -> tuple[Sample, ...]:
    rng = np.random.default_rng(4)
    return (
        ("four robots, three vertices", _formation(rng, 4, 3)),
        ("three robots, five vertices", _formation(rng, 3, 5)),
    )


def _agent(k: int, position: tuple[float, float], goal: tuple[float, float]) -> RouteAgent:
    return RouteAgent(id=k, position=position, goal=goal, radius=10.0, step=10.0)


@functools.cache
def _routing_samples() -> tuple[Sample, ...]:
    rng = np.random.default_rng(5)
    cross = tuple(
        _agent(
            k + 1, (100.0 + 40.0 * dx, 100.0 + 40.0 * dy), (100.0 - 40.0 * dx, 100.0 - 40.0 * dy)
        )
        for k, (dx, dy) in enumerate(((0, -1), (1, 0), (0, 1), (-1, 0)))
    )
    starts = _scatter(rng, 8, (0, 0, 160, 160))
    goals = _scatter(rng, 8, (0, 0, 160, 160))
    crowd = tuple(
        _agent(k + 1, (float(s[0]), float(s[1])), (float(g[0]), float(g[1])))
        for k, (s, g) in enumerate(zip(starts, goals, strict=True))
    )
    return (
        ("alone", RoutingRequest(agents=(_agent(1, (0.0, 0.0), (100.0, 0.0)),))),
        ("at its goal", RoutingRequest(agents=(_agent(1, (5.0, 5.0), (5.0, 5.0)),))),
        (
            "head-on",
            RoutingRequest(
                agents=(_agent(1, (0.0, 0.0), (60.0, 0.0)), _agent(2, (60.0, 0.0), (0.0, 0.0)))
            ),
        ),
        ("four crossing", RoutingRequest(agents=cross)),
        (
            "one already seated in the way",
            RoutingRequest(
                agents=(_agent(1, (0.0, 0.0), (100.0, 0.0)), _agent(2, (25.0, 0.0), (25.0, 0.0)))
            ),
        ),
        (
            "an obstacle in the way",
            RoutingRequest(
                agents=(_agent(1, (0.0, 0.0), (100.0, 0.0)),), obstacles=((25.0, 2.0, 10.0),)
            ),
        ),
        (
            "a committed move across the way",
            RoutingRequest(
                agents=(_agent(1, (0.0, 0.0), (100.0, 0.0)),),
                moving=((22.0, -18.0, 0.0, 10.0, 10.0),),
            ),
        ),
        ("eight in a crowd", RoutingRequest(agents=crowd)),
    )


@functools.cache
def _routing_infeasible() -> tuple[Sample, ...]:
    return (
        (
            "two agents overlapping at the start",
            RoutingRequest(
                agents=(_agent(1, (0.0, 0.0), (100.0, 0.0)), _agent(2, (5.0, 0.0), (0.0, 100.0)))
            ),
        ),
        (
            "an agent inside an obstacle",
            RoutingRequest(
                agents=(_agent(1, (0.0, 0.0), (100.0, 0.0)),), obstacles=((3.0, 0.0, 10.0),)
            ),
        ),
    )


@functools.cache
def _selection_budget(n: int) -> Sample:
    rng = np.random.default_rng(6)
    robots = _robots(_scatter(rng, n, (0, 0, 600, 900)), rng)
    tasks = tuple(
        TaskInfo(id=k + 1, center=(900.0 + 100 * k, 100.0 + 200 * k), radius=80.0, min_robots=3)
        for k in range(4)
    )
    return (f"{n} robots, four tasks", SelectionRequest(robots=robots, tasks=tasks))


@functools.cache
def _formation_budget(n: int) -> Sample:
    return (f"{n} robots", _formation(np.random.default_rng(7), n))


@functools.cache
def _routing_budget(n: int) -> Sample:
    # A block of robots, 25 px apart, each heading for the mirror place: everybody is in
    # everybody's way.
    cols = max(1, math.ceil(math.sqrt(n)))
    starts = [(25.0 * (k % cols), 25.0 * (k // cols)) for k in range(n)]
    width = 25.0 * (cols - 1)
    agents = tuple(
        _agent(k + 1, (x, y), (width - x, 25.0 * ((n - 1) // cols) - y))
        for k, (x, y) in enumerate(starts)
    )
    return (f"{n} agents in a block", RoutingRequest(agents=agents))


_SAMPLES: dict[str, Callable[[], tuple[Sample, ...]]] = {
    "selection": _selection_samples,
    "formation": _formation_samples,
    "routing": _routing_samples,
}
_INFEASIBLE: dict[str, Callable[[], tuple[Sample, ...]]] = {
    "selection": _selection_infeasible,
    "formation": _formation_infeasible,
    "routing": _routing_infeasible,
}
_BUDGET: dict[str, Callable[[int], Sample]] = {
    "selection": _selection_budget,
    "formation": _formation_budget,
    "routing": _routing_budget,
}


# --------------------------------------------------------------------------- comparing


def _same(a: Any, b: Any) -> bool:
    """Deep equality that also compares numpy arrays, NaNs and instance dictionaries."""
    if type(a) is not type(b):
        return False
    if isinstance(a, np.ndarray):
        return bool(
            a.shape == b.shape
            and a.dtype == b.dtype
            and np.array_equal(a, b, equal_nan=a.dtype.kind in "fc")
        )
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        names = [f.name for f in dataclasses.fields(a)]
        extra_a = set(getattr(a, "__dict__", {})) - set(names)
        extra_b = set(getattr(b, "__dict__", {})) - set(names)
        if extra_a != extra_b:
            return False
        return all(_same(getattr(a, n), getattr(b, n)) for n in [*names, *sorted(extra_a)])
    if isinstance(a, list | tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    try:
        return bool(a == b)
    except (TypeError, ValueError):
        return a is b


def _diff(before: Any, after: Any) -> str:
    """The first field of a dataclass that differs, for the message."""
    if dataclasses.is_dataclass(before) and not isinstance(before, type):
        for f in dataclasses.fields(before):
            if not _same(getattr(before, f.name), getattr(after, f.name)):
                was, now = getattr(before, f.name), getattr(after, f.name)
                return f"field '{f.name}' was {_short(was)}, now {_short(now)}"
        return "an attribute was added"
    return f"was {_short(before)}, now {_short(after)}"


def _short(value: Any, limit: int = 120) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
