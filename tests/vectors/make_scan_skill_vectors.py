"""Write the shared vectors of the scan skills from the formulas, independently of the library.

    .venv/bin/python tests/vectors/make_scan_skill_vectors.py

writes `tests/vectors/skills/sensing.<skill>.json` for scan_clearances, ring_clearances,
sector_clearance, safety_fence, wall_direction, box_feature, scan_edges and wall_line.

Nothing here imports ib2c. Scans are ray-cast against wall segments of small worlds; the beam
geometry is kept in degrees, so that sector membership is decided exactly on closed intervals
(a beam on a border belongs to both sectors); sums use math.fsum, the split of
split-and-merge is recursive, clusters and histograms are built in other ways than the
library's loops. The skills must agree within the default tolerance of 1e-12.

Definitions (book sections in brackets):
- beam i: direction φᵢ = mount_yaw + first + i·increment in the body frame, from the mount;
  end point p = mount + r·(cos φ, sin φ); NaN or negative: no measurement; +inf: no echo.
- clearance (readings of the simulator): max(|p| − extent(φ), 0), extent the body outline
  circle ∪ centred box along φ; sector value: min over measured beams, NaN when none.
- safety fence (§4.4.1, L8): point (ρ, ϑ) from the body origin in the cone of reach r₀ when
  |ϑ| ≤ arctan(b/(2r₀)); state 2 if ρ < r₀₁ in cone 1, else NaN if a cone has no
  measurement, else 1 if ρ < r₀₂ in cone 2, else 0.
- wall direction (§4.4.2, L9, 4.36–4.39, bin centres in 4.38), room heading (−Φ) mod 90°,
  box feature (L10) with projection bins ⌊v/Δ + ½⌋, edges (L11) with
  |r_{i−1} − 2rᵢ + r_{i+1}| > τ, split-and-merge (§5.1.1, Appendix A) with the corrected
  orthogonal regression γ = ½·atan2(2a, Σ(dx² − dy²)).
"""

from __future__ import annotations

import json
import math
import random
from collections import Counter
from pathlib import Path

OUT = Path(__file__).resolve().parent / "skills"
NAN = float("nan")
INF = float("inf")
MARGIN = 1e-9
"""Discrete decisions (a border, a threshold, the larger of two) must be clear by this much, so
rounding differences between implementations cannot flip them."""


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN (relative beyond 1) of a decision's `border`."""
    if math.isfinite(value) and math.isfinite(border) \
            and abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


def clear_whole(value, what):
    """Fail when `value` lies within MARGIN of a whole number (a bin border of a floor)."""
    clear_of(value, float(round(value)), what)


# --- worlds and scans ---------------------------------------------------------------------

def box_walls(x0, y0, x1, y1):
    """The four walls of an axis-parallel rectangle."""
    return [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]


def cast(walls, ox, oy, angle, max_range):
    """Distance along a ray to the first wall, max_range if none is nearer."""
    dx, dy = math.cos(angle), math.sin(angle)
    best = max_range
    for (ax, ay), (bx, by) in walls:
        ex, ey = bx - ax, by - ay
        det = dx * (-ey) - dy * (-ex)
        if abs(det) < 1e-15:
            continue
        rx, ry = ax - ox, ay - oy
        t = (rx * (-ey) - ry * (-ex)) / det
        u = (dx * ry - dy * rx) / det
        if t > 1e-12 and -1e-12 <= u <= 1 + 1e-12 and t < best:
            best = t
    return best


def laser_scan(walls, pose, mount, first_deg, increment_deg, beams, max_range, noise=0.0,
               seed=0):
    """Ranges of a laser at `mount` (x, y, yaw_deg) on a robot at `pose` (x, y, theta_deg)."""
    rng = random.Random(seed)
    px, py, theta = pose[0], pose[1], math.radians(pose[2])
    ox = px + math.cos(theta) * mount[0] - math.sin(theta) * mount[1]
    oy = py + math.sin(theta) * mount[0] + math.cos(theta) * mount[1]
    ranges = []
    for i in range(beams):
        body = mount[2] + first_deg + i * increment_deg
        r = cast(walls, ox, oy, theta + math.radians(body), max_range)
        if noise and r < max_range:
            r = r + rng.gauss(0.0, noise)
        ranges.append(r)
    return ranges


def laser_params(first_deg, increment_deg, mount=(0.0, 0.0, 0.0)):
    return {"first_angle": math.radians(first_deg), "angle_increment": math.radians(increment_deg),
            "mount_x": mount[0], "mount_y": mount[1], "mount_yaw": math.radians(mount[2])}


def body_directions(first_deg, increment_deg, yaw_deg, beams):
    """Beam directions in the body frame [deg], exact for the whole-degree layouts used."""
    return [yaw_deg + first_deg + i * increment_deg for i in range(beams)]


def wrap_degrees(value):
    """A direction in [−180, 180) [deg]."""
    return (value + 180.0) % 360.0 - 180.0


# --- clearances -----------------------------------------------------------------------------

