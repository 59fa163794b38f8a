"""Figures that read at a glance, checked on the matplotlib objects (and the SVG/dot text of
tree diagrams): legends, axis labels, units, whiskers, tables, titles."""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.colors import to_rgba
from matplotlib.container import ErrorbarContainer
from matplotlib.figure import Figure

from sass_bt.experiments import plot as xplot
from sass_bt.experiments.metrics import METRICS
from sass_bt.experiments.results import Results
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim import plot as splot
from sass_bt.sim.simulation import Simulation
from sass_bt.trees import load_tree_file, render

ROOT = Path(__file__).resolve().parent.parent
SVG = "{http://www.w3.org/2000/svg}"


def _texts(fig: Figure) -> list[str]:
    return [t.get_text() for t in fig.findobj(match=lambda a: hasattr(a, "get_text"))]


# ------------------------------------------------------------------ trajectories


@pytest.fixture(scope="module")
def result() -> Any:
    return Simulation(load_scenario(ROOT / "scenarios/r10-t2.yaml")).run()


def test_trajectories_legend_axes_and_time_marks(result: Any) -> None:
    fig = splot.trajectories_figure(result)
    ax = fig.axes[0]
    legend = ax.get_legend()
    labels = [t.get_text() for t in legend.get_texts()]
    step = splot.marker_step(len(result.trace.ticks))
    assert labels[:3] == ["start", "end", f"every {step} ticks ({step * result.scenario.dt:g} s)"]
    groups = splot.task_groups(np.array(result.trace.tasks))
    for t in result.scenario.tasks:
        assert f"T{t.id} group ({int(np.sum(groups == t.id))})" in labels
    start, end = legend.legend_handles[:2]
    assert start.get_markerfacecolor() == "none" and end.get_markerfacecolor() != "none"
    assert ax.get_xlabel() == "x (px)" and ax.get_ylabel() == "y (px, downwards)"
    assert "completed" in ax.get_title()
    # One path line and one line of time marks per robot, coloured by its task group.
    lines = [ln for ln in ax.get_lines() if ln.get_label().startswith("_")]
    paths = [ln for ln in lines if ln.get_linestyle() == "-"]
    marks = [ln for ln in lines if ln.get_marker() == "o"]
    assert len(paths) == len(marks) == result.scenario.n_robots
    colours = splot.task_colours([t.id for t in result.scenario.tasks])
    for k, line in enumerate(paths):
        assert to_rgba(line.get_color()) == to_rgba(colours[int(groups[k])])
    expected = len(result.trace.ticks[step::step])
    assert all(len(m.get_xdata()) == expected for m in marks)


def test_twenty_task_groups_get_twenty_colours() -> None:
    colours = splot.task_colours(list(range(1, 21)))
    assert len({to_rgba(c) for c in colours.values()}) == 20
    assert splot.task_groups(np.array([[0, 0, 0], [2, 0, 0], [1, 0, 3]])).tolist() == [2, 0, 3]
    assert [splot.marker_step(n) for n in (7, 509, 3000)] == [1, 50, 200]


# ------------------------------------------------------------------ experiment figures


def _results(tmp_path: Path, figures: list[dict[str, Any]]) -> Results:
    """A hand-made results directory: Low_E, High_E and CATA_U (which runs under Low_E)."""
    cells = [
        {"index": 0, "label": "Low_E", "axes": {"law": "Low_E"}},
        {"index": 1, "label": "High_E", "axes": {"law": "High_E"}},
        {"index": 2, "label": "CATA_U", "axes": {"law": "Low_E", "formation": "cata-u"}},
    ]
    metrics = ["conflicts.total", "routing_waits", "energy.total", "tasks_completed"]
    exp = {
        "name": "static",
        "description": "",
        "path": "",
        "seeds": [1, 2, 3],
        "metrics": metrics,
        "axes": ["law", "formation"],
        "cells": cells,
        "figures": figures,
    }
    suite = {"name": "t", "description": "", "path": "", "axes": exp["axes"], "metrics": metrics}
    suite["experiments"] = [exp]
    (tmp_path / "experiment.json").write_text(json.dumps({"suite": suite, "runs": []}))
    conflicts = {0: [0, 0, 30], 1: [5, 6, 7], 2: [0, 1, 50]}  # skewed: mean - std < 0
    rows = []
    for c in cells:
        for k, seed in enumerate([1, 2, 3]):
            rows.append(
                {
                    "trial_id": f"{c['index']}-{seed}",
                    "experiment": "static",
                    "cell": c["index"],
                    "label": c["label"],
                    "law": c["axes"]["law"],
                    "formation": c["axes"].get("formation"),
                    "seed": seed,
                    "status": "completed",
                    "error": "",
                    "conflicts.total": conflicts[c["index"]][k],
                    "routing_waits": 1000 + 10 * k,
                    "energy.total": 500.0 + k,
                    "tasks_completed": 3,
                }
            )
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return Results(tmp_path)


def _fig(name: str, metrics: list[str], **extra: Any) -> dict[str, Any]:
    spec = {"name": name, "title": name.title(), "kind": "bar", "metrics": metrics}
    spec.update({"x": "label", "group": None, "ylabel": "", "legend": {}})
    spec.update(extra)
    return spec


def _bar_axes(fig: Figure) -> list[Axes]:
    return [ax for ax in fig.axes if ax.patches]


