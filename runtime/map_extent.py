"""Grids that do not hold the world they are to map: warnings before a run.

A module that builds or reads a grid in world coordinates (`mapping.occupancy`,
`slam.map_matcher`, `navigation.grid_planner`, `navigation.frontier_explorer`, …) declares it
by the params `origin_x`, `origin_y` and `resolution` [m] and the sizes (or params) `columns`
and `rows`. Nothing of
the world outside that rectangle is ever mapped, planned through or explored, and a robot that
starts outside it cannot even begin; the run would go ahead and only its figures would show it.

>>> from ib2c.runtime.world_description import WorldSpec
>>> world = WorldSpec.model_validate({"world": "box", "walls": [
...     {"from": [-3, -3], "to": [3, -3]}, {"from": [3, -3], "to": [3, 3]},
...     {"from": [3, 3], "to": [-3, 3]}, {"from": [-3, 3], "to": [-3, -3]}],
...     "start": [0.0, 0.0, 0.0]})
>>> grid = Grid(("occupancy",), -0.25, -0.25, 9.75, 7.25)
>>> print(grid_warning(grid, world, (-2.0, 0.0)).replace("): ", "):" + chr(10)))
the robot starts at (-2, 0), outside the map of `occupancy` (x -0.25…9.75 m, y -0.25…7.25 m):
it cannot map or plan from there (set their origin_x, origin_y, columns, rows)
>>> print(grid_warning(grid, world, (1.0, 1.0)).split(" beyond")[0])
world `box` reaches x -3.05…3.05 m, y -3.05…3.05 m,
"""

from __future__ import annotations

from dataclasses import dataclass

from ib2c.designer.ir import NetworkIR

GRID_PARAMS = ("origin_x", "origin_y", "columns", "rows", "resolution")
HALF_WALL = 0.05 + 1e-9   # a wall's outer face may stick out of the grid by this much [m]


@dataclass(frozen=True)
class Grid:
    """The rectangle one or more modules' grids cover [m], and the modules."""

    modules: tuple[str, ...]
    low_x: float
    low_y: float
    high_x: float
    high_y: float

    def holds(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether the point lies inside, `margin` [m] of slack allowed."""
        return (self.low_x - margin <= x <= self.high_x + margin
                and self.low_y - margin <= y <= self.high_y + margin)

    def describe(self) -> str:
        """`a`, `b` (x … m, y … m)."""
        names = ", ".join(f"`{name}`" for name in self.modules)
        return (f"{names} (x {self.low_x:g}…{self.high_x:g} m, "
                f"y {self.low_y:g}…{self.high_y:g} m)")


def network_grids(ir: NetworkIR) -> list[Grid]:
    """The distinct grids the network's modules declare, each with the modules sharing it."""
    grids: dict[tuple[float, float, float, float], list[str]] = {}
    for module in ir.modules:
        values = {param.name: param.value for param in module.params
                  if param.element is None and param.name in GRID_PARAMS}
        values.update((name, size) for name, size in module.sizes if name in GRID_PARAMS)
        if len(values) != len(GRID_PARAMS):
            continue
        resolution = float(values["resolution"])
        low_x, low_y = float(values["origin_x"]), float(values["origin_y"])
        extent = (low_x, low_y, low_x + float(values["columns"]) * resolution,
                  low_y + float(values["rows"]) * resolution)
        key = (round(extent[0], 9), round(extent[1], 9), round(extent[2], 9), round(extent[3], 9))
        grids.setdefault(key, []).append(module.name)
    return [Grid(tuple(names), *extent) for extent, names in grids.items()]


def grid_warning(grid: Grid, world, start: tuple[float, float]) -> str | None:
    """Why `grid` cannot hold the run in `world` from `start`, or None when it can.

    The world's extent is that of its obstacles (`WorldGeometry.bounds`); half a wall's width
    over the edge is let pass.
    """
    advice = "(set their origin_x, origin_y, columns, rows)"
    if not grid.holds(*start):
        return (f"the robot starts at ({start[0]:g}, {start[1]:g}), outside the map of "
                f"{grid.describe()}: it cannot map or plan from there {advice}")
    low_x, low_y, high_x, high_y = world.geometry().bounds()
    if grid.holds(low_x, low_y, HALF_WALL) and grid.holds(high_x, high_y, HALF_WALL):
        return None
    return (f"world `{world.world}` reaches x {low_x:.2f}…{high_x:.2f} m, y {low_y:.2f}…"
            f"{high_y:.2f} m, beyond the map of {grid.describe()}: what lies outside is never "
            f"mapped {advice}")


def map_extent_warnings(ir: NetworkIR, world, start: tuple[float, float]) -> list[str]:
    """A warning for every grid of `ir` that does not hold `world` or the start."""
    warnings = (grid_warning(grid, world, start) for grid in network_grids(ir))
    return [warning for warning in warnings if warning is not None]
