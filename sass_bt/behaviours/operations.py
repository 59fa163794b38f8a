"""Plan and execute for the three atomic operations: selection, formation, routing."""

from __future__ import annotations

import math
import operator
from typing import Any

import numpy as np
from py_trees.ports import PortInformation as Port
from scipy.spatial import cKDTree

from .. import formation, geometry
from ..negotiation import (
    ROUTE_MARGIN,
    ranking_digest,
    rectangle_conflict_lists,
    routing_conflict_lists,
    sort_queue,
)
from ..planning.api import (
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
from . import ports
from .base import S, SassBehaviour
from .protocol import RobotProtocol

_DATUM = operator.itemgetter(1)
"""The datum of a delivered ``(robot_id, datum)`` pair."""


def _ids(robots: tuple[RobotInfo, ...]) -> tuple[int, ...]:
    return tuple(r.id for r in robots)


def _shared_ranking(
    io: RobotProtocol, ranked: tuple[RobotInfo, ...], tasks: tuple[TaskInfo, ...] | None
) -> tuple[tuple[RobotInfo, ...], tuple[int, ...], int]:
    """The queue and plan digest of ``ranked``, computed once per tick for all robots that
    ranked the very same data in the same order (a whole group does, once it agrees).

    Robots then also hold the same queue object, so comparing queues (Alg. 3) is cheap. The
    key is the data's identities; the entry keeps the data alive, so none is reused.
    """

    def compute() -> tuple[tuple[RobotInfo, ...], tuple[int, ...], int, object]:
        digest = ranking_digest(ranked, tasks)
        return ranked, _ids(ranked), digest, tasks

    key = ("ranking", tuple(map(id, ranked)), id(tasks))
    shared, queue, digest, _ = io.shared(key, compute)
    return shared, queue, digest


def _shared_plan(io: RobotProtocol, kind: str, request: Any, planner: str, *parts: object) -> Any:
    """``io.plan`` for a request made of ``parts``, found by their identities first: hashing
    a big request (a swarm's data) for every robot costs more than the rest of the step."""

    def compute() -> tuple[Any, tuple[object, ...]]:
        return io.plan(kind, request, planner), parts

    plan, _ = io.shared(("plan", kind, planner, tuple(map(id, parts))), compute)
    return plan


# ---------------------------------------------------------------------------- selection


class PlanSelection(SassBehaviour):
    """Plan: sort the gathered robots by the needs order (Alg. 2) into this robot's queue.

    The queue is what the group negotiates; the partition itself is the atomic operation
    that ``ExecuteSelection`` runs on the agreed queue.
    """

    DESCRIPTION = "Sorts the gathered robots by the priority law into a priority queue."
    INPUT_PORTS = {
        "data": Port(tuple, description="robot data held"),
        "tasks": Port(tuple, description="released tasks, most urgent first"),
        "level": Port(int, default_value=0, description="needs-order keys in use minus one"),
    }
    OUTPUT_PORTS = {
        "queue": Port(tuple, description="priority queue (robot ids)"),
        "plan": Port(int, description="digest of the queue's data and the tasks"),
        "ranked": Port(tuple, description="robot data in queue order"),
        "activity": ports.ACTIVITY,
    }

    def update(self) -> S:
        io = self.io
        self._set_output("activity", "selection")
        ranked = sort_queue(self.get_input("data"), io.priority_keys(), self.get_input("level"))
        ranked, queue, digest = _shared_ranking(io, ranked, self.get_input("tasks"))
        self._set_output("queue", queue)
        self._set_output("plan", digest)
        self._set_output("ranked", ranked)
        return S.SUCCESS


class ExecuteSelection(SassBehaviour):
    """Execute: partition the agreed queue into task groups and join this robot's group."""

    PLANNER_KIND = "selection"
    DESCRIPTION = "Partitions the agreed queue into task groups; joins this robot's group."
    INPUT_PORTS = {
        "ranked": Port(tuple, description="robot data in agreed queue order"),
        "tasks": Port(tuple, description="released tasks, most urgent first"),
        "planner": Port(
            str, default_value="", description="selection planner id ('' = scenario's)"
        ),
    }
    OUTPUT_PORTS = {
        "task": Port(int, description="task id, 0 = none"),
        "group": Port(tuple, description="robot ids of this robot's group"),
    }

    def update(self) -> S:
        io = self.io
        ranked = self.get_input("ranked")
        tasks: tuple[TaskInfo, ...] = self.get_input("tasks")
        planner = self.get_input("planner")
        request = SelectionRequest(robots=ranked, tasks=tasks)
        plan = _shared_plan(io, "selection", request, planner, ranked, tasks)
        # Robots that cannot staff every task (a partition, losses) staff the most urgent
        # ones they can, and say which they could not.
        while isinstance(plan, Infeasible) and len(tasks) > 1:
            io.report("infeasible.selection", key=plan.reason)
            tasks = tasks[:-1]
            plan = io.plan("selection", SelectionRequest(robots=ranked, tasks=tasks), planner)
        if isinstance(plan, Infeasible):
            io.report("infeasible.selection", key=plan.reason)
            self._set_output("task", 0)
            self._set_output("group", ())
            io.set_assignment(0, None)
            io.command((0.0, 0.0))
            return S.RUNNING
        assert isinstance(plan, SelectionPlan)
        io.adopt_plan(plan)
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
    """Plan: sort the group by the needs order (Alg. 2) into this robot's queue."""

    DESCRIPTION = "Sorts the group's members by the priority law into a priority queue."
    INPUT_PORTS = {
        "data": Port(tuple, description="group members' data"),
        "tasks": Port(tuple, description="released tasks"),
        "task": Port(int, description="this robot's task id"),
        "level": Port(int, default_value=0, description="needs-order keys in use minus one"),
    }
    OUTPUT_PORTS = {
        "queue": Port(tuple, description="group priority queue (robot ids)"),
        "plan": Port(int, description="digest of the queue's data"),
        "ranked": Port(tuple, description="members' data in queue order"),
        "activity": ports.ACTIVITY,
    }

    def update(self) -> S:
        io = self.io
        self._set_output("activity", "formation")
        if _task(self.get_input("tasks"), self.get_input("task")) is None:
            return S.FAILURE
        ranked = sort_queue(self.get_input("data"), io.priority_keys(), self.get_input("level"))
        ranked, queue, digest = _shared_ranking(io, ranked, None)
        self._set_output("queue", queue)
        self._set_output("plan", digest)
        self._set_output("ranked", ranked)
        return S.SUCCESS


class ExecuteFormation(SassBehaviour):
    """Execute: every member builds the same distance (utility) matrix over the polygon and
    walks the agreed queue; this robot takes the vertex that gives it as its goal."""

    PLANNER_KIND = "formation"
    DESCRIPTION = "Assigns the agreed queue to polygon vertices; takes this robot's vertex."
    INPUT_PORTS = {
        "ranked": Port(tuple, description="members' data in agreed queue order"),
        "tasks": Port(tuple, description="released tasks"),
        "task": Port(int, description="this robot's task id"),
        "planner": Port(
            str, default_value="", description="formation planner id ('' = scenario's)"
        ),
    }
    OUTPUT_PORTS = {"goal": Port(tuple, description="formation vertex (x, y)")}

    def update(self) -> S:
        io = self.io
        ranked: tuple[RobotInfo, ...] = self.get_input("ranked")
        task = _task(self.get_input("tasks"), self.get_input("task"))
        if task is None:
            io.report("infeasible.formation", key="no task")
            io.command((0.0, 0.0))
            return S.RUNNING
        verts = formation.formation_vertices(
            task.center,
            task.radius,
            len(ranked),
            max(r.radius for r in ranked),
            io.wrecks(),
            io.formation_gap,
        )
        request = FormationRequest(
            task=task,
            robots=ranked,
            vertices=tuple((float(x), float(y)) for x, y in verts),
            speed=io.step_length,
        )
        plan = io.plan("formation", request, self.get_input("planner"))
        if isinstance(plan, Infeasible):
            io.report("infeasible.formation", key=plan.reason)
            io.command((0.0, 0.0))
            return S.RUNNING
        assert isinstance(plan, FormationPlan)
        v = plan.assignment[_ids(ranked).index(io.id)]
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
        # On Python floats: the same IEEE subtraction and pow as on numpy's scalars, without
        # their cost (every routing robot asks this every deliberation round).
        px, py = self.io.position.tolist()
        near = (px - gx) ** 2 + (py - gy) ** 2 <= self.get_input("tolerance") ** 2
        return S.SUCCESS if near else S.FAILURE


class PlanRoute(SassBehaviour):
    """Plan: the straight step toward the goal (shortest path without obstacles)."""

    DESCRIPTION = "Proposes this tick's straight step toward the goal."
    INPUT_PORTS = {
        "goal": Port(tuple, description="goal (x, y)"),
        "self": Port(object, description="this robot's datum"),
    }
    OUTPUT_PORTS = {
        "proposal": Port(tuple, description="(datum, position, step, goal, blocked)"),
        "activity": ports.ACTIVITY,
    }

    def update(self) -> S:
        io = self.io
        self._set_output("activity", "routing")
        x, y = io.position.tolist()
        gx, gy = self.get_input("goal")
        goal = (float(gx), float(gy))
        me: RobotInfo = self.get_input("self")
        here = (x, y)
        straight = geometry.straight_step(here, goal, io.step_length)
        # Perception: is the straight step blocked by a disc that is not routing?
        statics = io.static_near((here,), _reach(io.radius, io.step_length))
        blocked = not _straight_is_free((me, here, straight), (), statics)
        self._set_output("proposal", (me, here, straight, goal, blocked))
        return S.SUCCESS


def _reach(io_radius: float, io_step: float) -> float:
    """Two robots can only touch within a tick if their centres are this close now."""
    return 2.0 * io_radius + 2.0 * io_step + 1.0


class CommunicateRoute(SassBehaviour):
    """Communicate: share route proposals by DCM with the robots within collision reach, find
    the potential collisions among them and merge those into conflict sets (Alg. 2, routing:
    the paper's Union-Find, as the components of the conflict graph). Robots that hold the
    same proposals find the same sets."""

    DESCRIPTION = "Shares route proposals by DCM, detects potential collisions, builds sets."
    INPUT_PORTS = {"proposal": Port(tuple, description="this robot's proposal")}
    OUTPUT_PORTS = {
        "conflict_set": Port(tuple, description="proposals of this robot's conflict set"),
        "others": Port(tuple, description="proposals of nearby robots outside the set"),
        "routing": ports.ROUTING,
    }

    def initialise(self) -> None:
        self._posted = False

    def update(self) -> S:
        io = self.io
        mine = self.get_input("proposal")
        broadcast = _broadcast(io)
        reach = None if broadcast else _reach(io.radius, io.step_length)
        if not self._posted:
            self._offer(mine, reach)
            self._posted = True
            return S.RUNNING
        got = io.take("route")
        if got is None:
            self._offer(mine, reach)
            return S.RUNNING
        board = _route_board(io, got, broadcast)
        mine_set = board.set_of.get(io.id, (io.id,))
        if len(mine_set) > 1:
            for a, b in board.pairs_of(mine_set):
                io.report("pairs.routing", key=(a, b))
        self._set_output("conflict_set", board.conflict_set(io.id, mine_set))
        x, y = mine[1]
        self._set_output(
            "others", board.others(x, y, mine_set, 2.0 * _reach(io.radius, io.step_length))
        )
        return S.SUCCESS

    def _offer(self, proposal: tuple, reach: float | None) -> None:
        """Post the proposal; while it is out the robot is no static obstacle to others."""
        self.io.post("route", proposal, reach=reach)
        self._set_output("routing", self.io.now())


class _RouteBoard:
    """What a robot derives from the route proposals it holds: the conflict sets, each
    member's set and the proposals near a point.

    Robots that hold the very same proposals (a delivery's ``group``) derive the same, so
    one board serves them all: each robot then reads its own row in time that grows with
    its set and its neighbourhood, not with the number of proposals it holds.
    """

    def __init__(self, known: tuple, statics: tuple | None) -> None:
        self.known = known
        self.flag = statics is not None
        sets = _conflict_sets(known) if statics is None else _rectangle_sets(known, statics)
        self.sets = sets
        self.set_of: dict[int, tuple[int, ...]] = {}
        for cs in sets:
            for m in cs:
                self.set_of.setdefault(m, cs)
        self.by_id = {p[0].id: p for p in known}
        self._csets: dict[tuple[int, ...], tuple] = {}
        self._pairs: list[tuple[int, int]] | None = None
        self._pairs_of: dict[tuple[int, ...], list[tuple[int, int]]] = {}
        self._tree: cKDTree | None = None
        self._row_at: dict[tuple[float, float], int] = {}
        self._rows: dict[float, Any] = {}
        self._box_at: dict[tuple[float, float], int] | None = None
        self._boxes: dict[float, list[list[int]]] = {}
        self._asked: set[float] = set()

    def conflict_set(self, me: int, mine_set: tuple[int, ...]) -> tuple:
        """The proposals of ``mine_set``; under broadcast, members of a set plan (the
        flag is "not straight"), even in a set with static discs alone."""
        cset = self._csets.get(mine_set)
        if cset is None:
            by_id = self.by_id
            if self.flag and me in self.set_of:
                cset = tuple((*by_id[m][:4], True) for m in mine_set)
            else:
                cset = tuple(by_id[m] for m in mine_set)
            self._csets[mine_set] = cset
        return cset

    def pairs_of(self, members: tuple[int, ...]) -> list[tuple[int, int]]:
        """The potential collisions whose first robot is in ``members``, in pair order."""
        got = self._pairs_of.get(members)
        if got is None:
            if self._pairs is None:
                self._pairs = _pairs(self.known)
            inside = set(members)
            got = self._pairs_of[members] = [(a, b) for a, b in self._pairs if a in inside]
        return got

    def others(self, x: float, y: float, mine_set: tuple[int, ...], near: float) -> tuple:
        """Proposals outside ``mine_set`` whose robots stand within ``near`` of (x, y) on
        both axes, in robot-id order."""
        known = self.known
        if len(known) <= _BOARD_SCAN:
            rows = self._box_rows(x, y, near)
            if rows is not None:  # the very rows the scan below keeps, in order
                return tuple(p for p in map(known.__getitem__, rows) if p[0].id not in mine_set)
            pool: Any = known
        else:
            pool = map(known.__getitem__, self._candidates(x, y, near))
        return tuple(
            p
            for p in pool
            if abs(p[1][0] - x) <= near and abs(p[1][1] - y) <= near and p[0].id not in mine_set
        )

    def _box_rows(self, x: float, y: float, near: float) -> list[int] | None:
        """Rows of the proposals within ``near`` of (x, y) on both axes, when (x, y) is a
        proposal's own position (``None`` otherwise, and for the first question: most
        boards of a local round are asked once, and a scan is cheaper than a table); the
        second question for a reach answers it for every row (:func:`_box_neighbours`)."""
        table = self._boxes.get(near)
        if table is None:
            if near not in self._asked:
                self._asked.add(near)
                return None
            table = _box_neighbours(self.known, near)
            if table is None:
                return None
            self._boxes[near] = table
        if self._box_at is None:
            xy = [p[1] for p in self.known]
            self._box_at = {(float(a), float(b)): i for i, (a, b) in enumerate(xy)}
        row = self._box_at.get((x, y))
        return None if row is None else table[row]

    def _candidates(self, x: float, y: float, near: float) -> list[int]:
        """Rows of the proposals within ``near`` (a hair more) of (x, y) on both axes.

        The first question for a reach answers it for every proposal's own position at
        once (one k-d query for all rows); other points are queried alone. The exact test
        of :meth:`others` then decides each candidate as a scan would.
        """
        if self._tree is None:
            xy = [p[1] for p in self.known]
            self._tree = cKDTree(np.array(xy, dtype=float))
            self._row_at = {(float(a), float(b)): i for i, (a, b) in enumerate(xy)}
        wide = near * (1 + 1e-9) + 1e-9
        row = self._row_at.get((x, y))
        if row is None:
            return sorted(self._tree.query_ball_point((x, y), wide, p=np.inf))
        rows = self._rows.get(near)
        if rows is None:
            rows = self._rows[near] = self._tree.query_ball_point(
                self._tree.data, wide, p=np.inf, return_sorted=True
            )
        found: list[int] = rows[row]
        return found


_BOARD_SCAN = 64
"""Up to this many proposals a scan finds the near ones faster than a k-d tree."""


def _box_neighbours(known: tuple, near: float) -> list[list[int]] | None:
    """For each proposal, the rows (ascending) of those within ``near`` of it on both
    axes, by the scan's own test: ``abs`` of a difference is the same both ways round, so
    each pair is tested once, in a sweep along x (sorted, the differences only grow).
    ``None``: positions that are not all finite (they would not sort)."""
    xs = [p[1][0] for p in known]
    ys = [p[1][1] for p in known]
    if not math.isfinite(sum(xs) + sum(ys)):
        return None
    rows: list[list[int]] = [[i] if near >= 0.0 else [] for i in range(len(known))]
    order = sorted(range(len(known)), key=xs.__getitem__)
    for k, i in enumerate(order):
        xi, yi = xs[i], ys[i]
        for j in order[k + 1 :]:
            if abs(xs[j] - xi) > near:
                break
            if abs(ys[j] - yi) <= near:
                rows[i].append(j)
                rows[j].append(i)
    for found in rows:
        found.sort()
    return rows


def _route_board(io: Any, got: Any, broadcast: bool) -> _RouteBoard:
    """The board of the proposals in ``got``, shared by every robot of its group."""
    group = got.group
    # Without a group the proposals themselves are the key (hashed once per robot).
    sorted_items = (
        tuple(sorted(map(_DATUM, got.items), key=lambda p: p[0].id)) if group is None else None
    )
    ident: Any = id(group) if sorted_items is None else sorted_items

    def build() -> tuple[_RouteBoard, Any]:
        known = tuple(map(_DATUM, group)) if sorted_items is None else sorted_items
        statics = None
        if broadcast:
            statics = io.static_near(tuple(p[1] for p in known), _reach(io.radius, io.step_length))
        return _RouteBoard(known, statics), group

    board, _ = io.shared(("route-board", broadcast, ident), build)
    return board


def _arrays(known: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, steps and radii of route proposals ``(datum, position, step, ...)``."""
    pos = np.array([p[1] for p in known], dtype=float).reshape(-1, 2)
    step = np.array([p[2] for p in known], dtype=float).reshape(-1, 2)
    rad = np.array([p[0].radius for p in known], dtype=float)
    return pos, step, rad


def _pairs(known: tuple) -> list[tuple[int, int]]:
    if len(known) < 2:
        return []
    if len(known) <= _BOARD_SCAN:
        few = _few_pairs(known)
        if few is not None:
            return few
    pairs = geometry.potential_conflicts(*_arrays(known), margin=ROUTE_MARGIN)
    ids = [p[0].id for p in known]
    return [(ids[a], ids[b]) for a, b in pairs.tolist()]


def _few_pairs(known: tuple) -> list[tuple[int, int]] | None:
    """``geometry.potential_conflicts`` of a few proposals on Python floats
    (``geometry.few_potential_conflicts``), as robot ids."""
    pos = [p[1] for p in known]
    step = [p[2] for p in known]
    rad = [p[0].radius for p in known]
    rows = geometry.few_potential_conflicts(pos, step, rad, ROUTE_MARGIN)
    if rows is None:
        return None
    return [(known[a][0].id, known[b][0].id) for a, b in rows]


def _broadcast(io: Any) -> bool:
    """The authors' routing round: every robot hears every proposal (``routing_round``)."""
    return io.routing_round == "broadcast"


def _rectangle_sets(known: tuple, statics: tuple) -> tuple[tuple[int, ...], ...]:
    """The authors' conflict sets (step rectangles, Union-Find), static discs linking them.

    A routing robot whose rectangle meets only static discs is a set of its own, so that it
    plans around them; the others take their straight step.
    """
    if not known:
        return ()
    pos = [p[1] for p in known] + [(x, y) for x, y, _ in statics]
    step = [p[2] for p in known] + [(0.0, 0.0)] * len(statics)
    rad = [p[0].radius for p in known] + [r for _, _, r in statics]
    moving = [True] * len(known) + [False] * len(statics)
    ids = [p[0].id for p in known]
    sets = rectangle_conflict_lists(pos, step, rad, moving)
    return tuple(tuple(ids[i] for i in cs if i < len(known)) for cs in sets)


def _conflict_sets(known: tuple) -> tuple[tuple[int, ...], ...]:
    """The routing conflict sets of the known proposals (``negotiation.routing_conflict_sets``)."""
    if not known:
        return ()
    if len(known) == 1:  # alone: a set of its own if it deviates, else none
        return ((known[0][0].id,),) if known[0][4] else ()
    ids = [p[0].id for p in known]
    sets = routing_conflict_lists(
        [p[1] for p in known],
        [p[2] for p in known],
        [p[0].radius for p in known],
        [bool(p[4]) for p in known],
    )
    return tuple(tuple(ids[i] for i in cs) for cs in sets)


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
        if len(cset) <= 1:
            self._set_output("queue", (io.id,))
            self._set_output("received", ())
            self._set_output("complete", True)
            return S.SUCCESS
        # Members of one set hold the same set object (the route board's): one sort for all.
        order = io.shared(
            ("set-order", id(cset), level, io.epoch()),
            lambda: (_SetOrder(cset, io.priority_keys(), level), cset),
        )[0]
        queue = order.queue(io.id)
        self._set_output("queue", queue)
        topic = f"route-queue/{order.first}/{level}"
        reach = None if _broadcast(io) else _reach(io.radius, io.step_length)
        if not self._posted:
            io.post(topic, (queue, ""), reach=reach)
            self._posted = True
            return S.RUNNING
        got = io.take(topic)
        if got is None:
            io.post(topic, (queue, ""), reach=reach)
            return S.RUNNING
        self._set_output("received", tuple(map(_DATUM, got.items[1:])))
        self._set_output("complete", len(got.items) >= len(cset))
        return S.SUCCESS


class _SetOrder:
    """A conflict set sorted by the needs order, for every member at once.

    Each member sorts the set listing itself first, then the others in set order (Alg. 2),
    and a stable sort keeps ties in that order: a member's queue is the set's stable order
    with the member moved to the front of its tie. Keys are computed once per set.
    """

    def __init__(self, cset: tuple, keys: Any, level: int) -> None:
        members = [p[0] for p in cset]
        self.ids = [m.id for m in members]
        self.first = min(self.ids)
        used = tuple(keys[: level + 1])
        key_of = [tuple(k(m) for k in used) for m in members]
        if len(members) >= _SORT_MEMO:
            ranked = sort_queue(members, keys, level)  # the memoised sort of big sets
            at = {id(m): i for i, m in enumerate(members)}
            base = [at[id(m)] for m in ranked]
        else:
            base = sorted(range(len(members)), key=key_of.__getitem__)
        self.base = [self.ids[i] for i in base]
        # The first place of each member's tie in the stable order.
        self.tie_start: dict[int, int] = {}
        start = 0
        for place, i in enumerate(base):
            if place and key_of[i] != key_of[base[place - 1]]:
                start = place
            self.tie_start[self.ids[i]] = start
        self._queues: dict[int, tuple[int, ...]] = {}

    def queue(self, me: int) -> tuple[int, ...]:
        got = self._queues.get(me)
        if got is None:
            base = self.base
            at = base.index(me)
            start = self.tie_start[me]
            got = (*base[:start], me, *base[start:at], *base[at + 1 :])
            self._queues[me] = got
        return got


_SORT_MEMO = 64
"""From this size on, sets are sorted by :func:`sort_queue`'s memoised path."""


def _straight_is_free(mine: tuple, others: tuple, obstacles: tuple) -> bool:
    """True if the straight step keeps clear of every static disc and every nearby move."""
    if not obstacles and not others:
        return True  # nothing to keep clear of (what the check itself answers)
    me: RobotInfo = mine[0]
    return geometry.step_is_clear(
        mine[1],
        mine[2],
        me.radius,
        obstacles=obstacles,
        positions=tuple(p[1] for p in others),
        steps=tuple(p[2] for p in others),
        radii=tuple(p[0].radius for p in others),
    )


def _route_agents(cset: tuple, queue: tuple[int, ...], own_step: float) -> tuple[RouteAgent, ...]:
    """The planner's agents of a conflict set, in queue order."""
    by_id = {p[0].id: p for p in cset}
    return tuple(
        RouteAgent(
            id=i,
            position=by_id[i][1],
            goal=by_id[i][3],
            radius=by_id[i][0].radius,
            step=float(np.hypot(*by_id[i][2])) or own_step,
        )
        for i in queue
    )


class ExecuteRoute(SassBehaviour):
    """Execute: move or stop as the routing planner decides for the agreed queue."""

    PLANNER_KIND = "routing"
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
        others = self.get_input("others")
        # The static discs near any member: every member hands the planner the same request.
        obstacles = io.static_near(tuple(p[1] for p in cset), _reach(io.radius, io.step_length))
        if len(cset) <= 1 and not cset[0][4] and _straight_is_free(cset[0], others, obstacles):
            io.command(cset[0][2])
            return S.SUCCESS
        queue = self.get_input("queue") if len(cset) > 1 else (io.id,)
        # Members that agreed on the queue of one set object build its agents once.
        agents = io.shared(
            ("route-agents", id(cset), queue, io.step_length),
            lambda: (_route_agents(cset, queue, io.step_length), cset),
        )[0]
        moving = tuple((p[1][0], p[1][1], p[2][0], p[2][1], p[0].radius) for p in others)
        request = RoutingRequest(agents=agents, obstacles=obstacles, moving=moving)
        plan = io.plan("routing", request, self.get_input("planner"))
        if isinstance(plan, Infeasible):
            io.report("infeasible.routing", key=plan.reason)
            io.command((0.0, 0.0))
            return S.SUCCESS
        assert isinstance(plan, RoutingPlan)
        step = plan.steps[queue.index(io.id)]
        io.report("passes.routing", key=queue, count=plan.passes)
        io.report("fallbacks.routing", key=queue, count=plan.fallbacks)
        if step == (0.0, 0.0):
            io.report("wait.routing", key=io.id)
        io.command(step)
        return S.SUCCESS
