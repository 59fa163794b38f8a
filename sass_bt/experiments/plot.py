"""The figures of a results directory: one PNG and SVG per figure an experiment declares.

Bars are means over trials, whiskers the range (min to max) of the trials, so a count's
whisker never dips below zero; metrics of different units get a panel each, never one
axis; a figure whose every cell gives the same value is a table instead. A ``table``
figure prints ``mean ± std`` per cell (the paper's Table II). Tick labels name the axes a
cell's label leaves out (``CATA_U`` ran under ``law Low_E``). Matplotlib's object API is
used without pyplot, so nothing global (backend, current figure) is touched.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.transforms import Bbox

from .metrics import METRICS
from .results import FIGURES_DIR, Results


def plot_directory(
    directory: str | Path, *, formats: tuple[str, ...] = ("png", "svg"), workers: int = 1
) -> list[Path]:
    """Draw every figure of every experiment in ``directory``; return the files written.

    ``workers`` > 1 draws the figures in that many forked processes (where the platform
    forks and this process runs no other thread): the same files, in a fraction of the time.
    """
    res = Results(directory)
    out = res.directory / FIGURES_DIR
    out.mkdir(exist_ok=True)
    jobs = [
        (res, exp, spec, out, formats)
        for exp in res.suite["experiments"]
        if res.rows_of(exp["name"])
        for spec in exp["figures"]
    ]
    if workers > 1 and len(jobs) > 1 and _can_fork():
        import concurrent.futures as cf
        import multiprocessing

        _JOBS[:] = jobs  # a forked worker finds them here: nothing is pickled but an index
        try:
            with cf.ProcessPoolExecutor(
                max_workers=min(workers, len(jobs)), mp_context=multiprocessing.get_context("fork")
            ) as pool:
                drawn = list(pool.map(_draw_job, range(len(jobs))))
        finally:
            _JOBS.clear()
    else:
        drawn = [_draw(*job) for job in jobs]
    return [path for paths in drawn for path in paths]


_JOBS: list[Any] = []


def _can_fork() -> bool:
    import multiprocessing
    import threading

    return "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1


def _draw_job(index: int) -> list[Path]:
    return _draw(*_JOBS[index])


def _draw(
    res: Results, exp: dict[str, Any], spec: dict[str, Any], out: Path, formats: tuple[str, ...]
) -> list[Path]:
    """Write one figure in every format; return its files."""
    fig = figure(res, exp, spec)
    written = []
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


def figure(res: Results, exp: dict[str, Any], spec: dict[str, Any]) -> Figure:
    """The figure ``spec`` of experiment ``exp``: bars, or a table."""
    if spec["kind"] == "table":
        return _table_figure(res, exp, spec)
    same = _all_equal(res, exp, spec)
    if same is not None:
        return _equal_table(res, exp, spec, same)
    return _bar_figure(res, exp, spec)


def _series_label(spec: dict[str, Any], metric: str) -> str:
    """The figure's own legend text, else the metric's description (never its field name)."""
    if metric in spec["legend"]:
        return str(spec["legend"][metric])
    m = METRICS.get(metric)
    return m.description if m is not None else metric


def _axis_name(axis: str) -> str:
    return axis.removeprefix("set.").replace("_", " ").replace(".", " ")


def _groups(exp: dict[str, Any], axis: str) -> list[Any]:
    seen: list[Any] = []
    for c in exp["cells"]:
        v = c["label"] if axis == "label" else c["axes"].get(axis)
        if v not in seen:
            seen.append(v)
    return seen


def _varying_axes(exp: dict[str, Any]) -> list[str]:
    """Axes whose value differs between the experiment's cells (absent counts as a value)."""
    names: list[str] = []
    for c in exp["cells"]:
        names.extend(a for a in c["axes"] if a not in names)
    return [a for a in names if len({repr(c["axes"].get(a)) for c in exp["cells"]}) > 1]


