"""Expand a tree document into the instance tree every robot builds, and build py_trees trees.

Subtrees are expanded in place: a SubTree node gets the namespace ``<parent ns>/<its name>``,
and its remaps bind the subtree's ``{key}`` references to keys (or literals) of the parent;
every other key of the subtree lives in its own namespace. Literal ports become py_trees'
const placeholders, so ``PortsMixin.setup_ports`` converts and stores them itself.
"""

from __future__ import annotations

import dataclasses
import functools
import gc
import inspect
from collections.abc import Iterator, Sequence
from typing import Any

import py_trees
from py_trees.ports import CONST_PREFIX, DOT_REPLACEMENT, PortsMixin

from ..behaviours.ports import ROBOT_PORTS, robot_key
from .model import NodeSpec, TreeDocument, is_reference, node_types, reference_key

TREE_PATH = "sass_tree_path"
"""Attribute that :func:`build_tree` sets on every py_trees node: its stable instance path."""


# ------------------------------------------------------------------------------- expanding


@dataclasses.dataclass(frozen=True)
class Const:
    """A literal bound to a port (directly or through a SubTree remap)."""

    value: Any


Binding = str | Const
"""An absolute blackboard key, or a literal."""


@dataclasses.dataclass(frozen=True)
class Instance:
    """One node of the main tree with subtrees expanded, as every robot builds it.

    ``path`` is stable across runs (names from the main tree's name down, SubTree nodes
    included); ``bindings`` maps each port the file sets (for a SubTree: each remap) to
    the absolute key or literal it resolves to.
    """

    spec: NodeSpec
    path: str
    namespace: str
    bindings: dict[str, Binding]
    children: tuple[Instance, ...]
    scope: dict[str, Binding] = dataclasses.field(default_factory=dict)
    """The remaps of the subtree the node is in (what its scripts' keys resolve through)."""

    def iterate(self) -> Iterator[Instance]:
        yield self
        for child in self.children:
            yield from child.iterate()


def expand(doc: TreeDocument, *, namespace: str = "/", tree: str | None = None) -> Instance:
    """The instance tree of ``tree`` (default: main) with every key under ``namespace``."""
    name = tree or doc.main
    ns = namespace.rstrip("/")
    return _expand(doc.trees[name], doc, ns, {}, name)


def _resolve(value: Any, ns: str, table: dict[str, Binding]) -> Binding:
    if is_reference(value):
        key = reference_key(value)
        return table.get(key, f"{ns}/{key}")
    return Const(value)


def _expand(
    spec: NodeSpec, doc: TreeDocument, ns: str, table: dict[str, Binding], parent: str
) -> Instance:
    path = f"{parent}/{spec.name}"
    if spec.type == "SubTree":
        assert spec.tree is not None
        bindings = {k: _resolve(v, ns, table) for k, v in spec.remap.items()}
        root = _expand(doc.trees[spec.tree], doc, f"{ns}/{spec.name}", bindings, path)
        return Instance(spec, path, ns or "/", bindings, (root,))
    bindings = {port: _resolve(v, ns, table) for port, v in spec.ports.items()}
    children = tuple(_expand(c, doc, ns, table, path) for c in spec.children)
    return Instance(spec, path, ns or "/", bindings, children, table)


# ------------------------------------------------------------------------------- building


def const_placeholder(value: Any) -> str:
    """py_trees' encoding of a literal port value (``__const_0__DOT__5``)."""
    text = ("true" if value else "false") if isinstance(value, bool) else str(value)
    return CONST_PREFIX + text.replace(".", DOT_REPLACEMENT)


def build_tree(
    doc: TreeDocument, *, namespace: str = "/", tree: str | None = None
) -> py_trees.behaviour.Behaviour:
    """Instantiate ``tree`` (default: the main tree) with every key under ``namespace``
    (e.g. ``/robot_3``).

    Every node gets its instance path as attribute :data:`TREE_PATH`. A robot port
    (:data:`~sass_bt.behaviours.ports.ROBOT_PORTS`) the file leaves unbound is bound to
    the robot's own key under ``namespace``, where the world reads it.
    """
    from ..behaviours.lean import LEAN  # the lean twins of stock nodes, same statuses

    types = {name: LEAN.get(cls, cls) for name, cls in node_types().items()}
    return _build(expand(doc, namespace=namespace, tree=tree), types, namespace)


def build_trees(
    doc: TreeDocument, namespaces: Sequence[str], *, tree: str | None = None
) -> list[py_trees.behaviour.Behaviour]:
    """:func:`build_tree` once per namespace (a fleet: one robot each), with Python's cyclic
    garbage collector paused meanwhile.

    Building only allocates (nodes, Clients, key metadata, none of it garbage), yet every
    collection the allocations trigger walks the heap built so far: at a thousand robots
    the collector took more than half of the build. It runs again, as before, after.
    """
    paused = gc.isenabled()
    gc.disable()
    try:
        return [build_tree(doc, namespace=ns, tree=tree) for ns in namespaces]
    finally:
        if paused:
            gc.enable()


@functools.cache
def _accepts(cls: type) -> frozenset[str]:
    return frozenset(inspect.signature(cls).parameters)


def _build(inst: Instance, types: dict[str, type], robot_ns: str) -> py_trees.behaviour.Behaviour:
    spec = inst.spec
    if spec.type == "SubTree":
        return _build(inst.children[0], types, robot_ns)
    cls = types[spec.type]
    children = [_build(c, types, robot_ns) for c in inst.children]
    kwargs: dict[str, Any] = {"name": spec.name}
    params = dict(spec.params)
    if spec.type == "Parallel":
        policy = params.pop("policy", "SuccessOnAll")
        sync = params.pop("synchronise", True)
        kwargs["policy"] = (
            py_trees.common.ParallelPolicy.SuccessOnOne()
            if policy == "SuccessOnOne"
            else py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=sync)
        )
    kwargs.update(params)
    accepts = _accepts(cls)
    if "children" in accepts:
        kwargs["children"] = children
    elif "child" in accepts:
        kwargs["child"] = children[0]
    node = cls(**kwargs)
    if isinstance(node, PortsMixin):
        remaps = {
            port: const_placeholder(b.value) if isinstance(b, Const) else b
            for port, b in inst.bindings.items()
        }
        for port in ROBOT_PORTS.difference(remaps):
            if port in node.input_ports() or port in node.output_ports():
                remaps[port] = robot_key(robot_ns, port)
        node.setup_ports(port_remappings=remaps, subtree_namespace=inst.namespace)
    bind_scope = getattr(node, "bind_scope", None)
    if bind_scope is not None:  # scripts of BT.CPP's built-ins
        bind_scope(namespace=inst.namespace, table=inst.scope)
    setattr(node, TREE_PATH, inst.path)
    return node


def tree_path(node: py_trees.behaviour.Behaviour) -> str | None:
    """The instance path :func:`build_tree` gave ``node``, if it built it."""
    value = getattr(node, TREE_PATH, None)
    return value if isinstance(value, str) else None
