"""The authors' routing: stop and go by priority, one mover per conflict set.

The agents of one conflict set arrive in agreed priority order. Only the first agent that has
not arrived moves; every other agent holds still (and pays the idle rate). The mover heads for
its goal and, when the closest other member of its set lies inside its collision cone, turns
away from it as the authors' code does: with ``d`` the distance to that member, ``θ =
atan(2R / (d − 2R))`` the cone's half-angle and ``θ₁`` the angle between the heading and the
member, the new heading is ``heading + (θ − θ₁) + 10° + 7 rad``. The heading returns to the
goal after each move (the next request starts from the goal direction again).

The authors' robots took that step without looking; two discs here must never overlap, so
two rules, each counted in the plan, keep the set from stalling where the plain rule would:

* ``fallbacks``: when the turned step would touch a disc, the mover tries the straight step
  toward its goal (or, when static discs lie on that line, toward the next corner of the
  shortest way around them), then full steps turned by growing angles on either side;
* ``passes``: when none of these is free, the mover passes the turn to the next agent of the
  queue, as an agent already at its goal does in the authors' code.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, NamedTuple

import numpy as np

from planners import _routing_shared as shared
from sass_bt.planning.api import Infeasible, Parameter, RoutingPlan, RoutingRequest

_AT_GOAL = shared.AT_GOAL
"""An agent nearer than this to its goal is there: it passes the turn."""


class _Mover(NamedTuple):
    """The agent whose turn it is, and the request's arrays its options are made of."""

    k: int
    pos: np.ndarray
    goal: np.ndarray
    rad: np.ndarray
    step: float
    obstacles: np.ndarray


