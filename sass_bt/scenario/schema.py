"""Scenario files: the world, the fleet, the tasks and the run settings, validated on load."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ScenarioError, did_you_mean
from ..negotiation import LAWS
from ..yamlio import Located, line_of, load_yaml

PROJECT_ROOT = Path(__file__).resolve().parent.parent.parent


@dataclasses.dataclass(frozen=True)
class EnergyCosts:
    """Battery percent per tick moving a full step, per tick standing, per comm round."""

    move: float = 0.1
    idle: float = 0.04
    comm_round: float = 0.01
    performing: float = 0.0
    """Per tick seated on the formation vertex of a task (the authors' robots paid nothing)."""
    critical: float = 0.0
    """At or below this battery the basic need is unmet: stop taking tasks, recharge."""
    resume: float = 90.0
    """A recharging robot goes back to work at this battery."""
    charge_rate: float = 0.5
    """Percent per tick gained at a charging station."""


@dataclasses.dataclass(frozen=True)
class Charger:
    position: tuple[float, float]
    radius: float = 40.0


@dataclasses.dataclass(frozen=True)
class CommSettings:
    range: float = 1500.0
    loss: float = 0.0
    max_rounds: int = 50
    patience: int = 3
    heartbeat_timeout: int = 3
    """Ticks of missed heartbeats after which the others notice a robot is gone."""


SORTS = ("stepwise", "joint")
ROUTING_ROUNDS = ("local", "broadcast")


@dataclasses.dataclass(frozen=True)
class NegotiationSettings:
    battery_resolution: float = 1.0
    max_attempts: int = 6
    rounds_per_tick: int = 16
    stall_patience: int = 20
    sort: str = "stepwise"
    """``joint``: the law is one sort key (the authors' code); ``stepwise``: one more key per
    conflict (Alg. 2 read literally)."""
    routing_round: str = "local"
    """``broadcast``: every robot with a goal takes part in every routing round as in the
    authors' loop (rectangle conflict sets, exchanges charged per round); ``local``: only
    routing robots within collision reach exchange proposals."""


@dataclasses.dataclass(frozen=True)
class TaskSpec:
    id: int
    center: tuple[float, float]
    radius: float
    duration: int
    min_robots: int = 1
    priority: int = 1
    capabilities: frozenset[str] = frozenset()
    release_tick: int | None = 0
    release_after: int | None = None


@dataclasses.dataclass(frozen=True)
class Failure:
    robot: int
    tick: int


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    path: str | None
    seed: int
    tick_limit: int
    law: str
    tree: str
    planners: dict[str, str]
    planner_params: dict[str, dict[str, Any]]
    positions: np.ndarray
    batteries: np.ndarray
    radius: np.ndarray
    step: np.ndarray
    capabilities: tuple[frozenset[str], ...]
    tasks: tuple[TaskSpec, ...]
    energy: EnergyCosts
    comm: CommSettings
    negotiation: NegotiationSettings
    width: float = 1500.0
    height: float = 900.0
    dt: float = 0.1
    failures: tuple[Failure, ...] = ()
    chargers: tuple[Charger, ...] = ()
    formation_gap: float = 3.0
    """Free robot radii kept between seated neighbours: circles are widened to keep it."""

    @property
    def n_robots(self) -> int:
        return int(self.positions.shape[0])


DEFAULT_PLANNERS = {
    "selection": "linear-partition",
    "formation": "distance-matrix",
    "routing": "priority-stop-go",
}

_TOP_KEYS = {
    "name",
    "description",
    "seed",
    "tick_limit",
    "law",
    "task_order",
    "tree",
    "planners",
    "planner_params",
    "world",
    "robots",
    "tasks",
    "energy",
    "comm",
    "negotiation",
    "failures",
    "chargers",
}


class _Reader:
    """Typed access to the YAML mapping, with errors that name file, line and field."""

    def __init__(self, path: str | None, lines: Located) -> None:
        self.path = path
        self.lines = lines

    def fail(self, where: tuple[str | int, ...], problem: str, fix: str) -> ScenarioError:
        place = ".".join(str(p) for p in where) if where else None
        return ScenarioError(
            problem, file=self.path, line=line_of(self.lines, where), place=place, fix=fix
        )

    def mapping(self, value: Any, where: tuple[str | int, ...], allowed: set[str]) -> dict:
        if value is None:
            return {}
        if not isinstance(value, dict):
            raise self.fail(
                where,
                f"expected a mapping, got {type(value).__name__}",
                "write 'key: value' lines under it",
            )
        for key in value:
            if key not in allowed:
                raise self.fail(
                    (*where, key), f"unknown field '{key}'", did_you_mean(str(key), allowed)
                )
        return value

    def number(
        self,
        value: Any,
        where: tuple[str | int, ...],
        *,
        lo: float | None = None,
        hi: float | None = None,
        integer: bool = False,
        strict_lo: bool = False,
    ) -> Any:
        kind = "an integer" if integer else "a number"
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or (integer and not isinstance(value, int))
        ):
            raise self.fail(where, f"expected {kind}, got {value!r}", f"write {kind}")
        bad_lo = lo is not None and (value <= lo if strict_lo else value < lo)
        if bad_lo or (hi is not None and value > hi):
            rng = f"{'>' if strict_lo else '>='} {lo}" if lo is not None else ""
            if hi is not None:
                rng += (" and " if rng else "") + f"<= {hi}"
            raise self.fail(where, f"{value!r} is out of range", f"use a value {rng}")
        return int(value) if integer else float(value)

    def point(self, value: Any, where: tuple[str | int, ...]) -> tuple[float, float]:
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise self.fail(where, f"expected a point [x, y], got {value!r}", "write [x, y]")
        return (self.number(value[0], (*where, 0)), self.number(value[1], (*where, 1)))


