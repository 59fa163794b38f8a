"""Load a YAML tree file and validate it completely, at load time.

Every error is found at load time, never at the first tick, and names the file, the line
and the node path (``Tree/root/child``). :func:`check_tree_file` collects every error of a
file; :func:`load_tree_file` raises the first. See ``docs/trees.md`` for the format.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

import yaml
from py_trees.ports import PortInformation

from .. import limits
from ..behaviours.needs import LEVELS
from ..errors import SassError, TreeError, closest, did_you_mean
from ..yamlio import Located, line_of, load_yaml
from .build import build_tree, expand, tree_path
from .model import (
    CONTROL_PARAMS,
    FORMAT_VERSION,
    PARALLEL_POLICIES,
    REQUIRED_PARAMS,
    TREE_PORT,
    NodeSpec,
    TreeDocument,
    children_problem,
    is_composite,
    is_decorator,
    is_ports_class,
    is_reference,
    node_types,
    param_problem,
    planner_kind,
    script_keys,
    unknown_type_fix,
)

__all__ = [
    "NodeSpec",
    "TreeDocument",
    "build_tree",
    "check_tree_document",
    "check_tree_file",
    "expand",
    "load_tree_file",
    "node_types",
    "parse_tree_document",
    "tree_path",
]

_DOC_FIELDS = ("format", "include", "main", "description", "trees")
_TREE_FIELDS = ("root", "ports", "description")
_NODE_FIELDS = ("type", "name", "description", "ports", "params", "children")
_SUBTREE_FIELDS = ("type", "name", "description", "tree", "remap")
_LITERAL_TYPES = (bool, int, float, str)


# ------------------------------------------------------------------------------ errors


class _Checker:
    """Collects :class:`TreeError` s that name file, line and node path."""

    def __init__(self, path: str, lines: Located) -> None:
        self.path = path
        self.lines = lines
        self.errors: list[TreeError] = []

    def line(self, where: tuple[str | int, ...]) -> int | None:
        return line_of(self.lines, where)

    def node_line(self, where: tuple[str | int, ...]) -> int | None:
        """A node's own line: that of its ``type:`` key, else where its mapping starts."""
        for key in ("type", "name"):
            if (*where, key) in self.lines:
                return self.lines[(*where, key)]
        return self.line(where)

    def error(
        self,
        where: tuple[str | int, ...] | None,
        place: str | None,
        problem: str,
        fix: str | None = None,
        *,
        line: int | None = None,
    ) -> None:
        if line is None and where is not None:
            line = self.line(where)
        self.errors.append(TreeError(problem, file=self.path, line=line, place=place, fix=fix))


def suggest(name: str, known: Iterable[str], *, catalogue: str | None = None) -> str:
    """A did-you-mean; lists the known names when they are few, else points at a catalogue."""
    known = sorted(set(known))
    if catalogue is None or len(known) <= 12:
        return did_you_mean(name, known)
    close = closest(name, known)
    head = f"did you mean '{close}'? " if close else ""
    return f"{head}see '{catalogue}' for the known ones"


# ------------------------------------------------------------------------------ loading


def load_tree_file(path: str | Path) -> TreeDocument:
    """Parse and validate a tree file; raise :class:`TreeError` on the first problem."""
    doc, errors = check_tree_file(path)
    if errors:
        raise errors[0]
    assert doc is not None
    return doc


def check_tree_file(
    path: str | Path, *, _including: tuple[str, ...] = ()
) -> tuple[TreeDocument | None, list[TreeError]]:
    """Parse and validate a tree file; return the document (if valid) and every error."""
    if Path(path).suffix.lower() == ".xml" and not _including:  # BehaviorTree.CPP XML
        return check_xml_file(path)
    try:
        data, lines = load_yaml(path)
    except UnicodeDecodeError:
        return None, [
            TreeError("not a UTF-8 text file", file=str(path), fix="give a YAML tree file")
        ]
    except SassError as exc:
        place, problem = None, exc.problem
        if exc.line is not None and problem.startswith("YAML syntax error"):
            try:
                text = Path(path).read_text(encoding="utf-8")
            except OSError:
                text = ""
            place = _place_at_line(text, exc.line)
            problem += _syntax_context(text)
        return None, [
            TreeError(problem, file=exc.file or str(path), line=exc.line, place=place, fix=exc.fix)
        ]
    return check_tree_document(data, lines=lines, path=str(path), _including=_including)


