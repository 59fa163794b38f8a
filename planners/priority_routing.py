"""Priority stop-and-go routing with detours (SPEC §6 Routing).

The agents of one conflict set arrive in agreed priority order. Each in turn takes the first
free motion among: the straight step towards its target, then (if allowed) full-length
detours turned by growing angles on either side, else it waits. "Free" means its swept disc
keeps clear, at every instant of the tick, of the static obstacles, the committed moves outside
the set, the committed moves of the agents ahead of it, and the current discs of the agents
behind it (which may still decide to wait). Every pair is therefore checked once against
motions that will really happen, so no two robots can overlap, and since a waiting head is
just a static disc to the agents behind, a blocked head never blocks the whole set.

Two additions keep the set from locking up where the paper's plain rule does:

* the target is the goal, or, when static discs (obstacles, agents at their goal) lie on the
  straight line, the next corner of the shortest way around them (``geodesic``): a robot
  arriving late at a formation circles the robots already seated instead of pushing into the
  pocket between two of them for ever;
* right of way (``make_way``): an agent whose best motion is kept from being free only by
  agents behind it claims that motion; the agents behind keep out of the claim, and one that
  stands in it makes way (any heading, ignoring the slack, and claiming in turn what it needs:
  priority inheritance down the queue), so a higher-priority robot is never held up for ever
  by a lower one that could have moved.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from typing import Any, ClassVar

import numpy as np

from planners import _routing_shared as shared
from sass_bt.planning.api import Infeasible, Parameter, RoutingPlan, RoutingRequest

_AT_GOAL = shared.AT_GOAL
"""An agent nearer than this to its goal is there: it stands still and is not a wait."""

_TIE = 1e-9
"""End distances to the goal closer than this are a tie between the two detour sides."""

_ESCAPE_HEADINGS = 24
"""Headings, evenly spaced, that an agent making way may take (full and half step)."""


class PriorityRouting:
    """Higher priority moves first; lower priority detours around it, makes way, or waits."""

    ID: ClassVar[str] = "priority-stop-go"
    KIND: ClassVar[str] = "routing"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = (
        Parameter(
            "detour_angles",
            tuple,
            (15.0, 30.0, 45.0, 60.0, 75.0, 90.0),
            "Detour turns in degrees, tried in this order, each on both sides, when the "
            "straight step is not free.",
        ),
        Parameter(
            "detour_slack",
            float,
            None,
            "How much farther from its target a detour may end than the agent is now; "
            "None = the agent's step length.",
        ),
        Parameter(
            "allow_detours",
            bool,
            True,
            "Try detours before waiting; False gives pure stop-and-go.",
        ),
        Parameter(
            "clearance",
            float,
            1e-6,
            "Extra gap kept between discs so that rounding never produces an overlap.",
        ),
        Parameter(
            "geodesic",
            bool,
            True,
            "Steer along the shortest path around the static discs instead of straight at "
            "the goal, so that no pocket between static robots traps an agent.",
        ),
        Parameter(
            "resolution",
            float,
            None,
            "Grid spacing of the shortest-path search; None = half the agent's radius.",
        ),
        Parameter(
            "make_way",
            bool,
            True,
            "An agent standing in the straight step of a waiting higher-priority agent "
            "steps aside, and no lower agent steps into it.",
        ),
    )

    def __init__(self, **params: Any) -> None:
        shared.check_names(self.ID, params, self.PARAMETERS)
        values = {p.name: params.get(p.name, p.default) for p in self.PARAMETERS}
        self.detour_angles: tuple[float, ...] = shared.angles(
            values["detour_angles"], "detour_angles", self.ID
        )
        self.detour_slack: float | None = _length(values["detour_slack"], "detour_slack", self.ID)
        self.allow_detours: bool = _flag(values["allow_detours"], "allow_detours", self.ID)
        clearance = _length(values["clearance"], "clearance", self.ID)
        if clearance is None:
            raise TypeError(f"{self.ID}: clearance must be a number ≥ 0")
        self.clearance: float = clearance
        self.geodesic: bool = _flag(values["geodesic"], "geodesic", self.ID)
        self.resolution: float | None = _length(values["resolution"], "resolution", self.ID)
        if self.resolution == 0.0:
            raise ValueError(f"{self.ID}: resolution must be > 0")
        self.make_way: bool = _flag(values["make_way"], "make_way", self.ID)

    def __repr__(self) -> str:
        return shared.describe("PriorityRouting", self, self.PARAMETERS)

    # ----------------------------------------------------------------------- planning

    def plan(
        self, request: RoutingRequest, *, rng: np.random.Generator
    ) -> RoutingPlan | Infeasible:
        """One tick of motion for every agent of the set; ``rng`` is unused (deterministic)."""
        del rng
        agents = request.agents
        if not agents:
            return RoutingPlan(steps=(), waits=0)
        pos, goal, rad, obstacles, moving = shared.request_arrays(request)
        reach = np.array([a.step for a in agents], dtype=float)

        problem = shared.start_overlap(request, pos, rad, obstacles)
        if problem is not None:
            return Infeasible(problem)

        # One table of every disc the agents must avoid; agents' rows start static (their
        # current discs) and take their committed step once they have planned.
        offset = len(obstacles) + len(moving)
        discs = _Discs(
            pos=np.concatenate((obstacles[:, :2], moving[:, :2], pos)),
            step=np.concatenate(
                (np.zeros((len(obstacles), 2)), moving[:, 2:4], np.zeros_like(pos))
            ),
            rad=np.concatenate((obstacles[:, 2], moving[:, 4], rad)),
            reach=np.concatenate((np.zeros(len(obstacles)), np.hypot(*moving[:, 2:4].T), reach)),
            offset=offset,
            clearance=self.clearance,
        )
        # What holds still for sure this tick: the obstacles and the agents at their goal.
        arrived = np.hypot(*(goal - pos).T) < _AT_GOAL
        discs.behind(~arrived)
        static_xy = np.concatenate((obstacles[:, :2], pos[arrived]))
        static_r = np.concatenate((obstacles[:, 2], rad[arrived]))
        claims: list[tuple[np.ndarray, np.ndarray, float]] = []

        steps: list[tuple[float, float]] = []
        waits = 0
        for k in range(len(agents)):
            if arrived[k]:
                steps.append((0.0, 0.0))
                continue
            target = self._target(pos[k], goal[k], rad[k], static_xy, static_r)
            candidates = self._known_candidates(pos[k], target, goal[k], float(reach[k]))
            discs.plans(k)
            chosen, claim = self._choose(
                k, pos[k], rad[k], reach[k], target, candidates, discs, claims
            )
            if claim is not None:
                # Right of way: whoever is behind keeps out of this step, or leaves it.
                claims.append((pos[k], claim, float(rad[k])))
            if chosen is None:
                waits += 1
                steps.append((0.0, 0.0))
                continue
            discs.commit(k, chosen)
            steps.append((float(chosen[0]), float(chosen[1])))
        return RoutingPlan(steps=tuple(steps), waits=waits)

    def _target(
        self,
        position: np.ndarray,
        goal: np.ndarray,
        radius: float,
        static_xy: np.ndarray,
        static_r: np.ndarray,
    ) -> np.ndarray:
        """Where to steer: the goal, or the next corner of the way around the static discs."""
        if not self.geodesic:
            return goal
        # Every member of a set plans the whole set past the same static discs: the target
        # of one agent is asked for once per member and tick, and is remembered.
        key = (
            position.tobytes(),
            goal.tobytes(),
            float(radius),
            static_xy.tobytes(),
            static_r.tobytes(),
        )
        fields = self.__dict__.setdefault("_fields", OrderedDict())
        return self._remember(
            "_target_memo",
            key,
            lambda: shared.field_target(
                fields,
                position,
                goal,
                radius,
                static_xy,
                static_r,
                clearance=self.clearance,
                resolution=self.resolution,
            ),
        )

    def _remember(self, name: str, key: tuple, compute: Any) -> np.ndarray:
        """``compute()`` as a read-only array, kept under ``key`` in the memo ``name``.

        For pure functions of their key only; a memo is dropped whole when it is full.
        """
        memo: dict[tuple, np.ndarray] = self.__dict__.setdefault(name, {})
        hit = memo.get(key)
        if hit is None:
            if len(memo) >= _MEMO_KEPT:
                memo.clear()
            hit = np.array(compute(), dtype=float)
            hit.flags.writeable = False
            memo[key] = hit
        return hit

    def _turns(self) -> list[tuple[float, float]]:
        """Cosine and sine of each detour angle (computed once per planner)."""
        turns = self.__dict__.get("_turn_cache")
        if turns is None:
            theta = np.radians(np.asarray(self.detour_angles))
            turns = self.__dict__["_turn_cache"] = list(
                zip(np.cos(theta).tolist(), np.sin(theta).tolist(), strict=True)
            )
        return turns

    def _known_candidates(
        self, position: np.ndarray, target: np.ndarray, goal: np.ndarray, step: float
    ) -> np.ndarray:
        """:meth:`_candidates`, remembered: every member of a conflict set plans the whole
        set, so the same agent's candidates are asked for once per member and tick."""
        # By the bytes, so that -0.0 and 0.0 are told apart as the arithmetic tells them.
        key = (np.concatenate((position, target, goal)).tobytes(), step)
        return self._remember(
            "_candidates_memo", key, lambda: self._candidates(position, target, goal, step)
        )

    def _candidates(
        self, position: np.ndarray, target: np.ndarray, goal: np.ndarray, step: float
    ) -> np.ndarray:
        """The motions to try, best first: straight at the target, then detours by angle.

        Detours have the full step length and may end at most ``detour_slack`` farther from
        the target than the agent is now. Of the two sides of one angle, the one ending nearer
        the goal goes first; on a tie (always, when the target is the goal) the right-hand
        turn does, a fixed convention that makes a robot circle an obstacle one way round.
        """
        # On Python floats, the same operations in the same order as the rotation of the unit
        # vector in numpy; the end distances, compared to the bit, come from numpy's hypot
        # (C's, element by element), in one call.
        px, py = float(position[0]), float(position[1])
        dx, dy = float(target[0]) - px, float(target[1]) - py
        distance = math.hypot(dx, dy)
        if step <= 0.0 or distance < _AT_GOAL:
            return np.empty((0, 2))
        ux, uy = dx / distance, dy / distance
        length = min(step, distance)
        straight = (ux * length, uy * length)
        if not self.allow_detours or not self.detour_angles:
            return np.array([straight])
        slack = step if self.detour_slack is None else self.detour_slack
        gx, gy = float(goal[0]) - px, float(goal[1]) - py
        # Positive rotation is clockwise on a y-down screen: a right-hand turn.
        right = [(step * (ux * c - uy * s), step * (ux * s + uy * c)) for c, s in self._turns()]
        left = [(step * (ux * c - uy * -s), step * (ux * -s + uy * c)) for c, s in self._turns()]
        turned = left + right
        xs = [gx - x for x, _ in turned] + [dx - x for x, _ in turned]
        ys = [gy - y for _, y in turned] + [dy - y for _, y in turned]
        gap = np.hypot(np.array(xs), np.array(ys)).tolist()
        n = len(right)
        to_goal_left, to_goal_right = gap[:n], gap[n : 2 * n]
        to_target_left, to_target_right = gap[2 * n : 3 * n], gap[3 * n :]
        limit = distance + slack
        out = [straight]
        for i in range(n):
            sides = [(left[i], to_target_left[i]), (right[i], to_target_right[i])]
            if not to_goal_left[i] < to_goal_right[i] - _TIE:
                sides.reverse()
            out.extend(move for move, end in sides if end <= limit)
        return np.array(out)

    def _choose(
        self,
        agent: int,
        position: np.ndarray,
        radius: float,
        step: float,
        target: np.ndarray,
        candidates: np.ndarray,
        discs: _Discs,
        claims: list[tuple[np.ndarray, np.ndarray, float]],
    ) -> tuple[np.ndarray | None, np.ndarray | None]:
        """The motion this agent takes (``None`` to wait) and the step it claims, if any.

        Preference: the candidates that keep out of every claim of the agents ahead, in
        order; then, if the agent stands in a claim, the escapes (any heading) that take it
        farther from the claims, farthest first; then, still standing in one, any candidate,
        since waiting would not clear it. It takes the first of these that is free, or waits.
        It claims the first that only agents behind it, which can still make way, keep from
        being free: they will keep out of it or leave it (priority inheritance down the queue).

        Options are tested one at a time in that order, on Python floats, until the first
        free one: most agents take their first candidate, and numpy's cost per call would be
        most of a whole-matrix test of a few dozen discs.
        """
        if len(candidates) == 0:
            return None, None
        px, py = float(position[0]), float(position[1])
        if not self.make_way:
            sweep = discs.sweep(agent)
            for i, (ox, oy) in enumerate(candidates.tolist()):
                if sweep.check(ox, oy)[1]:
                    return candidates[i], None
            return None, None
        # The claims as Python floats: origin, motion and the distance a disc keeps from it.
        r = float(radius)
        held = [
            (float(o[0]), float(o[1]), float(m[0]), float(m[1]), (cr + r) + self.clearance)
            for o, m, cr in claims
        ]
        margin_now, near = _claims_near(px, py, held, float(step)) if held else (math.inf, [])
        blocking = margin_now < 0.0
        # Outside every claim, an option only asks whether it enters one, and only the
        # claims near enough can be entered; standing in one, the margins are compared.
        tested = held if blocking else near
        sweep = discs.sweep(agent)
        claim: np.ndarray | None = None
        claimed = False
        # The options in order, those in a claim left out for now: the first free of the
        # agents ahead is claimed unless it is free of everyone, and a free one is free of
        # the agents ahead too, so it is found by then. The escapes come after the
        # candidates, so they are only built when no candidate is taken.
        seen: list[tuple[np.ndarray, int, float, float, float]] = []
        for stage in range(2 if blocking else 1):
            options = candidates if stage == 0 else _escapes(position, target, step)
            for i, (ox, oy) in enumerate(options.tolist()):
                margin = _claim_margin(px + ox, py + oy, tested) if tested else math.inf
                if blocking:
                    seen.append((options, i, ox, oy, margin))
                if margin < 0.0:
                    continue
                ahead, everyone = sweep.check(ox, oy)
                if everyone:
                    return options[i], claim
                if ahead and not claimed:
                    claimed, claim = True, options[i]
            if not blocking:
                return None, claim
        # Standing in a claim: the options that take it farther out of the claims, farthest
        # first; then any candidate, since waiting would not clear it.
        away = [o for o in seen if margin_now + 1e-9 < o[4] < 0.0]
        away.sort(key=lambda o: -o[4])
        for options, i, ox, oy, _ in away:
            ahead, everyone = sweep.check(ox, oy)
            if everyone:
                return options[i], claim
            if ahead and not claimed:
                claimed, claim = True, options[i]
        for options, i, ox, oy, margin in seen[: len(candidates)]:
            if margin < 0.0 and sweep.check(ox, oy)[1]:
                return options[i], claim
        return None, claim


