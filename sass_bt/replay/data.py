"""Load a run directory (``sass run --out DIR``) into arrays a replay can draw.

Run directories are data files and so untrusted: a malformed row is one
``file:line: problem (fix)`` error, never a traceback.
"""

from __future__ import annotations

import csv
import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SassError
from ..sim.trace import HEADER
from ..trees import recorder
from . import timeline

TRACE = "trace.csv"
RESULTS = "results.json"


@dataclasses.dataclass
class RunData:
    """A run as arrays: index ``[i, k]`` is trace row ``i`` (tick ``ticks[i]``), robot ``k + 1``."""

    directory: Path
    scene: dict[str, Any]
    results: dict[str, Any]
    ticks: np.ndarray  # (T,) int
    position: np.ndarray  # (T, N, 2) float
    battery: np.ndarray  # (T, N) float, percent
    stage: np.ndarray  # (T, N) int, index into stages
    stages: list[str]
    task: np.ndarray  # (T, N) int, 0 = none
    alive: np.ndarray  # (T, N) bool
    energy: dict[str, Any] | None  # the timeline's energy section, if the run wrote one
    events: dict[str, Any] | None
    trees: dict[str, Any] | None  # the tree status recording, if any

    @property
    def n_robots(self) -> int:
        return int(self.position.shape[1])


def read_trace(path: Path) -> dict[str, Any]:
    """Parse ``trace.csv`` into arrays; every row of a tick must list robots 1..N in order."""
    rows: list[tuple[int, float, float, float, int, int, int]] = []
    stages: dict[str, int] = {}
    robots_seen = 0
    try:
        fh = open(path, newline="", encoding="utf-8")  # noqa: SIM115 - closed below
    except FileNotFoundError:
        raise SassError(
            "no trace", file=str(path), fix="re-run without --no-trace to write trace.csv"
        ) from None
    with fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header is None or tuple(header) != HEADER:
            raise SassError(
                f"header is {header!r}", file=str(path), line=1, fix=f"expected {','.join(HEADER)}"
            )
        last_tick: int | None = None
        expect = 1
        for lineno, row in enumerate(reader, start=2):
            if len(row) != len(HEADER):
                raise SassError(
                    f"{len(row)} fields", file=str(path), line=lineno, fix=f"need {len(HEADER)}"
                )
            try:
                tick, robot = int(row[0]), int(row[1])
                x, y, bat = float(row[2]), float(row[3]), float(row[4])
                task, alive = int(row[6]), int(row[7])
            except ValueError as exc:
                raise SassError(f"not a number: {exc}", file=str(path), line=lineno) from None
            if not (np.isfinite(x) and np.isfinite(y) and np.isfinite(bat)):
                raise SassError("x, y or battery is not finite", file=str(path), line=lineno)
            if tick != last_tick:
                if last_tick is not None:
                    if tick <= last_tick:
                        raise SassError(
                            f"tick {tick} after tick {last_tick}", file=str(path), line=lineno
                        )
                    if robots_seen == 0:
                        robots_seen = expect - 1
                    if expect - 1 != robots_seen:
                        raise SassError(
                            f"tick {last_tick} lists {expect - 1} robots, earlier ticks "
                            f"{robots_seen}",
                            file=str(path),
                            line=lineno,
                        )
                last_tick, expect = tick, 1
            if robot != expect:
                raise SassError(
                    f"robot {robot} where robot {expect} was due", file=str(path), line=lineno
                )
            expect += 1
            s = stages.setdefault(row[5], len(stages))
            rows.append((tick, x, y, bat, s, task, alive))
    if not rows:
        raise SassError("the trace has no rows", file=str(path))
    n = robots_seen or expect - 1
    if len(rows) % n:
        raise SassError(f"the last tick lists fewer than {n} robots", file=str(path))
    arr = np.array(rows, dtype=float).reshape(-1, n, 7)
    return {
        "ticks": arr[:, 0, 0].astype(np.int64),
        "position": arr[:, :, 1:3].copy(),
        "battery": arr[:, :, 3].copy(),
        "stage": arr[:, :, 4].astype(np.int64),
        "stages": list(stages),
        "task": arr[:, :, 5].astype(np.int64),
        "alive": arr[:, :, 6] > 0,
    }


def load_run(directory: str | Path, *, scenario: str | Path | None = None) -> RunData:
    """Read a run directory; ``scenario`` supplies the scene of runs without a timeline."""
    d = Path(directory)
    if not d.is_dir():
        raise SassError("not a run directory", file=str(d), fix="pass a `sass run --out` DIR")
    results: dict[str, Any] = {}
    rp = d / RESULTS
    if rp.exists():
        try:
            loaded = json.loads(rp.read_text(encoding="utf-8"))
        except ValueError as exc:
            raise SassError(f"not JSON: {exc}", file=str(rp)) from None
        if isinstance(loaded, dict):
            results = loaded
    tl = timeline.read_timeline(d) if (d / timeline.FILE_NAME).exists() else None
    if scenario is not None:
        from ..scenario.schema import load_scenario

        scene = timeline.scene(load_scenario(scenario))
    elif tl is not None:
        scene = tl["scene"]
    else:
        raise SassError(
            f"no {timeline.FILE_NAME}, so the canvas and tasks are unknown",
            file=str(d),
            fix="pass --scenario FILE, or re-run with `sass run SCENARIO --out DIR`",
        )
    trace = read_trace(d / TRACE)
    n = trace["position"].shape[1]
    count = scene.get("robots", {}).get("count", n)
    if count != n:
        raise SassError(
            f"the trace has {n} robots, the scenario {count}",
            file=str(d / TRACE),
            fix="pass the scenario this run was made from",
        )
    trees = recorder.read_recording(d) if (d / recorder.FILE_NAME).exists() else None
    return RunData(
        directory=d,
        scene=scene,
        results=results,
        energy=tl["energy"] if tl else None,
        events=tl["events"] if tl else None,
        trees=trees,
        **trace,
    )
