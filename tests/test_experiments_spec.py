"""Experiment files: the paper's load, malformed ones fail with file, line and field."""

from __future__ import annotations

import dataclasses
import functools
import subprocess
import sys
from pathlib import Path

import pytest

from sass_bt.errors import SassError
from sass_bt.experiments import Suite, load_suite
from sass_bt.experiments.trial import trial_id
from sass_bt.scenario.schema import build_scenario
from sass_bt.yamlio import load_yaml

ROOT = Path(__file__).resolve().parent.parent
EXPERIMENTS = ROOT / "scenarios" / "experiments"

GOOD = """\
format: 1
name: tiny
scenario: scenarios/r5-t1.yaml
seeds: [1, 2]
overrides: {tick_limit: 60}
sweep:
  law: [Low_E, High_E]
metrics: [conflicts.total, energy.total]
"""


@functools.cache
def paper_file(name: str) -> Suite:
    """A file of scenarios/experiments, loaded once for every test that reads it."""
    return load_suite(EXPERIMENTS / f"{name}.yaml")


def write(tmp_path: Path, text: str, name: str = "exp.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("name", "experiments", "trials", "unique"),
    [
        # static, laws and scale: the faithful cells and the improved planner's beside them
        ("static", 1, 100, 100),
        ("scale", 1, 80, 80),
        ("laws", 1, 100, 100),
        ("task-order", 1, 60, 60),
        ("dynamic", 1, 90, 90),
        # task order 123 is the static case's own order: those 20 trials are run once
        ("paper", 5, 430, 410),
    ],
)
def test_paper_experiment_files_load(name: str, experiments: int, trials: int, unique: int) -> None:
    suite = paper_file(name)
    assert len(suite.experiments) == experiments
    assert all(len(e.seeds) == 10 for e in suite.experiments)
    ids = [t.trial_id for t in suite.trials()]
    assert len(ids) == trials
    assert len(set(ids)) == unique


def test_the_same_simulation_has_the_same_id_in_every_file() -> None:
    static = {(t.label, t.seed): t.trial_id for t in paper_file("static").trials()}
    order = {(t.label, t.seed): t.trial_id for t in paper_file("task-order").trials()}
    assert order[("distance-matrix 123", 3)] == static[("Low_E", 3)]
    assert order[("cata-u 123", 3)] == static[("CATA_U", 3)]
    assert order[("distance-matrix 231", 3)] not in static.values()
    assert static[("Low_E", 3)] != static[("Low_E", 4)]


def test_dynamic_has_the_nine_rows_of_table_ii() -> None:
    (exp,) = paper_file("dynamic").experiments
    rows = {
        (Path(c.axes["scenario"]).stem, c.axes["law"], c.axes["conflict_handling"])
        for c in exp.cells
    }
    assert len(rows) == 9
    assert ("dynamic-1-1-1", "High_E", True) in rows
    assert ("dynamic-2-1", "T+Low_E", False) in rows
    trees = {c.data["tree"] for c in exp.cells}
    assert trees == {"trees/sass.yaml", "trees/sass-no-conflict.yaml"}


def test_axes_edit_the_scenario(tmp_path: Path) -> None:
    text = GOOD.replace(
        "  law: [Low_E, High_E]\n",
        "  law: Low_E\n  formation: [distance-matrix, cata-u]\n  battery_std: 30\n"
        "  message_loss: 0.1\n  set.comm.max_rounds: 20\n  label: '{formation}'\n",
    )
    (exp,) = load_suite(write(tmp_path, text)).experiments
    assert [c.label for c in exp.cells] == ["distance-matrix", "cata-u"]
    data = exp.cells[1].data
    assert data["planners"]["formation"] == "cata-u"
    assert data["robots"]["battery"] == {"distribution": "normal", "mean": 90, "std": 30.0}
    assert data["comm"] == {"loss": 0.1, "max_rounds": 20}
    assert data["tick_limit"] == 60


def test_trial_ids_ignore_names_and_follow_what_the_run_depends_on(tmp_path: Path) -> None:
    base = load_suite(write(tmp_path, GOOD)).trials()
    renamed = load_suite(
        write(tmp_path, GOOD.replace("name: tiny", "name: renamed\ndescription: same runs"))
    ).trials()
    assert [t.trial_id for t in renamed] == [t.trial_id for t in base]
    longer = load_suite(write(tmp_path, GOOD.replace("tick_limit: 60", "tick_limit: 61")))
    assert not {t.trial_id for t in longer.trials()} & {t.trial_id for t in base}
    data, _ = load_yaml(ROOT / "scenarios" / "r5-t1.yaml")
    scenario = build_scenario(data, path=str(ROOT / "scenarios" / "r5-t1.yaml"), seed=1)
    assert trial_id(scenario) == trial_id(dataclasses.replace(scenario, name="other"))
    assert trial_id(scenario) != trial_id(dataclasses.replace(scenario, law="High_E"))


