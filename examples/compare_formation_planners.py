"""Run one scenario with two formation planners and compare them, from Python.

    python examples/compare_formation_planners.py [OUT_DIR]

Prints each run's status and per-robot table, the distance each planner made the team
travel, and saves a plot of both runs' paths to OUT_DIR (default: the current directory).
"""

from __future__ import annotations

import sys
from pathlib import Path

from matplotlib.figure import Figure

import sass_bt

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "r5-t1.yaml"


def main(out: Path) -> None:
    fig = Figure(figsize=(12, 6))
    distances = {}
    for i, planner in enumerate(["distance-matrix", "cata-u"]):
        result = sass_bt.run(SCENARIO, planners={"formation": planner}, seed=1)
        distances[planner] = result.summary["distance"]["total"]
        print(f"{planner}: {result.status} after {result.ticks} ticks")
        robots = result.robots  # a pandas DataFrame where pandas is installed
        rows = robots if isinstance(robots, list) else robots.to_dict("records")
        for row in rows:
            print(
                f"  robot {row['robot']}: {row['distance']:7.1f} px, "
                f"battery {row['battery_final']:5.1f} %"
            )
        result.plot(ax=fig.add_subplot(1, 2, i + 1))
    best = min(distances, key=distances.__getitem__)
    print(f"shortest team distance: {best} ({distances[best]:.1f} px)")
    path = out / "formation-planners.png"
    fig.savefig(path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd())
