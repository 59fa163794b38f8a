"""A run that can no longer finish ends as ``stalled``, naming the robots left short of
their goal; waiting for a release is not a stall."""

from __future__ import annotations

from pathlib import Path

import pytest

from sass_bt.cli.common import format_summary
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation

# Two tasks 45 px apart with six robots each: their formation rings (51 px) overlap, so
# some vertex lies within one robot diameter of another and can never be reached.
OVERLAP = """\
name: overlap
seed: 1
tick_limit: {limit}
stall_ticks: {stall}
world: {{width: 700, height: 700}}
robots:
  count: 12
  radius: 10
  step: 10
  comm_range: 2000
  battery: {{distribution: normal, mean: 90, std: 1}}
  positions: [[40, 40], [40, 100], [40, 160], [40, 220], [40, 280], [40, 340], [40, 400],
              [40, 460], [40, 520], [40, 580], [40, 640], [100, 640]]
planners: {{routing: {routing}}}
tasks:
- {{id: 1, center: [450, 300], radius: 20, duration: 20, release: {{tick: 2}}}}
- {{id: 2, center: [450, {second}], radius: 20, duration: 20, release: {{tick: {release}}}}}
"""


def _write(tmp_path: Path, **values: object) -> Path:
    fields = {
        "limit": 3000,
        "stall": 60,
        "routing": "priority-stop-go",
        "second": 345,
        "release": 2,
    }
    fields.update(values)
    path = tmp_path / "overlap.yaml"
    path.write_text(OVERLAP.format(**fields), encoding="utf-8")
    return path


@pytest.mark.parametrize("routing", ["priority-stop-go", "paper-stop-go"])
def test_unreachable_vertex_ends_the_run_as_stalled(tmp_path: Path, routing: str) -> None:
    result = Simulation(load_scenario(_write(tmp_path, routing=routing))).run()
    s = result.summary
    assert result.status == "stalled"
    assert result.ticks < 1000  # not the 3000 of the tick limit
    assert s["tasks_completed"] < s["tasks_total"]
    short = s["short_of_goal"]
    assert short and all(1 <= i <= 12 for i in short)
    text = format_summary(s)
    assert "stalled after" in text and "nothing advanced for the last 60 ticks" in text
    assert ", ".join(str(i) for i in short) in text


def test_without_a_stall_window_the_run_goes_to_its_tick_limit(tmp_path: Path) -> None:
    result = Simulation(load_scenario(_write(tmp_path, stall=0, limit=300))).run()
    assert (result.status, result.ticks) == ("tick_limit", 300)


def test_waiting_for_a_late_release_is_not_a_stall(tmp_path: Path) -> None:
    # Far apart: both formations can form. The second task waits 150 ticks for its
    # release while the first group has long finished: far longer than the window.
    path = _write(tmp_path, stall=30, second=600, release=150)
    result = Simulation(load_scenario(path)).run()
    assert result.status == "completed"
    assert result.summary["short_of_goal"] == []
