"""The world process: the simulator's clock, physics, guard, books and trace, robots remote.

It holds a :class:`~sass_bt.sim.simulation.Simulation` for its world, metrics, trace and
services (task releases, fault injection, loss notice, clearance, formation records) but
never ticks a tree: each tick it publishes the snapshot, collects one command message per
robot and deliberation round, names who is in range of whom for the round's exchanges,
charges the rounds the robots report, and executes the commanded steps.

Every wait has a deadline: a robot that misses one is lost at that tick (the others
notice after ``comm.heartbeat_timeout`` ticks, as a simulated failure), so one dead
process never blocks the mission.
"""

from __future__ import annotations

import logging
import queue
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..comm.graph import as_adjacency, components
from ..scenario.schema import Scenario
from ..sim.simulation import RunResult, Simulation, run_mission
from . import keys
from .bus import Bus

log = logging.getLogger("sass_bt.runtime")


class WorldNode:
    """The world of run ``run``; robots join by saying hello on their heartbeat key."""

    def __init__(
        self,
        scenario: Scenario,
        *,
        run: str,
        tree: str | Path | None = None,
        listen: Sequence[str] = ("tcp/127.0.0.1:7447",),
        connect: Sequence[str] = (),
        round_timeout: float = 5.0,
        record_tree: bool = False,
    ) -> None:
        self.run_id = keys.check_run_id(run)
        self.scenario = scenario
        self.sim = Simulation(scenario, tree=tree)
        # What each robot's tree last said on its activity port (the trace's stage column).
        self.stage = ["idle"] * self.sim.world.n
        self.round_timeout = round_timeout
        self.record_tree = record_tree
        self.recordings: dict[str, Any] = {}
        self.pids: dict[int, int] = {}
        self._hellos: dict[int, int] = {}
        self.lost: list[tuple[int, int, str]] = []  # (tick, robot id, why)
        self.rejoined: list[tuple[int, int]] = []  # (tick, robot id)
        self.latencies: list[float] = []  # seconds per deliberation round (publish -> all in)
        self.dcm_waits: list[float] = []  # seconds per robot and DCM round (post -> all heard)
        self.bus = Bus(run, listen=listen, connect=connect)
        for key in ("command", "state", "heartbeat"):
            self.bus.subscribe(f"{keys.root(run)}/robot/*/{key}", accept=self._signed)

    def _signed(self, name: str, msg: dict[str, Any]) -> bool:
        """A robot speaks only on its own keys."""
        ok = keys.robot_of(self.run_id, name) == msg.get("robot")
        if not ok:
            log.warning(
                "dropped message on %s: robot %r on another robot's key", name, msg.get("robot")
            )
        return ok and 1 <= int(msg["robot"]) <= self.sim.world.n

    # ---------------------------------------------------------------- the run

    def wait_for_robots(self, timeout: float) -> list[int]:
        """Wait until every robot said hello (or ``timeout``); return the ids missing."""
        n = self.sim.world.n
        deadline = time.monotonic() + timeout
        while len(self._hellos) < n and time.monotonic() < deadline:
            self._pump(min(0.25, max(deadline - time.monotonic(), 0.0)))
        self.pids.update(self._hellos)
        self._hellos.clear()
        return [k + 1 for k in range(n) if k + 1 not in self.pids]

    def wait_for_hello(self, robot: int, timeout: float) -> bool:
        """Hold the clock until robot ``robot`` says hello (e.g. a rebooting process)."""
        deadline = time.monotonic() + timeout
        while robot not in self._hellos and time.monotonic() < deadline:
            self._pump(min(0.1, max(deadline - time.monotonic(), 0.0)))
        return robot in self._hellos

    def run(
        self,
        *,
        join_timeout: float = 60.0,
        tick_limit: int | None = None,
        on_tick: Callable[[WorldNode], None] | None = None,
    ) -> RunResult:
        from ..sim.summary import summarise

        sim, w = self.sim, self.sim.world
        missing = self.wait_for_robots(join_timeout)
        for rid in missing:
            self._lose(rid - 1, "never joined")
        limit = self.scenario.tick_limit if tick_limit is None else tick_limit
        status = "tick_limit"
        try:
            after = None if on_tick is None else (lambda: on_tick(self))
            status = run_mission(w, self.step, limit, after, stall_ticks=sim.scenario.stall_ticks)
        finally:
            self.stop(status)
            sim.close()
        summary = summarise(sim, status)
        return RunResult(self.scenario, status, w.tick, summary, sim.trace)

    def stop(self, status: str) -> None:
        """Tell every robot the run is over; gather their tree recordings; close."""
        self.bus.publish(keys.control(self.run_id), "stop", status=status)
        if self.record_tree:
            want = {k + 1 for k in range(self.sim.world.n) if k + 1 in self.pids}
            deadline = time.monotonic() + self.round_timeout
            while want - self.recordings.keys() and time.monotonic() < deadline:
                self._pump(0.1)
                want = {r for r in want if str(r) not in self.recordings}
        self.bus.close()

    def recording(self) -> dict[str, Any]:
        """The robots' tree status recordings as one document (trees/recorder.py layout)."""
        from ..trees.recorder import FORMAT, STATUSES

        robots = {k: self.recordings[k] for k in sorted(self.recordings, key=int)}
        return {"format": FORMAT, "statuses": list(STATUSES), "robots": robots}

    # ---------------------------------------------------------------- one tick

    def step(self) -> None:
        """The simulator's tick (:meth:`Simulation.step`), its deliberation done remotely."""
        sim = self.sim
        self._admit()
        sim.perceive()
        self.deliberate()
        sim.charge_routing_round()
        sim.execute()
        w = sim.world
        sim.record([self.stage[k] if w.alive[k] else "dead" for k in range(w.n)])

    def deliberate(self) -> None:
        """Rounds of: publish the snapshot, collect every robot's command message, apply
        it, run the exchanges the robots posted; until no robot has more to do."""
        sim, w = self.sim, self.sim.world
        expect = np.flatnonzero(w.alive).tolist()
        pending: list[int] = []
        for rnd in range(self.scenario.negotiation.rounds_per_tick):
            started = time.perf_counter()
            self._publish_tick(rnd, pending)
            replies = self._collect("command", rnd, expect)
            posts: dict[str, dict[int, float | None]] = defaultdict(dict)
            ticked = []
            for k in sorted(replies):
                msg = replies[k]
                if msg["ticked"]:
                    ticked.append(k)
                self._apply(k, msg["act"], posts)
            log.debug(
                "tick %d round %d: ticked %s, posts %s",
                w.tick,
                rnd,
                [k + 1 for k in ticked],
                {t: sorted(p) for t, p in posts.items()},
            )
            # A robot that offered a route this tick is no static obstacle to the others.
            for k in ticked:
                if replies[k]["act"].get("routing"):
                    sim.routing[k] = True
            delivered = self._exchange(rnd, posts) if posts else set()
            self.latencies.append(time.perf_counter() - started)
            again = {k for k in ticked if replies[k]["act"].get("wants_round")}
            pending = sorted(k for k in delivered | again if w.alive[k])
            if not pending:
                break
            expect = pending

    def _publish_tick(self, rnd: int, pending: list[int]) -> None:
        sim, w = self.sim, self.sim.world
        world = {
            "position": w.position,
            "battery": w.battery,
            "alive": w.alive,
            "stalled": w.stalled,
            "gap": sim.gap,
            "away": sim.away,
            "tasks": sim.task_infos(),
            "task_rank": sim.task_rank,
            "wrecks": [k + 1 for k in sorted(sim.noticed)],
            "routing": (np.flatnonzero(sim.routing) + 1).tolist(),
            "pending": [k + 1 for k in pending],
        }
        self.bus.publish(
            keys.tick(self.run_id),
            "tick",
            tick=int(w.tick),
            round=rnd,
            epoch=sim.epoch,
            world=world,
        )

    def _apply(self, k: int, act: dict[str, Any], posts: dict[str, dict[int, Any]]) -> None:
        """What robot ``k``'s tree did this round, applied as the simulator applies it."""
        sim = self.sim
        io = sim.robots[k]
        if isinstance(act.get("stage"), str):
            self.stage[k] = act["stage"]
        step = act.get("step")
        if step is not None:
            io.command((float(step[0]), float(step[1])))
        assignment = act.get("assignment")
        if assignment is not None:
            task, goal = assignment
            io.set_assignment(int(task), None if goal is None else (goal[0], goal[1]))
        if act.get("plan") is not None:
            sim.plan_of[k] = int(act["plan"])
        if act.get("charge"):
            io.charge()
        for event, key, count in act.get("reports", ()):
            io.report(event, key, count)
        for reason in act.get("replans", ()):
            io.request_replan(reason)
        for topic, reach in act.get("posts", ()):
            posts[topic][k] = reach

    def _exchange(self, rnd: int, posts: dict[str, dict[int, float | None]]) -> set[int]:
        """Name each exchange's members (posters, plus relays) and who hears whom; charge
        the rounds each member reports; return the robots that received a delivery."""
        sim, w = self.sim, self.sim.world
        entries = []
        plans = []
        for topic in sorted(posts):
            p = posts[topic]
            taking_part = sim.medium.participants(p, p[min(p)])
            if taking_part is None:
                continue
            idx, adj, relays = taking_part
            adj = as_adjacency(adj)
            labels = components(adj, symmetric=True)
            sizes = np.bincount(labels)
            ids = (idx + 1).tolist()
            nbrs = [
                (idx[adj.indices[adj.indptr[r] : adj.indptr[r + 1]]] + 1).tolist()
                for r in range(len(idx))
            ]
            entries.append(
                {
                    "topic": topic,
                    "members": ids,
                    "relays": (idx[relays] + 1).tolist(),
                    "neighbours": nbrs,
                    "expected": sizes[labels].tolist(),
                    "participants": len(idx),
                }
            )
            plans.append((topic, idx, relays))
        if not entries:
            return set()
        tick = int(w.tick)
        self.bus.publish(
            keys.exchange(self.run_id), "exchange", tick=tick, round=rnd, topics=entries
        )
        everyone = sorted({int(k) for _, idx, _ in plans for k in idx.tolist()})
        reports = self._collect("state", rnd, everyone, timeout=3 * self.round_timeout)
        delivered: set[int] = set()
        st = sim.medium.stats
        for topic, idx, relays in plans:
            got = [reports.get(int(k), {}).get("topics", {}).get(topic) for k in idx.tolist()]
            rounds = np.array([g["rounds"] if g else 0 for g in got], dtype=np.int64)
            if not topic.startswith(sim.medium.uncharged):
                w.charge_comm(idx, rounds)
            st.exchanges += 1
            st.rounds += int(rounds.max()) if rounds.size else 0
            st.messages += sum(int(g["messages"]) for g in got if g)
            st.lost += sum(int(g["lost"]) for g in got if g)
            st.retried += sum(int(g["retried"]) for g in got if g)
            st.incomplete += sum(1 for g in got if not (g and g["complete"]))
            for g in got:
                if g and isinstance(g.get("waits"), list):
                    self.dcm_waits += [float(x) for x in g["waits"]]
            for row, k in enumerate(idx.tolist()):
                if got[row] and not relays[row] and w.alive[k]:
                    delivered.add(k)
        return delivered

    # ---------------------------------------------------------------- messages

    def _collect(
        self, kind: str, rnd: int, expect: list[int], *, timeout: float | None = None
    ) -> dict[int, dict[str, Any]]:
        """One message of ``kind`` for this tick and round from each robot index in
        ``expect``; a robot silent past the deadline is lost."""
        tick = int(self.sim.world.tick)
        want = set(expect)
        got: dict[int, dict[str, Any]] = {}
        deadline = time.monotonic() + (self.round_timeout if timeout is None else timeout)
        while want - got.keys():
            left = deadline - time.monotonic()
            if left <= 0:
                break
            for msg in self._pump(left):
                k = int(msg["robot"]) - 1
                if (msg["kind"], msg["tick"], msg["round"]) == (kind, tick, rnd) and k in want:
                    got[k] = msg
        for k in sorted(want - got.keys()):
            self._lose(k, f"no {kind} message by the round deadline ({tick=}, round {rnd})")
        return got

    def _pump(self, timeout: float) -> list[dict[str, Any]]:
        """Take the messages that arrive within ``timeout`` (at least one wait)."""
        out: list[dict[str, Any]] = []
        try:
            _, msg = self.bus.inbox.get(timeout=max(timeout, 0.0))
        except queue.Empty:
            return out
        while True:
            kind = msg["kind"]
            if kind == "hello":
                self._hellos[int(msg["robot"])] = int(msg["pid"])
            elif kind == "tree_status":
                self.recordings[str(msg["robot"])] = msg["recording"]
            elif kind in ("command", "state"):
                out.append(msg)
            try:
                _, msg = self.bus.inbox.get_nowait()
            except queue.Empty:
                return out

    def _lose(self, k: int, why: str) -> None:
        w = self.sim.world
        if not w.alive[k]:
            return
        log.warning("robot %d lost at tick %d: %s", k + 1, w.tick, why)
        self.lost.append((int(w.tick), k + 1, why))
        w.kill(k)

    def _admit(self) -> None:
        """A robot process that says hello after it was lost (or under a new pid) re-joins:
        alive again where its wreck stands, with a fresh tree; everyone reselects."""
        self._pump(0.0)
        sim, w = self.sim, self.sim.world
        for rid, pid in sorted(self._hellos.items()):
            k = rid - 1
            if self.pids.get(rid) == pid and w.alive[k]:
                continue
            if w.battery[k] <= 0.0:
                continue
            self.pids[rid] = pid
            w.alive[k] = True
            w.died_at[k] = -1
            sim.noticed.pop(k, None)
            self.stage[k] = "idle"
            log.info("robot %d re-joined at tick %d (pid %d)", rid, w.tick, pid)
            self.rejoined.append((int(w.tick), rid))
            sim.bump_epoch(f"robot {rid} re-joined")
        self._hellos.clear()
