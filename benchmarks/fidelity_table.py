"""The "measured effect" table of docs/model.md §8, from a run of the fidelity experiment.

    sass experiment run scenarios/experiments/fidelity.yaml --out docs/results/fidelity
    python benchmarks/fidelity_table.py docs/results/fidelity

Each row compares two cells of one experiment on the same seeds (before → after, mean ±
sample sd over the seeds) for each law; the paired Wilcoxon p-value of the difference is
given where at least one seed differs.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from pathlib import Path

LAWS = ("Low_E", "High_E", "T+Low_E", "T+High_E")

# (row title, experiment, before label, after label, metrics)
ROWS: tuple[tuple[str, str, str, str, tuple[str, ...]], ...] = (
    (
        "3. paper-stop-go: one mover per conflict set (static, A → B)",
        "fidelity-static",
        "A",
        "B",
        ("conflicts.paper", "energy.total", "ticks", "routing_fallbacks"),
    ),
    (
        "4. every robot in every routing round, 3 + 5 exchanges (static, B → C)",
        "fidelity-static",
        "B",
        "C",
        ("energy.communication", "energy.communication_share", "energy.total"),
    ),
    (
        "6. one tick = one routing round of 0.4 s (static, C → D)",
        "fidelity-static",
        "C",
        "D",
        ("ticks", "energy.total", "energy.communication_share", "conflicts.paper"),
    ),
    (
        "7. formation circles widened only where discs touch (static, D → E)",
        "fidelity-static",
        "D",
        "E",
        ("conflicts.paper", "energy.total", "distance.total", "routing_fallbacks"),
    ),
    (
        "6. releases by time, not after the previous task (dynamic 1+1+1)",
        "fidelity-releases",
        "after",
        "timed",
        ("ticks", "energy.total", "conflicts.paper"),
    ),
    (
        "9. batteries N(90, 30) floored at 30 %, not clipped at 1 % (laws)",
        "fidelity-laws-floor",
        "min 1",
        "min 30",
        ("deaths", "tasks_completed", "energy.total", "conflicts.paper"),
    ),
)

# CATA_U is run under Low_E only, as the paper compares it.
CATA_U = (
    "8. CATA_U length scale L = 200 → 1000 px (static, Low_E)",
    "fidelity-cata-u",
    "L 200",
    "L 1000",
    ("conflicts.paper", "conflicts.formation_contested", "energy.total", "distance.total"),
)


def _load(directory: Path) -> list[dict[str, object]]:
    """One row per cell and seed (a trial two cells share appears under both labels)."""
    path = directory / "results.jsonl"
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        sys.exit(f"{path}: cannot read ({exc.strerror}); run the fidelity experiment first")
    return [json.loads(line) for line in lines if line.strip()]


def _values(records: list[dict[str, object]], experiment: str, label: str) -> dict[int, dict]:
    return {
        int(r["seed"]): r  # type: ignore[call-overload]
        for r in records
        if r["experiment"] == experiment and r["label"] == label and r["status"] == "completed"
    }


def _fmt(values: list[float]) -> str:
    mean = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    digits = 3 if abs(mean) < 1 and mean != 0 else 1
    return f"{mean:.{digits}f} ± {sd:.{digits}f}"


def _cell(before: dict[int, dict], after: dict[int, dict], metric: str) -> str:
    seeds = sorted(set(before) & set(after))
    if not seeds:
        return "n/a"
    b = [float(before[s][metric]) for s in seeds]
    a = [float(after[s][metric]) for s in seeds]
    text = f"{_fmt(b)} → {_fmt(a)}"
    if any(x != y for x, y in zip(a, b, strict=True)) and len(seeds) > 1:
        from scipy.stats import wilcoxon

        p = float(wilcoxon(a, b, zero_method="zsplit").pvalue)
        text += f" (p {p:.2g})" if math.isfinite(p) else ""
    return text


def table(records: list[dict[str, object]]) -> str:
    head = "| change (scenario) | metric | " + " | ".join(LAWS) + " |"
    out = [head, "|" + "---|" * (2 + len(LAWS))]
    for title, experiment, before, after, metrics in ROWS:
        for k, metric in enumerate(metrics):
            cells = [
                _cell(
                    _values(records, experiment, f"{before} {law}"),
                    _values(records, experiment, f"{after} {law}"),
                    metric,
                )
                for law in LAWS
            ]
            out.append(f"| {title if k == 0 else ''} | {metric} | " + " | ".join(cells) + " |")
    title, experiment, before, after, metrics = CATA_U
    for k, metric in enumerate(metrics):
        cell = _cell(
            _values(records, experiment, before), _values(records, experiment, after), metric
        )
        blank = " | ".join("" for _ in LAWS[1:])
        out.append(f"| {title if k == 0 else ''} | {metric} | {cell} | {blank} |")
    return "\n".join(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="results directory of the fidelity run")
    args = parser.parse_args()
    print(table(_load(args.results)))


if __name__ == "__main__":
    main()
