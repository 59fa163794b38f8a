"""``sass planners list|check`` and ``sass compare``: what is installed, whether it keeps the
contract, and what swapping one buys.

``sass compare SCENARIO --planner formation=cata-u --seeds 10`` runs the scenario over the
same seeds twice, once with the scenario's planners (side A) and once with the swapped ones
(side B), and prints side by side the conflicts, the energy and each side's formation
distance against the Hungarian optimum of the same instances. The numbers are computed by
:func:`compare` and rendered by the pure :func:`format_comparison`.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import PlannerError, SassError
from ..negotiation import LAWS
from ..planning import registry
from ..planning.api import KINDS

# --------------------------------------------------------------------------- planners list


def format_planners(specs: Iterable[registry.PlannerSpec]) -> tuple[str, list[str]]:
    """The listing of ``specs`` and the problems found while loading them."""
    lines: list[str] = []
    problems: list[str] = []
    kind = None
    for spec in specs:
        if spec.kind != kind:
            kind = spec.kind
            if lines:
                lines.append("")
            lines.append(f"{kind} planners (entry-point group {spec.group})")
        try:
            cls = spec.load()
        except PlannerError as exc:
            lines.append(f"  {spec.id}  [cannot be loaded]")
            lines.append(f"      from  {_origin(spec)}")
            for other in spec.clashes:
                lines.append(f"      and   {other.origin}")
            lines.append(f"      error {exc}")
            problems.append(f"{spec.kind} planner '{spec.id}'")
            continue
        doc = (cls.__doc__ or "").strip().splitlines()
        summary = f"  {doc[0]}" if doc else ""
        lines.append(f"  {spec.id}  {cls.__name__}{summary}")
        lines.append(f"      from  {_origin(spec)}")
        declared = getattr(cls, "PARAMETERS", ())
        if not declared:
            lines.append("      no parameters")
        width = max(
            (len(f"{p.name}: {registry.describe_type(p)} = {p.default!r}") for p in declared),
            default=0,
        )
        for p in declared:
            head = f"{p.name}: {registry.describe_type(p)} = {p.default!r}"
            lines.append(f"      {head.ljust(width)}  {p.description}")
    return "\n".join(lines), problems


def _origin(spec: registry.PlannerSpec) -> str:
    if spec.distribution is None and ":" in spec.id:
        module = spec.id.partition(":")[0]
        return f"module {module}, imported by name (allowed by --allow-import)"
    return spec.origin


def named_specs(items: Sequence[str]) -> list[registry.PlannerSpec]:
    """``KIND=NAME`` arguments as planner specs: an installed id, or ``module:Class`` from a
    module allowed by ``--allow-import`` (as ``sass run`` allows them); nothing imported."""
    from .common import _planner_overrides

    out = []
    for item in items:
        for kind, name in _planner_overrides([item]).items():
            if kind not in KINDS:
                registry.available(kind)  # raises with the known kinds
            if ":" in name:
                registry.check_import(name, what=f"{kind} planner '{name}'")
                out.append(registry.PlannerSpec(name, kind, name, distribution=None))
            else:
                out.append(registry.spec(kind, name))
    return out


def cmd_list(args: argparse.Namespace) -> int:
    if args.kind is not None and args.kind not in KINDS:
        registry.available(args.kind)  # raises with the known kinds
    if args.planners:
        chosen = [s for s in named_specs(args.planners) if args.kind in (None, s.kind)]
    else:
        chosen = registry.specs(args.kind)
    text, problems = format_planners(chosen)
    print(text or "no planners installed")
    if problems:
        raise PlannerError(
            f"{len(problems)} installed planner(s) cannot be loaded: {', '.join(problems)}",
            fix="see the listing above",
        )
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    """The conformance suite (``sass_bt.testing``) on the named or every installed planner."""
    from ..planning import conformance

    chosen = named_specs(args.planners) if args.planners else registry.specs(args.kind)
    chosen = [s for s in chosen if args.kind in (None, s.kind)]
    failed = 0
    for spec in chosen:
        print(f"{spec.kind} planner {spec.id}")
        for check in conformance.check_planner(spec.id, spec.kind):
            try:
                check()
            except AssertionError as exc:
                failed += 1
                message = " ".join(str(exc).split())
                print(f"  FAIL  {check.name}: {message}")
            else:
                print(f"  ok    {check.name}")
    checks = len(chosen) * len(conformance.CHECKS)
    print(f"{checks - failed} passed, {failed} failed")
    return 1 if failed else 0


# --------------------------------------------------------------------------- compare


@dataclasses.dataclass(frozen=True)
class Side:
    """One side of a comparison: its planners and one summary per seed."""

    label: str
    planners: dict[str, str]
    runs: tuple[dict[str, Any], ...]


@dataclasses.dataclass(frozen=True)
class Comparison:
    scenario: str
    law: str
    seeds: tuple[int, ...]
    sides: tuple[Side, Side]


METRICS: tuple[tuple[str, str, Callable[[dict[str, Any]], float]], ...] = (
    ("ticks", "ticks", lambda s: s["ticks"]),
    ("conflicts.total", "conflicts: total", lambda s: s["conflicts"]["total"]),
    ("conflicts.selection", "  selection", lambda s: s["conflicts"]["selection"]),
    ("conflicts.formation", "  formation", lambda s: s["conflicts"]["formation"]),
    (
        "conflicts.formation_contested",
        "  contested vertices",
        lambda s: s["conflicts"]["formation_contested"],
    ),
    ("conflicts.routing", "  routing", lambda s: s["conflicts"]["routing"]),
    (
        "conflicts.routing_pairs",
        "  potential collisions",
        lambda s: s["conflicts"]["routing_pairs"],
    ),
    ("energy.moving", "energy (%): moving", lambda s: s["energy"]["moving"]),
    ("energy.idle", "  idle", lambda s: s["energy"]["idle"]),
    ("energy.communication", "  communication", lambda s: s["energy"]["communication"]),
    ("energy.total", "  total", lambda s: s["energy"]["total"]),
    (
        "formation_distance.planned",
        "formation distance (px): planned",
        lambda s: s["formation_distance"]["planned"],
    ),
    (
        "formation_distance.optimal",
        "  optimal (Hungarian)",
        lambda s: s["formation_distance"]["optimal"],
    ),
    (
        "formation_distance.ratio",
        "  ratio planned / optimal",
        lambda s: s["formation_distance"]["ratio"],
    ),
)
"""Key, row label and how to read it from a run summary, in the order printed."""


def compare(
    scenario: str | Path,
    swaps: dict[str, str],
    *,
    seeds: Sequence[int] | None = None,
    n_seeds: int = 10,
    law: str | None = None,
    tree: str | None = None,
    progress: Callable[[str], None] | None = None,
    notice: Callable[[str], None] | None = None,
) -> Comparison:
    """Run ``scenario`` with its planners and with ``swaps`` over the same seeds.

    ``seeds`` defaults to ``n_seeds`` consecutive seeds from the scenario's own. Every
    planner is built once before the first run, so a misspelt name fails at once.
    """
    from ..scenario.schema import load_scenario
    from ..sim.simulation import Simulation

    if not swaps:
        raise SassError("nothing to compare", fix="swap a planner, e.g. --planner formation=cata-u")
    base = load_scenario(scenario, law=law)
    swapped = load_scenario(scenario, law=law, planners=swaps)
    if notice is not None:
        from .common import dropped_params_notes

        for line in dropped_params_notes(str(scenario), swapped, swaps):
            notice(line)
    for loaded in (base, swapped):
        for kind, name in loaded.planners.items():
            registry.create(kind, name, loaded.planner_params.get(kind))
    if seeds is None:
        if n_seeds < 1:
            raise SassError(f"--seeds {n_seeds}: need at least one seed")
        seeds = range(base.seed, base.seed + n_seeds)
    sides: list[Side] = []
    for label, overrides in (("A", {}), ("B", swaps)):
        runs = []
        planners: dict[str, str] = {}
        for seed in seeds:
            if progress is not None:
                progress(f"side {label}, seed {seed}")
            loaded = load_scenario(scenario, law=law, seed=seed, planners=overrides or None)
            planners = dict(loaded.planners)
            runs.append(Simulation(loaded, tree=tree).run().summary)
        sides.append(Side(label, planners, tuple(runs)))
    return Comparison(
        scenario=base.name, law=base.law, seeds=tuple(seeds), sides=(sides[0], sides[1])
    )


def _mean_sd(values: Sequence[float]) -> tuple[float, float]:
    array = np.asarray(values, dtype=float)
    sd = float(array.std(ddof=1)) if len(array) > 1 else 0.0
    return float(array.mean()), sd


def _figure(value: float, ratio: bool) -> str:
    return f"{value:.3f}" if ratio else f"{value:.1f}" if abs(value) < 1e5 else f"{value:.3g}"


def _completed(side: Side, seeds: Sequence[int]) -> str:
    """``9/10 (seed 5: all_dead)``."""
    others = [
        f"seed {seed}: {s['status']}"
        for seed, s in zip(seeds, side.runs, strict=True)
        if s["status"] != "completed"
    ]
    done = f"{len(side.runs) - len(others)}/{len(side.runs)}"
    return f"{done} ({', '.join(others)})" if others else done


def format_per_seed(result: Comparison) -> str:
    """One line per seed and side: status, ticks, conflicts, energy and formation ratio."""
    head = ("seed", "side", "status", "ticks", "conflicts", "energy", "ratio")
    rows = [head]
    for k, seed in enumerate(result.seeds):
        for side in result.sides:
            s = side.runs[k]
            rows.append(
                (
                    str(seed),
                    side.label,
                    s["status"],
                    str(s["ticks"]),
                    str(s["conflicts"]["total"]),
                    f"{s['energy']['total']:.1f}",
                    f"{s['formation_distance']['ratio']:.3f}",
                )
            )
    widths = [max(len(row[c]) for row in rows) for c in range(len(head))]
    return "\n".join("  ".join(cell.rjust(widths[c]) for c, cell in enumerate(row)) for row in rows)


@dataclasses.dataclass(frozen=True)
class Paired:
    """One metric over the shared seeds: each side's mean ± sd, B − A per seed, the test."""

    a: tuple[float, float]
    b: tuple[float, float]
    diff: tuple[float, float]
    """Mean and sd of B − A over the seeds (the paired difference)."""
    p: float | None
    """Two-sided Wilcoxon signed-rank p over the seeds, as the experiment report tests;
    ``None`` when B equals A on every seed."""
    n: int
    """Seeds paired."""
    ties: int


