"""Formation geometry: the polygon a task's group stands on (pure functions of numbers).

The group takes the vertices of a regular polygon on the task circle, first vertex North,
clockwise (SPEC §5). The circle widens when the discs would not fit, and the polygon turns
(then widens) when a dead robot's disc stands on a vertex.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from . import geometry

__all__ = ["formation_radius", "formation_vertices"]


def formation_radius(radius: float, n: int, robot_radius: float, gap: float = 3.0) -> float:
    """The task's formation radius, widened when ``n`` discs would not fit on it.

    Neighbouring vertices must be at least ``(2 + gap)`` robot radii (plus one unit) apart:
    with the default gap a robot can still pass between two seated neighbours.
    """
    if n < 2:
        return radius
    spacing = (2.0 + gap) * robot_radius + 1.0
    return max(radius, spacing / (2.0 * float(np.sin(np.pi / n))))


def formation_vertices(
    center: tuple[float, float],
    radius: float,
    n: int,
    robot_radius: float,
    wrecks: tuple[tuple[float, float], ...] = (),
    gap: float = 3.0,
) -> NDArray[np.float64]:
    """The group's polygon around ``center``: first vertex North, clockwise, on the
    (widened) circle of ``radius``.

    A dead robot is a disc that never moves: if one stands on a vertex, the polygon is turned
    (then widened) by the least amount that frees every vertex, so no robot waits for ever on a
    slot it cannot take.
    """
    radius = formation_radius(radius, n, robot_radius, gap)
    if not wrecks:
        return geometry.polygon_vertices(center, radius, n)
    dead = np.asarray(wrecks, dtype=float).reshape(-1, 2)
    clear = 2.0 * robot_radius + 1.0
    c = np.asarray(center, dtype=float)
    spacing = 2.0 * np.pi / max(n, 1)
    turns = [0.0]
    for k in range(1, 9):
        turns += [k * spacing / 16.0, -k * spacing / 16.0]
    for grow in range(4):
        r = radius + grow * 2.0 * clear
        base = geometry.polygon_vertices(center, r, n) - c
        for turn in turns:
            cos, sin = np.cos(turn), np.sin(turn)
            verts = c + base @ np.array([[cos, sin], [-sin, cos]])
            gaps = np.linalg.norm(verts[:, None, :] - dead[None, :, :], axis=2)
            if gaps.min() >= clear:
                return verts
    return geometry.polygon_vertices(center, radius, n)
