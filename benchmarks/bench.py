"""Benchmarks (not tests): seconds per mission, ticks per second, cost per robot-tick, memory.

Run: ``make bench`` or ``.venv/bin/python benchmarks/bench.py [--quick]``. Each mission runs
in a fresh process so that its peak memory (max RSS) and CPU time are its own. Per mission:
ticks, CPU and wall seconds of the run, fleet ticks/s, robot-ticks/s, µs per robot-tick
against two references measured in the same run (a bare stock py_trees tree of the same
shape as a robot's tree, ticked alone; and the whole-fleet numpy lower bound of one routing
tick), peak memory. Then the scaling curve: N = 20 … 5000 at the density of R1000+T50, the
CPU cost of a routing tick, the fitted exponent, saved as ``benchmarks/scaling.png``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
MISSIONS = [
    ("R20+T3", "scenarios/static.yaml"),
    ("R100+T5", "scenarios/bench/r100-t5.yaml"),
    ("R1000+T50", "scenarios/bench/r1000-t50.yaml"),
]
VARIANTS = {
    "paper": ("paper-stop-go", "broadcast"),
    "detour": ("priority-stop-go", "local"),
}
"""Routing planner and routing round of each measured variant: the authors' stop-and-go
with its broadcast routing round, and the detouring planner with local proposals."""
SCALING = (20, 50, 100, 200, 500, 1000, 2000, 5000)
RELEASE = 5
"""Tick at which the scaling scenarios release their tasks."""


def _cpu() -> float:
    return time.process_time()


# ----------------------------------------------------------------------------- missions


def _count_tree_ticks(counter: dict[str, float]) -> Any:
    """Time every tree tick the simulator starts (stock and lean nodes); returns an undo."""
    import py_trees

    from sass_bt.behaviours import lean

    classes = [py_trees.behaviour.Behaviour, lean._Lean]
    originals = [cls.tick_once for cls in classes]

    def wrap(original: Any) -> Any:
        def counted(self: Any) -> None:
            t = _cpu()
            original(self)
            counter["s"] += _cpu() - t
            counter["n"] += 1

        return counted

    for cls, original in zip(classes, originals, strict=True):
        cls.tick_once = wrap(original)  # type: ignore[method-assign]

    def restore() -> None:
        for cls, original in zip(classes, originals, strict=True):
            cls.tick_once = original  # type: ignore[method-assign]

    return restore


def with_variant(scenario: Any, variant: str) -> Any:
    """``scenario`` routed by one of :data:`VARIANTS` (everything else as the file says)."""
    planner, rounds = VARIANTS[variant]
    return dataclasses.replace(
        scenario,
        planners={**scenario.planners, "routing": planner},
        negotiation=dataclasses.replace(scenario.negotiation, routing_round=rounds),
    )


def _mission(path: str, variant: str, max_ticks: int | None = None) -> dict:
    """Child process: run one scenario (or its first ``max_ticks``), time it, count ticks."""
    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    c0, t0 = _cpu(), time.perf_counter()
    sim = Simulation(with_variant(load_scenario(ROOT / path), variant))
    build_cpu = _cpu() - c0
    c1, t1 = _cpu(), time.perf_counter()
    if max_ticks is not None:
        while sim.world.tick < max_ticks and not sim.world.mission_done():
            sim.step()
        status = "completed" if sim.world.mission_done() else f"first {max_ticks}"
        s: dict = {"status": status, "ticks": sim.world.tick}
    else:
        s = sim.run().summary
    cpu, wall = _cpu() - c1, time.perf_counter() - t1
    n = sim.world.n
    return {
        "robots": n,
        "variant": variant,
        "status": s["status"],
        "ticks": s["ticks"],
        "build_cpu_s": build_cpu,
        "build_wall_s": t1 - t0,
        "cpu_s": cpu,
        "wall_s": wall,
        "fleet_ticks_per_s": s["ticks"] / cpu,
        "robot_ticks_per_s": s["ticks"] * n / cpu,
        "us_per_robot_tick": 1e6 * cpu / max(s["ticks"] * n, 1),
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


# ----------------------------------------------------------------------------- references


def bare_tree_comparison(repeats: int = 5000) -> dict:
    """One deliberation round of a robot's tree against a bare py_trees tree of its shape.

    The bare tree mirrors trees/sass.yaml node for node with stock py_trees composites and
    plain behaviours whose statuses follow one routing tick (every leaf does nothing); ours is
    measured on the real robots of R20+T3 mid-route, as the simulator ticks them.
    """
    import py_trees
    from py_trees.behaviours import Failure, Running, Success

    from sass_bt.behaviours import lean
    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation
    from sass_bt.trees import load_tree_file

    doc = load_tree_file(ROOT / "trees" / "sass.yaml")
    statuses = {"at_goal": Failure, "perform_task": Running}

    def bare(spec: Any, trees: Any, twin: Any) -> Any:
        if spec.type == "SubTree":
            sub = trees[spec.tree]
            return bare(sub.root if hasattr(sub, "root") else sub, trees, twin)
        kids = [bare(c, trees, twin) for c in spec.children]
        if spec.type in ("Sequence", "Selector"):
            cls = twin(getattr(py_trees.composites, spec.type))
            return cls(spec.name, memory=bool(spec.params.get("memory", False)), children=kids)
        if spec.type == "Retry":
            return twin(py_trees.decorators.Retry)(spec.name, kids[0], spec.params["num_failures"])
        if spec.type == "SuccessIsRunning":
            return twin(py_trees.decorators.SuccessIsRunning)(spec.name, kids[0])
        if spec.type in ("RestartOnChange",):
            return py_trees.decorators.Condition(spec.name, kids[0], py_trees.common.Status.SUCCESS)
        if kids:  # NeedsPriority: a selector over the levels, teaming unmet
            return twin(py_trees.composites.Selector)(
                spec.name,
                memory=False,
                children=[
                    Failure(name=f"{c.name}_met") if i < 3 else c for i, c in enumerate(kids)
                ],
            )
        return statuses.get(spec.name, Success)(name=spec.name)

    def per_tick(root: Any) -> float:
        c0 = _cpu()
        for _ in range(repeats):
            root.tick_once()
        return 1e6 * (_cpu() - c0) / repeats

    bare_us = per_tick(bare(doc.trees[doc.main], doc.trees, lambda cls: cls))
    lean_us = per_tick(bare(doc.trees[doc.main], doc.trees, lean.lean_class))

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
        "lean_us_per_tick": lean_us,
        "ours_us_per_round": 1e6 * counter["s"] / counter["n"],
        "ours_us_per_robot_tick": 1e6 * counter["s"] / robot_ticks,
        "rounds_per_robot_tick": counter["n"] / robot_ticks,
    }


def numpy_lower_bound(n: int = 1000, repeats: int = 20) -> float:
    """µs per robot of one routing tick done for the whole fleet at once in numpy/scipy.

    Straight steps, k-d candidate pairs and swept distances, conflict components, a priority
    order, the safety guard and the energy books: the work a tick must do at the least.
    """
    import numpy as np
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    from sass_bt import geometry

    rng = np.random.default_rng(1)
    side = float(np.sqrt(n * 3937.0))
    pos = rng.uniform(0.0, side, (n, 2))
    goal = rng.uniform(0.0, side, (n, 2))
    radius = np.full(n, 10.0)
    battery = rng.normal(90.0, 10.0, n)
    c0 = _cpu()
    for _ in range(repeats):
        step = geometry.step_toward(pos, goal, 10.0)
        pairs = geometry.potential_conflicts(pos, step, radius, margin=1e-6)
        graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        _, labels = connected_components(graph, directed=False)
        order = np.lexsort((np.arange(n), battery, labels))
        safe, _held = geometry.resolve_safety(pos[order], step[order], radius[order])
        moved = np.hypot(*safe.T)
        battery = battery - 0.1 * moved / 10.0 - 0.04
    return 1e6 * (_cpu() - c0) / (repeats * n)


# ----------------------------------------------------------------------------- scaling


PITCH = (440.0, 480.0)
"""Centre-to-centre spacing of the task grid, x and y. Twenty robots form a ring of radius
163 px (``formation.formation_radius``), so neighbouring formations keep corridors of 94 px
and 134 px, two to three robots wide: close enough to crowd, never overlapping."""
BENCH_ENERGY = {"move": 0.01, "idle": 0.004, "comm_round": 0.001}
"""The paper's costs divided by ten: batteries ten times the paper's robots', for a world
five times as wide (docs/model.md, "The benchmark missions")."""


def scaling_scenario(n: int) -> dict:
    """A mission of ``n`` robots and ``n / 20`` tasks at the density of R1000+T50.

    The robots stand on the left at a fixed density (a band 1350 √(n/1000) px wide and
    3000 √(n/1000) px high); the tasks are a grid of :data:`PITCH` to their right, row by
    row, as many rows as the height holds.
    """
    scale = (n / 1000.0) ** 0.5
    band, height = 1350.0 * scale, 3000.0 * scale
    n_tasks = max(n // 20, 1)
    rows = max(1, int((height - 600.0) // PITCH[1]) + 1)
    cols = -(-n_tasks // rows)
    x0 = band + 450.0
    tasks = []
    for k in range(n_tasks):
        row, col = divmod(k, cols)
        tasks.append(
            {
                "id": k + 1,
                "center": [x0 + PITCH[0] * col, 300.0 + PITCH[1] * row],
                "radius": 80,
                "duration": 50,
                "release": {"tick": RELEASE},
            }
        )
    width = x0 + PITCH[0] * (cols - 1) + 300.0
    world_height = max(height, 600.0 + PITCH[1] * (-(-n_tasks // cols) - 1))
    return {
        "name": f"scaling-r{n}",
        "description": f"Scaling: {n} robots at the density of R1000+T50.",
        "seed": 1,
        "tick_limit": 3000,
        "law": "T+Low_E",
        "energy": dict(BENCH_ENERGY),
        "world": {"width": width, "height": world_height},
        "robots": {
            "count": n,
            "radius": 10,
            "step": 10,
            "comm_range": 2.0 * max(width, world_height),
            "battery": {"distribution": "normal", "mean": 90, "std": 10},
            "layout": {"random": {"x": [20, band], "y": [20, height - 20], "spacing": 30}},
        },
        "tasks": tasks,
    }


def mission_name(n: int) -> str:
    return f"r{n}-t{max(n // 20, 1)}"


def mission_yaml(n: int) -> str:
    """The text of ``scenarios/bench/r{n}-t{n/20}.yaml``: :func:`scaling_scenario` under
    its mission name (``--write-mission N`` writes it; a test keeps the file in step)."""
    import yaml

    mission = scaling_scenario(n)
    mission["name"] = mission_name(n)
    mission["description"] = (
        f"Benchmark: {n} robots, {len(mission['tasks'])} tasks, seeded random layout."
    )
    head = (
        f"# {mission['description']}\n"
        f"# Written by `benchmarks/bench.py --write-mission {n}` (scaling_scenario): robots on\n"
        "# the left, the tasks a grid whose formations never overlap, batteries ten times the\n"
        '# paper\'s (docs/model.md, "The benchmark missions").\n'
    )
    return head + yaml.safe_dump(mission, sort_keys=False, default_flow_style=None)


def _scaling_point(n: int, ticks: int) -> dict:
    """Child process: per-tick CPU of the first ``ticks`` ticks after the release."""
    import yaml

    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"r{n}.yaml"
        path.write_text(yaml.safe_dump(scaling_scenario(n)), encoding="utf-8")
        c0 = _cpu()
        sim = Simulation(load_scenario(path))
        build = _cpu() - c0
    per_tick = []
    while sim.world.tick < RELEASE + 1 + ticks and not sim.world.mission_done():
        c = _cpu()
        sim.step()
        per_tick.append(_cpu() - c)
    after = per_tick[RELEASE + 1 :]
    return {
        "robots": n,
        "build_cpu_s": build,
        "release_tick_s": per_tick[RELEASE] if len(per_tick) > RELEASE else float("nan"),
        "routing_tick_s": sorted(after)[len(after) // 2] if after else float("nan"),
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def scaling_figure(points: list[dict]) -> tuple[Any, float]:
    """Log-log per-tick cost against N with its fitted power law, and the exponent."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    n = np.array([p["robots"] for p in points], dtype=float)
    cost = np.array([p["routing_tick_s"] for p in points], dtype=float)
    slope, intercept = np.polyfit(np.log(n), np.log(cost), 1)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog(n, cost, "o-", label="routing tick (CPU s)")
    ax.loglog(n, np.exp(intercept) * n**slope, "--", label=f"fit: N^{slope:.2f}")
    ax.set_xlabel("robots N (density of R1000+T50)")
    ax.set_ylabel("CPU seconds per tick")
    ax.set_title("sass-bt: cost of a routing tick")
    ax.legend()
    fig.tight_layout()
    return fig, float(slope)


