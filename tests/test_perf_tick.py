"""Per-tick services that skip work: the same answers as doing it.

Step rectangles with no two within reach return no pair without the separating-axis test;
the index pairs of small sets are made once per size; a tick's clearances come from the
tick's neighbour tree when every robot is alive; static discs near one robot come from
its own neighbour row.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import py_trees
import pytest
from scipy.spatial import cKDTree

from sass_bt.negotiation import _upper_pairs, rectangle_pairs
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation

ROOT = Path(__file__).resolve().parent.parent


def _every_pair(pos: np.ndarray, step: np.ndarray, rad: np.ndarray) -> list[list[int]]:
    """Each pair alone through ``rectangle_pairs`` (two rectangles at a time)."""
    n = len(pos)
    return [
        [i, j]
        for i in range(n)
        for j in range(i + 1, n)
        if len(rectangle_pairs(pos[[i, j]], step[[i, j]], rad[[i, j]]))
    ]


@pytest.mark.parametrize("spread", [60.0, 400.0, 5000.0])
def test_rectangle_pairs_are_those_of_each_pair_alone(spread: float) -> None:
    rng = np.random.default_rng(int(spread))
    n = 25
    pos = rng.uniform(0, spread, (n, 2))
    step = rng.normal(size=(n, 2)) * rng.choice([0.0, 8.0], size=(n, 1))
    rad = rng.uniform(5.0, 12.0, n)
    got = rectangle_pairs(pos, step, rad)
    assert got.dtype == np.intp and got.shape[1] == 2
    assert got.tolist() == _every_pair(pos, step, rad)
    if spread == 5000.0:
        assert got.tolist() == []


def test_cached_index_pairs_are_read_only_triu_indices() -> None:
    for n in (2, 5, 64):
        i, j = _upper_pairs(n)
        want_i, want_j = np.triu_indices(n, k=1)
        assert np.array_equal(i, want_i) and np.array_equal(j, want_j)
        with pytest.raises(ValueError):
            i[0] = 1
    assert _upper_pairs(7) is _upper_pairs(7)


def test_clearances_from_the_ticks_tree_equal_a_fresh_trees() -> None:
    sim = Simulation(load_scenario(ROOT / "scenarios" / "static.yaml"))
    for _ in range(40):
        sim.step()
    w = sim.world
    assert w.alive.all()
    sim._update_clearance()
    dist, idx = cKDTree(w.position).query(w.position, k=2)
    want = dist[:, 1] - (w.radius + w.radius[idx[:, 1]])
    assert np.array_equal(sim.gap, want)


def test_static_discs_near_one_robot_equal_a_scan_of_every_disc() -> None:
    sim = Simulation(load_scenario(ROOT / "scenarios" / "static.yaml"))
    for _ in range(30):
        sim.step()
    w = sim.world
    sim.routing[::3] = True  # some robots routing: no static discs to the others
    reach = 41.0
    for k in range(w.n):
        here = (float(w.position[k, 0]), float(w.position[k, 1]))
        got = sim.static_near((here,), reach, exclude=k)
        exclude = -1 if sim.routing[k] else k
        want = tuple(
            (float(w.position[j, 0]), float(w.position[j, 1]), float(w.radius[j]))
            for j in range(w.n)
            if j != exclude
            and not sim.routing[j]
            and np.hypot(*(w.position[j] - w.position[k])) <= reach
        )
        assert got == want


def test_at_goal_on_python_floats_decides_as_on_numpy_scalars() -> None:
    """``IsAtGoal`` reads the position as Python floats: ``**`` is the same libm ``pow`` on
    both, so every decision, right at the tolerance too, is the numpy scalars' one."""
    from sass_bt.behaviours.operations import IsAtGoal

    rng = np.random.default_rng(7)
    tol = 1e-6
    node = IsAtGoal.__new__(IsAtGoal)
    inputs: dict[str, object] = {"tolerance": tol}
    node.get_input = inputs.__getitem__  # type: ignore[method-assign]
    io = type("IO", (), {})()
    node.__dict__["io"] = io
    decided = []
    for _ in range(3000):
        goal = rng.uniform(-500, 500, 2)
        offset = rng.normal(size=2)
        offset *= rng.choice([0.0, 0.5, 1.0, 2.0]) * tol / max(float(np.hypot(*offset)), 1e-300)
        position = goal + offset
        gx, gy = float(goal[0]), float(goal[1])
        want = (position[0] - gx) ** 2 + (position[1] - gy) ** 2 <= tol**2  # numpy scalars
        io.position = position
        inputs["goal"] = (gx, gy)
        got = node.update() is py_trees.common.Status.SUCCESS
        assert got == bool(want)
        decided.append(got)
    assert any(decided) and not all(decided)


def test_fitting_in_range_on_python_floats_answers_as_the_arrays() -> None:
    """A few points whose bounding-box diagonal is right at the smallest range, a hair
    either side of it, and far from it: the lists answer as the arrays, to the bit."""
    from sass_bt.comm.graph import _fits_in_range, _fits_in_range_arrays, _fits_in_range_lists

    rng = np.random.default_rng(3)
    answers = []
    for _ in range(3000):
        n = int(rng.integers(2, 33))
        points = rng.uniform(0.0, 1000.0, (n, 2)) * rng.choice([1e-3, 0.1, 1.0])
        span = points.max(axis=0) - points.min(axis=0)
        diagonal = float(np.sqrt((span**2).sum()))
        ranges = rng.uniform(1.0, 2.0, n) * diagonal
        ranges[int(rng.integers(n))] = diagonal * float(
            rng.choice([1.0, 1.0 - 1e-16, 1.0 + 1e-16, np.nextafter(1.0, 0.0), 0.5, 2.0])
        )
        want = _fits_in_range_arrays(points, ranges)
        assert _fits_in_range_lists(points.tolist(), ranges.tolist()) is want
        assert _fits_in_range(points, ranges) is want
        answers.append(want)
    assert 100 < sum(answers) < len(answers) - 100  # both answers, many right at the limit


def test_static_discs_asked_inside_rounds_equal_a_scan_of_every_disc() -> None:
    """Inside a round of tree ticks the routing marks and deaths are checked once: every
    answer the trees get, from the first round of a tick to the last, is a full scan's."""
    sim = Simulation(load_scenario(ROOT / "scenarios" / "static.yaml"))
    w = sim.world
    asked = sim.static_near
    calls = 0

    def scanned(points: tuple, reach: float, exclude: int = -1) -> tuple:
        nonlocal calls
        got = asked(points, reach, exclude)
        if exclude >= 0 and sim.routing[exclude] and w.alive[exclude]:
            exclude = -1
        want = tuple(
            (float(w.position[j, 0]), float(w.position[j, 1]), float(w.radius[j]))
            for j in range(w.n)
            if j != exclude
            and not (sim.routing[j] and w.alive[j])
            and any(np.hypot(*(w.position[j] - np.array(p))) <= reach for p in points)
        )
        assert got == want
        calls += 1
        return got

    sim.static_near = scanned  # type: ignore[method-assign]
    for _ in range(60):
        sim.step()
    assert calls > 200 and sim.routing.any()
