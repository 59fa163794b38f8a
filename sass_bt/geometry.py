"""Collision geometry of disc robots on the canvas plane (y grows downwards).

Everything here is vectorised numpy/scipy so that a thousand robots cost milliseconds: the
behaviours and planners call these functions instead of looping over pairs. A robot's motion
during one tick is a straight segment from ``p`` to ``p + d`` at constant velocity, with all
robots moving simultaneously over ``t ∈ [0, 1]``; a static robot has ``d = (0, 0)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_EMPTY_PAIRS_SHAPE = (0, 2)


def _points(values: ArrayLike, name: str) -> FloatArray:
    array = np.asarray(values, dtype=float)
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(f"{name} must have shape (n, 2), got {array.shape}")
    return array


def _empty_pairs() -> IntArray:
    return np.empty(_EMPTY_PAIRS_SHAPE, dtype=np.intp)


# --------------------------------------------------------------------------- shapes


def polygon_vertices(center: ArrayLike, radius: float, n: int) -> FloatArray:
    """The ``n`` vertices of a regular polygon on a circle, North first, then clockwise.

    Clockwise as seen on the screen: with y growing downwards, vertex ``k`` sits at angle
    ``θ = 2πk/n`` measured from North towards East, ``(cx + r sin θ, cy − r cos θ)``.
    """
    if n < 1:
        raise ValueError(f"a polygon needs at least one vertex, got n={n}")
    cx, cy = np.asarray(center, dtype=float).reshape(2)
    theta = 2.0 * np.pi * np.arange(n) / n
    return np.column_stack((cx + radius * np.sin(theta), cy - radius * np.cos(theta)))


# --------------------------------------------------------------------------- motion


def min_distance_during_motion(
    p_a: ArrayLike, d_a: ArrayLike, p_b: ArrayLike, d_b: ArrayLike
) -> float | FloatArray:
    """``min over t ∈ [0, 1]`` of ``|(p_a + t d_a) − (p_b + t d_b)|``, in closed form.

    The arguments broadcast against each other along their leading axes (the last axis holds
    ``x, y``); a float comes back when every argument is a single point.
    """
    # Component-wise: for the small arrays of one robot's checks, numpy's per-call overhead
    # is the cost, so this avoids einsum, where and the (…, 2) temporaries.
    pa, pb = np.asarray(p_a, dtype=float), np.asarray(p_b, dtype=float)
    da, db = np.asarray(d_a, dtype=float), np.asarray(d_b, dtype=float)
    rx, ry = pa[..., 0] - pb[..., 0], pa[..., 1] - pb[..., 1]
    vx, vy = da[..., 0] - db[..., 0], da[..., 1] - db[..., 1]
    speed2 = vx * vx + vy * vy
    approach = -(rx * vx + ry * vy)  # already of the broadcast shape
    t = np.divide(approach, speed2, out=np.zeros(approach.shape), where=speed2 > 0.0)
    np.clip(t, 0.0, 1.0, out=t)
    cx, cy = rx + t * vx, ry + t * vy
    distance = np.sqrt(cx * cx + cy * cy)
    if distance.ndim == 0:
        return float(distance)
    return distance


def _pair_min_distance(positions: FloatArray, steps: FloatArray, pairs: IntArray) -> FloatArray:
    i, j = pairs[:, 0], pairs[:, 1]
    result = min_distance_during_motion(positions[i], steps[i], positions[j], steps[j])
    return np.atleast_1d(np.asarray(result, dtype=float))


def _candidate_pairs(positions: FloatArray, reach: float) -> IntArray:
    """Pairs ``i < j`` whose centres lie within ``reach``, sorted lexicographically."""
    if len(positions) < 2:
        return _empty_pairs()
    # Inflate the radius by a hair so that rounding never prunes a pair on the boundary.
    radius = reach * (1.0 + 1e-9) + 1e-9
    if len(positions) <= _FEW_PAIRS:
        near = _near_pairs(positions.tolist(), radius)
        if near is not None:
            return np.array(near, dtype=np.intp).reshape(-1, 2)
    return _kd_pairs(positions, radius)


def _kd_pairs(positions: FloatArray, radius: float) -> IntArray:
    """Pairs ``i < j`` within ``radius`` by a k-d tree, sorted lexicographically."""
    pairs = cKDTree(positions).query_pairs(r=radius, output_type="ndarray")
    if len(pairs) == 0:
        return _empty_pairs()
    pairs = np.sort(pairs.astype(np.intp), axis=1)
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    return pairs[order]


_FEW_PAIRS = 48
"""Up to this many points, :func:`_candidate_pairs` sweeps on Python floats (a k-d tree's
build and the sorts cost more than the pairs themselves)."""

_BAND = 1e-10
"""Relative width of the band around a radius where :func:`_near_pairs` is not sure."""

_FAR = (1.0 + 1e-12) ** 2
"""A squared relative margin of 1e-12: what :func:`reach_pairs` keeps beyond a reach."""


def _near_pairs(points: list[list[float]], radius: float) -> list[tuple[int, int]] | None:
    """:func:`_kd_pairs` on Python floats: a sweep along ``x``, then a sort.

    A pair counts when its squared distance is below ``radius²`` by a relative margin
    (``_BAND``), and not when above it by that margin or when its ``x`` gap alone exceeds
    the radius by it; a k-d tree's rounding (a few ulps) cannot decide such pairs otherwise,
    so the set is the tree's. ``None`` means a pair lies in the band (or a coordinate is not
    finite, or the radius not positive): then the caller asks the tree.
    """
    if not (radius > 0.0 and math.isfinite(radius)):
        return None
    xs = [p[0] for p in points]
    if not math.isfinite(sum(xs) + sum([p[1] for p in points])):
        return None
    far_x = radius * (1.0 + _BAND)
    inner, outer = radius * radius * (1.0 - _BAND), radius * radius * (1.0 + _BAND)
    order = sorted(range(len(points)), key=xs.__getitem__)
    near: list[tuple[int, int]] = []
    for a, i in enumerate(order):
        xi, yi = points[i]
        for j in order[a + 1 :]:
            xj, yj = points[j]
            dx = xj - xi
            if dx > far_x:  # every later point lies farther along x still
                break
            dy = yj - yi
            d2 = dx * dx + dy * dy
            if d2 < inner:
                near.append((i, j) if i < j else (j, i))
            elif not d2 > outer:
                return None
    near.sort()
    return near


def candidate_pairs(positions: ArrayLike, reach: float) -> IntArray:
    """Pairs ``i < j`` whose centres lie within ``reach`` (a hair more), sorted
    lexicographically: the order of ``np.triu_indices`` restricted to them."""
    return _candidate_pairs(_points(positions, "positions"), reach)


def potential_conflicts(
    positions: ArrayLike, steps: ArrayLike, radii: ArrayLike, margin: float = 0.0
) -> IntArray:
    """Pairs ``i < j`` whose simultaneous motions come closer than ``r_i + r_j + margin``.

    A k-d tree prunes to pairs whose centres start within ``2·max_r + 2·max_step + margin``
    (no other pair can meet), then the exact swept test decides. Rows are sorted.
    """
    pos = _points(positions, "positions")
    stp = _points(steps, "steps")
    rad = _radii(radii, len(pos))
    if len(pos) < 2:
        return _empty_pairs()
    if len(pos) <= _FEW_PAIRS:
        pairs = few_potential_conflicts(pos.tolist(), stp.tolist(), rad.tolist(), margin)
        if pairs is not None:
            return np.array(pairs, dtype=np.intp).reshape(-1, 2)
    return _potential_conflicts(pos, stp, rad, margin)


def _radii(radii: ArrayLike, n: int) -> FloatArray:
    """One radius per disc (``broadcast_to`` costs more than the rest for a few discs)."""
    rad = np.asarray(radii, dtype=float)
    return rad if rad.shape == (n,) else np.broadcast_to(rad, (n,))


def few_potential_conflicts(
    pos: Sequence[Sequence[float]],
    step: Sequence[Sequence[float]],
    rad: Sequence[float],
    margin: float,
) -> list[tuple[int, int]] | None:
    """``potential_conflicts`` of a few discs on Python floats: the same pairs, in the same
    order.

    A sweep keeps every pair that starts within ``r_i + r_j + margin`` plus both step
    lengths (the most two straight steps can close) plus a slack of 1e-9 of the
    coordinates' size, which no rounding can close; each is decided as the array path
    decides it (:func:`_swept_gap`: its operations in its order). ``None``: data the
    sweep cannot vouch for (coordinates beyond 1e6, reaches out of range, not a number).
    """
    if len(pos) < 2:
        return []
    near = _swept_candidates(pos, step, rad, margin)
    if near is None:
        return None
    pairs = []
    for a, b in near:
        (ax, ay), (sax, say), (bx, by), (sbx, sby) = pos[a], step[a], pos[b], step[b]
        if _swept_gap(ax, ay, sax, say, bx, by, sbx, sby) < rad[a] + rad[b] + margin:
            pairs.append((a, b))
    return pairs


def _swept_candidates(
    pos: Sequence[Sequence[float]],
    step: Sequence[Sequence[float]],
    rad: Sequence[float],
    margin: float,
) -> list[tuple[int, int]] | None:
    """Every pair, sorted, whose discs could come within ``margin`` of each other while each
    moves along any part of its step (a robot held still included): centres within both
    radii, both step lengths, ``margin`` and a slack of 1e-9 of the coordinates' size that
    no rounding can close. ``None``: data the sweep cannot vouch for (see
    :func:`few_potential_conflicts`)."""
    xs = [p[0] for p in pos]
    ys = [p[1] for p in pos]
    size = max(max(xs), -min(xs), max(ys), -min(ys))
    slack = margin + 1e-9 * (1.0 + size)
    reach = [
        r + math.sqrt(sx * sx + sy * sy) + slack for (sx, sy), r in zip(step, rad, strict=True)
    ]
    finite = math.isfinite(sum(xs) + sum(ys) + size + sum(reach))
    if not (finite and size < 1e6 and min(reach) > 1e-100 and max(reach) < 1e100):
        return None
    return reach_pairs(xs, ys, reach)


def reach_pairs(xs: list[float], ys: list[float], reach: list[float]) -> list[tuple[int, int]]:
    """Pairs ``i < j``, sorted, whose points ``(xs, ys)`` are not farther apart than
    ``reach[i] + reach[j]`` by a relative margin of 1e-12: every pair within that sum is
    among them (``reach`` may be a few ulps off, positive and finite, points finite).

    A sweep along the wider axis: most pairs of a fleet are never looked at.
    """
    if max(xs) - min(xs) < max(ys) - min(ys):
        xs, ys = ys, xs
    widest = max(reach) * _FAR
    order = sorted(range(len(xs)), key=xs.__getitem__)
    near: list[tuple[int, int]] = []
    for k, i in enumerate(order):
        xi, yi, ri = xs[i], ys[i], reach[i]
        wide = ri * _FAR + widest  # no pair farther apart on the axis is within reach
        for j in order[k + 1 :]:
            dx = xs[j] - xi
            if dx > wide:
                break
            dy = ys[j] - yi
            s = ri + reach[j]
            if not dx * dx + dy * dy > s * s * _FAR:
                near.append((i, j) if i < j else (j, i))
    near.sort()
    return near


def _potential_conflicts(
    pos: FloatArray, stp: FloatArray, rad: FloatArray, margin: float
) -> IntArray:
    """:func:`potential_conflicts` on arrays (a k-d tree for many discs)."""
    max_step = float(np.sqrt(np.einsum("ij,ij->i", stp, stp)).max())
    reach = 2.0 * float(rad.max()) + 2.0 * max_step + margin
    candidates = _candidate_pairs(pos, reach)
    if len(candidates) == 0:
        return candidates
    limit = rad[candidates[:, 0]] + rad[candidates[:, 1]] + margin
    close = _pair_min_distance(pos, stp, candidates) < limit
    return candidates[close]


def overlaps(positions: ArrayLike, radii: ArrayLike, tol: float = 1e-9) -> IntArray:
    """Pairs ``i < j`` that overlap now: centre distance ``< r_i + r_j − tol``."""
    pos = _points(positions, "positions")
    rad = _radii(radii, len(pos))
    if len(pos) < 2:
        return _empty_pairs()
    if len(pos) <= _FEW and _clearly_apart(pos.tolist(), rad.tolist(), tol):
        return _empty_pairs()
    candidates = _candidate_pairs(pos, 2.0 * float(rad.max()))
    if len(candidates) == 0:
        return candidates
    gap = pos[candidates[:, 0]] - pos[candidates[:, 1]]
    distance = np.sqrt(np.einsum("ij,ij->i", gap, gap))
    limit = rad[candidates[:, 0]] + rad[candidates[:, 1]] - tol
    return candidates[distance < limit]


_FEW = 24
"""Up to this many discs, :func:`overlaps` first tries every pair on Python floats."""


def _clearly_apart(pos: list[list[float]], rad: list[float], tol: float) -> bool:
    """Whether every pair is farther apart than ``r_i + r_j − tol`` by a margin (relative
    1e-12) that no rounding of the distance can close: then :func:`overlaps` finds no pair,
    whatever the order of its operations, and a pair near the limit is left to it."""
    for i, ((xi, yi), ri) in enumerate(zip(pos, rad, strict=True)):
        for (xj, yj), rj in zip(pos[i + 1 :], rad[i + 1 :], strict=True):
            dx, dy = xi - xj, yi - yj
            limit = ri + rj - tol
            if limit > 0.0 and not dx * dx + dy * dy > (limit * (1.0 + 1e-12)) ** 2:
                return False
    return True


def step_toward(positions: ArrayLike, goals: ArrayLike, step: ArrayLike) -> FloatArray:
    """The straight step of length ``min(step, distance to goal)`` of each robot.

    ``step`` is one length for all or one per robot; a robot on its goal gets ``(0, 0)``.
    """
    pos = _points(positions, "positions")
    goal = _points(goals, "goals")
    delta = goal - pos
    distance = np.sqrt(np.einsum("ij,ij->i", delta, delta))
    length = np.minimum(np.broadcast_to(np.asarray(step, dtype=float), distance.shape), distance)
    scale = np.divide(length, distance, out=np.zeros_like(distance), where=distance > 0.0)
    return delta * scale[:, None]


def straight_step(
    position: tuple[float, float], goal: tuple[float, float], step: float
) -> tuple[float, float]:
    """:func:`step_toward` for one robot, on Python floats: the same operations in the same
    order (a robot's tree asks this every tick; numpy's cost per call would be most of it)."""
    dx, dy = goal[0] - position[0], goal[1] - position[1]
    distance = math.sqrt(dx * dx + dy * dy)
    length = min(float(step), distance)
    scale = length / distance if distance > 0.0 else 0.0
    return (dx * scale, dy * scale)


def resolve_safety(
    positions: ArrayLike, steps: ArrayLike, radii: ArrayLike, *, margin: float = 0.0
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """The last-resort safety guard: hold robots still until no potential conflict is left.

    In every conflicting pair the lower-priority robot (higher index) is held, or the mover
    when the other one already stands still. Holding a robot can only create conflicts with
    pairs already within the first pruning radius, so the candidate pairs are found once and
    re-tested until stable. Every round holds at least one mover, so it ends within ``n``
    rounds; when all stand still only pre-existing overlaps can remain. Returns the new steps
    and the mask of robots this guard held.
    """
    pos = _points(positions, "positions")
    stp = _points(steps, "steps").copy()
    rad = _radii(radii, len(pos))
    held = np.zeros(len(pos), dtype=bool)
    if len(pos) < 2:
        return stp, held
    if len(pos) <= _FEW_PAIRS:
        targets = _safety_holds(pos.tolist(), stp.tolist(), rad.tolist(), margin)
        if targets is not None:
            stp[targets] = 0.0
            held[targets] = True
            return stp, held
    return _resolve_safety(pos, stp, rad, margin, held)


def _safety_holds(
    pos: list[list[float]], stp: list[list[float]], rad: list[float], margin: float
) -> list[int] | None:
    """The robots :func:`_resolve_safety` holds, sorted, on Python floats (the same IEEE
    operations pair by pair). Holding a robot only shortens its motion, so the pairs that
    can conflict in any pass are among :func:`_swept_candidates` of the first; ``None``:
    data the sweep cannot vouch for."""
    near = _swept_candidates(pos, stp, rad, margin)
    if near is None:
        return None
    limits = [rad[i] + rad[j] + margin for i, j in near]
    steps = list(stp)  # rows are replaced below, never changed in place
    held: set[int] = set()
    while near:
        targets = set()
        for (i, j), limit in zip(near, limits, strict=True):
            si, sj = steps[i], steps[j]
            if _swept_gap(*pos[i], *si, *pos[j], *sj) < limit:
                # The lower-priority robot if it moves, else the other one if that moves.
                if sj[0] != 0.0 or sj[1] != 0.0:
                    targets.add(j)
                elif si[0] != 0.0 or si[1] != 0.0:
                    targets.add(i)
        if not targets:
            break
        for k in targets:
            steps[k] = [0.0, 0.0]
        held |= targets
    return sorted(held)


def _resolve_safety(
    pos: FloatArray, stp: FloatArray, rad: FloatArray, margin: float, held: NDArray[np.bool_]
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """:func:`resolve_safety` on arrays (a k-d tree for many robots); edits ``stp``, ``held``."""
    max_step = float(np.sqrt(np.einsum("ij,ij->i", stp, stp)).max())
    candidates = _candidate_pairs(pos, 2.0 * float(rad.max()) + 2.0 * max_step + margin)
    limit = rad[candidates[:, 0]] + rad[candidates[:, 1]] + margin
    while len(candidates):
        conflict = candidates[_pair_min_distance(pos, stp, candidates) < limit]
        moving = np.any(stp != 0.0, axis=1)
        low, high = conflict[:, 0], conflict[:, 1]
        target = np.where(moving[high], high, low)
        target = target[moving[target]]
        if len(target) == 0:
            break
        stp[target] = 0.0
        held[target] = True
    return stp, held


# --------------------------------------------------------------------------- paths


def segment_distances(start: ArrayLike, ends: ArrayLike, centers: ArrayLike) -> FloatArray:
    """Distance from every centre to every segment ``start → ends[m]``, shape ``(m, k)``."""
    a = np.asarray(start, dtype=float).reshape(2)
    b = np.asarray(ends, dtype=float).reshape(-1, 2)
    c = np.asarray(centers, dtype=float).reshape(-1, 2)
    d = b - a
    w = c - a
    length2 = np.einsum("mi,mi->m", d, d)
    along = w @ d.T  # (k, m)
    t = np.divide(along, length2, out=np.zeros_like(along), where=length2 > 0.0)
    t = np.clip(t, 0.0, 1.0).T  # (m, k)
    gap = c[None, :, :] - (a + t[..., None] * d[:, None, :])
    return np.sqrt(np.einsum("mki,mki->mk", gap, gap))


def clearly_off_segment(
    start: FloatArray, end: FloatArray, centers: FloatArray, limits: FloatArray
) -> bool:
    """Whether every centre lies farther than its limit from the segment ``start → end`` by
    a margin (1e-9 of the coordinates' size) that no rounding of
    :func:`segment_distances` can close, on Python floats. ``False`` means "not sure": the
    caller asks :func:`segment_distances` then, so the answer is always the same as its."""
    ax, ay = float(start[0]), float(start[1])
    dx, dy = float(end[0]) - ax, float(end[1]) - ay
    length2 = dx * dx + dy * dy
    points = centers.tolist()
    size = max(abs(ax), abs(ay), abs(ax + dx), abs(ay + dy), *(abs(v) for p in points for v in p))
    margin = 1e-9 * (1.0 + size)
    for (cx, cy), limit in zip(points, limits.tolist(), strict=True):
        wx, wy = cx - ax, cy - ay
        t = (wx * dx + wy * dy) / length2 if length2 > 0.0 else 0.0
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        gx, gy = wx - t * dx, wy - t * dy
        reach = limit + margin
        if reach > 0.0 and not gx * gx + gy * gy > reach * reach:
            return False
    return True


def _expand_box(
    lo: FloatArray, hi: FloatArray, centers: FloatArray, radii: FloatArray, pad: float
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """Grow the box until it holds, with ``pad`` to spare, every disc that touches it."""
    inside = np.zeros(len(centers), dtype=bool)
    while True:
        nearest = np.clip(centers, lo, hi)
        gap = centers - nearest
        touching = np.einsum("ij,ij->i", gap, gap) <= (radii + pad) ** 2
        if not np.any(touching & ~inside):
            return lo, hi, inside
        inside |= touching
        lo = np.minimum(lo, (centers[inside] - radii[inside, None]).min(axis=0) - pad)
        hi = np.maximum(hi, (centers[inside] + radii[inside, None]).max(axis=0) + pad)


def waypoint_around_discs(
    start: ArrayLike,
    goal: ArrayLike,
    centers: ArrayLike,
    radii: ArrayLike,
    *,
    resolution: float,
    max_cells: int = 250_000,
    tol: float = 1e-6,
) -> FloatArray | None:
    """The farthest point of a shortest path from ``start`` to ``goal`` that ``start`` sees.

    ``centers``/``radii`` are static discs already grown by the mover's own radius (its
    configuration space), so the mover is a point. Without a disc on the straight segment
    the answer is ``goal`` itself. Otherwise a Dijkstra search on a grid of spacing
    ``resolution`` (aligned so that ``goal`` is a node, and spanning every disc cluster that
    touches the start–goal box) finds the shortest path, and string pulling returns its
    farthest vertex visible from ``start`` along a clear segment. Steering at it each tick is a
    navigation function: unlike a purely local detour it has no dead end in a pocket between
    discs. ``None`` means the goal cannot be reached (it lies inside a disc or is walled in).
    A segment is clear when it keeps ``tol`` short of ``radii`` or more from every centre, so
    that a start touching a disc can still leave along its tangent.
    """
    a = np.asarray(start, dtype=float).reshape(2)
    g = np.asarray(goal, dtype=float).reshape(2)
    c = np.asarray(centers, dtype=float).reshape(-1, 2)
    r = np.broadcast_to(np.asarray(radii, dtype=float), (len(c),))
    if len(c) == 0 or np.all(segment_distances(a, g, c)[0] >= r - tol):
        return g
    h = float(resolution)
    if not h > 0.0:
        raise ValueError(f"resolution must be > 0, got {resolution!r}")
    lo, hi, inside = _expand_box(
        np.minimum(a, g) - 2.0 * h, np.maximum(a, g) + 2.0 * h, c, r, 2.0 * h
    )
    c, r = c[inside], r[inside]
    span = hi - lo
    cells = float(np.prod(span / h + 1.0))
    if cells > max_cells:
        h *= float(np.sqrt(cells / max_cells))
    xs, ys, goal_node = _grid(g, lo, hi, h)
    free = _free_cells(xs, ys, c, r)
    if not free.flat[goal_node]:
        return None
    cost, pred = _grid_dijkstra(free, h, goal_node)
    return _follow(a, g, c, r, xs, ys, h, cost, pred, goal_node, tol)


# --------------------------------------------------------------------------- swept discs


def step_is_clear(
    position: ArrayLike,
    step: ArrayLike,
    radius: float,
    *,
    obstacles: tuple[tuple[float, float, float], ...] | FloatArray = (),
    positions: tuple[tuple[float, float], ...] | FloatArray = (),
    steps: tuple[tuple[float, float], ...] | FloatArray = (),
    radii: tuple[float, ...] | FloatArray = (),
    margin: float = 1e-6,
) -> bool:
    """True if a disc of ``radius`` moving from ``position`` by ``step`` keeps more than
    ``margin`` clear of every static disc ``(x, y, r)`` in ``obstacles`` and of every disc
    at ``positions`` moving by ``steps`` at the same time."""
    if (
        type(obstacles) is tuple
        and type(positions) is tuple
        and len(obstacles) + len(positions) <= _SCALAR_CHECKS
    ):
        return _step_is_clear_scalar(
            position, step, radius, obstacles, positions, steps, radii, margin
        )
    p0 = np.asarray(position, dtype=float)
    d0 = np.asarray(step, dtype=float)
    if len(obstacles):
        obs = np.asarray(obstacles, dtype=float).reshape(-1, 3)
        gap = min_distance_during_motion(
            np.broadcast_to(p0, (len(obs), 2)),
            np.broadcast_to(d0, (len(obs), 2)),
            obs[:, :2],
            np.zeros((len(obs), 2)),
        )
        if np.any(np.asarray(gap) < obs[:, 2] + radius + margin):
            return False
    if len(positions):
        pos = np.asarray(positions, dtype=float).reshape(-1, 2)
        stp = np.asarray(steps, dtype=float).reshape(-1, 2)
        rad = np.asarray(radii, dtype=float)
        gap = min_distance_during_motion(
            np.broadcast_to(p0, pos.shape), np.broadcast_to(d0, pos.shape), pos, stp
        )
        if np.any(np.asarray(gap) < rad + radius + margin):
            return False
    return True


_SCALAR_CHECKS = 32
"""Up to this many discs, :func:`step_is_clear` runs on Python floats: numpy's cost per
call is then most of the check. Both paths do the same IEEE operations in the same order
(``min_distance_during_motion`` element by element), so they answer alike to the bit."""


def _swept_gap(
    px: float, py: float, dx: float, dy: float, qx: float, qy: float, ex: float, ey: float
) -> float:
    """``min_distance_during_motion`` of one pair, on Python floats."""
    rx, ry = px - qx, py - qy
    vx, vy = dx - ex, dy - ey
    speed2 = vx * vx + vy * vy
    approach = -(rx * vx + ry * vy)
    t = approach / speed2 if speed2 > 0.0 else 0.0
    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
    cx, cy = rx + t * vx, ry + t * vy
    return math.sqrt(cx * cx + cy * cy)


def _step_is_clear_scalar(
    position: Any,
    step: Any,
    radius: float,
    obstacles: tuple[tuple[float, float, float], ...],
    positions: tuple[tuple[float, float], ...],
    steps: tuple[tuple[float, float], ...] | FloatArray,
    radii: tuple[float, ...] | FloatArray,
    margin: float,
) -> bool:
    px, py = float(position[0]), float(position[1])
    dx, dy = float(step[0]), float(step[1])
    radius = float(radius)
    for ox, oy, r in obstacles:
        if _swept_gap(px, py, dx, dy, float(ox), float(oy), 0.0, 0.0) < float(r) + radius + margin:
            return False
    for (qx, qy), (ex, ey), r in zip(positions, steps, radii, strict=True):
        gap = _swept_gap(px, py, dx, dy, float(qx), float(qy), float(ex), float(ey))
        if gap < float(r) + radius + margin:
            return False
    return True


# --------------------------------------------------------------------------- cost-to-go fields


class CostField:
    """Cost-to-go to one goal on a grid around a set of static discs (one Dijkstra).

    Built from the goal, the discs and a box alone, so every robot steering for that goal past
    those discs from within the box shares it, tick after tick, until a disc takes or leaves
    its place (a new set of discs is a new field). :meth:`waypoint` answers what
    :func:`waypoint_around_discs` does for any start inside the grid. :func:`field_box` gives
    the box for a start, on a coarse lattice so that nearby starts share one.
    """

    def __init__(
        self,
        goal: ArrayLike,
        centers: ArrayLike,
        radii: ArrayLike,
        *,
        resolution: float,
        box: tuple[FloatArray, FloatArray] | None = None,
        max_cells: int = 250_000,
        tol: float = 1e-6,
    ) -> None:
        g = np.asarray(goal, dtype=float).reshape(2)
        c = np.asarray(centers, dtype=float).reshape(-1, 2)
        r = np.broadcast_to(np.asarray(radii, dtype=float), (len(c),)).copy()
        h = float(resolution)
        if not h > 0.0:
            raise ValueError(f"resolution must be > 0, got {resolution!r}")
        self.goal, self.centers, self.radii, self.tol = g, c, r, tol
        lo, hi = box if box is not None else field_box(g, c, r, resolution=h)
        cells = float(np.prod((hi - lo) / h + 1.0))
        if cells > max_cells:
            h *= float(np.sqrt(cells / max_cells))
        self.h = h
        self.xs, self.ys, self.goal_node = _grid(g, lo, hi, h)
        nx, ny = self.nx, self.ny = len(self.xs), len(self.ys)
        free = _free_cells(self.xs, self.ys, c, r)
        self.reachable = bool(free.flat[self.goal_node])
        if self.reachable:
            self.cost, self.pred = _grid_dijkstra(free, h, self.goal_node)
        else:
            self.cost = np.full(nx * ny, np.inf)
            self.pred = np.full(nx * ny, -9999, dtype=np.int32)

    def covers(self, start: ArrayLike) -> bool:
        """Whether ``start`` lies inside the grid, two cells from its edge."""
        a = np.asarray(start, dtype=float).reshape(2)
        margin = 2.0 * self.h
        return bool(
            self.xs[0] + margin <= a[0] <= self.xs[-1] - margin
            and self.ys[0] + margin <= a[1] <= self.ys[-1] - margin
        )

    def waypoint(self, start: ArrayLike, *, sees_goal: bool | None = None) -> FloatArray | None:
        """The farthest point of the field's shortest path from ``start`` that it sees.

        ``sees_goal=False`` says the caller has found the straight segment to the goal
        blocked already, by the same test (``segment_distances`` against ``radii - tol``),
        which is then not made again.
        """
        a = np.asarray(start, dtype=float).reshape(2)
        g, c, r = self.goal, self.centers, self.radii
        if sees_goal is None:
            sees_goal = len(c) == 0 or bool(np.all(segment_distances(a, g, c)[0] >= r - self.tol))
        if sees_goal:
            return g
        if not self.reachable:
            return None
        return _follow(
            a, g, c, r, self.xs, self.ys, self.h, self.cost, self.pred, self.goal_node, self.tol
        )


FIELD_BLOCK = 16
"""Grid cells per side of the lattice that field boxes snap to."""


def field_box(
    goal: ArrayLike,
    centers: ArrayLike,
    radii: ArrayLike,
    *,
    resolution: float,
    start: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """The box of a cost field: the goal and every disc, with room around them (and around
    ``start``), its corners snapped outward to a lattice of ``FIELD_BLOCK`` cells."""
    g = np.asarray(goal, dtype=float).reshape(2)
    c = np.asarray(centers, dtype=float).reshape(-1, 2)
    r = np.broadcast_to(np.asarray(radii, dtype=float), (len(c),))
    h = float(resolution)
    # Room around the discs for the robots that see them: a robot perceives discs within
    # about two of their radii, so it usually starts inside the grid.
    pad = 2.0 * h + (2.0 * float(r.max()) if len(r) else 0.0)
    lo, hi = g - pad, g + pad
    if len(c):
        lo = np.minimum(lo, (c - r[:, None]).min(axis=0) - pad)
        hi = np.maximum(hi, (c + r[:, None]).max(axis=0) + pad)
    if start is not None:
        a = np.asarray(start, dtype=float).reshape(2)
        lo, hi = np.minimum(lo, a - 4.0 * h), np.maximum(hi, a + 4.0 * h)
    block = FIELD_BLOCK * h
    return g + block * np.floor((lo - g) / block), g + block * np.ceil((hi - g) / block)


def _grid(
    g: FloatArray, lo: FloatArray, hi: FloatArray, h: float
) -> tuple[FloatArray, FloatArray, int]:
    """Grid node coordinates over the box, spaced ``h`` and aligned on the goal ``g``, and
    the goal's node index."""
    i_lo = np.floor((lo - g) / h).astype(int)
    i_hi = np.ceil((hi - g) / h).astype(int)
    xs = g[0] + h * np.arange(i_lo[0], i_hi[0] + 1)
    ys = g[1] + h * np.arange(i_lo[1], i_hi[1] + 1)
    return xs, ys, int(-i_lo[1] * len(xs) - i_lo[0])