def parse_tree_document(data: Any, *, lines: Located, path: str) -> TreeDocument:
    """Validate already-parsed data (YAML or converted XML); raise the first error."""
    doc, errors = check_tree_document(data, lines=lines, path=path)
    if errors:
        raise errors[0]
    assert doc is not None
    return doc


def check_tree_document(
    data: Any, *, lines: Located, path: str, _including: tuple[str, ...] = ()
) -> tuple[TreeDocument | None, list[TreeError]]:
    chk = _Checker(path, lines)
    doc = _parse_document(data, chk, _including)
    errors = sorted(chk.errors, key=lambda e: e.line or 0)
    return (doc if not errors else None), errors


def _parse_document(data: Any, chk: _Checker, including: tuple[str, ...]) -> TreeDocument | None:
    if not isinstance(data, dict):
        chk.error(
            (),
            None,
            "a tree file is a mapping with 'format', 'main' and 'trees'",
            "see trees/sass.yaml",
        )
        return None
    for key in data:
        if key not in _DOC_FIELDS:
            chk.error((key,), None, f"unknown field '{key}'", did_you_mean(str(key), _DOC_FIELDS))
    if "format" not in data:
        chk.error((), None, "missing 'format'", f"start the file with 'format: {FORMAT_VERSION}'")
    elif data["format"] != FORMAT_VERSION:
        chk.error(
            ("format",),
            None,
            f"format {data['format']!r} is not supported",
            f"write 'format: {FORMAT_VERSION}'",
        )
    base = _includes(data, chk, including)
    trees_raw = data.get("trees")
    if trees_raw is None and "include" in data:
        if base is None:
            return None  # the include failed, and said why
        trees_raw = {}
    if not isinstance(trees_raw, dict) or (not trees_raw and base is None):
        chk.error(("trees",), None, "no trees", "add 'trees:' with at least one named tree")
        return None
    inherited = list(base.trees) if base else []
    known = [*inherited, *[str(t) for t in trees_raw if str(t) not in inherited]]
    main = data.get("main", base.main if base else next(iter(trees_raw)))
    if main not in known:
        chk.error(
            ("main",),
            None,
            f"main tree '{main}' is not defined",
            did_you_mean(str(main), known),
        )
    description = data.get("description", "")
    if not isinstance(description, str):
        chk.error(("description",), None, "description must be text")
        description = ""

    # Pass 1: every tree's declared ports, so SubTree remaps can be checked in pass 2.
    declared: dict[str, dict[str, str]] = dict(base.ports) if base else {}
    descriptions: dict[str, str] = dict(base.tree_descriptions) if base else {}
    bodies: dict[str, dict[str, Any]] = {}
    for tname, body in trees_raw.items():
        where: tuple[str | int, ...] = ("trees", tname)
        tname = str(tname)
        if "/" in tname or not tname:
            chk.error(where, tname, f"tree name {tname!r} may not be empty or contain '/'")
        if not isinstance(body, dict) or "root" not in body:
            chk.error(where, tname, "a tree needs a 'root' node", "add 'root: {type: ...}'")
            continue
        for key in body:
            if key not in _TREE_FIELDS:
                chk.error(
                    (*where, key),
                    tname,
                    f"unknown field '{key}'",
                    did_you_mean(str(key), _TREE_FIELDS),
                )
        tports = body.get("ports") or {}
        if not isinstance(tports, dict):
            chk.error((*where, "ports"), tname, "a tree's ports map names to 'in: description'")
            tports = {}
        ports: dict[str, str] = {}
        for pname, text in tports.items():
            if not isinstance(text, str) or not TREE_PORT.match(text):
                chk.error(
                    (*where, "ports", pname),
                    tname,
                    f"tree port '{pname}' must be written 'in: ...', 'out: ...' or 'inout: ...'",
                    f"e.g. '{pname}: \"in: what it carries\"'",
                )
                continue
            ports[str(pname)] = text
        declared[tname] = ports
        tdesc = body.get("description", "")
        descriptions[tname] = tdesc if isinstance(tdesc, str) else ""
        bodies[tname] = body

    # Pass 2: the nodes.
    ctx = _Context(chk=chk, types=node_types(), declared=declared, known_trees=set(known))
    trees: dict[str, NodeSpec] = dict(base.trees) if base else {}
    for tname, body in bodies.items():
        spec = ctx.parse_node(body["root"], ("trees", tname, "root"), tname)
        if spec is not None:
            trees[tname] = spec
    if base is not None:
        _recheck_included(base, bodies, declared, chk)
    doc = TreeDocument(
        path=chk.path,
        main=str(main),
        trees={t: trees[t] for t in known if t in trees},
        ports={t: declared.get(t, {}) for t in known},
        description=description or (base.description if base else ""),
        tree_descriptions={k: v for k, v in descriptions.items() if v},
        sources=_sources(base, set(bodies)),
    )
    _check_recursion(doc, chk, local=set(bodies))
    if not chk.errors:
        _check_size(doc, chk)
    if not chk.errors:
        _check_keys(doc, chk)
    return doc


