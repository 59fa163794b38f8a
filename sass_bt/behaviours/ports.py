"""Ports on the hot path: py_trees' typed ports, read and written at dictionary speed.

``PortsMixin`` declares the ports, resolves remaps and literals and registers every key
with the blackboard; this mixin then keeps each port's resolved storage key and reads and
writes ``Blackboard.storage`` directly. Port types are checked when a tree is loaded, and
on every write when ``SASS_CHECK_PORTS=1`` is set (the test suite sets it).
"""

from __future__ import annotations

import os
from typing import Any

import py_trees
from py_trees.ports import NoDataAvailable, PortsMixin
from py_trees.ports import PortInformation as Port
from py_trees.ports_utils import is_instance_of_type

_STORAGE = py_trees.blackboard.Blackboard.storage

# ------------------------------------------------------------------------ robot ports
# What a robot's tree tells its world (and the trace): written through output ports like any
# other data. A node's port of one of these names that the tree file leaves unbound is bound
# to the robot's own key ``<robot namespace>/<port>`` (see :func:`robot_key`), so every node
# of a tree reports to the same place without each file wiring it; a file may still remap it.

ACTIVITY = Port(str, description="what the robot is doing (the trace's stage column)")
ROUTING = Port(int, description="the control cycle in which the robot last offered a route")
CRITICAL_LEVEL = Port(float, description="battery level at or below which the basic need is unmet")
RECHARGING = Port(bool, description="the robot left its team to recharge")

ROBOT_PORTS = frozenset({"activity", "routing", "critical_level", "recharging"})
"""Port names that default to the robot's own key rather than a node-private one."""


def robot_key(namespace: str, port: str) -> str:
    """The key a robot port of a tree built under ``namespace`` reads or writes."""
    return f"{namespace.rstrip('/')}/{port}"


_IMMUTABLE = (int, float, str, bool, tuple, frozenset, type(None))


def _check_writes() -> bool:
    return os.environ.get("SASS_CHECK_PORTS", "") not in ("", "0")


class FastPortsMixin(PortsMixin):
    """Abstract (declares no ports): the fast path for any ports-enabled node."""

    _port_keys: dict[str, str]

    def setup_ports(
        self, port_remappings: dict | None = None, subtree_namespace: str = "/", logger: Any = None
    ) -> None:
        self._check = _check_writes()
        self._port_keys = {}
        super().setup_ports(
            port_remappings=port_remappings, subtree_namespace=subtree_namespace, logger=logger
        )
        self._port_keys = {
            port: self._get_blackboard_key(port)
            for port in (*self.input_ports(), *self.output_ports())
        }

    def port_key(self, port_name: str) -> str:
        """The absolute blackboard key a port reads or writes."""
        return self._port_keys[port_name]

    def get_input(self, port_name: str, default: Any = None) -> Any:
        try:
            return _STORAGE[self._port_keys[port_name]]
        except KeyError:
            if port_name not in self.input_ports():
                raise KeyError(f"{self.name}: input port '{port_name}' not defined") from None
        if default is not None:
            return default
        info = self.input_ports()[port_name]
        if info.has_default:
            value = info.default_value
            return value if isinstance(value, _IMMUTABLE) else type(value)(value)
        raise NoDataAvailable(
            f"{self.name}: input port '{port_name}' (mapped to "
            f"'{self._port_keys[port_name]}') has no data available."
        )

    def _set_output(self, port_name: str, value: Any) -> None:
        if port_name not in self._port_keys:  # seeding defaults inside setup_ports
            super()._set_output(port_name, value)
            return
        if self._check:
            want = self.output_ports()[port_name].data_type
            if not is_instance_of_type(value, want):
                raise TypeError(
                    f"{self.name}: value {value!r} of port '{port_name}' is not of type {want}"
                )
        _STORAGE[self._port_keys[port_name]] = value
