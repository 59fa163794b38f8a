"""The ``sass`` command line."""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .. import bundled
from ..errors import SassError
from .common import (
    ACTIVITY_FILE,
    _debug_blackboard,
    _planner_overrides,
    activity_summary,
    activity_text,
    dropped_params_notes,
    format_summary,
)

# Each of these modules adds its sub-commands with ``register(subparsers)``.
_SUBCOMMANDS = (
    "sass_bt.cli.trees",
    "sass_bt.cli.planners",
    "sass_bt.cli.experiments",
    "sass_bt.cli.replay",
    "sass_bt.cli.launch",
)
_COMMAND_MODULES = {
    "tree": "sass_bt.cli.trees",
    "nodes": "sass_bt.cli.trees",
    "planners": "sass_bt.cli.planners",
    "compare": "sass_bt.cli.planners",
    "experiment": "sass_bt.cli.experiments",
    "replay": "sass_bt.cli.replay",
    "launch": "sass_bt.cli.launch",
}
"""The module that registers each sub-command: a command line names one, and only that
module is imported (the others import the simulator, scipy or matplotlib). A command
missing here is found by importing every module of ``_SUBCOMMANDS``."""


def add_allow_import(parser: argparse.ArgumentParser) -> None:
    """``--allow-import MODULE``: the one way (with its environment variable) to run code a
    data file names as ``module:Class`` (``docs/security.md``)."""
    parser.add_argument(
        "--allow-import",
        action="append",
        metavar="MODULE",
        default=[],
        help="allow planners named 'MODULE:Class' in data files from this module or package "
        "(repeatable, or comma-separated; also SASS_ALLOW_IMPORT=mod1,mod2)",
    )


def _allow_imports(args: argparse.Namespace) -> None:
    from ..planning import registry

    modules = [m for item in getattr(args, "allow_import", None) or () for m in item.split(",")]
    for module in modules:
        if not all(part.isidentifier() for part in module.strip().split(".")):
            raise SassError(
                f"--allow-import '{module}' is not a module name", fix="write e.g. mylab.planners"
            )
    registry.allow_imports(modules)


def planner_params(values: Sequence[str] | None) -> dict[str, dict[str, Any]]:
    """``--param formation.length_scale=1000`` as ``{"formation": {"length_scale": 1000}}``.

    Values are read as YAML scalars (numbers, booleans, text); the scenario checks them
    like its own ``planner_params``.
    """
    from ..yamlio import parse_yaml

    out: dict[str, dict[str, Any]] = {}
    for item in values or ():
        head, sep, text = item.partition("=")
        kind, dot, name = head.strip().partition(".")
        if not sep or not dot or not kind or not name:
            raise SassError(
                f"--param '{item}' is not KIND.NAME=VALUE",
                fix="write e.g. --param formation.length_scale=1000",
            )
        try:
            value = parse_yaml(text, path="--param")[0] if text.strip() else ""
        except SassError:
            value = text  # not YAML: the text as it stands
        out.setdefault(kind, {})[name] = value
    return out


def load_run_scenario(args: argparse.Namespace) -> Any:
    """The scenario of ``sass run``/``compare`` with the command line's overrides."""
    from ..scenario.schema import load_scenario

    path = bundled.scenario_path(args.scenario)
    swaps = _planner_overrides(args.planner)
    scenario = load_scenario(path, law=args.law, seed=args.seed, planners=swaps)
    for note in dropped_params_notes(path, scenario, swaps):
        print(f"sass: note: {note}", file=sys.stderr)
    params = planner_params(getattr(args, "param", None))
    if not params:
        return scenario
    from ..api import with_planner_params  # the Python API only when --param asks for it

    return with_planner_params(scenario, params, source="--param")


RUN_OUTPUTS = (
    "results.json",
    "trace.csv",
    "trajectories.png",
    "tree_status.json.gz",
    "timeline.json.gz",
    "replay.html",
    ACTIVITY_FILE,
)
"""Every file ``sass run --out`` may write; the ones a run does not write are removed."""


def _tree_option(value: str | None) -> str | None:
    """``--tree`` as the shell means it: relative to the current directory, never elsewhere."""
    if value is None:
        return None
    path = Path(value)
    if not path.is_file():
        what = "is a directory" if path.is_dir() else "file not found"
        raise SassError(
            f"'{value}': {what}",
            place="--tree",
            fix=f"give a tree file; relative paths are taken from {Path.cwd()}",
        )
    return str(path.resolve())