def _sources(base: TreeDocument | None, replaced: set[str]) -> dict[str, str]:
    if base is None:
        return {}
    return {t: base.source(t) for t in base.trees if t not in replaced}


def _includes(
    data: dict[str, Any], chk: _Checker, including: tuple[str, ...]
) -> TreeDocument | None:
    """The trees of the files named by ``include``, merged in order (later ones win)."""
    raw = data.get("include")
    if raw is None:
        return None
    names = [raw] if isinstance(raw, str) else raw
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        chk.error(("include",), None, "include names a tree file or a list of them")
        return None
    here = Path(chk.path).resolve()
    merged: TreeDocument | None = None
    for i, name in enumerate(names):
        where: tuple[str | int, ...] = ("include", i) if isinstance(raw, list) else ("include",)
        target = (here.parent / name).resolve()
        if str(target) in (*including, str(here)):
            chain = " -> ".join(Path(p).name for p in (*including, str(here), str(target)))
            chk.error(where, None, f"include cycle: {chain}", "a file may not include itself")
            continue
        if not target.is_file():
            chk.error(where, None, f"included file '{name}' not found", f"looked for {target}")
            continue
        shown = str(Path(chk.path).parent / name)
        doc, errors = check_tree_file(shown, _including=(*including, str(here)))
        if errors:
            chk.errors.extend(errors)
            continue
        assert doc is not None
        if merged is None:
            merged = dataclasses.replace(doc, sources={t: doc.source(t) for t in doc.trees})
        else:
            merged = dataclasses.replace(
                merged,
                main=doc.main,
                trees={**merged.trees, **doc.trees},
                ports={**merged.ports, **doc.ports},
                tree_descriptions={**merged.tree_descriptions, **doc.tree_descriptions},
                description=doc.description or merged.description,
                sources={
                    **{t: merged.source(t) for t in merged.trees},
                    **{t: doc.source(t) for t in doc.trees},
                },
            )
    return merged


def _recheck_included(
    base: TreeDocument,
    bodies: dict[str, dict[str, Any]],
    declared: dict[str, dict[str, str]],
    chk: _Checker,
) -> None:
    """An included tree's SubTree nodes against the ports of the trees this file replaces."""
    for tname, root in base.trees.items():
        if tname in bodies:
            continue
        for node in _subtree_nodes(root):
            if node.tree not in bodies:
                continue
            problems = _remap_problems(node, declared.get(node.tree or "", {}))
            for problem, fix in problems:
                chk.error(
                    ("trees", node.tree or ""),
                    node.path,
                    f"{problem} (in {base.path}, line {node.line})",
                    fix,
                )


