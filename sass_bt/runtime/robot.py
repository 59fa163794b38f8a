"""A robot process: its own tree, ticked against the world over the network.

:class:`NetworkRobot` is the :class:`~sass_bt.behaviours.protocol.RobotProtocol` of a robot
that is a separate program. It senses through the world's per-round snapshot (its own
state, the discs around it, the tasks announced), talks by running DCM with the neighbours
the world names, plans with its own planners, and acts by sending one command message per
deliberation round. :class:`RobotNode` is the process's loop around it.
"""

from __future__ import annotations

import logging
import os
import queue
import time
from collections.abc import Callable, Hashable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import py_trees
from scipy.spatial import cKDTree

from ..behaviours.ports import robot_key
from ..behaviours.protocol import Delivery, Disc
from ..negotiation import SortKey, law_keys, plan_digest
from ..planning import registry
from ..planning.api import Point, RobotInfo, TaskInfo
from ..scenario.schema import Scenario, resolve_path
from ..trees import build_tree, load_tree_file
from . import keys
from .bus import LOOPBACK, Bus

log = logging.getLogger("sass_bt.runtime")


class NetworkRobot:
    """Robot ``robot_id`` as its own tree sees the world, from a separate process."""

    def __init__(self, scenario: Scenario, robot_id: int, *, rng: np.random.Generator) -> None:
        self.scenario = scenario
        self.index = robot_id - 1
        self.id = robot_id
        self.wants_round = False
        self.asleep = False
        self.slept_tasks: tuple[int, ...] = ()
        self.slept_epoch = -1
        # The robot ports its tree writes (activity, routing, critical_level): see
        # sass_bt.behaviours.ports.ROBOT_PORTS; set by RobotNode once the tree is built.
        self.namespace = ""
        self._rng = rng
        self._planners = {
            kind: registry.create(kind, name, scenario.planner_params.get(kind))
            for kind, name in scenario.planners.items()
        }
        self._extra: dict[tuple[str, str], Any] = {}
        self._cache: dict[tuple[str, str, Hashable], Any] = {}
        self._radius = scenario.radius.astype(float)
        self._step = scenario.step.astype(float)
        self._capabilities = scenario.capabilities
        # The world's snapshot of this round (see WorldNode._snapshot).
        self.view: dict[str, Any] = {}
        self._kdtree: cKDTree | None = None
        self.inbox: dict[str, Delivery] = {}
        self._bumps = 0
        self.clear_round()

    # ---------------------------------------------------------------- the world's view

    def new_view(self, view: dict[str, Any], *, new_tick: bool) -> None:
        self.view = view
        self._bumps = 0
        if new_tick:
            self._kdtree = None
            self._cache.clear()
            self.inbox.clear()

    def port(self, name: str, default: Any = None) -> Any:
        """What this robot's tree last wrote on one of its robot ports."""
        return py_trees.blackboard.Blackboard.storage.get(robot_key(self.namespace, name), default)

    def now(self) -> int:
        """The world's tick: a robot perceives once per tick."""
        return int(self.view.get("tick", -1))

    def clear_round(self) -> None:
        """Forget what this round's command message carries."""
        self.posts: dict[str, tuple[Any, float | None]] = {}
        self.act: dict[str, Any] = {"replans": [], "reports": []}

    def awake(self) -> bool:
        """A sleeping robot wakes on a new epoch, a low battery, a disc in contact or a
        finished task (a seated robot then stands by, as the simulator wakes it to)."""
        if not self.asleep:
            return True
        if (
            self.slept_epoch != self.epoch()
            or self.battery <= self.port("critical_level", 0.0)
            or float(self.view["gap"][self.index]) < 0.0
            or self.slept_tasks != self._task_ids()
        ):
            self.asleep = False
            return True
        return False

    # ---------------------------------------------------------------- sense

    def sense(self, task: int = 0) -> RobotInfo:
        pos = self.position
        return RobotInfo(
            id=self.id,
            position=(float(pos[0]), float(pos[1])),
            battery=self.battery,
            capabilities=self.capabilities,
            task=task or None,
            radius=self.radius,
            stalled=int(self.view["stalled"][self.index]),
        )

    @property
    def position(self) -> np.ndarray:
        pos: np.ndarray = self.view["position"][self.index]
        return pos

    @property
    def battery(self) -> float:
        return float(self.view["battery"][self.index])

    @property
    def step_length(self) -> float:
        return float(self._step[self.index])

    @property
    def radius(self) -> float:
        return float(self._radius[self.index])

    @property
    def capabilities(self) -> frozenset[str]:
        return self._capabilities[self.index]

    def released_tasks(self) -> tuple[TaskInfo, ...]:
        tasks: tuple[TaskInfo, ...] = self.view["tasks"]
        return tasks

    def epoch(self) -> int:
        return int(self.view["epoch"]) + self._bumps

    def nearest_clearance(self) -> tuple[float, np.ndarray]:
        return float(self.view["gap"][self.index]), self.view["away"][self.index]

    def static_neighbours(self, reach: float) -> tuple[Disc, ...]:
        here = self.position
        return self.static_near(((float(here[0]), float(here[1])),), reach)

    def static_near(self, points: tuple[Point, ...], reach: float) -> tuple[Disc, ...]:
        position = self.view["position"]
        if self._kdtree is None:
            self._kdtree = cKDTree(position)
        n = len(position)
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        mask = np.zeros(n, dtype=bool)
        for hit in self._kdtree.query_ball_point(pts, reach):
            mask[hit] = True
        routing = np.zeros(n, dtype=bool)
        routing[np.asarray(self.view["routing"], dtype=np.int64) - 1] = True
        mask &= ~routing | ~self.view["alive"]
        mask[self.index] = False
        near = np.flatnonzero(mask)
        if near.size == 0:
            return ()
        xy = position[near].tolist()
        return tuple((x, y, r) for (x, y), r in zip(xy, self._radius[near].tolist(), strict=True))

    def wrecks(self) -> tuple[Point, ...]:
        position = self.view["position"]
        return tuple(
            (float(position[i - 1, 0]), float(position[i - 1, 1])) for i in self.view["wrecks"]
        )

    def priority_keys(self) -> list[SortKey]:
        sc = self.scenario
        return law_keys(
            sc.law,
            task_rank=self.view["task_rank"],
            battery_resolution=sc.negotiation.battery_resolution,
            stall_patience=sc.negotiation.stall_patience,
            joint=sc.negotiation.sort == "joint",
        )

    @property
    def routing_round(self) -> str:
        """``broadcast`` (the authors' routing round) or ``local``."""
        return self.scenario.negotiation.routing_round

    @property
    def formation_gap(self) -> float:
        """Free robot radii kept between seated neighbours."""
        return self.scenario.formation_gap

    @property
    def energy_policy(self) -> tuple[float, float]:
        e = self.scenario.energy
        return e.critical, e.resume

    def chargers(self) -> tuple[Disc, ...]:
        return tuple((c.position[0], c.position[1], c.radius) for c in self.scenario.chargers)

    # ---------------------------------------------------------------- talk

    def post(self, topic: str, datum: Any, *, reach: float | None = None) -> None:
        self.posts[topic] = (datum, reach)

    def take(self, topic: str) -> Delivery | None:
        return self.inbox.pop(topic, None)

    def request_round(self) -> None:
        self.wants_round = True

    # ---------------------------------------------------------------- plan

    def plan(self, kind: str, request: Hashable, planner: str = "") -> Any:
        key = (kind, planner, request)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        if planner:
            inst = self._extra.get((kind, planner))
            if inst is None:
                inst = self._extra[(kind, planner)] = registry.create(kind, planner)
        else:
            inst = self._planners[kind]
        result = inst.plan(request, rng=self._rng)
        self._cache[key] = result
        return result

    def shared(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        hit = self._cache.get(("shared", "", key))
        if hit is None:
            hit = self._cache[("shared", "", key)] = compute()
        return hit

    # ---------------------------------------------------------------- act

    def command(self, step: Point) -> None:
        self.act["step"] = [float(step[0]), float(step[1])]

    def set_assignment(self, task: int, goal: Point | None) -> None:
        self.act["assignment"] = [
            int(task),
            None if goal is None else [float(goal[0]), float(goal[1])],
        ]

    def adopt_plan(self, plan: Hashable) -> None:
        self.act["plan"] = plan_digest(plan)

    def charge(self) -> None:
        self.act["charge"] = True

    def sleep(self) -> None:
        self.asleep = True
        self.slept_epoch = self.epoch()
        self.slept_tasks = self._task_ids()

    def _task_ids(self) -> tuple[int, ...]:
        return tuple(t.id for t in self.released_tasks())

    def request_replan(self, reason: str = "") -> None:
        self.act["replans"].append(reason or f"robot {self.id} released its task")
        self._bumps += 1

    def report(self, event: str, key: Hashable = None, count: int = 1) -> None:
        self.act["reports"].append([event, key, count])


def _before(at: tuple[int, int]) -> tuple[int, int]:
    """The (tick, round) just before ``at`` in the order of rounds."""
    return (at[0], at[1] - 1)


class RobotNode:
    """The process of robot ``robot_id``: join the run, then serve ticks and exchanges."""

    def __init__(
        self,
        scenario: Scenario,
        robot_id: int,
        *,
        run: str,
        tree: str | Path | None = None,
        connect: Sequence[str] = (),
        listen: Sequence[str] = (LOOPBACK,),
        round_timeout: float = 5.0,
        record_tree: bool = False,
    ) -> None:
        if not 1 <= robot_id <= scenario.n_robots:
            raise ValueError(f"robot id {robot_id} not in 1..{scenario.n_robots}")
        self.run_id = keys.check_run_id(run)
        self.id = robot_id
        self.scenario = scenario
        seeds = np.random.SeedSequence([scenario.seed, robot_id]).spawn(2)
        self.link_rng = np.random.default_rng(seeds[0])
        self.io = NetworkRobot(scenario, robot_id, rng=np.random.default_rng(seeds[1]))
        tree_path = resolve_path(str(tree or scenario.tree), scenario.path)
        self.root = build_tree(load_tree_file(tree_path), namespace=f"/{run}/robot_{robot_id}")
        self.io.namespace = f"/{run}/robot_{robot_id}"
        for node in self.root.iterate():
            node.setup(robot=self.io)
        self.recorder = None
        if record_tree:
            from ..trees.recorder import StatusRecorder

            self.recorder = StatusRecorder([self.root] * scenario.n_robots, robots=[robot_id])
        self.round_timeout = round_timeout
        self.state = "joining"  # joining -> alive -> dead (a dead process only waits for stop)
        self.tick = -1
        self._dcm: dict[tuple[int, int, str, int], dict[int, dict[str, Any]]] = {}
        self._control: list[dict[str, Any]] = []
        self._posted: dict[str, tuple[Any, float | None]] = {}
        self._served: dict[str, tuple[int, int]] = {}
        self.bus = Bus(run, listen=listen, connect=connect)
        self.bus.subscribe(keys.tick(run))
        self.bus.subscribe(keys.exchange(run))
        self.bus.subscribe(keys.control(run))
        self.bus.subscribe(keys.post(run, "*", "**"), accept=self._from_other)

    def _from_other(self, name: str, msg: dict[str, Any]) -> bool:
        return msg["kind"] == "dcm" and keys.robot_of(self.run_id, name) == msg["robot"] != self.id

    # ---------------------------------------------------------------- loop

    def serve(self, *, join_timeout: float = 120.0) -> int:
        """Run until the world says stop (0) or is silent past ``join_timeout`` (1)."""
        try:
            return self._serve(join_timeout)
        finally:
            self.bus.close()

    def _serve(self, join_timeout: float) -> int:
        last_heard = time.monotonic()
        self._hello()
        while True:
            msg = self._next(timeout=0.25)
            now = time.monotonic()
            if msg is None:
                if self.state == "joining":
                    self._hello()
                if now - last_heard > join_timeout:
                    log.error("robot %d: no word from the world for %.0f s", self.id, join_timeout)
                    return 1
                continue
            last_heard = now
            kind = msg["kind"]
            if kind == "stop":
                self._finish(msg)
                return 0
            if kind == "tick":
                self._on_tick(msg)
            elif kind == "exchange":
                self._on_exchange(msg)

    def _hello(self) -> None:
        self.bus.publish(
            keys.heartbeat(self.run_id, self.id),
            "hello",
            robot=self.id,
            pid=os.getpid(),
            fresh=True,
        )

    def _next(self, timeout: float) -> dict[str, Any] | None:
        """The next control message (tick, exchange, stop); DCM posts go to their buffer."""
        if self._control:
            return self._control.pop(0)
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            try:
                _, msg = self.bus.inbox.get(timeout=left)
            except queue.Empty:
                return None
            if msg["kind"] == "dcm":
                self._buffer(msg)
            else:
                return msg

    def _buffer(self, msg: dict[str, Any]) -> None:
        if (msg["tick"], msg["round"]) < (self.tick, 0):
            return
        slot = (msg["tick"], msg["round"], msg["topic"], msg["sub"])
        self._dcm.setdefault(slot, {})[msg["robot"]] = msg

    def _fresh(self, kind: str, msg: dict[str, Any]) -> bool:
        """Each (tick, round) of a kind is served once: a late or repeated copy is stale,
        and so is an exchange of a round older than the last tick message (paths between
        peers may reorder messages on different keys)."""
        at = (msg["tick"], msg["round"])
        last = self._served.get(kind, (-1, -1))
        if kind == "exchange":
            last = max(last, _before(self._served.get("tick", (-1, -1))))
        if at <= last:
            log.info("robot %d: stale %s message %s dropped", self.id, kind, at)
            return False
        self._served[kind] = at
        return True

    def _on_tick(self, msg: dict[str, Any]) -> None:
        if not self._fresh("tick", msg):
            return
        view = msg["world"]
        tick, rnd = msg["tick"], msg["round"]
        view["epoch"] = msg["epoch"]
        view["tick"] = tick
        new_tick = tick != self.tick
        if new_tick and self.recorder is not None and self.tick >= 0 and self.state == "alive":
            self.recorder.snapshot(self.tick)
        self.tick = tick
        if new_tick:
            self._dcm = {k: v for k, v in self._dcm.items() if k[0] >= tick}
            self._posted = {}
        alive = bool(view["alive"][self.id - 1])
        if self.state == "joining":
            if not alive:
                self._hello()
                return
            self.state = "alive"
            log.info("robot %d: joined at tick %d", self.id, tick)
        elif self.state == "alive" and not alive:
            self.state = "dead"
            log.info("robot %d: dead at tick %d", self.id, tick)
        if self.state != "alive":
            return
        io = self.io
        io.new_view(view, new_tick=new_tick)
        if new_tick:
            self.bus.publish(
                keys.heartbeat(self.run_id, self.id), "heartbeat", robot=self.id, tick=tick
            )
        pending = view["pending"]
        ticked = False
        if (rnd == 0 and io.awake()) or (rnd > 0 and self.id in pending):
            io.wants_round = False
            io.asleep = False
            self.root.tick_once()
            ticked = True
        elif rnd > 0:
            return
        act = io.act
        act["stage"] = io.port("activity", "idle")
        act["routing"] = io.port("routing") == tick
        act["wants_round"] = io.wants_round
        act["posts"] = sorted([topic, reach] for topic, (_, reach) in io.posts.items())
        self.bus.publish(
            keys.command(self.run_id, self.id),
            "command",
            robot=self.id,
            tick=tick,
            round=rnd,
            ticked=ticked,
            act=act,
        )
        self._posted = dict(io.posts)
        io.clear_round()

    # ---------------------------------------------------------------- DCM

    def _on_exchange(self, msg: dict[str, Any]) -> None:
        if self.state != "alive" or not self._fresh("exchange", msg):
            return
        tick, rnd = msg["tick"], msg["round"]
        report: dict[str, Any] = {}
        posted = self._posted
        for entry in msg["topics"]:
            members: list[int] = entry["members"]
            if self.id not in members:
                continue
            row = members.index(self.id)
            topic = entry["topic"]
            relay = self.id in entry["relays"]
            datum = None if relay else posted.get(topic, (None, None))[0]
            delivery, stats = self._dcm_exchange(
                tick,
                rnd,
                topic,
                datum,
                neighbours=entry["neighbours"][row],
                need=entry["expected"][row],
            )
            if not relay:
                items = delivery
                self.io.inbox[topic] = Delivery(
                    (
                        (self.id, datum),
                        *[
                            (j, items[j])
                            for j in sorted(items)
                            if j != self.id and j not in entry["relays"]
                        ],
                    ),
                    stats["complete"],
                    entry["participants"],
                )
            stats["delivered"] = not relay
            report[topic] = stats
        self._posted = {}
        self.bus.publish(
            keys.robot_state(self.run_id, self.id),
            "state",
            robot=self.id,
            tick=tick,
            round=rnd,
            topics=report,
        )

    def _dcm_exchange(
        self, tick: int, rnd: int, topic: str, datum: Any, *, neighbours: list[int], need: int
    ) -> tuple[dict[int, Any], dict[str, Any]]:
        """DCM (Alg. 1) as robot ``self.id`` runs it: publish what it holds each round,
        merge what its neighbours held at the start of the round, until it holds ``need``
        data or gives up (the semantics of :func:`sass_bt.comm.dcm.dcm`, one robot's share).

        Each message says whether its sender is active and whether it will publish the next
        round (``more``: it is active, or a neighbour was active a round ago, so a neighbour
        may still need it). A robot waits only for the messages announced that way; one
        silent past the round deadline has left the exchange. Link loss drops a message's
        data (drawn from this robot's own generator), not its flags.
        """
        comm = self.scenario.comm
        loss, patience = float(comm.loss), comm.patience
        known: dict[int, Any] = {self.id: datum}
        nbrs = sorted(neighbours)
        announced = set(nbrs)  # who publishes this round (everyone in round 1)
        heard_active = True  # a neighbour was active last round (round 0: assume so)
        will_publish = True
        gave_up = False
        stale = rounds = messages = lost = retried = 0
        last_lost: set[int] = set()
        waits: list[float] = []
        key = keys.post(self.run_id, self.id, topic)
        for sub in range(1, comm.max_rounds + 1):
            if not will_publish:
                break
            active = not gave_up and len(known) < need
            will_publish = active or heard_active
            data = [[j, known[j]] for j in sorted(known)]
            sent = time.perf_counter()
            self.bus.publish(
                key,
                "dcm",
                robot=self.id,
                tick=tick,
                round=rnd,
                topic=topic,
                sub=sub,
                active=active,
                more=will_publish,
                data=data,
            )
            heard = self._collect((tick, rnd, topic, sub), announced)
            if announced:
                waits.append(time.perf_counter() - sent)
            for j in sorted(announced - heard.keys()):
                log.warning(
                    "robot %d: neighbour %d silent in %s round %d: left the exchange",
                    self.id,
                    j,
                    topic,
                    sub,
                )
                nbrs.remove(j)
            heard_active = any(m["active"] for m in heard.values())
            announced = {j for j, m in heard.items() if m["more"]}
            if not active:
                continue
            rounds += 1
            messages += len(nbrs)
            before = len(known)
            merged: dict[int, Any] = {}
            for j in nbrs:
                if j not in heard:
                    continue
                if loss > 0.0:
                    dropped = bool(self.link_rng.random() < loss)
                    retried += j in last_lost
                    if dropped:
                        last_lost.add(j)
                        lost += 1
                        continue
                    last_lost.discard(j)
                for pair in heard[j]["data"]:
                    merged.setdefault(pair[0], pair[1])
            for j, value in merged.items():
                known.setdefault(j, value)
            if patience is not None:
                stale = 0 if len(known) > before else stale + 1
                gave_up = stale >= patience
        stats = {
            "rounds": rounds,
            "messages": messages,
            "lost": lost,
            "retried": retried,
            "complete": len(known) >= need,
            "waits": waits,
        }
        return known, stats

    def _collect(self, slot: tuple[int, int, str, int], want: set[int]) -> dict[int, Any]:
        deadline = time.monotonic() + self.round_timeout
        while True:
            got = self._dcm.get(slot, {})
            if want <= got.keys():
                return {j: got[j] for j in want}
            left = deadline - time.monotonic()
            if left <= 0:
                return {j: got[j] for j in want if j in got}
            try:
                _, msg = self.bus.inbox.get(timeout=left)
            except queue.Empty:
                continue
            if msg["kind"] == "dcm":
                self._buffer(msg)
            else:
                self._control.append(msg)

    # ---------------------------------------------------------------- end

    def _finish(self, msg: dict[str, Any]) -> None:
        if self.recorder is not None and self.state != "joining":
            if self.state == "alive" and self.tick >= 0:
                self.recorder.snapshot(self.tick)
            recording = self.recorder.to_json()["robots"].get(str(self.id), {})
            self.bus.publish(
                keys.heartbeat(self.run_id, self.id),
                "tree_status",
                robot=self.id,
                recording=recording,
            )
            time.sleep(0.05)
        py_trees.blackboard.Blackboard.storage.clear()
