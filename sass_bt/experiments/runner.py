"""Run a suite: skip the trials already stored, run the rest, keep every finished one.

The output directory holds ``experiment.json`` (the suite as checked, and a log of the
runs into it), the store ``trials.jsonl`` and the tidy table ``results.csv`` /
``results.jsonl``. The table is rewritten at the end of every run, also an interrupted one.
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime
import hashlib
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import SassError
from . import table
from .store import FILE, SPEC_FILE, TrialStore, read_store
from .trial import ERROR

if TYPE_CHECKING:
    from .backends import Backend
    from .spec import Suite


@dataclasses.dataclass(frozen=True)
class RunOutcome:
    out: Path
    total: int
    already: int
    ran: int
    errors: int
    interrupted: bool
    elapsed_s: float
    other: int = 0
    """Records in the store that belong to no trial of this suite (another file, or an
    edited one, with ``append``): kept, but not in the table."""
    damaged: tuple[int, ...] = ()
    """Lines of the store that could not be read; their trials were run again."""

    @property
    def recorded(self) -> int:
        return self.already + self.ran


def git_state() -> dict[str, Any]:
    """The commit of the code that ran, and whether the work tree had changes."""

    from ..scenario.schema import PROJECT_ROOT

    def git(*args: str) -> str:
        done = subprocess.run(
            ["git", *args], cwd=PROJECT_ROOT, capture_output=True, text=True, timeout=10
        )
        return done.stdout.strip() if done.returncode == 0 else ""

    try:
        commit = git("rev-parse", "HEAD")
        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.SubprocessError):
        return {"commit": "", "dirty": None}
    return {"commit": commit, "dirty": dirty if commit else None}


def _log_run(out: Path, suite: Suite, run: dict[str, Any], *, finish: bool = False) -> None:
    """Write the suite and the run log; ``finish`` completes the last entry of the log."""
    path = out / SPEC_FILE
    runs: list[dict[str, Any]] = []
    if path.exists():
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except ValueError:
            old = {}
        if old.get("suite", {}).get("name") == suite.name:
            runs = list(old.get("runs", []))
    if finish and runs:
        runs[-1] = {**runs[-1], **run}
    else:
        runs.append(run)
    doc = {"suite": suite.describe(), "digest": spec_digest(suite), "runs": runs}
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def spec_digest(suite: Suite) -> str:
    """What makes two suites the same experiment: every cell's scenario, axes and label, the
    metrics and figures; not the seeds (``--trials`` runs a prefix of them) nor the path the
    file was given by."""
    plain = [
        {
            "name": e.name,
            "metrics": list(e.metrics),
            "figures": [dataclasses.asdict(f) for f in e.figures],
            "cells": [[c.label, c.axes, c.scenario_path, c.data] for c in e.cells],
        }
        for e in suite.experiments
    ]
    text = json.dumps(plain, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def _check_same_experiment(out: Path, suite: Suite, *, append: bool, force: bool) -> None:
    """Refuse to mix the results of two experiments in one directory unless asked to."""
    path = out / SPEC_FILE
    if not path.exists() or append:
        return
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
        name = str(old["suite"]["name"])
        # a directory written before digests were kept: the same experiment by name
        same = old["digest"] == spec_digest(suite) if "digest" in old else name == suite.name
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        name, same = "an unreadable experiment", False
    if same:
        return
    if force:
        for stale in (SPEC_FILE, FILE, table.CSV, table.JSONL):
            with contextlib.suppress(FileNotFoundError):
                (out / stale).unlink()
        return
    raise SassError(
        f"holds the results of another experiment ('{name}', or another version of this file)",
        file=str(out),
        fix="choose a new --out, or add --append to keep both in one store, or --force to "
        "discard the old results",
    )


def run_suite(
    suite: Suite,
    out: str | Path,
    *,
    backend: Backend,
    progress: bool = True,
    retry_errors: bool = False,
    command: str = "",
    append: bool = False,
    force: bool = False,
) -> RunOutcome:
    """Run every trial of ``suite`` that ``out`` does not hold yet; return what happened.

    A directory holding another experiment is refused unless ``append`` (keep both) or
    ``force`` (discard the old results)."""
    from tqdm import tqdm

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SassError(
            f"'{out}' is a file, not a directory", place="--out", fix="give a directory"
        )
    _check_same_experiment(out, suite, append=append, force=force)
    trials = suite.trials()
    ids = [t.trial_id for t in trials]
    start = time.perf_counter()
    with TrialStore(out) as store:
        records, damaged = read_store(out)

        def pending(trial_id: str) -> bool:
            rec = records.get(trial_id)
            return rec is None or (retry_errors and rec.get("status") == ERROR)

        # Experiments of a suite may share a trial (the same simulation): run it once.
        unique = list({t.trial_id: t for t in reversed(trials)}.values())
        todo = [t for t in unique if pending(t.trial_id)]
        already = len(unique) - len(todo)
        _log_run(
            out,
            suite,
            {
                "started": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
                "command": command,
                "backend": backend.name,
                "workers": getattr(backend, "workers", None),
                "trials": len(todo),
                "python": platform.python_version(),
                "cpus": os.cpu_count(),
                **git_state(),
            },
        )
        # Trial ids are hashes: in their order, long and short trials mix and the bar's
        # time-left estimate (mean rate so far) holds from the start.
        todo.sort(key=lambda t: t.trial_id)
        bar = tqdm(
            total=len(unique),
            initial=already,
            desc=suite.name,
            unit="trial",
            smoothing=0.0,
            disable=not progress,
            file=sys.stderr,
            dynamic_ncols=True,
        )
        ran = 0
        new_errors = 0

        def on_done(record: dict[str, Any]) -> None:
            nonlocal ran, new_errors
            store.append(record)
            records[record["trial_id"]] = record
            ran += 1
            if record.get("status") == ERROR:
                new_errors += 1
                bar.set_postfix(errors=new_errors, refresh=False)
            bar.update(1)

        interrupted = False
        try:
            backend.run(todo, on_done)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            bar.close()
            # The store is the truth: a Ctrl-C between a write and the bookkeeping after it
            # must not leave a stored trial out of the table.
            records = store.records()
            table.write(
                out,
                table.columns(suite.axes(), suite.metrics()),
                table.rows(trials, records, suite.axes(), suite.metrics()),
            )
            _log_run(
                out,
                suite,
                {
                    "elapsed_s": round(time.perf_counter() - start, 1),
                    "ran": ran,
                    "interrupted": interrupted,
                },
                finish=True,
            )
    errors = sum(1 for t in unique if records.get(t.trial_id, {}).get("status") == ERROR)
    return RunOutcome(
        out=out,
        total=len(unique),
        already=already,
        ran=ran,
        errors=errors,
        interrupted=interrupted,
        elapsed_s=time.perf_counter() - start,
        other=len(set(records) - set(ids)),
        damaged=tuple(damaged),
    )
