"""Example 18: an omnidirectional base with three steered wheels tours the goals facing a pillar.

The goals, their tolerance and the pillar come from the world file: the path is judged against
the straight line from where a goal counted as reached to the next one, the heading against
the pillar's direction from the true pose.
"""

import math

import numpy as np
import pytest

from ib2c.designer.check import check_network
from ib2c.designer.ir import ModuleIR
from ib2c.runtime.compiled_controller import compiler
from ib2c.runtime.world_description import load_world
from tests.vehicle_examples import CONTROLLER_CACHE, compiled_trace_differences, poses, run

NETWORK = "examples/18_omni_steered/network.yaml"
ROBOT = "examples/18_omni_steered/robot.yaml"
WORLD = "examples/worlds/pillar_square.yaml"
SECONDS = 36.0
SETTLED = 2.0  # [s] after which the base faces the pillar
LINE_TOLERANCE = 0.01  # [m] off the straight line to the goal
FACING_TOLERANCE = 0.06  # [rad] between the heading and the pillar's direction


def segment_distance(points: np.ndarray, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Distance of every point from the segment start → end [m]."""
    direction = end - start
    along = np.clip((points - start) @ direction / (direction @ direction), 0.0, 1.0)
    return np.hypot(*(points - start - along[:, None] * direction).T)


@pytest.fixture(scope="module")
def pymunk_run():
    return run(NETWORK, ROBOT, WORLD, "pymunk", SECONDS)


def test_network_checks_clean_and_commands_the_six_wheel_ports():
    result = check_network(NETWORK)
    assert result.ir is not None and result.diagnostics == []
    modules = {node.skill for node in result.ir.nodes if isinstance(node, ModuleIR)}
    assert modules == {"kinematics.omni_steered.inverse"}
    assert [o.name for o in result.ir.outputs] == ["steer1", "steer2", "steer3", "speed1",
                                                   "speed2", "speed3"]


def test_tours_the_goals_on_straight_lines_facing_the_pillar(pymunk_run):
    world = load_world(WORLD)
    pose = poses(pymunk_run)
    assert pymunk_run.collisions == 0 and pymunk_run.goals_reached == len(world.goals)
    # each leg runs from where the last goal counted as reached straight to the next goal
    start = 0
    for goal in np.array(world.goals):
        reached = np.hypot(pose[start:, 1] - goal[0], pose[start:, 2] - goal[1]) \
            <= world.goal_tolerance
        assert reached.any()
        end = start + int(np.argmax(reached))
        off_line = segment_distance(pose[start:end + 1, 1:3], pose[start, 1:3], goal)
        assert float(off_line.max()) <= LINE_TOLERANCE
        start = end
    pillar = np.array(world.cylinders[0].center)
    facing = np.arctan2(pillar[1] - pose[:, 2], pillar[0] - pose[:, 1])
    error = np.abs((pose[:, 3] - facing + math.pi) % (2.0 * math.pi) - math.pi)
    assert float(error[pose[:, 0] >= SETTLED].max()) <= FACING_TOLERANCE
    # the tour ends where it began, once around the pillar counter-clockwise; the heading
    # turned with the pillar's direction, plus the first turn onto it
    wanted = float(np.unwrap(facing)[-1] - facing[0])
    turned = float(np.unwrap(pose[:, 3])[-1] - pose[0, 3])
    assert wanted == pytest.approx(2.0 * math.pi, abs=0.1)
    assert turned == pytest.approx(wanted + facing[0] - pose[0, 3], abs=2 * FACING_TOLERANCE)


def test_pybullet_agrees_with_pymunk(pymunk_run):
    bullet, munk = poses(run(NETWORK, ROBOT, WORLD, "pybullet", SECONDS)), poses(pymunk_run)
    assert bullet.shape == munk.shape
    assert float(np.max(np.hypot(bullet[:, 1] - munk[:, 1], bullet[:, 2] - munk[:, 2]))) <= 0.02
    heading = np.abs((bullet[:, 3] - munk[:, 3] + math.pi) % (2.0 * math.pi) - math.pi)
    assert float(heading.max()) <= 0.03


@pytest.mark.skipif(compiler() is None, reason="no C++ compiler")
def test_the_compiled_controller_writes_the_interpreters_trace(tmp_path, monkeypatch):
    monkeypatch.setenv("IB2C_CACHE", str(CONTROLLER_CACHE))
    assert compiled_trace_differences(tmp_path, NETWORK, WORLD, SECONDS) == []
