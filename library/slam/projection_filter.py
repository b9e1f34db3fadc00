"""Outlier filters before ICP: the common range circle and the projection filter (§6.2.2).

Points of the reference scan that the new scan cannot have seen have no partner and pull ICP
away, so they are removed before the alignment (book Fig. 6.12, eqs. 6.31–6.32):

- **common circle**: keep the points inside both sensors' range circles;
- **projection filter (a)**: the reference scan is ordered by angle (6.32); neighbouring points
  i, i+1 on one surface (closer than `max_gap`) whose order turns round when seen from the
  new pose lie on a face turned away from it: if cross(pᵢ₊₁ − pᵢ, pᵢ − P_ref) and
  cross(pᵢ₊₁ − pᵢ, pᵢ − P_new) have opposite signs, both points go;
- **projection filter (b)**: of points on one ray from the new pose (bearings within
  `angular_tolerance`), only the nearest can be visible: a point goes when another point on
  its ray is nearer by more than `depth_tolerance`. The catalogue compares with the points
  that survive (a) only; here every reference point occludes, because a face turned away
  still hides what lies behind it (with survivors only, the wall behind a pillar whose near
  face filter a removed would stay).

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

from ib2c.library.slam.icp import IcpResult, icp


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

    Every point occludes, also one that an earlier filter removed: a face turned away from the
    new pose (filter a) still hides what lies behind it.

    Args:
        points: (n, 2) points [m].
        new: (x, y) of the estimated new sensor position [m].
        angular_tolerance: τ, bearings closer than this share a ray [rad].
        depth_tolerance: ρ, a point goes when one on its ray is nearer by more than this [m].
        candidates: (n,) the points that may be kept (e.g. after filter a); all when None.

    Returns:
        (n,) True for a candidate that is kept.

    >>> points = np.array([[1.0, 0.0], [3.0, 0.01], [2.0, 1.0]])
    >>> occlusion_mask(points, (0.0, 0.0), 0.01, 0.1).tolist()
    [True, False, True]
    """
    alive = np.ones(len(points), dtype=bool) if candidates is None else candidates.copy()
    if len(points) < 2:
        return alive
    dx, dy = points[:, 0] - new[0], points[:, 1] - new[1]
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
    alive[order[distance - nearest > depth_tolerance]] = False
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
    inside = common_circle_mask(points, reference, new, max_range)
    kept = inside & facing_mask(points, reference, new, max_gap)
    # occluders are the points in range, also the faces that filter a removed
    kept[inside] = occlusion_mask(points[inside], new, angular_tolerance, depth_tolerance,
                                  kept[inside])
    return kept


def visible_icp(reference_points: NDArray[np.float64], reference: Sequence[float],
                new_points: NDArray[np.float64], predicted: Sequence[float], *,
                max_range: float, max_gap: float, angular_tolerance: float,
                depth_tolerance: float, max_distance: float = math.inf,
                max_iterations: int = 50
                ) -> tuple[tuple[float, float, float], IcpResult, NDArray[np.bool_]]:
    """The book's registration of a new scan (Fig. 6.12): filter the reference, then ICP.

    The reference points that the predicted new pose cannot see would have no partner, so
    they are removed (common circle, filters a and b); the rest, as the data set, is
    registered on the new scan placed by the prediction (the model), and the prediction is
    corrected by the inverse of the motion found.

    Args:
        reference_points: (n, 2) reference scan in the world, in beam order [m].
        reference: (x, y) of the reference sensor [m].
        new_points: (m, 2) new scan in its sensor frame [m].
        predicted: (x [m], y [m], ψ [rad]) predicted pose of the new sensor, e.g. odometry.
        max_range: the sensors' range [m].
        max_gap: neighbours closer than this lie on one surface (filter a) [m].
        angular_tolerance: τ of filter (b) [rad].
        depth_tolerance: ρ of filter (b) [m].
        max_distance: ICP pairs farther apart are dropped [m].
        max_iterations: ICP's iteration cap.

    Returns:
        (the corrected pose of the new sensor, the ICP result, the reference points kept).

    >>> wall = np.c_[np.full(21, 2.0), np.linspace(-1.0, 1.0, 21)]
    >>> floor = np.c_[np.linspace(-1.0, 2.0, 31), np.full(31, -1.0)]
    >>> world = np.r_[wall, floor]
    >>> pose, _, kept = visible_icp(world, (0, 0), world - [0.1, 0.0], (0.05, 0.0, 0.0),
    ...                             max_range=5.0, max_gap=0.2, angular_tolerance=0.01,
    ...                             depth_tolerance=0.2)
    >>> [round(v, 9) + 0.0 for v in pose], bool(kept.all())
    ([0.1, 0.0, 0.0], True)
    """
    kept = projection_filter(reference_points, reference, predicted[:2], max_gap=max_gap,
                             angular_tolerance=angular_tolerance,
                             depth_tolerance=depth_tolerance, max_range=max_range)
    c, s = math.cos(predicted[2]), math.sin(predicted[2])
    placed = new_points @ np.array([[c, s], [-s, c]]) + np.array(predicted[:2], dtype=float)
    result = icp(placed, reference_points[kept], max_distance=max_distance,
                 max_iterations=max_iterations)
    # placed ≈ R·reference + T, so the new scan belongs at Rᵀ(placed − T)
    back = result.rotation.T @ (np.array(predicted[:2], dtype=float) - result.translation)
    turn = math.atan2(float(result.rotation[1, 0]), float(result.rotation[0, 0]))
    return (float(back[0]), float(back[1]), float(predicted[2]) - turn), result, kept
