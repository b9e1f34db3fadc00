"""Line extraction from scans: clustering, split-and-merge and orthogonal regression (§5.1.1).

Consecutive points closer than a gap form clusters (Algorithm 5.1, with its counter and loop
bugs fixed; a single outlier bridged inside a cluster is a corner and stays out of its lines);
each cluster is split recursively at the point farthest from the chord between
its ends (iterative end-point fit); adjacent pieces that are one line after all are merged;
every piece gets a total-least-squares line.

The book's regression (5.15) prints b with the same expression as a; the correct
b = Σ[(xᵢ − x_s)² − (yᵢ − y_s)²] is used, in the singularity-free form γ = ½·atan2(2a, b).

>>> pts = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3.0]])
>>> [(s.first, s.last) for s in extract_lines(pts, max_gap=1.5, tolerance=0.1)]
[(0, 3), (3, 6)]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class LineSegment:
    """A fitted line piece of a scan.

    Attributes:
        first: index of the first point of the piece.
        last: index of the last point (inclusive); a bridged outlier between them is not
            part of the fit.
        centroid: (x_s, y_s), a point of the fitted line [m].
        direction: γ, direction of the line in (−π/2, π/2] [rad].
        start: the first point projected onto the line [m].
        end: the last point projected onto the line [m].
    """

    first: int
    last: int
    centroid: tuple[float, float]
    direction: float
    start: tuple[float, float]
    end: tuple[float, float]

    @property
    def length(self) -> float:
        """Distance between the projected end points [m].

        >>> LineSegment(0, 1, (0.5, 0.0), 0.0, (0.0, 0.0), (1.0, 0.0)).length
        1.0
        """
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])


def fit_line(points: NDArray[np.float64]) -> tuple[tuple[float, float], float]:
    """Orthogonal-regression (total least squares) line through points (5.4–5.16, corrected).

    Args:
        points: (n, 2) points, n ≥ 2 [m].

    Returns:
        (centroid (x_s, y_s) [m], direction γ in (−π/2, π/2] [rad]).

    >>> fit_line(np.array([[1, 0], [1, 1], [1, 2.0]]))
    ((1.0, 1.0), 1.5707963267948966)
    """
    centroid = points.mean(axis=0)
    dx = points[:, 0] - centroid[0]
    dy = points[:, 1] - centroid[1]
    a = float(np.dot(dx, dy))
    b = float(np.dot(dx, dx) - np.dot(dy, dy))
    direction = 0.5 * math.atan2(2.0 * a, b)
    return (float(centroid[0]), float(centroid[1])), direction


def chord_distances(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Signed distances hᵢ of points from the chord P_q→P_r of their ends (5.1–5.3).

    hᵢ = (yᵢ − y_q) cos ψ − (xᵢ − x_q) sin ψ, ψ the chord's direction: positive left of it.

    Args:
        points: (n, 2) points, first and last define the chord [m].

    Returns:
        (n,) signed distances [m].

    >>> round(float(chord_distances(np.array([[0, 0], [3, 0], [3, 3.0]]))[1]), 6)
    -2.12132
    """
    chord = points[-1] - points[0]
    psi = math.atan2(chord[1], chord[0])
    return ((points[:, 1] - points[0, 1]) * math.cos(psi)
            - (points[:, 0] - points[0, 0]) * math.sin(psi))


def cluster_members(points: NDArray[np.float64],
                    max_gap: float) -> tuple[list[list[int]], list[int]]:
    """Clusters of neighbouring scan points and the single outliers bridged inside them.

    Algorithm 5.1 with its loop bugs fixed: a point whose neighbours on both sides are near
    each other but far from it is an outlier; it is stored apart and the walk continues from
    the point after it (the book advances by one and compares against the outlier next), and
    an isolated point ends the cluster instead of stalling the loop. The last point is
    examined like every other.

    Args:
        points: (n, 2) points in scan order [m]; non-finite points break clusters.
        max_gap: d, the largest gap between neighbours of a cluster [m].

    Returns:
        (clusters as lists of point indices in scan order, without their outliers; the
        indices of the bridged outliers). Every finite point is in exactly one of them.

    >>> pts = np.array([[0, 0], [0.1, 0], [0.15, 2], [0.2, 0], [3, 3], [6, 6.0]])
    >>> cluster_members(pts, 0.25)
    ([[0, 1, 3], [4], [5]], [2])
    """
    clusters: list[list[int]] = []
    outliers: list[int] = []
    n = len(points)
    finite = np.all(np.isfinite(points), axis=1)

    def near(i: int, j: int) -> bool:
        return bool(finite[i] and finite[j]
                    and math.dist(points[i], points[j]) < max_gap)

    i = 0
    while i < n:
        members = [i]
        while i + 1 < n:
            if near(i, i + 1):
                i += 1
            elif i + 2 < n and near(i, i + 2):
                outliers.append(i + 1)
                i += 2
            else:
                break
            members.append(i)
        if finite[members[0]]:
            clusters.append(members)
        i += 1
    return clusters, outliers


