"""Tree diagrams: every tree in every format, golden ascii and Mermaid renderings, status
colours from a recorded run.

Regenerate the golden files after an intended change with
``SASS_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/test_trees_render.py``.
"""

from __future__ import annotations

import os
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sass_bt.cli.app import main
from sass_bt.errors import SassError
from sass_bt.scenario.schema import load_scenario
from sass_bt.sim.simulation import Simulation
from sass_bt.trees import build_tree, expand, load_tree_file, recorder, render

ROOT = Path(__file__).resolve().parent.parent
TREES = sorted((ROOT / "trees").glob("*.yaml"))
IDS = [p.name for p in TREES]
GOLDEN = ROOT / "tests" / "golden"
UPDATE = os.environ.get("SASS_UPDATE_GOLDEN", "") not in ("", "0")
GRAPHVIZ = shutil.which("dot") is not None


def _names(path: Path) -> set[str]:
    return {i.spec.name for i in expand(load_tree_file(path)).iterate()}


# ------------------------------------------------------------------------ every format


@pytest.mark.parametrize("blackboard", [False, True], ids=["plain", "blackboard"])
@pytest.mark.parametrize("fmt", ["ascii", "unicode", "mermaid", "dot"])
@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_text_formats(path: Path, fmt: str, blackboard: bool) -> None:
    doc = load_tree_file(path)
    text = render.render(doc, fmt, blackboard=blackboard)
    assert isinstance(text, str) and text.endswith("\n")
    for name in _names(path):
        assert name in text
    has_keys = "/selection/level" in text
    assert has_keys == blackboard


@pytest.mark.parametrize("blackboard", [False, True], ids=["plain", "blackboard"])
@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_svg_builtin(path: Path, blackboard: bool) -> None:
    doc = load_tree_file(path)
    svg = render.render_svg(doc, engine="builtin", blackboard=blackboard)
    root = ET.fromstring(svg)
    rects = root.findall(".//{http://www.w3.org/2000/svg}rect")
    assert len(rects) == sum(1 for _ in expand(doc).iterate())
    assert float(root.attrib["width"]) > 0


