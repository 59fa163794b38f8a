"""The claims an agent tests its options against, outside every claim, are only those near
enough to be entered: for any motion within its step, entering one of them is entering one
of all, and the margin where it stands is that of all claims."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planners.priority_routing import _claim_margin, _claims_near


@pytest.mark.parametrize("seed", range(25))
def test_near_claims_decide_as_all_claims_do(seed: int) -> None:
    rng = np.random.default_rng(seed)
    step = float(rng.uniform(1.0, 20.0))
    x, y = (float(v) for v in rng.uniform(-500.0, 5000.0, 2))
    held = []
    for _ in range(int(rng.integers(1, 40))):
        ox, oy = x + float(rng.normal(0.0, 60.0)), y + float(rng.normal(0.0, 60.0))
        angle, length = rng.uniform(0.0, 2.0 * np.pi), float(rng.choice([0.0, step]))
        held.append(
            (ox, oy, length * math.cos(angle), length * math.sin(angle), rng.uniform(5.0, 30.0))
        )
    margin, near = _claims_near(x, y, held, step)
    assert margin == _claim_margin(x, y, held)
    assert len(near) <= len(held) and all(row in held for row in near)
    for _ in range(200):
        angle, length = rng.uniform(0.0, 2.0 * np.pi), step * float(rng.choice([1.0, 0.5, 1.0]))
        qx, qy = x + length * math.cos(angle), y + length * math.sin(angle)
        inside_all = _claim_margin(qx, qy, held) < 0.0
        inside_near = (_claim_margin(qx, qy, near) if near else math.inf) < 0.0
        assert inside_near == inside_all


def test_far_claims_are_left_out_and_touching_ones_kept() -> None:
    held = [(0.0, 0.0, 10.0, 0.0, 20.0), (500.0, 0.0, 0.0, 10.0, 20.0), (5.0, 31.0, 0.0, 0.0, 20.0)]
    margin, near = _claims_near(5.0, 25.0, held, 10.0)
    assert near == [held[0], held[2]]
    assert margin == pytest.approx(-14.0)
