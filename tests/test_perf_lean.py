"""The lean composites and decorators tick exactly like the stock py_trees ones.

Random trees are built twice, once from stock classes and once from their lean twins, over
scripted leaves (each returns the status its script gives at the current tick). Both are
ticked side by side; after every tick every node's status, every composite's current child
and the order of every leaf's initialise/update/terminate calls must be the same.
"""

from __future__ import annotations

import typing
from typing import Any

import py_trees
from hypothesis import given, settings
from hypothesis import strategies as st

from sass_bt.behaviours import lean
from sass_bt.behaviours.needs import LEVELS, NeedsPriority
from sass_bt.behaviours.reflexes import RestartOnChange

S = py_trees.common.Status
STATUSES = [S.SUCCESS, S.FAILURE, S.RUNNING]
TICKS = 12


class Scripted(py_trees.behaviour.Behaviour):
    """Returns ``script[tick]``; logs its calls into the shared ``log``."""

    def __init__(self, name: str, script: list[S], clock: list[int], log: list[Any]) -> None:
        super().__init__(name=name)
        self.script, self.clock, self.log = script, clock, log

    def initialise(self) -> None:
        self.log.append((self.name, "init"))

    def update(self) -> S:
        self.log.append((self.name, "update"))
        return self.script[self.clock[0] % len(self.script)]

    def terminate(self, new_status: S) -> None:
        self.log.append((self.name, "terminate", new_status.name))


class UpdateOnly(py_trees.behaviour.Behaviour):
    """Overrides ``update`` alone: the lean tick skips py_trees' empty ``initialise`` and
    ``terminate``; its log shows each update and its status as a parent sees it."""

    def __init__(self, name: str, script: list[S], clock: list[int], log: list[Any]) -> None:
        super().__init__(name=name)
        self.script, self.clock, self.log = script, clock, log

    def update(self) -> S:
        self.log.append((self.name, "update", self.status.name))
        return self.script[self.clock[0] % len(self.script)]


class InitialiseOnly(UpdateOnly):
    def initialise(self) -> None:
        self.log.append((self.name, "init", self.status.name))


class TerminateOnly(UpdateOnly):
    def terminate(self, new_status: S) -> None:
        self.log.append((self.name, "terminate", self.status.name, new_status.name))


class OwnStop(Scripted):
    """Overrides ``stop`` (py_trees advises against it; some nodes do)."""

    def stop(self, new_status: S = S.INVALID) -> None:
        self.log.append((self.name, "stop", self.status.name, new_status.name))
        super().stop(new_status)


LEAVES: dict[str, type] = {
    "leaf": Scripted,
    "update_only": UpdateOnly,
    "initialise_only": InitialiseOnly,
    "terminate_only": TerminateOnly,
    "own_stop": OwnStop,
}

# A tree shape: (leaf kind, script, []) | (kind, params, children)
scripts = st.lists(st.sampled_from(STATUSES), min_size=1, max_size=TICKS)
leaf = st.tuples(st.sampled_from(sorted(LEAVES)), scripts, st.just([]))


