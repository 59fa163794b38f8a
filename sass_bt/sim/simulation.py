"""The simulator: owns the world, the radio, the seeded RNG and one py_trees tree per robot.

One tick: release tasks and failures; tick every live robot's tree; between deliberation
rounds, run the exchanges the robots posted (DCM) and tick again the robots that wait on
one; apply the commanded steps behind the safety guard; charge energy; advance the tasks'
timers; record the trace.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Callable, Hashable
from pathlib import Path
from typing import Any

import numpy as np
import py_trees
from scipy.spatial import cKDTree

from .. import geometry
from ..comm.radio import Medium
from ..negotiation import rectangle_conflict_sets, task_ranks
from ..planning import registry
from ..planning.api import TaskInfo
from ..scenario.schema import Scenario, resolve_path
from ..trees import build_tree, load_tree_file
from .metrics import Metrics
from .robot import RobotInterface
from .trace import Trace
from .world import TaskStatus, World

_SIM_IDS = itertools.count(1)


@dataclasses.dataclass
class RunResult:
    scenario: Scenario
    status: str
    ticks: int
    summary: dict[str, Any]
    trace: Trace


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
        self.tree_doc = load_tree_file(tree_path)
        self.namespace = f"/sim_{next(_SIM_IDS)}"
        n = self.world.n
        self.robots = [RobotInterface(self, k) for k in range(n)]
        self.trees: list[py_trees.behaviour.Behaviour] = []
        for k, io in enumerate(self.robots):
            root = build_tree(self.tree_doc, namespace=f"{self.namespace}/robot_{k + 1}")
            for node in root.iterate():
                node.setup(robot=io)
            self.trees.append(root)
        self.commands = np.zeros((n, 2))
        self.noticed: dict[int, int] = {}
        self._kdtree: cKDTree | None = None
        self.plan_of: dict[int, int] = {}
        self._components = 1 << 30

        self._gap = np.full(n, np.inf)
        self._away = np.zeros((n, 2))
        self._routing = np.zeros(n, dtype=bool)
        self.formation_records: list[tuple[int, int, float, float]] = []
        self.formations: list[dict[str, Any]] = []
        self.trace = Trace(n)
        self.recorder = None
        if record_tree:
            from ..trees.recorder import StatusRecorder

            self.recorder = StatusRecorder(self.trees)
        # Called with the simulation at the end of every tick (e.g. the replay's timeline).
        self.observers: list[Callable[[Simulation], None]] = []
        self._refresh_tasks()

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
        return float(self._gap[k]), self._away[k]

    def static_near(
        self, points: tuple[tuple[float, float], ...], reach: float, exclude: int = -1
    ) -> tuple[tuple[float, float, float], ...]:
        w = self.world
        if self._kdtree is None:
            self._kdtree = cKDTree(w.position)
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        mask = np.zeros(w.n, dtype=bool)
        for hit in self._kdtree.query_ball_point(pts, reach):
            mask[hit] = True
        mask &= ~self._routing | ~w.alive
        if exclude >= 0:
            mask[exclude] = False
        near = np.flatnonzero(mask)
        if near.size == 0:
            return ()
        xy = w.position[near].tolist()
        return tuple((x, y, r) for (x, y), r in zip(xy, w.radius[near].tolist(), strict=True))

    def _update_clearance(self) -> None:
        w = self.world
        alive = np.flatnonzero(w.alive)
        self._gap[:] = np.inf
        self._away[:] = 0.0
        if len(alive) < 2:
            return
        pos = w.position[alive]
        dist, idx = cKDTree(pos).query(pos, k=2)
        j = alive[idx[:, 1]]
        gap = dist[:, 1] - (w.radius[alive] + w.radius[j])
        self._gap[alive] = gap
        vec = w.position[alive] - w.position[j]
        norm = np.maximum(np.linalg.norm(vec, axis=1), 1e-12)
        self._away[alive] = vec / norm[:, None]

    # ------------------------------------------------------------------ the loop

    def step(self) -> None:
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
        self._routing[:] = False
        self._update_clearance()
        self._kdtree = None
        goal_before = w.goal.copy()
        pending = [k for k in np.flatnonzero(w.alive).tolist() if self._awake(k)]
        rounds = self.scenario.negotiation.rounds_per_tick
        for rnd in range(rounds):
            for k in pending:
                io = self.robots[k]
                io.wants_round = False
                io.asleep = False
                _entry(self.trees[k], rnd).tick_once()
            self._routing[self.medium.posters("route")] = True
            delivered = self.medium.exchange()
            again = {k for k in pending if self.robots[k].wants_round}
            pending = sorted(k for k in delivered | again if w.alive[k])
            if not pending:
                break
        self.medium.end_tick()
        if self.broadcast_routing and self._routing.any():
            self._charge_routing_round()
        w.execute(self.commands)
        self._record_formations(goal_before)
        if w.advance_tasks():
            # Its group stands by; the others carry on. Only a release or a loss reselects.
            self._refresh_tasks()
        if self.recorder is not None:
            self.recorder.snapshot(w.tick)
        for observe in self.observers:
            observe(self)
        self.trace.record(w, [self.robots[k].stage if w.alive[k] else "dead" for k in range(w.n)])
        w.tick += 1

    def _charge_routing_round(self) -> None:
        """The authors' routing round, charged per exchange: every robot with a goal or a
        seat (routing or seated) broadcasts its coordinates, its step rectangle and its
        conflict set (3 exchanges); members of a conflict set then exchange task ids,
        batteries, queues, agreement and the deadlock flag (5 more). Each exchange costs a
        participant one ``comm_round``."""
        w = self.world
        has_goal = ~np.isnan(w.goal[:, 0])
        idx = np.flatnonzero(w.alive & (has_goal | w.seated | self._routing))
        routing = self._routing[idx]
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
        from ..comm.graph import components, unit_disk_graph

        w = self.world
        alive = np.flatnonzero(w.alive)
        if len(alive) < 2:
            return
        labels = components(unit_disk_graph(w.position[alive], w.comm_range[alive]))
        count = int(labels.max()) + 1 if len(labels) else 0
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
            or w.battery[k] <= io.critical_battery
            or self._gap[k] < 0.0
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
        try:
            while w.tick < limit:
                self.step()
                if bar is not None:
                    bar.update(1)
                if w.mission_done():
                    status = "completed"
                    break
                if not w.alive.any():
                    status = "all_dead"
                    break
        finally:
            if bar is not None:
                bar.close()
            self.close()
        summary = summarise(self, status)
        return RunResult(self.scenario, status, w.tick, summary, self.trace)

    def close(self) -> None:
        """Drop this run's keys from py_trees' process-wide blackboard."""
        storage = py_trees.blackboard.Blackboard.storage
        prefix = self.namespace + "/"
        for key in [k for k in storage if k.startswith(prefix)]:
            py_trees.blackboard.Blackboard.unset(key)
        for root in self.trees:
            for node in root.iterate():
                for client in getattr(node, "blackboards", []):
                    py_trees.blackboard.Blackboard.clients.pop(client.id(), None)


def _entry(root: py_trees.behaviour.Behaviour, rnd: int) -> py_trees.behaviour.Behaviour:
    """Where a deliberation round resumes a robot's tree.

    The first round of a tick ticks the root. A later round only continues the exchange
    the robot waits on: when the root is a sequence without memory whose running child is
    its last (perception and need assessment ran this tick already), it resumes that child.
    """
    if rnd == 0 or not isinstance(root, py_trees.composites.Sequence) or root.memory:
        return root
    child = root.current_child
    if (
        child is not None
        and child is root.children[-1]
        and child.status == py_trees.common.Status.RUNNING
    ):
        return child
    return root


def run_scenario(
    scenario: Scenario, *, tree: str | Path | None = None, progress: bool = False
) -> RunResult:
    return Simulation(scenario, tree=tree).run(progress=progress)


__all__ = ["RunResult", "Simulation", "TaskStatus", "run_scenario"]
