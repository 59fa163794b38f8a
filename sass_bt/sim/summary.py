"""The numbers a run reports: conflicts, waits, communication, energy, distance, batteries."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from ..comm.radio import Medium
from ..scenario.schema import Scenario
from .metrics import Metrics
from .trace import Trace
from .world import World


class Run(Protocol):
    """What a summary reads of a finished run (a :class:`~.simulation.Simulation`)."""

    scenario: Scenario
    world: World
    medium: Medium
    metrics: Metrics
    trace: Trace
    formation_records: list[tuple[int, int, float, float]]
    formations: list[dict[str, Any]]
    epoch_reasons: list[tuple[int, str]]
    noticed: dict[int, int]


def _stats(values: np.ndarray) -> dict[str, float]:
    if len(values) == 0:
        return {"max": 0.0, "min": 0.0, "mean": 0.0}
    return {"max": float(values.max()), "min": float(values.min()), "mean": float(values.mean())}


def summarise(sim: Run, status: str) -> dict[str, Any]:
    w = sim.world
    c = sim.metrics.counts
    led = w.ledger
    conflicts = {
        "selection": int(c["conflict.selection"]),
        "formation": int(c["conflict.formation"]),
        "formation_contested": int(c["contested.formation"]),
        "routing": int(c["conflict.routing"]),
        "routing_pairs": int(c["pairs.routing"]),
    }
    conflicts["total"] = (
        conflicts["selection"]
        + conflicts["formation"]
        + conflicts["formation_contested"]
        + conflicts["routing"]
        + conflicts["routing_pairs"]
    )
    # The authors' measure: robot-ticks held still short of the goal, from routing start.
    conflicts["paper"] = int(led.held_ticks.sum())
    consumed = w.initial_battery - w.battery
    planned = sum(r[2] for r in sim.formation_records)
    best = sum(r[3] for r in sim.formation_records)
    tasks = {
        str(tid): {
            "status": t.status.value,
            "released_at": t.released_at,
            "formed_at": t.first_formed_at,
            "completed_at": t.completed_at,
            "members": int(np.count_nonzero(w.assigned == tid)),
        }
        for tid, t in sorted(w.tasks.items())
    }
    return {
        "scenario": sim.scenario.name,
        "law": sim.scenario.law,
        "seed": sim.scenario.seed,
        "planners": dict(sim.scenario.planners),
        "status": status,
        "ticks": int(w.tick),
        "short_of_goal": (np.flatnonzero(w.alive & w.short_of_goal()) + 1).tolist(),
        "stall_ticks": int(sim.scenario.stall_ticks),
        "tasks_completed": sum(1 for t in w.tasks.values() if t.status.value == "done"),
        "tasks_total": len(w.tasks),
        "tasks": tasks,
        "conflicts": conflicts,
        "routing_waits": int(c["wait.routing"]),
        "routing_passes": int(c["passes.routing"]),
        "routing_fallbacks": int(c["fallbacks.routing"]),
        "held_per_robot": led.held_ticks.tolist(),
        "safety_holds": int(w.safety_holds),
        "unresolved": {s: int(c[f"unresolved.{s}"]) for s in ("selection", "formation", "routing")},
        "infeasible": {s: int(c[f"infeasible.{s}"]) for s in ("selection", "formation", "routing")},
        "comm": {
            "exchanges": sim.medium.stats.exchanges,
            "rounds": sim.medium.stats.rounds,
            "robot_rounds": int(led.comm_rounds.sum()),
            "routing_exchanges": int(c["exchange.routing"]),
            "messages": sim.medium.stats.messages,
            "lost": sim.medium.stats.lost,
            "retried": sim.medium.stats.retried,
        },
        "energy": {
            "moving": float(led.move.sum()),
            "idle": float(led.idle.sum()),
            "held": float(led.held.sum()),
            "performing": float(led.performing.sum()),
            "communication": float(led.comm.sum()),
            "charged": float(led.charged.sum()),
            "total": float(consumed.sum() + led.charged.sum()),
            "per_robot": {
                "moving": led.move.tolist(),
                "idle": led.idle.tolist(),
                "held": led.held.tolist(),
                "performing": led.performing.tolist(),
                "communication": led.comm.tolist(),
                "charged": led.charged.tolist(),
                "consumed": consumed.tolist(),
            },
        },
        "consumed": _stats(consumed),
        "distance": {"total": float(led.distance.sum()), "per_robot": led.distance.tolist()},
        "formation_distance": {
            "planned": planned,
            "optimal": best,
            "ratio": planned / best if best > 0 else 1.0,
        },
        "battery": {
            **_stats(w.battery),
            "initial": w.initial_battery.tolist(),
            "final": w.battery.tolist(),
        },
        "formations": sim.formations,
        "epochs": [{"tick": t, "reason": r} for t, r in sim.epoch_reasons],
        "deaths": [int(k + 1) for k in np.flatnonzero(~w.alive)],
        "losses": [
            {
                "robot": int(k + 1),
                "died_at": int(w.died_at[k]),
                "noticed_at": sim.noticed.get(int(k)),
            }
            for k in np.flatnonzero(~w.alive).tolist()
        ],
        "infeasible_reasons": {k: sorted(v) for k, v in sim.metrics.reasons.items()},
        "recharges": int(c["basic.recharge"]),
        "trace_sha256": sim.trace.digest(),
    }
