"""Planar world geometry: convex polygons and circles, with vectorised ray casting.

Every obstacle of a world becomes a convex polygon (walls, boxes, closed doors, occupied map
cells) or a circle (cylinders). Ray casting intersects many rays with every polygon edge and
circle at once in numpy, returning the first hit's range and the incidence angle between the
ray and the surface normal (what a sonar's specular model needs).

>>> world = WorldGeometry(polygons=[box_polygon((2.0, 0.0), (0.2, 2.0), 0.0)],
...                       circles=[(0.0, 3.0, 0.5)])
>>> ranges, incidence = world.cast(np.zeros((2, 2)), np.array([[1.0, 0.0], [0.0, 1.0]]), 10.0)
>>> ranges.round(9).tolist(), incidence.round(9).tolist()
([1.9, 2.5], [0.0, 0.0])
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def box_polygon(center: Sequence[float], size: Sequence[float], angle: float) -> np.ndarray:
    """Corners of a rotated rectangle, counter-clockwise.

    Args:
        center: (x, y) of the centre [m].
        size: (length along the box's x, width along its y) [m].
        angle: rotation of the box's x axis from the world x axis [rad].

    Returns:
        A (4, 2) array of corners [m].

    >>> box_polygon((0.0, 0.0), (2.0, 1.0), 0.0).tolist()
    [[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]]
    """
    half_x, half_y = 0.5 * size[0], 0.5 * size[1]
    local = np.array([[-half_x, -half_y], [half_x, -half_y], [half_x, half_y], [-half_x, half_y]])
    c, s = math.cos(angle), math.sin(angle)
    rotation = np.array([[c, -s], [s, c]])
    return local @ rotation.T + np.asarray(center, dtype=float)


def segment_polygon(start: Sequence[float], end: Sequence[float], thickness: float) -> np.ndarray:
    """A wall of `thickness` [m] centred on the segment start → end [m], as a rectangle.

    >>> segment_polygon((0.0, 0.0), (2.0, 0.0), 0.2).round(9).tolist()
    [[0.0, -0.1], [2.0, -0.1], [2.0, 0.1], [0.0, 0.1]]
    """
    dx, dy = end[0] - start[0], end[1] - start[1]
    length = math.hypot(dx, dy)
    if length == 0.0:
        raise ValueError("a wall needs two distinct end points")
    center = (0.5 * (start[0] + end[0]), 0.5 * (start[1] + end[1]))
    return box_polygon(center, (length, thickness), math.atan2(dy, dx))


class WorldGeometry:
    """Static obstacles of a world for ray casting and plotting.

    Args:
        polygons: convex polygons, each an (n, 2) array of corners in order [m].
        circles: (x, y, radius) of every circular obstacle [m].

    >>> WorldGeometry([box_polygon((0, 0), (1, 1), 0.0)], []).bounds()
    (-0.5, -0.5, 0.5, 0.5)
    """

    def __init__(self, polygons: Sequence[np.ndarray], circles: Sequence[tuple[float, float, float]]
                 ) -> None:
        self.polygons = [np.asarray(p, dtype=float).reshape(-1, 2) for p in polygons]
        self.circles = np.asarray(circles, dtype=float).reshape(-1, 3)
        starts = [p for p in self.polygons]
        ends = [np.roll(p, -1, axis=0) for p in self.polygons]
        self.segment_start = np.concatenate(starts) if starts else np.zeros((0, 2))
        self.segment_end = np.concatenate(ends) if ends else np.zeros((0, 2))
        edge = self.segment_end - self.segment_start
        length = np.hypot(edge[:, 0], edge[:, 1])
        self._unit_edge = edge / np.where(length > 0.0, length, 1.0)[:, None]
        # Row vectors, so that a cast broadcasts them against its column of rays.
        self._edge_x, self._edge_y = edge[:, 0][None, :], edge[:, 1][None, :]
        self._start_x = self.segment_start[:, 0][None, :]
        self._start_y = self.segment_start[:, 1][None, :]
        self._circle_x = self.circles[:, 0][None, :]
        self._circle_y = self.circles[:, 1][None, :]
        self._circle_r2 = (self.circles[:, 2] * self.circles[:, 2])[None, :]
        # The same, flat, for the compiled kernel (`ib2c.runtime.native_cast`), which takes
        # their addresses: converting arrays argument by argument cost more than its work.
        self._flat = tuple(np.ascontiguousarray(a, dtype=float).reshape(-1) for a in (
            self._start_x, self._start_y, self._edge_x, self._edge_y, self._unit_edge[:, 0],
            self._unit_edge[:, 1], self._circle_x, self._circle_y, self.circles[:, 2],
            self._circle_r2))
        world = [a.ctypes.data for a in self._flat]
        self._world_arguments = (len(self.segment_start), *world[:6], len(self.circles),
                                 *world[6:])
        # Per ray count: buffers for the rays and the kernel's results, and their addresses.
        self._buffers: dict[int, tuple[tuple[np.ndarray, ...], tuple[int, ...]]] = {}
        self.native = True  # cast with the compiled kernel where there is one

    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) over every obstacle [m]; zeros for an empty world."""
        points = [self.segment_start] if len(self.segment_start) else []
        if len(self.circles):
            c = self.circles
            points.append(np.column_stack([c[:, 0] - c[:, 2], c[:, 1] - c[:, 2]]))
            points.append(np.column_stack([c[:, 0] + c[:, 2], c[:, 1] + c[:, 2]]))
        if not points:
            return (0.0, 0.0, 0.0, 0.0)
        every = np.concatenate(points)
        low, high = every.min(axis=0), every.max(axis=0)
        return (float(low[0]), float(low[1]), float(high[0]), float(high[1]))

    def overlaps_circle(self, center: Sequence[float], radius: float) -> bool:
        """Tell whether a disc touches or overlaps an obstacle.

        >>> world = WorldGeometry([box_polygon((2.0, 0.0), (0.2, 2.0), 0.0)], [(0, 3, 0.5)])
        >>> world.overlaps_circle((1.7, 0.0), 0.2), world.overlaps_circle((1.0, 0.0), 0.2)
        (True, False)
        >>> world.overlaps_circle((0.0, 2.3), 0.25)
        True
        """
        point = np.asarray(center, dtype=float)
        if len(self.circles):
            gap = np.hypot(*(self.circles[:, :2] - point).T) - self.circles[:, 2]
            if (gap <= radius).any():
                return True
        return any(_polygon_distance(polygon, point) <= radius
                   for polygon in self._near(point, radius))

    def overlaps_polygon(self, outline: np.ndarray) -> bool:
        """Tell whether a convex polygon (n, 2) [m] touches or overlaps an obstacle.

        >>> world = WorldGeometry([box_polygon((2.0, 0.0), (0.2, 2.0), 0.0)], [])
        >>> world.overlaps_polygon(box_polygon((1.5, 0.0), (0.8, 0.4), 0.0))
        True
        >>> world.overlaps_polygon(box_polygon((1.5, 0.0), (0.8, 0.4), math.pi / 2))
        False
        """
        outline = np.asarray(outline, dtype=float).reshape(-1, 2)
        middle = outline.mean(axis=0)
        reach = float(np.hypot(*(outline - middle).T).max())
        if len(self.circles):
            for x, y, r in self.circles:
                if _polygon_distance(outline, np.array([x, y])) <= r:
                    return True
        return any(_convex_overlap(outline, polygon) for polygon in self._near(middle, reach))

    def clearances(self, points: np.ndarray, chunk: int = 256) -> np.ndarray:
        """Distance from every point (n, 2) to the nearest obstacle edge or circle [m].

        inf in a world without obstacles; a point inside a polygon measures to its edge.

        >>> world = WorldGeometry([box_polygon((2.0, 0.0), (0.2, 2.0), 0.0)], [(0, 3, 0.5)])
        >>> world.clearances(np.array([[0.0, 0.0], [0.0, 2.0]])).round(9).tolist()
        [1.9, 0.5]
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        nearest = np.full(len(points), np.inf)
        start, edge = self.segment_start, self.segment_end - self.segment_start
        length2 = np.maximum((edge * edge).sum(axis=1), 1e-300)
        # Points in chunks, so a long run against a map's many edges stays small in memory.
        for first in range(0, len(points), chunk):
            block = points[first:first + chunk]
            if len(start):
                to_point = block[:, None, :] - start[None, :, :]
                t = np.clip((to_point * edge[None]).sum(axis=2) / length2, 0.0, 1.0)
                offset = to_point - t[:, :, None] * edge[None]
                nearest[first:first + chunk] = np.hypot(offset[..., 0], offset[..., 1]).min(axis=1)
            if len(self.circles):
                gap = np.hypot(block[:, None, 0] - self.circles[None, :, 0],
                               block[:, None, 1] - self.circles[None, :, 1]) - self.circles[:, 2]
                nearest[first:first + chunk] = np.minimum(nearest[first:first + chunk],
                                                          gap.min(axis=1))
        return nearest

    def _near(self, point: np.ndarray, reach: float) -> list[np.ndarray]:
        """The polygons whose bounding circle comes within `reach` of `point`."""
        return [p for p in self.polygons
                if np.hypot(*(p - point).T).min() <= reach + _diameter(p)]

    def cast(self, origins: np.ndarray, directions: np.ndarray, max_range: float | np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
        """First hit of every ray.

        Args:
            origins: (n, 2) ray start points [m].
            directions: (n, 2) unit directions.
            max_range: rays longer than this report inf [m]; one for all rays or one per ray,
                so the rays of several sensors are cast in one call.

        Returns:
            (ranges [m], inf where nothing is hit; incidence angles [rad] between the ray and
            the hit surface's normal, 0 where nothing is hit).
        """
        kernel = None
        if self.native:
            from ib2c.runtime.native_cast import native_cast

            kernel = native_cast()
        if kernel is not None:
            count = len(origins)
            if count not in self._buffers:
                # Bounded: the sensors' batches come in a few sizes, other casts (landmark
                # sight lines, coverage) in many.
                if len(self._buffers) >= 8:
                    self._buffers.clear()
                made = (np.empty((count, 2)), np.empty((count, 2)), np.empty(count),
                        np.empty(count))
                self._buffers[count] = (made, tuple(b.ctypes.data for b in made))
            (rays, ways, best, incidence_cos), addresses = self._buffers[count]
            np.copyto(rays, origins)
            np.copyto(ways, directions)
            # best and incidence_cos are the kernel's buffers: new arrays are made of them
            kernel(count, addresses[0], addresses[1], *self._world_arguments, addresses[2],
                   addresses[3])
        else:
            best, incidence_cos = self._nearest(origins, directions)
        best = np.where(best > max_range, np.inf, best)
        # arccos of the whole array, as a subset could take another of numpy's code paths.
        incidence = np.where(best < np.inf, np.arccos(incidence_cos), 0.0)
        return best, incidence

    def _nearest(self, origins: np.ndarray, directions: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hit [m] of every ray (inf: none) and the cosine of its incidence (1: none).

        In numpy; `runtime/cpp/ray_cast.cpp` computes the same doubles.
        """
        count = len(origins)
        rows = np.arange(count)
        best = np.full(count, np.inf)
        incidence_cos = np.ones(count)
        ox, oy = origins[:, 0:1], origins[:, 1:2]
        dx, dy = directions[:, 0:1], directions[:, 1:2]
        if len(self.segment_start):
            ex, ey = self._edge_x, self._edge_y
            # Every (ray, edge) pair in four arrays reused in place: a scan of 241 rays
            # against 40 edges is ten thousand pairs, and the arrays' traffic is the cost.
            ax = self._start_x - ox
            ay = self._start_y - oy
            product = dy * ex
            denominator = dx * ey
            denominator -= product
            with np.errstate(divide="ignore", invalid="ignore"):
                t = ax * ey
                np.multiply(ay, ex, out=product)
                t -= product
                t /= denominator
                u = np.multiply(ax, dy, out=ax)
                np.multiply(ay, dx, out=product)
                u -= product
                u /= denominator
            # A parallel ray (denominator 0) has u = ±inf or NaN, which the tests of u refuse.
            valid = t >= 0.0
            valid &= u >= 0.0
            valid &= u <= 1.0
            np.copyto(t, np.inf, where=~valid)
            index = np.argmin(t, axis=1)
            best = t[rows, index]
            unit = self._unit_edge[index]
            along = np.abs(directions[:, 0] * unit[:, 0] + directions[:, 1] * unit[:, 1])
            # The normal is perpendicular to the edge, so cos(incidence) = sin(ray, edge);
            # 1 − along² is at most 1, so only its lower bound is clipped.
            incidence_cos = np.where(best < np.inf, np.sqrt(np.maximum(1.0 - along * along, 0.0)),
                                     incidence_cos)
        if len(self.circles):
            cx = self._circle_x - ox
            cy = self._circle_y - oy
            b = cx * dx
            b += cy * dy
            c = cx * cx
            c += cy * cy
            c -= self._circle_r2
            disc = b * b
            disc -= c
            with np.errstate(invalid="ignore"):
                t = b - np.sqrt(disc)
            t = np.where(c <= 0.0, 0.0, t)
            t = np.where((disc >= 0.0) & (t >= 0.0), t, np.inf)
            index = np.argmin(t, axis=1)
            hit = t[rows, index]
            closer = hit < best
            if closer.any():
                best = np.where(closer, hit, best)
                circle = self.circles[index[closer]]
                near = hit[closer]
                ray_x, ray_y = directions[closer, 0], directions[closer, 1]
                px = origins[closer, 0] + near * ray_x - circle[:, 0]
                py = origins[closer, 1] + near * ray_y - circle[:, 1]
                with np.errstate(invalid="ignore"):
                    cosine = np.abs(px * ray_x + py * ray_y) / circle[:, 2]
                # The cosine is ≥ 0 or NaN: fmin makes NaN and anything above 1 one.
                incidence_cos[closer] = np.fmin(cosine, 1.0)
        return best, incidence_cos


def _diameter(polygon: np.ndarray) -> float:
    return float(np.hypot(*(polygon.max(axis=0) - polygon.min(axis=0))))


def _polygon_distance(polygon: np.ndarray, point: np.ndarray) -> float:
    """Distance from `point` to a convex polygon, 0 inside it [m]."""
    start = polygon
    edge = np.roll(polygon, -1, axis=0) - start
    to_point = point - start
    cross = edge[:, 0] * to_point[:, 1] - edge[:, 1] * to_point[:, 0]
    if (cross >= 0.0).all() or (cross <= 0.0).all():
        return 0.0
    length2 = np.maximum((edge * edge).sum(axis=1), 1e-300)
    t = np.clip((to_point * edge).sum(axis=1) / length2, 0.0, 1.0)
    closest = start + t[:, None] * edge
    return float(np.hypot(*(closest - point).T).min())


def _convex_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test of two convex polygons: no axis separates them (touching counts)."""
    for polygon in (a, b):
        edge = np.roll(polygon, -1, axis=0) - polygon
        axes = np.column_stack([-edge[:, 1], edge[:, 0]])
        project_a, project_b = a @ axes.T, b @ axes.T
        separated = (project_a.max(axis=0) < project_b.min(axis=0)) | \
            (project_b.max(axis=0) < project_a.min(axis=0))
        if separated.any():
            return False
    return True


def body_overlaps(geometry: WorldGeometry, body, pose: Sequence[float]) -> bool:
    """Tell whether a robot body touches an obstacle.

    Args:
        geometry: the world's obstacles.
        body: the robot's `designer.robot_description.BodySpec`.
        pose: x [m], y [m], heading [rad].
    """
    x, y, theta = (float(v) for v in pose)
    c, s = math.cos(theta), math.sin(theta)
    cx, cy = body.center
    center = (x + c * cx - s * cy, y + s * cx + c * cy)
    if body.shape == "circle":
        return geometry.overlaps_circle(center, float(body.radius))
    return geometry.overlaps_polygon(box_polygon(center, (body.length, body.width), theta))
