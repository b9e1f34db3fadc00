"""Write the shared vectors of the map-building skills from the formulas, not from the library.

    .venv/bin/python tests/vectors/make_mapping_skill_vectors.py

writes `tests/vectors/skills/mapping.occupancy_grid.json` and `mapping.sector_map.json`.

Nothing here imports ib2c. Scans are ray-cast against the walls of small rooms. The cells a
beam passes through come from a cell-stepping walk (Amanatides–Woo: advance to whichever grid
line the ray meets next), not from the library's sorted crossings; every decision (a grid line
near an end point, two crossings at almost one point, a sector border, a window border, a
distance at its limit) must be clear by MARGIN, so rounding cannot flip it.

Definitions (book sections in brackets):
- grid: columns × rows cells of edge d, row-major, element k·columns + i covering
  x ∈ [x₀ + i·d, x₀ + (i+1)·d), y likewise with k.
- laser: beam j along θ + mount_yaw + first + j·increment from the mount (x, y) + R(θ)·m; NaN
  or negative: no measurement (skipped), +inf or ≥ max_range: no echo, free up to max_range.
- occupancy grid (§5.2, 5.44–5.46): the end cell of a beam with an echo is a hit, every other
  cell it passes through a miss; per scan L ← clamp(L + hits·l_occ + misses·l_free),
  P = 1 − 1/(1 + eᴸ); known = cells ever hit or missed / cells.
- sector map (§5.3, A15): sector s = [start + s·Δφ, start + (s+1)·Δφ), start = −span/2,
  Δφ = span/sectors, of the bearing of each beam's end point from the body origin; nearest
  echo per sector; clearance = max(r − k(φ), 0), k the body outline circle ∪ box; +inf without
  an echo, NaN without a measurement. ARTOS update: +1 hit in the cell of each sector's echo,
  +1 miss in each cell whose centre is in the window (|Δx| ≤ w_x, |Δy| ≤ w_y), in a measured
  sector and nearer than its echo (max_range without one); counters = hits − misses.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

OUT = Path(__file__).resolve().parent / "skills"
NAN = float("nan")
INF = float("inf")
MARGIN = 1e-9
"""Discrete decisions must be clear by this much (relative beyond 1)."""


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN of a decision's `border`."""
    if abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


def clear_whole(value, what):
    """Fail when `value` lies within MARGIN of a whole number (a grid line, a sector border)."""
    clear_of(value, float(round(value)), what)


# --- worlds and scans ---------------------------------------------------------------------

def box_walls(x0, y0, x1, y1):
    """The four walls of an axis-parallel rectangle."""
    return [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]


ROOM = box_walls(0.0, 0.0, 4.0, 3.0) + box_walls(2.55, 1.05, 3.05, 1.45)
"""A 4 m × 3 m room with a box standing in it."""


def cast(walls, ox, oy, angle):
    """Distance along a ray to the first wall (+inf when none)."""
    dx, dy = math.cos(angle), math.sin(angle)
    best = INF
    for (ax, ay), (bx, by) in walls:
        ex, ey = bx - ax, by - ay
        det = -dx * ey + dy * ex
        if abs(det) < 1e-15:
            continue
        rx, ry = ax - ox, ay - oy
        t = (-rx * ey + ry * ex) / det
        u = (dx * ry - dy * rx) / det
        if t > 1e-12 and -1e-12 <= u <= 1 + 1e-12 and t < best:
            best = t
    return best