def _norm(text: str) -> str:
    return str(text).lower().replace("_", "-").replace(" ", "")


def _short(value: Any) -> str:
    if isinstance(value, list):
        return f"{len(value)}"
    return str(value)


def tick_label(exp: dict[str, Any], x_axis: str, x: Any) -> str:
    """A cell's tick text: its label, and below it the varying axes the label leaves out."""
    if x_axis != "label":
        return str(x)
    cell = next((c for c in exp["cells"] if c["label"] == x), None)
    if cell is None:
        return str(x)

    def named(c: dict[str, Any], a: str) -> bool:
        return a in c["axes"] and _norm(_short(c["axes"][a])) in _norm(str(c["label"]))

    # An axis that other labels name, but this one does not (CATA_U's law).
    missing = [
        f"{_axis_name(a)} {_short(cell['axes'][a])}"
        for a in _varying_axes(exp)
        if a in cell["axes"]
        and not named(cell, a)
        and any(named(c, a) for c in exp["cells"] if c is not cell)
    ]
    return "\n".join([str(x), *missing])


def _x_label(exp: dict[str, Any], x_axis: str) -> str:
    if x_axis != "label":
        return _axis_name(x_axis)
    varying = _varying_axes(exp)
    return " / ".join(_axis_name(a) for a in varying) if varying else "configuration"


def _cell_for(exp: dict[str, Any], x_axis: str, x: Any, group: str | None, g: Any) -> int | None:
    for c in exp["cells"]:
        xv = c["label"] if x_axis == "label" else c["axes"].get(x_axis)
        if xv == x and (group is None or c["axes"].get(group) == g):
            return int(c["index"])
    return None


def _unit(metric: str) -> str:
    m = METRICS.get(metric)
    return m.unit if m is not None else ""


def _all_equal(res: Results, exp: dict[str, Any], spec: dict[str, Any]) -> dict[str, float] | None:
    """The one value of each metric if every trial of every cell gave it, else None."""
    out: dict[str, float] = {}
    for m in spec["metrics"]:
        values = [v for c in exp["cells"] for v in res.values(exp["name"], int(c["index"]), m)]
        if not values or not np.allclose(values, values[0], rtol=0.0, atol=1e-12):
            return None
        out[m] = float(values[0])
    return out


def _bar_figure(res: Results, exp: dict[str, Any], spec: dict[str, Any]) -> Figure:
    xs = _groups(exp, spec["x"])
    group = spec["group"]
    if group is not None:
        metric = spec["metrics"][0]
        series = [(str(g), metric, g) for g in _groups(exp, group)]
    else:
        series = [(_series_label(spec, m), m, None) for m in spec["metrics"]]
    units: list[str] = []
    for _, m, _ in series:
        if _unit(m) not in units:
            units.append(_unit(m))
    per_panel = max(sum(1 for _, m, _ in series if _unit(m) == u) for u in units)
    panel_w = max(4.0, 1.1 * len(xs) * per_panel**0.5 + 1.5)
    fig = Figure(figsize=(panel_w * len(units) + 0.5, 4.4))
    counts: set[int] = set()
    pos = np.arange(len(xs), dtype=float)
    for p, unit in enumerate(units):
        ax = fig.add_subplot(1, len(units), p + 1)
        mine = [s for s in series if _unit(s[1]) == unit]
        width = 0.8 / max(len(mine), 1)
        for k, (name, metric, g) in enumerate(mine):
            values = []
            for x in xs:
                cell = _cell_for(exp, spec["x"], x, group, g)
                values.append(res.values(exp["name"], cell, metric) if cell is not None else [])
            counts.update(len(v) for v in values if v)
            means = np.array([np.mean(v) if v else np.nan for v in values])
            lo = np.array([means[i] - min(v) if v else 0.0 for i, v in enumerate(values)])
            hi = np.array([max(v) - means[i] if v else 0.0 for i, v in enumerate(values)])
            ax.bar(
                pos + (k - (len(mine) - 1) / 2) * width,
                means,
                width,
                yerr=np.vstack([lo, hi]),
                capsize=3,
                label=name,
                error_kw={"elinewidth": 0.8},
            )
        ax.set_xticks(
            pos,
            [tick_label(exp, spec["x"], x) for x in xs],
            rotation=20 if len(xs) > 5 else 0,
            ha="right" if len(xs) > 5 else "center",
            fontsize=8,
        )
        ax.set_xlabel(_x_label(exp, spec["x"]))
        if len(units) == 1 and spec["ylabel"]:
            ax.set_ylabel(spec["ylabel"])
        elif len(mine) == 1:
            ax.set_ylabel(unit or mine[0][0])
            ax.set_title(mine[0][0], fontsize=9)
        else:
            ax.set_ylabel(unit)
        if len(mine) > 1 or group is not None:
            ax.legend(
                fontsize=8,
                title=_axis_name(group) if group else None,
                title_fontsize=8,
            )
        ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
        ax.grid(axis="y", lw=0.4, alpha=0.5)
        ax.set_axisbelow(True)
    fig.suptitle(spec["title"], fontsize=10)
    n = "/".join(str(c) for c in sorted(counts)) or "0"
    fig.text(
        0.99,
        0.005,
        f"bars: mean over {n} trials; whiskers: min to max",
        ha="right",
        va="bottom",
        fontsize=7,
        color="0.4",
    )
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    return fig


