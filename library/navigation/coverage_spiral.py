"""Area covering by following a wall and the painted path, spiralling inwards (Algorithm 7.10).

The book sketches the algorithm for a continuous map (Fig. 7.32); here it runs on a raster map
whose cells the vehicle paints as it drives through them. Painted floor counts as a wall, so
one rule does both of the book's following steps:

1. Start at a wall: from the start the vehicle drives straight on (`heading`) until the next
   cell is blocked, then turns right, so the wall is on its left.
2. Follow: in every cell the vehicle takes the first free, unpainted 4-neighbour in the order
   left, straight on, right, back (relative to its heading). Keeping the wall on the left makes
   it turn into openings of the wall; once the wall gives way to painted floor it follows the
   painted path and spirals inwards; at an obstacle ahead it turns right and follows the new
   wall.
3. Corner points: the book pushes the corner where an obstacle makes the vehicle change
   direction. Here a cell is pushed, with the heading, whenever the vehicle leaves it while an
   unpainted free neighbour remains — every such corner, and also the cells beside which the
   spiral cuts off a pocket of floor (the book does not say how those are found; a corner
   with nothing left around it would only be dropped again when popped, so it is not pushed).
4. No room left: corners are popped until one still has an unpainted free neighbour; the
   vehicle drives to that neighbour (the first in the order left, straight on, right, back of
   the heading stored with the corner) on a shortest 4-connected way over painted cells
   (`coverage.transfer`) and follows on from there.
5. The floor is painted when no corner is left. Since every painted cell next to unpainted free
   floor is on the stack until popped, every free cell connected to the start is painted.

>>> import numpy as np
>>> spiral_coverage(np.zeros((3, 3)), (0, 0)).cells
[(0, 0), (0, 1), (0, 2), (1, 2), (2, 2), (2, 1), (2, 0), (1, 0), (1, 1)]
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from ib2c.library.navigation.coverage import Cell, CoveragePath, begin_path, transfer


def _turns(heading: Cell) -> tuple[Cell, Cell, Cell, Cell]:
    """Steps left, straight on, right and back of a heading (rows grow southwards)."""
    row, column = heading
    return (-column, row), (row, column), (column, -row), (-row, -column)


def spiral_coverage(occupied: ArrayLike, start: Cell, heading: Cell = (0, 1)) -> CoveragePath:
    """Paint every free cell reachable from the start by following walls and painted floor.

    Args:
        occupied: rows × columns, non-zero where a cell is blocked.
        start: (row, column) of the first cell.
        heading: (row, column) step driven from the start towards the first wall, one of
            (0, 1), (1, 0), (0, −1), (−1, 0).

    Returns:
        the driven cells, the transfer legs (drives to popped corners longer than one step)
        and the painted cells; a blocked start paints nothing.

    Raises:
        ValueError: if the heading is not one of the four unit steps.

    >>> import numpy as np
    >>> room = np.zeros((3, 4)); room[1, 1:3] = 1
    >>> result = spiral_coverage(room, (1, 0), heading=(-1, 0))
    >>> result.cells, result.transfers
    ([(1, 0), (0, 0), (0, 1), (0, 2), (0, 3), (1, 3), (2, 3), (2, 2), (2, 1), (2, 0)], [])
    """
    blocked, path = begin_path(occupied, heading)
    cells, transfers, painted = path.cells, path.transfers, path.covered
    if blocked[start]:
        return path

    def open_cell(row: int, column: int) -> bool:
        return (0 <= row < blocked.shape[0] and 0 <= column < blocked.shape[1]
                and not blocked[row, column] and not painted[row, column])

    def open_steps(cell: Cell, direction: Cell) -> list[Cell]:
        return [step for step in _turns(direction)
                if open_cell(cell[0] + step[0], cell[1] + step[1])]

    cell, direction = start, (int(heading[0]), int(heading[1]))
    cells.append(cell)
    painted[cell] = True
    seeking_wall = True
    corners: list[tuple[Cell, Cell]] = []
    while True:
        origin, steps = cell, open_steps(cell, direction)
        if steps and seeking_wall:
            left, ahead, right, back = _turns(direction)
            if ahead not in steps:
                # at the wall: turning right puts it on the left
                seeking_wall = False
            order = (ahead, right, left, back) if seeking_wall else (right, left, back)
            steps = [step for step in order if step in steps]
        while not steps and corners:
            origin, direction = corners.pop()
            steps = open_steps(origin, direction)
        if not steps:
            return path
        if len(steps) > 1:
            corners.append((origin, direction))
        direction = steps[0]
        cell = (origin[0] + direction[0], origin[1] + direction[1])
        if origin == cells[-1]:
            cells.append(cell)
        else:
            transfer(blocked, painted, cells, transfers, cell)
        painted[cell] = True
