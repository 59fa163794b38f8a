"""Record every node's status over a run, to colour tree diagrams by status at a tick.

Only changes are kept: a robot's node that stays RUNNING for a thousand ticks costs one
entry. Nodes are keyed by the stable instance path :func:`build.build_tree` gives them
(``Robot/tick/needs/teaming/...``), the same path the renderers use, so a recording made
with one build of a tree file colours any rendering of that file.

File layout (gzip JSON)::

    {"format": 1, "statuses": ["INVALID", "RUNNING", "SUCCESS", "FAILURE"],
     "robots": {"3": {"paths": [...], "changes": [[tick, path_index, status_index], ...]}}}
"""

from __future__ import annotations

import functools
import gzip
import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import py_trees

from ..errors import SassError
from .build import tree_path

FILE_NAME = "tree_status.json.gz"
FORMAT = 1
STATUSES = ("INVALID", "RUNNING", "SUCCESS", "FAILURE")
_INDEX = {id(py_trees.common.Status(s)): i for i, s in enumerate(STATUSES)}
"""Status index by the member's identity: an Enum member hashes in Python, ``id`` in C, and
the recorder looks up every node of every tree after every tick."""


def node_paths(
    root: py_trees.behaviour.Behaviour,
) -> list[tuple[str, py_trees.behaviour.Behaviour]]:
    """(path, node) for every node, pre-order; paths from the builder, else from names."""
    out: list[tuple[str, py_trees.behaviour.Behaviour]] = []

    def walk(node: py_trees.behaviour.Behaviour, parent: str) -> None:
        path = tree_path(node) or (f"{parent}/{node.name}" if parent else node.name)
        out.append((path, node))
        for child in node.children:
            walk(child, path)

    walk(root, "")
    return out


class StatusRecorder:
    """Node statuses of the robots' trees over a run, stamped with the simulation tick.

    ``roots[k]`` is the tree of robot ``k + 1`` (as :attr:`Simulation.trees`); ``robots``
    limits the recording to those robot ids. Record either with :meth:`snapshot` after each
    tick, or with a py_trees visitor per robot (:meth:`visitor`) that records after each
    tick of that robot's tree (several per simulation tick when robots deliberate in rounds;
    the last one of a tick is the status at its end).
    """

    def __init__(
        self,
        roots: list[py_trees.behaviour.Behaviour],
        robots: Sequence[int] | None = None,
    ) -> None:
        wanted = set(robots) if robots is not None else None
        self._robots: list[tuple[int, list[py_trees.behaviour.Behaviour], list[int]]] = []
        self._paths: dict[int, list[str]] = {}
        self._changes: dict[int, list[list[int]]] = {}
        self._seen: dict[int, list[py_trees.common.Status]] = {}
        for k, root in enumerate(roots):
            rid = k + 1
            if wanted is not None and rid not in wanted:
                continue
            pairs = node_paths(root)
            self._paths[rid] = [p for p, _ in pairs]
            self._changes[rid] = []
            self._robots.append((rid, [n for _, n in pairs], [-1] * len(pairs)))

    def snapshot(self, tick: int) -> None:
        """Record every status that changed since the last snapshot."""
        for rid, nodes, last in self._robots:
            self._record(rid, nodes, last, tick)

    def _record(
        self, rid: int, nodes: list[py_trees.behaviour.Behaviour], last: list[int], tick: int
    ) -> None:
        now = [node.status for node in nodes]
        if now == self._seen.get(rid):
            return  # most ticks change nothing: one comparison of identities in C
        self._seen[rid] = now
        changes = self._changes[rid]
        index = _INDEX
        for i, status in enumerate(now):
            s = index[id(status)]
            if s != last[i]:
                last[i] = s
                changes.append([tick, i, s])

    def after_tick(self, robot: int, *, clock: Callable[[], int]) -> Callable[[], None]:
        """What :meth:`visitor` does after each tick of robot ``robot``'s tree, as a plain
        callable: a tree that calls it needs no py_trees visitor walk over every node."""
        entry = self._entry(robot)
        if entry is None:
            return _nothing  # a robot not recorded
        return functools.partial(self._record_now, *entry, clock)

    def _record_now(
        self,
        rid: int,
        nodes: list[py_trees.behaviour.Behaviour],
        last: list[int],
        clock: Callable[[], int],
    ) -> None:
        self._record(rid, nodes, last, clock())

    def visitor(self, robot: int, *, clock: Callable[[], int]) -> py_trees.visitors.VisitorBase:
        """A visitor for robot ``robot``'s :class:`py_trees.trees.BehaviourTree`: after each
        tick of it, record what changed, stamped ``clock()`` (the simulation tick)."""
        entry = self._entry(robot)
        if entry is None:
            return py_trees.visitors.VisitorBase()  # a robot not recorded: nothing to do
        return _Visitor(self, *entry, clock)

    def _entry(
        self, robot: int
    ) -> tuple[int, list[py_trees.behaviour.Behaviour], list[int]] | None:
        """Robot ``robot``'s id, recorded nodes and their last statuses; None if not recorded."""
        for entry in self._robots:
            if entry[0] == robot:
                return entry
        return None

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "statuses": list(STATUSES),
            "robots": {
                str(rid): {"paths": self._paths[rid], "changes": self._changes[rid]}
                for rid, _, _ in self._robots
            },
        }

    def write(self, path: str | Path) -> None:
        """Write the recording as gzip JSON (conventionally ``tree_status.json.gz``)."""
        # a fresh tree of lists and ints: no cycle to look for (a third faster)
        data = json.dumps(self.to_json(), separators=(",", ":"), check_circular=False).encode()
        with gzip.open(path, "wb", compresslevel=6) as fh:
            fh.write(data)


