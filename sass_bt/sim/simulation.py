"""The simulator: owns the world, the radio, the seeded RNG and one py_trees tree per robot.

One tick: release tasks and failures; tick every live robot's tree; between deliberation
rounds, run the exchanges the robots posted (DCM) and tick again the robots that wait on
one; apply the commanded steps behind the safety guard; charge energy; advance the tasks'
timers; record the trace.
"""

from __future__ import annotations

import dataclasses
import gc
import uuid
from collections.abc import Callable, Hashable
from pathlib import Path
from typing import Any

import numpy as np
import py_trees
from scipy.spatial import cKDTree

from .. import geometry
from ..behaviours.ports import robot_key
from ..comm.radio import Medium
from ..negotiation import rectangle_conflict_sets, task_ranks
from ..planning import registry
from ..planning.api import TaskInfo
from ..scenario.schema import Scenario, resolve_path
from ..trees import build_trees, load_tree_file
from .metrics import Metrics
from .robot import RobotInterface
from .trace import Trace
from .world import TaskStatus, World


class RobotTree(py_trees.trees.BehaviourTree):
    """One robot's tree. A tick without visitors ticks the root alone: py_trees' own
    ``tick`` walks every node after the tick for full visitors even when there are none.
    ``after_tick`` callables (a status recorder's) run after every tick, without that walk."""

    after_tick: tuple[Callable[[], None], ...] = ()

    def tick(
        self,
        pre_tick_handler: Any = None,
        post_tick_handler: Any = None,
    ) -> None:
        if self.visitors or self.pre_tick_handlers or self.post_tick_handlers:
            super().tick(pre_tick_handler, post_tick_handler)
            for after in self.after_tick:
                after()
            return
        if pre_tick_handler is not None:
            pre_tick_handler(self)
        self.root.tick_once()
        for after in self.after_tick:
            after()
        if post_tick_handler is not None:
            post_tick_handler(self)
        self.count += 1


_TREE_DOCS: dict[tuple[str, int, int], Any] = {}
"""Tree documents already loaded and checked in this process, by path and file stamp."""


def _tree_document(path: str | Path) -> Any:
    """``load_tree_file(path)``, parsed and checked once per process while the file is
    unchanged: a sweep builds one simulation per trial from the same tree file."""
    try:
        stat = Path(path).stat()
    except OSError:
        return load_tree_file(path)  # its own message names the missing file
    key = (str(Path(path).resolve()), stat.st_mtime_ns, stat.st_size)
    doc = _TREE_DOCS.get(key)
    if doc is None:
        doc = load_tree_file(path)
        if len(_TREE_DOCS) >= 64:
            _TREE_DOCS.clear()
        _TREE_DOCS[key] = doc
    return doc


@dataclasses.dataclass
class RunResult:
    scenario: Scenario
    status: str
    ticks: int
    summary: dict[str, Any]
    trace: Trace


def run_mission(
    world: Any,
    step: Callable[[], None],
    limit: int,
    after: Callable[[], Any] | None = None,
    *,
    stall_ticks: int = 0,
) -> str:
    """Step until the mission is done, every robot is dead, nothing has advanced for
    ``stall_ticks`` ticks (:class:`StallWatch`; 0: never) or ``world.tick`` reaches
    ``limit``; the run's status. ``after`` is called after every step."""
    watch = StallWatch(world, stall_ticks) if stall_ticks > 0 else None
    while world.tick < limit:
        step()
        if after is not None:
            after()
        if world.mission_done():
            return "completed"
        if not world.alive.any():
            return "all_dead"
        if watch is not None and watch.stalled():
            return "stalled"
    return "tick_limit"


