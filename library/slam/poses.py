"""Planar poses (x, y, ψ) as rigid motions: composition, relative pose, moving points.

A pose maps its local frame into the world: p_world = R(ψ) p_local + (x, y). Headings are not
wrapped by composition; `relative_pose` wraps its angle to (−π, π].

>>> a = (1.0, 2.0, math.pi / 2)
>>> [round(v, 12) for v in relative_pose(a, compose(a, (0.5, 0.0, 0.1)))]
[0.5, 0.0, 0.1]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ib2c.library.mathfn import wrap_angle

Pose = tuple[float, float, float]
"""(x [m], y [m], ψ [rad])."""


def compose(first: Sequence[float], second: Sequence[float]) -> Pose:
    """The pose `second`, given in the frame of `first`, in the world: first ⊕ second.

    >>> [round(v, 12) for v in compose((1.0, 0.0, math.pi / 2), (1.0, 0.0, 0.0))]
    [1.0, 1.0, 1.570796326795]
    """
    c, s = math.cos(first[2]), math.sin(first[2])
    return (first[0] + c * second[0] - s * second[1], first[1] + s * second[0] + c * second[1],
            first[2] + second[2])


def relative_pose(first: Sequence[float], second: Sequence[float]) -> Pose:
    """The pose `second` in the frame of `first`: ⊖first ⊕ second, angle wrapped.

    >>> [round(v, 12) for v in relative_pose((1.0, 1.0, math.pi / 2), (1.0, 2.0, math.pi))]
    [1.0, 0.0, 1.570796326795]
    """
    c, s = math.cos(first[2]), math.sin(first[2])
    dx, dy = second[0] - first[0], second[1] - first[1]
    return (c * dx + s * dy, -s * dx + c * dy, wrap_angle(second[2] - first[2]))


def transform_points(pose: Sequence[float], points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Local points (n, 2) moved into the world by `pose` [m].

    >>> transform_points((1.0, 0.0, math.pi), np.array([[1.0, 0.0]])).round(12) + 0.0
    array([[0., 0.]])
    """
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return points @ np.array([[c, s], [-s, c]]) + np.array([pose[0], pose[1]])
