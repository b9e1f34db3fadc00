"""Planning under the geometric restrictions of a rectangular vehicle (book §7.2.8, Fig. 7.52).

A round vehicle plans on obstacles grown by its radius plus a margin δ (`grown_obstacles`).
A rectangular one (length L, width B, kinematic centre off the geometric centre) checks a
corridor when driving straight and, on a curve y = f(x) with heading φ = arctan f'(x), the
paths of its corners. The book's corner 1, x₁* = x + d cos(α + φ), y₁* = y + d sin(α + φ),
is the rigid transform of the body offset (d cos α, d sin α); its corner 4,
x₄* = x − e cos(90° − β − φ), turns the wrong way with φ. Every corner here uses the generic
transform (x + c_x cos φ − c_y sin φ, y + c_x sin φ + c_y cos φ) of its body offset (c_x, c_y).
The corridor is B + 2δ wide (a margin on both sides; the book writes B + δ).

>>> corners = body_corners(1.0, 0.6, 0.2)
>>> world_corners((1.0, 2.0, math.radians(30.0)), corners).round(4).tolist()[0]
[1.5428, 2.6598]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray


def body_corners(length: float, width: float, rear_offset: float) -> NDArray[np.float64]:
    """Corners front-left, front-right, rear-right, rear-left in the body frame.

    Args:
        length: L [m].
        width: B [m].
        rear_offset: distance of the kinematic centre ahead of the rear edge [m].

    Returns:
        (4, 2) body offsets (c_x forwards, c_y to the left) [m].

    >>> body_corners(1.0, 0.6, 0.2).tolist()
    [[0.8, 0.3], [0.8, -0.3], [-0.2, -0.3], [-0.2, 0.3]]
    """
    front, rear, half = length - rear_offset, -rear_offset, 0.5 * width
    return np.array([[front, half], [front, -half], [rear, -half], [rear, half]])


def world_corners(pose: Sequence[float], corners: ArrayLike) -> NDArray[np.float64]:
    """Corners in the world for the pose (x, y, φ) of the kinematic centre.

    Args:
        pose: (x [m], y [m], φ [rad]).
        corners: (k, 2) body offsets [m].

    Returns:
        (k, 2) world points [m].

    >>> world_corners((0.0, 0.0, math.pi / 2), [(1.0, 0.0)]).round(12).tolist()
    [[0.0, 1.0]]
    """
    x, y, heading = pose
    c, s = math.cos(heading), math.sin(heading)
    offsets = np.asarray(corners, dtype=float).reshape(-1, 2)
    return np.column_stack([x + offsets[:, 0] * c - offsets[:, 1] * s,
                            y + offsets[:, 0] * s + offsets[:, 1] * c])


def book_corner(pose: Sequence[float], distance: float, angle: float) -> tuple[float, float]:
    """Corner 1 of the book, (x + d cos(α + φ), y + d sin(α + φ)).

    Args:
        pose: (x [m], y [m], φ [rad]).
        distance: d, from the kinematic centre to the corner [m].
        angle: α, the corner's direction in the body frame [rad].

    Returns:
        the corner [m].

    >>> [round(c, 4) for c in book_corner((1.0, 2.0, math.radians(30.0)), math.hypot(0.8, 0.3),
    ...                                  math.atan2(0.3, 0.8))]
    [1.5428, 2.6598]
    """
    x, y, heading = pose
    return x + distance * math.cos(angle + heading), y + distance * math.sin(angle + heading)


def corridor_width(width: float, margin: float) -> float:
    """B + 2δ, the corridor checked when driving straight [m].

    Args:
        width: B [m].
        margin: δ [m].

    Returns:
        the corridor width [m].

    >>> corridor_width(0.6, 0.1)
    0.8
    """
    return width + 2.0 * margin


def swept_corners(curve: Callable[[float], float], slope: Callable[[float], float],
                  xs: ArrayLike, corners: ArrayLike) -> NDArray[np.float64]:
    """Corner paths along y = f(x) with the heading φ = arctan f'(x).

    Args:
        curve: f [m → m].
        slope: f' [m → 1].
        xs: abscissae of the kinematic centre [m].
        corners: (k, 2) body offsets [m].

    Returns:
        (len(xs), k, 2) world corners [m].

    >>> swept_corners(lambda x: 0.0, lambda x: 0.0, [0.0, 1.0], [(0.5, 0.2)]).tolist()
    [[[0.5, 0.2]], [[1.5, 0.2]]]
    """
    return np.stack([world_corners((float(x), curve(float(x)), math.atan(slope(float(x)))),
                                   corners) for x in np.asarray(xs, dtype=float)])


def footprint_hits(pose: Sequence[float], corners: ArrayLike, obstacles: ArrayLike,
                   margin: float = 0.0) -> bool:
    """Whether an obstacle point lies in the rectangle of the corners grown by δ.

    Args:
        pose: (x [m], y [m], φ [rad]).
        corners: (4, 2) body corners as from `body_corners` [m].
        obstacles: (m, 2) obstacle points [m].
        margin: δ [m].

    Returns:
        True on a collision.

    >>> footprint_hits((0, 0, 0), body_corners(1.0, 0.6, 0.2), [(0.85, 0.0)], 0.1)
    True
    """
    x, y, heading = pose
    points = np.asarray(obstacles, dtype=float).reshape(-1, 2)
    c, s = math.cos(heading), math.sin(heading)
    along = (points[:, 0] - x) * c + (points[:, 1] - y) * s
    across = -(points[:, 0] - x) * s + (points[:, 1] - y) * c
    body = np.asarray(corners, dtype=float)
    inside = ((along >= body[:, 0].min() - margin) & (along <= body[:, 0].max() + margin)
              & (across >= body[:, 1].min() - margin) & (across <= body[:, 1].max() + margin))
    return bool(inside.any())


def curve_is_free(curve: Callable[[float], float], slope: Callable[[float], float],
                  xs: ArrayLike, corners: ArrayLike, obstacles: ArrayLike,
                  margin: float) -> bool:
    """Whether the vehicle sweeps along y = f(x) without touching an obstacle point.

    Args:
        curve: f [m → m].
        slope: f' [m → 1].
        xs: abscissae checked, dense enough for the obstacles' spacing [m].
        corners: (4, 2) body corners [m].
        obstacles: (m, 2) obstacle points [m].
        margin: δ [m].

    Returns:
        True when no pose of the sweep hits an obstacle.

    >>> curve_is_free(lambda x: 0.0, lambda x: 0.0, np.linspace(0, 3, 31),
    ...               body_corners(1.0, 0.6, 0.2), [(2.0, 0.5)], 0.1)
    True
    """
    return not any(footprint_hits((float(x), curve(float(x)), math.atan(slope(float(x)))),
                                  corners, obstacles, margin)
                   for x in np.asarray(xs, dtype=float))
