"""Scenario files: the world, the fleet, the tasks and the run settings, validated on load."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from .. import limits
from ..errors import ScenarioError, did_you_mean
from ..negotiation import LAWS
from ..yamlio import Located, line_of, load_yaml
from . import fields

PROJECT_ROOT = Path(__file__).resolve().parent.parent.parent


_F = fields.SCENARIO


@dataclasses.dataclass(frozen=True)
class EnergyCosts:
    """Battery percent per tick moving a full step, per tick standing, per comm round."""

    move: float = _F["energy.move"].default
    idle: float = _F["energy.idle"].default
    comm_round: float = _F["energy.comm_round"].default
    performing: float = _F["energy.performing"].default
    """Per tick seated on the formation vertex of a task (the authors' robots paid nothing)."""
    critical: float = _F["energy.critical"].default
    """At or below this battery the basic need is unmet: stop taking tasks, recharge."""
    resume: float = _F["energy.resume"].default
    """A recharging robot goes back to work at this battery."""
    charge_rate: float = _F["energy.charge_rate"].default
    """Percent per tick gained at a charging station."""


@dataclasses.dataclass(frozen=True)
class Charger:
    position: tuple[float, float]
    radius: float = _F["chargers.radius"].default


@dataclasses.dataclass(frozen=True)
class CommSettings:
    range: float = _F["comm.range"].default
    loss: float = _F["comm.loss"].default
    max_rounds: int = _F["comm.max_rounds"].default
    patience: int = _F["comm.patience"].default
    heartbeat_timeout: int = _F["comm.heartbeat_timeout"].default
    """Ticks of missed heartbeats after which the others notice a robot is gone."""


SORTS = _F["negotiation.sort"].choices
ROUTING_ROUNDS = _F["negotiation.routing_round"].choices


@dataclasses.dataclass(frozen=True)
class NegotiationSettings:
    battery_resolution: float = _F["negotiation.battery_resolution"].default
    rounds_per_tick: int = _F["negotiation.rounds_per_tick"].default
    stall_patience: int = _F["negotiation.stall_patience"].default
    sort: str = _F["negotiation.sort"].default
    """``joint``: the law is one sort key (the authors' code); ``stepwise``: one more key per
    conflict (Alg. 2 read literally)."""
    routing_round: str = _F["negotiation.routing_round"].default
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
    formation_gap: float = _F["world.formation_gap"].default
    """Free robot radii kept between seated neighbours: circles are widened to keep it."""
    stall_ticks: int = _F["stall_ticks"].default
    """A run in which nothing advances for this many ticks ends as ``stalled`` (0: never)."""

    @property
    def n_robots(self) -> int:
        return int(self.positions.shape[0])


DEFAULT_PLANNERS = {
    "selection": "linear-partition",
    "formation": "distance-matrix",
    "routing": "priority-stop-go",
}

Where = tuple[str | int, ...]


def _key(where: Where) -> str:
    """``("tasks", 2, "radius")`` to the table's row name ``tasks.radius``."""
    return ".".join(str(p) for p in where if not isinstance(p, int))


class _Reader:
    """Typed access to the YAML mapping, with errors that name file, line and field."""

    def __init__(self, path: str | None, lines: Located) -> None:
        self.path = path
        self.lines = lines

    def fail(self, where: Where, problem: str, fix: str) -> ScenarioError:
        place = ".".join(str(p) for p in where) if where else None
        return ScenarioError(
            problem, file=self.path, line=line_of(self.lines, where), place=place, fix=fix
        )

    def failer(self, where: Where) -> fields.Fail:
        return lambda problem, fix: self.fail(where, problem, fix)

    def mapping(self, value: Any, where: Where, allowed: Any = None) -> dict:
        """A mapping whose keys are the table's fields under ``where`` (or ``allowed``)."""
        if value is None:
            return {}
        if not isinstance(value, dict):
            raise self.fail(
                where,
                f"expected a mapping, got {type(value).__name__}",
                "write 'key: value' lines under it",
            )
        known = set(fields.section(_key(where)) if allowed is None else allowed)
        for key in value:
            if key not in known:
                raise self.fail(
                    (*where, key), f"unknown field '{key}'", did_you_mean(str(key), known)
                )
        return value

    def field(self, m: dict, where: Where, name: str) -> Any:
        """Field ``name`` of mapping ``m`` at ``where``, checked against its table row."""
        at = (*where, name)
        return fields.check(_key(at), m.get(name), self.failer(at))

    def number(self, value: Any, where: Where, **bounds: Any) -> Any:
        return fields.number(value, self.failer(where), **bounds)

    def point(self, value: Any, where: Where) -> tuple[float, float]:
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise self.fail(where, f"expected a point [x, y], got {value!r}", "write [x, y]")
        return (self.number(value[0], (*where, 0)), self.number(value[1], (*where, 1)))

    def on_canvas(
        self, where: Where, what: str, p: tuple[float, float], r: float, w: float, h: float
    ) -> None:
        """The centre of a robot, task or charger lies on the canvas (its disc may overhang)."""
        x, y = p
        if not (r <= x <= w - r and r <= y <= h - r):
            raise self.fail(
                where,
                f"{what} at ({x:g}, {y:g}) is not on the {w:g} x {h:g} canvas",
                f"keep x in [{r:g}, {w - r:g}] and y in [{r:g}, {h - r:g}], or enlarge 'world'",
            )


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


def check_seed(value: Any, *, place: str = "--seed") -> int:
    """A seed given outside a file (the command line): a non-negative integer."""
    text = str(value).strip()
    ok = isinstance(value, int) and not isinstance(value, bool)
    if isinstance(value, str) and text.isdigit():
        value, ok = int(text), True
    if not ok or value < 0 or value > _F["seed"].hi:
        raise ScenarioError(
            f"{value!r} is not a non-negative integer", place=place, fix="write e.g. --seed 7"
        )
    return int(value)


def build_scenario(
    data: Any,
    *,
    lines: Located | None = None,
    path: str | None = None,
    law: str | None = None,
    seed: int | None = None,
    planners: dict[str, str] | None = None,
) -> Scenario:
    """Validate scenario data (a parsed file); ``law``, ``seed``, ``planners`` override it.

    Overrides come from the command line or a sweep and are blamed on ``--law``, ``--seed``
    and ``--planner``, not on a line of the file."""
    r = _Reader(path, lines or {})
    top = r.mapping(data, ())
    if not top:
        raise r.fail((), "the scenario is empty", "see scenarios/static.yaml for a template")
    name = str(top.get("name", Path(path).stem if path else "scenario"))
    seed_value = check_seed(seed) if seed is not None else r.field(top, (), "seed")
    tick_limit = r.field(top, (), "tick_limit")
    stall_ticks = r.field(top, (), "stall_ticks")
    if law is not None:
        if law not in LAWS:
            raise ScenarioError(
                f"unknown priority law '{law}'", place="--law", fix=did_you_mean(law, LAWS)
            )
        law_value = law
    else:
        law_value = r.field(top, (), "law")
    tree = r.field(top, (), "tree")

    planner_map = dict(DEFAULT_PLANNERS)
    file_planners = r.mapping(top.get("planners"), ("planners",), set(DEFAULT_PLANNERS))
    for kind, value in file_planners.items():
        if not isinstance(value, str) or not value:
            raise r.fail(
                ("planners", kind),
                f"expected a planner id, got {value!r}",
                "see `sass planners list`",
            )
    planner_map.update({k: str(v) for k, v in file_planners.items()})
    if planners:
        for kind, value in planners.items():
            if kind not in DEFAULT_PLANNERS:
                raise ScenarioError(
                    f"unknown planner kind '{kind}'",
                    place=f"--planner {kind}={value}",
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

    world = r.mapping(top.get("world"), ("world",))
    width = r.field(world, ("world",), "width")
    height = r.field(world, ("world",), "height")
    dt = r.field(world, ("world",), "dt")
    formation_gap = r.field(world, ("world",), "formation_gap")

    rng = np.random.default_rng(seed_value)
    robots = r.mapping(top.get("robots"), ("robots",))
    if not robots:
        raise r.fail(("robots",), "no robots", "add a 'robots:' section with count and positions")
    radius = r.field(robots, ("robots",), "radius")
    step = r.field(robots, ("robots",), "step")
    positions = _positions(r, robots, rng, width, height, radius)
    n = positions.shape[0]
    batteries = _batteries(r, robots.get("battery"), n, rng)
    caps = _capabilities(r, robots.get("capabilities"), n)

    energy_map = r.mapping(top.get("energy"), ("energy",))
    energy = EnergyCosts(**{k: r.field(energy_map, ("energy",), k) for k in energy_map})
    if energy.critical > 0 and energy.resume <= energy.critical:
        raise r.fail(
            ("energy", "resume"),
            f"resume {energy.resume:g} is not above critical {energy.critical:g}",
            "a robot must charge past the critical level before it goes back to work",
        )
    chargers = _chargers(r, top.get("chargers"), width, height)
    comm_map = r.mapping(top.get("comm"), ("comm",))
    comm = CommSettings(
        range=r.field(robots, ("robots",), "comm_range")
        if "comm_range" in robots
        else r.field(comm_map, ("comm",), "range"),
        loss=r.field(comm_map, ("comm",), "loss"),
        max_rounds=r.field(comm_map, ("comm",), "max_rounds"),
        patience=r.field(comm_map, ("comm",), "patience"),
        heartbeat_timeout=r.field(comm_map, ("comm",), "heartbeat_timeout"),
    )
    neg_map = r.mapping(
        top.get("negotiation"),
        ("negotiation",),
        {*fields.section("negotiation"), "max_attempts"},
    )
    if "max_attempts" in neg_map:
        raise r.fail(
            ("negotiation", "max_attempts"),
            "negotiation attempts are set by the tree, not the scenario",
            "drop it; the tree's Retry nodes have 'params: {num_failures: N}'",
        )
    negotiation = NegotiationSettings(
        **{k: r.field(neg_map, ("negotiation",), k) for k in fields.section("negotiation")}
    )
    tasks = _tasks(r, top.get("tasks"), top.get("task_order"), width, height)
    _check_feasible(r, tasks, n, caps)
    failures = _failures(r, top.get("failures"), n)
    return Scenario(
        name=name,
        path=path,
        seed=seed_value,
        tick_limit=tick_limit,
        stall_ticks=stall_ticks,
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
                where: Where = ("planner_params", kind)
            elif kind in swapped:
                raise ScenarioError(
                    exc.problem, place=f"--planner {kind}={name}", fix=exc.fix
                ) from None
            else:
                where = ("planners", kind)
            raise r.fail(where, exc.problem, exc.fix or "see `sass planners list`") from None


def _robot_estimate(count: int) -> str:
    gb = count * ROBOT_BYTES / 1e9
    return f"about {gb:.3g} GB for their trees alone"


ROBOT_BYTES = 190_000
"""Memory one robot's tree and state take (measured on r100-t5; see docs/security.md)."""


def _check_count(r: _Reader, count: int, where: Where) -> None:
    if count > limits.MAX_ROBOTS:
        raise r.fail(
            where,
            f"{count} robots need {_robot_estimate(count)}",
            f"the limit is {limits.MAX_ROBOTS} robots",
        )


def _positions(
    r: _Reader,
    robots: dict,
    rng: np.random.Generator,
    width: float,
    height: float,
    radius: float,
) -> np.ndarray:
    count = robots.get("count")
    if count is not None:
        if isinstance(count, int) and not isinstance(count, bool):
            _check_count(r, count, ("robots", "count"))
        count = r.field(robots, ("robots",), "count")
    if "positions" in robots:
        raw = robots["positions"]
        if not isinstance(raw, list) or not raw:
            raise r.fail(
                ("robots", "positions"),
                "expected a list of [x, y] points",
                "write one [x, y] per robot",
            )
        _check_count(r, len(raw), ("robots", "positions"))
        pts = np.array([r.point(p, ("robots", "positions", i)) for i, p in enumerate(raw)])
        if count is not None and count != len(pts):
            raise r.fail(
                ("robots", "count"),
                f"count is {count} but {len(pts)} positions are given",
                "make them agree or drop 'count'",
            )
        for i, p in enumerate(pts):
            r.on_canvas(("robots", "positions", i), f"robot {i + 1}", tuple(p), 0.0, width, height)
    elif "layout" in robots:
        where: Where = ("robots", "layout", "random")
        lay = r.mapping(robots["layout"], ("robots", "layout"), {"random"})
        box = r.mapping(lay.get("random"), where, {"x", "y", "spacing"})
        if count is None:
            raise r.fail(
                ("robots", "count"),
                "a random layout needs a robot count",
                "add 'count: N' under robots",
            )
        xr = r.point(box.get("x", [radius, width - radius]), (*where, "x"))
        yr = r.point(box.get("y", [radius, height - radius]), (*where, "y"))
        for axis, (a, b), top in (("x", xr, width), ("y", yr, height)):
            if not (radius <= a <= b <= top - radius):
                raise r.fail(
                    (*where, axis),
                    f"layout range [{a:g}, {b:g}] is not an interval on the canvas",
                    f"use radius <= lo <= hi <= {top:g} - radius",
                )
        lo = np.array([xr[0], yr[0]])
        hi = np.array([xr[1], yr[1]])
        spacing = 3 * radius if box.get("spacing") is None else r.field(box, where, "spacing")
        room = _room(hi - lo, spacing)
        if count > room:
            raise r.fail(
                ("robots", "layout"),
                f"cannot place {count} robots {spacing:g} apart in the layout box: there is "
                f"room for at most {room}",
                "enlarge the box, lower 'spacing' or the count",
            )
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


def _room(size: np.ndarray, spacing: float) -> int:
    """An upper bound on points ``spacing`` apart in a box: discs of diameter ``spacing``
    around them fit in the box grown by ``spacing / 2``, at most at hexagonal density."""
    w, h = (float(v) + spacing for v in size)
    return int(0.9069 * w * h / (np.pi * spacing * spacing / 4)) + 1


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
    where: Where = ("robots", "battery")
    if spec is None:
        spec = {"distribution": "normal", "mean": 90.0, "std": 10.0}
    if isinstance(spec, list):
        if len(spec) != n:
            raise r.fail(
                where, f"{len(spec)} battery values for {n} robots", "give one value per robot"
            )
        vals = np.array([r.number(v, (*where, i)) for i, v in enumerate(spec)])
        for i, v in enumerate(vals):
            if not 0 < v <= 100:
                raise r.fail(
                    where,
                    f"robot {i + 1} battery {v:g} is outside (0, 100]",
                    "batteries are percentages above 0 and at most 100",
                )
    else:
        m = r.mapping(spec, where, {"distribution", "mean", "std", "value", "min"})
        dist = r.field(m, where, "distribution")
        if dist == "constant":
            vals = np.full(n, r.field(m, where, "value"))
        else:
            mean = r.field(m, where, "mean")
            std = r.field(m, where, "std")
            floor = r.field(m, where, "min")
            vals = rng.normal(mean, std, n)
            vals = np.clip(vals, floor, 100.0)
    return vals.astype(float)


def _capabilities(r: _Reader, spec: Any, n: int) -> tuple[frozenset[str], ...]:
    where: Where = ("robots", "capabilities")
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


def _tasks(r: _Reader, spec: Any, order: Any, width: float, height: float) -> tuple[TaskSpec, ...]:
    if not isinstance(spec, list) or not spec:
        raise r.fail(("tasks",), "no tasks", "add a 'tasks:' list with at least one task")
    if len(spec) > limits.MAX_TASKS:
        raise r.fail(("tasks",), f"{len(spec)} tasks", f"the limit is {limits.MAX_TASKS} tasks")
    tasks = []
    ids: set[int] = set()
    for i, t in enumerate(spec):
        w: Where = ("tasks", i)
        m = r.mapping(t, w, fields.section("tasks"))
        tid = r.field({"id": m.get("id", i + 1)}, w, "id")
        if tid in ids:
            raise r.fail((*w, "id"), f"duplicate task id {tid}", "give each task its own id")
        ids.add(tid)
        if "center" not in m:
            raise r.fail(w, "task without a centre", "add 'center: [x, y]'")
        relm = r.mapping(m.get("release", {"tick": 0}), (*w, "release"))
        if relm.get("tick") is None and relm.get("after") is None:
            raise r.fail(
                (*w, "release"),
                "empty release rule",
                "write 'release: {tick: N}' or 'release: {after: TASK_ID}'",
            )
        caps = m.get("capabilities", [])
        if not isinstance(caps, list) or not all(isinstance(c, str) for c in caps):
            raise r.fail((*w, "capabilities"), "expected a list of names", "write [lift]")
        center = r.point(m["center"], (*w, "center"))
        radius = r.field(m, w, "radius")
        r.on_canvas((*w, "center"), f"task {tid}", center, 0.0, width, height)
        tasks.append(
            TaskSpec(
                id=tid,
                center=center,
                radius=radius,
                duration=r.field(m, w, "duration"),
                min_robots=r.field(m, w, "min_robots"),
                priority=r.field({"priority": m.get("priority", tid)}, w, "priority"),
                capabilities=frozenset(str(c) for c in caps),
                release_tick=r.field(relm, (*w, "release"), "tick"),
                release_after=r.field(relm, (*w, "release"), "after"),
            )
        )
    _check_task_discs(r, tasks)
    _check_releases(r, tasks, ids)
    if order is not None:
        rank = _task_order(r, order, ids)
        tasks = [dataclasses.replace(t, priority=rank[t.id]) for t in tasks]
    return tuple(tasks)


def _check_task_discs(r: _Reader, tasks: list[TaskSpec]) -> None:
    from ..geometry import overlaps

    centers = np.array([t.center for t in tasks])
    radii = np.array([t.radius for t in tasks])
    bad = overlaps(centers, radii)
    if len(bad):
        i, j = sorted(int(v) for v in bad[0])
        raise r.fail(
            ("tasks", j, "center"),
            f"the discs of tasks {tasks[i].id} and {tasks[j].id} overlap",
            "move them apart by at least the sum of their radii",
        )


def _check_releases(r: _Reader, tasks: list[TaskSpec], ids: set[int]) -> None:
    after = {t.id: t.release_after for t in tasks if t.release_after is not None}
    index = {t.id: i for i, t in enumerate(tasks)}
    for t in tasks:
        if t.release_after is None:
            continue
        at = ("tasks", index[t.id], "release", "after")
        if t.release_after not in ids:
            raise r.fail(
                at,
                f"task {t.id} waits for unknown task {t.release_after}",
                f"known task ids: {sorted(ids)}",
            )
        if t.release_after == t.id:
            raise r.fail(at, "a task cannot wait for itself", "name another task")
        chain = [t.id]
        nxt: int | None = t.release_after
        while nxt is not None and nxt not in chain:
            chain.append(nxt)
            nxt = after.get(nxt)
        if nxt == t.id:
            cycle = " -> ".join(str(c) for c in [*chain, t.id])
            raise r.fail(
                at,
                f"release dependencies form a cycle: {cycle}; no task of it would ever appear",
                "let one of them start at a tick: 'release: {tick: N}'",
            )


def _task_order(r: _Reader, order: Any, ids: set[int]) -> dict[int, int]:
    """``'231'`` (one digit per task) or ``[2, 3, 1]``: task id to its new priority."""
    where: Where = ("task_order",)
    if isinstance(order, int) and not isinstance(order, bool):
        order = str(order)
    if isinstance(order, str) and order.isdigit():
        listed = [int(c) for c in order]
    elif isinstance(order, list) and all(
        isinstance(v, int) and not isinstance(v, bool) for v in order
    ):
        listed = list(order)
    else:
        raise r.fail(
            where,
            f"task order {order!r} is not a list of task ids",
            "write the ids in order, e.g. '231' or [2, 3, 1]",
        )
    if sorted(listed) != sorted(ids):
        raise r.fail(
            where,
            f"task order {order!r} is not a permutation of the task ids {sorted(ids)}",
            "list every task id once, e.g. '231'",
        )
    return {tid: k + 1 for k, tid in enumerate(listed)}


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


def _chargers(r: _Reader, spec: Any, width: float, height: float) -> tuple[Charger, ...]:
    if spec is None:
        return ()
    if not isinstance(spec, list):
        raise r.fail(("chargers",), "expected a list", "write [{position: [x, y], radius: 40}]")
    out = []
    for i, c in enumerate(spec):
        w: Where = ("chargers", i)
        m = r.mapping(c, w, fields.section("chargers"))
        if "position" not in m:
            raise r.fail(w, "a charger needs a position", "add position: [x, y]")
        position = r.point(m["position"], (*w, "position"))
        radius = r.field(m, w, "radius")
        r.on_canvas((*w, "position"), f"charger {i + 1}", position, 0.0, width, height)
        out.append(Charger(position=position, radius=radius))
    return tuple(out)


def _failures(r: _Reader, spec: Any, n: int) -> tuple[Failure, ...]:
    if spec is None:
        return ()
    if not isinstance(spec, list):
        raise r.fail(("failures",), "expected a list", "write [{robot: 7, tick: 120}]")
    out = []
    for i, f in enumerate(spec):
        w: Where = ("failures", i)
        m = r.mapping(f, w, fields.section("failures"))
        for key in ("robot", "tick"):
            if key not in m:
                raise r.fail(w, f"a failure needs '{key}'", "write {robot: 7, tick: 120}")
        robot = r.field(m, w, "robot")
        if robot > n:
            raise r.fail((*w, "robot"), f"no robot {robot}: the scenario has {n}", f"use 1..{n}")
        out.append(Failure(robot=robot, tick=r.field(m, w, "tick")))
    return tuple(out)


def resolve_path(p: str, base: str | None) -> Path:
    """Resolve a path in a scenario: relative to the file, then the project root, then the
    shipped trees and scenarios."""
    cand = Path(p)
    if cand.is_absolute():
        return cand
    if base:
        near = Path(base).parent / cand
        if near.exists():
            return near
    local = PROJECT_ROOT / cand
    if local.exists():
        return local
    from ..bundled import bundled  # an installed wheel's copy of trees/ and scenarios/

    return bundled(cand) or local