def load_scenario(
    path: str | Path,
    *,
    law: str | None = None,
    seed: int | None = None,
    planners: dict[str, str] | None = None,
) -> Scenario:
    """Load and validate a scenario file; command-line overrides replace file values."""
    data, lines = load_yaml(path)
    return build_scenario(data, lines=lines, path=str(path), law=law, seed=seed, planners=planners)


def build_scenario(
    data: Any,
    *,
    lines: Located | None = None,
    path: str | None = None,
    law: str | None = None,
    seed: int | None = None,
    planners: dict[str, str] | None = None,
) -> Scenario:
    r = _Reader(path, lines or {})
    top = r.mapping(data, (), _TOP_KEYS)
    if not top:
        raise r.fail((), "the scenario is empty", "see scenarios/static.yaml for a template")
    name = str(top.get("name", Path(path).stem if path else "scenario"))
    seed_value = (
        seed if seed is not None else r.number(top.get("seed", 0), ("seed",), lo=0, integer=True)
    )
    tick_limit = r.number(top.get("tick_limit", 5000), ("tick_limit",), lo=1, integer=True)
    law_value = law if law is not None else str(top.get("law", "T+Low_E"))
    if law_value not in LAWS:
        where = ("law",) if law is None else ()
        raise r.fail(where, f"unknown priority law '{law_value}'", did_you_mean(law_value, LAWS))
    tree = str(top.get("tree", "trees/sass.yaml"))

    planner_map = dict(DEFAULT_PLANNERS)
    file_planners = r.mapping(top.get("planners"), ("planners",), set(DEFAULT_PLANNERS))
    planner_map.update({k: str(v) for k, v in file_planners.items()})
    if planners:
        for kind in planners:
            if kind not in DEFAULT_PLANNERS:
                raise ScenarioError(
                    f"unknown planner kind '{kind}'",
                    file=path,
                    fix=did_you_mean(kind, DEFAULT_PLANNERS),
                )
        planner_map.update(planners)
    params = r.mapping(top.get("planner_params"), ("planner_params",), set(DEFAULT_PLANNERS))
    planner_params: dict[str, dict[str, Any]] = {}
    for kind, values in params.items():
        if not isinstance(values, dict):
            raise r.fail(
                ("planner_params", kind),
                "expected a mapping of parameters",
                "write 'name: value' lines",
            )
        planner_params[kind] = dict(values)
    file_names = {**DEFAULT_PLANNERS, **{k: str(v) for k, v in file_planners.items()}}
    swapped = {k for k in planner_map if planner_map[k] != file_names[k]}
    _check_planners(r, planner_map, planner_params, swapped=swapped)

    world = r.mapping(top.get("world"), ("world",), {"width", "height", "dt", "formation_gap"})
    width = r.number(world.get("width", 1500.0), ("world", "width"), lo=0, strict_lo=True)
    height = r.number(world.get("height", 900.0), ("world", "height"), lo=0, strict_lo=True)
    dt = r.number(world.get("dt", 0.1), ("world", "dt"), lo=0, strict_lo=True)
    formation_gap = r.number(world.get("formation_gap", 3.0), ("world", "formation_gap"), lo=0)

    rng = np.random.default_rng(seed_value)
    robots = r.mapping(
        top.get("robots"),
        ("robots",),
        {
            "count",
            "positions",
            "layout",
            "battery",
            "radius",
            "step",
            "comm_range",
            "capabilities",
        },
    )
    if not robots:
        raise r.fail(("robots",), "no robots", "add a 'robots:' section with count and positions")
    positions = _positions(r, robots, rng, width, height)
    n = positions.shape[0]
    radius = r.number(robots.get("radius", 10.0), ("robots", "radius"), lo=0, strict_lo=True)
    step = r.number(robots.get("step", 10.0), ("robots", "step"), lo=0, strict_lo=True)
    batteries = _batteries(r, robots.get("battery"), n, rng)
    caps = _capabilities(r, robots.get("capabilities"), n)

    energy_map = r.mapping(
        top.get("energy"),
        ("energy",),
        {"move", "idle", "comm_round", "performing", "critical", "resume", "charge_rate"},
    )
    energy = EnergyCosts(
        **{
            k: r.number(v, ("energy", k), lo=0, hi=100 if k in ("critical", "resume") else None)
            for k, v in energy_map.items()
        }
    )
    if energy.critical > 0 and energy.resume <= energy.critical:
        raise r.fail(
            ("energy", "resume"),
            f"resume {energy.resume:g} is not above critical {energy.critical:g}",
            "a robot must charge past the critical level before it goes back to work",
        )
    chargers = _chargers(r, top.get("chargers"))
    comm_map = r.mapping(
        top.get("comm"), ("comm",), {"range", "loss", "max_rounds", "patience", "heartbeat_timeout"}
    )
    comm_range = robots.get("comm_range", comm_map.get("range", 1500.0))
    comm = CommSettings(
        range=r.number(
            comm_range,
            ("robots", "comm_range") if "comm_range" in robots else ("comm", "range"),
            lo=0,
            strict_lo=True,
        ),
        loss=r.number(comm_map.get("loss", 0.0), ("comm", "loss"), lo=0, hi=0.99),
        max_rounds=r.number(
            comm_map.get("max_rounds", 50), ("comm", "max_rounds"), lo=1, integer=True
        ),
        patience=r.number(comm_map.get("patience", 3), ("comm", "patience"), lo=1, integer=True),
        heartbeat_timeout=r.number(
            comm_map.get("heartbeat_timeout", 3),
            ("comm", "heartbeat_timeout"),
            lo=0,
            integer=True,
        ),
    )
    neg_map = r.mapping(
        top.get("negotiation"),
        ("negotiation",),
        {
            "battery_resolution",
            "max_attempts",
            "rounds_per_tick",
            "stall_patience",
            "sort",
            "routing_round",
        },
    )
    for field, allowed in (("sort", SORTS), ("routing_round", ROUTING_ROUNDS)):
        value = neg_map.get(field)
        if value is not None and value not in allowed:
            raise r.fail(
                ("negotiation", field),
                f"unknown {field} {value!r}",
                f"one of {', '.join(allowed)}",
            )
    negotiation = NegotiationSettings(
        battery_resolution=r.number(
            neg_map.get("battery_resolution", 1.0), ("negotiation", "battery_resolution"), lo=0
        ),
        max_attempts=r.number(
            neg_map.get("max_attempts", 6), ("negotiation", "max_attempts"), lo=1, integer=True
        ),
        rounds_per_tick=r.number(
            neg_map.get("rounds_per_tick", 16),
            ("negotiation", "rounds_per_tick"),
            lo=2,
            integer=True,
        ),
        stall_patience=r.number(
            neg_map.get("stall_patience", 20),
            ("negotiation", "stall_patience"),
            lo=0,
            integer=True,
        ),
        sort=str(neg_map.get("sort", "stepwise")),
        routing_round=str(neg_map.get("routing_round", "local")),
    )
    tasks = _tasks(r, top.get("tasks"), top.get("task_order"))
    _check_feasible(r, tasks, n, caps)
    failures = _failures(r, top.get("failures"), n)
    return Scenario(
        name=name,
        path=path,
        seed=seed_value,
        tick_limit=tick_limit,
        law=law_value,
        tree=tree,
        planners=planner_map,
        planner_params=planner_params,
        positions=positions,
        batteries=batteries,
        radius=np.full(n, radius),
        step=np.full(n, step),
        capabilities=caps,
        tasks=tasks,
        energy=energy,
        comm=comm,
        negotiation=negotiation,
        width=width,
        height=height,
        dt=dt,
        formation_gap=formation_gap,
        failures=failures,
        chargers=chargers,
    )


