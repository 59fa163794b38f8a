"""Invariant checks shared by the simulation tests."""

from __future__ import annotations

import numpy as np

from sass_bt import geometry
from sass_bt.sim.simulation import RunResult


def assert_no_overlap(result: RunResult, tol: float = 1e-6) -> None:
    """No two live discs touch at any instant of any tick (swept motion checked)."""
    pos = result.trace.position_array()
    alive = np.array(result.trace.alive)
    radius = result.scenario.radius
    start = np.concatenate([result.scenario.positions[None], pos[:-1]])
    for t in range(len(pos)):
        live = np.flatnonzero(alive[t])
        p0, step = start[t][live], pos[t][live] - start[t][live]
        pairs = geometry.potential_conflicts(p0, step, radius[live], margin=-tol)
        assert len(pairs) == 0, f"tick {t}: robots {live[pairs[0]] + 1} touch"


def assert_books_balance(result: RunResult) -> None:
    s = result.summary
    per = s["energy"]["per_robot"]
    initial = np.array(s["battery"]["initial"])
    final = np.array(s["battery"]["final"])
    books = ("moving", "idle", "held", "performing", "communication")
    spent = np.sum([np.array(per[b]) for b in books], axis=0)
    charged = np.array(per["charged"])
    np.testing.assert_allclose(initial - final + charged, spent, rtol=0, atol=1e-9)


def assert_formations_valid(result: RunResult) -> None:
    """Each formation: a regular polygon around the task, one robot per vertex."""
    tasks = {t.id: t for t in result.scenario.tasks}
    assert result.summary["formations"], "no formation was ever executed"
    for f in result.summary["formations"]:
        task = tasks[f["task"]]
        goals = np.array(f["goals"])
        n = len(f["members"])
        assert n >= task.min_robots
        rel = goals - np.asarray(task.center)
        radius = np.hypot(rel[:, 0], rel[:, 1])
        assert radius.min() >= task.radius - 1e-6
        np.testing.assert_allclose(radius, radius[0], atol=1e-6)
        if n > 1:
            angles = np.sort(np.arctan2(rel[:, 1], rel[:, 0]))
            gaps = np.diff(np.concatenate([angles, [angles[0] + 2 * np.pi]]))
            np.testing.assert_allclose(
                gaps, 2 * np.pi / n, atol=1e-6, err_msg="a vertex taken twice or left empty"
            )
