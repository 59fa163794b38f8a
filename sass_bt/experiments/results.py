"""A results directory read back: the suite as run, the table, and statistics over trials.

Trials that raised are left out of every statistic (and counted); trials that hit the tick
limit or lost every robot are measurements like the others, and are counted too, because
their numbers mean something different from a completed run's.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any

from ..errors import SassError
from . import table
from .store import SPEC_FILE
from .trial import ERROR

FIGURES_DIR = "figures"
"""Where ``sass experiment plot`` writes a results directory's figures (and the report
links them): named here, so the report does not import matplotlib to know it."""


@dataclasses.dataclass(frozen=True)
class Stat:
    """Mean and sample standard deviation over trials."""

    mean: float
    std: float
    n: int

    def __str__(self) -> str:
        if self.n == 0:
            return "n/a"
        return f"{_num(self.mean)} ± {_num(self.std)}"


def _num(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    if abs(x) >= 100:
        return f"{x:.0f}"
    if abs(x) >= 10:
        return f"{x:.1f}"
    if abs(x) >= 1:
        return f"{x:.2f}"
    return f"{x:.3f}"


def stat(values: list[float]) -> Stat:
    n = len(values)
    if n == 0:
        return Stat(math.nan, math.nan, 0)
    mean = sum(values) / n
    var = sum((v - mean) ** 2 for v in values) / (n - 1) if n > 1 else 0.0
    return Stat(mean, math.sqrt(var), n)


_ROW_KEYS = ("experiment", "cell", "status", "seed", "label")


def _read_rows(path: Path, fix: str) -> list[dict[str, Any]]:
    """The table's rows; a damaged line is one error naming the file and the line."""
    if not path.exists():
        return []
    rows: list[dict[str, Any]] = []
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SassError(f"cannot read: {exc}", file=str(path), fix=fix) from None
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except ValueError:
            row = None
        if not isinstance(row, dict) or any(k not in row for k in _ROW_KEYS):
            raise SassError("damaged line: not a result row", file=str(path), line=number, fix=fix)
        rows.append(row)
    return rows


class Results:
    def __init__(self, directory: str | Path) -> None:
        self.directory = Path(directory)
        spec = self.directory / SPEC_FILE
        if not spec.exists():
            raise SassError(
                "not a results directory (no experiment.json)",
                file=str(self.directory),
                fix="run 'sass experiment run FILE --out DIR' first",
            )
        rerun = "run 'sass experiment run FILE --out DIR' again to rewrite it"
        try:
            doc = json.loads(spec.read_text(encoding="utf-8"))
            self.suite: dict[str, Any] = doc["suite"]
            self.runs: list[dict[str, Any]] = list(doc.get("runs", []))
            self.experiments = {e["name"]: e for e in self.suite["experiments"]}
            for e in self.experiments.values():
                for c in e["cells"]:
                    int(c["index"]), str(c["label"]), dict(c["axes"])
        except json.JSONDecodeError as exc:
            raise SassError(
                f"damaged: {exc.msg}", file=str(spec), line=exc.lineno, fix=rerun
            ) from None
        except (ValueError, TypeError, KeyError, AttributeError) as exc:
            raise SassError(f"damaged: missing or bad {exc}", file=str(spec), fix=rerun) from None
        self.rows = _read_rows(self.directory / table.JSONL, rerun)

    def rows_of(self, experiment: str, cell: int | None = None) -> list[dict[str, Any]]:
        return [
            r
            for r in self.rows
            if r["experiment"] == experiment and (cell is None or r["cell"] == cell)
        ]

    def values(self, experiment: str, cell: int, metric: str) -> list[float]:
        return [
            float(r[metric])
            for r in self.rows_of(experiment, cell)
            if r["status"] != ERROR and r.get(metric) is not None
        ]

    def stat(self, experiment: str, cell: int, metric: str) -> Stat:
        return stat(self.values(experiment, cell, metric))

    def by_seed(self, experiment: str, cell: int, metric: str) -> dict[int, float]:
        return {
            int(r["seed"]): float(r[metric])
            for r in self.rows_of(experiment, cell)
            if r["status"] != ERROR and r.get(metric) is not None
        }

    def status_counts(self, experiment: str, cell: int) -> dict[str, int]:
        out: dict[str, int] = {}
        for r in self.rows_of(experiment, cell):
            out[r["status"]] = out.get(r["status"], 0) + 1
        return out

    def find_cell(self, experiment: str, axes: dict[str, Any]) -> dict[str, Any] | None:
        """The first cell of ``experiment`` whose axes include ``axes``."""
        exp = self.experiments.get(experiment)
        if exp is None:
            return None
        for c in exp["cells"]:
            if all(c["axes"].get(k) == v for k, v in axes.items()):
                return dict(c)
        return None