# --------------------------------------------------------------------------- helpers


_Row = shared.Row

_MEMO_KEPT = 1 << 14
"""Entries a planner's memo of candidates or of targets keeps before it starts afresh."""


class _Discs:
    """Every disc the agents of one request must keep clear of, with its motion this tick.

    What each agent's swept test needs of each disc that does not depend on the motions is
    computed once for the whole request: the offset between them, the distance they must
    keep, and whether any step of the agent could come near the disc's.
    """

    def __init__(
        self,
        *,
        pos: np.ndarray,
        step: np.ndarray,
        rad: np.ndarray,
        reach: np.ndarray,
        offset: int,
        clearance: float,
    ) -> None:
        self.pos, self.step, self.rad, self.offset = pos, step, rad, offset
        self.yielding = np.zeros(len(pos), dtype=bool)
        """Rows of the agents behind, not at their goal: they may still make way."""
        agents = pos[offset:]
        self.rx = agents[:, None, 0] - pos[None, :, 0]
        self.ry = agents[:, None, 1] - pos[None, :, 1]
        now = np.sqrt(self.rx * self.rx + self.ry * self.ry)
        needed = rad[None, :] + rad[offset:, None] + clearance
        self.threshold = np.minimum(needed, now)
        """Distance to keep: ``needed``, or no closer than now for discs already closer."""
        # ``reach`` bounds every row's step this tick (an agent's candidates and escapes are
        # no longer than its step): a disc beyond it, with room to spare for rounding, keeps
        # clear of every motion, so leaving it out changes no answer.
        bound = rad[None, :] + rad[offset:, None] + reach[offset:, None] + reach[None, :]
        self.near = now <= (bound + clearance) * (1.0 + 1e-6) + 1e-6
        own = np.arange(len(agents))
        self.near[own, offset + own] = False
        # The same on Python floats, agent by agent: a sweep reads a few discs at a time.
        k, j = np.nonzero(self.near)
        self._near: list[list[tuple[int, float, float, float]]] = [[] for _ in own]
        for row in zip(
            k.tolist(),
            j.tolist(),
            self.rx[k, j].tolist(),
            self.ry[k, j].tolist(),
            self.threshold[k, j].tolist(),
            strict=True,
        ):
            self._near[row[0]].append(row[1:])
        self._moves: list[list[float]] = step.tolist()
        self._later: list[bool] = [False] * len(pos)

    def behind(self, yielding: np.ndarray) -> None:
        """Mark the agents that may still make way (all but those at their goal, at first)."""
        self.yielding[self.offset :] = yielding
        self._later[self.offset :] = yielding.tolist()

    def plans(self, k: int) -> None:
        """Agent ``k`` plans now: it no longer makes way for those ahead."""
        self.yielding[self.offset + k] = False
        self._later[self.offset + k] = False

    def commit(self, k: int, step: np.ndarray) -> None:
        """Agent ``k`` takes ``step`` this tick."""
        self.step[self.offset + k] = step
        self._moves[self.offset + k] = [float(step[0]), float(step[1])]

    def sweep(self, k: int) -> _Sweep:
        """The swept-disc test of agent ``k``'s motions against the discs near it."""
        sweep = _Sweep()
        moves, later = self._moves, self._later
        for j, rx, ry, threshold in self._near[k]:
            ex, ey = moves[j]
            (sweep.behind if later[j] else sweep.ahead).append((rx, ry, ex, ey, threshold))
        return sweep


