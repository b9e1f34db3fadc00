"""Area covering with brush lanes along the main direction of a polygon map (Algorithm 7.9)."""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np
import pytest

from ib2c.library.navigation.coverage_polygon import lane_lattice, main_direction, polygon_coverage
from tests.coverage_properties import check_covering_path


def rotated_room(angle: float, length: float, width: float, size: int = 90) -> np.ndarray:
    """size × size cells, free inside a length × width rectangle [cells] turned by angle."""
    rows, columns = np.mgrid[0:size, 0:size] + 0.5 - size / 2
    along = columns * math.cos(angle) + rows * math.sin(angle)
    across = -columns * math.sin(angle) + rows * math.cos(angle)
    return ~((np.abs(along) < length / 2) & (np.abs(across) < width / 2))


@pytest.mark.parametrize("start", [(0, 0), (0, 4), (3, 0), (3, 4)])
def test_empty_room_from_a_corner_is_covered_once_without_transfers(start):
    room = np.zeros((4, 5), dtype=bool)
    plan = polygon_coverage(room, start, resolution=0.2, brush_diameter=0.2, overlap=0.0)
    assert plan.path.transfers == []
    assert len(plan.path.cells) == len(set(plan.path.cells)) == 20
    # the lattice of a brush one cell wide along the map's rows is the map itself
    np.testing.assert_array_equal(plan.blocked, room)
    check_covering_path(room, start, plan.path)
    # the longer walls (5 cells) give the main direction
    assert abs(plan.direction) < 1e-9
    assert all(a[0] == b[0] for a, b in pairwise(plan.path.cells[:5]))


@pytest.mark.parametrize("degrees", [0.0, 17.0, 30.0, -35.0, 62.0, 90.0])
def test_lanes_run_along_the_main_direction_of_a_rotated_room(degrees):
    angle = math.radians(degrees)
    room = rotated_room(angle, 64.0, 30.0)
    plan = polygon_coverage(room, (45, 45), resolution=0.1, brush_diameter=0.5, overlap=0.1)
    found = plan.direction - angle
    assert abs(math.remainder(found, math.pi)) < math.radians(1.0)
    along = np.array([math.cos(plan.direction), math.sin(plan.direction)])
    across = np.array([-along[1], along[0]])
    transfer_steps = {i for first, last in plan.path.transfers for i in range(first, last)}
    lane, change = 0.0, 0.0
    for index, step in enumerate(np.diff(plan.points, axis=0)):
        if index in transfer_steps:
            continue
        # brush positions one lane spacing apart, either along the lane or across to the next
        assert np.hypot(*step) == pytest.approx(0.4)
        lane += abs(step @ along)
        change += abs(step @ across)
        assert min(abs(step @ along), abs(step @ across)) < 1e-9
    # long lanes along the room's 6.4 m, short moves to the next lane over its 3.0 m
    assert lane > 8 * change
    assert set(plan.path.cells) == {tuple(c) for c in np.argwhere(~plan.blocked)}


@pytest.mark.parametrize("seed", range(8))
def test_random_maps_are_covered_on_the_lattice(seed):
    rng = np.random.default_rng(200 + seed)
    blocked = rng.uniform(size=(30, 36)) < 0.08
    blocked = blocked | np.roll(blocked, 1, axis=0) | np.roll(blocked, 1, axis=1)
    blocked[15, 18] = False
    direction = [0.0, 0.4, -1.1, None][seed % 4]
    plan = polygon_coverage(blocked, (15, 18), 0.1, 0.3, 0.1, direction=direction)
    start = plan.path.cells[0]
    check_covering_path(plan.blocked, start, plan.path, diagonal_transfers=True)
    resolution, half = 0.1, plan.spacing / 2
    along = np.array([math.cos(plan.direction), math.sin(plan.direction)])
    across = np.array([-along[1], along[0]])
    obstacles = (np.argwhere(blocked)[:, ::-1] + 0.5) * resolution
    for point in plan.points:
        # the brush centre is on a free map cell ...
        column, row = np.floor(point / resolution).astype(int)
        assert not blocked[row, column]
        # ... and no blocked cell centre lies in the lattice square around it
        offset = obstacles - point
        outside = np.maximum(np.abs(offset @ along), np.abs(offset @ across))
        assert outside.min() >= half - 1e-9


def test_random_maps_with_brush_of_a_cell_cover_every_reachable_cell():
    rng = np.random.default_rng(7)
    blocked = rng.uniform(size=(16, 20)) < 0.25
    blocked[8, 10] = False
    plan = polygon_coverage(blocked, (8, 10), 0.05, 0.05, 0.0, direction=0.0)
    np.testing.assert_array_equal(plan.blocked, blocked)
    check_covering_path(blocked, (8, 10), plan.path, diagonal_transfers=True)


def test_room_with_obstacles_needs_little_overlap():
    blocked = np.zeros((12, 16), dtype=bool)
    blocked[3:6, 4:7] = True
    blocked[7:10, 10:14] = True
    blocked[0:4, 11] = True
    plan = polygon_coverage(blocked, (0, 0), 1.0, 1.0, 0.0, direction=0.0)
    check_covering_path(blocked, (0, 0), plan.path, diagonal_transfers=True)
    assert len(plan.path.cells) < 1.3 * int((~blocked).sum())
    assert plan.path.transfers


def test_main_direction_of_a_map_without_walls_and_the_lattice_corner():
    assert main_direction(np.ones((5, 5), dtype=bool)) == 0.0
    corner, lattice = lane_lattice(np.zeros((2, 2)), 1.0, 1.0, math.pi / 2)
    # columns run along +y: the corner projects lowest on both lattice axes
    assert corner == pytest.approx((2.0, 0.0))
    assert lattice.shape == (2, 2) and not lattice.any()


def test_overlap_is_checked():
    with pytest.raises(ValueError):
        polygon_coverage(np.zeros((3, 3)), (0, 0), 1.0, 0.5, 0.5)
