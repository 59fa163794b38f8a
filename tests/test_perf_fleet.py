"""The small-fleet Python-float paths of the geometry and of the world's tick answer to the
bit what the numpy formulations they stand in for answer (kept as the path for many robots)."""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sass_bt import geometry
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.world import TaskStatus, World, _distinct

ROOT = Path(__file__).resolve().parent.parent


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal to the bit: dtype, shape, values (NaN where NaN) and the signs of zeros."""
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype.kind != "f":
        return bool(np.array_equal(a, b))
    return bool(
        np.array_equal(a, b, equal_nan=True) and np.array_equal(np.signbit(a), np.signbit(b))
    )


def _crowd(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, steps and radii of ``n`` discs: spread or crowded, on a coarse lattice
    (pairs exactly at a limit) or not, with coincident rows, zero steps and equal radii."""
    size = rng.choice([30.0, 120.0, 600.0])
    pos = rng.uniform(0.0, size, (n, 2))
    if rng.random() < 0.4:
        pos = np.round(pos / 5.0) * 5.0  # many distances exactly 5, 10, ...
    if n >= 2 and rng.random() < 0.3:
        pos[rng.integers(n)] = pos[rng.integers(n)]  # coincident discs
    stp = rng.normal(0.0, rng.choice([0.5, 4.0, 12.0]), (n, 2))
    stp[rng.random(n) < 0.3] = 0.0
    if rng.random() < 0.3:
        stp = np.round(stp)
    rad = np.full(n, 5.0) if rng.random() < 0.5 else rng.choice([2.5, 5.0, 7.5], n)
    return pos, stp, rad


@pytest.mark.parametrize("seed", range(4))
def test_candidate_pairs_of_a_few_points_are_the_k_d_trees(seed: int) -> None:
    rng = np.random.default_rng(seed)
    unsure = 0
    for _ in range(150):
        n = int(rng.integers(0, geometry._FEW_PAIRS + 1))
        pos, _, _ = _crowd(rng, n)
        reach = float(rng.choice([0.0, 5.0, 10.0, 20.0 * (1.0 - 1e-9) - 1e-9, rng.uniform(0, 50)]))
        got = geometry._candidate_pairs(pos, reach)
        radius = reach * (1.0 + 1e-9) + 1e-9
        want = geometry._kd_pairs(pos, radius) if n >= 2 else geometry._empty_pairs()
        assert _same(got, want)
        unsure += n >= 2 and geometry._near_pairs(pos.tolist(), radius) is None
    assert unsure > 0, "some pairs must lie in the band, where the tree decides"


def test_a_pair_on_the_radius_is_left_to_the_tree() -> None:
    points = [[0.0, 0.0], [3.0, 4.0]]
    assert geometry._near_pairs(points, 5.0) is None
    assert geometry._near_pairs(points, 5.001) == [(0, 1)]
    assert geometry._near_pairs(points, 4.999) == []
    assert geometry._near_pairs([[0.0, 0.0], [np.nan, 1.0]], 5.0) is None
    assert geometry._near_pairs(points, 0.0) is None


@pytest.mark.parametrize("seed", range(4))
def test_potential_conflicts_of_a_few_discs_are_the_arrays(seed: int) -> None:
    rng = np.random.default_rng(seed)
    found = 0
    for _ in range(150):
        n = int(rng.integers(0, geometry._FEW_PAIRS + 1))
        pos, stp, rad = _crowd(rng, n)
        margin = float(rng.choice([0.0, 1e-6, 2.0]))
        radii: Any = rad if rng.random() < 0.7 else float(rad[0]) if n else 5.0
        got = geometry.potential_conflicts(pos, stp, radii, margin)
        if n >= 2:
            each = np.broadcast_to(np.asarray(radii, dtype=float), (n,))
            want = geometry._potential_conflicts(pos, stp, each, margin)
        else:
            want = geometry._empty_pairs()
        assert _same(got, want)
        found += len(got)
    assert found > 0


def test_discs_exactly_at_the_limit_do_not_conflict() -> None:
    pos = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0 + 1e-12]])
    stp = np.zeros((3, 2))
    assert geometry.potential_conflicts(pos, stp, 5.0).tolist() == []
    assert geometry.potential_conflicts(pos, stp, 5.0, 1e-9).tolist() == [[0, 1], [1, 2]]


@pytest.mark.parametrize("seed", range(4))
def test_the_safety_guard_of_a_few_robots_holds_what_the_arrays_hold(seed: int) -> None:
    rng = np.random.default_rng(seed)
    holds = 0
    for _ in range(150):
        n = int(rng.integers(0, geometry._FEW_PAIRS + 1))
        pos, stp, rad = _crowd(rng, n)
        margin = float(rng.choice([0.0, 1e-6]))
        got_steps, got_held = geometry.resolve_safety(pos, stp, rad, margin=margin)
        held = np.zeros(n, dtype=bool)
        if n >= 2:
            want_steps, want_held = geometry._resolve_safety(pos, stp.copy(), rad, margin, held)
        else:
            want_steps, want_held = stp.copy(), held
        assert _same(got_steps, want_steps) and _same(got_held, want_held)
        holds += int(got_held.sum())
    assert holds > 0, "the crowds must make the guard hold robots"


