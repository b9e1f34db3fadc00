"""A* over the cells of a grid held as flat rows with a blocked frame, in plain Python.

The search of `astar.grid_astar` (§7.1.1): 8-connected, orthogonal steps 1 and diagonal steps √2
(cell edges), the octile heuristic, ties by the lowest f, then the lowest h, then insertion
order; a diagonal step is refused only when both orthogonal cells it passes between are
blocked. The grid comes as `wall`, one entry per cell of the grid framed by one blocked cell on
every side, row after row (`width` = columns + 2), so no step needs a bounds test. It imports
no numpy, so a controller planning on a list grid loads none.

>>> wall = framed_wall([0, 1, 0, 0, 1, 0, 0, 0, 0], 3, 3)
>>> search = framed_astar(wall, 5, (0, 0), (0, 2))
>>> [(c // 5 - 1, c % 5 - 1) for c in search[0]], round(search[1], 6)
([(0, 0), (1, 0), (2, 1), (1, 2), (0, 2)], 4.828427)
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

DIAGONAL = math.sqrt(2.0)
"""Price of a diagonal grid step [cell edges]."""

DIAGONAL_EXCESS = DIAGONAL - 1.0
"""What a diagonal step costs beyond an orthogonal one [cell edges]."""


def framed_wall(blocked: Sequence, columns: int, rows: int) -> list[bool]:
    """The blocked flags of a row-major grid inside a frame of blocked cells, row after row.

    Args:
        blocked: columns·rows flags, row-major (non-zero: blocked).
        columns: cells per row.
        rows: rows.

    Returns:
        (rows + 2)·(columns + 2) flags.

    >>> framed_wall([0, 1], 2, 1)
    [True, True, True, True, True, False, True, True, True, True, True, True]
    """
    width = columns + 2
    wall = [True] * (width * (rows + 2))
    for row in range(rows):
        first = (row + 1) * width + 1
        wall[first:first + columns] = [bool(v) for v in blocked[row * columns:
                                                                  (row + 1) * columns]]
    return wall


def framed_astar(wall: list[bool], width: int, start: tuple[int, int],
                 goal: tuple[int, int]) -> tuple[list[int], float, int] | None:
    """The shortest 8-connected path between two free cells of a framed grid.

    Args:
        wall: the framed grid's blocked flags (`framed_wall`).
        width: its row length, columns + 2.
        start: (row, column) of the start in the grid (not the frame).
        goal: (row, column) of the goal.

    Returns:
        the path's framed cell indices from start to goal, its cost [cell edges] and the
        number of expansions; None when no path exists.
    """
    closed = bytearray(len(wall))
    cost = [math.inf] * len(wall)
    parent = [-1] * len(wall)
    origin = (start[0] + 1) * width + start[1] + 1
    target = (goal[0] + 1) * width + goal[1] + 1
    goal_row, goal_col = goal[0] + 1, goal[1] + 1
    orthogonal = (1, width, -1, -width)
    # diagonal step and the two orthogonal steps it passes between
    diagonal = ((width + 1, 1, width), (width - 1, -1, width),
                (-width - 1, -1, -width), (-width + 1, 1, -width))
    excess = DIAGONAL_EXCESS
    cost[origin] = 0.0
    rows, cols = abs(start[0] - goal[0]), abs(start[1] - goal[1])
    h = rows + excess * cols if rows > cols else cols + excess * rows
    frontier = [(h, h, 0, origin)]
    pushes = 1
    expanded = 0
    pop, push = heapq.heappop, heapq.heappush
    while frontier:
        cell = pop(frontier)[3]
        if closed[cell]:
            continue
        closed[cell] = True
        expanded += 1
        if cell == target:
            break
        base = cost[cell]
        for step in orthogonal:
            nxt = cell + step
            if wall[nxt] or closed[nxt]:
                continue
            candidate = base + 1.0
            if candidate < cost[nxt]:
                cost[nxt] = candidate
                parent[nxt] = cell
                row, col = divmod(nxt, width)
                dr, dc = abs(row - goal_row), abs(col - goal_col)
                h = dr + excess * dc if dr > dc else dc + excess * dr
                push(frontier, (candidate + h, h, pushes, nxt))
                pushes += 1
        for step, side, other in diagonal:
            nxt = cell + step
            if wall[nxt] or closed[nxt] or (wall[cell + side] and wall[cell + other]):
                continue
            candidate = base + DIAGONAL
            if candidate < cost[nxt]:
                cost[nxt] = candidate
                parent[nxt] = cell
                row, col = divmod(nxt, width)
                dr, dc = abs(row - goal_row), abs(col - goal_col)
                h = dr + excess * dc if dr > dc else dc + excess * dr
                push(frontier, (candidate + h, h, pushes, nxt))
                pushes += 1
    else:
        return None
    cells = [target]
    while cells[-1] != origin:
        cells.append(parent[cells[-1]])
    cells.reverse()
    return cells, cost[target], expanded


def framed_wavefront(wall: list[bool], width: int, start: tuple[int, int],
                     goal: tuple[int, int]) -> list[int] | None:
    """The path of fewest 8-connected steps by the wavefront (§7.2.2, Algorithm 7.7).

    The numbers of `wavefront.flood` (steps from the start plus one; they do not depend on the
    order a wave is stored in), then `wavefront.descend` from the goal: the first neighbour,
    in the order E, S, W, N, SE, SW, NW, NE, numbered one less, a diagonal refused between two
    blocked cells.

    Args:
        wall: the framed grid's blocked flags (`framed_wall`).
        width: its row length, columns + 2.
        start: (row, column) of the start in the grid (not the frame).
        goal: (row, column) of the goal.

    Returns:
        the path's framed cell indices from start to goal; None when the wave does not reach
        the goal (or either is blocked).

    >>> wall = framed_wall([0, 0, 0, 1, 1, 0, 0, 0, 0], 3, 3)
    >>> [(c // 5 - 1, c % 5 - 1) for c in framed_wavefront(wall, 5, (0, 0), (2, 0))]
    [(0, 0), (0, 1), (1, 2), (2, 1), (2, 0)]
    """
    numbers = [-1 if blocked else 0 for blocked in wall]
    origin = (start[0] + 1) * width + start[1] + 1
    target = (goal[0] + 1) * width + goal[1] + 1
    if numbers[origin] < 0 or numbers[target] < 0:
        return None
    orthogonal = (1, width, -1, -width)
    diagonal = ((width + 1, 1, width), (width - 1, -1, width),
                (-width - 1, -1, -width), (-width + 1, 1, -width))
    numbers[origin] = 1
    current = [origin]
    number = 1
    while current and not numbers[target]:
        number += 1
        following = []
        for cell in current:
            for step in orthogonal:
                if not numbers[cell + step]:
                    numbers[cell + step] = number
                    following.append(cell + step)
            for step, side, other in diagonal:
                if not numbers[cell + step] and not (numbers[cell + side] < 0
                                                     and numbers[cell + other] < 0):
                    numbers[cell + step] = number
                    following.append(cell + step)
        current = following
    if not numbers[target]:
        return None
    steps = orthogonal + tuple(step for step, _, _ in diagonal)
    sides = ((0, 0),) * 4 + tuple((side, other) for _, side, other in diagonal)
    path = [target]
    cell = target
    while numbers[cell] > 1:
        below = numbers[cell] - 1
        for step, (side, other) in zip(steps, sides, strict=True):
            if numbers[cell + step] != below:
                continue
            if side and numbers[cell + side] < 0 and numbers[cell + other] < 0:
                continue
            cell += step
            break
        path.append(cell)
    path.reverse()
    return path
