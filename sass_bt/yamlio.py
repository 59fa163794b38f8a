"""YAML loading that remembers where every value came from, for errors that name the line."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from .errors import SassError

Located = dict[tuple[str | int, ...], int]


def _build(node: yaml.Node, path: tuple[str | int, ...], lines: Located) -> Any:
    lines[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = (
                yaml.safe_load(yaml.serialize(key_node))
                if not isinstance(key_node, yaml.ScalarNode)
                else _scalar(key_node)
            )
            if key in out:
                raise SassError(
                    f"duplicate key '{key}'",
                    line=key_node.start_mark.line + 1,
                    fix="each key may appear once in a mapping",
                )
            out[key] = _build(value_node, (*path, key), lines)
            lines[(*path, key)] = key_node.start_mark.line + 1
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_build(child, (*path, i), lines) for i, child in enumerate(node.value)]
    return _scalar(node)


def _scalar(node: yaml.Node) -> Any:
    constructor = yaml.SafeLoader("")
    try:
        return constructor.construct_object(node, deep=True)
    finally:
        constructor.dispose()


def load_yaml(path: str | Path) -> tuple[Any, Located]:
    """Parse ``path``; return the data and a map from key path to line number."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SassError("file not found", file=str(path), fix="check the path") from None
    except OSError as exc:
        raise SassError(f"cannot read file: {exc.strerror}", file=str(path)) from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise SassError(
            f"YAML syntax error: {problem}",
            file=str(path),
            line=mark.line + 1 if mark is not None else None,
            fix="fix the YAML syntax at that line",
        ) from None
    lines: Located = {}
    if node is None:
        return None, lines
    try:
        data = _build(node, (), lines)
    except SassError as exc:
        exc.file = str(path)
        raise SassError(exc.problem, file=str(path), line=exc.line, fix=exc.fix) from None
    return data, lines


def line_of(lines: Located, path: tuple[str | int, ...]) -> int | None:
    """The line of ``path`` or of its nearest enclosing value."""
    while path:
        if path in lines:
            return lines[path]
        path = path[:-1]
    return lines.get(())
