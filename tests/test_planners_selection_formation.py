"""Built-in selection and formation planners: exact optima, invariants, hand-made outcomes."""

from __future__ import annotations

import copy
import itertools
import math
import re
from typing import Any

import numpy as np
import pytest

from planners.cata_u import CataUFormation, predicts_collision
from planners.distance_matrix import DistanceMatrixFormation
from planners.greedy import GreedyNearestFormation
from planners.hungarian import (
    HungarianFormation,
    HungarianSelection,
    optimal_formation_distance,
    polygon_slots,
)
from planners.linear_partition import LinearPartition
from sass_bt.planning.api import (
    KINDS,
    FormationPlan,
    FormationPlanner,
    FormationRequest,
    Infeasible,
    RobotInfo,
    SelectionPlan,
    SelectionPlanner,
    SelectionRequest,
    TaskInfo,
)

FORMATION_PLANNERS = (
    DistanceMatrixFormation,
    CataUFormation,
    HungarianFormation,
    GreedyNearestFormation,
)
SELECTION_PLANNERS = (LinearPartition, HungarianSelection)
TASK = TaskInfo(id=7, center=(0.0, 0.0), radius=100.0)


def rng() -> np.random.Generator:
    return np.random.default_rng(0)


def selection_request(
    batteries: list[float],
    mins: list[int],
    *,
    robot_caps: list[set[str]] | None = None,
    task_caps: list[set[str]] | None = None,
    positions: list[tuple[float, float]] | None = None,
) -> SelectionRequest:
    robots = tuple(
        RobotInfo(
            id=100 + k,
            position=positions[k] if positions else (float(k), 0.0),
            battery=float(b),
            capabilities=frozenset(robot_caps[k]) if robot_caps else frozenset(),
        )
        for k, b in enumerate(batteries)
    )
    tasks = tuple(
        TaskInfo(
            id=k + 1,
            center=(300.0 * k, 200.0),
            radius=50.0,
            min_robots=m,
            capabilities=frozenset(task_caps[k]) if task_caps else frozenset(),
        )
        for k, m in enumerate(mins)
    )
    return SelectionRequest(robots=robots, tasks=tasks)


def formation_request(
    positions: list[tuple[float, float]], vertices: list[tuple[float, float]]
) -> FormationRequest:
    robots = tuple(RobotInfo(id=k, position=p, battery=50.0) for k, p in enumerate(positions))
    return FormationRequest(task=TASK, robots=robots, vertices=tuple(vertices), speed=10.0)


def points(array: np.ndarray) -> list[tuple[float, float]]:
    return [(float(x), float(y)) for x, y in array]


def random_formation(generator: np.random.Generator, n: int) -> FormationRequest:
    positions = points(generator.uniform(0, 1500, (n, 2)))
    (center,) = points(generator.uniform(300, 1200, (1, 2)))
    return formation_request(positions, points(polygon_slots(center, 150.0, n)))


def total_distance(request: FormationRequest, plan: FormationPlan) -> float:
    return sum(
        math.dist(robot.position, request.vertices[v])
        for robot, v in zip(request.robots, plan.assignment, strict=True)
    )


def brute_force_cuts(
    batteries: list[float], mins: list[int], objective: str
) -> tuple[float, tuple[int, ...]]:
    """Best value and lexicographically first optimal cut points, by enumeration."""
    n, m = len(batteries), len(mins)
    prefix = np.concatenate(([0.0], np.cumsum(batteries)))
    best: tuple[float, tuple[int, ...]] | None = None
    for cuts in itertools.combinations_with_replacement(range(n + 1), m - 1):
        bounds = (0, *cuts, n)
        if any(bounds[k + 1] - bounds[k] < mins[k] for k in range(m)):
            continue
        sums = [prefix[bounds[k + 1]] - prefix[bounds[k]] for k in range(m)]
        value = max(sums) if objective == "max" else max(sums) - min(sums)
        if best is None or value < best[0]:
            best = (value, cuts)
    assert best is not None
    return best


