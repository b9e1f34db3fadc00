"""Exploration with the current sensor map (book §6.4, catalogue B7, Figs. 6.21–6.24).

The **current sensor map** (CSM) is a coarse 360° scan: sector j of `sectors` (60 of 6° by
default) covers the bearings [j·δφ, (j + 1)·δφ) counter-clockwise from the vehicle's x axis
and holds the nearest reading of the laser and the sonar ring in it (the two sensors fused by
the nearer reading), or `max_range` when neither has one.

**Passages** [MINE, the book gives no construction]: a passage is a maximal circular run of
sectors reading at least `open_distance`; it is flanked by the end points of the closed sectors
on either side (at their centre bearings), its width is the distance between those points and
its midpoint, the **point of interest** (POI), lies half way between them. A run of more than
half the circle has no sensible door: its POI lies on the run's centre bearing at
`open_distance`, its width is infinite. With every sector open there is one such passage.

**Exploration** (the book's steps): label the start P₀ and take a CSM; push all its unnamed
POIs but one on a stack and drive to the remaining one (the nearest [MINE]), label it Pᵢ and
take a new CSM; when a CSM shows no unknown passage, pop a POI, drive there and go on; stop
when the stack is empty. The graph has the POIs as nodes and the driven ways as edges; a known
POI seen again from Pᵢ (one within `same_place` of a new POI [MINE]) gets the edge Pᵢ–Pⱼ
instead of being pushed, which gives alternative routes. Fusing overlapping CSMs into one map
is left to a mapping skill.

>>> csm = np.full(60, 1.0)
>>> csm[13:18] = 5.0                        # a door to the left, 78°…108°
>>> [round(v, 3) for v in find_passages(csm, vehicle_width=0.4, open_distance=2.0)[0].midpoint]
[-0.05, 0.95]
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

CSM_SECTORS = 60
"""The book's δφ = 6° gives 360/6 sectors."""


def sector_centres(sectors: int = CSM_SECTORS) -> NDArray[np.float64]:
    """Centre bearing (j + ½)·δφ of every CSM sector [rad].

    >>> [round(math.degrees(b), 6) for b in sector_centres(4)]
    [45.0, 135.0, 225.0, 315.0]
    """
    return (np.arange(sectors) + 0.5) * (2.0 * math.pi / sectors)


def current_sensor_map(laser_ranges: ArrayLike, laser_bearings: ArrayLike,
                       sonar_ranges: ArrayLike, sonar_bearings: ArrayLike,
                       sectors: int = CSM_SECTORS, max_range: float = math.inf
                       ) -> NDArray[np.float64]:
    """The CSM: per sector the nearest reading of either sensor [m].

    Args:
        laser_ranges: ranges of the laser's beams [m]; NaN or negative: no reading.
        laser_bearings: their bearings in the vehicle frame [rad].
        sonar_ranges: ranges of the sonars [m]; NaN or negative: no reading.
        sonar_bearings: their bearings in the vehicle frame [rad].
        sectors: the number of sectors of the full circle.
        max_range: the value of a sector without a reading [m].

    Returns:
        (sectors,) nearest range per sector [m].

    >>> csm = current_sensor_map([2.0, 3.0], [0.01, 0.02], [1.5, math.nan], [0.05, 3.0], 60)
    >>> float(csm[0]), float(csm[28])
    (1.5, inf)
    """
    result = np.full(sectors, max_range, dtype=float)
    width = 2.0 * math.pi / sectors
    for ranges, bearings in ((laser_ranges, laser_bearings), (sonar_ranges, sonar_bearings)):
        r = np.asarray(ranges, dtype=float)
        b = np.asarray(bearings, dtype=float)
        valid = r >= 0.0
        index = np.floor(np.mod(b[valid], 2.0 * math.pi) / width).astype(int) % sectors
        np.minimum.at(result, index, r[valid])
    return result


@dataclass(frozen=True)
class Passage:
    """A passage on the perimeter of a CSM, in the vehicle frame.

    Attributes:
        first: the first open sector (counter-clockwise).
        last: the last open sector.
        width: distance between the flanking points [m]; inf for a run of over half the circle.
        midpoint: the point of interest (x [m], y [m]).
    """

    first: int
    last: int
    width: float
    midpoint: tuple[float, float]


