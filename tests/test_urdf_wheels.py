"""The 3-D backend's wheel joints: every wheel of the URDF turns as the drive's commands ask.

A car has one steering and one spin command but four wheels; the joints are judged against the
library's Ackermann wheel angles and speeds (book eqs. 2.45–2.46), derived from the curvature,
not from the rigid-body velocities the backend uses.
"""

import math

import numpy as np
import pytest

from ib2c.designer.robot_description import RobotSpec
from ib2c.library.kinematics.car_drives import ackermann_wheel_angles, ackermann_wheel_speeds
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.world_description import WorldSpec

DT = 0.02
WHEELBASE, TRACK, RADIUS = 0.3, 0.2, 0.05


def car():
    return RobotSpec.model_validate({
        "robot": "car", "drive": {"kind": "ackermann", "wheelbase": WHEELBASE,
                                  "track_width": TRACK, "wheel_radius": RADIUS},
        "body": {"shape": "box", "length": 0.45, "width": 0.25, "center": [0.15, 0.0]},
        "limits": {"max_steer": 0.6}})


def drive(robot: RobotSpec, commands: list[float], seconds: float):
    sim = make_backend("pybullet", robot, WorldSpec(world="empty"), DT)
    sim.reset()
    for _ in range(round(seconds / DT)):
        sim.step(np.array(commands))
    joints = {name: (spin, steer) for name, spin, steer in sim.wheel_joints()}
    sim.close()
    return joints


@pytest.mark.parametrize("steer", [0.4, -0.25])
def test_an_ackermann_cars_four_wheels_steer_and_spin_by_eq_2_46(steer):
    spin_rate, seconds = 6.0, 1.0
    joints = drive(car(), [steer, spin_rate], seconds)
    left, right = ackermann_wheel_angles(steer, WHEELBASE, TRACK)
    assert joints["front_left"][1] == pytest.approx(left, abs=1e-9)
    assert joints["front_right"][1] == pytest.approx(right, abs=1e-9)
    assert joints["rear_left"][1] is None and joints["rear_right"][1] is None
    speeds = ackermann_wheel_speeds(RADIUS * spin_rate, steer, WHEELBASE, TRACK)
    for name, speed in zip(("rear_left", "rear_right", "front_left", "front_right"), speeds,
                           strict=True):
        assert joints[name][0] == pytest.approx(speed / RADIUS * seconds, rel=1e-9), name


def test_a_reversing_cars_wheels_keep_their_side_and_spin_backwards():
    joints = drive(car(), [0.3, -4.0], 0.5)
    left, right = ackermann_wheel_angles(0.3, WHEELBASE, TRACK)
    assert joints["front_left"][1] == pytest.approx(left, abs=1e-9)
    assert joints["front_right"][1] == pytest.approx(right, abs=1e-9)
    assert all(spin < 0.0 for spin, _ in joints.values())


def test_wheels_of_a_drive_with_one_command_per_wheel_take_their_commands():
    robot = RobotSpec.model_validate({
        "robot": "omni", "drive": {"kind": "omni_steered", "wheel_distance": 0.2,
                                   "wheel_radius": RADIUS}, "body": {"radius": 0.25}})
    commands = [0.3, -1.0, 2.0, 5.0, 6.0, 7.0]
    joints = drive(robot, commands, 0.5)
    for k, name in enumerate(("wheel1", "wheel2", "wheel3")):
        spin, steer = joints[name]
        assert steer == pytest.approx(commands[k], abs=1e-12)
        assert spin == pytest.approx(commands[3 + k] * 0.5, rel=1e-9)
        assert math.isfinite(spin)
