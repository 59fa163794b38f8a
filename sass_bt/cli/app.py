"""The ``sass`` command line."""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import SassError

# Each of these modules adds its sub-commands with ``register(subparsers)``.
_SUBCOMMANDS = (
    "sass_bt.cli.trees",
    "sass_bt.cli.planners",
    "sass_bt.cli.experiments",
    "sass_bt.cli.replay",
    "sass_bt.cli.launch",
)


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


def format_summary(s: dict[str, Any]) -> str:
    """The end-of-run table."""
    c, e, comm = s["conflicts"], s["energy"], s["comm"]
    dist = s["distance"]["per_robot"]
    rows = [
        ("scenario", f"{s['scenario']}  law {s['law']}  seed {s['seed']}"),
        ("planners", ", ".join(f"{k}={v}" for k, v in s["planners"].items())),
        (
            "status",
            f"{s['status']} after {s['ticks']} ticks, "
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


def cmd_run(args: argparse.Namespace) -> int:
    if args.runtime == "zenoh":
        from .launch import run_zenoh

        return run_zenoh(args)
    from ..scenario.schema import load_scenario
    from ..sim.plot import plot_trajectories
    from ..sim.simulation import Simulation

    if args.replay and (not args.out or args.no_trace):
        raise SassError("--replay writes replay.html from the run's outputs", fix="add --out DIR")
    scenario = load_scenario(
        args.scenario, law=args.law, seed=args.seed, planners=_planner_overrides(args.planner)
    )
    tree = Path(args.tree).resolve() if args.tree else None  # from the current directory
    sim = Simulation(scenario, tree=tree, record_tree=bool(args.out))
    timeline = None
    if args.out:
        from ..replay.timeline import TimelineRecorder

        timeline = TimelineRecorder(sim)
    result = sim.run(progress=not args.quiet)
    print(format_summary(result.summary))
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(
            json.dumps(result.summary, indent=1) + "\n", encoding="utf-8"
        )
        if not args.no_trace:
            result.trace.write_csv(out / "trace.csv")
        plot_trajectories(result, out / "trajectories.png")
        if sim.recorder is not None:
            sim.recorder.write(out / "tree_status.json.gz")
        if timeline is not None:
            timeline.write(out / "timeline.json.gz")
        print(
            f"wrote {out / 'results.json'}, {out / 'trace.csv'}, {out / 'trajectories.png'}, "
            f"{out / 'tree_status.json.gz'}, {out / 'timeline.json.gz'}"
        )
        if args.replay:
            from ..replay import data, html

            page = html.write_html(data.load_run(out), out / "replay.html")
            print(f"wrote {page} ({page.stat().st_size / 1024:.0f} KB)")
    return 0 if result.status == "completed" else 3


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="sass",
        description="Self-Adaptive Swarm System on py_trees: run scenarios, planners and trees.",
    )
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one scenario")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--law", help="priority law: Low_E, High_E, T+Low_E, T+High_E")
    run.add_argument("--seed", type=int, help="override the scenario's seed")
    run.add_argument(
        "--planner",
        action="append",
        metavar="KIND=NAME",
        help="swap a planner, e.g. formation=cata-u (repeatable)",
    )
    run.add_argument("--tree", help="tree file, YAML or BT.CPP XML (default: the scenario's)")
    run.add_argument("--out", help="directory for results.json, trace.csv, trajectories.png")
    run.add_argument("--no-trace", action="store_true", help="do not write trace.csv")
    run.add_argument(
        "--replay", action="store_true", help="also write replay.html (see `sass replay`)"
    )
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument(
        "--runtime",
        choices=("sim", "zenoh"),
        default="sim",
        help="sim: one process; zenoh: a world process and one process per robot",
    )
    run.add_argument("--run-id", help="key prefix sass/<id>/ of a zenoh run (default: random)")
    run.set_defaults(func=cmd_run)
    for module in _SUBCOMMANDS:
        try:
            mod = importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name is None or not module.startswith(exc.name):
                raise
            continue
        mod.register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except SassError as exc:
        print(f"sass: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sass: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
