"""The one YAML reader: plain data only, bounded, and remembering where every value came from.

Data files are untrusted (``docs/security.md``). This reader accepts mappings, lists,
strings, numbers, booleans, null and dates, nothing else: an explicit tag such as
``!!python/object`` is refused, never dropped. Aliases are not expanded before the size of
the expansion is known (an alias bomb is refused at once), nesting is bounded, and every
value's line is kept so that errors can say ``file:line: field: problem (fix)``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from . import limits
from .errors import SassError

Located = dict[tuple[str | int, ...], int]

_TAG = "tag:yaml.org,2002:"
_PLAIN_TAGS = frozenset(
    _TAG + t for t in ("str", "int", "float", "bool", "null", "map", "seq", "timestamp")
)


class _LimitError(Exception):
    """Raised inside the composer; turned into a SassError that names the file."""

    def __init__(self, problem: str, line: int, fix: str) -> None:
        super().__init__(problem)
        self.problem, self.line, self.fix = problem, line, fix


class _DepthBound(yaml.composer.Composer):
    """The composer with a bound on nesting (it recurses once per level), over the events
    of either parser."""

    _depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        events = (yaml.MappingStartEvent, yaml.SequenceStartEvent)
        if self.check_event(*events):  # type: ignore[attr-defined]
            self._depth += 1
            if self._depth > limits.MAX_DEPTH:
                mark = self.peek_event().start_mark  # type: ignore[attr-defined]
                raise _LimitError(
                    f"nested more than {limits.MAX_DEPTH} levels deep",
                    mark.line + 1,
                    f"the limit is {limits.MAX_DEPTH} levels of mappings and lists",
                )
            try:
                return super().compose_node(parent, index)
            finally:
                self._depth -= 1
        return super().compose_node(parent, index)


class _BoundedLoader(_DepthBound, yaml.SafeLoader):
    """The safe composer, all in Python, with a bound on nesting."""

    def fetch_flow_collection_start(self, token_class: Any) -> None:
        # The scanner looks ahead over a whole flow collection, at a cost that grows with
        # its depth: bound it here, before the composer sees the first level.
        if self.flow_level >= limits.MAX_DEPTH:
            raise _LimitError(
                f"nested more than {limits.MAX_DEPTH} levels deep",
                self.get_mark().line + 1,
                f"the limit is {limits.MAX_DEPTH} levels of mappings and lists",
            )
        super().fetch_flow_collection_start(token_class)


def _libyaml_loader() -> type | None:
    """:class:`_BoundedLoader` with libyaml's scanner and parser under the same Python
    composer and bound: the same nodes, marks and limits, several times faster."""
    try:
        from yaml._yaml import CParser
    except ImportError:  # PyYAML built without libyaml
        return None

    class FastLoader(_DepthBound, CParser, yaml.resolver.Resolver):
        def __init__(self, stream: str) -> None:
            CParser.__init__(self, stream)
            _DepthBound.__init__(self)
            yaml.resolver.Resolver.__init__(self)

    return FastLoader


_FastLoader = _libyaml_loader()
_LIBYAML_ONLY = frozenset("\t?\x85\u2028\u2029\ufeff")
"""Characters libyaml takes where PyYAML may refuse them (a tab as separation, '?' inside a
plain scalar of a flow collection, Unicode line breaks, a byte-order mark): a text holding
one is read in pure Python alone, so both accept the same texts."""


def _expanded_size(root: yaml.Node) -> int:
    """How many values ``root`` becomes once every alias is copied (without copying)."""
    sizes: dict[int, int] = {}
    # Iterative post-order walk: anchors are shared nodes, each counted once and reused.
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    on_path: set[int] = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            on_path.discard(key)
            total = 1 + sum(sizes[id(c)] for c in _children(node))
            sizes[key] = min(total, limits.MAX_YAML_NODES + 1)
            continue
        if key in sizes:
            continue
        if key in on_path:
            raise _LimitError(
                "an alias refers to a value that contains it",
                node.start_mark.line + 1,
                "a value cannot contain itself; write it out",
            )
        on_path.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in _children(node) if id(c) not in sizes)
    return sizes[id(root)]


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


def _check_tags(root: yaml.Node) -> None:
    stack = [root]
    seen: set[int] = set()
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if node.tag == _TAG + "merge":
            raise _LimitError(
                "YAML merge keys ('<<') are not supported",
                node.start_mark.line + 1,
                "write the fields out",
            )
        if node.tag not in _PLAIN_TAGS:
            tag = node.tag.replace(_TAG, "!!")
            raise _LimitError(
                f"YAML tag '{tag}' is not allowed",
                node.start_mark.line + 1,
                "data files hold plain values only: mappings, lists, text, numbers, booleans; "
                "remove the tag",
            )
        stack.extend(_children(node))


class _Builder:
    """Nodes to Python values, with the line of every key path."""

    def __init__(self) -> None:
        self.lines: Located = {}
        self.constructor = yaml.SafeLoader("")

    def build(self, root: yaml.Node) -> Any:
        # Iterative, so the depth bound above is the only bound on nesting.
        out: list[Any] = [None]
        todo: list[tuple[yaml.Node, tuple[str | int, ...], Any, Any]] = [(root, (), out, 0)]
        while todo:
            node, path, parent, slot = todo.pop()
            # A mapping value keeps its key's line (set below, before the value is built).
            self.lines.setdefault(path, node.start_mark.line + 1)
            value: Any
            if isinstance(node, yaml.MappingNode):
                value = {}
                pending = []
                for key_node, value_node in node.value:
                    if not isinstance(key_node, yaml.ScalarNode):
                        raise _LimitError(
                            "a mapping key must be a plain name or number",
                            key_node.start_mark.line + 1,
                            "write 'name: value'",
                        )
                    key = self.scalar(key_node)
                    if key in value:
                        raise _LimitError(
                            f"duplicate key '{key}'",
                            key_node.start_mark.line + 1,
                            "each key may appear once in a mapping",
                        )
                    value[key] = None
                    pending.append((value_node, (*path, key), value, key))
                    self.lines[(*path, key)] = key_node.start_mark.line + 1
                todo.extend(reversed(pending))
            elif isinstance(node, yaml.SequenceNode):
                value = [None] * len(node.value)
                todo.extend(
                    (child, (*path, i), value, i)
                    for i, child in reversed(list(enumerate(node.value)))
                )
            else:
                value = self.scalar(node)
            parent[slot] = value
        return out[0]

    def scalar(self, node: yaml.Node) -> Any:
        try:
            return self.constructor.construct_object(node, deep=True)
        except yaml.YAMLError as exc:
            problem = getattr(exc, "problem", None) or str(exc)
            raise _LimitError(
                f"bad value: {problem}", node.start_mark.line + 1, "write a plain value"
            ) from None


def read_text(path: str | Path) -> str:
    """A data file's text, or one clear error (missing, unreadable, too large, not UTF-8)."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if path.is_dir():
            raise SassError("is a directory", file=str(path), fix="give a file")
        if size > limits.MAX_FILE_BYTES:
            raise SassError(
                f"file of {size} bytes is larger than the limit of {limits.MAX_FILE_BYTES}",
                file=str(path),
                fix="data files are small; split it or generate the values",
            )
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SassError("file not found", file=str(path), fix="check the path") from None
    except UnicodeDecodeError:
        raise SassError("not a UTF-8 text file", file=str(path), fix="save it as UTF-8") from None
    except OSError as exc:
        raise SassError(f"cannot read file: {exc.strerror}", file=str(path)) from None