@pytest.mark.skipif(not GRAPHVIZ, reason="Graphviz 'dot' is not installed")
@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_svg_and_png_by_graphviz(path: Path, tmp_path: Path) -> None:
    doc = load_tree_file(path)
    svg = render.render_svg(doc, engine="graphviz", blackboard=True)
    assert ET.fromstring(svg).tag.endswith("svg")
    out = tmp_path / "tree.png"
    assert main(["tree", "render", str(path), "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_without_graphviz_png_says_how_to_install_and_svg_falls_back(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(render.shutil, "which", lambda _name: None)
    doc = load_tree_file(TREES[0])
    with pytest.raises(SassError) as raised:
        render.render_png(doc)
    assert "apt-get install -y graphviz" in str(raised.value)
    assert render.render_svg(doc) == render.render_svg_builtin(doc)


# ------------------------------------------------------------------------ golden files


@pytest.mark.parametrize("fmt", ["ascii", "mermaid"])
@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_golden(path: Path, fmt: str) -> None:
    text = render.render(load_tree_file(path), fmt)
    golden = GOLDEN / f"{path.stem}.{fmt}.txt"
    if UPDATE:
        golden.parent.mkdir(exist_ok=True)
        golden.write_text(str(text), encoding="utf-8")
    assert golden.exists(), f"no {golden.name}: run with SASS_UPDATE_GOLDEN=1 to create it"
    assert text == golden.read_text(encoding="utf-8"), (
        f"{golden.name} differs; if the change is intended, rerun with SASS_UPDATE_GOLDEN=1"
    )


@pytest.mark.parametrize("path", TREES, ids=IDS)
def test_mermaid_pastes_into_markdown(path: Path) -> None:
    text = str(render.render(load_tree_file(path), "mermaid", blackboard=True))
    lines = text.splitlines()
    assert lines[0] == "flowchart TD"
    assert "```" not in text and "\t" not in text
    defined = re.findall(r"^    ([nk]\d+)[\[\(]", text, flags=re.M)
    assert len(defined) == len(set(defined))
    for a, b in re.findall(r"^    ([nk]\d+) -[.-]+>(?:\|\w+\|)? ([nk]\d+)$", text, flags=re.M):
        assert a in defined and b in defined
    for line in lines[1:]:
        assert line.startswith("    "), line
        assert line.count('"') % 2 == 0, line


def test_needs_levels_label_the_edges() -> None:
    text = str(render.render(load_tree_file(ROOT / "trees" / "sass.yaml"), "mermaid"))
    for level in ("safety", "basic", "capability", "teaming", "upgrade"):
        assert f"-->|{level}|" in text


# ------------------------------------------------------------------------ a recorded run


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    sim = Simulation(load_scenario(str(ROOT / "scenarios" / "r5-t1.yaml")))
    rec = recorder.StatusRecorder(sim.trees, robots=[1, 2])
    for _ in range(60):
        sim.step()
        rec.snapshot(sim.world.tick - 1)
    sim.close()
    out = tmp_path_factory.mktemp("run")
    rec.write(out / recorder.FILE_NAME)
    return out


def test_recorded_statuses_at_a_tick(recording: Path) -> None:
    at_start = recorder.load_statuses(recording, robot=1, tick=0)
    later = recorder.load_statuses(recording / recorder.FILE_NAME, robot=1, tick=59)
    doc = load_tree_file(ROOT / "trees" / "sass.yaml")
    assert set(later) == {i.path for i in expand(doc).iterate() if i.spec.type != "SubTree"}
    assert set(later.values()) <= set(recorder.STATUSES)
    # the task is released at tick 50: before it the robot idles, after it the team works
    assert at_start["Robot/tick/needs/upgrade"] == "SUCCESS"
    assert at_start["Robot/tick/needs/teaming"] == "INVALID"
    assert later["Robot/tick"] == "RUNNING"
    assert later["Robot/tick/perceive"] == "SUCCESS"
    assert later["Robot/tick/needs/teaming"] == "RUNNING"
    assert later["Robot/tick/needs/upgrade"] == "INVALID"
    assert later["Robot/tick/needs/safety"] == "INVALID"


def test_recorder_keeps_changes_only(recording: Path) -> None:
    data = recorder.read_recording(recording)
    assert set(data["robots"]) == {"1", "2"}
    entry = data["robots"]["1"]
    n_nodes = len(entry["paths"])
    assert len(entry["changes"]) < n_nodes * 60 / 5
    perceive = entry["paths"].index("Robot/tick/perceive")
    assert [c for c in entry["changes"] if c[1] == perceive] == [[0, perceive, 2]]


def test_recorder_errors(recording: Path, tmp_path: Path) -> None:
    with pytest.raises(SassError, match="robot 3 was not recorded"):
        recorder.load_statuses(recording, robot=3, tick=10)
    with pytest.raises(SassError, match="no recorded tree statuses"):
        recorder.load_statuses(tmp_path, robot=1, tick=10)


def test_render_colours_a_recorded_tick(
    recording: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    tree = str(ROOT / "trees" / "sass.yaml")
    args = ["tree", "render", tree, "--run", str(recording), "--robot", "1", "--tick", "59"]
    assert main([*args, "--format", "ascii"]) == 0
    ascii_out = capsys.readouterr().out
    assert "tick  (Sequence memory=false)  <RUNNING>" in ascii_out
    assert "upgrade  (Idle)  [need: upgrade]  <INVALID>" in ascii_out
    assert main([*args, "--format", "mermaid"]) == 0
    mermaid = capsys.readouterr().out
    assert "classDef running fill:" in mermaid
    running = re.search(r"^    class ([n\d,]+) running$", mermaid, flags=re.M)
    assert running is not None and "n0" in running.group(1).split(",")
    svg = render.render_svg_builtin(
        load_tree_file(tree), statuses=recorder.load_statuses(recording, 1, 59)
    )
    assert render._STATUS_FILL["RUNNING"] in svg and render._STATUS_FILL["SUCCESS"] in svg


def test_render_rejects_a_recording_of_another_tree(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    other = tmp_path / "other.yaml"
    other.write_text("format: 1\ntrees:\n  Other:\n    root: {type: Idle, name: idle}\n")
    assert main(["tree", "render", str(other), "--run", str(recording)]) == 2
    assert "is of another tree" in capsys.readouterr().err


# ------------------------------------------------------------------------ large trees


def test_synthetic_tree_document_has_the_nodes_asked_for() -> None:
    doc = render.synthetic_tree_document(1000)
    assert sum(1 for _ in expand(doc).iterate()) == 1000
    assert sum(1 for _ in build_tree(doc, namespace="/synthetic").iterate()) == 1000
    svg = render.render_svg(doc, engine="builtin")
    assert len(ET.fromstring(svg).findall(".//{http://www.w3.org/2000/svg}rect")) == 1000


# ------------------------------------------------------------------------ the docs

DOCS = ROOT / "docs" / "trees.md"


def test_docs_show_the_current_mermaid_of_the_default_tree() -> None:
    text = str(render.render(load_tree_file(ROOT / "trees" / "sass.yaml"), "mermaid"))
    assert f"```mermaid\n{text}```" in DOCS.read_text(encoding="utf-8")


def test_docs_examples_are_valid_tree_files(tmp_path: Path) -> None:
    blocks = re.findall(r"```yaml\n(format: 1\b.*?)```", DOCS.read_text(encoding="utf-8"), re.S)
    assert blocks
    for i, block in enumerate(blocks):
        path = tmp_path / f"example{i}.yaml"
        path.write_text(block, encoding="utf-8")
        build_tree(load_tree_file(path), namespace=f"/docs/{i}")
