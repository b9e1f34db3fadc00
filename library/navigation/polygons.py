"""Plane geometry of points, segments and polygons shared by the geometric planners.

>>> segment_distance((0.0, 1.0), (0.0, 0.0), (2.0, 0.0))
1.0
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

Point = tuple[float, float]
Vector = Sequence[float] | NDArray[np.float64]
"""A point or a direction: a pair, or an array of two [m]."""


def cross(a: Vector, b: Vector) -> float:
    """The 2-D cross product a_x b_y − a_y b_x.

    Args:
        a: first vector.
        b: second vector.

    Returns:
        the cross product (positive when b is left of a).

    >>> cross((1.0, 0.0), (0.0, 2.0))
    2.0
    """
    return float(a[0]) * float(b[1]) - float(a[1]) * float(b[0])


def side_of(start: Vector, end: Vector, point: Vector) -> float:
    """Signed distance of a point from the directed line start → end, positive on its left [m].

    Args:
        start: a point of the line [m].
        end: another point of the line [m].
        point: the point [m].

    Returns:
        the signed distance [m].

    >>> side_of((0, 0), (2, 0), (1, -3))
    -3.0
    """
    dx, dy = end[0] - start[0], end[1] - start[1]
    return cross((dx, dy), (point[0] - start[0], point[1] - start[1])) / math.hypot(dx, dy)


def segment_distance(point: Vector, start: Vector,
                     end: Vector) -> float:
    """Distance from a point to a segment [m].

    Args:
        point: the point [m].
        start: one end of the segment [m].
        end: the other end [m].

    Returns:
        the distance [m].

    >>> segment_distance((3.0, 4.0), (0.0, 0.0), (0.0, 0.0))
    5.0
    """
    ex, ey = end[0] - start[0], end[1] - start[1]
    length2 = ex * ex + ey * ey
    projection = (point[0] - start[0]) * ex + (point[1] - start[1]) * ey
    t = 0.0 if length2 == 0.0 else min(1.0, max(0.0, projection / length2))
    return math.hypot(point[0] - start[0] - t * ex, point[1] - start[1] - t * ey)


def segments_cross(a: Vector, b: Vector, c: Vector,
                   d: Vector) -> bool:
    """Whether the closed segments ab and cd share a point.

    Args:
        a: first end of the first segment [m].
        b: second end of the first segment [m].
        c: first end of the second segment [m].
        d: second end of the second segment [m].

    Returns:
        True when they touch or cross.

    >>> segments_cross((0, 0), (2, 2), (0, 2), (2, 0))
    True
    >>> segments_cross((0, 0), (1, 0), (0, 1), (1, 1))
    False
    """
    def orient(p: Vector, q: Vector, r: Vector) -> float:
        return cross((q[0] - p[0], q[1] - p[1]), (r[0] - p[0], r[1] - p[1]))

    d1, d2 = orient(c, d, a), orient(c, d, b)
    d3, d4 = orient(a, b, c), orient(a, b, d)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and 0 not in (d1, d2, d3, d4):
        return True
    return any(o == 0.0 and segment_distance(p, s, e) == 0.0
               for o, p, s, e in ((d1, a, c, d), (d2, b, c, d), (d3, c, a, b), (d4, d, a, b)))


def inside_polygon(point: Vector, polygon: NDArray[np.float64]) -> bool:
    """Even-odd test of a point against a polygon.

    Args:
        point: the point [m].
        polygon: (n, 2) vertices in order [m].

    Returns:
        True inside.

    >>> inside_polygon((0.5, 0.5), np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]]))
    True
    """
    x, y = point
    inside = False
    count = len(polygon)
    for i in range(count):
        x1, y1 = polygon[i]
        x2, y2 = polygon[(i + 1) % count]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def segment_polygon_distance(start: Vector, end: Vector,
                             polygon: NDArray[np.float64]) -> float:
    """Distance between a segment and a polygon's area, 0 when they meet [m].

    Args:
        start: one end of the segment [m].
        end: the other end [m].
        polygon: (n, 2) vertices in order [m].

    Returns:
        the distance [m].

    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    >>> segment_polygon_distance((-1, 2), (2, 2), square)
    1.0
    >>> segment_polygon_distance((-1, 0.5), (2, 0.5), square)
    0.0
    """
    if inside_polygon(start, polygon) or inside_polygon(end, polygon):
        return 0.0
    best = math.inf
    count = len(polygon)
    for i in range(count):
        c, d = polygon[i], polygon[(i + 1) % count]
        if segments_cross(start, end, c, d):
            return 0.0
        best = min(best, segment_distance(c, start, end), segment_distance(d, start, end),
                   segment_distance(start, c, d), segment_distance(end, c, d))
    return best


def ray_intersection(origin: Vector, direction: float, other: Vector,
                     other_direction: float) -> Point | None:
    """Crossing of two lines given by a point and a direction angle each.

    Args:
        origin: a point of the first line [m].
        direction: its direction [rad].
        other: a point of the second line [m].
        other_direction: its direction [rad].

    Returns:
        the crossing [m], or None for parallel lines.

    >>> ray_intersection((0, 0), 0.0, (1, -1), math.pi / 2)
    (1.0, 0.0)
    """
    u = (math.cos(direction), math.sin(direction))
    w = (math.cos(other_direction), math.sin(other_direction))
    denominator = cross(u, w)
    if abs(denominator) < 1e-12:
        return None
    t = cross((other[0] - origin[0], other[1] - origin[1]), w) / denominator
    return (origin[0] + t * u[0], origin[1] + t * u[1])
