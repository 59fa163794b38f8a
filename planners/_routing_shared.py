"""What the two routing planners share: parameter checks, the start check, the geodesic
target and the swept-disc test against discs that hold still or take a committed step."""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Iterable
from typing import Any

import numpy as np

from sass_bt import geometry
from sass_bt.errors import closest
from sass_bt.planning.api import Parameter, RoutingRequest

AT_GOAL = 1e-9
"""An agent nearer than this to its goal is there."""

OVERLAP_TOL = 1e-9
"""Start positions closer than ``r_i + r_j − tol`` are an overlap (the request is infeasible)."""


def check_names(owner: str, params: dict[str, Any], declared: tuple[Parameter, ...]) -> None:
    """A TypeError naming an unknown parameter, with the closest known name."""
    known = [p.name for p in declared]
    for name in params:
        if name not in known:
            close = closest(name, known)
            hint = f" (did you mean {close!r}?)" if close else ""
            raise TypeError(f"{owner}: unknown parameter {name!r}{hint}; known: {', '.join(known)}")


def describe(name: str, planner: Any, declared: tuple[Parameter, ...]) -> str:
    """``Name(param=value, …)`` for a planner's ``__repr__``."""
    inner = ", ".join(f"{p.name}={getattr(planner, p.name)!r}" for p in declared)
    return f"{name}({inner})"


def angles(value: Any, name: str, owner: str) -> tuple[float, ...]:
    """A sequence of turns in degrees, each in ``(0, 180]``."""
    if isinstance(value, str | bytes) or not isinstance(value, Iterable):
        raise TypeError(f"{owner}: {name} must be a sequence of degrees")
    out: list[float] = []
    for item in value:
        if isinstance(item, bool) or not isinstance(item, int | float):
            raise TypeError(f"{owner}: {name} must hold numbers, got {item!r}")
        if not 0.0 < float(item) <= 180.0:
            single = name.replace("_", " ")[:-1]
            raise ValueError(f"{owner}: {single} {item!r} is not in (0, 180] degrees")
        out.append(float(item))
    return tuple(out)


