"""Experiment sweeps: run a scenario over a grid of axes and seeds, then plot and report.

An experiment file (``scenarios/experiments/*.yaml``) names a base scenario, the axes to
sweep, the seeds and the metrics to keep (:mod:`.spec`). The runner expands it into trials
(:mod:`.trial`), skips those already in the results store (:mod:`.store`), runs the rest on a
backend (:mod:`.backends`) and writes the tidy table (:mod:`.table`). :mod:`.plot` draws the
paper's figures from the table and :mod:`.report` sets the paper's claims beside them.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .runner import RunOutcome, run_suite
    from .spec import Experiment, Suite, load_suite

__all__ = ["Experiment", "RunOutcome", "Suite", "load_suite", "run_suite"]

_HOMES = {
    "Experiment": "spec",
    "Suite": "spec",
    "load_suite": "spec",
    "RunOutcome": "runner",
    "run_suite": "runner",
}


def __getattr__(name: str) -> Any:
    """The sweep API, imported on first use: plotting or reporting a results directory
    needs none of it, nor the simulator and scipy that loading a suite imports."""
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{home}", __name__), name)
    globals()[name] = value
    return value
