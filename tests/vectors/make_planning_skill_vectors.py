"""Write the shared vectors of the grid planner from the definitions, not from the library.

    .venv/bin/python tests/vectors/make_planning_skill_vectors.py [--check]

writes `tests/vectors/skills/navigation.grid_planner.json`; `--check` only compares with the
file on disk. Nothing here imports ib2c: distances come from a plain Dijkstra (A*'s cost is the
shortest path's) and a plain breadth-first search (the wavefront's numbers are step counts).

Definitions (book sections in brackets):
- grid: columns × rows cells of edge d, element k·columns + i covering x ∈ [x₀ + i·d, …),
  y likewise with k; a planner's cell is (row k, column i).
- blocked: P > occupied_threshold, or with unknown_blocked P = 0.5 (never observed); then
  (§7.2.1, configuration space) every cell whose centre lies within robot_radius of a blocked
  cell's centre; the robot's footprint (the cells whose centres lie within robot_radius of
  the robot's cell's centre) is free again unless blocked before growing, and the robot's own
  cell is free.
- moves: the 8 neighbours, orthogonal price 1 and diagonal √2 [cell edges]; a diagonal move
  between two blocked orthogonal cells is refused.
- A* (§7.1.1): the shortest path. Dijkstra from the start and the goal finds it; a case is
  accepted only where it is unique (counted along the shortest-path graph), so the library's
  tie-breaking cannot matter.
- wavefront (Algorithm 7.7, 8 neighbours): breadth-first step numbers from the start; the path
  descends from the goal to the first neighbour numbered one less in the documented order
  E, S, W, N, SE, SW, NW, NE, i.e. (Δk, Δi) = (0,1), (1,0), (0,−1), (−1,0), (1,1), (1,−1),
  (−1,−1), (−1,1).
- waypoints: walking the path from the start, the centre of the first cell whose path length
  since the last waypoint is at least waypoint_spacing, the goal itself last, at most the
  capacity; path_length = the path's length in metres.
- the module: plans on its first step, when replan_every steps have passed since the last plan,
  and when the goal changed; a failed plan keeps nothing. Every step the next waypoint is the
  first one, from the current one on, farther than waypoint_reach (the last one at the end);
  distance and bearing of it and of the one after it (the last again at the end) from the pose.
Discrete decisions (a threshold, a cell border, a disc border, a spacing, a reach) must be
clear by MARGIN, so rounding cannot flip them.
"""

from __future__ import annotations

import heapq
import json
import math
import sys
from collections import deque
from pathlib import Path

from freshness import write_or_check  # beside this script

HERE = Path(__file__).resolve().parent
NAN = float("nan")
MARGIN = 1e-9
SQRT2 = math.sqrt(2.0)
MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))
"""(Δk, Δi) in the documented order E, S, W, N, SE, SW, NW, NE."""


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN of a decision's `border`."""
    if abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


def clear_whole(value, what):
    clear_of(value, float(round(value)), what)


# --- grids ------------------------------------------------------------------------------------

def grid_from_text(lines, free, wall, unknown=0.5):
    """Probabilities from text rows (row k = 0 first): `#` wall, `?` unknown, else free.

    `free` and `wall` are cycled through so the cells do not all hold one value."""
    probability = []
    for line in lines:
        for n, char in enumerate(line.split()):
            if char == "#":
                probability.append(wall[n % len(wall)])
            elif char == "?":
                probability.append(unknown)
            else:
                probability.append(free[n % len(free)])
    return probability


def blocked_cells(probability, columns, rows, params, robot):
    """The blocked (k, i) cells after growing, by the definition above."""
    threshold = params["occupied_threshold"]
    base = set()
    for k in range(rows):
        for i in range(columns):
            p = probability[k * columns + i]
            clear_of(p, threshold, "probability at the threshold")
            if p > threshold or (params["unknown_blocked"] >= 0.5 and p == 0.5):
                base.add((k, i))
    radius, d = params["robot_radius"], params["resolution"]
    if radius <= 0.0:
        grown = set(base)
    else:
        reach = int(radius / d) + 1
        disc = []
        for dk in range(-reach, reach + 1):
            for di in range(-reach, reach + 1):
                distance = math.sqrt(dk * dk + di * di) * d
                clear_of(distance, radius, "cell centre at the robot radius")
                if distance <= radius:
                    disc.append((dk, di))
        grown = {(k, i) for k in range(rows) for i in range(columns)
                 if any((k + dk, i + di) in base for dk, di in disc)}
        grown -= {(robot[0] + dk, robot[1] + di) for dk, di in disc} - base
    grown.discard(robot)
    return grown


