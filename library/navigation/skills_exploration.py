"""Sensing module choosing where to explore on the occupancy grid built in the loop (§7.2.5).

`navigation.frontier_explorer` reads the flat grid of `mapping.occupancy_grid` (row-major,
element k·columns + i, probability of occupied) and the robot's position in the map frame, and
writes the point of interest (POI) to drive to next: the nearest frontier cell the flood from
the robot reaches through explored clear cells (see `frontiers`; `frontier_cells` computes it
on lists), away from every POI visited.
Fed to `navigation.grid_planner` as its goal it makes a goal-free explorer: Algorithm 7.11's
loop of checking the map, choosing a POI and driving there, run on the map the robot builds.

When it chooses: on the first step, every `choose_every`-th step after, and at once when the
robot comes within `reach` of the POI, which is then marked visited (at most `points` marks are
kept; a new one replaces the oldest). With `give_up` > 0 a POI the robot does not get nearer
to is abandoned: every choice whose POI lies within `visited_radius` of the one before pursues
the same POI, and when give_up such choices in a row have not brought the robot one cell edge
nearer to it than it has been since the pursuit began, the POI is marked like a visited one
(not counted in `visited`) and the choice is made again at once — a frontier behind furniture
or in a corner the reactive layers keep the robot out of would otherwise be chosen for ever,
and the mission never end. A choice that finds no frontier writes NaN as the POI and
`found` 0; `explored` turns 1 after `patience` such choices in a row — no reachable frontier is
left, the mission's end — and back to 0 should a frontier appear again. A position off the grid
or not finite keeps the last outputs and chooses nothing. Choosing allocates (the flood's
order and the grown obstacles); the steps between choices do not.

>>> grid = [0.2, 0.2, 0.2, 0.5] * 3                    # 4 × 3 cells, the last column unknown
>>> module = FrontierExplorerSkill({"columns": 4, "rows": 3, "points": 2, "resolution": 1.0,
...                                 "clearance": 0.0, "robot_radius": 0.0,
...                                 "visited_radius": 0.5, "reach": 0.3,
...                                 "min_unknown": 2})
>>> out = [0.0] * 5
>>> module.step([grid, 0.5, 1.5], 1.0, out)
>>> out
[2.5, 1.5, 1.0, 0.0, 0.0]
>>> module.step([grid, 2.4, 1.6], 1.0, out)             # reached: marked, the next one
>>> out
[2.5, 2.5, 1.0, 0.0, 1.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library import mathfn
from ib2c.library.mapping.grid_signature import GRID_PARAMS, GRID_SIZES, GridFrame
from ib2c.library.navigation.frontier_cells import FrontierChoice
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module

EXPLORATION_HEADER = "ib2c/skills/exploration_modules.hpp"
"""The C++ counterpart of the exploration skill."""

POINTS = Size("points", doc="capacity of the visited marks, in POIs", range=(1, 4096))
"""The visited marks' capacity, a template argument after the grid's sizes."""


@register
class FrontierExplorerSkill(Module):
    """The next point of interest to explore, on the occupancy grid (see the module doc)."""

    signature = Signature(
        name="navigation.frontier_explorer",
        kind=SkillKind.SENSING,
        doc="Exploration by points of interest on the flat occupancy grid of "
            "mapping.occupancy_grid (book §7.2.5, Algorithm 7.11, flooding §7.2.2): cells below "
            "free_threshold are free, above occupied_threshold obstacles, unknown between; the "
            "robot's footprint (robot_radius) is free. A free cell farther than robot_radius "
            "from every obstacle cell is passable, farther than clearance clear. A flood from "
            "the robot's cell (8 neighbours, into passable cells, into free ones only while not "
            "yet out in the open) finds the nearest clear cell with at least min_unknown "
            "unknown neighbours that lies farther than visited_radius from every POI visited: "
            "the POI. Chooses on the first step, every choose_every-th step and when the robot "
            "comes within reach of the POI (marked visited then). A POI pursued for give_up "
            "choices without getting nearer is marked too, and another chosen. No frontier: "
            "found 0 and the POI NaN; explored 1 after patience such choices in a row.",
        inputs=(
            Port("occupancy", unit="1", range=(0.0, 1.0), shape=("cells",),
                 doc="probability that each cell is occupied, row-major (element "
                     "k·columns + i), 0.5 never observed"),
            Port("x", unit="m", doc="robot x in the map frame"),
            Port("y", unit="m", doc="robot y in the map frame"),
        ),
        outputs=(
            Port("goal_x", unit="m", doc="x of the POI to drive to, NaN without one"),
            Port("goal_y", unit="m", doc="y of the POI to drive to, NaN without one"),
            Port("found", unit="1", range=(0.0, 1.0), doc="1 while a POI is chosen, else 0"),
            Port("explored", unit="1", range=(0.0, 1.0),
                 doc="1 once patience choices in a row found no frontier: nothing reachable "
                     "is left to explore"),
            Port("visited", unit="1", range=(0.0, math.inf), doc="POIs visited so far"),
        ),
        params=GRID_PARAMS + (
            Param("free_threshold", 0.45, range=(0.0, 0.5), unit="1",
                  doc="probability of occupied below which a cell is free"),
            Param("occupied_threshold", 0.65, range=(0.5, 1.0), unit="1",
                  doc="probability of occupied above which a cell is an obstacle"),
            Param("robot_radius", 0.24, range=(0.0, 10.0), unit="m",
                  doc="the footprint counted free, and a free cell whose centre lies within it "
                      "of an obstacle cell's centre is not passable: the flood keeps out of it "
                      "once in the open (the planner's robot_radius)"),
            Param("clearance", 0.3, range=(0.0, 10.0), unit="m",
                  doc="a free cell whose centre lies within it of an obstacle cell's centre "
                      "is not clear: no POI there"),
            Param("min_unknown", 3.0, range=(1.0, 8.0), unit="1",
                  doc="unknown cells among the 8 neighbours that make a clear cell a frontier"),
            Param("visited_radius", 0.5, range=(0.0, 100.0), unit="m",
                  doc="no POI within it of a POI visited before"),
            Param("reach", 0.3, range=(0.0, 100.0), unit="m",
                  doc="the POI counts as visited once the robot is this near it"),
            Param("choose_every", 1.0, range=(1.0, 1e6), unit="1",
                  doc="steps from one choice to the next (reaching the POI chooses at once)"),
            Param("patience", 3.0, range=(1.0, 1e6), unit="1",
                  doc="choices in a row without a frontier before explored turns 1"),
            Param("give_up", 0.0, range=(0.0, 1e6), unit="1",
                  doc="choices in a row of one POI without getting a cell edge nearer to it "
                      "before it is abandoned (marked); 0: never"),
        ),
        sizes=GRID_SIZES + (POINTS,),
        python="ib2c.library.navigation.skills_exploration:FrontierExplorerSkill",
        cpp_header=EXPLORATION_HEADER,
        cpp_class="ib2c::skills::FrontierExplorerModule",
    )

    numpy_ports = False

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        columns, rows, capacity = (int(merged[name]) for name in ("columns", "rows", "points"))
        self._frame = GridFrame(columns, rows)
        self._shape = (rows, columns)
        self._choice = FrontierChoice(columns, rows)
        self._marks = [(math.nan, math.nan)] * capacity
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the marks and the POI; the next step chooses."""
        self._marks[:] = [(math.nan, math.nan)] * len(self._marks)
        self._visited = 0
        self._marked = 0
        self._goal = (math.nan, math.nan)
        self._nearest = math.inf
        self._stalled = 0
        self._misses = 0
        self._steps_since_choice = 0

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Read (occupancy, x, y); write (goal_x, goal_y, found, explored, visited)."""
        x, y = float(inputs[1]), float(inputs[2])
        cell = self._cell(x, y)
        if cell is not None:
            reached = mathfn.hypot(self._goal[0] - x, self._goal[1] - y) <= self.params["reach"]
            if reached:
                self._mark(self._goal)
                self._visited += 1
            if self._steps_since_choice == 0 or reached:
                pursued = self._goal
                self._choose(inputs[0], cell)
                if self._stalls(pursued, x, y):
                    self._mark(self._goal)
                    self._choose(inputs[0], cell)
                self._steps_since_choice = 0
            self._steps_since_choice += 1
            if self._steps_since_choice >= self.params["choose_every"]:
                self._steps_since_choice = 0
        outputs[0], outputs[1] = self._goal
        outputs[2] = 0.0 if math.isnan(self._goal[0]) else 1.0
        outputs[3] = 1.0 if self._misses >= self.params["patience"] else 0.0
        outputs[4] = float(self._visited)

    def _mark(self, point: tuple[float, float]) -> None:
        """Keep `point` among the marks, in place of the oldest once they are full."""
        self._marks[self._marked % len(self._marks)] = point
        self._marked += 1

    def _stalls(self, pursued: tuple[float, float], x: float, y: float) -> bool:
        """Whether the POI just chosen, after `pursued`, is to be abandoned (see the module doc)."""
        p = self.params
        goal_x, goal_y = self._goal
        same = mathfn.hypot(goal_x - pursued[0], goal_y - pursued[1]) <= p["visited_radius"]
        distance = mathfn.hypot(goal_x - x, goal_y - y)
        if not same or distance < self._nearest - p["resolution"]:
            self._nearest, self._stalled = distance, 0   # another POI, or nearer to this one
            return False
        self._stalled += 1
        if p["give_up"] <= 0.0 or self._stalled < p["give_up"]:
            return False
        self._nearest, self._stalled = math.inf, 0
        return True

    def _cell(self, x: float, y: float) -> tuple[int, int] | None:
        p = self.params
        if not (abs(x) <= 1e6 and abs(y) <= 1e6):
            return None
        column = math.floor((x - p["origin_x"]) / p["resolution"])
        row = math.floor((y - p["origin_y"]) / p["resolution"])
        rows, columns = self._shape
        return (row, column) if 0 <= row < rows and 0 <= column < columns else None

    def _choose(self, probability: Sequence[float], cell: tuple[int, int]) -> None:
        placement = tuple(self._frame.update(self.params))
        marks = [mark for mark in self._marks if not math.isnan(mark[0])]
        found = self._choice.choose(probability, cell, self.params, placement, marks)
        if found is None:
            self._goal = (math.nan, math.nan)
            self._misses += 1
            return
        self._misses = 0
        self._goal = (placement[0] + (found[1] + 0.5) * placement[2],
                      placement[1] + (found[0] + 0.5) * placement[2])
