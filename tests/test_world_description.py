import math

import numpy as np
import pytest
from PIL import Image

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.yaml_source import parse_text
from ib2c.runtime.world_description import load_world, occupancy_boxes, validate
from ib2c.runtime.world_geometry import WorldGeometry, box_polygon


def test_rays_hit_a_box_face_at_the_analytic_range_and_angle():
    world = WorldGeometry([box_polygon((3.0, 0.0), (1.0, 4.0), 0.0)], [])
    angles = np.radians([0.0, 20.0, -35.0])
    directions = np.column_stack([np.cos(angles), np.sin(angles)])
    ranges, incidence = world.cast(np.zeros((3, 2)), directions, 10.0)
    # The face x = 2.5 is hit at 2.5 / cos(φ); the incidence angle is φ itself.
    assert ranges == pytest.approx(2.5 / np.cos(angles))
    assert incidence == pytest.approx(np.abs(angles))


def test_rays_hit_a_circle_and_miss_beyond_max_range():
    world = WorldGeometry([], [(0.0, 5.0, 1.0)])
    offset = 0.5
    origins = np.array([[offset, 0.0], [0.0, 0.0], [3.0, 0.0]])
    directions = np.array([[0.0, 1.0], [0.0, 1.0], [0.0, 1.0]])
    ranges, incidence = world.cast(origins, directions, 4.5)
    assert ranges[0] == pytest.approx(5.0 - math.sqrt(1.0 - offset ** 2))
    assert incidence[0] == pytest.approx(math.asin(offset))
    assert ranges[1] == pytest.approx(4.0)
    assert math.isinf(ranges[2])


def test_occupancy_boxes_cover_exactly_the_occupied_cells():
    rng = np.random.default_rng(3)
    grid = rng.random((12, 15)) < 0.3
    boxes = occupancy_boxes(grid, 0.1, (1.0, 2.0))
    covered = np.zeros_like(grid, dtype=int)
    for box in boxes:
        (x0, y0), (x1, y1) = box[0], box[2]
        cols = slice(round((x0 - 1.0) / 0.1), round((x1 - 1.0) / 0.1))
        rows = slice(12 - round((y1 - 2.0) / 0.1), 12 - round((y0 - 2.0) / 0.1))
        covered[rows, cols] += 1
    assert (covered == grid.astype(int)).all()


def test_map_image_becomes_obstacles(tmp_path):
    pixels = np.full((20, 20), 255, dtype=np.uint8)
    pixels[5:10, 12:14] = 0  # rows 5..9 from the top, columns 12..13
    Image.fromarray(pixels).save(tmp_path / "map.png")
    (tmp_path / "w.yaml").write_text("world: w\nmap: {image: map.png, resolution: 0.1}\n")
    geometry = load_world(tmp_path / "w.yaml").geometry()
    assert geometry.bounds() == pytest.approx((1.2, 1.0, 1.4, 1.5))


def test_closed_doors_block_and_open_doors_do_not():
    text = "world: w\ndoors: [{from: [1, -1], to: [1, 1], open: %s}]\n"
    for state, expected in (("true", 0), ("false", 1)):
        assert len(validate(parse_text(text % state, "w.yaml")).geometry().polygons) == expected


def test_errors_carry_positions():
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text("world: w\nwalls: [{from: [0, 0], to: [0, 0]}]\n", "w.yaml"))
    assert error.value.diagnostics[0].line == 2
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text("world: w\ncylinders: [{center: [0, 0], radius: -1}]\n", "w.yaml"))
    assert (error.value.diagnostics[0].code, error.value.diagnostics[0].line) == ("E106", 2)
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text("world: w\nmap: {image: none.png}\n", "w.yaml"), "/nonexistent")
    assert error.value.diagnostics[0].line == 2


@pytest.mark.parametrize("name", ["corridor", "open_box", "two_rooms"])
def test_example_worlds_load(name):
    world = load_world(f"examples/worlds/{name}.yaml")
    assert world.geometry().polygons