class _Visitor(py_trees.visitors.VisitorBase):
    """Records one robot's statuses after each tick of its tree (py_trees calls ``run``
    on every node after the tick, then ``finalise``)."""

    def __init__(
        self,
        recorder: StatusRecorder,
        rid: int,
        nodes: list[py_trees.behaviour.Behaviour],
        last: list[int],
        clock: Callable[[], int],
    ) -> None:
        super().__init__(full=True)
        self._recorder = recorder
        self._rid = rid
        self._nodes = nodes
        self._last = last
        self._clock = clock

    def finalise(self) -> None:
        self._recorder._record(self._rid, self._nodes, self._last, self._clock())


def _nothing() -> None:
    return None


def read_recording(path: str | Path) -> dict[str, Any]:
    p = Path(path)
    if p.is_dir():
        p = p / FILE_NAME
    try:
        with gzip.open(p, "rb") as fh:
            data = json.loads(fh.read().decode())
    except FileNotFoundError:
        raise SassError(
            "no recorded tree statuses",
            file=str(p),
            fix=f"the run must write {FILE_NAME} (a StatusRecorder) into its --out directory",
        ) from None
    except (OSError, ValueError) as exc:
        raise SassError(f"not a tree status recording: {exc}", file=str(p)) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise SassError(f"unsupported recording format {data.get('format')!r}", file=str(p))
    return data


def load_statuses(path: str | Path, robot: int, tick: int) -> dict[str, str]:
    """Each node's status (``SUCCESS``...) of robot ``robot`` at the end of tick ``tick``.

    ``path`` is the recording or the run directory holding :data:`FILE_NAME`.
    """
    data = read_recording(path)
    robots = data["robots"]
    entry = robots.get(str(robot))
    if entry is None:
        known = ", ".join(sorted(robots, key=int)) or "none"
        raise SassError(f"robot {robot} was not recorded", file=str(path), fix=f"recorded: {known}")
    names = data["statuses"]
    paths = entry["paths"]
    changes = entry["changes"]
    if changes and tick < changes[0][0]:
        raise SassError(
            f"tick {tick} is before the recording starts (tick {changes[0][0]})",
            file=str(path),
            fix=f"use a tick from {changes[0][0]} to {changes[-1][0]} or later",
        )
    state = ["INVALID"] * len(paths)
    for t, i, s in changes:
        if t > tick:
            break
        state[i] = names[s]
    return dict(zip(paths, state, strict=True))
