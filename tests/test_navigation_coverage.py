"""Area covering on a raster map (book Algorithm 7.8)."""

from __future__ import annotations

import numpy as np
import pytest

from ib2c.library.navigation.coverage import coverage_ratio, meander_coverage
from tests.coverage_properties import check_covering_path

HEADINGS = [(0, 1), (1, 0), (0, -1), (-1, 0)]


@pytest.mark.parametrize("heading", HEADINGS)
def test_empty_room_is_a_meander_without_transfers(heading):
    start = {(0, 1): (0, 0), (1, 0): (0, 0), (0, -1): (3, 4), (-1, 0): (3, 4)}[heading]
    result = meander_coverage(np.zeros((4, 5), dtype=bool), start, heading)
    assert result.transfers == []
    assert sorted(result.cells) == sorted((r, c) for r in range(4) for c in range(5))


@pytest.mark.parametrize("seed", range(12))
def test_random_maps_are_fully_covered(seed):
    rng = np.random.default_rng(seed)
    blocked = rng.uniform(size=(15, 18)) < 0.25
    blocked[7, 9] = False
    result = meander_coverage(blocked, (7, 9), HEADINGS[seed % 4])
    check_covering_path(blocked, (7, 9), result)
    assert coverage_ratio(blocked, result.covered, (7, 9)) == 1.0


def test_room_with_a_pillar_needs_little_overlap():
    blocked = np.zeros((10, 12), dtype=bool)
    blocked[3:6, 4:8] = True
    result = meander_coverage(blocked, (0, 0))
    free = int((~blocked).sum())
    assert coverage_ratio(blocked, result.covered, (0, 0)) == 1.0
    assert len(result.cells) < 1.5 * free


def test_partial_coverage_ratio_and_blocked_start():
    blocked = np.zeros((3, 3), dtype=bool)
    covered = np.zeros((3, 3), dtype=bool)
    covered[0] = True
    assert coverage_ratio(blocked, covered, (0, 0)) == pytest.approx(3 / 9)
    blocked[1, 1] = True
    assert meander_coverage(blocked, (1, 1)).cells == []


def test_heading_is_checked():
    with pytest.raises(ValueError):
        meander_coverage(np.zeros((2, 2), dtype=bool), (0, 0), (1, 1))
