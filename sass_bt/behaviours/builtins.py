"""BehaviorTree.CPP's built-in nodes that a Groot2 user reaches for, on py_trees.

``Script``, ``ScriptCondition``, ``Precondition``, ``Timeout``, ``Delay``, ``RunOnce``,
``SequenceWithMemory``, ``Switch2`` .. ``Switch6``, and ``PrePostConditions``: the
pre/post-condition attributes of BT.CPP 4 (``_successIf``, ``_onSuccess``, ...) as a
decorator, which the XML importer wraps around the node that carries them. They behave as
BT.CPP 4.8 does (``tests/test_bt_cpp_builtins.py`` compares tick by tick against the real
library), except that py_trees has no SKIPPED status: ``_skipIf``, ``_while``, ``else:
SKIPPED`` and ``RunOnce then_skip: true`` are refused when the file is loaded.

Their settings are parameters (literals fixed in the file). Scripts read and write the
blackboard keys of the node's subtree: a key remapped by a SubTree goes to the parent's
key, any other to the subtree's own namespace, as for ports. Time (``Timeout``, ``Delay``)
is the robot's clock (``clock()`` of the robot handed to ``setup``: simulated seconds),
else the node's own ticks at :data:`TICK_MSEC` each.
"""

from __future__ import annotations

import typing
from collections.abc import Mapping
from typing import Any

import py_trees
from py_trees import common

from . import expr, ports

# Pre/post-condition attributes of BT.CPP and the ones py_trees cannot mean.
PRE_CONDITIONS = ("_failureIf", "_successIf", "_skipIf", "_while")
POST_CONDITIONS = ("_onSuccess", "_onFailure", "_onHalted", "_post")
REFUSED = {
    "_skipIf": "py_trees has no SKIPPED status (a skipped node is neither success nor failure "
    "to its parent)",
    "_while": "py_trees has no SKIPPED status, which '_while' returns when its condition is false",
}
"""Pre-conditions without a py_trees meaning, and why."""
SWITCH_SIZES = range(2, 7)

S = common.Status
_STORAGE = py_trees.blackboard.Blackboard.storage
STATUS_NAMES = {"SUCCESS": S.SUCCESS, "FAILURE": S.FAILURE, "RUNNING": S.RUNNING}
TICK_MSEC = 100
"""What one tick of a timed node counts without a robot clock."""


class _Scope:
    """A node's view of the blackboard: its subtree's remaps, then its namespace."""

    def __init__(self, namespace: str = "/", table: Mapping[str, Any] | None = None) -> None:
        self.namespace = namespace.rstrip("/")
        self.table = dict(table or {})

    def _where(self, key: str) -> Any:
        return self.table.get(key, f"{self.namespace}/{key}")

    def exists(self, key: str) -> bool:
        where = self._where(key)
        return not isinstance(where, str) or where in _STORAGE

    def get(self, key: str) -> Any:
        where = self._where(key)
        return _STORAGE[where] if isinstance(where, str) else where.value

    def set(self, key: str, value: Any) -> None:
        where = self._where(key)
        if not isinstance(where, str):
            raise expr.ScriptError(f"key '{key}' is bound to the literal {where.value!r}")
        _STORAGE[where] = value


class _ClientScope(_Scope):
    """A :class:`_Scope` through a py_trees Client (``ports.debug_blackboard``): a script's
    reads and writes go to the activity stream. A script may assign any key of its subtree,
    so each key is registered for writing when the script first uses it."""

    def __init__(self, name: str, namespace: str, table: Mapping[str, Any]) -> None:
        super().__init__(namespace, table)
        self.client = py_trees.blackboard.Client(name=f"{name} (script)")

    def _key(self, key: str) -> str | None:
        where = self._where(key)
        if not isinstance(where, str):
            return None
        if not self.client.is_registered(where):
            self.client.register_key(key=where, access=py_trees.common.Access.WRITE)
        return where

    def exists(self, key: str) -> bool:
        where = self._key(key)
        return where is None or self.client.exists(where)

    def get(self, key: str) -> Any:
        where = self._key(key)
        return super().get(key) if where is None else self.client.get(where)

    def set(self, key: str, value: Any) -> None:
        where = self._key(key)
        if where is None:
            super().set(key, value)  # raises: a literal
        else:
            self.client.set(where, value)


