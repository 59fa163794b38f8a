"""Benchmark (not a test) of the distributed runtime: one OS process per robot over Zenoh.

For 5, 20 and 50 robot processes on this machine: start-up time, ticks per second, the
latency of a deliberation round (the world publishes the tick until every command is in)
and of a DCM round (a robot posts until it holds every neighbour's post of that round),
p50/p99; beside the in-process simulator's ticks per second over the same ticks.

Run: ``.venv/bin/python benchmarks/runtime_bench.py [--ticks 150] [--sizes 5 20 50]``.
"""

from __future__ import annotations

import argparse
import logging
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
FIXED = {5: ROOT / "scenarios" / "r5-t1.yaml", 20: ROOT / "scenarios" / "static.yaml"}


def scenario_for(n: int, tmp: Path) -> Path:
    """The paper's files for 5 and 20 robots; otherwise the R100+T5 layout with ``n``."""
    if n in FIXED:
        return FIXED[n]
    doc = yaml.safe_load((ROOT / "scenarios" / "bench" / "r100-t5.yaml").read_text())
    doc["name"] = f"r{n}-t5"
    doc["robots"]["count"] = n
    path = tmp / f"r{n}-t5.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path


def bench(n: int, ticks: int, tmp: Path) -> dict[str, float]:
    from sass_bt.runtime.launcher import LocalRun, Options
    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    path = scenario_for(n, tmp)
    sim = Simulation(load_scenario(path))
    started = time.perf_counter()
    while sim.world.tick < ticks and not sim.world.mission_done():
        sim.step()
    sim_rate = sim.world.tick / (time.perf_counter() - started)
    sim.close()

    scenario = load_scenario(path)
    launched = time.perf_counter()
    with LocalRun(scenario, Options(scenario=path), round_timeout=30.0) as local:
        local.start()
        missing = local.world.wait_for_robots(300.0)
        assert not missing, f"robots {missing} did not start"
        joined = time.perf_counter()
        w = local.world.sim.world
        while w.tick < ticks and not w.mission_done():
            local.world.step()
        ran = time.perf_counter() - joined
        local.world.stop("benchmark")
        done = w.tick
    rounds = np.array(local.world.latencies) * 1e3
    waits = np.array(local.world.dcm_waits) * 1e3
    return {
        "robots": n,
        "ticks": done,
        "startup_s": joined - launched,
        "ticks_per_s": done / ran,
        "round_p50_ms": float(np.percentile(rounds, 50)),
        "round_p99_ms": float(np.percentile(rounds, 99)),
        "dcm_rounds": len(waits),
        "dcm_p50_ms": float(np.percentile(waits, 50)) if len(waits) else float("nan"),
        "dcm_p99_ms": float(np.percentile(waits, 99)) if len(waits) else float("nan"),
        "sim_ticks_per_s": sim_rate,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=150, help="ticks per run (from tick 0)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[5, 20, 50])
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            rows.append(bench(n, args.ticks, Path(tmp)))
    head = (
        "robots  ticks  start s  ticks/s  round p50/p99 ms  DCM rounds  DCM p50/p99 ms"
        "  simulator ticks/s"
    )
    print(head)
    for r in rows:
        print(
            f"{r['robots']:>6}  {r['ticks']:>5}  {r['startup_s']:>7.1f}  {r['ticks_per_s']:>7.1f}"
            f"  {r['round_p50_ms']:>7.2f} / {r['round_p99_ms']:<7.2f}  {r['dcm_rounds']:>10}"
            f"  {r['dcm_p50_ms']:>6.2f} / {r['dcm_p99_ms']:<6.2f}  {r['sim_ticks_per_s']:>17.1f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
