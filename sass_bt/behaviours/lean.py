"""Lean twins of the composites and decorators the trees use: same statuses, less machinery.

A thousand robots tick their own trees every deliberation round, and py_trees' stock nodes
spend most of such a tick on bookkeeping: every ``tick()`` is a generator re-created per
node, ``Behaviour.tick`` builds ``list(Status)`` to validate the result, ``stop()`` formats
debug f-strings (``Enum.__format__``) before calling ``logging.debug``, and decorators write
``feedback_message`` f-strings. The classes here subclass the stock ones (so ``isinstance``,
``memory``, ``num_failures``, ``current_child`` and the class names stay as they were) and
tick their subtree with plain calls instead:

- :func:`tick` runs one tick of any node: a lean node's ``_run``; a plain leaf (one that
  keeps ``Behaviour.tick``) inline, skipping the empty ``initialise``/``terminate`` its class
  does not override; anything else through its own ``tick()`` generator.
- :func:`stop` stops any node the same way.

How to tick and stop the nodes of a class is looked up once per class (``_TICKS``,
``_STOPS``); composites look their children's up there directly, one call a visit, and
set a finished leaf with nothing to terminate INVALID themselves. Lean ``Retry`` and
``SuccessIsRunning`` tick with their ``update`` inline (a subclass overriding ``update``
gets the general decorator tick).

Statuses, the order of ``initialise``/``update``/``terminate`` calls and ``current_child``
are those of the stock classes (a property test ticks both side by side); what is dropped is
the debug logging, ``feedback_message`` and the unused ``iterator`` re-created on stop. A
lean node's ``tick()`` runs the whole subtree and yields only the node itself.
"""

from __future__ import annotations

import typing
from collections.abc import Callable, Iterator

import py_trees
from py_trees import common

from . import ports
from .needs import LEVELS
from .needs import NeedsPriority as _NeedsPriority
from .reflexes import RestartOnChange as _RestartOnChange

Status = common.Status
RUNNING = Status.RUNNING
SUCCESS = Status.SUCCESS
FAILURE = Status.FAILURE
INVALID = Status.INVALID
Node = py_trees.behaviour.Behaviour
_STORAGE_GET = py_trees.blackboard.Blackboard.storage.get

_PLAIN_TICK = py_trees.behaviour.Behaviour.tick
_PLAIN_STOP = py_trees.behaviour.Behaviour.stop
_NO_INIT = py_trees.behaviour.Behaviour.initialise
_NO_TERMINATE = py_trees.behaviour.Behaviour.terminate


# ------------------------------------------------------------------ ticking any node


def _plain_leaf(cls: type) -> tuple[Callable[[Node], None], Callable[[Node, Status], None]]:
    """``Behaviour.tick`` and ``Behaviour.stop`` for leaves of ``cls``, without the logging
    and the ``list(Status)``, and without calling an ``initialise`` or ``terminate`` that
    ``cls`` does not override (py_trees' own do nothing)."""
    init = cls.initialise is not _NO_INIT  # type: ignore[attr-defined]
    term = cls.terminate is not _NO_TERMINATE  # type: ignore[attr-defined]

    def run(node: Node) -> None:
        if init and node.status is not RUNNING:
            node.initialise()
        new = node.update()
        if new is not RUNNING:
            if type(new) is not Status:
                new = INVALID
            if term:
                node.terminate(new)
        node.status = new

    def halt(node: Node, new: Status) -> None:
        if term:
            node.terminate(new)
        node.status = new

    return run, halt


def _own_stop_leaf(node: Node) -> None:
    """``Behaviour.tick`` of a leaf that overrides ``stop``: its own ``stop`` is called."""
    if node.status is not RUNNING:
        node.initialise()
    new = node.update()
    if type(new) is not Status:
        new = INVALID
    if new is not RUNNING:
        node.stop(new)
    node.status = new


def _tick_generic(node: Node) -> None:
    for _ in node.tick():
        pass


def _stop_generic(node: Node, new: Status) -> None:
    node.stop(new)


