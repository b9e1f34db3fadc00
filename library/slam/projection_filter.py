"""Outlier filters before ICP: the common range circle and the projection filter (§6.2.2).

Points of the reference scan that the new scan cannot have seen have no partner and pull ICP
away, so they are removed before the alignment (book Fig. 6.12, eqs. 6.31–6.32):

- **common circle**: keep the points inside both sensors' range circles;
- **projection filter (a)**: the reference scan is ordered by angle (6.32); neighbouring points
  i, i+1 on one surface (closer than `max_gap`) whose order turns round when seen from the
  new pose lie on a face turned away from it: if cross(pᵢ₊₁ − pᵢ, pᵢ − P_ref) and
  cross(pᵢ₊₁ − pᵢ, pᵢ − P_new) have opposite signs, both points go;
- **projection filter (b)**: of points on one ray from the new pose (bearings within
  `angular_tolerance`), only the nearest can be visible: a point goes when another surviving
  point on its ray is nearer by more than `depth_tolerance`.

All points are world coordinates, in the reference scan's beam order.

>>> wall = np.c_[np.full(5, 2.0), np.linspace(-1.0, 1.0, 5)]   # seen from the origin
>>> facing_mask(wall, (0.0, 0.0), (3.0, 0.0), max_gap=0.6).tolist()   # from behind it
[False, False, False, False, False]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray


def common_circle_mask(points: NDArray[np.float64], reference: Sequence[float],
                       new: Sequence[float], max_range: float) -> NDArray[np.bool_]:
    """Points inside the range circles of both sensor positions (Fig. 6.12).

    Args:
        points: (n, 2) points [m].
        reference: (x, y) of the sensor that took them [m].
        new: (x, y) of the other sensor [m].
        max_range: the sensors' range [m].

    Returns:
        (n,) True for a point at most max_range from both.

    >>> common_circle_mask(np.array([[1.0, 0.0], [-1.5, 0.0]]), (0, 0), (1, 0), 2.0).tolist()
    [True, False]
    """
    limit = max_range * max_range
    near_reference = np.sum((points - np.asarray(reference, dtype=float)) ** 2, axis=1) <= limit
    near_new = np.sum((points - np.asarray(new, dtype=float)) ** 2, axis=1) <= limit
    return near_reference & near_new


def _cross(ax: NDArray[np.float64], ay: NDArray[np.float64], bx: NDArray[np.float64],
           by: NDArray[np.float64]) -> NDArray[np.float64]:
    return ax * by - ay * bx


def facing_mask(points: NDArray[np.float64], reference: Sequence[float], new: Sequence[float],
                max_gap: float) -> NDArray[np.bool_]:
    """Projection filter (a): drop neighbours whose angular order reverses from the new pose.

    Args:
        points: (n, 2) reference scan points in beam order [m].
        reference: (x, y) of the reference sensor [m].
        new: (x, y) of the estimated new sensor position [m].
        max_gap: neighbours farther apart are on different surfaces and not compared [m].

    Returns:
        (n,) True for a point that is kept.

    >>> wall = np.c_[np.full(3, 2.0), np.array([-0.2, 0.0, 0.2])]
    >>> facing_mask(wall, (0.0, 0.0), (1.0, 0.5), max_gap=0.5).tolist()
    [True, True, True]
    """
    kept = np.ones(len(points), dtype=bool)
    if len(points) < 2:
        return kept
    first, second = points[:-1], points[1:]
    ex, ey = second[:, 0] - first[:, 0], second[:, 1] - first[:, 1]
    near = ex * ex + ey * ey < max_gap * max_gap
    seen_before = _cross(ex, ey, first[:, 0] - reference[0], first[:, 1] - reference[1])
    seen_now = _cross(ex, ey, first[:, 0] - new[0], first[:, 1] - new[1])
    turned = near & (seen_before * seen_now < 0.0)
    kept[:-1] &= ~turned
    kept[1:] &= ~turned
    return kept


def occlusion_mask(points: NDArray[np.float64], new: Sequence[float], angular_tolerance: float,
                   depth_tolerance: float, candidates: NDArray[np.bool_] | None = None
                   ) -> NDArray[np.bool_]:
    """Projection filter (b): of the points on one ray from the new pose only the nearest stays.

    Args:
        points: (n, 2) points [m].
        new: (x, y) of the estimated new sensor position [m].
        angular_tolerance: τ, bearings closer than this share a ray [rad].
        depth_tolerance: ρ, a point goes when one on its ray is nearer by more than this [m].
        candidates: (n,) the points still in the game (e.g. after filter a); all when None.

    Returns:
        (n,) True for a candidate that is kept.

    >>> points = np.array([[1.0, 0.0], [3.0, 0.01], [2.0, 1.0]])
    >>> occlusion_mask(points, (0.0, 0.0), 0.01, 0.1).tolist()
    [True, False, True]
    """
    alive = np.ones(len(points), dtype=bool) if candidates is None else candidates.copy()
    index = np.flatnonzero(alive)
    if len(index) < 2:
        return alive
    dx, dy = points[index, 0] - new[0], points[index, 1] - new[1]
    bearing = np.arctan2(dy, dx)
    distance = np.hypot(dx, dy)
    order = np.argsort(bearing)
    bearing, distance = bearing[order], distance[order]
    # the circle unrolled three times, so a ray's window never breaks at ±π
    unrolled = np.concatenate([bearing - 2.0 * math.pi, bearing, bearing + 2.0 * math.pi])
    depths = np.concatenate([distance, distance, distance])
    low = np.searchsorted(unrolled, bearing - angular_tolerance, side="left")
    high = np.searchsorted(unrolled, bearing + angular_tolerance, side="right")
    nearest = np.array([depths[a:b].min() for a, b in zip(low, high, strict=True)])
    alive[index[order[distance - nearest > depth_tolerance]]] = False
    return alive


def projection_filter(points: NDArray[np.float64], reference: Sequence[float],
                      new: Sequence[float], *, max_gap: float, angular_tolerance: float,
                      depth_tolerance: float, max_range: float = math.inf
                      ) -> NDArray[np.bool_]:
    """The reference points the new pose can see: common circle, then filters (a) and (b).

    Args:
        points: (n, 2) reference scan points in beam order [m].
        reference: (x, y) of the reference sensor [m].
        new: (x, y) of the estimated new sensor position [m].
        max_gap: neighbours closer than this lie on one surface (filter a) [m].
        angular_tolerance: τ of filter (b) [rad].
        depth_tolerance: ρ of filter (b) [m].
        max_range: the sensors' range for the common circle [m].

    Returns:
        (n,) True for a point kept for the alignment.

    >>> front = np.c_[np.full(3, 1.0), np.array([-0.1, 0.0, 0.1])]
    >>> back = np.c_[np.full(3, 3.0), np.array([-0.3, 0.0, 0.3])]
    >>> projection_filter(np.r_[front, back], (0, 0), (0, 0), max_gap=0.5,
    ...                   angular_tolerance=0.01, depth_tolerance=0.1).tolist()
    [True, True, True, False, False, False]
    """
    kept = common_circle_mask(points, reference, new, max_range)
    kept &= facing_mask(points, reference, new, max_gap)
    return occlusion_mask(points, new, angular_tolerance, depth_tolerance, kept)
