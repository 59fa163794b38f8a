"""The fast port path reads and writes what py_trees' own ports would, and refuses what
they refuse: defaults, missing data, unknown ports, writes to an input port."""

from __future__ import annotations

import re
from typing import Any

import py_trees
import pytest
from py_trees.ports import NoDataAvailable, PortsMixin
from py_trees.ports import PortInformation as Port

from sass_bt.behaviours import ports

STORAGE = py_trees.blackboard.Blackboard.storage


class Probe(ports.FastPortsMixin, py_trees.behaviour.Behaviour, register=False):
    """Every kind of input a node can have, and one output."""

    INPUT_PORTS = {
        "wired": Port(int, description="remapped, written by the test"),
        "number": Port(float, default_value=2.5, description="immutable default"),
        "items": Port(list, default_value=[1, 2], description="mutable default"),
        "needed": Port(int, description="no default"),
        "literal": Port(float, description="a constant of the tree file"),
    }
    OUTPUT_PORTS = {
        "out": Port(int, description="written"),
        "seeded": Port(str, default_value="start", description="seeded at setup"),
    }

    def update(self) -> py_trees.common.Status:
        return py_trees.common.Status.SUCCESS


class StockProbe(PortsMixin, py_trees.behaviour.Behaviour, register=False):
    INPUT_PORTS = Probe.INPUT_PORTS
    OUTPUT_PORTS = Probe.OUTPUT_PORTS

    def update(self) -> py_trees.common.Status:
        return py_trees.common.Status.SUCCESS


REMAPS = {"wired": "/p/wired", "out": "/p/out", "literal": "__const_0__DOT__5"}


def _pair() -> tuple[Any, Any]:
    fast, stock = Probe(name="fast"), StockProbe(name="stock")
    fast.setup_ports(port_remappings=dict(REMAPS), subtree_namespace="/p")
    stock.setup_ports(port_remappings=dict(REMAPS), subtree_namespace="/p")
    return fast, stock


def test_reads_are_those_of_py_trees_ports() -> None:
    fast, stock = _pair()
    STORAGE["/p/wired"] = 7
    for name in ("wired", "number", "items", "literal"):
        assert fast.get_input(name) == stock.get_input(name), name
    assert fast.get_input("literal") == 0.5
    assert fast.get_input("number") == 2.5
    assert fast.get_input("needed", default=4) == stock.get_input("needed", default=4) == 4
    # a mutable default is a fresh copy each read: mutating it changes no declaration
    fast.get_input("items").append(3)
    assert fast.get_input("items") == [1, 2]
    assert Probe.INPUT_PORTS["items"].default_value == [1, 2]
    # written data wins over the default
    STORAGE[fast.port_key("number")] = 9.0
    assert fast.get_input("number") == 9.0
    # seeded output default
    assert STORAGE[fast.port_key("seeded")] == "start"


def test_missing_data_and_unknown_ports_are_errors() -> None:
    fast, _ = _pair()
    with pytest.raises(NoDataAvailable, match="fast: input port 'needed'"):
        fast.get_input("needed")
    with pytest.raises(KeyError, match="input port 'nope' not defined"):
        fast.get_input("nope")


def test_writes_go_to_the_output_key_type_checked() -> None:
    fast, _ = _pair()
    fast._set_output("out", 3)
    assert STORAGE["/p/out"] == 3
    with pytest.raises(TypeError, match="port 'out' is not of type"):
        fast._set_output("out", "three")
    with pytest.raises(KeyError, match="output port 'nope' not defined"):
        fast._set_output("nope", 1)


def test_a_write_to_an_input_port_is_refused_when_checking() -> None:
    fast, _ = _pair()
    STORAGE["/p/wired"] = 7
    with pytest.raises(AttributeError, match="does not have write access to its input port"):
        fast._set_output("wired", 8)
    assert STORAGE["/p/wired"] == 7