@dataclasses.dataclass
class _Context:
    chk: _Checker
    types: dict[str, type]
    declared: dict[str, dict[str, str]]
    known_trees: set[str]
    planners: dict[str, set[str]] = dataclasses.field(default_factory=dict)

    def parse_node(self, raw: Any, where: tuple[str | int, ...], parent: str) -> NodeSpec | None:
        chk = self.chk
        if not isinstance(raw, dict):
            chk.error(
                where,
                parent,
                f"a node is a mapping, got {raw!r}",
                "write '{type: Sequence, name: ..., params: {memory: true}, children: [...]}'",
            )
            return None
        ntype = raw.get("type")
        if not isinstance(ntype, str):
            chk.error(where, parent, "node without a 'type'", "add 'type: <NodeType>'")
            return None
        raw_name = raw.get("name", ntype)
        name = str(raw_name)
        path = f"{parent}/{name}"
        line = chk.node_line(where)
        if not isinstance(raw_name, (str, int)) or not name or "/" in name:
            chk.error((*where, "name"), path, f"node name {raw_name!r} must be text without '/'")
        description = raw.get("description", "")
        if not isinstance(description, str):
            chk.error((*where, "description"), path, "description must be text")
            description = ""
        fields = _SUBTREE_FIELDS if ntype == "SubTree" else _NODE_FIELDS
        for key in raw:
            if key not in fields:
                fix = did_you_mean(str(key), fields)
                if key in ("tree", "remap"):
                    fix = "'tree' and 'remap' belong to SubTree nodes"
                elif key in ("ports", "params", "children") and ntype == "SubTree":
                    fix = "a SubTree takes 'tree' and 'remap: {subtree_port: \"{key}\"}'"
                chk.error((*where, key), path, f"unknown field '{key}'", fix)
        if ntype == "SubTree":
            return self._subtree(raw, where, name, path, line, description)
        return self._node(raw, where, ntype, name, path, line, description)

    # ----------------------------------------------------------------------- SubTree

    def _subtree(
        self,
        raw: dict[str, Any],
        where: tuple[str | int, ...],
        name: str,
        path: str,
        line: int | None,
        description: str,
    ) -> NodeSpec:
        chk = self.chk
        tree = raw.get("tree")
        if not isinstance(tree, str):
            chk.error(where, path, "a SubTree needs 'tree: <TreeName>'", line=line)
            tree = ""
        elif tree not in self.known_trees:
            chk.error(
                (*where, "tree"),
                path,
                f"unknown subtree '{tree}'",
                did_you_mean(tree, [str(t) for t in self.known_trees]),
            )
        remap = raw.get("remap") or {}
        if not isinstance(remap, dict):
            chk.error((*where, "remap"), path, "remap maps subtree ports to '{parent_key}'")
            remap = {}
        for key, value in remap.items():
            if not is_reference(value) and not isinstance(value, _LITERAL_TYPES):
                chk.error(
                    (*where, "remap", key),
                    path,
                    f"remap value {value!r} of '{key}' is neither a key nor a literal",
                    "write '{key}' or a number, a boolean or a string",
                )
        spec = NodeSpec(
            type="SubTree",
            name=name,
            path=path,
            line=line,
            tree=tree,
            remap={str(k): v for k, v in remap.items()},
            description=description,
        )
        for (problem, fix), key in zip(
            *_remap_problems_at(spec, self.declared.get(tree, {})), strict=True
        ):
            if key is None:
                chk.error(
                    (*where, "remap") if "remap" in raw else where,
                    path,
                    problem,
                    fix,
                    line=None if "remap" in raw else line,
                )
            else:
                chk.error((*where, "remap", key), path, problem, fix)
        return spec

    # ----------------------------------------------------------------------- nodes

    def _node(
        self,
        raw: dict[str, Any],
        where: tuple[str | int, ...],
        ntype: str,
        name: str,
        path: str,
        line: int | None,
        description: str,
    ) -> NodeSpec:
        chk = self.chk
        cls = self.types.get(ntype)
        if cls is None:
            chk.error(
                (*where, "type"),
                path,
                f"unknown node type '{ntype}'",
                unknown_type_fix(ntype)
                or suggest(ntype, [*self.types, "SubTree"], catalogue="sass nodes"),
            )
        ports = raw.get("ports") or {}
        params = raw.get("params") or {}
        if not isinstance(ports, dict):
            chk.error((*where, "ports"), path, "ports must be a mapping")
            ports = {}
        if not isinstance(params, dict):
            chk.error((*where, "params"), path, "params must be a mapping")
            params = {}
        if cls is not None:
            if is_ports_class(cls):
                self._check_ports(cls, ntype, ports, where, path, line)
            elif ports:
                chk.error(
                    (*where, "ports"),
                    path,
                    f"'{ntype}' has no ports",
                    "its settings go in 'params'" if ntype in CONTROL_PARAMS else None,
                )
            self._check_params(ntype, params, where, path, line)

        raw_children = raw.get("children") or []
        if not isinstance(raw_children, list):
            chk.error((*where, "children"), path, "children must be a list")
            raw_children = []
        children: list[NodeSpec] = []
        seen: dict[str, int | None] = {}
        for i, c in enumerate(raw_children):
            child = self.parse_node(c, (*where, "children", i), path)
            if child is None:
                continue
            if child.name in seen:
                first = seen[child.name]
                chk.error(
                    None,
                    child.path,
                    f"duplicate sibling name '{child.name}'",
                    f"rename one: the first '{child.name}' is at line {first}",
                    line=child.line,
                )
            else:
                seen[child.name] = child.line
            children.append(child)

        if cls is not None:
            if is_decorator(cls) and len(raw_children) != 1:
                chk.error(
                    where,
                    path,
                    f"decorator '{ntype}' takes exactly one child, has {len(raw_children)}",
                    line=line,
                )
            elif is_composite(cls) and not raw_children:
                chk.error(
                    where,
                    path,
                    f"composite '{ntype}' has no children",
                    "add 'children:'",
                    line=line,
                )
            elif not is_composite(cls) and not is_decorator(cls) and raw_children:
                chk.error((*where, "children"), path, f"'{ntype}' is a leaf and takes no children")
            if problem := children_problem(ntype, len(raw_children)):
                chk.error((*where, "children"), path, problem)
            if ntype == "NeedsPriority" and len(raw_children) > len(LEVELS):
                chk.error(
                    (*where, "children"),
                    path,
                    f"'{ntype}' has one child per need ({', '.join(LEVELS)}), got "
                    f"{len(raw_children)}",
                    "drop the extra children",
                )
        return NodeSpec(
            type=ntype,
            name=name,
            path=path,
            line=line,
            ports=dict(ports),
            params=dict(params),
            children=tuple(children),
            description=description,
        )

    def _check_ports(
        self,
        cls: type,
        ntype: str,
        ports: dict[str, Any],
        where: tuple[str | int, ...],
        path: str,
        line: int | None,
    ) -> None:
        chk = self.chk
        assert is_ports_class(cls)
        inputs: dict[str, PortInformation] = cls.INPUT_PORTS  # type: ignore[attr-defined]
        outputs: dict[str, PortInformation] = cls.OUTPUT_PORTS  # type: ignore[attr-defined]
        declared = {**inputs, **outputs}
        for port, value in ports.items():
            at = (*where, "ports", port)
            if port not in declared:
                chk.error(at, path, f"unknown port '{port}'", did_you_mean(str(port), declared))
                continue
            if is_reference(value):
                continue
            if port in outputs:
                chk.error(
                    at,
                    path,
                    f"output port '{port}' must name a blackboard key, got {value!r}",
                    f"write '{port}: \"{{{port}}}\"'",
                )
                continue
            problem = _literal_problem(value, declared[port])
            if problem:
                chk.error(
                    at,
                    path,
                    f"port '{port}' {problem}",
                    f"write a literal of that type or a blackboard key '{{{port}}}'",
                )
                continue
            kind = planner_kind(ntype, cls) if port == "planner" else None
            if kind and isinstance(value, str) and ":" in value:
                from ..planning import registry

                module = value.partition(":")[0].strip()
                if not registry.import_allowed(module):
                    chk.error(
                        at,
                        path,
                        f"{kind} planner '{value}': importing module '{module}' is not allowed",
                        f"install it as an entry point, or allow it: --allow-import {module}",
                    )
            elif kind and isinstance(value, str) and value:
                known = self._planners(kind)
                if known and value not in known:
                    chk.error(
                        at,
                        path,
                        f"unknown {kind} planner '{value}'",
                        did_you_mean(value, known),
                    )
        for port, info in inputs.items():
            if info.required and not info.has_default and port not in ports:
                chk.error(
                    (*where, "ports") if (*where, "ports") in chk.lines else None,
                    path,
                    f"missing required port '{port}'",
                    f"add '{port}: \"{{{port}}}\"' to its ports ({info.description})",
                    line=None if (*where, "ports") in chk.lines else line,
                )

    def _check_params(
        self,
        ntype: str,
        params: dict[str, Any],
        where: tuple[str | int, ...],
        path: str,
        line: int | None,
    ) -> None:
        chk = self.chk
        allowed = CONTROL_PARAMS.get(ntype, {})
        for key, value in params.items():
            at = (*where, "params", key)
            if key not in allowed:
                chk.error(
                    at,
                    path,
                    f"unknown parameter '{key}'",
                    did_you_mean(str(key), allowed) if allowed else f"'{ntype}' takes none",
                )
                continue
            want = allowed[key]
            if not isinstance(value, want) or (want is int and isinstance(value, bool)):
                chk.error(at, path, f"parameter '{key}' must be {want.__name__}, got {value!r}")
            elif problem := param_problem(ntype, key, value):
                chk.error(at, path, problem)
            elif key == "policy" and value not in PARALLEL_POLICIES:
                chk.error(
                    at,
                    path,
                    f"unknown policy '{value}'",
                    did_you_mean(str(value), PARALLEL_POLICIES),
                )
        for key in REQUIRED_PARAMS.get(ntype, ()):
            if key not in params:
                kind = CONTROL_PARAMS[ntype][key].__name__
                chk.error(
                    (*where, "params") if params else None,
                    path,
                    f"missing parameter '{key}'",
                    f"add 'params: {{{key}: <{kind}>}}'",
                    line=None if params else line,
                )

    def _planners(self, kind: str) -> set[str]:
        if kind not in self.planners:
            from ..planning import registry

            try:
                self.planners[kind] = set(registry.available(kind))
            except SassError:
                self.planners[kind] = set()
        return self.planners[kind]


