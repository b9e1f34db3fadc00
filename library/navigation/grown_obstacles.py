"""Grown obstacles: plan path points for a point in configuration space (book §7.2.1, Fig. 7.15).

For a round vehicle of radius r (or a point vehicle with clearance d_min) the obstacles are
enlarged by the radius, a Minkowski sum with a disc; then only path points need planning,
without tangent or distance computations. Chosen realisations: a polygon is grown to the
convex hull of its vertices plus a regular polygon circumscribing the disc (so the grown
polygon contains the exact sum: conservative), and the path is the shortest one on the
visibility graph of the grown polygons' vertices; a raster map is grown by a binary dilation
with a disc (then plan on it with the wavefront planner).

>>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
>>> len(grow_polygon(square, 0.2, 8))  # the octagon's sides parallel to the square merge
8
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.navigation.polygons import Point, Vector, cross, inside_polygon


def grow_polygon(polygon: ArrayLike, radius: float, sides: int = 16) -> NDArray[np.float64]:
    """Convex polygon containing the Minkowski sum of a polygon and a disc.

    Args:
        polygon: (n, 2) vertices [m].
        radius: r, the growth [m].
        sides: sides of the polygon that replaces the disc (circumscribed).

    Returns:
        (k, 2) vertices of the grown convex polygon, counter-clockwise [m].

    >>> grown = grow_polygon([(0, 0), (1, 0), (0, 1)], 0.5, 4)
    >>> bool(np.all(np.hypot(*grown.T) >= 0.5))
    True
    """
    points = np.asarray(polygon, dtype=float).reshape(-1, 2)
    outer = radius / math.cos(math.pi / sides)
    angles = (np.arange(sides) + 0.5) * 2.0 * math.pi / sides
    disc = outer * np.column_stack([np.cos(angles), np.sin(angles)])
    cloud = (points[:, None, :] + disc[None, :, :]).reshape(-1, 2)
    from scipy.spatial import ConvexHull

    hull = ConvexHull(cloud)
    return cloud[hull.vertices]


def _properly_cross(a: Vector, b: Vector, c: Vector,
                    d: Vector) -> bool:
    def orient(p: Vector, q: Vector, r: Vector) -> float:
        return cross((q[0] - p[0], q[1] - p[1]), (r[0] - p[0], r[1] - p[1]))

    eps = 1e-12
    d1, d2, d3, d4 = orient(c, d, a), orient(c, d, b), orient(a, b, c), orient(a, b, d)
    return ((d1 > eps and d2 < -eps) or (d1 < -eps and d2 > eps)) and (
        (d3 > eps and d4 < -eps) or (d3 < -eps and d4 > eps))


def visible(start: Vector, end: Vector,
            polygons: Sequence[NDArray[np.float64]]) -> bool:
    """Whether a segment stays out of every convex polygon's interior.

    Args:
        start: one end [m].
        end: the other end [m].
        polygons: convex polygons [m].

    Returns:
        True when the segment is free (touching a boundary is allowed).

    >>> visible((-1, 0.5), (2, 0.5), [np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])])
    False
    """
    middle = (0.5 * (start[0] + end[0]), 0.5 * (start[1] + end[1]))
    for polygon in polygons:
        if _strictly_inside(middle, polygon):
            return False
        count = len(polygon)
        for i in range(count):
            if _properly_cross(start, end, polygon[i], polygon[(i + 1) % count]):
                return False
    return True


def _strictly_inside(point: Vector, polygon: NDArray[np.float64]) -> bool:
    count = len(polygon)
    for i in range(count):
        a, b = polygon[i], polygon[(i + 1) % count]
        if abs(cross(b - a, (point[0] - a[0], point[1] - a[1]))) < 1e-12 * (1.0 + float(
                np.hypot(*(b - a)))):
            return False  # on the boundary
    return inside_polygon(point, polygon)


def visibility_path(start: Vector, goal: Vector,
                    polygons: Sequence[NDArray[np.float64]]) -> list[Point]:
    """Shortest path between the grown polygons on their visibility graph (Dijkstra).

    Args:
        start: S, outside every polygon [m].
        goal: Z, outside every polygon [m].
        polygons: grown convex polygons [m].

    Returns:
        the path points S … Z [m]; empty when Z cannot be reached.

    >>> square = np.array([[1.0, -1.0], [2.0, -1.0], [2.0, 1.0], [1.0, 1.0]])
    >>> visibility_path((0.0, 0.0), (3.0, 0.0), [square])
    [(0.0, 0.0), (1.0, -1.0), (2.0, -1.0), (3.0, 0.0)]
    """
    nodes: list[Point] = [(float(start[0]), float(start[1])), (float(goal[0]), float(goal[1]))]
    nodes += [(float(x), float(y)) for polygon in polygons for x, y in polygon]
    distance = [math.inf] * len(nodes)
    previous = [-1] * len(nodes)
    distance[0] = 0.0
    queue = [(0.0, 0)]
    while queue:
        cost, node = heapq.heappop(queue)
        if cost > distance[node]:
            continue
        if node == 1:
            break
        for other in range(len(nodes)):
            if other == node or not visible(nodes[node], nodes[other], polygons):
                continue
            total = cost + math.dist(nodes[node], nodes[other])
            if total < distance[other] - 1e-12:
                distance[other], previous[other] = total, node
                heapq.heappush(queue, (total, other))
    if math.isinf(distance[1]):
        return []
    path, node = [], 1
    while node >= 0:
        path.append(nodes[node])
        node = previous[node]
    return path[::-1]


def dilate_grid(occupied: ArrayLike, radius: float, resolution: float) -> NDArray[np.bool_]:
    """Occupied cells grown by a disc of the radius (the raster form of grown obstacles).

    Args:
        occupied: (nx, ny) boolean occupancy.
        radius: growth [m].
        resolution: cell edge [m].

    Returns:
        (nx, ny) grown occupancy; a cell is occupied when its centre lies within the radius
        of an occupied cell's centre.

    >>> dilate_grid(np.eye(1, 5, 2, dtype=bool), 1.0, 1.0).astype(int).tolist()
    [[0, 1, 1, 1, 0]]
    """
    reach = int(math.floor(radius / resolution))
    offsets = np.arange(-reach, reach + 1)
    disc = np.hypot(*np.meshgrid(offsets, offsets, indexing="ij")) * resolution <= radius
    from scipy.ndimage import binary_dilation

    return binary_dilation(np.asarray(occupied, dtype=bool), structure=disc)
