"""A cost field's waypoint, read on Python floats and walked only as far as needed, is to the
bit the one of the whole-array reference (:func:`~sass_bt.geometry._follow_arrays`),
including starts that touch a disc, where the float test is too close to call."""

from __future__ import annotations

import numpy as np
import pytest

from sass_bt import geometry


def _both(field: geometry.CostField, start: np.ndarray) -> tuple:
    args = (
        start,
        field.goal,
        field.centers,
        field.radii,
        field.xs,
        field.ys,
        field.h,
        field.cost,
        field.pred,
        field.goal_node,
        field.tol,
    )
    return geometry._follow(*args), geometry._follow_arrays(*args)


def _same(got: np.ndarray | None, want: np.ndarray | None) -> bool:
    if got is None or want is None:
        return got is None and want is None
    return got.dtype == want.dtype and got.tobytes() == want.tobytes()


@pytest.mark.parametrize("seed", range(30))
def test_waypoints_of_random_fields_are_the_reference_ones(seed: int) -> None:
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 6))
    c = rng.uniform(60.0, 240.0, (k, 2))
    r = rng.uniform(8.0, 40.0, k)
    goal = rng.uniform(0.0, 300.0, 2)
    h = float(rng.choice([2.0, 4.0, 5.0, 7.5]))
    field = geometry.CostField(goal, c, r, resolution=h, tol=1e-6)
    if not field.reachable:
        return
    starts = [
        np.array([rng.uniform(field.xs[0], field.xs[-1]), rng.uniform(field.ys[0], field.ys[-1])])
        for _ in range(40)
    ]
    # Starts on a disc's edge (the tangent case) and on the grid's nodes.
    for i in range(k):
        angle = rng.uniform(0.0, 2.0 * np.pi)
        starts.append(c[i] + (r[i] - 1e-6) * np.array([np.cos(angle), np.sin(angle)]))
        starts.append(c[i] + r[i] * np.array([np.cos(angle), np.sin(angle)]))
    starts += [np.array([x, y]) for x, y in zip(field.xs[::7], field.ys[::5], strict=False)]
    for start in starts:
        got, want = _both(field, np.asarray(start, dtype=float))
        assert _same(got, want), (start.tolist(), got, want)


def test_a_start_on_the_tangent_is_left_to_the_reference() -> None:
    # The start lies exactly at the grown radius minus the tolerance from the disc's centre:
    # its sight lines graze the limit, which only the whole-array test may decide.
    c, r = np.array([[100.0, 100.0]]), np.array([30.0])
    field = geometry.CostField((200.0, 100.0), c, r, resolution=2.0, tol=1e-6)
    start = np.array([100.0, 70.0 + 1e-6])
    calls = []
    reference = geometry._follow_arrays

    def spy(*args: object) -> object:
        calls.append(args)
        return reference(*args)  # type: ignore[arg-type]

    geometry._follow_arrays = spy  # type: ignore[assignment]
    try:
        got = field.waypoint(start)
    finally:
        geometry._follow_arrays = reference
    assert calls, "the grazing start was decided on floats"
    assert got is not None
    assert _same(got, reference(*calls[0]))  # type: ignore[arg-type]


def test_the_waypoint_skips_the_goal_test_only_when_told() -> None:
    c, r = np.array([[100.0, 100.0]]), np.array([20.0])
    field = geometry.CostField((200.0, 100.0), c, r, resolution=2.0)
    start = np.array([0.0, 100.0])
    assert _same(field.waypoint(start, sees_goal=False), field.waypoint(start))
    assert not np.array_equal(field.waypoint(start), field.goal)
    clear = np.array([0.0, 0.0])  # sees the goal past the disc
    assert np.array_equal(field.waypoint(clear), field.goal)
