"""Area covering on a raster map (book Algorithm 7.8)."""

from __future__ import annotations

from collections import deque
from itertools import pairwise

import numpy as np
import pytest

from ib2c.library.navigation.coverage import coverage_ratio, meander_coverage

HEADINGS = [(0, 1), (1, 0), (0, -1), (-1, 0)]


def reachable(blocked: np.ndarray, start) -> set:
    seen, queue = {start}, deque([start])
    while queue:
        r, c = queue.popleft()
        for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if (0 <= rr < blocked.shape[0] and 0 <= cc < blocked.shape[1]
                    and not blocked[rr, cc] and (rr, cc) not in seen):
                seen.add((rr, cc))
                queue.append((rr, cc))
    return seen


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
    area = reachable(blocked, (7, 9))
    assert set(result.cells) == area
    assert coverage_ratio(blocked, result.covered, (7, 9)) == 1.0
    assert all(abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1
               for a, b in pairwise(result.cells))
    # transfer legs cross only cells covered before the leg
    for first, last in result.transfers:
        before = set(result.cells[:first + 1])
        assert set(result.cells[first:last]) <= before
        assert result.cells[last] not in before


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
