"""The grid planner in the loop: fed by mapping.occupancy_grid, it plans around a scanned wall."""

from __future__ import annotations

import math

import numpy as np

from ib2c.designer.execution.interpreter import Interpreter
from tests.helpers import HEADER, build_text

BEAMS = 180
WALL_X, WALL_TOP = 2.02, 2.2
WALLS = [((0.0, 0.0), (4.0, 0.0)), ((4.0, 0.0), (4.0, 3.0)), ((4.0, 3.0), (0.0, 3.0)),
         ((0.0, 3.0), (0.0, 0.0)), ((WALL_X, 0.0), (WALL_X, WALL_TOP))]
"""A 4 m × 3 m room split by a wall from the floor to 0.8 m below the ceiling."""

NETWORK = HEADER + f"""dt: 0.1
inputs:
  scan: {{unit: m, shape: [{BEAMS}]}}
  x: {{unit: m}}
  y: {{unit: m}}
  theta: {{unit: rad}}
  goal_x: {{unit: m}}
  goal_y: {{unit: m}}
sensing:
  map:
    skill: mapping.occupancy_grid
    inputs: {{ranges: scan, x: x, y: y, theta: theta}}
    params: {{columns: 84, rows: 64, resolution: 0.05, origin_x: -0.1, origin_y: -0.1,
             max_range: 6.0, first_angle: {-math.pi!r}, angle_increment: {2 * math.pi / BEAMS!r}}}
  plan:
    skill: navigation.grid_planner
    inputs: {{occupancy: map.occupancy, x: x, y: y, theta: theta, goal_x: goal_x,
             goal_y: goal_y}}
    params: {{columns: 84, rows: 64, waypoints: 40, resolution: 0.05, origin_x: -0.1,
             origin_y: -0.1, method: METHOD, robot_radius: 0.15, waypoint_spacing: 0.3,
             replan_every: 1}}
outputs:
  found: plan.found
  length: plan.path_length
  distance: plan.distance
  path_x: plan.path_x
  path_y: plan.path_y
"""


def cast(x: float, y: float, angle: float) -> float:
    """Range along a beam to the nearest wall (+inf without one)."""
    dx, dy = math.cos(angle), math.sin(angle)
    best = math.inf
    for (ax, ay), (bx, by) in WALLS:
        ex, ey = bx - ax, by - ay
        det = -dx * ey + dy * ex
        if abs(det) < 1e-12:
            continue
        t = (-(ax - x) * ey + (ay - y) * ex) / det
        u = (dx * (ay - y) - dy * (ax - x)) / det
        if t > 1e-9 and 0.0 <= u <= 1.0:
            best = min(best, t)
    return best


def scan(x: float, y: float, theta: float) -> list[float]:
    return [cast(x, y, theta - math.pi + j * 2 * math.pi / BEAMS) for j in range(BEAMS)]


def run(tmp_path, method: int) -> dict:
    result = build_text(tmp_path, NETWORK.replace("METHOD", str(method)))
    assert result.ir is not None, [d.message for d in result.diagnostics if d.is_error]
    interpreter = Interpreter(result.ir)
    goal = (3.3, 0.8)
    # look around on the left of the wall, then stand at the start
    for pose in ((0.7, 0.8, 0.0), (1.0, 2.0, 0.5), (0.8, 2.6, -0.3), (1.5, 1.2, 0.2),
                 (0.7, 0.8, 0.0)):
        outputs = interpreter.step({"scan": scan(*pose), "x": pose[0], "y": pose[1],
                                    "theta": pose[2], "goal_x": goal[0], "goal_y": goal[1]})
    return outputs


def test_the_planner_goes_around_the_scanned_wall(tmp_path):
    start, goal = (0.7, 0.8), (3.3, 0.8)
    # no path to the goal is shorter than the one over the wall's top end
    shortest = (math.hypot(WALL_X - start[0], WALL_TOP - start[1])
                + math.hypot(goal[0] - WALL_X, WALL_TOP - goal[1]))
    for method in (0, 1):
        outputs = run(tmp_path, method)
        assert outputs["found"] == 1.0
        assert shortest <= outputs["length"] <= 1.3 * shortest, (method, outputs["length"])
        xs = np.array([start[0]] + outputs["path_x"])
        ys = np.array([start[1]] + outputs["path_y"])
        count = int(np.count_nonzero(~np.isnan(xs)))
        xs, ys = xs[:count], ys[:count]
        assert (xs[-1], ys[-1]) == goal
        # the polyline crosses the wall's line above its top, clear of it by the radius
        crossing = next(k for k in range(count - 1) if xs[k] < WALL_X <= xs[k + 1])
        share = (WALL_X - xs[crossing]) / (xs[crossing + 1] - xs[crossing])
        assert ys[crossing] + share * (ys[crossing + 1] - ys[crossing]) > WALL_TOP + 0.1
        # the next waypoint is the first one; waypoints lie 0.3 m of path apart, chords
        # no longer than the path (which starts at the start cell's centre, ≤ 0.036 m off)
        assert outputs["distance"] == math.hypot(xs[1] - start[0], ys[1] - start[1])
        assert count - 1 <= outputs["length"] / 0.3 + 1
        assert np.hypot(np.diff(xs), np.diff(ys)).sum() <= outputs["length"] + 0.036