def paired(result: Comparison, read: Callable[[dict[str, Any]], float]) -> Paired:
    """The paired comparison of one metric: seed ``k`` ran both sides from the same state."""
    from ..experiments.report import _wilcoxon  # the report's test, so the two agree

    a_side, b_side = result.sides
    a = [float(read(s)) for s in a_side.runs]
    b = [float(read(s)) for s in b_side.runs]
    diffs = [y - x for x, y in zip(a, b, strict=True)]
    return Paired(
        a=_mean_sd(a),
        b=_mean_sd(b),
        diff=_mean_sd(diffs),
        p=_wilcoxon(diffs),
        n=len(diffs),
        ties=sum(1 for d in diffs if d == 0),
    )


def _p_cell(test: Paired, alpha: float) -> str:
    if test.p is None:
        return "equal"
    return f"{test.p:.3g}" + (" *" if test.p < alpha else "")


def format_comparison(result: Comparison) -> str:
    """The summary table: each side's mean ± sd over the seeds, and the paired test of B − A."""
    from ..experiments.report import ALPHA

    a, b = result.sides
    seeds = result.seeds
    span = f"{seeds[0]}..{seeds[-1]}" if len(seeds) > 1 else f"{seeds[0]}"
    rows: list[tuple[str, ...]] = [
        ("", "A: scenario's planners", "B: swapped", "B - A (paired)", "p", "n"),
    ]
    for kind in KINDS:
        pa, pb = a.planners.get(kind, ""), b.planners.get(kind, "")
        rows.append((f"{kind} planner", pa, pb, "" if pa == pb else "swapped", "", ""))
    rows.append(("runs completed", _completed(a, seeds), _completed(b, seeds), "", "", ""))
    for key, name, read in METRICS:
        ratio = key.endswith("ratio")
        test = paired(result, read)

        def cell(pair: tuple[float, float], sign: str = "", ratio: bool = ratio) -> str:
            mean, sd = pair
            text = f"{mean:{sign}.3f}" if ratio else f"{mean:{sign}.1f}"
            return f"{text} ± {_figure(sd, ratio)}"

        rows.append(
            (
                name,
                cell(test.a),
                cell(test.b),
                cell(test.diff, "+"),
                _p_cell(test, ALPHA),
                str(test.n),
            )
        )
    ratios = [[s["formation_distance"]["ratio"] for s in side.runs] for side in (a, b)]
    rows.append(
        (
            "  ratio min..max",
            f"{min(ratios[0]):.3f}..{max(ratios[0]):.3f}",
            f"{min(ratios[1]):.3f}..{max(ratios[1]):.3f}",
            "",
            "",
            "",
        )
    )
    widths = [max(len(row[c]) for row in rows) for c in range(len(rows[0]))]
    head = (
        f"{result.scenario}, law {result.law}, seeds {span} ({len(seeds)} runs a side); "
        "mean ± sd over the seeds; B - A per seed, two-sided Wilcoxon signed-rank p "
        f"(* p < {ALPHA}; equal: B = A on every seed)"
    )
    body = [
        "  ".join(
            (row[0].ljust(widths[0]), *(row[c].rjust(widths[c]) for c in range(1, len(row))))
        ).rstrip()
        for row in rows
    ]
    return "\n".join([head, *body])