def cmd_run(args: argparse.Namespace) -> int:
    from ..scenario.schema import check_seed

    if args.seed is not None:
        args.seed = check_seed(args.seed)  # blamed on --seed, whichever runtime runs it
    if args.runtime == "zenoh":
        from .launch import run_zenoh

        if args.debug_blackboard:
            raise SassError(
                "--debug-blackboard watches the trees of this process",
                fix="run it with the simulator runtime (the default)",
            )

        return run_zenoh(args)
    from .. import outputs
    from ..sim.simulation import Simulation

    if args.replay and (not args.out or args.no_trace):
        raise SassError("--replay writes replay.html from the run's outputs", fix="add --out DIR")
    tree = _tree_option(args.tree)
    out = outputs.output_dir(args.out) if args.out else None
    scenario = load_run_scenario(args)
    debug = _debug_blackboard(args.debug_blackboard)
    with debug as stream:
        sim = Simulation(scenario, tree=tree, record_tree=out is not None)
        timeline = None
        if out is not None:
            from ..replay.timeline import TimelineRecorder

            timeline = TimelineRecorder(sim)
        result = sim.run(progress=not args.quiet and sys.stderr.isatty())  # silent in pipes
    print(format_summary(result.summary, dt=scenario.dt))
    if stream is not None:
        print(activity_summary(stream.data, limit=stream.maximum_size))
    if out is None:
        return 0 if result.status == "completed" else 3
    from ..sim.plot import plot_trajectories  # matplotlib only when a picture is asked for

    written: list[Path] = []

    def write(name: str, writer: Any) -> None:
        with outputs.atomic(out / name) as tmp:
            writer(tmp)
        written.append(out / name)

    write(
        "results.json",
        lambda p: p.write_text(json.dumps(result.summary, indent=1) + "\n", encoding="utf-8"),
    )
    if not args.no_trace:
        write("trace.csv", result.trace.write_csv)
    write("trajectories.png", lambda p: plot_trajectories(result, p))
    if sim.recorder is not None:
        write("tree_status.json.gz", sim.recorder.write)
    if timeline is not None:
        write("timeline.json.gz", timeline.write)
    if stream is not None:
        write(ACTIVITY_FILE, lambda p: p.write_text(activity_text(stream.data), encoding="utf-8"))
    stale = [out / n for n in RUN_OUTPUTS if out / n not in written and (out / n).exists()]
    if args.replay:
        stale = [p for p in stale if p.name != "replay.html"]
    for path in stale:
        path.unlink()
    print(f"wrote {', '.join(str(p) for p in written)}")
    if stale:
        print(f"removed {', '.join(p.name for p in stale)} of an earlier run in {out}")
    if args.replay:
        from ..replay import data, html

        run = data.load_run(out)
        write("replay.html", lambda p: html.write_html(run, p))
        page = out / "replay.html"
        print(f"wrote {page} ({page.stat().st_size / 1024:.0f} KB)")
    return 0 if result.status == "completed" else 3


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser; for ``sass run ...`` (``argv``) without the other sub-commands' imports."""
    p = argparse.ArgumentParser(
        prog="sass",
        description="Self-Adaptive Swarm System on py_trees: run scenarios, planners and trees.",
    )
    from .. import __version__

    p.add_argument("--version", action="version", version=f"sass {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one scenario")
    run.add_argument(
        "scenario",
        help="scenario YAML file, or a shipped one by name (static, r10-t2, faults/lossy-20)",
    )
    if argv and argv[0] != "run":
        laws = "see sass run --help"  # never shown: spares the other commands numpy and scipy
    else:
        from ..negotiation import LAWS

        laws = ", ".join(LAWS)
    run.add_argument("--law", help=f"priority law: {laws}")
    run.add_argument("--seed", help="override the scenario's seed (a non-negative integer)")
    run.add_argument(
        "--planner",
        action="append",
        metavar="KIND=NAME",
        help="swap a planner, e.g. formation=cata-u (repeatable)",
    )
    run.add_argument(
        "--param",
        action="append",
        metavar="KIND.NAME=VALUE",
        help="a planner parameter, e.g. formation.length_scale=1000 (repeatable)",
    )
    run.add_argument(
        "--tree",
        help="tree file, YAML or BT.CPP XML, relative to the current directory "
        "(default: the scenario's)",
    )
    run.add_argument("--out", help="directory for results.json, trace.csv, trajectories.png")
    run.add_argument("--no-trace", action="store_true", help="do not write trace.csv")
    run.add_argument(
        "--replay", action="store_true", help="also write replay.html (see `sass replay`)"
    )
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument(
        "--debug-blackboard",
        action="store_true",
        help="ports through py_trees' blackboard Clients: access checks and the activity "
        f"stream (--out DIR/{ACTIVITY_FILE}); slower, same trace",
    )
    run.add_argument(
        "--runtime",
        choices=("sim", "zenoh"),
        default="sim",
        help="sim: one process; zenoh: a world process and one process per robot",
    )
    run.add_argument("--run-id", help="key prefix sass/<id>/ of a zenoh run (default: random)")
    add_allow_import(run)
    run.set_defaults(func=cmd_run)
    if argv and argv[0] == "run":
        return p  # a run needs none of the other sub-commands (nor their imports)
    only = _COMMAND_MODULES.get(argv[0]) if argv else None
    for module in (only,) if only in _SUBCOMMANDS else _SUBCOMMANDS:
        try:
            mod = importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name is None or not module.startswith(exc.name):
                raise
            continue
        mod.register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    try:
        _allow_imports(args)
        return int(args.func(args))
    except SassError as exc:
        print(f"sass: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sass: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
