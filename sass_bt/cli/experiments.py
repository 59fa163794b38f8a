"""``sass experiment run | check | plot | report``."""

from __future__ import annotations

import argparse
import shlex
import signal
import sys
from pathlib import Path
from typing import Any

from ..experiments.backends import BACKENDS, DEFAULT_WORKERS
from .app import add_allow_import


def _command(args: argparse.Namespace) -> str:
    return "sass " + " ".join(shlex.quote(a) for a in sys.argv[1:])


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def cmd_check(args: argparse.Namespace) -> int:
    from ..experiments.spec import load_suite

    suite = load_suite(args.file)
    if args.trials is not None:
        suite = suite.first_trials(args.trials)
    total = 0
    for e in suite.experiments:
        n = len(e.cells) * len(e.seeds)
        total += n
        print(f"{e.name}: {len(e.cells)} cells x {len(e.seeds)} seeds = {n} trials")
        for c in e.cells:
            axes = ", ".join(f"{k}={v}" for k, v in c.axes.items())
            print(f"  [{c.index}] {c.label}: {axes}")
    unique = len({t.trial_id for t in suite.trials()})
    shared = f" ({total - unique} shared between experiments, run once)" if unique < total else ""
    print(f"{suite.name}: {unique} trials{shared}")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from ..experiments.backends import make_backend, warm_local
    from ..experiments.runner import run_suite
    from ..experiments.spec import load_suite

    if args.backend == "local":
        warm_local()  # the workers' imports overlap the loading of the suite
    suite = load_suite(args.file)
    if args.trials is not None:
        suite = suite.first_trials(args.trials)
    backend = make_backend(args.backend, workers=args.workers, scheduler=args.scheduler)
    # `kill PID` stops a run as Ctrl-C does: the finished trials and the table are kept
    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        outcome = run_suite(
            suite,
            args.out,
            backend=backend,
            progress=not args.quiet,
            retry_errors=args.retry_errors,
            command=_command(args),
            append=args.append,
            force=args.force,
        )
    finally:
        signal.signal(signal.SIGTERM, previous)
    out = Path(args.out)
    for line in outcome.damaged:
        print(
            f"note: {out / 'trials.jsonl'}:{line}: damaged record skipped; "
            "a trial it held is run again",
            file=sys.stderr,
        )
    print(
        f"{suite.name}: {outcome.recorded}/{outcome.total} trials recorded "
        f"({outcome.already} from before, {outcome.ran} run now in "
        f"{outcome.elapsed_s:.1f} s), {outcome.errors} with errors"
    )
    print(f"table: {out / 'results.csv'}, {out / 'results.jsonl'}")
    if outcome.other:
        print(
            f"note: {outcome.other} stored trials of {out} belong to another experiment file "
            "(or to an earlier version of this one); they are kept but not in the table"
        )
    if outcome.interrupted:
        print(
            "sass: interrupted; every finished trial is kept; run the same command to resume",
            file=sys.stderr,
        )
        return 130
    return 1 if outcome.errors else 0


def cmd_plot(args: argparse.Namespace) -> int:
    from ..experiments.plot import plot_directory

    written = plot_directory(args.dir, formats=tuple(args.format.split(",")), workers=args.workers)
    for path in written:
        print(f"wrote {path}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from .. import outputs
    from ..experiments.report import write_report

    if args.output:
        outputs.output_file(args.output, option="--output")
    path = write_report(args.dir, output=args.output)
    print(f"wrote {path}")
    return 0


def register(subparsers: Any) -> None:
    exp = subparsers.add_parser(
        "experiment", help="sweep scenarios over axes and seeds; plot and report the results"
    )
    sub = exp.add_subparsers(dest="experiment_command", required=True)

    run = sub.add_parser("run", help="run (or resume) every trial of an experiment file")
    run.add_argument("file", help="experiment YAML file, e.g. scenarios/experiments/paper.yaml")
    run.add_argument("--out", required=True, help="results directory (resumable)")
    run.add_argument("--backend", choices=BACKENDS, default="local", help="where trials run")
    run.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://10.0.0.5:8786")
    run.add_argument(
        "--workers",
        type=int,
        help=f"worker processes (default {DEFAULT_WORKERS}; local cluster size for dask)",
    )
    run.add_argument("--trials", type=int, help="run only the first N seeds of each experiment")
    run.add_argument("--retry-errors", action="store_true", help="run failed trials again")
    mix = run.add_mutually_exclusive_group()
    mix.add_argument(
        "--append",
        action="store_true",
        help="--out holds another experiment: keep its results beside this one's",
    )
    mix.add_argument(
        "--force",
        action="store_true",
        help="--out holds another experiment: discard its results",
    )
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    add_allow_import(run)
    run.set_defaults(func=cmd_run)

    check = sub.add_parser("check", help="validate an experiment file and list its cells")
    check.add_argument("file")
    check.add_argument("--trials", type=int, help="count only the first N seeds")
    add_allow_import(check)
    check.set_defaults(func=cmd_check)

    plot = sub.add_parser("plot", help="draw the figures of a results directory")
    plot.add_argument("dir")
    plot.add_argument("--format", default="png,svg", help="comma-separated: png,svg,pdf")
    plot.add_argument(
        "--workers",
        type=int,
        default=DEFAULT_WORKERS,
        help=f"processes drawing figures (default {DEFAULT_WORKERS})",
    )
    plot.set_defaults(func=cmd_plot)

    report = sub.add_parser("report", help="write the Markdown report of a results directory")
    report.add_argument("dir")
    report.add_argument("--output", help="report file (default DIR/report.md)")
    report.set_defaults(func=cmd_report)
