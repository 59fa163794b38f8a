"""Pieces the sub-commands share: parsing planner overrides, the end-of-run table."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..errors import SassError


def _planner_overrides(values: Sequence[str] | None) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in values or ():
        kind, sep, name = item.partition("=")
        if not sep or not kind or not name:
            raise SassError(
                f"--planner '{item}' is not KIND=NAME", fix="write e.g. --planner formation=cata-u"
            )
        out[kind.strip()] = name.strip()
    return out


def format_summary(s: dict[str, Any], *, dt: float | None = None) -> str:
    """The end-of-run table; ``dt`` (the scenario's ``world.dt``, seconds a tick stands
    for) adds the mission time in seconds."""
    c, e, comm = s["conflicts"], s["energy"], s["comm"]
    dist = s["distance"]["per_robot"]
    rows = [
        ("scenario", f"{s['scenario']}  law {s['law']}  seed {s['seed']}"),
        ("planners", ", ".join(f"{k}={v}" for k, v in s["planners"].items())),
        (
            "status",
            f"{s['status']} after {s['ticks']} ticks"
            + (f" ({s['ticks'] * dt:g} s)" if dt is not None else "")
            + ", "
            f"{s['tasks_completed']}/{s['tasks_total']} tasks completed",
        ),
        (
            "conflicts (paper)",
            f"{c['paper']} robot-ticks held still short of the goal (the authors' measure)",
        ),
        (
            "conflicts",
            f"selection {c['selection']}, formation {c['formation']} "
            f"(+{c['formation_contested']} contested vertices), routing "
            f"{c['routing']} (+{c['routing_pairs']} potential collisions); "
            f"total {c['total']}",
        ),
        (
            "routing waits",
            f"{s['routing_waits']} robot-ticks held by routing, {s['safety_holds']} safety stops"
            f", {s['routing_passes']} turns passed, {s['routing_fallbacks']} fallback moves",
        ),
        (
            "communication",
            f"{comm['exchanges']} exchanges, {comm['rounds']} rounds, "
            f"{comm['routing_exchanges']} routing-round exchanges charged, "
            f"{comm['messages']} messages ({comm['lost']} lost, "
            f"{comm['retried']} retried)",
        ),
        (
            "energy (%)",
            f"moving {e['moving']:.2f}, held {e['held']:.2f}, performing "
            f"{e['performing']:.2f}, idle {e['idle']:.2f}, communication "
            f"{e['communication']:.2f}; total {e['total']:.2f}",
        ),
        (
            "consumed/robot",
            f"max {s['consumed']['max']:.2f}, min {s['consumed']['min']:.2f},"
            f" mean {s['consumed']['mean']:.2f}",
        ),
        (
            "distance (px)",
            f"total {s['distance']['total']:.1f}; per robot max "
            f"{max(dist):.1f}, min {min(dist):.1f}, mean "
            f"{sum(dist) / len(dist):.1f}",
        ),
        (
            "formation",
            f"{s['formation_distance']['planned']:.1f} px planned vs "
            f"{s['formation_distance']['optimal']:.1f} optimal (ratio "
            f"{s['formation_distance']['ratio']:.3f})",
        ),
        (
            "battery end (%)",
            f"max {s['battery']['max']:.2f}, min {s['battery']['min']:.2f}, "
            f"mean {s['battery']['mean']:.2f}",
        ),
    ]
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k.ljust(width)}  {v}" for k, v in rows)
