"""Selection as the paper's linear partition problem over the agreed priority queue.

The robots, in queue order, are cut into ``len(tasks)`` contiguous blocks; block ``k`` goes
to ``tasks[k]`` (most urgent first) and holds at least ``tasks[k].min_robots`` robots. A
robot's value is its battery. ``objective="max"`` minimises the largest block sum (the
authors' code; the paper's "sum of the group's energy costs" is the same for every partition);
``objective="range"`` minimises the spread, largest minus smallest block sum.

Both objectives are solved exactly by threshold search: ``feasible(lo, hi)`` asks whether a
partition exists whose block sums all lie in ``[lo, hi]``, a reachability DP over the tasks
that is ``O(n)`` numpy work per task because batteries are non-negative (prefix sums are
monotone, so the admissible ends of a block starting at ``i`` form one interval). The optimum
is always one of the ``O(n^2)`` block sums, so "max" is a binary search over them and
"range" a two-pointer scan. Among equally good partitions the one whose cut points are
lexicographically smallest wins: the first block as short as possible, then the second, ...

A robot may join a task only if it has all the task's capabilities. The contiguous
partition honours that too (a block may not contain an incapable robot); when no contiguous
partition exists, a greedy fallback runs: each task in priority order takes its minimum from
its capable robots in queue order (a bipartite matching settles it when that greedy pass
strands a task), then each remaining robot, in queue order, joins the capable task with the
smallest energy sum so far (ties: the more urgent task). A robot capable of no task stays
unassigned.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np
from scipy.optimize import linear_sum_assignment

from planners._base import PlannerBase
from sass_bt.planning.api import Infeasible, Parameter, SelectionPlan, SelectionRequest, TaskInfo

OBJECTIVES = ("max", "range")


class LinearPartition(PlannerBase):
    """Contiguous energy-balanced groups over the priority queue (the paper's selection)."""

    ID: ClassVar[str] = "linear-partition"
    KIND: ClassVar[str] = "selection"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = (
        Parameter(
            "objective",
            str,
            "max",
            "'max': minimise the largest group energy sum (the authors' code); "
            "'range': minimise largest minus smallest group energy sum",
        ),
    )

    def _check(self) -> None:
        if self._params["objective"] not in OBJECTIVES:
            raise self._invalid("objective", f"expected one of {OBJECTIVES}")

    def plan(
        self, request: SelectionRequest, *, rng: np.random.Generator
    ) -> SelectionPlan | Infeasible:
        robots, tasks = request.robots, request.tasks
        task_ids = tuple(task.id for task in tasks)
        problem = _request_problem(request)
        if problem is not None:
            return problem
        if not tasks:
            return SelectionPlan(groups=(), task_ids=())
        ids = [robot.id for robot in robots]
        capable = _capable_matrix(request)
        battery = np.array([robot.battery for robot in robots], dtype=float)
        mins = np.array([task.min_robots for task in tasks], dtype=np.int64)
        cuts = _best_cuts(battery, mins, capable, objective=self._params["objective"])
        if cuts is not None:
            bounds = [0, *cuts, len(robots)]
            groups = tuple(tuple(ids[bounds[k] : bounds[k + 1]]) for k in range(len(tasks)))
            return SelectionPlan(groups=groups, task_ids=task_ids)
        owner = _greedy_fallback(battery, mins, capable, tasks)
        if isinstance(owner, Infeasible):
            return owner
        groups = tuple(
            tuple(ids[r] for r in range(len(robots)) if owner[r] == k) for k in range(len(tasks))
        )
        return SelectionPlan(groups=groups, task_ids=task_ids)


# --------------------------------------------------------------------------- checks


def _request_problem(request: SelectionRequest) -> Infeasible | None:
    robots, tasks = request.robots, request.tasks
    ids = [robot.id for robot in robots]
    if len(set(ids)) != len(ids):
        twice = sorted({i for i in ids if ids.count(i) > 1})
        return Infeasible(f"duplicate robot ids in the selection request: {twice}")
    for robot in robots:
        if not (np.isfinite(robot.battery) and robot.battery >= 0):
            return Infeasible(
                f"robot {robot.id} has battery {robot.battery!r}; batteries must be finite "
                "and non-negative"
            )
    for task in tasks:
        if task.min_robots < 0:
            return Infeasible(f"task {task.id} has a negative minimum of {task.min_robots} robots")
    needed = sum(task.min_robots for task in tasks)
    if len(robots) < needed:
        return Infeasible(
            f"{len(robots)} robots cannot staff {len(tasks)} tasks that need at least "
            f"{needed} robots together"
        )
    everyone = frozenset().union(*(robot.capabilities for robot in robots))
    for task in tasks:
        if task.min_robots == 0 or any(task.capabilities <= r.capabilities for r in robots):
            continue
        missing = sorted(task.capabilities - everyone)
        if missing:
            what = f"no robot has capability {', '.join(repr(c) for c in missing)}"
        else:
            wanted = ", ".join(repr(c) for c in sorted(task.capabilities))
            what = f"no robot has all of the capabilities {wanted}"
        return Infeasible(f"task {task.id} cannot be staffed: {what}")
    return None


def _capable_matrix(request: SelectionRequest) -> np.ndarray:
    """``capable[k, r]``: robot ``r`` has every capability task ``k`` requires."""
    return np.array(
        [
            [task.capabilities <= robot.capabilities for robot in request.robots]
            for task in request.tasks
        ],
        dtype=bool,
    ).reshape(len(request.tasks), len(request.robots))


# --------------------------------------------------------------------------- contiguous


@dataclasses.dataclass(frozen=True)
class _Tables:
    """``reach[k][i]``: robots ``[i, n)`` can be split into tasks ``k..`` inside the window;
    a block of task ``k`` starting at ``i`` may end anywhere in ``[lower[k][i], upper[k][i]]``."""

    reach: list[np.ndarray]
    lower: list[np.ndarray]
    upper: list[np.ndarray]


class _Partitioner:
    """Feasibility of block-sum windows and the lexicographically first partition in one."""

    def __init__(self, battery: np.ndarray, mins: np.ndarray, capable: np.ndarray) -> None:
        self.n = n = len(battery)
        self.mins = mins
        self.prefix = np.concatenate(([0.0], np.cumsum(battery)))
        self.starts = np.arange(n + 1)
        # cap_end[k, i]: first robot index >= i that task k may not take (n if none), so a
        # block [i, j) for task k is admissible only if j <= cap_end[k, i].
        cap_end = np.full((len(mins), n + 1), n, dtype=np.int64)
        for k in range(len(mins)):
            bad = np.where(capable[k], n, np.arange(n))
            cap_end[k, :n] = np.minimum.accumulate(bad[::-1])[::-1]
        self.cap_end = cap_end

    def block_sums(self) -> np.ndarray:
        """Every possible block sum ``S[j] - S[i]``, ``i <= j``, sorted and unique."""
        s = self.prefix
        diffs = s[None, :] - s[:, None]
        return np.unique(diffs[np.triu_indices(self.n + 1)])

    def _first_end(self, predicate_bound: float, *, above: bool) -> np.ndarray:
        """For each start ``i``, the first ``j >= i`` with ``S[j] - S[i]`` > bound (``above``)
        or >= bound; ``n + 1`` if none. ``S[j] - S[i]`` is monotone in ``j`` even in floating
        point, so bisection over it is exact."""
        s, starts = self.prefix, self.starts
        lo = starts.copy()
        hi = np.full_like(starts, self.n + 1)
        for _ in range(int(self.n + 1).bit_length() + 1):
            active = lo < hi
            if not active.any():
                break
            mid = (lo + hi) // 2
            value = s[np.minimum(mid, self.n)] - s[starts]
            hit = value > predicate_bound if above else value >= predicate_bound
            hi = np.where(active & hit, mid, hi)
            lo = np.where(active & ~hit, mid + 1, lo)
        return lo

    def tables(self, lo: float, hi: float) -> _Tables | None:
        """Reachability of every suffix for the window ``[lo, hi]``; ``None`` if robots
        ``[0, n)`` cannot be partitioned inside it."""
        m, n = len(self.mins), self.n
        first_end = self._first_end(lo, above=False)
        last_end = self._first_end(hi, above=True) - 1
        reach = [np.zeros(n + 1, dtype=bool) for _ in range(m + 1)]
        reach[m][n] = True
        lowers: list[np.ndarray] = [first_end] * m
        uppers: list[np.ndarray] = [last_end] * m
        for k in range(m - 1, -1, -1):
            lower = np.maximum(first_end, self.starts + self.mins[k])
            upper = np.minimum(last_end, self.cap_end[k])
            counts = np.concatenate(([0], np.cumsum(reach[k + 1], dtype=np.int64)))
            inside = counts[np.clip(upper + 1, 0, n + 1)] - counts[np.minimum(lower, n + 1)]
            reach[k] = (lower <= upper) & (inside > 0)
            if not reach[k].any():
                return None
            lowers[k], uppers[k] = lower, upper
        return _Tables(reach, lowers, uppers) if reach[0][0] else None

    def feasible(self, lo: float, hi: float) -> bool:
        return self.tables(lo, hi) is not None

    def first_cuts(self, lo: float, hi: float) -> tuple[int, ...] | None:
        """The lexicographically smallest cut points of a partition inside ``[lo, hi]``."""
        tables = self.tables(lo, hi)
        if tables is None:
            return None
        ends, start = [], 0
        for k in range(len(self.mins)):
            a, b = int(tables.lower[k][start]), int(tables.upper[k][start])
            start = a + int(np.flatnonzero(tables.reach[k + 1][a : b + 1])[0])
            ends.append(start)
        return tuple(ends[:-1])

    def sums(self, cuts: tuple[int, ...]) -> np.ndarray:
        bounds = np.array([0, *cuts, self.n])
        return np.asarray(self.prefix[bounds[1:]] - self.prefix[bounds[:-1]])


def _best_cuts(
    battery: np.ndarray, mins: np.ndarray, capable: np.ndarray, *, objective: str
) -> tuple[int, ...] | None:
    """Optimal cut points (``len(mins) - 1`` of them), or ``None`` if no contiguous partition
    honours the minimums and capabilities."""
    part = _Partitioner(battery, mins, capable)
    if not part.feasible(-np.inf, np.inf):
        return None
    values = part.block_sums()
    # Smallest feasible largest sum: feasibility is monotone in hi.
    lo_i, hi_i = 0, len(values) - 1
    while lo_i < hi_i:
        mid = (lo_i + hi_i) // 2
        if not part.feasible(-np.inf, values[mid]):
            lo_i = mid + 1
        else:
            hi_i = mid
    top_i = hi_i
    best = part.first_cuts(-np.inf, values[top_i])
    assert best is not None
    if objective == "max":
        return best
    return _least_range(part, values, top_i, best)


def _least_range(
    part: _Partitioner, values: np.ndarray, top_i: int, start: tuple[int, ...]
) -> tuple[int, ...]:
    """Minimise max - min block sum by a two-pointer scan over windows ``[values[a], values[b]]``.

    Every partition's largest sum is at least ``values[top_i]`` (the min-max optimum) and the
    smallest window end that works for a start never decreases as the start grows, so each
    pointer only moves forward.
    """
    top = values[top_i]
    start_sums = part.sums(start)
    best = start_sums.max() - start_sums.min()
    # Largest feasible smallest sum bounds the window starts from above.
    lo_i, hi_i = 0, len(values) - 1
    while lo_i < hi_i:
        mid = (lo_i + hi_i + 1) // 2
        if not part.feasible(values[mid], np.inf):
            hi_i = mid - 1
        else:
            lo_i = mid
    a_last = lo_i
    # Window starts below this one cannot beat the partition in hand (computed with the same
    # subtraction as the spreads, not as ``top - best``, which may round past a block sum).
    a_first = int(np.argmax(top - values <= best))
    windows: list[tuple[float, float]] = []
    b = top_i
    for a in range(a_first, a_last + 1):
        if top - values[a] > best:
            continue
        b = max(b, a)
        while not part.feasible(values[a], values[b]):
            b += 1
        spread = values[b] - values[a]
        if spread < best:
            best, windows = spread, [(values[a], values[b])]
        elif spread == best:
            windows.append((values[a], values[b]))
    candidates = [part.first_cuts(lo, hi) for lo, hi in windows]
    return min(cuts for cuts in candidates if cuts is not None)


# --------------------------------------------------------------------------- fallback


def _greedy_fallback(
    battery: np.ndarray, mins: np.ndarray, capable: np.ndarray, tasks: tuple[TaskInfo, ...]
) -> np.ndarray | Infeasible:
    """``owner[r]``: index of the task robot ``r`` joins, ``-1`` if it can join none."""
    m, n = capable.shape
    owner = np.full(n, -1, dtype=np.int64)
    stranded = False
    for k in range(m):
        free = np.flatnonzero(capable[k] & (owner < 0))[: mins[k]]
        owner[free] = k
        stranded |= len(free) < mins[k]
    if stranded:
        matched = _match_minimums(mins, capable, tasks)
        if isinstance(matched, Infeasible):
            return matched
        owner = matched
    energy = np.bincount(owner[owner >= 0], weights=battery[owner >= 0], minlength=m)
    for r in np.flatnonzero(owner < 0):
        options = np.flatnonzero(capable[:, r])
        if len(options) == 0:
            continue
        k = int(options[np.argmin(energy[options])])
        owner[r] = k
        energy[k] += battery[r]
    return owner


def _match_minimums(
    mins: np.ndarray, capable: np.ndarray, tasks: tuple[TaskInfo, ...]
) -> np.ndarray | Infeasible:
    """Fill every minimum by a bipartite matching that prefers robots early in the queue."""
    m, n = capable.shape
    slot_task = np.repeat(np.arange(m), mins)
    cost = np.where(capable[slot_task], np.arange(n, dtype=float)[None, :], np.inf)
    big = float(n * n + 1)
    rows, cols = linear_sum_assignment(np.where(np.isfinite(cost), cost, big))
    owner = np.full(n, -1, dtype=np.int64)
    for slot, r in zip(rows, cols, strict=True):
        if not capable[slot_task[slot], r]:
            task = tasks[int(slot_task[slot])]
            return Infeasible(
                f"the capable robots cannot staff every minimum at once: task {task.id} "
                f"(needs {task.min_robots} with {sorted(task.capabilities)}) is left short"
            )
        owner[r] = slot_task[slot]
    return owner
