"""One sort per conflict set gives every member the queue its own sort would give."""

from __future__ import annotations

import numpy as np
import pytest

from sass_bt.behaviours.operations import _SetOrder
from sass_bt.negotiation import law_keys, sort_queue
from sass_bt.planning.api import RobotInfo


def _set(rng: np.random.Generator, n: int) -> tuple:
    # Few distinct batteries and tasks: many ties, so the own-first rule decides a lot.
    return tuple(
        (
            RobotInfo(
                id=int(i),
                position=(0.0, 0.0),
                battery=float(rng.choice([40.0, 60.0, 80.0])),
                task=int(rng.integers(1, 3)),
                stalled=int(rng.integers(0, 3)),
            ),
        )
        for i in rng.permutation(np.arange(1, 3 * n + 1))[:n]
    )


@pytest.mark.parametrize("n", [2, 3, 7, 30, 63, 64, 90])
@pytest.mark.parametrize("law", ["Low_E", "T+High_E", "ID"])
def test_each_member_gets_its_own_stable_sort(n: int, law: str) -> None:
    rng = np.random.default_rng(n)
    cset = _set(rng, n)
    for joint in (False, True):
        keys = law_keys(
            law, task_rank={1: 1, 2: 2}, battery_resolution=0.0, stall_patience=2, joint=joint
        )
        for level in range(len(keys)):
            order = _SetOrder(cset, keys, level)
            members = [p[0] for p in cset]
            for me in members:
                unsorted = [me, *[m for m in members if m.id != me.id]]
                want = tuple(r.id for r in sort_queue(unsorted, keys, level))
                assert order.queue(me.id) == want
            assert order.first == min(m.id for m in members)
