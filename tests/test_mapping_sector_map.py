"""Sector maps (book §5.3): layouts, nearest obstacle, clearances, tiles, ARTOS update."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.mapping.grid import GridGeometry
from ib2c.library.mapping.sector_map import (
    BOOK_LAYOUT,
    FIGURE_LAYOUT,
    PolarSectorMap,
    SectorLayout,
    artos_update,
    sector_tiles,
    vehicle_border,
)

DEG = np.radians


def test_erratum_sector_span_both_readings_are_parameters():
    # Text: 5° over −120…+120 → 48 sectors; caption: 24 × 5° = 120°.
    assert BOOK_LAYOUT.count == 48 and BOOK_LAYOUT.width == pytest.approx(DEG(5))
    assert BOOK_LAYOUT.borders()[[0, -1]] == pytest.approx([DEG(-120), DEG(120)])
    assert FIGURE_LAYOUT.count == 24 and FIGURE_LAYOUT.width == pytest.approx(DEG(5))
    assert FIGURE_LAYOUT.borders()[[0, -1]] == pytest.approx([DEG(-60), DEG(60)])
    # 24 sectors of 5° cannot cover ±120°: the printed pair is inconsistent
    assert 24 * 5 != 240


def test_sector_index_half_open_and_wrapping():
    layout = SectorLayout(DEG(170), DEG(20), 2)  # spans 170° … 210° across ±180°
    assert layout.sector_of(DEG(np.array([175, -175, -160, 0]))).tolist() == [0, 0, 1, -1]
    with pytest.raises(ValueError):
        SectorLayout(0.0, DEG(10), 40)


def test_nearest_obstacle_per_sector():
    layout = SectorLayout(DEG(-10), DEG(10), 2)
    angles = DEG(np.array([-8, -3, 2, 7, 30]))
    ranges = np.array([4.0, 2.5, math.nan, 9.0, 1.0])
    m = PolarSectorMap.from_scan(layout, angles, ranges, max_range=8.0)
    assert m.ranges.tolist() == [2.5, math.inf]
    assert m.bearings.tolist() == pytest.approx([DEG(-3), DEG(5)])


def test_clearance_of_a_rectangular_vehicle():
    # catalogue: L = 1.0, B = 0.6 → k = 0.5, 0.5774, 0.4243, 0.3; r = 2 → d = r − k
    k = vehicle_border(DEG(np.array([0, 30, 45, 90])), 1.0, 0.6)
    assert k == pytest.approx([0.5, 0.5 / math.cos(DEG(30)), 0.3 / math.sin(DEG(45)), 0.3])
    m = PolarSectorMap(SectorLayout(DEG(-2), DEG(4), 1), np.array([2.0]), np.array([DEG(30)]))
    assert m.clearances(1.0, 0.6) == pytest.approx([2.0 - 0.5 / math.cos(DEG(30))])


def test_catalogue_sector_tiles():
    tiles = sector_tiles((1.23, 0.47, DEG(30)), [DEG(10)], [2.0], DEG(5), 0.1)
    assert tiles.tolist() == [[[27, 17], [27, 18], [28, 16]]]
    assert sector_tiles((0.05, 0.05, 0.0), [0.0], [1.0], DEG(5), 0.1).tolist() == [[[10, 0]] * 3]


def test_erratum_5_47_printed_absolute_index_against_offset_misses():
    # Printed: (M + m)·δ ≤ r cos(·) — the absolute tile index set against a relative offset.
    x, delta, r = 1.23, 0.1, 2.0 * math.cos(DEG(40))  # catalogue pose and centre ray
    big_m = math.floor(x / delta)
    printed_total = math.floor(r / delta)           # (M + m)δ ≤ r cos < (M + m + 1)δ
    assert printed_total != 27                      # 15: the offset alone, not the tile
    assert sector_tiles((1.23, 0.47, DEG(30)), [DEG(10)], [2.0], DEG(5), 0.1)[0, 0, 0] == 27
    assert big_m + math.floor((r + x - big_m * delta) / delta) == 27


CATALOGUE_TABLE = [  # top row y ∈ [0.75, 1.25] first, columns x = 0 … 2.5
    [0, 0, -1, 0, 0],
    [0, -1, -1, -1, 0],
    [-1, -1, -1, -1, 0],
    [0, -1, 1, 0, 0],
    [0, 0, 0, 0, 0],
]


def catalogue_sectors() -> PolarSectorMap:
    return PolarSectorMap(SectorLayout(DEG(-45), DEG(30), 3),
                          np.array([1.3, math.inf, 2.1]), DEG(np.array([-30.0, 0.0, 30.0])))


def test_artos_catalogue_table():
    geometry = GridGeometry((5, 5), 0.5, (0.0, -1.25))
    counters = np.zeros((5, 5), dtype=np.int64)
    artos_update(counters, geometry, (0.0, 0.0, 0.0), catalogue_sectors(), 2.0)
    assert counters.T[::-1].tolist() == CATALOGUE_TABLE


def test_artos_window_limits_step_two_and_repeated_updates_add():
    geometry = GridGeometry((5, 5), 0.5, (0.0, -1.25))
    counters = np.zeros((5, 5), dtype=np.int64)
    # window of ±0.6 m: only tile centres with |x|, |y| ≤ 0.6 are decremented
    artos_update(counters, geometry, (0.0, 0.0, 0.0), catalogue_sectors(), 2.0, (0.6, 0.6))
    expected = np.zeros((5, 5), dtype=int)
    expected[0, 2] = -1             # centre (0.25, 0): in the middle sector, 0.25 m < 2
    expected[2, 1] += 1             # obstacle at −30°, 1.3 m
    expected[3, 4] += 1             # obstacle at 30°, 2.1 m
    assert counters.tolist() == expected.tolist()
    artos_update(counters, geometry, (0.0, 0.0, 0.0), catalogue_sectors(), 2.0, (0.6, 0.6))
    assert counters.tolist() == (2 * expected).tolist()


def test_artos_heading_rotates_the_sectors():
    # the same scene seen with the sensor turned by 90°: the table turns with it
    geometry = GridGeometry((5, 5), 0.5, (-1.25, 0.0))
    counters = np.zeros((5, 5), dtype=np.int64)
    artos_update(counters, geometry, (0.0, 0.0, math.pi / 2), catalogue_sectors(), 2.0)
    turned = np.zeros((5, 5), dtype=int)
    unturned = np.array(CATALOGUE_TABLE)[::-1].T      # [i, k] of the unturned grid
    # unturned tile (i', k') maps to the turned tile (i, k) = (4 − k', i')
    for i_prime in range(5):
        for k_prime in range(5):
            turned[4 - k_prime, i_prime] = unturned[i_prime, k_prime]
    assert counters.tolist() == turned.tolist()


def test_artos_rejects_a_mismatched_grid():
    with pytest.raises(ValueError):
        artos_update(np.zeros((2, 2), dtype=np.int64), GridGeometry((3, 3), 1.0), (0, 0, 0),
                     catalogue_sectors(), 2.0)
