"""The tidy table: one row per trial (its axes, seed, status, error and every kept metric).

Written as ``results.csv`` and ``results.jsonl`` in the order the experiment file expands,
so two runs of the same trials write the same bytes, whichever backend ran them and in
whatever order the trials finished.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from .trial import Trial

CSV = "results.csv"
JSONL = "results.jsonl"
LEAD = ("trial_id", "experiment", "cell", "label")
STATUS = ("seed", "status", "error")


def columns(axes: Sequence[str], metrics: Sequence[str]) -> list[str]:
    return [*LEAD, *axes, *STATUS, *metrics]


def rows(
    trials: Iterable[Trial],
    records: Mapping[str, Mapping[str, Any]],
    axes: Sequence[str],
    metrics: Sequence[str],
) -> list[dict[str, Any]]:
    """One row per trial that has a record, in the trials' order."""
    out = []
    for t in trials:
        rec = records.get(t.trial_id)
        if rec is None:
            continue
        kept = rec.get("metrics", {})
        row: dict[str, Any] = {
            "trial_id": t.trial_id,
            "experiment": t.experiment,
            "cell": t.cell,
            "label": t.label,
        }
        row.update({a: t.axes.get(a) for a in axes})
        row.update({"seed": t.seed, "status": rec.get("status", ""), "error": rec.get("error", "")})
        row.update({m: kept.get(m) if m in t.metrics else None for m in metrics})
        out.append(row)
    return out


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write(directory: str | Path, header: Sequence[str], table: Sequence[Mapping[str, Any]]) -> None:
    """Write both files atomically (a reader never sees half a table)."""
    directory = Path(directory)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    for row in table:
        writer.writerow([_cell(row.get(c)) for c in header])
    _atomic(directory / CSV, buf.getvalue())
    lines = "".join(json.dumps({c: row.get(c) for c in header}) + "\n" for row in table)
    _atomic(directory / JSONL, lines)


def _atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", encoding="utf-8", newline="") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def read(directory: str | Path) -> list[dict[str, Any]]:
    """The table as written, with its JSON types."""
    path = Path(directory) / JSONL
    if not path.exists():
        return []
    with path.open(encoding="utf-8") as fh:
        return [json.loads(line) for line in fh if line.strip()]
