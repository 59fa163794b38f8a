"""A run as an animation (GIF through Pillow, MP4 through ffmpeg), drawn with matplotlib.

Frames are spread evenly over the run (``max_frames`` at most), so a README-sized GIF of a
509-tick run is about a hundred frames.
"""

from __future__ import annotations

import subprocess
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SassError
from .data import RunData

# Stage colours, as the HTML replay.
STAGE_COLOURS = {
    "idle": "#9aa0a6",
    "formation-queue": "#e67e22",
    "formation": "#e67e22",
    "selection": "#8e44ad",
    "routing": "#2980b9",
    "task": "#27ae60",
    "recharge": "#f1c40f",
    "dead": "#222222",
}
TASK_STYLE = {  # status: (edge, face)
    "pending": ("#aaaaaa", "none"),
    "active": ("#e67e22", "#fff1e0"),
    "performing": ("#2980b9", "#e3effa"),
    "done": ("#27ae60", "#e2f5e7"),
}
TRAIL = 12


def task_status(run: RunData, task_id: int, tick: int) -> str:
    """pending / active / performing / done of a task at ``tick``, from results.json."""
    s = (run.results.get("tasks") or {}).get(str(task_id)) or {}
    released, formed, done = s.get("released_at"), s.get("formed_at"), s.get("completed_at")
    if released is None or tick < released:
        return "pending"
    if done is not None and tick >= done:
        return "done"
    if formed is not None and tick >= formed:
        return "performing"
    return "active"


def frame_rows(n_ticks: int, max_frames: int) -> np.ndarray:
    """Trace rows to draw: evenly spread, first and last included."""
    count = min(n_ticks, max_frames)
    return np.unique(np.linspace(0, n_ticks - 1, count).round().astype(int))


def build_animation(run: RunData, *, max_frames: int = 120, fps: int = 10) -> Any:
    """The matplotlib ``FuncAnimation`` of ``run`` (figure included: ``anim._fig``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    sc = run.scene
    width, height = float(sc["width"]), float(sc["height"])
    rows = frame_rows(len(run.ticks), max_frames)
    # Whole, even pixel sizes: H.264 needs them.
    dpi, w_px = 80, 512
    h_px = 2 * round((w_px * height / width + 56) / 2)
    fig, ax = plt.subplots(figsize=(w_px / dpi, h_px / dpi), dpi=dpi)
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    discs = []
    for t in sc["tasks"]:
        c = Circle(t["center"], t["radius"], lw=1.5)
        ax.add_patch(c)
        ax.annotate(f"T{t['id']}", t["center"], ha="center", va="center", fontsize=9)
        discs.append((t["id"], c))
    colours = [STAGE_COLOURS.get(s, "#7f7f7f") for s in run.stages]
    radius = np.asarray(sc["robots"]["radius"], dtype=float)
    size = (2 * radius * w_px / width * 72 / dpi) ** 2  # marker area in points², to scale
    trails = [ax.plot([], [], "-", lw=0.8, color="0.55", alpha=0.7)[0] for _ in range(run.n_robots)]
    dots = ax.scatter(run.position[0, :, 0], run.position[0, :, 1], s=size, zorder=3)
    title = ax.set_title("", fontsize=9)
    used = sorted({int(s) for s in np.unique(run.stage[rows])})
    ax.legend(
        handles=[
            Line2D([], [], ls="", marker="o", color=colours[i], label=run.stages[i]) for i in used
        ],
        loc="upper center",
        bbox_to_anchor=(0.5, -0.01),
        ncol=len(used),
        fontsize=7,
        frameon=False,
    )
    fig.tight_layout()

    def draw(j: int) -> list[Any]:
        i = int(rows[j])
        tick = int(run.ticks[i])
        for tid, c in discs:
            edge, face = TASK_STYLE[task_status(run, tid, tick)]
            c.set_edgecolor(edge)
            c.set_facecolor(face)
            c.set_linestyle("--" if face == "none" else "-")
        lo = max(0, i - TRAIL * max(1, len(run.ticks) // len(rows)))
        for k, line in enumerate(trails):
            line.set_data(run.position[lo : i + 1, k, 0], run.position[lo : i + 1, k, 1])
        dots.set_offsets(run.position[i])
        dots.set_color([colours[s] for s in run.stage[i]])
        title.set_text(
            f"{sc.get('name')}  law {sc.get('law')}  tick {tick} ({tick * float(sc['dt']):.1f} s)"
        )
        return [*trails, dots, title]

    return animation.FuncAnimation(
        fig, draw, frames=len(rows), interval=1000 / fps, blit=False, repeat=True
    )


def write_animation(
    run: RunData, path: str | Path, *, writer: str, fps: int = 10, max_frames: int = 120
) -> Path:
    """Write ``run`` as a GIF (``writer="gif"``) or MP4 (``"mp4"``, needs ffmpeg)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation

    p = Path(path)
    if writer == "mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise SassError(
                "MP4 needs ffmpeg, which is not installed",
                fix="sudo apt-get install ffmpeg, or write --gif",
            )
        out: Any = animation.FFMpegWriter(
            fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"]
        )
    elif writer == "gif":
        out = animation.PillowWriter(fps=fps)
    else:
        raise ValueError(f"unknown writer {writer!r}")
    anim = build_animation(run, max_frames=max_frames, fps=fps)
    try:
        anim.save(str(p), writer=out)
    except subprocess.CalledProcessError as exc:
        raise SassError(f"{writer} writer failed: {exc}", file=str(p)) from None
    finally:
        plt.close(anim._fig)
    return p
