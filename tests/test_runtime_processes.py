"""The distributed runtime end to end: a world and one OS process per robot on 127.0.0.1.

Every test starts the processes it needs (each robot in its own process group) and ends
them all, also when it fails. The paper's static scenario with 20 robot processes is the
heaviest case (about a minute on two busy cores); it is marked ``runtime_heavy`` and runs
in the default suite.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import zenoh

from sass_bt.runtime import bus as runtime_bus
from sass_bt.runtime import codec, keys
from sass_bt.runtime.launcher import LocalRun, Options
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import RunResult, Simulation
from tests.helpers import assert_books_balance, assert_no_overlap

ROOT = Path(__file__).resolve().parent.parent

TINY = """\
name: tiny
seed: 3
tick_limit: 400
law: T+Low_E
robots:
  radius: 10
  step: 10
  comm_range: 1500
  battery: {distribution: normal, mean: 90, std: 5}
  positions: [[40, 100], [40, 200], [40, 300], [40, 400], [40, 500]]
energy: {move: 0.1, idle: 0.04, comm_round: 0.01}
comm: {loss: LOSS, heartbeat_timeout: 3}
tasks:
  - {id: 1, center: [300, 300], radius: 60, duration: 30, min_robots: 3, release: {tick: 2}}
"""


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY.replace("LOSS", "0.0"), encoding="utf-8")
    return path


@pytest.fixture
def runs() -> Iterator[list[LocalRun]]:
    """Every LocalRun a test makes; afterwards each is closed and none of its processes
    is left running."""
    made: list[LocalRun] = []
    yield made
    procs = []
    for local in made:
        procs += [*local.procs.values(), *local._dead]
        local.close()
    assert all(p.poll() is not None for p in procs), "a robot process outlived its test"


def _start(runs: list[LocalRun], path: Path, tmp_path: Path, **kw: object) -> LocalRun:
    logs = tmp_path / f"logs-{len(runs)}"
    logs.mkdir()
    local = LocalRun(load_scenario(path), Options(scenario=path), log_dir=logs, **kw)  # type: ignore[arg-type]
    runs.append(local)
    return local


def _same_outcome(net: RunResult, ref: RunResult) -> None:
    assert net.status == ref.status == "completed"
    assert net.ticks == ref.ticks
    assert net.summary == ref.summary  # assignment, conflicts, energy books, positions
    assert net.trace.digest() == ref.trace.digest()  # the trace, bit for bit


@pytest.mark.runtime_heavy
def test_static_scenario_with_20_robot_processes_equals_the_simulator(
    runs: list[LocalRun], tmp_path: Path
) -> None:
    path = ROOT / "scenarios" / "static.yaml"
    ref = Simulation(load_scenario(path)).run()
    # A generous deadline: on a loaded machine a slow round must not pass for a lost robot.
    local = _start(runs, path, tmp_path, round_timeout=30.0)
    started = time.monotonic()
    net = local.run()
    took = time.monotonic() - started
    _same_outcome(net, ref)
    assert len(local.procs) == 20 and not local.world.lost
    print(f"static, 20 robot processes: {net.ticks} ticks in {took:.1f} s")


def test_killed_robot_process_is_noticed_and_replaced(
    runs: list[LocalRun], tiny: Path, tmp_path: Path
) -> None:
    local = _start(runs, tiny, tmp_path, round_timeout=6.0)
    victim = 3

    def crash(run: LocalRun) -> None:
        w = run.world.sim.world
        if w.tick == 12 and victim in run.procs:
            assert w.alive[victim - 1] and w.assigned[victim - 1] == 1  # mid-route
            run.kill(victim)  # kill -9

    result = local.run(on_tick=crash)
    assert result.status == "completed"
    assert [(r, why.startswith("no command")) for _, r, why in local.world.lost] == [(victim, True)]
    assert not result.trace.alive[-1][victim - 1]
    # Noticed after the heartbeat timeout, then everyone selected again without it.
    reasons = [why for _, why in local.world.sim.epoch_reasons]
    assert any(f"robot {victim} lost" in why for why in reasons)
    last = [f for f in result.summary["formations"] if f["task"] == 1][-1]
    assert victim not in last["members"] and len(last["members"]) >= 3
    assert_no_overlap(result)
    assert_books_balance(result)


def test_restarted_robot_process_rejoins(runs: list[LocalRun], tiny: Path, tmp_path: Path) -> None:
    local = _start(runs, tiny, tmp_path, round_timeout=6.0)
    victim = 2
    restarted: list[int] = []

    def crash_and_reboot(run: LocalRun) -> None:
        w = run.world.sim.world
        if w.tick == 10:
            run.kill(victim)
        elif w.tick == 20 and not restarted:
            assert not w.alive[victim - 1]
            run.restart(victim)
            restarted.append(w.tick)
            # Hold the clock while the new process boots, so it re-joins mid-mission.
            assert run.world.wait_for_hello(victim, timeout=60.0)

    result = local.run(on_tick=crash_and_reboot)
    assert result.status == "completed"
    assert [rid for _, rid in local.world.rejoined] == [victim]
    assert result.trace.alive[-1][victim - 1]
    assert any(f"robot {victim} re-joined" in why for _, why in local.world.sim.epoch_reasons)
    assert_no_overlap(result)


def test_loss_is_injected_at_the_robots_link_layer(runs: list[LocalRun], tmp_path: Path) -> None:
    path = tmp_path / "lossy.yaml"
    path.write_text(TINY.replace("LOSS", "0.3"), encoding="utf-8")
    result = _start(runs, path, tmp_path, round_timeout=30.0).run()
    comm = result.summary["comm"]
    assert result.status == "completed"
    assert comm["lost"] > 0 and comm["messages"] > comm["lost"]
    # About the scenario's rate (each attempt is dropped with probability 0.3).
    assert 0.15 < comm["lost"] / comm["messages"] < 0.45
    assert_no_overlap(result)


def test_malformed_and_foreign_messages_are_dropped_and_runs_do_not_cross_talk(
    runs: list[LocalRun], tiny: Path, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    ref = Simulation(load_scenario(tiny)).run()
    first = _start(runs, tiny, tmp_path, run="first", round_timeout=30.0)
    # A second run on the same Zenoh network (its world connects to the first's).
    second = _start(
        runs, tiny, tmp_path, run="second", connect=[first.endpoint], round_timeout=30.0
    )
    noise = zenoh.open(runtime_bus.config(connect=[first.endpoint]))
    results: dict[str, RunResult] = {}
    errors: list[BaseException] = []

    def go(local: LocalRun) -> None:
        try:
            results[local.run_id] = local.run()
        except BaseException as exc:  # reported below
            errors.append(exc)

    def pester(run: LocalRun) -> None:
        # Garbage, another version and another run's messages on this run's keys.
        if run.world.sim.world.tick in (5, 30):
            rid = run.run_id
            noise.put(keys.tick(rid), b"\x00garbage")
            noise.put(keys.command(rid, 1), codec.encode("heartbeat", "intruder", robot=1, tick=1))
            noise.put(keys.heartbeat(rid, 2), b'{"v": 2}')
            noise.put(keys.command(rid, 4), codec.encode("hello", rid, robot=3, pid=1, fresh=True))

    caplog.set_level(logging.WARNING, logger="sass_bt.runtime")
    try:
        thread = threading.Thread(target=go, args=(second,))
        thread.start()
        results["first"] = first.run(on_tick=pester)
        thread.join(timeout=300)
    finally:
        noise.close()
    assert not errors
    for rid in ("first", "second"):
        _same_outcome(results[rid], ref)
    text = caplog.text
    assert "dropped message on sass/first/robot/1/command: run 'intruder'" in text
    assert "dropped message on sass/first/robot/2/heartbeat: not msgpack" in text or (
        "dropped message on sass/first/robot/2/heartbeat" in text
    )
    assert "dropped message on sass/first/robot/4/command: robot 3 on another robot's key" in text
    # The robots logged the garbage on the tick key, and kept going.
    robot_logs = "".join(p.read_text() for p in (tmp_path / "logs-0").glob("*.log"))
    assert "dropped message on sass/first/tick: not msgpack" in robot_logs
    assert "Traceback" not in robot_logs


def test_sass_run_runtime_zenoh_writes_the_simulators_outputs(tiny: Path, tmp_path: Path) -> None:
    import gzip
    import json
    import subprocess
    import sys

    from sass_bt.trees.recorder import load_statuses

    sim_out, net_out = tmp_path / "sim", tmp_path / "net"
    base = [sys.executable, "-m", "sass_bt.cli", "run", str(tiny), "--quiet", "--out"]
    subprocess.run([*base, str(sim_out)], check=True, capture_output=True, timeout=300)
    done = subprocess.run(
        [*base, str(net_out), "--runtime", "zenoh", "--run-id", "cli-test"],
        capture_output=True,
        text=True,
        timeout=300,
        start_new_session=True,
    )
    assert done.returncode == 0, done.stderr
    assert "completed after" in done.stdout
    sim_results = json.loads((sim_out / "results.json").read_text())
    net_results = json.loads((net_out / "results.json").read_text())
    assert net_results == sim_results
    assert (net_out / "trace.csv").read_bytes() == (sim_out / "trace.csv").read_bytes()
    assert (net_out / "trajectories.png").stat().st_size > 10_000
    with gzip.open(net_out / "tree_status.json.gz") as fh:
        recording = json.loads(fh.read())
    assert sorted(recording["robots"], key=int) == ["1", "2", "3", "4", "5"]
    last = sim_results["ticks"] - 1
    for rid in (1, 5):
        assert load_statuses(net_out, rid, last) == load_statuses(sim_out, rid, last)
