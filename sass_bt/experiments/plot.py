"""The figures of a results directory: one PNG and SVG per figure an experiment declares.

Bars are means over trials, error bars one sample standard deviation; a ``table`` figure
prints ``mean ± std`` per cell (the paper's Table II). Matplotlib's object API is used
without pyplot, so nothing global (backend, current figure) is touched.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.transforms import Bbox

from .metrics import METRICS
from .results import Results, Stat

FIGURES_DIR = "figures"


def plot_directory(
    directory: str | Path, *, formats: tuple[str, ...] = ("png", "svg")
) -> list[Path]:
    """Draw every figure of every experiment in ``directory``; return the files written."""
    res = Results(directory)
    out = res.directory / FIGURES_DIR
    out.mkdir(exist_ok=True)
    written: list[Path] = []
    for exp in res.suite["experiments"]:
        if not res.rows_of(exp["name"]):
            continue
        for spec in exp["figures"]:
            fig = (
                _table_figure(res, exp, spec)
                if spec["kind"] == "table"
                else _bar_figure(res, exp, spec)
            )
            for fmt in formats:
                path = out / f"{exp['name']}-{spec['name']}.{fmt}"
                # fixed SVG element ids: the same results give the same bytes
                with matplotlib.rc_context({"svg.hashsalt": "sass-bt"}):
                    fig.savefig(path, dpi=150, bbox_inches="tight", metadata=_metadata(fmt))
                written.append(path)
    return written


def _metadata(fmt: str) -> dict[str, Any] | None:
    """No creation dates in the files, so figures of the same results compare equal."""
    if fmt == "svg":
        return {"Date": None}
    if fmt == "png":
        return {"Software": None}
    return None


def _series_label(spec: dict[str, Any], metric: str) -> str:
    return str(spec["legend"].get(metric, metric))


def _groups(exp: dict[str, Any], axis: str) -> list[Any]:
    seen: list[Any] = []
    for c in exp["cells"]:
        v = c["label"] if axis == "label" else c["axes"].get(axis)
        if v not in seen:
            seen.append(v)
    return seen


def _cell_for(exp: dict[str, Any], x_axis: str, x: Any, group: str | None, g: Any) -> int | None:
    for c in exp["cells"]:
        xv = c["label"] if x_axis == "label" else c["axes"].get(x_axis)
        if xv == x and (group is None or c["axes"].get(group) == g):
            return int(c["index"])
    return None


def _bar_figure(res: Results, exp: dict[str, Any], spec: dict[str, Any]) -> Figure:
    xs = _groups(exp, spec["x"])
    group = spec["group"]
    if group is not None:
        metric = spec["metrics"][0]
        series = [(str(g), metric, g) for g in _groups(exp, group)]
    else:
        series = [(_series_label(spec, m), m, None) for m in spec["metrics"]]
    width = 0.8 / max(len(series), 1)
    fig = Figure(figsize=(max(5.0, 1.1 * len(xs) * max(1, len(series)) ** 0.5 + 2), 4.2))
    ax = fig.add_subplot()
    pos = np.arange(len(xs), dtype=float)
    counts: set[int] = set()
    for k, (name, metric, g) in enumerate(series):
        stats: list[Stat] = []
        for x in xs:
            cell = _cell_for(exp, spec["x"], x, group, g)
            stats.append(
                res.stat(exp["name"], cell, metric) if cell is not None else Stat(np.nan, np.nan, 0)
            )
        counts.update(s.n for s in stats if s.n)
        means = np.array([s.mean for s in stats])
        errs = np.array([s.std for s in stats])
        ax.bar(
            pos + (k - (len(series) - 1) / 2) * width,
            means,
            width,
            yerr=errs,
            capsize=3,
            label=name,
            error_kw={"elinewidth": 0.8},
        )
    ax.set_xticks(
        pos,
        [str(x) for x in xs],
        rotation=20 if len(xs) > 5 else 0,
        ha="right" if len(xs) > 5 else "center",
    )
    ax.set_ylabel(spec["ylabel"] or METRICS[spec["metrics"][0]].unit)
    if spec["x"] != "label":
        ax.set_xlabel(spec["x"].replace("_", " "))
    ax.set_title(spec["title"], fontsize=10)
    if len(series) > 1:
        ax.legend(fontsize=8, title=group.replace("_", " ") if group else None, title_fontsize=8)
    ax.grid(axis="y", lw=0.4, alpha=0.5)
    ax.set_axisbelow(True)
    n = "/".join(str(c) for c in sorted(counts)) or "0"
    fig.text(
        0.99, 0.005, f"mean ± std over {n} trials", ha="right", va="bottom", fontsize=7, color="0.4"
    )
    return fig


def _table_figure(res: Results, exp: dict[str, Any], spec: dict[str, Any]) -> Figure:
    header = ["cell", *(_series_label(spec, m) for m in spec["metrics"]), "trials"]
    body = []
    for c in exp["cells"]:
        stats = [res.stat(exp["name"], c["index"], m) for m in spec["metrics"]]
        status = res.status_counts(exp["name"], c["index"])
        shown = ", ".join(f"{v} {k}" for k, v in sorted(status.items()))
        body.append([c["label"], *(str(s) for s in stats), shown])
    fig = Figure(figsize=(9.5, 0.3 * (len(body) + 1) + 0.5))
    ax = fig.add_axes((0.0, 0.0, 1.0, 0.3 * (len(body) + 1) / (0.3 * (len(body) + 1) + 0.5)))
    ax.axis("off")
    tab = ax.table(
        cellText=body, colLabels=header, cellLoc="center", bbox=Bbox.from_bounds(0.0, 0.0, 1.0, 1.0)
    )
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    tab.auto_set_column_width(list(range(len(header))))
    fig.suptitle(spec["title"] + " (mean ± std over trials)", fontsize=10, y=0.98)
    return fig