class _Table(dict):
    """Node class → how to tick (or stop) its nodes, filled in at a class's first visit."""

    def __missing__(self, cls: type) -> Callable[..., None]:
        _classify(cls)
        return self[cls]


_BARE: set[type] = set()
"""Leaf classes whose stop only sets the status (no ``terminate``, no ``stop`` of their own)."""

_TICKS: dict[type, Callable[..., None]] = _Table()
_STOPS: dict[type, Callable[..., None]] = _Table()


def _classify(cls: type) -> None:
    run = getattr(cls, "_run", None)
    if run is not None:  # a lean node: its helpers directly where its methods only relay
        if run is _LeanDecorator._run:  # and its update inline where the class keeps ours
            run = _INLINE_UPDATE.get(cls.update, run)  # type: ignore[attr-defined]
        _TICKS[cls] = _DIRECT.get(run, run)
        halt = cls.stop  # type: ignore[attr-defined]
        _STOPS[cls] = _DIRECT.get(halt, halt)
        return
    if issubclass(cls, (py_trees.composites.Composite, py_trees.decorators.Decorator)):
        _TICKS[cls], _STOPS[cls] = _tick_generic, _stop_generic
        return
    ticks, stops = _plain_leaf(cls)
    if cls.stop is not _PLAIN_STOP:  # type: ignore[attr-defined]
        ticks, stops = _own_stop_leaf, _stop_generic
    elif cls.terminate is _NO_TERMINATE:  # type: ignore[attr-defined]
        _BARE.add(cls)
    _TICKS[cls] = ticks if cls.tick is _PLAIN_TICK else _tick_generic  # type: ignore[attr-defined]
    _STOPS[cls] = stops


def tick(node: Node) -> None:
    """One tick of ``node`` and its subtree (the statuses stock py_trees would give)."""
    _TICKS[type(node)](node)


def stop(node: Node, new: Status) -> None:
    """``node.stop(new)``, without the stock debug formatting where the class allows."""
    _STOPS[type(node)](node, new)


class _Lean:
    """Ticks through :func:`tick`; ``tick()`` runs the subtree and yields only the node."""

    def _run(self) -> None:
        raise NotImplementedError

    def tick_once(self) -> None:
        self._run()

    def tick(self) -> Iterator[Node]:
        self._run()
        yield typing.cast(Node, self)


# ------------------------------------------------------------------ composites


def _stop_composite(node: py_trees.composites.Composite, new: Status) -> None:
    """``Composite.stop``: lose the current child and stop the children on INVALID."""
    if new is INVALID:
        node.current_child = None
        for child in node.children:
            if child.status is not INVALID:
                if type(child) in _BARE:
                    child.status = INVALID
                else:
                    _STOPS[type(child)](child, INVALID)
    node.terminate(new)
    node.status = new


class Sequence(_Lean, py_trees.composites.Sequence):
    """``py_trees.composites.Sequence``, lean."""

    def stop(self, new_status: Status = INVALID) -> None:
        _stop_composite(self, new_status)

    def _run(self) -> None:
        children = self.children
        index = 0
        if self.status is not RUNNING:
            self.current_child = children[0] if children else None
            for child in children:
                if child.status is not INVALID:
                    if type(child) in _BARE:
                        child.status = INVALID
                    else:
                        _STOPS[type(child)](child, INVALID)
            self.initialise()
        elif self.memory and self.current_child is not None:
            index = children.index(self.current_child)
        else:
            self.current_child = children[0] if children else None
        if not children:
            self.current_child = None
            _stop_composite(self, SUCCESS)
            return
        n = len(children)
        while True:  # by index: no slice of the children copied a tick
            child = children[index]
            _TICKS[type(child)](child)
            status = child.status
            if status is not SUCCESS:
                if not self.memory:
                    for later in range(index + 1, n):
                        other = children[later]
                        if other.status is not INVALID:
                            _STOPS[type(other)](other, INVALID)
                if status is not RUNNING:
                    _stop_composite(self, status)
                else:
                    self.status = status
                return
            index += 1
            if index == n:
                break
            self.current_child = children[index]
        _stop_composite(self, SUCCESS)


