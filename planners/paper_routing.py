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
from typing import Any, ClassVar

import numpy as np

from planners import _routing_shared as shared
from sass_bt.planning.api import Infeasible, Parameter, RoutingPlan, RoutingRequest

_AT_GOAL = shared.AT_GOAL
"""An agent nearer than this to its goal is there: it passes the turn."""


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
            options = self._options(k, pos, goal, rad, agents[k].step, obstacles)
            free = self._free(k, pos, rad, options, obstacles, moving)
            hits = np.flatnonzero(free)
            if len(hits) == 0:
                passes += 1
                continue
            first = int(hits[0])
            fallbacks += int(first > 0)
            steps[k] = (float(options[first, 0]), float(options[first, 1]))
            break
        waits = sum(1 for k in range(len(agents)) if not arrived[k] and steps[k] == (0.0, 0.0))
        return RoutingPlan(steps=tuple(steps), waits=waits, passes=passes, fallbacks=fallbacks)

    def _options(
        self,
        k: int,
        pos: np.ndarray,
        goal: np.ndarray,
        rad: np.ndarray,
        step: float,
        obstacles: np.ndarray,
    ) -> np.ndarray:
        """The mover's steps, best first: the authors' (turned) step, then the fallbacks."""
        here = pos[k]
        to_goal = goal[k] - here
        distance = math.hypot(float(to_goal[0]), float(to_goal[1]))
        heading = math.atan2(float(to_goal[1]), float(to_goal[0]))
        straight = to_goal / distance * min(step, distance)
        # The closest other member of the set (agents and the static discs handed along).
        others = np.concatenate((np.delete(pos, k, axis=0), obstacles[:, :2]))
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
                first = step * np.array([math.cos(angle), math.sin(angle)])
                turned = True
        options = [first]
        if turned:
            options.append(straight)
        target = self._target(here, goal[k], float(rad[k]), pos, k, obstacles)
        delta = target - here
        span = math.hypot(float(delta[0]), float(delta[1]))
        if span > _AT_GOAL:
            unit = delta / span
            options.append(unit * min(step, span))
            base = math.atan2(float(unit[1]), float(unit[0]))
            for angle in self.fallback_angles:
                for side in (1.0, -1.0):
                    a = base + side * math.radians(angle)
                    options.append(step * np.array([math.cos(a), math.sin(a)]))
        return np.array(options, dtype=float)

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

    def _free(
        self,
        k: int,
        pos: np.ndarray,
        rad: np.ndarray,
        options: np.ndarray,
        obstacles: np.ndarray,
        moving: np.ndarray,
    ) -> np.ndarray:
        """For each option: does the mover's swept disc keep clear of every other disc?

        The other agents hold still; obstacles are static; committed moves move.
        """
        others = np.delete(np.arange(len(pos)), k)
        other_pos = np.concatenate((pos[others], obstacles[:, :2], moving[:, :2]))
        other_step = np.concatenate((np.zeros((len(others) + len(obstacles), 2)), moving[:, 2:4]))
        other_rad = np.concatenate((rad[others], obstacles[:, 2], moving[:, 4]))
        if len(other_pos) == 0:
            return np.ones(len(options), dtype=bool)
        clear = shared.swept_clear(
            pos[k], float(rad[k]), options, other_pos, other_step, other_rad, self.clearance
        )
        return np.all(clear, axis=1)
