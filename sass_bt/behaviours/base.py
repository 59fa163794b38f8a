"""The base of every sass-bt leaf: typed ports (py_trees.ports) plus the robot handle."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import py_trees

from .ports import FastPortsMixin
from .protocol import RobotProtocol


class _Unset:
    """``node.io`` before ``tree.setup(robot=...)``: an error that says so.

    A non-data descriptor: ``setup`` puts the robot in the node's own ``__dict__``, which
    then answers ``node.io`` at the speed of an attribute (leaves read it on every tick).
    """

    def __get__(self, node: Any, owner: type | None = None) -> Any:
        if node is None:
            return self
        raise RuntimeError(f"{node.name}: tree.setup(robot=...) was not called")


class SassBehaviour(FastPortsMixin, py_trees.behaviour.Behaviour):
    """Abstract: declares no ports, so py_trees does not register it as a node type."""

    DESCRIPTION = ""

    if TYPE_CHECKING:
        io: RobotProtocol
    else:
        io = _Unset()

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name=name, **kwargs)
        self._io: RobotProtocol | None = None

    def setup(self, **kwargs: Any) -> None:
        robot = kwargs.get("robot")
        if robot is not None:
            self._io = robot
            self.__dict__["io"] = robot


S = py_trees.common.Status
