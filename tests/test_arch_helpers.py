"""One helper per job: the did-you-mean and the planner-parameter check are shared."""

from __future__ import annotations

import pytest

from planners.cata_u import CataUFormation
from sass_bt.errors import PlannerError, closest, did_you_mean
from sass_bt.planning import registry
from sass_bt.planning.api import Parameter, ParameterError, check_parameters


def test_closest_finds_a_typo_and_nothing_for_a_stranger() -> None:
    assert closest("gaol", ["goal", "task"]) == "goal"
    assert closest("zzzz", ["goal", "task"]) is None
    assert did_you_mean("gaol", ["task", "goal"]) == "did you mean 'goal'? known: goal, task"
    assert did_you_mean("zzzz", ["task", "goal"]) == "known: goal, task"


def test_a_planner_built_directly_and_through_the_registry_say_the_same() -> None:
    with pytest.raises(ParameterError) as direct:
        CataUFormation(w="x")
    with pytest.raises(PlannerError) as listed:
        registry.create("formation", "cata-u", {"w": "x"})
    assert direct.value.fix == listed.value.fix
    assert direct.value.problem.endswith(listed.value.problem.partition(": ")[2])


def test_parameters_are_converted_only_where_nothing_is_lost() -> None:
    declared = (
        Parameter("w", float, 0.5, "weight"),
        Parameter("horizon", int, None, "ticks"),
        Parameter("angles", tuple, (), "degrees"),
    )
    got = check_parameters("p", declared, {"w": 1, "horizon": None, "angles": [10, 20]})
    assert got == {"w": 1.0, "horizon": None, "angles": (10, 20)}
    assert type(got["w"]) is float
    for bad in ({"w": True}, {"horizon": 2.5}, {"w": "1"}):
        with pytest.raises(ParameterError, match="must be"):
            check_parameters("p", declared, bad)
    with pytest.raises(ParameterError, match="did you mean 'horizon'"):
        check_parameters("p", declared, {"horizn": 3})
