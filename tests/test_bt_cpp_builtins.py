"""BT.CPP's built-ins here tick as in BehaviorTree.CPP 4.8: per-tick status tables, compared.

Each tree is written once, in BT.CPP's XML; BT.CPP (``behaviortreepy``) and sass-bt (import,
validate, build) tick it, and after every tick the root's status and the blackboard's
integer keys must agree. Leaves are BT.CPP built-ins too, so nothing is stubbed: a counter
that runs for a few ticks is ``ReactiveFallback(ScriptCondition, KeepRunningUntilFailure(
Script))``. Time-based nodes (``Timeout``, ``Delay``) use a wall clock in BT.CPP and the
robot's clock here, so they have their own tests below.
"""

from __future__ import annotations

from pathlib import Path

import py_trees
import pytest

from sass_bt.behaviours import builtins, expr
from sass_bt.errors import TreeError
from sass_bt.trees import build, loader

bt = pytest.importorskip("behaviortreepy")
S = py_trees.common.Status


def busy(key: str, ticks: int) -> str:
    """Runs (RUNNING) until ``key`` reached ``ticks``, counting each tick; then succeeds."""
    return (
        f'<ReactiveFallback><ScriptCondition code="{key} &gt;= {ticks}"/>'
        f'<KeepRunningUntilFailure><Script code="{key} += 1"/></KeepRunningUntilFailure>'
        "</ReactiveFallback>"
    )


def document(body: str, init: str) -> str:
    return (
        '<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main">'
        f'<Sequence><RunOnce then_skip="false"><Script code="{init}"/></RunOnce>{body}</Sequence>'
        "</BehaviorTree></root>"
    )


CASES = {
    "script-arithmetic": (
        '<Script code="a := 7 - 2 * 3; b := a == 1 ? 10 : 20; c := (a + 1) * 2"/>',
        "a:=0; b:=0; c:=0",
    ),
    "script-condition-and-or": (
        '<ReactiveSequence><ScriptCondition code="a &lt; 3 &amp;&amp; !(b == 1) || c &gt; 5"/>'
        '<Script code="a += 1"/></ReactiveSequence>',
        "a:=0; b:=0; c:=0",
    ),
    "precondition-checked-at-start-only": (
        f'<Precondition if="a == 0" else="FAILURE"><Sequence><Script code="a := 1"/>'
        f"{busy('n', 3)}</Sequence></Precondition>",
        "a:=0; n:=0",
    ),
    "precondition-else-success": (
        '<Precondition if="a &gt; 0" else="SUCCESS"><Script code="b += 1"/></Precondition>'
        '<Script code="a += 1"/>',
        "a:=0; b:=0",
    ),
    "success-if-and-post": (
        f'<Sequence _successIf="a &gt;= 2" _onSuccess="s += 1" _post="p += 1">'
        f'<Script code="a += 1"/>{busy("n", 2)}</Sequence>',
        "a:=0; s:=0; p:=0; n:=0",
    ),
    "failure-if-on-failure": (
        '<Fallback><Script code="a += 1" _failureIf="a &gt; 1" _onFailure="f += 1"/>'
        '<Script code="b += 1"/></Fallback>',
        "a:=0; b:=0; f:=0",
    ),
    "on-halted": (
        f'<ReactiveSequence><ScriptCondition code="t &lt; 2"/><Script code="t += 1"/>'
        f'<Sequence _onHalted="h += 1">{busy("n", 9)}</Sequence></ReactiveSequence>',
        "t:=0; h:=0; n:=0",
    ),
    "sequence-with-memory-resumes-at-failed-child": (
        '<ReactiveFallback><SequenceWithMemory><Script code="a += 1"/>'
        '<ScriptCondition code="b &gt;= 2"/><Script code="c += 1"/></SequenceWithMemory>'
        '<Script code="b += 1"/></ReactiveFallback>',
        "a:=0; b:=0; c:=0",
    ),
    "switch3": (
        '<Switch3 variable="{v}" case_1="1" case_2="2" case_3="3"><Script code="a += 1"/>'
        '<Script code="b += 1"/><Script code="c += 1"/><Script code="d += 1"/></Switch3>'
        '<Script code="v += 1"/>',
        "v:=0; a:=0; b:=0; c:=0; d:=0",
    ),
    "run-once": (
        '<RunOnce then_skip="false"><Script code="a += 1"/></RunOnce><Script code="b += 1"/>',
        "a:=0; b:=0",
    ),
    "subtree-remap-and-autoremap": (
        '<SubTree ID="Count" name="inner" x="{a}"/><SubTree ID="Count2" _autoremap="true"/>',
        "a:=0; b:=0",
    ),
}
SUBTREES = (
    '<BehaviorTree ID="Count"><Script code="x += 1"/></BehaviorTree>'
    '<BehaviorTree ID="Count2"><Sequence><Script code="b += 2"/>'
    '<Script code="_private := 1"/></Sequence></BehaviorTree>'
    '<TreeNodesModel><SubTree ID="Count"><inout_port name="x"/></SubTree></TreeNodesModel>'
)
TICKS = 6