def plot_scaling(points: list[dict], out: Path) -> float:
    """Save :func:`scaling_figure` as a PNG; returns the fitted exponent."""
    import matplotlib.pyplot as plt

    fig, slope = scaling_figure(points)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return slope


def scaling_curve(sizes: tuple[int, ...], ticks: int, out: Path | None = None) -> list[dict]:
    """One point per fleet size, each measured in its own process; the PNG when ``out``."""
    points = []
    for n in sizes:
        try:
            points.append(_child(["--scale-child", str(n), "--scaling-ticks", str(ticks)]))
        except RuntimeError as exc:
            print(f"scaling N={n}: failed\n{exc}", file=sys.stderr)
            continue
        p = points[-1]
        print(
            f"N={n:>5}: build {p['build_cpu_s']:6.1f} s, release tick {p['release_tick_s']:7.2f} s,"
            f" routing tick {p['routing_tick_s']:7.3f} s ({1e6 * p['routing_tick_s'] / n:.0f} us"
            f" per robot), peak {p['peak_mb']:.0f} MB",
            flush=True,
        )
    if out is not None and len(points) >= 2:
        slope = plot_scaling(points, out)
        print(f"scaling exponent of a routing tick: {slope:.2f} (figure {out})")
    return points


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


# ----------------------------------------------------------------------------- instructions


