"""The Python API as a notebook uses it: sass_bt.run, sass_bt.experiment, the example."""

from __future__ import annotations

import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

import sass_bt
from sass_bt import api
from sass_bt.errors import SassError
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation

ROOT = Path(__file__).resolve().parent.parent
R5 = ROOT / "scenarios" / "r5-t1.yaml"


def test_import_sass_bt_is_light() -> None:
    code = (
        "import sys, sass_bt; heavy = [m for m in ('numpy', 'py_trees', 'matplotlib', "
        "'scipy') if m in sys.modules]; print(heavy, sass_bt.__version__, callable(sass_bt.run))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["[]", "0.1.0", "True"]


def test_run_returns_status_summary_robots_trace_and_plot() -> None:
    result = sass_bt.run(R5, law="T+Low_E", seed=1, planners={"formation": "distance-matrix"})
    same = Simulation(load_scenario(R5, law="T+Low_E", seed=1)).run()
    assert (result.status, result.ticks) == ("completed", same.ticks)
    assert result.summary == same.summary
    t = result.trace
    assert t.positions.shape == (same.ticks, 5, 2)
    assert t.battery.shape == t.tasks.shape == t.alive.shape == t.stages.shape == (same.ticks, 5)
    assert np.array_equal(t.ticks, np.arange(same.ticks))  # the tick each row ends
    assert np.allclose(t.battery[-1], result.summary["battery"]["final"])
    robots = result.robots
    assert isinstance(robots, list)  # pandas is not installed here
    assert [r["robot"] for r in robots] == [1, 2, 3, 4, 5]
    travelled = np.linalg.norm(np.diff(t.positions, axis=0), axis=2).sum(axis=0)
    assert [r["distance"] for r in robots] == pytest.approx(travelled, rel=0.05)
    fig = result.plot()
    (ax,) = fig.axes
    assert len(ax.lines) == 5
    assert np.allclose(ax.lines[2].get_xydata(), t.positions[:, 2, :])
    assert ax.get_ylim() == (result.scenario.height, 0)  # canvas: y down


def test_run_checks_its_arguments_like_the_command_line() -> None:
    with pytest.raises(SassError, match="unknown formation planner 'cata_u'"):
        sass_bt.run(R5, planners={"formation": "cata_u"})
    with pytest.raises(SassError, match="formation"):
        sass_bt.run(R5, planner_params={"formation": {"no_such_parameter": 1}})


def test_planner_params_are_checked_against_the_planner_of_the_run(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SassError, match=r"planner_params formation: .*length_scale"):
        sass_bt.run(
            R5, planners={"formation": "cata-u"}, planner_params={"formation": {"length_scale": 1}}
        )
    scenario = load_scenario(R5, planners={"formation": "cata-u"})
    tuned = api.with_planner_params(scenario, {"formation": {"L": 1000}}, source="--param")
    assert tuned.planner_params["formation"] == {"L": 1000.0}
    from sass_bt.cli.app import main

    assert main(["run", str(R5), "--planner", "formation=cata-u", "--param", "formation.L=-3"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sass: error: --param formation: ") and "'L'" in err
    assert main(["run", str(R5), "--param", "formation"]) == 2
    assert "is not KIND.NAME=VALUE" in capsys.readouterr().err


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    from sass_bt.cli.app import main

    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out == f"sass {sass_bt.__version__}\n"


def test_experiment_returns_its_table(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    spec = tmp_path / "tiny.yaml"
    spec.write_text(
        f"format: 1\nname: tiny\nscenario: {R5}\nseeds: {{start: 1, count: 1}}\n"
        "sweep:\n  - {law: [Low_E, T+Low_E], label: '{law}'}\n",
        encoding="utf-8",
    )
    records = sass_bt.experiment(spec, out=tmp_path / "out")
    assert [(r["label"], r["status"]) for r in records] == [
        ("Low_E", "completed"),
        ("T+Low_E", "completed"),
    ]
    assert (tmp_path / "out" / "results.csv").exists()

    class Frame:
        @staticmethod
        def from_records(rows: list[dict]) -> tuple[str, int]:
            return ("frame", len(rows))

    monkeypatch.setitem(sys.modules, "pandas", types.SimpleNamespace(DataFrame=Frame))
    assert api.table(records) == ("frame", 2)  # a DataFrame where pandas is importable
    resumed = sass_bt.experiment(spec, out=tmp_path / "out")  # nothing left to run
    assert resumed == ("frame", 2)


def test_the_example_script_runs(tmp_path: Path) -> None:
    script = ROOT / "examples" / "compare_formation_planners.py"
    done = subprocess.run(
        [sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    assert "distance-matrix: completed after" in done.stdout
    assert "cata-u: completed after" in done.stdout
    assert "shortest team distance:" in done.stdout
    image = imread(tmp_path / "formation-planners.png")
    assert image.shape[1] > image.shape[0]  # two plots side by side
    assert image[..., :3].std() > 0.05  # not blank
