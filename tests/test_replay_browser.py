"""The replay page in a real headless Chromium: loads clean, follows the slider, shows trees.

Needs the system Chromium (``make test`` installs Debian's ``chromium`` where it can) and the
Python ``playwright`` package (the ``dev`` extra), which drives that browser; where either is
missing the tests are skipped with the reason.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sass_bt.cli.app import main
from sass_bt.replay import data
from sass_bt.trees import recorder

ROOT = Path(__file__).resolve().parent.parent
BROWSER_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("replay") / "static"
    code = main(
        ["run", str(ROOT / "scenarios/static.yaml"), "--out", str(out), "--quiet", "--replay"]
    )
    assert code == 0
    return out


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    sync_api = pytest.importorskip(
        "playwright.sync_api", reason="the playwright package is not installed (pip install .[dev])"
    )
    exe = _chromium()
    if exe is None:
        pytest.skip("no Chromium on this machine (make test installs Debian's chromium as root)")
    profile = tmp_path_factory.mktemp("chromium-profile")
    with sync_api.sync_playwright() as pw:
        # A persistent context is how Playwright takes a fresh --user-data-dir.
        context = pw.chromium.launch_persistent_context(
            str(profile),
            executable_path=exe,
            headless=True,
            args=BROWSER_ARGS,
            viewport={"width": 1400, "height": 900},
        )
        yield context
        context.close()


@pytest.fixture
def page(browser: Any, run_dir: Path) -> Iterator[tuple[Any, list[str]]]:
    pg = browser.new_page()
    problems: list[str] = []
    pg.on(
        "console", lambda m: problems.append(f"{m.type}: {m.text}") if m.type == "error" else None
    )
    pg.on("pageerror", lambda e: problems.append(f"page error: {e}"))
    pg.on(
        "request",
        lambda r: None if r.url.startswith(("file:", "data:")) else problems.append(r.url),
    )
    pg.goto((run_dir / "replay.html").as_uri())
    pg.wait_for_selector("body[data-ready='1']", timeout=15_000)
    yield pg, problems
    pg.close()


def _slide_to(pg: Any, frame: int) -> None:
    """Move the slider as a user does: set its value, fire its input event."""
    pg.eval_on_selector(
        "#slider",
        "(s, f) => { s.value = String(f); s.dispatchEvent(new Event('input')); }",
        frame,
    )


def test_page_loads_without_errors_or_network(page: tuple[Any, list[str]]) -> None:
    pg, problems = page
    assert pg.evaluate("window.replayState.tick") == 0
    assert problems == []


def test_robot_count_matches_the_run(page: tuple[Any, list[str]], run_dir: Path) -> None:
    pg, _ = page
    run = data.load_run(run_dir)
    assert pg.evaluate("window.replayState.robotCount") == run.n_robots == 20
    assert len(pg.evaluate("window.replayState.robots")) == run.n_robots


def test_slider_moves_robots_to_the_traced_positions(
    page: tuple[Any, list[str]], run_dir: Path
) -> None:
    pg, problems = page
    run = data.load_run(run_dir)
    ticks = pg.evaluate("window.replayState.ticks")
    assert ticks == run.ticks.tolist()  # a small run keeps every tick
    seen = []
    for frame in (len(ticks) // 4, (3 * len(ticks)) // 5):
        _slide_to(pg, frame)
        assert pg.evaluate("window.replayState.tick") == ticks[frame]
        robots = pg.evaluate("window.replayState.robots")
        xy = np.array([[r["x"], r["y"]] for r in robots])
        np.testing.assert_allclose(xy, run.position[frame], atol=1e-3)
        assert [r["battery"] for r in robots] == pytest.approx(run.battery[frame], abs=0.006)
        assert [r["stage"] for r in robots] == [run.stages[s] for s in run.stage[frame]]
        seen.append(xy)
    assert not np.allclose(seen[0], seen[1])
    # One tick on with the keyboard, then play for a moment.
    pg.keyboard.press("ArrowRight")
    assert pg.evaluate("window.replayState.tick") == ticks[frame + 1]
    pg.click("#play")
    pg.wait_for_function(f"window.replayState.tick > {ticks[frame + 1]}", timeout=10_000)
    pg.click("#play")
    assert problems == []


def test_clicking_a_robot_opens_its_tree_at_that_tick(
    page: tuple[Any, list[str]], run_dir: Path
) -> None:
    pg, problems = page
    frame, robot = 150, 3
    _slide_to(pg, frame)
    tick = pg.evaluate("window.replayState.tick")
    r = pg.evaluate("window.replayState.robots")[robot - 1]
    x, y = pg.evaluate(f"window.replay.toClient({r['x']}, {r['y']})")
    pg.mouse.click(x, y)
    assert pg.evaluate("window.replayState.selected") == robot
    tree = pg.locator("#tree")
    assert tree.get_attribute("data-robot") == str(robot)
    assert tree.get_attribute("data-tick") == str(tick)
    shown = {
        n.get_attribute("data-path"): n.get_attribute("data-status")
        for n in pg.locator("#tree .node").all()
    }
    expected = recorder.load_statuses(run_dir, robot, tick)
    assert shown == expected
    assert "RUNNING" in shown.values()
    assert f"{r['battery']:.2f} %" in pg.inner_text("#robot")
    assert problems == []


def test_screenshots_at_two_ticks_differ(page: tuple[Any, list[str]]) -> None:
    pg, _ = page
    _slide_to(pg, 60)
    first = pg.locator("#world").screenshot()
    _slide_to(pg, 160)
    second = pg.locator("#world").screenshot()
    _slide_to(pg, 60)
    again = pg.locator("#world").screenshot()
    assert first != second
    assert first == again  # the picture is a function of the tick
