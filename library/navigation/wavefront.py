"""Navigation on a raster map by flooding, the wavefront (§7.2.2, Algorithm 7.7, Figs. 7.24–7.27).

The seed cell gets the number 1; every free cell next to the cells numbered in one wave gets
the smallest positive number among its neighbours plus one, and keeps its first number. The
book keeps the cells of the current wave on one stack and pushes the new ones onto a second;
its printed initialisation pushes the seed onto S_1 and then switches to S_0 before the first
pop, which stops at once. Corrected (ERRATUM Alg 7.7): the stacks are swapped at the end of the
loop. Here a "stack" is the whole wave as an array of flat cell indices, handled in one numpy
step per wave (the smallest positive neighbour of a cell in the new wave is always the current
wave's number, so that number plus one is written).

Numbers: −1 obstacle, 0 not reached, n ≥ 1 for a cell n − 1 steps from the seed. With the
4-neighbourhood (E, S, W, N) that is the city-block step count, with the 8-neighbourhood (then
SE, SW, NW, NE) the chessboard one; a diagonal step between two blocked orthogonal cells is
refused, as in `astar.grid_astar`. A path descends from the goal to a neighbour numbered one
less, trying neighbours in that fixed order (rows grow southwards). Seeded from the goal
instead, the numbers are a navigation function for every start.

>>> maze = np.array([[0, 0, 0], [1, 1, 0], [0, 0, 0]])
>>> flood(maze, (0, 0)).tolist()
[[1, 2, 3], [-1, -1, 4], [7, 6, 5]]
>>> wavefront_path(maze, (0, 0), (2, 0))
[(0, 0), (0, 1), (0, 2), (1, 2), (2, 2), (2, 1), (2, 0)]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

OBSTACLE = -1
"""Number of an obstacle cell."""

UNREACHED = 0
"""Number of a free cell the wave did not reach."""

STEPS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))
"""Neighbour steps (row, column): E, S, W, N, then SE, SW, NW, NE."""


def _framed_numbers(occupied: ArrayLike) -> np.ndarray:
    """Start numbers in a frame of obstacle cells (spares every bounds test)."""
    blocked = np.asarray(occupied).astype(bool)
    numbers = np.full((blocked.shape[0] + 2, blocked.shape[1] + 2), OBSTACLE, dtype=np.int64)
    numbers[1:-1, 1:-1] = np.where(blocked, OBSTACLE, UNREACHED)
    return numbers


def _check(neighbourhood: int) -> None:
    if neighbourhood not in (4, 8):
        raise ValueError(f"neighbourhood must be 4 or 8, got {neighbourhood}")


def flood(occupied: ArrayLike, seed: tuple[int, int], neighbourhood: int = 4) -> np.ndarray:
    """Number every reachable free cell by its step distance from the seed, plus one.

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        seed: (row, column) where the wave starts (the start, or the goal for a navigation
            function).
        neighbourhood: 4 or 8.

    Returns:
        integer numbers of the grid's shape: −1 obstacle, 0 unreached, otherwise steps + 1.
        A blocked seed leaves every free cell at 0.

    >>> flood(np.zeros((2, 3)), (0, 0), neighbourhood=8).tolist()
    [[1, 2, 3], [2, 2, 3]]
    """
    _check(neighbourhood)
    numbers = _framed_numbers(occupied)
    width = numbers.shape[1]
    flat = numbers.ravel()
    origin = (seed[0] + 1) * width + seed[1] + 1
    if flat[origin] == OBSTACLE:
        return numbers[1:-1, 1:-1].copy()
    orthogonal = np.array([r * width + c for r, c in STEPS[:4]])
    diagonal = np.array([r * width + c for r, c in STEPS[4:]])
    sides = np.array([(c, r * width) for r, c in STEPS[4:]])
    flat[origin] = 1
    current = np.array([origin])
    following = np.empty(0, dtype=np.int64)
    number = 1
    while current.size:
        reached = [(current[:, None] + orthogonal).ravel()]
        if neighbourhood == 8:
            squeezed = ((flat[current[:, None] + sides[:, 0]] == OBSTACLE)
                        & (flat[current[:, None] + sides[:, 1]] == OBSTACLE))
            reached.append((current[:, None] + diagonal)[~squeezed])
        candidates = np.concatenate(reached)
        following = np.unique(candidates[flat[candidates] == UNREACHED])
        flat[following] = number + 1
        number += 1
        # corrected Algorithm 7.7: the swap closes the loop body
        current, following = following, current
    return numbers[1:-1, 1:-1].copy()


def descend(numbers: ArrayLike, cell: tuple[int, int],
            neighbourhood: int = 4) -> list[tuple[int, int]] | None:
    """Follow the numbers down from a cell to the seed.

    Args:
        numbers: the result of `flood`.
        cell: (row, column) to start from.
        neighbourhood: 4 or 8, as used for the flood.

    Returns:
        the cells from `cell` to the seed (number 1), or None when `cell` was not reached.

    >>> descend(flood(np.zeros((1, 3)), (0, 2)), (0, 0))
    [(0, 0), (0, 1), (0, 2)]
    """
    _check(neighbourhood)
    values = np.asarray(numbers)
    rows, cols = values.shape
    row, col = cell
    if values[row, col] < 1:
        return None
    path = [(row, col)]
    while values[row, col] > 1:
        below = values[row, col] - 1
        for dr, dc in STEPS[:neighbourhood]:
            r, c = row + dr, col + dc
            if not (0 <= r < rows and 0 <= c < cols) or values[r, c] != below:
                continue
            if dr and dc and values[row, c] == OBSTACLE and values[r, col] == OBSTACLE:
                continue
            row, col = r, c
            break
        path.append((row, col))
    return path


def wavefront_path(occupied: ArrayLike, start: tuple[int, int], goal: tuple[int, int],
                   neighbourhood: int = 4) -> list[tuple[int, int]] | None:
    """A shortest path by flooding from the start and descending from the goal (Alg. 7.7).

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        start: (row, column) of the start.
        goal: (row, column) of the goal.
        neighbourhood: 4 or 8.

    Returns:
        the cells from the start to the goal, or None when the wave does not reach the goal.

    >>> wavefront_path(np.array([[0, 1, 0]]), (0, 0), (0, 2)) is None
    True
    """
    down = descend(flood(occupied, start, neighbourhood), goal, neighbourhood)
    return None if down is None else down[::-1]
