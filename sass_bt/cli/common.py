"""Pieces the sub-commands share: parsing planner overrides, the end-of-run table."""

from __future__ import annotations

import collections
import contextlib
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


def dropped_params_notes(
    path: str, scenario: Any, swaps: dict[str, str], *, via: str = "--param {kind}.NAME=VALUE"
) -> list[str]:
    """One line per planner swapped on the command line that runs without the parameters
    the scenario file gives its kind: the loader drops them, as they were written for the
    planner the file names and this one does not take them (``scenario`` is the loaded,
    swapped scenario; ``via`` says how to give parameters instead)."""
    from ..scenario.schema import DEFAULT_PLANNERS
    from ..yamlio import load_yaml

    if not swaps:
        return []
    data, _ = load_yaml(path)
    data = data if isinstance(data, dict) else {}
    file_params = data.get("planner_params") or {}
    file_planners = {**DEFAULT_PLANNERS, **(data.get("planners") or {})}
    notes = []
    for kind, name in swaps.items():
        params = file_params.get(kind) if isinstance(file_params, dict) else None
        if isinstance(params, dict) and params and kind not in scenario.planner_params:
            names = ", ".join(sorted(str(p) for p in params))
            notes.append(
                f"--planner {kind}={name}: the scenario's planner_params.{kind} ({names}) are "
                f"for '{file_planners.get(kind)}' and are not used (give parameters of "
                f"'{name}' with {via.format(kind=kind)})"
            )
    return notes


def _stall_note(s: dict[str, Any]) -> str:
    """What a run that stopped advancing leaves behind, for the status row."""
    if s["status"] != "stalled":
        return ""
    ids = s.get("short_of_goal", [])
    shown = ", ".join(str(i) for i in ids[:12]) + (", ..." if len(ids) > 12 else "")
    return (
        f"; nothing advanced for the last {s.get('stall_ticks', '?')} ticks"
        f" ({len(ids)} robots short of their goal: {shown or 'none'})"
    )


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
            f"{s['tasks_completed']}/{s['tasks_total']} tasks completed" + _stall_note(s),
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


ACTIVITY_FILE = "blackboard_activity.txt"
"""The activity stream ``sass run --debug-blackboard --out DIR`` writes."""


def _debug_blackboard(on: bool) -> Any:
    """``ports.debug_blackboard()`` when asked for, else a context yielding ``None``."""
    if not on:
        return contextlib.nullcontext()
    from ..behaviours import ports

    return ports.debug_blackboard()


def activity_summary(items: Sequence[Any], *, limit: int) -> str:
    """One line: how many entries the activity stream kept, by activity type."""
    counts = collections.Counter(item.activity_type for item in items)
    kinds = ", ".join(f"{kind} {n}" for kind, n in sorted(counts.items()))
    kept = f"the first {len(items)}" if len(items) > limit else f"{len(items)}"
    return f"blackboard activity: {kept} entries ({kinds or 'none'})"


def activity_text(items: Sequence[Any]) -> str:
    """The activity stream, one entry a line: key, activity, client, value (as py_trees'
    ``display`` shows it, without terminal colours)."""
    lines = ["key\tactivity\tclient\tvalue"]
    for item in items:
        value = "" if item.current_value is None else repr(item.current_value)
        if len(value) > 120:
            value = value[:117] + "..."
        client = item.client_name.replace("\n", " ")
        lines.append(f"{item.key}\t{item.activity_type}\t{client}\t{value}")
    return "\n".join(lines) + "\n"