def neighbours(cell, blocked, columns, rows):
    """(next cell, price) of every allowed move from `cell`."""
    k, i = cell
    for dk, di in MOVES:
        nk, ni = k + dk, i + di
        if not (0 <= nk < rows and 0 <= ni < columns) or (nk, ni) in blocked:
            continue
        if dk and di and (k, ni) in blocked and (nk, i) in blocked:
            continue
        yield (nk, ni), (SQRT2 if dk and di else 1.0)


def dijkstra(source, blocked, columns, rows):
    distance = {source: 0.0}
    queue = [(0.0, source)]
    done = set()
    while queue:
        cost, cell = heapq.heappop(queue)
        if cell in done:
            continue
        done.add(cell)
        for nxt, price in neighbours(cell, blocked, columns, rows):
            if cost + price < distance.get(nxt, math.inf):
                distance[nxt] = cost + price
                heapq.heappush(queue, (cost + price, nxt))
    return distance


def shortest_path(start, goal, blocked, columns, rows):
    """The unique shortest path (start … goal), None without one; raises when not unique."""
    if goal in blocked:
        return None
    from_start = dijkstra(start, blocked, columns, rows)
    if goal not in from_start:
        return None
    total = from_start[goal]
    to_goal = dijkstra(goal, blocked, columns, rows)
    on_path = [c for c in from_start if abs(from_start[c] + to_goal[c] - total) <= 1e-9]
    count = {start: 1}
    for cell in sorted(on_path, key=from_start.get):
        for nxt, price in neighbours(cell, blocked, columns, rows):
            if nxt in to_goal and abs(from_start[cell] + price + to_goal[nxt] - total) <= 1e-9:
                count[nxt] = count.get(nxt, 0) + count.get(cell, 0)
    if count[goal] != 1:
        raise ValueError(f"fragile vector: {count[goal]} shortest paths to {goal}")
    path = [goal]
    while path[-1] != start:
        cell = path[-1]
        path.append(next(p for p, price in neighbours(cell, blocked, columns, rows)
                         if abs(from_start.get(p, math.inf) + price - from_start[cell]) <= 1e-9))
    return path[::-1]


def wavefront_path(start, goal, blocked, columns, rows):
    """Breadth-first step numbers from the start, descended from the goal in the fixed order."""
    steps = {start: 0}
    queue = deque([start])
    while queue:
        cell = queue.popleft()
        for nxt, _ in neighbours(cell, blocked, columns, rows):
            if nxt not in steps:
                steps[nxt] = steps[cell] + 1
                queue.append(nxt)
    if goal in blocked or goal not in steps:
        return None
    path = [goal]
    while steps[path[-1]] > 0:
        k, i = path[-1]
        for dk, di in MOVES:
            nxt = (k + dk, i + di)
            if steps.get(nxt, -1) != steps[(k, i)] - 1:
                continue
            if dk and di and (k, i + di) in blocked and (k + dk, i) in blocked:
                continue
            path.append(nxt)
            break
    return path[::-1]


# --- the module -------------------------------------------------------------------------------

def cell_of(x, y, params, columns, rows):
    if not (math.isfinite(x) and math.isfinite(y)):
        return None
    u = (x - params["origin_x"]) / params["resolution"]
    v = (y - params["origin_y"]) / params["resolution"]
    clear_whole(u, "x on a cell border")
    clear_whole(v, "y on a cell border")
    i, k = math.floor(u), math.floor(v)
    return (k, i) if 0 <= k < rows and 0 <= i < columns else None


