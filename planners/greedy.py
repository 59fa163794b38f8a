"""Formation without negotiation or queue: the globally nearest robot-vertex pair goes first.

A baseline for what the priority queue buys: repeatedly the closest remaining (robot, free
vertex) pair is matched (ties: lowest robot index, then lowest vertex index). Nobody's
choice is overruled, so there are no conflicts to count.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from planners._base import PlannerBase, distance_matrix, formation_arrays
from sass_bt.planning.api import FormationPlan, FormationRequest, Infeasible, Parameter


class GreedyNearestFormation(PlannerBase):
    """Closest pair first, until every robot holds a vertex."""

    ID: ClassVar[str] = "greedy-nearest"
    KIND: ClassVar[str] = "formation"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        arrays = formation_arrays(request)
        if isinstance(arrays, Infeasible):
            return arrays
        positions, vertices = arrays
        cost = distance_matrix(positions, vertices)
        n, n_vertices = cost.shape
        robot, vertex = np.divmod(np.arange(n * n_vertices), n_vertices)
        order = np.lexsort((vertex, robot, cost.ravel()))
        assignment = np.full(n, -1, dtype=np.int64)
        vertex_free = np.ones(n_vertices, dtype=bool)
        left = n
        for pair in order:
            if left == 0:
                break
            r, v = robot[pair], vertex[pair]
            if assignment[r] < 0 and vertex_free[v]:
                assignment[r] = v
                vertex_free[v] = False
                left -= 1
        return FormationPlan(assignment=tuple(int(v) for v in assignment), conflicts=0)