def _check_planners(
    r: _Reader, names: dict[str, str], params: dict[str, dict[str, Any]], *, swapped: set[str]
) -> None:
    """Build every planner once now, so a bad name or parameter is a load-time error."""
    from ..errors import PlannerError
    from ..planning import registry

    for kind, name in names.items():
        try:
            registry.create(kind, name, params.get(kind))
        except PlannerError as exc:
            if kind in swapped and kind in params:
                # Swapped on the command line: the file's parameters were written for the
                # planner it names, not for this one.
                del params[kind]
                _check_planners(r, {kind: name}, params, swapped=swapped)
                continue
            if kind in params and kind not in swapped:
                where: tuple[str | int, ...] = ("planner_params", kind)
            elif kind in swapped:
                raise ScenarioError(
                    exc.problem, place=f"--planner {kind}={name}", fix=exc.fix
                ) from None
            else:
                where = ("planners", kind)
            raise r.fail(where, exc.problem, exc.fix or "see `sass planners list`") from None


def _positions(
    r: _Reader, robots: dict, rng: np.random.Generator, width: float, height: float
) -> np.ndarray:
    count = robots.get("count")
    if count is not None:
        count = r.number(count, ("robots", "count"), lo=1, integer=True)
    radius = float(robots.get("radius", 10.0))
    if "positions" in robots:
        raw = robots["positions"]
        if not isinstance(raw, list) or not raw:
            raise r.fail(
                ("robots", "positions"),
                "expected a list of [x, y] points",
                "write one [x, y] per robot",
            )
        pts = np.array([r.point(p, ("robots", "positions", i)) for i, p in enumerate(raw)])
        if count is not None and count != len(pts):
            raise r.fail(
                ("robots", "count"),
                f"count is {count} but {len(pts)} positions are given",
                "make them agree or drop 'count'",
            )
    elif "layout" in robots:
        lay = r.mapping(robots["layout"], ("robots", "layout"), {"random"})
        box = r.mapping(lay.get("random"), ("robots", "layout", "random"), {"x", "y", "spacing"})
        if count is None:
            raise r.fail(
                ("robots", "count"),
                "a random layout needs a robot count",
                "add 'count: N' under robots",
            )
        xr = box.get("x", [radius, width - radius])
        yr = box.get("y", [radius, height - radius])
        lo = np.array(
            [
                r.point(xr, ("robots", "layout", "random", "x"))[0],
                r.point(yr, ("robots", "layout", "random", "y"))[0],
            ]
        )
        hi = np.array([float(xr[1]), float(yr[1])])
        spacing = float(box.get("spacing", 3 * radius))
        placed = _poisson_layout(rng, count, lo, hi, spacing)
        if placed is None:
            raise r.fail(
                ("robots", "layout"),
                f"cannot place {count} robots {spacing} apart in the layout box",
                "enlarge the box, lower 'spacing' or the count",
            )
        pts = placed
    else:
        raise r.fail(
            ("robots",),
            "robots need 'positions' or 'layout'",
            "add 'positions: [[x, y], ...]' or 'layout: {random: {}}'",
        )
    from ..geometry import overlaps

    bad = overlaps(pts, np.full(len(pts), radius))
    if len(bad):
        i, j = (int(v) for v in bad[0])
        raise r.fail(
            ("robots", "positions", i),
            f"robots {i + 1} and {j + 1} overlap at the start",
            "move them at least two radii apart",
        )
    return pts