def _count_child(path: str, variant: str, stop: str) -> None:
    """Child under callgrind: build the mission's simulation, and run it unless ``stop`` is
    ``build``: the two counts differ by the run's instructions."""
    from sass_bt.scenario.schema import load_scenario
    from sass_bt.sim.simulation import Simulation

    sim = Simulation(with_variant(load_scenario(ROOT / path), variant))
    if stop == "run":
        sim.run()


def collected(stderr: str) -> int | None:
    """The instruction count in callgrind's closing lines (``Collected : N``)."""
    found = re.findall(r"Collected\s*:\s*(\d+)", stderr)
    return int(found[-1]) if found else None


def instructions(path: str, variant: str) -> float | None:
    """Millions of instructions of one run of the mission, or None without valgrind.

    Counted by callgrind, so they do not drift with the machine as seconds do (this
    virtual machine's speed varies by up to 2x over a day): a change that saves work shows
    up in the count of the same run, whatever else the machine is doing. Hash seed and BLAS
    threads are fixed so that two counts of the same code agree."""
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        return None
    env = {**os.environ, "PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1"}
    tool = [valgrind, "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable]
    counts = []
    for stop in ("build", "run"):
        out = subprocess.run(
            [*tool, __file__, "--count-child", path, "--variant", variant, "--stop", stop],
            capture_output=True,
            text=True,
            cwd=ROOT,
            env=env,
            check=False,
        )
        count = collected(out.stderr)
        if out.returncode != 0 or count is None:
            raise RuntimeError(out.stderr[-2000:])
        counts.append(count)
    return (counts[1] - counts[0]) / 1e6


# ----------------------------------------------------------------------------- main


def _child(args: list[str]) -> dict:
    # One BLAS thread, as the ``sass`` command asks for (sass_bt/cli/__init__.py).
    env = {"OPENBLAS_NUM_THREADS": "1", **os.environ}
    out = subprocess.run(
        [sys.executable, __file__, *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
        env=env,
    )
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-2000:])
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip R1000+T50 and N > 1000")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--variant", default="detour", help=argparse.SUPPRESS)
    ap.add_argument("--scale-child", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--max-ticks", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--count-child", help=argparse.SUPPRESS)
    ap.add_argument("--stop", default="run", help=argparse.SUPPRESS)
    ap.add_argument(
        "--instructions",
        action="store_true",
        help="also count the instructions of R20+T3's run under each variant (needs valgrind)",
    )
    ap.add_argument(
        "--r1000-ticks",
        type=int,
        default=None,
        help="run only the first N ticks of R1000+T50 (default: the whole mission)",
    )
    ap.add_argument(
        "--paper-r1000-ticks",
        type=int,
        default=30,
        help="ticks of R1000+T50 under the paper variant (its broadcast round is O(N^2))",
    )
    ap.add_argument(
        "--variants",
        default=",".join(VARIANTS),
        help=f"comma-separated routing variants to measure (of {', '.join(VARIANTS)})",
    )
    ap.add_argument("--scaling-ticks", type=int, default=5, help="routing ticks per N")
    ap.add_argument("--no-scaling", action="store_true", help="skip the scaling curve")
    ap.add_argument(
        "--write-mission",
        type=int,
        metavar="N",
        help="write the benchmark mission of N robots to scenarios/bench/ and stop",
    )
    args = ap.parse_args()
    if args.write_mission:
        text = mission_yaml(args.write_mission)
        out = ROOT / "scenarios" / "bench" / f"{mission_name(args.write_mission)}.yaml"
        tmp = out.with_suffix(".yaml.tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(out)
        print(f"wrote {out.relative_to(ROOT)}")
        return 0
    if args.child:
        print(json.dumps(_mission(args.child, args.variant, args.max_ticks)))
        return 0
    if args.count_child:
        _count_child(args.count_child, args.variant, args.stop)
        return 0
    if args.scale_child:
        print(json.dumps(_scaling_point(args.scale_child, args.scaling_ticks)))
        return 0

    cmp = bare_tree_comparison()
    floor_us = numpy_lower_bound()
    print(f"{time.strftime('%Y-%m-%d')}, Python {sys.version.split()[0]}")
    print(
        "mission     variant robots  status     ticks  CPU s  wall s  fleet ticks/s"
        "  robot-ticks/s  us/robot-tick  x bare tree  x numpy  peak MB"
    )
    for name, path in MISSIONS:
        if args.quick and name == "R1000+T50":
            continue
        for variant in args.variants.split(","):
            cap = None
            if name == "R1000+T50":
                cap = args.paper_r1000_ticks if variant == "paper" else args.r1000_ticks
            extra = ["--max-ticks", str(cap)] if cap else []
            try:
                r = _child(["--child", path, "--variant", variant, *extra])
            except RuntimeError as exc:
                print(f"{name} {variant}: failed\n{exc}", file=sys.stderr)
                continue
            us = r["us_per_robot_tick"]
            print(
                f"{name:<11} {variant:<7} {r['robots']:>6}  {r['status']:<10} {r['ticks']:>5}  "
                f"{r['cpu_s']:>5.1f}  {r['wall_s']:>6.1f}  {r['fleet_ticks_per_s']:>13.1f}"
                f"  {r['robot_ticks_per_s']:>13.0f}  {us:>13.0f}"
                f"  {us / cmp['bare_us_per_tick']:>11.1f}  {us / floor_us:>7.0f}"
                f"  {r['peak_mb']:>7.0f}",
                flush=True,
            )
    print(
        f"\none deliberation round of a robot's tree (R20+T3 routing, leaves' work included): "
        f"{cmp['ours_us_per_round']:.0f} us; bare stock py_trees tree of the same shape "
        f"{cmp['bare_us_per_tick']:.0f} us; "
        f"ratio {cmp['ours_us_per_round'] / cmp['bare_us_per_tick']:.2f}x "
        f"({cmp['rounds_per_robot_tick']:.2f} rounds per robot-tick)"
    )
    print(
        f"the same bare tree built from our lean composites and decorators: "
        f"{cmp['lean_us_per_tick']:.0f} us "
        f"({cmp['lean_us_per_tick'] / cmp['bare_us_per_tick']:.2f}x the stock tree)"
    )
    print(f"whole-fleet numpy lower bound of a routing tick: {floor_us:.1f} us per robot (N=1000)")
    if args.instructions:
        for variant in args.variants.split(","):
            count = instructions(MISSIONS[0][1], variant)
            if count is None:
                print("instructions: valgrind is not installed (apt-get install valgrind)")
                break
            print(f"R20+T3 {variant}: {count:.0f} M instructions (callgrind, run minus set-up)")
    rb = render_benchmark()
    if rb:
        print(f"render: {rb['nodes']}-node tree to SVG in {rb['svg_s']:.2f} s")
    if args.no_scaling:
        return 0
    sizes = tuple(n for n in SCALING if not (args.quick and n > 1000))
    scaling_curve(sizes, args.scaling_ticks, ROOT / "benchmarks" / "scaling.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
