"""A safe subset of BehaviorTree.CPP's script language over blackboard keys.

Scripts come from tree files, which are untrusted, so nothing here calls ``eval``: a
tokenizer and a recursive-descent parser build a small syntax tree, bounded in length and
depth, which :func:`run` evaluates against a key-value environment. What is accepted is
what BT.CPP 4 scripts write in ``Script code``, ``Precondition if`` and the pre/post
condition attributes (``_successIf``, ``_onSuccess``, ...):

* literals: numbers (``3``, ``-0.5``, ``1e3``), strings in single or double quotes,
  ``true``/``false``;
* keys: bare names (``battery``) or braced (``{battery}``, ``{needs/safety}``: a key
  with ``/`` must be braced);
* ``!``, unary ``-``; ``* /``; ``+ -``; ``..`` (string concatenation); ``< <= > >=``;
  ``== !=``; ``&&``; ``||``; ``cond ? a : b``;
* assignments ``key := value`` (create or overwrite), ``key = value`` (the key must
  exist), ``+= -= *= /=``; statements separated by ``;``.

Bitwise operators, chained comparisons (``a < b < c``) and ``@`` root-blackboard keys are
refused with a message; an enum name reads as a key (and fails when the key is missing).
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterable
from typing import Any, Protocol

MAX_LENGTH = 2000
MAX_DEPTH = 32

_TOKEN = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<num>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)
  | (?P<str>'[^']*'|"[^"]*")
  | (?P<ref>\{[A-Za-z_][A-Za-z0-9_/]*\})
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>:=|\+=|-=|\*=|/=|==|!=|<=|>=|&&|\|\||\.\.|[-+*/<>!=?:;()])
    """,
    re.VERBOSE,
)
_ASSIGN = (":=", "=", "+=", "-=", "*=", "/=")


class ScriptError(ValueError):
    """A script that does not parse, or fails when it runs (unknown key, bad operand)."""


class Env(Protocol):
    """Where a script's keys live (a node's view of the blackboard)."""

    def exists(self, key: str) -> bool: ...

    def get(self, key: str) -> Any: ...

    def set(self, key: str, value: Any) -> None: ...


# ------------------------------------------------------------------------------- syntax


@dataclasses.dataclass(frozen=True)
class Lit:
    value: Any


@dataclasses.dataclass(frozen=True)
class Key:
    name: str


@dataclasses.dataclass(frozen=True)
class Unary:
    op: str
    arg: Node


@dataclasses.dataclass(frozen=True)
class Binary:
    op: str
    left: Node
    right: Node


@dataclasses.dataclass(frozen=True)
class Ternary:
    cond: Node
    then: Node
    other: Node


@dataclasses.dataclass(frozen=True)
class Assign:
    op: str
    key: str
    value: Node


Node = Lit | Key | Unary | Binary | Ternary | Assign


@dataclasses.dataclass(frozen=True)
class Script:
    """A parsed script: its statements and the keys it reads or writes."""

    source: str
    statements: tuple[Node, ...]

    def keys(self) -> frozenset[str]:
        return frozenset(_keys(self.statements))


def _keys(nodes: Iterable[Node]) -> Iterable[str]:
    for n in nodes:
        if isinstance(n, Key):
            yield n.name
        elif isinstance(n, Assign):
            yield n.key
            yield from _keys([n.value])
        elif isinstance(n, Unary):
            yield from _keys([n.arg])
        elif isinstance(n, Binary):
            yield from _keys([n.left, n.right])
        elif isinstance(n, Ternary):
            yield from _keys([n.cond, n.then, n.other])


def _tokens(text: str) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            char = text[pos]
            hint = {
                "&": "bitwise '&' is not supported (use '&&')",
                "|": "bitwise '|' is not supported (use '||')",
                "^": "'^' is not supported",
                "~": "'~' is not supported",
                "@": "'@' root-blackboard keys are not supported (remap the key instead)",
            }.get(char, f"unexpected character {char!r}")
            raise ScriptError(f"{hint} at column {pos + 1}")
        pos = m.end()
        kind = m.lastgroup
        assert kind is not None
        if kind != "ws":
            out.append((kind, m.group()))
    return out