def block_cuts(plan: SelectionPlan) -> tuple[int, ...]:
    return tuple(int(c) for c in np.cumsum([len(g) for g in plan.groups])[:-1])


# --------------------------------------------------------------------------- linear partition


@pytest.mark.parametrize("objective", ["max", "range"])
def test_linear_partition_matches_brute_force(objective: str) -> None:
    generator = np.random.default_rng(42)
    checked = 0
    while checked < 150:
        n, m = int(generator.integers(1, 10)), int(generator.integers(1, 5))
        mins = [int(x) for x in generator.integers(0, 3, m)]
        if sum(mins) > n:
            continue
        # Integer batteries make ties common, so the tie rule is exercised too.
        batteries = [float(x) for x in generator.integers(0, 6, n) * 10]
        request = selection_request(batteries, mins)
        plan = LinearPartition(objective=objective).plan(request, rng=rng())
        assert isinstance(plan, SelectionPlan)
        value, cuts = brute_force_cuts(batteries, mins, objective)
        sums = [
            sum(batteries[r.id - 100] for r in request.robots if r.id in g) for g in plan.groups
        ]
        got = max(sums) if objective == "max" else max(sums) - min(sums)
        assert got == pytest.approx(value)
        assert block_cuts(plan) == cuts, (batteries, mins)
        checked += 1


def test_linear_partition_known_case_and_tie_rule() -> None:
    # Largest block sum is at least 60 (one robot); [10 20 30 | 60] and others reach it.
    request = selection_request([10, 20, 30, 60], [1, 1])
    plan = LinearPartition().plan(request, rng=rng())
    assert plan == SelectionPlan(groups=((100, 101, 102), (103,)), task_ids=(1, 2))
    # All-equal batteries: many optima; the earliest cut points win.
    plan = LinearPartition().plan(selection_request([5] * 6, [1, 1, 1]), rng=rng())
    assert isinstance(plan, SelectionPlan)
    assert [len(g) for g in plan.groups] == [2, 2, 2]
    plan = LinearPartition().plan(selection_request([0, 0, 0, 9], [1, 1]), rng=rng())
    assert isinstance(plan, SelectionPlan)
    assert [len(g) for g in plan.groups] == [1, 3]


def test_linear_partition_range_objective_differs_from_max() -> None:
    batteries = [30.0, 30.0, 70.0, 60.0, 50.0]
    request = selection_request(batteries, [1, 1, 1])
    max_plan = LinearPartition(objective="max").plan(request, rng=rng())
    range_plan = LinearPartition(objective="range").plan(request, rng=rng())
    assert isinstance(max_plan, SelectionPlan) and isinstance(range_plan, SelectionPlan)
    # Both reach the least largest sum, 110; "max" keeps the earliest cuts (30 | 100 | 110),
    # "range" the least spread (60 | 70 | 110).
    assert block_cuts(max_plan) == (1, 3)
    assert block_cuts(range_plan) == (2, 3)


def test_linear_partition_honours_minimums_and_covers_everyone() -> None:
    generator = np.random.default_rng(7)
    for _ in range(50):
        m = int(generator.integers(1, 6))
        mins = [int(x) for x in generator.integers(1, 5, m)]
        n = sum(mins) + int(generator.integers(0, 10))
        batteries = list(generator.uniform(0, 100, n))
        request = selection_request(batteries, mins)
        plan = LinearPartition().plan(request, rng=rng())
        assert isinstance(plan, SelectionPlan)
        assert plan.task_ids == tuple(t.id for t in request.tasks)
        members = [robot for group in plan.groups for robot in group]
        assert members == [r.id for r in request.robots]  # contiguous, in queue order
        for group, task in zip(plan.groups, request.tasks, strict=True):
            assert len(group) >= task.min_robots


