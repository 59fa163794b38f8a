"""Sweeps run on local processes: the table, resuming, failing trials, figures, the report."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import pytest

from sass_bt.errors import SassError
from sass_bt.experiments import Suite, load_suite, run_suite
from sass_bt.experiments.backends import WORKER_DIED, LocalBackend
from sass_bt.experiments.plot import plot_directory
from sass_bt.experiments.report import SUPPORTED, render, write_report
from sass_bt.experiments.results import Results
from sass_bt.experiments.store import FILE, TrialStore, read_records
from sass_bt.planning import registry

SWEEP = """\
format: 1
name: tiny
scenario: scenarios/r5-t1.yaml
seeds: [1, 2]
overrides: {tick_limit: 58}
sweep:
  - {law: [Low_E, High_E], label: "{law}"}
  - {law: Low_E, formation: cata-u, label: CATA_U}
metrics: [conflicts.total, routing_waits, energy.total, energy.without_communication,
          consumed.max, consumed.min, consumed.mean, trace_sha256]
figures:
  - {name: conflicts, title: Conflicts, metrics: [conflicts.total, routing_waits]}
  - {name: table, kind: table, title: Consumed, metrics: [consumed.max, consumed.mean]}
  - {name: grouped, title: Grouped, metrics: [energy.total], x: law, group: formation}