def _poisson_layout(
    rng: np.random.Generator, count: int, lo: np.ndarray, hi: np.ndarray, spacing: float
) -> np.ndarray | None:
    """Dart-throwing: uniform points at least ``spacing`` apart (seeded, deterministic)."""
    from scipy.spatial import cKDTree

    pts = np.empty((0, 2))
    for _ in range(200):
        need = count - len(pts)
        cand = lo + rng.random((need * 3 + 10, 2)) * (hi - lo)
        for c in cand:
            if len(pts) and cKDTree(pts).query(c)[0] < spacing:
                continue
            pts = np.vstack([pts, c])
            if len(pts) == count:
                return pts
    return None


def _batteries(r: _Reader, spec: Any, n: int, rng: np.random.Generator) -> np.ndarray:
    where: tuple[str | int, ...] = ("robots", "battery")
    if spec is None:
        spec = {"distribution": "normal", "mean": 90.0, "std": 10.0}
    if isinstance(spec, list):
        if len(spec) != n:
            raise r.fail(
                where, f"{len(spec)} battery values for {n} robots", "give one value per robot"
            )
        vals = np.array([r.number(v, (*where, i)) for i, v in enumerate(spec)])
    else:
        m = r.mapping(spec, where, {"distribution", "mean", "std", "value", "min"})
        dist = m.get("distribution", "normal")
        if dist == "constant":
            vals = np.full(n, r.number(m.get("value", 100.0), (*where, "value")))
        elif dist == "normal":
            mean = r.number(m.get("mean", 90.0), (*where, "mean"))
            std = r.number(m.get("std", 10.0), (*where, "std"), lo=0)
            floor = r.number(m.get("min", 1.0), (*where, "min"), lo=0, hi=100, strict_lo=True)
            vals = rng.normal(mean, std, n)
            vals = np.clip(vals, floor, 100.0)
        else:
            raise r.fail(
                (*where, "distribution"),
                f"unknown distribution '{dist}'",
                did_you_mean(str(dist), ["normal", "constant"]),
            )
    for i, v in enumerate(vals):
        if not 0 < v <= 100:
            raise r.fail(
                where,
                f"robot {i + 1} battery {v:g} is outside (0, 100]",
                "batteries are percentages above 0 and at most 100",
            )
    return vals.astype(float)


