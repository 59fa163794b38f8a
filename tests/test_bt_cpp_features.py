"""docs/trees.md's table of BT.CPP / Groot2 features is what the importer does.

Every row marked *refused* has a case here (a new refused row without one fails the test),
and the file of that case is refused when it loads with the message the table shows
(``...`` in the table stands for text left out). Node types listed in a refused row are each
tried. What is refused must also be something BT.CPP itself reads, or the row would be
documenting an invention: each refused node type name that BT.CPP 4.8's factory knows is
asked of it.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from sass_bt.trees import loader

ROOT = Path(__file__).resolve().parents[1]
HEAD = "| feature | here | message when refused |"


def table() -> list[tuple[str, str, str]]:
    lines = (ROOT / "docs" / "trees.md").read_text(encoding="utf-8").splitlines()
    start = lines.index(HEAD) + 2
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        rows.append((cells[0], cells[1], cells[2]))
    return rows


REFUSED = [row for row in table() if row[1].startswith("refused")]


def document(body: str, *, fmt: str = "4", extra: str = "") -> str:
    return (
        f'<root BTCPP_format="{fmt}" main_tree_to_execute="Main">{extra}'
        f'<BehaviorTree ID="Main"><Sequence>{body}</Sequence></BehaviorTree>'
        '<BehaviorTree ID="S"><AlwaysSuccess/></BehaviorTree></root>'
    )


CASES: dict[str, str] = {
    '`BTCPP_format="3"`': document("<AlwaysSuccess/>", fmt="3"),
    "`<include path=...>`": document("<AlwaysSuccess/>", extra='<include path="other.xml"/>'),
    "`Parallel` with another `success_count` or `failure_count`": document(
        '<Parallel success_count="2" failure_count="1"><AlwaysSuccess/><AlwaysSuccess/></Parallel>'
    ),
    '`RunOnce` (default `then_skip="true"`)': document("<RunOnce><AlwaysSuccess/></RunOnce>"),
    '`Precondition else="SKIPPED"`': document(
        '<Precondition if="true" else="SKIPPED"><AlwaysSuccess/></Precondition>'
    ),
    "port `{@key}` (root blackboard)": document('<IsAtGoal name="g" goal="{@goal}"/>'),
    "any other attribute starting with `_`": document('<AlwaysSuccess _typo="1"/>'),
    "`_autoremap` on a node other than `SubTree`": document('<AlwaysSuccess _autoremap="true"/>'),
    "`_autoremap` other than `true`/`false`": document('<SubTree ID="S" _autoremap="yes"/>'),
    "`_skipIf`": document('<AlwaysSuccess _skipIf="true"/>'),
    "`_while`": document('<AlwaysSuccess _while="true"/>'),
    "scripts: bitwise `& \\| ^ ~`": document('<Script code="a := 1 &amp; 2"/>'),
    "scripts: chained comparisons `a < b < c`": document(
        '<Script code="a := 1"/><ScriptCondition code="a &lt; a &lt; a"/>'
    ),
    "scripts: `@key`": document('<Script code="@a := 1"/>'),
}


def _node_type_names(feature: str) -> list[str]:
    names = re.findall(r"`([A-Z][A-Za-z0-9]+)`", feature)
    return names if names and all(n[0].isupper() for n in names) else []


def _cases() -> list[tuple[str, str, str]]:
    """(row, file text, expected message) for every refused row."""
    out = []
    for feature, _, message in REFUSED:
        expected = message.strip("`")
        if feature in CASES:
            out.append((feature, CASES[feature], expected))
            continue
        names = _node_type_names(feature)
        assert names, f"refused row without a test case: {feature}"
        for name in names:
            if message.endswith("as above"):
                want = f"unknown node type '{name}' (BT.CPP's {name} has no equivalent in sass-bt"
            else:
                want = re.sub(r"IfThenElse", name, expected)
            out.append((f"{feature}: {name}", document(f"<{name}/>"), want))
    return out


CASE_LIST = _cases()


def test_every_refused_row_has_a_case() -> None:
    assert len(REFUSED) >= 15
    covered = {row.split(": ")[0] if row not in CASES else row for row, _, _ in CASE_LIST}
    assert {feature for feature, _, _ in REFUSED} <= covered | set(CASES)


@pytest.mark.parametrize(("row", "text", "message"), CASE_LIST, ids=[c[0] for c in CASE_LIST])
def test_refused_feature_gives_the_tables_message(
    row: str, text: str, message: str, tmp_path: Path
) -> None:
    path = tmp_path / "t.xml"
    path.write_text(text, encoding="utf-8")
    _, errors = loader.check_xml_file(path)
    assert errors, f"{row}: loaded without a word"
    got = " | ".join(str(e) for e in errors)
    assert all(str(e).startswith(f"{path}:") for e in errors)
    at = 0
    for fragment in (f.strip() for f in message.split("...")):
        found = got.find(fragment, at)
        assert found >= 0, f"{row}: {fragment!r} not in {got!r}"
        at = found + len(fragment)


def test_refused_node_types_are_btcpps_own() -> None:
    bt = pytest.importorskip("behaviortreepy")
    unknown_to_btcpp = []
    names = [n for feature, _, _ in REFUSED for n in _node_type_names(feature)]
    names = [n for n in names if n not in ("Parallel", "RunOnce", "Precondition", "SubTree")]
    for name in names:
        text = f'<root BTCPP_format="4"><BehaviorTree ID="T"><{name}/></BehaviorTree></root>'
        try:
            bt.BehaviorTreeFactory().create_tree_from_text(text)
        except RuntimeError as exc:
            if "Node not recognized" in str(exc):
                unknown_to_btcpp.append(name)
    assert len(names) >= 15
    # Not in the 4.8 default factory the bindings bundle (a plugin or another version has
    # them); refused here all the same.
    assert set(unknown_to_btcpp) <= {"ManualSelector", "TryCatch", "EntryUpdated"}
