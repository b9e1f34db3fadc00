"""Path points after Schweikard: a corridor of width 2h around obstacles (book §7.2.1, Alg. 7.4).

From P = S to Q = G: if P → Q cuts an obstacle, a line at right angles is erected at the
cutting point; a path point is placed at the distance d beyond the obstacle's extent δ along
that line (δ = 0 when the line runs into free room at once; δ > d for concave obstacles,
Fig. 7.13), and P → P' and P' → Q are checked again. If P → Q cuts nothing, the corridor of
width 2h around it is checked; where an obstacle reaches into it, a path point is placed at
the distance h from the intruding point, at right angles to P → Q, on the free side, and both
parts are checked again.

The book leaves open where exactly the line is erected and which way it goes. Chosen here:
it is erected in the middle of the chord of P → Q inside the first obstacle cut (at the
cutting point itself it may graze a corner or run along a face met at right angles), and it
goes to the side where the obstacle's extent δ is smaller; the intruding point of the
corridor is the point of the obstacle nearest to P → Q, and the path point goes to h + d
from it (at h the new parts graze it again and again). A path point closer than h to an
obstacle moves on along its line by d until it is clear. A depth limit ends endless
subdivision (the last parts are then returned unchecked).

>>> box = np.array([[2.0, -1.0], [3.0, -1.0], [3.0, 0.5], [2.0, 0.5]])
>>> [tuple(round(c, 6) for c in p) for p in schweikard_path((0, 0), (5, 0), [box], 0.6, 0.3)]
[(0.0, 0.0), (2.5, 1.1), (5.0, 0.0)]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ib2c.library.navigation.polygons import (
    Point,
    Vector,
    cross,
    inside_polygon,
    segment_polygon_distance,
)


def _crossings(origin: Vector, direction: Vector, polygon: NDArray[np.float64]) -> list[float]:
    """Ray parameters t ≥ 0 where origin + t·direction meets the polygon's edges."""
    values = []
    count = len(polygon)
    for i in range(count):
        a, b = polygon[i], polygon[(i + 1) % count]
        edge = (b[0] - a[0], b[1] - a[1])
        denominator = cross(direction, edge)
        if abs(denominator) < 1e-15:
            continue
        offset = (a[0] - origin[0], a[1] - origin[1])
        t = cross(offset, edge) / denominator
        u = cross(offset, direction) / denominator
        if t >= 0.0 and 0.0 <= u <= 1.0:
            values.append(t)
    return sorted(values)


def extent_along(origin: Vector, direction: Vector, polygon: NDArray[np.float64]) -> float:
    """δ, how far a ray from a point runs inside the polygon before free room [m].

    Args:
        origin: the start of the ray [m].
        direction: its unit direction.
        polygon: (n, 2) vertices [m].

    Returns:
        0 when the ray starts outside, else the distance to its first exit [m].

    >>> extent_along((0.5, 0.2), (0.0, 1.0), np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]]))
    0.8
    """
    if not inside_polygon(origin, polygon):
        return 0.0
    exits = _crossings(origin, direction, polygon)
    return exits[0] if exits else 0.0


def first_cut(start: Vector, end: Vector, polygon: NDArray[np.float64]) -> float | None:
    """Fraction of start → end at its first meeting with the polygon's boundary.

    Args:
        start: P [m].
        end: Q [m].
        polygon: (n, 2) vertices [m].

    Returns:
        the fraction in [0, 1], or None when the segment stays outside.

    >>> first_cut((0, 0.5), (4, 0.5), np.array([[1, 0], [2, 0], [2, 1], [1, 1.0]]))
    0.25
    """
    direction = (end[0] - start[0], end[1] - start[1])
    hits = [t for t in _crossings(start, direction, polygon) if t <= 1.0]
    return hits[0] if hits else None


