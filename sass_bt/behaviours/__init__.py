"""Every node type a tree file can name.

Leaves and the needs composite are py_trees ``PortsMixin`` classes, registered by class
name in py_trees' ports registry when this package is imported; py_trees' own composites
and decorators are added by name in :data:`CONTROL_NODES`.
"""

from __future__ import annotations

import py_trees

from . import builtins, local, negotiate, operations, perception, reflexes
from .needs import NeedsPriority

CONTROL_NODES: dict[str, type] = {
    "Sequence": py_trees.composites.Sequence,
    "Selector": py_trees.composites.Selector,
    "Parallel": py_trees.composites.Parallel,
    "Retry": py_trees.decorators.Retry,
    "Repeat": py_trees.decorators.Repeat,
    "Inverter": py_trees.decorators.Inverter,
    "SuccessIsRunning": py_trees.decorators.SuccessIsRunning,
    "FailureIsSuccess": py_trees.decorators.FailureIsSuccess,
    "FailureIsRunning": py_trees.decorators.FailureIsRunning,
    "RunningIsFailure": py_trees.decorators.RunningIsFailure,
}

__all__ = [
    "CONTROL_NODES",
    "NeedsPriority",
    "builtins",
    "local",
    "negotiate",
    "operations",
    "perception",
    "reflexes",
]
