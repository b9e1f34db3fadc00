"""Generate the shared vectors of the global planners in `tests/vectors/navigation/`.

One file per computation: `astar.grid`, `astar.graph`, `wavefront.flood`, `maze.backtrack`
and `quadtree.plan`. This script imports nothing from `ib2c`, and every expected value takes
another route than the library does:

- grid and graph A*: the cost of a cheapest path by a plain Dijkstra (a binary heap of
  (distance, node), no heuristic) over an explicit edge list; grid edges are built cell by
  cell with the documented corner rule (a diagonal step is refused when both orthogonal cells
  beside it are blocked); the grids are seeded random obstacle fields, some with a blocked or
  walled-off goal (expected null);
- wavefront: step counts by a breadth-first search with a queue (the library floods whole
  wave fronts with numpy), stored as the book's numbers (steps + 1, −1 obstacle, 0 unreached);
- back tracking: the catalogue maze (C3) with its printed answer, and random tree mazes
  whose only simple path is found by walking parent pointers of a BFS tree;
- quadtree: the quadtree is rebuilt here by recursion on nested lists, neighbours are found
  by testing every pair of free leaves for a shared edge segment, clearance by clamping the
  centre into every black square, and the cost of eq. 7.17 (penalty accumulated along the
  path) by Dijkstra on that graph; the catalogue case (C12) is checked against its printed
  costs 9.9057 and 12.4057.

Tolerances: 1e-9 for costs; numbers and paths are exact.

Run: `.venv/bin/python tests/vectors/make_navigation_vectors.py` (`--check` only compares).
"""

from __future__ import annotations

import heapq
import json
import math
import random
import sys
from collections import deque
from itertools import pairwise
from pathlib import Path

from freshness import is_fresh  # beside this script

HERE = Path(__file__).resolve().parent / "navigation"


def dijkstra(edges: dict, source, target) -> float | None:
    """Cheapest price source → target over {node: [(neighbour, price), …]}."""
    best = {source: 0.0}
    heap = [(0.0, 0, source)]
    order = 1
    while heap:
        distance, _, node = heapq.heappop(heap)
        if node == target:
            return distance
        if distance > best[node]:
            continue
        for neighbour, price in edges.get(node, ()):
            candidate = distance + price
            if candidate < best.get(neighbour, math.inf):
                best[neighbour] = candidate
                heapq.heappush(heap, (candidate, order, neighbour))
                order += 1
    return None


# ---------------------------------------------------------------- grid and graph A* (C1)
def random_grid(rng: random.Random, rows: int, cols: int, density: float) -> list[list[int]]:
    return [[int(rng.random() < density) for _ in range(cols)] for _ in range(rows)]


def grid_edges(grid: list[list[int]]) -> dict:
    rows, cols = len(grid), len(grid[0])
    edges: dict = {}
    for r in range(rows):
        for c in range(cols):
            if grid[r][c]:
                continue
            out = edges.setdefault((r, c), [])
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    rr, cc = r + dr, c + dc
                    if (dr, dc) == (0, 0) or not (0 <= rr < rows and 0 <= cc < cols):
                        continue
                    if grid[rr][cc] or (dr and dc and grid[r][cc] and grid[rr][c]):
                        continue
                    out.append(((rr, cc), math.sqrt(2.0) if dr and dc else 1.0))
    return edges


def grid_cases() -> list[dict]:
    rng = random.Random(20260)
    cases = []
    shapes = [(6, 6, 0.2), (12, 20, 0.3), (25, 25, 0.35), (40, 31, 0.25), (9, 50, 0.3),
              (30, 30, 0.45), (64, 64, 0.3), (1, 8, 0.0), (17, 3, 0.2)]
    for rows, cols, density in shapes:
        for _ in range(3):
            grid = random_grid(rng, rows, cols, density)
            start = (rng.randrange(rows), rng.randrange(cols))
            goal = (rng.randrange(rows), rng.randrange(cols))
            grid[start[0]][start[1]] = 0
            if rng.random() < 0.85:
                grid[goal[0]][goal[1]] = 0
            cost = None if grid[goal[0]][goal[1]] else dijkstra(grid_edges(grid), start, goal)
            cases.append({"grid": ["".join(map(str, row)) for row in grid],
                          "start": list(start), "goal": list(goal), "cost": cost})
    # the pair of obstacles touching at a corner: no squeezing through
    cases.append({"grid": ["01", "10"], "start": [0, 0], "goal": [1, 1], "cost": None})
    return cases


