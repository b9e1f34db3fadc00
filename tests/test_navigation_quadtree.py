"""Planning on the quadtree of free leaves (book §7.2.3, eq. 7.17)."""

from __future__ import annotations

import math
from itertools import pairwise

import networkx as nx
import numpy as np
import pytest

from ib2c.library.mapping.quadtree import Quadtree
from ib2c.library.navigation.quadtree_planning import leaf_graph, quadtree_path

CATALOGUE = np.array([[int(c) for c in row] for row in (
    "00000000", "00000000", "00110000", "00110000",
    "00001000", "00000000", "00000000", "00000001")])


def box_distance(point, corner, size) -> float:
    """Distance from a point (x, y) to a square given by its (row, col) corner, by clamping."""
    x = min(max(point[0], corner[1]), corner[1] + size)
    y = min(max(point[1], corner[0]), corner[0] + size)
    return math.hypot(point[0] - x, point[1] - y)


def expected_cost(leaves, alpha, tree) -> float:
    """Eq. 7.17 summed along given leaves, clearance by clamping to every black leaf."""
    black = [leaf for leaf in tree.leaves if leaf.value]
    free = [leaf for leaf in tree.leaves if not leaf.value]

    def centre(leaf):
        return (leaf.corner[1] + leaf.size / 2, leaf.corner[0] + leaf.size / 2)

    def clearance(leaf):
        return min(box_distance(centre(leaf), b.corner, b.size) for b in black)

    highest = max(clearance(leaf) for leaf in free)
    return sum(math.dist(centre(a), centre(b)) + alpha * (highest - clearance(b))
               for a, b in pairwise(leaves))


@pytest.mark.parametrize("alpha", [0.0, 1.0])
def test_catalogue_vector(alpha):
    tree = Quadtree(CATALOGUE)
    path = quadtree_path(tree, (0, 0), (6, 7), alpha=alpha, goal_point=(7.5, 6.5))
    assert [(*leaf.corner, leaf.size) for leaf in path.leaves] == [
        (0, 0, 2), (0, 2, 2), (0, 4, 4), (4, 6, 2), (6, 7, 1)]
    assert path.cost == pytest.approx({0.0: 9.9057, 1.0: 12.4057}[alpha], abs=1e-4)
    assert path.cost == pytest.approx(expected_cost(path.leaves, alpha, tree), abs=1e-12)
    assert leaf_graph(tree).clearance.max() == 2.0  # O_max of the catalogue


def test_neighbours_share_an_edge_segment():
    tree = Quadtree(CATALOGUE)
    graph = leaf_graph(tree)
    for a, others in graph.neighbours.items():
        la = graph.leaves[a]
        for b in range(len(graph.leaves)):
            lb = graph.leaves[b]
            rows = min(la.corner[0] + la.size, lb.corner[0] + lb.size) - max(la.corner[0],
                                                                               lb.corner[0])
            cols = min(la.corner[1] + la.size, lb.corner[1] + lb.size) - max(la.corner[1],
                                                                               lb.corner[1])
            touching = (rows > 0 and cols == 0) or (cols > 0 and rows == 0)
            assert (b in others) == touching


@pytest.mark.parametrize("seed", range(4))
def test_alpha_zero_is_the_shortest_centre_path(seed):
    rng = np.random.default_rng(seed)
    grid = (rng.uniform(size=(16, 16)) < 0.15).astype(int)
    grid[0, 0] = grid[15, 15] = 0
    tree = Quadtree(grid)
    graph = leaf_graph(tree)
    reference = nx.Graph()
    for a, others in graph.neighbours.items():
        for b in others:
            reference.add_edge(a, b, weight=math.dist(graph.centres[a], graph.centres[b]))
    path = quadtree_path(tree, (0, 0), (15, 15), graph=graph)
    first, last = int(graph.owner[0, 0]), int(graph.owner[15, 15])
    if not nx.has_path(reference, first, last):
        assert path is None
        return
    assert path.cost == pytest.approx(nx.dijkstra_path_length(reference, first, last), abs=1e-9)
    with_clearance = quadtree_path(tree, (0, 0), (15, 15), alpha=2.0, graph=graph)
    assert with_clearance.cost == pytest.approx(expected_cost(with_clearance.leaves, 2.0, tree))


def test_blocked_tiles_and_free_maps():
    assert quadtree_path(Quadtree(CATALOGUE), (2, 2), (0, 0)) is None
    empty = quadtree_path(Quadtree(np.zeros((4, 4), dtype=int)), (0, 0), (3, 3), alpha=5.0)
    assert len(empty.leaves) == 1 and empty.cost == 0.0
