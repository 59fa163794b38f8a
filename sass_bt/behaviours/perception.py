"""Perceive: what the robot reads off its own sensors and the task announcements."""

from __future__ import annotations

from typing import Any

from py_trees.ports import PortInformation as Port

from ..planning.api import RobotInfo, TaskInfo
from . import ports
from .base import S, SassBehaviour


class _OncePerCycle(SassBehaviour):
    """Perceives once per control cycle: the later deliberation rounds of a cycle only
    continue the exchanges the robot waits on, on what it perceived at the cycle's start."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name=name, **kwargs)
        self._cycle: int | None = None

    def update(self) -> S:
        cycle = self.io.now()
        if cycle != self._cycle:
            self._cycle = cycle
            self.perceive()
        return S.SUCCESS

    def perceive(self) -> None:
        raise NotImplementedError


class PerceiveWorld(_OncePerCycle):
    """Write the robot's own state, the released tasks and the epoch to the blackboard."""

    DESCRIPTION = "Reads the robot's own state and the task announcements."
    INPUT_PORTS = {"task": Port(int, default_value=0, description="current task id, 0 = none")}
    OUTPUT_PORTS = {
        "self": Port(RobotInfo, description="this robot's datum"),
        "tasks": Port(tuple, description="released, unfinished tasks, most urgent first"),
        "epoch": Port(int, description="changes when tasks or live robots change"),
        "battery": Port(float, description="battery level in percent"),
    }

    def perceive(self) -> None:
        io = self.io
        self._set_output("self", io.sense(self.get_input("task")))
        self._set_output("tasks", io.released_tasks())
        self._set_output("epoch", io.epoch())
        self._set_output("battery", io.battery)


class AssessNeeds(_OncePerCycle):
    """Write whether each level of the needs hierarchy is met (SPEC §3)."""

    DESCRIPTION = "Evaluates safety, basic, capability and teaming needs."
    INPUT_PORTS = {
        "battery": Port(float, description="battery level in percent"),
        "tasks": Port(tuple, description="released tasks"),
        "task": Port(int, default_value=0, description="current task id, 0 = none"),
        "critical_battery": Port(
            float,
            default_value=-1.0,
            description="at or below this the basic need is unmet (-1: the scenario's)",
        ),
        "recharging": Port(bool, default_value=False, description="the robot is recharging"),
    }
    OUTPUT_PORTS = {
        "safety_met": Port(bool, description="no disc in contact"),
        "basic_met": Port(bool, description="battery above the critical level"),
        "capability_met": Port(bool, description="robot can do its task"),
        "teaming_met": Port(bool, description="no released task needs the team"),
        "critical_level": ports.CRITICAL_LEVEL,
    }

    def perceive(self) -> None:
        io = self.io
        critical, resume = io.energy_policy
        if self.get_input("critical_battery") >= 0.0:
            critical = self.get_input("critical_battery")
        self._set_output("critical_level", critical)
        gap, _ = io.nearest_clearance()
        self._set_output("safety_met", gap >= -1e-9)
        battery = self.get_input("battery")
        # Hysteresis: a robot that went to recharge stays on it until it reaches `resume`.
        unmet = battery <= critical or (self.get_input("recharging") and battery < resume)
        self._set_output("basic_met", not unmet)
        tasks: tuple[TaskInfo, ...] = self.get_input("tasks")
        mine = self.get_input("task")
        ok = True
        for t in tasks:
            if t.id == mine:
                ok = t.capabilities <= io.capabilities
        self._set_output("capability_met", ok)
        self._set_output("teaming_met", not tasks)