def test_two_units_get_two_panels_and_whiskers_stay_above_zero(tmp_path: Path) -> None:
    spec = _fig("conflicts", ["conflicts.total", "routing_waits"], ylabel="count")
    res = _results(tmp_path, [spec])
    fig = xplot.figure(res, res.experiments["static"], spec)
    axes = _bar_axes(fig)
    assert [ax.get_ylabel() for ax in axes] == ["conflicts", "robot-ticks"]
    assert [ax.get_title() for ax in axes] == [
        METRICS["conflicts.total"].description,
        METRICS["routing_waits"].description,
    ]
    for ax in axes:
        assert ax.get_xlabel() == "law / formation"
        ticks = [t.get_text() for t in ax.get_xticklabels()]
        assert ticks == ["Low_E", "High_E", "CATA_U\nlaw Low_E"]
        bars = [c for c in ax.containers if isinstance(c, ErrorbarContainer)]
        assert len(bars) == 1
        segments = bars[0].lines[2][0].get_segments()
        assert min(min(s[0][1], s[1][1]) for s in segments) >= 0.0
    conflicts = _bar_axes(fig)[0]
    segs = next(c for c in conflicts.containers if isinstance(c, ErrorbarContainer))
    low_high = [sorted((s[0][1], s[1][1])) for s in segs.lines[2][0].get_segments()]
    assert low_high == [[0, 30], [5, 7], [0, 50]]  # min to max of the trials


def test_legends_name_metrics_in_words(tmp_path: Path) -> None:
    spec = _fig("energy", ["energy.total", "conflicts.total"])
    res = _results(tmp_path, [spec])
    fig = xplot.figure(res, res.experiments["static"], spec)
    text = " ".join(_texts(fig))
    assert "energy.total" not in text and "conflicts.total" not in text
    assert METRICS["energy.total"].description in text
    for ax in _bar_axes(fig):
        assert ax.get_xlabel() and ax.get_ylabel()
    one_unit = _fig("e2", ["energy.total"], ylabel="energy (battery %)")
    fig = xplot.figure(res, res.experiments["static"], one_unit)
    (ax,) = _bar_axes(fig)
    assert ax.get_ylabel() == "energy (battery %)"
    assert "whiskers: min to max" in " ".join(_texts(fig))


def test_a_figure_of_equal_bars_is_a_table(tmp_path: Path) -> None:
    spec = _fig("completion", ["tasks_completed"])
    res = _results(tmp_path, [spec])
    fig = xplot.figure(res, res.experiments["static"], spec)
    assert _bar_axes(fig) == []
    tables = [t for ax in fig.axes for t in ax.tables]
    assert len(tables) == 1
    cells = {k: c.get_text().get_text() for k, c in tables[0].get_celld().items()}
    assert cells[(0, 1)] == METRICS["tasks_completed"].description
    assert [cells[(r, 0)] for r in (1, 2, 3)] == ["Low_E", "High_E", "CATA_U, law Low_E"]
    assert {cells[(r, 1)] for r in (1, 2, 3)} == {"3"}
    assert "every trial of every cell gave" in fig.get_suptitle()
    written = xplot.plot_directory(tmp_path, formats=("png",))
    assert [p.name for p in written] == ["static-completion.png"]


# ------------------------------------------------------------------ tree diagrams

STATUSES = {"Robot/tick": "RUNNING", "Robot/tick/perceive": "SUCCESS"}


def test_tree_diagram_with_statuses_has_a_title_and_a_legend() -> None:
    doc = load_tree_file(ROOT / "trees/sass.yaml")
    title = "robot 3, tick 80"
    svg = render.render_svg_builtin(doc, statuses=STATUSES, title=title)
    root = ET.fromstring(svg)
    texts = [t.text for t in root.iter(f"{SVG}text")]
    assert texts[0] == title
    legend = next(g for g in root.iter(f"{SVG}g") if g.get("class") == "legend")
    shown = [t.text for t in legend.iter(f"{SVG}text")]
    assert shown == ["status", *render.STATUSES]
    fills = [c.get("fill") for c in legend.iter(f"{SVG}circle")]
    assert fills == [render._STATUS_FILL[s] for s in render.STATUSES]
    dot = render.render_dot(doc, statuses=STATUSES, title=title)
    assert f'label="{title}"; labelloc=t;' in dot
    assert "subgraph cluster_legend" in dot
    for s in render.STATUSES:
        assert f'legend_{s.lower()} [label="{s}"' in dot
    mermaid = render.render_mermaid(doc, statuses=STATUSES, title=title)
    assert mermaid.startswith(f"---\ntitle: {title}\n---\nflowchart TD\n")
    assert 'subgraph legend["status"]' in mermaid
    assert render.render_ascii(doc, title=title).startswith(f"{title}\n\nRobot  (main)\n")
    # Without statuses: no legend, as before.
    assert "cluster_legend" not in render.render_dot(doc)


def test_blackboard_view_is_a_key_table() -> None:
    doc = load_tree_file(ROOT / "trees/sass.yaml")
    table = {k: (w, r) for k, w, r in render.key_table(doc)}
    writers, readers = table["/selection/level"]
    assert writers and readers
    assert "tick/perceive" in table["/battery"][0]
    dot = render.render_dot(doc, blackboard=True)
    assert "shape=cylinder" not in dot and "style=dashed" not in dot  # no edge per port
    assert dot.count("<TR>") == len(table) + 1
    assert re.search(r"<TD ALIGN=\"LEFT\">/selection/level</TD>", dot)
    svg = ET.fromstring(render.render_svg_builtin(doc, blackboard=True))
    group = next(g for g in svg.iter(f"{SVG}g") if g.get("class") == "blackboard")
    cells = [t.text for t in group.iter(f"{SVG}text")]
    assert cells[:3] == ["key", "written by", "read by"]
    assert len(cells) == 3 * (len(table) + 1)
