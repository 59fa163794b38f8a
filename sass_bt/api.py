"""The Python API for notebooks and scripts: ``sass_bt.run`` and ``sass_bt.experiment``.

The same runs as ``sass run`` and ``sass experiment run``, returning objects instead of
printing: a :class:`Result` with the status, the summary, a per-robot table, the trace as
numpy arrays and a plot; an experiment's table, as a pandas DataFrame when pandas is
installed, else as a list of records. Everything is checked as on the command line (bad
input raises :class:`sass_bt.errors.SassError` with the one-line message).
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import networkx
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .scenario.schema import Scenario


def table(records: list[dict[str, Any]]) -> Any:
    """A pandas DataFrame of ``records`` where pandas is installed, else the records."""
    try:
        import pandas
    except ImportError:
        return records
    return pandas.DataFrame.from_records(records)


@dataclasses.dataclass(frozen=True)
class Trace:
    """Every robot at the end of every tick: arrays indexed ``[tick, robot]``."""

    ticks: np.ndarray
    """(T,) the tick numbers."""
    positions: np.ndarray
    """(T, N, 2) canvas coordinates (y grows downwards)."""
    battery: np.ndarray
    """(T, N) percent."""
    tasks: np.ndarray
    """(T, N) task id, 0 = none."""
    alive: np.ndarray
    """(T, N) bool."""
    stages: np.ndarray
    """(T, N) the stage each robot was in (str)."""


@dataclasses.dataclass(frozen=True)
class Result:
    """One run: what ``sass run`` prints and writes, as Python objects."""

    status: str
    """``completed``, ``stalled``, ``tick_limit`` or ``all_dead``."""
    ticks: int
    summary: dict[str, Any]
    """The run's summary (``summary.json`` of ``sass run --out``)."""
    trace: Trace
    scenario: Scenario
    blackboard_activity: tuple[Any, ...] = ()
    """With ``debug_blackboard=True``: py_trees' activity stream of the run (the first
    entries, ``py_trees.blackboard.ActivityItem``), for ``py_trees.display``."""

    @property
    def robots(self) -> Any:
        """One row per robot: distance, battery, energy by use, alive at the end."""
        s = self.summary
        energy = s["energy"]["per_robot"]
        alive = self.trace.alive[-1] if len(self.trace.ticks) else []
        rows = [
            {
                "robot": k + 1,
                "distance": s["distance"]["per_robot"][k],
                "battery_initial": s["battery"]["initial"][k],
                "battery_final": s["battery"]["final"][k],
                **{f"energy_{use}": energy[use][k] for use in sorted(energy)},
                "alive": bool(alive[k]) if len(alive) else True,
            }
            for k in range(len(s["distance"]["per_robot"]))
        ]
        return table(rows)

    def communication_graph(self, *, tick: int | None = None) -> networkx.Graph:
        """Who could hear whom at the end of ``tick`` (default: the last tick recorded).

        Nodes are the live robots' ids with their ``pos``; an edge links two robots within
        radio range of each other (``comm.range``). ``sass_bt.comm.graph`` answers questions
        on it, e.g. ``equilibrium_bound(g)``: the rounds DCM needs to reach equilibrium.
        """
        from .comm.graph import communication_graph

        ticks = self.trace.ticks
        if tick is None:
            if not len(ticks):
                raise ValueError("the trace has no tick")
            row = len(ticks) - 1
        else:
            hits = np.flatnonzero(ticks == tick)
            if not len(hits):
                first, last = (int(ticks[0]), int(ticks[-1])) if len(ticks) else (0, -1)
                raise ValueError(f"tick {tick} is not in the trace (it holds {first}..{last})")
            row = int(hits[0])
        alive = np.flatnonzero(self.trace.alive[row])
        return communication_graph(
            self.trace.positions[row][alive], self.scenario.comm.range, ids=(alive + 1).tolist()
        )

    def plot(self, *, ax: Axes | None = None) -> Figure:
        """The robots' paths (from the trace) and the tasks, on one Axes."""
        from matplotlib.figure import Figure

        if ax is None:
            fig = Figure(figsize=(6, 6))
            ax = fig.add_subplot()
        else:
            fig = ax.get_figure()  # type: ignore[assignment]
        pos = self.trace.positions
        for k in range(pos.shape[1]):
            ax.plot(pos[:, k, 0], pos[:, k, 1], linewidth=1, label=f"robot {k + 1}")
        if len(pos):
            ax.scatter(pos[-1, :, 0], pos[-1, :, 1], s=12, color="black", zorder=3)
        for task in self.scenario.tasks:
            ax.scatter([task.center[0]], [task.center[1]], marker="x", s=60, color="red")
        ax.set_xlim(0, self.scenario.width)
        ax.set_ylim(self.scenario.height, 0)  # canvas: y grows downwards
        ax.set_aspect("equal")
        ax.set_title(f"{self.scenario.name}: {self.status} after {self.ticks} ticks")
        return fig


