"""A* on graphs and grids (book §7.1.1), checked against scipy's Dijkstra."""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from ib2c.library.navigation.astar import (
    DIAGONAL,
    ArrayGraph,
    graph_astar,
    grid_astar,
    octile_distance,
)


def grid_matrix(blocked: np.ndarray) -> csr_matrix:
    """8-connected grid graph with the documented corner rule, written cell by cell."""
    rows, cols = blocked.shape
    sources, targets, prices = [], [], []
    for r in range(rows):
        for c in range(cols):
            if blocked[r, c]:
                continue
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    rr, cc = r + dr, c + dc
                    if (dr, dc) == (0, 0) or not (0 <= rr < rows and 0 <= cc < cols):
                        continue
                    if blocked[rr, cc] or (dr and dc and blocked[r, cc] and blocked[rr, c]):
                        continue
                    sources.append(r * cols + c)
                    targets.append(rr * cols + cc)
                    prices.append(math.hypot(dr, dc))
    return csr_matrix((prices, (sources, targets)), shape=(rows * cols, rows * cols))


def path_cost(cells) -> float:
    return sum(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in pairwise(cells))


def test_switching_between_branches_as_in_fig_7_3():
    # S–2 is cheaper than S–1, 2–3 makes branch 2 dearer than S–1, 1–4 dearer than (S,2,3)
    graph = {"S": [("1", 3.0), ("2", 2.0)], "1": [("4", 3.0)], "2": [("3", 2.0)],
             "3": [("Z", 1.0)], "4": [("Z", 0.5)], "Z": []}
    result = graph_astar(graph, "S", "Z")
    assert result.expanded == ["S", "2", "1", "3", "Z"]
    assert result.nodes == ["S", "2", "3", "Z"] and result.cost == 5.0


def test_goal_is_final_only_when_taken_out():
    # Z is reached first over the dear direct edge; the cheap detour is found before Z is taken
    graph = {"S": [("Z", 10.0), ("A", 1.0)], "A": [("Z", 1.0)], "Z": []}
    assert graph_astar(graph, "S", "Z").nodes == ["S", "A", "Z"]


def test_ties_break_on_h_then_insertion_order():
    # A and B both give f = 2; B has the lower h, so B is developed first
    graph = {"S": [("A", 1.0), ("B", 2.0)], "A": [("Z", 10.0)], "B": [("Z", 10.0)], "Z": []}
    h = {"S": 0.0, "A": 1.0, "B": 0.0, "Z": 0.0}
    assert graph_astar(graph, "S", "Z", h).expanded[:3] == ["S", "B", "A"]
    equal = {"S": [("A", 1.0), ("B", 1.0)], "A": [("Z", 5.0)], "B": [("Z", 5.0)]}
    assert graph_astar(equal, "S", "Z").expanded == ["S", "A", "B", "Z"]


@pytest.mark.parametrize("seed", range(5))
def test_random_graphs_match_dijkstra(seed):
    rng = np.random.default_rng(seed)
    n = 40
    positions = rng.uniform(0, 10, size=(n, 2))
    edges = []
    for a in range(n):
        for b in rng.choice(n, size=4, replace=False):
            if a != b:
                stretch = rng.uniform(1.0, 2.0)
                edges.append((a, int(b), float(np.hypot(*(positions[a] - positions[b])) * stretch)))
    matrix = csr_matrix(([e[2] for e in edges], ([e[0] for e in edges], [e[1] for e in edges])),
                        shape=(n, n))
    distances = dijkstra(matrix, indices=0)
    graph = ArrayGraph.from_edges(n, edges)
    table = {a: [(b, p) for s, b, p in edges if s == a] for a in range(n)}
    for goal in range(n):
        h = np.hypot(*(positions - positions[goal]).T)
        for found in (graph_astar(graph, 0, goal, h), graph_astar(table, 0, goal, h.__getitem__)):
            if math.isinf(distances[goal]):
                assert found is None
                continue
            assert found.cost == pytest.approx(distances[goal], rel=1e-12)
            priced = {(s, b): p for s, b, p in edges}
            assert sum(priced[a, b] for a, b in pairwise(found.nodes)) == \
                pytest.approx(found.cost, rel=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_random_grids_match_dijkstra(seed):
    rng = np.random.default_rng(seed)
    blocked = rng.uniform(size=(14, 17)) < 0.3
    blocked[0, 0] = blocked[-1, -1] = False
    distances = dijkstra(grid_matrix(blocked), indices=0)
    for goal in [(13, 16), (7, 3), (0, 16), (13, 0)]:
        found = grid_astar(blocked, (0, 0), goal)
        expected = distances[goal[0] * 17 + goal[1]]
        if blocked[goal] or math.isinf(expected):
            assert found is None
            continue
        assert found.cost == pytest.approx(expected, abs=1e-9)
        assert path_cost(found.cells) == pytest.approx(found.cost, abs=1e-9)
        assert not any(blocked[c] for c in found.cells)
        assert found.cells[0] == (0, 0) and found.cells[-1] == goal


def test_no_squeezing_between_diagonal_obstacles():
    blocked = np.array([[0, 1], [1, 0]], dtype=bool)
    assert grid_astar(blocked, (0, 0), (1, 1)) is None
    one = np.array([[0, 1], [0, 0]], dtype=bool)
    assert grid_astar(one, (0, 0), (1, 1)).cost == DIAGONAL  # a single corner may be clipped


def test_blocked_goal_and_start_give_none_and_outside_raises():
    blocked = np.zeros((3, 3), dtype=bool)
    blocked[2, 2] = True
    assert grid_astar(blocked, (0, 0), (2, 2)) is None
    assert grid_astar(blocked, (2, 2), (0, 0)) is None
    with pytest.raises(ValueError):
        grid_astar(blocked, (0, 0), (3, 0))


def test_octile_heuristic_is_the_free_grid_distance():
    free = np.zeros((9, 9), dtype=bool)
    distances = dijkstra(grid_matrix(free), indices=0)
    for r in range(9):
        for c in range(9):
            assert octile_distance((0, 0), (r, c)) == pytest.approx(distances[r * 9 + c])


def test_start_equals_goal():
    assert grid_astar(np.zeros((2, 2)), (1, 1), (1, 1)).cells == [(1, 1)]
    assert graph_astar({"a": []}, "a", "a").nodes == ["a"]
