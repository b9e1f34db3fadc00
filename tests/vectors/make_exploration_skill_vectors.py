"""Write the shared vectors of the frontier explorer from the definitions, not from the library.

    .venv/bin/python tests/vectors/make_exploration_skill_vectors.py [--check]

writes `tests/vectors/skills/navigation.frontier_explorer.json`; `--check` only compares with
the file on disk. Nothing here imports ib2c: the flood is built wave by wave as lists of cells,
the clear cells come from the disc's definition by comparing every cell with every obstacle,
the frontier test counts the neighbours one by one.

Definitions (book sections in brackets):
- grid: columns × rows cells of edge d, element k·columns + i covering x ∈ [x₀ + i·d, …),
  y likewise with k; a cell is (row k, column i).
- free: P < free_threshold; obstacle: P > occupied_threshold; unknown: neither; then every
  cell that is no obstacle and whose centre lies within robot_radius of the robot's cell's
  centre is free and not unknown (the robot's footprint).
- passable, clear (§7.2.1): a cell free before the footprint was added whose centre lies
  farther than robot_radius (clear: `clearance`) from the centre of every obstacle cell.
- flood (§7.2.2): from the robot's cell to the 8 neighbours, over free cells; a step into a
  cell that is not passable only from a cell that is not passable (the robot's cell counts by
  its own kind). The flood's order: wave by wave, each wave in the order of the cells of the wave
  before it that reach it first, then of the neighbour order E, S, W, N, SE, SW, NW, NE.
- frontier (§7.2.5): a clear cell the flood reaches with at least min_unknown unknown cells
  among its 8 neighbours, whose centre lies farther than visited_radius from every mark.
- the module: chooses on its first step, every choose_every steps and when the robot is within
  `reach` of the point of interest (which is marked first; the marks keep the last `points`);
  the point of interest is the centre of the first frontier cell in the flood's order; none:
  NaN, found 0, and explored 1 once `patience` choices in a row found none. A position off the
  grid chooses nothing.
- giving up (give_up > 0): a choice's point within visited_radius of the point before it goes
  on pursuing; the pursuit's nearest distance starts at the robot's distance from the point
  when a pursuit begins and drops whenever a choice finds the robot more than one cell edge
  nearer than it; give_up choices in a row that do not are the end: the point is marked (not
  counted as visited) and the choice made again at once, the pursuit starting afresh.
Discrete decisions (a threshold, a disc border, a reach, a mark's radius) must be clear by
MARGIN, so rounding cannot flip them.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from freshness import write_or_check  # beside this script

HERE = Path(__file__).resolve().parent
NAN = float("nan")
MARGIN = 1e-9
AROUND = [(dk, di) for dk in (-1, 0, 1) for di in (-1, 0, 1) if dk or di]
MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))
"""(Δk, Δi) of the flood in the documented order E, S, W, N, SE, SW, NW, NE."""


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN of a decision's `border`."""
    if abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


def grid_from_text(lines, free, wall):
    """Probabilities from text rows (row k = 0 first): `#` wall, `?` unknown, `~` observed but
    undecided (0.48), else free; `free` and `wall` are cycled through."""
    probability = []
    for line in lines:
        for n, char in enumerate(line.split()):
            if char == "#":
                probability.append(wall[n % len(wall)])
            elif char == "?":
                probability.append(0.5)
            elif char == "~":
                probability.append(0.48)
            else:
                probability.append(free[n % len(free)])
    return probability


def away_from(cells, obstacles, radius, d):
    """The cells whose centres lie farther than `radius` from every obstacle cell's centre."""
    kept = set()
    for cell in cells:
        near = False
        for obstacle in obstacles:
            distance = math.hypot(cell[0] - obstacle[0], cell[1] - obstacle[1]) * d
            if radius > 0.0:
                clear_of(distance, radius, "cell centre at a radius")
            if distance <= radius if radius > 0.0 else obstacle == cell:
                near = True
                break
        if not near:
            kept.add(cell)
    return kept


def kinds(probability, columns, rows, params, robot):
    """(free, passable, clear, unknown) sets of (k, i) cells by the definitions above."""
    free, obstacles, unknown = set(), set(), set()
    for k in range(rows):
        for i in range(columns):
            p = probability[k * columns + i]
            clear_of(p, params["free_threshold"], "probability at the free threshold")
            clear_of(p, params["occupied_threshold"], "probability at the occupied threshold")
            if p < params["free_threshold"]:
                free.add((k, i))
            if p > params["occupied_threshold"]:
                obstacles.add((k, i))
            if not p < params["free_threshold"] and not p > params["occupied_threshold"]:
                unknown.add((k, i))
    d = params["resolution"]
    passable = away_from(free, obstacles, params["robot_radius"], d)
    clear = away_from(free, obstacles, params["clearance"], d)
    for k in range(rows):
        for i in range(columns):
            distance = math.hypot(k - robot[0], i - robot[1]) * d
            if params["robot_radius"] > 0.0:  # 0 ≤ 0 of the robot's own cell is exact
                clear_of(distance, params["robot_radius"], "cell centre at the footprint's rim")
            if distance <= params["robot_radius"] and (k, i) not in obstacles:
                free.add((k, i))
                unknown.discard((k, i))
    return free, passable, clear, unknown


