"""Area covering by following walls and the painted path (book Algorithm 7.10)."""

from __future__ import annotations

import numpy as np
import pytest

from ib2c.library.navigation.coverage import coverage_ratio
from ib2c.library.navigation.coverage_spiral import spiral_coverage
from tests.coverage_properties import check_covering_path

# each corner of the 4 × 5 room with a heading along one of its two walls
CORNERS = [((0, 0), (0, 1)), ((0, 0), (1, 0)), ((0, 4), (1, 0)), ((0, 4), (0, -1)),
           ((3, 4), (0, -1)), ((3, 4), (-1, 0)), ((3, 0), (-1, 0)), ((3, 0), (0, 1))]


@pytest.mark.parametrize(("start", "heading"), CORNERS)
def test_empty_room_is_one_spiral_painting_each_cell_once(start, heading):
    result = spiral_coverage(np.zeros((4, 5), dtype=bool), start, heading)
    assert result.transfers == []
    assert len(result.cells) == len(set(result.cells)) == 20
    check_covering_path(np.zeros((4, 5), dtype=bool), start, result)


def test_spiral_runs_along_the_walls_first_then_inwards():
    result = spiral_coverage(np.zeros((6, 7), dtype=bool), (0, 0))
    ring = [(0, c) for c in range(7)] + [(r, 6) for r in range(1, 6)]
    ring += [(5, c) for c in range(5, -1, -1)] + [(r, 0) for r in range(4, 0, -1)]
    assert result.cells[:len(ring)] == ring
    # the second round follows the painted first one
    assert result.cells[len(ring)] == (1, 1)
    distance_to_wall = [min(r, c, 5 - r, 6 - c) for r, c in result.cells]
    assert distance_to_wall == sorted(distance_to_wall)


def test_start_in_the_open_drives_to_the_wall_first():
    result = spiral_coverage(np.zeros((5, 5), dtype=bool), (2, 2), heading=(-1, 0))
    assert result.cells[:3] == [(2, 2), (1, 2), (0, 2)]
    # at the wall the vehicle turns right, keeping the wall on its left
    assert result.cells[3] == (0, 3)
    check_covering_path(np.zeros((5, 5), dtype=bool), (2, 2), result)


@pytest.mark.parametrize("seed", range(12))
def test_random_maps_are_fully_painted(seed):
    rng = np.random.default_rng(100 + seed)
    blocked = rng.uniform(size=(14, 19)) < 0.25
    blocked[6, 8] = False
    result = spiral_coverage(blocked, (6, 8), [(0, 1), (1, 0), (0, -1), (-1, 0)][seed % 4])
    check_covering_path(blocked, (6, 8), result)
    assert coverage_ratio(blocked, result.covered, (6, 8)) == 1.0


def test_room_with_obstacles_is_painted_with_little_overlap():
    blocked = np.zeros((12, 16), dtype=bool)
    blocked[3:6, 4:7] = True
    blocked[7:10, 10:14] = True
    blocked[0:4, 11] = True
    result = spiral_coverage(blocked, (11, 0))
    check_covering_path(blocked, (11, 0), result)
    assert len(result.cells) < 1.3 * int((~blocked).sum())


def test_pocket_cut_off_by_the_spiral_is_reached_through_paint():
    # a dead-end niche off the corridor: the wall-following spiral passes it and must come back
    blocked = np.ones((5, 9), dtype=bool)
    blocked[2, :] = False
    blocked[1, 4] = False
    blocked[0, 4] = False
    result = spiral_coverage(blocked, (2, 0))
    check_covering_path(blocked, (2, 0), result)
    # the corner (2, 4) is popped at the corridor's end and the niche entered from it
    assert result.transfers == [(8, 13)]
    assert result.cells[12:] == [(2, 4), (1, 4), (0, 4)]


def test_blocked_start_and_bad_heading():
    blocked = np.ones((2, 2), dtype=bool)
    assert spiral_coverage(blocked, (0, 0)).cells == []
    with pytest.raises(ValueError):
        spiral_coverage(~blocked, (0, 0), (1, 1))