def with_planner_params(
    scenario: Scenario, params: Mapping[str, Mapping[str, Any]], *, source: str
) -> Scenario:
    """The scenario with ``params`` (kind → {name: value}) over its planner parameters.

    Checked as the file's ``planner_params`` are, against the planner the run uses; a bad
    one raises :class:`~sass_bt.errors.SassError` naming ``source`` (``--param``).
    """
    from .errors import PlannerError, SassError
    from .planning import registry

    merged = {kind: dict(values) for kind, values in scenario.planner_params.items()}
    for kind, values in params.items():
        name = scenario.planners.get(kind)
        if name is None:
            known = ", ".join(sorted(scenario.planners))
            raise SassError(f"unknown planner kind '{kind}'", place=source, fix=f"use {known}")
        merged[kind] = {**merged.get(kind, {}), **values}
        try:
            registry.create(kind, name, merged[kind])
        except PlannerError as exc:
            raise SassError(exc.problem, place=f"{source} {kind}", fix=exc.fix) from None
    return dataclasses.replace(scenario, planner_params=merged)


def run(
    scenario: str | Path | Scenario,
    *,
    law: str | None = None,
    planners: Mapping[str, str] | None = None,
    planner_params: Mapping[str, Mapping[str, Any]] | None = None,
    seed: int | None = None,
    tree: str | Path | None = None,
    progress: bool = False,
    debug_blackboard: bool = False,
) -> Result:
    """Run a scenario (a file, or a loaded :class:`~sass_bt.scenario.schema.Scenario`).

    ``law``, ``planners`` (kind → id), ``planner_params`` (kind → {name: value}) and
    ``seed`` replace the scenario's, checked like the file's; ``tree`` is a YAML or
    BehaviorTree.CPP XML tree file, relative to the current directory.
    ``debug_blackboard`` runs the ports through py_trees' blackboard Clients (access checks,
    the activity stream in :attr:`Result.blackboard_activity`), slower, same trace.
    """
    import contextlib

    from .behaviours import ports
    from .scenario.schema import Scenario, build_scenario
    from .sim.simulation import Simulation
    from .yamlio import load_yaml

    if isinstance(scenario, Scenario):
        if law or planners or planner_params or seed is not None:
            raise TypeError("law, planners, planner_params and seed apply to a scenario file")
        loaded = scenario
    else:
        data, lines = load_yaml(scenario)
        loaded = build_scenario(
            data,
            lines=lines,
            path=str(scenario),
            law=law,
            seed=seed,
            planners=dict(planners) if planners else None,
        )
        if planners:  # parameters the file wrote for the planner swapped out: say so
            import warnings

            from .cli.common import dropped_params_notes

            via = "planner_params={{'{kind}': {{NAME: VALUE}}}}"
            for note in dropped_params_notes(str(scenario), loaded, dict(planners), via=via):
                warnings.warn(note.replace("--planner ", "planners: "), stacklevel=2)
        if planner_params:
            loaded = with_planner_params(loaded, planner_params, source="planner_params")
    activity: tuple[Any, ...] = ()
    with ports.debug_blackboard() if debug_blackboard else contextlib.nullcontext() as stream:
        sim = Simulation(loaded, tree=Path(tree).resolve() if tree else None)
        result = sim.run(progress=progress)
        if stream is not None:
            activity = tuple(stream.data)
    t = result.trace
    n = t.n
    trace = Trace(
        ticks=np.array(t.ticks, dtype=np.int64),
        positions=t.position_array(),
        battery=np.array(t.batteries) if t.batteries else np.zeros((0, n)),
        tasks=np.array(t.tasks) if t.tasks else np.zeros((0, n), dtype=np.int64),
        alive=np.array(t.alive) if t.alive else np.zeros((0, n), dtype=bool),
        stages=np.array(t.stages, dtype=str) if t.stages else np.zeros((0, n), dtype=str),
    )
    return Result(result.status, result.ticks, result.summary, trace, loaded, activity)


def experiment(
    spec: str | Path,
    *,
    out: str | Path | None = None,
    trials: int | None = None,
    backend: str = "local",
    workers: int | None = None,
    progress: bool = False,
) -> Any:
    """Run an experiment file (``sass experiment run``) and return its results table.

    ``out`` keeps the results (and resumes a run there); without it they go to a temporary
    directory. ``trials`` runs only the first trials of each cell, as ``--trials``.
    """
    from .experiments import table as results_table
    from .experiments.backends import make_backend
    from .experiments.runner import run_suite
    from .experiments.spec import load_suite

    suite = load_suite(spec)
    if trials is not None:
        suite = suite.first_trials(trials)
    chosen = make_backend(backend, workers=workers)
    with tempfile.TemporaryDirectory(prefix="sass-experiment-") as scratch:
        where = Path(out) if out is not None else Path(scratch)
        run_suite(suite, where, backend=chosen, progress=progress)
        return table(results_table.read(where))


__all__ = ["Result", "Trace", "experiment", "run", "table", "with_planner_params"]