def test_linear_partition_too_few_robots_is_infeasible() -> None:
    plan = LinearPartition().plan(selection_request([50, 60, 70], [2, 2]), rng=rng())
    assert isinstance(plan, Infeasible)
    assert "3 robots" in plan.reason and "4" in plan.reason


def test_linear_partition_no_tasks_and_no_robots() -> None:
    assert LinearPartition().plan(selection_request([50, 60], []), rng=rng()) == SelectionPlan(
        groups=(), task_ids=()
    )
    plan = LinearPartition().plan(selection_request([], [0, 0]), rng=rng())
    assert plan == SelectionPlan(groups=((), ()), task_ids=(1, 2))


def test_linear_partition_impossible_capability_is_infeasible() -> None:
    request = selection_request(
        [50, 60, 70], [1, 1], robot_caps=[{"arm"}, set(), {"arm"}], task_caps=[set(), {"camera"}]
    )
    plan = LinearPartition().plan(request, rng=rng())
    assert isinstance(plan, Infeasible)
    assert "task 2" in plan.reason and "'camera'" in plan.reason
    # Each capability exists, but no robot has both.
    request = selection_request(
        [50, 60], [1], robot_caps=[{"arm"}, {"camera"}], task_caps=[{"arm", "camera"}]
    )
    plan = LinearPartition().plan(request, rng=rng())
    assert isinstance(plan, Infeasible)
    assert "task 1" in plan.reason and "all of" in plan.reason


def test_linear_partition_capabilities_contiguous_when_possible() -> None:
    # Without capabilities [90 | 90 10 10 10] is best (largest sum 120). Task 1 needs the
    # arm that only robots 0-1 have, task 2 wheels that only robots 2-4 have: the best
    # contiguous split honouring that is [90 90 | 10 10 10].
    batteries = [90.0, 90.0, 10.0, 10.0, 10.0]
    plan = LinearPartition().plan(selection_request(batteries, [1, 1]), rng=rng())
    assert plan == SelectionPlan(groups=((100,), (101, 102, 103, 104)), task_ids=(1, 2))
    request = selection_request(
        batteries,
        [1, 1],
        robot_caps=[{"arm"}, {"arm"}, {"wheels"}, {"wheels"}, {"wheels"}],
        task_caps=[{"arm"}, {"wheels"}],
    )
    plan = LinearPartition().plan(request, rng=rng())
    assert plan == SelectionPlan(groups=((100, 101), (102, 103, 104)), task_ids=(1, 2))


def test_linear_partition_capability_fallback() -> None:
    # The arm robots are at the back of the queue, so no contiguous split gives task 1
    # (first block) an arm robot: the greedy fallback runs.
    request = selection_request(
        [40, 30, 20, 80, 70],
        [1, 2],
        robot_caps=[set(), set(), set(), {"arm"}, {"arm"}],
        task_caps=[{"arm"}, set()],
    )
    plan = LinearPartition().plan(request, rng=rng())
    # Minimums: task 1 takes robot 3 (first arm robot), task 2 robots 0 and 1 (sum 70);
    # then robot 2 (20) -> task 2 (70 < 80) and robot 4 (70) -> task 1 (80 < 90).
    assert plan == SelectionPlan(groups=((103, 104), (100, 101, 102)), task_ids=(1, 2))


def test_linear_partition_fallback_matching_and_idle_robot() -> None:
    # Greedy in priority order would give task 1 robot 0 (the only camera+arm robot that task
    # 2 needs); the matching repairs it. Robot 2 can do neither task and stays idle.
    request = selection_request(
        [10, 20, 30, 40],
        [1, 1],
        robot_caps=[{"arm", "camera"}, {"arm"}, set(), {"arm"}],
        task_caps=[{"arm"}, {"arm", "camera"}],
    )
    plan = LinearPartition().plan(request, rng=rng())
    assert isinstance(plan, SelectionPlan)
    assert 100 in plan.groups[1]
    assert plan.task_of(102) is None
    capable = {r.id: r.capabilities for r in request.robots}
    members = [robot for group in plan.groups for robot in group]
    assert sorted(members) == [100, 101, 103]
    for group, task in zip(plan.groups, request.tasks, strict=True):
        assert len(group) >= task.min_robots
        assert all(task.capabilities <= capable[r] for r in group)