def _random_world(rng: np.random.Generator, n: int) -> World:
    world = World(load_scenario(ROOT / "scenarios" / "static.yaml"))
    world.n = n
    world.position = rng.uniform(0.0, 200.0, (n, 2))
    if rng.random() < 0.4:
        world.position = np.round(world.position / 10.0) * 10.0
    if n >= 2 and rng.random() < 0.3:
        world.position[1] = world.position[0]  # duplicated rows
    world.radius = rng.choice([5.0, 10.0], n)
    world.step_length = rng.choice([5.0, 10.0], n)
    world.battery = rng.choice([100.0, 50.0, 0.01, 0.001, 0.0], n)
    world.alive = rng.random(n) > 0.15  # dead robots
    world.died_at = np.full(n, -1, dtype=np.int64)
    world.goal = np.where(rng.random((n, 1)) < 0.6, rng.uniform(0.0, 200.0, (n, 2)), np.nan)
    on = rng.random(n) < 0.3
    world.goal[on] = world.position[on]  # robots on their goals
    world.seated = rng.random(n) < 0.2
    world.charging = rng.random(n) < 0.2
    world.stalled = rng.integers(0, 5, n)
    world.ledger = type(world.ledger).zeros(n)
    world.ledger.distance = rng.uniform(0.0, 9.0, n)
    world.last_step = np.zeros((n, 2))
    return world


def _state(world: World) -> dict[str, Any]:
    out: dict[str, Any] = {"safety_holds": world.safety_holds}
    out |= {k: v.copy() for k, v in vars(world).items() if isinstance(v, np.ndarray)}
    out |= {f"ledger.{k}": v.copy() for k, v in vars(world.ledger).items()}
    return out


@pytest.mark.parametrize("seed", range(4))
def test_a_worlds_lean_tick_is_the_tick_on_arrays(seed: int) -> None:
    rng = np.random.default_rng(seed)
    deaths = holds = charged = 0
    for _ in range(100):
        n = int(rng.integers(1, 70))
        world = _random_world(rng, n)
        commands = rng.normal(0.0, 6.0, (n, 2)) * (rng.random((n, 1)) < 0.7)
        commands[rng.random(n) < 0.2] *= 10.0  # too long: cut to a step
        fast, slow = copy.deepcopy(world), copy.deepcopy(world)
        assert _same(fast._execute_lean(commands.copy()), slow._execute_arrays(commands.copy()))
        a, b = _state(fast), _state(slow)
        assert a.keys() == b.keys()
        for key in a:
            assert _same(np.asarray(a[key]), np.asarray(b[key])), key
        deaths += int(np.count_nonzero(world.alive & ~slow.alive))
        holds += slow.safety_holds
        charged += int(np.count_nonzero(slow.ledger.charged))
    assert deaths and holds and charged


def test_a_goal_with_one_missing_coordinate_takes_the_arrays() -> None:
    rng = np.random.default_rng(7)
    world = _random_world(rng, 6)
    world.goal[2] = (np.nan, 40.0)
    world.goal[3] = (np.inf, 40.0)
    commands = rng.normal(0.0, 3.0, (6, 2))
    fast, slow = copy.deepcopy(world), copy.deepcopy(world)
    with np.errstate(over="ignore"):  # the infinite goal is "short" by the largest float
        assert _same(fast.execute(commands.copy()), slow._execute_arrays(commands.copy()))
    assert _same(fast.stalled, slow.stalled) and _same(fast.battery, slow.battery)


@pytest.mark.parametrize("seed", range(3))
def test_task_timers_of_a_small_world_on_floats_are_those_on_arrays(seed: int) -> None:
    rng = np.random.default_rng(seed)
    finished = 0
    for _ in range(100):
        n = int(rng.integers(1, 30))
        world = _random_world(rng, n)
        ids = [t.spec.id for t in world.tasks.values()]
        world.assigned = rng.choice([0, *ids], n)
        for t in world.tasks.values():
            t.status = TaskStatus.ACTIVE if rng.random() < 0.8 else TaskStatus.PENDING
            t.formed_ticks = int(rng.integers(0, t.spec.duration + 1))
            t.first_formed_at = None if rng.random() < 0.5 else 3
        # Members on their goals, a hair off (inside and outside the tolerance) or far.
        off = rng.choice([0.0, 0.0, 0.0, 9e-7, 1.1e-6, 30.0], (n, 1)) * rng.normal(size=(n, 2))
        world.goal = world.position + off
        world.goal[rng.random(n) < 0.1] = np.nan
        fast, slow = copy.deepcopy(world), copy.deepcopy(world)
        active = slow.active_tasks()
        done = fast.advance_tasks()
        assert done == (bool(active) and slow._advance(active, 1e-6))
        for a, b in zip(fast.tasks.values(), slow.tasks.values(), strict=True):
            assert dataclasses.astuple(a) == dataclasses.astuple(b)
        for key in ("assigned", "goal", "seated"):
            assert _same(getattr(fast, key), getattr(slow, key)), key
        finished += done
    assert finished > 0


def test_an_exchange_with_a_robot_twice_is_told_from_one_without() -> None:
    assert _distinct(np.array([3, 1, 2]))
    assert not _distinct(np.array([3, 1, 3]))
    assert _distinct(np.array([], dtype=np.intp))
    assert not _distinct(np.arange(100) % 99)