class ScopedMixin:
    """A node whose scripts see the blackboard the way its ports would."""

    name: str
    scope: _Scope

    def bind_scope(self, *, namespace: str, table: Mapping[str, Any]) -> None:
        """Called by ``build_tree``: the node's namespace and its subtree's remaps."""
        if ports.debugging():
            self.scope = _ClientScope(self.name, namespace, table)
        else:
            self.scope = _Scope(namespace, table)

    def run_script(self, script: expr.Script) -> Any:
        try:
            return expr.run(script, self.scope)
        except expr.ScriptError as exc:
            raise RuntimeError(f"{self.name}: script '{script.source}': {exc}") from None


def _script(value: Any, *, condition: bool = False) -> expr.Script:
    return expr.parse_condition(str(value)) if condition else expr.parse(str(value))


class _Decorator(py_trees.decorators.Decorator):
    """A decorator that decides in ``tick`` (whether to tick its child at all)."""

    def update(self) -> S:
        return self.decorated.status


def _finish(node: py_trees.behaviour.Behaviour, status: S) -> None:
    if status != S.RUNNING:
        node.stop(status)
    node.status = status


# ------------------------------------------------------------------------------- leaves


class Script(ScopedMixin, py_trees.behaviour.Behaviour):
    """Runs its code on the blackboard, then succeeds (BT.CPP ``Script``)."""

    DESCRIPTION = "Runs 'code' (assignments over blackboard keys) and succeeds."

    def __init__(self, name: str, code: str = "") -> None:
        super().__init__(name=name)
        self.code = _script(code)
        self.scope = _Scope()

    def update(self) -> S:
        self.run_script(self.code)
        return S.SUCCESS


class ScriptCondition(ScopedMixin, py_trees.behaviour.Behaviour):
    """Succeeds when its code is true, else fails (BT.CPP ``ScriptCondition``)."""

    DESCRIPTION = "Succeeds when the expression 'code' is true, else fails."

    def __init__(self, name: str, code: str = "") -> None:
        super().__init__(name=name)
        self.code = _script(code, condition=True)
        self.scope = _Scope()

    def update(self) -> S:
        return S.SUCCESS if expr.truth(self.run_script(self.code)) else S.FAILURE


# ---------------------------------------------------------------------------- decorators


class Precondition(ScopedMixin, _Decorator):
    """Ticks its child while 'if' held when it started; else returns 'else'."""

    DESCRIPTION = (
        "Ticks its child if the expression 'if' is true when the child is not running; "
        "otherwise returns 'else' (SUCCESS, FAILURE or RUNNING; default FAILURE)."
    )

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, **params: Any) -> None:
        super().__init__(name=name, child=child)
        self.condition = _script(params.get("if", "true"), condition=True)
        self.otherwise = STATUS_NAMES[str(params.get("else", "FAILURE"))]
        self.scope = _Scope()

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status != S.RUNNING:
            self.initialise()
        if self.decorated.status != S.RUNNING and not expr.truth(self.run_script(self.condition)):
            _finish(self, self.otherwise)
            yield self
            return
        yield from self.decorated.tick()
        _finish(self, self.decorated.status)
        yield self


