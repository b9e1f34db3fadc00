"""Property checks shared by the area-covering tests (catalogue C13)."""

from __future__ import annotations

from collections import deque
from itertools import pairwise

import numpy as np


def reachable(blocked: np.ndarray, start) -> set:
    """Free cells 4-connected to the start, by breadth-first search."""
    seen, queue = {start}, deque([start])
    while queue:
        r, c = queue.popleft()
        for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if (0 <= rr < blocked.shape[0] and 0 <= cc < blocked.shape[1]
                    and not blocked[rr, cc] and (rr, cc) not in seen):
                seen.add((rr, cc))
                queue.append((rr, cc))
    return seen


def check_covering_path(blocked: np.ndarray, start, path, diagonal_transfers: bool = False) -> None:
    """Every reachable free cell covered; 4-neighbour moves except transfers over covered cells.

    `diagonal_transfers` admits the diagonal steps of an 8-connected planner inside transfer legs.
    """
    area = reachable(blocked, start)
    assert path.cells[0] == start
    assert set(path.cells) == area
    assert {tuple(cell) for cell in np.argwhere(path.covered)} == area
    inside = set()
    for first, last in path.transfers:
        assert first < last
        before = set(path.cells[:first + 1])
        assert set(path.cells[first:last]) <= before
        assert path.cells[last] not in before
        inside.update(range(first, last))
    for index, (a, b) in enumerate(pairwise(path.cells)):
        rows, columns = abs(a[0] - b[0]), abs(a[1] - b[1])
        diagonal = diagonal_transfers and index in inside and rows == columns == 1
        assert rows + columns == 1 or diagonal, (index, a, b)
