"""Topological maps: place graphs, the visibility graph and the decomposition tree (§5.4).

Places are graph nodes (optionally with coordinates), connections are edges (optionally with
lengths); routes, numbers of stops and detours around a failed link are graph queries.

A polygon map gives the visibility graph of its object corners: corners joined by segments
that cross no object. The book then cuts the free space into regions, joins neighbouring
regions and turns that graph into a decomposition tree whose subgraphs meet only in single
nodes. Read as graph theory: the subgraphs are the biconnected components (blocks) of the
region graph, the single nodes joining them are its articulation points (the passages, e.g.
doors or a corridor), and the tree is the block–cut tree. A block of only two regions is a
bare link between them (a bridge).

>>> rooms = [("a1", "a2"), ("a2", "c"), ("c", "a1"), ("b1", "b2"), ("b2", "c"), ("c", "b1")]
>>> tree = decomposition_tree(rooms)
>>> sorted(kind for kind, _ in tree.nodes), tree.number_of_edges()
(['passage', 'room', 'room'], 2)
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Sequence

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike, NDArray


class TopologicalMap:
    """Places and their connections, with optional coordinates and lengths.

    Attributes:
        graph: the undirected place graph (networkx), edge attribute `length` [m].
    """

    def __init__(self) -> None:
        """Create an empty map."""
        self.graph: nx.Graph = nx.Graph()

    def add_place(self, name: Hashable, position: tuple[float, float] | None = None) -> None:
        """Add a place.

        Args:
            name: the place's name.
            position: (x, y) in the metric frame, if known [m].
        """
        self.graph.add_node(name, position=position)

    def connect(self, first: Hashable, second: Hashable, length: float | None = None) -> None:
        """Connect two places; without a length the straight distance of their positions.

        Args:
            first: one place.
            second: the other place.
            length: length of the connection [m]; 1 per link when neither is known.
        """
        if length is None:
            a = self.graph.nodes[first].get("position") if first in self.graph else None
            b = self.graph.nodes[second].get("position") if second in self.graph else None
            length = math.dist(a, b) if a is not None and b is not None else 1.0
        self.graph.add_edge(first, second, length=float(length))

    def route(self, start: Hashable, goal: Hashable,
              closed: Iterable[tuple[Hashable, Hashable]] = ()) -> list[Hashable]:
        """Shortest route by length, avoiding closed links (a detour when a link fails).

        Args:
            start: first place.
            goal: last place.
            closed: links that cannot be used.

        Returns:
            the places along the route; empty if the goal cannot be reached.

        >>> m = TopologicalMap()
        >>> for a, b, d in (("A", "B", 1), ("B", "C", 1), ("A", "D", 2), ("D", "C", 2)):
        ...     m.connect(a, b, d)
        >>> m.route("A", "C"), m.route("A", "C", closed=[("B", "C")])
        (['A', 'B', 'C'], ['A', 'D', 'C'])
        """
        view = nx.restricted_view(self.graph, [], list(closed))
        try:
            return list(nx.shortest_path(view, start, goal, weight="length"))
        except (nx.NetworkXNoPath, nx.NodeNotFound):
            return []

    def stops(self, start: Hashable, goal: Hashable) -> int:
        """Fewest links between two places, −1 if unreachable.

        >>> m = TopologicalMap(); m.connect("A", "B", 5); m.connect("B", "C", 5)
        >>> m.stops("A", "C")
        2
        """
        try:
            return int(nx.shortest_path_length(self.graph, start, goal))
        except (nx.NetworkXNoPath, nx.NodeNotFound):
            return -1


def _segments_cross(p: NDArray[np.float64], q: NDArray[np.float64],
                    starts: NDArray[np.float64], ends: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Proper crossings of segment p–q with each segment start–end (touching ends excluded)."""
    def cross(o: NDArray[np.float64], a: NDArray[np.float64],
              b: NDArray[np.float64]) -> NDArray[np.float64]:
        return ((a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1])
                - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0]))
    scale = 1e-12 * max(1.0, float(np.abs(np.concatenate([starts, ends])).max()))
    d1, d2 = cross(starts, ends, p), cross(starts, ends, q)
    d3, d4 = cross(p, q, starts), cross(p, q, ends)
    return (((d1 > scale) & (d2 < -scale)) | ((d1 < -scale) & (d2 > scale))) & (
        ((d3 > scale) & (d4 < -scale)) | ((d3 < -scale) & (d4 > scale)))


def _inside(point: NDArray[np.float64], polygon: NDArray[np.float64]) -> bool:
    """Even-odd test of a point strictly inside a polygon."""
    x, y = point
    a, b = polygon, np.roll(polygon, -1, axis=0)
    straddle = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        cross_x = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return bool(np.count_nonzero(straddle & (cross_x > x)) % 2)


def visibility_graph(polygons: Sequence[ArrayLike]) -> nx.Graph:
    """Corners of polygonal objects joined by the segments that cross no object.

    A segment is kept when it crosses no object edge properly and its midpoint lies inside
    no object (so diagonals through an object are dropped); object edges are kept.

    Args:
        polygons: objects as (n, 2) corner lists [m].

    Returns:
        graph on nodes (object index, corner index) with attributes `position` [m] and edge
        attribute `length` [m].

    >>> square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    >>> g = visibility_graph([square])
    >>> g.number_of_edges()
    4
    """
    shapes = [np.asarray(p, dtype=float) for p in polygons]
    graph = nx.Graph()
    corners = [((i, j), shape[j]) for i, shape in enumerate(shapes) for j in range(len(shape))]
    for name, position in corners:
        graph.add_node(name, position=(float(position[0]), float(position[1])))
    if not shapes:
        return graph
    starts = np.concatenate(shapes)
    ends = np.concatenate([np.roll(shape, -1, axis=0) for shape in shapes])
    for a in range(len(corners)):
        for b in range(a + 1, len(corners)):
            (name_a, p), (name_b, q) = corners[a], corners[b]
            side = name_a[0] == name_b[0] and (name_b[1] - name_a[1]) % len(
                shapes[name_a[0]]) in (1, len(shapes[name_a[0]]) - 1)
            if not side:
                if _segments_cross(p, q, starts, ends).any():
                    continue
                middle = 0.5 * (p + q)
                if any(_inside(middle, shape) for shape in shapes):
                    continue
            graph.add_edge(name_a, name_b, length=float(np.hypot(*(q - p))))
    return graph


def decomposition_tree(region_graph: nx.Graph | Iterable[tuple[Hashable, Hashable]]) -> nx.Graph:
    """Block–cut tree of a region graph: rooms (blocks) joined at passages (cut regions).

    Args:
        region_graph: the region graph, or its edges.

    Returns:
        a forest (a tree for a connected region graph) whose nodes are ("room", frozenset of
        regions) and ("passage", region); every passage is joined to the rooms holding it.

    >>> corridor = [("r1", "c1"), ("c1", "c2"), ("c2", "r2")]
    >>> sorted(k for k, _ in decomposition_tree(corridor).nodes)
    ['passage', 'passage', 'room', 'room', 'room']
    """
    graph = region_graph if isinstance(region_graph, nx.Graph) else nx.Graph(region_graph)
    passages = set(nx.articulation_points(graph))
    tree = nx.Graph()
    for block in nx.biconnected_components(graph):
        room = ("room", frozenset(block))
        tree.add_node(room)
        for region in block & passages:
            tree.add_edge(room, ("passage", region))
    for region in nx.isolates(graph):
        tree.add_node(("room", frozenset([region])))
    return tree
