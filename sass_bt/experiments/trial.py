"""One trial: a cell's scenario run with one seed; what a worker process runs.

:func:`run_trial` never raises for a failing run: the error becomes part of the record, so
one bad trial does not stop a sweep. Everything in a record except ``elapsed_s`` and
``worker`` is a function of the trial alone, whichever process or machine ran it. A record
holds every metric, whatever the experiment keeps, so the trial can serve any file.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import socket
import time
import traceback
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..scenario.schema import Scenario

ERROR = "error"


@dataclasses.dataclass(frozen=True)
class Trial:
    trial_id: str
    experiment: str
    cell: int
    label: str
    axes: dict[str, Any]
    seed: int
    scenario_path: str
    data: dict[str, Any]
    metrics: tuple[str, ...]
    allowed_imports: tuple[str, ...] = ()
    """Modules the person running the sweep allowed ``module:Class`` names from; a worker
    process (local or remote) applies the same permission, and no more."""


def canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def _plain(value: Any) -> Any:
    """``value`` as JSON types: dataclasses, arrays, tuples and sets included."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (frozenset, set)):
        return sorted(_plain(v) for v in value)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):
        return value.tolist()
    return value


def scenario_key(scenario: Scenario) -> dict[str, Any]:
    """What a run depends on: the built scenario, its seed included, without its name."""
    from ..scenario.schema import PROJECT_ROOT, resolve_path

    key = _plain(scenario)
    for cosmetic in ("name", "path"):
        key.pop(cosmetic, None)
    tree = resolve_path(scenario.tree, scenario.path).resolve()
    with contextlib.suppress(ValueError):
        tree = tree.relative_to(PROJECT_ROOT)
    key["tree"] = str(tree)
    return key


def trial_id(scenario: Scenario) -> str:
    """A stable id: the hash of the built scenario (seed included).

    Two cells that make the same simulation (``task_order: '123'`` and the default order,
    say) share one id, so the run is made once and both rows show it.
    """
    text = canonical(scenario_key(scenario))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def base_record(trial: Trial) -> dict[str, Any]:
    return {
        "trial_id": trial.trial_id,
        "experiment": trial.experiment,
        "cell": trial.cell,
        "label": trial.label,
        "axes": dict(trial.axes),
        "seed": trial.seed,
    }


def error_record(trial: Trial, error: str, detail: str = "") -> dict[str, Any]:
    return {
        **base_record(trial),
        "status": ERROR,
        "error": error,
        "metrics": {},
        "traceback": detail,
        "elapsed_s": 0.0,
        "worker": "",
    }


def run_trial(trial: Trial) -> dict[str, Any]:
    """Run one trial; return its record (metrics, or the error it raised)."""
    from ..planning import registry
    from ..scenario.schema import PROJECT_ROOT, build_scenario
    from ..sim.simulation import Simulation
    from .metrics import METRICS, measure

    start = time.perf_counter()
    path = Path(trial.scenario_path)
    if not path.is_absolute():
        path = PROJECT_ROOT / path
    try:
        with registry.allowing(*trial.allowed_imports):
            scenario = build_scenario(trial.data, path=str(path), seed=trial.seed)
            result = Simulation(scenario).run(progress=False)
        metrics = measure(result.summary, tuple(METRICS))  # all: a trial may serve two files
        record = {
            **base_record(trial),
            "status": result.status,
            "error": "",
            "metrics": metrics,
            "traceback": "",
        }
    except Exception as exc:  # a failing trial is data, not the end of the sweep
        record = error_record(
            trial, f"{type(exc).__name__}: {exc}".splitlines()[0], traceback.format_exc()
        )
    record["elapsed_s"] = round(time.perf_counter() - start, 3)
    record["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return record
