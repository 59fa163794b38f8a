"""The Python-float fast paths answer exactly as the numpy paths they stand in for."""

from __future__ import annotations

import numpy as np
import pytest

from sass_bt import geometry


@pytest.mark.parametrize("seed", range(5))
def test_straight_step_equals_step_toward_to_the_bit(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0, 1500, size=(2000, 2))
    goal = pos + rng.normal(size=(2000, 2)) * rng.choice([0.0, 1.0, 8.0, 300.0], size=(2000, 1))
    step = rng.choice([0.5, 10.0, 25.0], size=2000)
    want = geometry.step_toward(pos, goal, step)
    for k in range(len(pos)):
        got = geometry.straight_step(tuple(pos[k]), tuple(goal[k]), float(step[k]))
        assert got == (want[k, 0], want[k, 1])


def _vector_check(
    p: tuple, d: tuple, r: float, obs: tuple, pos: tuple, stp: tuple, rad: tuple
) -> bool:
    """``step_is_clear`` forced down its numpy path (arrays, not tuples)."""
    return geometry.step_is_clear(
        p,
        d,
        r,
        obstacles=np.asarray(obs, dtype=float).reshape(-1, 3),
        positions=np.asarray(pos, dtype=float).reshape(-1, 2),
        steps=np.asarray(stp, dtype=float).reshape(-1, 2),
        radii=np.asarray(rad, dtype=float),
    )


@pytest.mark.parametrize("seed", range(5))
def test_scalar_swept_check_equals_the_numpy_path(seed: int) -> None:
    rng = np.random.default_rng(seed)
    answers = set()
    for _ in range(3000):
        p = tuple(rng.uniform(0, 100, size=2).tolist())
        d = tuple((rng.normal(size=2) * rng.choice([0.0, 10.0])).tolist())
        m, q = int(rng.integers(0, 5)), int(rng.integers(0, 5))
        obs = tuple(
            tuple(row) for row in rng.uniform([0, 0, 5], [100, 100, 15], size=(m, 3)).tolist()
        )
        pos = tuple(tuple(row) for row in rng.uniform(0, 100, size=(q, 2)).tolist())
        stp = tuple(tuple(row) for row in (rng.normal(size=(q, 2)) * 10).tolist())
        rad = tuple(rng.uniform(5, 15, size=q).tolist())
        fast = geometry.step_is_clear(
            p, d, 10.0, obstacles=obs, positions=pos, steps=stp, radii=rad
        )
        assert fast == _vector_check(p, d, 10.0, obs, pos, stp, rad)
        answers.add(fast)
    assert answers == {True, False}  # both outcomes were exercised


def test_touching_discs_are_decided_alike_on_the_boundary() -> None:
    # A disc that ends exactly at the margin: both paths must round the same way.
    for gap in (20.0 + 1e-6, 20.0 + 2e-6, 20.0 + 5e-7):
        obs = ((gap, 0.0, 10.0),)
        fast = geometry.step_is_clear((0.0, 0.0), (0.0, 0.0), 10.0, obstacles=obs)
        assert fast == _vector_check((0.0, 0.0), (0.0, 0.0), 10.0, obs, (), (), ())


def _rectangle_pairs_one_axis_at_a_time(pos: np.ndarray, step: np.ndarray, rad: np.ndarray):
    """The separating-axis test as first written: one axis at a time, with einsum."""
    from sass_bt.negotiation import step_rectangles

    centre, axis, half = step_rectangles(pos, step, rad)
    n = len(centre)
    i, j = np.triu_indices(n, k=1)
    reach = np.hypot(half[:, 0], half[:, 1])
    d = centre[j] - centre[i]
    near = np.hypot(d[:, 0], d[:, 1]) <= reach[i] + reach[j]
    i, j, d = i[near], j[near], d[near]
    normal = np.column_stack((-axis[:, 1], axis[:, 0]))
    apart = np.zeros(len(i), dtype=bool)
    for test in (axis[i], normal[i], axis[j], normal[j]):
        ext_i = half[i, 0] * np.abs(np.einsum("ij,ij->i", axis[i], test)) + half[i, 1] * np.abs(
            np.einsum("ij,ij->i", normal[i], test)
        )
        ext_j = half[j, 0] * np.abs(np.einsum("ij,ij->i", axis[j], test)) + half[j, 1] * np.abs(
            np.einsum("ij,ij->i", normal[j], test)
        )
        apart |= np.abs(np.einsum("ij,ij->i", d, test)) >= ext_i + ext_j
    return np.column_stack((i[~apart], j[~apart])).astype(np.intp)


@pytest.mark.parametrize("seed", range(20))
def test_stacked_rectangle_test_equals_one_axis_at_a_time(seed: int) -> None:
    from sass_bt.negotiation import rectangle_pairs

    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 60))
    pos = rng.uniform(0, 200, (n, 2))
    step = rng.normal(size=(n, 2)) * rng.choice([0.0, 10.0], size=(n, 1))
    rad = np.full(n, 10.0)
    got = rectangle_pairs(pos, step, rad)
    want = _rectangle_pairs_one_axis_at_a_time(pos, step, rad)
    assert got.tolist() == want.tolist()
