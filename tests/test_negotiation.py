"""Priority laws (SPEC §5) and the agreement rule (Alg. 3)."""

from __future__ import annotations

from sass_bt.negotiation import agreement, law_keys, sort_queue
from sass_bt.planning.api import RobotInfo


def robots() -> list[RobotInfo]:
    return [
        RobotInfo(1, (0, 0), 80.0, task=2),
        RobotInfo(2, (0, 0), 60.0, task=1),
        RobotInfo(3, (0, 0), 95.0, task=1),
        RobotInfo(4, (0, 0), 60.0, task=2),
    ]


def ids(queue: tuple[RobotInfo, ...]) -> list[int]:
    return [r.id for r in queue]


def test_low_e_puts_lower_battery_first_ties_by_id() -> None:
    keys = law_keys("Low_E", task_rank={1: 1, 2: 2}, battery_resolution=1.0)
    assert ids(sort_queue(robots(), keys, level=1)) == [2, 4, 1, 3]


def test_high_e_puts_higher_battery_first() -> None:
    keys = law_keys("High_E", task_rank={1: 1, 2: 2}, battery_resolution=1.0)
    assert ids(sort_queue(robots(), keys, level=1)) == [3, 1, 2, 4]


def test_task_laws_sort_by_task_priority_then_battery() -> None:
    rank = {1: 1, 2: 2}
    low = law_keys("T+Low_E", task_rank=rank, battery_resolution=1.0)
    high = law_keys("T+High_E", task_rank=rank, battery_resolution=1.0)
    assert ids(sort_queue(robots(), low, level=2)) == [2, 3, 4, 1]
    assert ids(sort_queue(robots(), high, level=2)) == [3, 2, 1, 4]
    swapped = law_keys("T+Low_E", task_rank={2: 1, 1: 2}, battery_resolution=1.0)
    assert ids(sort_queue(robots(), swapped, level=2)) == [4, 1, 2, 3]


def test_first_key_alone_leaves_ties_in_arrival_order() -> None:
    keys = law_keys("Low_E", task_rank={}, battery_resolution=1.0)
    seen_by_4 = [robots()[3], *robots()[:3]]
    assert ids(sort_queue(seen_by_4, keys, level=0)) == [4, 2, 1, 3]
    assert ids(sort_queue(robots(), keys, level=0)) == [2, 4, 1, 3]


def test_agreement_counts_the_differing_queues() -> None:
    assert agreement((1, 2), [(1, 2), (1, 2)]) == 0
    assert agreement((1, 2), [(2, 1), (1, 2), (2, 1)]) == 2
