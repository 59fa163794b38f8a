"""Event-driven ticking: a robot whose tree would only say "still RUNNING" sleeps until the
simulator wakes it (a new epoch, a low battery, a disc in contact). Ticking every robot
every tick instead must give the very same trace."""

from __future__ import annotations

from pathlib import Path

import pytest

from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation

ROOT = Path(__file__).resolve().parent.parent


def _run(path: Path, *, coasting: bool) -> tuple[str, int, str, int]:
    sim = Simulation(load_scenario(path))
    ticked = 0
    if not coasting:
        sim._awake = lambda k: True  # type: ignore[method-assign]
    tick_trees = sim.tick_trees

    def counted(robots: list[int]) -> None:
        nonlocal ticked
        ticked += len(robots)
        tick_trees(robots)

    sim.tick_trees = counted  # type: ignore[method-assign]
    result = sim.run()
    return result.status, result.ticks, result.trace.digest(), ticked


@pytest.mark.parametrize(
    "name", ["static.yaml", "dynamic-1-1-1.yaml", "dynamic-2-1.yaml", "r10-t2.yaml", "laws.yaml"]
)
def test_sleeping_robots_change_no_trace(name: str) -> None:
    path = ROOT / "scenarios" / name
    if not path.exists():
        pytest.skip(f"no {name}")
    coasting = _run(path, coasting=True)
    every_tick = _run(path, coasting=False)
    assert coasting[:3] == every_tick[:3]
    assert coasting[3] < every_tick[3]  # robots did coast: fewer tree ticks
