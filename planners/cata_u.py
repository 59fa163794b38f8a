"""CATA_U: collision-aware utilities fed to the queue walk (the paper's baseline).

From the paper and SPEC §6, after Wu et al. 2019 (Collision-Aware Task Assignment):
robot ``i`` values vertex ``p`` at ``b = V * exp(-|p - x_i| / L)``; it tests a collision cone
against every other group member ``q`` heading to its provisional vertex ``g_q`` (relative
position ``r = x_q - x_i``, relative velocity ``(p - x_i) - (g_q - x_q)``, half-angle
``asin(min(1, (R_i + R_q) / |r|))``, only within a time horizon, robots at their goal static);
its utility is ``u = (1 - w) * b`` if any collision is predicted, else ``b``; walking the
queue (``Low_E`` order, given by the caller), each robot takes the free vertex of greatest
utility. Wu et al. auction the vertices centrally; the paper replaces the auction by the
queue walk, and so does this planner.

This reading fills in what neither source fixes:

- Provisional vertices: a robot ahead of ``i`` in the queue heads to the vertex it was
  assigned; a robot behind heads to its own best vertex by reward over all vertices (its
  nearest; ties: lowest index), taken or not.
- Velocities are per tick at the robots' common step ``request.speed``: ``v_i = speed *
  (p - x_i) / |p - x_i|`` and likewise ``v_q``; the relative velocity is ``v_i - v_q``. A
  robot within 1e-9 of its goal has velocity 0 (static), and so has ``i`` when ``p`` is
  where it stands.
- The cone: a collision is predicted when the angle between ``v_i - v_q`` and ``r`` is at
  most the half-angle and the time to closest approach, ``r . v / |v|^2`` ticks, lies in
  ``[0, horizon]``. With no relative motion (``|v| < 1e-12``) nothing is predicted;
  coincident robots (``|r| < 1e-9``) that move relative to each other collide at once.
  The straight lines are not cut at the goals; the horizon bounds how far they reach.
- Utilities are compared in log space (``log V - d / L + log(1 - w)``), which orders them
  exactly as ``u`` does but without underflow far from the task; ties go to the lowest
  vertex index. ``conflicts`` counts the robots whose best vertex over all vertices was
  already taken by a robot ahead, as for the distance matrix.

Cost: ``O(n^3)`` for a group of ``n`` (each robot tests every vertex against every member).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from planners._base import PlannerBase, distance_matrix, formation_arrays
from sass_bt.planning.api import FormationPlan, FormationRequest, Infeasible, Parameter

STATIC = 1e-9
"""A robot closer than this to its goal stands still."""


def predicts_collision(
    rel_position: np.ndarray, rel_velocity: np.ndarray, radius_sum: np.ndarray, horizon: float
) -> np.ndarray:
    """Collision-cone test, vectorised over the leading axes of ``(..., 2)`` arrays.

    ``rel_position`` is ``x_q - x_i``, ``rel_velocity`` is ``v_i - v_q`` (per tick),
    ``radius_sum`` is ``R_i + R_q``.
    """
    rx, ry = rel_position[..., 0], rel_position[..., 1]
    vx, vy = rel_velocity[..., 0], rel_velocity[..., 1]
    gap = np.hypot(rx, ry)
    speed = np.hypot(vx, vy)
    dot = rx * vx + ry * vy
    moving = speed >= 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        half_angle = np.arcsin(np.minimum(1.0, radius_sum / gap))
        angle = np.arccos(np.clip(dot / (gap * speed), -1.0, 1.0))
        closest = dot / (speed * speed)
    coincident = gap < STATIC
    inside = coincident | (angle <= half_angle)
    in_time = coincident | ((closest >= 0.0) & (closest <= horizon))
    return np.asarray(moving & inside & in_time)


def _headings(origins: np.ndarray, goals: np.ndarray, speed: float) -> np.ndarray:
    """Velocity per tick from each origin towards its goal; 0 for one already there."""
    delta = goals - origins
    length = np.hypot(delta[..., 0], delta[..., 1])[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        velocity = np.where(length < STATIC, 0.0, speed * delta / length)
    return np.asarray(velocity)


class CataUFormation(PlannerBase):
    """Reward discounted by predicted collisions, walked along the queue (Wu et al. 2019)."""

    ID: ClassVar[str] = "cata-u"
    KIND: ClassVar[str] = "formation"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = (
        Parameter("V", float, 1.0, "reward scale V of b = V * exp(-d / L), > 0"),
        Parameter(
            "L",
            float,
            None,
            "reward length scale L in pixels, > 0; None = 100 × the step length (the "
            "authors' code: 1000 px at step 10)",
        ),
        Parameter("w", float, 0.5, "utility penalty w in [0, 1] when a collision is predicted"),
        Parameter("horizon", int, 50, "collision look-ahead in ticks, >= 0"),
    )

    def _check(self) -> None:
        p = self._params
        if not (math.isfinite(p["V"]) and p["V"] > 0):
            raise self._invalid("V", "expected a finite value > 0")
        if p["L"] is not None and not (math.isfinite(p["L"]) and p["L"] > 0):
            raise self._invalid("L", "expected a finite value > 0")
        if not 0.0 <= p["w"] <= 1.0:
            raise self._invalid("w", "expected a value in [0, 1]")
        if p["horizon"] < 0:
            raise self._invalid("horizon", "expected a value >= 0")

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        arrays = formation_arrays(request)
        if isinstance(arrays, Infeasible):
            return arrays
        if not (math.isfinite(request.speed) and request.speed >= 0):
            return Infeasible(f"formation of task {request.task.id}: speed {request.speed!r}")
        positions, vertices = arrays
        n = len(positions)
        radii = np.array([robot.radius for robot in request.robots], dtype=float)
        scale = self._params["L"]
        if scale is None:
            scale = 100.0 * request.speed if request.speed > 0 else 1000.0
        log_reward = math.log(self._params["V"]) - distance_matrix(positions, vertices) / float(
            scale
        )
        w = self._params["w"]
        penalty = -np.inf if w == 1.0 else math.log1p(-w)
        goals = vertices[np.argmax(log_reward, axis=1)] if n else vertices
        taken = np.zeros(n, dtype=bool)
        assignment: list[int] = []
        conflicts = 0
        for i in range(n):
            others = np.arange(n) != i
            x_q = positions[others]
            v_q = _headings(x_q, goals[others], request.speed)
            v_i = _headings(positions[i][None, :], vertices, request.speed)
            rel_velocity = v_i[:, None, :] - v_q[None, :, :]
            rel_position = np.broadcast_to(x_q - positions[i], rel_velocity.shape)
            hit = predicts_collision(
                rel_position, rel_velocity, radii[i] + radii[others], float(self._params["horizon"])
            ).any(axis=1)
            utility = log_reward[i] + np.where(hit, penalty, 0.0)
            conflicts += bool(taken[int(np.argmax(utility))])
            free = np.where(taken, -np.inf, utility)
            if not np.isfinite(free).any():  # w = 1: every free vertex is penalised away
                free = np.where(taken, -np.inf, log_reward[i])
            vertex = int(np.argmax(free))
            taken[vertex] = True
            assignment.append(vertex)
            goals[i] = vertices[vertex]
        return FormationPlan(assignment=tuple(assignment), conflicts=conflicts)
