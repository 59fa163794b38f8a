"""The Python-float paths of the authors' routing round (step rectangles, their pairs, the
conflict sets) answer exactly as the array formulation they stand in for: the same pairs and
sets, in the same order, for crowds, touching rectangles, coincident and static robots."""

from __future__ import annotations

import numpy as np
import pytest

from sass_bt import geometry, negotiation

Crowd = tuple[np.ndarray, np.ndarray, np.ndarray]


def _random_crowd(rng: np.random.Generator, n: int) -> Crowd:
    spread = float(rng.choice([30.0, 120.0, 1000.0]))
    pos = rng.uniform(0.0, spread, (n, 2))
    kind = int(rng.integers(0, 4))
    if kind == 0:  # steps of one length in any direction, some robots standing
        angle = rng.uniform(0.0, 2 * np.pi, n)
        step = 10.0 * np.column_stack((np.cos(angle), np.sin(angle)))
    elif kind == 1:  # steps along the axes: edges parallel to their neighbours'
        step = rng.choice([-10.0, 0.0, 10.0], size=(n, 2)) * (rng.random((n, 1)) < 0.5)
    else:
        step = rng.normal(0.0, 8.0, (n, 2))
    step *= (rng.random(n) < 0.7)[:, None]
    rad = np.full(n, 10.0) if rng.random() < 0.5 else rng.uniform(5.0, 12.0, n)
    if n >= 2 and rng.random() < 0.3:  # coincident robots
        pos[1] = pos[0]
    return pos, step, rad


def _touching_crowd(rng: np.random.Generator) -> Crowd:
    """Squares (and axis-aligned rectangles) on a grid of pitch 2r: edges and corners meet."""
    side = int(rng.integers(1, 6))
    cells = np.array([(x, y) for x in range(side) for y in range(side)], dtype=float)
    pos = 20.0 * cells + rng.choice([0.0, 0.5, 1e-13])
    step = np.zeros_like(pos)
    movers = rng.random(len(pos)) < 0.3
    step[movers, 0] = rng.choice([-10.0, 10.0, 20.0], size=int(movers.sum()))
    return pos, step, np.full(len(pos), 10.0)


def _crowds(seed: int, count: int) -> list[Crowd]:
    rng = np.random.default_rng(seed)
    crowds: list[Crowd] = [
        (np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)),  # none
        (np.array([[3.0, 4.0]]), np.array([[1.0, 0.0]]), np.array([10.0])),  # one
        (np.zeros((2, 2)), np.zeros((2, 2)), np.full(2, 10.0)),  # coincident, standing
        (np.zeros((2, 2)), np.array([[10.0, 0.0], [-10.0, 0.0]]), np.full(2, 10.0)),
        # Zero steps of both signs, and two squares meeting at a corner only.
        (np.array([[0.0, 0.0], [20.0, 20.0]]), np.array([[-0.0, 0.0], [0.0, -0.0]]), np.ones(2)),
        (np.array([[0.0, 0.0], [20.0, 20.0]]), np.zeros((2, 2)), np.full(2, 10.0)),
    ]
    for k in range(count):
        if k % 4 == 3:
            crowds.append(_touching_crowd(rng))
        else:
            crowds.append(_random_crowd(rng, int(rng.integers(0, negotiation._FEW_RECTANGLES + 1))))
    return crowds


def _reference_sets(pos: np.ndarray, step: np.ndarray, rad: np.ndarray, moving: np.ndarray) -> list:
    pairs = negotiation._rectangle_pairs(pos, step, rad)
    return [s for s in negotiation.conflict_sets(len(pos), pairs) if moving[s].any()]


@pytest.mark.parametrize("seed", range(3))
def test_pairs_on_floats_are_the_array_pairs_to_the_bit(seed: int) -> None:
    found = 0
    for pos, step, rad in _crowds(seed, 300):
        got = negotiation.rectangle_pairs(pos, step, rad)
        want = negotiation._rectangle_pairs(pos, step, rad)
        assert got.dtype == want.dtype and got.shape == want.shape
        assert got.tolist() == want.tolist()
        few = negotiation._few_rectangle_pairs(pos.tolist(), step.tolist(), rad.tolist())
        assert few is not None and [list(p) for p in few] == want.tolist()
        found += len(want)
    assert found > 100  # crowds with pairs and without were both decided


