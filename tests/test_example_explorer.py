"""Rung 19: the explorer maps a flat it has no map of and stops when nothing is left to see.

One run of about a minute of simulated time (some 15 s of CPU time): the free space the laser
has seen and the collisions are measured by the simulator from the true poses, which the network
never reads; the same with encoders that slip, which only the map's position fixes keep
near the true pose. And 15 s out of a corner of the office that once held the robot for good, and
a plan round the apartment's kitchen island on the network's own planner, which once ran so
near the island that the reactive layers held the robot beside it.
"""

from __future__ import annotations

import math
from itertools import pairwise

from ib2c.cli.main import main
from ib2c.designer.check import check_network
from ib2c.designer.robot_description import load_robot
from ib2c.library.navigation.skills_planning import GridPlannerSkill

EXPLORER = "examples/19_explorer/network.yaml"
FLAT = "tests/worlds/flat.yaml"
SLIPPING = "examples/robots/diff_explorer_slipping.yaml"


def test_the_explorer_sees_the_flat_and_stops_by_itself(tmp_path, capsys):
    assert main(["sim", EXPLORER, "--world", FLAT, "--seconds", "150", "--until", "explored",
                 "--max-collisions", "0", "--no-plots", "-o", str(tmp_path)]) == 0
    report = capsys.readouterr().out
    summary = report.splitlines()[0]
    assert "0 collisions" in summary
    seconds = float(summary.split(": ", 1)[1].split(" s simulated")[0])
    assert seconds < 150.0  # ended by `explored`, not by the time limit
    line = next(line for line in report.splitlines() if line.startswith("exploration: "))
    seen = float(line.split("exploration: ")[1].split(" %")[0])
    error = float(line.split("(`pose`) ")[1].split(" m")[0])
    assert seen >= 90.0, line
    assert error < 0.1, line


def test_the_explorers_slam_keeps_the_pose_of_slipping_wheels(tmp_path, capsys):
    """Encoders that lose 5 % of their ticks: the EKF of odometry, gyro and compass alone ended
    this run 0.103 m off (max 0.103 m); with the map's position fixes 0.03 m or less."""
    assert main(["sim", EXPLORER, "--world", FLAT, "--robot", SLIPPING, "--seconds", "150",
                 "--until", "explored", "--max-collisions", "0", "--no-plots",
                 "-o", str(tmp_path)]) == 0
    report = capsys.readouterr().out
    pose = next(line for line in report.splitlines() if line.startswith("localization (`pose`"))
    largest = float(pose.split("max ")[1].split(" m")[0])
    assert largest < 0.05, pose
    assert any(line.startswith("localization (`scan_fix`") for line in report.splitlines())


def test_the_explorer_turns_out_of_a_corner_with_its_plan_behind_it(tmp_path, capsys):
    """Facing the corner between the office's pillar and table, both avoidances active: the
    network with the avoidance inhibiting face_plan stood there for good (0.04 m in 15 s)."""
    assert main(["sim", EXPLORER, "--world", "examples/worlds/office.yaml", "--start",
                 "5.6,5.1,0.785", "--seconds", "15", "--max-collisions", "0", "--no-plots",
                 "-o", str(tmp_path)]) == 0
    summary = capsys.readouterr().out.splitlines()[0]
    travelled = float(summary.split(" s simulated on pymunk, ")[1].split(" m travelled")[0])
    assert "0 collisions" in summary
    assert travelled > 1.0, summary


def test_until_names_an_output(capsys):
    assert main(["sim", EXPLORER, "--world", FLAT, "--seconds", "1", "--until", "nothing",
                 "--no-plots"]) == 2
    assert "--until nothing: not an output of `explorer`" in capsys.readouterr().err


def _segment_gap(start, end, box) -> float:
    """Least distance [m] between a segment and an axis-aligned box (x0, y0, x1, y1), sampled."""
    gaps = []
    for k in range(101):
        x = start[0] + (end[0] - start[0]) * k / 100
        y = start[1] + (end[1] - start[1]) * k / 100
        dx = max(box[0] - x, 0.0, x - box[2])
        dy = max(box[1] - y, 0.0, y - box[3])
        gaps.append(math.hypot(dx, dy))
    return min(gaps)


def test_the_plan_keeps_the_clearance_where_the_avoidance_lets_the_robot_drive():
    """Round a table on the network's own planner: every segment of the plan keeps the body
    d_stop from it (less half a cell for the grid), so the tracker is not sent where slowing
    and avoidance hold the robot (the apartment's island, where the plan once ran 0.05 m off
    the edge and the robot stood there)."""
    ir = check_network(EXPLORER).ir
    node = ir.node("plan")
    params = {**{p.name: p.value for p in node.params}, **dict(node.sizes)}
    columns, rows = int(params["columns"]), int(params["rows"])
    resolution, origin = params["resolution"], (params["origin_x"], params["origin_y"])
    box = (5.7, 1.9, 7.1, 2.7)  # the apartment's kitchen island
    grid = [0.1] * (columns * rows)
    for row in range(rows):
        for column in range(columns):
            x = origin[0] + (column + 0.5) * resolution
            y = origin[1] + (row + 0.5) * resolution
            if box[0] <= x <= box[2] and box[1] <= y <= box[3]:
                grid[row * columns + column] = 0.9
    planner = GridPlannerSkill(params)
    capacity = int(params["waypoints"])
    out = [0.0] * 6 + [[0.0] * capacity, [0.0] * capacity] + [0.0] * 4
    start, goal = (7.6, 3.3), (5.0, 1.5)  # north-east of the island to south-west of it
    planner.step([grid, *start, 0.0, *goal], ir.dt, out)
    assert out[5] == 1.0
    points = planner.plan_points().tolist()
    gap = min(_segment_gap(a, b, box) for a, b in pairwise(points))
    needed = load_robot(ir.robot).body.radius + ir.param("d_stop").value - resolution / 2
    assert gap >= needed, (gap, needed)