def _remap_problems_at(
    node: NodeSpec, declared: dict[str, str]
) -> tuple[list[tuple[str, str]], list[str | None]]:
    """Problems of a SubTree's remaps against its tree's ports, each with the remap key."""
    problems: list[tuple[str, str]] = []
    keys: list[str | None] = []
    for key in node.remap:
        if declared and key not in declared:
            problems.append(
                (f"subtree '{node.tree}' has no port '{key}'", did_you_mean(str(key), declared))
            )
            keys.append(key)
    for pname, text in declared.items():
        if text.startswith("in") and not text.startswith("inout") and pname not in node.remap:
            problems.append(
                (
                    f"input port '{pname}' of subtree '{node.tree}' is not remapped",
                    f"add '{pname}: \"{{{pname}}}\"' to remap ({text})",
                )
            )
            keys.append(None)
    return problems, keys


def _remap_problems(node: NodeSpec, declared: dict[str, str]) -> list[tuple[str, str]]:
    return _remap_problems_at(node, declared)[0]


def _literal_problem(value: Any, info: PortInformation) -> str | None:
    """Why ``value`` cannot be the literal of a port of that type, or ``None``."""
    want = info.data_type
    name = getattr(want, "__name__", str(want))
    if want is bool:
        ok = isinstance(value, bool)
    elif want is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif want is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    elif want is str:
        ok = isinstance(value, str)
    else:
        return f"takes a blackboard key: {name} values have no literal form, got {value!r}"
    if isinstance(value, str) and ("{" in value or "}" in value):
        return f"has a malformed key {value!r} (write '{{key}}' with letters, digits, '_', '/')"
    return None if ok else f"expects {name}, got literal {value!r}"


