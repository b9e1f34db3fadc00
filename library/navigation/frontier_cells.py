"""The choice of `navigation.frontier_explorer` on a flat row-major grid, in plain Python.

What `frontiers` does with numpy arrays, cell by cell as the C++ `FrontierExplorerModule` does
it, so that a controller exploring on a list grid loads no numpy: free and obstacle cells by
the thresholds, the obstacles grown by the robot radius (passable) and by the clearance
(clear, `cell_plans.grow_cells`), the robot's body made free; then a first-in first-out flood
from the robot's cell over the free cells (neighbours E, S, W, N, SE, SW, NW, NE; a passable
cell is left only for passable ones), and the first cell it reaches that is clear, has at least
`min_unknown` unknown neighbours and lies farther than `visited_radius` from every mark. The
flood stops there: a frontier near the robot costs only the cells nearer than it.

>>> choice = FrontierChoice(4, 3)
>>> grid = [0.2, 0.2, 0.2, 0.5] * 3        # the last column unknown
>>> params = {"free_threshold": 0.45, "occupied_threshold": 0.65, "robot_radius": 0.0,
...           "clearance": 0.0, "min_unknown": 2, "visited_radius": 0.5}
>>> choice.choose(grid, (1, 0), params, (0.0, 0.0, 1.0), [])
(1, 2)
>>> choice.choose(grid, (1, 0), params, (0.0, 0.0, 1.0), [(2.5, 1.5)])  # SE before NE
(2, 2)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ib2c.library.navigation.cell_plans import grow_cells

Cell = tuple[int, int]

STEPS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))
"""Neighbour steps (row, column) of the flood: E, S, W, N, then SE, SW, NW, NE."""


class FrontierChoice:
    """The work grids of a frontier choice, allocated once.

    Args:
        columns: cells along x.
        rows: cells along y.
    """

    def __init__(self, columns: int, rows: int) -> None:
        cells = columns * rows
        self.columns, self.rows = columns, rows
        self._free = bytearray(cells)
        self._obstacles = bytearray(cells)
        self._passable = bytearray(cells)
        self._clear = bytearray(cells)
        self._reached = bytearray(cells)
        self._queue = [0] * cells
        self._robot = (0, 0)
        self._resolution_squared = 1.0
        self._radius_squared = 0.0
        # per cell its neighbours in the flood's order, framed by the grid's edges
        self._neighbours = [tuple((row + dr) * columns + column + dc for dr, dc in STEPS
                                  if 0 <= row + dr < rows and 0 <= column + dc < columns)
                            for row in range(rows) for column in range(columns)]

    def choose(self, probability: Sequence[float], robot: Cell, params: Mapping[str, float],
               placement: tuple[float, float, float],
               marks: Sequence[tuple[float, float]]) -> Cell | None:
        """The (row, column) of the point of interest, None when no frontier is reached.

        Args:
            probability: probability of occupied per cell, row-major [1].
            robot: (row, column) of the robot's cell.
            params: free_threshold, occupied_threshold [1], robot_radius, clearance [m],
                min_unknown [1], visited_radius [m].
            placement: origin_x [m], origin_y [m] and cell edge [m].
            marks: (x [m], y [m]) of the POIs visited.
        """
        columns = self.columns
        self._robot = robot
        self._classify(probability, params, placement[2])
        reached, queue, free, passable = self._reached, self._queue, self._free, self._passable
        neighbours = self._neighbours
        reached[:] = bytes(len(reached))
        start = robot[0] * columns + robot[1]
        queue[0] = start
        reached[start] = 1
        head, tail = 0, 1
        test = self._chosen_test(probability, params, placement, marks)
        if test(start):
            return robot
        while head < tail:
            cell = queue[head]
            head += 1
            from_open = passable[cell]
            for following in neighbours[cell]:
                if reached[following] or not free[following] or not (
                        passable[following] or not from_open):
                    continue
                reached[following] = 1
                queue[tail] = following
                tail += 1
                if test(following):
                    return divmod(following, columns)
        return None

    def _classify(self, probability: Sequence[float], params: Mapping[str, float],
                  resolution: float) -> None:
        cells = len(self._free)
        low, high = params["free_threshold"], params["occupied_threshold"]
        # the comparisons run over the whole grid in C: value < low as low > value (False for
        # NaN, as the C++ comparison), value > high as high < value
        free = self._free
        free[:] = bytes(map(low.__gt__, probability))
        obstacles = self._obstacles
        obstacles[:] = bytes(map(high.__lt__, probability))
        columns, rows = self.columns, self.rows
        passable, clear = self._passable, self._clear
        grow_cells(obstacles, columns, rows, params["robot_radius"], resolution, passable)
        grow_cells(obstacles, columns, rows, params["clearance"], resolution, clear)
        # free and not grown, a byte per cell: the grids as integers, one AND-NOT each
        ones = int.from_bytes(b"\x01" * cells, "little")
        free_bits = int.from_bytes(free, "little")
        passable[:] = (free_bits & (int.from_bytes(passable, "little") ^ ones)).to_bytes(
            cells, "little")
        clear[:] = (free_bits & (int.from_bytes(clear, "little") ^ ones)).to_bytes(
            cells, "little")
        radius = params["robot_radius"]
        self._resolution_squared = resolution * resolution
        self._radius_squared = radius * radius
        # the body: cells whose centres lie within the radius of the robot's cell's centre
        reach = int(radius / resolution) + 1
        row, column = self._robot
        for r in range(max(row - reach, 0), min(row + reach + 1, rows)):
            for c in range(max(column - reach, 0), min(column + reach + 1, columns)):
                cell = r * columns + c
                if not obstacles[cell] and self._body_holds(r, c):
                    free[cell] = 1

    def _body_holds(self, row: int, column: int) -> bool:
        dr, dc = row - self._robot[0], column - self._robot[1]
        return float(dr * dr + dc * dc) * self._resolution_squared <= self._radius_squared

    def _chosen_test(self, probability: Sequence[float], params: Mapping[str, float],
                     placement: tuple[float, float, float],
                     marks: Sequence[tuple[float, float]]):
        """The test of a reached cell: clear, enough unknown neighbours, away from the marks."""
        columns = self.columns
        clear, neighbours = self._clear, self._neighbours
        low, high = params["free_threshold"], params["occupied_threshold"]
        min_unknown = params["min_unknown"]
        origin_x, origin_y, resolution = placement
        limit = params["visited_radius"] * params["visited_radius"]
        body_holds = self._body_holds

        def chosen(cell: int) -> bool:
            if not clear[cell]:
                return False
            around = 0
            for other in neighbours[cell]:
                value = probability[other]
                # the robot's body is known free, whatever the laser has not yet swept
                if not (value < low or value > high) and not body_holds(*divmod(other,
                                                                                 columns)):
                    around += 1
            if around < min_unknown:
                return False
            row, column = divmod(cell, columns)
            x = origin_x + (column + 0.5) * resolution
            y = origin_y + (row + 0.5) * resolution
            for mark_x, mark_y in marks:
                dx, dy = x - mark_x, y - mark_y
                if dx * dx + dy * dy <= limit:
                    return False
            return True

        return chosen