def find_passages(csm: ArrayLike, vehicle_width: float, open_distance: float
                  ) -> list[Passage]:
    """The passages of a CSM wide enough for the vehicle (see the module doc).

    Args:
        csm: (sectors,) ranges [m].
        vehicle_width: the narrowest passage the vehicle fits through [m].
        open_distance: a sector reading at least this far is open [m].

    Returns:
        The passages in counter-clockwise order of their first sector.

    >>> find_passages(np.full(60, 1.0), 0.4, 2.0)
    []
    """
    ranges = np.asarray(csm, dtype=float)
    count = len(ranges)
    width = 2.0 * math.pi / count
    centres = sector_centres(count)
    open_ = ranges >= open_distance
    if open_.all():
        return [Passage(0, count - 1, math.inf, (open_distance, 0.0))]
    start = int(np.flatnonzero(~open_)[0])  # walk the circle from a closed sector
    passages = []
    j = 0
    while j < count:
        index = (start + j) % count
        if not open_[index]:
            j += 1
            continue
        run = 0
        while open_[(index + run) % count]:
            run += 1
        before, after = (index - 1) % count, (index + run) % count
        if run * width > math.pi:
            middle = (index + 0.5 * (run - 1)) * width + 0.5 * width
            passages.append(Passage(index, (index + run - 1) % count, math.inf,
                                    (open_distance * math.cos(middle),
                                     open_distance * math.sin(middle))))
        else:
            left = ranges[before] * np.array([math.cos(centres[before]),
                                              math.sin(centres[before])])
            right = ranges[after] * np.array([math.cos(centres[after]),
                                              math.sin(centres[after])])
            gap = float(np.hypot(*(right - left)))
            if gap >= vehicle_width:
                mid = 0.5 * (left + right)
                passages.append(Passage(index, (index + run - 1) % count, gap,
                                        (float(mid[0]), float(mid[1]))))
        j += run
    return sorted(passages, key=lambda p: p.first)


@dataclass
class ExplorationGraph:
    """POIs as nodes, driven or visible ways as edges.

    Attributes:
        positions: world position (x [m], y [m]) of every node, P₀ first.
        edges: pairs (i, j), i < j, of nodes joined by a way.
        visited: nodes where a CSM was taken.
    """

    positions: list[tuple[float, float]] = field(default_factory=list)
    edges: set[tuple[int, int]] = field(default_factory=set)
    visited: set[int] = field(default_factory=set)

    def add_edge(self, first: int, second: int) -> None:
        """Join two nodes (once, in either order)."""
        if first != second:
            self.edges.add((min(first, second), max(first, second)))

    def nearest(self, point: Sequence[float], within: float) -> int | None:
        """The node nearest to `point` [m] if it lies within `within` [m], else None."""
        if not self.positions:
            return None
        distances = np.hypot(*(np.asarray(self.positions) - np.asarray(point)).T)
        best = int(np.argmin(distances))
        return best if distances[best] <= within else None

    def route(self, start: int, goal: int) -> list[int] | None:
        """The route with fewest edges from `start` to `goal` (breadth first), or None."""
        previous = {start: start}
        queue = deque([start])
        while queue:
            node = queue.popleft()
            if node == goal:
                path = [goal]
                while path[-1] != start:
                    path.append(previous[path[-1]])
                return path[::-1]
            for a, b in sorted(self.edges):
                other = b if a == node else a if b == node else None
                if other is not None and other not in previous:
                    previous[other] = node
                    queue.append(other)
        return None


class Exploration:
    """The POI stack and the exploration graph of §6.4.

    Args:
        same_place: a POI within this distance of a known node is that node [m].

    >>> explore = Exploration(same_place=0.5)
    >>> explore.start((0.0, 0.0), [(2.0, 0.0), (0.0, 3.0)])
    1
    >>> explore.arrive([(0.0, 0.0)]), explore.stack
    (2, [])
    >>> explore.arrive([]) is None, sorted(explore.graph.edges)
    (True, [(0, 1), (0, 2)])
    """

    def __init__(self, same_place: float) -> None:
        self.same_place = same_place
        self.graph = ExplorationGraph()
        self.stack: list[int] = []
        self.current = 0

    def start(self, position: Sequence[float], pois: Sequence[Sequence[float]]) -> int | None:
        """Label the start P₀ at `position` [m] and take its POIs [m]; the next node or None."""
        self.graph = ExplorationGraph(positions=[(float(position[0]), float(position[1]))])
        self.stack = []
        self.current = 0
        return self.arrive(pois)

    def arrive(self, pois: Sequence[Sequence[float]]) -> int | None:
        """Take the POIs [m, world frame] of the CSM at the current node; the next node.

        Returns:
            The node to drive to next (then reached: it becomes the current node), or None
            when the stack is empty and exploration is complete.
        """
        graph, here = self.graph, self.current
        graph.visited.add(here)
        new = []
        for poi in pois:
            known = graph.nearest(poi, self.same_place)
            if known is not None:
                graph.add_edge(here, known)  # a known POI seen again: an edge, not a push
                continue
            graph.positions.append((float(poi[0]), float(poi[1])))
            node = len(graph.positions) - 1
            graph.add_edge(here, node)
            new.append(node)
        if new:
            origin = np.asarray(graph.positions[here])
            new.sort(key=lambda n: (float(np.hypot(*(np.asarray(graph.positions[n]) - origin))),
                                    n))
            self.stack.extend(reversed(new[1:]))
            self.current = new[0]
            return new[0]
        while self.stack:
            node = self.stack.pop()
            if node not in graph.visited:
                self.current = node
                return node
        return None
