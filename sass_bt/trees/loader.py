"""Load a YAML tree file, validate it completely, and build py_trees trees from it.

Every error is found at load time, never at the first tick, and names the file, the line
and the node path. See ``docs/trees.md`` for the format.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
from pathlib import Path
from typing import Any

import py_trees
from py_trees.ports import CONST_PREFIX, DOT_REPLACEMENT, PortInformation, PortsMixin

from ..errors import TreeError, did_you_mean
from ..yamlio import Located, line_of, load_yaml

FORMAT_VERSION = 1
_REF = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_/]*)\}$")
_NODE_FIELDS = {"type", "name", "ports", "params", "children", "tree", "remap", "description"}


def node_types() -> dict[str, type]:
    """Every node type a tree may name: ports-enabled classes and py_trees control nodes."""
    from .. import behaviours

    table: dict[str, type] = dict(behaviours.CONTROL_NODES)
    for tag, cls in py_trees.ports.get_ports_registry().items():
        if cls.__module__.startswith("sass_bt") or tag not in table:
            table[tag] = cls
    return table


def is_reference(value: Any) -> bool:
    return isinstance(value, str) and _REF.match(value) is not None


@dataclasses.dataclass(frozen=True)
class NodeSpec:
    type: str
    name: str
    path: str
    line: int | None
    ports: dict[str, Any] = dataclasses.field(default_factory=dict)
    params: dict[str, Any] = dataclasses.field(default_factory=dict)
    children: tuple[NodeSpec, ...] = ()
    tree: str | None = None
    remap: dict[str, str] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class TreeDocument:
    path: str
    main: str
    trees: dict[str, NodeSpec]
    ports: dict[str, dict[str, str]]


_CONTROL_PARAMS: dict[str, dict[str, type]] = {
    "Sequence": {"memory": bool},
    "Selector": {"memory": bool},
    "Parallel": {"policy": str, "synchronise": bool},
    "Retry": {"num_failures": int},
    "Repeat": {"num_success": int},
}
_DECORATORS = {
    "Retry",
    "Repeat",
    "Inverter",
    "SuccessIsRunning",
    "FailureIsSuccess",
    "FailureIsRunning",
    "RunningIsFailure",
    "RestartOnChange",
}


class _Fail:
    """Builds a :class:`TreeError` that names file, line and node path."""

    def __init__(self, path: str, lines: Located) -> None:
        self.path = path
        self.lines = lines

    def line(self, where: tuple[str | int, ...]) -> int | None:
        return line_of(self.lines, where)

    def __call__(
        self, where: tuple[str | int, ...], place: str | None, problem: str, fix: str | None = None
    ) -> TreeError:
        return TreeError(problem, file=self.path, line=self.line(where), place=place, fix=fix)


def load_tree_file(path: str | Path) -> TreeDocument:
    """Parse and validate a tree file; raise :class:`TreeError` on the first problem."""
    from ..errors import SassError

    try:
        data, lines = load_yaml(path)
    except SassError as exc:
        raise TreeError(exc.problem, file=exc.file, line=exc.line, fix=exc.fix) from None
    return parse_tree_document(data, lines=lines, path=str(path))


def parse_tree_document(data: Any, *, lines: Located, path: str) -> TreeDocument:
    fail = _Fail(path, lines)

    if not isinstance(data, dict):
        raise fail(
            (),
            None,
            "a tree file is a mapping with 'format', 'main' and 'trees'",
            "see trees/sass.yaml",
        )
    for key in data:
        if key not in {"format", "main", "trees", "description"}:
            raise fail(
                (key,),
                None,
                f"unknown field '{key}'",
                did_you_mean(str(key), ["format", "main", "trees", "description"]),
            )
    if data.get("format") != FORMAT_VERSION:
        raise fail(
            ("format",),
            None,
            f"format {data.get('format')!r} is not supported",
            f"write 'format: {FORMAT_VERSION}'",
        )
    trees_raw = data.get("trees")
    if not isinstance(trees_raw, dict) or not trees_raw:
        raise fail(("trees",), None, "no trees", "add 'trees:' with at least one named tree")
    main = data.get("main", next(iter(trees_raw)))
    if main not in trees_raw:
        raise fail(
            ("main",),
            None,
            f"main tree '{main}' is not defined",
            did_you_mean(str(main), trees_raw),
        )
    types = node_types()
    trees: dict[str, NodeSpec] = {}
    ports: dict[str, dict[str, str]] = {}
    for tname, body in trees_raw.items():
        where: tuple[str | int, ...] = ("trees", tname)
        if not isinstance(body, dict) or "root" not in body:
            raise fail(where, tname, "a tree needs a 'root' node", "add 'root: {type: ...}'")
        extra = set(body) - {"root", "ports", "description"}
        if extra:
            key = sorted(extra)[0]
            raise fail(
                (*where, key),
                tname,
                f"unknown field '{key}'",
                did_you_mean(key, ["root", "ports", "description"]),
            )
        tports = body.get("ports") or {}
        if not isinstance(tports, dict):
            raise fail((*where, "ports"), tname, "ports must map names to descriptions")
        ports[tname] = {str(k): str(v) for k, v in tports.items()}
        trees[tname] = _parse_node(body["root"], (*where, "root"), tname, types, fail)
    doc = TreeDocument(path=path, main=main, trees=trees, ports=ports)
    _check_subtrees(doc, fail)
    return doc


def _parse_node(
    raw: Any, where: tuple[str | int, ...], parent: str, types: dict[str, type], fail: Any
) -> NodeSpec:
    if not isinstance(raw, dict):
        raise fail(
            where,
            parent,
            f"a node is a mapping, got {raw!r}",
            "write '{type: Sequence, children: [...]}'",
        )
    for key in raw:
        if key not in _NODE_FIELDS:
            raise fail(
                (*where, key),
                parent,
                f"unknown field '{key}'",
                did_you_mean(str(key), _NODE_FIELDS),
            )
    ntype = raw.get("type")
    if not isinstance(ntype, str):
        raise fail(where, parent, "node without a 'type'", "add 'type: <NodeType>'")
    name = str(raw.get("name", ntype))
    path = f"{parent}/{name}"
    line = fail.line(where)
    if ntype == "SubTree":
        tree = raw.get("tree")
        if not isinstance(tree, str):
            raise fail(where, path, "a SubTree needs 'tree: <TreeName>'")
        remap = raw.get("remap") or {}
        if not isinstance(remap, dict):
            raise fail((*where, "remap"), path, "remap maps subtree keys to '{parent_key}'")
        for k, v in remap.items():
            if not is_reference(v) and not isinstance(v, (int, float, bool, str)):
                raise fail(
                    (*where, "remap", k),
                    path,
                    f"remap value {v!r} is not a key or a literal",
                    "write '{key}' or a number/string",
                )
        return NodeSpec(
            type=ntype,
            name=name,
            path=path,
            line=line,
            tree=tree,
            remap={str(k): v for k, v in remap.items()},
        )
    if ntype not in types:
        raise fail(
            (*where, "type"),
            path,
            f"unknown node type '{ntype}'",
            did_you_mean(ntype, [*types, "SubTree"]),
        )
    cls = types[ntype]
    ports = raw.get("ports") or {}
    params = raw.get("params") or {}
    if not isinstance(ports, dict):
        raise fail((*where, "ports"), path, "ports must be a mapping")
    if not isinstance(params, dict):
        raise fail((*where, "params"), path, "params must be a mapping")
    if isinstance(cls, type) and issubclass(cls, PortsMixin):
        declared: dict[str, PortInformation] = {**cls.INPUT_PORTS, **cls.OUTPUT_PORTS}
        for port, value in ports.items():
            if port not in declared:
                raise fail(
                    (*where, "ports", port),
                    path,
                    f"unknown port '{port}'",
                    did_you_mean(str(port), declared),
                )
            if port in cls.OUTPUT_PORTS and not is_reference(value):
                raise fail(
                    (*where, "ports", port),
                    path,
                    f"output port '{port}' must name a blackboard key, got {value!r}",
                    "write '{key}'",
                )
            if not is_reference(value):
                _check_literal(value, declared[port], (*where, "ports", port), path, fail)
        for port, info in cls.INPUT_PORTS.items():
            if info.required and not info.has_default and port not in ports:
                raise fail(
                    where,
                    path,
                    f"missing required port '{port}'",
                    f"add 'ports: {{{port}: \"{{key}}\"}}' ({info.description})",
                )
    elif ports:
        raise fail((*where, "ports"), path, f"'{ntype}' has no ports")
    allowed = _CONTROL_PARAMS.get(ntype, {})
    if not allowed and not (isinstance(cls, type) and issubclass(cls, PortsMixin)):
        allowed = {}
    for key, value in params.items():
        if key not in allowed:
            raise fail(
                (*where, "params", key),
                path,
                f"unknown parameter '{key}'",
                did_you_mean(str(key), allowed) if allowed else f"'{ntype}' takes none",
            )
        if not isinstance(value, allowed[key]) or (allowed[key] is int and isinstance(value, bool)):
            raise fail(
                (*where, "params", key),
                path,
                f"parameter '{key}' must be {allowed[key].__name__}, got {value!r}",
            )
    raw_children = raw.get("children") or []
    if not isinstance(raw_children, list):
        raise fail((*where, "children"), path, "children must be a list")
    children = tuple(
        _parse_node(c, (*where, "children", i), path, types, fail)
        for i, c in enumerate(raw_children)
    )
    is_composite = isinstance(cls, type) and issubclass(cls, py_trees.composites.Composite)
    if ntype in _DECORATORS and len(children) != 1:
        raise fail(where, path, f"decorator '{ntype}' takes exactly one child, has {len(children)}")
    if not is_composite and ntype not in _DECORATORS and children:
        raise fail((*where, "children"), path, f"'{ntype}' is a leaf and takes no children")
    if is_composite and not children:
        raise fail(where, path, f"composite '{ntype}' has no children", "add 'children:'")
    if ntype == "Retry" and "num_failures" not in params:
        raise fail(where, path, "Retry needs 'params: {num_failures: N}'")
    if ntype == "Repeat" and "num_success" not in params:
        raise fail(where, path, "Repeat needs 'params: {num_success: N}'")
    names = [c.name for c in children]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise fail(
            (*where, "children"),
            path,
            f"two children named '{sorted(dup)[0]}'",
            "give siblings distinct names",
        )
    return NodeSpec(
        type=ntype,
        name=name,
        path=path,
        line=line,
        ports=dict(ports),
        params=dict(params),
        children=children,
    )


def _check_literal(
    value: Any, info: PortInformation, where: tuple[str | int, ...], path: str, fail: Any
) -> None:
    want = info.data_type
    ok = True
    if want is bool:
        ok = isinstance(value, bool)
    elif want is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif want is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    elif want is str:
        ok = isinstance(value, str)
    elif want in (tuple, object):
        ok = False
    if not ok:
        name = getattr(want, "__name__", str(want))
        raise fail(
            where,
            path,
            f"port expects {name}, got literal {value!r}",
            "write a literal of that type or a blackboard key '{key}'",
        )


def _check_subtrees(doc: TreeDocument, fail: Any) -> None:
    def visit(node: NodeSpec, stack: tuple[str, ...], where: tuple[str | int, ...]) -> None:
        if node.type == "SubTree":
            assert node.tree is not None
            if node.tree not in doc.trees:
                raise fail(
                    where,
                    node.path,
                    f"unknown subtree '{node.tree}'",
                    did_you_mean(node.tree, doc.trees),
                )
            if node.tree in stack:
                chain = " -> ".join((*stack, node.tree))
                raise fail(
                    where, node.path, f"recursive subtree: {chain}", "a tree may not contain itself"
                )
            declared = doc.ports.get(node.tree, {})
            for key in node.remap:
                if declared and key not in declared:
                    raise fail(
                        (*where, "remap", key),
                        node.path,
                        f"subtree '{node.tree}' has no port '{key}'",
                        did_you_mean(key, declared),
                    )
            visit(doc.trees[node.tree], (*stack, node.tree), ("trees", node.tree, "root"))
            return
        for i, child in enumerate(node.children):
            visit(child, stack, (*where, "children", i))

    visit(doc.trees[doc.main], (doc.main,), ("trees", doc.main, "root"))


# ------------------------------------------------------------------------------- building


def _const(value: Any) -> str:
    text = ("true" if value else "false") if isinstance(value, bool) else str(value)
    return CONST_PREFIX + text.replace(".", DOT_REPLACEMENT)


def build_tree(doc: TreeDocument, *, namespace: str = "/") -> py_trees.behaviour.Behaviour:
    """Instantiate the main tree with every key under ``namespace`` (e.g. ``/robot_3``)."""
    types = node_types()
    return _build(doc.trees[doc.main], doc, types, namespace.rstrip("/") or "", {})


def _resolve(value: Any, ns: str, table: dict[str, Any]) -> str:
    """A port value to an absolute key (references) or a const placeholder (literals)."""
    if is_reference(value):
        m = _REF.match(value)
        assert m is not None
        key = m.group(1)
        if key in table:
            return str(table[key])
        return f"{ns}/{key}"
    return _const(value)


def _build(
    spec: NodeSpec, doc: TreeDocument, types: dict[str, type], ns: str, table: dict[str, Any]
) -> py_trees.behaviour.Behaviour:
    if spec.type == "SubTree":
        assert spec.tree is not None
        sub_ns = f"{ns}/{spec.name}"
        sub_table = {k: _resolve(v, ns, table) for k, v in spec.remap.items()}
        return _build(doc.trees[spec.tree], doc, types, sub_ns, sub_table)
    cls = types[spec.type]
    children = [_build(c, doc, types, ns, table) for c in spec.children]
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
    sig = inspect.signature(cls)
    if "children" in sig.parameters:
        kwargs["children"] = children
    elif "child" in sig.parameters:
        kwargs["child"] = children[0]
    node = cls(**kwargs)
    if isinstance(node, PortsMixin):
        remaps = {port: _resolve(v, ns, table) for port, v in spec.ports.items()}
        node.setup_ports(port_remappings=remaps, subtree_namespace=ns or "/")
    return node
