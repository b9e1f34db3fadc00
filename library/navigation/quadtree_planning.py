"""Path planning on a quadtree: A* over the free leaves with clearance (§7.2.3, eq. 7.17).

The white (free) leaves of `mapping.quadtree.Quadtree` are the nodes; two leaves are neighbours
when they share an edge segment of positive length (horizontal or vertical). A* always expands
the leaf C of least

    f(C) = g(P) + d(P, C) + α (O_max − O(C)) + h(C)                                   (7.17)

Choices where the book is silent: the clearance penalty accumulates along the path, g(C) =
g(P) + d(P, C) + α (O_max − O(C)); d is the distance between leaf centres; O(C) is the
distance from C's centre to the nearest point of any black leaf and O_max its largest value
over the free leaves (with no black leaf the penalty is zero); h is the straight-line distance
from C's centre to the goal point. Lengths are in tile edges, x = column + ½ and y = row + ½
for a tile's centre. Only the book's one-step planning is implemented (the two-step variant
refines gray nodes of a tree that keeps them; `Quadtree` has white and black leaves only).

>>> grid = np.zeros((4, 4), dtype=int); grid[1:3, 1] = 1
>>> path = quadtree_path(Quadtree(grid), (3, 0), (0, 0))
>>> [(leaf.corner, leaf.size) for leaf in path.leaves]
[((3, 0), 1), ((2, 0), 1), ((1, 0), 1), ((0, 0), 1)]
>>> path.cost
3.0
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib2c.library.mapping.quadtree import Leaf, Quadtree
from ib2c.library.navigation.astar import graph_astar


@dataclass(frozen=True)
class LeafGraph:
    """The free leaves of a quadtree as a graph.

    Attributes:
        leaves: the free leaves; graph node k is leaves[k].
        centres: (x, y) of every free leaf's centre [tile edges], k × 2.
        clearance: O(C), distance from each centre to the nearest black leaf [tile edges]
            (inf without black leaves).
        neighbours: node → the nodes sharing an edge segment with it, ascending.
        owner: tile (row, column) → its node, or −1 for a black tile.
    """

    leaves: list[Leaf]
    centres: np.ndarray
    clearance: np.ndarray
    neighbours: dict[int, list[int]]
    owner: np.ndarray


@dataclass(frozen=True)
class QuadtreePath:
    """Result of planning on the quadtree.

    Attributes:
        leaves: the free leaves from the start's to the goal's.
        centres: their centres (x, y) [tile edges], the path's way points.
        cost: g of the goal leaf, distances plus clearance penalties [tile edges].
    """

    leaves: list[Leaf]
    centres: np.ndarray
    cost: float


def leaf_graph(tree: Quadtree) -> LeafGraph:
    """Build the graph of free leaves with their clearance.

    Args:
        tree: a 2-D quadtree with 0 for free tiles and non-zero for obstacles.

    Returns:
        the leaf graph.

    >>> graph = leaf_graph(Quadtree(np.array([[0, 0], [0, 1]])))
    >>> graph.neighbours, graph.clearance.tolist()
    ({0: [1, 2], 1: [0], 2: [0]}, [0.707..., 0.5, 0.5])
    """
    if tree.dimension != 2:
        raise ValueError("planning needs a 2-D quadtree")
    free = [leaf for leaf in tree.leaves if leaf.value == 0]
    black = [leaf for leaf in tree.leaves if leaf.value != 0]
    owner = np.full((tree.edge, tree.edge), -1, dtype=np.int64)
    for index, leaf in enumerate(free):
        row, col = leaf.corner
        owner[row:row + leaf.size, col:col + leaf.size] = index
    pairs = np.concatenate([
        np.stack([owner[:, :-1].ravel(), owner[:, 1:].ravel()], axis=1),
        np.stack([owner[:-1, :].ravel(), owner[1:, :].ravel()], axis=1)])
    pairs = pairs[(pairs[:, 0] != pairs[:, 1]) & (pairs >= 0).all(axis=1)]
    pairs = np.unique(np.concatenate([pairs, pairs[:, ::-1]]), axis=0)
    neighbours: dict[int, list[int]] = {k: [] for k in range(len(free))}
    for a, b in pairs.tolist():
        neighbours[a].append(b)
    centres = np.array([(leaf.corner[1] + leaf.size / 2, leaf.corner[0] + leaf.size / 2)
                        for leaf in free], dtype=float).reshape(-1, 2)
    return LeafGraph(free, centres, _clearance(centres, black), neighbours, owner)


def _clearance(centres: np.ndarray, black: list[Leaf]) -> np.ndarray:
    """Distance from every centre to the nearest point of any black square."""
    if not black:
        return np.full(len(centres), np.inf)
    low = np.array([(leaf.corner[1], leaf.corner[0]) for leaf in black], dtype=float)
    high = low + np.array([leaf.size for leaf in black], dtype=float)[:, None]
    outside = np.maximum(np.maximum(low[None] - centres[:, None], centres[:, None] - high[None]),
                         0.0)
    return np.hypot(outside[..., 0], outside[..., 1]).min(axis=1)


def quadtree_path(tree: Quadtree, start: tuple[int, int], goal: tuple[int, int],
                  alpha: float = 0.0, goal_point: tuple[float, float] | None = None,
                  graph: LeafGraph | None = None) -> QuadtreePath | None:
    """Plan over the free leaves with the cost of eq. 7.17.

    Args:
        tree: a 2-D quadtree, 0 free.
        start: (row, column) of the start tile.
        goal: (row, column) of the goal tile.
        alpha: α, weight of the clearance penalty [1].
        goal_point: (x, y) the heuristic aims at [tile edges]; the goal tile's centre if None.
        graph: a `leaf_graph` of the tree to reuse across queries.

    Returns:
        the leaves, their centres and the cost; None if a tile is blocked or no path exists.

    >>> quadtree_path(Quadtree(np.array([[0, 1], [1, 0]])), (0, 0), (1, 1)) is None
    True
    """
    graph = graph if graph is not None else leaf_graph(tree)
    first, last = int(graph.owner[start]), int(graph.owner[goal])
    if first < 0 or last < 0:
        return None
    aim = np.array(goal_point if goal_point is not None else (goal[1] + 0.5, goal[0] + 0.5))
    finite = np.isfinite(graph.clearance)
    penalty = np.zeros(len(graph.leaves))
    if finite.any():
        penalty = alpha * (graph.clearance[finite].max() - np.where(finite, graph.clearance, 0))
    centres = graph.centres
    adjacency = {
        node: [(other, float(np.hypot(*(centres[other] - centres[node]))) + penalty[other])
               for other in others]
        for node, others in graph.neighbours.items()}
    estimate = np.hypot(*(centres - aim).T)
    found = graph_astar(adjacency, first, last, estimate)
    if found is None:
        return None
    nodes = [int(n) for n in found.nodes]  # type: ignore[call-overload]
    return QuadtreePath([graph.leaves[n] for n in nodes], centres[nodes], found.cost)
