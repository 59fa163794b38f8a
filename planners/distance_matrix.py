"""Formation by the paper's teaming-need utility cost, walked along the agreed queue.

Every group member holds the same distance matrix ``D[k, v]`` (robot ``k`` to vertex ``v``);
walking the priority queue, each robot takes its nearest free vertex (ties: the lowest vertex
index). A robot whose nearest vertex overall was already taken by a robot ahead of it counts
one conflict.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from planners._base import PlannerBase, distance_matrix, formation_arrays
from sass_bt.planning.api import FormationPlan, FormationRequest, Infeasible, Parameter


def queue_walk(cost: np.ndarray) -> FormationPlan:
    """Rows in queue order each take their cheapest free column (ties: lowest index).

    ``conflicts`` counts the rows whose cheapest column overall was already taken.
    """
    n = cost.shape[0]
    taken = np.zeros(cost.shape[1], dtype=bool)
    first_choice = np.argmin(cost, axis=1) if n else np.zeros(0, dtype=np.int64)
    assignment: list[int] = []
    conflicts = 0
    for k in range(n):
        conflicts += bool(taken[first_choice[k]])
        vertex = int(np.argmin(np.where(taken, np.inf, cost[k])))
        taken[vertex] = True
        assignment.append(vertex)
    return FormationPlan(assignment=tuple(assignment), conflicts=conflicts)


class DistanceMatrixFormation(PlannerBase):
    """Nearest free vertex in priority-queue order (the paper's formation planner)."""

    ID: ClassVar[str] = "distance-matrix"
    KIND: ClassVar[str] = "formation"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        arrays = formation_arrays(request)
        if isinstance(arrays, Infeasible):
            return arrays
        positions, vertices = arrays
        return queue_walk(distance_matrix(positions, vertices))
