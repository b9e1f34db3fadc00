"""Area-covering paths on a raster map (§7.2.4, Algorithm 7.8, Figs. 7.28–7.29).

The vehicle drives straight lanes and may turn inside a cell. While it drives a lane, the
free cells of the two parallel lanes beside it that are not yet covered form runs; the start
and end of every run are pushed onto a stack with the direction to drive them later (the
open circles of Fig. 7.28). A lane ends at an obstacle, the map's border or a covered cell;
then points are popped until one is still uncovered, the vehicle drives there through covered
cells (a transfer leg when that takes more than one step) and drives its lane. The area is
covered when the stack is empty.

Choices where the book is silent: a run's start is pushed with the lane's direction and its
end with the opposite one, so the end, on top, continues the meander without a transfer; the
left side's runs are pushed before the right side's; a lane also pushes the free cell behind
its first cell, so no free cell next to a covered one is ever forgotten and every free cell
connected to the start (4-neighbourhood) is covered. Transfer legs are shortest 4-connected
paths over covered cells (`wavefront`). The polygon version (Algorithm 7.9) sweeps the same
way on a lattice aligned with the map's main direction (`coverage_polygon`); the wall-following
spiral (Algorithm 7.10) is `coverage_spiral`.

>>> room = np.zeros((2, 3), dtype=bool)
>>> meander_coverage(room, (0, 0)).cells
[(0, 0), (0, 1), (0, 2), (1, 2), (1, 1), (1, 0)]
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ib2c.library.navigation.wavefront import descend, flood

Cell = tuple[int, int]


@dataclass(frozen=True)
class CoveragePath:
    """Result of covering an area.

    Attributes:
        cells: (row, column) of every cell the vehicle drives through, in order, transfer
            legs included (consecutive cells are 4-neighbours, except diagonal steps inside
            the transfer legs of an 8-connected planner).
        transfers: (first, last) indices into `cells` of every transfer leg, a stretch of more
            than one step through covered cells.
        covered: rows × columns, true for the cells driven through.
    """

    cells: list[tuple[int, int]]
    transfers: list[tuple[int, int]]
    covered: np.ndarray


def _left(heading: tuple[int, int]) -> tuple[int, int]:
    """Heading turned 90° counter-clockwise (rows grow southwards)."""
    return -heading[1], heading[0]


def meander_coverage(occupied: ArrayLike, start: tuple[int, int],
                     heading: tuple[int, int] = (0, 1)) -> CoveragePath:
    """Cover every free cell reachable from the start with straight lanes (Algorithm 7.8).

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        start: (row, column) of the first cell.
        heading: (row, column) step of the first lane, one of (0, 1), (1, 0), (0, −1), (−1, 0).

    Returns:
        the driven cells, the transfer legs and the covered cells; a blocked start covers
        nothing.

    Raises:
        ValueError: if the heading is not one of the four unit steps.

    >>> walls = np.array([[0, 1, 0], [0, 1, 0], [0, 0, 0]])
    >>> result = meander_coverage(walls, (0, 0), heading=(1, 0))
    >>> result.cells, result.transfers
    ([(0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2)], [])
    """
    return sweep(occupied, start, heading, transfer)


def begin_path(occupied: ArrayLike, heading: Cell) -> tuple[np.ndarray, CoveragePath]:
    """Check the first heading and make the blocked cells and an empty path to extend.

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        heading: (row, column) step of the first move.

    Returns:
        the blocked cells (boolean) and a path without cells whose `covered` is all false.

    Raises:
        ValueError: if the heading is not one of the four unit steps.

    >>> blocked, path = begin_path([[0, 1]], (0, -1))
    >>> blocked.tolist(), path.cells, path.covered.tolist()
    ([[False, True]], [], [[False, False]])
    """
    if tuple(heading) not in ((0, 1), (1, 0), (0, -1), (-1, 0)):
        raise ValueError(f"heading must be a unit step along a row or a column, got {heading}")
    blocked = np.asarray(occupied).astype(bool)
    return blocked, CoveragePath([], [], np.zeros_like(blocked))


Transfer = Callable[[np.ndarray, np.ndarray, list[Cell], list[tuple[int, int]], Cell], None]
"""Drives from the last cell of the path to a target through covered cells and appends the leg."""


def sweep(occupied: ArrayLike, start: Cell, heading: Cell, drive: Transfer) -> CoveragePath:
    """Straight lanes with the run ends beside them on a stack (the loop of Algorithm 7.8).

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        start: (row, column) of the first cell.
        heading: (row, column) step of the first lane, one of the four unit steps.
        drive: plans and appends the way to each popped point (e.g. `transfer`).

    Returns:
        the driven cells, the transfer legs and the covered cells; a blocked start covers
        nothing.

    Raises:
        ValueError: if the heading is not one of the four unit steps.

    >>> sweep(np.zeros((1, 3)), (0, 1), (0, 1), transfer).cells
    [(0, 1), (0, 2), (0, 1), (0, 0)]
    """
    blocked, path = begin_path(occupied, heading)
    cells, transfers, covered = path.cells, path.transfers, path.covered
    if blocked[start]:
        return path

    def open_cell(cell: Cell) -> bool:
        row, col = cell
        return (0 <= row < blocked.shape[0] and 0 <= col < blocked.shape[1]
                and not blocked[row, col] and not covered[row, col])

    stack: list[tuple[Cell, Cell]] = [(start, heading)]
    while stack:
        cell, direction = stack.pop()
        if not open_cell(cell):
            continue
        if cells:
            drive(blocked, covered, cells, transfers, cell)
        else:
            cells.append(cell)
        behind = (cell[0] - direction[0], cell[1] - direction[1])
        if open_cell(behind):
            stack.append((behind, (-direction[0], -direction[1])))
        lane = [cell]
        covered[cell] = True
        ahead = (cell[0] + direction[0], cell[1] + direction[1])
        while open_cell(ahead):
            lane.append(ahead)
            covered[ahead] = True
            ahead = (ahead[0] + direction[0], ahead[1] + direction[1])
        cells += lane[1:]
        left = _left(direction)
        for side in (left, (-left[0], -left[1])):
            _push_runs(lane, side, direction, open_cell, stack)
    return path


def _push_runs(lane: list[Cell], side: Cell, direction: Cell, open_cell: Callable[[Cell], bool],
               stack: list[tuple[Cell, Cell]]) -> None:
    """Push start (lane direction) and end (opposite) of each uncovered run beside the lane."""
    run: list[Cell] = []
    ends: list[Cell | None] = [*lane, None]
    for cell in ends:
        beside = None if cell is None else (cell[0] + side[0], cell[1] + side[1])
        if beside is not None and open_cell(beside):
            run.append(beside)
            continue
        if run:
            stack.append((run[0], direction))
            stack.append((run[-1], (-direction[0], -direction[1])))
            run = []


def transfer(blocked: np.ndarray, covered: np.ndarray, cells: list[Cell],
             transfers: list[tuple[int, int]], target: Cell) -> None:
    """Drive from the last cell to `target` on a shortest 4-connected way over covered cells.

    Args:
        blocked: rows × columns, true where a cell is blocked.
        covered: rows × columns, true for the cells driven through so far.
        cells: the path so far; the leg's cells after its last one are appended.
        transfers: (first, last) indices of the legs longer than one step; extended.
        target: (row, column) of an uncovered cell beside the covered area.

    Raises:
        RuntimeError: if the target does not border the covered area reached so far.

    >>> cells, legs = [(0, 0)], []
    >>> transfer(np.zeros((1, 3), bool), np.array([[1, 1, 0]], bool), cells, legs, (0, 2))
    >>> cells, legs
    ([(0, 0), (0, 1), (0, 2)], [(0, 2)])
    """
    passable = ~covered
    passable[target] = False
    leg = descend(flood(passable | blocked, target), cells[-1])
    if leg is None:
        raise RuntimeError("an uncovered point beside the covered area is always reachable")
    if len(leg) > 2:
        transfers.append((len(cells) - 1, len(cells) + len(leg) - 2))
    cells += leg[1:]


def coverage_ratio(occupied: ArrayLike, covered: ArrayLike, start: tuple[int, int]) -> float:
    """Share of the free cells reachable from the start (4-neighbourhood) that are covered.

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        covered: rows × columns, true where the vehicle drove.
        start: (row, column) the reachable area is counted from.

    Returns:
        covered reachable cells / reachable cells [1]; 1.0 when nothing is reachable.

    >>> coverage_ratio(np.zeros((1, 4)), np.array([[1, 1, 0, 0]]), (0, 0))
    0.5
    """
    reachable = flood(occupied, start) > 0
    total = int(reachable.sum())
    return 1.0 if total == 0 else float((np.asarray(covered).astype(bool) & reachable).sum()
                                        / total)