NAMED = {
    "front": lambda b: -25.0 <= b <= 25.0,
    "front_left": lambda b: 25.0 <= b <= 70.0,
    "left": lambda b: 70.0 <= b <= 110.0,
    "front_right": lambda b: -70.0 <= b <= -25.0,
    "right": lambda b: -110.0 <= b <= -70.0,
    "rear": lambda b: b >= 135.0 or b <= -135.0,
    "nearest": lambda b: True,
}


def extent(direction, radius, half_length, half_width):
    """Distance from the origin to the outline of circle ∪ box along a direction [m]."""
    c, s = abs(math.cos(direction)), abs(math.sin(direction))
    hits = []
    if c > 1e-12:
        hits.append(half_length / c)
    if s > 1e-12:
        hits.append(half_width / s)
    return max(radius, min(hits))


def clearance(r, direction, mount_x, mount_y, body):
    if r == INF:
        return INF
    x = mount_x + r * math.cos(direction)
    y = mount_y + r * math.sin(direction)
    return max(math.hypot(x, y) - extent(direction, *body), 0.0)


def sector_minimum(ranges, degrees, mounts, body, member):
    values = [clearance(r, math.radians(d), mx, my, body)
              for r, d, (mx, my) in zip(ranges, degrees, mounts, strict=True)
              if r >= 0.0 and member(wrap_degrees(d))]
    return min(values) if values else NAN


def named_clearances(ranges, degrees, mounts, body):
    values = {name: sector_minimum(ranges, degrees, mounts, body, member)
              for name, member in NAMED.items()}
    values["sectors"] = list(values.values())
    return values


def custom_member(from_deg, to_deg):
    if to_deg - from_deg >= 360.0:
        return lambda b: True
    width = (to_deg - from_deg) % 360.0
    return lambda b: (b - from_deg) % 360.0 <= width


def body_params(radius=0.0, half_length=0.0, half_width=0.0):
    return {"body_radius": radius, "body_half_length": half_length,
            "body_half_width": half_width}


def scan_clearance_case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0),
                        body=(0.0, 0.0, 0.0)):
    beams = len(ranges_steps[0])
    degrees = body_directions(first_deg, increment_deg, mount[2], beams)
    mounts = [(mount[0], mount[1])] * beams
    return {"name": name,
            "params": {**laser_params(first_deg, increment_deg, mount), **body_params(*body)},
            "steps": [{"inputs": {"ranges": r}, "outputs": named_clearances(r, degrees, mounts,
                                                                            body)}
                      for r in ranges_steps]}


def make_scan_clearances():
    room = box_walls(-3.0, -2.0, 3.0, 2.0)
    corridor = [((-20.0, 0.8), (20.0, 0.8)), ((-20.0, -0.8), (20.0, -0.8))]
    corner = [((1.2, -5.0), (1.2, 0.9)), ((1.2, 0.9), (-5.0, 0.9))]
    ahead = [((1.5, -10.0), (1.5, 10.0))]
    clutter = room + box_walls(1.0, 0.3, 1.4, 0.7)
    cases = [
        scan_clearance_case("wall ahead, 19 beams every 10°, point body",
                            [laser_scan(ahead, (0, 0, 0), (0, 0, 0), -90, 10, 19, 8.0)], -90, 10),
        scan_clearance_case("corridor, 37 beams every 5°, round body",
                            [laser_scan(corridor, (0, 0.1, 0), (0.1, 0, 0), -90, 5, 37, 8.0)],
                            -90, 5, (0.1, 0.0, 0.0), (0.2, 0.0, 0.0)),
        scan_clearance_case("corner, 19 beams over 270°, box body, mount ahead",
                            [laser_scan(corner, (0, 0, 0), (0.15, 0.0, 0), -135, 15, 19, 8.0)],
                            -135, 15, (0.15, 0.0, 0.0), (0.0, 0.3, 0.2)),
        scan_clearance_case("empty scan at max range, 7 beams, circle and box body",
                            [[8.0] * 7], -90, 30, (0.0, 0.0, 0.0), (0.25, 0.3, 0.2)),
        scan_clearance_case(
            "NaN, negative and open beams over two steps, 9 beams every 22.5°",
            [[1.0, NAN, 2.0, NAN, NAN, INF, -1.0, 3.0, NAN],
             [NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN]],
            -90, 22.5, (0.0, 0.0, 0.0), (0.1, 0.0, 0.0)),
        scan_clearance_case(
            "beams on borders belong to both sectors (25° computes just below front_left)",
            [[1.5 if i == 4 else 1.0 if i == 23 else 2.0 if i == 32 else 4.0
              for i in range(37)]], -90, 5),
        scan_clearance_case("full circle of 36 beams, scanner turned 90°",
                            [laser_scan(room, (0.5, -0.3, 20), (0.0, 0.05, 90), -180, 10, 36,
                                        8.0)],
                            -180, 10, (0.0, 0.05, 90.0), (0.18, 0.0, 0.0)),
        scan_clearance_case("room with a box, 181 beams, noisy",
                            [laser_scan(clutter, (0.7, -0.4, 25.25), (0.1, 0, 0), -90, 1, 181,
                                        8.0, 0.005, 1),
                             laser_scan(clutter, (0.8, -0.35, 27.0), (0.1, 0, 0), -90, 1, 181,
                                        8.0, 0.005, 2)],
                            -90, 1, (0.1, 0.0, 0.0), (0.0, 0.25, 0.18)),
    ]
    return cases


