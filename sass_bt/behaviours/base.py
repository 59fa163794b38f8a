"""The base of every sass-bt leaf: typed ports (py_trees.ports) plus the robot handle."""

from __future__ import annotations

from typing import Any

import py_trees

from .ports import FastPortsMixin
from .protocol import RobotProtocol


class SassBehaviour(FastPortsMixin, py_trees.behaviour.Behaviour):
    """Abstract: declares no ports, so py_trees does not register it as a node type."""

    DESCRIPTION = ""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name=name, **kwargs)
        self._io: RobotProtocol | None = None

    def setup(self, **kwargs: Any) -> None:
        robot = kwargs.get("robot")
        if robot is not None:
            self._io = robot

    @property
    def io(self) -> RobotProtocol:
        if self._io is None:
            raise RuntimeError(f"{self.name}: tree.setup(robot=...) was not called")
        return self._io


S = py_trees.common.Status
