"""The robot needs hierarchy as a priority composite driven by the robot's blackboard.

Levels, lowest first: safety, basic (energy), capability, teaming, self-upgrade. Each level's
state (met / unmet) is a blackboard key; the composite runs the subtree of the lowest unmet
level, so a lower need preempts every higher one. When every need is met it runs the last
child, the self-upgrade level (reserved: idle).
"""

from __future__ import annotations

import typing

import py_trees
from py_trees import common
from py_trees.ports import PortInformation as Port

from .ports import FastPortsMixin

LEVELS = ("safety", "basic", "capability", "teaming", "upgrade")


class NeedsPriority(FastPortsMixin, py_trees.composites.Selector):
    """Tick the child of the lowest unmet need; stop the one it preempts.

    A priority selector without memory whose choice is the needs' state, not the children's
    failures: its own ``tick`` and ``stop`` replace the Selector's, which it subclasses so
    ``py_trees.display`` draws it as the composite it is.
    """

    DESCRIPTION = "Priority composite over the needs hierarchy (one child per level)."
    INPUT_PORTS = {
        f"{level}_met": Port(bool, default_value=True, description=f"{level} need met")
        for level in LEVELS[:-1]
    }
    OUTPUT_PORTS = {
        "active_need": Port(str, default_value="upgrade", description="the level being served")
    }

    def __init__(
        self,
        name: str,
        children: list[py_trees.behaviour.Behaviour] | None = None,
        **kwargs: typing.Any,
    ) -> None:
        kwargs.setdefault("memory", False)
        super().__init__(name=name, children=children, **kwargs)
        self._last_active = ""

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status != common.Status.RUNNING:
            self.initialise()
        n = len(self.children)
        chosen = n - 1
        for i in range(min(n - 1, len(LEVELS) - 1)):
            if not self.get_input(f"{LEVELS[i]}_met"):
                chosen = i
                break
        if n == 0:
            self.stop(common.Status.SUCCESS)
            yield self
            return
        level = LEVELS[chosen] if chosen < len(LEVELS) else str(chosen)
        if level != self._last_active:
            self._set_output("active_need", level)
            self._last_active = level
        child = self.children[chosen]
        for other in self.children:
            if other is not child and other.status == common.Status.RUNNING:
                other.stop(common.Status.INVALID)
        yield from child.tick()
        self.current_child = child
        if child.status == common.Status.RUNNING:
            self.status = common.Status.RUNNING
        else:
            self.stop(child.status)
        yield self

    def stop(self, new_status: common.Status = common.Status.INVALID) -> None:
        for child in self.children:
            if child.status == common.Status.RUNNING:
                child.stop(common.Status.INVALID)
        self.current_child = None
        super().stop(new_status)
