"""The routing planners' fast paths plan exactly as the whole-matrix numpy code they replace."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from planners import _routing_shared as shared
from planners import priority_routing
from planners.paper_routing import PaperStopGo
from planners.priority_routing import PriorityRouting
from sass_bt import geometry
from sass_bt.planning.api import RouteAgent, RoutingRequest


class _WholeMatrix(PriorityRouting):
    """:class:`PriorityRouting` as first written: its candidates built in numpy, every option
    tested against every disc near it in one numpy test, the claims' margins of every option
    at once."""

    def _candidates(self, position, target, goal, step):  # type: ignore[no-untyped-def]
        return _numpy_candidates(self, position, target, goal, step)

    def _choose(self, agent, position, radius, step, target, candidates, discs, claims):  # type: ignore[no-untyped-def]
        if len(candidates) == 0:
            return None, None
        row = discs.offset + agent
        if not self.make_way:
            free, _ = _free_both(discs, row, position, radius, candidates, self.clearance)
            hits = np.flatnonzero(free)
            return (candidates[hits[0]] if len(hits) else None), None
        if claims:
            ends = position[None, :]
            margin_now = float(_margins(ends, radius, claims, self.clearance)[0])
        else:
            margin_now = math.inf
        blocking = margin_now < 0.0
        escapes = (
            priority_routing._escapes(position, target, step) if blocking else np.empty((0, 2))
        )
        options = np.concatenate((candidates, escapes))
        margin = (
            _margins(position + options, radius, claims, self.clearance)
            if claims
            else np.full(len(options), math.inf)
        )
        order = [np.flatnonzero(margin >= 0.0)]
        if blocking:
            away = np.flatnonzero((margin < 0.0) & (margin > margin_now + 1e-9))
            order.append(away[np.argsort(-margin[away], kind="stable")])
        preferred = np.concatenate(order)
        free, free_ahead = _free_both(discs, row, position, radius, options, self.clearance)
        best = preferred[free_ahead[preferred]]
        claim = options[best[0]] if len(best) and not free[best[0]] else None
        if blocking:
            preferred = np.concatenate((preferred, np.flatnonzero(margin[: len(candidates)] < 0)))
        hits = preferred[free[preferred]]
        return (options[hits[0]] if len(hits) else None), claim


def _numpy_candidates(planner, position, target, goal, step):  # type: ignore[no-untyped-def]
    """:meth:`PriorityRouting._candidates` as first written, in numpy."""
    delta = target - position
    distance = math.hypot(float(delta[0]), float(delta[1]))
    if step <= 0.0 or distance < 1e-9:
        return np.empty((0, 2))
    unit = delta / distance
    straight = unit * min(step, distance)
    if not planner.allow_detours or not planner.detour_angles:
        return straight[None, :]
    slack = step if planner.detour_slack is None else planner.detour_slack
    theta = np.radians(np.asarray(planner.detour_angles))
    cos, sin = np.cos(theta), np.sin(theta)

    def rotate(sin):  # type: ignore[no-untyped-def]
        return np.column_stack((unit[0] * cos - unit[1] * sin, unit[0] * sin + unit[1] * cos))

    right, left = step * rotate(sin), step * rotate(-sin)
    to_goal = goal - position
    left_first = np.hypot(*(to_goal - left).T) < np.hypot(*(to_goal - right).T) - 1e-9
    first = np.where(left_first[:, None], left, right)
    second = np.where(left_first[:, None], right, left)
    detours = np.stack((first, second), axis=1).reshape(-1, 2)
    keep = np.hypot(*(delta - detours).T) <= distance + slack
    return np.concatenate((straight[None, :], detours[keep]))


def _margins(ends, radius, claims, clearance):  # type: ignore[no-untyped-def]
    origin = np.array([c[0] for c in claims])
    motion = np.array([c[1] for c in claims])
    needed = np.array([c[2] for c in claims]) + radius + clearance
    gap = geometry.min_distance_during_motion(
        origin[None, :, :], motion[None, :, :], ends[:, None, :], np.zeros(2)
    )
    return np.min(np.asarray(gap) - needed[None, :], axis=1)


def _free_both(discs, row, position, radius, options, clearance):  # type: ignore[no-untyped-def]
    reach = float(np.hypot(*options.T).max())
    gap = discs.pos - position
    moves = np.hypot(*discs.step.T)
    near = np.hypot(*gap.T) <= (discs.rad + radius + reach + moves + clearance) * 1.001 + 1e-6
    near[row] = False
    if not near.any():
        every = np.ones(len(options), dtype=bool)
        return every, every.copy()
    clear = shared.swept_clear(
        position, radius, options, discs.pos[near], discs.step[near], discs.rad[near], clearance
    )
    ahead = ~discs.yielding[near]
    return np.all(clear, axis=1), np.all(clear[:, ahead], axis=1)


def _crowd(seed: int) -> RoutingRequest:
    """A tight crowd whose goals lie across it (robots must pass, claim and make way),
    with standing obstacles and committed moves of outsiders."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 12))
    discs: list[tuple[float, float, float]] = []
    while len(discs) < n + 6:
        x, y = rng.uniform(0.0, 90.0, 2)
        r = float(rng.choice([5.0, 8.0, 10.0]))
        if all(math.hypot(x - a, y - b) >= r + c + 0.5 for a, b, c in discs):
            discs.append((float(x), float(y), r))
    agents = tuple(
        RouteAgent(
            id=k,
            position=(x, y),
            goal=(90.0 - x, 90.0 - y) if rng.random() < 0.9 else (x, y),
            radius=r,
            step=float(rng.choice([3.0, 10.0])),
        )
        for k, (x, y, r) in enumerate(discs[:n])
    )
    obstacles = tuple(discs[n : n + 3])
    moving = tuple(
        (x, y, float(rng.normal() * 4), float(rng.normal() * 4), r) for x, y, r in discs[n + 3 :]
    )
    return RoutingRequest(agents=agents, obstacles=obstacles, moving=moving)


