"""Path points in the middle of a narrow passage, a "river" (book §7.2.1, eq. 7.1, Alg. 7.5).

Polygonal shores (Figs. 7.16–7.17): every convex point P of one shore drops its normal onto
the other shore; normals whose foot point Q lies on a segment P1P2 of that shore give the
path point K = (P + Q)/2. With φ the direction of P1P2 the foot point is
d = (y − y1) cos φ − (x − x1) sin φ, x_q = x + d sin φ, y_q = y − d cos φ (7.1; the book
prints d = (y2 − y1 + tan φ (x − x1)) cos φ, a typo). The foot point must lie within the
segment by min/max bounds (the printed x1 ≤ x_q ≤ x2 ∧ y1 ≤ y_q ≤ y2 assumes increasing
coordinates).

Chosen where the book is silent: a shore is a polyline with the river on its left; P is
convex when the shore turns right at P (the angle (S, P, R) on the river side is below 180°);
among the valid foot points of a P the nearest one counts, and only feet on the river side
of P.

Smooth shores (Figs. 7.18–7.19, Algorithm 7.5): at a convex point P of y = f1(x) (f1'' < 0)
a circle through P with its centre on P's normal grows or shrinks until it just touches
y = f2(x): r := r0, Δr := r0; if the circle cuts f2 and its cutting points are less than ε
apart r is accepted, else Δr := Δr/2, r := r − Δr; if it does not cut f2, r := r + Δr.

>>> foot_point((1.0, 2.0), (0.0, 0.0), (4.0, 0.0))
(1.0, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.navigation.polygons import Point, Vector, cross


def foot_point(point: Vector, first: Vector,
               second: Vector) -> Point:
    """Foot Q of the normal from P onto the line P1P2 (7.1, corrected).

    Args:
        point: P = (x, y) [m].
        first: P1 = (x1, y1) [m].
        second: P2 = (x2, y2) [m].

    Returns:
        Q = (x_q, y_q) [m].

    >>> tuple(round(c, 12) for c in foot_point((0.0, 2.0), (0.0, 0.0), (1.0, 1.0)))
    (1.0, 1.0)
    """
    angle = math.atan2(second[1] - first[1], second[0] - first[0])
    distance = ((point[1] - first[1]) * math.cos(angle)
                - (point[0] - first[0]) * math.sin(angle))
    return (float(point[0] + distance * math.sin(angle)),
            float(point[1] - distance * math.cos(angle)))


def within_segment(point: Vector, first: Vector,
                   second: Vector, tolerance: float = 1e-9) -> bool:
    """Whether a point of the line P1P2 lies between P1 and P2 (min/max bounds).

    Args:
        point: Q on the line [m].
        first: P1 [m].
        second: P2 [m].
        tolerance: slack of the bounds [m].

    Returns:
        the membership.

    >>> within_segment((1.0, 1.0), (2.0, 2.0), (0.0, 0.0))
    True
    """
    return all(min(first[i], second[i]) - tolerance <= point[i]
               <= max(first[i], second[i]) + tolerance for i in (0, 1))


def convex_points(shore: ArrayLike) -> list[int]:
    """Indices of the inner vertices where a shore (river on its left) bulges into the river.

    Args:
        shore: (n, 2) polyline [m].

    Returns:
        the indices of the convex points.

    >>> convex_points([(0, 0), (1, 1), (2, 0), (3, 0.5), (4, 0)])
    [1, 3]
    """
    shore = np.asarray(shore, dtype=float)
    return [i for i in range(1, len(shore) - 1)
            if cross(shore[i] - shore[i - 1], shore[i + 1] - shore[i]) < 0.0]


def river_path_points(shore: ArrayLike, opposite: ArrayLike) -> list[Point]:
    """Path points K midway between the convex points of a shore and the opposite shore.

    Args:
        shore: (n, 2) polyline with the river on its left [m].
        opposite: (m, 2) polyline of the other shore [m].

    Returns:
        the path points in the order of the convex points [m].

    >>> river_path_points([(0, 0), (1, 1), (2, 0)], [(-1, 3), (3, 3)])
    [(1.0, 2.0)]
    """
    shore = np.asarray(shore, dtype=float)
    opposite = np.asarray(opposite, dtype=float)
    points = []
    for i in convex_points(shore):
        p = shore[i]
        left = (-(shore[i + 1, 1] - shore[i - 1, 1]), shore[i + 1, 0] - shore[i - 1, 0])
        best, best_distance = None, math.inf
        for first, second in zip(opposite[:-1], opposite[1:], strict=True):
            q = foot_point(p, first, second)
            offset = (q[0] - p[0], q[1] - p[1])
            towards_river = offset[0] * left[0] + offset[1] * left[1] > 0.0
            if not (towards_river and within_segment(q, first, second)):
                continue
            distance = math.hypot(*offset)
            if distance < best_distance:
                best, best_distance = q, distance
        if best is not None:
            points.append((0.5 * float(p[0] + best[0]), 0.5 * float(p[1] + best[1])))
    return points


def _cuts(curve: Callable[[float], float], centre: Point, radius: float,
          samples: int) -> list[float]:
    """Abscissae where y = curve(x) crosses the circle: a sign scan, then refinement."""
    def excess(x: float) -> float:
        return (x - centre[0]) ** 2 + (curve(x) - centre[1]) ** 2 - radius * radius

    xs = np.linspace(centre[0] - radius, centre[0] + radius, samples)
    values = np.array([excess(float(x)) for x in xs])
    crossings = []
    for k in range(samples - 1):
        if values[k] == 0.0:
            crossings.append(float(xs[k]))
        elif values[k] * values[k + 1] < 0.0:
            from scipy.optimize import brentq

            crossings.append(float(brentq(excess, xs[k], xs[k + 1], xtol=1e-13)))
    if values[-1] == 0.0:
        crossings.append(float(xs[-1]))
    return crossings


def balloon(shore: Callable[[float], float], slope: Callable[[float], float],
            opposite: Callable[[float], float], x: float, start_radius: float,
            epsilon: float = 1e-3, samples: int = 801,
            iterations: int = 200) -> tuple[Point, float]:
    """Centre M and radius of the circle through P = (x, f1(x)) touching f2 (Algorithm 7.5).

    Args:
        shore: f1, the shore with the convex point [m → m].
        slope: f1' [m → 1].
        opposite: f2, the other shore, on the side f1's normal points to (increasing y) [m → m].
        x: x_p of P [m].
        start_radius: r0 [m].
        epsilon: ε, the largest distance of the cutting points at touching [m].
        samples: points of the sign scan for crossings.
        iterations: limit of the halving loop.

    Returns:
        (M [m], r [m]).

    >>> centre, radius = balloon(lambda x: -x * x / 4, lambda x: -x / 2, lambda x: 2.0, 0.0, 0.3)
    >>> [round(c, 3) for c in centre], round(radius, 3)
    ([0.0, 1.0], 1.0)
    """
    p = (x, shore(x))
    norm = math.hypot(slope(x), 1.0)
    normal = (-slope(x) / norm, 1.0 / norm)  # towards increasing y, where f2 lies
    radius, change = start_radius, start_radius
    for _ in range(iterations):
        centre = (p[0] + radius * normal[0], p[1] + radius * normal[1])
        crossings = _cuts(opposite, centre, radius, samples)
        if crossings:
            cut_x = [crossings[0], crossings[-1]]
            ends = [(c, opposite(c)) for c in cut_x]
            if math.dist(ends[0], ends[1]) < epsilon:
                return centre, radius
            change *= 0.5
            radius -= change
        else:
            radius += change
    return (p[0] + radius * normal[0], p[1] + radius * normal[1]), radius


def balloon_path(shore: Callable[[float], float], slope: Callable[[float], float],
                 second: Callable[[float], float], opposite: Callable[[float], float],
                 xs: ArrayLike, start_radius: float) -> NDArray[np.float64]:
    """Balloon centres at the convex points (f1'' < 0) among the given x.

    Args:
        shore: f1 [m → m].
        slope: f1' [m → 1].
        second: f1'' [m → 1/m].
        opposite: f2 [m → m].
        xs: candidate x_p [m].
        start_radius: r0 [m].

    Returns:
        (k, 2) path points [m].

    >>> balloon_path(lambda x: -x * x / 4, lambda x: -x / 2, lambda x: -0.5, lambda x: 2.0,
    ...              [0.0], 0.3).round(3).tolist()
    [[0.0, 1.0]]
    """
    centres = [balloon(shore, slope, opposite, float(x), start_radius)[0]
               for x in np.asarray(xs, dtype=float) if second(float(x)) < 0.0]
    return np.array(centres, dtype=float).reshape(-1, 2)
