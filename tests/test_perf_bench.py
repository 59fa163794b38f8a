"""The benchmark's scaling curve: a tiny curve measured for real, its figure inspected."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import matplotlib

matplotlib.use("Agg")
import matplotlib.image
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def _bench() -> ModuleType:
    spec = importlib.util.spec_from_file_location("bench", ROOT / "benchmarks" / "bench.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["bench"] = module
    spec.loader.exec_module(module)
    return module


def test_tiny_scaling_curve_is_measured_and_drawn(tmp_path: Path) -> None:
    bench = _bench()
    out = tmp_path / "scaling.png"
    points = bench.scaling_curve((8, 24), 1, out)
    assert [p["robots"] for p in points] == [8, 24]
    assert all(p["routing_tick_s"] > 0.0 and p["peak_mb"] > 0.0 for p in points)

    # The file: a PNG of the size asked for (6 x 4 in at 100 dpi), not blank.
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pixels = matplotlib.image.imread(out)
    assert pixels.shape[:2] == (400, 600)
    assert np.ptp(pixels[..., :3]) > 0.5

    # The figure: log-log axes, the measured points, the fit through them, its exponent.
    fig, slope = bench.scaling_figure(points)
    try:
        (ax,) = fig.axes
        assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
        measured, fit = ax.get_lines()
        assert list(measured.get_xdata()) == [8.0, 24.0]
        assert list(measured.get_ydata()) == [p["routing_tick_s"] for p in points]
        # Two points: the fitted line passes through both.
        assert np.allclose(fit.get_ydata(), measured.get_ydata())
        expected = np.log(points[1]["routing_tick_s"] / points[0]["routing_tick_s"]) / np.log(3)
        assert abs(slope - expected) < 1e-9
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert labels == ["routing tick (CPU s)", f"fit: N^{slope:.2f}"]
        assert "robots N" in ax.get_xlabel() and "CPU seconds" in ax.get_ylabel()
    finally:
        plt.close(fig)


def test_variants_route_by_the_planner_and_round_they_name() -> None:
    from sass_bt.scenario.schema import load_scenario

    bench = _bench()
    scenario = load_scenario(ROOT / "scenarios" / "bench" / "r100-t5.yaml")
    paper = bench.with_variant(scenario, "paper")
    detour = bench.with_variant(scenario, "detour")
    assert (paper.planners["routing"], paper.negotiation.routing_round) == (
        "paper-stop-go",
        "broadcast",
    )
    assert (detour.planners["routing"], detour.negotiation.routing_round) == (
        "priority-stop-go",
        "local",
    )
    assert paper.planners["selection"] == scenario.planners["selection"]


def test_r1000_mission_file_is_the_generators_mission() -> None:
    bench = _bench()
    text = (ROOT / "scenarios" / "bench" / "r1000-t50.yaml").read_text(encoding="utf-8")
    assert text == bench.mission_yaml(1000)


def test_benchmark_formations_never_overlap_and_robots_keep_their_density() -> None:
    """Twenty robots a task ring their task at the widened formation radius; rings of
    neighbouring tasks keep a corridor at least two robots wide at every N."""
    from sass_bt.formation import formation_radius

    bench = _bench()
    ring = formation_radius(80.0, 20, 10.0)
    band_area = {}
    for n in (20, 200, 1000, 5000):
        mission = bench.scaling_scenario(n)
        centres = np.array([t["center"] for t in mission["tasks"]], dtype=float)
        assert len(centres) == max(n // 20, 1)
        if len(centres) > 1:
            gaps = np.hypot(*(centres[:, None, :] - centres[None, :, :]).transpose(2, 0, 1))
            np.fill_diagonal(gaps, np.inf)
            assert gaps.min() >= 2 * (ring + 10.0) + 2 * 20.0
        world = mission["world"]
        assert (centres[:, 0] + ring + 10.0 <= world["width"]).all()
        assert (centres[:, 1] - ring - 10.0 >= 0.0).all()
        assert (centres[:, 1] + ring + 10.0 <= world["height"]).all()
        (x0, x1), (y0, y1) = (mission["robots"]["layout"]["random"][k] for k in ("x", "y"))
        assert x1 < centres[:, 0].min() - ring - 10.0  # robots start clear of every ring
        band_area[n] = (x1 - x0) * (y1 - y0) / n
    # The same area per robot at every N (to within the fixed 20 px margins).
    assert max(band_area.values()) / min(band_area.values()) < 1.25


def test_callgrinds_count_is_read_from_its_closing_lines() -> None:
    bench = _bench()
    stderr = "==12== Events    : Ir\n==12== Collected : 4551234567\n==12==\n"
    assert bench.collected(stderr) == 4551234567
    assert bench.collected("==12== no count here\n") is None


def test_the_counted_child_builds_and_runs_the_mission() -> None:
    import subprocess

    bench = _bench()
    args = ["--variant", "paper", "--stop"]
    for stop in ("build", "run"):
        out = subprocess.run(
            [sys.executable, bench.__file__, "--count-child", "scenarios/r5-t1.yaml", *args, stop],
            capture_output=True,
            text=True,
            cwd=bench.ROOT,
            check=False,
        )
        assert out.returncode == 0, out.stderr
