"""The command line offers what the code accepts: every priority law in every --law help."""

from __future__ import annotations

import subprocess
import sys

import pytest

from sass_bt.negotiation import LAWS, law_keys
from sass_bt.scenario.fields import SCENARIO


def test_the_laws_are_one_list() -> None:
    assert SCENARIO["law"].choices == LAWS
    for law in LAWS:
        assert law_keys(law, task_rank={}, battery_resolution=1.0)
    with pytest.raises(KeyError):
        law_keys("Nope", task_rank={}, battery_resolution=1.0)


@pytest.mark.parametrize(
    "command", [["run"], ["compare"], ["launch", "world"], ["launch", "robot"]], ids=" ".join
)
def test_every_law_help_lists_every_law(command: list[str]) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "sass_bt.cli", *command, "--help"],
        capture_output=True,
        text=True,
        check=True,
        env={"COLUMNS": "1000", "PATH": ""},
    ).stdout
    (line,) = [row for row in out.splitlines() if row.strip().startswith("--law")]
    listed = line.split(": ", 1)[1].split(", ")
    assert listed == list(LAWS), line