def _check_recursion(doc: TreeDocument, chk: _Checker, *, local: set[str] | None = None) -> None:
    """Report each subtree cycle once, at the SubTree node that closes it.

    A cycle closed in an included tree (``local`` names this file's own trees) is reported
    at the tree of this file that creates it."""
    uses: dict[str, list[NodeSpec]] = {
        t: list(_subtree_nodes(root)) for t, root in doc.trees.items()
    }
    state: dict[str, int] = {}  # 1 = on the stack, 2 = done

    def visit(tree: str, stack: tuple[str, ...]) -> None:
        state[tree] = 1
        for node in uses.get(tree, ()):
            target = node.tree or ""
            if target not in doc.trees:
                continue
            if state.get(target) == 1:
                chain = " -> ".join((*stack[stack.index(target) :], target))
                mine = local is None or tree in local
                culprit = next((t for t in stack if local is None or t in local), tree)
                chk.error(
                    None if mine else ("trees", culprit),
                    node.path,
                    f"recursive subtree: {chain}",
                    "a tree may not contain itself; factor the shared part into another tree",
                    line=node.line if mine else None,
                )
            elif target not in state:
                visit(target, (*stack, target))
        state[tree] = 2

    order = [doc.main, *[t for t in doc.trees if t != doc.main]]
    for tree in order:
        if tree in doc.trees and tree not in state:
            visit(tree, (tree,))