def _text(case: str) -> str:
    body, init = CASES[case]
    return document(body, init).replace("</root>", SUBTREES + "</root>")


def _int_keys(init: str) -> list[str]:
    return [part.split(":=")[0].strip() for part in init.split(";")]


def cpp_table(text: str, keys: list[str]) -> list[tuple[str, dict[str, int]]]:
    factory = bt.BehaviorTreeFactory()
    tree = factory.create_tree_from_text(text)
    board = tree.root_blackboard()
    out = []
    for _ in range(TICKS):
        status = str(tree.tick_once()).rsplit(".", 1)[-1]
        out.append((status, {k: board.get_int(k) for k in keys}))
    return out


def py_table(path: Path, keys: list[str]) -> list[tuple[str, dict[str, int]]]:
    doc = loader.import_xml(path)
    storage = py_trees.blackboard.Blackboard.storage
    storage.clear()
    root = build.build_tree(doc, namespace="/")
    out = []
    for _ in range(TICKS):
        root.tick_once()
        out.append((root.status.name, {k: int(storage[f"/{k}"]) for k in keys}))
    return out


@pytest.mark.parametrize("case", sorted(CASES))
def test_builtin_ticks_as_in_btcpp(case: str, tmp_path: Path) -> None:
    text = _text(case)
    path = tmp_path / f"{case}.xml"
    path.write_text(text, encoding="utf-8")
    keys = _int_keys(CASES[case][1])
    expected = cpp_table(text, keys)
    assert py_table(path, keys) == expected
    assert len({str(row) for row in expected}) > 1 or case == "script-arithmetic"


# ----------------------------------------------------------------------- refused


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ('<Script code="a := 1" _skipIf="a == 1"/>', "'_skipIf' is not supported"),
        ('<Script code="a := 1" _while="a == 1"/>', "'_while' is not supported"),
        ('<RunOnce><Script code="a := 1"/></RunOnce>', "'then_skip: true' is not supported"),
        (
            '<Precondition if="true" else="SKIPPED"><Script code="a:=1"/></Precondition>',
            "py_trees has no SKIPPED status",
        ),
        ('<Script code="a := 1 &amp; 2"/>', "bitwise '&' is not supported"),
        ('<Script code="a := (1"/>', "unexpected end of script"),
        ('<Script code="@a := 1"/>', "root-blackboard keys are not supported"),
        ('<ScriptCondition code="0 &lt; a &lt; 2"/>', "chained comparison"),
        ('<AlwaysSuccess name="x" _uid="3"/><SubTree ID="Main" x="{@a}"/>', "root-blackboard"),
        (
            '<Switch2 variable="{v}" case_1="1" case_2="2"><AlwaysSuccess/></Switch2>',
            "takes 3 children",
        ),
    ],
)
def test_unsupported_builtins_are_refused_naming_the_attribute(
    body: str, message: str, tmp_path: Path
) -> None:
    path = tmp_path / "t.xml"
    path.write_text(document(body, "a:=0"), encoding="utf-8")
    _, errors = loader.check_tree_file(path)
    assert errors, body
    assert any(message in str(e) for e in errors), [str(e) for e in errors]
    assert all(str(e).startswith(f"{path}:1:") for e in errors)


def test_script_length_and_depth_are_bounded() -> None:
    with pytest.raises(expr.ScriptError, match="longer than"):
        expr.parse("a := 1;" * 400)
    with pytest.raises(expr.ScriptError, match="nested deeper"):
        expr.parse("(" * 40 + "1" + ")" * 40)
    with pytest.raises(expr.ScriptError, match="expected ';'"):
        expr.parse("__import__('os')")


