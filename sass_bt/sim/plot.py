"""Pictures of a run: trajectories, formation vertices and tasks on the canvas.

Robots are coloured by task group (the first task each one joined), so 20+ robots stay
apart by what they did; start positions are hollow, end positions filled, and a dot marks
every robot's position every N ticks, so the picture shows time too. Matplotlib's object
API is used without pyplot: nothing global is touched.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

if TYPE_CHECKING:
    from .simulation import RunResult

NO_TASK = (0.55, 0.55, 0.55, 1.0)


def task_groups(tasks: np.ndarray) -> np.ndarray:
    """Each robot's first task (0 if it never had one), from the (ticks, robots) task ids."""
    if tasks.size == 0:
        return np.zeros(tasks.shape[1] if tasks.ndim == 2 else 0, dtype=np.int64)
    assigned = tasks != 0
    first = np.argmax(assigned, axis=0)
    out = tasks[first, np.arange(tasks.shape[1])]
    return np.where(assigned.any(axis=0), out, 0).astype(np.int64)


def marker_step(ticks: int, *, markers: int = 10) -> int:
    """A round tick interval giving about ``markers`` time marks over the run."""
    raw = max(1.0, ticks / markers)
    base = 10 ** math.floor(math.log10(raw))
    return int(min((m * base for m in (1, 2, 5, 10)), key=lambda v: abs(v - raw)))


def task_colours(ids: list[int]) -> dict[int, tuple[float, float, float, float]]:
    """A colour per task id, distinguishable up to 20 tasks (tab10, then tab20)."""
    from matplotlib import colormaps

    cmap = colormaps["tab10" if len(ids) <= 10 else "tab20"]
    return {tid: cmap(i % cmap.N) for i, tid in enumerate(sorted(ids))}


def trajectories_figure(result: RunResult) -> Figure:
    """The trajectories picture of ``result`` as a matplotlib figure."""
    sc = result.scenario
    pos = result.trace.position_array()
    tasks = np.array(result.trace.tasks) if result.trace.tasks else np.zeros((0, sc.n_robots))
    groups = task_groups(tasks)
    colours = task_colours([t.id for t in sc.tasks])
    fig = Figure(figsize=(10, 6.8), dpi=120)
    FigureCanvasAgg(fig)  # the layout below measures text with the renderer that draws it
    ax = fig.add_subplot()
    # Discs and lines are added as artists, not through add_patch/plot: the view is fixed by
    # set_xlim/set_ylim below, so their data limits would be computed for nothing.
    for t in sc.tasks:
        ax.add_artist(Circle(t.center, t.radius, fill=False, ls="--", lw=1.2, color=colours[t.id]))
        ax.annotate(
            f"T{t.id}", t.center, ha="center", va="center", fontsize=11, color="0.2", weight="bold"
        )
    step = marker_step(len(pos))
    for k in range(sc.n_robots):
        color = colours.get(int(groups[k]), NO_TASK)
        if len(pos):
            ax.add_line(Line2D(pos[:, k, 0], pos[:, k, 1], lw=0.9, color=color, alpha=0.85))
            marks = pos[step::step, k]
            ax.add_line(
                Line2D(
                    marks[:, 0],
                    marks[:, 1],
                    ls="None",
                    marker="o",
                    ms=2.2,
                    color=color,
                    mec="0.15",
                    mew=0.3,
                )
            )
            ax.add_artist(Circle(pos[-1, k], sc.radius[k], color=color, alpha=0.9))
        ax.add_artist(Circle(sc.positions[k], sc.radius[k], fill=False, color=color, lw=0.9))
        ax.annotate(str(k + 1), sc.positions[k], fontsize=6, ha="center", va="center")
    for r in result.summary.get("vertices", []):
        ax.add_line(Line2D([r[0]], [r[1]], ls="None", marker="x", color="k", ms=5))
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
    handles = [
        Line2D([], [], ls="", marker="o", mfc="none", mec="0.2", ms=8, label="start"),
        Line2D([], [], ls="", marker="o", color="0.2", ms=8, label="end"),
        Line2D(
            [],
            [],
            ls="",
            marker="o",
            color="0.4",
            mec="0.15",
            ms=3,
            label=f"every {step} ticks ({step * sc.dt:g} s)",
        ),
    ]
    counts = {tid: int(np.count_nonzero(groups == tid)) for tid in [t.id for t in sc.tasks]}
    for t in sc.tasks:
        handles.append(
            Line2D([], [], color=colours[t.id], lw=2, label=f"T{t.id} group ({counts[t.id]})")
        )
    if np.any(groups == 0):
        n = int(np.count_nonzero(groups == 0))
        handles.append(Line2D([], [], color=NO_TASK, lw=2, label=f"no task ({n})"))
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.09),
        ncol=min(len(handles), 7),
        fontsize=8,
        frameon=False,
    )
    fig.tight_layout()
    return fig


def plot_trajectories(result: RunResult, path: str | Path) -> Path:
    """Write a PNG/SVG of every robot's path, its final vertex and every task's circle."""
    path = Path(path)
    fig = trajectories_figure(result)
    if path.suffix.lower() == ".png":
        write_png(fig, path)
    else:
        fig.savefig(path)
    return path


def write_png(fig: Figure, path: str | Path) -> None:
    """``fig`` drawn once by its Agg canvas and written as PNG: the pixels of ``savefig``.

    ``savefig`` would lay the figure out a second time before drawing it (tight_layout has
    placed it already) and compress an opaque picture as RGBA at zlib's default level; here
    it is RGB at level 1, about as small and twice as fast to write."""
    from PIL import Image

    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    canvas.draw()
    rgba = np.asarray(canvas.buffer_rgba())
    opaque = bool(np.all(rgba[..., 3] == 255))
    image = Image.fromarray(np.ascontiguousarray(rgba[..., :3]) if opaque else rgba)
    image.save(path, format="png", dpi=(fig.dpi, fig.dpi), compress_level=1)
