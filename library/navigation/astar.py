"""A* on weighted graphs and on occupancy grids (§7.1.1, Figs. 7.1–7.6, after [HN68]).

The book's cost of a partial path (S, K_i, …, K_r) is g = p_si + … + p_qr + h_r, what is
usually called f; the cheapest partial path is always developed next, even when it belongs to
another branch than the last one ("switching", Fig. 7.3). Choices where the book is silent:

- the search stops when the goal is taken out for development, not when it is first reached;
- ties are broken by the lowest f, then the lowest h, then the order of insertion (FIFO);
- a node taken out once is final (closed) and skipped when it reappears, which is exact for a
  consistent heuristic (the octile distance on grids, zero or a straight-line distance on
  graphs with metric prices);
- no path, or a blocked start or goal, gives None, never an exception.

On a grid every free cell is a node with its eight neighbours, tried in the order E, S, W, N,
SE, SW, NW, NE (row index growing southwards); orthogonal steps cost 1 and diagonal steps √2
(in cell edges). A diagonal step is refused only when both orthogonal cells it passes between
are blocked: the path never squeezes through two obstacles that touch at a corner, but it may
clip the corner of a single obstacle cell. Inflate the obstacles by the vehicle's radius first
when the vehicle must keep clear of corners.

>>> grid = np.zeros((3, 4), dtype=bool); grid[0:2, 1] = True
>>> path = grid_astar(grid, (0, 0), (0, 3))
>>> path.cells
[(0, 0), (1, 0), (2, 1), (1, 2), (0, 3)]
>>> round(path.cost, 6)
5.242641
"""

from __future__ import annotations

import heapq
import math
from collections import defaultdict
from collections.abc import Callable, Hashable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ib2c.library.navigation.grid_search import DIAGONAL as DIAGONAL  # the price, re-exported
from ib2c.library.navigation.grid_search import DIAGONAL_EXCESS as _DIAGONAL_EXCESS
from ib2c.library.navigation.grid_search import framed_astar

GRID_MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))
"""Grid steps (row, column) in the order they are tried: E, S, W, N, SE, SW, NW, NE."""


@dataclass(frozen=True)
class GraphPath:
    """Result of a graph search.

    Attributes:
        nodes: the path from the start to the goal, both included.
        cost: sum of the prices along the path.
        expanded: the nodes in the order they were taken out for development.
    """

    nodes: list[Hashable]
    cost: float
    expanded: list[Hashable]


@dataclass(frozen=True)
class GridPath:
    """Result of a grid search.

    Attributes:
        cells: (row, column) cells from the start to the goal, both included.
        cost: path length [cell edges]; multiply by the cell edge [m] for metres.
        expanded: number of cells taken out for development.
    """

    cells: list[tuple[int, int]]
    cost: float
    expanded: int


@dataclass(frozen=True)
class ArrayGraph:
    """A graph in compressed rows: node i's edges are offsets[i] … offsets[i + 1] − 1.

    Attributes:
        offsets: n + 1 non-decreasing edge indices.
        targets: the end node of each edge.
        prices: the price of each edge (non-negative).
    """

    offsets: np.ndarray
    targets: np.ndarray
    prices: np.ndarray

    @classmethod
    def from_edges(cls, node_count: int, edges: Iterable[tuple[int, int, float]]) -> ArrayGraph:
        """Build the arrays from directed (source, target, price) triples.

        Args:
            node_count: number of nodes, numbered 0 … node_count − 1.
            edges: directed edges; each node keeps its edges in the given order.

        Returns:
            the graph.

        >>> g = ArrayGraph.from_edges(3, [(0, 1, 2.0), (1, 2, 1.5), (0, 2, 4.0)])
        >>> g.offsets.tolist(), g.targets.tolist()
        ([0, 2, 3, 3], [1, 2, 2])
        """
        triples = sorted(enumerate(edges), key=lambda item: (item[1][0], item[0]))
        sources = np.array([t[1][0] for t in triples], dtype=np.int64)
        targets = np.array([t[1][1] for t in triples], dtype=np.int64)
        prices = np.array([t[1][2] for t in triples], dtype=float)
        counts = np.bincount(sources, minlength=node_count) if len(sources) else np.zeros(
            node_count, dtype=np.int64)
        offsets = np.concatenate(([0], np.cumsum(counts))).astype(np.int64)
        return cls(offsets, targets, prices)

    def neighbours(self, node: int) -> Iterable[tuple[int, float]]:
        """(target, price) pairs of one node's edges."""
        first, last = int(self.offsets[node]), int(self.offsets[node + 1])
        return zip(self.targets[first:last].tolist(), self.prices[first:last].tolist(),
                   strict=True)


Heuristic = Callable[[Any], float] | Mapping[Any, float] | ArrayLike | None


