"""Untrusted input: one row per hostile, malformed or absurd file, through the real CLI.

Every row asserts the exit code, that stderr is one line naming the file (or the option)
and the problem, that no module named by the data was imported (the module beside the
file writes a marker when imported) and that nothing was written.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from sass_bt.cli.app import main

ROOT = Path(__file__).resolve().parent.parent
STATIC = yaml.safe_load((ROOT / "scenarios" / "static.yaml").read_text(encoding="utf-8"))

EVIL = """\
import pathlib
pathlib.Path(__file__).with_name("IMPORTED").write_text("imported")


class Planner:
    pass
"""

BILLION_LAUGHS = "\n".join(
    [
        'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]',
        *(
            f"{k}: &{k} [{', '.join([f'*{p}'] * 9)}]"
            for p, k in zip("abcdefgh", "bcdefghi", strict=True)
        ),
    ]
)


def scenario(**changes: Any) -> Callable[[dict[str, Any]], None]:
    """A mutation of scenarios/static.yaml: dotted keys set, ``None`` deletes."""

    def mutate(data: dict[str, Any]) -> None:
        for dotted, value in changes.items():
            keys = dotted.split("__")
            node: Any = data
            for key in keys[:-1]:
                node = node[int(key)] if isinstance(node, list) else node.setdefault(key, {})
            last: Any = int(keys[-1]) if isinstance(node, list) else keys[-1]
            node[last] = value

    return mutate


@dataclasses.dataclass(frozen=True)
class Case:
    id: str
    kind: str
    """scenario | tree | experiment | raw (file text given as is)"""
    content: Any
    needles: tuple[str, ...]
    args: tuple[str, ...] = ()
    code: int = 2
    command: str = "run"


def _experiment(sweep: str, seeds: str = "seeds: [1]") -> str:
    return f"format: 1\nname: x\nscenario: {ROOT / 'scenarios' / 'r5-t1.yaml'}\n{seeds}\n{sweep}\n"


CASES = [
    # --- security: data never chooses code
    Case(
        "scenario-planner-module",
        "scenario",
        scenario(planners={"formation": "evil_marker:Planner"}),
        ("bad.yaml:", "planners.formation", "evil_marker", "not allowed", "--allow-import"),
    ),
    Case(
        "tree-planner-module",
        "raw",
        'format: 1\nmain: Robot\ntrees:\n  Robot:\n    ports: {goal: "in: where to go"}\n'
        "    root: {type: ExecuteRouteLocally, name: step, ports: "
        "{goal: '{goal}', planner: 'evil_marker:Planner'}}\n",
        ("bad.yaml:", "evil_marker", "not allowed"),
        command="tree",
        code=1,
    ),
    Case(
        "experiment-axis-module",
        "experiment",
        _experiment("sweep: {formation: ['evil_marker:Planner']}"),
        ("bad.yaml:", "sweep.formation", "evil_marker", "not allowed"),
        command="experiment",
    ),
    Case(
        "yaml-python-tag",
        "raw",
        'name: !!python/object/apply:os.system ["touch IMPORTED"]\n',
        ("bad.yaml:1:", "YAML tag '!!python/object/apply:os.system' is not allowed"),
    ),
    Case("yaml-custom-tag", "raw", "name: !secret x\n", ("bad.yaml:1:", "YAML tag '!secret'")),
    Case(
        "label-attribute-walk",
        "experiment",
        _experiment("sweep: {law: [Low_E], label: '{law.__class__.__init__}'}"),
        ("bad.yaml:", "sweep.label", "not a plain field name"),
        command="experiment",
    ),
    Case(
        "label-huge-width",
        "experiment",
        _experiment("sweep: {law: [Low_E], label: '{law:>999}'}"),
        ("bad.yaml:", "sweep.label", "over the limit of 64"),
        command="experiment",
    ),
    # --- resource limits
    Case(
        "billion-laughs",
        "raw",
        BILLION_LAUGHS,
        ("bad.yaml:", "aliases expand to more than 1000000 values"),
    ),
    Case("yaml-600-deep", "raw", "a: " + "[" * 600 + "]" * 600, ("bad.yaml:1:", "64 levels")),
    Case(
        "tree-100000-deep",
        "raw",
        "a: " + "[" * 100_000 + "]" * 100_000,
        ("bad.yaml:1:", "64 levels"),
        command="tree",
        code=1,
    ),
    Case(
        "experiment-billion-laughs",
        "raw",
        BILLION_LAUGHS,
        ("bad.yaml:", "1000000 values"),
        command="experiment",
    ),
    Case("alias-cycle", "raw", "a: &x [1, *x]\n", ("bad.yaml:1:", "contains it")),
    Case(
        "xml-3000-deep",
        "xml",
        '<root BTCPP_format="4"><BehaviorTree ID="M">'
        + "<Sequence>" * 3000
        + "</Sequence>" * 3000
        + "</BehaviorTree></root>",
        ("bad.xml:1:", "nested more than 64 levels"),
        command="tree",
        code=1,
    ),
    Case(
        "billion-robots",
        "scenario",
        scenario(robots={"count": 10**9, "layout": {"random": {}}}),
        ("bad.yaml:", "robots.count", "1000000000 robots need about", "limit is 10000"),
    ),
    Case(
        "hundred-million-seeds",
        "experiment",
        _experiment("sweep: {law: [Low_E]}", "seeds: {start: 1, count: 100000000}"),
        ("bad.yaml:", "seeds.count", "the limit is 10000"),
        command="experiment",
    ),
    Case(
        "billion-cells",
        "experiment",
        _experiment(
            "sweep: {"
            + ", ".join(f"set.tick_limit{k}: {list(range(1, 1001))}" for k in "abc")
            + "}"
        ),
        ("bad.yaml:", "1000000000 cells", "limit is 100000"),
        command="experiment",
    ),
    # --- validation
    Case("nan-width", "scenario", scenario(world__width=float("nan")), ("world.width", "finite")),
    Case("inf-step", "scenario", scenario(robots__step=float("inf")), ("robots.step", "finite")),
    Case("word-radius", "scenario", scenario(robots__radius="ten"), ("robots.radius", "'ten'")),
    Case("loss-one", "scenario", scenario(comm={"loss": 1.0}), ("comm.loss", "in [0, 1)")),
    Case(
        "battery-over",
        "scenario",
        scenario(robots__battery={"distribution": "constant", "value": 150}),
        ("robots.battery.value", "(0, 100]"),
    ),
    Case(
        "task-off-canvas",
        "scenario",
        scenario(tasks__0__center=[5000, 100]),
        ("tasks.0.center", "not on the 1500 x 900 canvas"),
    ),
    Case(
        "tasks-overlap",
        "scenario",
        scenario(tasks__1__center=STATIC["tasks"][0]["center"]),
        ("tasks.1.center", "overlap"),
    ),
    Case(
        "release-cycle",
        "scenario",
        scenario(tasks__0__release={"after": 2}, tasks__1__release={"after": 1}),
        ("release.after", "cycle"),
    ),
    Case(
        "task-order-letters",
        "scenario",
        scenario(task_order="1x2"),
        ("task_order", "not a list of task ids"),
    ),
    Case(
        "distribution-typo",
        "scenario",
        scenario(robots__battery={"distribution": "normall"}),
        ("robots.battery.distribution", "did you mean 'normal'"),
    ),
    Case(
        "max-attempts",
        "scenario",
        scenario(negotiation={"max_attempts": 6}),
        ("negotiation.max_attempts", "set by the tree"),
    ),
    Case(
        "tree-key-typo",
        "raw",
        (ROOT / "trees" / "sass.yaml")
        .read_text(encoding="utf-8")
        .replace('ports: {safety_met: "{needs/safety}"', 'ports: {safety_met: "{needs/safty}"', 1),
        ("bad.yaml:", "'needs/safty'", "read but never written", "did you mean 'needs/safety'"),
        command="tree",
        code=1,
    ),
    # --- the command line is blamed for its own values
    Case("cli-law", "scenario", scenario(), ("--law", "'HighE'", "High_E"), ("--law", "HighE")),
    Case("cli-seed-negative", "scenario", scenario(), ("--seed", "-1"), ("--seed", "-1")),
    Case("cli-seed-word", "scenario", scenario(), ("--seed", "'abc'"), ("--seed", "abc")),
    Case(
        "cli-planner-kind",
        "scenario",
        scenario(),
        ("--planner formations=cata-u", "did you mean 'formation'"),
        ("--planner", "formations=cata-u"),
    ),
    Case(
        "cli-tree-relative",
        "scenario",
        scenario(),
        ("--tree", "'trees/sass.yaml'", "file not found"),
        ("--tree", "trees/sass.yaml"),
    ),
    # --- outputs
    Case(
        "out-is-a-file",
        "scenario",
        scenario(),
        ("--out", "is a file"),
        ("--out", "bad.yaml"),
    ),
]


def _write(case: Case, directory: Path) -> Path:
    if case.kind == "scenario":
        data = yaml.safe_load(yaml.safe_dump(STATIC))
        case.content(data)
        text = yaml.safe_dump(data, sort_keys=False)
    else:
        text = case.content
    path = directory / ("bad.xml" if case.kind == "xml" else "bad.yaml")
    path.write_text(text, encoding="utf-8")
    return path


def _argv(case: Case, path: Path) -> list[str]:
    if case.command == "tree":
        return ["tree", "validate", path.name]
    if case.command == "experiment":
        return ["experiment", "check", path.name]
    return ["run", path.name, "--quiet", *case.args]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_is_one_line_nothing_imported_nothing_written(
    case: Case,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))  # the module would be importable
    monkeypatch.setenv("SASS_ALLOW_IMPORT", "")  # restored after the test
    monkeypatch.delitem(sys.modules, "evil_marker", raising=False)
    (tmp_path / "evil_marker.py").write_text(EVIL, encoding="utf-8")
    path = _write(case, tmp_path)
    before = sorted(os.listdir(tmp_path))
    code = main(_argv(case, path))
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == case.code, captured.err
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err
    for needle in case.needles:
        assert needle in lines[0], (needle, lines[0])
    assert not (tmp_path / "IMPORTED").exists()
    assert sorted(os.listdir(tmp_path)) == before


def test_allow_import_is_the_one_way_to_run_a_named_module(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("SASS_ALLOW_IMPORT", "")  # restored after the test
    monkeypatch.delitem(sys.modules, "evil_marker", raising=False)
    (tmp_path / "evil_marker.py").write_text(EVIL, encoding="utf-8")
    path = _write(CASES[0], tmp_path)
    code = main(["run", path.name, "--quiet", "--allow-import", "evil_marker"])
    err = capsys.readouterr().err
    # allowed: imported, and then refused for what it is (not a planner class)
    assert code == 2
    assert (tmp_path / "IMPORTED").exists()
    assert "is not a formation planner" in err


def test_resolve_entry_point_is_the_one_rule_for_any_group(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from sass_bt.errors import PlannerError
    from sass_bt.planning import registry

    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv(registry.ALLOW_ENV, "")
    monkeypatch.delitem(sys.modules, "evil_marker", raising=False)
    (tmp_path / "evil_marker.py").write_text(EVIL, encoding="utf-8")
    group = "sass_bt.planners.formation"
    assert registry.resolve_entry_point(group, "cata-u", what="node").__name__ == "CataUFormation"
    with pytest.raises(PlannerError, match="unknown node 'cata-uu' \\(did you mean 'cata-u'"):
        registry.resolve_entry_point(group, "cata-uu", what="node")
    with pytest.raises(PlannerError, match="importing module 'evil_marker' is not allowed"):
        registry.resolve_entry_point(group, "evil_marker:Planner", what="node")
    assert not (tmp_path / "IMPORTED").exists()
    with registry.allowing("evil_marker"):
        assert registry.resolve_entry_point(group, "evil_marker:Planner", what="node")
    assert (tmp_path / "IMPORTED").exists()
    assert not registry.import_allowed("evil_marker")  # the block's permission ended
