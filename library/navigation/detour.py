"""Detours around obstacles in large free space (book §7.2.1, Algorithm 7.3, Figs. 7.10–7.11).

The segment B → E is checked against the obstacle polygons. If it cuts one, the obstacle
point farthest from the line is found on each side, and the side whose farthest point is
nearer to the line is taken; a circle of radius d_min is drawn around that point, and the
tangents to it from B and from E cross at the path point M; B–M and M–E are checked again.
If the segment cuts nothing but the d_min circle of the obstacle point nearest to it does,
the tangent step is done with that point, on the side away from it.

Geometry: the tangents from P to the circle (centre C, radius r) leave P at θ_c ± asin(r/|PC|);
the one passing C on the detour's side is used. Chosen where the book is silent: a start or
end inside a clearance disc has no tangent and raises `ValueError`; the recursion stops at
`depth` levels (the last segments are then returned unchecked).

>>> square = np.array([[2.0, -1.0], [3.0, -1.0], [3.0, 0.5], [2.0, 0.5]])
>>> [tuple(round(c, 6) for c in p) for p in plan_detour((0.0, 0.0), (5.0, 0.0), [square], 0.5)]
[(0.0, 0.0), (1.865384, 0.994871), (3.043478, 1.043478), (5.0, 0.0)]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ib2c.library.navigation.polygons import (
    Point,
    Vector,
    ray_intersection,
    segment_distance,
    segment_polygon_distance,
    side_of,
)


def tangent_direction(point: Vector, centre: Vector, radius: float,
                      side: float) -> float:
    """Direction of the tangent from a point that passes the circle on the given side.

    Args:
        point: P, outside the circle [m].
        centre: C [m].
        radius: r [m].
        side: +1 to pass C with C on the right (the tangent turned CCW from PC), −1 the other.

    Returns:
        θ_c + side·asin(r/|PC|) [rad].

    Raises:
        ValueError: when P lies inside the circle.

    >>> round(math.degrees(tangent_direction((0, 0), (2, 0), 1.0, 1.0)), 6)
    30.0
    """
    dx, dy = centre[0] - point[0], centre[1] - point[1]
    distance = math.hypot(dx, dy)
    if distance <= radius:
        raise ValueError("the point lies inside the clearance circle: no tangent")
    return math.atan2(dy, dx) + side * math.asin(radius / distance)


def detour_point(start: Vector, end: Vector, centre: Vector,
                 radius: float, side: float) -> Point:
    """M, the crossing of the tangents from B and E that pass the circle on one side.

    Args:
        start: B [m].
        end: E [m].
        centre: C, the prominent obstacle point [m].
        radius: d_min [m].
        side: +1 to pass C on the left of B → E, −1 on the right.

    Returns:
        M [m].

    >>> tuple(round(c, 6) for c in detour_point((0, 0), (4, 0), (2, 0), 1.0, 1.0))
    (2.0, 1.154701)
    """
    from_start = tangent_direction(start, centre, radius, side)
    from_end = tangent_direction(end, centre, radius, -side)
    crossing = ray_intersection(start, from_start, end, from_end)
    if crossing is None:  # both tangents parallel: the circle is far behind; keep B → E
        raise ValueError("the tangents from B and E do not cross")
    return crossing


def _farthest_on_each_side(start: Vector, end: Vector,
                           polygon: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
    sides = np.array([side_of(start, end, vertex) for vertex in polygon])
    left, right = sides.max(), -sides.min()
    if left <= 0.0:  # the whole obstacle is right of the line (it only touches it)
        return 1.0, polygon[int(np.argmax(sides))]
    if right <= 0.0:
        return -1.0, polygon[int(np.argmin(sides))]
    if left <= right:
        return 1.0, polygon[int(np.argmax(sides))]
    return -1.0, polygon[int(np.argmin(sides))]


def plan_detour(start: Vector, goal: Vector,
                obstacles: Sequence[NDArray[np.float64]], clearance: float,
                depth: int = 8) -> list[Point]:
    """Path points from S to Z around polygonal obstacles (Algorithm 7.3).

    Args:
        start: S [m].
        goal: Z [m].
        obstacles: polygons, each (n, 2) vertices in order [m].
        clearance: d_min [m].
        depth: the recursion limit.

    Returns:
        the polyline S, M₁, …, Z [m].
    """
    start_point = (float(start[0]), float(start[1]))
    goal_point = (float(goal[0]), float(goal[1]))
    if depth <= 0 or start_point == goal_point:
        return [start_point, goal_point]
    point = _detour_step(start_point, goal_point, obstacles, clearance)
    if point is None:
        return [start_point, goal_point]
    first = plan_detour(start_point, point, obstacles, clearance, depth - 1)
    second = plan_detour(point, goal_point, obstacles, clearance, depth - 1)
    return first + second[1:]


def _detour_step(start: Point, end: Point, obstacles: Sequence[NDArray[np.float64]],
                 clearance: float) -> Point | None:
    cut = [polygon for polygon in obstacles if segment_polygon_distance(start, end, polygon) == 0.0]
    if cut:
        # the cut obstacle reaching least far from the line decides
        choices = [_farthest_on_each_side(start, end, polygon) for polygon in cut]
        side, centre = min(choices, key=lambda c: abs(side_of(start, end, c[1])))
        return detour_point(start, end, centre, clearance, side)
    nearest, nearest_distance = None, clearance
    for polygon in obstacles:
        for vertex in polygon:
            distance = segment_distance(vertex, start, end)
            if distance < nearest_distance - 1e-9:
                nearest, nearest_distance = vertex, distance
    if nearest is None:
        return None
    # pass the point on its far side: the path moves away from it
    side = -1.0 if side_of(start, end, nearest) > 0.0 else 1.0
    return detour_point(start, end, nearest, clearance, side)