def _draw_table(fig: Figure, header: list[str], body: list[list[str]], height: float) -> None:
    ax = fig.add_axes((0.0, 0.0, 1.0, height))
    ax.axis("off")
    tab = ax.table(
        cellText=body, colLabels=header, cellLoc="center", bbox=Bbox.from_bounds(0.0, 0.0, 1.0, 1.0)
    )
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    tab.auto_set_column_width(list(range(len(header))))


def _cell_name(exp: dict[str, Any], c: dict[str, Any]) -> str:
    return tick_label(exp, "label", c["label"]).replace("\n", ", ")


def _equal_table(
    res: Results, exp: dict[str, Any], spec: dict[str, Any], same: dict[str, float]
) -> Figure:
    """A bar figure whose bars would all be equal: say the value, per cell, as a table."""
    header = ["cell", *(_series_label(spec, m) for m in spec["metrics"]), "trials"]
    body = []
    for c in exp["cells"]:
        n = len(res.values(exp["name"], int(c["index"]), spec["metrics"][0]))
        body.append([_cell_name(exp, c), *(f"{same[m]:g}" for m in spec["metrics"]), str(n)])
    rows_h = 0.3 * (len(body) + 1)
    fig = Figure(figsize=(8.0, rows_h + 0.7))
    _draw_table(fig, header, body, rows_h / (rows_h + 0.7))
    values = ", ".join(f"{_series_label(spec, m)} = {same[m]:g}" for m in spec["metrics"])
    fig.suptitle(f"{spec['title']}: every trial of every cell gave {values}", fontsize=10, y=0.98)
    return fig


def _table_figure(res: Results, exp: dict[str, Any], spec: dict[str, Any]) -> Figure:
    header = ["cell", *(_series_label(spec, m) for m in spec["metrics"]), "trials"]
    body = []
    for c in exp["cells"]:
        stats = [res.stat(exp["name"], c["index"], m) for m in spec["metrics"]]
        status = res.status_counts(exp["name"], c["index"])
        shown = ", ".join(f"{v} {k}" for k, v in sorted(status.items()))
        body.append([_cell_name(exp, c), *(str(s) for s in stats), shown])
    rows_h = 0.3 * (len(body) + 1)
    fig = Figure(figsize=(9.5, rows_h + 0.5))
    _draw_table(fig, header, body, rows_h / (rows_h + 0.5))
    fig.suptitle(spec["title"] + " (mean ± std over trials)", fontsize=10, y=0.98)
    return fig
