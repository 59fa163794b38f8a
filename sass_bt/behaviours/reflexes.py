"""The lower needs' behaviours, and the robot's activity once the team's plan is in place."""

from __future__ import annotations

import typing

import numpy as np
import py_trees
from py_trees import common
from py_trees.ports import PortInformation as Port

from ..planning.api import RouteAgent, RoutingPlan, RoutingRequest
from . import ports
from .base import S, SassBehaviour
from .ports import FastPortsMixin

_ACTIVITY = {"activity": ports.ACTIVITY}


class MoveApart(SassBehaviour):
    """Safety need: step straight away from a disc in contact."""

    DESCRIPTION = "Safety: steps away from the nearest robot in contact."
    INPUT_PORTS: dict[str, Port] = {}
    OUTPUT_PORTS = _ACTIVITY

    def update(self) -> S:
        io = self.io
        self._set_output("activity", "safety")
        gap, away = io.nearest_clearance()
        step = away * min(io.step_length, max(-gap, 0.0) + 1e-6)
        io.command((float(step[0]), float(step[1])))
        io.report("safety.move_apart", key=io.id)
        return S.RUNNING


class HoldPosition(SassBehaviour):
    """Stand still (the basic need without a charger: stop taking tasks)."""

    DESCRIPTION = "Stands still and takes no task."
    INPUT_PORTS = {"stage": Port(str, default_value="hold", description="stage name for traces")}
    OUTPUT_PORTS = {"task": Port(int, description="task id, cleared to 0"), **_ACTIVITY}

    def initialise(self) -> None:
        # Leaving the team is a changed need: the others select again without this robot.
        self.io.set_assignment(0, None)
        self.io.request_replan(f"robot {self.io.id} stopped taking tasks")

    def update(self) -> S:
        io = self.io
        self._set_output("activity", self.get_input("stage"))
        io.command((0.0, 0.0))
        self._set_output("task", 0)
        io.sleep()
        return S.RUNNING

    def terminate(self, new_status: S) -> None:
        if self._io is not None and new_status == S.INVALID:
            self._io.request_replan(f"robot {self._io.id} takes tasks again")


class ReleaseTask(SassBehaviour):
    """Capability need: a robot that cannot do its task gives it up and asks for a new
    selection."""

    DESCRIPTION = "Capability: gives up a task the robot cannot do and triggers reselection."
    INPUT_PORTS: dict[str, Port] = {}
    OUTPUT_PORTS = {"task": Port(int, description="task id, cleared to 0"), **_ACTIVITY}

    def update(self) -> S:
        io = self.io
        self._set_output("activity", "capability")
        io.command((0.0, 0.0))
        io.set_assignment(0, None)
        self._set_output("task", 0)
        io.request_replan()
        return S.RUNNING


class Idle(SassBehaviour):
    """Self-upgrade level (reserved): nothing to do, stand still."""

    DESCRIPTION = "Reserved self-upgrade level: stands still."
    INPUT_PORTS: dict[str, Port] = {}
    OUTPUT_PORTS = _ACTIVITY

    def update(self) -> S:
        self._set_output("activity", "idle")
        self.io.command((0.0, 0.0))
        self.io.sleep()
        return S.SUCCESS


class PerformTask(SassBehaviour):
    """At the vertex: hold the formation while the task runs, then stand by.

    Nothing changes for a robot holding a vertex until the epoch does, so it sleeps: the
    simulator stops ticking it until a new task, a lost robot or a need wakes it.
    """

    DESCRIPTION = "Holds the formation vertex while the task runs; sleeps until woken."
    INPUT_PORTS = {
        "tasks": Port(tuple, description="released tasks"),
        "task": Port(int, default_value=0, description="this robot's task id"),
    }
    OUTPUT_PORTS = _ACTIVITY

    def update(self) -> S:
        io = self.io
        mine = self.get_input("task")
        running = any(t.id == mine for t in self.get_input("tasks"))
        self._set_output("activity", "task" if running else "idle")
        if not running:
            io.set_assignment(0, None)
        io.command((0.0, 0.0))
        io.sleep()
        return S.RUNNING


class RestartOnChange(FastPortsMixin, py_trees.decorators.Decorator):
    """Start the child afresh when ``epoch`` changes: a new task, a finished task or a lost
    robot sends the group back to selection (split and merge)."""

    DESCRIPTION = "Restarts its child whenever the epoch changes."
    INPUT_PORTS = {"epoch": Port(int, description="plan epoch")}
    OUTPUT_PORTS: dict[str, Port] = {}

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, **kwargs: typing.Any):
        super().__init__(name=name, child=child, **kwargs)
        self._seen: int | None = None

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        epoch = self.get_input("epoch")
        if epoch != self._seen:
            if self.decorated.status != common.Status.INVALID:
                self.decorated.stop(common.Status.INVALID)
            self._seen = epoch
        yield from super().tick()

    def update(self) -> common.Status:
        return self.decorated.status


class Recharge(SassBehaviour):
    """Basic need: leave the team, go to the nearest charger, charge, come back.

    Leaving and coming back each start a new selection, so the robot's task is reassigned
    while it is away and it rejoins the team when its battery reaches the resume level.
    Without a charger it stands still and takes no task.
    """

    PLANNER_KIND = "routing"
    DESCRIPTION = "Basic need: goes to the nearest charger and recharges (or stops)."
    INPUT_PORTS = {
        "battery": Port(float, description="battery level in percent"),
        "planner": Port(str, default_value="", description="routing planner id ('' = scenario's)"),
    }
    OUTPUT_PORTS = {
        "task": Port(int, description="task id, cleared to 0"),
        "recharging": ports.RECHARGING,
        **_ACTIVITY,
    }

    def __init__(self, name: str, **kwargs: typing.Any) -> None:
        super().__init__(name=name, **kwargs)
        self._away = False

    def initialise(self) -> None:
        io = self.io
        if not self._away:
            self._away = True
            self._set_output("recharging", True)
            io.set_assignment(0, None)
            io.report("basic.recharge", key=io.id)
            io.request_replan(f"robot {io.id} left to recharge")

    def update(self) -> S:
        io = self.io
        self._set_output("task", 0)
        chargers = io.chargers()
        if not chargers:
            self._set_output("activity", "basic")
            io.command((0.0, 0.0))
            io.sleep()
            return S.RUNNING
        pos = io.position
        x, y, r = min(chargers, key=lambda c: (c[0] - pos[0]) ** 2 + (c[1] - pos[1]) ** 2)
        gap = float(np.hypot(x - pos[0], y - pos[1]))
        if gap <= r:
            self._set_output("activity", "charging")
            io.command((0.0, 0.0))
            io.charge()
            return S.RUNNING
        self._set_output("activity", "to-charger")
        goal = (x + (pos[0] - x) * (r * 0.5) / gap, y + (pos[1] - y) * (r * 0.5) / gap)
        here = (float(pos[0]), float(pos[1]))
        agent = RouteAgent(
            id=io.id, position=here, goal=goal, radius=io.radius, step=io.step_length
        )
        request = RoutingRequest(agents=(agent,), obstacles=io.static_near((here,), 4 * r))
        plan = io.plan("routing", request, self.get_input("planner"))
        step = plan.steps[0] if isinstance(plan, RoutingPlan) else (0.0, 0.0)
        io.command(step)
        return S.RUNNING

    def terminate(self, new_status: S) -> None:
        io = self._io
        if io is not None and self._away and new_status == S.INVALID:
            self._away = False
            self._set_output("recharging", False)
            io.report("basic.back", key=io.id)
            io.request_replan(f"robot {io.id} is back from charging")
