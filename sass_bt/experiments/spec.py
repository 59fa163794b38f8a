"""Experiment files: schema, validation and expansion into trials.

An experiment file names a base scenario, a sweep (one grid of axes, or a list of grids
whose cells are joined), the seeds, the metrics to keep and the figures to draw::

    format: 1
    name: static
    scenario: scenarios/static.yaml
    seeds: {start: 1, count: 10}        # or [1, 2, 3], or trials: 10
    overrides: {tick_limit: 3000}       # merged into every cell's scenario
    sweep:
      - {law: [Low_E, High_E, T+Low_E, T+High_E], label: "{law}"}
      - {law: Low_E, formation: cata-u, label: CATA_U}
    metrics: [conflicts.total, energy.total]   # or omitted: every metric
    figures:
      - {name: conflicts, title: Conflict frequency, metrics: [conflicts.total]}

A file with ``include: [a.yaml, b.yaml]`` is a suite that runs the files it names; its
``seeds``/``trials`` replace theirs and its ``overrides`` are merged over theirs.

Everything is checked before a trial starts: every cell is turned into a scenario with
:func:`sass_bt.scenario.build_scenario`, its tree file is loaded and its planners are built.
An error names the experiment file, the line and the field.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import re
import string
from functools import cache
from pathlib import Path
from typing import Any

from .. import limits
from ..errors import SassError, did_you_mean
from ..planning import registry
from ..scenario import fields
from ..scenario.fields import Field
from ..scenario.schema import PROJECT_ROOT, build_scenario, resolve_path
from ..trees import load_tree_file
from ..yamlio import Located, line_of, load_yaml
from . import axes as axes_mod
from .metrics import METRICS
from .trial import Trial, trial_id

FORMAT = 1
FIGURE_KINDS = ("bar", "table")
#: Every field of an experiment file, stated once: type, default, range, pattern and meaning,
#: read by the loader through :func:`sass_bt.scenario.fields.check` (as the scenario table
#: is). ``figures.x`` is the field of every figure. What the table cannot say (a metric
#: kept by the experiment, an axis of the sweep, a seed listed twice) is checked in code.
FIELDS: dict[str, Field] = {
    "format": Field(int, FORMAT, "file format version"),
    "name": Field(
        str,
        None,
        "experiment name (letters, digits, - _ . +); default: file name",
        pattern=r"[A-Za-z0-9][A-Za-z0-9_.+-]*",
        example="use letters, digits, '-', '_', '.', '+'",
    ),
    "description": Field(str, "", "free text"),
    "scenario": Field(str, None, "base scenario file, relative to this file or the project"),
    "include": Field(
        list, None, "a suite: the experiment files it runs", nonempty=True, example="write [a.yaml]"
    ),
    "seeds": Field(list, None, "[1, 2, 3] or {start: 1, count: 10}"),
    "seeds.start": Field(int, 1, "first seed (and the least seed of a list)", lo=0),
    "seeds.count": Field(
        int,
        None,
        "number of seeds",
        lo=1,
        hi=limits.MAX_SEEDS,
        limit=True,
        required=True,
        example="write count: 10",
    ),
    "trials": Field(
        int, None, "seeds 1..N (or the count of 'seeds')", lo=1, hi=limits.MAX_SEEDS, limit=True
    ),
    "overrides": Field(
        dict, {}, "scenario fields merged into every cell", example="write tick_limit: 500"
    ),
    "sweep": Field(list, None, "a grid of axes, or a list of grids; 'label' names the cells"),
    "metrics": Field(
        list,
        None,
        "metric names to keep, or 'all' (default)",
        nonempty=True,
        example="or write 'all'",
    ),
    "figures": Field(
        list,
        [],
        "the figures 'sass experiment plot' draws",
        example="write - {name: ..., metrics: []}",
    ),
    "figures.name": Field(
        str,
        None,
        "lower-kebab-case file name",
        pattern=r"[a-z0-9][a-z0-9-]*",
        required=True,
        example="use lower-kebab-case",
    ),
    "figures.title": Field(str, None, "default: the name"),
    "figures.kind": Field(str, "bar", "bar or table", choices=FIGURE_KINDS),
    "figures.metrics": Field(
        list,
        None,
        "metrics shown (kept by the experiment)",
        required=True,
        nonempty=True,
        example="list one",
    ),
    "figures.x": Field(str, "label", "an axis of the sweep, or 'label'"),
    "figures.group": Field(str, None, "an axis: one bar colour per value (one metric only)"),
    "figures.ylabel": Field(str, "", "y axis label"),
    "figures.legend": Field(dict, {}, "metric: legend text", example="write {energy.total: total}"),
}


def _keys(prefix: str, *, exclude: tuple[str, ...] = ()) -> set[str]:
    return set(fields.section(prefix, FIELDS)) - set(exclude)


_EXPERIMENT_KEYS = _keys("", exclude=("include",))
_SUITE_KEYS = _keys("", exclude=("scenario", "sweep", "metrics", "figures"))
_FIGURE_KEYS = _keys("figures")

Where = tuple[str | int, ...]


@dataclasses.dataclass(frozen=True)
class Figure:
    """One figure: a bar per ``x`` value (and per ``group`` value or metric), or a table."""

    name: str
    title: str
    kind: str
    metrics: tuple[str, ...]
    x: str = "label"
    group: str | None = None
    ylabel: str = ""
    legend: dict[str, str] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class Cell:
    """One point of the sweep: its axis values and the scenario mapping they make."""

    index: int
    label: str
    axes: dict[str, Any]
    scenario_path: str
    data: dict[str, Any]
    ids: dict[int, str]
    """The trial id of each seed."""


@dataclasses.dataclass(frozen=True)
class Experiment:
    name: str
    description: str
    path: str
    seeds: tuple[int, ...]
    metrics: tuple[str, ...]
    axes: tuple[str, ...]
    cells: tuple[Cell, ...]
    figures: tuple[Figure, ...]

    def trials(self) -> list[Trial]:
        allowed = tuple(sorted(registry.allowed_modules()))
        return [
            Trial(
                trial_id=cell.ids[seed],
                experiment=self.name,
                cell=cell.index,
                label=cell.label,
                axes=dict(cell.axes),
                seed=seed,
                scenario_path=cell.scenario_path,
                data=cell.data,
                metrics=self.metrics,
                allowed_imports=allowed,
            )
            for cell in self.cells
            for seed in self.seeds
        ]

    def describe(self) -> dict[str, Any]:
        """What plot and report need, as JSON."""
        return {
            "name": self.name,
            "description": self.description,
            "path": self.path,
            "seeds": list(self.seeds),
            "metrics": list(self.metrics),
            "axes": list(self.axes),
            "cells": [{"index": c.index, "label": c.label, "axes": c.axes} for c in self.cells],
            "figures": [dataclasses.asdict(f) for f in self.figures],
        }


@dataclasses.dataclass(frozen=True)
class Suite:
    """The experiments one file runs: itself, or the files it includes."""

    name: str
    description: str
    path: str
    experiments: tuple[Experiment, ...]

    def trials(self) -> list[Trial]:
        return [t for e in self.experiments for t in e.trials()]

    def axes(self) -> tuple[str, ...]:
        out: list[str] = []
        for e in self.experiments:
            out.extend(a for a in e.axes if a not in out)
        return tuple(out)

    def metrics(self) -> tuple[str, ...]:
        out: list[str] = []
        for e in self.experiments:
            out.extend(m for m in e.metrics if m not in out)
        return tuple(out)

    def first_trials(self, count: int) -> Suite:
        """The same suite with only the first ``count`` seeds of every experiment."""
        if count < 1:
            raise SassError(f"--trials {count}: need at least one trial", fix="use --trials 1")
        return dataclasses.replace(
            self,
            experiments=tuple(
                dataclasses.replace(e, seeds=e.seeds[:count]) for e in self.experiments
            ),
        )

    def describe(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "description": self.description,
            "path": self.path,
            "axes": list(self.axes()),
            "metrics": list(self.metrics()),
            "experiments": [e.describe() for e in self.experiments],
        }


class _File:
    """One experiment file: its data and line map, and errors that name file, line, field."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.data, self.lines = load_yaml(path)
        self.lines = self.lines or {}

    def fail(self, where: Where, problem: str, fix: str | None = None) -> SassError:
        place = ".".join(str(p) for p in where) if where else None
        return SassError(
            problem, file=str(self.path), line=line_of(self.lines, where), place=place, fix=fix
        )

    def mapping(self, value: Any, where: Where, allowed: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(
                where, f"expected a mapping, got {type(value).__name__}", "write 'key: value' lines"
            )
        for key in value:
            if key not in allowed:
                raise self.fail(
                    (*where, key), f"unknown field '{key}'", did_you_mean(str(key), allowed)
                )
        return value

    def field(self, name: str, value: Any, where: Where) -> Any:
        """``value`` checked against the row ``name`` of :data:`FIELDS` (absent: its default)."""
        return fields.check(name, value, lambda p, fix: self.fail(where, p, fix), FIELDS)

    def resolve(self, name: str) -> Path:
        """A path in an experiment file: relative to the file, then to the project root."""
        near = self.path.parent / name
        if near.exists():
            return near
        return resolve_path(name, None)


def load_suite(path: str | Path) -> Suite:
    """Load and check an experiment file (or a suite of them); raise on the first problem."""
    f = _File(Path(path))
    top = f.data
    if top is None or (isinstance(top, dict) and not top):
        raise f.fail((), "the experiment file is empty", "see scenarios/experiments/static.yaml")
    if isinstance(top, dict) and "include" in top:
        return _suite(f)
    exp = _experiment(f, seeds=None, overrides={})
    return Suite(exp.name, exp.description, str(f.path), (exp,))


def _format(f: _File, top: dict[str, Any]) -> None:
    version = f.field("format", top.get("format"), ("format",))
    if version != FORMAT:
        raise f.fail(
            ("format",), f"unknown format {version!r}", f"this version reads format {FORMAT}"
        )


def _suite(f: _File) -> Suite:
    top = f.mapping(f.data, (), _SUITE_KEYS)
    _format(f, top)
    name = _name(f, top, ("name",), f.path.stem)
    include = f.field("include", top["include"], ("include",))
    seeds = _seeds(f, top) if ("seeds" in top or "trials" in top) else None
    overrides = _overrides(f, top)
    experiments: list[Experiment] = []
    for i, item in enumerate(include):
        if not isinstance(item, str):
            raise f.fail(("include", i), f"expected a file name, got {item!r}", "write a path")
        target = f.resolve(item)
        if not target.is_file():
            raise f.fail(("include", i), f"experiment file '{item}' not found", "check the path")
        sub = _File(target)
        if isinstance(sub.data, dict) and "include" in sub.data:
            raise f.fail(("include", i), f"'{item}' is a suite itself", "include experiments only")
        exp = _experiment(sub, seeds=seeds, overrides=overrides)
        if any(e.name == exp.name for e in experiments):
            raise f.fail(("include", i), f"two experiments are named '{exp.name}'", "rename one")
        experiments.append(exp)
    description = f.field("description", top.get("description"), ("description",))
    return Suite(name, description, str(f.path), tuple(experiments))


def _name(f: _File, top: dict[str, Any], where: Where, default: str) -> str:
    """The experiment's name; a file name standing in for it is checked alike."""
    name: str = f.field("name", top.get("name", default), where)
    return name


def _seeds(f: _File, top: dict[str, Any]) -> tuple[int, ...]:
    seeds: tuple[int, ...] | None = None
    spec = top.get("seeds")
    if isinstance(spec, list):
        if not spec:
            raise f.fail(("seeds",), "the seed list is empty", "list at least one seed")
        if len(spec) > limits.MAX_SEEDS:
            raise f.fail(("seeds",), f"{len(spec)} seeds", f"the limit is {limits.MAX_SEEDS} seeds")
        seeds = tuple(f.field("seeds.start", s, ("seeds", i)) for i, s in enumerate(spec))
        if len(set(seeds)) != len(seeds):
            raise f.fail(("seeds",), "a seed is listed twice", "list each seed once")
    elif spec is not None:
        m = f.mapping(spec, ("seeds",), _keys("seeds"))
        start = f.field("seeds.start", m.get("start"), ("seeds", "start"))
        count = f.field("seeds.count", m.get("count"), ("seeds", "count"))
        seeds = tuple(range(start, start + count))
    if "trials" in top:
        trials = f.field("trials", top["trials"], ("trials",))
        if seeds is None:
            seeds = tuple(range(1, trials + 1))
        elif len(seeds) != trials:
            raise f.fail(
                ("trials",),
                f"trials is {trials} but {len(seeds)} seeds are given",
                "make them agree or drop 'trials'",
            )
    if seeds is None:
        raise f.fail((), "no seeds", "add 'trials: 10' or 'seeds: {start: 1, count: 10}'")
    return seeds


def _overrides(f: _File, top: dict[str, Any]) -> dict[str, Any]:
    value: dict[str, Any] = f.field("overrides", top.get("overrides"), ("overrides",))
    return value


def merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """``over`` merged into a copy of ``base``: mappings merge, everything else replaces."""
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _experiment(
    f: _File, *, seeds: tuple[int, ...] | None, overrides: dict[str, Any]
) -> Experiment:
    top = f.mapping(f.data, (), _EXPERIMENT_KEYS)
    _format(f, top)
    name = _name(f, top, ("name",), f.path.stem)
    own_seeds = _seeds(f, top)
    over = merge(_overrides(f, top), overrides)
    metrics = _metrics(f, top.get("metrics"))
    grids = _grids(f, top.get("sweep"))
    n_cells = sum(math.prod(len(v) for v in g.values.values()) for g in grids)
    n_seeds = len(seeds or own_seeds)
    if n_cells * n_seeds > limits.MAX_TRIALS:
        raise f.fail(
            (),
            f"{n_cells} cells x {n_seeds} seeds = {n_cells * n_seeds} trials",
            f"the limit is {limits.MAX_TRIALS} trials",
        )
    base = f.field("scenario", top.get("scenario"), ("scenario",))
    cells, used = _cells(f, grids, base, over, seeds or own_seeds)
    figures = _figures(f, top.get("figures"), metrics, used)
    return Experiment(
        name=name,
        description=f.field("description", top.get("description"), ("description",)),
        path=str(f.path),
        seeds=seeds or own_seeds,
        metrics=metrics,
        axes=used,
        cells=cells,
        figures=figures,
    )


def _metrics(f: _File, spec: Any) -> tuple[str, ...]:
    if spec is None or spec == "all":
        return tuple(METRICS)
    spec = f.field("metrics", spec, ("metrics",))
    for i, m in enumerate(spec):
        if not isinstance(m, str):
            raise f.fail(("metrics", i), "expected a metric name", "write e.g. energy.total")
        if m not in METRICS:
            raise f.fail(("metrics", i), f"unknown metric '{m}'", did_you_mean(str(m), METRICS))
        if spec.index(m) != i:
            raise f.fail(("metrics", i), f"metric '{m}' is listed twice", "list it once")
    return tuple(spec)


@dataclasses.dataclass(frozen=True)
class _Grid:
    index: int
    values: dict[str, list[Any]]
    label: str | None


def _grids(f: _File, spec: Any) -> list[_Grid]:
    if spec is None:
        raise f.fail((), "no sweep", "add 'sweep: {law: [Low_E, High_E]}'")
    items = spec if isinstance(spec, list) else [spec]
    prefix: Where = ("sweep",)
    if not items:
        raise f.fail(prefix, "empty sweep", "give at least one axis with values")
    grids = []
    for i, item in enumerate(items):
        where: Where = (*prefix, i) if isinstance(spec, list) else prefix
        if not isinstance(item, dict) or not item:
            raise f.fail(where, "empty sweep: expected a mapping of axes", "write {law: [Low_E]}")
        values: dict[str, list[Any]] = {}
        label = None
        for key, raw in item.items():
            if key == "label":
                if not isinstance(raw, str) or not raw:
                    raise f.fail((*where, key), "expected a label template", "write '{law}'")
                label = raw
                continue

            if not axes_mod.known_axis(str(key)):
                raise f.fail(
                    (*where, key),
                    f"unknown axis '{key}'",
                    did_you_mean(str(key), [*axes_mod.AXES, "label", "set.<field>"]),
                )
            listed = raw if isinstance(raw, list) else [raw]
            if not listed:
                raise f.fail((*where, key), f"empty sweep: axis '{key}' has no values", "list one")
            checked = []
            for j, v in enumerate(listed):
                try:
                    checked.append(axes_mod.check_value(str(key), v))
                except axes_mod.AxisValueError as exc:
                    at = (*where, key, j) if isinstance(raw, list) else (*where, key)
                    raise f.fail(at, f"axis '{key}': {exc.problem}", exc.fix) from None
                if checked[-1] in checked[:-1]:
                    raise f.fail((*where, key, j), f"axis '{key}' lists {v!r} twice", "once")
            values[str(key)] = checked
        if not values and label is None:
            raise f.fail(where, "empty sweep", "give at least one axis")
        if label is not None:
            _check_template(f, (*where, "label"), label, values)
        grids.append(_Grid(i, values, label))
    cells = sum(math.prod(len(v) for v in g.values.values()) for g in grids)
    if cells > limits.MAX_CELLS:
        raise f.fail(
            prefix,
            f"the sweep makes {cells} cells",
            f"the limit is {limits.MAX_CELLS} cells; sweep fewer values",
        )
    return grids


def _display(name: str, value: Any) -> str:
    if name == "scenario":
        return Path(str(value)).stem
    return str(value)


_SPEC = re.compile(r"^[<>^]?(\d{1,3})?$")


def _template(template: str) -> list[tuple[str, str | None, str]]:
    """A label template as (text, field, format) parts; ValueError if it is not plain.

    The language is a subset of ``str.format``: ``{name}`` and ``{name:>10}`` (an
    alignment and a bounded width). No attribute or index walking, no conversions, no
    nested fields: a template is data, and formats only the cell's own axis values."""
    parts: list[tuple[str, str | None, str]] = []
    for text, name, spec, conversion in string.Formatter().parse(template):
        if name is None:
            parts.append((text, None, ""))
            continue
        if conversion is not None or not name.isidentifier():
            shown = name + (f"!{conversion}" if conversion else "")
            raise ValueError(f"'{{{shown}}}' is not a plain field name")
        match = _SPEC.match(spec or "")
        if match is None:
            raise ValueError(f"format '{spec}' of '{name}' is not an alignment and a width")
        width = int(match.group(1) or 0)
        if width > limits.MAX_LABEL_WIDTH:
            raise ValueError(
                f"width {width} of '{name}' is over the limit of {limits.MAX_LABEL_WIDTH}"
            )
        parts.append((text, name, spec or ""))
    return parts


def _check_template(f: _File, where: Where, template: str, values: dict[str, list[Any]]) -> None:
    names = [k.replace(".", "_") for k in values]
    try:
        parts = _template(template)
    except ValueError as exc:
        raise f.fail(
            where, f"label {template!r}: {exc}", "write e.g. '{law} {formation:>8}'"
        ) from None
    for _, name, _ in parts:
        if name is not None and name not in names:
            raise f.fail(
                where,
                f"label {template!r} names '{name}', which is not an axis of this grid",
                did_you_mean(name, names) if names else "this grid has no axes",
            )


def _label(f: _File, where: Where, template: str | None, axes: dict[str, Any]) -> str:
    shown = {k.replace(".", "_"): _display(k, v) for k, v in axes.items()}
    if template is None:
        return " ".join(shown.values()) or "base"
    return "".join(
        text + (format(shown[name], spec) if name is not None else "")
        for text, name, spec in _template(template)
    )


def _combinations(values: dict[str, list[Any]]) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = [{}]
    for name, options in values.items():
        out = [{**partial, name: v} for partial in out for v in options]
    return out


@cache
def _scenario_file(path: str) -> tuple[Any, Located]:
    return load_yaml(path)


@cache
def _tree_ok(path: str) -> None:
    load_tree_file(path)


def _cells(
    f: _File,
    grids: list[_Grid],
    base: str | None,
    overrides: dict[str, Any],
    seeds: tuple[int, ...],
) -> tuple[tuple[Cell, ...], tuple[str, ...]]:
    cells: list[Cell] = []
    used: list[str] = []
    seen: dict[tuple[str, ...], tuple[int, str]] = {}
    labels: dict[str, int] = {}
    for grid in grids:
        where: Where = ("sweep", grid.index) if len(grids) > 1 else ("sweep",)
        used.extend(a for a in grid.values if a not in used)
        for axes in _combinations(grid.values):
            label = _label(f, where, grid.label, axes)
            data, path, ids = _cell_scenario(f, where, base, axes, overrides, seeds, label)
            # The same simulation on every seed: two cells may agree on one seed (a battery
            # floor no draw of that seed reaches) and differ on the others.
            key = tuple(ids[s] for s in seeds)
            if key in seen:
                raise f.fail(
                    where,
                    f"cell '{label}' makes the same simulation as cell '{seen[key][1]}'",
                    "each cell may appear once in the sweep",
                )
            seen[key] = (len(cells), label)
            if label in labels:
                raise f.fail(
                    (*where, "label"),
                    f"two cells are labelled '{label}'",
                    "give each grid a 'label' template that tells its cells apart",
                )
            labels[label] = len(cells)
            cells.append(Cell(len(cells), label, axes, path, data, ids))
    return tuple(cells), tuple(used)


def _cell_scenario(
    f: _File,
    where: Where,
    base: str | None,
    axes: dict[str, Any],
    overrides: dict[str, Any],
    seeds: tuple[int, ...],
    label: str,
) -> tuple[dict[str, Any], str, dict[int, str]]:
    name = axes.get("scenario", base)
    at: Where = (*where, "scenario") if "scenario" in axes else ("scenario",)
    if name is None:
        raise f.fail((), "no base scenario", "add 'scenario: scenarios/static.yaml'")
    target = f.resolve(name)
    if not target.is_file():
        raise f.fail(at, f"scenario file '{name}' not found", "check the path")
    shown = _shown_path(target)
    base_data, _ = _scenario_file(str(target))
    if not isinstance(base_data, dict):
        raise f.fail(at, f"scenario file '{name}' is not a mapping", "check the file")
    data = merge(base_data, overrides)
    try:
        axes_mod.apply_axes(data, axes)
    except axes_mod.AxisValueError as exc:
        raise f.fail(where, f"cell '{label}': {exc.problem}", exc.fix) from None
    ids: dict[int, str] = {}
    try:
        for seed in seeds:
            scenario = build_scenario(data, path=str(target.resolve()), seed=seed)
            if not ids:  # the tree and the planners do not depend on the seed
                tree = resolve_path(scenario.tree, scenario.path)
                if not tree.is_file():
                    raise SassError(
                        f"tree file '{scenario.tree}' not found", fix="check the tree path"
                    )
                _tree_ok(str(tree))
                for kind, planner in scenario.planners.items():
                    registry.create(kind, planner, scenario.planner_params.get(kind))
            ids[seed] = trial_id(scenario)
    except SassError as exc:
        raise f.fail(
            where, f"cell '{label}' does not make a runnable scenario: {exc}", None
        ) from None
    return data, shown, ids


def _shown_path(target: Path) -> str:
    """A scenario path as the table shows it: relative to the project root when inside it."""
    try:
        return str(target.resolve().relative_to(PROJECT_ROOT))
    except ValueError:
        return str(target.resolve())


def _figures(
    f: _File, spec: Any, metrics: tuple[str, ...], axes: tuple[str, ...]
) -> tuple[Figure, ...]:
    spec = f.field("figures", spec, ("figures",))
    out: list[Figure] = []
    for i, item in enumerate(spec):
        where: Where = ("figures", i)
        m = f.mapping(item, where, _FIGURE_KEYS)

        def get(key: str, m: dict[str, Any] = m, where: Where = where) -> Any:
            return f.field(f"figures.{key}", m.get(key), (*where, key))

        name = get("name")
        if any(fig.name == name for fig in out):
            raise f.fail((*where, "name"), f"two figures are named '{name}'", "rename one")
        wanted = get("metrics")
        for j, name_j in enumerate(wanted):
            if name_j not in METRICS:
                raise f.fail(
                    (*where, "metrics", j),
                    f"unknown metric '{name_j}'",
                    did_you_mean(str(name_j), METRICS),
                )
            if name_j not in metrics:
                raise f.fail(
                    (*where, "metrics", j),
                    f"metric '{name_j}' is not kept by this experiment",
                    "add it to 'metrics'",
                )
        x = get("x")
        if x != "label" and x not in axes:
            raise f.fail(
                (*where, "x"),
                f"'{x}' is not an axis of this sweep",
                did_you_mean(str(x), ["label", *axes]),
            )
        group = get("group")
        if group is not None:
            if group not in axes:
                raise f.fail(
                    (*where, "group"),
                    f"'{group}' is not an axis of this sweep",
                    did_you_mean(str(group), axes),
                )
            if len(wanted) != 1:
                raise f.fail((*where, "group"), "a grouped figure shows one metric", "split it")
        legend = get("legend")
        out.append(
            Figure(
                name=name,
                title=get("title") or name,
                kind=get("kind"),
                metrics=tuple(wanted),
                x=x,
                group=group,
                ylabel=get("ylabel"),
                legend={str(k): str(v) for k, v in legend.items()},
            )
        )
    return tuple(out)