def _capabilities(r: _Reader, spec: Any, n: int) -> tuple[frozenset[str], ...]:
    where: tuple[str | int, ...] = ("robots", "capabilities")
    if spec is None:
        return tuple(frozenset() for _ in range(n))
    if not isinstance(spec, list) or len(spec) != n:
        raise r.fail(
            where,
            f"expected a list of {n} capability lists",
            "give one list of names per robot, e.g. [[lift], [], ...]",
        )
    out = []
    for i, caps in enumerate(spec):
        if not isinstance(caps, list) or not all(isinstance(c, str) for c in caps):
            raise r.fail(
                (*where, i), f"expected a list of names, got {caps!r}", "write e.g. [camera, lift]"
            )
        out.append(frozenset(caps))
    return tuple(out)


def _tasks(r: _Reader, spec: Any, order: Any) -> tuple[TaskSpec, ...]:
    if not isinstance(spec, list) or not spec:
        raise r.fail(("tasks",), "no tasks", "add a 'tasks:' list with at least one task")
    fields = {
        "id",
        "center",
        "radius",
        "duration",
        "min_robots",
        "priority",
        "capabilities",
        "release",
    }
    tasks = []
    ids: set[int] = set()
    for i, t in enumerate(spec):
        w: tuple[str | int, ...] = ("tasks", i)
        m = r.mapping(t, w, fields)
        tid = r.number(m.get("id", i + 1), (*w, "id"), lo=1, integer=True)
        if tid in ids:
            raise r.fail((*w, "id"), f"duplicate task id {tid}", "give each task its own id")
        ids.add(tid)
        if "center" not in m:
            raise r.fail(w, "task without a centre", "add 'center: [x, y]'")
        rel = m.get("release", {"tick": 0})
        relm = r.mapping(rel, (*w, "release"), {"tick", "after"})
        rel_tick = relm.get("tick")
        rel_after = relm.get("after")
        if rel_tick is None and rel_after is None:
            raise r.fail(
                (*w, "release"),
                "empty release rule",
                "write 'release: {tick: N}' or 'release: {after: TASK_ID}'",
            )
        caps = m.get("capabilities", [])
        if not isinstance(caps, list):
            raise r.fail((*w, "capabilities"), "expected a list of names", "write [lift]")
        tasks.append(
            TaskSpec(
                id=tid,
                center=r.point(m["center"], (*w, "center")),
                radius=r.number(m.get("radius", 100.0), (*w, "radius"), lo=0, strict_lo=True),
                duration=r.number(m.get("duration", 100), (*w, "duration"), lo=0, integer=True),
                min_robots=r.number(m.get("min_robots", 1), (*w, "min_robots"), lo=1, integer=True),
                priority=r.number(m.get("priority", tid), (*w, "priority"), lo=0, integer=True),
                capabilities=frozenset(str(c) for c in caps),
                release_tick=None
                if rel_tick is None
                else r.number(rel_tick, (*w, "release", "tick"), lo=0, integer=True),
                release_after=None
                if rel_after is None
                else r.number(rel_after, (*w, "release", "after"), lo=1, integer=True),
            )
        )
    for i, t in enumerate(tasks):
        if t.release_after is not None and t.release_after not in ids:
            raise r.fail(
                ("tasks", i, "release", "after"),
                f"task {t.id} waits for unknown task {t.release_after}",
                f"known task ids: {sorted(ids)}",
            )
        if t.release_after == t.id:
            raise r.fail(
                ("tasks", i, "release", "after"),
                "a task cannot wait for itself",
                "name another task",
            )
    if order is not None:
        text = str(order)
        digits = [int(c) for c in text if c.isdigit()]
        if sorted(digits) != sorted(ids):
            raise r.fail(
                ("task_order",),
                f"task order '{text}' is not a permutation of the task ids {sorted(ids)}",
                "list every task id once, e.g. '231'",
            )
        rank = {tid: k + 1 for k, tid in enumerate(digits)}
        tasks = [dataclasses.replace(t, priority=rank[t.id]) for t in tasks]
    return tuple(tasks)


