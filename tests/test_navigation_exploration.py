"""Exploration with points of interest (book Algorithm 7.11) on grid worlds."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest

from ib2c.library.navigation.exploration_poi import (
    FREE,
    OBSTACLE,
    UNKNOWN,
    PoiState,
    explore,
    place_points,
    sense,
)
from ib2c.library.navigation.wavefront import flood


def l_corridor() -> np.ndarray:
    world = np.ones((40, 40), dtype=bool)
    world[2:7, 2:36] = False
    world[2:38, 31:36] = False
    return world


def check_run(world, start, result):
    reachable = flood(world, start) > 0
    assert (result.known[reachable] == FREE).all()  # every reachable cell was seen
    seen = result.known != UNKNOWN
    assert ((result.known[seen] == OBSTACLE) == world[seen]).all()
    assert all(max(abs(a[0] - b[0]), abs(a[1] - b[1])) == 1
               for a, b in pairwise(result.route))
    assert not any(world[cell] for cell in result.route)
    assert all(p.state is not PoiState.FREE for p in result.points)  # the stack ran empty


def test_l_shaped_corridor_is_explored():
    world = l_corridor()
    result = explore(world, (4, 3), vehicle_radius=1.0, sensor_range=8.0, loop_distance=3.0)
    check_run(world, (4, 3), result)
    assert result.visited[-1] != (4, 3) and any(r > 30 for r, _ in result.visited)


def test_ring_corridor_closes_a_loop():
    world = np.ones((32, 32), dtype=bool)
    world[1:31, 1:31] = False
    world[7:25, 7:25] = True
    result = explore(world, (4, 16), vehicle_radius=1.0, sensor_range=8.0, loop_distance=5.0)
    check_run(world, (4, 16), result)
    assert result.loops >= 1
    assert sum(p.state is PoiState.CLOSED for p in result.points) >= result.loops


def test_open_room_places_points_ninety_degrees_apart():
    known = np.full((41, 41), UNKNOWN)
    rows, cols = np.indices(known.shape)
    known[np.hypot(rows - 20, cols - 20) <= 9] = FREE
    cells = place_points(known, (20, 20), vehicle_radius=1.0, sensor_range=9.0)
    assert len(cells) == 4
    bearings = sorted(np.degrees(np.arctan2(r - 20, c - 20)) % 360 for r, c in cells)
    assert np.diff(bearings) == pytest.approx([90, 90, 90], abs=8)
    assert all(abs(np.hypot(r - 20, c - 20) - 6) <= 1 for r, c in cells)


def test_narrow_through_way_gets_no_point():
    # a 2-cell gap is narrower than 3r = 3 cells: no POI there
    known = np.zeros((9, 12), dtype=int)
    known[:, 6] = OBSTACLE
    known[3:5, 6] = FREE
    known[:, 7:] = UNKNOWN
    assert place_points(known, (4, 1), vehicle_radius=1.0, sensor_range=8.0) == []
    known[2:6, 6] = FREE  # now 4 cells wide
    assert place_points(known, (4, 1), vehicle_radius=1.0, sensor_range=8.0) != []


def test_sensing_respects_line_of_sight():
    world = np.zeros((5, 9), dtype=bool)
    world[:, 4] = True
    known = np.full(world.shape, UNKNOWN)
    sense(world, known, (2, 1), sensor_range=10.0)
    assert (known[:, :4] == FREE).all() and (known[:, 4] == OBSTACLE).all()
    assert (known[:, 5:] == UNKNOWN).all()


def test_loop_distance_and_start_are_checked():
    with pytest.raises(ValueError):
        explore(l_corridor(), (4, 3), vehicle_radius=1.0, sensor_range=8.0, loop_distance=6.0)
    with pytest.raises(ValueError):
        explore(l_corridor(), (0, 0), vehicle_radius=1.0, sensor_range=8.0, loop_distance=3.0)