class PrePostConditions(ScopedMixin, _Decorator):
    """BT.CPP's pre/post-condition attributes of its child, as a decorator.

    Before the child starts: ``_failureIf`` true fails, ``_successIf`` true succeeds, without
    ticking it. After it: ``_onSuccess`` / ``_onFailure`` on that result, ``_post`` on any
    result, ``_onHalted`` when it is stopped while running.
    """

    DESCRIPTION = (
        "The child with BT.CPP's pre/post conditions: _failureIf, _successIf (checked before "
        "it starts), _onSuccess, _onFailure, _post (after it finishes), _onHalted."
    )

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, **params: Any) -> None:
        super().__init__(name=name, child=child)
        for key in params:
            if key in REFUSED:
                raise ValueError(f"'{key}': {REFUSED[key]}")
        self.pre = [
            (
                STATUS_NAMES["FAILURE" if k == "_failureIf" else "SUCCESS"],
                _script(v, condition=True),
            )
            for k, v in sorted(
                (kv for kv in params.items() if kv[0] in ("_failureIf", "_successIf")),
                key=lambda kv: PRE_CONDITIONS.index(kv[0]),
            )
        ]
        self.post = {k: _script(v) for k, v in params.items() if k in POST_CONDITIONS}
        self.scope = _Scope()

    def _after(self, status: S) -> None:
        key = {S.SUCCESS: "_onSuccess", S.FAILURE: "_onFailure"}.get(status)
        for k in (key, "_post"):
            if k in self.post:
                self.run_script(self.post[k])

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status != S.RUNNING:
            self.initialise()
        if self.decorated.status != S.RUNNING:
            for status, condition in self.pre:
                if expr.truth(self.run_script(condition)):
                    self._after(status)
                    _finish(self, status)
                    yield self
                    return
        yield from self.decorated.tick()
        status = self.decorated.status
        if status != S.RUNNING:
            self._after(status)
        _finish(self, status)
        yield self

    def stop(self, new_status: S = S.INVALID) -> None:
        if (
            new_status == S.INVALID
            and self.decorated.status == S.RUNNING
            and "_onHalted" in self.post
        ):
            self.run_script(self.post["_onHalted"])
        super().stop(new_status)