def load_yaml(path: str | Path) -> tuple[Any, Located]:
    """Parse ``path``; return the data and a map from key path to line number."""
    return parse_yaml(read_text(path), path=str(path))


def parse_yaml(text: str, *, path: str) -> tuple[Any, Located]:
    """Parse YAML ``text`` (read from ``path``) as plain data, within :mod:`sass_bt.limits`.

    libyaml reads it when installed; any text it refuses is read again in pure Python, so
    every error (and anything libyaml alone would refuse) reads as it always did."""
    if _FastLoader is not None and not _LIBYAML_ONLY & set(text):
        try:
            return _parse(_FastLoader(text))
        except Exception:  # whatever went wrong, the Python reader says it as it always did
            pass
    try:
        return _parse(_BoundedLoader(text))  # its reader refuses control characters at once
    except _LimitError as exc:
        raise SassError(exc.problem, file=path, line=exc.line, fix=exc.fix) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise SassError(
            f"YAML syntax error: {problem}",
            file=path,
            line=mark.line + 1 if mark is not None else None,
            fix="fix the YAML syntax at that line",
        ) from None
    except RecursionError:
        raise SassError(
            "nested too deeply", file=path, fix=f"the limit is {limits.MAX_DEPTH} levels"
        ) from None


def _parse(loader: Any) -> tuple[Any, Located]:
    """The data and lines of the one document ``loader`` reads (then disposed of)."""
    try:
        node = loader.get_single_node()
        if node is None:
            return None, {}
        _check_tags(node)
        size = _expanded_size(node)
        if size > limits.MAX_YAML_NODES:
            raise _LimitError(
                f"aliases expand to more than {limits.MAX_YAML_NODES} values",
                node.start_mark.line + 1,
                f"the limit is {limits.MAX_YAML_NODES} values; write the data out without "
                "nested aliases",
            )
        builder = _Builder()
        return builder.build(node), builder.lines
    finally:
        loader.dispose()


def line_of(lines: Located, path: tuple[str | int, ...]) -> int | None:
    """The line of ``path`` or of its nearest enclosing value."""
    while path:
        if path in lines:
            return lines[path]
        path = path[:-1]
    return lines.get(())