"""


@pytest.fixture(autouse=True)
def allow_test_planners(monkeypatch: pytest.MonkeyPatch) -> None:
    """The sweeps name planners of tests/test_experiments_planners.py by module:Class."""
    monkeypatch.setenv(registry.ALLOW_ENV, "test_experiments_planners")


def _suite(tmp_path: Path, text: str = SWEEP) -> Suite:
    path = tmp_path / "tiny.yaml"
    path.write_text(text, encoding="utf-8")
    return load_suite(path)


def _csv(out: Path) -> list[dict[str, str]]:
    with (out / "results.csv").open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_sweep_writes_one_row_per_trial_and_resumes_as_a_no_op(tmp_path: Path) -> None:
    suite = _suite(tmp_path)
    out = tmp_path / "out"
    first = run_suite(suite, out, backend=LocalBackend(workers=2), progress=False)
    assert (first.total, first.ran, first.errors, first.interrupted) == (6, 6, 0, False)
    rows = _csv(out)
    assert [(r["label"], r["seed"]) for r in rows] == [
        ("Low_E", "1"),
        ("Low_E", "2"),
        ("High_E", "1"),
        ("High_E", "2"),
        ("CATA_U", "1"),
        ("CATA_U", "2"),
    ]
    assert list(rows[0]) == [
        "trial_id", "experiment", "cell", "label", "law", "formation", "seed", "status",
        "error", "conflicts.total", "routing_waits", "energy.total",
        "energy.without_communication", "consumed.max", "consumed.min", "consumed.mean",
        "trace_sha256",
    ]  # fmt: skip
    assert {r["status"] for r in rows} == {"tick_limit"}
    assert rows[4]["formation"] == "cata-u" and rows[0]["formation"] == ""
    for r in rows:
        assert float(r["energy.total"]) > float(r["energy.without_communication"]) > 0
    # seed k draws the same batteries whatever the law: the runs differ, the seeds pair up
    assert rows[0]["trace_sha256"] != rows[1]["trace_sha256"]
    table = (out / "results.csv").read_bytes()
    again = run_suite(suite, out, backend=LocalBackend(workers=2), progress=False)
    assert (again.already, again.ran) == (6, 0)
    assert (out / "results.csv").read_bytes() == table
    assert len((out / FILE).read_text().splitlines()) == 6
    jsonl = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert [r["trial_id"] for r in jsonl] == [r["trial_id"] for r in rows]
    assert isinstance(jsonl[0]["energy.total"], float)
    assert str(jsonl[0]["energy.total"]) == rows[0]["energy.total"]  # CSV floats round-trip
    # an edited file is new trials: the old records stay in the store, not in the table
    edited = _suite(tmp_path, SWEEP.replace("tick_limit: 58", "tick_limit: 57")).first_trials(1)
    with pytest.raises(SassError, match="another experiment"):
        run_suite(edited, out, backend=LocalBackend(workers=2), progress=False)
    third = run_suite(edited, out, backend=LocalBackend(workers=2), progress=False, append=True)
    assert (third.already, third.ran, third.other) == (0, 3, 6)
    assert len(_csv(out)) == 3


def test_a_failing_trial_is_recorded_and_does_not_stop_the_others(tmp_path: Path) -> None:
    text = SWEEP.replace(
        "formation: cata-u, label: CATA_U}",
        "formation: 'test_experiments_planners:ExplodingFormation', label: boom}",
    ).split("figures:")[0]
    suite = _suite(tmp_path, text)
    out = tmp_path / "out"
    outcome = run_suite(suite, out, backend=LocalBackend(workers=2), progress=False)
    assert (outcome.total, outcome.recorded, outcome.errors) == (6, 6, 2)
    rows = {(r["label"], r["seed"]): r for r in _csv(out)}
    for seed in ("1", "2"):
        assert rows[("Low_E", seed)]["status"] == "tick_limit"
        assert rows[("High_E", seed)]["status"] == "tick_limit"
        boom = rows[("boom", seed)]
        assert boom["status"] == "error"
        assert boom["error"] == "RuntimeError: formation planner exploded on purpose"
        assert boom["conflicts.total"] == ""
    assert "Traceback" in read_records(out)[boom["trial_id"]]["traceback"]
    # an error counts as done; --retry-errors runs it again (and it fails again)
    assert run_suite(suite, out, backend=LocalBackend(workers=2), progress=False).ran == 0
    retried = run_suite(
        suite, out, backend=LocalBackend(workers=2), progress=False, retry_errors=True
    )
    assert (retried.ran, retried.errors) == (2, 2)
    assert len(_csv(out)) == 6


def test_a_trial_that_kills_its_worker_is_recorded_and_the_others_finish(
    tmp_path: Path,
) -> None:
    text = (
        SWEEP.replace("seeds: [1, 2]", "seeds: [1]")
        .replace(
            "formation: cata-u, label: CATA_U}",
            "formation: 'test_experiments_planners:CrashingFormation', label: crash}",
        )
        .split("figures:")[0]
    )
    out = tmp_path / "out"
    outcome = run_suite(
        _suite(tmp_path, text), out, backend=LocalBackend(workers=2), progress=False
    )
    assert (outcome.total, outcome.recorded, outcome.errors) == (3, 3, 1)
    rows = {r["label"]: r for r in _csv(out)}
    assert rows["Low_E"]["status"] == rows["High_E"]["status"] == "tick_limit"
    assert (rows["crash"]["status"], rows["crash"]["error"]) == ("error", WORKER_DIED)


def test_store_cuts_a_torn_line_and_refuses_a_second_writer(tmp_path: Path) -> None:
    with TrialStore(tmp_path) as store:
        store.append({"trial_id": "a", "status": "completed"})
    with (tmp_path / FILE).open("ab") as fh:
        fh.write(b'{"trial_id": "b", "sta')  # killed mid-write
    assert set(read_records(tmp_path)) == {"a"}
    with TrialStore(tmp_path) as store:
        store.append({"trial_id": "c", "status": "completed"})
        with pytest.raises(SassError, match="another 'sass experiment run'"), TrialStore(tmp_path):
            pass
    assert set(read_records(tmp_path)) == {"a", "c"}
    lines = (tmp_path / FILE).read_text().splitlines()
    assert [json.loads(line)["trial_id"] for line in lines] == ["a", "c"]


def test_plot_and_report_of_a_small_sweep(tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_suite(_suite(tmp_path), out, backend=LocalBackend(workers=2), progress=False)
    written = plot_directory(out)
    names = sorted(p.name for p in written)
    assert names == [
        f"tiny-{f}.{ext}" for f in ("conflicts", "grouped", "table") for ext in ("png", "svg")
    ]
    for p in written:
        assert p.stat().st_size > 1000
    svg = (out / "figures" / "tiny-table.svg").read_bytes()
    assert b"<svg" in svg
    plot_directory(out, formats=("svg",))
    assert (out / "figures" / "tiny-table.svg").read_bytes() == svg  # reproducible bytes
    report = write_report(out).read_text(encoding="utf-8")
    assert "## The claims" in report
    assert "## Table II" in report
    assert "| 1+1+1 | High_E | ✓ | 69.42 | 55.52 | 64.18 | not run" in report
    assert "### tiny" in report
    assert "not measured" in report  # the paper's experiments are not in this run


def _fake_results(tmp_path: Path, values: dict[str, list[float]], shares: list[float]) -> Path:
    """A results directory of a 'static' experiment, written by hand."""
    cells: list[dict[str, Any]] = [
        {"index": i, "label": label, "axes": {"law": label}} for i, label in enumerate(values)
    ]
    seeds = list(range(1, len(shares) + 1))
    suite = {
        "name": "fake",
        "description": "",
        "path": str(tmp_path / "fake.yaml"),
        "axes": ["law"],
        "metrics": ["conflicts.total", "energy.total", "energy.communication_share"],
        "experiments": [
            {
                "name": "static",
                "description": "fake static",
                "path": "",
                "seeds": seeds,
                "metrics": ["conflicts.total", "energy.total", "energy.communication_share"],
                "axes": ["law"],
                "cells": cells,
                "figures": [],
            }
        ],
    }
    (tmp_path / "experiment.json").write_text(json.dumps({"suite": suite, "runs": []}))
    rows = []
    for cell in cells:
        for k, seed in enumerate(seeds):
            v = values[str(cell["label"])][k]
            rows.append(
                {
                    "trial_id": f"{cell['index']}-{seed}",
                    "experiment": "static",
                    "cell": cell["index"],
                    "label": cell["label"],
                    "law": cell["label"],
                    "seed": seed,
                    "status": "completed",
                    "error": "",
                    "conflicts.total": v,
                    "energy.total": 500 + v,
                    "energy.communication_share": shares[k],
                }
            )
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return tmp_path


def test_report_verdicts_follow_the_numbers(tmp_path: Path) -> None:
    low = [10.0, 12, 11, 9, 13, 10, 12, 11, 10, 12]
    high = [v + 5 + k % 3 for k, v in enumerate(low)]
    best = [v - 2 - k % 2 for k, v in enumerate(low)]
    res = Results(
        _fake_results(
            tmp_path,
            {"Low_E": low, "High_E": high, "T+Low_E": best, "T+High_E": high},
            [0.3, 0.35, 0.33, 0.31, 0.36, 0.32, 0.34, 0.3, 0.33, 0.35],
        )
    )
    text = render(res)
    table = text.split("## The claims")[1].split("###")[0]
    rows = [line for line in table.splitlines() if line.startswith("| ")][1:]
    # Low-energy laws (and T+Low_E against the rest): fewer conflicts.
    assert rows[0].endswith(f"**faithful: {SUPPORTED}** |")
    assert "faithful 32.9 %" in rows[3] and rows[3].endswith(f"**faithful: {SUPPORTED}** |")
    assert rows[1].endswith("**not measured** |")  # no CATA_U cell in this fake
    assert "lower in 10/10 seeds" in text


def test_report_says_not_supported_when_the_laws_swap(tmp_path: Path) -> None:
    low = [10.0, 12, 11, 9, 13, 10, 12, 11, 10, 12]
    high = [v - 4 for v in low]
    res = Results(
        _fake_results(
            tmp_path,
            {"Low_E": low, "High_E": high, "T+Low_E": low, "T+High_E": low},
            [0.03] * 10,
        )
    )
    text = render(res)
    assert "**contradicted**" in text
    assert "faithful 3.0 %" in text
    assert "identical" in text  # T+Low_E and T+High_E gave the same numbers in every seed


def test_a_trial_shared_by_two_experiments_runs_once_and_shows_in_both(tmp_path: Path) -> None:
    one = SWEEP.replace("seeds: [1, 2]", "seeds: [1]").split("figures:")[0]
    (tmp_path / "a.yaml").write_text(one, encoding="utf-8")
    (tmp_path / "b.yaml").write_text(one.replace("name: tiny", "name: again"), encoding="utf-8")
    (tmp_path / "s.yaml").write_text("format: 1\ninclude: [a.yaml, b.yaml]\n", encoding="utf-8")
    out = tmp_path / "out"
    outcome = run_suite(
        load_suite(tmp_path / "s.yaml"), out, backend=LocalBackend(workers=2), progress=False
    )
    assert (outcome.total, outcome.ran) == (3, 3)
    rows = _csv(out)
    assert [r["experiment"] for r in rows] == ["tiny"] * 3 + ["again"] * 3
    for a, b in zip(rows[:3], rows[3:], strict=True):
        assert a["trial_id"] == b["trial_id"]
        assert {k: v for k, v in a.items() if k != "experiment"} == {
            k: v for k, v in b.items() if k != "experiment"
        }


def test_law_order_compares_our_ranking_with_the_papers(monkeypatch: pytest.MonkeyPatch) -> None:
    from sass_bt.experiments import report

    # Ours: the paper's 1+1+1 means reversed, so the order is the paper's backwards.
    paper = {
        law: mean
        for style, law, conflict, _, _, mean in report.PAPER_TABLE_II
        if style == "1+1+1" and conflict
    }
    reversed_means = dict(
        zip(sorted(paper, key=paper.get), sorted(paper.values(), reverse=True), strict=True)
    )
    monkeypatch.setattr(report, "_find_style", lambda res, stem, law, conflict: {"law": law})
    monkeypatch.setattr(report, "_mean", lambda res, exp, axes, metric: reversed_means[axes["law"]])
    (line,) = [x for x in report._law_order(None) if x]  # type: ignore[arg-type]
    assert "Kendall τ = -1.00 over 4 laws" in line
    assert "paper Low_E < T+Low_E < T+High_E < High_E" in line
    assert "ours High_E < T+High_E < T+Low_E < Low_E" in line