def nearest_free(cell, blocked, columns, rows, reach):
    """The free cell nearest `cell` within `reach` cells (centre to centre), or None."""
    best = None
    span = math.floor(reach)
    for k in range(cell[0] - span, cell[0] + span + 1):
        for i in range(cell[1] - span, cell[1] + span + 1):
            if not (0 <= k < rows and 0 <= i < columns) or (k, i) in blocked:
                continue
            squared = (k - cell[0]) ** 2 + (i - cell[1]) ** 2
            if squared <= reach * reach and (best is None or squared < best[0]):
                best = (squared, (k, i))
    return None if best is None else best[1]


def plan(probability, pose, goal, params, columns, rows, capacity):
    """(waypoints, path length [m]) of one plan, or None."""
    start = cell_of(pose[0], pose[1], params, columns, rows)
    target = cell_of(goal[0], goal[1], params, columns, rows)
    if start is None or target is None:
        return None
    blocked = blocked_cells(probability, columns, rows, params, start)
    if target in blocked:
        # the free cell nearest the goal within goal_tolerance (cell centres; ties: lowest
        # row, then lowest column), its centre the last waypoint
        target = nearest_free(target, blocked, columns, rows,
                              params["goal_tolerance"] / params["resolution"])
        if target is None:
            return None
        goal = (params["origin_x"] + (target[1] + 0.5) * params["resolution"],
                params["origin_y"] + (target[0] + 0.5) * params["resolution"])
    search = wavefront_path if params["method"] >= 0.5 else shortest_path
    cells = search(start, target, blocked, columns, rows)
    if cells is None:
        return None
    d = params["resolution"]
    spacing = params["waypoint_spacing"] / d
    points, length, last = [], 0.0, 0.0
    for j in range(1, len(cells)):
        (k, i), (k0, i0) = cells[j], cells[j - 1]
        length += SQRT2 if k != k0 and i != i0 else 1.0
        if len(points) < capacity and j < len(cells) - 1:
            clear_of(length - last, spacing, "path length at the spacing")
            if length - last >= spacing:
                points.append((params["origin_x"] + (i + 0.5) * d,
                               params["origin_y"] + (k + 0.5) * d))
                last = length
    if len(points) < capacity:
        points.append(goal)
    return points, length * d


def view(pose, point):
    dx, dy = point[0] - pose[0], point[1] - pose[1]
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return math.hypot(dx, dy), math.atan2(c * dy - s * dx, c * dx + s * dy)


def run_case(name, params, grid, capacity, steps_in, grids=None):
    """Simulate the module over the steps; `grids` may give a probability grid per step."""
    columns, rows = grid["columns"], grid["rows"]
    goal_seen, since = (NAN, NAN), 0
    kept, next_index = None, 0
    planned_from = (NAN, NAN)
    steps = []
    for n, (pose, goal) in enumerate(steps_in):
        probability = grids[n] if grids else grid["probability"]
        moved = not (goal[0] == goal_seen[0] and goal[1] == goal_seen[1])
        if since == 0 or moved:
            kept, next_index = plan(probability, pose, goal, params, columns, rows,
                                    capacity), 0
            planned_from = (pose[0], pose[1])
            goal_seen, since = goal, 0
        since += 1
        if since >= params["replan_every"]:
            since = 0
        out = {"distance": NAN, "bearing": NAN, "distance_after": NAN, "bearing_after": NAN,
               "path_length": NAN, "found": 0.0, "path_x": [NAN] * capacity,
               "path_y": [NAN] * capacity, "from_x": NAN, "from_y": NAN, "to_x": NAN,
               "to_y": NAN}
        if kept is not None:
            points, length = kept
            while next_index < len(points) - 1:
                distance = view(pose, points[next_index])[0]
                if math.isnan(distance):
                    break
                clear_of(distance, params["waypoint_reach"], "waypoint at its reach")
                if distance > params["waypoint_reach"]:
                    break
                next_index += 1
            after = min(next_index + 1, len(points) - 1)
            out["distance"], out["bearing"] = view(pose, points[next_index])
            out["distance_after"], out["bearing_after"] = view(pose, points[after])
            out["path_length"], out["found"] = length, 1.0
            start = points[next_index - 1] if next_index else planned_from
            out["from_x"], out["from_y"] = start[0], start[1]
            out["to_x"], out["to_y"] = points[next_index]
            for m, (x, y) in enumerate(points):
                out["path_x"][m], out["path_y"][m] = x, y
        steps.append({"inputs": {"occupancy": probability, "x": pose[0], "y": pose[1],
                                 "theta": pose[2], "goal_x": goal[0], "goal_y": goal[1]},
                      "outputs": out})
    return {"name": name, "params": params,
            "sizes": {"columns": columns, "rows": rows, "waypoints": capacity},
            "dt": 0.1, "steps": steps}


