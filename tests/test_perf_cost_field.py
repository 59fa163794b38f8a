"""The shared cost-to-go field steers around static discs as the per-call search does."""

from __future__ import annotations

from collections import OrderedDict

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from planners import _routing_shared as shared
from sass_bt import geometry


def _walk(field: geometry.CostField, start: np.ndarray, step: float, limit: int) -> list:
    """Step toward the field's waypoint until the goal; the positions passed through."""
    here = start.astype(float)
    path = [here]
    for _ in range(limit):
        target = field.waypoint(here)
        assert target is not None
        delta = target - here
        distance = float(np.hypot(*delta))
        if distance < 1e-9:
            break
        here = here + delta / distance * min(step, distance)
        path.append(here)
    return path


@settings(max_examples=40, deadline=None)
@given(
    discs=st.lists(
        st.tuples(st.floats(80, 220), st.floats(40, 160), st.floats(8, 25)), min_size=1, max_size=6
    )
)
def test_walking_the_field_reaches_the_goal_without_entering_a_disc(discs: list) -> None:
    # A small disc behind the start puts the start inside the field's grid.
    c = np.array([(20.0, 100.0)] + [(x, y) for x, y, _ in discs])
    r = np.array([8.0] + [rr for _, _, rr in discs])
    goal = np.array([300.0, 100.0])
    start = np.array([40.0, 100.0])
    field = geometry.CostField(goal, c, r, resolution=4.0, tol=1e-6)
    assert field.reachable and field.covers(start)
    if geometry.waypoint_around_discs(start, goal, c, r, resolution=4.0) is None:
        return  # walled in for the per-call search too
    path = np.array(_walk(field, start, 4.0, 400))
    assert np.hypot(*(path[-1] - goal)) < 1e-6
    gaps = np.hypot(*(path[:, None, :] - c[None, :, :]).transpose(2, 0, 1))
    assert np.all(gaps >= r[None, :] - 1e-6)


def test_a_clear_line_steers_at_the_goal_and_a_goal_in_a_disc_is_unreachable() -> None:
    c = np.array([[100.0, 100.0]])
    r = np.array([20.0])
    field = geometry.CostField((200.0, 0.0), c, r, resolution=2.0)
    assert np.array_equal(field.waypoint((0.0, 0.0)), (200.0, 0.0))
    inside = geometry.CostField((100.0, 105.0), c, r, resolution=2.0)
    assert not inside.reachable and inside.waypoint((0.0, 100.0)) is None


def test_one_field_serves_every_start_with_the_same_goal_and_discs() -> None:
    fields: OrderedDict = OrderedDict()
    c, r = np.array([[100.0, 100.0], [100.0, 130.0]]), np.array([10.0, 10.0])
    goal = np.array([200.0, 110.0])
    targets = [
        shared.field_target(
            fields, np.array([x, 112.0]), goal, 10.0, c, r, clearance=1e-6, resolution=None
        )
        for x in (40.0, 50.0, 60.0)
    ]
    assert len(fields) == 1
    # Each answer is a corner the start sees, short of the goal (the discs are in the way).
    for x, target in zip((40.0, 50.0, 60.0), targets, strict=True):
        assert not np.array_equal(target, goal)
        seg = geometry.segment_distances(np.array([x, 112.0]), target, c)[0]
        assert np.all(seg >= r + 10.0 - 1e-6)
    # Another disc set is another field.
    shared.field_target(
        fields, np.array([40.0, 112.0]), goal, 10.0, c[:1], r[:1], clearance=1e-6, resolution=None
    )
    assert len(fields) == 2
