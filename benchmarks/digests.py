"""Trace digests of every scenario in ``scenarios/`` (bench and experiment files excluded).

A change that must not move numbers is checked by running this before and after:

    python benchmarks/digests.py > /tmp/before.json   # on the old code
    python benchmarks/digests.py --check /tmp/before.json   # on the new code

``--check`` exits 1 and names every scenario whose trace changed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def scenario_files() -> list[Path]:
    skip = {"bench", "experiments"}
    return sorted(
        p
        for p in (ROOT / "scenarios").rglob("*.yaml")
        if not skip & set(p.relative_to(ROOT / "scenarios").parts)
    )


def digests(paths: list[Path]) -> dict[str, str]:
    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    out: dict[str, str] = {}
    for path in paths:
        result = Simulation(load_scenario(path)).run()
        out[str(path.relative_to(ROOT))] = f"{result.status}:{result.ticks}:{result.trace.digest()}"
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", type=Path, help="compare against digests written earlier")
    args = ap.parse_args()
    now = digests(scenario_files())
    if args.check is None:
        json.dump(now, sys.stdout, indent=1, sort_keys=True)
        print()
        return 0
    before = json.loads(args.check.read_text())
    changed = sorted(k for k in before.keys() | now.keys() if before.get(k) != now.get(k))
    for k in changed:
        print(f"changed: {k}: {before.get(k)} -> {now.get(k)}")
    print(f"{len(now) - len(changed)}/{len(now)} traces identical")
    return 1 if changed else 0


if __name__ == "__main__":
    raise SystemExit(main())