def make_ring_clearances():
    room = box_walls(-3.0, -2.0, 3.0, 2.0)
    ahead = [((1.0, -10.0), (1.0, 10.0))]

    def ring_case(name, ranges_steps, first_deg, radius, body):
        count = len(ranges_steps[0])
        degrees = [first_deg + k * 360.0 / count for k in range(count)]
        mounts = [(radius * math.cos(math.radians(d)), radius * math.sin(math.radians(d)))
                  for d in degrees]
        return {"name": name,
                "params": {"first_angle": math.radians(first_deg), "ring_radius": radius,
                           **body_params(*body)},
                "steps": [{"inputs": {"ranges": r},
                           "outputs": named_clearances(r, degrees, mounts, body)}
                          for r in ranges_steps]}

    def ring_scan(walls, pose, first_deg, radius, count):
        px, py, theta = pose[0], pose[1], math.radians(pose[2])
        out = []
        for k in range(count):
            a = theta + math.radians(first_deg + k * 360.0 / count)
            out.append(cast(walls, px + radius * math.cos(a), py + radius * math.sin(a), a, 6.0))
        return out

    return [
        ring_case("wall ahead, 8 sonars", [ring_scan(ahead, (0, 0, 0), 0, 0.2, 8)], 0, 0.2,
                  (0.25, 0.0, 0.0)),
        ring_case("room, 12 sonars from 15°, box body",
                  [ring_scan(room, (0.4, 0.5, 10), 15, 0.22, 12)], 15, 0.22, (0.0, 0.3, 0.25)),
        ring_case("NaN and open sonars, 5 sonars",
                  [[1.0, NAN, 2.0, INF, 0.5], [NAN, NAN, NAN, NAN, NAN]], 0, 0.1,
                  (0.15, 0.0, 0.0)),
        ring_case("corner, 16 sonars", [ring_scan(box_walls(-1.0, -5.0, 0.9, 0.7), (0, 0, 0),
                                                  0, 0.2, 16)], 0, 0.2, (0.2, 0.0, 0.0)),
    ]


def make_sector_clearance():
    room = box_walls(-3.0, -2.0, 3.0, 2.0)

    def case(name, ranges, first_deg, increment_deg, from_deg, to_deg, mount=(0.0, 0.0, 0.0),
             body=(0.0, 0.0, 0.0)):
        beams = len(ranges)
        degrees = body_directions(first_deg, increment_deg, mount[2], beams)
        mounts = [(mount[0], mount[1])] * beams
        return {"name": name,
                "params": {**laser_params(first_deg, increment_deg, mount), **body_params(*body),
                           "from_angle": math.radians(from_deg), "to_angle": math.radians(to_deg)},
                "steps": [{"inputs": {"ranges": ranges}, "outputs": {
                    "clearance": sector_minimum(ranges, degrees, mounts, body,
                                                custom_member(from_deg, to_deg))}}]}

    scan = laser_scan(room, (0.7, -0.4, 25.0), (0, 0, 0), -180, 10, 36, 8.0)
    return [
        case("rear sector across ±180°, 36 beams", scan, -180, 10, 150, -150),
        case("left sector 30°…60°, borders on beams", scan, -180, 10, 30, 60, (0, 0, 0),
             (0.2, 0.0, 0.0)),
        case("narrow sector between two beams", scan, -180, 10, 31, 39),
        case("a beam on the first border (25° computes just below it)",
             [1.0 if i == 23 else 3.0 for i in range(37)], -90, 5, 25, 40),
        case("full circle", scan, -180, 10, -180, 180, (0, 0, 0), (0.0, 0.3, 0.2)),
        case("wall ahead, 11 beams, NaN beam in the sector",
             [3.0, 2.5, 2.0, NAN, 1.6, 1.5, 1.6, 1.8, 2.0, 2.5, 3.0], -50, 10, -20, 20),
    ]


# --- safety fence ---------------------------------------------------------------------------