class _Parser:
    def __init__(self, tokens: list[tuple[str, str]]) -> None:
        self.t = tokens
        self.i = 0
        self.depth = 0

    def peek(self) -> str:
        return self.t[self.i][1] if self.i < len(self.t) else ""

    def kind(self) -> str:
        return self.t[self.i][0] if self.i < len(self.t) else ""

    def take(self) -> tuple[str, str]:
        if self.i >= len(self.t):
            raise ScriptError("unexpected end of script")
        tok = self.t[self.i]
        self.i += 1
        return tok

    def expect(self, op: str) -> None:
        kind, text = self.take()
        if kind != "op" or text != op:
            raise ScriptError(f"expected '{op}', got '{text}'")

    def enter(self) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ScriptError(f"nested deeper than {MAX_DEPTH}")

    def statements(self) -> tuple[Node, ...]:
        out: list[Node] = []
        while self.i < len(self.t):
            if self.kind() == "op" and self.peek() == ";":
                self.i += 1
                continue
            out.append(self.statement())
            if self.i < len(self.t):
                self.expect(";")
        return tuple(out)

    def statement(self) -> Node:
        if (
            self.kind() in ("name", "ref")
            and self.i + 1 < len(self.t)
            and self.t[self.i + 1][0] == "op"
            and self.t[self.i + 1][1] in _ASSIGN
        ):
            _, text = self.take()
            key = text.strip("{}")
            _, op = self.take()
            return Assign(op, key, self.expression())
        return self.expression()

    def expression(self) -> Node:
        self.enter()
        try:
            cond = self.binary(0)
            if self.kind() == "op" and self.peek() == "?":
                self.i += 1
                then = self.expression()
                self.expect(":")
                return Ternary(cond, then, self.expression())
            return cond
        finally:
            self.depth -= 1

    _LEVELS: tuple[tuple[str, ...], ...] = (
        ("||",),
        ("&&",),
        ("==", "!="),
        ("<", "<=", ">", ">="),
        ("..",),
        ("+", "-"),
        ("*", "/"),
    )

    def binary(self, level: int) -> Node:
        if level == len(self._LEVELS):
            return self.unary()
        left = self.binary(level + 1)
        while self.kind() == "op" and self.peek() in self._LEVELS[level]:
            _, op = self.take()
            left = Binary(op, left, self.binary(level + 1))
            if level in (2, 3) and self.kind() == "op" and self.peek() in self._LEVELS[level]:
                raise ScriptError(
                    f"chained comparison '... {op} ... {self.peek()} ...' is not supported "
                    "(write 'a < b && b < c')"
                )
        return left

    def unary(self) -> Node:
        if self.kind() == "op" and self.peek() in ("!", "-"):
            _, op = self.take()
            self.enter()
            try:
                return Unary(op, self.unary())
            finally:
                self.depth -= 1
        return self.atom()

    def atom(self) -> Node:
        kind, text = self.take()
        if kind == "num":
            value = float(text)
            return Lit(int(text) if re.fullmatch(r"\d+", text) else value)
        if kind == "str":
            return Lit(text[1:-1])
        if kind == "ref":
            return Key(text[1:-1])
        if kind == "name":
            if text in ("true", "false"):
                return Lit(text == "true")
            return Key(text)
        if text == "(":
            inner = self.expression()
            self.expect(")")
            return inner
        raise ScriptError(f"unexpected '{text}'" if text else "unexpected end of script")


def parse(source: str) -> Script:
    """Parse a script; raises :class:`ScriptError` saying what is wrong."""
    if not isinstance(source, str):
        raise ScriptError(f"a script is text, got {source!r}")
    if len(source) > MAX_LENGTH:
        raise ScriptError(f"longer than {MAX_LENGTH} characters")
    statements = _Parser(_tokens(source)).statements()
    if not statements:
        raise ScriptError("empty script")
    return Script(source, statements)


