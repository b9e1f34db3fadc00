"""Line maps from laser scans: segmentation, end-point fit, regression, fusion, sides (§5.1.1).

Algorithm 5.1 is implemented as printed with its errata corrected: the outlier branch and the
isolated-point branch advance by two, the segment branch counts k, and the last point is
examined after the walk. Unlike `localization.split_and_merge.cluster_members`, which starts
a new cluster at an isolated point and may bridge from there, this walk follows the book: an
isolated point is a corner straight away and the new cluster opens at the point after it.

The iterative end-point fit (split) and its chord distances (5.1–5.3) are those of
`localization.split_and_merge`. The regression line solves the book's quadratic (5.14–5.16)
with b' = Sxx − Syy (the printed (5.15) repeats a), and the end-point shift (5.17–5.21) runs
along the chord's normal (−sin ψ, cos ψ) with h_s = (y_s − y_q) cos ψ − (x_s − x_q) sin ψ.

>>> pts = np.array([[0, 0], [1, 0.3], [2, 0.3], [3, 0.3], [4, 0.0]])
>>> q, r = shift_end_points(pts)
>>> q.round(6).tolist(), r.round(6).tolist()
([0.0, 0.18], [4.0, 0.18])
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.localization.split_and_merge import chord_distances, split


@dataclass(frozen=True)
class ScanSegmentation:
    """Result of Algorithm 5.1, as lists of point indices in scan order.

    Attributes:
        clusters: H_m, the clusters of neighbouring points.
        corners: C_j, single outliers and isolated points (in walk order), then every cluster
            of at most c points.
        segments: S_k, the clusters of more than c points, candidates for lines.
    """

    clusters: list[list[int]]
    corners: list[list[int]]
    segments: list[list[int]]


def segment_scan(points: ArrayLike, gap: float, compact: int) -> ScanSegmentation:
    """Split an ordered scan into corners and segments (Algorithm 5.1, corrected).

    Args:
        points: (n, 2) points in scan order [m].
        gap: d, neighbours closer than this (Euclidean) belong to one cluster [m].
        compact: c, the largest cluster that is still a corner (compact obstacle).

    Returns:
        the clusters H, corners C and segments S.

    Raises:
        ValueError: if the points are not an (n, 2) array or d is not positive.

    >>> scan = [(0, 0), (0.1, 0), (0.2, 0), (0.3, 2), (0.4, 0), (3, 3), (6, 6), (6.1, 6)]
    >>> result = segment_scan(scan, 0.25, 1)
    >>> result.clusters, result.corners, result.segments
    ([[0, 1, 2, 4], [6, 7]], [[3], [5]], [[0, 1, 2, 4], [6, 7]])
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"points must be an (n, 2) array, got shape {points.shape}")
    if not gap > 0.0:
        raise ValueError(f"neighbour distance must be positive, got {gap}")
    n = len(points)
    if n == 0:
        return ScanSegmentation([], [], [])

    def near(a: int, b: int) -> bool:
        return math.dist(points[a], points[b]) < gap

    clusters: list[list[int]] = [[0]]
    corners: list[list[int]] = []
    i = 0
    while i < n - 2:
        if near(i, i + 1):
            clusters[-1].append(i + 1)
            i += 1
        elif near(i, i + 2):
            corners.append([i + 1])  # a single outlier inside the cluster
            clusters[-1].append(i + 2)
            i += 2
        elif near(i + 1, i + 2):
            clusters.append([i + 1, i + 2])
            i += 2
        else:
            corners.append([i + 1])  # isolated point
            clusters.append([i + 2])
            i += 2
    if i == n - 2:  # the walk stopped one short of the last point
        if near(n - 2, n - 1):
            clusters[-1].append(n - 1)
        else:
            clusters.append([n - 1])
    segments = [cluster for cluster in clusters if len(cluster) > compact]
    corners += [cluster for cluster in clusters if len(cluster) <= compact]
    return ScanSegmentation(clusters, corners, segments)