def fence(ranges, degrees, mount, width, r01, r02):
    half1, half2 = math.atan(width / (2 * r01)), math.atan(width / (2 * r02))
    cone1, cone2 = [], []
    for r, d in zip(ranges, degrees, strict=True):
        if not r >= 0.0:
            continue
        a = math.radians(d)
        if r == INF:
            rho, bearing = INF, math.radians(wrap_degrees(d))
        else:
            x, y = mount[0] + r * math.cos(a), mount[1] + r * math.sin(a)
            rho, bearing = math.hypot(x, y), math.atan2(y, x)
        clear_of(abs(bearing), half1, "bearing at the emergency cone's edge")
        clear_of(abs(bearing), half2, "bearing at the evade cone's edge")
        clear_of(rho, r01, "distance at the emergency reach")
        clear_of(rho, r02, "distance at the evade reach")
        if abs(bearing) <= half1:
            cone1.append(rho)
        if abs(bearing) <= half2:
            cone2.append(rho)
    near1 = min(cone1) if cone1 else NAN
    near2 = min(cone2) if cone2 else NAN
    if any(rho < r01 for rho in cone1):
        state = 2.0
    elif not cone1 or not cone2:
        state = NAN
    else:
        state = 1.0 if any(rho < r02 for rho in cone2) else 0.0
    return {"state": state, "nearest_in_emergency_cone": near1, "nearest_in_evade_cone": near2}


def make_safety_fence():
    def case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0), width=0.6,
             r01=0.5, r02=1.5):
        beams = len(ranges_steps[0])
        degrees = body_directions(first_deg, increment_deg, mount[2], beams)
        return {"name": name,
                "params": {**laser_params(first_deg, increment_deg, mount), "width": width,
                           "emergency_distance": r01, "evade_distance": r02},
                "steps": [{"inputs": {"ranges": r},
                           "outputs": fence(r, degrees, mount, width, r01, r02)}
                          for r in ranges_steps]}

    ahead = lambda d: [((d, -10.0), (d, 10.0))]  # noqa: E731
    room = box_walls(-3.0, -2.0, 3.0, 2.0) + box_walls(1.0, 0.3, 1.4, 0.7)
    return [
        case("walls ahead at 3 m, 1.2 m and 0.4 m, 19 beams every 10°",
             [laser_scan(ahead(d), (0, 0, 0), (0, 0, 0), -90, 10, 19, 8.0)
              for d in (3.0, 1.2, 0.4)], -90, 10),
        case("near point beside the cones only, 13 beams every 15°",
             [[3.0, 3.0, 3.0, 0.3, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0]], -90, 15),
        case("NaN beams: the evade cone unknown, then an emergency",
             [[2.0, 2.0, NAN, 2.0, 2.0], [0.4, NAN, NAN, NAN, 2.0], [NAN] * 5,
              [INF, INF, INF, INF, INF]], -20, 10),
        case("mount ahead and turned, 9 beams, wide vehicle",
             [laser_scan(ahead(1.0), (0, 0, 0), (0.3, 0.05, 10), -50, 12.5, 9, 8.0)],
             -50, 12.5, (0.3, 0.05, 10.0), 1.2, 0.8, 2.0),
        case("room with a box, 181 beams, noisy",
             [laser_scan(room, (0.7, -0.4, 25.25), (0.1, 0, 0), -90, 1, 181, 8.0, 0.005, 3),
              laser_scan(room, (0.2, 0.5, 5.0), (0.1, 0, 0), -90, 1, 181, 8.0, 0.005, 4)],
             -90, 1, (0.1, 0.0, 0.0)),
    ]


# --- points of a scan for the features ---------------------------------------------------

def points_of(ranges, first_deg, increment_deg, mount, max_range=INF):
    """Body-frame points, None where a beam is not a point."""
    out = []
    for r, d in zip(ranges, body_directions(first_deg, increment_deg, mount[2], len(ranges)),
                    strict=True):
        if r >= 0.0 and r < max_range:
            a = math.radians(d)
            out.append((mount[0] + r * math.cos(a), mount[1] + r * math.sin(a)))
        else:
            out.append(None)
    return out