def test_assignment_needs_an_existing_key_unless_created() -> None:
    env = builtins._Scope("/t")
    py_trees.blackboard.Blackboard.storage.clear()
    with pytest.raises(expr.ScriptError, match="create it with ':='"):
        expr.run(expr.parse("a = 1"), env)
    assert expr.run(expr.parse("a := 2; a = a * 3; a"), env) == 6
    assert py_trees.blackboard.Blackboard.storage["/t/a"] == 6


# ----------------------------------------------------------------------- time


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def clock(self) -> float:
        return self.t


def _timed(body: str, tmp_path: Path) -> py_trees.behaviour.Behaviour:
    path = tmp_path / "t.xml"
    path.write_text(document(body, "n:=0"), encoding="utf-8")
    py_trees.blackboard.Blackboard.storage.clear()
    return build.build_tree(loader.import_xml(path), namespace="/")


def test_timeout_fails_its_running_child_after_msec_of_robot_time(tmp_path: Path) -> None:
    root = _timed(f'<Timeout msec="250">{busy("n", 10)}</Timeout>', tmp_path)
    robot = Clock()
    root.setup(robot=robot)
    table = []
    for _ in range(5):
        root.tick_once()
        table.append((robot.t, root.status.name))
        robot.t += 0.1
    assert table == [
        (0.0, "RUNNING"),
        (0.1, "RUNNING"),
        (0.2, "RUNNING"),
        (0.30000000000000004, "FAILURE"),
        (0.4, "RUNNING"),
    ]


def test_delay_waits_then_ticks_its_child(tmp_path: Path) -> None:
    root = _timed('<Delay delay_msec="200"><Script code="n += 1"/></Delay>', tmp_path)
    table = []
    for _ in range(4):  # no robot clock: each tick counts builtins.TICK_MSEC
        root.tick_once()
        table.append((root.status.name, py_trees.blackboard.Blackboard.storage["/n"]))
    assert builtins.TICK_MSEC == 100
    assert table == [("RUNNING", 0), ("RUNNING", 0), ("SUCCESS", 1), ("RUNNING", 1)]


def test_a_bad_script_in_yaml_is_a_load_error(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(
        "format: 1\ntrees:\n  Main:\n    root:\n      type: Script\n"
        "      params: {code: 'a := := 1'}\n",
        encoding="utf-8",
    )
    with pytest.raises(TreeError, match=r"t.yaml:6: Main/Script: script 'a := := 1' of 'code'"):
        loader.load_tree_file(path)


def test_include_is_refused_with_the_line(tmp_path: Path) -> None:
    path = tmp_path / "t.xml"
    text = document('<Script code="a := 1"/>', "a:=0").replace(
        '<BehaviorTree ID="Main">', '<include path="other.xml"/>\n<BehaviorTree ID="Main">'
    )
    path.write_text(text, encoding="utf-8")
    _, errors = loader.check_tree_file(path)
    assert [str(e) for e in errors] == [
        f"{path}:1: <include> is not supported (merge included files into one (<include> is "
        "not supported))"
    ]


def test_same_name_ports_and_subtree_model_defaults_as_btcpp(tmp_path: Path) -> None:
    body = (
        '<SubTree ID="Add" name="add" total="{=}"/>'
        '<SubTree ID="Add" name="again" total="{=}" step="5"/>'
    )
    models = (
        '<BehaviorTree ID="Add"><Script code="total += step == \'2\' ? 1 : 10"/></BehaviorTree>'
        '<TreeNodesModel><SubTree ID="Add"><inout_port name="total"/>'
        '<input_port name="step" default="2"/></SubTree></TreeNodesModel>'
    )
    text = document(body, "total:=0").replace("</root>", models + "</root>")
    path = tmp_path / "t.xml"
    path.write_text(text, encoding="utf-8")
    doc = loader.import_xml(path)
    seq = doc.trees["Main"].children
    assert [(c.name, c.remap) for c in seq[1:]] == [
        ("add", {"total": "{total}", "step": 2}),
        ("again", {"total": "{total}", "step": 5}),
    ]
    assert (
        cpp_table(text, ["total"])[0] == py_table(path, ["total"])[0] == ("SUCCESS", {"total": 11})
    )
