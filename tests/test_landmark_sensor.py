import math

import numpy as np
import pytest

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import validate
from ib2c.designer.yaml_source import parse_text
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import WorldSpec

ROBOT = """robot: r
drive: {{kind: differential, track_width: 0.3, wheel_radius: 0.05}}
body: {{radius: 0.18, mass: 4}}
sensors:
  marks: {{type: landmarks, count: {count}, max_range: 4, field_of_view: {fov},
           range_sigma: {range_sigma}, bearing_sigma: {bearing_sigma}, rate: 10}}
"""


def robot(count=5, fov=2.0 * math.pi, range_sigma=0.0, bearing_sigma=0.0):
    return validate(parse_text(ROBOT.format(count=count, fov=fov, range_sigma=range_sigma,
                                            bearing_sigma=bearing_sigma), "r.yaml"))


def world(cylinders, walls=()):
    return WorldSpec(world="w", cylinders=[{"center": c, "radius": 0.2} for c in cylinders],
                     walls=[{"start": a, "end": b} for a, b in walls])


def reading(spec, scene, pose=(0.0, 0.0, 0.0), seed=0):
    backend = make_backend("pymunk", spec, scene, 0.1)
    values = backend.reset(seed, pose)
    return values["marks.ranges"], values["marks.bearings"], values["marks.ids"]


def test_a_wall_between_hides_a_landmark_and_one_beside_the_ray_does_not():
    cylinders = [(3.0, 0.0), (0.0, 3.0)]
    _, _, ids = reading(robot(), world(cylinders))
    assert sorted(ids[:2].tolist()) == [0.0, 1.0]
    _, _, ids = reading(robot(), world(cylinders, [((1.5, -1.0), (1.5, 1.0))]))
    assert ids.tolist() == [1.0, -1.0, -1.0, -1.0, -1.0]


def test_field_of_view_about_the_heading():
    scene = world([(-2.0, 0.0)])
    half = robot(fov=math.pi / 2)
    assert reading(half, scene)[2][0] == -1.0
    ranges, bearings, ids = reading(half, scene, pose=(0.0, 0.0, math.pi - 0.7))
    assert ids[0] == 0.0 and bearings[0] == pytest.approx(0.7)
    assert reading(half, scene, pose=(0.0, 0.0, math.pi - 0.8))[2][0] == -1.0  # 0.8 > π/4


def test_range_limit_on_the_centre_distance():
    assert reading(robot(), world([(4.1, 0.0)]))[2][0] == -1.0
    ranges, _, ids = reading(robot(), world([(3.9, 0.0)]))
    assert ids[0] == 0.0 and ranges[0] == pytest.approx(3.9)


def test_nearest_first_and_the_rest_padded():
    cylinders = [(3.0, 1.0), (-1.0, 0.5), (0.0, -2.0)]
    distance = np.hypot(*np.array(cylinders).T)
    order = np.argsort(distance)
    ranges, bearings, ids = reading(robot(), world(cylinders), pose=(0.0, 0.0, 0.3))
    assert ids[:3].tolist() == order.tolist()
    np.testing.assert_allclose(ranges[:3], distance[order])
    expected = [math.remainder(math.atan2(cylinders[k][1], cylinders[k][0]) - 0.3, 2 * math.pi)
                for k in order]
    np.testing.assert_allclose(bearings[:3], expected)
    assert np.isnan(ranges[3:]).all() and np.isnan(bearings[3:]).all()
    assert (ids[3:] == -1).all()
    assert reading(robot(count=2), world(cylinders))[2].tolist() == order[:2].tolist()


def test_noise_has_the_configured_spread_and_a_seed_fixes_it():
    spec = robot(range_sigma=0.05, bearing_sigma=0.02)
    scene = world([(2.0, 1.0)])
    samples = np.array([[v[0] for v in reading(spec, scene, seed=seed)[:2]]
                        for seed in range(400)])
    truth = np.array([math.hypot(2.0, 1.0), math.atan2(1.0, 2.0)])
    error = samples - truth
    # mean within 4 standard errors of 0; spread within 15 % of sigma for 400 draws
    assert np.all(np.abs(error.mean(axis=0)) < 4 * np.array([0.05, 0.02]) / 20)
    np.testing.assert_allclose(error.std(axis=0), [0.05, 0.02], rtol=0.15)
    first = reading(spec, scene, seed=7)
    np.testing.assert_array_equal(first[0], reading(spec, scene, seed=7)[0])
    assert first[0][0] != reading(spec, scene, seed=8)[0][0]


def test_readings_hold_between_updates_and_follow_the_rate():
    backend = make_backend("pymunk", robot(range_sigma=0.05), world([(2.0, 0.0)]), 0.05)
    first = backend.reset(0)["marks.ranges"]
    held = backend.step(np.zeros(2))["marks.ranges"]
    assert held is first  # 10 Hz sensor, 20 Hz cycle
    assert backend.step(np.zeros(2))["marks.ranges"] is not first


NETWORK = """ib2c: 1
network: marks
robot: {robot}
inputs:
  ranges: {{unit: m, shape: [robot.sensors.marks.count]}}
  bearings: {{unit: rad, shape: [robot.sensors.marks.count]}}
  ids: {{unit: "1", shape: [robot.sensors.marks.count]}}
behaviours:
  hold:
    stimulation: 1
    outputs: {{v: 0, omega: 0}}
    rating: 0
    activity: iota
actuation:
  drive:
    skill: kinematics.differential.inverse
    inputs: {{v: hold.v, omega: hold.omega}}
    params: {{track_width: robot.drive.track_width, wheel_radius: robot.drive.wheel_radius,
              max_wheel_rate: 10}}
outputs:
  left: drive.left
  right: drive.right
"""


def test_a_network_binds_the_three_vectors(tmp_path):
    robot_path = tmp_path / "robot.yaml"
    robot_path.write_text(ROBOT.format(count=4, fov=6.283185, range_sigma=0, bearing_sigma=0)
                          + "bind:\n  inputs: {ranges: marks.ranges, bearings: marks.bearings,"
                          " ids: marks.ids}\n")
    path = tmp_path / "net.yaml"
    path.write_text(NETWORK.format(robot=robot_path))
    ir = build(path).ir
    from ib2c.designer.robot_description import load_robot
    backend = make_backend("pymunk", load_robot(robot_path), world([(1.0, 1.0)]), ir.dt)
    sim = Simulation(Interpreter(ir), backend, trace_columns=ir.trace_columns(), network=ir.name)
    sim.run(0.3, seed=0)
    assert backend.readings.shapes()["marks.ids"] == (4,)


@pytest.mark.parametrize("field, value", [("count", 0), ("count", 100000), ("max_range", -1),
                                          ("field_of_view", 7), ("range_sigma", -0.1),
                                          ("bearing_sigma", "1e400")])
def test_out_of_bounds_fields_are_positioned_errors(field, value):
    text = (f"robot: r\ndrive: {{kind: differential, track_width: 0.3, wheel_radius: 0.05}}\n"
            f"body: {{radius: 0.18, mass: 4}}\nsensors:\n"
            f"  marks: {{type: landmarks, {field}: {value}}}\n")
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text(text, "r.yaml"))
    assert "r.yaml:5:" in str(error.value)
