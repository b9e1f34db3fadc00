"""Example 17: a Mecanum platform slides sideways through a corridor, on both backends.

The corridor's walls (the two it faces and the one ending it) come from the world file and the
body's size from the robot file; the stopping distance is the network's `d_stop`.
"""

import math

import numpy as np
import pytest

from ib2c.designer.check import check_network
from ib2c.designer.ir import ModuleIR
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.compiled_controller import compiler
from ib2c.runtime.world_description import load_world
from tests.vehicle_examples import CONTROLLER_CACHE, compiled_trace_differences, poses, run

NETWORK = "examples/17_mecanum_corridor/network.yaml"
ROBOT = "examples/17_mecanum_corridor/robot.yaml"
WORLD = "examples/worlds/side_corridor.yaml"
SECONDS = 25.0
SETTLED = 3.0  # [s] after which the body is centred and at the corridor's heading
CENTRE_TOLERANCE = 0.02  # [m] off the corridor's middle line
HEADING_TOLERANCE = 0.03  # [rad] off the corridor's heading, 0: facing its wall
STOP_TOLERANCE = 0.06  # [m] beyond d_stop from the end wall


def corridor():
    """(middle line x, end wall surface y) of the corridor [m]."""
    world = load_world(WORLD)
    long = [w for w in world.walls if w.start[0] == w.end[0]]
    faces = sorted(w.start[0] + math.copysign(0.5 * w.thickness, -w.start[0]) for w in long)
    end = max((w for w in world.walls if w.start[1] == w.end[1]), key=lambda w: w.start[1])
    return 0.5 * (faces[0] + faces[-1]), end.start[1] - 0.5 * end.thickness


@pytest.fixture(scope="module")
def pymunk_run():
    return run(NETWORK, ROBOT, WORLD, "pymunk", SECONDS)


def test_network_checks_clean_with_a_positive_and_a_negative_path_per_degree_of_freedom():
    result = check_network(NETWORK)
    assert result.ir is not None and result.diagnostics == []
    modules = {node.skill for node in result.ir.nodes if isinstance(node, ModuleIR)}
    assert modules == {"kinematics.mecanum.inverse"}
    assert [o.name for o in result.ir.outputs] == ["front_left", "front_right", "rear_left",
                                                   "rear_right"]


def test_slides_sideways_centred_without_turning(pymunk_run):
    pose = poses(pymunk_run)
    middle, end = corridor()
    start_y = load_world(WORLD).start[1]
    assert pymunk_run.collisions == 0
    # facing the corridor's wall (heading 0) its body y axis is the corridor's direction
    assert pose[-1, 2] - start_y > 4.5
    settled = pose[:, 0] >= SETTLED
    assert np.all(np.abs(pose[settled, 1] - middle) <= CENTRE_TOLERANCE)
    assert np.all(np.abs(pose[settled, 3]) <= HEADING_TOLERANCE)
    assert float(np.max(np.abs(np.diff(pose[:, 3])))) < 0.01  # no sudden turn either
    # it stops d_stop short of the end wall, clearance measured from the body's side
    half_width = 0.5 * load_robot(ROBOT).body.width
    d_stop = next(p.value for p in build(NETWORK).ir.params if p.name == "d_stop")
    gap = end - pose[-1, 2] - half_width
    assert d_stop <= gap <= d_stop + STOP_TOLERANCE


def test_pybullet_agrees_with_pymunk(pymunk_run):
    bullet, munk = poses(run(NETWORK, ROBOT, WORLD, "pybullet", SECONDS)), poses(pymunk_run)
    assert bullet.shape == munk.shape
    assert float(np.max(np.hypot(bullet[:, 1] - munk[:, 1], bullet[:, 2] - munk[:, 2]))) <= 0.02
    assert float(np.max(np.abs(bullet[:, 3] - munk[:, 3]))) <= 0.03


@pytest.mark.skipif(compiler() is None, reason="no C++ compiler")
def test_the_compiled_controller_writes_the_interpreters_trace(tmp_path, monkeypatch):
    monkeypatch.setenv("IB2C_CACHE", str(CONTROLLER_CACHE))
    assert compiled_trace_differences(tmp_path, NETWORK, WORLD, SECONDS) == []
