"""Ports on the hot path: py_trees' typed ports, read and written at dictionary speed.

``PortsMixin`` declares the ports, resolves remaps and literals and registers every key
with the blackboard; this mixin then keeps each port's resolved storage key and reads and
writes ``Blackboard.storage`` directly. Port types are checked when a tree is loaded, and
on every write when ``SASS_CHECK_PORTS=1`` is set (the test suite sets it), which also
refuses a node's write to one of its input ports.
"""

from __future__ import annotations

import contextlib
import copy
import os
from collections.abc import Iterator
from typing import Any

import py_trees
from py_trees.ports import CONST_PREFIX, NoDataAvailable, PortsMixin, decode_const_value
from py_trees.ports import PortInformation as Port
from py_trees.ports_utils import convert_str_to_type, is_instance_of_type

_STORAGE = py_trees.blackboard.Blackboard.storage
_STORAGE_GET = _STORAGE.get
_MISSING: Any = object()
_DEBUG_LOGS = py_trees.logging.Level.DEBUG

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


_debugging = False


def debugging() -> bool:
    """Whether trees set up now go through blackboard Clients (:func:`debug_blackboard`)."""
    return _debugging


@contextlib.contextmanager
def debug_blackboard(*, stream_size: int = 10_000) -> Iterator[py_trees.blackboard.ActivityStream]:
    """Trees set up inside read and write their ports through py_trees' blackboard Clients.

    The fast path (a dictionary access a port) skips the Clients, so py_trees' access checks
    (a write to a key registered for reading raises) and its activity stream (who read and
    wrote what) see nothing. Inside this context ports go through the Clients at their cost
    (about 12 µs a read or write instead of well under one); the values, and so the trace,
    are the same. Yields the activity stream, which keeps the first ``stream_size`` entries.
    """
    global _debugging
    before = _debugging, py_trees.blackboard.Blackboard.activity_stream
    _debugging = True
    py_trees.blackboard.Blackboard.enable_activity_stream(maximum_size=stream_size)
    stream = py_trees.blackboard.Blackboard.activity_stream
    assert stream is not None
    try:
        yield stream
    finally:
        _debugging = before[0]
        py_trees.blackboard.Blackboard.activity_stream = before[1]


def _registrar(client: py_trees.blackboard.Client) -> Any:
    """``client.register_key`` for READ and WRITE, leaving the same state: the Client's
    remappings, read, write, required and namespaces, and ``Blackboard.metadata``. The
    Client's own goes through its ``__getattribute__`` some ten times a key; this reads
    each of its collections once. A key with an exclusive writer goes to the Client's own
    (which refuses a write)."""
    blackboard = py_trees.blackboard.Blackboard
    absolute, meta = blackboard.absolute_name, blackboard.metadata
    field = object.__getattribute__
    namespace = field(client, "namespace")
    remappings, namespaces = field(client, "remappings"), field(client, "namespaces")
    reads, writes, required_keys = (
        field(client, "read"),
        field(client, "write"),
        field(client, "required"),
    )
    me = field(client, "unique_identifier")
    read = py_trees.common.Access.READ

    def register(key: str, access: Any, required: bool, remap_to: str | None) -> None:
        key = absolute(namespace, key)
        target = key if remap_to is None else remap_to
        data = meta.get(target)
        if data is not None and data.exclusive:
            client.register_key(key=key, access=access, required=required, remap_to=remap_to)
            return
        remappings[key] = target
        if data is None:
            data = meta[target] = py_trees.blackboard.KeyMetaData()
        if access is read:
            reads.add(key)
            data.read.add(me)
        else:
            writes.add(key)
            data.write.add(me)
        if required:
            required_keys.add(key)
        space = key.rsplit("/", 1)[0]
        while space:
            namespaces.add(space)
            space = space.rsplit("/", 1)[0]

    return register


_CONCRETE: set[type] = set()
"""Node classes py_trees has already found concrete (their ports declared)."""


