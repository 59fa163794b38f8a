"""Experiment sweeps: run a scenario over a grid of axes and seeds, then plot and report.

An experiment file (``scenarios/experiments/*.yaml``) names a base scenario, the axes to
sweep, the seeds and the metrics to keep (:mod:`.spec`). The runner expands it into trials
(:mod:`.trial`), skips those already in the results store (:mod:`.store`), runs the rest on a
backend (:mod:`.backends`) and writes the tidy table (:mod:`.table`). :mod:`.plot` draws the
paper's figures from the table and :mod:`.report` sets the paper's claims beside them.
"""

from .runner import RunOutcome, run_suite
from .spec import Experiment, Suite, load_suite

__all__ = ["Experiment", "RunOutcome", "Suite", "load_suite", "run_suite"]