def flood_order(robot, free, passable, columns, rows):
    """The cells in the order the flood reaches them, wave by wave: each wave in the order of
    the cells of the wave before it that reach it first, then of the neighbour order."""
    order = [robot]
    reached = {robot}
    wave = [robot]
    while wave:
        new = []
        for k, i in wave:
            for dk, di in MOVES:
                cell = (k + dk, i + di)
                if cell in reached or cell not in free:
                    continue
                if not (0 <= cell[0] < rows and 0 <= cell[1] < columns):
                    continue
                if cell in passable or (k, i) not in passable:
                    reached.add(cell)
                    new.append(cell)
        order += new
        wave = new
    return order


def choose(probability, position, marks, params, columns, rows):
    """The point of interest (x, y) or None, by the definitions above."""
    d, x0, y0 = params["resolution"], params["origin_x"], params["origin_y"]
    u, v = (position[0] - x0) / d, (position[1] - y0) / d
    clear_of(u, float(round(u)), "x on a cell border")
    clear_of(v, float(round(v)), "y on a cell border")
    robot = (math.floor(v), math.floor(u))
    free, passable, clear, unknown = kinds(probability, columns, rows, params, robot)
    for cell in flood_order(robot, free, passable, columns, rows):
        if cell not in clear:
            continue
        if sum((cell[0] + dk, cell[1] + di) in unknown for dk, di in AROUND) < \
                params["min_unknown"]:
            continue
        centre = (x0 + (cell[1] + 0.5) * d, y0 + (cell[0] + 0.5) * d)
        near = False
        for mark in marks:
            distance = math.hypot(centre[0] - mark[0], centre[1] - mark[1])
            clear_of(distance, params["visited_radius"], "cell centre at a mark's radius")
            near = near or distance <= params["visited_radius"]
        if not near:
            return centre
    return None


def on_grid(position, params, columns, rows):
    if not (math.isfinite(position[0]) and math.isfinite(position[1])):
        return False
    u = (position[0] - params["origin_x"]) / params["resolution"]
    v = (position[1] - params["origin_y"]) / params["resolution"]
    return 0 <= u < columns and 0 <= v < rows


def run_case(name, params, grid, capacity, positions, grids=None):
    """Simulate the module over the positions; `grids` may give a grid per step."""
    columns, rows = grid["columns"], grid["rows"]
    goal, marks, visited, misses, since = None, [], 0, 0, 0
    nearest, stalled = math.inf, 0
    steps = []
    for n, position in enumerate(positions):
        probability = grids[n] if grids else grid["probability"]
        if on_grid(position, params, columns, rows):
            reached = False
            if goal is not None:
                distance = math.hypot(goal[0] - position[0], goal[1] - position[1])
                clear_of(distance, params["reach"], "position at the reach")
                reached = distance <= params["reach"]
            if reached:
                marks = (marks + [goal])[-capacity:]
                visited += 1
            if since == 0 or reached:
                pursued = goal
                goal = choose(probability, position, marks, params, columns, rows)
                misses = 0 if goal is not None else misses + 1
                if goal is None:
                    nearest, stalled = NAN, 0
                else:
                    distance = math.hypot(goal[0] - position[0], goal[1] - position[1])
                    same = pursued is not None and math.hypot(
                        goal[0] - pursued[0], goal[1] - pursued[1]) <= params["visited_radius"]
                    if not same or distance < nearest - params["resolution"]:
                        nearest, stalled = distance, 0
                    else:
                        stalled += 1
                        if params.get("give_up", 0.0) > 0.0 and stalled >= params["give_up"]:
                            marks = (marks + [goal])[-capacity:]
                            nearest, stalled = math.inf, 0
                            goal = choose(probability, position, marks, params, columns, rows)
                            misses = 0 if goal is not None else misses + 1
                since = 0
            since += 1
            if since >= params["choose_every"]:
                since = 0
        out = {"goal_x": goal[0] if goal else NAN, "goal_y": goal[1] if goal else NAN,
               "found": 1.0 if goal else 0.0,
               "explored": 1.0 if misses >= params["patience"] else 0.0,
               "visited": float(visited)}
        steps.append({"inputs": {"occupancy": probability, "x": position[0],
                                 "y": position[1]}, "outputs": out})
    return {"name": name, "params": params,
            "sizes": {"columns": columns, "rows": rows, "points": capacity},
            "dt": 0.5, "steps": steps}