def planner_params(grid, **changes):
    params = {"origin_x": grid["origin_x"], "origin_y": grid["origin_y"],
              "resolution": grid["resolution"], "method": 0.0, "occupied_threshold": 0.65,
              "unknown_blocked": 0.0, "robot_radius": 0.0, "waypoint_spacing": 0.6,
              "waypoint_reach": 0.3, "replan_every": 3.0, "goal_tolerance": 0.0}
    params.update(changes)
    return params


MAZE = ["S . . . . # # # # # # #",
        "# # # # . # . . . . . #",
        "# # # # . # . # # # . #",
        "# . # # . . . # . . . #",
        "# # # # # # # # . # # #",
        "# . . . . . . . . # # #"]
"""Corridors one cell wide (row k = 0 first), a closed pocket at (3, 1): every shortest path
is unique."""

_OPEN = "# " + ". " * 18 + "#"
_WALLED = "# " + ". " * 9 + "# " + ". " * 8 + "#"
ROOM = (["# " * 19 + "#"] + [_OPEN] * 3 + [_WALLED] * 2
        + ["# # # # # # . . . # # ? ? ? # # # # # #"] + [_WALLED] * 3 + [_OPEN] * 3
        + ["# " * 19 + "#"])
"""Four rooms: walls one cell thick, a door three cells wide, a patch never observed in a
wall, passages three cells wide around the middle wall."""