def graph_astar(adjacency: Mapping[Any, Iterable[tuple[Any, float]]] | ArrayGraph,
                start: Hashable, goal: Hashable,
                heuristic: Heuristic = None) -> GraphPath | None:
    """Cheapest path on a weighted graph.

    Args:
        adjacency: node → [(neighbour, price), …] (the book's adjacency list, Fig. 7.4), or an
            ArrayGraph with nodes 0 … n − 1.
        start: the node S.
        goal: the node Z.
        heuristic: optimistic estimate h of the price to Z, as a function of the node, a
            mapping, or an array indexed by node; None means h = 0 (Dijkstra).

    Returns:
        the path, its cost and the expansion order; None if Z cannot be reached.

    >>> roads = {"S": [("A", 1.0), ("B", 4.0)], "A": [("B", 1.0)], "B": []}
    >>> result = graph_astar(roads, "S", "B")
    >>> result.nodes, result.cost
    (['S', 'A', 'B'], 2.0)
    >>> graph_astar(roads, "B", "S") is None
    True
    """
    estimate = _heuristic_function(heuristic)
    if isinstance(adjacency, ArrayGraph):
        neighbours: Callable[[Any], Iterable[tuple[Any, float]]] = adjacency.neighbours
        closed: Any = np.zeros(len(adjacency.offsets) - 1, dtype=bool)
    else:
        table = adjacency

        def neighbours(node: Any) -> Iterable[tuple[Any, float]]:
            return table.get(node, ())

        closed = defaultdict(bool)
    cost: dict[Any, float] = {start: 0.0}
    parent: dict[Any, Any] = {start: None}
    h_start = float(estimate(start))
    frontier: list[tuple[float, float, int, Any]] = [(h_start, h_start, 0, start)]
    pushes = 1
    expanded: list[Any] = []
    while frontier:
        _, _, _, node = heapq.heappop(frontier)
        if closed[node]:
            continue
        closed[node] = True
        expanded.append(node)
        if node == goal:
            return GraphPath(_walk_back(parent, goal), cost[goal], expanded)
        base = cost[node]
        for neighbour, price in neighbours(node):
            if closed[neighbour]:
                continue
            candidate = base + float(price)
            if candidate < cost.get(neighbour, math.inf):
                cost[neighbour] = candidate
                parent[neighbour] = node
                h = float(estimate(neighbour))
                heapq.heappush(frontier, (candidate + h, h, pushes, neighbour))
                pushes += 1
    return None


def _heuristic_function(heuristic: Heuristic) -> Callable[[Any], float]:
    if heuristic is None:
        return lambda node: 0.0
    if callable(heuristic):
        return heuristic
    if isinstance(heuristic, Mapping):
        return heuristic.__getitem__
    return np.asarray(heuristic, dtype=float).__getitem__


def _walk_back(parent: Mapping[Any, Any], goal: Any) -> list[Any]:
    """Follow the pointers from the goal back to S and reverse them (Fig. 7.5)."""
    path = [goal]
    while parent[path[-1]] is not None:
        path.append(parent[path[-1]])
    return path[::-1]


def octile_distance(a: tuple[int, int], b: tuple[int, int]) -> float:
    """Length of the shortest 8-connected path between two cells on a free grid.

    Args:
        a: (row, column) of one cell.
        b: (row, column) of the other.

    Returns:
        max(Δr, Δc) + (√2 − 1)·min(Δr, Δc) [cell edges].

    >>> round(octile_distance((0, 0), (3, 1)), 6)
    3.414214
    """
    rows, cols = abs(a[0] - b[0]), abs(a[1] - b[1])
    longer, shorter = (rows, cols) if rows > cols else (cols, rows)
    return longer + _DIAGONAL_EXCESS * shorter


def grid_astar(occupied: ArrayLike, start: tuple[int, int],
               goal: tuple[int, int]) -> GridPath | None:
    """Shortest 8-connected path on an occupancy grid with the octile heuristic.

    Args:
        occupied: rows × columns, true (non-zero) where a cell is blocked.
        start: (row, column) of the start cell.
        goal: (row, column) of the goal cell.

    Returns:
        the cells, the cost [cell edges] and the number of expansions; None when the start or
        the goal is blocked or no path exists.

    Raises:
        ValueError: if the start or the goal lies outside the grid.

    >>> grid_astar(np.eye(3, dtype=bool)[::-1] | np.eye(3, dtype=bool), (0, 1), (2, 1)) is None
    True
    """
    blocked = np.asarray(occupied).astype(bool)
    rows, cols = blocked.shape
    for name, (row, col) in (("start", start), ("goal", goal)):
        if not (0 <= row < rows and 0 <= col < cols):
            raise ValueError(f"{name} {(row, col)} outside a {rows}×{cols} grid")
    if blocked[start] or blocked[goal]:
        return None
    # A blocked frame of one cell spares every bounds test; cells are flat indices.
    width = cols + 2
    framed = np.ones((rows + 2, width), dtype=bool)
    framed[1:-1, 1:-1] = blocked
    found = framed_astar(framed.ravel().tolist(), width, start, goal)
    if found is None:
        return None
    cells, cost, expanded = found
    return GridPath([(c // width - 1, c % width - 1) for c in cells], cost, expanded)