class Selector(_Lean, py_trees.composites.Selector):
    """``py_trees.composites.Selector``, lean."""

    def stop(self, new_status: Status = INVALID) -> None:
        _stop_composite(self, new_status)

    def _run(self) -> None:
        children = self.children
        if self.status is not RUNNING:
            self.current_child = children[0] if children else None
            self.initialise()
        if not children:
            self.current_child = None
            _stop_composite(self, FAILURE)
            return
        if self.memory:
            assert self.current_child is not None
            index = children.index(self.current_child)
            for earlier in range(index):
                child = children[earlier]
                if child.status is not INVALID:
                    _STOPS[type(child)](child, INVALID)
        else:
            index = 0
        previous = self.current_child
        for next_index in range(index, len(children)):
            child = children[next_index]
            _TICKS[type(child)](child)
            status = child.status
            if status is RUNNING or status is SUCCESS:
                self.current_child = child
                if previous is None or previous is not child:
                    passed = False
                    for other in children:
                        if passed and other.status is not INVALID:
                            _STOPS[type(other)](other, INVALID)
                        passed = passed or other is child
                if status is SUCCESS:
                    _stop_composite(self, status)
                else:
                    self.status = status
                return
        _stop_composite(self, FAILURE)
        self.current_child = children[-1]


class NeedsPriority(_Lean, _NeedsPriority, register=False):
    """:class:`sass_bt.behaviours.needs.NeedsPriority`, lean."""

    def stop(self, new_status: Status = INVALID) -> None:
        for child in self.children:
            if child.status is RUNNING:
                _STOPS[type(child)](child, INVALID)
        self.current_child = None
        _stop_composite(self, new_status)

    _met: tuple[tuple[str, typing.Any], ...] | None = None
    """Each level's ``(storage key, default)``, lowest first; None: read through ports."""
    _met_cut: tuple[tuple[str, typing.Any], ...] = ()
    _met_for = -1
    """``_met`` cut to the levels a tree of ``_met_for`` children reads."""

    def setup_ports(self, *args: typing.Any, **kwargs: typing.Any) -> None:
        super().setup_ports(*args, **kwargs)
        names = [f"{level}_met" for level in LEVELS[:-1]]
        direct = not ports.debugging() and all(p in self._in_defaults for p in names)
        self._met = (
            tuple((self._in_keys[p], self._in_defaults[p]) for p in names) if direct else None
        )
        self._met_for = -1

    def _run(self) -> None:
        if self.status is not RUNNING:
            self.initialise()
        children = self.children
        n = len(children)
        chosen = n - 1
        met = self._met
        if met is None:
            for i in range(min(n - 1, len(LEVELS) - 1)):
                if not self.get_input(f"{LEVELS[i]}_met"):
                    chosen = i
                    break
        else:
            if n != self._met_for:  # the levels a tree of n children reads (n − 1 at most)
                self._met_cut, self._met_for = met[: max(n - 1, 0)], n
            for i, (key, default) in enumerate(self._met_cut):
                if not _STORAGE_GET(key, default):
                    chosen = i
                    break
        if n == 0:
            self.stop(SUCCESS)
            return
        level = LEVELS[chosen] if chosen < len(LEVELS) else str(chosen)
        if level != self._last_active:
            self._set_output("active_need", level)
            self._last_active = level
        child = children[chosen]
        for other in children:
            if other is not child and other.status is RUNNING:
                _STOPS[type(other)](other, INVALID)
        _TICKS[type(child)](child)
        self.current_child = child
        if child.status is RUNNING:
            self.status = RUNNING
        else:
            self.stop(child.status)


# ------------------------------------------------------------------ decorators


def _stop_decorator(node: py_trees.decorators.Decorator, new: Status) -> None:
    """``Decorator.stop``: stop the child on INVALID and whenever it is still running."""
    node.terminate(new)
    child = node.decorated
    if new is INVALID:
        _STOPS[type(child)](child, new)
    if child.status is RUNNING:
        _STOPS[type(child)](child, INVALID)
    node.status = new


