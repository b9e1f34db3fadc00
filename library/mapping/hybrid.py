"""Hybrid maps: topology abstracted from a grid (after Thrun) and hierarchical maps (§5.5).

Abstraction-based (Thrun [Thr98]): a thresholded occupancy grid; its Voronoi diagram, the free
cells whose two nearest occupied cells (base points) are equally far; critical points, the
Voronoi cells where the distance to the base points is a local minimum (narrow passages);
critical lines joining each critical point to its base points; the regions these lines cut
out of the free space, and the graph of those regions.

Hierarchical (Tomatis et al. [TNS03]): a global topological graph whose leaves are metric
places. Along edges the robot localises on corner lists; at a place it uses a local line
map whose lines are features (angle of the perpendicular, length) in an EKF with the pose.

What the book leaves open, and the choices made here:

- the Voronoi diagram on a grid: the book defines it by equal distances, which cells rarely
  have exactly. Here a free cell is a Voronoi cell when its nearest occupied cell (exact
  Euclidean distance transform) and that of a 4-neighbour are at least `separation` cells
  apart, i.e. the cell lies on a ridge between two different obstacles;
- critical points: a local minimum of the distance along the diagram, taken over plateaus
  (a run of equal distances counts once, at its middle cell), and only where the diagram
  continues on at least two sides (the dead ends running into room corners are minima too,
  but no passages);
- regions: 4-connected free cells once the critical lines are removed; two regions are
  neighbours when both touch the same critical line;
- hierarchical maps: the book gives no corner extractor, EKF noise, or rule for switching
  between topological and metric localisation, and notes that overlapping local maps are not
  made globally consistent. Only the structure (places with local line maps, links with
  corner lists) and the line feature are provided.

>>> grid = np.zeros((7, 15), dtype=bool); grid[[0, -1], :] = True; grid[:, [0, 7, 14]] = True
>>> grid[3, 7] = False                                   # a door in the middle wall
>>> abstraction = abstract_grid(grid)
>>> abstraction.critical_points, abstraction.graph.number_of_nodes()
([(3, 7)], 2)
"""

from __future__ import annotations

import math
from collections.abc import Hashable
from dataclasses import dataclass, field

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike, NDArray

_EIGHT = np.ones((3, 3), dtype=bool)
_FOUR = np.array([[False, True, False], [True, True, True], [False, True, False]])


def voronoi_cells(occupied: ArrayLike, separation: float = 2.0
                  ) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.int64]]:
    """Free cells on a ridge between two obstacles, with the clearance and the base points.

    Of two 4-neighbours whose base points are at least `separation` apart, the one with the
    larger clearance (both if equal) is on the ridge; occupied neighbours count with
    themselves as base point, so a one-cell door between two wall cells is on the ridge.

    Args:
        occupied: (rows, columns) boolean grid, True where occupied.
        separation: how far apart (cells) the base points of neighbouring cells must be.

    Returns:
        (Voronoi mask, distance to the nearest occupied cell [cells], (2, rows, columns)
        index of that cell).

    >>> g = np.zeros((5, 5), dtype=bool); g[0, :] = g[-1, :] = True
    >>> np.flatnonzero(voronoi_cells(g)[0].any(axis=1)).tolist()
    [2]
    """
    from scipy import ndimage

    blocked = np.asarray(occupied, dtype=bool)
    if not blocked.any():
        raise ValueError("a grid without occupied cells has no Voronoi diagram")
    distance, base = ndimage.distance_transform_edt(~blocked, return_indices=True)
    ridge = np.zeros(blocked.shape, dtype=bool)
    for axis in (0, 1):
        gap = np.hypot(*(np.diff(base, axis=axis + 1)))  # base points of neighbours apart
        step = gap >= separation
        lower: list[slice] = [slice(None), slice(None)]
        upper: list[slice] = [slice(None), slice(None)]
        lower[axis], upper[axis] = slice(None, -1), slice(1, None)
        near, far = distance[tuple(lower)], distance[tuple(upper)]
        # of the two cells across a step, the one farther from the obstacles is on the ridge
        ridge[tuple(lower)] |= step & (near >= far)
        ridge[tuple(upper)] |= step & (far >= near)
    return ridge & ~blocked, distance, base


def _line_cells(start: tuple[int, int], end: tuple[int, int]) -> list[tuple[int, int]]:
    steps = max(abs(end[0] - start[0]), abs(end[1] - start[1]))
    return [(round(start[0] + (end[0] - start[0]) * t / max(steps, 1)),
             round(start[1] + (end[1] - start[1]) * t / max(steps, 1))) for t in range(steps + 1)]


@dataclass
class GridAbstraction:
    """Topology of a grid map.

    Attributes:
        voronoi: Voronoi mask.
        critical_points: (row, column) of each critical point.
        regions: (rows, columns) region number of each free cell, 0 on obstacles and lines.
        graph: region graph (nodes 1 … count, edge attribute `critical_point`).
    """

    voronoi: NDArray[np.bool_]
    critical_points: list[tuple[int, int]]
    regions: NDArray[np.int64]
    graph: nx.Graph = field(default_factory=nx.Graph)


