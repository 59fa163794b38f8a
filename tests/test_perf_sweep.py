"""The sweep's throughput work changes no result: worker processes run many trials each and
give the records a serial run gives; the report's fast Wilcoxon test is scipy's."""

from __future__ import annotations

import random
from pathlib import Path
from typing import Any

import pytest

from sass_bt.experiments import load_suite, run_suite
from sass_bt.experiments import report as report_mod
from sass_bt.experiments.backends import LocalBackend
from sass_bt.experiments.store import read_records
from sass_bt.experiments.trial import Trial, run_trial

SWEEP = """\
format: 1
name: perf-sweep
scenario: scenarios/r5-t1.yaml
seeds: {start: 1, count: 3}
overrides: {tick_limit: 60}
sweep: {law: [Low_E, T+High_E]}
metrics: [conflicts.total, energy.total, consumed.mean, trace_sha256]
"""
WALL_CLOCK = ("elapsed_s", "worker")
"""The only fields of a record that depend on where and when the trial ran."""


def _trials(tmp_path: Path) -> list[Trial]:
    path = tmp_path / "perf-sweep.yaml"
    path.write_text(SWEEP, encoding="utf-8")
    return load_suite(path).trials()


def _without_clock(record: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in record.items() if k not in WALL_CLOCK}


def test_workers_run_several_trials_each_and_match_a_serial_run(tmp_path: Path) -> None:
    trials = _trials(tmp_path)
    assert len(trials) == 6
    serial = {t.trial_id: _without_clock(run_trial(t)) for t in trials}
    pooled: list[dict[str, Any]] = []
    LocalBackend(workers=2).run(trials, pooled.append)
    assert sorted(r["trial_id"] for r in pooled) == sorted(serial)
    assert all(r["status"] != "error" and r["metrics"] for r in pooled)
    # the pool keeps its processes: six trials, at most two worker processes
    workers = {r["worker"] for r in pooled}
    assert 1 <= len(workers) <= 2
    for record in pooled:
        assert _without_clock(record) == serial[record["trial_id"]]


def test_a_resumed_sweep_stores_what_one_uninterrupted_run_stores(tmp_path: Path) -> None:
    path = tmp_path / "perf-sweep.yaml"
    path.write_text(SWEEP, encoding="utf-8")
    suite = load_suite(path)
    whole = run_suite(suite, tmp_path / "whole", backend=LocalBackend(workers=2), progress=False)
    # a first run of one seed, then the full suite into the same directory: only the rest runs
    first = run_suite(
        suite.first_trials(1), tmp_path / "parts", backend=LocalBackend(workers=2), progress=False
    )
    rest = run_suite(suite, tmp_path / "parts", backend=LocalBackend(workers=2), progress=False)
    assert (whole.ran, first.ran, rest.already, rest.ran) == (6, 2, 2, 4)
    a = {k: _without_clock(v) for k, v in read_records(tmp_path / "whole").items()}
    b = {k: _without_clock(v) for k, v in read_records(tmp_path / "parts").items()}
    assert a == b
    assert len(a) == 6


def _samples() -> list[list[float]]:
    """Paired differences of every shape the report meets: counts with ties, zeros, one
    pair, all equal in size, untied reals, and more pairs than the exact limit."""
    rng = random.Random(12)
    out: list[list[float]] = [
        [1.0],
        [-2.0, 2.0],
        [3.0, 3.0, 3.0, 3.0],
        [0.0, 0.0, 1.0, -1.0, 2.0],
        [5.0, -1.0, 2.0, 2.0, 7.0, 7.0, -3.0, 4.0, 1.0, 6.0],
    ]
    for _ in range(60):
        n = rng.randint(2, 16)
        pool = [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 0.5, -0.5]
        out.append(
            [rng.choice(pool) if rng.random() < 0.7 else rng.uniform(-4, 4) for _ in range(n)]
        )
    return out


def _scipy_p(diffs: list[float]) -> float | None:
    from scipy.stats import wilcoxon

    nonzero = [d for d in diffs if d != 0]
    return float(wilcoxon(nonzero).pvalue) if nonzero else None


def test_the_reports_wilcoxon_p_values_are_scipys() -> None:
    samples = _samples()
    tied_small = [
        s
        for s in samples
        if 0 < len([d for d in s if d]) <= 13
        and len({abs(d) for d in s if d}) < len([d for d in s if d])
    ]
    assert len(tied_small) > 20  # the fast path is exercised, not only scipy's own
    for diffs in samples:
        assert report_mod._wilcoxon(diffs) == _scipy_p(diffs), diffs


def test_tied_small_samples_do_not_go_through_scipys_flip_by_flip_test(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import scipy.stats

    expected = _scipy_p([2.0, 2.0, -1.0, 3.0, 3.0, 1.0])

    def refuse(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("scipy.stats.wilcoxon called for a tied small sample")

    monkeypatch.setattr(scipy.stats, "wilcoxon", refuse)
    assert report_mod._wilcoxon([2.0, 2.0, -1.0, 0.0, 3.0, 3.0, 1.0]) == expected
