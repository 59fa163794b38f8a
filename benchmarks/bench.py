"""Benchmarks (not tests): fleet ticks per second, seconds per mission, peak memory, scaling.

Run: ``make bench`` or ``.venv/bin/python benchmarks/bench.py [--quick]``. Each mission runs
in a fresh process so that its peak memory (max RSS) is its own.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
MISSIONS = [
    ("R20+T3", "scenarios/static.yaml"),
    ("R100+T5", "scenarios/bench/r100-t5.yaml"),
    ("R1000+T50", "scenarios/bench/r1000-t50.yaml"),
]


def _count_tree_ticks(counter: dict[str, float]) -> Any:
    """Time every tree tick the simulator starts (stock and lean nodes); returns an undo."""
    import py_trees

    from sass_bt.behaviours import lean

    classes = [py_trees.behaviour.Behaviour, lean._Lean]
    originals = [cls.tick_once for cls in classes]

    def wrap(original: Any) -> Any:
        def counted(self: Any) -> None:
            t = time.perf_counter()
            original(self)
            counter["s"] += time.perf_counter() - t
            counter["n"] += 1

        return counted

    for cls, original in zip(classes, originals, strict=True):
        cls.tick_once = wrap(original)  # type: ignore[method-assign]

    def restore() -> None:
        for cls, original in zip(classes, originals, strict=True):
            cls.tick_once = original  # type: ignore[method-assign]

    return restore


def _mission(path: str, max_ticks: int | None = None) -> dict:
    """Child process: run one scenario (or its first ``max_ticks``), time it, count ticks."""

    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    counter = {"n": 0, "s": 0.0}
    t0 = time.perf_counter()
    sim = Simulation(load_scenario(ROOT / path))
    build = time.perf_counter() - t0
    _count_tree_ticks(counter)
    t1 = time.perf_counter()
    if max_ticks is not None:
        while sim.world.tick < max_ticks and not sim.world.mission_done():
            sim.step()
        status = "completed" if sim.world.mission_done() else f"first {max_ticks}"
        s: dict = {"status": status, "ticks": sim.world.tick}
    else:
        s = sim.run().summary
    run = time.perf_counter() - t1
    return {
        "robots": sim.world.n,
        "status": s["status"],
        "ticks": s["ticks"],
        "build_s": build,
        "run_s": run,
        "fleet_ticks_per_s": s["ticks"] / run,
        "robot_ticks_per_s": s["ticks"] * sim.world.n / run,
        "tree_ticks": counter["n"],
        "us_per_tree_tick": 1e6 * counter["s"] / max(counter["n"], 1),
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def bare_tree_comparison(repeats: int = 20000) -> dict:
    """Our routing tick against a bare py_trees tree of the same shape.

    The bare tree mirrors trees/sass.yaml node for node with plain py_trees behaviours whose
    statuses follow one routing tick (every leaf does nothing); ours is measured on a real
    robot mid-route, re-ticked in its deliberation rounds as the simulator does.
    """
    import py_trees
    from py_trees.behaviours import Failure, Running, Success

    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation
    from sass_bt.trees import load_tree_file

    doc = load_tree_file(ROOT / "trees" / "sass.yaml")
    statuses = {"at_goal": Failure, "perform_task": Running}

    def bare(spec: Any, trees: Any) -> Any:
        if spec.type == "SubTree":
            return bare(
                trees[spec.tree].root if hasattr(trees[spec.tree], "root") else trees[spec.tree],
                trees,
            )
        kids = [bare(c, trees) for c in spec.children]
        if spec.type in ("Sequence", "Selector"):
            cls = getattr(py_trees.composites, spec.type)
            return cls(spec.name, memory=bool(spec.params.get("memory", False)), children=kids)
        if spec.type == "Retry":
            return py_trees.decorators.Retry(spec.name, kids[0], spec.params["num_failures"])
        if spec.type == "SuccessIsRunning":
            return py_trees.decorators.SuccessIsRunning(spec.name, kids[0])
        if spec.type in ("RestartOnChange",):
            return py_trees.decorators.Condition(spec.name, kids[0], py_trees.common.Status.SUCCESS)
        if kids:  # NeedsPriority: a selector over the levels, teaming unmet
            return py_trees.composites.Selector(
                spec.name,
                memory=False,
                children=[
                    Failure(name=f"{c.name}_met") if i < 3 else c for i, c in enumerate(kids)
                ],
            )
        return statuses.get(spec.name, Success)(name=spec.name)

    root = bare(doc.trees[doc.main], doc.trees)
    t0 = time.perf_counter()
    for _ in range(repeats):
        root.tick_once()
    bare_us = 1e6 * (time.perf_counter() - t0) / repeats

    sim = Simulation(load_scenario(ROOT / "scenarios" / "static.yaml"))
    while sim.world.tick < 70:
        sim.step()
    counter = {"n": 0, "s": 0.0}
    restore = _count_tree_ticks(counter)
    ticks0 = sim.world.tick
    while sim.world.tick < ticks0 + 30:
        sim.step()
    restore()
    robot_ticks = 30 * sim.world.n
    return {
        "bare_us_per_tick": bare_us,
        "ours_us_per_tree_tick": 1e6 * counter["s"] / counter["n"],
        "ours_us_per_robot_tick": 1e6 * counter["s"] / robot_ticks,
        "rounds_per_robot_tick": counter["n"] / robot_ticks,
    }


def render_benchmark() -> dict | None:
    try:
        from sass_bt.trees import render
    except ImportError:
        return None
    make = getattr(render, "synthetic_tree_document", None)
    if make is None:
        return None
    doc = make(1000)
    t0 = time.perf_counter()
    out = render.render_svg(doc) if hasattr(render, "render_svg") else None
    return {"nodes": 1000, "svg_s": time.perf_counter() - t0, "bytes": len(out or "")}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="skip R1000+T50")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--max-ticks", type=int, help=argparse.SUPPRESS)
    ap.add_argument(
        "--r1000-ticks",
        type=int,
        default=None,
        help="run only the first N ticks of R1000+T50 (default: the whole mission)",
    )
    args = ap.parse_args()
    if args.child:
        print(json.dumps(_mission(args.child, args.max_ticks)))
        return 0
    rows = []
    for name, path in MISSIONS:
        if args.quick and name == "R1000+T50":
            continue
        cmd = [sys.executable, __file__, "--child", path]
        if name == "R1000+T50" and args.r1000_ticks:
            cmd += ["--max-ticks", str(args.r1000_ticks)]
        out = subprocess.run(
            cmd,
            capture_output=True,
            text=True,
            cwd=ROOT,
            check=False,
        )
        if out.returncode != 0:
            print(f"{name}: failed\n{out.stderr[-2000:]}", file=sys.stderr)
            continue
        rows.append((name, json.loads(out.stdout.strip().splitlines()[-1])))
    print(
        "mission     robots  status     ticks  build s  run s   fleet ticks/s  robot-ticks/s"
        "  us/tree-tick  peak MB"
    )
    for name, r in rows:
        print(
            f"{name:<11} {r['robots']:>6}  {r['status']:<10} {r['ticks']:>5}  "
            f"{r['build_s']:>7.2f} {r['run_s']:>6.1f}  {r['fleet_ticks_per_s']:>13.1f}"
            f"  {r['robot_ticks_per_s']:>13.0f}  {r['us_per_tree_tick']:>12.0f}"
            f"  {r['peak_mb']:>7.0f}"
        )
    cmp = bare_tree_comparison()
    print(
        f"\nper-robot tick, routing phase of R20+T3: ours {cmp['ours_us_per_robot_tick']:.0f} us "
        f"({cmp['rounds_per_robot_tick']:.2f} deliberation rounds of "
        f"{cmp['ours_us_per_tree_tick']:.0f} us); bare py_trees tree of the same shape "
        f"{cmp['bare_us_per_tick']:.0f} us per tick; ratio per round "
        f"{cmp['ours_us_per_tree_tick'] / cmp['bare_us_per_tick']:.2f}x"
    )
    rb = render_benchmark()
    if rb:
        print(f"render: {rb['nodes']}-node tree to SVG in {rb['svg_s']:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
