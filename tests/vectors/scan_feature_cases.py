"""Vector cases of the scan feature skills (wall direction, box feature, edges, wall line),
beside make_scan_skill_vectors.py, which writes them; the conventions are in its docstring.
"""

from __future__ import annotations

import math
from collections import Counter

from scan_vector_helpers import (  # beside this script
    INF,
    NAN,
    body_directions,
    box_walls,
    clear_of,
    clear_whole,
    laser_params,
    laser_scan,
)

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