def comparison_json(result: Comparison) -> dict[str, Any]:
    """The per-seed numbers of every row, for a file."""
    return {
        "scenario": result.scenario,
        "law": result.law,
        "seeds": list(result.seeds),
        "sides": {
            side.label: {
                "planners": side.planners,
                "runs": [
                    {
                        "seed": seed,
                        "status": s["status"],
                        **{key: read(s) for key, _, read in METRICS},
                    }
                    for seed, s in zip(result.seeds, side.runs, strict=True)
                ],
            }
            for side in result.sides
        },
        "paired": {
            key: {
                "mean_difference": test.diff[0],
                "sd_difference": test.diff[1],
                "p": test.p,
                "n": test.n,
                "ties": test.ties,
            }
            for key, _, read in METRICS
            for test in (paired(result, read),)
        },
    }


def cmd_compare(args: argparse.Namespace) -> int:
    from .common import _planner_overrides

    def note(text: str) -> None:
        print(f"sass compare: {text}", file=sys.stderr, flush=True)

    from .. import bundled
    from .app import _tree_option

    result = compare(
        bundled.scenario_path(args.scenario),  # a shipped scenario by name, as `sass run`
        _planner_overrides(args.planner),
        n_seeds=args.seeds,
        seeds=range(args.seed, args.seed + args.seeds) if args.seed is not None else None,
        law=args.law,
        tree=_tree_option(args.tree),  # from the current directory, as `sass run --tree`
        progress=None if args.quiet else note,
        notice=lambda text: print(f"sass: note: {text}", file=sys.stderr, flush=True),
    )
    print(format_comparison(result))
    if args.per_seed:
        print()
        print(format_per_seed(result))
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(comparison_json(result), indent=1) + "\n", encoding="utf-8")
        print(f"wrote {out}")
    return 0


