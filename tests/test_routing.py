"""Collision geometry and the priority stop-and-go routing planner."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planners.priority_routing import PriorityRouting
from sass_bt import geometry
from sass_bt.planning.api import Infeasible, RouteAgent, RoutingPlan, RoutingRequest

RNG = np.random.default_rng(0)
STOP_AND_GO = PriorityRouting(allow_detours=False, make_way=False)


# --------------------------------------------------------------------------- helpers


def brute_conflicts(positions, steps, radii, margin=0.0):
    """Every pair i < j tested directly, no pruning."""
    n = len(positions)
    i, j = np.triu_indices(n, k=1)
    d = geometry.min_distance_during_motion(positions[i], steps[i], positions[j], steps[j])
    close = np.asarray(d) < radii[i] + radii[j] + margin
    return np.column_stack((i[close], j[close]))


def jittered_grid(n, spacing, jitter, rng):
    """``n`` centres on a square grid, each moved by at most ``jitter`` per axis."""
    side = math.ceil(math.sqrt(n))
    grid = np.array([(x, y) for y in range(side) for x in range(side)][:n], dtype=float)
    return grid * spacing + rng.uniform(-jitter, jitter, (n, 2))


def random_scene(seed, n, n_obstacles, box=220.0):
    """Non-overlapping agent starts and obstacles, random goals, random radii and steps."""
    rng = np.random.default_rng(seed)
    discs: list[tuple[float, float, float]] = []
    while len(discs) < n + n_obstacles:
        x, y = rng.uniform(0.0, box, 2)
        r = float(rng.uniform(5.0, 15.0))
        if all(math.hypot(x - a, y - b) >= r + c for a, b, c in discs):
            discs.append((float(x), float(y), r))
    agents = tuple(
        RouteAgent(
            id=100 + k,
            position=(x, y),
            goal=(float(rng.uniform(0.0, box)), float(rng.uniform(0.0, box))),
            radius=r,
            step=float(rng.uniform(2.0, 15.0)),
        )
        for k, (x, y, r) in enumerate(discs[:n])
    )
    return agents, tuple(discs[n:])


def advance(agents, steps):
    return tuple(
        RouteAgent(a.id, (a.position[0] + dx, a.position[1] + dy), a.goal, a.radius, a.step)
        for a, (dx, dy) in zip(agents, steps, strict=True)
    )


def at_goal(agent):
    return math.hypot(agent.goal[0] - agent.position[0], agent.goal[1] - agent.position[1]) < 1e-9


def assert_safe_tick(agents, obstacles, plan):
    """No two discs overlap at any instant of the tick; no step is longer than allowed."""
    pos = np.array([a.position for a in agents])
    stp = np.array(plan.steps)
    rad = np.array([a.radius for a in agents])
    lengths = np.hypot(stp[:, 0], stp[:, 1])
    assert np.all(lengths <= np.array([a.step for a in agents]) + 1e-9)
    i, j = np.triu_indices(len(agents), k=1)
    gaps = geometry.min_distance_during_motion(pos[i], stp[i], pos[j], stp[j])
    assert np.all(np.asarray(gaps) >= rad[i] + rad[j] - 1e-9), "two agents overlap"
    for x, y, r in obstacles:
        gaps = geometry.min_distance_during_motion(pos, stp, np.array((x, y)), np.zeros(2))
        assert np.all(np.asarray(gaps) >= rad + r - 1e-9), "an agent enters an obstacle"


def run(agents, *, obstacles=(), ticks=60, planner=None):
    """Tick the planner on the whole set; returns the tick count to arrive (or None)."""
    planner = planner or PriorityRouting()
    for tick in range(ticks):
        if all(at_goal(a) for a in agents):
            return tick, agents
        plan = planner.plan(RoutingRequest(agents, obstacles), rng=RNG)
        assert isinstance(plan, RoutingPlan), plan
        assert_safe_tick(agents, obstacles, plan)
        agents = advance(agents, plan.steps)
    return (ticks if all(at_goal(a) for a in agents) else None), agents


# --------------------------------------------------------------------------- shapes


def test_square_is_north_east_south_west():
    got = geometry.polygon_vertices((100.0, 50.0), 20.0, 4)
    np.testing.assert_allclose(got, [(100, 30), (120, 50), (100, 70), (80, 50)], atol=1e-12)


def test_polygon_single_vertex_is_north():
    np.testing.assert_allclose(geometry.polygon_vertices((5.0, 5.0), 3.0, 1), [(5.0, 2.0)])


def test_polygon_vertices_are_evenly_spaced_clockwise_on_screen():
    center, r = np.array((300.0, 200.0)), 70.0
    got = geometry.polygon_vertices(center, r, 7)
    offsets = got - center
    np.testing.assert_allclose(np.hypot(offsets[:, 0], offsets[:, 1]), r)
    # Screen bearing from North towards East (y down): atan2(dx, -dy), increasing.
    bearing = np.mod(np.arctan2(offsets[:, 0], -offsets[:, 1]), 2 * np.pi)
    np.testing.assert_allclose(bearing, 2 * np.pi * np.arange(7) / 7, atol=1e-12)


def test_polygon_needs_a_vertex():
    with pytest.raises(ValueError):
        geometry.polygon_vertices((0.0, 0.0), 1.0, 0)


# --------------------------------------------------------------------------- motion


def test_min_distance_matches_dense_sampling():
    rng = np.random.default_rng(1)
    m = 400
    p_a, p_b = rng.uniform(-50, 50, (m, 2)), rng.uniform(-50, 50, (m, 2))
    d_a, d_b = rng.uniform(-40, 40, (m, 2)), rng.uniform(-40, 40, (m, 2))
    d_b[:50] = 0.0  # static partners
    d_a[:25] = d_b[:25]  # no relative motion
    closed = np.asarray(geometry.min_distance_during_motion(p_a, d_a, p_b, d_b))
    t = np.linspace(0.0, 1.0, 20001)[:, None, None]
    sampled = np.hypot(*np.moveaxis((p_a + t * d_a) - (p_b + t * d_b), -1, 0)).min(axis=0)
    speed = np.hypot(*(d_a - d_b).T)
    assert np.all(closed <= sampled + 1e-9)
    assert np.all(sampled - closed <= speed * (0.5 / 20000) + 1e-9)


def test_min_distance_of_points_is_a_float():
    got = geometry.min_distance_during_motion((0.0, 0.0), (10.0, 0.0), (20.0, 5.0), (-10.0, 0.0))
    assert isinstance(got, float)
    assert got == pytest.approx(5.0)


def test_min_distance_crossing_paths_meet_at_the_middle():
    got = geometry.min_distance_during_motion((0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (-10.0, 10.0))
    assert got == pytest.approx(0.0, abs=1e-12)


def test_waypoint_is_the_goal_when_the_way_is_clear():
    got = geometry.waypoint_around_discs((0, 0), (100, 0), [(50.0, 40.0)], [20.0], resolution=5)
    np.testing.assert_array_equal(got, (100.0, 0.0))


def test_waypoint_turns_a_wall_at_its_end():
    # A wall of grown discs from y = -100 to y = 30 between start and goal: the shortest way
    # passes below its lower end, so the waypoint is a visible point near that end.
    wall = [(50.0, float(y)) for y in range(-100, 31, 10)]
    start, goal = np.array((0.0, 0.0)), np.array((100.0, 0.0))
    got = geometry.waypoint_around_discs(start, goal, wall, np.full(len(wall), 15.0), resolution=2)
    assert got is not None
    assert np.all(geometry.segment_distances(start, got, wall) >= 15.0)
    assert 40.0 <= got[1] <= 55.0 and 30.0 <= got[0] <= 70.0


def test_waypoint_is_none_for_a_goal_walled_in_or_covered():
    ring = geometry.polygon_vertices((0.0, 0.0), 50.0, 16)
    assert geometry.waypoint_around_discs((200, 0), (0, 0), ring, 15.0, resolution=2) is None
    assert geometry.waypoint_around_discs((200, 0), (0, 0), [(5, 0)], 10.0, resolution=2) is None


def test_segment_distances():
    got = geometry.segment_distances((0, 0), [(10, 0), (0, 10)], [(5, 3), (-4, 3)])
    np.testing.assert_allclose(got, [[3.0, 5.0], [5.0, 4.0]])


def test_step_toward_never_overshoots():
    pos = np.array([(0.0, 0.0), (5.0, 5.0), (1.0, 1.0)])
    goals = np.array([(30.0, 40.0), (5.0, 5.0), (1.0, 4.0)])
    got = geometry.step_toward(pos, goals, 10.0)
    np.testing.assert_allclose(got, [(6.0, 8.0), (0.0, 0.0), (0.0, 3.0)])
    per_robot = geometry.step_toward(pos, goals, np.array([5.0, 1.0, 1.0]))
    np.testing.assert_allclose(per_robot, [(3.0, 4.0), (0.0, 0.0), (0.0, 1.0)])


# --------------------------------------------------------------------------- conflicts


def test_potential_conflicts_equal_brute_force_for_a_thousand_robots():
    rng = np.random.default_rng(2)
    n = 1000
    pos = rng.uniform((0.0, 0.0), (700.0, 500.0), (n, 2))
    stp = rng.uniform(-10.0, 10.0, (n, 2))
    stp[rng.random(n) < 0.2] = 0.0
    rad = rng.uniform(5.0, 12.0, n)
    got = geometry.potential_conflicts(pos, stp, rad, margin=1.5)
    want = brute_conflicts(pos, stp, rad, margin=1.5)
    assert len(want) > 100  # the instance is crowded enough to mean something
    np.testing.assert_array_equal(got, want)


@settings(max_examples=200, deadline=None)
@given(
    pos=st.lists(st.tuples(st.floats(0, 120), st.floats(0, 120)), min_size=0, max_size=12).map(
        lambda v: np.array(v, dtype=float).reshape(-1, 2)
    ),
    data=st.data(),
    margin=st.floats(0.0, 5.0),
)
def test_potential_conflicts_equal_brute_force_small(pos, data, margin):
    n = len(pos)
    vec = st.tuples(st.floats(-15, 15), st.floats(-15, 15))
    stp = np.array(data.draw(st.lists(vec, min_size=n, max_size=n)), dtype=float).reshape(-1, 2)
    rad = np.array(data.draw(st.lists(st.floats(1, 15), min_size=n, max_size=n)), dtype=float)
    got = geometry.potential_conflicts(pos, stp, rad, margin=margin)
    np.testing.assert_array_equal(got, brute_conflicts(pos, stp, rad, margin).reshape(-1, 2))


def test_overlaps_finds_exactly_the_overlapping_pairs():
    pos = np.array([(0.0, 0.0), (19.0, 0.0), (40.0, 0.0), (60.0, 0.0), (200.0, 0.0)])
    got = geometry.overlaps(pos, np.full(5, 10.0))
    # 0-1 overlap; 2-3 touch exactly (distance 20 = r + r), which is not an overlap.
    np.testing.assert_array_equal(got, [(0, 1)])


def test_conflict_sets_of_a_hand_made_graph():
    from sass_bt.negotiation import conflict_sets

    pairs = [(5, 3), (0, 3), (7, 6), (0, 5), (8, 9), (9, 6)]
    got = conflict_sets(11, pairs)
    assert [s.tolist() for s in got] == [[0, 3, 5], [6, 7, 8, 9]]
    assert conflict_sets(4, np.empty((0, 2), dtype=int)) == []
    with pytest.raises(ValueError, match="out of range"):
        conflict_sets(3, [(0, 3)])


def test_resolve_safety_holds_the_lower_priority_of_a_head_on_pair():
    pos = np.array([(0.0, 0.0), (30.0, 0.0)])
    steps, held = geometry.resolve_safety(pos, np.array([(10.0, 0.0), (-10.0, 0.0)]), [10, 10])
    np.testing.assert_array_equal(steps, [(10.0, 0.0), (0.0, 0.0)])
    assert held.tolist() == [False, True]
    assert len(geometry.potential_conflicts(pos, steps, [10, 10])) == 0


def test_resolve_safety_holds_the_mover_next_to_a_still_robot():
    pos = np.array([(0.0, 0.0), (25.0, 0.0)])
    steps, held = geometry.resolve_safety(pos, np.array([(10.0, 0.0), (0.0, 0.0)]), [10, 10])
    np.testing.assert_array_equal(steps, [(0.0, 0.0), (0.0, 0.0)])
    assert held.tolist() == [True, False]


def test_resolve_safety_leaves_no_conflict_among_a_thousand_robots():
    rng = np.random.default_rng(3)
    pos = jittered_grid(1000, 30.0, 4.5, rng)
    rad = np.full(1000, 10.0)
    assert len(geometry.overlaps(pos, rad)) == 0
    stp = rng.uniform(-10.0, 10.0, (1000, 2))
    assert len(geometry.potential_conflicts(pos, stp, rad)) > 50
    steps, held = geometry.resolve_safety(pos, stp, rad)
    assert len(geometry.potential_conflicts(pos, steps, rad)) == 0
    np.testing.assert_array_equal(steps[~held], stp[~held])
    assert np.all(steps[held] == 0.0)


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 25))
def test_resolve_safety_property(seed, n):
    agents, _ = random_scene(seed, n, 0, box=150.0)
    pos = np.array([a.position for a in agents])
    rad = np.array([a.radius for a in agents])
    stp = np.random.default_rng(seed).uniform(-15.0, 15.0, (n, 2))
    steps, _ = geometry.resolve_safety(pos, stp, rad)
    assert len(geometry.potential_conflicts(pos, steps, rad)) == 0


# --------------------------------------------------------------------------- planner


def test_planner_declares_its_identity_and_parameters():
    assert PriorityRouting.ID == "priority-stop-go"
    assert PriorityRouting.KIND == "routing"
    names = [p.name for p in PriorityRouting.PARAMETERS]
    assert names == [
        "detour_angles",
        "detour_slack",
        "allow_detours",
        "clearance",
        "geodesic",
        "resolution",
        "make_way",
    ]
    assert all(p.default == getattr(PriorityRouting(), p.name) for p in PriorityRouting.PARAMETERS)
    planner = PriorityRouting(detour_angles=[20, 40], clearance=0.0)
    assert planner.detour_angles == (20.0, 40.0)
    assert planner.allow_detours is True


def test_planner_rejects_unknown_and_bad_parameters():
    with pytest.raises(TypeError, match="did you mean 'clearance'"):
        PriorityRouting(clearence=1.0)
    with pytest.raises(ValueError):
        PriorityRouting(detour_angles=(0.0,))
    with pytest.raises(TypeError):
        PriorityRouting(allow_detours="yes")
    with pytest.raises(ValueError):
        PriorityRouting(clearance=-1.0)


def test_head_on_swap_never_overlaps_and_the_higher_priority_moves():
    agents = (
        RouteAgent(1, (0.0, 0.0), (100.0, 0.0), 10.0, 10.0),
        RouteAgent(2, (30.0, 0.0), (-70.0, 0.0), 10.0, 10.0),
    )
    plan = PriorityRouting().plan(RoutingRequest(agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    assert math.hypot(*plan.steps[0]) == pytest.approx(10.0)
    assert plan.steps[0][0] > 0.0  # towards its goal
    ticks, _ = run(agents, ticks=40)
    assert ticks is not None and ticks <= 20


def test_pure_stop_and_go_makes_the_lower_priority_wait():
    agents = (
        RouteAgent(1, (0.0, 0.0), (100.0, 0.0), 10.0, 10.0),
        RouteAgent(2, (25.0, 0.0), (-70.0, 0.0), 10.0, 10.0),
    )
    plan = STOP_AND_GO.plan(RoutingRequest(agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    # Robot 1 cannot step into robot 2's current disc, robot 2 not into robot 1's: both wait.
    assert plan.steps == ((0.0, 0.0), (0.0, 0.0)) and plan.waits == 2
    agents = (
        RouteAgent(1, (0.0, 0.0), (-100.0, 0.0), 10.0, 10.0),
        RouteAgent(2, (25.0, 0.0), (-70.0, 0.0), 10.0, 10.0),
    )
    plan = STOP_AND_GO.plan(RoutingRequest(agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    # Following: robot 1 leads, robot 2 may close up only as far as robot 1's new disc.
    assert plan.steps[0] == pytest.approx((-10.0, 0.0))
    assert plan.steps[1] == pytest.approx((-10.0, 0.0)) and plan.waits == 0


def test_routes_around_a_robot_sitting_on_the_straight_path():
    mover = RouteAgent(1, (0.0, 0.0), (200.0, 0.0), 10.0, 10.0)
    sitter = RouteAgent(2, (100.0, 0.0), (100.0, 0.0), 10.0, 10.0)
    ticks, final = run((mover, sitter), ticks=60)
    assert ticks is not None and ticks <= 26  # 20 straight ticks plus the detour
    assert final[1].position == (100.0, 0.0)  # the robot at its goal never moved


def test_routes_around_a_static_obstacle():
    mover = RouteAgent(1, (0.0, 0.0), (200.0, 0.0), 10.0, 10.0)
    ticks, _ = run((mover,), obstacles=((100.0, 0.0, 30.0),), ticks=60)
    assert ticks is not None and ticks <= 30


@pytest.mark.parametrize(
    ("gap", "start"), [(0, (130.0, 130.0)), (5, (-160.0, 0.0)), (10, (0.0, -170.0))]
)
def test_a_late_robot_circles_a_seated_formation_to_its_free_vertex(gap, start):
    # 19 robots sit on a 20-gon of radius 100 (neighbours 31 apart, too tight to pass);
    # the latecomer's vertex is on the far side. Steering by local detours alone it wedges
    # itself into the pocket between two seated robots for ever; around them it arrives.
    ring = geometry.polygon_vertices((0.0, 0.0), 100.0, 20)
    seated = tuple((float(x), float(y), 10.0) for k, (x, y) in enumerate(ring) if k != gap)
    latecomer = RouteAgent(1, start, tuple(ring[gap]), 10.0, 10.0)
    ticks, _ = run((latecomer,), obstacles=seated, ticks=80)
    assert ticks is not None and ticks <= 50
    ticks, _ = run(
        (latecomer,), obstacles=seated, ticks=80, planner=PriorityRouting(geodesic=False)
    )
    assert ticks is None


def test_a_lower_robot_backs_out_of_a_corridor_for_a_higher_one():
    walls = tuple((float(x), y, 10.0) for x in range(0, 101, 10) for y in (-21.0, 21.0))
    agents = (
        RouteAgent(1, (-20.0, 0.0), (130.0, 0.0), 10.0, 10.0),
        RouteAgent(2, (60.0, 0.0), (-60.0, 0.0), 10.0, 10.0),
    )
    ticks, _ = run(agents, obstacles=walls, ticks=100)
    assert ticks is not None and ticks <= 70
    ticks, _ = run(agents, obstacles=walls, ticks=100, planner=PriorityRouting(make_way=False))
    assert ticks is None  # head-on in a one-lane corridor: without making way, a deadlock


def test_a_lower_agent_moves_when_the_head_is_boxed_in():
    head = RouteAgent(1, (0.0, 0.0), (100.0, 0.0), 10.0, 10.0)
    free = RouteAgent(2, (0.0, 200.0), (100.0, 200.0), 10.0, 10.0)
    box = tuple((20.0 * math.cos(a), 20.0 * math.sin(a), 8.0) for a in np.linspace(0, 6, 9))
    plan = PriorityRouting().plan(RoutingRequest((head, free), obstacles=box), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    assert plan.steps[0] == (0.0, 0.0) and plan.waits == 1
    assert plan.steps[1] == pytest.approx((10.0, 0.0))


def test_an_agent_at_its_goal_stands_still_and_is_no_wait():
    agents = (
        RouteAgent(1, (50.0, 50.0), (50.0, 50.0), 10.0, 10.0),
        RouteAgent(2, (0.0, 50.0), (5.0, 50.0), 10.0, 10.0),
    )
    plan = PriorityRouting().plan(RoutingRequest(agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    assert plan.steps == ((0.0, 0.0), (5.0, 0.0)) and plan.waits == 0


def test_committed_moves_outside_the_set_are_respected():
    agent = RouteAgent(1, (0.0, 0.0), (100.0, 0.0), 10.0, 10.0)
    # A robot outside the set moves into the agent's straight path this tick.
    outsider = (20.0, -25.0, 0.0, 15.0, 10.0)
    plan = PriorityRouting().plan(RoutingRequest((agent,), moving=(outsider,)), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    ends = geometry.min_distance_during_motion((0.0, 0.0), plan.steps[0], (20.0, -25.0), (0, 15))
    assert ends >= 20.0
    straight = geometry.min_distance_during_motion((0.0, 0.0), (10, 0), (20.0, -25.0), (0, 15))
    assert straight < 20.0  # so the test means something: the straight step was not free


def test_overlapping_start_is_infeasible_and_names_the_robots():
    agents = (
        RouteAgent(7, (0.0, 0.0), (100.0, 0.0), 10.0, 10.0),
        RouteAgent(9, (15.0, 0.0), (-70.0, 0.0), 10.0, 10.0),
    )
    answer = PriorityRouting().plan(RoutingRequest(agents), rng=RNG)
    assert isinstance(answer, Infeasible)
    assert "7" in answer.reason and "9" in answer.reason
    answer = PriorityRouting().plan(
        RoutingRequest(agents[:1], obstacles=((5.0, 5.0, 3.0),)), rng=RNG
    )
    assert isinstance(answer, Infeasible) and "7" in answer.reason


def test_touching_robots_may_move_apart():
    agents = (
        RouteAgent(1, (0.0, 0.0), (-100.0, 0.0), 10.0, 10.0),
        RouteAgent(2, (20.0, 0.0), (120.0, 0.0), 10.0, 10.0),
    )
    plan = PriorityRouting().plan(RoutingRequest(agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    assert plan.steps == ((-10.0, 0.0), (10.0, 0.0))


def test_antipodal_swap_on_a_circle_completes():
    n = 8
    ring = geometry.polygon_vertices((0.0, 0.0), 100.0, n)
    agents = tuple(
        RouteAgent(k, tuple(ring[k]), tuple(ring[(k + n // 2) % n]), 10.0, 10.0) for k in range(n)
    )
    ticks, _ = run(agents, ticks=120)
    assert ticks is not None and ticks <= 60


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 10), n_obstacles=st.integers(0, 3))
def test_planner_never_lets_robots_overlap(seed, n, n_obstacles):
    agents, obstacles = random_scene(seed, n, n_obstacles)
    planner = PriorityRouting()
    for _ in range(60):
        plan = planner.plan(RoutingRequest(agents, obstacles), rng=RNG)
        assert isinstance(plan, RoutingPlan)
        assert plan.waits == sum(
            1 for a, s in zip(agents, plan.steps, strict=True) if s == (0.0, 0.0) and not at_goal(a)
        )
        assert_safe_tick(agents, obstacles, plan)
        agents = advance(agents, plan.steps)