def _extend(children: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    kids = st.lists(children, min_size=1, max_size=4)
    one = st.lists(children, min_size=1, max_size=1)
    return st.one_of(
        st.tuples(st.sampled_from(["Sequence", "Selector"]), st.booleans(), kids),
        st.tuples(st.just("Retry"), st.integers(1, 4), one),
        st.tuples(st.sampled_from(["SuccessIsRunning", "RestartOnChange"]), st.none(), one),
        st.tuples(st.just("NeedsPriority"), st.none(), st.lists(children, min_size=5, max_size=5)),
    )


shapes = st.recursive(leaf, _extend, max_leaves=12)


def build(shape: Any, *, lean_nodes: bool, clock: list[int], log: list[Any], ns: str) -> Any:
    counter = [0]

    def make(node: Any) -> py_trees.behaviour.Behaviour:
        counter[0] += 1
        name = f"n{counter[0]}"
        kind, param, children = node
        if kind in LEAVES:
            return typing.cast(py_trees.behaviour.Behaviour, LEAVES[kind](name, param, clock, log))
        kids = [make(c) for c in children]
        pick: Any = (lambda cls: lean.LEAN.get(cls, cls)) if lean_nodes else (lambda cls: cls)
        if kind in ("Sequence", "Selector"):
            return typing.cast(Any, pick(getattr(py_trees.composites, kind)))(
                name, memory=param, children=kids
            )
        if kind == "Retry":
            return pick(py_trees.decorators.Retry)(name, kids[0], param)
        if kind == "SuccessIsRunning":
            return pick(py_trees.decorators.SuccessIsRunning)(name, kids[0])
        if kind == "RestartOnChange":
            node_ = pick(RestartOnChange)(name, child=kids[0])
            node_.setup_ports(port_remappings={"epoch": f"{ns}/epoch"}, subtree_namespace=ns)
            return node_
        node_ = pick(NeedsPriority)(name, children=kids)
        node_.setup_ports(
            port_remappings={f"{lv}_met": f"{ns}/{lv}" for lv in LEVELS[:-1]}
            | {"active_need": f"{ns}/{name}/active"},
            subtree_namespace=ns,
        )
        return node_

    return make(shape)


def snapshot(root: py_trees.behaviour.Behaviour) -> list[Any]:
    rows = []
    for node in root.iterate():
        child = getattr(node, "current_child", None)
        rows.append((node.name, node.status.name, child.name if child is not None else None))
    return rows


@settings(max_examples=300, deadline=None)
@given(
    shape=shapes,
    needs=st.lists(st.lists(st.booleans(), min_size=4, max_size=4), min_size=TICKS, max_size=TICKS),
    epochs=st.lists(st.integers(0, 2), min_size=TICKS, max_size=TICKS),
    once=st.lists(st.booleans(), min_size=TICKS, max_size=TICKS),
)
def test_lean_ticks_like_stock(
    shape: Any, needs: list[list[bool]], epochs: list[int], once: list[bool]
) -> None:
    storage = py_trees.blackboard.Blackboard.storage
    clock = [0]
    logs: dict[str, list[Any]] = {"stock": [], "lean": []}
    roots = {
        kind: build(shape, lean_nodes=kind == "lean", clock=clock, log=logs[kind], ns=f"/{kind}")
        for kind in logs
    }
    for t in range(TICKS):
        clock[0] = t
        for kind in logs:
            for lv, met in zip(LEVELS[:-1], needs[t], strict=True):
                storage[f"/{kind}/{lv}"] = met
            storage[f"/{kind}/epoch"] = epochs[t]
        # tick_once (the simulator's path) or the tick() generator, alike for both trees
        for root in roots.values():
            if once[t]:
                root.tick_once()
            else:
                for _ in root.tick():
                    pass
        assert snapshot(roots["lean"]) == snapshot(roots["stock"]), f"tick {t}"
        assert logs["lean"] == logs["stock"], f"tick {t}"
    # Stopping from outside (a preempting parent) also stops the same nodes.
    for root in roots.values():
        root.stop(S.INVALID)
    assert snapshot(roots["lean"]) == snapshot(roots["stock"])
    assert logs["lean"] == logs["stock"]


def test_lean_classes_keep_stock_names_and_types() -> None:
    for stock, twin in lean.LEAN.items():
        assert issubclass(twin, stock)
        assert twin.__name__ == stock.__name__
    # The lean twins are not node types of their own.
    registry = py_trees.ports.get_ports_registry()
    assert registry["NeedsPriority"] is NeedsPriority
    assert registry["RestartOnChange"] is RestartOnChange


def test_tree_builder_uses_lean_twins(root: Any) -> None:
    from sass_bt.trees import build_tree, load_tree_file

    tree = build_tree(load_tree_file(root / "trees" / "sass.yaml"), namespace="/r")
    kinds = {type(n) for n in tree.iterate()}
    assert lean.Sequence in kinds and lean.NeedsPriority in kinds and lean.Retry in kinds
    assert not kinds & set(lean.LEAN)