def abstract_grid(occupied: ArrayLike, separation: float = 2.0) -> GridAbstraction:
    """Voronoi diagram, critical points and lines, regions and their graph (after Thrun).

    Args:
        occupied: (rows, columns) boolean grid, True where occupied (a thresholded occupancy
            grid); the border should be occupied or the diagram runs off the map.
        separation: see `voronoi_cells` [cells].

    Returns:
        the abstraction.
    """
    from scipy import ndimage

    blocked = np.asarray(occupied, dtype=bool)
    voronoi, distance, base = voronoi_cells(blocked, separation)
    clearance = np.where(voronoi, distance, np.inf)
    lowest_around = ndimage.minimum_filter(clearance, footprint=_EIGHT, mode="constant",
                                           cval=np.inf)
    candidates = voronoi & (clearance <= lowest_around)
    labels, count = ndimage.label(candidates, structure=_EIGHT)
    critical: list[tuple[int, int]] = []
    cells: list[tuple[int, int]]
    for number in range(1, count + 1):
        plateau = labels == number
        ring = ndimage.binary_dilation(plateau, structure=_EIGHT) & voronoi & ~plateau
        level = float(distance[plateau].max())
        if not ring.any() or float(distance[ring].min()) <= level:
            continue  # not a strict minimum of the diagram
        if ndimage.label(ring, structure=_EIGHT)[1] < 2:
            continue  # a dead end, not a passage
        members = np.argwhere(plateau)
        middle = members[np.argmin(np.sum((members - members.mean(axis=0)) ** 2, axis=1))]
        critical.append((int(middle[0]), int(middle[1])))
    cut = np.zeros(blocked.shape, dtype=bool)
    lines: list[list[tuple[int, int]]] = []
    for row, column in critical:
        cells = [(row, column)]
        own = (int(base[0, row, column]), int(base[1, row, column]))
        others = [(int(base[0, r, c]), int(base[1, r, c]))
                  for r, c in ((row + 1, column), (row - 1, column), (row, column + 1),
                               (row, column - 1))
                  if 0 <= r < blocked.shape[0] and 0 <= c < blocked.shape[1]]
        far = max(others, key=lambda p: math.dist(p, own))
        for target in (own, far):
            cells += [cell for cell in _line_cells((row, column), target) if not blocked[cell]]
        for cell in cells:
            cut[cell] = True
        lines.append(cells)
    regions, region_count = ndimage.label(~blocked & ~cut, structure=_FOUR)
    graph = nx.Graph()
    graph.add_nodes_from(range(1, region_count + 1))
    for point, cells in zip(critical, lines, strict=True):
        mask = np.zeros(blocked.shape, dtype=bool)
        for cell in cells:
            mask[cell] = True
        touching = set(np.unique(regions[ndimage.binary_dilation(mask, structure=_FOUR)]))
        touching.discard(0)
        ordered = sorted(int(t) for t in touching)
        for i, a in enumerate(ordered):
            for b in ordered[i + 1:]:
                graph.add_edge(a, b, critical_point=point)
    return GridAbstraction(voronoi, critical, regions.astype(np.int64), graph)


def line_feature(start: ArrayLike, end: ArrayLike) -> tuple[float, float]:
    """Feature of a local-map line: (angle of its perpendicular from the origin [rad], length [m]).

    Args:
        start: one end point in the place's frame [m].
        end: the other end point [m].

    Returns:
        (α in (−π, π], length).

    >>> a, length = line_feature((2, -1), (2, 3))
    >>> round(a, 12), length
    (0.0, 4.0)
    """
    p = np.asarray(start, dtype=float)
    d = np.asarray(end, dtype=float) - p
    length = float(np.hypot(d[0], d[1]))
    if length == 0.0:
        raise ValueError("a line needs two distinct end points")
    normal = np.array([d[1], -d[0]]) / length
    if float(normal @ p) < 0.0:
        normal = -normal
    return math.atan2(normal[1], normal[0]) + 0.0, length  # + 0.0 turns −0.0 into 0.0


@dataclass
class HierarchicalMap:
    """Global topological graph over metric places (after Tomatis et al.).

    Attributes:
        graph: places and links; node attribute `lines` (local line map, list of end-point
            pairs [m]), edge attribute `corners` ((n, 2) corner list seen along the link [m]).
    """

    graph: nx.Graph = field(default_factory=nx.Graph)

    def add_place(self, name: Hashable, lines: list[tuple[ArrayLike, ArrayLike]]) -> None:
        """Add a metric place with its local line map.

        Args:
            name: the place.
            lines: line segments (start, end) in the place's own frame [m].
        """
        self.graph.add_node(name, lines=list(lines))

    def link(self, first: Hashable, second: Hashable, corners: ArrayLike) -> None:
        """Link two places with the corners seen along the way.

        Args:
            first: one place.
            second: the other place.
            corners: (n, 2) corner positions [m].
        """
        self.graph.add_edge(first, second, corners=np.asarray(corners, dtype=float))

    def features(self, name: Hashable) -> NDArray[np.float64]:
        """The (α, length) features of a place's lines, the landmarks of its EKF.

        >>> m = HierarchicalMap(); m.add_place("hall", [((2, -1), (2, 3))])
        >>> m.features("hall").tolist()
        [[0.0, 4.0]]
        """
        lines = self.graph.nodes[name]["lines"]
        return np.array([line_feature(a, b) for a, b in lines], dtype=float).reshape(-1, 2)
