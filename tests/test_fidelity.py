"""The authors' system (docs/model.md, "The paper's system"): queue keys, energy books,
the conflict measure, the one-mover routing, exchanges per routing round, timed releases."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from planners.paper_routing import PaperStopGo
from sass_bt.negotiation import law_keys, rectangle_conflict_sets, rectangle_pairs, sort_queue
from sass_bt.planning.api import RobotInfo, RouteAgent, RoutingPlan, RoutingRequest
from sass_bt.scenario.schema import build_scenario, load_scenario
from sass_bt.sim.simulation import Simulation, TaskStatus
from tests.helpers import assert_books_balance, assert_no_overlap

ROOT = Path(__file__).resolve().parent.parent
RNG = np.random.default_rng(0)


def ids(queue: tuple[RobotInfo, ...]) -> list[int]:
    return [r.id for r in queue]


# --------------------------------------------------------------------------- queue keys


def tied() -> list[RobotInfo]:
    """Robot 4 lists itself first; 2 and 4 tie on task and battery, 1 and 3 on task."""
    return [
        RobotInfo(4, (0, 0), 60.0, task=2),
        RobotInfo(1, (0, 0), 80.0, task=2),
        RobotInfo(2, (0, 0), 60.0, task=2),
        RobotInfo(3, (0, 0), 95.0, task=1),
    ]


def test_joint_key_sorts_task_battery_id_at_the_first_sort() -> None:
    rank = {1: 1, 2: 2}
    joint = law_keys("T+Low_E", task_rank=rank, battery_resolution=0.0, joint=True)
    assert len(joint) == 1
    assert ids(sort_queue(tied(), joint, level=0)) == [3, 2, 4, 1]
    high = law_keys("T+High_E", task_rank=rank, battery_resolution=0.0, joint=True)
    assert ids(sort_queue(tied(), high, level=0)) == [3, 1, 2, 4]


def test_stepwise_keys_leave_ties_in_each_robots_own_order() -> None:
    rank = {1: 1, 2: 2}
    stepwise = law_keys("T+Low_E", task_rank=rank, battery_resolution=0.0)
    first = ids(sort_queue(tied(), stepwise, level=0))
    assert first == [3, 4, 1, 2]  # task alone: robot 4 keeps its own place among task 2
    assert ids(sort_queue(tied(), stepwise, level=2)) == [3, 2, 4, 1]


def test_selection_without_tasks_sorts_by_battery_then_id() -> None:
    robots = [RobotInfo(k, (0, 0), b) for k, b in ((3, 70.0), (1, 70.0), (2, 50.0))]
    joint = law_keys("T+Low_E", task_rank={1: 1}, battery_resolution=0.0, joint=True)
    assert ids(sort_queue(robots, joint, level=0)) == [2, 1, 3]


def test_exact_batteries_do_not_tie_but_a_gauge_does() -> None:
    robots = [RobotInfo(2, (0, 0), 60.4), RobotInfo(1, (0, 0), 60.2)]
    exact = law_keys("Low_E", task_rank={}, battery_resolution=0.0)
    gauge = law_keys("Low_E", task_rank={}, battery_resolution=1.0)
    assert ids(sort_queue(robots, exact, level=0)) == [1, 2]
    assert ids(sort_queue(robots, gauge, level=0)) == [2, 1]  # tie: listed order stays


def test_scenario_rejects_an_unknown_sort(tmp_path: Path) -> None:
    data = yaml.safe_load((ROOT / "scenarios" / "r5-t1.yaml").read_text())
    data["negotiation"] = {"sort": "jointly"}
    with pytest.raises(Exception, match="sort"):
        build_scenario(data, path=str(tmp_path / "x.yaml"))


# --------------------------------------------------------------------------- rectangles


def test_rectangles_meet_in_a_convoy_where_swept_discs_do_not() -> None:
    pos = np.array([[0.0, 0.0], [25.0, 0.0]])
    step = np.array([[10.0, 0.0], [10.0, 0.0]])
    rad = np.array([10.0, 10.0])
    assert rectangle_pairs(pos, step, rad).tolist() == [[0, 1]]
    far = np.array([[0.0, 0.0], [41.0, 0.0]])
    assert rectangle_pairs(far, step, rad).tolist() == []
    side = np.array([[0.0, 0.0], [0.0, 21.0]])
    assert rectangle_pairs(side, step, rad).tolist() == []


def test_a_seated_robot_links_two_routing_robots_into_one_set() -> None:
    pos = np.array([[0.0, 0.0], [50.0, 0.0], [25.0, 0.0]])
    step = np.array([[10.0, 0.0], [-10.0, 0.0], [0.0, 0.0]])
    rad = np.full(3, 10.0)
    sets = rectangle_conflict_sets(pos, step, rad, np.array([True, True, False]))
    assert [s.tolist() for s in sets] == [[0, 1, 2]]
    alone = rectangle_conflict_sets(pos[2:], step[2:], rad[2:], np.array([False]))
    assert alone == []


# --------------------------------------------------------------------------- routing


def agent(k: int, pos: tuple[float, float], goal: tuple[float, float]) -> RouteAgent:
    return RouteAgent(id=k, position=pos, goal=goal, radius=10.0, step=10.0)


def moved(plan: RoutingPlan) -> list[int]:
    return [k for k, s in enumerate(plan.steps) if s != (0.0, 0.0)]


def test_only_the_first_of_a_set_moves() -> None:
    agents = (
        agent(1, (0.0, 0.0), (100.0, 0.0)),
        agent(2, (0.0, 30.0), (100.0, 30.0)),
        agent(3, (0.0, 60.0), (100.0, 60.0)),
    )
    plan = PaperStopGo().plan(RoutingRequest(agents=agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    assert moved(plan) == [0] and plan.waits == 2


def test_an_arrived_head_passes_the_turn() -> None:
    agents = (agent(1, (50.0, 50.0), (50.0, 50.0)), agent(2, (0.0, 0.0), (0.0, 100.0)))
    plan = PaperStopGo().plan(RoutingRequest(agents=agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    assert moved(plan) == [1] and plan.waits == 0 and plan.passes == 0


def test_the_mover_turns_away_from_a_member_in_its_cone() -> None:
    # Member 2 stands 30 px ahead, 5 px off the line: inside the cone (θ = atan(20/10)).
    agents = (agent(1, (0.0, 0.0), (200.0, 0.0)), agent(2, (30.0, 5.0), (30.0, 5.0)))
    plan = PaperStopGo().plan(RoutingRequest(agents=agents), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    theta = math.atan(20.0 / (math.hypot(30.0, 5.0) - 20.0))
    theta1 = math.atan2(5.0, 30.0)
    angle = theta - theta1 + math.radians(10.0) + 7.0
    expected = (10.0 * math.cos(angle), 10.0 * math.sin(angle))
    assert plan.steps[0] == pytest.approx(expected)
    assert plan.fallbacks == 0


def test_a_blocked_head_passes_the_turn_and_it_is_counted() -> None:
    # Robot 1 is boxed in by three static discs and robot 2: it cannot step anywhere.
    box = ((21.0, 0.0, 10.0), (0.0, 21.0, 10.0), (0.0, -21.0, 10.0))
    agents = (agent(1, (0.0, 0.0), (100.0, 0.0)), agent(2, (-21.0, 0.0), (-100.0, 0.0)))
    plan = PaperStopGo().plan(RoutingRequest(agents=agents, obstacles=box), rng=RNG)
    assert isinstance(plan, RoutingPlan)
    assert plan.passes == 1 and moved(plan) == [1]


# --------------------------------------------------------------------------- simulations


def sim_of(name: str, **changes: object) -> Simulation:
    data = yaml.safe_load((ROOT / "scenarios" / f"{name}.yaml").read_text())
    for dotted, value in changes.items():
        node = data
        *path, last = dotted.split("__")
        for part in path:
            node = node.setdefault(part, {})
        node[last] = value
    return Simulation(build_scenario(data, path=str(ROOT / "scenarios" / f"{name}.yaml")))


def test_held_still_is_idle_and_seated_is_performing() -> None:
    sim = sim_of("r5-t1", energy__performing=0.02)
    result = sim.run()
    e = result.summary["energy"]
    assert_books_balance(result)
    held = np.array(result.summary["held_per_robot"])
    np.testing.assert_allclose(
        e["per_robot"]["held"], 0.04 * held, atol=1e-9, err_msg="held costs idle a tick"
    )
    assert result.summary["conflicts"]["paper"] == int(held.sum())
    duration = sim.scenario.tasks[0].duration
    assert e["performing"] > 0.02 * duration * 5 - 1e-6  # all five sat through the task
    zero = sim_of("r5-t1").run().summary["energy"]
    assert zero["performing"] == 0.0


def test_routing_exchanges_are_counted_and_charged_per_round() -> None:
    sim = sim_of("r5-t1")
    charged: list[tuple[list[int], list[int]]] = []
    original = sim.world.charge_comm

    def spy(idx: np.ndarray, rounds: np.ndarray) -> None:
        charged.append((idx.tolist(), rounds.tolist()))
        original(idx, rounds)

    sim.world.charge_comm = spy  # type: ignore[method-assign]
    routing_ticks = 0
    while sim.world.tick < 2000 and not sim.world.mission_done():
        before = len(charged)
        sim.step()
        if sim.routing.any():
            routing_ticks += 1
            rounds = [r for _, rs in charged[before:] for r in rs]
            assert rounds and all(r in (3, 8) for r in rounds[-5:])
    assert routing_ticks > 0
    summary_counts = sim.metrics.counts["exchange.routing"]
    assert summary_counts >= 3 * routing_ticks
    assert sum(sum(rs) for _, rs in charged) >= summary_counts


PAPER_SCENARIOS = (
    "static",
    "laws",
    "r5-t1",
    "r10-t2",
    "r15-t3",
    "r20-t4",
    "dynamic-1-1-1",
    "dynamic-1-2",
    "dynamic-2-1",
)


@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_paper_scenarios_complete_without_overlap_under_the_authors_routing(name: str) -> None:
    for seed in range(1, 11):
        result = Simulation(load_scenario(ROOT / "scenarios" / f"{name}.yaml", seed=seed)).run()
        assert result.summary["planners"]["routing"] == "paper-stop-go"
        assert result.status == "completed", f"seed {seed}: {result.status}"
        assert_no_overlap(result)
        assert_books_balance(result)


def test_dynamic_tasks_are_released_by_time_whatever_the_earlier_tasks() -> None:
    sim = Simulation(load_scenario(ROOT / "scenarios" / "dynamic-1-1-1.yaml"))
    assert sim.scenario.dt == pytest.approx(0.4)  # one tick is one routing round
    while sim.world.tick <= 75:
        sim.step()
    t1, t2, t3 = (sim.world.tasks[k] for k in (1, 2, 3))
    assert t2.released_at == 75 and t3.released_at is None
    assert t1.status is not TaskStatus.DONE  # T2 did not wait for T1
    assert sim.epoch_reasons[-1] == (75, "task released")


def test_experiment_tables_keep_the_routing_rule_counts() -> None:
    from sass_bt.experiments.metrics import measure

    summary = sim_of("static").run().summary
    names = ("routing_waits", "routing_passes", "routing_fallbacks", "comm.routing_exchanges")
    kept = measure(summary, names)
    assert kept == {
        "routing_waits": summary["routing_waits"],
        "routing_passes": summary["routing_passes"],
        "routing_fallbacks": summary["routing_fallbacks"],
        "comm.routing_exchanges": summary["comm"]["routing_exchanges"],
    }
    assert kept["comm.routing_exchanges"] >= 3 * 20  # every robot, every routing round
    assert kept["routing_fallbacks"] > 0  # the static seed-1 run needs the fallback rule
