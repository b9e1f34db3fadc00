"""Example 04: a wall follower built from library skills, in the corridor, on both backends.

The wall distance is judged from the simulator's true pose against the world's geometry (the
right wall's surface and the body radius), not from the robot's own readings.
"""

import math

import numpy as np
import pytest

from ib2c.designer.check import check_network
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.ir import ModuleIR, SkillBehaviour
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

NETWORK = "examples/04_skills_wall_follower/network.yaml"
ROBOT = "examples/04_skills_wall_follower/robot.yaml"
WORLD = "examples/worlds/corridor.yaml"
SECONDS = 20.0
SETTLED = 6.0  # [s] after which the wall distance must hold
WALL_CLEARANCE = 0.45  # the follower's d_target [m]
WALL_TOLERANCE = 0.03  # [m] around it once settled
BACKEND_TOLERANCE = 0.03  # [m] largest position difference between pymunk and pybullet
HEADING_TOLERANCE = 0.03  # [rad] largest heading difference between the backends


def run(backend: str):
    ir = build(NETWORK).ir
    robot = load_robot(ROBOT)
    world = load_world(WORLD)
    sim = Simulation(Interpreter(ir), make_backend(backend, robot, world, ir.dt),
                     trace_columns=ir.trace_columns(), network=ir.name)
    return sim.run(SECONDS, seed=1)


@pytest.fixture(scope="module")
def pymunk_run():
    return run("pymunk")


def corridor_geometry():
    """The right wall's surface y [m], the end wall's surface x [m] and the body radius [m]."""
    world = load_world(WORLD)
    right = next(w for w in world.walls if w.start[1] == w.end[1] < 0)
    end = next(w for w in world.walls if w.start[0] == w.end[0] > 0)
    radius = load_robot(ROBOT).body.radius
    return right.start[1] + 0.5 * right.thickness, end.start[0] - 0.5 * end.thickness, radius


def test_network_checks_clean_and_is_built_from_skills():
    result = check_network(NETWORK)
    assert result.ir is not None and result.diagnostics == []
    skills = {node.skill for node in result.ir.nodes if isinstance(node, SkillBehaviour)}
    modules = {node.skill for node in result.ir.nodes if isinstance(node, ModuleIR)}
    assert skills == {"behaviour.keep_wall_distance", "behaviour.stop_at_distance",
                      "behaviour.emergency_stop"}
    assert modules == {"localization.odometry", "kinematics.differential.inverse"}
    assert [o.name for o in result.ir.outputs] == ["left", "right"]


def test_follows_the_right_wall_and_stops_before_the_end_wall(pymunk_run):
    wall_y, end_x, radius = corridor_geometry()
    pose = np.array(pymunk_run.pose)  # time, x, y, heading
    assert pymunk_run.collisions == 0
    clearance = pose[:, 2] - wall_y - radius
    assert clearance[0] > WALL_CLEARANCE + 0.3  # it starts well off the target distance
    settled = pose[:, 0] >= SETTLED
    assert np.all(np.abs(clearance[settled] - WALL_CLEARANCE) <= WALL_TOLERANCE)
    assert np.all(np.abs(pose[settled, 3]) <= 0.05)  # heading along the wall
    # It came down the corridor and stands still before the end wall, not against it.
    front_gap = end_x - pose[:, 1] - radius
    assert pose[-1, 1] > 3.5 and 0.15 <= front_gap[-1] <= 0.4
    last_second = pose[:, 0] >= SECONDS - 1.0
    assert float(np.ptp(pose[last_second, 1])) < 0.05
    assert float(front_gap.min()) > 0.1


def test_pybullet_agrees_with_pymunk(pymunk_run):
    bullet = np.array(run("pybullet").pose)
    munk = np.array(pymunk_run.pose)
    assert bullet.shape == munk.shape
    distance = np.hypot(bullet[:, 1] - munk[:, 1], bullet[:, 2] - munk[:, 2])
    heading = np.abs((bullet[:, 3] - munk[:, 3] + math.pi) % (2 * math.pi) - math.pi)
    assert float(distance.max()) <= BACKEND_TOLERANCE
    assert float(heading.max()) <= HEADING_TOLERANCE
