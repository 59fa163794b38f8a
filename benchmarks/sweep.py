"""Where the time of an experiment sweep goes: a trial's phases, the pool, the scheduling.

    python benchmarks/sweep.py scenarios/experiments/static.yaml --trials 1
    python benchmarks/sweep.py scenarios/experiments/paper.yaml --trials 1 --results docs/results

1. Each trial in this process, phase by phase (CPU seconds): the scenario built from the
   cell, the simulation set up (trees built), the run, the metrics read.
2. The same trials through the local backend: the wall time, the CPU and wall seconds the
   workers spent per trial, how many processes ran them, and the pool's efficiency (worker
   CPU over workers x wall: 1.0 when both cores run trials from start to end).
3. With ``--results DIR``: the stored trials' times replayed on ``--workers`` workers in
   the runner's order, against the lower bound (total / workers, or the longest trial).
"""

from __future__ import annotations

import argparse
import heapq
import json
import os
import time
from pathlib import Path
from typing import Any


def probed(trial: Any) -> dict[str, Any]:
    """``run_trial`` with the worker's CPU and wall seconds for it (a top-level function, so
    the pool's workers find it by name)."""
    from sass_bt.experiments.trial import run_trial

    cpu, wall = time.process_time(), time.perf_counter()
    record = run_trial(trial)
    record["_cpu"] = time.process_time() - cpu
    record["_wall"] = time.perf_counter() - wall
    return record


def phases(trials: list[Any]) -> dict[str, float]:
    from sass_bt.experiments.metrics import METRICS, measure
    from sass_bt.scenario.schema import PROJECT_ROOT, build_scenario
    from sass_bt.sim.simulation import Simulation

    out = {"scenario": 0.0, "setup": 0.0, "run": 0.0, "metrics": 0.0}
    for t in trials:
        c0 = time.process_time()
        scenario = build_scenario(t.data, path=str(PROJECT_ROOT / t.scenario_path), seed=t.seed)
        c1 = time.process_time()
        sim = Simulation(scenario)
        c2 = time.process_time()
        result = sim.run()
        c3 = time.process_time()
        measure(result.summary, tuple(METRICS))
        c4 = time.process_time()
        for key, dt in zip(out, (c1 - c0, c2 - c1, c3 - c2, c4 - c3), strict=True):
            out[key] += dt
    return out


def pooled(trials: list[Any], workers: int) -> dict[str, float]:
    from sass_bt.experiments import backends

    records: list[dict[str, Any]] = []
    backends.run_trial = probed  # the pool submits the probe
    backends.warm_local()
    start = time.perf_counter()
    backends.LocalBackend(workers=workers).run(trials, records.append)
    wall = time.perf_counter() - start
    cpu = sum(r["_cpu"] for r in records)
    return {
        "wall": wall,
        "worker_cpu": cpu,
        "worker_wall": sum(r["_wall"] for r in records),
        "processes": len({r["worker"] for r in records}),
        "efficiency": cpu / (workers * wall),
    }


def replay(results: Path, workers: int) -> dict[str, float]:
    """Greedy list scheduling of the stored trials in trial-id order (the runner's)."""
    records = {}
    for line in (results / "trials.jsonl").read_text(encoding="utf-8").splitlines():
        rec = json.loads(line)
        records[rec["trial_id"]] = float(rec["elapsed_s"])
    times = [records[k] for k in sorted(records)]
    free = [0.0] * workers
    for t in times:
        heapq.heappush(free, heapq.heappop(free) + t)
    bound = max(sum(times) / workers, max(times))
    return {"trials": len(times), "total": sum(times), "makespan": max(free), "bound": bound}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file", help="experiment file")
    parser.add_argument("--trials", type=int, default=1, help="seeds of each experiment")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--results", type=Path, help="a results directory to replay")
    args = parser.parse_args()
    from sass_bt.experiments.spec import load_suite

    start = time.process_time()
    suite = load_suite(args.file).first_trials(args.trials)
    load = time.process_time() - start
    trials = list({t.trial_id: t for t in suite.trials()}.values())
    print(f"{suite.name}: {len(trials)} trials; suite loaded in {load:.2f} s CPU")
    cost = phases(trials)
    total = sum(cost.values())
    print(f"in this process: {total:.2f} s CPU, {total / len(trials):.3f} s a trial")
    for key, value in cost.items():
        print(f"  {key:<9} {value:7.2f} s  {100 * value / total:5.1f} %")
    pool = pooled(trials, args.workers)
    print(
        f"{args.workers} workers: {pool['wall']:.2f} s wall, {pool['processes']:.0f} processes,"
        f" worker CPU {pool['worker_cpu']:.2f} s, worker wall {pool['worker_wall']:.2f} s,"
        f" efficiency {pool['efficiency']:.2f} (load {os.getloadavg()[0]:.1f})"
    )
    if args.results:
        r = replay(args.results, args.workers)
        print(
            f"{args.results}: {r['trials']:.0f} trials, {r['total']:.1f} worker-s; in the runner's"
            f" order on {args.workers} workers {r['makespan']:.1f} s, bound {r['bound']:.1f} s"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
