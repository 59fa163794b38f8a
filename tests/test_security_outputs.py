"""Outputs: checked before the work, written whole, never stale, never mixed."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from sass_bt.cli.app import main
from sass_bt.outputs import atomic

ROOT = Path(__file__).resolve().parent.parent


def _scenario(tmp_path: Path) -> Path:
    data = yaml.safe_load((ROOT / "scenarios" / "r5-t1.yaml").read_text(encoding="utf-8"))
    data["tick_limit"] = 15
    data["tree"] = str(ROOT / "trees" / "sass.yaml")
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def _one_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "Traceback" not in err[0]
    return err[0]


def test_run_out_replaces_every_file_and_leaves_no_stale_trace(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "trace.csv").write_text("an older run's trace\n", encoding="utf-8")
    (out / "notes.txt").write_text("mine\n", encoding="utf-8")
    code = main(["run", str(_scenario(tmp_path)), "--quiet", "--out", str(out), "--no-trace"])
    printed = capsys.readouterr().out
    assert code == 3  # the short tick limit
    assert sorted(p.name for p in out.iterdir()) == [
        "notes.txt",
        "results.json",
        "timeline.json.gz",
        "trajectories.png",
        "tree_status.json.gz",
    ]
    assert json.loads((out / "results.json").read_text(encoding="utf-8"))["ticks"] == 15
    assert "removed trace.csv" in printed


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda d: (d / "f").write_text("x"), "is a file"),
        (lambda d: d.chmod(0o500), "cannot write"),
    ],
    ids=["out-is-a-file", "out-not-writable"],
)
def test_run_out_is_checked_before_simulating(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], make, needle: str
) -> None:  # type: ignore[no-untyped-def]
    target = tmp_path / "d"
    target.mkdir()
    make(target)
    out = target / "f" if needle == "is a file" else target / "sub"
    try:
        code = main(["run", str(_scenario(tmp_path)), "--quiet", "--out", str(out)])
    finally:
        target.chmod(0o700)
    if needle == "cannot write" and code == 3:
        pytest.skip("running as a user who may write anywhere (root)")
    line = _one_line(capsys)
    assert code == 2
    assert line.startswith("sass: error: --out: ") and needle in line


def test_an_interrupted_write_leaves_no_file_under_its_final_name(tmp_path: Path) -> None:
    final = tmp_path / "results.json"
    final.write_text("old, complete\n", encoding="utf-8")
    with pytest.raises(KeyboardInterrupt), atomic(final) as tmp:
        tmp.write_text("half", encoding="utf-8")
        raise KeyboardInterrupt
    assert final.read_text(encoding="utf-8") == "old, complete\n"
    assert [p.name for p in tmp_path.iterdir()] == ["results.json"]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["tree", "export", "trees/sass.yaml", "--xml", "-o", "{tmp}"], "is a directory"),
        (
            ["tree", "export", "trees/sass.yaml", "--xml", "-o", "{tmp}/missing/t.xml"],
            "does not exist",
        ),
    ],
    ids=["o-is-directory", "o-in-missing-directory"],
)
def test_dash_o_is_checked(
    argv: list[str], needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = [str(ROOT / a) if a.startswith("trees/") else a.format(tmp=tmp_path) for a in argv]
    assert main(args) == 2
    line = _one_line(capsys)
    assert "-o" in line and needle in line
    assert list(tmp_path.iterdir()) == []


EXPERIMENT = """format: 1
name: {name}
scenario: {scenario}
seeds: [1]
sweep: {{law: [Low_E]}}
"""


def test_experiment_stores_are_not_mixed_and_damage_is_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = _scenario(tmp_path)
    first = tmp_path / "first.yaml"
    first.write_text(EXPERIMENT.format(name="first", scenario=scenario), encoding="utf-8")
    other = tmp_path / "other.yaml"
    other.write_text(EXPERIMENT.format(name="other", scenario=scenario), encoding="utf-8")
    out = tmp_path / "out"
    run = ["experiment", "run", "--quiet", "--workers", "1", "--out", str(out)]
    assert main([*run[:2], str(first), *run[2:]]) == 0
    capsys.readouterr()

    # another experiment into the same directory: refused, with the way out
    assert main([*run[:2], str(other), *run[2:]]) == 2
    line = _one_line(capsys)
    assert str(out) in line and "another experiment" in line
    assert "--out" in line and "--append" in line and "--force" in line

    # a damaged store line: named, and its trial is run again
    store = out / "trials.jsonl"
    store.write_text("{not json\n" + store.read_text(encoding="utf-8"), encoding="utf-8")
    results = out / "results.jsonl"
    good = results.read_text(encoding="utf-8")
    results.write_text(good + "{damaged\n", encoding="utf-8")
    for sub in (["experiment", "plot", str(out)], ["experiment", "report", str(out)]):
        assert main(sub) == 2
        line = _one_line(capsys)
        assert f"{results}:2: damaged line" in line
    (out / "experiment.json").write_text('{"suite": ', encoding="utf-8")
    assert main(["experiment", "report", str(out)]) == 2
    assert f"{out / 'experiment.json'}:1: damaged" in _one_line(capsys)
    assert main([*run[:2], str(first), *run[2:], "--force"]) == 0
    assert json.loads(results.read_text(encoding="utf-8").splitlines()[0])["law"] == "Low_E"
    capsys.readouterr()
    store.write_text('{"trial_id": "torn in the mid\n', encoding="utf-8")
    assert main([*run[:2], str(first), *run[2:]]) == 0
    captured = capsys.readouterr()
    assert f"{store}:1: damaged record skipped; a trial it held is run again" in captured.err
    assert "1/1 trials recorded (0 from before, 1 run now" in captured.out