def histogram_direction(ranges, points, step, bin_width, half_window):
    """(Φ, support) from the angle histogram (4.36–4.39, bin centres), NaN without votes."""
    bins = max(1, min(720, round(math.pi / bin_width)))
    width = math.pi / bins
    half_window = min(int(half_window), (bins - 1) // 2)
    step = int(step)
    votes = Counter()
    for i in range(len(points) - step):
        p, q = points[i], points[i + step]
        if p is None or q is None or (p[0] == q[0] and p[1] == q[1]):
            continue
        alpha = math.atan2(p[1] - q[1], p[0] - q[0]) % math.pi
        clear_whole(alpha / width, "line angle at a bin border")
        votes[int(alpha // width) % bins] += 0.5 * (ranges[i] + ranges[i + step])
    total = math.fsum(votes.values())
    if not total > 0:
        return NAN, NAN
    peak = min(votes, key=lambda j: (-votes[j], j))
    for j, n in votes.items():
        if j != peak:
            clear_of(n, votes[peak], "votes of a bin beside the peak")
    window = [(peak + o, votes[(peak + o) % bins]) for o in range(-half_window, half_window + 1)]
    near = math.fsum(n for _, n in window)
    mean = math.fsum(n * (j + 0.5) * width for j, n in window) / near
    return mean % math.pi, near / total


def make_wall_direction():
    def case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0), step=3,
             bin_deg=1.0, half_window=2, max_range=INF):
        params = {**laser_params(first_deg, increment_deg, mount), "step": float(step),
                  "bin_width": math.radians(bin_deg), "half_window": float(half_window)}
        if max_range < INF:
            params["max_range"] = max_range
        steps = []
        for r in ranges_steps:
            pts = points_of(r, first_deg, increment_deg, mount, max_range)
            phi, support = histogram_direction(r, pts, step, math.radians(bin_deg), half_window)
            heading = (-phi) % (math.pi / 2) if phi == phi else NAN
            steps.append({"inputs": {"ranges": r},
                          "outputs": {"direction": phi, "room_heading": heading,
                                      "support": support}})
        return {"name": name, "params": params, "steps": steps}

    slanted = [((2.0 * math.cos(math.radians(-29.5)) - 10 * math.cos(math.radians(60.5)),
                 2.0 * math.sin(math.radians(-29.5)) - 10 * math.sin(math.radians(60.5))),
                (2.0 * math.cos(math.radians(-29.5)) + 10 * math.cos(math.radians(60.5)),
                 2.0 * math.sin(math.radians(-29.5)) + 10 * math.sin(math.radians(60.5))))]
    room = box_walls(-3.0, -2.0, 3.0, 2.0)
    corridor = [((-20.0, 0.8), (20.0, 0.8)), ((-20.0, -0.8), (20.0, -0.8))]
    return [
        case("a wall running at 60.5°, 2 m away, 121 beams", [
            laser_scan(slanted, (0, 0, 0), (0, 0, 0), -98, 1, 121, 8.0)], -98, 1),
        case("room corner, 19 beams every 10°, half bins of 2°", [
            laser_scan(box_walls(-5.0, -5.0, 1.3, 0.9), (0, 0, 12.5), (0, 0, 0), -90, 10, 19,
                       8.0)], -90, 10, step=1, bin_deg=2.0, half_window=1),
        case("corridor, mount turned, max range dropped", [
            laser_scan(corridor, (0, 0.1, 7.3), (0.1, 0.0, 3.0), -90, 2, 91, 8.0)], -90, 2,
             (0.1, 0.0, 3.0), max_range=8.0),
        case("empty scan at max range, then NaN beams", [[8.0] * 15, [NAN] * 15], -90, 12.5,
             max_range=8.0),
        case("room, 181 beams, noisy, NaN and open beams",
             [laser_scan(room, (0.7, -0.4, 25.25), (0, 0, 0), -90, 1, 181, 8.0, 0.005, 5),
              [NAN if i % 17 == 3 else (INF if i % 23 == 5 else r) for i, r in enumerate(
                  laser_scan(room, (0.6, -0.2, 40.0), (0, 0, 0), -90, 1, 181, 8.0, 0.005, 6))]],
             -90, 1, step=4),
    ]


def peak_distance(values, bin_width, min_separation):
    for v in values:
        clear_whole(v / bin_width + 0.5, "projection at a bin border")
    counts = Counter(math.floor(v / bin_width + 0.5) for v in values)
    if not counts:
        return NAN
    first = min(counts, key=lambda j: (-counts[j], j))
    far = [j for j in counts if abs(j - first) * bin_width >= min_separation]
    if not far:
        return NAN
    second = min(far, key=lambda j: (-counts[j], j))
    return abs(second - first) * bin_width


def make_box_feature():
    def case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0), step=3,
             bin_deg=1.0, half_window=2, projection=0.05, separation=0.5, max_range=INF):
        params = {**laser_params(first_deg, increment_deg, mount), "step": float(step),
                  "bin_width": math.radians(bin_deg), "half_window": float(half_window),
                  "projection_bin": projection, "min_separation": separation}
        if max_range < INF:
            params["max_range"] = max_range
        steps = []
        for r in ranges_steps:
            pts = points_of(r, first_deg, increment_deg, mount, max_range)
            phi, _ = histogram_direction(r, pts, step, math.radians(bin_deg), half_window)
            if phi != phi:
                outputs = {"direction": NAN, "extent_along": NAN, "extent_across": NAN}
            else:
                c, s = math.cos(phi), math.sin(phi)
                kept = [p for p in pts if p is not None]
                along = [c * x + s * y for x, y in kept]
                across = [-s * x + c * y for x, y in kept]
                outputs = {"direction": phi,
                           "extent_along": peak_distance(along, projection, separation),
                           "extent_across": peak_distance(across, projection, separation)}
            steps.append({"inputs": {"ranges": r}, "outputs": outputs})
        return {"name": name, "params": params, "steps": steps}

    room = box_walls(-3.0, -2.0, 3.0, 2.0)
    return [
        case("6 m × 4 m room, full circle of 360 beams, heading 25.25°", [
            laser_scan(room, (1.0, -0.5, 25.25), (0, 0, 0), -180, 1, 360, 10.0)], -180, 1,
             bin_deg=0.5),
        case("room, 181 beams ahead, noisy, scanner ahead of the origin", [
            laser_scan(room, (-1.2, 0.3, -10.0), (0.12, 0.0, 0.0), -90, 1, 181, 10.0, 0.005, 7)],
             -90, 1, (0.12, 0.0, 0.0)),
        case("one wall only: no second peak", [
            laser_scan([((1.5, -10.0), (1.5, 10.0))], (0, 0, 7.3), (0, 0, 0), -40, 5, 17, 8.0)],
             -40, 5, step=1, max_range=8.0),
        case("empty scan at max range", [[8.0] * 9], -90, 22.5, max_range=8.0),
        case("corridor end, 37 beams, coarse projection bins", [
            laser_scan(box_walls(-9.0, -0.9, 2.4, 0.9), (0, 0, 3.0), (0, 0, 0), -90, 5, 37,
                       8.0)], -90, 5, step=2, bin_deg=2.0, projection=0.1, separation=1.0),
    ]


