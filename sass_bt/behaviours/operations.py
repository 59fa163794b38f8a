"""Plan and execute for the three atomic operations: selection, formation, routing."""

from __future__ import annotations

import numpy as np
from py_trees.ports import PortInformation as Port

from .. import geometry
from ..negotiation import sort_queue
from ..planning import (
    FormationPlan,
    FormationRequest,
    Infeasible,
    RobotInfo,
    RouteAgent,
    RoutingPlan,
    RoutingRequest,
    SelectionPlan,
    SelectionRequest,
    TaskInfo,
)
from .base import S, SassBehaviour


def _ids(robots: tuple[RobotInfo, ...]) -> tuple[int, ...]:
    return tuple(r.id for r in robots)


# ---------------------------------------------------------------------------- selection


class PlanSelection(SassBehaviour):
    """Plan: sort the gathered robots by the needs order, split them into task groups."""

    DESCRIPTION = "Sorts robots by the priority law and partitions them into task groups."
    INPUT_PORTS = {
        "data": Port(tuple, description="robot data held"),
        "tasks": Port(tuple, description="released tasks, most urgent first"),
        "level": Port(int, default_value=0, description="needs-order keys in use minus one"),
        "planner": Port(
            str, default_value="", description="selection planner id ('' = scenario's)"
        ),
    }
    OUTPUT_PORTS = {
        "queue": Port(tuple, description="priority queue (robot ids)"),
        "plan": Port(object, description="SelectionPlan or Infeasible"),
    }

    def update(self) -> S:
        io = self.io
        io.stage = "selection"
        queue = sort_queue(self.get_input("data"), io.priority_keys(), self.get_input("level"))
        request = SelectionRequest(robots=queue, tasks=self.get_input("tasks"))
        self._set_output("queue", _ids(queue))
        self._set_output("plan", io.plan("selection", request, self.get_input("planner")))
        return S.SUCCESS


class ExecuteSelection(SassBehaviour):
    """Execute: join the group the agreed plan gives this robot."""

    DESCRIPTION = "Joins the task group of the agreed selection plan."
    INPUT_PORTS = {"plan": Port(object, description="agreed SelectionPlan")}
    OUTPUT_PORTS = {
        "task": Port(int, description="task id, 0 = none"),
        "group": Port(tuple, description="robot ids of this robot's group"),
    }

    def update(self) -> S:
        io = self.io
        plan = self.get_input("plan")
        if isinstance(plan, Infeasible):
            io.report("infeasible.selection", key=plan.reason)
            self._set_output("task", 0)
            self._set_output("group", ())
            io.set_assignment(0, None)
            io.command((0.0, 0.0))
            return S.RUNNING
        assert isinstance(plan, SelectionPlan)
        for tid, group in zip(plan.task_ids, plan.groups, strict=True):
            if io.id in group:
                self._set_output("task", tid)
                self._set_output("group", group)
                return S.SUCCESS
        self._set_output("task", 0)
        self._set_output("group", ())
        io.set_assignment(0, None)
        return S.RUNNING


# ---------------------------------------------------------------------------- formation


def _task(tasks: tuple[TaskInfo, ...], tid: int) -> TaskInfo | None:
    for t in tasks:
        if t.id == tid:
            return t
    return None


class PlanFormation(SassBehaviour):
    """Plan: build the group's matrix over the formation vertices and walk the agreed queue."""

    DESCRIPTION = "Assigns group members to polygon vertices (first North, clockwise)."
    INPUT_PORTS = {
        "data": Port(tuple, description="group members' data"),
        "tasks": Port(tuple, description="released tasks"),
        "task": Port(int, description="this robot's task id"),
        "level": Port(int, default_value=0, description="needs-order keys in use minus one"),
        "planner": Port(
            str, default_value="", description="formation planner id ('' = scenario's)"
        ),
    }
    OUTPUT_PORTS = {
        "queue": Port(tuple, description="group priority queue (robot ids)"),
        "plan": Port(object, description="FormationPlan or Infeasible"),
    }

    def update(self) -> S:
        io = self.io
        io.stage = "formation"
        task = _task(self.get_input("tasks"), self.get_input("task"))
        if task is None:
            return S.FAILURE
        robots = sort_queue(self.get_input("data"), io.priority_keys(), self.get_input("level"))
        verts = geometry.polygon_vertices(task.center, task.radius, len(robots))
        request = FormationRequest(
            task=task,
            robots=robots,
            vertices=tuple((float(x), float(y)) for x, y in verts),
            speed=io.step_length,
        )
        self._set_output("queue", _ids(robots))
        self._set_output("plan", io.plan("formation", request, self.get_input("planner")))
        return S.SUCCESS