def explorer_params(grid, **changes):
    params = {"origin_x": grid["origin_x"], "origin_y": grid["origin_y"],
              "resolution": grid["resolution"], "free_threshold": 0.45,
              "occupied_threshold": 0.65, "robot_radius": 0.0, "clearance": 0.0, "min_unknown": 3.0,
              "visited_radius": 0.3, "reach": 0.2, "choose_every": 2.0, "patience": 2.0}
    params.update(changes)
    return params


HOUSE = ["# # # # # # # # # # # # # # # #",
         "# . . . . . # . . . . . ? ? ? #",
         "# . . . . . # . . . . . ? ? ? #",
         "# . . # . . . . . . ~ . ? ? ? #",
         "# . . . . . # . . . . . ? ? ? #",
         "# . . . . . # # # . # # # # # #",
         "# . . . . . # ? ? ? ? ? ? ? ? #",
         "# . . . . . # ? ? ? ? ? ? ? ? #",
         "# # # # # # # # # # # # # # # #"]
"""Two rooms explored and a third one seen into, an unknown room behind a doorway, a pillar
and a cell observed but undecided."""


def make_cases():
    house = {"columns": 16, "rows": 9, "origin_x": 0.07, "origin_y": -0.03, "resolution": 0.2,
             "probability": grid_from_text(HOUSE, (0.1, 0.3, 0.02, 0.44),
                                           (0.9, 0.66, 0.99, 0.75))}

    def at(u, v):
        return (house["origin_x"] + u * 0.2, house["origin_y"] + v * 0.2)

    cases = []
    walk = [at(2.3, 2.6), at(3.4, 3.3), at(5.6, 3.4), at(7.3, 3.6), at(9.6, 3.3), at(10.3, 2.4),
            at(11.4, 2.45), at(9.4, 4.6), at(9.45, 5.4), at(9.6, 6.3)]
    cases.append(run_case("nearest frontier in the open, chosen every second step",
                          explorer_params(house), house, 4, walk))
    cases.append(run_case("clearance 0.25 m: the flood leaves the wall and keeps away from it",
                          explorer_params(house, clearance=0.25, robot_radius=0.25,
                                          choose_every=1.0, min_unknown=2.0),
                          house, 4, [at(6.5, 3.4), at(5.6, 1.5), at(9.5, 4.4), at(1.5, 6.5)]))
    # the robot reaches each point of interest in turn; one mark kept, so the first point's
    # surroundings come back once the second is marked; then the map is explored
    explored = grid_from_text([row.replace("?", ".") for row in HOUSE], (0.1, 0.2), (0.9,))
    cases.append(run_case("a mark kept, reaching each point in turn, then nothing left",
                          explorer_params(house, choose_every=1.0, visited_radius=0.5,
                                          reach=0.25, min_unknown=2.0),
                          house, 1, [at(10.5, 2.5), at(11.55, 3.55), at(9.4, 5.4),
                                     at(9.4, 5.4), at(9.4, 5.4), at(9.4, 5.4)],
                          grids=[house["probability"]] * 3 + [explored] * 3))
    # the laser has not swept the ground under the robot: without its footprint the flood
    # would stop at its own cell
    unswept = list(house["probability"])
    for k in (1, 2, 3):
        for i in (1, 2, 3):
            unswept[k * 16 + i] = 0.5
    cases.append(run_case("unswept ground under the robot: the footprint counts free",
                          explorer_params(house, robot_radius=0.25, clearance=0.25,
                                          choose_every=1.0),
                          house, 4, [at(2.3, 2.6), at(2.4, 2.5)], grids=[unswept] * 2))
    # the robot stands where it does not get nearer: each point is given up after two choices
    # more and the next one chosen at once; walking nearer keeps a point, standing again not
    cases.append(run_case("give up: a point not got nearer to in 2 choices is marked",
                          explorer_params(house, choose_every=1.0, visited_radius=0.5,
                                          reach=0.25, give_up=2.0),
                          house, 8, [at(7.3, 3.6)] * 2 + [at(8.1, 3.5), at(9.4, 3.4)]
                          + [at(9.4, 3.4)] * 6))
    cases.append(run_case("off the grid or unknown: nothing chosen, the last outputs kept",
                          explorer_params(house, choose_every=1.0),
                          house, 4, [at(2.3, 2.6), (NAN, 0.4), (-3.0, 0.4), at(7.3, 3.6)]))
    return cases


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def outputs():
    data = {"skill": "navigation.frontier_explorer",
            "source": "tests/vectors/make_exploration_skill_vectors.py: free, obstacle and "
                      "unknown cells by their thresholds, clear cells by the disc of the "
                      "clearance, the flood as ordered waves with the rule into cells that "
                      "are not clear, the first frontier cell away from the visited marks",
            "cases": _clean(make_cases())}
    return {HERE / "skills" / "navigation.frontier_explorer.json": data}


def main(argv):
    return write_or_check({path: json.dumps(data, indent=1, ensure_ascii=False) + "\n"
                           for path, data in outputs().items()}, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
