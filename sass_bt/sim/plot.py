"""Pictures of a run: trajectories, formation vertices and tasks on the canvas."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .simulation import RunResult


def plot_trajectories(result: RunResult, path: str | Path) -> Path:
    """Write a PNG/SVG of every robot's path, its final vertex and every task's circle."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    sc = result.scenario
    pos = result.trace.position_array()
    fig, ax = plt.subplots(figsize=(10, 6.4), dpi=120)
    cmap = plt.get_cmap("tab20")
    final_tasks = result.trace.tasks[-1] if result.trace.tasks else np.zeros(sc.n_robots)
    for t in sc.tasks:
        ax.add_patch(Circle(t.center, t.radius, fill=False, ls="--", lw=1.0, color="0.4"))
        ax.annotate(
            f"T{t.id}", t.center, ha="center", va="center", fontsize=11, color="0.2", weight="bold"
        )
    for k in range(sc.n_robots):
        color = cmap(k % 20)
        if len(pos):
            ax.plot(pos[:, k, 0], pos[:, k, 1], "-", lw=0.9, color=color, alpha=0.85)
            ax.add_patch(Circle(pos[-1, k], sc.radius[k], color=color, alpha=0.9))
        ax.add_patch(Circle(sc.positions[k], sc.radius[k], fill=False, color=color, lw=0.8))
        ax.annotate(str(k + 1), sc.positions[k], fontsize=6, ha="center", va="center")
    for r in result.summary.get("vertices", []):
        ax.plot(r[0], r[1], "kx", ms=5)
    ax.set_xlim(0, sc.width)
    ax.set_ylim(sc.height, 0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (px)")
    ax.set_ylabel("y (px, downwards)")
    s = result.summary
    ax.set_title(
        f"{sc.name} — {sc.law} — seed {sc.seed}: {s['status']} in {s['ticks']} "
        f"ticks, {s['tasks_completed']}/{s['tasks_total']} tasks",
        fontsize=10,
    )
    del final_tasks
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path)
    plt.close(fig)
    return path