def _check_size(doc: TreeDocument, chk: _Checker) -> None:
    """Subtrees used many times over can expand exponentially: bound the expanded tree."""
    sizes: dict[str, int] = {}

    def size(node: NodeSpec) -> int:
        if node.type == "SubTree":
            return 1 + tree_size(node.tree or "")
        return 1 + sum(size(c) for c in node.children)

    def tree_size(name: str) -> int:
        if name not in sizes:
            root = doc.trees.get(name)
            sizes[name] = 0 if root is None else min(size(root), limits.MAX_TREE_NODES + 1)
        return sizes[name]

    for name in doc.trees:
        if tree_size(name) > limits.MAX_TREE_NODES:
            chk.error(
                ("trees", name),
                name,
                f"the tree expands to more than {limits.MAX_TREE_NODES} nodes with its subtrees",
                f"the limit is {limits.MAX_TREE_NODES} nodes; use fewer nested subtrees",
            )
            return


def _check_keys(doc: TreeDocument, chk: _Checker) -> None:
    """A blackboard key read by a node but written by no node (a typo such as
    ``{needs/safty}``) is an error at the node that reads it.

    The main tree is expanded with every subtree it uses; its declared ``in``/``inout``
    ports count as written (whoever runs it provides them)."""
    from .build import Const, expand

    types = node_types()
    reported: set[tuple[str, str]] = set()
    for tname in [doc.main] if doc.main in doc.trees else []:
        inst = expand(doc, tree=tname)
        written = {
            f"/{port}"
            for port, text in doc.ports.get(tname, {}).items()
            if not text.startswith("out")
        }
        reads: list[tuple[str, str, NodeSpec]] = []
        for node in inst.iterate():
            cls = types.get(node.spec.type)
            ns = node.namespace.rstrip("/")
            # a built-in's scripts may assign any key they name (``x := 1``), through the
            # remaps of their subtree like ports
            for k in script_keys(node.spec.params):
                bound = node.scope.get(k, f"{ns}/{k}")
                if isinstance(bound, str):
                    written.add(bound)
            if node.spec.type == "SubTree" or cls is None or not is_ports_class(cls):
                continue
            for port in cls.OUTPUT_PORTS:  # type: ignore[attr-defined]
                bound = node.bindings.get(port, f"{ns}/{port}")
                if not isinstance(bound, Const):
                    written.add(bound)
            for port in cls.INPUT_PORTS:  # type: ignore[attr-defined]
                read = node.bindings.get(port)
                if isinstance(read, str) and is_reference(node.spec.ports.get(port)):
                    reads.append((read, port, node.spec))
        for key, port, spec in reads:
            if key in written or (spec.path, port) in reported:
                continue
            reported.add((spec.path, port))
            name = str(spec.ports[port])[1:-1]
            chk.error(
                None,
                spec.path,
                f"blackboard key '{name}' (port '{port}') is read but never written",
                did_you_mean(name, _tails(written, name)) if written else "no node writes a key",
                line=spec.line,
            )


def _tails(keys: set[str], name: str) -> list[str]:
    """The written keys as a file would write them: their last parts, as deep as ``name``."""
    depth = name.count("/") + 1
    return sorted({"/".join(k.strip("/").split("/")[-depth:]) for k in keys})


def _subtree_nodes(node: NodeSpec) -> Iterator[NodeSpec]:
    if node.type == "SubTree":
        yield node
    for child in node.children:
        yield from _subtree_nodes(child)


