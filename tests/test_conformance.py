"""The conformance suite over every installed planner, and over planners broken on purpose.

Each broken planner below breaks exactly one clause of the contract and must fail exactly
that check: the suite neither misses a defect nor blames a planner for one it lacks.
"""

from __future__ import annotations

import time
from typing import Any, ClassVar

import numpy as np
import pytest

from planners.cata_u import CataUFormation
from planners.hungarian import HungarianSelection
from planners.linear_partition import LinearPartition
from planners.priority_routing import PriorityRouting
from sass_bt import testing
from sass_bt.planning import registry
from sass_bt.planning.api import (
    FormationPlan,
    FormationRequest,
    Infeasible,
    Parameter,
    RoutingPlan,
    RoutingRequest,
    SelectionPlan,
    SelectionRequest,
)
from sass_bt.testing import parametrize_with_checks

INSTALLED = [(spec.id, spec.kind) for spec in registry.specs()]


@parametrize_with_checks(INSTALLED)
def test_every_installed_planner_conforms(check: testing.Check) -> None:
    check()


@parametrize_with_checks(
    [
        CataUFormation(w=1.0, horizon=0),
        CataUFormation(L=1.0, V=1e-300),
        LinearPartition(objective="range"),
        HungarianSelection(objective="range"),
        PriorityRouting(allow_detours=False, make_way=False, geodesic=False),
        PriorityRouting(detour_angles=(90.0,), detour_slack=0.0, clearance=0.5),
    ]
)
def test_built_ins_conform_with_other_parameters(check: testing.Check) -> None:
    check()


def test_cata_u_with_the_full_penalty_assigns_each_vertex_once() -> None:
    """With w = 1 every free vertex may be penalised away; the robot still takes a free one."""
    assert testing.failures(CataUFormation(w=1.0)) == {}


def test_the_suite_has_one_id_per_planner_and_check() -> None:
    mark = parametrize_with_checks([CataUFormation, ("hungarian", "formation")])
    ids = [param.id for param in mark.args[1]]
    assert ids == [f"formation/cata-u/{name}" for name in testing.CHECKS] + [
        f"formation/hungarian/{name}" for name in testing.CHECKS
    ]


def test_every_installed_planner_is_covered() -> None:
    for kind, declared in (
        ("selection", {"linear-partition", "hungarian-joint"}),
        ("formation", {"distance-matrix", "cata-u", "hungarian", "greedy-nearest"}),
        ("routing", {"priority-stop-go"}),
    ):
        assert declared <= {name for name, k in INSTALLED if k == kind}


# --------------------------------------------------------------------------- broken on purpose


class Formation:
    """A correct formation planner to break: robot k takes vertex k."""

    ID: ClassVar[str] = "identity"
    KIND: ClassVar[str] = "formation"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()

    def __init__(self, **params: Any) -> None:
        if params:
            raise TypeError(f"unknown parameters {sorted(params)}")

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        if len(request.robots) != len(request.vertices):
            return Infeasible("one vertex per robot")
        return FormationPlan(assignment=tuple(self.order(len(request.robots), rng)))

    def order(self, n: int, rng: np.random.Generator) -> list[int]:
        return list(range(n))


class MutatesInput(Formation):
    ID = "mutates-input"

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        plan = super().plan(request, rng=rng)
        object.__setattr__(request, "vertices", request.vertices[::-1])
        return plan


class Nondeterministic(Formation):
    ID = "nondeterministic"

    def order(self, n: int, rng: np.random.Generator) -> list[int]:
        return [int(v) for v in np.random.default_rng().permutation(n)]  # not the given rng


class RaisesOnInfeasible(Formation):
    ID = "raises-on-infeasible"

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        if len(request.robots) != len(request.vertices):
            raise ValueError("cannot plan this")
        return super().plan(request, rng=rng)


class VertexTwice(Formation):
    ID = "vertex-twice"

    def order(self, n: int, rng: np.random.Generator) -> list[int]:
        return [0] * n


class Slow(Formation):
    ID = "slow"

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        if len(request.robots) >= 50:
            time.sleep(0.25)
        return super().plan(request, rng=rng)


class BadDeclaration(Formation):
    ID = "bad-declaration"
    PARAMETERS = (Parameter("k", int, 2.5, ""),)

    def __init__(self, *, k: int = 2.5) -> None:  # type: ignore[assignment]
        self.k = k


class Anonymous:
    """Like ``Formation`` but without an ``ID``."""

    KIND = "formation"
    PARAMETERS = ()

    def plan(
        self, request: FormationRequest, *, rng: np.random.Generator
    ) -> FormationPlan | Infeasible:
        return Formation().plan(request, rng=rng)


class StraightRouting:
    """Every agent steps straight at its goal, whoever is in the way."""

    ID = "straight"
    KIND = "routing"
    PARAMETERS = ()

    def __init__(self, *, stride: float = 1.0) -> None:
        self.stride = stride

    def plan(
        self, request: RoutingRequest, *, rng: np.random.Generator
    ) -> RoutingPlan | Infeasible:
        pos = np.array([a.position for a in request.agents], dtype=float).reshape(-1, 2)
        rad = np.array([a.radius for a in request.agents])
        gap = np.hypot(*(pos[:, None] - pos[None]).transpose(2, 0, 1)) + np.eye(len(pos)) * 1e9
        if (gap < rad[:, None] + rad[None] - 1e-9).any():
            return Infeasible("agents overlap at the start")
        for x, y, r in request.obstacles:
            if (np.hypot(*(pos - (x, y)).T) < rad + r - 1e-9).any():
                return Infeasible("an agent overlaps an obstacle at the start")
        steps = []
        for agent in request.agents:
            delta = np.subtract(agent.goal, agent.position)
            length = float(np.hypot(*delta))
            reach = min(agent.step * self.stride, length)
            step = delta / length * reach if length > 0 else delta
            steps.append((float(step[0]), float(step[1])))
        return RoutingPlan(steps=tuple(steps))


