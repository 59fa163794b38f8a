"""The lower needs' behaviours, and the robot's activity once the team's plan is in place."""

from __future__ import annotations

import typing

import py_trees
from py_trees import common
from py_trees.ports import PortInformation as Port

from ..ports import FastPortsMixin
from .base import S, SassBehaviour


class MoveApart(SassBehaviour):
    """Safety need: step straight away from a disc in contact."""

    DESCRIPTION = "Safety: steps away from the nearest robot in contact."
    INPUT_PORTS: dict[str, Port] = {}
    OUTPUT_PORTS: dict[str, Port] = {}

    def update(self) -> S:
        io = self.io
        io.stage = "safety"
        gap, away = io.nearest_clearance()
        step = away * min(io.step_length, max(-gap, 0.0) + 1e-6)
        io.command((float(step[0]), float(step[1])))
        io.report("safety.move_apart", key=io.id)
        return S.RUNNING


class HoldPosition(SassBehaviour):
    """Stand still (the basic need without a charger: stop taking tasks)."""

    DESCRIPTION = "Stands still and takes no task."
    INPUT_PORTS = {"stage": Port(str, default_value="hold", description="stage name for traces")}
    OUTPUT_PORTS = {"task": Port(int, description="task id, cleared to 0")}

    def update(self) -> S:
        io = self.io
        io.stage = self.get_input("stage")
        io.command((0.0, 0.0))
        io.set_assignment(0, None)
        self._set_output("task", 0)
        io.sleep()
        return S.RUNNING


class ReleaseTask(SassBehaviour):
    """Capability need: a robot that cannot do its task gives it up and asks for a new
    selection."""

    DESCRIPTION = "Capability: gives up a task the robot cannot do and triggers reselection."
    INPUT_PORTS: dict[str, Port] = {}
    OUTPUT_PORTS = {"task": Port(int, description="task id, cleared to 0")}

    def update(self) -> S:
        io = self.io
        io.stage = "capability"
        io.command((0.0, 0.0))
        io.set_assignment(0, None)
        self._set_output("task", 0)
        io.request_replan()
        return S.RUNNING


class Idle(SassBehaviour):
    """Self-upgrade level (reserved): nothing to do, stand still."""

    DESCRIPTION = "Reserved self-upgrade level: stands still."
    INPUT_PORTS: dict[str, Port] = {}
    OUTPUT_PORTS: dict[str, Port] = {}

    def update(self) -> S:
        self.io.stage = "idle"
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
    OUTPUT_PORTS: dict[str, Port] = {}

    def update(self) -> S:
        io = self.io
        mine = self.get_input("task")
        running = any(t.id == mine for t in self.get_input("tasks"))
        io.stage = "task" if running else "idle"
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
