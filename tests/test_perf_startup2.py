"""What one ``sass run`` process leaves out, and that what it does faster comes out the same.

A run imports only what it uses (the Python API, pyplot, networkx, dask, pandas and
scipy.stats stay out); the trajectories PNG is drawn once by the figure's own Agg canvas
and written without ``savefig``, pixel for pixel what ``savefig`` writes; YAML is scanned
by libyaml under the same composer and limits, with the same data, lines and errors as the
pure-Python reader.
"""

from __future__ import annotations

import io
import random
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import py_trees
import pytest
from matplotlib.colors import to_rgba
from PIL import Image

from sass_bt import yamlio
from sass_bt.errors import SassError
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim import plot
from sass_bt.sim.simulation import Simulation
from sass_bt.trees.recorder import StatusRecorder

ROOT = Path(__file__).resolve().parent.parent

NOT_FOR_A_RUN = {
    "matplotlib.pyplot",
    "networkx",
    "pandas",
    "dask",
    "scipy.stats",
    "sass_bt.api",
    "sass_bt.trees.xml",  # BT.CPP XML trees only
    "xml.etree.ElementTree",
}


def modules_after(code: str) -> set[str]:
    """Every module a fresh interpreter holds after running ``code`` in the repository."""
    probe = f"{code}\nimport sys\nprint(' '.join(sorted(sys.modules)))"
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=ROOT
    )
    return set(done.stdout.splitlines()[-1].split())  # after anything the code printed


def test_a_run_with_outputs_imports_only_what_it_uses(tmp_path: Path) -> None:
    code = (
        "from sass_bt.cli import app\n"
        f"assert app.main(['run', 'scenarios/r5-t1.yaml', '--quiet', '--out', {str(tmp_path)!r}])"
        " == 0\n"
    )
    loaded = modules_after(code)
    assert {"sass_bt.sim.simulation", "sass_bt.sim.plot", "matplotlib.figure"} <= loaded
    assert not loaded & NOT_FOR_A_RUN, sorted(loaded & NOT_FOR_A_RUN)
    assert (tmp_path / "trajectories.png").is_file()


def test_the_run_command_line_imports_no_plotting_before_the_run() -> None:
    code = (
        "from sass_bt.cli import app\n"
        "argv = ['run', 'scenarios/r5-t1.yaml', '--out', 'x']\n"
        "assert app.build_parser(argv).parse_args(argv).func is app.cmd_run\n"
        "import sass_bt.sim.simulation, sass_bt.outputs, sass_bt.replay.timeline\n"
    )
    loaded = modules_after(code)
    assert "sass_bt.sim.simulation" in loaded
    assert not {m for m in loaded if m.split(".")[0] in ("matplotlib", "PIL")}
    assert not loaded & NOT_FOR_A_RUN


@pytest.fixture(scope="module")
def result() -> Any:
    return Simulation(load_scenario(ROOT / "scenarios/r10-t2.yaml")).run()


def _pixels(source: Any) -> np.ndarray:
    return np.asarray(Image.open(source).convert("RGBA"))


def test_the_png_has_exactly_the_pixels_of_savefig(result: Any, tmp_path: Path) -> None:
    fast = _pixels(plot.plot_trajectories(result, tmp_path / "fast.png"))
    buf = io.BytesIO()
    plot.trajectories_figure(result).savefig(buf, format="png")
    slow = _pixels(buf)
    assert fast.shape == slow.shape == (816, 1200, 4)
    np.testing.assert_array_equal(fast, slow)
    # an opaque picture, written as RGB
    assert Image.open(tmp_path / "fast.png").mode == "RGB"


def test_a_transparent_figure_keeps_its_alpha(result: Any, tmp_path: Path) -> None:
    fig = plot.trajectories_figure(result)
    fig.patch.set_alpha(0.0)
    plot.write_png(fig, tmp_path / "clear.png")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", facecolor="none")
    clear = _pixels(tmp_path / "clear.png")
    assert Image.open(tmp_path / "clear.png").mode == "RGBA"
    assert clear[0, 0, 3] == 0  # the corner shows through
    np.testing.assert_array_equal(clear, _pixels(buf))


def test_the_png_shows_each_robot_where_it_ended_in_its_groups_colour(
    result: Any, tmp_path: Path
) -> None:
    fig = plot.trajectories_figure(result)
    plot.write_png(fig, tmp_path / "t.png")
    image = np.asarray(Image.open(tmp_path / "t.png").convert("RGB")).astype(float)
    assert image.shape == (816, 1200, 3)
    sc = result.scenario
    groups = plot.task_groups(np.array(result.trace.tasks))
    colours = plot.task_colours([t.id for t in sc.tasks])
    palette = {tid: np.array(to_rgba(c)[:3]) * 255 for tid, c in colours.items()}
    palette[0] = np.array(plot.NO_TASK[:3]) * 255
    assert len({int(g) for g in groups}) >= 2  # the colours must tell groups apart
    ax = fig.axes[0]
    end = result.trace.position_array()[-1]
    for k in range(sc.n_robots):
        # inside the disc, right of the time mark (and the vertex's 'x') at its centre
        x, y = ax.transData.transform((end[k, 0] + 0.6 * sc.radius[k], end[k, 1]))
        pixel = image[round(image.shape[0] - y), round(x)]
        nearest = min(palette, key=lambda tid: float(np.abs(palette[tid] - pixel).sum()))
        assert nearest == int(groups[k]), (k, pixel, palette)
    # and the background stays white where nothing is drawn: the figure's corner
    assert (image[2, 2] == 255).all()


