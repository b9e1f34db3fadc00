"""The list-based grid planner against the numpy forms of its library: the same cells and paths.

`navigation.grid_planner` blocks, grows and searches on flat lists (`cell_plans`, `grid_search`);
`grid_plans.blocked_cells` grows with scipy's binary dilation, `astar.grid_astar` frames a numpy
array and `wavefront.wavefront_path` floods in numpy waves. On random grids both must give the
same blocked cells, the same cell paths and the same waypoints.
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from ib2c.library.navigation.cell_plans import block_cells, free_footprint, grow_cells
from ib2c.library.navigation.grid_plans import (
    METHOD_ASTAR,
    METHOD_WAVEFRONT,
    blocked_cells,
    path_waypoints,
    plan_cells,
)
from ib2c.library.navigation.grid_search import framed_astar, framed_wall, framed_wavefront
from ib2c.library.navigation.skills_planning import GridPlannerSkill


def _grid(rng: random.Random, columns: int, rows: int) -> list[float]:
    density = rng.choice([0.02, 0.1, 0.25])
    return [rng.choice([0.9, 0.7, 0.5, math.nan]) if rng.random() < density
            else rng.choice([0.1, 0.3, 0.5]) for _ in range(columns * rows)]


@pytest.mark.parametrize("seed", range(8))
def test_blocked_and_grown_cells_equal_the_numpy_dilation(seed) -> None:
    rng = random.Random(seed)
    columns, rows = rng.randint(1, 40), rng.randint(1, 30)
    probability = _grid(rng, columns, rows)
    for unknown_blocked in (False, True):
        for radius in (0.0, 0.05, 0.24, 0.5, 3.0):
            obstacles, grown = bytearray(columns * rows), bytearray(columns * rows)
            block_cells(probability, 0.65, unknown_blocked, obstacles)
            grow_cells(obstacles, columns, rows, radius, 0.1, grown)
            # the robot's footprint and its cell, as blocked_cells frees them
            free_footprint(grown, obstacles, columns, rows, (0, 0), radius, 0.1)
            grown[0] = 0
            want = blocked_cells(np.array(probability).reshape(rows, columns), 0.65,
                                 unknown_blocked, radius, 0.1, (0, 0),
                                 np.zeros((rows, columns), dtype=bool))
            assert np.array_equal(np.frombuffer(grown, np.uint8).reshape(rows, columns) > 0,
                                  want), (radius, unknown_blocked)


@pytest.mark.parametrize("seed", range(8))
def test_searches_on_lists_find_the_paths_of_the_numpy_planners(seed) -> None:
    rng = random.Random(100 + seed)
    columns, rows = rng.randint(2, 45), rng.randint(2, 35)
    blocked = bytearray(1 if rng.random() < rng.choice([0.1, 0.3, 0.45]) else 0
                        for _ in range(columns * rows))
    width, wall = columns + 2, framed_wall(blocked, columns, rows)
    grid = np.frombuffer(blocked, np.uint8).reshape(rows, columns) > 0
    for _ in range(20):
        start = (rng.randrange(rows), rng.randrange(columns))
        goal = (rng.randrange(rows), rng.randrange(columns))
        if grid[start] or grid[goal]:
            continue
        searched = framed_astar(wall, width, start, goal)
        astar = None if searched is None else [(c // width - 1, c % width - 1)
                                               for c in searched[0]]
        assert astar == plan_cells(grid, start, goal, METHOD_ASTAR)
        waved = framed_wavefront(wall, width, start, goal)
        wave = None if waved is None else [(c // width - 1, c % width - 1) for c in waved]
        assert wave == plan_cells(grid, start, goal, METHOD_WAVEFRONT)


@pytest.mark.parametrize("method", [0.0, 1.0])
def test_the_planner_skill_on_lists_equals_the_numpy_pieces(method) -> None:
    rng = random.Random(int(method) + 7)
    columns, rows, capacity = 30, 20, 12
    params = {"columns": columns, "rows": rows, "waypoints": capacity, "resolution": 0.1,
              "origin_x": -0.3, "origin_y": 0.2, "robot_radius": 0.15, "method": method,
              "waypoint_spacing": 0.35, "replan_every": 1.0, "goal_tolerance": 0.3}
    module = GridPlannerSkill(params)
    out = [0.0] * 6 + [[0.0] * capacity, [0.0] * capacity] + [0.0] * 4
    found = 0
    for _ in range(30):
        probability = _grid(rng, columns, rows)
        pose = (rng.uniform(-0.3, 2.7), rng.uniform(0.2, 2.2))
        goal = (rng.uniform(-0.3, 2.7), rng.uniform(0.2, 2.2))
        module.step([probability, *pose, 0.0, *goal], 0.1, out)
        # the numpy pieces of the planner before it ran on lists
        start = (math.floor((pose[1] - 0.2) / 0.1), math.floor((pose[0] + 0.3) / 0.1))
        target_cell = (math.floor((goal[1] - 0.2) / 0.1), math.floor((goal[0] + 0.3) / 0.1))
        blocked = blocked_cells(np.array(probability).reshape(rows, columns), 0.65, False,
                                0.15, 0.1, start, np.zeros((rows, columns), dtype=bool))
        target = goal
        if blocked[target_cell]:
            free = np.argwhere(~blocked)
            near = [(int((r - target_cell[0]) ** 2 + (c - target_cell[1]) ** 2), (r, c))
                    for r, c in free.tolist()]
            near = [entry for entry in near if entry[0] <= 9]
            if not near:
                assert out[5] == 0.0
                continue
            target_cell = min(near)[1]
            target = (-0.3 + (target_cell[1] + 0.5) * 0.1, 0.2 + (target_cell[0] + 0.5) * 0.1)
        cells = plan_cells(blocked, start, target_cell,
                           METHOD_WAVEFRONT if method else METHOD_ASTAR)
        if cells is None:
            assert out[5] == 0.0 and math.isnan(out[4])
            continue
        xs, ys = np.full(capacity, math.nan), np.full(capacity, math.nan)
        count, steps = path_waypoints(cells, (-0.3, 0.2, 0.1), 0.35, target, xs, ys)
        assert out[5] == 1.0 and out[4] == steps * 0.1
        assert np.array_equal(np.array(out[6]), xs, equal_nan=True)
        assert np.array_equal(np.array(out[7]), ys, equal_nan=True)
        found += 1
    assert found >= 5