def cluster_scan(points: NDArray[np.float64], max_gap: float,
                 min_points: int = 3) -> list[tuple[int, int]]:
    """Index spans of the clusters that are segments, not corners (Algorithm 5.1).

    A single outlier inside a run is bridged when its successor is near the run again; it
    lies inside the span but is not a member (see `cluster_members`). Clusters of fewer than
    `min_points` members are corners, not segments, and are dropped.

    Args:
        points: (n, 2) points in scan order [m]; non-finite points break runs.
        max_gap: d, the largest gap inside a run [m].
        min_points: c + 1, the fewest points a segment has.

    Returns:
        (first, last) index pairs, inclusive, in scan order.

    >>> pts = np.array([[0, 0], [0.1, 0], [0.2, 0], [5, 5], [5.1, 5], [5.2, 5.0]])
    >>> cluster_scan(pts, 0.2)
    [(0, 2), (3, 5)]
    """
    clusters, _ = cluster_members(points, max_gap)
    return [(members[0], members[-1]) for members in clusters if len(members) >= min_points]


def split(points: NDArray[np.float64], tolerance: float, first: int = 0,
          last: int | None = None) -> list[tuple[int, int]]:
    """Iterative end-point fit: split at the point farthest from the chord until all fit.

    Args:
        points: (n, 2) points [m].
        tolerance: ε, the largest accepted chord distance [m].
        first: first index of the run.
        last: last index of the run (inclusive); the last point when None.

    Returns:
        (first, last) index pairs of the pieces; neighbours share their split point.

    >>> split(np.array([[0, 0], [1, 0.05], [2, -0.04], [3, 0.02], [4, 1], [5, 2], [6, 3.0]]),
    ...       0.1)
    [(0, 3), (3, 6)]
    """
    last = len(points) - 1 if last is None else last
    pending = [(first, last)]
    pieces: list[tuple[int, int]] = []
    while pending:
        q, r = pending.pop()
        if r - q < 2:
            pieces.append((q, r))
            continue
        h = np.abs(chord_distances(points[q:r + 1]))
        worst = int(np.argmax(h[1:-1])) + 1
        if h[worst] > tolerance:
            pending.append((q + worst, r))
            pending.append((q, q + worst))
        else:
            pieces.append((q, r))
    return pieces


def merge(points: NDArray[np.float64], pieces: list[tuple[int, int]],
          tolerance: float) -> list[tuple[int, int]]:
    """Join neighbouring pieces whose union still fits one regression line within ε.

    Args:
        points: (n, 2) points [m].
        pieces: (first, last) pairs in order, as from `split`.
        tolerance: ε, the largest accepted distance from the fitted line [m].

    Returns:
        the merged (first, last) pairs.

    >>> pts = np.array([[0, 0], [1, 0], [2, 0], [3, 0.0]])
    >>> merge(pts, [(0, 1), (1, 3)], 0.1)
    [(0, 3)]
    """
    merged: list[tuple[int, int]] = []
    for piece in pieces:
        if merged and merged[-1][1] >= piece[0] - 1:
            candidate = (merged[-1][0], piece[1])
            if _max_line_distance(points[candidate[0]:candidate[1] + 1]) <= tolerance:
                merged[-1] = candidate
                continue
        merged.append(piece)
    return merged


def _max_line_distance(points: NDArray[np.float64]) -> float:
    (xs, ys), gamma = fit_line(points)
    distance = (points[:, 1] - ys) * math.cos(gamma) - (points[:, 0] - xs) * math.sin(gamma)
    return float(np.abs(distance).max())


def project_onto_line(point: NDArray[np.float64], centroid: tuple[float, float],
                      direction: float) -> tuple[float, float]:
    """Foot of the perpendicular from a point onto a line (end-point shift, 5.17–5.21).

    The shift runs along the normal n = (−sin γ, cos γ); the book's Δx has the wrong sign.

    Args:
        point: (x, y) [m].
        centroid: a point of the line [m].
        direction: γ, the line's direction [rad].

    Returns:
        the projected point [m].

    >>> project_onto_line(np.array([1.0, 0.5]), (0.0, 0.0), 0.0)
    (1.0, 0.0)
    """
    nx, ny = -math.sin(direction), math.cos(direction)
    h = (point[0] - centroid[0]) * nx + (point[1] - centroid[1]) * ny
    return float(point[0] - h * nx), float(point[1] - h * ny)


def extract_lines(points: NDArray[np.float64], max_gap: float, tolerance: float,
                  min_points: int = 3) -> list[LineSegment]:
    """Line segments of a scan: cluster, split, merge, fit, shift end points onto the line.

    Args:
        points: (n, 2) scan points in scan order [m].
        max_gap: d, the largest gap inside a cluster [m].
        tolerance: ε of split and merge [m].
        min_points: fewest points of a cluster and of a reported segment.

    Returns:
        the fitted segments in scan order.

    >>> segs = extract_lines(np.array([[0, 1], [1, 2], [2, 3], [3, 4.0]]), 2.0, 0.05)
    >>> round(math.degrees(segs[0].direction), 6), segs[0].centroid
    (45.0, (1.5, 2.5))
    """
    segments = []
    clusters, _ = cluster_members(points, max_gap)
    for members in clusters:
        if len(members) < min_points:
            continue
        index = np.asarray(members)
        cluster = points[index]  # bridged outliers are corners, not part of any line
        for q, r in merge(cluster, split(cluster, tolerance), tolerance):
            if r - q + 1 < min(min_points, 2) or r == q:
                continue
            centroid, direction = fit_line(cluster[q:r + 1])
            segments.append(LineSegment(
                int(index[q]), int(index[r]), centroid, direction,
                project_onto_line(cluster[q], centroid, direction),
                project_onto_line(cluster[r], centroid, direction)))
    return segments
