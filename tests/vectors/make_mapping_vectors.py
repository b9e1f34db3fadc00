"""Generate the shared vectors of the mapping library in `tests/vectors/mapping/`.

One file per computation: `occupancy.update`, `sector_map.artos_update`,
`sector_map.tiles`, `lines.regression` and `lines.segmentation`. This script imports nothing
from `ib2c`, and every expected value takes another route than the library does:

- occupancy update: every (beam, tile) pair is tested on its own by clipping the beam's
  segment to the tile's square (Liang–Barsky); a tile is crossed when the clipped piece has
  positive length. The library instead lists grid-line crossings per ray, sorted. The end
  tile is the tile holding the end point; NaN, inf or ranges at or beyond the maximum range
  clear up to the maximum range without a hit;
- ARTOS two-step update: a plain loop over tiles and sectors in Python floats (the library
  works on whole arrays); the catalogue case (A15) is checked against its printed table;
- sector tiles: the catalogue's relative offset form mδ − ε_M ≤ r cos(·) < (m+1)δ − ε_M,
  solved for m from the tile M of the kinematic centre, instead of one floor of the absolute
  coordinate;
- regression line: the eigenvector of the smaller eigenvalue of the scatter matrix is the
  normal (the library solves the quadratic 5.14–5.16); the end-point shift projects the end
  points onto the chord's parallel through the centre of gravity (the library moves them by
  h_s along the normal, 5.17–5.21 corrected);
- segmentation: Algorithm 5.1 with the catalogue's corrections, written out 1-based as in
  the book, on the catalogue scan and on seeded random scans.

Tolerances: 1e-12 for coordinates and directions (relative beyond magnitude 1); counters
and indices are exact.

Run: `.venv/bin/python tests/vectors/make_mapping_vectors.py` (`--check` only compares).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
from freshness import write_or_check  # beside this script
from vector_json import plain  # beside this script

HERE = Path(__file__).resolve().parent / "mapping"


# ---------------------------------------------------------------- occupancy grid (A13)
def _clipped_length(x0, y0, x1, y1, box) -> float:
    """Length of the part of segment (x0, y0)–(x1, y1) inside box (xmin, ymin, xmax, ymax)."""
    t_low, t_high = 0.0, 1.0
    dx, dy = x1 - x0, y1 - y0
    for p, q in ((-dx, x0 - box[0]), (dx, box[2] - x0), (-dy, y0 - box[1]), (dy, box[3] - y0)):
        if p == 0.0:
            if q < 0.0:
                return 0.0
            continue
        t = q / p
        if p < 0.0:
            t_low = max(t_low, t)
        else:
            t_high = min(t_high, t)
    return max(0.0, t_high - t_low) * math.hypot(dx, dy)


def _occupancy_scan(shape, d, origin, pose, angles, ranges, max_range, hits, misses):
    x, y, heading = pose
    for phi, r in zip(angles, ranges, strict=True):
        echo = math.isfinite(r) and r < max_range
        reach = r if echo else max_range
        ex, ey = x + reach * math.cos(phi + heading), y + reach * math.sin(phi + heading)
        end_i = math.floor((ex - origin[0]) / d)
        end_k = math.floor((ey - origin[1]) / d)
        for i in range(shape[0]):
            for k in range(shape[1]):
                box = (origin[0] + i * d, origin[1] + k * d,
                       origin[0] + (i + 1) * d, origin[1] + (k + 1) * d)
                is_end = (i, k) == (end_i, end_k)
                if echo and is_end:
                    hits[i][k] += 1
                elif is_end or _clipped_length(x, y, ex, ey, box) > 1e-9 * d:
                    misses[i][k] += 1


def occupancy_update() -> dict:
    rng = np.random.default_rng(511)
    cases = []
    specs = [((12, 9), 0.5, (-3.0, -2.0), 5.0), ((16, 16), 0.25, (-2.0, -2.0), 3.0),
             ((7, 5), 1.0, (0.0, 0.0), 10.0)]
    for shape, d, origin, max_range in specs:
        scans = []
        hits = [[0] * shape[1] for _ in range(shape[0])]
        misses = [[0] * shape[1] for _ in range(shape[0])]
        log_odds = [[0.0] * shape[1] for _ in range(shape[0])]
        for _ in range(3):
            pose = [float(rng.uniform(origin[0] + 0.3 * shape[0] * d,
                                      origin[0] + 0.7 * shape[0] * d)),
                    float(rng.uniform(origin[1] + 0.3 * shape[1] * d,
                                      origin[1] + 0.7 * shape[1] * d)),
                    float(rng.uniform(-math.pi, math.pi))]
            angles = np.sort(rng.uniform(-math.pi, math.pi, 13)).tolist()
            ranges = rng.uniform(0.05, 1.3 * max_range, 13).tolist()
            ranges[0], ranges[1] = math.nan, math.inf
            before = [[0.85 * h - 0.4 * m for h, m in zip(hr, mr, strict=True)]
                      for hr, mr in zip(hits, misses, strict=True)]
            _occupancy_scan(shape, d, origin, pose, angles, ranges, max_range, hits, misses)
            # log-odds: l_occ = 0.85 per hit, l_free = −0.4 per miss, clamped to ±4 per scan
            for i in range(shape[0]):
                for k in range(shape[1]):
                    step = 0.85 * hits[i][k] - 0.4 * misses[i][k] - before[i][k]
                    log_odds[i][k] = min(4.0, max(-4.0, log_odds[i][k] + step))
            scans.append({"pose": pose, "angles": angles, "ranges": ranges})
        cases.append({"shape": list(shape), "resolution": d, "origin": list(origin),
                      "max_range": max_range, "scans": scans, "hits": hits,
                      "misses": misses, "log_odds": log_odds})
    # end points exactly on grid lines (cos 0 = 1 and cos π = −1 are exact): the end tile is
    # the one the point opens (tiles closed on the left and bottom)
    shape, d, origin, max_range = (6, 3), 1.0, (0.0, 0.0), 4.0
    hits = [[0] * shape[1] for _ in range(shape[0])]
    misses = [[0] * shape[1] for _ in range(shape[0])]
    scan = {"pose": [2.5, 1.5, 0.0], "angles": [0.0, 0.0, math.pi, math.pi, 0.0],
            "ranges": [1.5, 0.5, 1.5, 2.5, 4.0]}
    _occupancy_scan(shape, d, origin, scan["pose"], scan["angles"], scan["ranges"], max_range,
                    hits, misses)
    log_odds = [[max(-4.0, min(4.0, 0.85 * h - 0.4 * m)) for h, m in zip(hr, mr, strict=True)]
                for hr, mr in zip(hits, misses, strict=True)]
    cases.append({"shape": list(shape), "resolution": d, "origin": list(origin),
                  "max_range": max_range, "scans": [scan], "hits": hits, "misses": misses,
                  "log_odds": log_odds})
    return {"name": "occupancy.update",
            "source": "make_mapping_vectors.py: every (beam, tile) pair clipped on its own "
                      "(Liang–Barsky); hit = tile of the end point (book §5.2, eq. 5.46)",
            "cases": cases}


# ---------------------------------------------------------------- sector maps (A15)
def _artos(shape, d, origin, sensor, sectors, max_range):
    """sectors: list of (low, high, range or None, obstacle bearing); bearings in radians."""
    x, y, heading = sensor
    counters = [[0] * shape[1] for _ in range(shape[0])]
    for _, _, r, bearing in sectors:
        if r is None:
            continue
        ox = x + r * math.cos(bearing + heading)
        oy = y + r * math.sin(bearing + heading)
        i, k = math.floor((ox - origin[0]) / d), math.floor((oy - origin[1]) / d)
        if 0 <= i < shape[0] and 0 <= k < shape[1]:
            counters[i][k] += 1
    for i in range(shape[0]):
        for k in range(shape[1]):
            cx, cy = origin[0] + (i + 0.5) * d, origin[1] + (k + 0.5) * d
            bearing = math.atan2(cy - y, cx - x) - heading
            for low, high, r, _ in sectors:
                relative = (bearing - low) % (2.0 * math.pi)
                if relative < high - low:
                    limit = max_range if r is None else r
                    if math.hypot(cx - x, cy - y) < limit:
                        counters[i][k] -= 1
                    break
    return counters


def artos_update() -> dict:
    deg = math.radians
    cases = []
    # catalogue A15: three sectors of 30°, the middle one empty
    catalogue = [(deg(-45), deg(-15), 1.3, deg(-30)), (deg(-15), deg(15), None, 0.0),
                 (deg(15), deg(45), 2.1, deg(30))]
    counters = _artos((5, 5), 0.5, (0.0, -1.25), (0.0, 0.0, 0.0), catalogue, 2.0)
    printed = [[0, 0, -1, 0, 0], [0, -1, -1, -1, 0], [-1, -1, -1, -1, 0], [0, -1, 1, 0, 0],
               [0, 0, 0, 0, 0]]  # top row (y ∈ [0.75, 1.25]) first, columns x = 0 … 2.5
    assert [[counters[i][k] for i in range(5)] for k in reversed(range(5))] == printed
    cases.append({"shape": [5, 5], "resolution": 0.5, "origin": [0.0, -1.25],
                  "pose": [0.0, 0.0, 0.0], "start": deg(-45), "width": deg(30), "count": 3,
                  "ranges": [1.3, "inf", 2.1], "bearings": [deg(-30), 0.0, deg(30)],
                  "max_range": 2.0, "counters": counters})
    rng = np.random.default_rng(315)
    for count in (12, 48):
        width = deg(240.0) / count
        start = -0.5 * count * width
        ranges, bearings, sectors = [], [], []
        for j in range(count):
            low = start + j * width
            bearing = low + float(rng.uniform(0.05, 0.95)) * width
            r = float(rng.uniform(0.3, 3.5)) if rng.uniform() < 0.8 else None
            ranges.append("inf" if r is None else r)
            bearings.append(bearing if r is not None else low + 0.5 * width)
            sectors.append((low, low + width, r, bearing))
        pose = [0.13, -0.27, float(rng.uniform(-math.pi, math.pi))]
        counters = _artos((24, 20), 0.25, (-3.0, -2.5), pose, sectors, 3.0)
        cases.append({"shape": [24, 20], "resolution": 0.25, "origin": [-3.0, -2.5],
                      "pose": pose, "start": start, "width": width, "count": count,
                      "ranges": ranges, "bearings": bearings, "max_range": 3.0,
                      "counters": counters})
    return {"name": "sector_map.artos_update",
            "source": "make_mapping_vectors.py: loops over tiles and sectors in Python "
                      "floats; the first case is the catalogue's table (book §5.3, "
                      "Figs. 5.30–5.31)",
            "cases": cases}


def sector_tiles() -> dict:
    deg = math.radians
    cases = [{"pose": [1.23, 0.47, deg(30)], "bearing": deg(10), "range": 2.0,
              "width": deg(5), "resolution": 0.1},
             {"pose": [0.05, 0.05, 0.0], "bearing": 0.0, "range": 1.0, "width": deg(5),
              "resolution": 0.1}]
    rng = np.random.default_rng(547)
    for _ in range(6):
        cases.append({"pose": [float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)),
                               float(rng.uniform(-math.pi, math.pi))],
                      "bearing": float(rng.uniform(-2, 2)), "range": float(rng.uniform(0.2, 6)),
                      "width": deg(5), "resolution": float(rng.choice([0.05, 0.1, 0.2]))})
    for case in cases:
        x, y, heading = case["pose"]
        d = case["resolution"]
        big_m, big_n = math.floor(x / d), math.floor(y / d)
        eps_m, eps_n = x - big_m * d, y - big_n * d
        tiles = []
        for offset in (0.0, 0.5 * case["width"], -0.5 * case["width"]):
            angle = case["bearing"] + heading + offset
            rx, ry = case["range"] * math.cos(angle), case["range"] * math.sin(angle)
            m = math.floor((rx + eps_m) / d)
            n = math.floor((ry + eps_n) / d)
            assert m * d - eps_m <= rx + 1e-12 and rx < (m + 1) * d - eps_m + 1e-12
            tiles.append([big_m + m, big_n + n])
        case["tiles"] = tiles
    assert cases[0]["tiles"] == [[27, 17], [27, 18], [28, 16]]
    assert cases[1]["tiles"] == [[10, 0]] * 3
    return {"name": "sector_map.tiles",
            "source": "make_mapping_vectors.py: relative offsets m from the centre tile M "
                      "(book 5.47–5.52, corrected); catalogue A15 cases first",
            "cases": cases}


# ---------------------------------------------------------------- line fit (A3, A4)
def regression() -> dict:
    rng = np.random.default_rng(2027)
    point_sets = [
        [(0, 0), (1, 0.3), (2, 0.3), (3, 0.3), (4, 0)],
        [(0, 0), (0.7160, 0.7598), (1.5821, 1.2598), (2.4481, 1.7598), (3.4641, 2.0)],
        [(1, 0), (1, 1), (1, 2), (1.0, 3)],
    ]
    for _ in range(5):
        angle = rng.uniform(-math.pi, math.pi)
        s = np.sort(rng.uniform(-2, 2, 9))
        noise = rng.normal(0, 0.05, 9)
        base = rng.uniform(-3, 3, 2)
        pts = base + np.c_[s * math.cos(angle) - noise * math.sin(angle),
                           s * math.sin(angle) + noise * math.cos(angle)]
        point_sets.append([tuple(p) for p in pts.tolist()])
    cases = []
    for points in point_sets:
        p = np.asarray(points, dtype=float)
        centre = p.mean(axis=0)
        scatter = (p - centre).T @ (p - centre)
        values, vectors = np.linalg.eigh(scatter)
        normal = vectors[:, 0]
        direction = math.atan2(normal[0], -normal[1])  # the line runs perpendicular to n
        direction = math.remainder(direction, math.pi)
        if direction <= -math.pi / 2:
            direction += math.pi
        chord = p[-1] - p[0]
        unit = chord / np.linalg.norm(chord)
        q = centre + ((p[0] - centre) @ unit) * unit
        r = centre + ((p[-1] - centre) @ unit) * unit
        cases.append({"points": [list(pt) for pt in points], "centroid": centre.tolist(),
                      "direction": direction, "residual": float(values[0]),
                      "shifted_start": q.tolist(), "shifted_end": r.tolist()})
    assert np.allclose(cases[0]["shifted_start"], [0, 0.18], atol=1e-12)
    assert np.allclose(cases[1]["shifted_start"], [-0.0900, 0.1559], atol=1e-4)
    assert np.allclose(cases[1]["shifted_end"], [3.3741, 2.1559], atol=1e-4)
    return {"name": "lines.regression",
            "source": "make_mapping_vectors.py: normal = eigenvector of the smaller eigenvalue "
                      "of the scatter matrix; end points projected onto the chord's parallel "
                      "through the centre of gravity (book 5.4–5.21, corrected)",
            "cases": cases}


# ---------------------------------------------------------------- segmentation (A1)
def _algorithm_5_1(points, d, c):
    """The book's walk, 1-based, with the catalogue's corrections."""
    n = len(points)
    p = [None] + [tuple(pt) for pt in points]

    def dist(a, b):
        return math.hypot(p[a][0] - p[b][0], p[a][1] - p[b][1])

    h = [[1]]
    corners = []
    i = 1
    while i < n - 1:
        if dist(i + 1, i) < d:
            h[-1].append(i + 1)
            i += 1
        elif dist(i + 2, i) < d:
            corners.append([i + 1])
            h[-1].append(i + 2)
            i += 2
        elif dist(i + 2, i + 1) < d:
            h.append([i + 1, i + 2])
            i += 2
        else:
            corners.append([i + 1])
            h.append([i + 2])
            i += 2
    if n > 1 and i == n - 1:
        if dist(n, n - 1) < d:
            h[-1].append(n)
        else:
            h.append([n])
    segments = []
    for cluster in h:
        (corners if len(cluster) <= c else segments).append(cluster)
    zero = [[[j - 1 for j in cluster] for cluster in group] for group in (h, corners, segments)]
    return zero


def segmentation() -> dict:
    catalogue = [(0, 1), (0.1, 1), (0.2, 1), (0.3, 1), (0.4, 1), (0.5, 3), (0.6, 1), (0.7, 1),
                 (0.8, 1), (2, 2), (2.1, 2), (2.2, 2), (5, 5), (7, 7), (7.1, 7)]
    cases = [{"points": [list(map(float, pt)) for pt in catalogue], "gap": 0.25, "compact": 2}]
    rng = np.random.default_rng(5101)
    for n in (2, 3, 25, 60):
        angles = np.linspace(-1.5, 1.5, n)
        ranges = 2.0 + np.cumsum(rng.choice([0.0, 0.0, 0.0, 0.6, -0.6], n))
        ranges = np.abs(ranges) + 0.5
        pts = np.c_[ranges * np.cos(angles), ranges * np.sin(angles)]
        cases.append({"points": pts.tolist(), "gap": 0.3, "compact": 3})
    for case in cases:
        h, corners, segments = _algorithm_5_1(case["points"], case["gap"], case["compact"])
        case.update(clusters=h, corners=corners, segments=segments)
    assert cases[0]["clusters"] == [[0, 1, 2, 3, 4, 6, 7, 8], [9, 10, 11], [13, 14]]
    assert cases[0]["corners"] == [[5], [12], [13, 14]]
    return {"name": "lines.segmentation",
            "source": "make_mapping_vectors.py: Algorithm 5.1 written 1-based with the "
                      "catalogue's corrections (book §5.1.1)",
            "cases": cases}


def render() -> dict[str, str]:
    """File name → text of every vector file this script writes."""
    files = {}
    for build in (occupancy_update, artos_update, sector_tiles, regression, segmentation):
        data = build()
        files[f"{data['name']}.json"] = json.dumps(plain(data), indent=1) + "\n"
    return files


def main(argv: list[str]) -> int:
    return write_or_check({HERE / name: text for name, text in render().items()}, argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