def _run_decorator(node: py_trees.decorators.Decorator) -> None:
    """``Decorator.tick``: tick the child, then the decorator's own ``update``."""
    if node.status is not RUNNING:
        node.initialise()
    _TICKS[type(node.decorated)](node.decorated)
    new = node.update()
    if type(new) is not Status:
        new = INVALID
    if new is not RUNNING:
        _STOPS[type(node)](node, new)
    node.status = new


class _LeanDecorator(_Lean):
    """The tick and stop every lean decorator shares; each keeps its own ``update``."""

    def stop(self, new_status: Status) -> None:
        _stop_decorator(typing.cast(py_trees.decorators.Decorator, self), new_status)

    def _run(self) -> None:
        _run_decorator(typing.cast(py_trees.decorators.Decorator, self))


class Retry(_LeanDecorator, py_trees.decorators.Retry):
    """``py_trees.decorators.Retry``, lean (no ``feedback_message``)."""

    def update(self) -> Status:
        status = self.decorated.status
        if status is FAILURE:
            self.failures += 1
            return RUNNING if self.failures < self.num_failures else FAILURE
        return RUNNING if status is RUNNING else SUCCESS


class SuccessIsRunning(_LeanDecorator, py_trees.decorators.SuccessIsRunning):
    """``py_trees.decorators.SuccessIsRunning``, lean (no ``feedback_message``)."""

    def update(self) -> Status:
        status = self.decorated.status
        return RUNNING if status is SUCCESS else status


class RestartOnChange(_LeanDecorator, _RestartOnChange, register=False):
    """:class:`sass_bt.behaviours.reflexes.RestartOnChange`, lean."""

    def _run(self) -> None:
        epoch = self.get_input("epoch")
        if epoch != self._seen:
            if self.decorated.status is not INVALID:
                _STOPS[type(self.decorated)](self.decorated, INVALID)
            self._seen = epoch
        _run_decorator(self)


def _run_success_is_running(node: py_trees.decorators.Decorator) -> None:
    """:func:`_run_decorator` with :meth:`SuccessIsRunning.update` inline."""
    if node.status is not RUNNING:
        node.initialise()
    child = node.decorated
    _TICKS[type(child)](child)
    status = child.status
    if status is SUCCESS or status is RUNNING:
        node.status = RUNNING
        return
    _STOPS[type(node)](node, status)
    node.status = status


def _run_retry(node: py_trees.decorators.Retry) -> None:
    """:func:`_run_decorator` with :meth:`Retry.update` inline."""
    if node.status is not RUNNING:
        node.initialise()
    child = node.decorated
    _TICKS[type(child)](child)
    status = child.status
    if status is RUNNING:
        node.status = RUNNING
        return
    if status is FAILURE:
        node.failures += 1
        if node.failures < node.num_failures:
            node.status = RUNNING
            return
        new = FAILURE
    else:
        new = SUCCESS
    _STOPS[type(node)](node, new)
    node.status = new


_INLINE_UPDATE: dict[Callable[..., Status], Callable[..., None]] = {
    SuccessIsRunning.update: _run_success_is_running,
    Retry.update: _run_retry,
}
"""A lean decorator's ``update`` → the tick that runs it inline (one call less a visit)."""

_DIRECT: dict[Callable[..., None], Callable[..., None]] = {
    Sequence.stop: _stop_composite,
    Selector.stop: _stop_composite,
    _LeanDecorator.stop: _stop_decorator,
    _LeanDecorator._run: _run_decorator,
}
"""A lean method that only calls a helper → that helper (one call less a visit)."""

LEAN: dict[type, type] = {
    py_trees.composites.Sequence: Sequence,
    py_trees.composites.Selector: Selector,
    py_trees.decorators.Retry: Retry,
    py_trees.decorators.SuccessIsRunning: SuccessIsRunning,
    _NeedsPriority: NeedsPriority,
    _RestartOnChange: RestartOnChange,
}
"""Stock class → its lean twin; the tree builder substitutes them."""


def lean_class(cls: type) -> type:
    """The lean twin of ``cls``, or ``cls`` itself when it has none."""
    return LEAN.get(cls, cls)