class ExecuteFormation(SassBehaviour):
    """Execute: take the vertex the agreed plan gives this robot as its goal."""

    DESCRIPTION = "Takes the agreed formation vertex as this robot's goal."
    INPUT_PORTS = {
        "plan": Port(object, description="agreed FormationPlan"),
        "queue": Port(tuple, description="agreed group queue"),
        "tasks": Port(tuple, description="released tasks"),
        "task": Port(int, description="this robot's task id"),
    }
    OUTPUT_PORTS = {"goal": Port(tuple, description="formation vertex (x, y)")}

    def update(self) -> S:
        io = self.io
        plan = self.get_input("plan")
        task = _task(self.get_input("tasks"), self.get_input("task"))
        if isinstance(plan, Infeasible) or task is None:
            io.report("infeasible.formation", key=getattr(plan, "reason", "no task"))
            io.command((0.0, 0.0))
            return S.RUNNING
        assert isinstance(plan, FormationPlan)
        queue = self.get_input("queue")
        verts = geometry.polygon_vertices(task.center, task.radius, len(queue))
        v = plan.assignment[queue.index(io.id)]
        goal = (float(verts[v][0]), float(verts[v][1]))
        io.report("contested.formation", key=(io.epoch(), task.id), count=plan.conflicts)
        io.set_assignment(task.id, goal)
        self._set_output("goal", goal)
        return S.SUCCESS


# ---------------------------------------------------------------------------- routing


class IsAtGoal(SassBehaviour):
    """Condition: the robot stands on its goal."""

    DESCRIPTION = "Succeeds when the robot is at its goal."
    INPUT_PORTS = {
        "goal": Port(tuple, description="goal (x, y)"),
        "tolerance": Port(float, default_value=1e-6, description="distance counted as there"),
    }
    OUTPUT_PORTS: dict[str, Port] = {}

    def update(self) -> S:
        gx, gy = self.get_input("goal")
        p = self.io.position
        near = (p[0] - gx) ** 2 + (p[1] - gy) ** 2 <= self.get_input("tolerance") ** 2
        return S.SUCCESS if near else S.FAILURE


class PlanRoute(SassBehaviour):
    """Plan: the straight step toward the goal (shortest path without obstacles)."""

    DESCRIPTION = "Proposes this tick's straight step toward the goal."
    INPUT_PORTS = {
        "goal": Port(tuple, description="goal (x, y)"),
        "self": Port(object, description="this robot's datum"),
    }
    OUTPUT_PORTS = {"proposal": Port(tuple, description="(datum, position, step, goal)")}

    def update(self) -> S:
        io = self.io
        io.stage = "routing"
        pos = io.position.copy()
        goal = np.asarray(self.get_input("goal"), dtype=float)
        step = geometry.step_toward(pos[None, :], goal[None, :], io.step_length)[0]
        me: RobotInfo = self.get_input("self")
        self._set_output(
            "proposal",
            (
                me,
                (float(pos[0]), float(pos[1])),
                (float(step[0]), float(step[1])),
                (float(goal[0]), float(goal[1])),
            ),
        )
        return S.SUCCESS


def _reach(io_radius: float, io_step: float) -> float:
    """Two robots can only touch within a tick if their centres are this close now."""
    return 2.0 * io_radius + 2.0 * io_step + 1.0


class CommunicateRoute(SassBehaviour):
    """Communicate: share the proposal with nearby robots, find potential collisions, share
    those by DCM and merge them into conflict sets by Union-Find (Alg. 2, routing)."""

    DESCRIPTION = "Shares route proposals, detects potential collisions, builds conflict sets."
    INPUT_PORTS = {"proposal": Port(tuple, description="this robot's proposal")}
    OUTPUT_PORTS = {
        "conflict_set": Port(tuple, description="proposals of this robot's conflict set"),
        "others": Port(tuple, description="proposals of nearby robots outside the set"),
    }

    def initialise(self) -> None:
        self._phase = 0
        self._near: tuple = ()

    def update(self) -> S:
        io = self.io
        mine = self.get_input("proposal")
        reach = _reach(io.radius, io.step_length)
        if self._phase == 0:
            io.post("route", mine, reach=reach, hops=1)
            self._phase = 1
            return S.RUNNING
        if self._phase == 1:
            got = io.take("route")
            if got is None:
                io.post("route", mine, reach=reach, hops=1)
                return S.RUNNING
            near = tuple(v for _, v in got.items[1:])
            self._near = near
            found = self._edges(mine, near)
            if not found:
                self._set_output("conflict_set", (mine,))
                self._set_output("others", near)
                return S.SUCCESS
            for edge in found:
                io.report("pairs.routing", key=edge)
            self._edge_datum = (
                tuple(found),
                (mine, *[p for p in near if p[0].id in {e for ed in found for e in ed}]),
            )
            io.post("route-edges", self._edge_datum, reach=reach)
            self._phase = 2
            return S.RUNNING
        got = io.take("route-edges")
        if got is None:
            io.post("route-edges", self._edge_datum, reach=reach)
            return S.RUNNING
        edges: set[tuple[int, int]] = set()
        props: dict[int, tuple] = {}
        for _, (es, ps) in got.items:
            edges.update(es)
            for p in ps:
                props[p[0].id] = p
        members = _component(io.id, edges)
        cset = tuple(props[m] for m in sorted(members) if m in props)
        self._set_output("conflict_set", cset)
        self._set_output("others", tuple(p for p in self._near if p[0].id not in members))
        return S.SUCCESS

    @staticmethod
    def _edges(mine: tuple, near: tuple) -> list[tuple[int, int]]:
        if not near:
            return []
        me: RobotInfo = mine[0]
        pos = np.array([p[1] for p in near])
        step = np.array([p[2] for p in near])
        rad = np.array([p[0].radius for p in near])
        d = geometry.min_distance_during_motion(
            np.broadcast_to(np.asarray(mine[1]), pos.shape),
            np.broadcast_to(np.asarray(mine[2]), step.shape),
            pos,
            step,
        )
        hit = np.flatnonzero(np.asarray(d) < rad + me.radius + 1e-6)
        out: list[tuple[int, int]] = []
        for h in hit.tolist():
            a, b = sorted((me.id, near[h][0].id))
            out.append((a, b))
        return out