def make_cases():
    cases = []
    maze = {"columns": 12, "rows": 6, "origin_x": -0.1, "origin_y": 0.2, "resolution": 0.25,
            "probability": grid_from_text(MAZE, (0.1, 0.35, 0.02, 0.6, 0.5),
                                          (0.9, 0.66, 0.99, 0.75))}

    def at(u, v, theta=None):
        """A point (or a pose with theta [rad]) u, v cells from the maze's origin."""
        point = (maze["origin_x"] + u * 0.25, maze["origin_y"] + v * 0.25)
        return point if theta is None else (*point, theta)

    goal = at(10.4, 1.7)
    poses = [at(0.3, 0.6, 0.0), at(1.2, 0.55, 0.1), at(2.6, 0.4, 0.4), at(3.7, 0.45, 1.3),
             at(4.2, 1.1, 1.6), at(4.4, 2.4, 0.5), at(5.4, 3.3, -0.9), at(6.3, 2.3, -1.4),
             at(6.6, 1.2, -0.3), at(7.7, 1.4, 0.2)]
    cases.append(run_case("A* along one-cell corridors, replanning every 3 steps",
                          planner_params(maze), maze, 12, [(p, goal) for p in poses]))
    far = at(8.3, 5.6)
    moves = [(poses[0], far), (poses[1], far), (poses[2], far), (poses[3], goal),
             (poses[4], goal), (poses[5], at(1.6, 5.2))]
    cases.append(run_case("A*, the goal moving: planned at once, three waypoints kept",
                          planner_params(maze, waypoint_spacing=0.45, replan_every=10.0),
                          maze, 3, moves))
    fails = [(poses[0], at(6.5, 0.5)), (poses[1], at(6.5, 0.5)), (poses[2], at(1.2, 3.9)),
             ((NAN, 0.5, 0.0), goal), ((-0.4, 0.5, 0.0), goal), (poses[3], goal),
             (poses[4], goal)]
    cases.append(run_case("no path: goal in a wall, in a closed pocket, pose unknown or off "
                          "the grid, then found", planner_params(maze, replan_every=1.0),
                          maze, 12, fails))
    cases.append(run_case("goal in a wall: with goal_tolerance the plan ends at the nearest "
                          "free cell", planner_params(maze, replan_every=1.0,
                                                      goal_tolerance=0.6),
                          maze, 12, [(poses[0], at(6.5, 0.5)), (poses[1], at(6.5, 0.5)),
                                     (poses[2], at(11.5, 3.5))]))
    room = {"columns": 20, "rows": 14, "origin_x": 0.03, "origin_y": -0.04, "resolution": 0.1,
            "probability": grid_from_text(ROOM, (0.2, 0.05, 0.45), (0.95, 0.8, 0.7))}

    def spot(u, v, theta=None):
        point = (room["origin_x"] + u * 0.1, room["origin_y"] + v * 0.1)
        return point if theta is None else (*point, theta)

    start, target = spot(3.3, 2.6, 0.7), spot(15.55, 9.35)
    walks = {"the left": [start, spot(4.6, 3.2, 0.9), spot(5.2, 4.7, 1.2),
                          spot(6.45, 5.6, 1.5)],
             "the right": [spot(12.3, 2.6, 1.1), spot(12.6, 3.2, 1.4), spot(12.2, 4.7, 1.6),
                           spot(12.45, 5.6, 1.2)]}
    for side, walk in walks.items():
        for radius, unknown in ((0.0, 0.0), (0.12, 0.0), (0.0, 1.0), (0.12, 1.0)):
            params = planner_params(room, method=1.0, robot_radius=radius,
                                    unknown_blocked=unknown, waypoint_spacing=0.37,
                                    waypoint_reach=0.13)
            cases.append(run_case(f"wavefront from {side} room, radius {radius} m, unknown "
                                  f"{'blocked' if unknown else 'free'}", params, room, 16,
                                  [(pose, target) for pose in walk]))
    back = planner_params(room, method=1.0, robot_radius=0.12, waypoint_spacing=0.29)
    cases.append(run_case("wavefront back from the upper right room (descending along +x, +y)",
                          back, room, 24, [((*target, -2.4), start[:2]),
                                           (spot(15.1, 9.6, -2.2), start[:2])]))
    params = planner_params(room, method=1.0, robot_radius=0.25, waypoint_spacing=0.33)
    cases.append(run_case("wavefront, radius 0.25 m closes every passage: no path",
                          params, room, 16, [(start, target)]))
    # standing in the grown band by the wall, in the corner of the left room: out through the
    # footprint's cells (0.25 m round the robot), not only its own cell
    corner = [spot(1.4, 1.6, 0.3), spot(2.3, 1.5, 0.6)]
    params = planner_params(room, method=1.0, robot_radius=0.25, waypoint_spacing=0.23,
                            replan_every=1.0)
    cases.append(run_case("wavefront, radius 0.25 m, the robot in the grown band of a corner: "
                          "out through its footprint", params, room, 16,
                          [(pose, spot(6.5, 3.5)) for pose in corner]))
    params = planner_params(room, robot_radius=0.25, waypoint_spacing=0.23, replan_every=1.0)
    cases.append(run_case("A*, radius 0.25 m, the robot in the grown band by a wall: out "
                          "through its footprint", params, room, 16,
                          [(spot(4.5, 1.4, 0.2), spot(7.5, 4.5))]))
    # the map changes between plans: a wall appears across the door
    closed = list(room["probability"])
    for i in (6, 7, 8):
        closed[6 * 20 + i] = 0.9
    params = planner_params(room, method=1.0, waypoint_spacing=0.5, replan_every=2.0)
    cases.append(run_case("wavefront, the door closing on the map between plans", params,
                          room, 6, [(start, target)] * 4,
                          grids=[room["probability"], closed, closed, closed]))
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
    data = {"skill": "navigation.grid_planner",
            "source": "tests/vectors/make_planning_skill_vectors.py: cells above the threshold "
                      "(and unknown ones if asked) grown by the robot's disc; A* paths as the "
                      "unique shortest path of a plain Dijkstra, wavefront paths descended "
                      "from breadth-first step numbers in the order E, S, W, N, SE, SW, NW, "
                      "NE; waypoints every waypoint_spacing of path length, the goal last",
            "cases": _clean(make_cases())}
    return {HERE / "skills" / "navigation.grid_planner.json": data}


def main(argv):
    return write_or_check({path: json.dumps(data, indent=1, ensure_ascii=False) + "\n"
                           for path, data in outputs().items()}, argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