def _check_feasible(
    r: _Reader, tasks: tuple[TaskSpec, ...], n: int, caps: tuple[frozenset[str], ...]
) -> None:
    for i, t in enumerate(tasks):
        if t.min_robots > n:
            raise r.fail(
                ("tasks", i, "min_robots"),
                f"task {t.id} needs {t.min_robots} robots but the scenario has {n}",
                "add robots or lower min_robots",
            )
        capable = sum(1 for c in caps if t.capabilities <= c)
        if capable < t.min_robots:
            missing = sorted(t.capabilities - frozenset().union(*caps)) or sorted(t.capabilities)
            raise r.fail(
                ("tasks", i, "capabilities"),
                f"task {t.id} needs {t.min_robots} "
                f"robots with {sorted(t.capabilities)} but only {capable} have them "
                f"(missing: {', '.join(missing)})",
                "give robots the capability or drop it from the task",
            )
    need = sum(t.min_robots for t in tasks if t.release_after is None)
    if need > n:
        raise r.fail(
            ("tasks",),
            f"the tasks released together need {need} robots but the scenario has {n}",
            "add robots or lower the tasks' min_robots",
        )


def _chargers(r: _Reader, spec: Any) -> tuple[Charger, ...]:
    if spec is None:
        return ()
    if not isinstance(spec, list):
        raise r.fail(("chargers",), "expected a list", "write [{position: [x, y], radius: 40}]")
    out = []
    for i, c in enumerate(spec):
        m = r.mapping(c, ("chargers", i), {"position", "radius"})
        if "position" not in m:
            raise r.fail(("chargers", i), "a charger needs a position", "add position: [x, y]")
        out.append(
            Charger(
                position=r.point(m["position"], ("chargers", i, "position")),
                radius=r.number(
                    m.get("radius", 40.0), ("chargers", i, "radius"), lo=0, strict_lo=True
                ),
            )
        )
    return tuple(out)


def _failures(r: _Reader, spec: Any, n: int) -> tuple[Failure, ...]:
    if spec is None:
        return ()
    if not isinstance(spec, list):
        raise r.fail(("failures",), "expected a list", "write [{robot: 7, tick: 120}]")
    out = []
    for i, f in enumerate(spec):
        m = r.mapping(f, ("failures", i), {"robot", "tick"})
        out.append(
            Failure(
                robot=r.number(m.get("robot"), ("failures", i, "robot"), lo=1, hi=n, integer=True),
                tick=r.number(m.get("tick"), ("failures", i, "tick"), lo=0, integer=True),
            )
        )
    return tuple(out)


def resolve_path(p: str, base: str | None) -> Path:
    """Resolve a path in a scenario: relative to the file, then the project root."""
    cand = Path(p)
    if cand.is_absolute():
        return cand
    if base:
        near = Path(base).parent / cand
        if near.exists():
            return near
    return PROJECT_ROOT / cand
