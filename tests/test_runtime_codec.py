"""The runtime's wire format: typed payloads round-trip, anything else is refused."""

from __future__ import annotations

import os
import subprocess
import sys

import msgpack
import numpy as np
import pytest

from sass_bt.planning.api import RobotInfo, SelectionPlan, TaskInfo
from sass_bt.runtime import codec, keys


def _roundtrip(value: object) -> object:
    msg = codec.decode(codec.encode("stop", "r1", status="done", value=value), run="r1")
    return msg["value"]


def test_payloads_keep_their_types_and_bits() -> None:
    info = RobotInfo(
        id=3,
        position=(0.1 + 0.2, 1e-300),
        battery=float(np.nextafter(90.0, 100.0)),
        capabilities=frozenset({"lift", "cam"}),
        task=None,
        radius=10.0,
        stalled=0,
    )
    task = TaskInfo(id=1, center=(3.0, 4.0), radius=2.0, min_robots=2, priority=1)
    value = ((info, task), [1, (2, 3)], {"k": np.float64(0.5)}, np.arange(4.0).reshape(2, 2))
    back = _roundtrip(value)
    assert isinstance(back, tuple)
    assert back[0] == (info, task)
    assert type(back[0][0]) is RobotInfo and back[0][0].capabilities == info.capabilities
    assert back[0][0].position[0] == 0.1 + 0.2  # bit for bit
    assert type(back[1]) is list and type(back[1][1]) is tuple
    assert type(back[2]["k"]) is np.float64
    np.testing.assert_array_equal(back[3], value[3])
    assert hash(back[0]) == hash(value[0])


def test_unknown_classes_are_not_sent_or_built() -> None:
    class Secret:
        pass

    with pytest.raises(TypeError, match="cannot send"):
        codec.encode("stop", "r1", status="x", value=Secret())
    # A foreign dataclass name on the wire is refused, not imported.
    inner = msgpack.packb(["os.system", "echo"], use_bin_type=True)
    evil = msgpack.packb(
        {"v": 1, "kind": "stop", "run": "r1", "status": msgpack.ExtType(3, inner)},
        use_bin_type=True,
    )
    with pytest.raises(codec.BadMessageError, match="unknown type"):
        codec.decode(evil, run="r1")


@pytest.mark.parametrize(
    ("payload", "why"),
    [
        (b"\xc1\xff garbage", "not msgpack"),
        (msgpack.packb([1, 2, 3]), "not a map"),
        (msgpack.packb({"v": 99, "kind": "stop", "run": "r1", "status": "x"}), "version 99"),
        (msgpack.packb({"v": 1, "kind": "stop", "run": "r2", "status": "x"}), "run 'r2'"),
        (msgpack.packb({"v": 1, "kind": "reboot", "run": "r1"}), "unknown kind"),
        (
            msgpack.packb({"v": 1, "kind": "heartbeat", "run": "r1", "robot": "7", "tick": 1}),
            "field 'robot'",
        ),
        (
            msgpack.packb({"v": 1, "kind": "heartbeat", "run": "r1", "robot": True, "tick": 1}),
            "field 'robot'",
        ),
    ],
)
def test_malformed_and_foreign_messages_are_refused(payload: bytes, why: str) -> None:
    with pytest.raises(codec.BadMessageError, match=why):
        codec.decode(payload, run="r1")


def test_keys_read_like_topics() -> None:
    run = keys.check_run_id("demo-1")
    assert keys.tick(run) == "sass/demo-1/tick"
    assert keys.robot_state(run, 3) == "sass/demo-1/robot/3/state"
    assert keys.post(run, 3, "route") == "sass/demo-1/robot/3/post/route"
    assert keys.robot_of(run, "sass/demo-1/robot/12/command") == 12
    assert keys.robot_of(run, "sass/other/robot/12/command") is None
    for bad in ("a/b", "*", "", "x" * 65, "a$b"):
        with pytest.raises(ValueError, match="run id"):
            keys.check_run_id(bad)


def test_plan_digest_is_the_same_in_every_process() -> None:
    from sass_bt.runtime.robot import plan_digest

    plan = SelectionPlan(task_ids=(1, 2), groups=((1, 2), (3,)))
    assert plan_digest(plan) == plan_digest(SelectionPlan(task_ids=(1, 2), groups=((1, 2), (3,))))
    assert plan_digest(plan) != plan_digest(SelectionPlan(task_ids=(2, 1), groups=((1, 2), (3,))))
    # Another process, another str salt and another address of None: the same digest.
    code = "from sass_bt.runtime.robot import plan_digest; print(plan_digest(('a', None, 1.5)))"
    env = dict(os.environ, PYTHONHASHSEED="12345")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout) == plan_digest(("a", None, 1.5))
