"""Occupancy grid (book §5.2): tile index, ray masks, hit/miss counters, log-odds, sizing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.mapping.grid import GridGeometry, tile_index, trace_rays
from ib2c.library.mapping.occupancy import (
    FREE,
    OCCUPIED,
    UNKNOWN,
    OccupancyGrid,
    beam_cover_range,
    tile_width_for_clearance,
)


def test_book_tile_index_is_centred_and_closed_on_the_right():
    # (5.44–5.45): tile i holds i·d − d/2 < X ≤ i·d + d/2 (d = 5 cm).
    assert tile_index([0.025, 0.02500001, -0.025, -0.02499999, 0.1], 0.05).tolist() == [
        0, 1, -1, 0, 2]


def test_ray_through_a_lattice_corner_does_not_mark_the_touched_cells():
    # The diagonal from (0.5, 0.5) to (2.5, 2.5) passes exactly through the corners (1,1)
    # and (2,2): only the three diagonal cells have interior on the ray.
    _, i, k, last = trace_rays(GridGeometry((3, 3), 1.0), np.array([0.5, 0.5]),
                               np.array([[2.5, 2.5]]))
    assert list(zip(i.tolist(), k.tolist(), strict=True)) == [(0, 0), (1, 1), (2, 2)]
    # the anti-diagonal through (1, 2): from (0.5, 2.5) down to (2.5, 0.5)
    _, i, k, _ = trace_rays(GridGeometry((3, 3), 1.0), np.array([0.5, 2.5]),
                            np.array([[2.5, 0.5]]))
    assert list(zip(i.tolist(), k.tolist(), strict=True)) == [(0, 2), (1, 1), (2, 0)]


def test_ray_leaving_the_grid_keeps_only_inside_cells():
    ray, i, k, last = trace_rays(GridGeometry((2, 1), 1.0), np.array([0.5, 0.5]),
                                 np.array([[-1.5, 0.5], [4.5, 0.5]]))
    assert ray.tolist() == [0, 1, 1] and i.tolist() == [0, 0, 1]
    assert not last.any()  # both end points lie outside


def test_single_beam_hits_and_misses_by_hand():
    # Sensor in cell (1, 2) of a 0.5 m grid, heading 90°, beam at −90° relative → along +x.
    # From x = 0.7 to 0.7 + 1.6 = 2.3: cells x ∈ [0.5,1) [1,1.5) [1.5,2) miss, [2,2.5) hit.
    grid = OccupancyGrid(GridGeometry((6, 4), 0.5))
    grid.update((0.7, 1.2, math.pi / 2), np.array([-math.pi / 2]), np.array([1.6]), 4.0)
    expected_hits = np.zeros((6, 4), dtype=int)
    expected_hits[4, 2] = 1
    expected_misses = np.zeros((6, 4), dtype=int)
    expected_misses[1:4, 2] = 1
    assert (grid.hits == expected_hits).all() and (grid.misses == expected_misses).all()
    assert grid.occupancy()[4, 2] == 1.0 and grid.occupancy()[2, 2] == 0.0
    assert math.isnan(grid.occupancy()[0, 0])
    assert grid.states()[4, 2] == OCCUPIED and grid.states()[3, 2] == FREE
    assert grid.states()[5, 2] == UNKNOWN


def test_no_echo_clears_to_the_maximum_range():
    grid = OccupancyGrid(GridGeometry((10, 1), 1.0))
    for missing in (math.nan, math.inf, 6.0, 7.5):
        grid.reset()
        grid.update((0.5, 0.5, 0.0), np.array([0.0]), np.array([missing]), 6.0)
        assert grid.hits.sum() == 0
        # 0.5 … 6.5: cells 0 … 6 seen free, 7 … 9 unknown
        assert grid.misses[:, 0].tolist() == [1] * 7 + [0] * 3


def test_counters_give_hits_over_hits_plus_misses():
    # (5.46): three scans hit cell 3, one scan (shorter obstacle) crosses it.
    grid = OccupancyGrid(GridGeometry((5, 1), 1.0))
    for r in (3.0, 3.2, 2.9, 3.9):
        grid.update((0.5, 0.5, 0.0), np.array([0.0]), np.array([r]), 10.0)
    assert grid.hits[3, 0] == 3 and grid.misses[3, 0] == 1
    assert grid.occupancy()[3, 0] == pytest.approx(0.75)
    assert grid.hits[4, 0] == 1 and grid.misses[0, 0] == 4


def test_log_odds_accumulate_and_clamp():
    grid = OccupancyGrid(GridGeometry((3, 1), 1.0), hit_log_odds=1.5, miss_log_odds=-0.5,
                         clamp=(-2.0, 3.0))
    for _ in range(3):
        grid.update((0.5, 0.5, 0.0), np.array([0.0]), np.array([2.0]), 5.0)
    assert grid.log_odds[:, 0].tolist() == [-1.5, -1.5, 3.0]  # 4.5 clamped to 3
    assert grid.probability()[2, 0] == pytest.approx(1.0 - 1.0 / (1.0 + math.exp(3.0)))


def test_many_beams_count_every_beam():
    # 8 beams fanning out from the centre of a 9×9 grid, all ending 3 m away: the start cell
    # is crossed by all of them, each end cell hit once.
    grid = OccupancyGrid(GridGeometry((9, 9), 1.0, (-4.5, -4.5)))
    angles = np.radians(np.arange(0.0, 360.0, 45.0)) + 0.01
    grid.update((0.0, 0.0, 0.0), angles, np.full(8, 3.0), 10.0)
    assert grid.misses[4, 4] == 8
    assert grid.hits.sum() == 8
    end = np.c_[3 * np.cos(angles), 3 * np.sin(angles)]
    for x, y in end:
        assert grid.hits[math.floor(x + 4.5), math.floor(y + 4.5)] == 1


def test_bad_input_is_rejected():
    grid = OccupancyGrid(GridGeometry((2, 2), 1.0))
    with pytest.raises(ValueError, match="negative"):
        grid.update((0, 0, 0), np.array([0.0]), np.array([-1.0]), 5.0)
    with pytest.raises(ValueError, match="one angle per range"):
        grid.update((0, 0, 0), np.array([0.0, 1.0]), np.array([1.0]), 5.0)
    with pytest.raises(ValueError):
        GridGeometry((0, 2), 1.0)
    with pytest.raises(ValueError):
        OccupancyGrid(GridGeometry((2, 2), 1.0), hit_log_odds=-1.0)


def test_sizing_numbers_of_the_book():
    # 5 cm tiles, 0.5° cone: 5·360/(2π·0.5) = 572.96 cm; clearance 7 cm → d = 4.95 cm.
    assert beam_cover_range(0.05, math.radians(0.5)) * 100 == pytest.approx(572.9578, abs=1e-4)
    assert tile_width_for_clearance(0.07) * 100 == pytest.approx(4.9497, abs=1e-4)
    assert round(1.0 / 0.05 ** 2) == 400  # tiles per m² at 5 cm


def test_update_of_a_large_grid_is_vectorised_and_consistent():
    # 400×400 at 0.05 m, 360 beams: every beam has exactly one hit inside the grid and the
    # number of cells per beam equals 1 + the grid lines it crosses.
    geometry = GridGeometry((400, 400), 0.05, (-10.0, -10.0))
    grid = OccupancyGrid(geometry)
    rng = np.random.default_rng(3)
    angles = np.radians(np.arange(360.0)) + 0.001
    ranges = rng.uniform(1.0, 7.9, 360)
    grid.update((0.013, 0.021, 0.3), angles, ranges, 8.0)
    assert grid.hits.sum() == 360
    ex = 0.013 + ranges * np.cos(angles + 0.3)
    ey = 0.021 + ranges * np.sin(angles + 0.3)
    crossings = (np.abs(np.floor((ex + 10) / 0.05) - np.floor(10.013 / 0.05))
                 + np.abs(np.floor((ey + 10) / 0.05) - np.floor(10.021 / 0.05)))
    assert grid.misses.sum() == int(crossings.sum())


def test_end_point_on_a_grid_line_stays_with_its_own_ray():
    # Ray 0 ends exactly on x = 2 (the border of cells 1 and 2): its end cell is cell 2
    # (cells are closed on the left), and the next ray's cells follow it unmixed.
    ray, i, _, last = trace_rays(GridGeometry((4, 1), 1.0), np.array([0.5, 0.5]),
                                 np.array([[2.0, 0.5], [3.5, 0.5], [1.0, 0.5]]))
    assert ray.tolist() == [0, 0, 0, 1, 1, 1, 1, 2, 2]
    assert i.tolist() == [0, 1, 2, 0, 1, 2, 3, 0, 1]
    assert last.tolist() == [False, False, True, False, False, False, True, False, True]