class Teleport(StraightRouting):
    ID = "teleport"

    def __init__(self) -> None:
        super().__init__(stride=100.0)


class DoubleBooking:
    """Every robot joins every task."""

    ID = "double-booking"
    KIND = "selection"
    PARAMETERS = ()

    def plan(
        self, request: SelectionRequest, *, rng: np.random.Generator
    ) -> SelectionPlan | Infeasible:
        inner = LinearPartition().plan(request, rng=rng)
        if isinstance(inner, Infeasible):
            return inner
        everyone = tuple(robot.id for robot in request.robots)
        return SelectionPlan(groups=(everyone,) * len(request.tasks), task_ids=inner.task_ids)


@pytest.mark.parametrize(
    ("planner", "failed", "message"),
    [
        (Formation, set(), ""),
        (Formation(), set(), ""),
        (
            MutatesInput,
            {"does_not_mutate_input"},
            "changed request '2 robots': field 'vertices' was",
        ),
        (Nondeterministic, {"deterministic"}, "with equally seeded generators gave different"),
        (
            RaisesOnInfeasible,
            {"answers_infeasible"},
            "raised ValueError: cannot plan this on the impossible request",
        ),
        (VertexTwice, {"valid_plan"}, "vertex 0 is assigned twice (robots 1 and 2)"),
        (Slow, {"time_budget"}, "for request '50 robots' (budget 0.1 s)"),
        (
            BadDeclaration,
            {"declares_parameters"},
            "parameter 'k': default 2.5 is not a int; parameter 'k' has no description",
        ),
        (Anonymous, {"meets_protocol"}, "ID must be a lower-kebab string like 'cata-u', got None"),
        (StraightRouting, {"valid_plan"}, "agents 1 and 2 overlap during the tick"),
        (Teleport, {"valid_plan"}, "agent 1 moves 100 in one tick, more than its step 10"),
        (DoubleBooking, {"valid_plan"}, "robot 1 is in the groups of tasks 1 and 2"),
    ],
    ids=[
        "identity",
        "identity-instance",
        "mutates-input",
        "nondeterministic",
        "raises-on-infeasible",
        "vertex-twice",
        "slow",
        "bad-declaration",
        "anonymous",
        "straight-routing",
        "teleport-routing",
        "double-booking-selection",
    ],
)
def test_a_broken_planner_fails_exactly_the_checks_it_should(
    planner: Any, failed: set[str], message: str
) -> None:
    found = testing.failures(planner, time_budget=0.1)
    assert set(found) == failed, found
    for text in found.values():
        assert message in text
        assert "\n" not in text


def test_a_planner_without_id_fails_only_the_protocol() -> None:
    found = testing.failures(Anonymous)
    assert set(found) == {"meets_protocol"}
    assert "formation planner 'Anonymous'" in found["meets_protocol"]


def test_a_planner_that_cannot_be_resolved_fails_its_checks() -> None:
    found = testing.failures("no_such_module_y:Planner", "formation")
    assert set(found) == set(testing.CHECKS)
    assert "No module named 'no_such_module_y'" in found["valid_plan"]


def test_the_kind_is_needed_when_the_planner_does_not_say() -> None:
    class Kindless:
        PARAMETERS = ()

    with pytest.raises(TypeError, match="has no KIND: pass kind="):
        list(testing.check_planner(Kindless))
    with pytest.raises(TypeError, match="needs kind="):
        list(testing.check_planner("cata-u"))


def test_plan_problems_on_hand_made_answers() -> None:
    (_, two), *_ = [s for s in testing.sample_requests("formation") if s[0] == "2 robots"]
    assert testing.plan_problems(two, FormationPlan(assignment=(1, 0))) == []
    assert testing.plan_problems(two, FormationPlan(assignment=(1,))) == [
        "1 vertex indices for 2 robots"
    ]
    assert testing.plan_problems(two, FormationPlan(assignment=(0, 2))) == [
        "robot 2: vertex 2 is not in 0..1"
    ]
    assert testing.plan_problems(two, Infeasible("no")) == [
        "expected a FormationPlan, got Infeasible(reason='no')"
    ]
    head_on = dict(testing.sample_requests("routing"))["head-on"]
    assert testing.plan_problems(head_on, RoutingPlan(steps=((10.0, 0.0), (0.0, 0.0)))) == []
    # Both step 10 towards each other: 60 apart, they end 40 apart, no touch. 20 each would.
    assert testing.plan_problems(head_on, RoutingPlan(steps=((10.0, 0.0), (-10.0, 0.0)))) == []
    crossing = RoutingPlan(steps=((10.0, 0.0), (-10.0, 0.0)))
    near = RoutingRequest(
        agents=tuple(
            a.__class__(id=a.id, position=p, goal=a.goal, radius=10.0, step=10.0)
            for a, p in zip(head_on.agents, ((0.0, 0.0), (35.0, 0.0)), strict=True)
        )
    )
    assert testing.plan_problems(near, crossing) == [
        "agents 1 and 2 overlap during the tick (closest 15 < 20)"
    ]