def parse_condition(source: str) -> Script:
    """A script that must end in a value (a condition), not an assignment."""
    script = parse(source)
    if isinstance(script.statements[-1], Assign):
        raise ScriptError("a condition ends in an expression, not an assignment")
    return script


# ----------------------------------------------------------------------------- evaluation


def _number(value: Any, op: str) -> int | float:
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, (int, float)):
        return value
    if isinstance(value, str):
        try:
            return int(value)
        except ValueError:
            try:
                return float(value)
            except ValueError:
                pass
    raise ScriptError(f"'{op}' needs numbers, got {value!r}")


def truth(value: Any) -> bool:
    """BT.CPP's cast to bool: numbers by value, the strings 'true'/'false'."""
    if isinstance(value, (bool, int, float)):
        return bool(value)
    if isinstance(value, str) and value.strip().lower() in ("true", "false", "1", "0"):
        return value.strip().lower() in ("true", "1")
    raise ScriptError(f"{value!r} is not a boolean")


def equal(a: Any, b: Any) -> bool:
    """BT.CPP's ``==``: a number equals the text of that number."""
    if isinstance(a, str) != isinstance(b, str):
        try:
            return _number(a, "==") == _number(b, "==")
        except ScriptError:
            return False
    return bool(a == b)


def _binary(op: str, a: Any, b: Any) -> Any:
    if op == "==":
        return equal(a, b)
    if op == "!=":
        return not equal(a, b)
    if op == "..":
        return f"{_text(a)}{_text(b)}"
    if op in ("<", "<=", ">", ">="):
        if isinstance(a, str) and isinstance(b, str):
            x: Any = a
            y: Any = b
        else:
            x, y = _number(a, op), _number(b, op)
        return {"<": x < y, "<=": x <= y, ">": x > y, ">=": x >= y}[op]
    if op == "+" and isinstance(a, str) and isinstance(b, str):
        return a + b
    x, y = _number(a, op), _number(b, op)
    if op == "+":
        return x + y
    if op == "-":
        return x - y
    if op == "*":
        return x * y
    if y == 0:
        raise ScriptError("division by zero")
    return x / y


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _eval(node: Node, env: Env) -> Any:
    if isinstance(node, Lit):
        return node.value
    if isinstance(node, Key):
        if not env.exists(node.name):
            raise ScriptError(f"key '{node.name}' is not on the blackboard")
        return env.get(node.name)
    if isinstance(node, Unary):
        value = _eval(node.arg, env)
        return (not truth(value)) if node.op == "!" else -_number(value, "-")
    if isinstance(node, Binary):
        if node.op == "&&":
            return truth(_eval(node.left, env)) and truth(_eval(node.right, env))
        if node.op == "||":
            return truth(_eval(node.left, env)) or truth(_eval(node.right, env))
        return _binary(node.op, _eval(node.left, env), _eval(node.right, env))
    if isinstance(node, Ternary):
        return _eval(node.then if truth(_eval(node.cond, env)) else node.other, env)
    value = _eval(node.value, env)
    if node.op != ":=" and not env.exists(node.key):
        raise ScriptError(f"key '{node.key}' is not on the blackboard (create it with ':=')")
    if node.op not in (":=", "="):
        value = _binary(node.op[0], env.get(node.key), value)
    env.set(node.key, value)
    return value


def run(script: Script, env: Env) -> Any:
    """Run every statement; the value of the last one."""
    value: Any = None
    for statement in script.statements:
        value = _eval(statement, env)
    return value


__all__ = [
    "MAX_DEPTH",
    "MAX_LENGTH",
    "Env",
    "Script",
    "ScriptError",
    "equal",
    "parse",
    "parse_condition",
    "run",
    "truth",
]
