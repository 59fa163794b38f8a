"""Every tree in trees/ runs a scenario to completion; the no-conflict tree routes without
exchanging a message and differs from the default tree in routing only."""

from __future__ import annotations

from pathlib import Path

import pytest

from sass_bt import geometry
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation
from sass_bt.trees import expand, load_tree_file
from sass_bt.trees.model import NodeSpec

ROOT = Path(__file__).resolve().parent.parent
TREES = sorted((ROOT / "trees").glob("*.yaml"))
NO_CONFLICT = ROOT / "trees" / "sass-no-conflict.yaml"
DEFAULT = ROOT / "trees" / "sass.yaml"


@pytest.mark.parametrize("path", TREES, ids=[p.name for p in TREES])
def test_every_tree_runs_a_scenario_to_completion(path: Path) -> None:
    sim = Simulation(load_scenario(str(ROOT / "scenarios" / "r5-t1.yaml")), tree=path)
    result = sim.run()
    assert result.status == "completed"
    assert result.summary["tasks_completed"] == result.summary["tasks_total"] == 1


def test_no_conflict_tree_completes_the_static_case_without_routing_messages() -> None:
    sim = Simulation(load_scenario(str(ROOT / "scenarios" / "static.yaml")), tree=NO_CONFLICT)
    w = sim.world
    while not w.mission_done() and w.tick < sim.scenario.tick_limit:
        sim.step()
        # the world's safety guard keeps every disc apart, whatever the robots decide
        alive = w.alive
        assert len(geometry.overlaps(w.position[alive], w.radius[alive], tol=1e-6)) == 0
    assert w.mission_done()
    counts = sim.metrics.counts
    assert counts["pairs.routing"] == counts["conflict.routing"] == 0
    sim.close()


def _strip(spec: NodeSpec) -> tuple[object, ...]:
    return (
        spec.type,
        spec.name,
        spec.ports,
        spec.params,
        spec.tree,
        spec.remap,
        tuple(_strip(c) for c in spec.children),
    )


def test_no_conflict_tree_differs_from_the_default_in_routing_only() -> None:
    base, local = load_tree_file(DEFAULT), load_tree_file(NO_CONFLICT)
    assert list(base.trees) == list(local.trees)
    for name in ("Selection", "Formation"):
        assert _strip(base.trees[name]) == _strip(local.trees[name])
    outside = [
        (i.path, _strip(i.spec)[:5])
        for i in expand(base).iterate()
        if "/routing" not in i.path and i.spec.type != "SubTree"
    ]
    assert outside == [
        (i.path, _strip(i.spec)[:5])
        for i in expand(local).iterate()
        if "/routing" not in i.path and i.spec.type != "SubTree"
    ]
    types = {i.spec.type for i in expand(local).iterate()}
    assert "ExecuteRouteLocally" in types
    assert not types & {"PlanRoute", "CommunicateRoute", "NegotiateRoute", "ExecuteRoute"}
