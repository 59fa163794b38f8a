"""Animations of a run: frames follow the trace, GIF and MP4 files are what they claim."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from matplotlib import animation
from PIL import Image

from sass_bt.cli.app import main
from sass_bt.errors import SassError
from sass_bt.replay import animate, data

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> data.RunData:
    out = tmp_path_factory.mktemp("anim") / "r5"
    assert main(["run", str(ROOT / "scenarios/r5-t1.yaml"), "--out", str(out), "--quiet"]) == 0
    return data.load_run(out)


def test_frames_draw_the_traced_positions_and_task_status(run: data.RunData) -> None:
    anim = animate.build_animation(run, max_frames=12)
    try:
        rows = animate.frame_rows(len(run.ticks), 12)
        assert len(rows) == 12 and rows[0] == 0 and rows[-1] == len(run.ticks) - 1
        ax = anim._fig.axes[0]
        anim._func(len(rows) - 1)
        dots = ax.collections[0]
        np.testing.assert_allclose(dots.get_offsets(), run.position[-1])
        assert f"tick {int(run.ticks[-1])}" in ax.get_title()
        disc = next(p for p in ax.patches if hasattr(p, "get_radius"))
        assert disc.get_edgecolor()[:3] == pytest.approx((0x27 / 255, 0xAE / 255, 0x60 / 255))
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert labels and set(labels) <= set(run.stages)
        anim._func(0)
        assert "tick 0 " in ax.get_title()
        assert disc.get_linestyle() == "--"  # not yet released
    finally:
        import matplotlib.pyplot as plt

        anim._draw_was_started = True  # drawn by hand above: no "deleted unrendered" warning
        plt.close(anim._fig)


def test_gif_has_the_frames(run: data.RunData, tmp_path: Path) -> None:
    out = animate.write_animation(run, tmp_path / "r5.gif", writer="gif", max_frames=8, fps=5)
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 8
        first = np.asarray(im.convert("RGB"))
        im.seek(7)
        last = np.asarray(im.convert("RGB"))
    assert first.shape == last.shape and not np.array_equal(first, last)


def test_mp4_through_ffmpeg_or_a_clear_message(
    run: data.RunData, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    if shutil.which("ffmpeg"):
        out = animate.write_animation(run, tmp_path / "r5.mp4", writer="mp4", max_frames=6)
        assert out.read_bytes()[4:8] == b"ftyp"
    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    with pytest.raises(SassError, match="MP4 needs ffmpeg"):
        animate.write_animation(run, tmp_path / "no.mp4", writer="mp4")
