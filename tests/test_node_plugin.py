"""A user's own node type in their own package: pip-installed, listed, validated, run.

The package registers a leaf under the entry-point group ``sass_bt.nodes``; it is installed
into this environment with pip (no network: the stdlib-only PEP 517 backend of
``test_external_planner``), and then used only through the command line, as a user would:
``sass nodes`` lists it, ``sass tree validate`` accepts a YAML tree that uses it (with a
relative path, from the current directory), and ``sass run --tree`` runs a mission in which
the node talks to its robot through the robot protocol and writes a log.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path

import pytest
from test_external_planner import TINY_BACKEND, pip

ROOT = Path(__file__).resolve().parent.parent
SASS = Path(sys.executable).with_name("sass")
DIST = "sass-position-log"
MODULE = "position_log_node"

NODE = textwrap.dedent(
    '''
    """Appends where its robot is to a file, every tick: a node type of a third party."""

    from __future__ import annotations

    import json

    from py_trees.ports import PortInformation as Port

    from sass_bt.behaviours.base import S, SassBehaviour


    class LogPosition(SassBehaviour):
        """Writes robot id, battery and position as one JSON line, then succeeds."""

        DESCRIPTION = "Appends the robot's id, battery and position to a file."
        INPUT_PORTS = {"path": Port(str, description="the log file")}
        OUTPUT_PORTS = {"count": Port(int, default_value=0, description="lines written")}

        def initialise(self) -> None:
            self.count = 0

        def update(self) -> S:
            io = self.io  # the RobotProtocol of docs/nodes.md
            x, y = (float(v) for v in io.position)
            with open(self.get_input("path"), "a", encoding="utf-8") as out:
                out.write(json.dumps({"id": io.id, "battery": io.battery, "at": [x, y]}) + "\\n")
            self.count += 1
            self._set_output("count", self.count)
            return S.SUCCESS


    class NotANode:
        """Registered by mistake: the catalogue says so instead of failing."""
    '''
)

PYPROJECT = f"""\
[build-system]
requires = []
build-backend = "tiny_backend"
backend-path = ["."]

[project]
name = "{DIST}"
version = "0.2.0"
description = "A node type for sass-bt, outside its source tree"

[project.entry-points."sass_bt.nodes"]
LogPosition = "{MODULE}:LogPosition"
NotANode = "{MODULE}:NotANode"

[tool.tiny-backend]
packages = ["{MODULE}"]
"""


@pytest.fixture
def installed(tmp_path: Path) -> Iterator[None]:
    assert pip("show", DIST).returncode != 0, f"{DIST} is already installed"
    package = tmp_path / DIST
    (package / MODULE).mkdir(parents=True)
    (package / MODULE / "__init__.py").write_text(NODE, encoding="utf-8")
    (package / "pyproject.toml").write_text(PYPROJECT, encoding="utf-8")
    (package / "tiny_backend.py").write_text(TINY_BACKEND, encoding="utf-8")
    try:
        done = pip("install", "--no-deps", "--no-build-isolation", str(package))
        assert done.returncode == 0, done.stdout + done.stderr
        yield
    finally:
        undone = pip("uninstall", "--yes", DIST)
        assert undone.returncode == 0, undone.stdout + undone.stderr


def sass(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(SASS), *args], capture_output=True, text=True, check=False, cwd=cwd)


TREE = f"""\
format: 1
include: {ROOT / "trees" / "sass.yaml"}
main: Logged
trees:
  Logged:
    description: The default tree, and a log of every robot's position.
    root:
      type: Sequence
      name: logged
      params: {{memory: false}}
      children:
        - {{type: LogPosition, name: log, ports: {{path: positions.jsonl, count: "{{lines}}"}}}}
        - {{type: SubTree, name: sass, tree: Robot}}
"""


def test_an_installed_node_type_is_listed_validated_and_runs_a_mission(
    installed: None, tmp_path: Path
) -> None:
    work = tmp_path / "work"
    work.mkdir()
    listed = sass("nodes", cwd=work)
    assert listed.returncode == 0, listed.stderr
    assert f"LogPosition  (action)\n    from {DIST} 0.2.0 ({MODULE}:LogPosition)" in listed.stdout
    assert "    in   path   str" in listed.stdout
    assert f"NotANode: {DIST} 0.2.0 ({MODULE}:NotANode) is not a py_trees behaviour class" in (
        listed.stdout
    )

    (work / "logged.yaml").write_text(TREE, encoding="utf-8")
    checked = sass("tree", "validate", "logged.yaml", cwd=work)
    assert checked.returncode == 0, checked.stderr
    (work / "typo.yaml").write_text(TREE.replace("LogPosition", "LogPositon"), encoding="utf-8")
    typo = sass("tree", "validate", "typo.yaml", cwd=work)
    assert typo.returncode == 1
    assert "unknown node type 'LogPositon' (did you mean 'LogPosition'?" in typo.stderr

    scenario = ROOT / "scenarios" / "r5-t1.yaml"
    ran = sass("run", str(scenario), "--tree", "logged.yaml", "--quiet", cwd=work)
    assert ran.returncode == 0, ran.stderr
    assert "completed after" in ran.stdout
    lines = [json.loads(x) for x in (work / "positions.jsonl").read_text().splitlines()]
    assert {line["id"] for line in lines} == {1, 2, 3, 4, 5}
    assert len({tuple(line["at"]) for line in lines if line["id"] == 1}) > 10  # it moved


def test_a_tree_cannot_name_a_module(tmp_path: Path) -> None:
    (tmp_path / "t.yaml").write_text(
        "format: 1\ntrees:\n  Main:\n    root: {type: 'os:system'}\n", encoding="utf-8"
    )
    checked = sass("tree", "validate", "t.yaml", cwd=tmp_path)
    assert checked.returncode == 1
    assert checked.stderr.strip() == (
        "t.yaml:4: Main/os:system: unknown node type 'os:system' (a tree names node types, "
        "not modules: install a package that registers the class under the entry-point "
        "group 'sass_bt.nodes' (see docs/nodes.md))"
    )