def _plans_alike(fast: Any, slow: Any) -> list[Any]:
    """The reference's plans of 300 random crowds, each asserted equal to the fast planner's
    to the bit (repr tells -0.0 from 0.0)."""
    rng = np.random.default_rng(0)
    plans = []
    for seed in range(300):
        request = _crowd(seed)
        want = slow.plan(request, rng=rng)
        assert repr(fast.plan(request, rng=rng)) == repr(want), seed
        plans.append(want)
    return plans


@pytest.mark.parametrize(
    "params",
    [
        {},
        {"make_way": False},
        {"allow_detours": False},
        {"geodesic": False},
        {"detour_slack": 0.0, "detour_angles": (20.0, 90.0, 170.0)},
    ],
    ids=["default", "no-make-way", "no-detours", "no-geodesic", "no-slack"],
)
def test_priority_routing_plans_as_the_whole_matrix_test(params: dict) -> None:
    plans = _plans_alike(PriorityRouting(**params), _WholeMatrix(**params))
    moved = sum(1 for p in plans for s in getattr(p, "steps", ()) if s != (0.0, 0.0))
    waited = sum(getattr(p, "waits", 0) for p in plans)
    assert moved > 100 and waited > 20  # both outcomes were exercised


@pytest.mark.parametrize("seed", range(3))
def test_a_disc_left_out_of_an_agents_sweep_is_clear_of_every_motion(seed: int) -> None:
    # Discs are placed around the cut-off (radii plus both reaches), where rounding matters.
    rng = np.random.default_rng(seed)
    clearance = 1e-6
    n_obs, n_mov, n_agents = 40, 40, 12
    rows = n_obs + n_mov + n_agents
    rad = rng.choice([5.0, 10.0], size=rows)
    reach = np.concatenate(
        (np.zeros(n_obs), rng.uniform(0.0, 10.0, n_mov), rng.choice([3.0, 10.0], n_agents))
    )
    agents = rng.uniform(0.0, 1000.0, size=(n_agents, 2))
    host = rng.integers(0, n_agents, size=rows)
    cut = rad + rad[n_obs + n_mov + host] + reach + reach[n_obs + n_mov + host] + clearance
    angle = rng.uniform(0.0, 2.0 * np.pi, rows)
    spread = cut * (1.0 + rng.choice([-1e-3, 0.0, 1e-12, 1e-9, 1e-3], size=rows))
    pos = agents[host] + spread[:, None] * np.column_stack((np.cos(angle), np.sin(angle)))
    pos[n_obs + n_mov :] = agents
    heading = rng.uniform(0.0, 2.0 * np.pi, rows)
    step = reach[:, None] * np.column_stack((np.cos(heading), np.sin(heading)))
    step[n_obs + n_mov :] = 0.0
    discs = priority_routing._Discs(
        pos=pos,
        step=step,
        rad=rad,
        reach=reach,
        offset=n_obs + n_mov,
        clearance=clearance,
    )
    left_out = 0
    for k in range(n_agents):
        here, r = agents[k], rad[n_obs + n_mov + k]
        # Every motion up to the agent's step, every later step of an agent behind.
        motions = reach[n_obs + n_mov + k] * np.column_stack(
            (np.cos(np.linspace(0, 2 * np.pi, 73)), np.sin(np.linspace(0, 2 * np.pi, 73)))
        )
        for j in np.flatnonzero(~discs.near[k]):
            if j == n_obs + n_mov + k:
                continue
            left_out += 1
            moves = [step[j]] if j < n_obs + n_mov else list(motions * reach[j] / 10.0)
            for move in moves:
                clear = shared.swept_clear(
                    here,
                    r,
                    motions,
                    pos[j][None, :],
                    np.asarray(move)[None, :],
                    rad[j : j + 1],
                    clearance,
                )
                assert clear.all(), (k, j)
    assert left_out > 100 and discs.near.sum() > 30  # both sides of the cut-off were tried


