"""navigation.grid_planner: its pieces, C++ against Python on grids with ties, the C++ wavefront."""

from __future__ import annotations

import math
import subprocess
import sys
from collections import deque
from pathlib import Path

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.navigation.grid_plans import (
    METHOD_ASTAR,
    METHOD_WAVEFRONT,
    blocked_cells,
    grid_cell,
    path_waypoints,
    plan_cells,
)
from ib2c.library.navigation.grown_obstacles import dilate_grid
from ib2c.library.navigation.skills_planning import GridPlannerSkill
from ib2c.library.navigation.wavefront import flood
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.skill_vectors import run_cpp, run_python

VECTORS = Path(__file__).parent / "vectors"
SIGNATURE = registry.signature("navigation.grid_planner")


def outputs(capacity: int) -> list:
    return [0.0] * 6 + [np.zeros(capacity), np.zeros(capacity)] + [0.0] * 4


def test_vectors_are_up_to_date():
    result = subprocess.run([sys.executable, str(VECTORS / "make_planning_skill_vectors.py"),
                             "--check"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_unknown_cells_are_free_or_blocked_by_the_param():
    grid = np.array([[0.5, math.nan, 0.64, 0.66, 0.49]])
    free = blocked_cells(grid, 0.65, False, 0.0, 1.0, (0, 4), np.zeros((1, 5), bool))
    blocked = blocked_cells(grid, 0.65, True, 0.0, 1.0, (0, 4), np.zeros((1, 5), bool))
    assert free.tolist() == [[False, False, False, True, False]]
    assert blocked.tolist() == [[True, True, False, True, False]]


def test_obstacles_grow_by_the_radius_and_the_robots_footprint_stays_free():
    rng = np.random.default_rng(3)
    grid = np.where(rng.uniform(size=(9, 13)) < 0.1, 0.9, 0.2)
    robot = (4, 6)
    grid[4, 7] = 0.9  # an obstacle next to the robot grows over it
    grown = blocked_cells(grid, 0.65, False, 0.23, 0.1, robot, np.zeros((9, 13), bool))
    expected = dilate_grid(grid > 0.65, 0.23, 0.1)
    assert expected[robot] and not grown[robot]
    rows, columns = np.indices(grid.shape)
    body = np.hypot(rows - robot[0], columns - robot[1]) * 0.1 <= 0.23
    expected[body & (grid <= 0.65)] = False  # the cells it stands on, but not the obstacle
    assert grown[4, 7] and expected[4, 7]
    assert np.array_equal(grown, expected)


def test_waypoints_keep_the_spacing_and_end_at_the_goal():
    cells = [(0, c) for c in range(11)]  # ten orthogonal steps of 0.2 m
    xs, ys = np.full(8, math.nan), np.full(8, math.nan)
    count, steps = path_waypoints(cells, (0.0, 0.0, 0.2), 0.5, (2.13, 0.07), xs, ys)
    # every third cell (0.6 m ≥ 0.5 m of path), the last cell replaced by the goal itself
    centres = [0.2 * (c + 0.5) for c in (3, 6, 9)]
    assert count == 4 and steps == 10.0
    assert xs[:count] == pytest.approx(centres + [2.13]) and ys[:count] == pytest.approx(
        [0.1, 0.1, 0.1, 0.07])


def test_a_full_capacity_leaves_the_goal_out():
    cells = [(0, c) for c in range(11)]
    xs, ys = np.zeros(2), np.zeros(2)
    count, _ = path_waypoints(cells, (0.0, 0.0, 0.2), 0.5, (2.13, 0.07), xs, ys)
    assert count == 2 and xs.tolist() == pytest.approx([0.7, 1.3])


def test_cells_off_the_grid_or_not_finite_are_none():
    placement, shape = (-1.0, 2.0, 0.5), (4, 6)
    assert grid_cell(-0.99, 2.01, placement, shape) == (0, 0)
    assert grid_cell(1.99, 3.99, placement, shape) == (3, 5)
    for x, y in ((2.01, 3.0), (0.0, 1.99), (math.nan, 3.0), (0.0, math.inf), (1e300, 3.0)):
        assert grid_cell(x, y, placement, shape) is None


def test_both_methods_go_around_a_wall():
    blocked = np.zeros((7, 9), dtype=bool)
    blocked[0:6, 4] = True
    for method in (METHOD_ASTAR, METHOD_WAVEFRONT):
        cells = plan_cells(blocked, (0, 0), (0, 8), method)
        assert cells is not None and cells[0] == (0, 0) and cells[-1] == (0, 8)
        assert (6, 4) in cells and not any(blocked[c] for c in cells)
        assert all(max(abs(a[0] - b[0]), abs(a[1] - b[1])) == 1
                   for a, b in zip(cells, cells[1:], strict=False))


def test_the_plan_is_tracked_between_plans_and_redone_when_the_goal_moves():
    grid = np.full(40, 0.1)  # 10 × 4 cells of 0.5 m
    params = {"columns": 10, "rows": 4, "waypoints": 8, "resolution": 0.5, "robot_radius": 0.0,
              "waypoint_spacing": 1.0, "waypoint_reach": 0.3, "replan_every": 100.0}
    module = GridPlannerSkill(params)
    out = outputs(8)
    module.step([grid, 0.25, 0.25, 0.0, 4.6, 0.3], 0.1, out)
    assert out[5] == 1.0 and out[4] == pytest.approx(4.5)
    first = out[6].copy()
    assert first[0] == pytest.approx(1.25) and out[0] == pytest.approx(1.0)
    assert module.plan_points()[0].tolist() == [0.25, 0.25]
    # driving along: the waypoints within reach are passed, the plan stays
    module.step([grid, 1.1, 0.3, 0.0, 4.6, 0.3], 0.1, out)
    assert np.array_equal(out[6], first, equal_nan=True)
    assert out[0] == pytest.approx(math.hypot(2.25 - 1.1, 0.05))
    assert out[2] == pytest.approx(math.hypot(3.25 - 1.1, 0.05))
    # waypoint by waypoint to the goal, which stays the next one, and the one after it
    for x, next_x in ((2.2, 3.25), (3.3, 4.25), (4.2, 4.6), (4.5, 4.6)):
        module.step([grid, x, 0.3, 0.0, 4.6, 0.3], 0.1, out)
        assert out[0] == pytest.approx(math.hypot(next_x - x, 0.3 - 0.25 if next_x < 4.6 else 0))
    assert out[0] == pytest.approx(0.1) and out[2] == pytest.approx(0.1)
    # a new goal is planned at once from where the robot stands
    module.step([grid, 4.5, 0.3, 0.0, 0.3, 1.8], 0.1, out)
    assert module.plan_points()[0].tolist() == [4.5, 0.3] and out[7][0] < 1.8
    module.reset()
    assert module.plan_points().shape == (0, 2)


def test_a_failed_plan_drops_the_kept_one():
    grid = np.full(12, 0.1)
    module = GridPlannerSkill({"columns": 4, "rows": 3, "waypoints": 4, "resolution": 1.0,
                               "robot_radius": 0.0, "replan_every": 1.0})
    out = outputs(4)
    module.step([grid, 0.5, 0.5, 0.0, 3.5, 2.5], 0.1, out)
    assert out[5] == 1.0
    grid[11] = 0.9  # the goal's cell becomes an obstacle
    module.step([grid, 0.5, 0.5, 0.0, 3.5, 2.5], 0.1, out)
    assert out[5] == 0.0 and all(math.isnan(v) for v in out[:5])
    assert np.isnan(out[6]).all() and module.plan_points().shape == (0, 2)


def _open_case(method: float, seed: int) -> dict:
    """An open grid (ties between shortest paths everywhere) with a few obstacles."""
    rng = np.random.default_rng(seed)
    columns, rows = 31, 23
    grid = np.where(rng.uniform(size=columns * rows) < 0.03, 0.9, 0.15)
    grid[rng.uniform(size=grid.size) < 0.02] = 0.5
    cells = grid.reshape(rows, columns)
    cells[18:23, 25:30] = cells[18:23, 4:9] = 0.15  # room about both goals
    steps = [{"inputs": {"occupancy": grid.tolist(), "x": 0.21 + 0.07 * t, "y": 0.33 + 0.05 * t,
                         "theta": 0.4 - 0.1 * t, "goal_x": 2.77 if t < 5 else 0.61,
                         "goal_y": 2.04}} for t in range(9)]
    return {"name": f"open {method} {seed}", "sizes": {"columns": columns, "rows": rows,
                                                       "waypoints": 20},
            "params": {"columns": columns, "rows": rows, "resolution": 0.1, "origin_x": -0.02,
                       "origin_y": 0.01, "method": method, "robot_radius": 0.11,
                       "waypoint_spacing": 0.27, "waypoint_reach": 0.12, "replan_every": 3.0,
                       "unknown_blocked": float(seed % 2)},
            "dt": 0.1, "steps": steps}


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("method", [0.0, 1.0])
def test_cpp_plans_the_same_paths_on_open_grids(method):
    for seed in (1, 2):
        case = _open_case(method, seed)
        python = np.array(run_python(SIGNATURE, case))
        cpp = np.array(run_cpp(SIGNATURE, case))
        assert python[:, 5].sum() >= 5, "the open grid should mostly be passable"
        assert np.array_equal(python, cpp, equal_nan=True)


FLOOD_PROGRAM = r"""
#include <cstdio>
#include <vector>
#include <ib2c/skills/wavefront.hpp>

int main() {
  double head[5];
  for (double& value : head)
    if (std::scanf("%lf", &value) != 1) return 1;
  const int rows = static_cast<int>(head[0]), cols = static_cast<int>(head[1]);
  const int sr = static_cast<int>(head[2]), sc = static_cast<int>(head[3]);
  const int hood = static_cast<int>(head[4]);
  std::vector<unsigned char> grid(static_cast<std::size_t>(rows) * cols);
  for (auto& cell : grid) {
    double value = 0;
    if (std::scanf("%lf", &value) != 1) return 1;
    cell = static_cast<unsigned char>(value);
  }
  ib2c::skills::GridWavefront wave(rows, cols);
  wave.flood(grid.data(), {0, 0}, 4);  // a second flood must not depend on the first
  wave.flood(grid.data(), {sr, sc}, hood);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) std::printf("%d ", wave.number(r, c));
  std::printf("\n");
  return 0;
}
"""


def _bfs_numbers(blocked: np.ndarray, seed: tuple[int, int], neighbourhood: int) -> np.ndarray:
    """Step counts + 1 by a queue: −1 obstacle, 0 unreached."""
    steps = [(0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1)]
    numbers = np.where(blocked, -1, 0)
    numbers[seed] = 1
    queue = deque([seed])
    rows, cols = blocked.shape
    while queue:
        r, c = queue.popleft()
        for dr, dc in steps[:neighbourhood]:
            nr, nc = r + dr, c + dc
            if not (0 <= nr < rows and 0 <= nc < cols) or numbers[nr, nc] != 0:
                continue
            if dr and dc and blocked[r, nc] and blocked[nr, c]:
                continue
            numbers[nr, nc] = numbers[r, c] + 1
            queue.append((nr, nc))
    return numbers


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("neighbourhood", [4, 8])
def test_cpp_wavefront_numbers_every_reachable_cell(neighbourhood):
    # the printed Algorithm 7.7 pops the empty stack first and numbers nothing but the seed
    exe = compile_cpp(FLOOD_PROGRAM)
    rng = np.random.default_rng(neighbourhood)
    blocked = rng.uniform(size=(17, 26)) < 0.3
    blocked[8, 11] = False
    numbers = run_numbers(exe, [[17, 26, 8, 11, neighbourhood]
                                + blocked.astype(int).ravel().tolist()])[0]
    cpp = np.array(numbers, dtype=int).reshape(17, 26)
    assert (cpp > 1).sum() > 50
    assert np.array_equal(cpp, _bfs_numbers(blocked, (8, 11), neighbourhood))
    assert np.array_equal(cpp, flood(blocked, (8, 11), neighbourhood))


def test_a_radius_beyond_the_grid_stays_cheap_and_its_footprint_covers_the_grid():
    grid = np.full((6, 8), 0.2)
    grid[5, 7] = 0.9
    grown = blocked_cells(grid, 0.65, False, 10.0, 0.001, (0, 0), np.zeros((6, 8), bool))
    # the dilation alone blocks every cell; the robot stands on all but the obstacle
    assert dilate_grid(grid > 0.65, min(10.0, math.hypot(6, 8) * 0.001), 0.001).all()
    assert grown.sum() == 1 and grown[5, 7]