# --------------------------------------------------------------------------- sub-commands


def register(subparsers: Any) -> None:
    """Add ``planners list|check`` and ``compare`` to the ``sass`` command line."""
    from .app import add_allow_import

    planners = subparsers.add_parser("planners", help="the installed planners")
    sub = planners.add_subparsers(dest="planners_command", required=True)
    for name, func, summary, which in (
        (
            "list",
            cmd_list,
            "every installed planner: kind, parameters and where it comes from",
            "only these",
        ),
        (
            "check",
            cmd_check,
            "run the planner conformance suite (sass_bt.testing) on planners",
            "default: every installed planner",
        ),
    ):
        command = sub.add_parser(name, help=summary)
        command.add_argument("--kind", help=f"only this kind ({', '.join(KINDS)})")
        command.add_argument(
            "planners",
            nargs="*",
            metavar="KIND=NAME",
            help=f"{which}; a NAME may be module:Class (with --allow-import)",
        )
        add_allow_import(command)
        command.set_defaults(func=func)

    cmp = subparsers.add_parser(
        "compare",
        help="run a scenario with its planners and with swapped ones over N seeds",
    )
    cmp.add_argument("scenario", help="scenario YAML file")
    cmp.add_argument(
        "--planner",
        action="append",
        metavar="KIND=NAME",
        required=True,
        help="the swap of side B, e.g. formation=cata-u (repeatable)",
    )
    cmp.add_argument("--seeds", type=int, default=10, help="number of seeds (default 10)")
    cmp.add_argument("--seed", type=int, help="first seed (default: the scenario's)")
    cmp.add_argument("--law", help=f"priority law for both sides: {', '.join(LAWS)}")
    cmp.add_argument(
        "--tree",
        help="tree file, YAML or BT.CPP XML, from the current directory (default: the scenario's)",
    )
    cmp.add_argument("--per-seed", action="store_true", help="also print one line per run")
    cmp.add_argument("--out", help="write the per-seed numbers to this JSON file")
    cmp.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    add_allow_import(cmp)
    cmp.set_defaults(func=cmd_compare)