def end_point_fit(points: ArrayLike, tolerance: float) -> list[int]:
    """Polyline vertices of one segment by iterative end-point fit (§5.1.1, after [DH73]).

    Args:
        points: (n, 2) points of one segment in scan order [m].
        tolerance: ε, the largest accepted distance |h| from a chord [m].

    Returns:
        indices of the polyline's vertices, first and last point included, ascending.

    >>> end_point_fit([(0, 0), (1, 0), (2, 0), (2, 1), (2, 2)], 0.1)
    [0, 2, 4]
    """
    points = np.asarray(points, dtype=float)
    pieces = split(points, tolerance)
    return sorted({index for piece in pieces for index in piece})


@dataclass(frozen=True)
class RegressionLine:
    """Orthogonal least-squares line through points.

    Attributes:
        centroid: (x_s, y_s), the centre of gravity, a point of the line [m].
        direction: γ in (−π/2, π/2], the line's direction angle [rad].
        a: Σ(xᵢ − x_s)(yᵢ − y_s) [m²].
        b_prime: b' = Σ[(xᵢ − x_s)² − (yᵢ − y_s)²] [m²].
        residual: Σhᵢ², the sum of squared perpendicular distances [m²].
    """

    centroid: tuple[float, float]
    direction: float
    a: float
    b_prime: float
    residual: float

    def distances(self, points: ArrayLike) -> NDArray[np.float64]:
        """Signed perpendicular distances h = (y − y_s) cos γ − (x − x_s) sin γ [m].

        Args:
            points: (n, 2) points [m].

        Returns:
            (n,) distances, positive left of the direction γ [m].

        >>> RegressionLine((0.0, 0.0), 0.0, 0.0, 1.0, 0.0).distances([(3, 2)]).tolist()
        [2.0]
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        return ((points[:, 1] - self.centroid[1]) * math.cos(self.direction)
                - (points[:, 0] - self.centroid[0]) * math.sin(self.direction))


def _squared_distances(dx: NDArray[np.float64], dy: NDArray[np.float64], angle: float) -> float:
    return float(np.sum((dy * math.cos(angle) - dx * math.sin(angle)) ** 2))


def regression_line(points: ArrayLike) -> RegressionLine:
    """Line minimising Σhᵢ² through the centre of gravity, via the roots of (5.14)–(5.16).

    With z = tan γ, a z² + b' z − a = 0 has the roots z = −b'/(2a) ± √(1 + b'²/(4a²)),
    whose product is −1; the root of smaller Σh² is taken. They are computed in the stable
    form q/a, −a/q (q = −(b' + sign(b')√(b'² + 4a²))/2), so a subnormal a gives the
    near-axis line rather than a division by an underflowed 4a². For a = 0 the line is horizontal
    if b' ≥ 0 and vertical otherwise.

    Args:
        points: (n, 2) points, n ≥ 2, not all equal [m].

    Returns:
        the regression line.

    Raises:
        ValueError: for fewer than two distinct points.

    >>> line = regression_line([(0, 0), (1, 1), (2, 2.0)])
    >>> round(math.degrees(line.direction), 9), line.centroid, round(line.residual, 12)
    (45.0, (1.0, 1.0), 0.0)
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2 or len(points) < 2:
        raise ValueError("a regression line needs an (n, 2) array of n ≥ 2 points")
    centroid = points.mean(axis=0)
    dx, dy = points[:, 0] - centroid[0], points[:, 1] - centroid[1]
    a = float(dx @ dy)
    b_prime = float(dx @ dx - dy @ dy)
    if a == 0.0 and b_prime == 0.0 and not np.any(dx) and not np.any(dy):
        raise ValueError("a regression line needs at least two distinct points")
    if a == 0.0:
        candidates = [0.0 if b_prime >= 0.0 else math.pi / 2]
    else:
        # The roots as q/a and −a/q with q = −(b' + sign(b')·√(b'² + 4a²))/2, the form that
        # neither cancels nor divides by 4a² (which underflows for a subnormal a).
        q = -0.5 * (b_prime + math.copysign(math.hypot(b_prime, 2.0 * a), b_prime))
        candidates = [_fold(math.atan2(q, a)), _fold(math.atan2(-a, q))]
    direction = min(candidates, key=lambda angle: _squared_distances(dx, dy, angle))
    if direction <= -math.pi / 2:
        direction += math.pi
    return RegressionLine((float(centroid[0]), float(centroid[1])), direction, a, b_prime,
                          _squared_distances(dx, dy, direction))


def _fold(angle: float) -> float:
    """A line direction into (−π/2, π/2] (a line is the same turned by π) [rad]."""
    if angle > math.pi / 2:
        return angle - math.pi
    if angle <= -math.pi / 2:
        return angle + math.pi
    return angle


def shift_end_points(points: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Move the chord P_q P_r parallel onto the centre of gravity (5.17–5.21, corrected).

    h_s = (y_s − y_q) cos ψ − (x_s − x_q) sin ψ, and both ends move by
    (Δx, Δy) = (−h_s sin ψ, h_s cos ψ), ψ the chord's direction (by atan2).

    Args:
        points: (n, 2) points of the segment; the first and last define the chord [m].

    Returns:
        the new end points Q and R [m].

    >>> q, r = shift_end_points([(0, 0), (1, 1), (2, 0)])
    >>> q.round(6).tolist(), r.round(6).tolist()
    ([0.0, 0.333333], [2.0, 0.333333])
    """
    points = np.asarray(points, dtype=float)
    chord = points[-1] - points[0]
    psi = math.atan2(chord[1], chord[0])
    centre = points.mean(axis=0)
    h_s = ((centre[1] - points[0, 1]) * math.cos(psi)
           - (centre[0] - points[0, 0]) * math.sin(psi))
    shift = np.array([-h_s * math.sin(psi), h_s * math.cos(psi)])
    return points[0] + shift, points[-1] + shift


def chord_offsets(points: ArrayLike) -> NDArray[np.float64]:
    """Signed distances hᵢ of the points from their end-point chord (5.3) [m].

    Args:
        points: (n, 2) points; the first and last define the chord [m].

    Returns:
        (n,) distances, positive left of the chord P_q → P_r [m].

    >>> chord_offsets([(0, 0), (1, 1), (2, 0)]).round(6).tolist()
    [0.0, 1.0, 0.0]
    """
    return chord_distances(np.asarray(points, dtype=float))


def _line_offset(start: NDArray[np.float64], end: NDArray[np.float64],
                 point: NDArray[np.float64]) -> float:
    """Perpendicular distance of a point from the carrier line of start → end [m]."""
    direction = end - start
    return abs(float(direction[0] * (point[1] - start[1]) - direction[1] * (point[0] - start[0]))
               / float(np.hypot(direction[0], direction[1])))


def fuse_book(first: tuple[ArrayLike, ArrayLike], second: tuple[ArrayLike, ArrayLike],
              distance_tolerance: float, gap_tolerance: float
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The book's two fusion rules for a line (P_i, P_k) and a later line (P'_i, P'_k).

    Rule 1: P'_i lies within δ of the first line's carrier and the second line reaches
    beyond the first, |P'_i P'_k| > |P'_i P_k| (the printed inequality is reversed).
    Rule 2: the gap |P_k P'_i| is below d. Either gives the merged line (P_i, P'_k).

    Args:
        first: (P_i, P_k), the line of the first scan [m].
        second: (P'_i, P'_k), the line of the second scan, same direction of travel [m].
        distance_tolerance: δ [m].
        gap_tolerance: d [m].

    Returns:
        the merged line (P_i, P'_k), or None when neither rule applies.

    >>> merged = fuse_book(((0, 0), (2, 0)), ((1.5, 0.01), (4, 0.02)), 0.05, 0.1)
    >>> [p.tolist() for p in merged]
    [[0.0, 0.0], [4.0, 0.02]]
    """
    p_i, p_k = (np.asarray(p, dtype=float) for p in first)
    q_i, q_k = (np.asarray(p, dtype=float) for p in second)
    near_line = _line_offset(p_i, p_k, q_i) < distance_tolerance
    reaches_beyond = float(np.linalg.norm(q_k - q_i)) > float(np.linalg.norm(p_k - q_i))
    if (near_line and reaches_beyond) or float(np.linalg.norm(q_i - p_k)) < gap_tolerance:
        return p_i, q_k
    return None


def fuse_lines(first: tuple[ArrayLike, ArrayLike], second: tuple[ArrayLike, ArrayLike],
               angle_tolerance: float, distance_tolerance: float, gap_tolerance: float
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """General fusion of two line segments (order and direction of either line free).

    The lines fuse when their directions differ by less than ε_ψ (modulo π), both ends of the
    shorter line lie within δ of the longer line's carrier, and their intervals on it overlap
    or leave a gap below d. The result spans the extreme projections onto the longer line,
    directed like the longer line.

    Args:
        first: end points of one line [m].
        second: end points of the other line [m].
        angle_tolerance: ε_ψ [rad].
        distance_tolerance: δ [m].
        gap_tolerance: d [m].

    Returns:
        the fused line's end points, or None.

    >>> fused = fuse_lines(((0, 0), (2, 0)), ((3, 0.02), (2.05, 0.0)), 0.1, 0.05, 0.1)
    >>> [p.round(6).tolist() for p in fused]
    [[0.0, 0.0], [3.0, 0.0]]
    """
    lines = [tuple(np.asarray(p, dtype=float) for p in line) for line in (first, second)]
    lengths = [float(np.linalg.norm(end - start)) for start, end in lines]
    if min(lengths) == 0.0:
        raise ValueError("a line to fuse needs two distinct end points")
    long_line, short_line = (lines[0], lines[1]) if lengths[0] >= lengths[1] else (lines[1],
                                                                                  lines[0])
    start, end = long_line
    unit = (end - start) / max(lengths)
    other = short_line[1] - short_line[0]
    turn = abs(math.remainder(math.atan2(other[1], other[0]) - math.atan2(unit[1], unit[0]),
                              math.pi))
    if turn >= angle_tolerance:
        return None
    if max(_line_offset(start, end, p) for p in short_line) >= distance_tolerance:
        return None
    along = sorted(float((p - start) @ unit) for p in short_line)
    if along[0] > max(lengths) + gap_tolerance or along[1] < -gap_tolerance:
        return None
    low, high = min(0.0, along[0]), max(max(lengths), along[1])
    return start + low * unit, start + high * unit


def side_of_line(start: ArrayLike, end: ArrayLike, points: ArrayLike) -> NDArray[np.float64]:
    """Side of points to a directed line, s = cross(P2 − P1, X − P1); s < 0 right (seen free).

    Args:
        start: P1, where the scan met the line first [m].
        end: P2 [m].
        points: (n, 2) points X [m].

    Returns:
        (n,) values of s [m²].

    >>> side_of_line((0, 0), (1, 0), [(0.5, -1), (0.5, 1)]).tolist()
    [-1.0, 1.0]
    """
    p1 = np.asarray(start, dtype=float)
    d = np.asarray(end, dtype=float) - p1
    x = np.asarray(points, dtype=float).reshape(-1, 2) - p1
    return d[0] * x[:, 1] - d[1] * x[:, 0]


def signed_area(vertices: ArrayLike) -> float:
    """Shoelace area A = ½ Σ cross(vᵢ, vᵢ₊₁); negative for a clockwise polygon (a room) [m²].

    Args:
        vertices: (n, 2) polygon corners in order [m].

    Returns:
        the signed area [m²].

    >>> signed_area([(0, 0), (0, 1), (1, 1), (1, 0)])
    -1.0
    """
    v = np.asarray(vertices, dtype=float)
    w = np.roll(v, -1, axis=0)
    return 0.5 * float(np.sum(v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]))


def is_room(vertices: ArrayLike) -> bool:
    """Tell a room (clockwise oriented lines) from an isolated obstacle (counter-clockwise).

    Args:
        vertices: (n, 2) corners in the order the scan swept the lines [m].

    Returns:
        True for a room boundary.

    >>> is_room([(0, 0), (0, 1), (1, 1), (1, 0)]), is_room([(0, 0), (1, 0), (1, 1), (0, 1)])
    (True, False)
    """
    return signed_area(vertices) < 0.0