def _free_cells(xs: FloatArray, ys: FloatArray, c: FloatArray, r: FloatArray) -> NDArray[np.bool_]:
    """Grid nodes outside every disc."""
    free = np.ones((len(ys), len(xs)), dtype=bool)
    for (cx, cy), cr in zip(c, r, strict=True):
        x0, x1 = np.searchsorted(xs, (cx - cr, cx + cr))
        y0, y1 = np.searchsorted(ys, (cy - cr, cy + cr))
        dx = xs[x0:x1] - cx
        dy = ys[y0:y1] - cy
        free[y0:y1, x0:x1] &= dy[:, None] ** 2 + dx[None, :] ** 2 >= cr * cr
    return free


_NEIGHBOURS = ((0, 1), (1, -1), (1, 0), (1, 1), (-1, -1), (-1, 0), (-1, 1), (0, -1))
"""``(dy, dx)`` of a node's eight neighbours in the order its row of the grid graph lists
them: right, down-left, down, down-right (ascending), then up-left, up, up-right, left
(ascending), the order in which an undirected Dijkstra over the graph of each edge stored
once at its lower node scans a node's row and then its row of the transpose."""

_NO_LIMIT = float(np.finfo(float).max)
"""The ``limit`` of the grid's Dijkstra: every finite path is within it, an infinite
length is not, so an edge of infinite length is never followed, as if it were absent."""