def test_without_checking_a_write_to_an_input_port_goes_through(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("SASS_CHECK_PORTS", raising=False)
    fast, _ = _pair()
    fast._set_output("wired", 8)
    assert STORAGE["/p/wired"] == 8


def test_a_fast_node_is_built_like_a_py_trees_one() -> None:
    first, second, stock = Probe(name="a"), Probe(name="b"), StockProbe(name="c")
    assert set(vars(first)) == set(vars(second)) == set(vars(stock))
    assert second.behaviour_class_name == "Probe"
    assert Probe(name="d", behaviour_class_name="Alias").behaviour_class_name == "Alias"

    class Abstract(ports.FastPortsMixin, py_trees.behaviour.Behaviour, register=False):
        pass

    for _ in range(2):  # refused every time, not only the first
        with pytest.raises(TypeError, match="abstract class Abstract"):
            Abstract(name="x")


def _norm(key: str, namespace: str) -> str:
    """``key`` with the tree's namespace and node ids (uuids) replaced."""
    key = key.replace(namespace, "/NS")
    return re.sub(r"[0-9a-f]{8}(?:[_-]?[0-9a-f]{4}){3}[_-]?[0-9a-f]{12}", "ID", key)


def _registrations(root: py_trees.behaviour.Behaviour, namespace: str) -> list[Any]:
    """Every port node's Client state and storage, with the namespace and node ids
    replaced, so two builds of one tree compare equal."""

    def norm(key: str) -> str:
        return _norm(key, namespace)

    rows = []
    meta = py_trees.blackboard.Blackboard.metadata
    for node in root.iterate():
        if not isinstance(node, ports.FastPortsMixin):
            continue
        client = node.blackboard_client
        keys = {**node._in_keys, **node._out_keys}
        rows.append(
            (
                node.name,
                client.name == node.name,
                [b is client for b in node.blackboards],
                norm(client.namespace),
                [(norm(k), norm(v)) for k, v in client.remappings.items()],
                sorted(map(norm, client.read)),
                sorted(map(norm, client.write)),
                sorted(map(norm, client.required)),
                sorted(map(norm, client.namespaces)),
                [(p, norm(k)) for p, k in node._in_keys.items()],
                [(p, norm(k)) for p, k in node._out_keys.items()],
                {p: STORAGE.get(k, "-") for p, k in keys.items()},
                {
                    p: (
                        client.unique_identifier in meta[k].read,
                        client.unique_identifier in meta[k].write,
                    )
                    for p, k in keys.items()
                },
            )
        )
    return rows


def test_setting_up_ports_registers_what_py_trees_does(root: Any) -> None:
    from sass_bt.trees import build_tree, load_tree_file

    for name in ("sass.yaml", "sass-recharge.yaml"):
        doc = load_tree_file(root / "trees" / name)
        fast = _registrations(build_tree(doc, namespace="/fast"), "/fast")
        with ports.debug_blackboard():  # ports set up by py_trees' own setup_ports
            stock = _registrations(build_tree(doc, namespace="/stock"), "/stock")
        assert len(fast) > 10
        assert fast == stock


def test_a_leaf_sees_its_robot_only_after_setup() -> None:
    from sass_bt.behaviours.reflexes import Idle

    node = Idle(name="idle")
    with pytest.raises(RuntimeError, match=r"idle: tree\.setup\(robot=\.\.\.\) was not called"):
        _ = node.io
    robot = object()
    node.setup(robot=robot)
    assert node.io is robot
    node.setup()  # a later setup without a robot keeps the one it has
    assert node.io is robot
    assert Idle(name="other").__dict__.get("io") is None  # one robot per node, not per class


def test_a_fleet_is_built_as_one_tree_at_a_time_with_the_collector_paused(root: Any) -> None:
    import gc

    from sass_bt.trees import build_tree, build_trees, load_tree_file, tree_path

    doc = load_tree_file(root / "trees" / "sass.yaml")
    seen: list[bool] = []
    probe = ports.FastPortsMixin.setup_ports

    def watch(self: Any, *args: Any, **kwargs: Any) -> None:
        seen.append(gc.isenabled())
        probe(self, *args, **kwargs)

    def shape(node: Any, ns: str) -> list[Any]:
        return [
            (
                tree_path(n),
                type(n),
                n.status,
                {p: _norm(k, ns) for p, k in n._port_keys.items()},
            )
            if isinstance(n, ports.FastPortsMixin)
            else (tree_path(n), type(n), n.status, None)
            for n in node.iterate()
        ]

    mp = pytest.MonkeyPatch()
    mp.setattr(ports.FastPortsMixin, "setup_ports", watch)
    try:
        fleet = build_trees(doc, ["/f/robot_1", "/f/robot_2"])
    finally:
        mp.undo()
    assert seen and not any(seen)  # paused while building
    assert gc.isenabled()  # and running again after
    one = build_tree(doc, namespace="/g/robot_1")
    assert shape(fleet[0], "/f/robot_1") == shape(one, "/g/robot_1")
    assert shape(fleet[1], "/f/robot_2") == shape(one, "/g/robot_1")
    gc.disable()
    try:
        build_trees(doc, ["/h/robot_1"])
        assert not gc.isenabled()  # a caller's own pause is left alone
    finally:
        gc.enable()
