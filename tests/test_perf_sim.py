"""The simulator's shared services answer as the per-call ones did: neighbours, tree files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation

ROOT = Path(__file__).resolve().parent.parent


def _reference(sim: Simulation, points: tuple, reach: float, exclude: int) -> tuple:
    """Every disc within ``reach`` of a point, not routing (or dead), ascending by index."""
    w = sim.world
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    gap = np.hypot(*(w.position[None, :, :] - pts[:, None, :]).transpose(2, 0, 1))
    near = np.flatnonzero(np.any(gap <= reach, axis=0))
    keep = [int(j) for j in near if j != exclude and (not sim.routing[j] or not w.alive[j])]
    return tuple(
        (float(w.position[j, 0]), float(w.position[j, 1]), float(w.radius[j])) for j in keep
    )


_SIM: list[Simulation] = []


def _sim() -> Simulation:
    if not _SIM:
        sim = Simulation(load_scenario(ROOT / "scenarios" / "static.yaml"))
        while sim.world.tick < 40:
            sim.step()
        _SIM.append(sim)
    return _SIM[0]


@settings(max_examples=150, deadline=None)
@given(
    robots=st.lists(st.integers(0, 19), max_size=6),
    strays=st.lists(st.tuples(st.floats(0, 300), st.floats(0, 900)), max_size=3),
    reach=st.sampled_from([0.0, 10.0, 41.0, 120.0, 2000.0]),
    exclude=st.integers(-1, 19),
    routing=st.lists(st.booleans(), min_size=20, max_size=20),
    dead=st.integers(-1, 19),
)
def test_static_near_matches_a_direct_query(
    robots: list[int],
    strays: list[tuple[float, float]],
    reach: float,
    exclude: int,
    routing: list[bool],
    dead: int,
) -> None:
    sim = _sim()
    w = sim.world
    alive = w.alive.copy()
    try:
        sim.routing[:] = routing
        if dead >= 0:
            w.alive[dead] = False
        points = tuple((float(w.position[k, 0]), float(w.position[k, 1])) for k in robots)
        points += tuple(strays)
        assert sim.static_near(points, reach, exclude) == _reference(sim, points, reach, exclude)
    finally:
        w.alive[:] = alive
        sim.routing[:] = False


def test_neighbour_lists_follow_the_robots_from_tick_to_tick() -> None:
    sim = Simulation(load_scenario(ROOT / "scenarios" / "static.yaml"))
    while sim.world.tick < 30:
        sim.step()
        w = sim.world
        here = (float(w.position[3, 0]), float(w.position[3, 1]))
        assert sim.static_near((here,), 41.0, 3) == _reference(sim, (here,), 41.0, 3)


def test_a_tree_file_is_parsed_once_until_it_changes(tmp_path: Path) -> None:
    from sass_bt.sim import simulation

    tree = tmp_path / "tree.yaml"
    tree.write_text((ROOT / "trees" / "sass.yaml").read_text(encoding="utf-8"), encoding="utf-8")
    first = simulation._tree_document(tree)
    assert simulation._tree_document(tree) is first
    # An edited file (another size) is read again.
    tree.write_text(tree.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    again = simulation._tree_document(tree)
    assert again is not first and again == first


@settings(max_examples=60, deadline=None)
@given(n=st.integers(60, 260), seed=st.integers(0, 2**16), spread=st.sampled_from([50.0, 400.0]))
def test_rectangle_pairs_from_a_kd_tree_are_the_pairs_of_every_pair(
    n: int, seed: int, spread: float
) -> None:
    monkeypatch = pytest.MonkeyPatch()
    from sass_bt import negotiation

    rng = np.random.default_rng(seed)
    pos = rng.uniform(0.0, spread, (n, 2))
    step = rng.normal(0.0, 6.0, (n, 2)) * (rng.random(n) < 0.7)[:, None]
    rad = rng.uniform(5.0, 12.0, n)
    got = negotiation.rectangle_pairs(pos, step, rad)
    # Every pair tested, as below the k-d tree's threshold.
    monkeypatch.setattr(negotiation, "_KD_PAIRS_ABOVE", 10**9)
    want = negotiation.rectangle_pairs(pos, step, rad)
    monkeypatch.undo()
    assert got.tolist() == want.tolist()


def test_a_run_keeps_its_fleet_out_of_full_collections_and_lets_it_go_after(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import gc

    seen: list[int] = []
    original = Simulation.step

    def step(self: Simulation) -> None:
        seen.append(gc.get_freeze_count())
        original(self)

    monkeypatch.setattr(Simulation, "step", step)
    sim = Simulation(load_scenario(ROOT / "scenarios" / "r5-t1.yaml"))
    frozen_before = gc.get_freeze_count()
    result = sim.run()
    assert result.status == "completed"
    assert min(seen) > frozen_before  # the fleet was frozen while it ran
    assert gc.get_freeze_count() == 0  # and handed back to the collector at the end