def test_rectangles_a_hair_either_side_of_their_reach_are_decided_as_arrays(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Two squares meeting corner to corner: centres exactly the sum of their reaches
    # apart, then a few ulps nearer or farther, along both diagonals.
    asked: list[bool] = []
    exact = negotiation._within_reach

    def spy(*args: object) -> bool:
        asked.append(exact(*args))  # type: ignore[arg-type]
        return asked[-1]

    monkeypatch.setattr(negotiation, "_within_reach", spy)
    seen = set()
    for r in (1.0, 10.0, 0.3, 7.77):
        for scale in (1.0 - 4e-16, 1.0 - 2e-16, 1.0, 1.0 + 2e-16, 1.0 + 4e-16, 1.0 + 1e-13):
            for sign in (1.0, -1.0):
                d = 2.0 * r * scale
                pos = np.array([[0.0, 0.0], [d, sign * d]])
                for step in (np.zeros((2, 2)), np.array([[r, 0.0], [0.0, 0.0]])):
                    rad = np.full(2, r)
                    want = negotiation._rectangle_pairs(pos, step, rad).tolist()
                    assert negotiation.rectangle_pairs(pos, step, rad).tolist() == want
                    seen.add(len(want))
    assert seen == {0, 1}
    assert set(asked) == {True, False}  # pairs too close to call were asked as arrays ask


@pytest.mark.parametrize(
    ("pos", "rad"),
    [
        ([[0.0, 0.0], [1e-121, 0.0], [3.0, 0.0]], 1e-120),  # reaches too small to square
        ([[0.0, 0.0], [1e120, 0.0], [3e120, 0.0]], 1e120),  # too large
        ([[0.0, 0.0], [5.0, 0.0], [np.nan, 1.0]], 1.0),  # not a number
        ([[0.0, 0.0], [5.0, 0.0], [np.inf, 1.0]], 1.0),
    ],
)
def test_data_the_pre_test_cannot_vouch_for_go_the_array_way(pos: list, rad: float) -> None:
    points, step, radii = np.array(pos), np.zeros((3, 2)), np.full(3, rad)
    assert negotiation._few_rectangle_pairs(points.tolist(), step.tolist(), radii.tolist()) is None
    got = negotiation.rectangle_pairs(points, step, radii)
    assert got.tolist() == negotiation._rectangle_pairs(points, step, radii).tolist()


@pytest.mark.parametrize("seed", range(3))
def test_conflict_sets_on_floats_are_the_array_sets_to_the_bit(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    linked = 0
    for pos, step, rad in _crowds(seed, 300):
        moving = (step != 0.0).any(axis=1) | (rng.random(len(pos)) < 0.3)
        want = _reference_sets(pos, step, rad, moving)
        got = negotiation.rectangle_conflict_sets(pos, step, rad, moving)
        assert [s.dtype for s in got] == [np.dtype(np.intp)] * len(want)
        assert [s.tolist() for s in got] == [s.tolist() for s in want]
        lists = negotiation.rectangle_conflict_lists(
            [tuple(p) for p in pos.tolist()],
            [tuple(s) for s in step.tolist()],
            rad.tolist(),
            moving.tolist(),
        )
        assert lists == [s.tolist() for s in want]
        linked += sum(len(s) > 2 for s in want)
    assert linked > 5  # sets of three or more were merged


def test_a_seated_robot_links_two_movers_and_a_set_of_seated_robots_is_no_set() -> None:
    # Two movers each touching the seated robot between them, not each other; then three
    # seated robots touching in a row, no mover among them.
    pos = np.array([[0.0, 0.0], [28.0, 0.0], [56.0, 0.0], [200.0, 0.0], [215.0, 0.0], [230.0, 0.0]])
    step = np.array([[10.0, 0.0], [0.0, 0.0], [-10.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    rad = np.full(6, 10.0)
    moving = np.array([True, False, True, False, False, False])
    got = negotiation.rectangle_conflict_sets(pos, step, rad, moving)
    assert [s.tolist() for s in got] == [[0, 1, 2]]
    assert [s.tolist() for s in got] == [
        s.tolist() for s in _reference_sets(pos, step, rad, moving)
    ]
    lists = negotiation.rectangle_conflict_lists(pos.tolist(), step.tolist(), rad.tolist(), moving)
    assert lists == [[0, 1, 2]]


def test_many_rectangles_still_take_the_array_path_alike() -> None:
    rng = np.random.default_rng(7)
    pos, step, rad = _random_crowd(rng, 3 * negotiation._FEW_RECTANGLES)
    moving = np.ones(len(pos), dtype=bool)
    want = _reference_sets(pos, step, rad, moving)
    lists = negotiation.rectangle_conflict_lists(pos.tolist(), step.tolist(), rad.tolist(), moving)
    assert lists == [s.tolist() for s in want]


def test_hypot_of_two_floats_is_its_elementwise_value_on_an_array() -> None:
    # The premise of the Python path's exact decisions: ``np.hypot`` of two floats rounds
    # as the same ufunc over an array (unlike ``math.hypot`` or ``sqrt(x*x + y*y)``).
    rng = np.random.default_rng(3)
    x = rng.normal(size=5000) * rng.choice([1e-150, 1e-3, 1.0, 10.0, 1e3, 1e150], 5000)
    y = rng.normal(size=5000) * rng.choice([0.0, 1e-3, 1.0, 10.0, 1e3], 5000)
    whole = np.hypot(x, y).tolist()
    assert [float(np.hypot(a, b)) for a, b in zip(x.tolist(), y.tolist(), strict=True)] == whole


def _proposals(rng: np.random.Generator, n: int) -> tuple:
    """Route proposals ``(datum, position, step, goal, blocked)`` as a robot posts them."""
    from sass_bt.planning.api import RobotInfo

    pos, step, rad = _random_crowd(rng, n)
    if n >= 2 and rng.random() < 0.3:
        # Two robots heading for each other that close to a hair of touching: 2r + margin
        # plus both steps apart, nudged by a few ulps to a few 1e-9 either way.
        gap = 2 * rad[0] + negotiation.ROUTE_MARGIN + 20.0
        pos[1] = pos[0] + (gap * (1.0 + float(rng.choice([-1e-9, -4e-16, 0.0, 4e-16, 1e-9]))), 0)
        step[0], step[1], rad[1] = (10.0, 0.0), (-10.0, 0.0), rad[0]
    return tuple(
        (RobotInfo(k + 1, (x, y), 50.0, radius=r), (x, y), (sx, sy), (0.0, 0.0), False)
        for k, ((x, y), (sx, sy), r) in enumerate(
            zip(pos.tolist(), step.tolist(), rad.tolist(), strict=True)
        )
    )


@pytest.mark.parametrize("seed", range(3))
def test_board_pairs_are_the_potential_conflicts_to_the_bit(seed: int) -> None:
    from sass_bt.behaviours import operations

    rng = np.random.default_rng(200 + seed)
    answers = []
    for _ in range(300):
        known = _proposals(rng, int(rng.integers(0, 41)))
        want: list[tuple[int, int]] = []
        if len(known) >= 2:
            pos, step, rad = operations._arrays(known)
            found = geometry.potential_conflicts(pos, step, rad, margin=negotiation.ROUTE_MARGIN)
            want = [(known[a][0].id, known[b][0].id) for a, b in found.tolist()]
        assert operations._pairs(known) == want
        assert len(known) < 2 or operations._few_pairs(known) == want
        answers.append(bool(want))
    assert set(answers) == {True, False}


def test_reach_pairs_hold_every_pair_within_reach_in_order() -> None:
    rng = np.random.default_rng(5)
    for _ in range(300):
        n = int(rng.integers(1, 30))
        pts = rng.uniform(0.0, float(rng.choice([10.0, 100.0, 1000.0])), (n, 2))
        reach = rng.uniform(0.5, 20.0, n)
        d = np.hypot(*(pts[None, :, :] - pts[:, None, :]).transpose(2, 0, 1))
        inside = [
            (i, j) for i in range(n) for j in range(i + 1, n) if d[i, j] <= reach[i] + reach[j]
        ]
        got = geometry.reach_pairs(pts[:, 0].tolist(), pts[:, 1].tolist(), reach.tolist())
        assert got == sorted(got) and len(set(got)) == len(got)
        assert set(inside) <= set(got)
        # Beyond the relative margin of 1e-12 no pair is kept.
        assert all(d[i, j] <= (reach[i] + reach[j]) * (1 + 1e-9) for i, j in got)


@pytest.mark.parametrize("seed", range(3))
def test_a_boards_near_proposals_are_the_scans_in_order(seed: int) -> None:
    from sass_bt.behaviours import operations

    rng = np.random.default_rng(300 + seed)
    kept = 0
    for trial in range(150):
        known = _proposals(rng, int(rng.integers(1, operations._BOARD_SCAN + 1)))
        if trial % 3 == 0:  # on a grid: neighbours exactly ``near`` apart on an axis
            known = tuple(
                (p[0], (20.0 * (k % 5), 20.0 * (k // 5)), *p[2:]) for k, p in enumerate(known)
            )
        board = operations._RouteBoard(known, ())
        for near in (0.0, 20.0, float(rng.uniform(10.0, 200.0))):
            for p in known:
                x, y = p[1]
                mine = board.set_of.get(p[0].id, (p[0].id,))
                want = tuple(
                    q
                    for q in known
                    if abs(q[1][0] - x) <= near and abs(q[1][1] - y) <= near and q[0].id not in mine
                )
                assert board.others(x, y, mine, near) == want
                kept += len(want)
            # A point that is no proposal's position is scanned as before.
            x, y = float(rng.uniform(0, 100)), float(rng.uniform(0, 100))
            want = tuple(q for q in known if abs(q[1][0] - x) <= near and abs(q[1][1] - y) <= near)
            assert board.others(x, y, (), near) == want
    assert kept > 1000


@pytest.mark.parametrize("seed", range(3))
def test_routing_sets_on_floats_are_the_array_sets_to_the_bit(seed: int) -> None:
    rng = np.random.default_rng(400 + seed)
    seen = set()
    for trial in range(300):
        known = _proposals(rng, int(rng.integers(0, negotiation._FEW_PROPOSALS + 1)))
        pos = [p[1] for p in known]
        step = [p[2] for p in known]
        if trial % 5 == 0:  # steps of one length: every step may be the longest
            step = [(6.0 * float(np.cos(k)), 6.0 * float(np.sin(k))) for k in range(len(known))]
        rad = [p[0].radius for p in known]
        deviating = (rng.random(len(known)) < float(rng.choice([0.0, 0.1, 0.5]))).tolist()
        arrays = (
            np.array(pos, dtype=float).reshape(-1, 2),
            np.array(step, dtype=float).reshape(-1, 2),
            np.array(rad, dtype=float),
        )
        want = [s.tolist() for s in negotiation.routing_conflict_sets(*arrays, deviating)]
        assert negotiation.routing_conflict_lists(pos, step, rad, deviating) == want
        few = negotiation._few_routing_sets(pos, step, rad, deviating)
        assert few == want
        seen.update([min(len(s), 3) for s in want] or [0])
    assert seen == {0, 1, 2, 3}  # no set, sets of one (deviating alone), of two, of more


def test_routing_sets_of_data_the_sweep_cannot_vouch_for_go_the_array_way() -> None:
    pos = [(2e6, 0.0), (2e6 + 1.5, 0.0), (2e6 + 9.0, 1.0)]  # beyond the sweep's 1e6
    step = [(1.0, 0.0), (0.0, 0.0), (0.0, 0.0)]
    rad = [1.0, 1.0, 1.0]
    assert negotiation._few_routing_sets(pos, step, rad, [True, False, False]) is None
    want = negotiation.routing_conflict_sets(
        np.array(pos), np.array(step), np.array(rad), np.array([True, False, False])
    )
    got = negotiation.routing_conflict_lists(pos, step, rad, [True, False, False])
    assert got == [s.tolist() for s in want]