# --------------------------------------------------------------------------- tree statuses


@pytest.fixture(scope="module")
def recorded() -> Simulation:
    """r5-t1 run with its tree statuses recorded, as ``sass run --out`` records them."""
    sim = Simulation(load_scenario(ROOT / "scenarios/r5-t1.yaml"), record_tree=True)
    assert not any(t.visitors for t in sim.behaviour_trees)  # no py_trees walk per tick
    sim.run()
    return sim


def test_a_recorded_run_records_after_each_tick_what_its_visitor_records(
    recorded: Simulation,
) -> None:
    slow = Simulation(recorded.scenario)
    by_visitor = StatusRecorder(slow.trees)
    for k, tree in enumerate(slow.behaviour_trees):
        tree.visitors.append(by_visitor.visitor(k + 1, clock=slow._clock))
    slow.run()
    assert recorded.recorder is not None
    statuses = recorded.recorder.to_json()
    assert statuses == by_visitor.to_json()
    assert sum(len(r["changes"]) for r in statuses["robots"].values()) > 100
    assert recorded.trace.digest() == slow.trace.digest()


def test_a_tree_with_a_visitor_of_its_own_still_records(recorded: Simulation) -> None:
    visited = Simulation(recorded.scenario, record_tree=True)
    seen: list[str] = []

    class Names(py_trees.visitors.VisitorBase):
        def run(self, behaviour: py_trees.behaviour.Behaviour) -> None:
            seen.append(behaviour.name)

    visited.behaviour_trees[0].visitors.append(Names(full=True))
    visited.run()
    assert seen  # py_trees' own tick ran for that tree
    assert recorded.recorder is not None and visited.recorder is not None
    assert visited.recorder.to_json() == recorded.recorder.to_json()


# --------------------------------------------------------------------------- YAML


def _read(loader: Any, text: str) -> tuple[str, Any]:
    try:
        return "ok", yamlio._parse(loader(text))
    except Exception as exc:  # the kind of failure is compared, not its wording
        return "error", type(exc).__name__


def _data_files() -> list[Path]:
    dirs = ("scenarios", "trees", "tests", "examples")
    return sorted(p for d in dirs for p in (ROOT / d).rglob("*.yaml"))


needs_libyaml = pytest.mark.skipif(yamlio._FastLoader is None, reason="PyYAML without libyaml")


@needs_libyaml
def test_libyaml_reads_every_shipped_file_as_the_python_reader_does() -> None:
    files = _data_files()
    assert len(files) > 30
    for path in files:
        text = path.read_text(encoding="utf-8")
        fast, slow = _read(yamlio._FastLoader, text), _read(yamlio._BoundedLoader, text)
        if fast[0] == "ok" or slow[0] == "ok":
            assert fast == slow, path  # the same values and the same line of every key path


@needs_libyaml
def test_texts_libyaml_alone_would_take_go_to_the_python_reader() -> None:
    for text in ("a:\t1\n", "{p?atience: 6}\n", "a: 1\n\ufeff\x85b: 2\n"):
        assert _read(yamlio._FastLoader, text)[0] == "ok"  # libyaml takes it ...
        assert _read(yamlio._BoundedLoader, text)[0] == "error"  # ... PyYAML does not
        with pytest.raises(SassError, match="YAML syntax error"):
            yamlio.parse_yaml(text, path="x.yaml")


@needs_libyaml
def test_mutated_files_are_accepted_and_read_alike(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = random.Random(7)
    texts = [p.read_text(encoding="utf-8")[:2000] for p in _data_files()]
    pieces = [*":-[]{},#&*!|>'\"\t ?\n", "- ", ": ", "\n  ", "<<", "&a", "*a", "!!str", "\x85"]
    outcomes = set()
    for _ in range(400):
        chars = list(rng.choice(texts))
        for _ in range(rng.randint(1, 4)):
            at = rng.randrange(len(chars) + 1)
            if rng.random() < 0.5:
                chars.insert(at, rng.choice(pieces))
            elif chars:
                del chars[min(at, len(chars) - 1)]
        text = "".join(chars)
        got = _outcome(text)
        monkeypatch.setattr(yamlio, "_FastLoader", None)
        assert got == _outcome(text), text
        monkeypatch.undo()
        outcomes.add(got[0])
    assert outcomes == {"ok", "error"}


def _outcome(text: str) -> tuple[str, Any]:
    try:
        return "ok", yamlio.parse_yaml(text, path="x.yaml")
    except SassError as exc:
        return "error", str(exc)  # the same message, word for word


def test_a_control_character_is_one_line_not_a_traceback() -> None:
    for text in ("a: \x00\n", "a: \ud800\n"):  # refused by the reader before any parsing
        with pytest.raises(SassError, match="special characters are not allowed"):
            yamlio.parse_yaml(text, path="x.yaml")
