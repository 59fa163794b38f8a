"""The plan identity robots compare (Alg. 3) is the same in every process and run."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys

import numpy as np
import pytest

from sass_bt.negotiation import plan_digest
from sass_bt.planning.api import RobotInfo, SelectionPlan

CODE = """
from sass_bt.negotiation import plan_digest
from sass_bt.planning.api import RobotInfo, TaskInfo
robots = tuple(
    RobotInfo(id=i, position=(i * 1.5, -0.25 * i), battery=90.0 - i, task=None if i % 2 else 3,
              capabilities=frozenset({"lift", "camera", "arm"} if i % 3 else {"lift"}))
    for i in range(1, 40)
)
tasks = (TaskInfo(id=3, center=(1.0, 2.0), radius=4.0, capabilities=frozenset({"b", "a"})),)
print(plan_digest((robots, tasks)), plan_digest(("a", None, 1.5, frozenset({"x", "y", "z"}))))
"""


def _robots(n: int = 39) -> tuple[RobotInfo, ...]:
    return tuple(
        RobotInfo(
            id=i,
            position=(i * 1.5, -0.25 * i),
            battery=90.0 - i,
            task=None if i % 2 else 3,
            capabilities=frozenset({"lift", "camera", "arm"} if i % 3 else {"lift"}),
        )
        for i in range(1, n + 1)
    )


def test_the_digest_does_not_depend_on_the_hash_seed() -> None:
    outs = set()
    for seed in ("0", "1", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        out = subprocess.run(
            [sys.executable, "-c", CODE], env=env, capture_output=True, text=True, check=True
        )
        outs.add(out.stdout)
    assert len(outs) == 1


def test_equal_content_digests_equal_however_objects_are_shared() -> None:
    robots = _robots()
    # The same values as fresh objects (as a datum decoded from a message would be).
    copies = tuple(
        dataclasses.replace(
            r,
            position=(float(r.position[0]), float(r.position[1])),
            capabilities=frozenset(sorted(r.capabilities, reverse=True)),
        )
        for r in robots
    )
    shared = (robots[0],) * 3
    assert plan_digest(robots) == plan_digest(copies)
    assert plan_digest(shared) == plan_digest(
        tuple(dataclasses.replace(robots[0]) for _ in range(3))
    )


@pytest.mark.parametrize(
    "change",
    [
        {"battery": 50.5},
        {"position": (0.0, 0.1)},
        {"task": 7},
        {"stalled": 2},
        {"capabilities": frozenset({"lift", "arm"})},
    ],
)
def test_any_field_of_any_robot_changes_the_digest(change: dict[str, object]) -> None:
    robots = _robots()
    other = (*robots[:5], dataclasses.replace(robots[5], **change), *robots[6:])  # type: ignore[arg-type]
    assert plan_digest(robots) != plan_digest(other)
    assert plan_digest(robots) != plan_digest(robots[::-1])


def test_plans_and_numpy_values() -> None:
    plan = SelectionPlan(task_ids=(1, 2), groups=((1, 2), (3,)))
    assert plan_digest(plan) == plan_digest(SelectionPlan(task_ids=(1, 2), groups=((1, 2), (3,))))
    assert plan_digest(plan) != plan_digest(SelectionPlan(task_ids=(2, 1), groups=((1, 2), (3,))))
    assert plan_digest(np.arange(4.0)) == plan_digest(np.arange(4.0))
    assert plan_digest(np.arange(4.0)) != plan_digest(np.arange(4))
    assert plan_digest(np.float64(2.5)) == plan_digest(2.5)
    with pytest.raises(TypeError, match="no stable digest"):
        plan_digest(object())
