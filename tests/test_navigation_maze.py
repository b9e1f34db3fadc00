"""String of Ariadne (Algorithm 7.1) and back tracking (Algorithm 7.2 as DFS, erratum)."""

from __future__ import annotations

from itertools import pairwise

import networkx as nx
import pytest

from ib2c.library.navigation.maze import Marker, ariadne, backtrack

CATALOGUE = {"a": [("b", 2.0), ("e", 3.0)], "b": [("a", 2.0), ("c", 1.0), ("d", 4.0)],
             "c": [("b", 1.0)], "d": [("b", 4.0), ("e", 2.0), ("g", 5.0)],
             "e": [("a", 3.0), ("d", 2.0)], "g": [("d", 5.0)]}


def test_catalogue_backtracking():
    result = backtrack(CATALOGUE, "a", "g")
    assert result.path == ["a", "b", "d", "g"]
    assert result.length == sum(dict(CATALOGUE[a])[b] for a, b in zip("abd", "bdg", strict=True))
    assert result.moves == ["a", "b", "c", "b", "d", "e", "a", "e", "d", "g"]
    assert result.markers["c", "b"] is Marker.OCCUPIED  # dead end
    assert result.markers["e", "a"] is Marker.OCCUPIED  # the cycle closed at a
    assert result.markers["d", "g"] is Marker.VISITED


def test_chain_and_unreachable_goal():
    chain = {"a": [("b", 1.0)], "b": [("a", 1.0), ("c", 1.0)], "c": [("b", 1.0)]}
    result = backtrack(chain, "a", "c")
    assert result.path == ["a", "b", "c"] and result.length == 2.0
    lost = backtrack({"a": [("b", 1.0)], "b": [("a", 1.0)], "z": []}, "a", "z")
    assert lost.path is None and lost.length is None and lost.moves == ["a", "b", "a"]


def random_tree(seed: int, size: int) -> nx.Graph:
    return nx.random_labeled_tree(size, seed=seed) if hasattr(nx, "random_labeled_tree") \
        else nx.random_tree(size, seed=seed)


@pytest.mark.parametrize("seed", range(8))
def test_backtracking_moves_are_edges_and_path_is_simple(seed):
    graph = nx.connected_watts_strogatz_graph(25, 4, 0.3, seed=seed)
    adjacency = {n: [(m, float(1 + (n * m) % 5)) for m in sorted(graph[n])] for n in graph}
    result = backtrack(adjacency, 0, 24)
    assert result.path[0] == 0 and result.path[-1] == 24
    assert len(set(result.path)) == len(result.path)
    assert all(graph.has_edge(a, b) for a, b in pairwise(result.moves))
    assert result.length == pytest.approx(
        sum(dict(adjacency[a])[b] for a, b in pairwise(result.path)))


@pytest.mark.parametrize("seed", range(10))
def test_ariadne_on_tree_mazes(seed):
    tree = random_tree(seed, 30)
    adjacency = {n: sorted(tree[n]) for n in tree}
    for goal in (29, 13):
        result = ariadne(adjacency, 0, goal)
        assert result.string == nx.shortest_path(tree, 0, goal)  # the only simple path
        assert result.moves[0] == result.moves[-1] == 0
        assert all(tree.has_edge(a, b) for a, b in pairwise(result.moves))


def test_ariadne_takes_the_rightmost_exit_first():
    # at b, arriving from a, the exits after a in counter-clockwise order are c (right), d
    maze = {"a": ["b"], "b": ["a", "c", "d"], "c": ["b"], "d": ["b"]}
    assert ariadne(maze, "a", "c").moves == ["a", "b", "c", "b", "a"]
    assert ariadne(maze, "a", "d").moves == ["a", "b", "c", "b", "d", "b", "a"]


def test_ariadne_unreachable_goal_and_cycles():
    tree = random_tree(3, 12)
    result = ariadne({n: sorted(tree[n]) for n in tree} | {"z": []}, 0, "z")
    assert result.string is None and result.moves[-1] == 0
    ring = nx.cycle_graph(6)
    ring.add_edge(0, 3)
    found = ariadne({n: sorted(ring[n]) for n in ring}, 0, 4)
    assert found.string[0] == 0 and found.string[-1] == 4
    assert len(set(found.string)) == len(found.string)