# ----------------------------------------------------------------- YAML syntax error places


def _syntax_context(text: str) -> str:
    """Where the construct that a YAML syntax error broke began, e.g. an unclosed ``{``."""
    try:
        yaml.compose(text, Loader=yaml.SafeLoader)
    except RecursionError:
        pass
    except yaml.MarkedYAMLError as exc:
        mark = exc.context_mark
        if exc.context and mark is not None:
            return f", {exc.context} that starts at line {mark.line + 1}"
    except yaml.YAMLError:
        pass
    return ""


def _place_at_line(text: str, line: int) -> str | None:
    """The node path at ``line`` of a tree file that does not parse (best effort)."""
    stack: list[list[Any]] = []  # [container, pending key, expecting a key]
    root: list[Any] = []

    def attach(value: Any, *, container: bool = False) -> None:
        if not stack:
            root.append(value)
            return
        top = stack[-1]
        if isinstance(top[0], dict):
            if top[2]:
                top[1] = value if isinstance(value, (str, int)) else None
                top[2] = False
            else:
                top[0][top[1]] = value
                top[2] = not container  # a container value keeps its key until it ends
        else:
            top[0].append(value)

    try:
        for ev in yaml.parse(text, Loader=yaml.SafeLoader):
            if ev.start_mark is None or ev.start_mark.line + 1 >= line:
                break
            if isinstance(ev, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                obj: Any = {} if isinstance(ev, yaml.MappingStartEvent) else []
                attach(obj, container=True)
                stack.append([obj, None, True])
            elif isinstance(ev, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                stack.pop()
                if stack and isinstance(stack[-1][0], dict):
                    stack[-1][2] = True
            elif isinstance(ev, (yaml.ScalarEvent, yaml.AliasEvent)):
                attach(getattr(ev, "value", None))
    except yaml.YAMLError:
        pass
    keys: list[Any] = []
    objs: list[Any] = []
    for i, (obj, key, expecting) in enumerate(stack):
        objs.append(obj)
        if isinstance(obj, dict):
            if expecting:
                break
            keys.append(key)
        else:
            keys.append(len(obj) - 1 if i + 1 < len(stack) else len(obj))
    if len(keys) < 2 or keys[0] != "trees":
        return None
    place = str(keys[1])
    if len(keys) < 3 or keys[2] != "root":
        return place
    k = 3
    node = objs[3] if len(objs) > 3 else None
    while True:
        if not isinstance(node, dict):
            return place
        place += "/" + str(node.get("name") or node.get("type") or "?")
        if k + 1 < len(keys) and keys[k] == "children":
            idx = keys[k + 1]
            kids = node.get("children")
            node = (
                kids[idx]
                if isinstance(kids, list) and isinstance(idx, int) and idx < len(kids)
                else None
            )
            if node is None:
                return f"{place}/children[{idx}]"
            k += 2
            continue
        return place


def import_xml(path: str | Path) -> TreeDocument:
    """Read BehaviorTree.CPP XML (either dialect) into a validated tree document."""
    doc, errors = check_xml_file(path)
    if errors:
        raise errors[0]
    assert doc is not None
    return doc


def check_xml_file(path: str | Path) -> tuple[TreeDocument | None, list[TreeError]]:
    """Like :func:`check_tree_file`, for a BehaviorTree.CPP XML file."""
    from . import xml  # only for XML files: a YAML tree needs neither it nor its parser

    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        return None, [TreeError("file not found", file=str(path), fix="check the path")]
    except OSError as exc:
        return None, [TreeError(f"cannot read file: {exc.strerror}", file=str(path))]
    except UnicodeDecodeError:
        return None, [TreeError("not a UTF-8 text file", file=str(path), fix="give an XML file")]
    try:
        data, lines = xml.xml_to_data(text, path=str(path))
    except TreeError as exc:
        return None, [exc]
    doc, errors = check_tree_document(data, lines=lines, path=str(path))
    for err in errors:
        for tag, instead in xml.BTCPP_BUILTINS.items():
            if err.problem == f"unknown node type '{tag}'":
                err.fix = f"BT.CPP's {tag} has no equivalent in sass-bt; " + (
                    instead or "see 'sass nodes'"
                )
    return doc, errors