class StallWatch:
    """Has the mission stopped advancing? A run that can no longer finish (a vertex no
    robot can reach, robots that block each other for good) would otherwise spend every
    tick up to ``tick_limit``.

    A tick advances the mission when a live robot with a goal comes at least 1 px closer
    to it than it has been since the goal was set, a task's formation timer runs, a task is
    released or finished, a battery charges, or the goals change (a restart). While a task
    waits for its release tick nothing is stalled.
    """

    NEAR = 1.0
    """How much closer than ever before a robot must come to count as progress (px)."""

    def __init__(self, world: Any, ticks: int) -> None:
        self.world, self.ticks = world, ticks
        self.best = np.full(world.n, np.inf)
        self.goal = np.full((world.n, 2), np.nan)
        self.books = self._books()
        self.since = 0

    def _books(self) -> tuple:
        w = self.world
        tasks = tuple((t.status, t.formed_ticks) for t in w.tasks.values())
        return tasks, float(w.ledger.charged.sum())

    def stalled(self) -> bool:
        w = self.world
        moved = False
        # The same bytes are the same goals (a restart sets new ones): the test by value
        # (NaN for none, -0.0 as 0.0) only when some byte differs.
        if w.goal.tobytes() != self.goal.tobytes():
            same = (w.goal == self.goal) | (np.isnan(w.goal) & np.isnan(self.goal))
            changed = ~np.all(same, axis=1)
            if changed.any():
                self.goal[changed] = w.goal[changed]
                self.best[changed] = np.inf
                moved = True
        gap = np.hypot(*(w.position - w.goal).T)
        better = w.alive & ~np.isnan(gap) & (gap < self.best - self.NEAR)
        if better.any():
            self.best[better] = gap[better]
            moved = True
        books = self._books()
        if books != self.books:
            self.books, moved = books, True
        waiting = any(
            t.status is TaskStatus.PENDING
            and t.spec.release_tick is not None
            and t.spec.release_after is None
            and w.tick < t.spec.release_tick
            for t in w.tasks.values()
        )
        self.since = 0 if moved or waiting else self.since + 1
        return self.since >= self.ticks