class _Sweep:
    """:func:`~planners._routing_shared.swept_clear` of one disc against a few others, one
    motion at a time, on Python floats: the same IEEE operations in the same order, so it
    answers as the numpy test does to the bit."""

    def __init__(self) -> None:
        self.ahead: list[_Row] = []
        """Discs that will move as planned or hold still: obstacles, outsiders, agents ahead."""
        self.behind: list[_Row] = []
        """Agents behind, which may still make way."""

    def check(self, dx: float, dy: float) -> tuple[bool, bool]:
        """Whether the motion ``(dx, dy)`` keeps clear of the discs that will not make way,
        and whether it keeps clear of every disc."""
        if not shared.clear_of(self.ahead, dx, dy):
            return False, False
        return True, shared.clear_of(self.behind, dx, dy)


def _claims_near(x: float, y: float, held: list[_Row], reach: float) -> tuple[float, list[_Row]]:
    """:func:`_claim_margin` at ``(x, y)``, and the claims that a disc moving at most
    ``reach`` from there could enter: a gap shrinks by no more than the distance moved, so
    every other claim keeps a gap ≥ 0 (the slack, far above any rounding, makes sure)."""
    margin = math.inf
    near: list[_Row] = []
    for row in held:
        gap = _claim_margin(x, y, [row])
        if gap < margin:
            margin = gap
        ox, oy, mx, my, _ = row
        slack = 1e-6 * (1.0 + reach + abs(x) + abs(y) + abs(ox) + abs(oy) + abs(mx) + abs(my))
        if gap <= reach + slack:
            near.append(row)
    return margin, near


