"""A ranking's digest is built from its items' digests: equal rankings agree in any
process, and a different order or datum gives a different digest."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys

from sass_bt.negotiation import ranking_digest
from sass_bt.planning.api import RobotInfo, TaskInfo

CODE = """
from sass_bt.negotiation import ranking_digest
from sass_bt.planning.api import RobotInfo, TaskInfo
robots = tuple(
    RobotInfo(id=i, position=(i * 1.5, -0.25 * i), battery=90.0 - i,
              capabilities=frozenset({"lift", "arm"} if i % 3 else {"lift"}))
    for i in range(1, 30)
)
print(ranking_digest(robots, (TaskInfo(id=3, center=(1.0, 2.0), radius=4.0),)))
"""


def _robots() -> tuple[RobotInfo, ...]:
    return tuple(
        RobotInfo(
            id=i,
            position=(i * 1.5, -0.25 * i),
            battery=90.0 - i,
            capabilities=frozenset({"lift", "arm"} if i % 3 else {"lift"}),
        )
        for i in range(1, 30)
    )


TASKS = (TaskInfo(id=3, center=(1.0, 2.0), radius=4.0),)


def test_equal_rankings_digest_equal_however_the_items_are_shared() -> None:
    robots = _robots()
    copies = tuple(dataclasses.replace(r) for r in robots)
    assert ranking_digest(robots, TASKS) == ranking_digest(copies, TASKS)
    assert ranking_digest(robots) == ranking_digest(list(copies))


def test_order_data_and_tasks_all_count() -> None:
    robots = _robots()
    base = ranking_digest(robots, TASKS)
    assert ranking_digest(robots[::-1], TASKS) != base
    moved = (dataclasses.replace(robots[0], battery=1.0), *robots[1:])
    assert ranking_digest(moved, TASKS) != base
    assert ranking_digest(robots) != base
    assert ranking_digest(robots[:-1], TASKS) != base


def test_the_digest_is_the_same_in_another_process() -> None:
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run(
        [sys.executable, "-c", CODE], capture_output=True, text=True, env=env, check=True
    )
    assert int(out.stdout) == ranking_digest(_robots(), TASKS)