def edges(ranges, points, threshold):
    flagged = []
    for i in range(1, len(ranges) - 1):
        if None in (points[i - 1], points[i], points[i + 1]):
            flagged.append(False)
            continue
        second = abs(ranges[i - 1] - 2 * ranges[i] + ranges[i + 1])
        clear_of(second, threshold, "second difference at the threshold")
        flagged.append(second > threshold)
    runs = sum(1 for k, f in enumerate(flagged) if f and (k == 0 or not flagged[k - 1]))
    candidates = [(math.hypot(*points[k + 1]), k + 1) for k, f in enumerate(flagged) if f]
    if not candidates:
        return {"discontinuities": float(runs), "nearest_range": NAN, "nearest_bearing": NAN}
    distance, index = min(candidates)
    for other, k in candidates:
        if k != index:
            clear_of(other, distance, "two edge points equally near")
    x, y = points[index]
    return {"discontinuities": float(runs), "nearest_range": distance,
            "nearest_bearing": math.atan2(y, x)}


def make_scan_edges():
    def case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0),
             threshold=0.3, max_range=INF):
        params = {**laser_params(first_deg, increment_deg, mount), "threshold": threshold}
        if max_range < INF:
            params["max_range"] = max_range
        return {"name": name, "params": params,
                "steps": [{"inputs": {"ranges": r}, "outputs": edges(
                    r, points_of(r, first_deg, increment_deg, mount, max_range), threshold)}
                          for r in ranges_steps]}

    room = box_walls(-3.0, -2.0, 3.0, 2.0) + box_walls(1.0, 0.3, 1.4, 0.7)
    return [
        case("L11 ranges, 10 beams", [[2, 2, 2, 2, 1, 1.1, 1.2, 3, 3, 3.0]], -45, 10,
             threshold=0.5),
        case("catalogue L11 ranges (flags 3, 4, 6, 7), mount ahead breaks the tie",
             [[2, 2, 2, 2, 1, 1, 1, 2, 2, 2.0]], -45, 10, (0.1, 0.0, 0.0), threshold=0.5),
        case("wall ahead: no edges, 19 beams", [
            laser_scan([((1.5, -10.0), (1.5, 10.0))], (0, 0, 0), (0, 0, 0), -45, 5, 19, 8.0)],
             -45, 5),
        case("box in front of a wall, mount ahead", [
            laser_scan([((3.0, -10.0), (3.0, 10.0))] + box_walls(1.0, -0.2, 1.3, 0.25), (0, 0, 0),
                       (0.1, 0.0, 0.0), -30, 3, 21, 8.0)], -30, 3, (0.1, 0.0, 0.0)),
        case("NaN and open beams are not edges", [[2.0, 2.0, NAN, 1.0, 1.0, INF, 1.0, 1.0,
                                                   2.0, 2.0, 2.0]], -50, 10),
        case("empty scan at max range", [[8.0] * 7], -90, 30),
        case("room with a box, 181 beams, noisy", [
            laser_scan(room, (0.7, -0.4, 25.25), (0.1, 0, 0), -90, 1, 181, 8.0, 0.005, 8)],
             -90, 1, (0.1, 0.0, 0.0)),
    ]


# --- split-and-merge ------------------------------------------------------------------------

def regression(pts):
    """Centroid and direction of the orthogonal regression line (5.8–5.16, 5.15 corrected)."""
    n = len(pts)
    xs = math.fsum(p[0] for p in pts) / n
    ys = math.fsum(p[1] for p in pts) / n
    a = math.fsum((x - xs) * (y - ys) for x, y in pts)
    b = math.fsum((x - xs) ** 2 for x, _ in pts) - math.fsum((y - ys) ** 2 for _, y in pts)
    return xs, ys, 0.5 * math.atan2(2 * a, b)


def deviation(pts):
    xs, ys, g = regression(pts)
    return max(abs((y - ys) * math.cos(g) - (x - xs) * math.sin(g)) for x, y in pts)


