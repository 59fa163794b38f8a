"""The YAML tree format: every tree validates and builds; every broken tree gets its own
clear message naming file, line and node path; ``sass tree validate`` exits non-zero."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import py_trees
import pytest

from sass_bt.cli.app import main
from sass_bt.errors import TreeError
from sass_bt.trees import build_tree, check_tree_file, expand, load_tree_file, tree_path

ROOT = Path(__file__).resolve().parent.parent
TREES = sorted((ROOT / "trees").glob("*.yaml"))
BROKEN = ROOT / "tests" / "broken_trees"


def _write(tmp_path: Path, text: str, name: str = "tree.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# ------------------------------------------------------------------------ the trees in trees/


@pytest.mark.parametrize("path", TREES, ids=[p.name for p in TREES])
def test_every_tree_validates_and_builds(path: Path) -> None:
    doc, errors = check_tree_file(path)
    assert errors == [] and doc is not None
    root = build_tree(doc, namespace="/test/robot_1")
    built = {tree_path(n) for n in root.iterate()}
    expected = {i.path for i in expand(doc).iterate() if i.spec.type != "SubTree"}
    assert None not in built
    assert built == expected  # every py_trees node carries its stable instance path
    assert len(expected) == sum(1 for _ in root.iterate())  # and the paths are unique


@pytest.mark.parametrize("path", TREES, ids=[p.name for p in TREES])
def test_node_lines_point_at_their_type(path: Path) -> None:
    doc = load_tree_file(path)
    for name, root in doc.trees.items():
        lines = Path(doc.source(name)).read_text(encoding="utf-8").splitlines()
        todo = [root]
        while todo:
            spec = todo.pop()
            assert spec.line is not None
            assert f"type: {spec.type}" in lines[spec.line - 1], spec.path
            todo.extend(spec.children)


def test_validate_accepts_every_tree(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tree", "validate", *map(str, TREES)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [f"{p}: ok" for p in TREES]


# ------------------------------------------------------------------------ broken trees

# file -> (line, node path, words of the problem, words of the fix)
EXPECTED = {
    "yaml_syntax.yaml": (14, "Robot/tick/hold", "YAML syntax error", "fix the YAML"),
    "unknown_node_type.yaml": (
        11,
        "Robot/tick/perceive",
        "unknown node type 'PerceiveWrld'",
        "did you mean 'PerceiveWorld'?",
    ),
    "unknown_port.yaml": (
        14,
        "Robot/routing/at_goal",
        "unknown port 'gaol'",
        "did you mean 'goal'?",
    ),
    "missing_required_port.yaml": (
        14,
        "Robot/tick/perform_task",
        "missing required port 'tasks'",
        "add 'tasks: \"{tasks}\"'",
    ),
    "wrong_port_type.yaml": (
        16,
        "Robot/tick/assess_needs",
        "port 'critical_battery' expects float, got literal 'low'",
        "blackboard key",
    ),
    "duplicate_sibling_names.yaml": (
        13,
        "Robot/tick/wait",
        "duplicate sibling name 'wait'",
        "the first 'wait' is at line 11",
    ),
    "unknown_subtree.yaml": (
        13,
        "Robot/tick/routing",
        "unknown subtree 'Routng'",
        "did you mean 'Routing'?",
    ),
    "recursive_subtree.yaml": (
        27,
        "Search/search/again",
        "recursive subtree: Patrol -> Search -> Patrol",
        "may not contain itself",
    ),
    "unknown_planner.yaml": (
        13,
        "Robot/tick/execute",
        "unknown formation planner 'cata_u'",
        "did you mean 'cata-u'?",
    ),
    "missing_parameter.yaml": (7, "Robot/tick", "missing parameter 'memory'", "params: {memory"),
    "output_port_literal.yaml": (
        11,
        "Robot/tick/reset",
        "output port 'level' must name a blackboard key",
        'level: "{level}"',
    ),
    "unknown_subtree_port.yaml": (
        14,
        "Robot/tick/routing",
        "subtree 'Routing' has no port 'gaol'",
        "did you mean 'goal'?",
    ),
}


def test_every_broken_tree_is_covered() -> None:
    files = {p.name for p in BROKEN.glob("*.yaml")}
    assert set(EXPECTED) <= files
    assert files - set(EXPECTED) == {"unsupported_format.yaml"}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_broken_tree_message(name: str) -> None:
    line, place, problem, fix = EXPECTED[name]
    path = BROKEN / name
    doc, errors = check_tree_file(path)
    assert doc is None
    assert len(errors) == 1, [str(e) for e in errors]
    err = errors[0]
    assert (err.file, err.line, err.place) == (str(path), line, place)
    assert problem in err.problem
    assert err.fix is not None and fix in err.fix
    assert str(err).startswith(f"{path}:{line}: {place}: ")
    with pytest.raises(TreeError) as raised:
        load_tree_file(path)
    assert str(raised.value) == str(err)


def test_messages_are_distinct_per_kind() -> None:
    kinds = {check_tree_file(BROKEN / n)[1][0].problem.split("'")[0] for n in EXPECTED}
    assert len(kinds) == len(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_validate_exits_non_zero_one_line_per_error(
    name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = BROKEN / name
    assert main(["tree", "validate", str(path)]) == 1
    err = capsys.readouterr().err.splitlines()
    line, place, _, _ = EXPECTED[name]
    assert err == [str(check_tree_file(path)[1][0])]
    assert err[0].startswith(f"{path}:{line}: {place}: ")


def test_validate_as_a_process_has_no_traceback() -> None:
    files = [str(BROKEN / n) for n in sorted(EXPECTED)] + [str(TREES[0])]
    done = subprocess.run(
        [sys.executable, "-m", "sass_bt.cli", "tree", "validate", *files],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    assert done.returncode != 0
    assert "Traceback" not in done.stderr
    assert len(done.stderr.splitlines()) == len(EXPECTED)
    assert done.stdout.splitlines() == [f"{TREES[0]}: ok"]


def test_every_error_of_a_file_is_reported(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """format: 1
main: Robot
trees:
  Robot:
    root:
      type: Sequence
      name: tick
      params: {memory: maybe}
      children:
        - {type: Idel, name: a}
        - {type: IsAtGoal, name: b, ports: {tolerence: 1.0}}
        - {type: Idle, name: a}
