"""The replay's data: the timeline balances with the run's books, big runs are decimated,
bad run directories get one-line errors, and the page loads nothing from outside."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest

from sass_bt.cli.app import main
from sass_bt.replay import data, html, timeline

ROOT = Path(__file__).resolve().parent.parent
HEAD = "tick,robot,x,y,battery,stage,task,alive\n"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("replay") / "r5"
    assert main(["run", str(ROOT / "scenarios/r5-t1.yaml"), "--out", str(out), "--quiet"]) == 0
    return out


def test_timeline_energy_and_conflicts_balance_with_results(run_dir: Path) -> None:
    tl = timeline.read_timeline(run_dir)
    res = json.loads((run_dir / "results.json").read_text())
    cats = tl["energy"]["categories"]
    last = dict(zip(cats, tl["energy"]["cumulative"][-1], strict=True))
    assert last["move"] == pytest.approx(res["energy"]["moving"])
    assert last["idle"] == pytest.approx(res["energy"]["idle"])
    assert last["comm"] == pytest.approx(res["energy"]["communication"])
    names = tl["events"]["names"]
    for kind in ("selection", "formation", "routing"):
        counted = sum(c for _, i, _, c in tl["events"]["rows"] if names[i] == f"conflict.{kind}")
        assert counted == res["conflicts"][kind]
    assert tl["scene"]["width"] == 1500 and len(tl["scene"]["tasks"]) == 1


def test_payload_series_are_per_tick_and_sum_to_the_totals(run_dir: Path) -> None:
    run = data.load_run(run_dir)
    p = html.payload(run)
    res = run.results
    spent = dict(zip(p["energy"]["categories"], p["energy"]["spent"], strict=True))
    assert sum(spent["move"]) == pytest.approx(res["energy"]["moving"], abs=1e-4)
    assert len(spent["move"]) == len(run.ticks)
    assert sum(map(sum, (p["conflicts"] or {}).get("counts") or [])) == sum(
        res["conflicts"][k] for k in ("selection", "formation", "routing")
    )
    assert p["energy"]["labels"][:3] == ["moving", "idle", "communication"]
    pos = np.frombuffer(base64.b64decode(p["frames"]["position"]), dtype="<f4")
    np.testing.assert_allclose(pos.reshape(run.position.shape), run.position, atol=1e-3)


def test_big_runs_are_decimated_within_the_budget() -> None:
    idx = html.frame_indices(3000, 1000)
    assert len(idx) * 1000 <= html.MAX_ROBOT_FRAMES + 1000
    assert idx[0] == 0 and idx[-1] == 2999
    assert set(np.diff(idx[:-1]).tolist()) == {5}
    assert html.frame_indices(509, 20).tolist() == list(range(509))


def test_page_is_self_contained(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "page.html"
    assert main(["replay", str(run_dir), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert "<script src" not in text and "<link" not in text
    assert not re.search(r"(?:src|href)\s*=\s*[\"']?(?:https?:)?//", text)
    assert "http://" not in text and "https://" not in text
    assert '<script type="application/json" id="replay-data">' in text


def test_replay_without_timeline_needs_the_scenario(run_dir: Path, tmp_path: Path) -> None:
    old = tmp_path / "old"
    old.mkdir()
    for name in ("trace.csv", "results.json"):
        (old / name).write_bytes((run_dir / name).read_bytes())
    with pytest.raises(Exception, match="pass --scenario FILE"):
        data.load_run(old)
    run = data.load_run(old, scenario=ROOT / "scenarios/r5-t1.yaml")
    assert run.energy is None and run.n_robots == 5
    assert main(["replay", str(old), "--scenario", str(ROOT / "scenarios/r5-t1.yaml")]) == 0
    assert (old / "replay.html").stat().st_size > 10_000


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("tick,robot,x\n", ":1: header is"),
        (f"{HEAD}0,1,1.0,2.0,50.0,idle,0\n", ":2: 7 fields"),
        (f"{HEAD}0,1,one,2.0,50.0,idle,0,1\n", ":2: not a number"),
        (f"{HEAD}0,2,1.0,2.0,50.0,idle,0,1\n", ":2: robot 2 where"),
        (f"{HEAD}0,1,nan,2.0,50.0,idle,0,1\n", ":2: x, y"),
        (f"{HEAD}0,1,1.0,2.0,50.0,idle,0,1\n0,1,1.0,2.0,50.0,idle,0,1\n", ":3: robot 1 where"),
    ],
)
def test_bad_trace_is_one_line_and_exit_2(
    tmp_path: Path, run_dir: Path, text: str, problem: str, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "trace.csv").write_text(text)
    (tmp_path / "timeline.json.gz").write_bytes((run_dir / "timeline.json.gz").read_bytes())
    assert main(["replay", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert problem in err and "\n" not in err and "Traceback" not in err


def test_replay_of_a_missing_directory_is_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["replay", str(tmp_path / "nope")]) == 2
    assert "not a run directory" in capsys.readouterr().err


def test_run_replay_needs_out(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(ROOT / "scenarios/r5-t1.yaml"), "--replay", "--quiet"]) == 2
    assert "add --out DIR" in capsys.readouterr().err
