"""An interrupted sweep keeps every finished trial; running it again does only the rest."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

from sass_bt.experiments import load_suite, run_suite
from sass_bt.experiments.backends import LocalBackend
from sass_bt.experiments.store import FILE

ROOT = Path(__file__).resolve().parent.parent

SWEEP = """\
format: 1
name: resume
scenario: scenarios/r5-t1.yaml
seeds: {start: 1, count: 5}
overrides: {tick_limit: 62}
sweep: {law: [Low_E, T+High_E]}
metrics: [conflicts.total, energy.total, consumed.mean, trace_sha256]
"""
TOTAL = 10


def _start(experiment: Path, out: Path) -> subprocess.Popen[str]:
    """``sass experiment run`` in its own process group (it and its workers)."""
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "sass_bt.cli",
            "experiment",
            "run",
            str(experiment),
            "--out",
            str(out),
            "--workers",
            "2",
        ],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _stored(out: Path) -> list[str]:
    path = out / FILE
    if not path.exists():
        return []
    return [line for line in path.read_text(encoding="utf-8").splitlines() if line.endswith("}")]


def _wait_for(out: Path, proc: subprocess.Popen[str], count: int) -> int:
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        n = len(_stored(out))
        if n >= count or proc.poll() is not None:
            return n
        time.sleep(0.02)
    raise AssertionError("the sweep recorded nothing in two minutes")


def _ids(out: Path) -> list[str]:
    return [json.loads(line)["trial_id"] for line in _stored(out)]


def test_killed_sweep_resumes_to_the_same_table_as_an_uninterrupted_run(tmp_path: Path) -> None:
    experiment = tmp_path / "resume.yaml"
    experiment.write_text(SWEEP, encoding="utf-8")
    out = tmp_path / "killed"
    proc = _start(experiment, out)
    try:
        _wait_for(out, proc, 3)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the run and its worker processes, at once
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    before = _ids(out)
    assert 3 <= len(before) < TOTAL, "the sweep was not interrupted part way"
    with (out / FILE).open("ab") as fh:  # as if killed in the middle of writing a record
        fh.write(b'{"trial_id": "torn", "status": "compl')

    resumed = _start(experiment, out)
    stdout, stderr = resumed.communicate(timeout=120)
    assert resumed.returncode == 0, stderr
    after = _ids(out)
    assert after[: len(before)] == before  # kept, not rewritten
    assert len(after) == TOTAL == len(set(after))  # every trial once: none ran twice
    assert f"{len(before)} from before, {TOTAL - len(before)} run now" in stdout
    # the progress bar, with the time spent and the time left: "10/10 [00:02<00:00, ..."
    assert re.search(rf"{TOTAL}/{TOTAL} \[\d\d:\d\d<\d\d:\d\d", stderr), stderr

    clean = tmp_path / "clean"
    run_suite(load_suite(experiment), clean, backend=LocalBackend(workers=2), progress=False)
    assert (out / "results.csv").read_bytes() == (clean / "results.csv").read_bytes()
    assert (out / "results.jsonl").read_bytes() == (clean / "results.jsonl").read_bytes()
    rows = (clean / "results.csv").read_text(encoding="utf-8").splitlines()
    assert len(rows) == TOTAL + 1


def test_ctrl_c_keeps_the_finished_trials_and_says_how_to_resume(tmp_path: Path) -> None:
    experiment = tmp_path / "resume.yaml"
    experiment.write_text(SWEEP, encoding="utf-8")
    out = tmp_path / "out"
    proc = _start(experiment, out)
    _wait_for(out, proc, 2)
    os.killpg(proc.pid, signal.SIGINT)  # what the terminal sends on Ctrl-C
    _, stderr = proc.communicate(timeout=60)
    if proc.returncode == 0:  # finished before the signal landed; nothing to check
        return
    assert proc.returncode == 130, stderr
    assert "interrupted; every finished trial is kept" in stderr
    stored = _ids(out)
    assert 2 <= len(stored) < TOTAL
    table = (out / "results.csv").read_text(encoding="utf-8").splitlines()
    assert len(table) == len(stored) + 1  # the table of what finished was written