def request_arrays(
    request: RoutingRequest,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The agents' positions, goals and radii, the static discs ``(x, y, r)`` and the
    moving discs ``(x, y, dx, dy, r)`` of a request, as arrays."""
    agents = request.agents
    pos = np.array([a.position for a in agents], dtype=float).reshape(-1, 2)
    goal = np.array([a.goal for a in agents], dtype=float).reshape(-1, 2)
    rad = np.array([a.radius for a in agents], dtype=float)
    obstacles = np.array(request.obstacles, dtype=float).reshape(-1, 3)
    moving = np.array(request.moving, dtype=float).reshape(-1, 5)
    return pos, goal, rad, obstacles, moving


def start_overlap(
    request: RoutingRequest, pos: np.ndarray, rad: np.ndarray, obstacles: np.ndarray
) -> str | None:
    """Why the request is infeasible at its start (two discs overlap), or ``None``."""
    if len(pos) > 1:  # one agent overlaps no other
        pairs = geometry.overlaps(pos, rad, tol=OVERLAP_TOL)
        if len(pairs):
            i, j = (int(v) for v in pairs[0])
            return f"robots {request.agents[i].id} and {request.agents[j].id} overlap at the start"
    if len(obstacles) and not _clearly_off_obstacles(
        pos.tolist(), rad.tolist(), obstacles.tolist()
    ):
        gap = pos[:, None, :] - obstacles[None, :, :2]
        distance = np.sqrt(np.einsum("ijk,ijk->ij", gap, gap))
        hit = distance < rad[:, None] + obstacles[None, :, 2] - OVERLAP_TOL
        if hit.any():
            i, j = (int(v) for v in np.argwhere(hit)[0])
            x, y, r = obstacles[j]
            return (
                f"robot {request.agents[i].id} overlaps obstacle {j} "
                f"(at ({x:g}, {y:g}), radius {r:g}) at the start"
            )
    return None


def _clearly_off_obstacles(
    pos: list[list[float]], rad: list[float], obstacles: list[list[float]]
) -> bool:
    """Whether every agent is farther from every obstacle than ``r + R − OVERLAP_TOL`` by a
    margin (relative 1e-12) that no rounding of :func:`start_overlap`'s numpy test can close:
    then that test finds no overlap; an agent near the limit is left to it."""
    for (x, y), r in zip(pos, rad, strict=True):
        for ox, oy, orad in obstacles:
            dx, dy = x - ox, y - oy
            limit = r + orad - OVERLAP_TOL
            if limit > 0.0 and not dx * dx + dy * dy > (limit * (1.0 + 1e-12)) ** 2:
                return False
    return True


def geodesic_target(
    here: np.ndarray,
    goal: np.ndarray,
    radius: float,
    centers: np.ndarray,
    radii: np.ndarray,
    *,
    clearance: float,
    resolution: float | None,
) -> np.ndarray:
    """The goal, or the next corner of the shortest way around the static discs."""
    if len(centers) == 0:
        return goal
    waypoint = geometry.waypoint_around_discs(
        here,
        goal,
        centers,
        radii + radius + clearance,
        resolution=resolution or max(radius / 2.0, 1.0),
        tol=clearance,
    )
    return goal if waypoint is None else waypoint


FIELD_CELLS_KEPT = 8_000_000
"""Grid cells of the cost-to-go fields a planner keeps, about 100 MB (least recently used
dropped first): a thousand robots steer for a thousand goals."""


def field_target(
    fields: OrderedDict[tuple, geometry.CostField],
    here: np.ndarray,
    goal: np.ndarray,
    radius: float,
    centers: np.ndarray,
    radii: np.ndarray,
    *,
    clearance: float,
    resolution: float | None,
) -> np.ndarray:
    """:func:`geodesic_target` read off a cost-to-go field shared per goal and disc set.

    The field is computed once for a goal, a set of static discs and a box (snapped to a
    coarse lattice, see :func:`~sass_bt.geometry.field_box`), and reused by every agent and
    tick with the same goal and discs that starts in that box.
    """
    grown = radii + radius + clearance
    if len(centers) == 0:
        return goal
    limit = grown - clearance
    if geometry.clearly_off_segment(here, goal, centers, limit) or np.all(
        geometry.segment_distances(here, goal, centers)[0] >= limit
    ):
        return goal
    h = float(resolution or max(radius / 2.0, 1.0))
    lo, hi = geometry.field_box(goal, centers, grown, resolution=h, start=here)
    key = (goal.tobytes(), centers.tobytes(), grown.tobytes(), h, lo.tobytes(), hi.tobytes())
    field = fields.get(key)
    if field is None:
        field = geometry.CostField(goal, centers, grown, resolution=h, box=(lo, hi), tol=clearance)
        fields[key] = field
        kept = sum(f.nx * f.ny for f in fields.values())
        while kept > FIELD_CELLS_KEPT and len(fields) > 1:
            _, dropped = fields.popitem(last=False)
            kept -= dropped.nx * dropped.ny
    else:
        fields.move_to_end(key)
    # The straight segment was found blocked above, by the very test the field would make.
    waypoint = field.waypoint(here, sees_goal=False)
    return goal if waypoint is None else waypoint


def swept_clear(
    position: np.ndarray,
    radius: float,
    options: np.ndarray,
    other_pos: np.ndarray,
    other_step: np.ndarray,
    other_rad: np.ndarray,
    clearance: float,
) -> np.ndarray:
    """``(options, others)``: does each motion of the disc keep clear of each other disc?

    Discs already closer than the clearance (touching starts) may not come any closer, but
    moving apart stays allowed, so no pair is frozen by the epsilon itself.
    """
    needed = other_rad + radius + clearance
    now = geometry.min_distance_during_motion(position, np.zeros(2), other_pos, np.zeros(2))
    threshold = np.minimum(needed, now)
    closest = geometry.min_distance_during_motion(
        position, options[:, None, :], other_pos[None, :, :], other_step[None, :, :]
    )
    return np.asarray(closest) >= threshold[None, :]


Row = tuple[float, float, float, float, float]
"""Five Python floats: one disc of a swept test (see :func:`clear_of`), or one claim."""


def swept_rows(
    position: tuple[float, float],
    radius: float,
    others: Iterable[tuple[float, float, float, float, float]],
    clearance: float,
) -> list[Row]:
    """The rows :func:`clear_of` tests, for other discs ``(x, y, dx, dy, r)``: what
    :func:`swept_clear` computes of them before it looks at the motions, on Python floats."""
    px, py = position
    rows: list[Row] = []
    for qx, qy, ex, ey, q in others:
        rx, ry = px - qx, py - qy
        needed = q + radius + clearance
        now = math.sqrt(rx * rx + ry * ry)  # how far apart they stand
        rows.append((rx, ry, ex, ey, needed if needed <= now else now))
    return rows


def clear_of(rows: list[Row], dx: float, dy: float) -> bool:
    """:func:`swept_clear` of one motion ``(dx, dy)`` against every row ``(rx, ry, ex, ey,
    threshold)`` (``(rx, ry)`` = the disc's position minus the other's, ``(ex, ey)`` the
    other's step), on Python floats: the same IEEE operations in the same order as
    :func:`~sass_bt.geometry.min_distance_during_motion`, so it answers alike to the bit
    (``now``, with no motion, is ``sqrt(rx² + ry²)`` exactly: ``t = 0`` adds nothing)."""
    for rx, ry, ex, ey, threshold in rows:
        vx, vy = dx - ex, dy - ey
        speed2 = vx * vx + vy * vy
        t = -(rx * vx + ry * vy) / speed2 if speed2 > 0.0 else 0.0
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        cx, cy = rx + t * vx, ry + t * vy
        if not math.sqrt(cx * cx + cy * cy) >= threshold:
            return False
    return True


def number(value: Any, name: str, owner: str) -> float:
    """A finite number (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"{owner}: {name} must be a number, got {value!r}")
    if not math.isfinite(float(value)):
        raise ValueError(f"{owner}: {name} must be finite, got {value!r}")
    return float(value)
