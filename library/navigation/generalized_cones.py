"""Generalized cones: half-angle lines between opposite shores (book §7.2.1, eqs. 7.10–7.16).

Two straight shores y = tan α1 (x − x_p1) + y_p1 and y = tan α2 (x − x_p2) + y_p2 meet at
S with x_s = (tan α1 x_p1 − tan α2 x_p2 + y_p2 − y_p1)/(tan α1 − tan α2) (7.14) and
y_s = tan α1 (x_s − x_p1) + y_p1 (7.15); the half-angle line (bisector)
y = tan((α1 + α2)/2)(x − x_s) + y_s (7.16) holds the points equidistant from both, the largest
clearance; the second bisector is perpendicular to it. (7.11)/(7.13) use α as the slope
while (7.14–7.16) use tan α: α is the shore's direction **angle** throughout. Parallel shores
have no S; their bisector is the mid-parallel.

Way point of a narrow (a convex point P and its normal onto the opposite shore): the book
distinguishes the angle between the shores below and above 90° and, for the latter, takes
the bisector where it cuts the normal through P. Chosen here for both cases, as the book's
construction is under-specified for the first: the way point W is where the normal PQ cuts
the bisector between the two shores, i.e. the point of PQ equidistant from both shore lines;
for parallel shores it is the midpoint of PQ.

>>> [round(c, 12) for c in shore_intersection((0.0, 0.0), 0.0, (0.0, 2.0), math.pi / 4)]
[-2.0, 0.0]
"""

from __future__ import annotations

import math

from ib2c.library.navigation.polygons import Point, Vector, cross, ray_intersection
from ib2c.library.navigation.river import foot_point


def shore_intersection(first: Vector, first_angle: float, second: Vector,
                       second_angle: float) -> Point | None:
    """S of (7.14–7.15) for shores through P1, P2 with direction angles α1, α2.

    Args:
        first: P1 = (x_p1, y_p1) on the first shore [m].
        first_angle: α1 [rad].
        second: P2 on the second shore [m].
        second_angle: α2 [rad].

    Returns:
        S [m], or None for parallel shores.

    >>> shore_intersection((0, 0), 0.3, (0, 1), 0.3 + math.pi) is None
    True
    """
    # (7.14) with tan α = sin α/cos α multiplied through: also valid for vertical shores
    return ray_intersection(first, first_angle, second, second_angle)


def bisector_angles(first_angle: float, second_angle: float) -> tuple[float, float]:
    """Directions (α1 + α2)/2 of the half-angle line (7.16) and of the perpendicular one.

    Args:
        first_angle: α1 [rad].
        second_angle: α2 [rad].

    Returns:
        the two bisector directions [rad].

    >>> [round(math.degrees(a), 6) for a in bisector_angles(0.0, math.pi / 2)]
    [45.0, 135.0]
    """
    middle = 0.5 * (first_angle + second_angle)
    return middle, middle + 0.5 * math.pi


def line_distance(point: Vector, through: Vector, angle: float) -> float:
    """Distance of a point from the line through a point with a direction angle [m].

    Args:
        point: the point [m].
        through: a point of the line [m].
        angle: the line's direction [rad].

    Returns:
        the distance [m].

    >>> line_distance((0.0, 3.0), (5.0, 1.0), 0.0)
    2.0
    """
    return abs(cross((math.cos(angle), math.sin(angle)),
                     (point[0] - through[0], point[1] - through[1])))


def narrow_way_point(point: Vector, point_angle: float, opposite: Vector,
                     opposite_angle: float) -> Point:
    """W on the normal from P to the opposite shore, equidistant from both shore lines.

    Args:
        point: P, the convex point [m].
        point_angle: direction of P's shore at P [rad].
        opposite: a point of the opposite shore [m].
        opposite_angle: its direction [rad].

    Returns:
        W [m].

    >>> [round(c, 12) for c in narrow_way_point((0.0, 0.0), 0.0, (5.0, 2.0), math.pi)]
    [0.0, 1.0]
    """
    far = (opposite[0] + math.cos(opposite_angle), opposite[1] + math.sin(opposite_angle))
    q = foot_point(point, opposite, far)
    width = math.hypot(q[0] - point[0], q[1] - point[1])
    # PQ is normal to the opposite shore: along it the distance to that shore falls by one
    # metre per metre, the distance to P's shore grows by |cos(α2 − α1)|
    crossing = abs(math.cos(opposite_angle - point_angle))
    t = 1.0 / (1.0 + crossing) if width > 0.0 else 0.0
    return (point[0] + t * (q[0] - point[0]), point[1] + t * (q[1] - point[1]))