def _claim_margin(x: float, y: float, held: list[_Row]) -> float:
    """How far a disc resting at ``(x, y)`` keeps out of the claimed steps (< 0: in one),
    for claims ``(origin x, origin y, motion x, motion y, distance to keep)``: on Python
    floats, the operations of ``min_distance_during_motion`` in the same order."""
    margin = math.inf
    for ox, oy, mx, my, needed in held:
        rx, ry = ox - x, oy - y
        vx, vy = mx - 0.0, my - 0.0
        speed2 = vx * vx + vy * vy
        t = -(rx * vx + ry * vy) / speed2 if speed2 > 0.0 else 0.0
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        cx, cy = rx + t * vx, ry + t * vy
        gap = math.sqrt(cx * cx + cy * cy) - needed
        if gap < margin:
            margin = gap
    return margin


_THETA = 2.0 * np.pi * np.arange(_ESCAPE_HEADINGS) / _ESCAPE_HEADINGS
_HEADINGS = np.column_stack((np.sin(_THETA), -np.cos(_THETA)))
"""Unit vectors of the headings an agent making way may take, North first, clockwise."""


def _escapes(position: np.ndarray, target: np.ndarray, step: float) -> np.ndarray:
    """Full and half steps on evenly spaced headings, nearest the target first."""
    unit = _HEADINGS
    options = np.concatenate((step * unit, 0.5 * step * unit))
    end_gap = np.hypot(*(target - position - options).T)
    return options[np.argsort(end_gap, kind="stable")]


def _flag(value: Any, name: str, owner: str) -> bool:
    if not isinstance(value, bool):
        raise TypeError(f"{owner}: {name} must be a bool, got {value!r}")
    return value


def _length(value: Any, name: str, owner: str) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"{owner}: {name} must be a number ≥ 0, got {value!r}")
    if not math.isfinite(float(value)) or float(value) < 0.0:
        raise ValueError(f"{owner}: {name} must be a finite number ≥ 0, got {value!r}")
    return float(value)
