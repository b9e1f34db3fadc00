"""Wavefront flooding (book Algorithm 7.7, corrected), checked against a breadth-first search."""

from __future__ import annotations

from collections import deque
from itertools import pairwise

import numpy as np
import pytest

from ib2c.library.navigation.wavefront import descend, flood, wavefront_path

CATALOGUE = np.array([[0, 0, 0, 0, 0, 0],
                      [0, 1, 1, 1, 1, 0],
                      [0, 0, 0, 0, 1, 0],
                      [1, 1, 1, 0, 1, 0],
                      [0, 0, 0, 0, 0, 0]])


def bfs_steps(blocked: np.ndarray, seed, neighbourhood: int) -> np.ndarray:
    """Step counts by a queue, −1 obstacle, unreached stays −2."""
    steps = [(0, 1), (1, 0), (0, -1), (-1, 0)]
    if neighbourhood == 8:
        steps += [(1, 1), (1, -1), (-1, -1), (-1, 1)]
    out = np.where(blocked, -1, -2)
    out[seed] = 0
    queue = deque([seed])
    while queue:
        r, c = queue.popleft()
        for dr, dc in steps:
            rr, cc = r + dr, c + dc
            if not (0 <= rr < blocked.shape[0] and 0 <= cc < blocked.shape[1]):
                continue
            if out[rr, cc] != -2 or (dr and dc and blocked[r, cc] and blocked[rr, c]):
                continue
            out[rr, cc] = out[r, c] + 1
            queue.append((rr, cc))
    return out


def printed_algorithm_7_7(blocked: np.ndarray, seed) -> np.ndarray:
    """The printed order: seed on S_1, then switch to S_0 before the first pop."""
    z = np.where(blocked, -1, 0)
    z[seed] = 1
    stacks = [[], [seed]]
    i = 1
    while True:
        i = 1 - i  # the printed loop switches first …
        if not stacks[i]:
            break  # … so it pops the empty S_0 and stops
        while stacks[i]:
            r, c = stacks[i].pop()
            for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                rr, cc = r + dr, c + dc
                if 0 <= rr < z.shape[0] and 0 <= cc < z.shape[1] and z[rr, cc] == 0:
                    z[rr, cc] = z[r, c] + 1
                    stacks[1 - i].append((rr, cc))
    return z


def test_catalogue_values_and_path():
    values = flood(CATALOGUE, (0, 0))
    assert values.tolist() == [[1, 2, 3, 4, 5, 6], [2, -1, -1, -1, -1, 7],
                               [3, 4, 5, 6, -1, 8], [-1, -1, -1, 7, -1, 9],
                               [11, 10, 9, 8, 9, 10]]
    assert wavefront_path(CATALOGUE, (0, 0), (4, 0)) == [
        (0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (2, 3), (3, 3), (4, 3), (4, 2), (4, 1), (4, 0)]


def test_erratum_swap_at_the_end_of_the_loop():
    printed = printed_algorithm_7_7(CATALOGUE.astype(bool), (0, 0))
    assert (printed > 0).sum() == 1  # the printed form numbers only the start
    assert (flood(CATALOGUE, (0, 0)) > 0).sum() == (bfs_steps(CATALOGUE, (0, 0), 4) >= 0).sum()


def test_unreachable_goal():
    grid = np.array([[0, 1, 0], [0, 1, 0], [0, 1, 0]])
    assert flood(grid, (0, 0))[:, 2].tolist() == [0, 0, 0]
    assert wavefront_path(grid, (0, 0), (2, 2)) is None
    assert (flood(grid, (0, 1)) <= 0).all()


@pytest.mark.parametrize("neighbourhood", [4, 8])
@pytest.mark.parametrize("seed", range(4))
def test_random_rasters_match_bfs(neighbourhood, seed):
    rng = np.random.default_rng(seed)
    blocked = rng.uniform(size=(13, 19)) < 0.35
    blocked[6, 9] = False
    values = flood(blocked, (6, 9), neighbourhood)
    expected = bfs_steps(blocked, (6, 9), neighbourhood)
    assert (values[expected >= 0] == expected[expected >= 0] + 1).all()
    assert (values[expected == -2] == 0).all() and (values[blocked] == -1).all()
    for cell in np.argwhere(expected > 0)[:10]:
        path = descend(values, tuple(int(v) for v in cell), neighbourhood)
        assert len(path) == expected[tuple(cell)] + 1 and path[-1] == (6, 9)
        for (r, c), (rr, cc) in pairwise(path):
            assert max(abs(r - rr), abs(c - cc)) == 1 and not blocked[rr, cc]
            if neighbourhood == 4:
                assert abs(r - rr) + abs(c - cc) == 1


def test_neighbourhood_is_checked():
    with pytest.raises(ValueError):
        flood(CATALOGUE, (0, 0), 6)
