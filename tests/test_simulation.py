"""The SASS loop end to end: invariants on the paper's scenarios and on seeded random ones."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from sass_bt.scenario.schema import build_scenario, load_scenario
from sass_bt.sim.simulation import Simulation
from tests.helpers import assert_books_balance, assert_formations_valid, assert_no_overlap

ROOT = Path(__file__).resolve().parent.parent
PAPER = [
    "static",
    "r5-t1",
    "r10-t2",
    "r15-t3",
    "r20-t4",
    "laws",
    "dynamic-1-2",
    "dynamic-2-1",
    "dynamic-1-1-1",
]


@pytest.fixture(scope="module")
def paper_runs() -> dict:
    return {
        name: Simulation(load_scenario(ROOT / "scenarios" / f"{name}.yaml")).run() for name in PAPER
    }


@pytest.mark.parametrize("name", PAPER)
def test_paper_scenario_completes_safely(paper_runs: dict, name: str) -> None:
    result = paper_runs[name]
    assert result.status == "completed"
    assert result.summary["tasks_completed"] == result.summary["tasks_total"]
    assert_no_overlap(result)
    assert_books_balance(result)
    assert_formations_valid(result)


def test_static_scenario_three_groups(paper_runs: dict) -> None:
    """20 robots split into three groups, one per task, every robot in exactly one."""
    first = {}
    for f in paper_runs["static"].summary["formations"]:
        first.setdefault(f["task"], f["members"])
    assert sorted(first) == [1, 2, 3]
    members = sorted(m for group in first.values() for m in group)
    assert members == list(range(1, 21))


def _random_scenario(seed: int, n: int, k: int, mins: list[int]) -> dict:
    rng = np.random.default_rng(seed)
    centres: list[np.ndarray] = []
    while len(centres) < k:  # task discs may not overlap: redraw a centre that would
        c = rng.uniform([500, 150], [1400, 750])
        if all(np.hypot(*(c - d)) >= 160.0 for d in centres):
            centres.append(c)
    return {
        "name": f"random-{seed}",
        "seed": seed,
        "tick_limit": 2500,
        "law": "Low_E",
        "robots": {
            "count": n,
            "layout": {"random": {"x": [20, 300], "y": [20, 880], "spacing": 30}},
        },
        "tasks": [
            {
                "id": i + 1,
                "center": [float(c[0]), float(c[1])],
                "radius": 80.0,
                "duration": 30,
                "min_robots": mins[i],
                "release": {"tick": 5},
            }
            for i, c in enumerate(centres)
        ],
    }


@pytest.mark.parametrize("seed", [3, 11, 29])
def test_random_scenarios_hold_the_invariants(seed: int) -> None:
    mins = [4, 3, 2]
    sc = build_scenario(_random_scenario(seed, 14, 3, mins), path=str(ROOT / "x.yaml"))
    result = Simulation(sc).run()
    assert result.status == "completed"
    assert_no_overlap(result)
    assert_books_balance(result)
    assert_formations_valid(result)
    sizes: dict[int, int] = {}
    for f in result.summary["formations"]:
        sizes.setdefault(f["task"], len(f["members"]))
    for tid, size in sizes.items():
        assert size >= mins[tid - 1], f"task {tid} has {size} < {mins[tid - 1]}"


def test_minimum_group_sizes_are_met() -> None:
    data = yaml.safe_load((ROOT / "scenarios" / "static.yaml").read_text())
    data["tasks"][2]["min_robots"] = 9
    data["tasks"][1]["min_robots"] = 6
    result = Simulation(build_scenario(data, path=str(ROOT / "scenarios" / "x.yaml"))).run()
    first: dict[int, list[int]] = {}
    for f in result.summary["formations"]:
        first.setdefault(f["task"], f["members"])
    assert len(first[3]) >= 9
    assert len(first[2]) >= 6
    assert result.status == "completed"


def test_same_seed_same_trace_bit_for_bit(tmp_path: Path) -> None:
    sc = load_scenario(ROOT / "scenarios" / "r10-t2.yaml")
    a = Simulation(sc).run()
    b = Simulation(copy.deepcopy(sc)).run()
    assert a.summary["trace_sha256"] == b.summary["trace_sha256"]
    a.trace.write_csv(tmp_path / "a.csv")
    b.trace.write_csv(tmp_path / "b.csv")
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    c = Simulation(load_scenario(ROOT / "scenarios" / "r10-t2.yaml", seed=2)).run()
    assert c.summary["trace_sha256"] != a.summary["trace_sha256"]


def test_energy_costs_are_scenario_parameters() -> None:
    data = yaml.safe_load((ROOT / "scenarios" / "r5-t1.yaml").read_text())
    data["energy"] = {"move": 0.2, "idle": 0.0, "comm_round": 0.0}
    result = Simulation(build_scenario(data, path="x.yaml")).run()
    e = result.summary["energy"]
    assert e["idle"] == 0.0 and e["communication"] == 0.0
    dist = np.array(result.summary["distance"]["per_robot"])
    np.testing.assert_allclose(e["per_robot"]["moving"], 0.2 * dist / 10.0, atol=1e-9)


def test_a_robot_at_zero_is_dead_and_stops() -> None:
    data = yaml.safe_load((ROOT / "scenarios" / "r5-t1.yaml").read_text())
    data["robots"]["battery"] = [100, 100, 100, 100, 1.0]
    data["tick_limit"] = 300
    result = Simulation(build_scenario(data, path="x.yaml")).run()
    assert 5 in result.summary["deaths"]
    final = np.array(result.summary["battery"]["final"])
    assert final[4] == 0.0
    pos = result.trace.position_array()
    died = next(i for i, alive in enumerate(result.trace.alive) if not alive[4])
    assert np.all(pos[died:, 4] == pos[died, 4]), "a dead robot moved"
    assert_books_balance(result)
