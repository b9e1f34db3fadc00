"""Example 16: a car parks forwards in a bay along a planned path, on both backends.

The bay (its side walls, end wall and mouth) and the parking point come from the world file,
the car's footprint and steering stop from the robot file; the planned turn is rebuilt from
the library's curve (book §7.2.8) and swept with the footprint (C19.5) independently of the
network.
"""

import math

import numpy as np
import pytest

from ib2c.designer.check import check_network
from ib2c.designer.ir import ModuleIR, SkillBehaviour
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.library.navigation.curvature_turn import TrigonometricTurn
from ib2c.library.navigation.vehicle_footprint import body_corners, footprint_hits, world_corners
from ib2c.runtime.compiled_controller import compiler
from ib2c.runtime.world_description import load_world
from tests.vehicle_examples import (
    CONTROLLER_CACHE,
    compiled_trace_differences,
    obstacle_outline,
    poses,
    run,
)

NETWORK = "examples/16_ackermann_parking/network.yaml"
ROBOT = "examples/16_ackermann_parking/robot.yaml"
WORLD = "examples/worlds/parking_bay.yaml"
SECONDS = 20.0
POSITION_TOLERANCE = 0.02  # [m] of the parking point, along and across the bay
HEADING_TOLERANCE = 0.02  # [rad] of the bay's direction
MARGIN = 0.05  # δ the planned turn keeps from every obstacle (C19.5) [m]
DRIVEN_MARGIN = 0.03  # what the driven footprint keeps from every obstacle [m]
CURVE_TOLERANCE = 0.03  # [m] between the driven turn and the planned one


def bay():
    """(west surface x, east surface x, mouth y, end surface y) of the bay holding the goal [m]."""
    world = load_world(WORLD)
    goal_x, goal_y = world.goals[0]
    sides = [w for w in world.walls if w.start[0] == w.end[0]
             and min(w.start[1], w.end[1]) < goal_y < max(w.start[1], w.end[1])]
    west = max((w for w in sides if w.start[0] < goal_x), key=lambda w: w.start[0])
    east = min((w for w in sides if w.start[0] > goal_x), key=lambda w: w.start[0])
    end = max((w for w in world.walls if w.start[1] == w.end[1] < goal_y
               and min(w.start[0], w.end[0]) < goal_x < max(w.start[0], w.end[0])),
              key=lambda w: w.start[1])
    return (west.start[0] + 0.5 * west.thickness, east.start[0] - 0.5 * east.thickness,
            max(west.start[1], west.end[1]), end.start[1] + 0.5 * end.thickness)


def footprint():
    """The car's body corners about its rear-axle midpoint, from the robot file [m]."""
    body = load_robot(ROBOT).body
    return body_corners(body.length, body.width, 0.5 * body.length - body.center[0])


def turn_radius() -> float:
    """The network's R, which must be the car's smallest radius plus its 5 cm margin [m]."""
    ir = build(NETWORK).ir
    turn = next(n for n in ir.nodes if isinstance(n, SkillBehaviour) and n.skill ==
                "navigation.curvature_turn")
    radius = next(p.value for p in turn.params if p.name == "radius")
    robot = load_robot(ROBOT)
    assert radius == pytest.approx(robot.drive.wheelbase / math.tan(robot.limits.max_steer)
                                   + 0.05, abs=1e-12)
    return float(radius)


def planned_turn(samples: int = 400) -> np.ndarray:
    """(samples, 3) poses of the planned right turn into the bay: legs y = lane, x = goal_x."""
    world = load_world(WORLD)
    goal_x = world.goals[0][0]
    lane = next(p.value for p in build(NETWORK).ir.params if p.name == "lane_y")
    curve = TrigonometricTurn(turn_radius(), 0.25 * math.pi)
    rotation = -0.25 * math.pi  # the curve frame's left leg (slope +1) is the lane (heading 0)
    c, s = math.cos(rotation), math.sin(rotation)
    rows = []
    for x in np.linspace(-curve.half_width, curve.half_width, samples):
        dx, dy = x, curve.height(x) - curve.corner_height  # from the corner (goal_x, lane)
        rows.append((goal_x + c * dx - s * dy, lane + s * dx + c * dy,
                     math.atan(curve.slope(x)) + rotation))
    return np.array(rows)


