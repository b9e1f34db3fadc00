"""Synthetic scenes for the SLAM tests: the catalogue's rectangular room and room-like clouds."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

ROOM = (-3.02, -2.03, 5.01, 1.98)
"""The catalogue's room (B2): x ∈ [−3.02, 5.01], y ∈ [−2.03, 1.98] [m]."""


def room_scan(pose: Sequence[float], beams: int = 720, box: Sequence[float] = ROOM
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Noise-free ranges of a 360° scan, φᵢ = −π + i·2π/beams, from `pose` in an empty box."""
    x0, y0, x1, y1 = box
    px, py, heading = pose
    angles = -math.pi + np.arange(beams) * 2.0 * math.pi / beams
    c, s = np.cos(heading + angles), np.sin(heading + angles)
    with np.errstate(divide="ignore", invalid="ignore"):
        tx = np.where(c > 0, (x1 - px) / c, np.where(c < 0, (x0 - px) / c, np.inf))
        ty = np.where(s > 0, (y1 - py) / s, np.where(s < 0, (y0 - py) / s, np.inf))
    return np.minimum(tx, ty), angles


def room_cloud(count: int, seed: int) -> NDArray[np.float64]:
    """`count` points on the walls of an L-shaped room with a pillar, seeded [m]."""
    rng = np.random.default_rng(seed)
    walls = np.array([[-4, -3, 5, -3], [5, -3, 5, 1], [5, 1, 1, 1], [1, 1, 1, 4], [1, 4, -4, 4],
                      [-4, 4, -4, -3], [-1, -1, 0, -1], [0, -1, 0, 0.2], [0, 0.2, -1, -1]],
                     dtype=float)
    lengths = np.hypot(walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1])
    which = rng.choice(len(walls), size=count, p=lengths / lengths.sum())
    t = rng.uniform(0.0, 1.0, count)[:, None]
    return walls[which, :2] + t * (walls[which, 2:] - walls[which, :2])


def rigid(points: NDArray[np.float64], angle: float, shift: Sequence[float]
          ) -> NDArray[np.float64]:
    """Points turned by `angle` [rad] about the origin, then shifted [m]."""
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, s], [-s, c]]) + np.asarray(shift, dtype=float)


def segment_ranges(walls: Sequence[tuple[float, float, float, float]], pose: Sequence[float],
                   beams: int) -> NDArray[np.float64]:
    """Ranges of a 360° scan (φᵢ = −π + i·2π/beams) from `pose` against wall segments."""
    px, py, heading = pose
    angles = heading - math.pi + np.arange(beams) * 2.0 * math.pi / beams
    dx, dy = np.cos(angles), np.sin(angles)
    best = np.full(beams, np.inf)
    for ax, ay, bx, by in walls:
        ex, ey = bx - ax, by - ay
        det = -dx * ey + dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (-(ax - px) * ey + (ay - py) * ex) / det
            u = (dx * (ay - py) - dy * (ax - px)) / det
        hit = (np.abs(det) > 1e-15) & (t > 1e-12) & (u >= 0.0) & (u <= 1.0)
        best = np.where(hit & (t < best), t, best)
    return best


def box_segments(x0: float, y0: float, x1: float, y1: float
                 ) -> list[tuple[float, float, float, float]]:
    """The four sides of an axis-parallel box, counter-clockwise."""
    return [(x0, y0, x1, y0), (x1, y0, x1, y1), (x1, y1, x0, y1), (x0, y1, x0, y0)]
