"""Behaviours and the needs composite on their own, against a fake robot.

Each test ticks one node (or one subtree of ``trees/sass.yaml``) and checks a per-tick
table: what the node returns, what it wrote to its ports and what it asked of the robot.
No simulator is involved: the fake robot below is the whole world a tree sees.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from sass_bt import formation
from sass_bt.behaviours import NeedsPriority, negotiate, perception, reflexes
from sass_bt.behaviours.protocol import Delivery, RobotProtocol
from sass_bt.negotiation import law_keys
from sass_bt.planning import registry
from sass_bt.planning.api import RobotInfo, TaskInfo
from sass_bt.trees import build_tree, load_tree_file

R, S, F, X = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID
STORAGE = py_trees.blackboard.Blackboard.storage
PLANNERS = {"selection": "linear-partition", "formation": "distance-matrix"}
PLANNERS["routing"] = "priority-stop-go"

Peers = Callable[[str, Any], tuple[tuple[int, Any], ...]]


class FakeRobot:
    """Robot 1 alone in an empty world; ``peers(topic, own datum)`` says what the others
    answer on a topic, so a test scripts a whole negotiation."""

    index, id, radius, step_length, capabilities = 0, 1, 1.0, 1.0, frozenset[str]()
    energy_policy = (20.0, 80.0)
    formation_gap, routing_round = 3.0, "local"

    def __init__(self, *, peers: Peers = lambda topic, own: (), tasks: tuple = ()) -> None:
        self.position, self.battery, self.peers, self.tasks = np.zeros(2), 100.0, peers, tasks
        self.cycle, self.epoch_, self.gap, self.assignment = 0, 1, np.inf, (0, None)
        self.posted: dict[str, Any] = {}
        self.log: list[tuple[str, Any]] = []

    def sense(self, task: int = 0) -> RobotInfo:
        return RobotInfo(self.id, (0.0, 0.0), self.battery, task=task or None, radius=1.0)

    def now(self) -> int:
        return self.cycle

    def epoch(self) -> int:
        return self.epoch_

    def released_tasks(self) -> tuple[TaskInfo, ...]:
        return self.tasks

    def nearest_clearance(self) -> tuple[float, np.ndarray]:
        return self.gap, np.array([1.0, 0.0])

    def static_neighbours(self, reach: float) -> tuple:
        return ()

    def static_near(self, points: tuple, reach: float) -> tuple:
        return ()

    def wrecks(self) -> tuple:
        return ()

    def chargers(self) -> tuple:
        return ()

    def priority_keys(self) -> list:
        return law_keys("Low_E", task_rank={}, battery_resolution=1.0)

    def post(self, topic: str, datum: Any, *, reach: float | None = None) -> None:
        self.posted[topic] = datum
        self.log.append(("post", topic))

    def take(self, topic: str) -> Delivery | None:
        if topic not in self.posted:
            return None
        own = self.posted.pop(topic)
        items = ((self.id, own), *self.peers(topic, own))
        return Delivery(items, complete=True, participants=len(items))

    def request_round(self) -> None:
        self.log.append(("round", None))

    def plan(self, kind: str, request: Hashable, planner: str = "") -> Any:
        return registry.create(kind, planner or PLANNERS[kind]).plan(
            request, rng=np.random.default_rng(0)
        )

    def shared(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        return compute()

    def command(self, step: tuple[float, float]) -> None:
        self.log.append(("command", step))

    def set_assignment(self, task: int, goal: tuple[float, float] | None) -> None:
        self.assignment = (task, goal)

    def adopt_plan(self, plan: Hashable) -> None:
        self.log.append(("adopt", None))

    def charge(self) -> None:
        self.log.append(("charge", None))

    def sleep(self) -> None:
        self.log.append(("sleep", None))

    def request_replan(self, reason: str = "") -> None:
        self.log.append(("replan", reason))

    def report(self, event: str, key: Hashable = None, count: int = 1) -> None:
        self.log.append(("report", event))


def test_the_fake_robot_and_the_simulators_robot_speak_the_protocol() -> None:
    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    sim = Simulation(load_scenario("scenarios/r5-t1.yaml"))
    assert isinstance(FakeRobot(), RobotProtocol)
    assert isinstance(sim.robots[0], RobotProtocol)
    sim.close()


def _ported(node: Any, **remaps: str) -> Any:
    """``node`` with its ports bound (``port=key``) under namespace ``/t``, set up on a robot."""
    node.setup_ports(port_remappings=remaps, subtree_namespace="/t")
    return node


def _tree(root: py_trees.behaviour.Behaviour, robot: FakeRobot) -> py_trees.trees.BehaviourTree:
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(robot=robot)
    return tree


def _tick(tree: py_trees.trees.BehaviourTree, robot: FakeRobot) -> Status:
    tree.tick()
    robot.cycle += 1
    return tree.root.status


# ------------------------------------------------------------------------ the needs


class Counting(py_trees.behaviour.Behaviour):
    """Returns ``status`` every tick; counts how often it was started and stopped."""

    def __init__(self, name: str, status: Status = R) -> None:
        super().__init__(name=name)
        self.result, self.started, self.stopped = status, 0, 0

    def initialise(self) -> None:
        self.started += 1

    def update(self) -> Status:
        return self.result

    def terminate(self, new_status: Status) -> None:
        if new_status == X:
            self.stopped += 1


NEEDS = ("safety", "basic", "capability", "teaming")


def _needs_tree() -> tuple[py_trees.trees.BehaviourTree, list[Counting]]:
    levels = [Counting(n) for n in (*NEEDS, "upgrade")]
    levels[-1].result = S
    ports = {f"{n}_met": f"/t/{n}" for n in NEEDS}
    needs = _ported(NeedsPriority("needs", children=list(levels)), **ports, active_need="/t/active")
    return _tree(needs, FakeRobot()), levels


# tick: needs unmet (others met) -> running child, composite status, active need
PREEMPTION = [
    ((), "upgrade", S),
    (("teaming",), "teaming", R),
    (("teaming",), "teaming", R),
    (("basic", "teaming"), "basic", R),  # basic preempts teaming
    (("safety", "basic"), "safety", R),  # safety preempts basic
    (("capability",), "capability", R),
    ((), "upgrade", S),
]


def test_the_lowest_unmet_need_preempts_every_higher_one() -> None:
    tree, levels = _needs_tree()
    by_name = {c.name: c for c in levels}
    previous = None
    for tick, (unmet, active, status) in enumerate(PREEMPTION):
        for n in NEEDS:
            STORAGE[f"/t/{n}"] = n not in unmet
        tree.tick()
        assert (tree.root.status, STORAGE["/t/active"]) == (status, active), f"tick {tick}"
        running = [c.name for c in levels if c.status == R]
        assert running == ([active] if status == R else []), f"tick {tick}"
        if previous not in (None, active) and previous != "upgrade":
            assert by_name[previous].status == X, f"tick {tick}: {previous} not stopped"
        previous = active
    # started once per stretch of ticks, stopped whenever preempted
    assert [(c.started, c.stopped) for c in levels] == [(1, 1), (1, 1), (1, 1), (1, 1), (2, 0)]


def test_an_unwired_need_counts_as_met() -> None:
    levels = [Counting(n) for n in (*NEEDS, "upgrade")]
    needs = _ported(NeedsPriority("needs", children=list(levels)), basic_met="/t/basic")
    tree = _tree(needs, FakeRobot())
    STORAGE["/t/basic"] = False
    tree.tick()
    assert [c.status for c in levels] == [X, R, X, X, X]


# ------------------------------------------------------------------------ decorators


def test_restart_on_change_starts_its_child_afresh_on_a_new_epoch() -> None:
    child = Counting("mission")
    node = _ported(reflexes.RestartOnChange("teaming", child), epoch="/t/epoch")
    tree = _tree(node, FakeRobot())
    table = [(1, R, 1, 0), (1, R, 1, 0), (2, R, 2, 1), (2, R, 2, 1), (5, R, 3, 2)]
    for tick, (epoch, status, started, stopped) in enumerate(table):
        STORAGE["/t/epoch"] = epoch
        tree.tick()
        assert (node.status, child.started, child.stopped) == (status, started, stopped), tick


def test_restart_on_change_passes_its_childs_end_through() -> None:
    child = Counting("mission", status=F)
    node = _ported(reflexes.RestartOnChange("teaming", child), epoch="/t/epoch")
    tree = _tree(node, FakeRobot())
    STORAGE["/t/epoch"] = 1
    tree.tick()
    assert node.status == F


# ------------------------------------------------------------------------ agree


def _agree(robot: FakeRobot, received: tuple, *, level: int = 0, complete: bool = True) -> Any:
    for key, value in {
        "queue": (1, 2),
        "plan": 7,
        "received": received,
        "complete": complete,
        "level": level,
        "epoch": 3,
    }.items():
        STORAGE[f"/t/{key}"] = value
    ports = {p: f"/t/{p}" for p in ("queue", "plan", "received", "complete", "level", "epoch")}
    node = _ported(
        negotiate.Agree("agree"), **ports, next_level="/t/next", stage="__const_selection"
    )
    node.setup(robot=robot)
    node.tick_once()
    return node.status


AGREE = [
    # received, level, complete -> status, next level, round asked
    ((((1, 2), 7),), 0, True, S, None, False),
    ((), 0, True, S, None, False),  # alone: nobody disagrees
    ((((2, 1), 7),), 0, True, F, 1, True),  # another queue: next key of the needs order
    ((((1, 2), 8),), 0, True, F, 1, True),  # another plan
    ((((1, 2), 7),), 0, False, F, 1, True),  # equal, but not everyone was heard
    ((((2, 1), 7),), 1, True, F, 1, True),  # no key left: stays at the last
]


@pytest.mark.parametrize(("received", "level", "complete", "status", "nxt", "asks"), AGREE)
def test_agree(
    received: tuple, level: int, complete: bool, status: Status, nxt: int | None, asks: bool
) -> None:
    robot = FakeRobot()
    keys = len(robot.priority_keys())
    assert keys == 2  # Low_E: energy, then id; the table's last row is at the last key
    assert _agree(robot, received, level=level, complete=complete) == status
    assert STORAGE.get("/t/next") == nxt
    assert (("round", None) in robot.log) == asks
    assert (("report", "conflict.selection") in robot.log) == (status == F)


# ------------------------------------------------------------------------ the reflexes


def test_assess_needs_reads_once_per_cycle_and_reports_the_critical_level() -> None:
    robot = FakeRobot()
    node = _ported(
        perception.AssessNeeds("assess"),
        battery="/t/battery",
        tasks="/t/tasks",
        basic_met="/t/basic",
        safety_met="/t/safety",
        critical_level="/t/critical",
    )
    node.setup(robot=robot)
    STORAGE.update({"/t/battery": 50.0, "/t/tasks": ()})
    table = [(50.0, False, True), (50.0, True, True), (10.0, True, False), (30.0, True, True)]
    for tick, (battery, same_cycle, met) in enumerate(table):
        if not same_cycle:
            robot.cycle += 1
        STORAGE["/t/battery"] = battery
        node.tick_once()
        robot.cycle += 1
        assert (node.status, STORAGE["/t/basic"]) == (S, met), tick
    assert STORAGE["/t/critical"] == 20.0


def test_move_apart_steps_away_and_says_what_it_does() -> None:
    robot = FakeRobot()
    robot.gap = -0.5
    node = _ported(reflexes.MoveApart("safety"), activity="/t/activity")
    node.setup(robot=robot)
    node.tick_once()
    assert node.status == R and STORAGE["/t/activity"] == "safety"
    (step,) = [v for k, v in robot.log if k == "command"]
    assert step[0] == pytest.approx(0.5 + 1e-6) and step[1] == 0.0


# ------------------------------------------------------------------------ negotiation loops


SASS = load_tree_file("trees/sass.yaml")
TASK = TaskInfo(id=1, center=(50.0, 0.0), radius=5.0, min_robots=2)
PEER = RobotInfo(2, (0.0, 10.0), 90.0, radius=1.0)


def _subtree(name: str, robot: FakeRobot, **keys: Any) -> py_trees.trees.BehaviourTree:
    root = build_tree(SASS, namespace="/r", tree=name)
    for key, value in keys.items():
        STORAGE[f"/r/{key}"] = value
    return _tree(root, robot)


def _disagree_first(base: str) -> Peers:
    """The peer answers with its datum, and first with a queue that is not ours."""

    def peers(topic: str, own: Any) -> tuple[tuple[int, Any], ...]:
        if topic.startswith(f"{base}-queue/") and topic.endswith("/0"):
            queue, plan = own
            return ((2, (tuple(reversed(queue)), plan)),)
        if topic.startswith(f"{base}-queue/"):
            return ((2, own),)
        return ((2, PEER),)

    return peers


def _posts(robot: FakeRobot) -> list[str]:
    out = [t for k, t in robot.log if k == "post"]
    robot.log.clear()
    return out


def test_selection_negotiates_until_the_queues_agree() -> None:
    robot = FakeRobot(peers=_disagree_first("selection"), tasks=(TASK,))
    me = robot.sense()
    tree = _subtree("Selection", robot, self=me, tasks=(TASK,), epoch=3)
    # tick -> tree status, topics posted this tick
    table = [
        (R, ["selection/3/0"]),  # communicate: post own datum
        (R, ["selection-queue/3/0/0"]),  # plan; negotiate: post queue at level 0
        (R, []),  # agree: the peer's queue differs -> retry at level 1
        (R, ["selection/3/0"]),
        (R, ["selection-queue/3/0/1"]),
        (S, []),  # agree; execute: both robots join task 1
    ]
    for tick, (status, posted) in enumerate(table):
        assert (_tick(tree, robot), _posts(robot)) == (status, posted), f"tick {tick}"
    assert STORAGE["/r/task"] == 1 and set(STORAGE["/r/group"]) == {1, 2}


def test_selection_falls_back_to_its_own_plan_after_the_last_attempt() -> None:
    def never(topic: str, own: Any) -> tuple[tuple[int, Any], ...]:
        if topic.startswith("selection-queue/"):
            return ((2, (tuple(reversed(own[0])), own[1])),)
        return ((2, PEER),)

    robot = FakeRobot(peers=never, tasks=(TASK,))
    tree = _subtree("Selection", robot, self=robot.sense(), tasks=(TASK,), epoch=3)
    statuses = [_tick(tree, robot) for _ in range(6 * 3)]
    assert statuses == [R] * 17 + [S]
    events = [e for k, e in robot.log if k == "report"]
    assert events.count("conflict.selection") == 6 and events[-1] == "unresolved.selection"


def test_formation_negotiates_then_takes_a_vertex() -> None:
    robot = FakeRobot(peers=_disagree_first("formation"), tasks=(TASK,))
    tree = _subtree("Formation", robot, self=robot.sense(1), tasks=(TASK,), epoch=3, task=1)
    table = [
        (R, ["formation/3/1"]),
        (R, ["formation-queue/3/1/0"]),
        (R, []),
        (R, ["formation/3/1"]),
        (R, ["formation-queue/3/1/1"]),
        (S, []),
    ]
    for tick, (status, posted) in enumerate(table):
        assert (_tick(tree, robot), _posts(robot)) == (status, posted), f"tick {tick}"
    task, goal = robot.assignment
    assert task == 1 and goal == STORAGE["/r/goal"]
    radius = formation.formation_radius(5.0, 2, 1.0)
    assert np.hypot(goal[0] - 50.0, goal[1]) == pytest.approx(radius)


def test_routing_steps_straight_when_no_one_is_in_the_way() -> None:
    robot = FakeRobot()
    tree = _subtree("Routing", robot, self=robot.sense(), goal=(10.0, 0.0), epoch=3)
    table = [
        (R, ["route"], None),  # plan the straight step; offer it
        (R, [], (1.0, 0.0)),  # alone in its conflict set: take the straight step
    ]
    for tick, (status, posted, step) in enumerate(table):
        assert _tick(tree, robot) == status, f"tick {tick}"
        commands = [v for k, v in robot.log if k == "command"]
        assert (_posts(robot), commands[-1] if commands else None) == (posted, step), tick
    assert STORAGE["/r/routing"] == 0  # the cycle it offered its route in


def test_routing_negotiates_a_conflict_and_the_lower_priority_robot_waits() -> None:
    # the peer stands right ahead and steps toward robot 1: a potential collision
    peer = RobotInfo(2, (1.5, 0.0), 10.0, radius=1.0)
    proposal = (peer, (1.5, 0.0), (-1.0, 0.0), (-10.0, 0.0), False)

    def peers(topic: str, own: Any) -> tuple[tuple[int, Any], ...]:
        if topic == "route":
            return ((2, proposal),)
        queue, plan = own
        return ((2, (queue if topic.endswith("/1") else tuple(reversed(queue)), plan)),)

    robot = FakeRobot(peers=peers)
    tree = _subtree("Routing", robot, self=robot.sense(), goal=(10.0, 0.0), epoch=3)
    table = [
        (R, ["route"]),  # offer the straight step
        (R, ["route-queue/1/0"]),  # a conflict set {1, 2}: negotiate its queue
        (R, []),  # the queues differ: retry at the next key
        (R, ["route-queue/1/1"]),
        (R, []),  # agreed: execute by the agreed queue
    ]
    commands = []
    for tick, (status, posted) in enumerate(table):
        assert _tick(tree, robot) == status, f"tick {tick}"
        commands += [v for k, v in robot.log if k == "command"]
        assert _posts(robot) == posted, f"tick {tick}"
    assert STORAGE["/r/queue"][0] == 2  # Low_E: the robot with less energy goes first
    assert commands == [(0.0, 0.0)]  # robot 1 waits
