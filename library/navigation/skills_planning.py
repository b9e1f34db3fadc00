"""Sensing module planning a path on the occupancy grid built in the loop (book §7.1.1, §7.2.2).

`navigation.grid_planner` reads the flat grid of `mapping.occupancy_grid` (row-major, element
k·columns + i, probability of occupied), the robot pose and a goal in the map frame. A plan
(see `grid_plans`) blocks the cells above `occupied_threshold` (and, with `unknown_blocked`,
those never observed), grows them by `robot_radius`, finds a cell path by A* (`method` 0) or
the wavefront (`method` 1) and keeps waypoints `waypoint_spacing` apart along it, the goal last.

When it plans: on the first step, every `replan_every`-th step after, and at once when the goal
moves. Every step, planned or not, advances along the kept plan: the next waypoint is the first
one, from the current one on, farther than `waypoint_reach` from the pose; the last waypoint
stays the next one once reached. So run it on every cycle with `replan_every: N` to track the
plan at the cycle rate and plan at a tenth of it, or with `every: N` to do both less often. A
plan that fails (goal blocked or unreachable, pose or goal off the grid or not finite) drops the
kept plan: `found` 0 and every output NaN. Planning allocates (the search's open list and the
framed grid); tracking the plan between plans does not. The grid, the growth, A* and the
wavefront run on lists (`cell_plans`, `grid_search`), so a controller loads no numpy for it.

>>> grid = [0.1] * 15; grid[2] = grid[7] = 0.9  # a wall at column 2, rows 0 and 1
>>> module = GridPlannerSkill({"columns": 5, "rows": 3, "waypoints": 4, "resolution": 1.0,
...                            "robot_radius": 0.0, "waypoint_spacing": 2.5})
>>> out = [0.0] * 6 + [[0.0] * 4, [0.0] * 4] + [0.0] * 4
>>> module.step([grid, 0.5, 0.5, 0.0, 4.5, 0.5], 0.1, out)
>>> out[6], out[7]
([2.5, 4.5, nan, nan], [2.5, 0.5, nan, nan])
>>> round(out[0], 6), round(out[1], 6), round(out[4], 6), out[5]
(2.828427, 0.785398, 5.656854, 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence
from typing import TYPE_CHECKING

from ib2c.library import mathfn
from ib2c.library.mapping.grid_signature import GRID_PARAMS, GRID_SIZES, GridFrame
from ib2c.library.navigation.cell_plans import (
    block_cells,
    free_footprint,
    grid_cell,
    grow_cells,
    nearest_free_cell,
    path_waypoints,
)
from ib2c.library.navigation.grid_search import framed_astar, framed_wall, framed_wavefront
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module

if TYPE_CHECKING:  # for the display method, which imports numpy when called
    import numpy as np
    from numpy.typing import NDArray

PLANNING_HEADER = "ib2c/skills/planning_modules.hpp"
"""The C++ counterparts of the planning skills."""

WAYPOINTS = Size("waypoints", doc="capacity of the kept plan, in waypoints", range=(1, 4096))
"""The plan's capacity, a template argument after the grid's sizes."""


def waypoint_view(x: float, y: float, theta: float, point_x: float,
                  point_y: float) -> tuple[float, float]:
    """Distance [m] and bearing from the heading [rad] of a point, as `kinematics.relative_target`.

    >>> [round(v, 6) for v in waypoint_view(0.0, 0.0, math.pi / 2, 1.0, 1.0)]
    [1.414214, -0.785398]
    """
    dx = point_x - x
    dy = point_y - y
    cosine, sine = mathfn.cos(theta), mathfn.sin(theta)
    body_x = cosine * dx + sine * dy
    body_y = cosine * dy - sine * dx
    return mathfn.hypot(dx, dy), mathfn.wrap_angle(mathfn.atan2(body_y, body_x))


@register
class GridPlannerSkill(Module):
    """Global planner on the occupancy grid, tracked waypoint by waypoint (see the module doc).

    >>> module = GridPlannerSkill({"columns": 4, "rows": 1, "waypoints": 2, "resolution": 1.0,
    ...                            "robot_radius": 0.0, "waypoint_spacing": 1.0,
    ...                            "waypoint_reach": 0.6})
    >>> out = [0.0] * 6 + [[0.0] * 2, [0.0] * 2] + [0.0] * 4
    >>> module.step([[0.2] * 4, 0.5, 0.5, 0.0, 3.5, 0.5], 0.1, out)
    >>> out[0], out[2], out[6], module.plan_points().tolist()
    (1.0, 2.0, [1.5, 2.5], [[0.5, 0.5], [1.5, 0.5], [2.5, 0.5]])
    >>> module.step([[0.2] * 4, 1.1, 0.5, 0.0, 3.5, 0.5], 0.1, out)  # no plan: advance
    >>> round(out[0], 6), round(out[2], 6)
    (1.4, 1.4)
    """

    signature = Signature(
        name="navigation.grid_planner",
        kind=SkillKind.SENSING,
        doc="Global path planner on the flat occupancy grid of mapping.occupancy_grid (book "
            "§7.1.1 A*, §7.2.2 wavefront, §7.2.1 grown obstacles): cells above "
            "occupied_threshold (with unknown_blocked also those never observed, 0.5) are "
            "obstacles, grown by robot_radius; the robot's footprint (the cells whose centres "
            "lie within robot_radius of its cell's centre) is free unless they are obstacles, "
            "and its cell is free. method 0 plans by A* (shortest 8-connected path), 1 by the "
            "wavefront (fewest 8-connected steps). "
            "Waypoints lie waypoint_spacing apart along the path, the goal last. Plans on the "
            "first step, every replan_every-th step and when the goal moves; every step "
            "advances to the first waypoint farther than waypoint_reach. A goal in a blocked "
            "cell is replaced by the nearest free cell within goal_tolerance. No path: found "
            "0, the other outputs NaN.",
        inputs=(
            Port("occupancy", unit="1", range=(0.0, 1.0), shape=("cells",),
                 doc="probability that each cell is occupied, row-major (element "
                     "k·columns + i), 0.5 never observed"),
            Port("x", unit="m", doc="robot x in the map frame"),
            Port("y", unit="m", doc="robot y in the map frame"),
            Port("theta", unit="rad", doc="robot heading in the map frame, CCW from the x axis"),
            Port("goal_x", unit="m", doc="goal x in the map frame"),
            Port("goal_y", unit="m", doc="goal y in the map frame"),
        ),
        outputs=(
            Port("distance", unit="m", range=(0.0, math.inf),
                 doc="distance to the next waypoint, NaN without a plan"),
            Port("bearing", unit="rad", range=(-math.pi, math.pi),
                 doc="bearing of the next waypoint from the heading, CCW, NaN without a plan"),
            Port("distance_after", unit="m", range=(0.0, math.inf),
                 doc="distance to the waypoint after the next one (the last one at the end)"),
            Port("bearing_after", unit="rad", range=(-math.pi, math.pi),
                 doc="bearing of the waypoint after the next one from the heading"),
            Port("path_length", unit="m", range=(0.0, math.inf),
                 doc="length of the planned cell path, NaN without a plan"),
            Port("found", unit="1", range=(0.0, 1.0), doc="1 while a plan is kept, else 0"),
            Port("path_x", unit="m", shape=("waypoints",),
                 doc="x of the kept plan's waypoints in order, NaN after the last"),
            Port("path_y", unit="m", shape=("waypoints",),
                 doc="y of the kept plan's waypoints in order, NaN after the last"),
            Port("from_x", unit="m", doc="x where the current segment starts: the waypoint "
                 "before the next one, or where the plan started; NaN without a plan"),
            Port("from_y", unit="m", doc="y where the current segment starts"),
            Port("to_x", unit="m", doc="x of the next waypoint, where the segment ends (for "
                 "navigation.path_tracker)"),
            Port("to_y", unit="m", doc="y of the next waypoint"),
        ),
        params=GRID_PARAMS + (
            Param("method", 0.0, range=(0.0, 1.0), unit="1",
                  doc="0 A* (shortest path), 1 wavefront (fewest steps)"),
            Param("occupied_threshold", 0.65, range=(0.0, 1.0), unit="1",
                  doc="probability of occupied above which a cell is an obstacle"),
            Param("unknown_blocked", 0.0, range=(0.0, 1.0), unit="1",
                  doc="1: a cell never observed (0.5 or NaN) is an obstacle; 0: it is free"),
            Param("robot_radius", 0.2, range=(0.0, 10.0), unit="m",
                  doc="obstacles grow by it: a cell whose centre lies within it of an "
                      "obstacle cell's centre is blocked"),
            Param("waypoint_spacing", 0.5, range=(1e-3, 1000.0), unit="m",
                  doc="path length between waypoints"),
            Param("waypoint_reach", 0.25, range=(0.0, 1000.0), unit="m",
                  doc="a waypoint this near the pose counts as reached"),
            Param("replan_every", 10.0, range=(1.0, 1e6), unit="1",
                  doc="steps from one plan to the next (the goal moving plans at once)"),
            Param("goal_tolerance", 0.0, range=(0.0, 100.0), unit="m",
                  doc="a goal in a blocked cell is planned to the nearest free cell this near "
                      "it (cell centres), whose centre is then the last waypoint; 0: no path"),
        ),
        sizes=GRID_SIZES + (WAYPOINTS,),
        python="ib2c.library.navigation.skills_planning:GridPlannerSkill",
        cpp_header=PLANNING_HEADER,
        cpp_class="ib2c::skills::GridPlannerModule",
    )

    numpy_ports = False

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        columns, rows, capacity = (int(merged[name]) for name in ("columns", "rows",
                                                                   "waypoints"))
        self._frame = GridFrame(columns, rows)
        self._obstacles = bytearray(columns * rows)
        self._blocked = bytearray(columns * rows)
        self._xs = [math.nan] * capacity
        self._ys = [math.nan] * capacity
        self._start = (math.nan, math.nan)
        self._goal = (math.nan, math.nan)
        self._count = 0
        self._next = 0
        self._steps_since_plan = 0
        self._length = math.nan
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the plan; the next step plans."""
        self._drop()
        self._goal = (math.nan, math.nan)
        self._steps_since_plan = 0

    def _drop(self) -> None:
        for index in range(len(self._xs)):
            self._xs[index] = self._ys[index] = math.nan
        self._count = 0
        self._next = 0
        self._length = math.nan

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Read (occupancy, x, y, theta, goal_x, goal_y); write the outputs in port order."""
        x, y, theta, goal_x, goal_y = (float(v) for v in inputs[1:6])
        moved = not (goal_x == self._goal[0] and goal_y == self._goal[1])
        if self._steps_since_plan == 0 or moved:
            self._plan(inputs[0], x, y, goal_x, goal_y)
            self._steps_since_plan = 0
        self._steps_since_plan += 1
        if self._steps_since_plan >= self.params["replan_every"]:
            self._steps_since_plan = 0
        self._advance(x, y)
        self._write(outputs, x, y, theta)

    def _plan(self, occupancy: Sequence[float], x: float, y: float, goal_x: float,
              goal_y: float) -> None:
        p = self.params
        self._drop()
        self._goal = (goal_x, goal_y)
        placement = tuple(self._frame.update(p))
        columns, rows = self._frame.columns, self._frame.rows
        start = grid_cell(x, y, placement, (rows, columns))
        goal = grid_cell(goal_x, goal_y, placement, (rows, columns))
        if start is None or goal is None:
            return
        blocked = self._blocked
        block_cells(occupancy, p["occupied_threshold"], p["unknown_blocked"] >= 0.5,
                    self._obstacles)
        grow_cells(self._obstacles, columns, rows, p["robot_radius"], placement[2], blocked)
        free_footprint(blocked, self._obstacles, columns, rows, start, p["robot_radius"],
                       placement[2])
        blocked[start[0] * columns + start[1]] = 0  # the robot stands there
        target = (goal_x, goal_y)
        if blocked[goal[0] * columns + goal[1]]:
            near = nearest_free_cell(blocked, columns, rows, goal,
                                     p["goal_tolerance"] / placement[2])
            if near is None:
                return
            goal = near
            target = (placement[0] + (goal[1] + 0.5) * placement[2],
                      placement[1] + (goal[0] + 0.5) * placement[2])
        cells = self._cells(start, goal)
        if cells is None:
            return
        self._count, steps = path_waypoints(cells, placement, p["waypoint_spacing"],
                                            target, self._xs, self._ys)
        self._length = steps * placement[2]
        self._start = (x, y)

    def _cells(self, start: tuple[int, int], goal: tuple[int, int]) -> list | None:
        """The cell path by the method param: the wavefront (1) or A* (0)."""
        columns, rows = self._frame.columns, self._frame.rows
        wall, width = framed_wall(self._blocked, columns, rows), columns + 2
        if self.params["method"] >= 0.5:
            found = framed_wavefront(wall, width, start, goal)
        else:
            searched = framed_astar(wall, width, start, goal)
            found = None if searched is None else searched[0]
        if found is None:
            return None
        return [(cell // width - 1, cell % width - 1) for cell in found]

    def _advance(self, x: float, y: float) -> None:
        reach = self.params["waypoint_reach"]
        while self._next < self._count - 1 and mathfn.hypot(
                self._xs[self._next] - x, self._ys[self._next] - y) <= reach:
            self._next += 1

    def _write(self, outputs: MutableSequence, x: float, y: float, theta: float) -> None:
        outputs[6][:] = self._xs
        outputs[7][:] = self._ys
        outputs[4] = self._length
        outputs[5] = 1.0 if self._count else 0.0
        if not self._count:
            outputs[0] = outputs[1] = outputs[2] = outputs[3] = math.nan
            outputs[8] = outputs[9] = outputs[10] = outputs[11] = math.nan
            return
        if self._next:
            outputs[8] = self._xs[self._next - 1]
            outputs[9] = self._ys[self._next - 1]
        else:
            outputs[8], outputs[9] = self._start
        outputs[10], outputs[11] = self._xs[self._next], self._ys[self._next]
        after = min(self._next + 1, self._count - 1)
        outputs[0], outputs[1] = waypoint_view(x, y, theta, self._xs[self._next],
                                               self._ys[self._next])
        outputs[2], outputs[3] = waypoint_view(x, y, theta, self._xs[after], self._ys[after])

    def plan_points(self) -> NDArray[np.float64]:
        """The kept plan for display: the pose it was planned from, then its waypoints.

        Returns:
            (n, 2) points (x [m], y [m]) in the map frame; (0, 2) without a plan.
        """
        import numpy as np

        if not self._count:
            return np.zeros((0, 2))
        return np.array([self._start] + list(zip(self._xs[:self._count],
                                                 self._ys[:self._count], strict=True)))