class _Clocked(_Decorator):
    """A decorator that measures time: the robot's clock, else its own ticks."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour) -> None:
        super().__init__(name=name, child=child)
        self._robot: Any = None
        self._ticks = 0
        self._start = 0.0

    def setup(self, **kwargs: Any) -> None:
        robot = kwargs.get("robot")
        if robot is not None and callable(getattr(robot, "clock", None)):
            self._robot = robot

    def now_msec(self) -> float:
        if self._robot is not None:
            return float(self._robot.clock()) * 1000.0
        return float(self._ticks * TICK_MSEC)

    def initialise(self) -> None:
        self._start = self.now_msec()


class Timeout(_Clocked):
    """Fails, stopping its child, when the child runs longer than msec."""

    DESCRIPTION = "Ticks its child; fails and stops it once it has run for 'msec' milliseconds."

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, msec: int = 0) -> None:
        super().__init__(name=name, child=child)
        self.msec = msec

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status != S.RUNNING:
            self._ticks = 0
            self.initialise()
        else:
            self._ticks += 1
        if self.status == S.RUNNING and self.now_msec() - self._start >= self.msec:
            _finish(self, S.FAILURE)
            yield self
            return
        yield from self.decorated.tick()
        _finish(self, self.decorated.status)
        yield self


class Delay(_Clocked):
    """Waits delay_msec (RUNNING), then ticks its child."""

    DESCRIPTION = "Returns RUNNING for 'delay_msec' milliseconds, then ticks its child."

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        delay_msec: int = 0,
    ) -> None:
        super().__init__(name=name, child=child)
        self.delay_msec = delay_msec
        self._waiting = True

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status != S.RUNNING:
            self._ticks = 0
            self._waiting = True
            self.initialise()
        else:
            self._ticks += 1
        if self._waiting and self.now_msec() - self._start < self.delay_msec:
            self.status = S.RUNNING
            yield self
            return
        self._waiting = False
        yield from self.decorated.tick()
        _finish(self, self.decorated.status)
        yield self


class RunOnce(_Decorator):
    """Ticks its child until it finishes once; from then on returns that result."""

    DESCRIPTION = (
        "Ticks its child until it succeeds or fails, then returns that result for ever "
        "without ticking it (then_skip must be false: py_trees has no SKIPPED)."
    )

    def __init__(
        self, name: str, child: py_trees.behaviour.Behaviour, then_skip: bool = False
    ) -> None:
        super().__init__(name=name, child=child)
        if then_skip:
            raise ValueError(f"'then_skip': {REFUSED['_skipIf']}")
        self._done: S | None = None

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self._done is not None:
            self.status = self._done
            yield self
            return
        if self.status != S.RUNNING:
            self.initialise()
        yield from self.decorated.tick()
        status = self.decorated.status
        if status in (S.SUCCESS, S.FAILURE):
            self._done = status
        _finish(self, status)
        yield self


# ---------------------------------------------------------------------------- composites


class SequenceWithMemory(py_trees.composites.Sequence):
    """A memory sequence that, after a failure, resumes at the failed child."""

    DESCRIPTION = (
        "Ticks its children in order and resumes at the running child; after a failure it "
        "resumes at the child that failed, not at the first, also after being stopped "
        "(BT.CPP SequenceWithMemory)."
    )

    def __init__(
        self, name: str, children: list[py_trees.behaviour.Behaviour] | None = None
    ) -> None:
        super().__init__(name=name, memory=True, children=children)
        self._resume: int | None = None

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status != S.RUNNING and self._resume is not None and self.children:
            # py_trees restarts a finished sequence at its first child: pretend to run on
            self.current_child = self.children[self._resume]
            self.status = S.RUNNING
        for node in super().tick():
            if node is self:  # the last yield: a parent may not resume this generator
                current = self.current_child
                failed = self.status == S.FAILURE and current is not None
                self._resume = self.children.index(current) if failed and current else None
            yield node


class _Switch(ScopedMixin, py_trees.composites.Composite):
    """Ticks the child of the first case equal to 'variable', else the last child."""

    CASES = 0

    def __init__(
        self,
        name: str,
        children: list[py_trees.behaviour.Behaviour] | None = None,
        **params: Any,
    ) -> None:
        super().__init__(name=name, children=children)
        self.variable = str(params.get("variable", ""))
        self.cases = [params.get(f"case_{i}") for i in range(1, self.CASES + 1)]
        self.scope = _Scope()

    def _value(self) -> Any:
        text = self.variable
        if text.startswith("{") and text.endswith("}"):
            key = text[1:-1]
            return self.scope.get(key) if self.scope.exists(key) else None
        return text

    def _chosen(self) -> int:
        value = self._value()
        if value is None:
            return len(self.children) - 1
        for i, case in enumerate(self.cases):
            if case is not None and expr.equal(value, case):
                return i
        return len(self.children) - 1

    def tick(self) -> typing.Iterator[py_trees.behaviour.Behaviour]:
        if self.status != S.RUNNING:
            self.initialise()
        chosen = min(self._chosen(), len(self.children) - 1)
        child = self.children[chosen]
        for other in self.children:
            if other is not child and other.status == S.RUNNING:
                other.stop(S.INVALID)
        yield from child.tick()
        self.current_child = child
        _finish(self, child.status)
        yield self


def _switch(n: int) -> type[_Switch]:
    return type(
        f"Switch{n}",
        (_Switch,),
        {
            "CASES": n,
            "DESCRIPTION": f"Ticks the child of the first of case_1..case_{n} equal to "
            f"'variable' (a key '{{key}}'), else the last of its {n + 1} children.",
            "__doc__": f"BT.CPP Switch{n}: {n} cases and a default child.",
            "__module__": __name__,
        },
    )


Switch2, Switch3, Switch4, Switch5, Switch6 = (_switch(n) for n in SWITCH_SIZES)


class AlwaysSuccess(py_trees.behaviour.Behaviour):
    """Succeeds (BT.CPP ``AlwaysSuccess``)."""

    DESCRIPTION = "Succeeds."

    def update(self) -> S:
        return S.SUCCESS


class AlwaysFailure(py_trees.behaviour.Behaviour):
    """Fails (BT.CPP ``AlwaysFailure``)."""

    DESCRIPTION = "Fails."

    def update(self) -> S:
        return S.FAILURE


NODES: dict[str, type] = {
    "AlwaysSuccess": AlwaysSuccess,
    "AlwaysFailure": AlwaysFailure,
    "Script": Script,
    "ScriptCondition": ScriptCondition,
    "Precondition": Precondition,
    "PrePostConditions": PrePostConditions,
    "Timeout": Timeout,
    "Delay": Delay,
    "RunOnce": RunOnce,
    "SequenceWithMemory": SequenceWithMemory,
    **{
        f"Switch{n}": cls
        for n, cls in zip(SWITCH_SIZES, (Switch2, Switch3, Switch4, Switch5, Switch6), strict=True)
    },
}
"""The built-ins by the name tree files use (BT.CPP's)."""

__all__ = ["NODES", "PrePostConditions", "Precondition", "RunOnce", "Script"]