@pytest.fixture(scope="module")
def pymunk_run():
    return run(NETWORK, ROBOT, WORLD, "pymunk", SECONDS)


def test_network_checks_clean_and_drives_the_plan_with_library_skills():
    result = check_network(NETWORK)
    assert result.ir is not None and result.diagnostics == []
    skills = {node.skill for node in result.ir.nodes if isinstance(node, SkillBehaviour)}
    modules = {node.skill for node in result.ir.nodes if isinstance(node, ModuleIR)}
    assert skills == {"navigation.path_tracker", "navigation.curvature_turn"}
    assert modules == {"kinematics.ackermann.inverse"}
    assert [o.name for o in result.ir.outputs] == ["steer", "speed"]


def test_the_planned_turn_keeps_its_margin_from_the_bay():
    # C19.5: every pose of the planned curve, the footprint grown by δ, touches no obstacle;
    # the turn ends on the bay's centre line, heading into it
    outline = obstacle_outline(WORLD)
    curve = planned_turn()
    assert not any(footprint_hits(pose, footprint(), outline, MARGIN) for pose in curve)
    west, east, _, _ = bay()
    assert curve[-1, 0] == pytest.approx(0.5 * (west + east), abs=1e-9)
    assert curve[-1, 2] == pytest.approx(-0.5 * math.pi, abs=1e-9)


def test_parks_in_the_bay(pymunk_run):
    pose = poses(pymunk_run)
    goal_x, goal_y = load_world(WORLD).goals[0]
    west, east, mouth, end = bay()
    x, y, heading = pose[-1, 1:]
    assert pymunk_run.collisions == 0
    assert abs(x - goal_x) <= POSITION_TOLERANCE and abs(y - goal_y) <= POSITION_TOLERANCE
    assert abs(heading + 0.5 * math.pi) <= HEADING_TOLERANCE  # the bay runs along −y
    corners = world_corners((x, y, heading), footprint())
    assert np.all((corners[:, 0] > west) & (corners[:, 0] < east))
    assert np.all((corners[:, 1] < mouth) & (corners[:, 1] > end))  # wholly inside
    last_seconds = pose[:, 0] >= SECONDS - 2.0
    assert float(np.ptp(pose[last_seconds, 1])) < 0.002
    assert float(np.ptp(pose[last_seconds, 2])) < 0.002


def test_drives_the_planned_turn_with_room_to_spare(pymunk_run):
    pose = poses(pymunk_run)
    outline = obstacle_outline(WORLD)
    assert not any(footprint_hits(row[1:], footprint(), outline, DRIVEN_MARGIN)
                   for row in pose[::5])
    curve = planned_turn()
    on_curve = (pose[:, 1] >= curve[0, 0]) & (pose[:, 2] >= curve[-1, 1])
    assert on_curve.sum() > 100
    gaps = [float(np.min(np.hypot(curve[:, 0] - px, curve[:, 1] - py)))
            for px, py in pose[on_curve, 1:3]]
    assert max(gaps) <= CURVE_TOLERANCE


def test_pybullet_parks_too(pymunk_run):
    bullet, munk = poses(run(NETWORK, ROBOT, WORLD, "pybullet", SECONDS)), poses(pymunk_run)
    assert bullet.shape == munk.shape
    assert float(np.max(np.hypot(bullet[:, 1] - munk[:, 1], bullet[:, 2] - munk[:, 2]))) <= 0.03
    goal_x, goal_y = load_world(WORLD).goals[0]
    assert math.hypot(bullet[-1, 1] - goal_x, bullet[-1, 2] - goal_y) <= POSITION_TOLERANCE
    assert abs(bullet[-1, 3] + 0.5 * math.pi) <= HEADING_TOLERANCE


@pytest.mark.skipif(compiler() is None, reason="no C++ compiler")
def test_the_compiled_controller_writes_the_interpreters_trace(tmp_path, monkeypatch):
    monkeypatch.setenv("IB2C_CACHE", str(CONTROLLER_CACHE))
    assert compiled_trace_differences(tmp_path, NETWORK, WORLD, SECONDS) == []