""",
    )
    errors = check_tree_file(path)[1]
    assert [(e.line, e.place) for e in errors] == [
        (8, "Robot/tick"),
        (10, "Robot/tick/a"),
        (11, "Robot/tick/b"),
        (11, "Robot/tick/b"),
        (12, "Robot/tick/a"),
    ]
    problems = " | ".join(e.problem for e in errors)
    assert "parameter 'memory' must be bool" in problems
    assert "unknown node type 'Idel'" in problems
    assert "unknown port 'tolerence'" in problems
    assert "missing required port 'goal'" in problems
    assert "duplicate sibling name 'a'" in problems


def test_needs_priority_takes_one_child_per_level(tmp_path: Path) -> None:
    kids = "\n".join(f"        - {{type: Idle, name: c{i}}}" for i in range(6))
    path = _write(
        tmp_path,
        f"format: 1\ntrees:\n  Robot:\n    root:\n      type: NeedsPriority\n"
        f"      name: needs\n      children:\n{kids}\n",
    )
    (err,) = check_tree_file(path)[1]
    assert err.place == "Robot/needs" and "one child per need" in err.problem


def test_subtree_inputs_must_be_remapped(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """format: 1
trees:
  Robot:
    root: {type: SubTree, name: routing, tree: Routing}
  Routing:
    ports: {goal: "in: where to go", done: "out: arrived"}
    root: {type: IsAtGoal, name: at_goal, ports: {goal: "{goal}"}}
""",
    )
    (err,) = check_tree_file(path)[1]
    assert (err.line, err.place) == (4, "Robot/routing")
    assert "input port 'goal' of subtree 'Routing' is not remapped" in err.problem


def test_tree_ports_say_their_direction(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """format: 1
trees:
  Robot:
    ports: {goal: "where to go"}
    root: {type: Idle, name: idle}
""",
    )
    (err,) = check_tree_file(path)[1]
    assert err.line == 4 and "'in: ...', 'out: ...' or 'inout: ...'" in err.problem


# ------------------------------------------------------------------------ semantics


SUBTREES = """format: 1
main: Robot
trees:
  Robot:
    ports: {stage: "in: set by the caller", goal_a: "in: first goal", goal_b: "in: second goal"}
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - {type: HoldPosition, name: literal, ports: {stage: basic, task: "{task}"}}
        - {type: HoldPosition, name: reference, ports: {stage: "{stage}", task: "{task}"}}
        - {type: SubTree, name: first, tree: Leg, remap: {goal: "{goal_a}"}}
        - {type: SubTree, name: second, tree: Leg, remap: {goal: "{goal_b}"}}
  Leg:
    ports: {goal: "in: where to go"}
    root:
      type: Selector
      name: leg
      params: {memory: false}
      children:
        - {type: IsAtGoal, name: there, ports: {goal: "{goal}", tolerance: 0.5}}
        - {type: ResetNegotiation, name: local, ports: {level: "{level}"}}