def _closest_point(start: Vector, end: Vector, polygon: NDArray[np.float64]) -> NDArray[np.float64]:
    """The point of the polygon's boundary nearest to the segment."""
    best, best_distance = polygon[0], math.inf
    ex, ey = end[0] - start[0], end[1] - start[1]
    length2 = ex * ex + ey * ey
    count = len(polygon)
    candidates = list(polygon)
    for i in range(count):  # feet of the segment's ends on every edge
        a, b = polygon[i], polygon[(i + 1) % count]
        edge = b - a
        for p in (start, end):
            t = min(1.0, max(0.0, float((p[0] - a[0]) * edge[0] + (p[1] - a[1]) * edge[1])
                             / float(edge @ edge)))
            candidates.append(a + t * edge)
    for point in candidates:
        t = min(1.0, max(0.0, ((point[0] - start[0]) * ex + (point[1] - start[1]) * ey)
                         / length2))
        distance = math.hypot(point[0] - start[0] - t * ex, point[1] - start[1] - t * ey)
        if distance < best_distance:
            best, best_distance = point, distance
    return np.asarray(best, dtype=float)


def _path_point(start: Point, end: Point, obstacles: Sequence[NDArray[np.float64]],
                distance: float, half_width: float) -> Point | None:
    length = math.dist(start, end)
    along = ((end[0] - start[0]) / length, (end[1] - start[1]) / length)
    normal = (-along[1], along[0])
    cuts = [(t, polygon) for polygon in obstacles
            if (t := first_cut(start, end, polygon)) is not None]
    if cuts:
        t, polygon = min(cuts, key=lambda c: c[0])
        direction = (end[0] - start[0], end[1] - start[1])
        later = [u for u in _crossings(start, direction, polygon) if u > t + 1e-12]
        # the middle of the chord inside the obstacle, not the cutting point itself: there
        # the line may graze a corner or run along a face met at right angles
        middle = 0.5 * (t + min(later[0], 1.0)) if later else t
        probe = (start[0] + middle * direction[0], start[1] + middle * direction[1])
        choices = []
        for side in (1.0, -1.0):
            extent = extent_along(probe, (side * normal[0], side * normal[1]), polygon)
            choices.append((extent, side))
        extent, side = min(choices)
        return _clear_point(probe, (side * normal[0], side * normal[1]), extent + distance,
                            distance, obstacles, half_width)
    intruding = [polygon for polygon in obstacles
                 if segment_polygon_distance(start, end, polygon) < half_width - 1e-9]
    if not intruding:
        return None
    points = [_closest_point(start, end, polygon) for polygon in intruding]
    point = min(points, key=lambda p: abs(cross(along, (p[0] - start[0], p[1] - start[1]))))
    lateral = cross(along, (point[0] - start[0], point[1] - start[1]))
    side = -1.0 if lateral > 0.0 else 1.0
    # h + d rather than h: at exactly h the new parts graze the point again and again
    return _clear_point(point, (side * normal[0], side * normal[1]), half_width + distance,
                        distance, obstacles, half_width)


def _clear_point(origin: Vector, direction: Vector, reach: float, step: float,
                 obstacles: Sequence[NDArray[np.float64]], half_width: float,
                 attempts: int = 20) -> Point:
    """The point at `reach` along the direction, moved on by `step` until h clear of all."""
    for _ in range(attempts):
        point = (float(origin[0] + reach * direction[0]), float(origin[1] + reach * direction[1]))
        if all(segment_polygon_distance(point, point, polygon) >= half_width
               for polygon in obstacles):
            return point
        reach += step
    return point


def schweikard_path(start: Vector, goal: Vector, obstacles: Sequence[NDArray[np.float64]],
                    distance: float, half_width: float, depth: int = 10) -> list[Point]:
    """Path points from S to G whose corridor of width 2h avoids the obstacles (Alg. 7.4).

    Args:
        start: S [m].
        goal: G [m].
        obstacles: polygons, each (n, 2) vertices in order [m].
        distance: d, the offset of a path point beyond a cut obstacle [m].
        half_width: h, half the corridor width [m].
        depth: the recursion limit.

    Returns:
        the polyline S … G [m].
    """
    p = (float(start[0]), float(start[1]))
    q = (float(goal[0]), float(goal[1]))
    if depth <= 0 or math.dist(p, q) < 1e-9:
        return [p, q]
    point = _path_point(p, q, obstacles, distance, half_width)
    if point is None:
        return [p, q]
    first = schweikard_path(p, point, obstacles, distance, half_width, depth - 1)
    second = schweikard_path(point, q, obstacles, distance, half_width, depth - 1)
    return first + second[1:]