def graph_cases() -> list[dict]:
    rng = random.Random(7117)
    cases = []
    for size in (5, 12, 30, 60):
        points = [(rng.uniform(0, 10), rng.uniform(0, 10)) for _ in range(size)]
        edges = []
        for a in range(size):
            for b in rng.sample(range(size), min(3, size)):
                if a != b:
                    price = math.dist(points[a], points[b]) * rng.uniform(1.0, 1.5)
                    edges.append([a, b, price])
        table: dict = {}
        for a, b, price in edges:
            table.setdefault(a, []).append((b, price))
        goal = size - 1
        cases.append({"nodes": size, "edges": edges, "start": 0, "goal": goal,
                      "heuristic": [math.dist(p, points[goal]) for p in points],
                      "cost": dijkstra(table, 0, goal)})
    return cases


# ---------------------------------------------------------------- wavefront (C11)
def bfs_numbers(grid: list[list[int]], seed, neighbourhood: int) -> list[list[int]]:
    rows, cols = len(grid), len(grid[0])
    steps = [(0, 1), (1, 0), (0, -1), (-1, 0)]
    if neighbourhood == 8:
        steps += [(1, 1), (1, -1), (-1, -1), (-1, 1)]
    numbers = [[-1 if grid[r][c] else 0 for c in range(cols)] for r in range(rows)]
    if grid[seed[0]][seed[1]]:
        return numbers
    numbers[seed[0]][seed[1]] = 1
    queue = deque([seed])
    while queue:
        r, c = queue.popleft()
        for dr, dc in steps:
            rr, cc = r + dr, c + dc
            if not (0 <= rr < rows and 0 <= cc < cols) or numbers[rr][cc] != 0:
                continue
            if dr and dc and grid[r][cc] and grid[rr][c]:
                continue
            numbers[rr][cc] = numbers[r][c] + 1
            queue.append((rr, cc))
    return numbers


def wavefront_cases() -> list[dict]:
    rng = random.Random(77)
    catalogue = [[0, 0, 0, 0, 0, 0], [0, 1, 1, 1, 1, 0], [0, 0, 0, 0, 1, 0],
                 [1, 1, 1, 0, 1, 0], [0, 0, 0, 0, 0, 0]]
    inputs = [(catalogue, (0, 0)), ([[0, 1, 0], [0, 1, 0], [0, 1, 0]], (0, 0))]
    for rows, cols in ((10, 10), (15, 23), (30, 17)):
        grid = random_grid(rng, rows, cols, 0.3)
        seed = (rng.randrange(rows), rng.randrange(cols))
        grid[seed[0]][seed[1]] = 0
        inputs.append((grid, seed))
    cases = []
    for grid, seed in inputs:
        for neighbourhood in (4, 8):
            cases.append({"grid": ["".join(map(str, row)) for row in grid], "seed": list(seed),
                          "neighbourhood": neighbourhood,
                          "numbers": bfs_numbers(grid, seed, neighbourhood)})
    return cases


# ---------------------------------------------------------------- back tracking (C3)
def backtrack_cases() -> list[dict]:
    catalogue = {"a": [["b", 2], ["e", 3]], "b": [["a", 2], ["c", 1], ["d", 4]],
                 "c": [["b", 1]], "d": [["b", 4], ["e", 2], ["g", 5]],
                 "e": [["a", 3], ["d", 2]], "g": [["d", 5]]}
    cases = [{"adjacency": catalogue, "entrance": "a", "goal": "g",
              "path": ["a", "b", "d", "g"], "length": 11.0,
              "moves": ["a", "b", "c", "b", "d", "e", "a", "e", "d", "g"]}]
    rng = random.Random(3)
    for size in (6, 15, 40):
        parent = {0: None}
        adjacency: dict = {"0": []}
        for node in range(1, size):
            up = rng.randrange(node)
            parent[node] = up
            length = rng.randint(1, 9)
            adjacency.setdefault(str(node), []).append([str(up), length])
            adjacency[str(up)].append([str(node), length])
        for edges in adjacency.values():
            rng.shuffle(edges)
        goal = size - 1
        path = [goal]
        while parent[path[-1]] is not None:
            path.append(parent[path[-1]])
        path.reverse()
        lengths = {(a, e[0]): e[1] for a, es in adjacency.items() for e in es}
        cases.append({"adjacency": adjacency, "entrance": "0", "goal": str(goal),
                      "path": [str(n) for n in path],
                      "length": float(sum(lengths[str(a), str(b)] for a, b in pairwise(path))),
                      "moves": None})
    return cases