class FastPortsMixin(PortsMixin):
    """Abstract (declares no ports): the fast path for any ports-enabled node.

    ``setup_ports`` leaves each port's storage key in ``_in_keys`` / ``_out_keys`` and each
    input's immutable default in ``_in_defaults``, so a read is two dictionary lookups, a
    read of an unwritten key with a default one more (no exception), a write one lookup.
    """

    _port_keys: dict[str, str]
    _in_keys: dict[str, str]
    _out_keys: dict[str, str]
    _in_defaults: dict[str, Any]

    def __init__(self, *args: Any, behaviour_class_name: str | None = None, **kwargs: Any) -> None:
        cls = type(self)
        if cls not in _CONCRETE:  # py_trees refuses an abstract class (a scan of dir(cls))
            super().__init__(*args, behaviour_class_name=behaviour_class_name, **kwargs)
            _CONCRETE.add(cls)
            return
        # PortsMixin.__init__ without that scan, which costs more than the rest of a node.
        super(PortsMixin, self).__init__(*args, **kwargs)
        self._blackboard_client = None
        self._subtree_namespace = None
        self._ports_logger = None
        self._behaviour_class_name = (
            behaviour_class_name if behaviour_class_name is not None else cls.__name__
        )

    def setup_ports(
        self, port_remappings: dict | None = None, subtree_namespace: str = "/", logger: Any = None
    ) -> None:
        self._check = _check_writes()
        self._port_keys = self._in_keys = self._out_keys = {}
        self._in_defaults = {}
        if _debugging or logger is not None or py_trees.logging.level == _DEBUG_LOGS:
            super().setup_ports(
                port_remappings=port_remappings, subtree_namespace=subtree_namespace, logger=logger
            )
            key = self._get_blackboard_key
            self._in_keys = {port: key(port) for port in self.input_ports()}
            self._out_keys = {port: key(port) for port in self.output_ports()}
        else:
            self._register_ports(port_remappings or {}, subtree_namespace)
        self._port_keys = {**self._in_keys, **self._out_keys}
        self._in_defaults = {
            port: info.default_value
            for port, info in self.input_ports().items()
            if info.has_default and isinstance(info.default_value, _IMMUTABLE)
        }
        if _debugging:  # this node's ports go through its Client (debug_blackboard)
            self.get_input = self._client_get_input  # type: ignore[method-assign]
            self._set_output = self._client_set_output  # type: ignore[method-assign]
        elif self._check:  # each write's type checked; the plain write has no test a port
            self._set_output = self._checked_set_output  # type: ignore[method-assign]

    def _register_ports(self, remaps: dict[str, str], namespace: str) -> None:
        """``PortsMixin.setup_ports`` without its debug log lines (each formatted, then
        dropped): the same Client, registrations, constants and seeded defaults, and the
        storage key of every port noted on the way instead of looked up again after."""
        inputs, outputs = self.input_ports(), self.output_ports()
        for port in remaps:
            if port not in inputs and port not in outputs:
                raise KeyError(f"Port '{port}' is not present in the input or output ports")
        client = self.attach_blackboard_client(name=self.name, namespace=namespace)
        self._blackboard_client = client
        self._ports_logger = self.logger
        self._subtree_namespace = namespace
        absolute = py_trees.blackboard.Blackboard.absolute_name
        read, write = py_trees.common.Access.READ, py_trees.common.Access.WRITE
        register = _registrar(client)
        in_keys: dict[str, str] = {}
        out_keys: dict[str, str] = {}
        for port, key in remaps.items():
            if port in inputs:
                info = inputs[port]
                if CONST_PREFIX in key:
                    local_key = self._constant_storage_key(port)
                    register(local_key, write, False, None)
                    value = decode_const_value(key)
                    try:
                        converted, typed = convert_str_to_type(
                            value, info.data_type, logger=self.logger
                        )
                    except ValueError as e:
                        raise ValueError(
                            f"Cannot convert Value '{value}' to type {info.data_type}"
                        ) from e
                    if not converted:
                        raise ValueError(f"Cannot convert Value '{value}' to type {info.data_type}")
                    key = local_key
                    client.set(key, typed)
                key = absolute(namespace, key)
                register(port, read, info.required and not info.has_default, key)
                in_keys[port] = key
            else:
                key = absolute(namespace, key)
                register(port, write, outputs[port].required, key)
                out_keys[port] = key
        for port, info in inputs.items():
            if port not in remaps:
                key = self._default_port_storage_key(port)
                register(port, read, info.required and not info.has_default, key)
                in_keys[port] = key
        for port, info in outputs.items():
            if port not in remaps:
                key = self._default_port_storage_key(port)
                register(port, write, info.required, key)
                out_keys[port] = key
        for port, info in outputs.items():
            if info.has_default:
                self._seed_output_default(port, info)
        self._in_keys = {port: in_keys[port] for port in inputs}
        self._out_keys = {port: out_keys[port] for port in outputs}

    def _client_get_input(self, port_name: str, default: Any = None) -> Any:
        """:meth:`get_input` through the Client: access-checked, in the activity stream."""
        if port_name not in self._port_keys:
            raise KeyError(f"{self.name}: input port '{port_name}' not defined")
        try:
            return self.blackboard_client.get(port_name)
        except KeyError:
            pass
        return FastPortsMixin.get_input(self, port_name, default)

    def _client_set_output(self, port_name: str, value: Any) -> None:
        """:meth:`_set_output` through the Client: a write to an input port raises."""
        if self._check and port_name in self.output_ports():
            self._check_type(port_name, value)
        self.blackboard_client.set(port_name, value)

    def port_key(self, port_name: str) -> str:
        """The absolute blackboard key a port reads or writes."""
        return self._port_keys[port_name]

    def get_input(self, port_name: str, default: Any = None) -> Any:
        try:
            value = _STORAGE_GET(self._in_keys[port_name], _MISSING)
        except KeyError:
            return self._no_input_port(port_name)
        if value is not _MISSING:
            return value
        if default is not None:
            return default
        value = self._in_defaults.get(port_name, _MISSING)
        if value is not _MISSING:
            return value
        info = self.input_ports()[port_name]
        if info.has_default:  # a mutable default: a copy, as py_trees gives
            return copy.deepcopy(info.default_value)
        raise NoDataAvailable(
            f"{self.name}: input port '{port_name}' (mapped to "
            f"'{self._in_keys[port_name]}') has no data available."
        )

    def _no_input_port(self, port_name: str) -> Any:
        """A read of a port that is not an input (before ``setup_ports``, or an output)."""
        if port_name in self._out_keys:  # reading back one's own output, as before
            return _STORAGE[self._out_keys[port_name]]
        raise KeyError(f"{self.name}: input port '{port_name}' not defined") from None

    def _set_output(self, port_name: str, value: Any) -> None:
        try:
            _STORAGE[self._out_keys[port_name]] = value
        except KeyError:
            self._set_other(port_name, value)

    def _checked_set_output(self, port_name: str, value: Any) -> None:
        """:meth:`_set_output` with the value's type checked (``SASS_CHECK_PORTS``)."""
        key = self._out_keys.get(port_name)
        if key is None:
            self._set_other(port_name, value)
            return
        self._check_type(port_name, value)
        _STORAGE[key] = value

    def _set_other(self, port_name: str, value: Any) -> None:
        """A write to a name that is no output port: while seeding the outputs' defaults
        inside ``setup_ports``, or a node's bug (refused when ``SASS_CHECK_PORTS`` is set)."""
        if not self._port_keys:  # seeding defaults inside setup_ports
            super()._set_output(port_name, value)
            return
        if port_name in self._in_keys and not self._check:
            _STORAGE[self._in_keys[port_name]] = value  # unchecked: let the write through
            return
        outputs = ", ".join(sorted(self._out_keys)) or "none"
        if port_name in self._in_keys:
            raise AttributeError(
                f"{self.name}: does not have write access to its input port '{port_name}' "
                f"(write to one of its output ports: {outputs})"
            )
        raise KeyError(f"{self.name}: output port '{port_name}' not defined (outputs: {outputs})")

    def _check_type(self, port_name: str, value: Any) -> None:
        want = self.output_ports()[port_name].data_type
        if not is_instance_of_type(value, want):
            raise TypeError(
                f"{self.name}: value {value!r} of port '{port_name}' is not of type {want}"
            )
