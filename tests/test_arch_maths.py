"""The pure maths behind the behaviours, tested alone: formation polygons, conflict sets,
swept-disc clearance, and the one connected-components routine."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest

from sass_bt import formation, geometry
from sass_bt.comm.graph import groups
from sass_bt.negotiation import conflict_sets, routing_conflict_sets

# ------------------------------------------------------------------ formation


def test_the_formation_circle_widens_only_when_the_discs_do_not_fit() -> None:
    assert formation.formation_radius(50.0, 4, 1.0) == 50.0
    assert formation.formation_radius(5.0, 1, 10.0) == 5.0
    wide = formation.formation_radius(5.0, 12, 2.0, gap=3.0)
    # Neighbouring vertices of the widened 12-gon are exactly (2 + gap) radii + 1 apart.
    chord = 2.0 * wide * np.sin(np.pi / 12)
    assert chord == pytest.approx(5.0 * 2.0 + 1.0)


def test_the_polygon_starts_north_and_turns_off_a_wreck() -> None:
    verts = formation.formation_vertices((0.0, 0.0), 20.0, 4, 1.0)
    # Screen coordinates (y grows downwards): North is -y, then clockwise through East.
    assert verts[0] == pytest.approx((0.0, -20.0))
    assert verts[1] == pytest.approx((20.0, 0.0))
    assert np.hypot(*verts.T) == pytest.approx(np.full(4, 20.0))
    # A dead robot standing on the North vertex: every vertex ends up clear of it.
    wreck = (0.0, -20.0)
    moved = formation.formation_vertices((0.0, 0.0), 20.0, 4, 1.0, wrecks=(wreck,))
    assert np.hypot(*(moved - wreck).T).min() >= 2.0 * 1.0 + 1.0
    assert np.hypot(*moved.T) == pytest.approx(np.full(4, 20.0))  # turned, not widened
    # Regular: all sides equal.
    sides = np.hypot(*(moved - np.roll(moved, 1, axis=0)).T)
    assert sides == pytest.approx(np.full(4, sides[0]))


# ------------------------------------------------------------------ components


@pytest.mark.parametrize("seed", range(8))
def test_groups_are_the_connected_components(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    m = int(rng.integers(0, 2 * n))
    pairs = rng.integers(0, n, size=(m, 2))
    g = nx.Graph()
    g.add_nodes_from(range(n))
    g.add_edges_from(pairs.tolist())
    want = sorted(sorted(c) for c in nx.connected_components(g))
    got = [s.tolist() for s in groups(n, pairs)]
    assert got == want  # each ascending, ordered by smallest member
    assert [s.tolist() for s in conflict_sets(n, pairs)] == [s for s in want if len(s) >= 2]


def test_groups_of_tiny_graphs() -> None:
    assert groups(0, np.empty((0, 2), dtype=int)) == []
    assert [s.tolist() for s in groups(2, [(1, 0)])] == [[0, 1]]
    assert [s.tolist() for s in groups(2, [(1, 1)])] == [[0], [1]]
    assert [s.tolist() for s in groups(3, [(2, 2)], min_size=2)] == []
    assert groups(2, [(0, 1)])[0].dtype == np.intp


def test_groups_reject_pairs_outside_the_graph() -> None:
    with pytest.raises(ValueError, match="out of range"):
        groups(3, [(0, 3)])


# ------------------------------------------------------------------ routing sets


def _proposals(
    rows: list[tuple[float, float, float, float]],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = np.array(rows, dtype=float)
    return a[:, :2], a[:, 2:], np.ones(len(a))


def test_head_on_robots_share_a_set_and_a_far_one_does_not() -> None:
    pos, step, rad = _proposals([(0, 0, 1, 0), (3, 0, -1, 0), (100, 0, 1, 0)])
    sets = routing_conflict_sets(pos, step, rad, np.zeros(3, dtype=bool))
    assert [s.tolist() for s in sets] == [[0, 1]]


def test_no_collision_and_no_deviation_means_no_set() -> None:
    pos, step, rad = _proposals([(0, 0, 1, 0), (0, 10, 1, 0)])
    assert routing_conflict_sets(pos, step, rad, np.zeros(2, dtype=bool)) == []


def test_a_deviating_robot_plans_with_everyone_it_could_reach() -> None:
    # Robot 0 will not step straight (blocked by a static disc); robot 1 is within one
    # tick's reach of it, robot 2 is not, robot 3 deviates alone.
    pos, step, rad = _proposals([(0, 0, 1, 0), (0, 3.5, 1, 0), (50, 0, 1, 0), (200, 0, 1, 0)])
    deviating = np.array([True, False, False, True])
    sets = routing_conflict_sets(pos, step, rad, deviating)
    assert [s.tolist() for s in sets] == [[0, 1], [3]]


# ------------------------------------------------------------------ swept discs


def test_a_step_is_blocked_by_a_static_disc_on_its_way() -> None:
    assert geometry.step_is_clear((0.0, 0.0), (4.0, 0.0), 1.0)
    assert not geometry.step_is_clear((0.0, 0.0), (4.0, 0.0), 1.0, obstacles=[(3.0, 1.5, 1.0)])
    assert geometry.step_is_clear((0.0, 0.0), (4.0, 0.0), 1.0, obstacles=[(3.0, 2.5, 1.0)])


def test_a_step_is_blocked_by_a_crossing_move_not_by_a_parallel_one() -> None:
    # The other disc crosses the path at the same time: they meet half-way.
    assert not geometry.step_is_clear(
        (0.0, 0.0), (4.0, 0.0), 1.0, positions=[(2.0, -2.0)], steps=[(0.0, 4.0)], radii=[1.0]
    )
    # The same start, moving along beside it: never closer than 2.5 > 1 + 1.
    assert geometry.step_is_clear(
        (0.0, 0.0), (4.0, 0.0), 1.0, positions=[(0.0, 2.5)], steps=[(4.0, 0.0)], radii=[1.0]
    )
