"""Negotiation (Alg. 2) and agreement (Alg. 3): priority laws, queues and their comparison.

A law is the robot's hierarchical needs order queue ``q_n``: a list of sort keys, most
important first. Alg. 2 sorts the unsorted queue with ``q_n.first`` and, on every conflict,
again with one more key (``q_n.next``). The last key is the robot id, so once every key is
in use, robots holding the same data always agree.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import io
import math
import operator
import pickle
from collections.abc import Callable, Mapping, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import geometry
from .comm.graph import _labels, groups
from .planning.api import RobotInfo

SortKey = Callable[[RobotInfo], Any]


def _battery(resolution: float) -> Callable[[float], float]:
    if resolution <= 0:
        return lambda b: b
    return lambda b: float(int(b // resolution)) * resolution


_LAWS_MADE: dict[tuple[Any, ...], list[SortKey]] = {}


def law_keys(
    law: str,
    *,
    task_rank: Mapping[int, int],
    battery_resolution: float,
    stall_patience: int = 0,
    joint: bool = False,
) -> list[SortKey]:
    """The needs-order keys of ``law``: basic need (energy), teaming need (task priority).

    ``joint`` folds the law into one key, as the authors' code sorts: (task rank, battery,
    id) for the T+ laws, (battery, id) for the others. Robots holding the same data then
    agree at the first sort; without it (``stepwise``) each conflict adds the next key.

    With ``stall_patience`` > 0 the basic need also covers time: a robot held still short of
    its goal for that many ticks goes ahead of every robot that was not (longest first),
    whatever the law, so that no set waits on the same head for ever.

    Equal arguments give the same key functions (each robot asks every tick), which lets
    ``sort_queue`` remember the keys it computed for a datum.
    """
    made = (law, tuple(task_rank.items()), battery_resolution, stall_patience, joint)
    keys = _LAWS_MADE.get(made)
    if keys is None:
        if len(_LAWS_MADE) >= 64:
            _LAWS_MADE.clear()
        keys = _LAWS_MADE[made] = _law_keys(
            law,
            task_rank=dict(task_rank),
            battery_resolution=battery_resolution,
            stall_patience=stall_patience,
            joint=joint,
        )
    return list(keys)


def _law_keys(
    law: str,
    *,
    task_rank: Mapping[int, int],
    battery_resolution: float,
    stall_patience: int,
    joint: bool,
) -> list[SortKey]:
    gauge = _battery(battery_resolution)
    last = len(task_rank) + 1

    def task(r: RobotInfo) -> float:
        return float(task_rank.get(r.task, last)) if r.task is not None else float(last)

    def low(r: RobotInfo) -> float:
        return gauge(r.battery)

    def high(r: RobotInfo) -> float:
        return -gauge(r.battery)

    def ident(r: RobotInfo) -> float:
        return float(r.id)

    table: dict[str, list[SortKey]] = {
        "Low_E": [low, ident],
        "High_E": [high, ident],
        "T+Low_E": [task, low, ident],
        "T+High_E": [task, high, ident],
        "ID": [ident],
    }
    keys = table[law]
    if joint and len(keys) > 1:
        parts = tuple(keys)

        def one_key(r: RobotInfo) -> tuple[float, ...]:
            return tuple(k(r) for k in parts)

        keys = [one_key]
    if stall_patience > 0:
        first = keys[0]

        def first_with_time(r: RobotInfo) -> Any:
            late = -float(r.stalled) if r.stalled >= stall_patience else 0.0
            return (late, first(r))

        keys = [first_with_time, *keys[1:]]
    return keys


LAWS = ("Low_E", "High_E", "T+Low_E", "T+High_E", "ID")


def sort_queue(
    unsorted: Sequence[RobotInfo], keys: Sequence[SortKey], level: int
) -> tuple[RobotInfo, ...]:
    """Stable sort of the robot's unsorted queue with the first ``level + 1`` keys.

    Robots that tie on the keys in use keep the order in which this robot lists them (itself
    first, then the others by id), which differs from robot to robot: that is what makes an
    under-specified sort a conflict for the agreement to find.
    """
    used = tuple(keys[: level + 1])
    if len(unsorted) >= _LARGE:
        order = _memo(used).order(unsorted)
        if order is not None:
            return operator.itemgetter(*order.tolist())(unsorted)
    return tuple(sorted(unsorted, key=lambda r: tuple(k(r) for k in used)))


_LARGE = 64  # below this a plain sort is cheaper than looking keys up
_MEMO_ROWS = 1 << 17


class _KeyMemo:
    """The sort keys already computed for robot data, found by the datum's identity.

    A group of n robots sorts the same n data n times a round; computing each key once and
    sorting an array of them is what keeps that affordable. Data are frozen, and the memo
    holds a reference to every datum it indexes, so an identity is never reused while known.
    Keys that are not plain numbers (or tuples of them) are left to the generic sort.
    """

    def __init__(self, used: tuple[SortKey, ...]) -> None:
        self.used = used
        self.index: dict[int, int] = {}
        self.held: list[RobotInfo] = []
        self.table = np.empty((0, 0))
        self.width = -1

    def order(self, unsorted: Sequence[RobotInfo]) -> NDArray[np.intp] | None:
        try:
            rows = list(map(self.index.__getitem__, map(id, unsorted)))
        except KeyError:
            if not self._learn(unsorted):
                return None
            rows = list(map(self.index.__getitem__, map(id, unsorted)))
        keys = self.table[rows]
        # lexsort is stable and sorts by its last key first: ties keep the robot's order.
        return np.lexsort(keys.T[::-1])

    def _learn(self, unsorted: Sequence[RobotInfo]) -> bool:
        fresh: list[RobotInfo] = []
        seen: set[int] = set()
        for r in unsorted:
            if type(r) is not RobotInfo:
                return False
            if id(r) not in self.index and id(r) not in seen:
                seen.add(id(r))
                fresh.append(r)
        rows: list[tuple[float, ...]] = []
        for r in fresh:
            row = _flat(tuple(k(r) for k in self.used))
            if row is None or (self.width >= 0 and len(row) != self.width):
                return False
            self.width = len(row)
            rows.append(row)
        start = len(self.held)
        if start + len(rows) > _MEMO_ROWS:
            self.index.clear()
            self.held.clear()
            self.table = np.empty((0, 0))
            start = 0
        need = start + len(rows)
        if need > self.table.shape[0]:
            grown = np.empty((max(need, 2 * self.table.shape[0], 1024), self.width))
            if start:
                grown[:start] = self.table[:start]
            self.table = grown
        self.table[start:need] = np.array(rows, dtype=float).reshape(len(rows), self.width)
        for offset, r in enumerate(fresh):
            self.index[id(r)] = start + offset
        self.held.extend(fresh)
        return True


def _flat(key: tuple[Any, ...]) -> tuple[float, ...] | None:
    """A key as the floats it compares by (a nested tuple compares item by item)."""
    out: list[float] = []
    for part in key:
        items = part if type(part) is tuple else (part,)
        for item in items:
            if type(item) is not float and type(item) is not int:
                return None
            value = float(item)
            if value != value or (type(item) is int and value != item):
                return None  # NaN never ties; big ints lose precision as floats
            out.append(value)
    return tuple(out)


_MEMOS: dict[tuple[SortKey, ...], _KeyMemo] = {}


def _memo(used: tuple[SortKey, ...]) -> _KeyMemo:
    memo = _MEMOS.get(used)
    if memo is None:
        if len(_MEMOS) >= 16:
            _MEMOS.clear()
        memo = _MEMOS[used] = _KeyMemo(used)
    return memo


def agreement(own: object, received: Sequence[object]) -> int:
    """Alg. 3: the number of received queues/plans that differ from the robot's own.

    Zero means "end": execute the atomic operation. Anything else is a conflict.
    """
    if type(own) is tuple and type(received) is tuple:
        # Items are (queue, plan) tuples: for them ``!=`` is ``not ==``. A big group sends
        # every robot the same n item objects, so each item's equality class is looked up
        # by identity (one hash of its content, ever) instead of compared n times.
        if len(received) >= _LARGE:
            if len(_BY_ID) + len(received) >= _MEMO_ROWS:
                _BY_ID.clear()
                _CLASS_OF.clear()
                _CLASSES.clear()
            mine = _equality_class(own)
            if mine is not None:
                # Items seen before are looked up by identity in C (map over dict.get); the
                # first sight of an item numbers it in Python.
                classes = list(map(_CLASS_OF.get, map(id, received)))
                if None in classes:
                    classes = list(map(_equality_class, received))
                if None not in classes:
                    return len(received) - classes.count(mine)
        return len(received) - received.count(own)
    return sum(1 for item in received if item != own)


def plan_digest(plan: object) -> int:
    """A plan's identity that every process and run computes alike.

    Python's ``hash`` is salted for ``str`` (``PYTHONHASHSEED``) and is an address for
    ``None``, so robots in separate processes could not compare it. This is blake2b over
    a canonical pickle of ``plan``: sets sorted, dataclasses as their name and fields,
    numpy values as their bytes; equal plans digest equal in any process.
    """
    buf = io.BytesIO()
    pickler = pickle.Pickler(buf, protocol=5)
    pickler.fast = True  # no memo: equal content pickles alike however objects are shared
    pickler.dump(_canonical(plan))
    raw = hashlib.blake2b(buf.getvalue(), digest_size=8).digest()
    return int.from_bytes(raw, "big", signed=True)


def ranking_digest(ranked: Sequence[object], tasks: object = None) -> int:
    """The identity of a ranking (and the tasks it is for) that every process computes alike.

    blake2b over the items' own :func:`plan_digest` values in order, then the tasks': equal
    rankings digest equal, and each item is digested once however many robots rank it (a
    swarm's robots each rank the same thousand data in their own order at a selection).
    """
    if len(_ITEM_DIGESTS) >= _MEMO_ROWS:
        _ITEM_DIGESTS.clear()
        _DIGEST_OF.clear()
    # Items digested before are looked up by identity in C; new ones are digested here.
    known = list(map(_DIGEST_OF.get, map(id, ranked)))
    parts = [_item_digest(item) for item in ranked] if None in known else cast(list[bytes], known)
    parts.append(b"|")
    if tasks is not None:
        parts.append(_item_digest(tasks))
    raw = hashlib.blake2b(b"".join(parts), digest_size=8).digest()
    return int.from_bytes(raw, "big", signed=True)


_ITEM_DIGESTS: dict[int, tuple[object, bytes]] = {}
"""Item digests by identity; each entry keeps its item alive, so no identity is reused."""
_DIGEST_OF: dict[int, bytes] = {}
"""The digests of :data:`_ITEM_DIGESTS` alone, by identity."""


def _item_digest(item: object) -> bytes:
    hit = _ITEM_DIGESTS.get(id(item))
    if hit is not None:
        return hit[1]
    raw = plan_digest(item).to_bytes(8, "big", signed=True)
    _ITEM_DIGESTS[id(item)] = (item, raw)
    _DIGEST_OF[id(item)] = raw
    return raw


_PLAIN = frozenset({int, float, bool, str, bytes, type(None)})
_FIELDS: dict[type, tuple[str, ...]] = {}


def _canonical(obj: object) -> object:
    """``obj`` as nested tuples of plain values whose pickle does not depend on the process."""
    t = type(obj)
    if t in _PLAIN:
        return obj
    if t is tuple or t is list:
        seq: Sequence[object] = obj  # type: ignore[assignment]
        if seq and dataclasses.is_dataclass(seq[0]):
            return _rows(seq)
        return tuple(map(_canonical, seq))
    if t is frozenset or t is set:
        items = [_canonical(x) for x in obj]  # type: ignore[attr-defined]
        return ("set", tuple(sorted(items, key=repr)))
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return (t.__name__, *(_canonical(getattr(obj, n)) for n in _field_names(t)))
    if isinstance(obj, np.ndarray):
        arr = np.ascontiguousarray(obj)
        return ("ndarray", arr.dtype.str, arr.shape, arr.tobytes())
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"no stable digest for a {t.__qualname__}")


def _field_names(t: type) -> tuple[str, ...]:
    names = _FIELDS.get(t)
    if names is None:
        names = _FIELDS[t] = tuple(f.name for f in dataclasses.fields(t))
    return names


def _rows(seq: Sequence[object]) -> object:
    """A sequence of one dataclass (robot data, tasks) column by column: plain columns as
    they are, the others value by value (a swarm's data is digested every tick)."""
    t = type(seq[0])
    if any(type(x) is not t for x in seq):
        return tuple(map(_canonical, seq))
    names = _field_names(t)
    columns = []
    for name in names:
        column: tuple[Any, ...] = tuple(map(operator.attrgetter(name), seq))
        kinds = set(map(type, column))
        if kinds == {tuple} or kinds == {frozenset}:
            inner = {type(v) for item in column for v in item}
            if kinds == {frozenset} and inner <= _PLAIN:
                # A set of at most one value needs no sort.
                column = tuple(("set", tuple(v)) if len(v) < 2 else _canonical(v) for v in column)
                kinds = inner
            elif kinds == {tuple}:
                kinds = inner
        if not kinds <= _PLAIN:
            column = tuple(map(_canonical, column))
        columns.append(column)
    return ("rows", t.__name__, names, tuple(columns))


_BY_ID: dict[int, tuple[object, int]] = {}
_CLASS_OF: dict[int, int] = {}
"""The numbers of :data:`_BY_ID` alone, by identity (its entries keep the items alive)."""
_CLASSES: dict[object, int] = {}


def _equality_class(item: object) -> int | None:
    """A number shared by exactly the items equal to ``item`` (``None``: not hashable).

    Keyed by identity first; the table keeps every item it numbers alive, so an identity is
    never reused while known. Equal items hash equal, so equal items get the same number.
    """
    hit = _BY_ID.get(id(item))
    if hit is not None:
        return hit[1]
    try:
        number = _CLASSES.setdefault(item, len(_CLASSES))
    except TypeError:
        return None
    _BY_ID[id(item)] = (item, number)
    _CLASS_OF[id(item)] = number
    return number


def task_ranks(priorities: Mapping[int, int]) -> dict[int, int]:
    """Rank of each task id (1 = most urgent) from its priority number, ties by id."""
    order = sorted(priorities, key=lambda tid: (priorities[tid], tid))
    return {tid: k + 1 for k, tid in enumerate(order)}


# --------------------------------------------------------------------------- routing sets


def step_rectangles(
    positions: NDArray[np.float64], steps: NDArray[np.float64], radii: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Each robot's next step as the authors project it: the rectangle its disc sweeps.

    Returns centres, unit axes (along the step) and half extents (along, across). A robot
    that does not step gets the square around its disc.
    """
    pos = np.asarray(positions, dtype=float).reshape(-1, 2)
    step = np.asarray(steps, dtype=float).reshape(-1, 2)
    rad = np.asarray(radii, dtype=float).reshape(-1)
    length = np.hypot(step[:, 0], step[:, 1])
    safe = np.where(length > 0, length, 1.0)
    axis = np.where((length > 0)[:, None], step / safe[:, None], np.array([1.0, 0.0]))
    centre = pos + step / 2.0
    half = np.column_stack((rad + length / 2.0, rad))
    return centre, axis, half


_KD_PAIRS_ABOVE = 64
"""Above this many rectangles their candidate pairs come from a k-d tree, not every pair."""


def rectangle_pairs(positions: ArrayLike, steps: ArrayLike, radii: ArrayLike) -> NDArray[np.intp]:
    """Index pairs ``i < j`` whose step rectangles intersect (separating axis test)."""
    pos, step, rad = _rectangle_inputs(positions, steps, radii)
    if len(pos) <= _FEW_RECTANGLES:
        few = _few_rectangle_pairs(pos.tolist(), step.tolist(), rad.tolist())
        if few is not None:
            return np.array(few, dtype=np.intp).reshape(-1, 2)
    return _rectangle_pairs(pos, step, rad)


def _rectangle_inputs(
    positions: ArrayLike, steps: ArrayLike, radii: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    pos = np.asarray(positions, dtype=float).reshape(-1, 2)
    step = np.asarray(steps, dtype=float).reshape(-1, 2)
    rad = np.asarray(radii, dtype=float).reshape(-1)
    return pos, step, rad


def _rectangle_pairs(
    positions: NDArray[np.float64], steps: NDArray[np.float64], radii: NDArray[np.float64]
) -> NDArray[np.intp]:
    """:func:`rectangle_pairs` on arrays: every pair at once (the reference of the Python
    path, and the path for many rectangles)."""
    centre, axis, half = step_rectangles(positions, steps, radii)
    n = len(centre)
    if n < 2:
        return np.empty((0, 2), dtype=np.intp)
    reach = np.hypot(half[:, 0], half[:, 1])
    if n > _KD_PAIRS_ABOVE:  # a k-d tree's candidates: a superset of the near pairs, in order
        candidates = geometry.candidate_pairs(centre, 2.0 * float(reach.max()))
        i, j = candidates[:, 0], candidates[:, 1]
    else:
        i, j = _upper_pairs(n)
    d = centre[j] - centre[i]
    near = np.hypot(d[:, 0], d[:, 1]) <= reach[i] + reach[j]
    if not near.any():  # no two rectangles within reach: nothing to test on the four axes
        return np.empty((0, 2), dtype=np.intp)
    i, j, d = i[near], j[near], d[near]
    normal = np.column_stack((-axis[:, 1], axis[:, 0]))
    # The four separating axes of every pair at once, stacked on a leading axis: the same
    # products and sums, element by element, as one axis at a time.
    ai, ni, aj, nj = axis[i], normal[i], axis[j], normal[j]
    tests = np.stack((ai, ni, aj, nj))
    extent_i = half[i, 0] * np.abs(_dots(ai[None], tests)) + half[i, 1] * np.abs(
        _dots(ni[None], tests)
    )
    extent_j = half[j, 0] * np.abs(_dots(aj[None], tests)) + half[j, 1] * np.abs(
        _dots(nj[None], tests)
    )
    apart = (np.abs(_dots(d[None], tests)) >= extent_i + extent_j).any(axis=0)
    return np.column_stack((i[~apart], j[~apart])).astype(np.intp)


_FEW_RECTANGLES = 40
"""Up to this many rectangles their pairs are found on Python floats: numpy's cost per call,
not the arithmetic, is most of the array path's time at this size."""

_NEAR = (1.0 - 1e-12) ** 2


def _few_rectangle_pairs(
    pos: Sequence[Sequence[float]], step: Sequence[Sequence[float]], rad: Sequence[float]
) -> list[tuple[int, int]] | None:
    """:func:`_rectangle_pairs` on Python floats: the same pairs in the same order.

    Most pairs are far apart, so a pre-test on approximate reaches (``math.sqrt``) drops
    those farther apart than the sum of their reaches by a relative margin of 1e-12, which
    no rounding of ``sqrt`` against ``np.hypot`` can close, and a sweep along the wider
    axis skips most of them untested. The rest are decided by the array path's operations
    in its order (``+ - * / abs`` and comparisons round alike on floats and float64, and
    ``np.hypot`` of two floats is its elementwise value). ``None``: data the pre-test
    cannot vouch for (a reach below 1e-100 or above 1e100, a coordinate beyond 1e300, or
    not a number).
    """
    n = len(pos)
    if n < 2:
        return []
    xs: list[float] = []
    ys: list[float] = []
    reach: list[float] = []
    for (px, py), (sx, sy), r in zip(pos, step, rad, strict=True):
        x, y = px + sx / 2.0, py + sy / 2.0
        h0 = r + math.sqrt(sx * sx + sy * sy) / 2.0
        rr = math.sqrt(h0 * h0 + r * r)
        if not (1e-100 < rr < 1e100 and -1e300 < x < 1e300 and -1e300 < y < 1e300):
            return None
        xs.append(x)
        ys.append(y)
        reach.append(rr)
    near = geometry.reach_pairs(xs, ys, reach)
    if not near:
        return []
    rects = {k: _exact_rectangle(pos[k], step[k], rad[k]) for k in {k for ab in near for k in ab}}
    pairs: list[tuple[int, int]] = []
    for a, b in near:
        ra, rb = rects[a], rects[b]
        xa, ya, aax, aay, nax, nay, h0a, h1a = ra
        xb, yb, abx, aby, nbx, nby, h0b, h1b = rb
        dx, dy = xb - xa, yb - ya
        s = reach[a] + reach[b]
        if not dx * dx + dy * dy < s * s * _NEAR and not _within_reach(dx, dy, ra[6:], rb[6:]):
            continue
        for tx, ty in ((aax, aay), (nax, nay), (abx, aby), (nbx, nby)):
            extent_a = h0a * abs(aax * tx + aay * ty) + h1a * abs(nax * tx + nay * ty)
            extent_b = h0b * abs(abx * tx + aby * ty) + h1b * abs(nbx * tx + nby * ty)
            if abs(dx * tx + dy * ty) >= extent_a + extent_b:
                break
        else:
            pairs.append((a, b))
    return pairs


def _within_reach(dx: float, dy: float, half_a: Sequence[float], half_b: Sequence[float]) -> bool:
    """The array path's ``hypot(d) <= reach_a + reach_b``, for a pair too close to call."""
    reach_a = float(np.hypot(half_a[0], half_a[1]))
    return float(np.hypot(dx, dy)) <= reach_a + float(np.hypot(half_b[0], half_b[1]))


def _exact_rectangle(p: Sequence[float], s: Sequence[float], r: float) -> tuple[float, ...]:
    """A step rectangle as :func:`step_rectangles` makes it: centre, axis, normal and
    half extents."""
    sx, sy = s
    length = float(np.hypot(sx, sy)) if sx != 0.0 or sy != 0.0 else 0.0
    if length > 0:
        ax, ay = sx / length, sy / length
    else:
        ax, ay = 1.0, 0.0
    h0 = r + length / 2.0
    return (p[0] + sx / 2.0, p[1] + sy / 2.0, ax, ay, -ay, ax, h0, r)


@functools.lru_cache(maxsize=_KD_PAIRS_ABOVE + 1)
def _upper_pairs(n: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """``np.triu_indices(n, k=1)``, made once per size (read only: callers index with it)."""
    i, j = np.triu_indices(n, k=1)
    i.flags.writeable = False
    j.flags.writeable = False
    return i, j


def _dots(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Row-wise dot products of 2-vectors, ``a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]``."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def rectangle_conflict_sets(
    positions: ArrayLike, steps: ArrayLike, radii: ArrayLike, moving: ArrayLike
) -> list[NDArray[np.intp]]:
    """The authors' conflict sets: the connected sets of intersecting step rectangles.

    Robots that do not route (``moving`` False: seated, standing) take part as the squares
    around their discs, so two routing robots that both touch one seated robot share a set,
    as in the authors' loop, where seated robots keep broadcasting. Only sets holding a
    routing robot are returned, each sorted by index.
    """
    pos, step, rad = _rectangle_inputs(positions, steps, radii)
    flags = np.asarray(moving, dtype=bool)
    if len(pos) <= _FEW_RECTANGLES:
        few = _few_rectangle_pairs(pos.tolist(), step.tolist(), rad.tolist())
        if few is not None:
            sets = _pair_sets(len(pos), few, flags.tolist())
            return [np.array(members, dtype=np.intp) for members in sets]
    sets_ = conflict_sets(len(pos), _rectangle_pairs(pos, step, rad))
    return [members for members in sets_ if flags[members].any()]


def rectangle_conflict_lists(
    positions: Sequence[Sequence[float]],
    steps: Sequence[Sequence[float]],
    radii: Sequence[float],
    moving: Sequence[bool],
) -> list[list[int]]:
    """:func:`rectangle_conflict_sets` of data held as Python floats (a robot's route
    proposals), as lists: up to :data:`_FEW_RECTANGLES` no array is made of them."""
    if len(positions) <= _FEW_RECTANGLES:
        few = _few_rectangle_pairs(positions, steps, radii)
        if few is not None:
            return _pair_sets(len(positions), few, moving)
    return [
        members.tolist()
        for members in rectangle_conflict_sets(
            np.array(positions, dtype=float),
            np.array(steps, dtype=float),
            np.array(radii, dtype=float),
            np.array(moving, dtype=bool),
        )
    ]


def _pair_sets(n: int, pairs: list[tuple[int, int]], moving: Sequence[bool]) -> list[list[int]]:
    """:func:`conflict_sets` of pairs ``i < j`` as lists (the same union-find), only those
    holding a ``moving`` member."""
    if not pairs:
        return []
    members: list[list[int]] = [[] for _ in range(n)]
    for k, label in enumerate(_labels(n, [i for i, _ in pairs], [j for _, j in pairs])):
        members[label].append(k)
    return [m for m in members if len(m) >= 2 and any(moving[k] for k in m)]


ROUTE_MARGIN = 1e-6
"""Swept discs closer than the sum of their radii plus this are a potential collision."""


def conflict_sets(n: int, pairs: ArrayLike) -> list[NDArray[np.intp]]:
    """The connected sets of two or more of the conflict graph on ``0 … n−1``.

    Each set is sorted and the list by smallest member, so every robot that merges the
    same pairs agrees on the same sets (the authors' Union-Find, as graph components).
    """
    return groups(n, pairs, min_size=2)


def routing_conflict_sets(
    positions: NDArray[np.float64],
    steps: NDArray[np.float64],
    radii: NDArray[np.float64],
    deviating: NDArray[np.bool_],
) -> list[NDArray[np.intp]]:
    """Conflict sets of route proposals: every potential collision of the straight steps,
    and each robot that will not take its straight step (``deviating``, or in a potential
    collision) linked to every robot it could reach this tick.

    Such a robot may move anywhere within one step, so robots whose moves can interact
    always plan together and no plan rests on a neighbour's straight step that will not
    happen. A deviating robot linked to no one is a set of its own.
    """
    n = len(positions)
    flags = np.array(deviating, dtype=bool)
    if n < 2:
        pairs = np.zeros((0, 2), dtype=np.intp)
    else:
        pairs = geometry.potential_conflicts(positions, steps, radii, margin=ROUTE_MARGIN)
    flags[pairs.ravel()] = True
    if not flags.any():
        return []
    reach = 2.0 * float(np.max(radii)) + 2.0 * float(np.hypot(steps[:, 0], steps[:, 1]).max())
    close = geometry.potential_conflicts(positions, np.zeros_like(positions), np.full(n, reach / 2))
    close = close[flags[close[:, 0]] | flags[close[:, 1]]]
    sets = conflict_sets(n, np.concatenate([pairs, close]))
    grouped = np.zeros(n, dtype=bool)
    for members in sets:
        grouped[members] = True
    return sets + [np.array([i], dtype=np.intp) for i in np.flatnonzero(flags & ~grouped).tolist()]


_FEW_PROPOSALS = 64
"""Up to this many proposals their routing conflict sets are found on Python floats."""


def routing_conflict_lists(
    positions: Sequence[Sequence[float]],
    steps: Sequence[Sequence[float]],
    radii: Sequence[float],
    deviating: Sequence[bool],
) -> list[list[int]]:
    """:func:`routing_conflict_sets` of data held as Python floats (a robot's route
    proposals), as lists: up to :data:`_FEW_PROPOSALS` no array is made of them."""
    n = len(positions)
    few = _few_routing_sets(positions, steps, radii, deviating) if n <= _FEW_PROPOSALS else None
    if few is not None:
        return few
    return [
        members.tolist()
        for members in routing_conflict_sets(
            np.array(positions, dtype=float).reshape(-1, 2),
            np.array(steps, dtype=float).reshape(-1, 2),
            np.array(radii, dtype=float),
            np.array(deviating, dtype=bool),
        )
    ]


def _few_routing_sets(
    positions: Sequence[Sequence[float]],
    steps: Sequence[Sequence[float]],
    radii: Sequence[float],
    deviating: Sequence[bool],
) -> list[list[int]] | None:
    """:func:`routing_conflict_sets` on Python floats (``None``: data it cannot vouch for).

    The robots within reach of a flagged one are what ``potential_conflicts`` finds of
    discs of radius ``reach / 2`` standing still: centres closer than ``reach``, as
    ``sqrt(dx*dx + dy*dy) < reach / 2 + reach / 2`` (the swept distance without motion).
    ``reach`` needs the longest step as ``np.hypot`` has it: asked of the steps that may be
    the longest (within a relative 1e-12 of the longest by ``sqrt``) alone.
    """
    n = len(positions)
    flags = [bool(f) for f in deviating]
    pairs = (
        geometry.few_potential_conflicts(positions, steps, radii, ROUTE_MARGIN) if n >= 2 else []
    )
    if pairs is None:
        return None
    for a, b in pairs:
        flags[a] = flags[b] = True
    if not any(flags):
        return []
    approx = [math.sqrt(sx * sx + sy * sy) for sx, sy in steps]
    longest = max(approx)
    if not (math.isfinite(sum(approx) + sum(radii)) and longest < 1e100):
        return None
    maybe = [k for k, a in enumerate(approx) if a >= longest * _NEAR]
    step_max = float(np.hypot([steps[k][0] for k in maybe], [steps[k][1] for k in maybe]).max())
    reach = 2.0 * float(max(radii)) + 2.0 * step_max
    half = reach / 2
    limit = half + half
    xs = [p[0] for p in positions]
    ys = [p[1] for p in positions]
    if not (math.isfinite(sum(xs) + sum(ys)) and 1e-100 < half < 1e100):
        return None
    edges = list(pairs)
    for a, b in geometry.reach_pairs(xs, ys, [half] * n):
        if flags[a] or flags[b]:
            dx, dy = xs[a] - xs[b], ys[a] - ys[b]
            if math.sqrt(dx * dx + dy * dy) < limit:
                edges.append((a, b))
    sets = _pair_sets(n, edges, [True] * n)
    grouped = {k for members in sets for k in members}
    return sets + [[k] for k in range(n) if flags[k] and k not in grouped]