# ---------------------------------------------------------------- quadtree (C12)
def quad_leaves(grid, row, col, size, out):
    values = {grid[r][c] for r in range(row, row + size) for c in range(col, col + size)}
    if size == 1 or len(values) == 1:
        out.append((row, col, size, grid[row][col]))
        return
    half = size // 2
    for dr, dc in ((0, 0), (0, half), (half, 0), (half, half)):
        quad_leaves(grid, row + dr, col + dc, half, out)


def quadtree_plan(grid, start, goal, alpha, goal_point):
    leaves: list = []
    quad_leaves(grid, 0, 0, len(grid), leaves)
    free = [leaf for leaf in leaves if leaf[3] == 0]
    black = [leaf for leaf in leaves if leaf[3] != 0]

    def centre(leaf):
        return (leaf[1] + leaf[2] / 2, leaf[0] + leaf[2] / 2)

    def clearance(leaf):
        x, y = centre(leaf)
        return min(math.hypot(x - min(max(x, b[1]), b[1] + b[2]),
                              y - min(max(y, b[0]), b[0] + b[2])) for b in black)

    def holds(leaf, cell):
        return leaf[0] <= cell[0] < leaf[0] + leaf[2] and leaf[1] <= cell[1] < leaf[1] + leaf[2]

    def touching(a, b):
        rows = min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0])
        cols = min(a[1] + a[2], b[1] + b[2]) - max(a[1], b[1])
        return (rows > 0 and cols == 0) or (cols > 0 and rows == 0)

    highest = max(clearance(leaf) for leaf in free) if black else 0.0
    penalty = {leaf: alpha * (highest - clearance(leaf)) if black else 0.0 for leaf in free}
    edges = {a: [(b, math.dist(centre(a), centre(b)) + penalty[b]) for b in free
                 if touching(a, b)] for a in free}
    first = next((leaf for leaf in free if holds(leaf, start)), None)
    last = next((leaf for leaf in free if holds(leaf, goal)), None)
    del goal_point  # the heuristic only orders the search; Dijkstra needs none
    if first is None or last is None:
        return None
    return dijkstra(edges, first, last)


def quadtree_cases() -> list[dict]:
    catalogue = [[int(c) for c in row] for row in (
        "00000000", "00000000", "00110000", "00110000",
        "00001000", "00000000", "00000000", "00000001")]
    cases = []
    for alpha, printed in ((0.0, 9.9057), (1.0, 12.4057)):
        cost = quadtree_plan(catalogue, (0, 0), (6, 7), alpha, (7.5, 6.5))
        assert abs(cost - printed) < 1e-4, (cost, printed)
        cases.append({"grid": ["".join(map(str, r)) for r in catalogue], "start": [0, 0],
                      "goal": [6, 7], "alpha": alpha, "goal_point": [7.5, 6.5], "cost": cost})
    rng = random.Random(12)
    for edge, density in ((8, 0.2), (16, 0.15), (32, 0.1), (32, 0.2)):
        grid = random_grid(rng, edge, edge, density)
        grid[0][0] = grid[edge - 1][edge - 1] = 0
        for alpha in (0.0, 0.5, 3.0):
            goal = (edge - 1, edge - 1)
            point = (goal[1] + 0.5, goal[0] + 0.5)
            cases.append({"grid": ["".join(map(str, r)) for r in grid], "start": [0, 0],
                          "goal": list(goal), "alpha": alpha, "goal_point": list(point),
                          "cost": quadtree_plan(grid, (0, 0), goal, alpha, point)})
    return cases


def main() -> int:
    files = {"astar.grid": (grid_cases(), "plain Dijkstra over cell-by-cell edges (corner rule)"),
             "astar.graph": (graph_cases(), "plain Dijkstra, no heuristic"),
             "wavefront.flood": (wavefront_cases(), "breadth-first search with a queue"),
             "maze.backtrack": (backtrack_cases(), "catalogue C3; tree mazes by BFS parents"),
             "quadtree.plan": (quadtree_cases(),
                               "own quadtree, pairwise leaf adjacency, Dijkstra on eq. 7.17")}
    check = "--check" in sys.argv[1:]
    HERE.mkdir(exist_ok=True)
    stale = []
    for name, (cases, source) in files.items():
        text = json.dumps({"name": name, "source": f"make_navigation_vectors.py: {source}",
                           "cases": cases}, indent=1) + "\n"
        path = HERE / f"{name}.json"
        if check:
            if not is_fresh(path, text):
                stale.append(name)
        else:
            path.write_text(text)
    if stale:
        print("stale vectors:", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