def scanner(pose, mount):
    """Scanner position (x, y) in the map frame of a robot at pose (x, y, θ [rad])."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return pose[0] + c * mount[0] - s * mount[1], pose[1] + s * mount[0] + c * mount[1]


def beam_angles(first_deg, increment_deg, beams):
    """Beam directions in the body frame [rad]."""
    return [math.radians(first_deg + j * increment_deg) for j in range(beams)]


def laser_scan(pose, mount, angles):
    """Ranges of the room scan from a robot at `pose` with the scanner at mount (x, y, yaw)."""
    ox, oy = scanner(pose, mount)
    return [cast(ROOM, ox, oy, pose[2] + mount[2] + a) for a in angles]


def laser_params(first_deg, increment_deg, mount):
    return {"first_angle": math.radians(first_deg), "angle_increment": math.radians(increment_deg),
            "mount_x": mount[0], "mount_y": mount[1], "mount_yaw": mount[2]}


# --- occupancy grid -------------------------------------------------------------------------

def walk(start, end, grid):
    """The cells (i, k) from the start's cell to the end's, stepping grid line by grid line."""
    x0, y0, d = grid["origin_x"], grid["origin_y"], grid["resolution"]
    ux, uy = (start[0] - x0) / d, (start[1] - y0) / d
    vx, vy = (end[0] - x0) / d, (end[1] - y0) / d
    for value, what in ((ux, "start x"), (uy, "start y"), (vx, "end x"), (vy, "end y")):
        clear_whole(value, what)
    i, k = math.floor(ux), math.floor(uy)
    last = (math.floor(vx), math.floor(vy))
    dx, dy = vx - ux, vy - uy
    step_i, step_k = (1 if dx > 0 else -1), (1 if dy > 0 else -1)
    next_x = ((i + (dx > 0)) - ux) / dx if dx else INF
    next_y = ((k + (dy > 0)) - uy) / dy if dy else INF
    delta_x, delta_y = (abs(1.0 / dx) if dx else INF), (abs(1.0 / dy) if dy else INF)
    cells = [(i, k)]
    while (i, k) != last:
        if next_x < 1.0 and next_y < 1.0:
            clear_of(next_x, next_y, "crossings (a lattice corner)")
        if next_x < next_y:
            i += step_i
            next_x += delta_x
        else:
            k += step_k
            next_y += delta_y
        cells.append((i, k))
        assert len(cells) < 100000
    return cells


def occupancy_scan(state, grid, pose, ranges, params):
    """Add one scan to `state` (log-odds and observed flags per cell) as the definitions say."""
    columns, rows = grid["columns"], grid["rows"]
    if not all(math.isfinite(v) for v in pose):
        return
    mount = (params["mount_x"], params["mount_y"])
    start = scanner(pose, mount)
    hits = [0] * (columns * rows)
    misses = [0] * (columns * rows)
    angles = beam_angles(params["first_deg"], params["increment_deg"], len(ranges))
    for r, angle in zip(ranges, angles, strict=True):
        if not r >= 0.0:
            continue
        echo = r < params["max_range"]
        reach = r if echo else params["max_range"]
        world = pose[2] + params["mount_yaw"] + angle
        end = (start[0] + reach * math.cos(world), start[1] + reach * math.sin(world))
        cells = walk(start, end, grid)
        for n, (i, k) in enumerate(cells):
            if not (0 <= i < columns and 0 <= k < rows):
                continue
            if echo and n == len(cells) - 1:
                hits[k * columns + i] += 1
            else:
                misses[k * columns + i] += 1
    low, high = params["lowest_log_odds"], params["highest_log_odds"]
    for cell in range(columns * rows):
        if hits[cell] or misses[cell]:
            value = state["log_odds"][cell] + hits[cell] * params["hit_log_odds"] \
                + misses[cell] * params["miss_log_odds"]
            state["log_odds"][cell] = min(max(value, low), high)
            state["observed"][cell] = True


def occupancy_case(name, grid, laser, extra, poses, scans):
    """One case: a scan per pose, the expected probabilities and known fraction after each."""
    params = {"max_range": 8.0, "hit_log_odds": 0.85, "miss_log_odds": -0.4,
              "lowest_log_odds": -4.0, "highest_log_odds": 4.0, **extra}
    mount = laser["mount"]
    model = {**params, "first_deg": laser["first"], "increment_deg": laser["increment"],
             "mount_x": mount[0], "mount_y": mount[1], "mount_yaw": mount[2]}
    cells = grid["columns"] * grid["rows"]
    state = {"log_odds": [0.0] * cells, "observed": [False] * cells}
    steps = []
    for pose, ranges in zip(poses, scans, strict=True):
        occupancy_scan(state, grid, pose, ranges, model)
        probability = [1.0 - 1.0 / (1.0 + math.exp(v)) for v in state["log_odds"]]
        steps.append({"inputs": {"ranges": ranges, "x": pose[0], "y": pose[1], "theta": pose[2]},
                      "outputs": {"occupancy": probability,
                                  "known": sum(state["observed"]) / cells}})
    return {"name": name,
            "params": {**laser_params(laser["first"], laser["increment"], mount), **params,
                       "origin_x": grid["origin_x"], "origin_y": grid["origin_y"],
                       "resolution": grid["resolution"]},
            "sizes": {"beams": len(scans[0]), "columns": grid["columns"], "rows": grid["rows"]},
            "dt": 0.1, "steps": steps}


def make_occupancy_grid():
    cases = []
    # by hand: heading 90°, beam at −90° → along +x from x = 0.7 to 2.3 on row 2 of 0.5 m cells
    grid = {"columns": 6, "rows": 4, "origin_x": 0.0, "origin_y": 0.0, "resolution": 0.5}
    laser = {"first": -90.0, "increment": 90.0, "mount": (0.0, 0.0, 0.0)}
    cases.append(occupancy_case("one beam along a row, one without a measurement, then none",
                                grid, laser, {"max_range": 4.0},
                                [(0.7, 1.2, math.pi / 2)] * 2, [[1.6, NAN], [NAN, -1.0]]))
    # from outside the grid: the beams enter it on the way
    grid = {"columns": 6, "rows": 4, "origin_x": 0.0, "origin_y": 0.0, "resolution": 0.5}
    laser = {"first": -1.3, "increment": 1.1, "mount": (0.0, 0.0, 0.0)}
    cases.append(occupancy_case("robot outside the grid", grid, laser, {"max_range": 20.0},
                                [(-2.03, 0.71, math.radians(4.0))], [[4.23, 4.61, 30.0]]))
    # room scans with an offset, yawed mount; the third pose is unknown (map unchanged)
    grid = {"columns": 18, "rows": 14, "origin_x": -0.23, "origin_y": -0.21, "resolution": 0.25}
    laser = {"first": -133.7, "increment": 9.9, "mount": (0.11, 0.04, math.radians(5.0))}
    angles = beam_angles(laser["first"], laser["increment"], 28)
    poses = [(1.03, 1.21, math.radians(20.0)), (1.62, 1.93, math.radians(-35.0)),
             (NAN, 1.0, 0.0), (2.21, 0.67, math.radians(100.0))]
    scans = []
    for n, pose in enumerate(poses):
        ranges = laser_scan(pose, laser["mount"], angles) if math.isfinite(pose[0]) \
            else [1.0] * len(angles)
        ranges[3 + n] = NAN
        ranges[9 + n] = -1.0
        ranges[15 + n] = INF
        scans.append(ranges)
    cases.append(occupancy_case("room scans from three poses and an unknown one", grid, laser,
                                {"max_range": 2.6}, poses, scans))
    # the same scan again and again until the log-odds reach their clamps
    grid = {"columns": 5, "rows": 3, "origin_x": -0.4, "origin_y": -1.45, "resolution": 1.0}
    laser = {"first": -20.0, "increment": 20.0, "mount": (0.0, 0.0, 0.0)}
    pose = (0.13, 0.08, math.radians(3.0))
    ranges = [3.1, 2.7, INF]
    cases.append(occupancy_case("repeated scan reaching the clamps", grid, laser,
                                {"max_range": 3.6, "hit_log_odds": 1.3, "miss_log_odds": -0.7,
                                 "lowest_log_odds": -2.0, "highest_log_odds": 2.5},
                                [pose] * 6, [ranges] * 6))
    return cases


# --- sector map -----------------------------------------------------------------------------

def outline(direction, body):
    """Distance from the body origin to the outline circle ∪ box along a direction [m]."""
    radius, half_length, half_width = body
    c, s = abs(math.cos(direction)), abs(math.sin(direction))
    sides = [half_length / c] if c > 1e-12 else []
    sides += [half_width / s] if s > 1e-12 else []
    return max(radius, min(sides))


def sector_of(bearing, start, width, count):
    """Sector of a bearing [rad], None outside; fails near a border."""
    offset = bearing - start
    while offset < 0.0:
        offset += 2.0 * math.pi
    while offset >= 2.0 * math.pi:
        offset -= 2.0 * math.pi
    clear_whole(offset / width, "bearing at a sector border")
    index = int(offset // width)
    return index if index < count else None


def sector_case(name, layout, laser, body, grid, window, max_range, poses, scans):
    """One case: the sector outputs and the ARTOS counters after each scan."""
    sectors, span = layout
    start, width = -0.5 * span, span / sectors
    columns, rows, d = grid["columns"], grid["rows"], grid["resolution"]
    hits = [0] * (columns * rows)
    misses = [0] * (columns * rows)
    angles = beam_angles(laser["first"], laser["increment"], len(scans[0]))
    mount = laser["mount"]
    steps = []
    for pose, ranges in zip(poses, scans, strict=True):
        nearest = [INF] * sectors
        bearing = [NAN] * sectors
        measured = [False] * sectors
        for r, angle in zip(ranges, angles, strict=True):
            if not r >= 0.0:
                continue
            direction = mount[2] + angle
            if r == INF:
                radius, towards = INF, math.atan2(math.sin(direction), math.cos(direction))
            else:
                px = mount[0] + r * math.cos(direction)
                py = mount[1] + r * math.sin(direction)
                radius, towards = math.hypot(px, py), math.atan2(py, px)
            s = sector_of(towards, start, width, sectors)
            if s is None:
                continue
            measured[s] = True
            if r < max_range:
                if nearest[s] < INF:
                    clear_of(radius, nearest[s], "two echoes of a sector")
                if radius < nearest[s]:
                    nearest[s], bearing[s] = radius, towards
        clearances, bearings = [], []
        for s in range(sectors):
            if not measured[s]:
                clearances.append(NAN)
                bearings.append(NAN)
            elif nearest[s] == INF:
                clearances.append(INF)
                bearings.append(start + width * (s + 0.5))
            else:
                clearances.append(max(nearest[s] - outline(bearing[s], body), 0.0))
                bearings.append(bearing[s])
        finite = [(c, s) for s, c in enumerate(clearances) if c == c]
        best = min(finite, default=(NAN, -1), key=lambda item: item[0])
        if best[1] >= 0 and best[0] < INF:
            for c, s in finite:
                if s != best[1]:
                    clear_of(c, best[0], "two nearest sectors")
        if all(math.isfinite(v) for v in pose):
            x, y, theta = pose
            for s in range(sectors):
                if nearest[s] == INF:
                    continue
                wx = (x + nearest[s] * math.cos(bearing[s] + theta) - grid["origin_x"]) / d
                wy = (y + nearest[s] * math.sin(bearing[s] + theta) - grid["origin_y"]) / d
                clear_whole(wx, "echo x at a grid line")
                clear_whole(wy, "echo y at a grid line")
                i, k = math.floor(wx), math.floor(wy)
                if 0 <= i < columns and 0 <= k < rows:
                    hits[k * columns + i] += 1
            for k in range(rows):
                for i in range(columns):
                    dx = grid["origin_x"] + (i + 0.5) * d - x
                    dy = grid["origin_y"] + (k + 0.5) * d - y
                    clear_of(abs(dx), window[0], "window x")
                    clear_of(abs(dy), window[1], "window y")
                    if abs(dx) > window[0] or abs(dy) > window[1]:
                        continue
                    s = sector_of(math.atan2(dy, dx) - theta, start, width, sectors)
                    if s is None or not measured[s]:
                        continue
                    limit = nearest[s] if nearest[s] < INF else max_range
                    distance = math.hypot(dx, dy)
                    clear_of(distance, limit, "cell centre at its sector's limit")
                    if distance < limit:
                        misses[k * columns + i] += 1
        steps.append({"inputs": {"ranges": ranges, "x": pose[0], "y": pose[1], "theta": pose[2]},
                      "outputs": {"clearances": clearances, "bearings": bearings,
                                  "nearest": best[0],
                                  "nearest_bearing": bearings[best[1]] if best[1] >= 0 else NAN,
                                  "counters": [float(h - m) for h, m in
                                               zip(hits, misses, strict=True)]}})
    return {"name": name,
            "params": {**laser_params(laser["first"], laser["increment"], mount),
                       "body_radius": body[0], "body_half_length": body[1],
                       "body_half_width": body[2], "origin_x": grid["origin_x"],
                       "origin_y": grid["origin_y"], "resolution": d, "span": span,
                       "max_range": max_range, "window_x": window[0], "window_y": window[1]},
            "sizes": {"beams": len(scans[0]), "sectors": sectors, "columns": columns,
                      "rows": rows},
            "dt": 0.1, "steps": steps}


def make_sector_map():
    cases = []
    grid = {"columns": 18, "rows": 14, "origin_x": -0.23, "origin_y": -0.21, "resolution": 0.25}
    # the text's layout: 48 sectors of 5° over −120°…+120°, a box body, laser on the centre
    laser = {"first": -118.6, "increment": 3.13, "mount": (0.0, 0.0, 0.0)}
    angles = beam_angles(laser["first"], laser["increment"], 77)
    poses = [(1.03, 1.21, math.radians(20.0)), (1.62, 1.93, math.radians(-35.0)),
             (NAN, 0.0, 0.0)]
    scans = [laser_scan(pose, laser["mount"], angles) if math.isfinite(pose[0])
             else laser_scan(poses[1], laser["mount"], angles) for pose in poses]
    cases.append(sector_case("48 sectors of 5° in a room, box body, then an unknown pose",
                             (48, math.radians(240.0)), laser, (0.0, 0.31, 0.19), grid,
                             (1.37, 1.13), 3.3, poses, scans))
    # the figure's layout: 24 sectors over 120°, an offset mount, a round body, gaps in the scan
    laser = {"first": -58.6, "increment": 4.7, "mount": (0.17, 0.03, math.radians(-4.0))}
    angles = beam_angles(laser["first"], laser["increment"], 26)
    poses = [(2.21, 0.67, math.radians(100.0)), (0.81, 2.37, math.radians(-60.0))]
    scans = []
    for n, pose in enumerate(poses):
        ranges = laser_scan(pose, laser["mount"], angles)
        ranges[2 + n] = NAN
        ranges[7] = -0.5
        ranges[12 + n] = INF
        scans.append(ranges)
    cases.append(sector_case("24 sectors over 120°, offset mount, round body, gaps",
                             (24, math.radians(120.0)), laser, (0.23, 0.0, 0.0), grid,
                             (2.09, 1.61), 2.4, poses, scans))
    return cases


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


SOURCES = {
    "occupancy_grid": "book §5.2, 5.44–5.46: cells stepped line by line along each measured "
                      "beam, the echo's cell a hit, the others misses, no echo free up to "
                      "max_range; L ← clamp(L + hits·l_occ + misses·l_free) per scan, "
                      "P = 1 − 1/(1 + eᴸ)",
    "sector_map": "book §5.3 / A15: nearest echo per polar sector of the end points' bearings "
                  "from the body origin, clearance r − k(φ) ≥ 0, ARTOS two-step update "
                  "(echo cell +1 hit, window cell centres nearer than the sector's echo or "
                  "max_range +1 miss), counters hits − misses",
}


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, make in {"occupancy_grid": make_occupancy_grid,
                       "sector_map": make_sector_map}.items():
        data = {"skill": f"mapping.{name}",
                "source": f"tests/vectors/make_mapping_skill_vectors.py: {SOURCES[name]}",
                "cases": _clean(make())}
        text = json.dumps(data, indent=1, ensure_ascii=False)
        # JSON has no infinity; 1e999 is a valid number that every parser reads as +inf
        text = text.replace("-Infinity", "-1e999").replace("Infinity", "1e999")
        (OUT / f"mapping.{name}.json").write_text(text + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
