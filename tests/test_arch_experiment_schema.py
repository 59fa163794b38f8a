"""The experiment file's field table is what a file is checked against: each row's type,
range, pattern and choices give a one-line ``file:line: field: problem (fix)``."""

from __future__ import annotations

from pathlib import Path

import pytest

from sass_bt import limits
from sass_bt.errors import SassError
from sass_bt.experiments import load_suite
from sass_bt.experiments.spec import FIELDS

ROOT = Path(__file__).resolve().parent.parent

BASE = {
    "format": "1",
    "name": "tiny",
    "scenario": str(ROOT / "scenarios" / "r5-t1.yaml"),
    "seeds": "[1]",
    "sweep": "{law: [Low_E]}",
    "metrics": "[conflicts.total, energy.total]",
}


def _text(**fields: str) -> str:
    merged = {**BASE, **fields}
    return "".join(f"{k}: {v}\n" for k, v in merged.items() if v != "")


CASES = [
    # (field overrides, place, expected problem and fix)
    (
        {"seeds": "{start: 1, count: 100001}"},
        "seeds.count",
        "100001 is over the limit (the limit is",
    ),
    ({"seeds": "{start: 1}"}, "seeds.count", "expected an integer >= 1, got nothing"),
    ({"seeds": "{start: -1, count: 2}"}, "seeds.start", "-1 is out of range (use a value >= 0)"),
    ({"seeds": "[1, x]"}, "seeds.1", "expected an integer, got 'x'"),
    ({"seeds": "", "trials": "0"}, "trials", "0 is out of range (use a value >= 1)"),
    ({"seeds": "", "trials": "2.5"}, "trials", "expected an integer, got 2.5"),
    ({"name": "'a b'"}, "name", "bad value 'a b' (use letters, digits"),
    ({"format": "x"}, "format", "expected an integer, got 'x'"),
    ({"format": "2"}, "format", "unknown format 2 (this version reads format 1)"),
    ({"overrides": "[1]"}, "overrides", "expected a mapping, got list (write tick_limit: 500)"),
    ({"metrics": "[]"}, "metrics", "expected a non-empty list (or write 'all')"),
    ({"figures": "{}"}, "figures", "expected a list, got dict"),
    ({"figures": "[{name: Bad_Name, metrics: [energy.total]}]"}, "figures.0.name", "bad value"),
    (
        {"figures": "[{metrics: [energy.total]}]"},
        "figures.0.name",
        "missing (use lower-kebab-case)",
    ),
    ({"figures": "[{name: f}]"}, "figures.0.metrics", "missing (list one)"),
    ({"figures": "[{name: f, metrics: []}]"}, "figures.0.metrics", "expected a non-empty list"),
    (
        {"figures": "[{name: f, kind: pie, metrics: [energy.total]}]"},
        "figures.0.kind",
        "unknown value 'pie'",
    ),
    (
        {"figures": "[{name: f, legend: [a], metrics: [energy.total]}]"},
        "figures.0.legend",
        "expected a mapping, got list (write {energy.total: total})",
    ),
    ({"colour": "red"}, "colour", "unknown field 'colour'"),
]


@pytest.mark.parametrize(
    ("fields", "place", "text"), CASES, ids=[c[1] + ":" + c[2][:20] for c in CASES]
)
def test_each_row_of_the_table_is_checked(
    tmp_path: Path, fields: dict[str, str], place: str, text: str
) -> None:
    path = tmp_path / "exp.yaml"
    body = _text(**fields)
    path.write_text(body, encoding="utf-8")
    with pytest.raises(SassError) as err:
        load_suite(path)
    message = str(err.value)
    key = place.split(".")[0]
    line = next(i for i, row in enumerate(body.splitlines(), 1) if row.startswith(f"{key}:"))
    assert message.startswith(f"{path}:{line}: {place}: "), message
    assert text in message
    assert "\n" not in message


def test_the_table_states_the_limits_and_defaults_the_loader_uses(tmp_path: Path) -> None:
    assert FIELDS["seeds.count"].hi == limits.MAX_SEEDS == FIELDS["trials"].hi
    path = tmp_path / "exp.yaml"
    path.write_text(
        _text(seeds="{count: 2}", figures="[{name: f, metrics: [energy.total]}]"), encoding="utf-8"
    )
    suite = load_suite(path)
    (exp,) = suite.experiments
    assert exp.seeds == (FIELDS["seeds.start"].default, FIELDS["seeds.start"].default + 1)
    (fig,) = exp.figures
    assert (fig.kind, fig.x, fig.ylabel, fig.legend, fig.title) == (
        FIELDS["figures.kind"].default,
        FIELDS["figures.x"].default,
        FIELDS["figures.ylabel"].default,
        FIELDS["figures.legend"].default,
        "f",
    )
    assert exp.description == FIELDS["description"].default
