"""Hostile robot and world files: every bad number or map image is a positioned error."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.robot_description import validate as validate_robot
from ib2c.designer.yaml_source import parse_text
from ib2c.runtime.world_description import MAX_OBSTACLES, load_world

ROBOT = ("robot: r\ndrive: {kind: differential, track_width: 0.3, wheel_radius: 0.05}\n"
         "body: {radius: 0.2, mass: 3}\n")


def _robot_error(text: str) -> str:
    with pytest.raises(DiagnosticError) as caught:
        validate_robot(parse_text(text, "r.yaml"))
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.code == "E106" and diagnostic.line >= 1
    return diagnostic.message


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1e300", "1e-300"])
@pytest.mark.parametrize("where", ["track_width: 0.3", "wheel_radius: 0.05", "mass: 3",
                                   "radius: 0.2"])
def test_non_finite_or_absurd_robot_sizes_are_refused(where, value):
    key = where.split(":")[0]
    assert key in _robot_error(ROBOT.replace(where, f"{key}: {value}"))


@pytest.mark.parametrize("line", [
    "sensors: {l: {type: laser, pose: [.nan, 0, 0]}}",
    "sensors: {l: {type: laser, bias: .inf}}",
    "sensors: {g: {type: gyro, noise: 1e300}}",
    "sensors: {c: {type: compass, hard_iron: [.nan, 0]}}",
    "sensors: {e: {type: encoders, ticks_per_revolution: 100000000000000000000}}",
    "readings: {a: {sector: [.nan, 1]}}",
    "bind: {outputs: {omega: {from: rot, scale: .nan}}}",
    "limits: {max_speed: .inf}",
    "body: {radius: 0.2, mass: 3, center: [1e300, 0]}",
])
def test_non_finite_robot_values_are_refused(line):
    key = line.split(":")[0]
    text = ROBOT.replace("body: {radius: 0.2, mass: 3}\n", "") if key == "body" else ROBOT
    assert key in _robot_error(text + line + "\n")


@pytest.mark.parametrize("kind", ["laser", "sonar", "infrared"])
def test_a_range_sensor_needs_min_range_below_max_range(kind):
    message = _robot_error(ROBOT + f"sensors: {{s: {{type: {kind}, min_range: 5, "
                                   "max_range: 1}}\n")
    assert "min_range" in message and "max_range" in message


def _world(tmp_path, text: str, **options):
    path = tmp_path / "w.yaml"
    path.write_text("world: w\n" + text)
    return load_world(path, **options)


def _world_error(tmp_path, text: str, **options) -> str:
    with pytest.raises(DiagnosticError) as caught:
        _world(tmp_path, text, **options)
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.code == "E106"
    return diagnostic.message


@pytest.mark.parametrize("line", [
    "walls: [{from: [0, .nan], to: [1, 1]}]", "walls: [{from: [0, 1e300], to: [1, 1]}]",
    "boxes: [{center: [1, 1], size: [1e-300, 1]}]", "cylinders: [{center: [1, 1], radius: .inf}]",
    "start: [.nan, 0, 0]", "goals: [[.inf, 0]]", "goal_tolerance: 1e300",
    "map: {image: m.png, resolution: .nan}",
])
def test_non_finite_or_absurd_world_numbers_are_refused(tmp_path, line):
    assert line.split(":")[0] in _world_error(tmp_path, line)


def test_map_images_must_be_regular_files_inside_the_world_folder(tmp_path):
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "folder").mkdir()
    (tmp_path / "loop").symlink_to("loop")
    outside = tmp_path.parent / f"{tmp_path.name}-outside.png"
    Image.new("L", (4, 4), 0).save(outside)
    (tmp_path / "link.png").symlink_to(outside)
    for image, problem in [("fifo", "not a regular file"), ("folder", "not a regular file"),
                           ("loop", "outside"), ("/dev/zero", "outside"),
                           ("link.png", "outside"), (f"../{outside.name}", "outside"),
                           ("missing.png", "No such file")]:
        assert problem in _world_error(tmp_path, f"map: {{image: '{image}'}}\n"), image
    assert _world(tmp_path, f"map: {{image: '../{outside.name}'}}\n",
                  allow_outside=True).map is not None


def test_map_images_that_are_not_images_or_too_large_are_refused(tmp_path):
    (tmp_path / "junk.png").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(64))
    assert "not a readable image" in _world_error(tmp_path, "map: {image: junk.png}\n")
    Image.new("L", (4097, 4097), 255).save(tmp_path / "big.png")
    assert "pixels" in _world_error(tmp_path, "map: {image: big.png}\n")


def test_a_world_has_a_bounded_number_of_obstacles(tmp_path):
    checker = (np.indices((200, 200)).sum(axis=0) % 2 * 255).astype(np.uint8)
    Image.fromarray(checker).save(tmp_path / "checker.png")
    assert str(MAX_OBSTACLES) in _world_error(tmp_path, "map: {image: checker.png}\n")
    walls = "".join(f"  - {{from: [{i}, 0], to: [{i}, 1]}}\n" for i in range(MAX_OBSTACLES + 1))
    assert "obstacles" in _world_error(tmp_path, "walls:\n" + walls)
    # the second wall: the first runs through the default start (0, 0), which is an error
    assert len(_world(tmp_path, "walls:\n" + walls.splitlines(keepends=True)[1]).walls) == 1


def test_a_tiny_footprint_far_from_the_body_origin_is_refused():
    # Its moment of inertia rounds to a negative number, which aborted the physics engine.
    far = ROBOT.replace("body: {radius: 0.2, mass: 3}",
                        "body: {shape: box, length: 1e-4, width: 1e-4, center: [1e4, 1e4]}")
    assert "center" in _robot_error(far)
    near = ROBOT.replace("body: {radius: 0.2, mass: 3}",
                         "body: {shape: box, length: 0.4, width: 0.3, center: [0.1, 0]}")
    assert validate_robot(parse_text(near, "r.yaml")).body.center == (0.1, 0.0)