def test_linear_partition_capabilities_random_invariants() -> None:
    generator = np.random.default_rng(3)
    names = ["arm", "camera"]
    for _ in range(100):
        n, m = int(generator.integers(2, 12)), int(generator.integers(1, 4))
        robot_caps = [{c for c in names if generator.random() < 0.6} for _ in range(n)]
        task_caps = [{c for c in names if generator.random() < 0.3} for _ in range(m)]
        mins = [int(x) for x in generator.integers(0, 3, m)]
        request = selection_request(
            list(generator.uniform(0, 100, n)), mins, robot_caps=robot_caps, task_caps=task_caps
        )
        plan = LinearPartition().plan(request, rng=rng())
        if isinstance(plan, Infeasible):
            continue
        members = [robot for group in plan.groups for robot in group]
        assert len(members) == len(set(members))
        by_id = {r.id: r for r in request.robots}
        for group, task in zip(plan.groups, request.tasks, strict=True):
            assert len(group) >= task.min_robots
            assert all(task.capabilities <= by_id[r].capabilities for r in group)
        for robot in request.robots:  # a robot able to do some task has one
            if any(t.capabilities <= robot.capabilities for t in request.tasks):
                assert robot.id in members


def test_linear_partition_bad_battery_is_infeasible() -> None:
    plan = LinearPartition().plan(selection_request([50, -1], [1]), rng=rng())
    assert isinstance(plan, Infeasible) and "robot 101" in plan.reason


@pytest.mark.parametrize("objective", ["max", "range"])
def test_linear_partition_thousand_robots_fifty_tasks(objective: str) -> None:
    generator = np.random.default_rng(0)
    batteries = list(np.clip(generator.normal(90, 10, 1000), 0.1, 100))
    plan = LinearPartition(objective=objective).plan(
        selection_request(batteries, [1] * 50), rng=rng()
    )
    assert isinstance(plan, SelectionPlan)
    assert sum(len(g) for g in plan.groups) == 1000
    sums = [sum(batteries[r - 100] for r in g) for g in plan.groups]
    assert max(sums) < sum(batteries) / 50 + 100  # within one robot of perfect balance


# --------------------------------------------------------------------------- formation


def test_distance_matrix_queue_order_decides_the_contested_vertex() -> None:
    vertices = [(0.0, -100.0), (0.0, 100.0), (100.0, 0.0)]  # N, S, E
    a, b, c = (10.0, -300.0), (-10.0, -250.0), (300.0, 0.0)  # a, b want N; c wants E
    planner = DistanceMatrixFormation()
    # a first: a takes N; b's N is gone, it takes E (conflict); c's E is gone (conflict).
    assert planner.plan(formation_request([a, b, c], vertices), rng=rng()) == FormationPlan(
        assignment=(0, 2, 1), conflicts=2
    )
    # b first: b takes N; a loses N (conflict) and takes E; c loses E (conflict).
    assert planner.plan(formation_request([b, a, c], vertices), rng=rng()) == FormationPlan(
        assignment=(0, 2, 1), conflicts=2
    )
    # c first: c takes E, a takes N, b loses N and gets S: one conflict.
    assert planner.plan(formation_request([c, a, b], vertices), rng=rng()) == FormationPlan(
        assignment=(2, 0, 1), conflicts=1
    )


def test_distance_matrix_ties_go_to_the_lowest_vertex() -> None:
    plan = DistanceMatrixFormation().plan(
        formation_request([(0.0, 0.0), (0.0, 0.0)], [(0.0, 5.0), (5.0, 0.0)]), rng=rng()
    )
    assert plan == FormationPlan(assignment=(0, 1), conflicts=1)