@pytest.mark.parametrize("seed", range(4))
def test_overlaps_of_a_few_discs_answers_as_the_kd_tree_search(seed: int) -> None:
    # Pairs at the limit, a hair either side of it, touching, and far apart.
    rng = np.random.default_rng(seed)
    found = 0
    for _ in range(400):
        n = int(rng.integers(2, 30))
        rad = rng.choice([5.0, 10.0], size=n)
        pos = rng.uniform(0.0, 3000.0, size=(n, 2))
        for _ in range(int(rng.integers(0, 4))):
            i, j = rng.choice(n, size=2, replace=False)
            gap = (rad[i] + rad[j] - 1e-9) * (1.0 + rng.choice([-1e-9, -1e-15, 0.0, 1e-15, 1e-9]))
            angle = rng.uniform(0.0, 2.0 * np.pi)
            pos[j] = pos[i] + gap * np.array([math.cos(angle), math.sin(angle)])
        want = geometry._candidate_pairs(pos, 2.0 * float(rad.max()))
        gap = pos[want[:, 0]] - pos[want[:, 1]]
        close = np.sqrt(np.einsum("ij,ij->i", gap, gap)) < rad[want[:, 0]] + rad[want[:, 1]] - 1e-9
        want = want[close]
        got = geometry.overlaps(pos, rad)
        assert got.dtype == want.dtype and np.array_equal(got, want)
        found += len(want) > 0
    assert found > 20  # overlapping pairs were among them


class _PaperWholeMatrix(PaperStopGo):
    """:class:`PaperStopGo` working out every option first and testing them all against
    every other disc in one numpy test, as first written."""

    def _choose(self, mover, moving):  # type: ignore[no-untyped-def]
        options = self._options(mover)
        k, pos, _, rad, _, obstacles = mover
        others = np.delete(np.arange(len(pos)), k)
        other_pos = np.concatenate((pos[others], obstacles[:, :2], moving[:, :2]))
        other_step = np.concatenate((np.zeros((len(others) + len(obstacles), 2)), moving[:, 2:4]))
        other_rad = np.concatenate((rad[others], obstacles[:, 2], moving[:, 4]))
        if len(other_pos) == 0:
            return 0, (float(options[0, 0]), float(options[0, 1]))
        clear = shared.swept_clear(
            pos[k], float(rad[k]), options, other_pos, other_step, other_rad, self.clearance
        )
        hits = np.flatnonzero(np.all(clear, axis=1))
        if not len(hits):
            return None
        i = int(hits[0])
        return i, (float(options[i, 0]), float(options[i, 1]))


