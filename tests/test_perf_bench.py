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