def _grid_graph(free: NDArray[np.bool_], h: float) -> csr_matrix:
    """The 8-connected graph of the grid nodes as a directed graph, edges weighted by their
    length and infinite where the neighbour is blocked or off the grid.

    Every row has the same eight entries in the same order (:data:`_NEIGHBOURS`), so the
    structure is two whole-array steps and the blocked cells only mark their few incoming
    entries: much cheaper than picking out the edges between free nodes, and it spares the
    transpose that an undirected search builds. A Dijkstra from a free node with
    ``limit=_NO_LIMIT`` (see :func:`_grid_dijkstra`) then relaxes exactly the edges between
    free nodes in exactly the order the undirected search did, so its costs and
    predecessors are the same to the bit.
    """
    ny, nx = free.shape
    n = nx * ny
    step = np.array([dy * nx + dx for dy, dx in _NEIGHBOURS], dtype=np.int32)
    diagonal = h * np.sqrt(2)
    weight = _rows(np.array([h, diagonal, h, diagonal, diagonal, h, diagonal, h]), n, 0)
    lengths = weight.reshape(ny, nx, 8)
    lengths[:, -1, [0, 3, 6]] = np.inf  # no neighbour to the right
    lengths[:, 0, [1, 4, 7]] = np.inf  # nor to the left
    lengths[-1, :, 1:4] = np.inf  # nor below
    lengths[0, :, 4:7] = np.inf  # nor above
    blocked = np.flatnonzero(~free)
    if len(blocked):
        # The nodes whose k-th neighbour is a blocked cell; where the step wraps a row, the
        # k-th neighbour is off the grid and its entry infinite already.
        source = blocked[:, None] - step
        entry = source * 8 + np.arange(8)
        weight[entry[(source >= 0) & (source < n)]] = np.inf
    neighbour = _rows(step, n, 1)
    # Entries of infinite length only need an index inside the grid; a step (at most a row
    # and a node) leaves it only from the first two rows or the last two.
    rows = neighbour.reshape(ny, nx * 8)
    for end in (rows[:2], rows[-2:]):
        np.clip(end, 0, n - 1, out=end)
    indptr = np.arange(0, 8 * n + 1, 8, dtype=np.int32)
    return csr_matrix((weight, neighbour, indptr), shape=(n, n))


