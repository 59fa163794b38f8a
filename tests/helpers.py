"""Invariant checks shared by the simulation tests."""

from __future__ import annotations

import numpy as np

from sass_bt import geometry
from sass_bt.simulation import RunResult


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
    spent = np.array(per["moving"]) + np.array(per["idle"]) + np.array(per["communication"])
    np.testing.assert_allclose(initial - final, spent, rtol=0, atol=1e-9)


def assert_formations_valid(result: RunResult) -> None:
    """Each formation: one robot per vertex of the task's polygon, every vertex taken."""
    tasks = {t.id: t for t in result.scenario.tasks}
    assert result.summary["formations"], "no formation was ever executed"
    for f in result.summary["formations"]:
        task = tasks[f["task"]]
        goals = np.array(f["goals"])
        members = f["members"]
        assert len(members) >= task.min_robots
        verts = geometry.polygon_vertices(
            task.center, _radius(task, len(members), result), len(members)
        )
        d = np.linalg.norm(goals[:, None, :] - verts[None, :, :], axis=2)
        hit = d.argmin(axis=1)
        assert np.allclose(d.min(axis=1), 0.0, atol=1e-6), "a goal is not a vertex"
        assert sorted(hit.tolist()) == list(range(len(members))), "a vertex taken twice"


def _radius(task, n, result):  # type: ignore[no-untyped-def]
    from sass_bt.behaviours.operations import formation_radius

    return formation_radius(task.radius, n, float(result.scenario.radius.max()))
