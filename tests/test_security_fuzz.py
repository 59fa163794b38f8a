"""Mutated YAML fed to the scenario, tree and experiment loaders: a load or a SassError.

Any other exception (a TypeError from a value of the wrong type, a RecursionError, a
KeyError) is a message the user would see as a traceback.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sass_bt.errors import SassError
from sass_bt.experiments.spec import load_suite
from sass_bt.scenario.schema import load_scenario
from sass_bt.trees.loader import load_tree_file

ROOT = Path(__file__).resolve().parent.parent

EXPERIMENT = f"""format: 1
name: fuzz
scenario: {ROOT / "scenarios" / "r5-t1.yaml"}
seeds: [1, 2]
overrides: {{tick_limit: 100}}
sweep:
  - {{law: [Low_E, High_E], label: "{{law}}"}}
  - {{law: Low_E, formation: cata-u, label: CATA_U}}
metrics: [conflicts.total, energy.total]
figures:
  - {{name: conflicts, title: Conflicts, metrics: [conflicts.total]}}
"""

# What breaks YAML in interesting ways: structure, quoting, anchors, tags, numbers.
PIECES = [
    ":", "-", "[", "]", "{", "}", ",", "'", '"', "&a ", "*a", "!!str ", "!x ", "#", "\n",
    "  ", "null", "~", "true", "1e9", "-1", ".nan", ".inf", "0x10", "[]", "{}", "999999999",
    "<<: ", "? ", "|", ">", "%", "@", "\t", "abc",
]  # fmt: skip

Mutation = tuple[int, int, int]  # (where, how many characters to delete, piece to insert)


def _mutate(text: str, edits: list[Mutation]) -> str:
    for where, cut, piece in edits:
        at = where % (len(text) + 1)
        text = text[:at] + PIECES[piece % len(PIECES)] + text[at + cut :]
    return text


EDITS = st.lists(
    st.tuples(st.integers(0, 10**6), st.integers(0, 6), st.integers(0, len(PIECES) - 1)),
    min_size=1,
    max_size=4,
)

LOADERS: dict[str, tuple[str, Callable[[Path], Any]]] = {
    "scenario": ((ROOT / "scenarios" / "static.yaml").read_text(encoding="utf-8"), load_scenario),
    "tree": ((ROOT / "trees" / "sass.yaml").read_text(encoding="utf-8"), load_tree_file),
    "experiment": (EXPERIMENT, load_suite),
}


@pytest.mark.parametrize("kind", list(LOADERS))
@settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(edits=EDITS)
def test_mutated_files_load_or_raise_a_sass_error(
    kind: str, edits: list[Mutation], tmp_path: Path
) -> None:
    base, load = LOADERS[kind]
    path = tmp_path / f"{kind}.yaml"
    path.write_text(_mutate(base, edits), encoding="utf-8")
    try:
        load(path)
    except SassError as exc:
        assert "\n" not in str(exc)