def _component(start: int, edges: set[tuple[int, int]]) -> set[int]:
    """This robot's conflict set: Union-Find over every potential collision it knows of."""
    nodes = sorted({x for e in edges for x in e} | {start})
    index = {x: i for i, x in enumerate(nodes)}
    uf = geometry.UnionFind(len(nodes))
    for a, b in sorted(edges):
        uf.union(index[a], index[b])
    root = uf.find(index[start])
    return {x for x in nodes if uf.find(index[x]) == root}


class NegotiateRoute(SassBehaviour):
    """Negotiate: sort the conflict set by the needs order; share the queue within the set."""

    DESCRIPTION = "Sorts the conflict set by the priority law and shares the queue by DCM."
    INPUT_PORTS = {
        "conflict_set": Port(tuple, description="proposals of the conflict set"),
        "level": Port(int, default_value=0, description="needs-order keys in use minus one"),
    }
    OUTPUT_PORTS = {
        "queue": Port(tuple, description="priority queue of the set (robot ids)"),
        "received": Port(tuple, description="the others' queues"),
        "complete": Port(bool, description="heard from every member"),
    }

    def initialise(self) -> None:
        self._posted = False

    def update(self) -> S:
        io = self.io
        cset = self.get_input("conflict_set")
        level = self.get_input("level")
        members = [p[0] for p in cset]
        mine = next(m for m in members if m.id == io.id)
        unsorted = [mine, *[m for m in members if m.id != io.id]]
        queue = _ids(sort_queue(unsorted, io.priority_keys(), level))
        self._set_output("queue", queue)
        if len(cset) <= 1:
            self._set_output("received", ())
            self._set_output("complete", True)
            return S.SUCCESS
        topic = f"route-queue/{min(m.id for m in members)}/{level}"
        if not self._posted:
            io.post(topic, (queue, ""), reach=_reach(io.radius, io.step_length))
            self._posted = True
            return S.RUNNING
        got = io.take(topic)
        if got is None:
            io.post(topic, (queue, ""), reach=_reach(io.radius, io.step_length))
            return S.RUNNING
        self._set_output("received", tuple(v for _, v in got.items[1:]))
        self._set_output("complete", len(got.items) >= len(cset))
        return S.SUCCESS


class ExecuteRoute(SassBehaviour):
    """Execute: move or stop as the routing planner decides for the agreed queue."""

    DESCRIPTION = "Moves or stops this tick by the agreed queue of its conflict set."
    INPUT_PORTS = {
        "conflict_set": Port(tuple, description="proposals of the conflict set"),
        "others": Port(tuple, description="nearby proposals outside the set"),
        "queue": Port(tuple, description="agreed queue"),
        "planner": Port(str, default_value="", description="routing planner id ('' = scenario's)"),
    }
    OUTPUT_PORTS: dict[str, Port] = {}

    def update(self) -> S:
        io = self.io
        cset = self.get_input("conflict_set")
        by_id = {p[0].id: p for p in cset}
        queue = self.get_input("queue") if len(cset) > 1 else (io.id,)
        agents = tuple(
            RouteAgent(
                id=i,
                position=by_id[i][1],
                goal=by_id[i][3],
                radius=by_id[i][0].radius,
                step=float(np.hypot(*by_id[i][2])) or io.step_length,
            )
            for i in queue
        )
        moving = tuple(
            (p[1][0], p[1][1], p[2][0], p[2][1], p[0].radius) for p in self.get_input("others")
        )
        reach = _reach(io.radius, io.step_length) * 2
        request = RoutingRequest(
            agents=agents, obstacles=io.static_neighbours(reach), moving=moving
        )
        plan = io.plan("routing", request, self.get_input("planner"))
        if isinstance(plan, Infeasible):
            io.report("infeasible.routing", key=plan.reason)
            io.command((0.0, 0.0))
            return S.SUCCESS
        assert isinstance(plan, RoutingPlan)
        step = plan.steps[queue.index(io.id)]
        if step == (0.0, 0.0):
            io.report("wait.routing", key=io.id)
        io.command(step)
        return S.SUCCESS