def split_recursive(pts, q, r, tolerance):
    if r - q < 2:
        return [(q, r)]
    psi = math.atan2(pts[r][1] - pts[q][1], pts[r][0] - pts[q][0])
    h = [abs((pts[k][1] - pts[q][1]) * math.cos(psi) - (pts[k][0] - pts[q][0]) * math.sin(psi))
         for k in range(q + 1, r)]
    worst = max(h)
    clear_of(worst, tolerance, "chord distance at the tolerance")
    if worst <= tolerance:
        return [(q, r)]
    k = q + 1 + h.index(worst)
    for j, other in enumerate(h):
        if j != k - q - 1:
            clear_of(other, worst, "two points equally far from the chord")
    return split_recursive(pts, q, k, tolerance) + split_recursive(pts, k, r, tolerance)


def clusters_of(points, max_gap):
    """Algorithm 5.1 with its counter and loop bugs fixed; bridged outliers stay out."""
    def near(i, j):
        if points[i] is None or points[j] is None:
            return False
        clear_of(math.dist(points[i], points[j]), max_gap, "neighbour gap at max_gap")
        return math.dist(points[i], points[j]) < max_gap

    found, start, n = [], 0, len(points)
    while start < n:
        run, at = [start], start
        while True:
            if at + 1 < n and near(at, at + 1):
                at += 1
            elif at + 2 < n and near(at, at + 2):
                at += 2
            else:
                break
            run.append(at)
        if points[start] is not None:
            found.append(run)
        start = at + 1
    return found


def wall_line(points, max_gap, tolerance, min_points, min_length, side):
    segments = []
    for run in clusters_of(points, max_gap):
        if len(run) < min_points:
            continue
        pts = [points[i] for i in run]
        pieces = []
        for q, r in split_recursive(pts, 0, len(pts) - 1, tolerance):
            if pieces:
                clear_of(deviation(pts[pieces[-1][0]:r + 1]), tolerance,
                         "line deviation at the tolerance")
            if pieces and deviation(pts[pieces[-1][0]:r + 1]) <= tolerance:
                pieces[-1] = (pieces[-1][0], r)
            else:
                pieces.append((q, r))
        for q, r in pieces:
            if r == q:
                continue
            xs, ys, g = regression(pts[q:r + 1])
            nx, ny = -math.sin(g), math.cos(g)

            def foot(p, xs=xs, ys=ys, nx=nx, ny=ny):
                h = (p[0] - xs) * nx + (p[1] - ys) * ny
                return p[0] - h * nx, p[1] - h * ny

            start, end = foot(pts[q]), foot(pts[r])
            length = math.dist(start, end)
            clear_of(length, min_length, "segment length at min_length")
            if length < min_length:
                continue
            ex, ey = end[0] - start[0], end[1] - start[1]
            t = 0.0 if length == 0 else min(1.0, max(0.0, -(start[0] * ex + start[1] * ey)
                                                         / (ex * ex + ey * ey)))
            cx, cy = start[0] + t * ex, start[1] + t * ey
            if (side > 0.5 and cy <= 0) or (side < -0.5 and cy >= 0):
                continue
            angle = g + math.pi if g <= -math.pi / 2 else g
            segments.append((math.hypot(cx, cy), abs(xs * math.sin(g) - ys * math.cos(g)),
                             angle, length))
    if not segments:
        return {"distance": NAN, "angle": NAN, "length": NAN, "segments": 0.0}
    best = min(segments, key=lambda s: s[0])
    for other in segments:
        if other is not best:
            clear_of(other[0], best[0], "two segments equally near")
    return {"distance": best[1], "angle": best[2], "length": best[3],
            "segments": float(len(segments))}


def make_wall_line():
    def case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0),
             max_gap=0.3, tolerance=0.05, min_points=5, min_length=0.3, side=0.0,
             max_range=INF):
        params = {**laser_params(first_deg, increment_deg, mount), "max_gap": max_gap,
                  "tolerance": tolerance, "min_points": float(min_points),
                  "min_length": min_length, "side": side}
        if max_range < INF:
            params["max_range"] = max_range
        return {"name": name, "params": params,
                "steps": [{"inputs": {"ranges": r}, "outputs": wall_line(
                    points_of(r, first_deg, increment_deg, mount, max_range), max_gap, tolerance,
                    min_points, min_length, side)} for r in ranges_steps]}

    corridor = [((-20.0, 0.8), (20.0, 0.85)), ((-20.0, -0.9), (20.0, -0.9))]
    room = box_walls(-3.0, -2.0, 3.0, 2.0) + box_walls(1.0, 0.3, 1.4, 0.7)
    slanted = [((1.2, -3.0), (2.4, 3.0))]
    return [
        case("a slanted wall ahead, 19 beams every 5°", [
            laser_scan(slanted, (0, 0, 0), (0, 0, 0), -45, 5, 19, 8.0)], -45, 5, max_gap=0.5,
             min_points=3),
        case("corridor, left wall only, 91 beams, max range dropped", [
            laser_scan(corridor, (0, 0, 4.0), (0.1, 0.0, 0.0), -90, 2, 91, 8.0)], -90, 2,
             (0.1, 0.0, 0.0), side=1.0, max_range=8.0),
        case("corridor, right wall only", [
            laser_scan(corridor, (0, 0, 4.0), (0.1, 0.0, 0.0), -90, 2, 91, 8.0)], -90, 2,
             (0.1, 0.0, 0.0), side=-1.0, max_range=8.0),
        case("corner, 37 beams every 5°, a NaN beam bridged", [
            [NAN if i == 10 else r for i, r in enumerate(laser_scan(
                [((1.6, -6.0), (1.6, 1.1)), ((1.6, 1.1), (-6.0, 1.1))], (0, 0, 0), (0, 0, 0),
                -90, 5, 37, 8.0))]], -90, 5, max_gap=0.6, min_points=4),
        case("empty scan at max range, then every beam NaN", [[8.0] * 13, [NAN] * 13], -90, 15,
             max_range=8.0),
        case("room with a box, 181 beams, noisy", [
            laser_scan(room, (0.7, -0.4, 25.25), (0.1, 0, 0), -90, 1, 181, 8.0, 0.005, 9),
            laser_scan(room, (-1.5, 1.2, 100.0), (0.1, 0, 0), -90, 1, 181, 8.0, 0.005, 10)],
             -90, 1, (0.1, 0.0, 0.0), max_gap=0.25, tolerance=0.04, min_length=0.5),
    ]


