"""Self-adaptation under faults: loss, limited range, partitions, failures, low batteries,
heterogeneous robots — and property tests over random scenarios."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sass_bt.comm.graph import unit_disk_graph
from sass_bt.errors import ScenarioError
from sass_bt.scenario.schema import build_scenario, load_scenario
from sass_bt.sim.simulation import Simulation
from tests.helpers import assert_books_balance, assert_formations_valid, assert_no_overlap

ROOT = Path(__file__).resolve().parent.parent
FAULTS = ROOT / "scenarios" / "faults"


def staffed(result) -> dict[int, int]:  # type: ignore[no-untyped-def]
    sizes: dict[int, int] = {}
    for f in result.summary["formations"]:
        sizes[f["task"]] = max(sizes.get(f["task"], 0), len(f["members"]))
    return sizes


def test_static_scenario_with_20_percent_loss_still_completes() -> None:
    result = Simulation(load_scenario(FAULTS / "lossy-20.yaml")).run()
    s = result.summary
    assert result.scenario.comm.loss == 0.2
    assert result.status == "completed"
    assert s["comm"]["lost"] > 0 and s["comm"]["retried"] > 0
    assert_no_overlap(result)
    assert_books_balance(result)
    assert_formations_valid(result)
    for task in result.scenario.tasks:
        assert staffed(result)[task.id] >= task.min_robots


def _line_scenario(xs: list[float], comm_range: float) -> dict:
    return {
        "name": "line",
        "seed": 1,
        "tick_limit": 10,
        "world": {"width": max(1500.0, max(xs) + 100.0), "height": 900.0},
        "robots": {"positions": [[x, 100.0] for x in xs], "comm_range": comm_range},
        "tasks": [{"id": 1, "center": [900, 800], "radius": 50, "release": {"tick": 5000}}],
    }


def test_multi_hop_dcm_takes_each_partitions_eccentricity() -> None:
    """Two chains out of each other's range: each reaches equilibrium in its own
    eccentricity, and every robot pays exactly its own rounds."""
    xs = [0, 100, 200, 300, 400, 2000, 2100, 2200]
    sc = build_scenario(_line_scenario(xs, 150.0), path="line.yaml")
    sim = Simulation(sc)
    for k in range(sc.n_robots):
        sim.medium.post(k, "probe", k)
    delivered = sim.medium.exchange()
    assert delivered == set(range(sc.n_robots))
    g = nx.Graph()
    g.add_nodes_from(range(len(xs)))
    adj = unit_disk_graph(sc.positions, 150.0)
    g.add_edges_from(zip(*adj.nonzero(), strict=True))
    ecc: dict[int, int] = {}
    for comp in nx.connected_components(g):
        ecc.update(nx.eccentricity(g.subgraph(comp)))
    rounds = sim.world.ledger.comm_rounds
    assert rounds.tolist() == [ecc[k] for k in range(len(xs))]
    assert sim.medium.stats.rounds == max(ecc.values())
    inbox = sim.medium.take(0, "probe")
    assert inbox is not None and sorted(d for _, d in inbox.items) == [0, 1, 2, 3, 4]
    np.testing.assert_allclose(sim.world.ledger.comm, 0.01 * rounds)


def test_limited_range_partitions_negotiate_and_complete() -> None:
    result = Simulation(load_scenario(FAULTS / "partition.yaml")).run()
    assert result.status == "completed"
    assert_no_overlap(result)
    assert_books_balance(result)


def test_a_robot_killed_mid_route_is_noticed_and_replaced() -> None:
    sc = load_scenario(FAULTS / "failure.yaml")
    result = Simulation(sc).run()
    s = result.summary
    assert result.status == "completed"
    (loss,) = s["losses"]
    assert loss["robot"] == 7 and loss["died_at"] == 120
    assert loss["noticed_at"] - loss["died_at"] == sc.comm.heartbeat_timeout
    before = [f for f in s["formations"] if f["tick"] < 120 and 7 in f["members"]]
    after = [f for f in s["formations"] if f["tick"] >= loss["noticed_at"]]
    assert before, "robot 7 was not in a group before it died"
    assert after and all(7 not in f["members"] for f in after)
    task7 = before[-1]["task"]
    assert any(f["task"] == task7 for f in after), "its task was not re-formed"
    assert_no_overlap(result)
    assert_books_balance(result)


def test_a_robot_under_the_threshold_recharges_and_returns() -> None:
    sc = load_scenario(FAULTS / "recharge.yaml")
    result = Simulation(sc).run()
    s = result.summary
    assert result.status == "completed"
    assert s["recharges"] > 0 and s["energy"]["charged"] > 0
    stages = np.array(result.trace.stages)
    back = 0
    for k in range(sc.n_robots):
        col = stages[:, k].tolist()
        if "charging" in col:
            last_charge = max(i for i, v in enumerate(col) if v == "charging")
            if any(v in ("routing", "task") for v in col[last_charge:]):
                back += 1
    assert back > 0, "no robot came back to work after charging"
    assert_books_balance(result)
    assert_no_overlap(result)


def test_heterogeneous_robots_get_tasks_they_can_do() -> None:
    sc = load_scenario(FAULTS / "heterogeneous.yaml")
    result = Simulation(sc).run()
    assert result.status == "completed"
    needs = {t.id: t.capabilities for t in sc.tasks}
    for f in result.summary["formations"]:
        for m in f["members"]:
            assert needs[f["task"]] <= sc.capabilities[m - 1]


def test_a_capability_nobody_has_is_an_error_at_load_time() -> None:
    data = yaml.safe_load((FAULTS / "heterogeneous.yaml").read_text())
    data["tasks"][1]["capabilities"] = ["welding"]
    with pytest.raises(ScenarioError) as err:
        build_scenario(data, path="h.yaml")
    text = str(err.value)
    assert "task 2" in text and "welding" in text and "h.yaml" in text


def test_a_capability_lost_before_release_is_reported_at_release() -> None:
    data = {
        "name": "lost-camera",
        "seed": 2,
        "tick_limit": 400,
        "law": "Low_E",
        "robots": {
            "positions": [[50, 100], [50, 200], [50, 300], [50, 400], [50, 500]],
            "capabilities": [[], [], [], [], ["camera"]],
        },
        "failures": [{"robot": 5, "tick": 10}],
        "tasks": [
            {"id": 1, "center": [400, 300], "radius": 80, "duration": 20, "release": {"tick": 5}},
            {
                "id": 2,
                "center": [700, 300],
                "radius": 60,
                "duration": 20,
                "capabilities": ["camera"],
                "release": {"tick": 30},
            },
        ],
    }
    result = Simulation(build_scenario(data, path="lost.yaml")).run()
    reasons = " ".join(result.summary["infeasible_reasons"].get("infeasible.selection", []))
    assert "task 2" in reasons and "camera" in reasons
    assert result.summary["tasks"]["2"]["status"] != "done"
    assert result.status == "tick_limit"


@st.composite
def random_scenarios(draw: st.DrawFn) -> dict:
    n = draw(st.integers(3, 7))
    k = draw(st.integers(1, 2))
    seed = draw(st.integers(0, 10_000))
    loss = draw(st.sampled_from([0.0, 0.1, 0.3]))
    rng = np.random.default_rng(seed)
    tasks = []
    for i in range(k):
        c = rng.uniform([350, 150], [1300, 750])
        while any(np.hypot(*(c - t["center"])) < 120.0 for t in tasks):  # discs apart
            c = rng.uniform([350, 150], [1300, 750])
        tasks.append(
            {
                "id": i + 1,
                "center": [float(c[0]), float(c[1])],
                "radius": 60.0,
                "duration": 15,
                "min_robots": 1,
                "release": {"tick": 3 + 20 * i},
            }
        )
    data = {
        "name": "prop",
        "seed": seed,
        "tick_limit": 500,
        "law": draw(st.sampled_from(["Low_E", "High_E", "T+Low_E", "T+High_E"])),
        "robots": {"count": n, "layout": {"random": {"x": [20, 250], "y": [20, 880]}}},
        "comm": {"loss": loss, "patience": 5},
        "tasks": tasks,
    }
    if draw(st.booleans()):
        data["failures"] = [{"robot": draw(st.integers(1, n)), "tick": draw(st.integers(5, 80))}]
    return data


@settings(
    max_examples=12, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(random_scenarios())
def test_invariants_hold_on_random_scenarios(data: dict) -> None:
    result = Simulation(build_scenario(data, path="random.yaml")).run()
    assert result.status in ("completed", "tick_limit", "all_dead")
    assert result.ticks <= data["tick_limit"]
    assert_no_overlap(result)
    assert_books_balance(result)
    if result.summary["formations"]:
        assert_formations_valid(result)