@pytest.mark.parametrize("planner_class", FORMATION_PLANNERS)
def test_every_vertex_taken_once(planner_class: Any) -> None:
    generator = np.random.default_rng(5)
    planner = planner_class()
    for n in [0, 1, 2, 3, 7, 20]:
        request = random_formation(generator, n)
        plan = planner.plan(request, rng=rng())
        assert isinstance(plan, FormationPlan)
        assert sorted(plan.assignment) == list(range(n))
        assert 0 <= plan.conflicts <= max(n - 1, 0)


@pytest.mark.parametrize("planner_class", FORMATION_PLANNERS)
def test_formation_needs_one_vertex_per_robot(planner_class: Any) -> None:
    request = formation_request([(0.0, 0.0), (1.0, 1.0)], [(5.0, 5.0)])
    plan = planner_class().plan(request, rng=rng())
    assert isinstance(plan, Infeasible)
    assert "2 robots" in plan.reason and "1 vertices" in plan.reason


@pytest.mark.parametrize("planner_class", FORMATION_PLANNERS + SELECTION_PLANNERS)
def test_deterministic_and_no_mutation(planner_class: Any) -> None:
    generator = np.random.default_rng(11)
    if planner_class.KIND == "formation":
        request: object = random_formation(generator, 12)
    else:
        request = selection_request(
            list(generator.uniform(0, 100, 12)),
            [2, 3, 1],
            positions=points(generator.uniform(0, 1500, (12, 2))),
        )
    before = copy.deepcopy(request)
    planner = planner_class()
    first = planner.plan(request, rng=np.random.default_rng(1))
    second = planner.plan(request, rng=np.random.default_rng(2))
    assert first == second
    assert request == before
    assert not isinstance(first, Infeasible)


def test_hungarian_is_the_lower_bound() -> None:
    generator = np.random.default_rng(9)
    for n in [2, 3, 5, 8, 15]:
        for _ in range(10):
            request = random_formation(generator, n)
            plan = HungarianFormation().plan(request, rng=rng())
            assert isinstance(plan, FormationPlan) and plan.conflicts == 0
            optimum = total_distance(request, plan)
            positions = np.array([r.position for r in request.robots])
            assert optimal_formation_distance(
                positions, np.array(request.vertices)
            ) == pytest.approx(optimum)
            for other in (DistanceMatrixFormation, GreedyNearestFormation, CataUFormation):
                other_plan = other().plan(request, rng=rng())
                assert isinstance(other_plan, FormationPlan)
                assert optimum <= total_distance(request, other_plan) + 1e-9


def test_optimal_formation_distance_by_enumeration() -> None:
    generator = np.random.default_rng(4)
    positions, vertices = generator.uniform(0, 100, (5, 2)), generator.uniform(0, 100, (5, 2))
    best = min(
        sum(math.dist(positions[k], vertices[v]) for k, v in enumerate(perm))
        for perm in itertools.permutations(range(5))
    )
    assert optimal_formation_distance(positions, vertices) == pytest.approx(best)
    assert optimal_formation_distance(np.zeros((0, 2)), np.zeros((0, 2))) == 0.0
    with pytest.raises(ValueError, match="shape"):
        optimal_formation_distance(np.zeros((3, 3)), np.zeros((3, 2)))


def test_greedy_takes_the_closest_pair_first() -> None:
    # Robot 1 is closest to vertex 0 of all pairs, so it takes it although robot 0 is first.
    request = formation_request([(0.0, 0.0), (9.0, 0.0)], [(10.0, 0.0), (-50.0, 0.0)])
    assert GreedyNearestFormation().plan(request, rng=rng()) == FormationPlan(
        assignment=(1, 0), conflicts=0
    )
    assert DistanceMatrixFormation().plan(request, rng=rng()) == FormationPlan(
        assignment=(0, 1), conflicts=1
    )


