"""The centralised optimum every distributed planner is measured against.

``HungarianFormation`` gives each group member a vertex so that the group's total distance
is least (``scipy.optimize.linear_sum_assignment``). ``HungarianSelection`` plans selection
and formation in one step: the group sizes come from :class:`LinearPartition` on the same
request, and one assignment of all robots to all formation slots of all tasks, honouring
capabilities, minimises the total distance. Neither negotiates, so neither has conflicts.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from scipy.optimize import linear_sum_assignment

from planners._base import PlannerBase, distance_matrix, formation_arrays
from planners.linear_partition import OBJECTIVES, LinearPartition
from sass_bt.planning.api import (
    FormationPlan,
    FormationRequest,
    Infeasible,
    Parameter,
    Point,
    SelectionPlan,
    SelectionRequest,
)


def optimal_formation_distance(positions: np.ndarray, vertices: np.ndarray) -> float:
    """Least total distance of a one-to-one assignment of ``positions`` to ``vertices``.

    Both are ``(n, 2)`` arrays; with unequal lengths every member of the shorter one is
    matched. Raises ``ValueError`` on malformed or non-finite input.
    """
    positions = np.asarray(positions, dtype=float)
    vertices = np.asarray(vertices, dtype=float)
    for name, array in (("positions", positions), ("vertices", vertices)):
        if array.ndim != 2 or array.shape[1] != 2:
            raise ValueError(f"{name} must have shape (n, 2), got {array.shape}")
        if not np.isfinite(array).all():
            raise ValueError(f"{name} must be finite")
    if len(positions) == 0 or len(vertices) == 0:
        return 0.0
    cost = distance_matrix(positions, vertices)
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].sum())


def polygon_slots(center: Point, radius: float, n: int) -> np.ndarray:
    """``n`` vertices of a regular polygon on the task circle: first North, then clockwise on
    screen (y grows downwards), vertex ``k`` at angle ``2 pi k / n``."""
    theta = 2.0 * np.pi * np.arange(n) / max(n, 1)
    return np.column_stack(
        (center[0] + radius * np.sin(theta), center[1] - radius * np.cos(theta))
    ).reshape(n, 2)


class HungarianFormation(PlannerBase):
    """Least total distance for the group (the centralised lower bound)."""

    ID: ClassVar[str] = "hungarian"
    KIND: ClassVar[str] = "formation"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        arrays = formation_arrays(request)
        if isinstance(arrays, Infeasible):
            return arrays
        positions, vertices = arrays
        _, cols = linear_sum_assignment(distance_matrix(positions, vertices))
        return FormationPlan(assignment=tuple(int(v) for v in cols), conflicts=0)


class HungarianSelection(PlannerBase):
    """Group sizes from the linear partition; members and slots from one joint assignment."""

    ID: ClassVar[str] = "hungarian-joint"
    KIND: ClassVar[str] = "selection"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = (
        Parameter(
            "objective",
            str,
            "max",
            "objective of the linear partition that fixes the group sizes ('max' or 'range')",
        ),
    )

    def _check(self) -> None:
        if self._params["objective"] not in OBJECTIVES:
            raise self._invalid("objective", f"expected one of {OBJECTIVES}")

    def plan(
        self, request: SelectionRequest, *, rng: np.random.Generator
    ) -> SelectionPlan | Infeasible:
        sizes_plan = LinearPartition(objective=self._params["objective"]).plan(request, rng=rng)
        if isinstance(sizes_plan, Infeasible):
            return sizes_plan
        robots, tasks = request.robots, request.tasks
        positions = np.array([robot.position for robot in robots], dtype=float).reshape(-1, 2)
        if not np.isfinite(positions).all():
            return Infeasible("selection request has non-finite robot positions")
        slot_task: list[int] = []
        slots: list[np.ndarray] = []
        for k, (task, group) in enumerate(zip(tasks, sizes_plan.groups, strict=True)):
            slots.append(polygon_slots(task.center, task.radius, len(group)))
            slot_task.extend([k] * len(group))
        if not slot_task:
            return sizes_plan
        slot_xy = np.concatenate(slots)
        owner = np.array(slot_task)
        capable = np.array(
            [[task.capabilities <= robot.capabilities for task in tasks] for robot in robots],
            dtype=bool,
        )[:, owner]
        distance = distance_matrix(positions, slot_xy)
        # Larger than any capability-respecting total, so the optimum avoids it when it can.
        big = (len(robots) + 1) * (float(distance.max()) + 1.0)
        if not math.isfinite(big):
            return Infeasible("selection request has coordinates too large to assign")
        rows, cols = linear_sum_assignment(np.where(capable, distance, big))
        if not capable[rows, cols].all():
            return Infeasible("no capability-respecting assignment of robots to formation slots")
        task_of = dict(zip(rows.tolist(), owner[cols].tolist(), strict=True))
        groups = tuple(
            tuple(robot.id for r, robot in enumerate(robots) if task_of.get(r) == k)
            for k in range(len(tasks))
        )
        return SelectionPlan(groups=groups, task_ids=sizes_plan.task_ids)
