"""The medium's closed forms (loss-free cliques, small multi-hop groups) deliver, charge
and count exactly what DCM over the unit-disk graph does."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sass_bt.comm import radio
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation

ROOT = Path(__file__).resolve().parent.parent


def _exchange(seed: int, *, closed_forms: bool, monkeypatch: pytest.MonkeyPatch) -> tuple:
    sim = Simulation(load_scenario(ROOT / "scenarios" / "static.yaml"))
    w, medium = sim.world, sim.medium
    rng = np.random.default_rng(seed)
    n = w.n
    side = float(rng.choice([30.0, 120.0, 400.0]))
    w.position[:] = rng.uniform(0.0, side, (n, 2))
    w.comm_range[:] = rng.choice([25.0, 60.0, 2000.0], size=n)
    if rng.random() < 0.2:
        w.alive[int(rng.integers(n))] = False
    medium.settings = type(medium.settings)(
        range=1500.0, loss=0.0, max_rounds=int(rng.choice([1, 2, 50])), patience=3
    )
    if not closed_forms:
        monkeypatch.setattr(radio.Medium, "_clique", lambda *a: False)
        monkeypatch.setattr(radio.Medium, "_small", lambda *a: False)
    for t in range(4):
        reach = None if rng.random() < 0.5 else float(rng.choice([20.0, 45.0, 90.0]))
        for k in rng.choice(n, size=int(rng.integers(1, n + 1)), replace=False).tolist():
            medium.post(int(k), f"topic/{t}", ("datum", int(k)), reach=reach)
    delivered = medium.exchange()
    inbox = {
        key: (d.items, d.complete, d.participants, d.group)
        for key, d in sorted(medium._inbox.items())
    }
    return (
        sorted(delivered),
        inbox,
        medium.stats,
        w.ledger.comm_rounds.tolist(),
        w.battery.tolist(),
    )


@pytest.mark.parametrize("seed", range(40))
def test_closed_forms_equal_the_general_exchange(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    fast = _exchange(seed, closed_forms=True, monkeypatch=monkeypatch)
    with monkeypatch.context() as m:
        slow = _exchange(seed, closed_forms=False, monkeypatch=m)
    assert fast[0] == slow[0]
    assert fast[1] == slow[1]
    assert fast[2] == slow[2]
    assert fast[3] == slow[3]
    assert fast[4] == slow[4]