"""


def _ports(root: py_trees.behaviour.Behaviour) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {}
    for node in root.iterate():
        keys = getattr(node, "_port_keys", None)
        if keys is not None:
            out[str(tree_path(node))] = dict(keys)
    return out


def test_literals_references_and_subtree_namespaces(tmp_path: Path) -> None:
    doc = load_tree_file(_write(tmp_path, SUBTREES))
    root = build_tree(doc, namespace="/sim/robot_7")
    keys = _ports(root)
    storage = py_trees.blackboard.Blackboard.storage
    # a reference is a key of the robot's namespace, a literal a constant of the node
    assert keys["Robot/tick/reference"]["stage"] == "/sim/robot_7/stage"
    assert storage[keys["Robot/tick/literal"]["stage"]] == "basic"
    assert keys["Robot/tick/literal"]["task"] == "/sim/robot_7/task"
    # each SubTree instance: remapped ports reach the parent's keys, the rest stay its own
    first, second = "Robot/tick/first/leg", "Robot/tick/second/leg"
    assert keys[f"{first}/there"]["goal"] == "/sim/robot_7/goal_a"
    assert keys[f"{second}/there"]["goal"] == "/sim/robot_7/goal_b"
    assert keys[f"{first}/local"]["level"] == "/sim/robot_7/first/level"
    assert keys[f"{second}/local"]["level"] == "/sim/robot_7/second/level"
    assert storage[keys[f"{first}/there"]["tolerance"]] == 0.5


# ------------------------------------------------------------------------ include


def test_include_replaces_a_tree_everywhere(tmp_path: Path) -> None:
    _write(
        tmp_path,
        """format: 1
main: Robot
trees:
  Robot:
    ports: {goal: "in: where to go"}
    root:
      type: Sequence
      name: tick
      params: {memory: true}
      children:
        - {type: SubTree, name: leg, tree: Leg, remap: {goal: "{goal}"}}
  Leg:
    ports: {goal: "in: where to go"}
    root: {type: IsAtGoal, name: there, ports: {goal: "{goal}"}}
""",
        "base.yaml",
    )
    path = _write(
        tmp_path,
        """format: 1
include: base.yaml
trees:
  Leg:
    ports: {goal: "in: where to go"}
    root: {type: ExecuteRouteLocally, name: step, ports: {goal: "{goal}"}}
""",
        "variant.yaml",
    )
    doc = load_tree_file(path)
    assert (doc.main, list(doc.trees)) == ("Robot", ["Robot", "Leg"])
    assert doc.source("Robot") == str(tmp_path / "base.yaml")
    assert doc.source("Leg") == str(path)
    assert [i.spec.type for i in expand(doc).iterate()] == [
        "Sequence",
        "SubTree",
        "ExecuteRouteLocally",
    ]


def test_include_errors(tmp_path: Path) -> None:
    _write(tmp_path, "format: 1\ninclude: b.yaml\ntrees:\n  A:\n    root: {type: Idle}\n", "a.yaml")
    _write(tmp_path, "format: 1\ninclude: a.yaml\ntrees:\n  B:\n    root: {type: Idle}\n", "b.yaml")
    (err,) = check_tree_file(tmp_path / "a.yaml")[1]
    assert err.file == str(tmp_path / "b.yaml") and err.line == 2
    assert "include cycle: a.yaml -> b.yaml -> a.yaml" in err.problem
    missing = _write(tmp_path, "format: 1\ninclude: nowhere.yaml\n", "c.yaml")
    (err,) = check_tree_file(missing)[1]
    assert (err.line, err.problem) == (2, "included file 'nowhere.yaml' not found")
    # a replacement must take the remaps the included trees give it
    narrow = _write(
        tmp_path,
        f"""format: 1
include: {ROOT / "trees" / "sass.yaml"}
trees:
  Routing:
    ports: {{goal: "in: formation vertex"}}
    root: {{type: IsAtGoal, name: at_goal, ports: {{goal: "{{goal}}"}}}}
""",
        "d.yaml",
    )
    errors = check_tree_file(narrow)[1]
    assert {(e.file, e.line, e.place) for e in errors} == {
        (str(narrow), 4, "Robot/tick/needs/teaming/mission/routing")
    }
    assert sorted(e.problem.split(" (")[0] for e in errors) == [
        "subtree 'Routing' has no port 'epoch'",
        "subtree 'Routing' has no port 'self'",
    ]
