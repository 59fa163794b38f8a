"""The browser replay: one self-contained HTML file (scripts, styles and data inline).

The page needs no network and works from ``file://``. Size limit: the file carries at most
:data:`MAX_ROBOT_FRAMES` robot-frames (about 9 bytes each, so a few MB); a longer run keeps
every k-th tick (and its last), the slider showing the true tick numbers. A 1000-robot,
3000-tick run is shown every 5th tick. The energy and conflict series stay per tick.
"""

from __future__ import annotations

import base64
import json
import math
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .data import RunData

MAX_ROBOT_FRAMES = 600_000

# Labels for the ledger's books; unknown books show their own name.
ENERGY_LABELS = {
    "move": "moving",
    "idle": "idle",
    "held": "held",
    "performing": "performing",
    "comm": "communication",
    "charged": "charged (gain)",
}


def _b64(a: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(a).tobytes()).decode("ascii")


def frame_indices(n_ticks: int, n_robots: int, *, budget: int = MAX_ROBOT_FRAMES) -> np.ndarray:
    """Trace rows to keep: every row if they fit the budget, else every k-th and the last."""
    stride = max(1, math.ceil(n_ticks * n_robots / budget))
    idx = np.arange(0, n_ticks, stride)
    if n_ticks and idx[-1] != n_ticks - 1:
        idx = np.append(idx, n_ticks - 1)
    return idx


def _series(run: RunData) -> tuple[dict[str, Any] | None, dict[str, Any] | None, dict[str, Any]]:
    """Energy spent per tick, conflicts per tick, and the per-robot marks (conflicts, waits)."""
    energy = None
    if run.energy and run.energy.get("ticks"):
        cum = np.asarray(run.energy["cumulative"], dtype=float)
        spent = np.diff(cum, axis=0, prepend=np.zeros((1, cum.shape[1])))
        cats = list(run.energy["categories"])
        keep = [j for j, c in enumerate(cats) if c != "charged" or np.any(spent[:, j])]
        energy = {
            "categories": [cats[j] for j in keep],
            "labels": [ENERGY_LABELS.get(cats[j], cats[j]) for j in keep],
            "ticks": [int(t) for t in run.energy["ticks"]],
            "spent": [np.round(spent[:, j], 6).tolist() for j in keep],
        }
    conflicts = None
    marks: dict[str, Any] = {"kinds": [], "marks": []}
    if run.events is not None:
        names = list(run.events["names"])
        kinds = [n for n in names if n.startswith("conflict.")]
        t0, t1 = int(run.ticks[0]), int(run.ticks[-1])
        counts = np.zeros((len(kinds), t1 - t0 + 1), dtype=np.int64)
        marked = [n for n in names if n.startswith(("conflict.", "wait."))]
        for tick, idx, robot, count in run.events["rows"]:
            name = names[idx]
            if name in kinds and t0 <= tick <= t1:
                counts[kinds.index(name), tick - t0] += count
            if name in marked:
                marks["marks"].append([int(tick), marked.index(name), int(robot)])
        marks["kinds"] = marked
        if kinds:
            conflicts = {
                "labels": [k.split(".", 1)[1] for k in kinds],
                "ticks": list(range(t0, t1 + 1)),
                "counts": counts.tolist(),
            }
    return energy, conflicts, marks


def payload(run: RunData, *, budget: int = MAX_ROBOT_FRAMES) -> dict[str, Any]:
    """Everything the page draws, as JSON-ready data (arrays as base64 little-endian)."""
    idx = frame_indices(len(run.ticks), run.n_robots, budget=budget)
    stride = int(idx[1] - idx[0]) if len(idx) > 1 else 1
    if len(run.stages) > 255:
        raise ValueError("more than 255 stage names")
    energy, conflicts, marks = _series(run)
    tasks = {
        str(k): {f: v.get(f) for f in ("released_at", "formed_at", "completed_at", "status")}
        for k, v in (run.results.get("tasks") or {}).items()
        if isinstance(v, dict)
    }
    return {
        "scene": run.scene,
        "frames": {
            "robots": run.n_robots,
            "stride": stride,
            "ticks": run.ticks[idx].tolist(),
            "stages": run.stages,
            "position": _b64(run.position[idx].astype("<f4")),
            "battery": _b64(np.clip(np.round(run.battery[idx] * 100), 0, 65535).astype("<u2")),
            "stage": _b64(run.stage[idx].astype("u1")),
            "task": _b64(np.clip(run.task[idx], 0, 65535).astype("<u2")),
        },
        "tasks": tasks,
        "energy": energy,
        "conflicts": conflicts,
        "events": marks,
        "trees": run.trees,
        "summary": {k: run.results.get(k) for k in ("status", "ticks", "tasks_completed")},
    }


def _static(name: str) -> str:
    return (resources.files(__package__) / "static" / name).read_text(encoding="utf-8")


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def render_html(run: RunData, *, budget: int = MAX_ROBOT_FRAMES) -> str:
    """The replay page of ``run`` as one HTML string."""
    data = payload(run, budget=budget)
    sc = run.scene
    res = run.results
    title = f"sass-bt replay: {sc.get('name', 'run')}"
    meta = f"law {sc.get('law')} · seed {sc.get('seed')} · {run.n_robots} robots"
    if res.get("status"):
        meta += (
            f" · {res['status']} after {res.get('ticks')} ticks, "
            f"{res.get('tasks_completed')}/{res.get('tasks_total')} tasks"
        )
    stride = data["frames"]["stride"]
    note = (
        "Canvas to scale, y downwards. Task discs: dashed = not released, orange = released, "
        "blue = formed and performing, green = done. Click a robot for its tree."
    )
    if stride > 1:
        note += f" This run is long: every {stride}th tick is shown."
    realtime = round(1.0 / float(sc.get("dt", 0.1)))
    blob = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    page = _static("replay.html")
    for key, value in (
        ("__CSS__", _static("replay.css")),
        ("__JS__", _static("replay.js")),
        ("__TITLE__", _escape(title)),
        ("__META__", _escape(meta)),
        ("__NOTE__", _escape(note)),
        ("__HALF__", str(max(1, realtime // 2))),
        ("__REALTIME__", str(realtime)),
        ("__X2__", str(2 * realtime)),
        ("__X5__", str(5 * realtime)),
        ("__X20__", str(20 * realtime)),
        ("__DATA__", blob),
    ):
        page = page.replace(key, value)
    return page


def write_html(run: RunData, path: str | Path, *, budget: int = MAX_ROBOT_FRAMES) -> Path:
    p = Path(path)
    p.write_text(render_html(run, budget=budget), encoding="utf-8")
    return p