class PaperStopGo:
    """The authors' stop-and-go: the queue's first agent moves, turning away; the rest wait."""

    ID: ClassVar[str] = "paper-stop-go"
    KIND: ClassVar[str] = "routing"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = (
        Parameter(
            "turn_degrees",
            float,
            10.0,
            "Extra turn in degrees beyond the collision cone (the authors' 10°).",
        ),
        Parameter(
            "turn_radians",
            float,
            7.0,
            "Further turn in radians added by the authors' code (7 rad, about 41° mod 2π).",
        ),
        Parameter(
            "fallback_angles",
            tuple,
            (15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 120.0, 150.0, 180.0),
            "Turns in degrees, each on both sides, tried when neither the turned nor the "
            "straight step is free; () disables them.",
        ),
        Parameter(
            "geodesic",
            bool,
            True,
            "The straight fallback steers for the next corner of the shortest way around "
            "the static discs instead of straight at the goal.",
        ),
        Parameter(
            "clearance",
            float,
            1e-6,
            "Extra gap kept between discs so that rounding never produces an overlap.",
        ),
    )

    def __init__(self, **params: Any) -> None:
        shared.check_names(self.ID, params, self.PARAMETERS)
        values = {p.name: params.get(p.name, p.default) for p in self.PARAMETERS}
        self.turn_degrees: float = shared.number(values["turn_degrees"], "turn_degrees", self.ID)
        self.turn_radians: float = shared.number(values["turn_radians"], "turn_radians", self.ID)
        self.fallback_angles: tuple[float, ...] = shared.angles(
            values["fallback_angles"], "fallback_angles", self.ID
        )
        if not isinstance(values["geodesic"], bool):
            raise TypeError(f"{self.ID}: geodesic must be a bool, got {values['geodesic']!r}")
        self.geodesic: bool = values["geodesic"]
        clearance = shared.number(values["clearance"], "clearance", self.ID)
        if clearance < 0.0:
            raise ValueError(f"{self.ID}: clearance must be ≥ 0, got {clearance!r}")
        self.clearance: float = clearance

    def __repr__(self) -> str:
        return shared.describe("PaperStopGo", self, self.PARAMETERS)

    # ----------------------------------------------------------------------- planning

    def plan(
        self, request: RoutingRequest, *, rng: np.random.Generator
    ) -> RoutingPlan | Infeasible:
        """One tick: one mover for the set, everyone else waits; ``rng`` is unused."""
        del rng
        agents = request.agents
        if not agents:
            return RoutingPlan(steps=(), waits=0)
        pos, goal, rad, obstacles, moving = shared.request_arrays(request)
        problem = shared.start_overlap(request, pos, rad, obstacles)
        if problem is not None:
            return Infeasible(problem)
        arrived = np.hypot(*(goal - pos).T) < _AT_GOAL
        steps = [(0.0, 0.0)] * len(agents)
        fallbacks = passes = 0
        for k in range(len(agents)):
            if arrived[k]:
                continue  # already there: it passes the turn
            chosen = self._choose(_Mover(k, pos, goal, rad, agents[k].step, obstacles), moving)
            if chosen is None:
                passes += 1
                continue
            fallbacks += int(chosen[0] > 0)
            steps[k] = chosen[1]
            break
        waits = sum(1 for k in range(len(agents)) if not arrived[k] and steps[k] == (0.0, 0.0))
        return RoutingPlan(steps=tuple(steps), waits=waits, passes=passes, fallbacks=fallbacks)

    def _choose(self, mover: _Mover, moving: np.ndarray) -> tuple[int, tuple[float, float]] | None:
        """The mover's first free option, as (its place in :meth:`_options`, its step), or
        ``None``.

        The options are tried in order, and those steering for the next corner around the
        static discs (a grid search each) are worked out only when the turned and the
        straight step are both blocked: the answer is the one of testing every option.
        """
        rows = self._rows(mover, moving)
        head = self._head_options(mover)
        for i, (dx, dy) in enumerate(head):
            if shared.clear_of(rows, dx, dy):
                return i, (dx, dy)
        tail = self._tail_options(mover)
        for i, (dx, dy) in enumerate(tail, start=len(head)):
            if shared.clear_of(rows, dx, dy):
                return i, (dx, dy)
        return None

    def _options(self, mover: _Mover) -> np.ndarray:
        """The mover's steps, best first: the authors' (turned) step, then the fallbacks."""
        head, tail = self._head_options(mover), self._tail_options(mover)
        return np.array(head + tail, dtype=float).reshape(-1, 2)

    def _head_options(self, mover: _Mover) -> list[tuple[float, float]]:
        """The authors' step (turned away from the closest other member when that one lies
        in its collision cone), then, if it was turned, the straight step."""
        k, pos, goal, rad, step, obstacles = mover
        here = pos[k]
        to_goal = goal[k] - here
        distance = math.hypot(float(to_goal[0]), float(to_goal[1]))
        heading = math.atan2(float(to_goal[1]), float(to_goal[0]))
        straight = to_goal / distance * min(step, distance)
        # The closest other member of the set (agents and the static discs handed along).
        others = np.concatenate((pos[:k], pos[k + 1 :], obstacles[:, :2]))
        turned = False
        first = straight
        if len(others):
            rel = others - here
            gaps = np.hypot(rel[:, 0], rel[:, 1])
            near = int(np.argmin(gaps))
            d = float(gaps[near])
            two_r = 2.0 * float(rad[k])
            theta = math.pi / 2.0 if d <= two_r else math.atan(two_r / (d - two_r))
            cosine = float(np.dot(rel[near], to_goal)) / (d * distance) if d > 0 else 1.0
            theta1 = math.acos(max(-1.0, min(1.0, cosine)))
            if theta1 < theta:
                angle = heading + (theta - theta1) + math.radians(self.turn_degrees)
                angle += self.turn_radians
                first = (step * math.cos(angle), step * math.sin(angle))
                turned = True
        options = [(float(first[0]), float(first[1]))]
        if turned:
            options.append((float(straight[0]), float(straight[1])))
        return options

    def _tail_options(self, mover: _Mover) -> list[tuple[float, float]]:
        """The fallbacks: the full step toward the goal or the next corner around the
        static discs, then full steps turned by growing angles on either side of it."""
        k, pos, goal, rad, step, obstacles = mover
        here = pos[k]
        target = self._target(here, goal[k], float(rad[k]), pos, k, obstacles)
        delta = target - here
        span = math.hypot(float(delta[0]), float(delta[1]))
        options: list[tuple[float, float]] = []
        if span > _AT_GOAL:
            unit = delta / span
            toward = unit * min(step, span)
            options.append((float(toward[0]), float(toward[1])))
            base = math.atan2(float(unit[1]), float(unit[0]))
            for angle in self.fallback_angles:
                for side in (1.0, -1.0):
                    a = base + side * math.radians(angle)
                    options.append((step * math.cos(a), step * math.sin(a)))
        return options

    def _target(
        self,
        here: np.ndarray,
        goal: np.ndarray,
        radius: float,
        pos: np.ndarray,
        k: int,
        obstacles: np.ndarray,
    ) -> np.ndarray:
        """The goal, or the next corner of the shortest way around the static discs."""
        if not self.geodesic:
            return goal
        return shared.geodesic_target(
            here,
            goal,
            radius,
            obstacles[:, :2],
            obstacles[:, 2],
            clearance=self.clearance,
            resolution=None,
        )

    def _rows(self, mover: _Mover, moving: np.ndarray) -> list[shared.Row]:
        """What the mover's swept test needs of every other disc, for
        :func:`~planners._routing_shared.clear_of`.

        The other agents hold still; obstacles are static; committed moves move. Options
        are tested one at a time on Python floats (a set holds a few discs; most first
        options are free), as :func:`~planners._routing_shared.swept_clear` would, to the bit.
        """
        k, pos, _, rad, _, obstacles = mover
        others = [
            (x, y, 0.0, 0.0, r)
            for j, ((x, y), r) in enumerate(zip(pos.tolist(), rad.tolist(), strict=True))
            if j != k
        ]
        others += [(x, y, 0.0, 0.0, r) for x, y, r in obstacles.tolist()]
        others += [tuple(m) for m in moving.tolist()]
        here = (float(pos[k, 0]), float(pos[k, 1]))
        return shared.swept_rows(here, float(rad[k]), others, self.clearance)
