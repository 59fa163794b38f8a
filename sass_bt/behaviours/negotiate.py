"""Communicate, negotiate and agree: the steps every atomic operation shares (Alg. 1–3).

Each step posts to the radio and returns RUNNING; the simulator runs the exchange between
deliberation rounds and ticks the robot again, and the step reads what reached it.
"""

from __future__ import annotations

import operator
from typing import Any

from py_trees.ports import PortInformation as Port

from ..negotiation import agreement
from . import ports
from .base import S, SassBehaviour
from .protocol import Delivery

_DATUM = operator.itemgetter(1)
"""The datum of a delivered ``(robot_id, datum)`` pair."""


def _topic(base: str, epoch: int, group: int, level: int | None = None) -> str:
    text = f"{base}/{epoch}/{group}"
    return text if level is None else f"{text}/{level}"


class ResetNegotiation(SassBehaviour):
    """Start a stage's negotiation at the first key of the needs order."""

    DESCRIPTION = "Resets the negotiation level of a stage to the first need."
    INPUT_PORTS: dict[str, Port] = {}
    OUTPUT_PORTS = {"level": Port(int, description="needs-order keys in use minus one")}

    def update(self) -> S:
        self._set_output("level", 0)
        return S.SUCCESS


class _Exchange(SassBehaviour):
    """Post once, then wait for the delivery of that exchange."""

    def initialise(self) -> None:
        self._posted = False

    def _exchange(self, topic: str, datum: Any, **kw: Any) -> Delivery | None:
        io = self.io
        if not self._posted:
            io.post(topic, datum, **kw)
            self._posted = True
            return None
        got = io.take(topic)
        if got is None:  # nothing arrived this round (e.g. out of deliberation rounds): retry
            io.post(topic, datum, **kw)
        return got


class CommunicateState(_Exchange):
    """Perceive → communicate: gather every participant's datum by DCM (Alg. 1)."""

    DESCRIPTION = "Gathers the group's robot data by DCM until information equilibrium."
    STAGE = "communicate"
    INPUT_PORTS = {
        "self": Port(object, description="this robot's datum"),
        "epoch": Port(int, description="plan epoch"),
        "topic": Port(str, default_value="state", description="exchange name"),
        "group": Port(int, default_value=0, description="group (task id) to talk within"),
    }
    OUTPUT_PORTS = {
        "data": Port(tuple, description="robot data held, own first"),
        "complete": Port(bool, description="information equilibrium reached"),
        "activity": ports.ACTIVITY,
    }

    def update(self) -> S:
        self._set_output("activity", self.get_input("topic"))
        topic = _topic(self.get_input("topic"), self.get_input("epoch"), self.get_input("group"))
        got = self._exchange(topic, self.get_input("self"))
        if got is None:
            return S.RUNNING
        self._set_output("data", tuple(map(_DATUM, got.items)))
        self._set_output("complete", got.complete)
        return S.SUCCESS


class Negotiate(_Exchange):
    """Negotiate: share this robot's sorted queue and plan with the group by DCM (Alg. 2)."""

    DESCRIPTION = "Shares the robot's priority queue and plan with its group by DCM."
    INPUT_PORTS = {
        "queue": Port(tuple, description="this robot's priority queue (robot ids)"),
        "plan": Port(object, description="this robot's plan"),
        "epoch": Port(int, description="plan epoch"),
        "level": Port(int, default_value=0, description="needs-order keys in use minus one"),
        "topic": Port(str, default_value="negotiate", description="exchange name"),
        "group": Port(int, default_value=0, description="group to talk within"),
    }
    OUTPUT_PORTS = {
        "received": Port(tuple, description="(queue, plan) of the others"),
        "complete": Port(bool, description="heard from every participant"),
        "activity": ports.ACTIVITY,
    }

    def update(self) -> S:
        self._set_output("activity", self.get_input("topic"))
        topic = _topic(
            self.get_input("topic"),
            self.get_input("epoch"),
            self.get_input("group"),
            self.get_input("level"),
        )
        got = self._exchange(topic, (self.get_input("queue"), self.get_input("plan")))
        if got is None:
            return S.RUNNING
        self._set_output("received", tuple(map(_DATUM, got.items[1:])))
        self._set_output("complete", got.complete)
        return S.SUCCESS


class Agree(SassBehaviour):
    """Agree (Alg. 3): end the stage if every received queue/plan equals the robot's own.

    On a conflict, move to the next key of the needs order and fail, so that the enclosing
    ``Retry`` negotiates again within this tick.
    """

    DESCRIPTION = "Compares every received queue/plan with the robot's own (Alg. 3)."
    INPUT_PORTS = {
        "queue": Port(tuple, description="this robot's priority queue"),
        "plan": Port(object, default_value="", description="this robot's plan"),
        "received": Port(tuple, description="the others' (queue, plan)"),
        "complete": Port(bool, default_value=True, description="heard from everyone"),
        "level": Port(int, default_value=0, description="needs-order keys in use minus one"),
        "stage": Port(str, description="selection, formation or routing"),
        "epoch": Port(int, description="plan epoch"),
        "group": Port(int, default_value=0, description="group"),
    }
    OUTPUT_PORTS = {"next_level": Port(int, description="level for the next negotiation")}

    def update(self) -> S:
        io = self.io
        own = (self.get_input("queue"), self.get_input("plan"))
        differ = agreement(own, self.get_input("received"))
        stage = self.get_input("stage")
        if differ == 0 and self.get_input("complete"):
            return S.SUCCESS
        level = self.get_input("level")
        members = tuple(sorted(own[0]))
        io.report(f"conflict.{stage}", key=(io.epoch(), self.get_input("group"), level, members))
        self._set_output("next_level", min(level + 1, len(io.priority_keys()) - 1))
        io.request_round()
        return S.FAILURE


class AdoptOwnPlan(SassBehaviour):
    """After the last attempt, act on the robot's own plan and say that it did."""

    DESCRIPTION = "Falls back to the robot's own plan when negotiation did not converge."
    INPUT_PORTS = {"stage": Port(str, description="selection, formation or routing")}
    OUTPUT_PORTS: dict[str, Port] = {}

    def update(self) -> S:
        self.io.report(f"unresolved.{self.get_input('stage')}", key=self.io.id)
        return S.SUCCESS