def make_clearance_fusion():
    def fused(first, second):
        values = []
        for a, b in zip(first, second, strict=True):
            measured = [v for v in (a, b) if not math.isnan(v)]
            values.append(min(measured) if measured else NAN)
        outputs = dict(zip(NAMED, values, strict=True))
        outputs["sectors"] = values
        return outputs

    pairs = [
        ("laser ahead, sonar all round",
         [1.0, 2.0, 3.0, 2.5, 0.8, NAN, 0.8], [1.2, 1.5, NAN, 2.0, 1.0, 0.6, 0.6]),
        ("neither sees the rear", [0.5, 0.5, 0.5, 0.5, 0.5, NAN, 0.5],
         [0.7, 0.4, 0.9, 0.3, 0.6, NAN, 0.3]),
        ("ties, zero and open", [0.0, INF, 2.0, 1.0, 1.0, 3.0, 0.0],
         [0.0, 4.0, 2.0, INF, 1.0, INF, 0.0]),
    ]
    return [{"name": name, "params": {}, "dt": 0.02,
             "steps": [{"inputs": {"first": a, "second": b}, "outputs": fused(a, b)},
                       {"inputs": {"first": b, "second": a}, "outputs": fused(b, a)}]}
            for name, a, b in pairs]


# --- writing --------------------------------------------------------------------------------

def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


SOURCES = {
    "scan_clearances": "clearance max(|mount + r·u(φ)| − extent(φ), 0) of the beams in each "
                       "closed sector of the simulator (front |φ| ≤ 25°, …, rear |φ| ≥ 135°), "
                       "body circle ∪ box, min over measured beams, NaN without one",
    "ring_clearances": "as scan_clearances, sonar k at ring_radius·u(φₖ), φₖ = first + k·360°/N",
    "sector_clearance": "as scan_clearances for one closed sector CCW from from_angle to "
                        "to_angle",
    "safety_fence": "book §4.4.1 / L8: cone |ϑ| ≤ arctan(b/(2r₀)) of body-frame points, "
                    "2 emergency, 1 evade, 0 free, NaN when a cone has no measurement",
    "wall_direction": "book §4.4.2 / L9 eqs. 4.34–4.39 with bin centres in 4.38; L10 heading "
                      "(−Φ) mod 90°",
    "box_feature": "book §4.4.2 / L10: projections on the axes aligned with Φ, bins "
                   "⌊v/Δ + ½⌋, distance of the two strongest bins ≥ min_separation apart",
    "scan_edges": "book §4.4.2 / L11: |r_{i−1} − 2rᵢ + r_{i+1}| > τ between three points; "
                  "runs of flagged beams; nearest flagged point",
    "clearance_fusion": "the smaller of two measured clearances per sector, NaN only when "
                        "neither is measured",
    "wall_line": "book §5.1.1 / Appendix A: Algorithm 5.1 (fixed), iterative end-point fit, "
                 "merge, orthogonal regression γ = ½·atan2(2a, b) with b corrected; the "
                 "segment passing nearest the origin",
}


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    makers = {"scan_clearances": make_scan_clearances, "ring_clearances": make_ring_clearances,
              "sector_clearance": make_sector_clearance, "safety_fence": make_safety_fence,
              "wall_direction": make_wall_direction, "box_feature": make_box_feature,
              "scan_edges": make_scan_edges, "wall_line": make_wall_line,
              "clearance_fusion": make_clearance_fusion}
    for name, make in makers.items():
        data = {"skill": f"sensing.{name}",
                "source": f"tests/vectors/make_scan_skill_vectors.py: {SOURCES[name]}",
                "cases": _clean(make())}
        text = json.dumps(data, indent=1, ensure_ascii=False)
        # JSON has no infinity; 1e999 is a valid number that every parser reads as +inf
        text = text.replace("-Infinity", "-1e999").replace("Infinity", "1e999")
        (OUT / f"sensing.{name}.json").write_text(text + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
