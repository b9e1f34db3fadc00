"""The `steering` sensor: the measured angle of every steering command of a steered drive.

With the wheel encoders it is what a steered drive's odometry reads; the test integrates the
drive's forward kinematics of both and compares with the simulator's true pose.
"""

import math

import numpy as np
import pytest

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.robot_description import validate
from ib2c.designer.yaml_source import parse_text
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.world_description import WorldSpec

DT = 0.02
TICKS = 2048


def robot(drive: str, steering: str = "{type: steering}"):
    return validate(parse_text(
        f"robot: r\ndrive: {drive}\nbody: {{radius: 0.25}}\nsensors:\n"
        f"  angles: {steering}\n  wheels: {{type: encoders, ticks_per_revolution: {TICKS}}}\n",
        "r.yaml"))


OMNI = "{kind: omni_steered, wheel_distance: 0.2, wheel_radius: 0.05}"


def test_reads_the_commanded_angle_of_every_steered_wheel():
    sim = make_backend("pymunk", robot(OMNI), WorldSpec(world="empty"), DT)
    readings = sim.reset()
    assert readings["angles.steer1"] == 0.0 and readings["angles"].shape == (3,)
    for vx, vy, omega in ((0.3, 0.1, 0.5), (-0.2, 0.3, -0.4)):
        commands = sim.drive.inverse(vx, vy, omega).copy()
        readings = sim.step(commands)
        assert readings["angles"].tolist() == commands[:3].tolist()
        assert [readings[f"angles.steer{k}"] for k in (1, 2, 3)] == commands[:3].tolist()


def test_resolution_and_noise():
    coarse = robot(OMNI, "{type: steering, resolution: 0.01}")
    sim = make_backend("pymunk", coarse, WorldSpec(world="empty"), DT)
    sim.reset()
    commands = sim.drive.inverse(0.3, 0.1, 0.5).copy()
    measured = sim.step(commands)["angles"]
    assert np.allclose(measured / 0.01, np.round(measured / 0.01), rtol=0, atol=1e-9)
    assert np.all(np.abs(measured - commands[:3]) <= 0.005 + 1e-12)
    noisy = make_backend("pymunk", robot(OMNI, "{type: steering, sigma: 0.02}"),
                         WorldSpec(world="empty"), DT)
    noisy.reset(seed=3)
    errors = np.array([noisy.step(commands)["angles"] - commands[:3] for _ in range(400)])
    assert float(np.std(errors)) == pytest.approx(0.02, rel=0.1)
    assert abs(float(np.mean(errors))) < 0.003


def test_a_car_reads_its_one_steering_angle():
    car = robot("{kind: ackermann, wheelbase: 0.3, track_width: 0.2, wheel_radius: 0.05}")
    sim = make_backend("pymunk", car, WorldSpec(world="empty"), DT)
    sim.reset()
    readings = sim.step(np.array([0.3, 4.0]))
    assert readings["angles.steer"] == 0.3 and readings["angles"].tolist() == [0.3]


def test_encoders_and_steering_angles_give_the_odometry_of_a_steered_drive():
    # each cycle: spin rates from the tick increments, rolling directions from the steering
    # sensor, the body velocity from the drive's forward kinematics, integrated on the arc
    sim = make_backend("pymunk", robot(OMNI), WorldSpec(world="empty"), DT)
    readings = sim.reset()
    x, y, heading = 0.0, 0.0, 0.0
    ticks = readings["wheels"].copy()
    for k in range(200):
        command = sim.drive.inverse(0.3, 0.15 * math.sin(0.02 * k), 0.6).copy()
        readings = sim.step(command)
        rates = (readings["wheels"] - ticks) * (2.0 * math.pi / TICKS) / DT
        ticks = readings["wheels"].copy()
        vx, vy, omega = sim.drive.forward(np.concatenate([readings["angles"], rates]))
        middle = heading + 0.5 * omega * DT
        x += (vx * math.cos(middle) - vy * math.sin(middle)) * DT
        y += (vx * math.sin(middle) + vy * math.cos(middle)) * DT
        heading += omega * DT
    true_x, true_y, true_heading = sim.pose()
    assert math.hypot(true_x, true_y) > 1.0  # it went somewhere
    assert math.hypot(x - true_x, y - true_y) < 0.02
    assert abs(math.remainder(heading - true_heading, 2.0 * math.pi)) < 0.02


def test_a_drive_without_steering_has_no_steering_sensor():
    with pytest.raises(DiagnosticError, match="a differential drive steers no wheel"):
        robot("{kind: differential, track_width: 0.3, wheel_radius: 0.05}")