def test_polygon_slots_north_then_clockwise_on_screen() -> None:
    slots = polygon_slots((100.0, 200.0), 50.0, 4)
    expected = [(100.0, 150.0), (150.0, 200.0), (100.0, 250.0), (50.0, 200.0)]
    np.testing.assert_allclose(slots, expected, atol=1e-9)


# --------------------------------------------------------------------------- CATA_U


def test_cata_u_penalty_changes_the_choice() -> None:
    # Robot 0 is slightly nearer N (313 px) than S (319.5 px). Robot 1, behind it, heads for
    # its own nearest vertex N too; robot 0's path to N converges on robot 1's inside the
    # cone and within the horizon (closest approach after ~31 ticks), so N's utility halves
    # and robot 0 takes S. Towards S the two move apart: no penalty.
    request = formation_request([(-300.0, -10.0), (-300.0, -60.0)], [(0.0, -100.0), (0.0, 100.0)])
    assert CataUFormation().plan(request, rng=rng()) == FormationPlan(assignment=(1, 0))
    assert CataUFormation(w=0.0).plan(request, rng=rng()) == FormationPlan(
        assignment=(0, 1), conflicts=1
    )
    assert DistanceMatrixFormation().plan(request, rng=rng()) == FormationPlan(
        assignment=(0, 1), conflicts=1
    )
    # Beyond a 20-tick horizon the approach is not predicted.
    assert CataUFormation(horizon=20).plan(request, rng=rng()) == FormationPlan(
        assignment=(0, 1), conflicts=1
    )


@pytest.mark.parametrize("offset", [0.0, 1e-12])
def test_cata_u_static_robot_is_an_obstacle_not_a_mover(offset: float) -> None:
    # Robot 0 stands on vertex C (or within 1e-12 of it) and takes it: it is static. Robot 1
    # at the origin would go to A (300, 0) straight through it, so A is penalised and robot 1
    # takes B (0, 310). Normalising robot 0's 1e-12 step to full speed along +x would make it
    # "move with" robot 1 and hide the collision.
    vertices = [(300.0, 0.0), (0.0, 310.0), (100.0 + offset, 0.0)]
    request = formation_request([(100.0, 0.0), (0.0, 0.0), (300.0, -400.0)], vertices)
    # L = 200 px: the penalty then outweighs only short detours (at the default 1000 px it
    # outweighs 693 px, and robot 2 would give up its vertex A as well).
    plan = CataUFormation(L=200.0).plan(request, rng=rng())
    assert plan == FormationPlan(assignment=(2, 1, 0), conflicts=1)
    # Without the penalty (or with the collision beyond the horizon) robot 1 takes A.
    for planner in (CataUFormation(L=200.0, w=0.0), CataUFormation(L=200.0, horizon=5)):
        assert planner.plan(request, rng=rng()) == FormationPlan(assignment=(2, 0, 1), conflicts=2)


def test_predicts_collision_cone() -> None:
    r = np.array([[100.0, 0.0]] * 5)
    v = np.array([[10.0, 0.0], [0.0, 0.0], [10.0, 5.0], [-10.0, 0.0], [10.0, 1.0]])
    # head-on, no relative motion, outside the cone (26.6 deg > 11.5 deg), moving away, inside.
    assert predicts_collision(r, v, np.full(5, 20.0), 50.0).tolist() == [
        True,
        False,
        False,
        False,
        True,
    ]
    # Closest approach after 10 ticks: outside a 9-tick horizon.
    assert not predicts_collision(r[:1], v[:1], np.array([20.0]), 9.0).any()
    # Overlapping discs: the cone opens to 90 degrees.
    assert predicts_collision(np.array([[5.0, 0.0]]), np.array([[1.0, 9.0]]), np.array([20.0]), 50)[
        0
    ]


# --------------------------------------------------------------------------- joint selection