class Simulation:
    def __init__(
        self, scenario: Scenario, *, tree: str | Path | None = None, record_tree: bool = False
    ) -> None:
        self.scenario = scenario
        self.world = World(scenario)
        seeds = np.random.SeedSequence(scenario.seed).spawn(2)
        self.medium = Medium(self.world, rng=np.random.default_rng(seeds[0]))
        self.broadcast_routing = scenario.negotiation.routing_round == "broadcast"
        if self.broadcast_routing:
            self.medium.uncharged = ("route",)
        self.planner_rng = np.random.default_rng(seeds[1])
        self.metrics = Metrics()
        self.planners = {
            kind: registry.create(kind, name, scenario.planner_params.get(kind))
            for kind, name in scenario.planners.items()
        }
        self._extra_planners: dict[tuple[str, str], Any] = {}
        self._cache: dict[tuple[str, str, Hashable], Any] = {}
        self.epoch = 0
        self.epoch_reasons: list[tuple[int, str]] = []
        self.task_rank: dict[int, int] = {}
        self._task_infos: tuple[TaskInfo, ...] = ()
        tree_path = resolve_path(str(tree or scenario.tree), scenario.path)
        self.tree_doc = _tree_document(tree_path)
        # py_trees' blackboard is one per process: each run keeps its keys apart.
        self.namespace = f"/sim_{uuid.uuid4().hex[:12]}"
        n = self.world.n
        self.robots = [RobotInterface(self, k) for k in range(n)]
        self.behaviour_trees: list[RobotTree] = []
        roots = build_trees(self.tree_doc, [self._robot_ns(k) for k in range(n)])
        for root, io in zip(roots, self.robots, strict=True):
            tree_ = RobotTree(root)
            tree_.setup(robot=io)
            self.behaviour_trees.append(tree_)
        self.trees: list[py_trees.behaviour.Behaviour] = [t.root for t in self.behaviour_trees]
        storage = py_trees.blackboard.Blackboard.storage
        self._activity = [robot_key(self._robot_ns(k), "activity") for k in range(n)]
        self._routing_key = [robot_key(self._robot_ns(k), "routing") for k in range(n)]
        self._critical_key = [robot_key(self._robot_ns(k), "critical_level") for k in range(n)]
        self._storage = storage
        self.commands = np.zeros((n, 2))
        self.noticed: dict[int, int] = {}
        self._kdtree: cKDTree | None = None
        self._near_tick = -1
        self._near: dict[float, list[list[int]]] = {}
        self._static_memo: dict[tuple[Any, float, int], tuple[tuple[float, float, float], ...]] = {}
        """Answers of :meth:`static_near` while positions, routing marks and deaths hold."""
        self._memo_state: tuple[bytes, bytes] = (b"", b"")
        self._static: list[bool] = []
        """Per robot: a static disc (not routing, or dead) under ``_memo_state``."""
        self._marks_hold = False
        """Inside a round of tree ticks, when routing marks and deaths cannot change."""
        self._at_position: dict[tuple[float, ...], int] = {}
        self._discs: list[tuple[float, float, float]] = []
        self.plan_of: dict[int, int] = {}
        self._components = 1 << 30

        # Each robot's clearance to its nearest disc and the unit vector away from it.
        self.gap = np.full(n, np.inf)
        self.away = np.zeros((n, 2))
        # Robots that offered a route this tick (no static obstacle to the others).
        self.routing = np.zeros(n, dtype=bool)
        self._goal_before = self.world.goal.copy()
        self.formation_records: list[tuple[int, int, float, float]] = []
        self.formations: list[dict[str, Any]] = []
        self.trace = Trace(n)
        self.recorder = None
        if record_tree:
            from ..trees.recorder import StatusRecorder

            self.recorder = StatusRecorder(self.trees)
            for k, tree_ in enumerate(self.behaviour_trees):
                tree_.after_tick = (self.recorder.after_tick(k + 1, clock=self._clock),)
        # Called with the simulation at the end of every tick (e.g. the replay's timeline).
        self.observers: list[Callable[[Simulation], None]] = []
        self._refresh_tasks()

    def _robot_ns(self, k: int) -> str:
        return f"{self.namespace}/robot_{k + 1}"

    def _clock(self) -> int:
        return self.world.tick

    # ------------------------------------------------------------------ services

    def _refresh_tasks(self) -> None:
        active = self.world.active_tasks()
        self.task_rank = task_ranks({t.spec.id: t.spec.priority for t in active})
        infos = [
            TaskInfo(
                id=t.spec.id,
                center=t.spec.center,
                radius=t.spec.radius,
                min_robots=t.spec.min_robots,
                priority=t.spec.priority,
                capabilities=t.spec.capabilities,
            )
            for t in active
        ]
        self._task_infos = tuple(sorted(infos, key=lambda t: self.task_rank[t.id]))

    def task_infos(self) -> tuple[TaskInfo, ...]:
        return self._task_infos

    def bump_epoch(self, reason: str) -> None:
        self.epoch += 1
        self.epoch_reasons.append((self.world.tick, reason))
        self._refresh_tasks()

    def call_planner(self, kind: str, request: Hashable, planner: str = "") -> Any:
        """Planners are pure, so robots asking the same question share one answer."""
        key = (kind, planner, request)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        if planner:
            inst = self._extra_planners.get((kind, planner))
            if inst is None:
                inst = registry.create(kind, planner)
                self._extra_planners[(kind, planner)] = inst
        else:
            inst = self.planners[kind]
        result = inst.plan(request, rng=self.planner_rng)
        self._cache[key] = result
        return result

    def shared(self, key: Hashable, compute: Any) -> Any:
        hit = self._cache.get(("shared", "", key))
        if hit is None:
            hit = compute()
            self._cache[("shared", "", key)] = hit
        return hit

    def clearance(self, k: int) -> tuple[float, np.ndarray]:
        return float(self.gap[k]), self.away[k]

    def static_near(
        self, points: tuple[tuple[float, float], ...], reach: float, exclude: int = -1
    ) -> tuple[tuple[float, float, float], ...]:
        """The discs within ``reach`` of any point that are not routing, ascending by index.

        Positions hold still within a tick, so each reach's neighbour lists are found once
        per tick for the whole fleet (one k-d query); a point that is a robot's position
        reads its row, any other point is queried alone.
        """
        rows = self._near_rows(reach)
        if not self._marks_hold:
            self._check_marks()
        if exclude >= 0 and not self._static[exclude]:
            exclude = -1  # a routing robot is no static disc: excluding it changes nothing
        memo_key = (points, reach, exclude)
        hit = self._static_memo.get(memo_key)
        if hit is not None:
            return hit
        at, static, discs = self._at_position, self._static, self._discs
        if len(points) == 1 and (k := at.get(tuple(points[0]))) is not None:
            near = tuple(discs[j] for j in rows[k] if static[j] and j != exclude)  # sorted rows
        else:
            found: set[int] = set()
            for point in points:
                k = at.get(tuple(point))
                found.update(
                    rows[k] if k is not None else self._kdtree_now().query_ball_point(point, reach)
                )
            near = tuple(discs[j] for j in sorted(found) if static[j] and j != exclude)
        self._static_memo[memo_key] = near
        return near

    def _check_marks(self) -> None:
        """Drop :meth:`static_near`'s answers after a routing mark or a death."""
        w = self.world
        state = (self.routing.tobytes(), w.alive.tobytes())
        if state != self._memo_state:  # a mark or a death since: the answers may differ
            self._memo_state = state
            self._static_memo.clear()
            self._static = (~self.routing | ~w.alive).tolist()

    def _kdtree_now(self) -> cKDTree:
        self._refresh_near()
        assert self._kdtree is not None
        return self._kdtree

    def _refresh_near(self) -> None:
        """A new tick, new positions: drop the neighbour lists of the last one."""
        w = self.world
        if self._near_tick != w.tick:
            self._near_tick = w.tick
            self._near.clear()
            self._static_memo.clear()
            self._kdtree = cKDTree(w.position)
            xy = w.position.tolist()
            self._at_position = {(x, y): k for k, (x, y) in enumerate(xy)}
            self._discs = [(x, y, r) for (x, y), r in zip(xy, w.radius.tolist(), strict=True)]

    def _near_rows(self, reach: float) -> list[list[int]]:
        """Every robot's neighbours within ``reach`` (sorted), for this tick's positions."""
        self._refresh_near()
        w = self.world
        rows = self._near.get(reach)
        if rows is None:
            assert self._kdtree is not None
            found = self._kdtree.query_ball_point(w.position, reach, return_sorted=True)
            rows = self._near[reach] = list(found)
        return rows

    def _update_clearance(self) -> None:
        w = self.world
        alive = np.flatnonzero(w.alive)
        self.gap[:] = np.inf
        self.away[:] = 0.0
        if len(alive) < 2:
            return
        pos = w.position[alive]
        # With every robot alive the tick's neighbour tree holds these very points.
        tree = self._kdtree_now() if len(alive) == w.n else cKDTree(pos)
        dist, idx = tree.query(pos, k=2)
        j = alive[idx[:, 1]]
        gap = dist[:, 1] - (w.radius[alive] + w.radius[j])
        self.gap[alive] = gap
        vec = w.position[alive] - w.position[j]
        norm = np.maximum(np.linalg.norm(vec, axis=1), 1e-12)
        self.away[alive] = vec / norm[:, None]

    # ------------------------------------------------------------------ the loop

    def step(self) -> None:
        """One tick, phase by phase; the runtime's world calls the same phases around its
        remote deliberation (``sass_bt.runtime.world``)."""
        self.perceive()
        self.deliberate()
        self.charge_routing_round()
        self.execute()
        self.record(self.stages())

    def perceive(self) -> None:
        """Open a tick: release tasks and failures, notice losses and re-joins, clear the
        commands and the routing marks, and measure every robot's clearance."""
        w = self.world
        self.metrics.new_tick(w.tick)
        self._cache.clear()
        released = w.release_tasks()
        w.apply_failures()
        if released:
            self.bump_epoch("task released")
        self._notice_losses()
        self._notice_rejoins()
        self.commands[:] = 0.0
        self.routing[:] = False
        self._update_clearance()
        self._goal_before = w.goal.copy()

    def deliberate(self) -> None:
        """Tick the trees of the awake robots, then run the radio's exchanges between
        rounds, until no robot received a delivery or asked for another round."""
        w = self.world
        pending = [k for k in np.flatnonzero(w.alive).tolist() if self._awake(k)]
        for _ in range(self.scenario.negotiation.rounds_per_tick):
            self.tick_trees(pending)
            delivered = self.medium.exchange()
            again = {k for k in pending if self.robots[k].wants_round}
            pending = sorted(k for k in delivered | again if w.alive[k])
            if not pending:
                break
        self.medium.end_tick()

    def tick_trees(self, robots: list[int]) -> None:
        """One deliberation round of the trees of robot indices ``robots``."""
        storage, tick = self._storage, self.world.tick
        # Routing marks and deaths change only between rounds (marks below, deaths when the
        # radio charges its exchanges or the world moves): checked once for the whole round.
        self._check_marks()
        self._marks_hold = True
        try:
            for k in robots:
                io = self.robots[k]
                io.wants_round = False
                io.asleep = False
                self.behaviour_trees[k].tick()
        finally:
            self._marks_hold = False
        # A robot that offered a route this tick is no static obstacle to the others.
        for k in robots:
            if storage.get(self._routing_key[k]) == tick:
                self.routing[k] = True

    def execute(self) -> None:
        """Apply the commanded steps (behind the world's guard), record the formations
        that formed and advance the tasks' timers."""
        w = self.world
        w.execute(self.commands)
        self._record_formations(self._goal_before)
        assigned = w.assigned.copy()
        if w.advance_tasks():
            # Its group stands by; the others carry on. Only a release or a loss reselects.
            self._refresh_tasks()
            # A seated robot sleeps through its task; when the task is done its tree has
            # something to say (it stands by), so it is ticked again as if it had never slept.
            for k in np.flatnonzero((assigned != 0) & (w.assigned == 0)).tolist():
                self.robots[k].asleep = False

    def record(self, stages: list[str]) -> None:
        """Close the tick: tell the observers, record the trace row, advance the clock."""
        for observe in self.observers:
            observe(self)
        self.trace.record(self.world, stages)
        self.world.tick += 1

    def stages(self) -> list[str]:
        """What each robot is doing, as its tree last said through its ``activity`` port."""
        w, storage = self.world, self._storage
        return [
            storage.get(self._activity[k], "idle") if w.alive[k] else "dead" for k in range(w.n)
        ]

    def charge_routing_round(self) -> None:
        """Under ``negotiation.routing_round: broadcast``, charge the authors' routing round
        of this tick (nothing otherwise).

        The authors' routing round, charged per exchange: every robot with a goal or a
        seat (routing or seated) broadcasts its coordinates, its step rectangle and its
        conflict set (3 exchanges); members of a conflict set then exchange task ids,
        batteries, queues, agreement and the deadlock flag (5 more). Each exchange costs a
        participant one ``comm_round``."""
        if not (self.broadcast_routing and self.routing.any()):
            return
        w = self.world
        has_goal = ~np.isnan(w.goal[:, 0])
        idx = np.flatnonzero(w.alive & (has_goal | w.seated | self.routing))
        routing = self.routing[idx]
        steps = np.zeros((len(idx), 2))
        if routing.any():
            moving = idx[routing]
            steps[routing] = geometry.step_toward(
                w.position[moving], w.goal[moving], w.step_length[moving]
            )
        sets = rectangle_conflict_sets(w.position[idx], steps, w.radius[idx], routing)
        exchanges = np.full(len(idx), 3, dtype=np.int64)
        for members in sets:
            exchanges[members] += 5
        w.charge_comm(idx, exchanges)
        self.metrics.counts["exchange.routing"] += int(exchanges.sum())

    def wrecks(self) -> tuple[tuple[float, float], ...]:
        w = self.world
        return tuple(
            (float(w.position[k, 0]), float(w.position[k, 1])) for k in sorted(self.noticed)
        )

    def _notice_losses(self) -> None:
        """The others notice a dead robot once its heartbeats have been missing long enough."""
        w = self.world
        timeout = self.scenario.comm.heartbeat_timeout
        due = np.flatnonzero(~w.alive & (w.died_at >= 0) & (w.tick - w.died_at >= timeout))
        fresh = [int(k) for k in due.tolist() if int(k) not in self.noticed]
        for k in fresh:
            self.noticed[k] = w.tick
        if fresh:
            names = ", ".join(str(k + 1) for k in fresh)
            self.bump_epoch(f"robot {names} lost (heartbeats missed for {timeout} ticks)")

    def _notice_rejoins(self) -> None:
        """Partitions that meet again reconcile: a merge of communication components."""
        from ..comm.graph import _fits_in_range, components, unit_disk_graph

        w = self.world
        alive = np.flatnonzero(w.alive)
        if len(alive) < 2:
            return
        pos, ranges = w.position[alive], w.comm_range[alive]
        if _fits_in_range(pos, ranges):  # everyone hears everyone: one component, no graph
            labels = np.zeros(len(alive), dtype=np.int32)
            count = 1
        else:
            labels = components(unit_disk_graph(pos, ranges))
            count = int(labels.max()) + 1
        if 0 < count < self._components and self._components != 1 << 30:
            # Reconcile only where robots that now hear each other act on different plans.
            for label in range(count):
                plans = {
                    self.plan_of[k] for k in alive[labels == label].tolist() if k in self.plan_of
                }
                if len(plans) > 1:
                    self.bump_epoch(
                        f"partitions re-joined with different plans ({self._components} -> "
                        f"{count} groups)"
                    )
                    break
        self._components = count

    def _awake(self, k: int) -> bool:
        """A sleeping robot wakes on a new epoch, a low battery or a disc in contact."""
        io = self.robots[k]
        if not io.asleep:
            return True
        w = self.world
        if (
            io.slept_epoch != self.epoch
            or w.battery[k] <= self._storage.get(self._critical_key[k], 0.0)
            or self.gap[k] < 0.0
        ):
            io.asleep = False
            return True
        return False

    def _record_formations(self, goal_before: np.ndarray) -> None:
        """Formation distance of each newly formed group against the optimum."""
        from planners.hungarian import optimal_formation_distance

        w = self.world
        new = np.flatnonzero(np.any(goal_before != w.goal, axis=1) & ~np.isnan(w.goal[:, 0]))
        for tid in sorted(set(w.assigned[new].tolist())):
            if tid == 0:
                continue
            members = np.flatnonzero((w.assigned == tid) & w.alive)
            if not np.all(np.isin(members, new)):
                continue
            start = w.position[members] - w.last_step[members]
            planned = float(np.linalg.norm(start - w.goal[members], axis=1).sum())
            best = optimal_formation_distance(start, w.goal[members])
            self.formation_records.append((w.tick, tid, planned, best))
            self.formations.append(
                {
                    "tick": w.tick,
                    "task": tid,
                    "members": (members + 1).tolist(),
                    "goals": w.goal[members].tolist(),
                }
            )

    def run(self, *, progress: bool = False) -> RunResult:
        from .summary import summarise

        w = self.world
        limit = self.scenario.tick_limit
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=limit, desc=self.scenario.name, unit="tick", leave=False)
        status = "tick_limit"
        # The fleet lives for the whole run and its trees hold reference cycles, so every
        # full pass of the collector walked all of it (0.55 s a pass at 1000 robots): keep
        # what exists now out of those passes until the run ends.
        gc.freeze()
        try:
            status = run_mission(
                w,
                self.step,
                limit,
                None if bar is None else bar.update,
                stall_ticks=self.scenario.stall_ticks,
            )
        finally:
            gc.unfreeze()
            if bar is not None:
                bar.total = bar.n  # the bar ends where the mission did, not at tick_limit
                bar.refresh()
                bar.close()
            self.close()
        summary = summarise(self, status)
        return RunResult(self.scenario, status, w.tick, summary, self.trace)

    def close(self) -> None:
        """Drop this run's keys and blackboard clients from py_trees' process-wide blackboard.

        Not ``Client.unregister(clear=True)``: py_trees 2.6 fails on the second client key
        that a literal port registers (its metadata is already gone).
        """
        bb = py_trees.blackboard.Blackboard
        prefix = self.namespace + "/"
        for key in [k for k in bb.storage if k.startswith(prefix)]:
            bb.unset(key)
        for key in [k for k in bb.metadata if k.startswith(prefix)]:
            del bb.metadata[key]
        for root in self.trees:
            for node in root.iterate():
                for client in node.blackboards:
                    bb.clients.pop(client.id(), None)


def run_scenario(
    scenario: Scenario, *, tree: str | Path | None = None, progress: bool = False
) -> RunResult:
    return Simulation(scenario, tree=tree).run(progress=progress)


__all__ = ["RunResult", "Simulation", "TaskStatus", "run_scenario"]
