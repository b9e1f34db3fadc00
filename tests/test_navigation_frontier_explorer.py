"""The frontier explorer: its vectors, its rules on made-up maps, Python against C++ on a large one.

The expectations come from the maps' construction (where the unknown part begins, which cells a
wall's clearance covers), not from the skill.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.navigation.frontiers import (
    classify,
    first_frontier,
    flood_order,
    unknown_cells,
)
from ib2c.library.navigation.skills_exploration import FrontierExplorerSkill
from tests.cpp_support import have_compiler
from tests.skill_vectors import compare, run_cpp

VECTORS = Path(__file__).parent / "vectors"
SIGNATURE = registry.signature("navigation.frontier_explorer")


def test_vectors_are_up_to_date():
    result = subprocess.run([sys.executable, str(VECTORS / "make_exploration_skill_vectors.py"),
                             "--check"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def corridor(length: int, known: int) -> np.ndarray:
    """A corridor 5 cells wide between walls, `known` columns observed free, the rest unknown."""
    grid = np.full((7, length), 0.5)
    grid[1:6, :known] = 0.3
    grid[[0, 6], :known] = 0.9
    return grid


def test_the_nearest_frontier_is_where_the_unknown_begins():
    grid = corridor(20, 8)
    free, clear = classify(grid, 0.45, 0.65, 0.0, 1.0)
    found = first_frontier(unknown_cells(grid, 0.45, 0.65), clear,
                           flood_order(free, clear, (3, 1)), 3, [], 1.0, 1.0, (0.0, 0.0))
    assert found is not None and found[1] == 7  # the last known column


def test_a_clearance_keeps_the_frontier_off_the_walls():
    grid = corridor(20, 8)
    free, clear = classify(grid, 0.45, 0.65, 1.5, 1.0)  # rows 1 and 5 lie within 1.5 of a wall
    assert not clear[[1, 5], :8].any() and clear[2:5, :8].all()
    found = first_frontier(unknown_cells(grid, 0.45, 0.65), clear,
                           flood_order(free, clear, (1, 1)), 3, [], 1.0, 1.0, (0.0, 0.0))
    assert found is not None and 2 <= found[0] <= 4 and found[1] == 7


def test_the_flood_leaves_a_walls_clearance_but_does_not_enter_it():
    # a wall along row 2 with a gap one cell wide at column 4: the gap lies within the
    # clearance of the wall's ends, so a robot in the open does not plan through it
    grid = np.full((5, 9), 0.3)
    grid[2, :] = 0.9
    grid[2, 4] = 0.3
    free, clear = classify(grid, 0.45, 0.65, 1.0, 1.0)
    assert not clear[2, 4] and clear[0, 4] and clear[4, 4]
    assert (0, 4) not in {tuple(cell) for cell in flood_order(free, clear, (4, 4)).tolist()}
    from_gap = {tuple(cell) for cell in flood_order(free, clear, (2, 4)).tolist()}
    # standing in the gap it gets out either way
    assert (0, 4) in from_gap and (4, 4) in from_gap


def test_reaching_the_point_marks_it_and_the_end_is_reported():
    grid = corridor(12, 12)
    grid[1:6, 11] = 0.5         # only the last column unknown
    columns, rows = grid.shape[1], grid.shape[0]
    module = FrontierExplorerSkill({"columns": columns, "rows": rows, "points": 4,
                                    "resolution": 1.0, "clearance": 0.0, "reach": 0.5,
                                    "visited_radius": 3.0, "patience": 2})
    out = [0.0] * 5
    module.step([grid.ravel(), 1.5, 3.5], 1.0, out)
    assert out[:3] == [10.5, 3.5, 1.0]
    for _ in range(3):          # reached: the whole frontier lies within 3 of the mark
        module.step([grid.ravel(), 10.4, 3.4], 1.0, out)
    assert math.isnan(out[0]) and out[2:] == [0.0, 1.0, 1.0]


@pytest.mark.parametrize("give_up", [0, 4])
def test_a_point_the_robot_gets_no_nearer_to_is_given_up(give_up):
    """A robot held back (it stands) pursues one point; give_up choices after the first it is
    marked, and the next one lies beyond visited_radius; give_up 0 keeps the first for ever."""
    grid = corridor(20, 8)
    module = FrontierExplorerSkill({"columns": 20, "rows": 7, "points": 8, "resolution": 1.0,
                                    "clearance": 0.0, "robot_radius": 0.0, "reach": 0.5,
                                    "visited_radius": 1.5, "give_up": give_up})
    out = [0.0] * 5
    goals = []
    for _ in range(12):
        module.step([grid.ravel(), 1.5, 3.5], 1.0, out)
        goals.append((out[0], out[1]))
    first = goals[0]
    if not give_up:
        assert set(goals) == {first}
        return
    assert goals[:give_up] == [first] * give_up
    moved = goals[give_up]
    assert math.hypot(moved[0] - first[0], moved[1] - first[1]) > 1.5
    assert out[4] == 0.0         # given up, not visited


def test_getting_nearer_keeps_the_point():
    grid = corridor(20, 8)
    module = FrontierExplorerSkill({"columns": 20, "rows": 7, "points": 8, "resolution": 1.0,
                                    "clearance": 0.0, "robot_radius": 0.0, "reach": 0.5,
                                    "visited_radius": 1.5, "give_up": 2})
    out = [0.0] * 5
    goals = set()
    for step in range(6):       # 1.2 cells nearer every choice
        module.step([grid.ravel(), 0.5 + 1.2 * step, 3.5], 1.0, out)
        goals.add((out[0], out[1]))
    assert len(goals) == 1


def random_map(rows: int, columns: int, seed: int) -> np.ndarray:
    """Rooms of random boxes, a random unknown part and noise in the probabilities."""
    generator = np.random.default_rng(seed)
    grid = generator.uniform(0.05, 0.44, (rows, columns))
    for _ in range(12):
        r, c = generator.integers(0, rows - 4), generator.integers(0, columns - 6)
        grid[r:r + generator.integers(1, 4), c:c + generator.integers(1, 6)] = \
            generator.uniform(0.66, 0.99)
    grid[:, int(columns * 0.7):] = 0.5
    grid[generator.uniform(size=grid.shape) < 0.05] = 0.5
    return grid


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_python_and_cpp_choose_alike_on_a_large_map():
    rows, columns = 40, 60
    params = {"origin_x": -0.3, "origin_y": 0.2, "resolution": 0.1, "clearance": 0.25,
              "visited_radius": 0.6, "reach": 0.4, "choose_every": 2.0, "patience": 2.0,
              "min_unknown": 3.0, "free_threshold": 0.45, "occupied_threshold": 0.65}
    module = FrontierExplorerSkill({**params, "columns": columns, "rows": rows, "points": 3})
    steps = []
    position = (0.5, 1.5)
    for n in range(16):
        grid = random_map(rows, columns, n // 4)
        out = [0.0] * 5
        module.step([grid.ravel(), *position], 0.5, out)
        steps.append({"inputs": {"occupancy": grid.ravel().tolist(), "x": position[0],
                                 "y": position[1]},
                      "outputs": dict(zip(("goal_x", "goal_y", "found", "explored", "visited"),
                                          out, strict=True))})
        if not math.isnan(out[0]):  # drive half way to the point, or onto it every third step
            share = 1.0 if n % 3 == 2 else 0.5
            position = (position[0] + share * (out[0] - position[0]),
                        position[1] + share * (out[1] - position[1]))
    assert sum(s["outputs"]["visited"] > 0 for s in steps) > 0
    case = {"name": "random maps", "params": params,
            "sizes": {"columns": columns, "rows": rows, "points": 3}, "dt": 0.5,
            "steps": [{"inputs": s["inputs"],
                       "outputs": {k: (None if isinstance(v, float) and math.isnan(v) else v)
                                   for k, v in s["outputs"].items()}} for s in steps]}
    compare(SIGNATURE, case, run_cpp(SIGNATURE, case), "c++")
