"""Blackboard debugging: ports through py_trees' Clients when asked, the same trace.

The fast port path reads and writes ``Blackboard.storage`` directly, so py_trees' access
checks and activity stream see nothing; ``ports.debug_blackboard()`` (``sass run
--debug-blackboard``, ``sass_bt.run(debug_blackboard=True)``) routes every port and script
through a Client.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.ports import PortInformation as Port

import sass_bt
from sass_bt.behaviours import ports
from sass_bt.cli.app import main
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "r5-t1.yaml"
STORAGE = py_trees.blackboard.Blackboard.storage


class WritesItsInput(ports.FastPortsMixin, py_trees.behaviour.Behaviour, register=False):
    """A node with a bug: it writes to its input port."""

    INPUT_PORTS = {"goal": Port(int, description="read only")}
    OUTPUT_PORTS = {"done": Port(bool, description="written")}

    def update(self) -> py_trees.common.Status:
        self._set_output("goal", self.get_input("goal") + 1)
        self._set_output("done", True)
        return py_trees.common.Status.SUCCESS


def _node() -> WritesItsInput:
    node = WritesItsInput(name="buggy")
    node.setup_ports(port_remappings={"goal": "/dbg/goal", "done": "/dbg/done"})
    STORAGE["/dbg/goal"] = 1
    return node


def test_the_fast_path_lets_a_write_to_an_input_port_through(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("SASS_CHECK_PORTS", raising=False)  # as a run outside the tests
    node = _node()
    node.tick_once()
    assert node.status == py_trees.common.Status.SUCCESS
    assert STORAGE["/dbg/goal"] == 2  # nothing noticed


def test_debugging_refuses_a_write_to_an_input_port_and_records_it() -> None:
    with ports.debug_blackboard() as stream:
        node = _node()
        with pytest.raises(AttributeError, match="does not have write access"):
            node.tick_once()
        kinds = [(i.key, i.activity_type) for i in stream.data if i.client_name == "buggy"]
    assert STORAGE["/dbg/goal"] == 1
    assert ("/dbg/goal", "READ") in kinds
    assert ("/goal", "ACCESS_DENIED") in kinds  # py_trees names the client's own key
    assert not ports.debugging()
    assert py_trees.blackboard.Blackboard.activity_stream is None


def _run(*, debug: bool, tree: str | None = None) -> tuple[str, list]:
    if not debug:
        return Simulation(load_scenario(SCENARIO), tree=tree).run().trace.digest(), []
    with ports.debug_blackboard() as stream:
        digest = Simulation(load_scenario(SCENARIO), tree=tree).run().trace.digest()
        return digest, list(stream.data)


def test_the_trace_does_not_change_and_the_stream_shows_the_ports() -> None:
    fast, _ = _run(debug=False)
    checked, items = _run(debug=True)
    assert checked == fast
    writes = {
        (i.client_name, i.key.rsplit("/", 1)[-1]) for i in items if i.activity_type == "WRITE"
    }
    assert ("perceive", "self") in writes
    assert ("assess_needs", "safety") in writes  # remapped to {needs/safety}
    reads = {i.client_name for i in items if i.activity_type == "READ"}
    assert "needs" in reads  # NeedsPriority reads the needs through its Client


def test_scripts_go_through_a_client_too() -> None:
    tree = str(ROOT / "tests" / "bt_cpp" / "sass-btcpp.xml")
    fast, _ = _run(debug=False, tree=tree)
    checked, items = _run(debug=True, tree=tree)
    assert checked == fast
    scripted = [i for i in items if i.client_name.endswith("(script)")]
    assert {i.activity_type for i in scripted} >= {"READ", "WRITE"}


def test_cli_debug_blackboard_writes_the_stream_and_the_same_trace(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base = ["run", str(SCENARIO), "--quiet"]
    assert main([*base, "--out", str(tmp_path / "fast")]) == 0
    assert main([*base, "--debug-blackboard", "--out", str(tmp_path / "dbg")]) == 0
    out = capsys.readouterr().out
    assert "blackboard activity: the first 10001 entries (" in out
    assert "WRITE" in out
    fast, dbg = tmp_path / "fast", tmp_path / "dbg"
    assert (fast / "trace.csv").read_bytes() == (dbg / "trace.csv").read_bytes()
    assert not (fast / "blackboard_activity.txt").exists()
    lines = (dbg / "blackboard_activity.txt").read_text().splitlines()
    assert lines[0] == "key\tactivity\tclient\tvalue"
    assert len(lines) == 10002
    assert any("\tWRITE\tperceive\t" in line for line in lines)
    # a later run without the flag does not leave the stale stream behind
    assert main([*base, "--out", str(dbg)]) == 0
    assert not (dbg / "blackboard_activity.txt").exists()


def test_api_debug_blackboard() -> None:
    fast = sass_bt.run(SCENARIO)
    checked = sass_bt.run(SCENARIO, debug_blackboard=True)
    assert fast.blackboard_activity == ()
    assert len(checked.blackboard_activity) > 1000
    assert np.array_equal(fast.trace.positions, checked.trace.positions)
    assert fast.summary == checked.summary


def test_debug_blackboard_is_refused_where_the_trees_run_elsewhere(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["run", str(SCENARIO), "--runtime", "zenoh", "--debug-blackboard", "--quiet"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "sass: error: --debug-blackboard watches the trees of this process (run it with the "
        "simulator runtime (the default))"
    )