@pytest.mark.parametrize(
    "params",
    [{}, {"fallback_angles": ()}, {"geodesic": False, "turn_radians": 0.0}],
    ids=["default", "no-fallbacks", "no-geodesic"],
)
def test_paper_stop_go_plans_as_the_whole_matrix_test(params: dict) -> None:
    plans = _plans_alike(PaperStopGo(**params), _PaperWholeMatrix(**params))
    passes = sum(getattr(p, "passes", 0) for p in plans)
    fallbacks = sum(getattr(p, "fallbacks", 0) for p in plans)
    assert passes > 0 and fallbacks > 10  # blocked movers and fallbacks were exercised


class _CountingPaper(PaperStopGo):
    """:class:`PaperStopGo` counting its corner searches (one per ``_tail_options``)."""

    searches = 0

    def _tail_options(self, *args: Any) -> list[tuple[float, float]]:
        type(self).searches += 1
        return super()._tail_options(*args)


def test_paper_stop_go_searches_for_a_corner_only_when_its_first_steps_are_blocked() -> None:
    plans = _plans_alike(_CountingPaper(), _PaperWholeMatrix())
    movers = sum(1 for p in plans for s in getattr(p, "steps", ()) if s != (0.0, 0.0))
    fallbacks = sum(getattr(p, "fallbacks", 0) for p in plans)
    # Every mover but those that fell back past their first steps, and every pass, skipped
    # the search the reference ran for each of them.
    assert 0 < _CountingPaper.searches < movers
    assert fallbacks > 0


@pytest.mark.parametrize("seed", range(4))
def test_clearly_off_segment_is_only_said_of_discs_the_exact_test_finds_off(seed: int) -> None:
    # Discs at their limit from the segment, a hair either side of it, and far off it.
    rng = np.random.default_rng(seed)
    said = 0
    for _ in range(2000):
        a, b = rng.uniform(0.0, 3000.0, size=(2, 2))
        b = a + (b - a) * rng.choice([0.0, 1e-3, 1.0])
        k = int(rng.integers(1, 8))
        t = rng.uniform(-0.2, 1.2, size=k)
        normal = rng.normal(size=(k, 2))
        normal /= np.hypot(*normal.T)[:, None]
        foot = a + np.clip(t, 0.0, 1.0)[:, None] * (b - a)
        limits = rng.choice([15.0, 20.0], size=k)
        off = limits * (1.0 + rng.choice([-1e-9, -1e-15, 0.0, 1e-15, 1e-9, 0.5], size=k))
        centers = foot + off[:, None] * normal
        if geometry.clearly_off_segment(a, b, centers, limits):
            said += 1
            assert np.all(geometry.segment_distances(a, b, centers)[0] >= limits)
    assert said > 30  # the quick answer was given


@pytest.mark.parametrize("seed", range(3))
def test_clearly_off_obstacles_is_only_said_where_the_numpy_test_finds_no_overlap(
    seed: int,
) -> None:
    # Agents at their limit from an obstacle, a hair either side of it, and far off.
    rng = np.random.default_rng(seed)
    said = hits = 0
    for _ in range(2000):
        n, m = int(rng.integers(1, 4)), int(rng.integers(1, 6))
        pos = rng.uniform(0.0, 3000.0, size=(n, 2))
        rad = rng.choice([5.0, 10.0], size=n)
        obstacles = np.column_stack(
            (rng.uniform(0.0, 3000.0, size=(m, 2)), rng.choice([10.0, 20.0], size=m))
        )
        for _ in range(int(rng.integers(0, 3))):
            i, j = int(rng.integers(n)), int(rng.integers(m))
            limit = rad[i] + obstacles[j, 2] - shared.OVERLAP_TOL
            gap = limit * (1.0 + rng.choice([-1e-9, -1e-15, 0.0, 1e-15, 1e-9, 1e-3]))
            angle = rng.uniform(0.0, 2.0 * np.pi)
            pos[i] = obstacles[j, :2] + gap * np.array([math.cos(angle), math.sin(angle)])
        gap = pos[:, None, :] - obstacles[None, :, :2]
        distance = np.sqrt(np.einsum("ijk,ijk->ij", gap, gap))
        hit = bool((distance < rad[:, None] + obstacles[None, :, 2] - shared.OVERLAP_TOL).any())
        clear = shared._clearly_off_obstacles(pos.tolist(), rad.tolist(), obstacles.tolist())
        assert not (clear and hit)
        said += clear
        hits += hit
    assert said > 500 and hits > 100  # both answers were exercised