def test_suite_seeds_replace_the_included(tmp_path: Path) -> None:
    write(tmp_path, GOOD, "a.yaml")
    write(tmp_path, GOOD.replace("name: tiny", "name: other"), "b.yaml")
    suite = load_suite(
        write(tmp_path, "format: 1\ninclude: [a.yaml, b.yaml]\ntrials: 3\n", "s.yaml")
    )
    assert [e.name for e in suite.experiments] == ["tiny", "other"]
    assert [e.seeds for e in suite.experiments] == [(1, 2, 3), (1, 2, 3)]
    assert len(suite.first_trials(1).trials()) == 4


BAD = [
    # (replace this, with this, expected line, expected text)
    (
        "  law: [Low_E, High_E]",
        "  lwa: [Low_E, High_E]",
        7,
        "unknown axis 'lwa' (did you mean 'law'?",
    ),
    (
        "[conflicts.total, energy.total]",
        "[conflicts.total, energy.totl]",
        8,
        "unknown metric 'energy.totl'",
    ),
    ("  law: [Low_E, High_E]", "  law: []", 7, "empty sweep: axis 'law' has no values"),
    ("sweep:\n  law: [Low_E, High_E]", "sweep: []", 6, "empty sweep"),
    ("sweep:\n  law: [Low_E, High_E]", "sweep: {}", 6, "empty sweep"),
    ("  law: [Low_E, High_E]", "  law: [Low_E, Hihg_E]", 7, "unknown value 'Hihg_E'"),
    ("  law: [Low_E, High_E]", "  formation: [nope]", 7, "unknown formation planner 'nope'"),
    ("seeds: [1, 2]", "seeds: []", 4, "the seed list is empty"),
    ("seeds: [1, 2]", "seeds: {start: 1}", 4, "expected an integer >= 1"),
    (
        "scenario: scenarios/r5-t1.yaml",
        "scenario: scenarios/nope.yaml",
        3,
        "scenario file 'scenarios/nope.yaml' not found",
    ),
    ("name: tiny", "name: tiny\ncolour: red", 3, "unknown field 'colour'"),
    (
        "overrides: {tick_limit: 60}",
        "overrides: {tick_limit: -1}",
        6,
        "tick_limit: -1 is out of range",
    ),
    (
        "  law: [Low_E, High_E]",
        "  law: [Low_E, High_E]\n  tree: [trees/nope.yaml]",
        6,
        "tree file 'trees/nope.yaml' not found",
    ),
    ("  law: [Low_E, High_E]", "  law: Low_E: High_E", 7, "YAML syntax error"),
    ("  law: [Low_E, High_E]", "  law: [Low_E, Low_E]", 7, "lists 'Low_E' twice"),
    (
        "sweep:\n  law: [Low_E, High_E]",
        "sweep:\n  - {law: Low_E}\n  - {law: Low_E, task_order: '1'}",
        8,
        "cell 'Low_E 1' makes the same simulation as cell 'Low_E'",
    ),
    (
        "metrics: [conflicts.total, energy.total]",
        "figures: [{name: f, metrics: [ticks]}]\nmetrics: [energy.total]",
        8,
        "metric 'ticks' is not kept",
    ),
]


@pytest.mark.parametrize(("old", "new", "line", "text"), BAD, ids=[b[3][:30] for b in BAD])
def test_malformed_files_name_file_line_and_field(
    tmp_path: Path, old: str, new: str, line: int, text: str
) -> None:
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new))
    with pytest.raises(SassError) as err:
        load_suite(path)
    message = str(err.value)
    assert message.startswith(f"{path}:{line}: "), message
    assert text in message


def test_a_malformed_file_starts_nothing(tmp_path: Path) -> None:
    path = write(tmp_path, GOOD.replace("law: [", "lwa: ["))
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-m", "sass_bt.cli", "experiment", "run", str(path), "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
    )
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0] == (
        f"sass: error: {path}:7: sweep.lwa: unknown axis 'lwa' (did you mean 'law'? "
        "known: battery_mean, battery_std, comm_range, conflict_handling, formation, label, "
        "law, message_loss, robots, routing, scenario, selection, set.<field>, task_order, "
        "tasks, tick_limit, tree)"
    )
    assert not out.exists()
