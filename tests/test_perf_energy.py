"""The energy books of a tick are paid kind by kind for all robots at once: the same
batteries, books, deaths and traces, to the bit, as paying robot by robot."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from sass_bt.scenario.schema import build_scenario
from sass_bt.sim.simulation import Simulation
from sass_bt.sim.world import World

ROOT = Path(__file__).resolve().parent.parent


def _comm_one_by_one(self: World, idx: np.ndarray, rounds: np.ndarray) -> None:
    """What charge_comm did before: each robot with rounds to pay, in turn."""
    for k, r in zip(idx.tolist(), rounds.tolist(), strict=True):
        if r > 0 and self.alive[k]:
            self.ledger.comm_rounds[k] += r
            self._spend(k, self.costs.comm_round * r, self.ledger.comm)


def _one_by_one(self: World, idx: np.ndarray, amount: Any, book: np.ndarray) -> None:
    """What execute did before: ``_spend`` for each robot in turn."""
    each = np.broadcast_to(np.asarray(amount, dtype=float), (len(idx),))
    for k, a in zip(idx.tolist(), each.tolist(), strict=True):
        self._spend(k, a, book)


def _run(data: dict) -> Any:
    return Simulation(build_scenario(data, path="x.yaml")).run()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_books_and_deaths_are_those_of_paying_robot_by_robot(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = yaml.safe_load((ROOT / "scenarios" / "r10-t2.yaml").read_text())
    rng = np.random.default_rng(seed)
    # Batteries so low that robots die moving, waiting, held and seated.
    data["robots"]["battery"] = [float(b) for b in rng.uniform(0.5, 6.0, 10)]
    data["energy"] = {"move": 0.05, "idle": 0.02, "performing": 0.03, "comm_round": 0.002}
    data["tick_limit"] = 400
    data["seed"] = seed
    fast = _run(data)
    monkeypatch.setattr(World, "_spend_all", _one_by_one)
    monkeypatch.setattr(World, "charge_comm", _comm_one_by_one)
    slow = _run(data)
    assert fast.summary["deaths"], "the scenario must kill robots to test deaths"
    assert fast.summary["deaths"] == slow.summary["deaths"]
    assert fast.trace.digest() == slow.trace.digest()
    assert fast.summary["energy"]["communication"] > 0.0
    for key in ("battery", "energy"):
        assert fast.summary[key] == slow.summary[key]


def test_a_robot_charged_twice_in_one_call_pays_in_turn() -> None:
    data = yaml.safe_load((ROOT / "scenarios" / "r5-t1.yaml").read_text())
    data["robots"]["battery"] = [100, 100, 100, 100, 1.0]
    data["energy"] = {"comm_round": 0.01}
    world = Simulation(build_scenario(data, path="x.yaml")).world
    world.charge_comm(np.array([4, 0, 4]), np.array([60, 10, 60]))
    assert world.battery[4] == 0.0 and not world.alive[4]
    assert world.ledger.comm[4] == pytest.approx(1.0)
    assert world.ledger.comm_rounds[4] == 120
    assert world.battery[0] == pytest.approx(99.9)