def _rows(first: NDArray[Any], count: int, shift: int) -> NDArray[Any]:
    """``count`` rows laid end to end, row ``v`` being ``first + v * shift``: built by
    doubling, a few whole-block copies instead of a loop over short rows."""
    out = np.empty((count, len(first)), dtype=first.dtype)
    out[0] = first
    filled = 1
    while filled < count:
        m = min(filled, count - filled)
        if shift:
            np.add(out[:m], filled * shift, out=out[filled : filled + m])
        else:
            out[filled : filled + m] = out[:m]
        filled += m
    return out.reshape(-1)


def _grid_dijkstra(
    free: NDArray[np.bool_], h: float, source: int
) -> tuple[FloatArray, NDArray[np.int32]]:
    """Cost to ``source`` (a free node) and predecessor of every grid node, through free
    nodes only (``inf`` and ``-9999`` where unreachable)."""
    cost, pred = dijkstra(
        _grid_graph(free, h),
        directed=True,
        indices=source,
        return_predecessors=True,
        limit=_NO_LIMIT,
    )
    return cost, pred


def _follow(
    a: FloatArray,
    g: FloatArray,
    c: FloatArray,
    r: FloatArray,
    xs: FloatArray,
    ys: FloatArray,
    h: float,
    cost: FloatArray,
    pred: NDArray[np.integer],
    goal_node: int,
    tol: float,
) -> FloatArray | None:
    """Enter the grid near ``a`` where it sees a node, follow the path, pull the string.

    The sight lines are tested on Python floats with a margin that no rounding of
    :func:`segment_distances` can cross (as :func:`clearly_off_segment` does), and the path
    is walked only up to its first vertex out of sight; a line too close to call leaves the
    whole answer to :func:`_follow_arrays`, so it is always the same as its.
    """
    nx, ny = len(xs), len(ys)
    ax, ay = float(a[0]), float(a[1])
    x_grid, y_grid = xs.tolist(), ys.tolist()
    discs = [
        (cx, cy, limit) for (cx, cy), limit in zip(c.tolist(), (r - tol).tolist(), strict=True)
    ]
    size = max(abs(ax), abs(ay), abs(x_grid[0]), abs(x_grid[-1]), abs(y_grid[0]), abs(y_grid[-1]))
    size = max(size, abs(float(g[0])), abs(float(g[1])), *(abs(v) for d in discs for v in d[:2]))
    margin = 1e-9 * (1.0 + size)
    # The nodes of the 5 x 5 block around ``a`` (clipped to the grid), ascending, reachable.
    i = int(np.round((a[0] - xs[0]) / h))
    j = int(np.round((a[1] - ys[0]) / h))
    cols = [min(max(i + k, 0), nx - 1) for k in range(-2, 3)]
    rows = [min(max(j + k, 0), ny - 1) for k in range(-2, 3)]
    near = [v for v in sorted({y * nx + x for y in rows for x in cols}) if cost[v] < np.inf]
    if not near:
        return None
    seen = []
    for v in near:
        sight = _sight(ax, ay, x_grid[v % nx], y_grid[v // nx], discs, margin)
        if sight is None:
            return _follow_arrays(a, g, c, r, xs, ys, h, cost, pred, goal_node, tol)
        if sight:
            seen.append(v)
    if not seen:
        return None
    index = np.array(seen)
    dx = np.array([x_grid[v % nx] for v in seen]) - a[0]
    dy = np.array([y_grid[v // nx] for v in seen]) - a[1]
    node = seen[int(np.argmin(np.hypot(dx, dy) + cost[index]))]
    # Walk the path to the first vertex ``a`` does not see (the goal's vertex is the goal).
    gx, gy = float(g[0]), float(g[1])
    vertices: list[tuple[float, float]] = []
    blocked = -1
    while True:
        at_goal = node == goal_node
        vertex = (gx, gy) if at_goal else (x_grid[node % nx], y_grid[node // nx])
        vertices.append(vertex)
        sight = _sight(ax, ay, vertex[0], vertex[1], discs, margin)
        if sight is None:
            return _follow_arrays(a, g, c, r, xs, ys, h, cost, pred, goal_node, tol)
        if not sight:
            blocked = len(vertices) - 1
            break
        if at_goal:
            break
        node = int(pred[node])
    last = len(vertices) - 1 if blocked < 0 else max(blocked - 1, 0)
    more = blocked >= 0 and not at_goal  # vertices beyond the first out of sight
    lx, ly = vertices[last]
    if np.hypot(lx - ax, ly - ay) < 1e-9 and (last + 1 < len(vertices) or more):
        if last + 1 == len(vertices):  # the next vertex, not walked to yet
            node = int(pred[node])
            vertices.append(
                (gx, gy) if node == goal_node else (x_grid[node % nx], y_grid[node // nx])
            )
        last += 1
    return np.array(vertices[last])


def _sight(
    ax: float,
    ay: float,
    bx: float,
    by: float,
    discs: list[tuple[float, float, float]],
    margin: float,
) -> bool | None:
    """Whether the segment ``a → b`` keeps ``limit`` or more from every disc ``(x, y,
    limit)`` as :func:`segment_distances` finds it, or ``None`` where a distance lies within
    ``margin`` of its limit (too close to call on floats)."""
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    unsure = False
    for cx, cy, limit in discs:
        if limit <= 0.0:
            continue  # every distance is at least 0
        wx, wy = cx - ax, cy - ay
        t = (wx * dx + wy * dy) / length2 if length2 > 0.0 else 0.0
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        ex, ey = wx - t * dx, wy - t * dy
        gap2 = ex * ex + ey * ey
        reach = limit + margin
        if gap2 > reach * reach:
            continue
        inner = limit - margin
        if inner > 0.0 and gap2 < inner * inner:
            return False
        unsure = True
    return None if unsure else True


def _follow_arrays(
    a: FloatArray,
    g: FloatArray,
    c: FloatArray,
    r: FloatArray,
    xs: FloatArray,
    ys: FloatArray,
    h: float,
    cost: FloatArray,
    pred: NDArray[np.integer],
    goal_node: int,
    tol: float,
) -> FloatArray | None:
    """:func:`_follow` on whole arrays: its reference, and its answer where the float test
    of a sight line is too close to call."""
    nx, ny = len(xs), len(ys)
    index = np.arange(nx * ny).reshape(ny, nx)
    ix = np.clip(np.round((a[0] - xs[0]) / h).astype(int) + np.arange(-2, 3), 0, nx - 1)
    iy = np.clip(np.round((a[1] - ys[0]) / h).astype(int) + np.arange(-2, 3), 0, ny - 1)
    near = np.unique(index[np.ix_(iy, ix)].ravel())
    near = near[np.isfinite(cost[near])]
    if len(near) == 0:
        return None
    points = np.column_stack((xs[near % nx], ys[near // nx]))
    seen = np.all(segment_distances(a, points, c) >= r - tol, axis=1)
    if not seen.any():
        return None
    near, points = near[seen], points[seen]
    total = np.hypot(*(points - a).T) + cost[near]
    node = int(near[np.argmin(total)])
    path = [node]
    while path[-1] != goal_node:
        path.append(int(pred[path[-1]]))
    nodes = np.asarray(path)
    vertices = np.column_stack((xs[nodes % nx], ys[nodes // nx]))
    vertices[-1] = g
    clear = np.all(segment_distances(a, vertices, c) >= r - tol, axis=1)
    blocked = np.flatnonzero(~clear)
    last = len(vertices) - 1 if len(blocked) == 0 else max(int(blocked[0]) - 1, 0)
    if np.hypot(*(vertices[last] - a)) < 1e-9 and last + 1 < len(vertices):
        last += 1
    return vertices[last]