def formation_total(request: SelectionRequest, plan: SelectionPlan) -> float:
    """Least total distance of every group to its task's polygon."""
    by_id = {r.id: r for r in request.robots}
    total = 0.0
    for group, task in zip(plan.groups, request.tasks, strict=True):
        slots = polygon_slots(task.center, task.radius, len(group))
        positions = np.array([by_id[r].position for r in group]).reshape(-1, 2)
        total += optimal_formation_distance(positions, slots)
    return total


def test_hungarian_joint_sizes_capabilities_and_optimality() -> None:
    generator = np.random.default_rng(21)
    for _ in range(20):
        n = 12
        robot_caps = [{"arm"} if generator.random() < 0.5 else set() for _ in range(n)]
        request = selection_request(
            list(generator.uniform(40, 100, n)),
            [2, 3, 2],
            robot_caps=robot_caps,
            task_caps=[set(), {"arm"}, set()],
            positions=points(generator.uniform(0, 1500, (n, 2))),
        )
        partition = LinearPartition().plan(request, rng=rng())
        joint = HungarianSelection().plan(request, rng=rng())
        if isinstance(partition, Infeasible):
            assert isinstance(joint, Infeasible)
            continue
        assert isinstance(joint, SelectionPlan)
        assert [len(g) for g in joint.groups] == [len(g) for g in partition.groups]
        by_id = {r.id: r for r in request.robots}
        for group, task in zip(joint.groups, request.tasks, strict=True):
            assert all(task.capabilities <= by_id[r].capabilities for r in group)

        assert formation_total(request, joint) <= formation_total(request, partition) + 1e-9


def test_hungarian_joint_passes_infeasible_through() -> None:
    plan = HungarianSelection().plan(selection_request([50], [1, 1]), rng=rng())
    assert isinstance(plan, Infeasible)


# --------------------------------------------------------------------------- parameters


@pytest.mark.parametrize("planner_class", FORMATION_PLANNERS + SELECTION_PLANNERS)
def test_planner_declaration(planner_class: Any) -> None:
    planner = planner_class()
    protocol = SelectionPlanner if planner_class.KIND == "selection" else FormationPlanner
    assert isinstance(planner_class(), protocol)
    assert re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*", planner_class.ID)
    assert planner_class.KIND in KINDS
    assert planner.params == {p.name: p.default for p in planner_class.PARAMETERS}
    assert repr(planner).startswith(f"{planner_class.__name__}(")
    with pytest.raises(TypeError, match=f"'{planner_class.ID}' has no parameter 'bogus'"):
        planner_class(bogus=1)


def test_parameter_type_and_value_errors() -> None:
    with pytest.raises(TypeError, match=r"'cata-u'.*'horizon' must be int( or None)?, got float"):
        CataUFormation(horizon=2.5)
    with pytest.raises(TypeError, match=r"'cata-u'.*'w' must be float( or None)?, got str"):
        CataUFormation(w="0.5")
    with pytest.raises(TypeError, match=r"'horizon' must be int( or None)?, got bool"):
        CataUFormation(horizon=True)
    with pytest.raises(TypeError, match=r"did you mean 'horizon'"):
        CataUFormation(horizn=10)
    with pytest.raises(TypeError, match=r"'linear-partition'.*'objective' must be str"):
        LinearPartition(objective=1)
    with pytest.raises(ValueError, match=r"'linear-partition'.*'objective' = 'min'"):
        LinearPartition(objective="min")
    with pytest.raises(ValueError, match=r"'w'"):
        CataUFormation(w=1.5)
    with pytest.raises(ValueError, match=r"'L'"):
        CataUFormation(L=0)
    with pytest.raises(TypeError):
        LinearPartition("max")  # type: ignore[call-arg]
    planner = CataUFormation(L=100, w=0)  # ints are fine where floats are declared
    assert planner.params == {"V": 1.0, "L": 100.0, "w": 0.0, "horizon": 50}
    assert isinstance(planner.params["L"], float)
    assert repr(planner) == "CataUFormation(V=1.0, L=100.0, w=0.0, horizon=50)"
    planner.params["L"] = 5.0
    assert planner.params["L"] == 100.0
