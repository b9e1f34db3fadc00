"""The `create2:` section of a robot file and the Create 2 example robot."""

import math

import pytest

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.robot_description import load_robot, validate
from ib2c.designer.yaml_source import parse_text
from ib2c.runtime.create2.create2_backend import Create2Backend, Create2Fault

HEAD = ("robot: r\ndrive: {kind: differential, track_width: 0.235, wheel_radius: 0.036}\n"
        "body: {radius: 0.171}\n")


def problems(text):
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text(HEAD + text, "r.yaml"))
    return [(d.line, d.message) for d in error.value.diagnostics]


def test_the_example_is_the_create2_of_the_spec():
    robot = load_robot("examples/hardware/create2/robot.yaml")
    assert robot.drive_params() == {"track_width": 0.235, "wheel_radius": 0.036}
    assert robot.sensors["wheels"].ticks_per_revolution == 508.8
    # 500 mm/s per wheel: the rate limit stays just under it on a 36 mm radius
    assert 0.4995 < robot.limits.max_wheel_rate * 0.036 <= 0.5
    assert robot.create2.mode == "safe" and robot.create2.packets == [100]
    assert math.isclose(robot.limits.max_omega, 2 * 0.5 / 0.235, rel_tol=0.01)


def test_sensors_the_create2_does_not_have_are_named():
    found = problems("sensors:\n  ranger: {type: sonar}\n  hit: {type: bumper}\n"
                     "create2: {}\n")
    assert found[0] == (5, "sensor `ranger`: a Create 2 has no sonar on its Open Interface")
    assert found[1] == (6, "bumper `hit` reads no Create 2 signal")
    assert len(found) == 2


def test_a_mapping_names_the_signal_and_must_name_a_sensor():
    text = ("sensors:\n  hit: {type: bumper}\n"
            "create2: {sensors: {hit: bump, ghost: cliff_left}}\n")
    assert problems(text) == [(6, "`create2.sensors` maps `ghost` to cliff_left, but the robot "
                                  "has no sensor `ghost`")]
    robot = validate(parse_text(HEAD + "sensors:\n  hit: {type: bumper}\n"
                                "create2: {sensors: {hit: bump}}\n", "r.yaml"))
    assert robot.create2.signal("hit", "bumper") == "bump"


def test_safe_mode_keeps_cliff_and_wheel_drop_stops():
    assert problems("create2: {stop_on: [cliff]}\n") == [
        (4, "only a `mode: full` run may leave cliff or wheel_drop out of `stop_on`")]
    validate(parse_text(HEAD + "create2: {mode: full, stop_on: []}\n", "r.yaml"))


def test_the_backend_refuses_a_packet_list_without_what_it_reads():
    robot = validate(parse_text(HEAD + "sensors:\n  cliff_left: {type: cliff}\n"
                                "create2: {mode: full, stop_on: [], packets: [7, 35, 43, 44]}\n",
                                "r.yaml"))
    with pytest.raises(Create2Fault, match=r"`create2.packets` lacks packet\(s\) 9;"):
        Create2Backend(None, robot, 0.02)
    # groups 7–42 and 43–58: the 80 data bytes of group 100 after two ids
    assert Create2Backend(None, streaming(robot, [6, 101]), 0.02).parser.length == 2 + 80
    with pytest.raises(Create2Fault, match="more than the 172"):
        Create2Backend(None, streaming(robot, [100, 6, 6]), 0.02)


def streaming(robot, packets):
    return robot.model_copy(update={"create2": robot.create2.model_copy(
        update={"packets": packets})})


def test_the_simulator_reads_a_flat_floor():
    from ib2c.runtime.sensor_suite import SensorSuite

    robot = load_robot("examples/hardware/create2/robot.yaml")
    suite = SensorSuite(robot, [0, 1], ["left", "right"], 0.02)
    assert {key: suite.values[key] for key in ("cliff_left", "cliff_right", "wheel_drop.left",
                                               "wheel_drop.right")} == dict.fromkeys(
        ("cliff_left", "cliff_right", "wheel_drop.left", "wheel_drop.right"), 0.0)
    assert suite.vectors["wheel_drop"].tolist() == [0.0, 0.0]
