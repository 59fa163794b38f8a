"""``sass launch world|robot``: the processes of a distributed run, one at a time.

``sass run SCENARIO --runtime zenoh`` starts them all on this machine; these commands
start them by hand, e.g. robots on other machines that connect to the world's endpoint.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path
from typing import Any

from ..errors import SassError
from ..negotiation import LAWS


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario YAML file (the same file in every process)")
    p.add_argument("--law", help=f"priority law: {', '.join(LAWS)}")
    p.add_argument("--seed", type=int, help="override the scenario's seed")
    p.add_argument("--planner", action="append", metavar="KIND=NAME", help="swap a planner")
    p.add_argument("--tree", help="tree YAML file (default: the scenario's)")
    p.add_argument("--run", required=True, help="run id: the key prefix sass/<run>/...")
    p.add_argument(
        "--listen", action="append", metavar="ENDPOINT", help="Zenoh endpoint to listen on"
    )
    p.add_argument(
        "--connect", action="append", metavar="ENDPOINT", help="Zenoh endpoint to connect to"
    )
    p.add_argument(
        "--round-timeout", type=float, default=5.0, help="seconds a deliberation round may wait"
    )
    p.add_argument("--record-tree", action="store_true", help="record tree statuses")
    p.add_argument("-v", "--verbose", action="store_true", help="log joins and losses")


def _load(args: argparse.Namespace) -> Any:
    from ..scenario.schema import load_scenario
    from .common import _planner_overrides

    return load_scenario(
        args.scenario, law=args.law, seed=args.seed, planners=_planner_overrides(args.planner)
    )


def _logging(args: argparse.Namespace) -> None:
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(asctime)s %(name)s[%(process)d] %(levelname)s: %(message)s",
    )


def _run_id(value: str) -> str:
    from ..runtime.keys import check_run_id

    try:
        return check_run_id(value)
    except ValueError as exc:
        raise SassError(str(exc), fix="use e.g. --run demo-1") from None


def cmd_world(args: argparse.Namespace) -> int:
    from ..runtime.world import WorldNode
    from .common import format_summary

    _logging(args)
    scenario = _load(args)
    world = WorldNode(
        scenario,
        run=_run_id(args.run),
        tree=args.tree,
        listen=args.listen or ["tcp/127.0.0.1:7447"],
        connect=args.connect or [],
        round_timeout=args.round_timeout,
        record_tree=args.record_tree or bool(args.out),
    )
    result = world.run(join_timeout=args.join_timeout)
    print(format_summary(result.summary))
    if args.out:
        write_outputs(result, Path(args.out), world.recording(), no_trace=args.no_trace)
    return 0 if result.status == "completed" else 3


def cmd_robot(args: argparse.Namespace) -> int:
    from ..runtime.robot import RobotNode

    _logging(args)
    scenario = _load(args)
    if not 1 <= args.id <= scenario.n_robots:
        raise SassError(
            f"--id {args.id} is not a robot of the scenario", fix=f"use 1..{scenario.n_robots}"
        )
    node = RobotNode(
        scenario,
        args.id,
        run=_run_id(args.run),
        tree=args.tree,
        connect=args.connect or ["tcp/127.0.0.1:7447"],
        listen=args.listen or ["tcp/127.0.0.1:0"],
        round_timeout=args.round_timeout,
        record_tree=args.record_tree,
    )
    return node.serve(join_timeout=args.join_timeout)


def write_outputs(
    result: Any, out: Path, recording: dict[str, Any] | None, *, no_trace: bool = False
) -> None:
    """results.json, trace.csv, trajectories.png and tree_status.json.gz, as ``sass run``."""
    import gzip

    from ..sim.plot import plot_trajectories

    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps(result.summary, indent=1) + "\n", "utf-8")
    if not no_trace:
        result.trace.write_csv(out / "trace.csv")
    plot_trajectories(result, out / "trajectories.png")
    if recording is not None:
        data = json.dumps(recording, separators=(",", ":")).encode()
        with gzip.open(out / "tree_status.json.gz", "wb", compresslevel=6) as fh:
            fh.write(data)
    print(
        f"wrote {out / 'results.json'}, {out / 'trace.csv'}, {out / 'trajectories.png'}, "
        f"{out / 'tree_status.json.gz'}"
    )


def run_zenoh(args: argparse.Namespace) -> int:
    """``sass run --runtime zenoh``: the world here, one robot process each, on loopback."""
    from ..runtime.launcher import Options, run_distributed
    from .common import format_summary

    logging.basicConfig(level=logging.WARNING, format="%(name)s: %(message)s")
    scenario = _load(args)
    options = Options(
        scenario=Path(args.scenario),
        law=args.law,
        seed=args.seed,
        planners=tuple(args.planner or ()),
        tree=args.tree,
    )
    result, world = run_distributed(
        scenario,
        options,
        run=_run_id(args.run_id) if args.run_id else None,
        record_tree=bool(args.out),
    )
    print(format_summary(result.summary))
    if args.out:
        write_outputs(result, Path(args.out), world.recording(), no_trace=args.no_trace)
    return 0 if result.status == "completed" else 3


def register(sub: Any) -> None:
    launch = sub.add_parser("launch", help="start one process of a distributed (Zenoh) run")
    parts = launch.add_subparsers(dest="part", required=True)
    world = parts.add_parser("world", help="the world: clock, physics, books, trace")
    _common(world)
    world.add_argument("--out", help="directory for results.json, trace.csv, trajectories.png")
    world.add_argument("--no-trace", action="store_true", help="do not write trace.csv")
    world.add_argument(
        "--join-timeout", type=float, default=120.0, help="seconds to wait for the robots"
    )
    world.set_defaults(func=cmd_world)
    robot = parts.add_parser("robot", help="one robot: its own tree, DCM with its neighbours")
    _common(robot)
    robot.add_argument("--id", type=int, required=True, help="robot id (1..n)")
    robot.add_argument(
        "--join-timeout", type=float, default=120.0, help="seconds without word from the world"
    )
    robot.set_defaults(func=cmd_robot)
