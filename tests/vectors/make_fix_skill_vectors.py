"""Generate the shared vectors of the position-fix skills in `tests/vectors/skills/`.

One file per skill: `localization.three_bearings`, `localization.trilateration`,
`localization.twin_laser_beacon`, `localization.gps_local`, `localization.visual_odometry`.
This script imports nothing from `ib2c`, and every expected value takes another route than
the library does:

- three bearings: the ToTal algorithm (Pierlot & Van Droogenbroeck 2014, power centre of
  the three bearing circles) instead of the library's mirror of P₂ across the centre line
  (book §4.5.3 corrected, catalogue Appendix B erratum 15); the heading is the circular
  mean over all three landmarks, not landmark 1 alone; singular poses are found from the
  true pose (on the circumcircle, on the line through a landmark pair);
- trilateration: the law of cosines at landmark 1, P = P₁ + R₁·(cos(a ± A), sin(a ± A)),
  instead of the x′/y′ construction of 4.59–4.60 (corrected);
- twin-laser beacon: a forward simulation of the beams' pulse times from a chosen robot
  position (twin pair clockwise, single laser counter-clockwise, coinciding in the beacon's
  zero direction at t = 0); the expected outputs are the chosen distance, bearing and
  position, never the inverse formulas 4.61/4.62;
- GPS: the ECEF point from N = a²/√(a² cos²φ + b² sin²φ) and Z = (b²/a²·N + h)·sin φ, and
  ENU by the rotations R_y(φ₀)·R_z(−λ₀) and an axis permutation, not the library's e² form
  and row matrix;
- visual odometry: world features seen from a simulated trajectory; the least-squares
  increment from the 2-D SVD (Kabsch) of the kept features, not the closed-form atan2; the
  pose composed with homogeneous 3×3 matrices.

Tolerances: 1e-12 (relative beyond magnitude 1) unless a case says otherwise; the GPS cases
carry 2e-9 because ECEF coordinates of 6.4e6 m round to about 1e-9 m on any route, and the
three-bearing pose 1e-3 m beside a landmark pair's line 1e-11 (1/sin φ ≈ 1e3).

Run: `.venv/bin/python tests/vectors/make_fix_skill_vectors.py` (`--check` only compares).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
from freshness import is_fresh  # beside this script

HERE = Path(__file__).resolve().parent / "skills"
NAN = math.nan


def _json(value):
    """NaN → null, numpy numbers → floats, recursively."""
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json(v) for v in value]
    if isinstance(value, bool | int | str) or value is None:
        return value
    value = float(value)
    if math.isnan(value):
        return None
    assert math.isfinite(value), value
    return value


def _angle(value: float) -> float:
    """(−π, π] by atan2 of the unit vector."""
    return math.atan2(math.sin(value), math.cos(value))


# ---------------------------------------------------------------- three bearings (L13)
def _total(marks, bearings) -> tuple[float, float]:
    """ToTal three-object triangulation; NaN when its determinant vanishes."""
    (x1, y1), (x2, y2), (x3, y3) = marks
    a1, a2, a3 = bearings
    x1p, y1p, x3p, y3p = x1 - x2, y1 - y2, x3 - x2, y3 - y2
    t12 = 1.0 / math.tan(a2 - a1)
    t23 = 1.0 / math.tan(a3 - a2)
    t31 = (1.0 - t12 * t23) / (t12 + t23)
    x12, y12 = x1p + t12 * y1p, y1p - t12 * x1p
    x23, y23 = x3p - t23 * y3p, y3p + t23 * x3p
    x31, y31 = (x3p + x1p) + t31 * (y3p - y1p), (y3p + y1p) - t31 * (x3p - x1p)
    k31 = x1p * x3p + y1p * y3p + t31 * (x1p * y3p - x3p * y1p)
    d = (x12 - x23) * (y23 - y31) - (y12 - y23) * (x23 - x31)
    if d == 0.0:
        return NAN, NAN
    return x2 + k31 * (y12 - y23) / d, y2 + k31 * (x23 - x12) / d


def _singular_pose(marks, x: float, y: float) -> bool:
    """On the line through a landmark pair, or on the circumcircle of the three."""
    for (px, py), (qx, qy) in ((marks[0], marks[1]), (marks[1], marks[2])):
        cross = (qx - px) * (y - py) - (qy - py) * (x - px)
        if abs(cross) / math.dist((px, py), (qx, qy)) < 1e-9:
            return True
    (ax, ay), (bx, by), (cx, cy) = marks
    d = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    if d == 0.0:
        return False  # collinear landmarks: their "circle" is their line, checked above
    ux = ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay)
          + (cx * cx + cy * cy) * (ay - by)) / d
    uy = ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx)
          + (cx * cx + cy * cy) * (bx - ax)) / d
    return abs(math.dist((x, y), (ux, uy)) - math.dist((ax, ay), (ux, uy))) < 1e-9


def _bearings(marks, x, y, heading) -> list[float]:
    return [math.atan2(my - y, mx - x) - heading for mx, my in marks]


def three_bearing_step(marks, x, y, heading, offsets=(0.0, 0.0, 0.0)) -> dict:
    bearings = [b + o for b, o in zip(_bearings(marks, x, y, heading), offsets, strict=True)]
    if _singular_pose(marks, x, y):
        out = {"x": NAN, "y": NAN, "theta": NAN}
    else:
        fx, fy = _total(marks, bearings)
        assert math.dist((fx, fy), (x, y)) < 1e-6 * (1 + abs(x) + abs(y)), (fx, fy, x, y)
        s = sum(math.sin(math.atan2(my - fy, mx - fx) - b)
                for (mx, my), b in zip(marks, bearings, strict=True))
        c = sum(math.cos(math.atan2(my - fy, mx - fx) - b)
                for (mx, my), b in zip(marks, bearings, strict=True))
        out = {"x": fx, "y": fy, "theta": math.atan2(s, c)}
    return {"inputs": {"bearing1": bearings[0], "bearing2": bearings[1],
                       "bearing3": bearings[2]}, "outputs": out}


def _marks_params(marks) -> dict:
    params = {}
    for k, (mx, my) in enumerate(marks, start=1):
        params[f"landmark{k}_x"], params[f"landmark{k}_y"] = mx, my
    return params


def three_bearings() -> dict:
    square = [(0.0, 5.0), (5.0, 5.0), (5.0, 0.0)]
    spread = [(-3.0, 2.0), (4.0, 6.5), (7.0, -1.0)]
    line = [(0.0, 0.0), (4.0, 0.0), (9.0, 0.0)]
    centre, radius = (2.5, 2.5), math.sqrt(12.5)
    on_circle = (centre[0] + radius * math.cos(2.9), centre[1] + radius * math.sin(2.9))
    near_circle = (centre[0] + (radius + 0.05) * math.cos(2.9),
                   centre[1] + (radius + 0.05) * math.sin(2.9))
    nan_step = {"inputs": {"bearing1": NAN, "bearing2": 0.1, "bearing3": 0.2},
                "outputs": {"x": NAN, "y": NAN, "theta": NAN}}
    cases = [
        {"name": "typical poses, default landmarks", "params": {},
         "steps": [three_bearing_step(square, 1.0, 1.0, 0.3),
                   three_bearing_step(square, -4.0, 2.0, -1.2),
                   three_bearing_step(square, 8.0, 9.0, 2.5),
                   three_bearing_step(square, 2.0, 3.0, 0.0)]},
        {"name": "scattered landmarks, bearings offset by whole turns",
         "params": _marks_params(spread),
         "steps": [three_bearing_step(spread, 1.0, 1.5, 0.7),
                   three_bearing_step(spread, 1.0, 1.5, 0.7, (2 * math.pi, 0.0, -2 * math.pi)),
                   three_bearing_step(spread, -6.0, -5.0, -2.0)]},
        {"name": "collinear landmarks, robot off their line: still a fix",
         "params": _marks_params(line),
         "steps": [three_bearing_step(line, 3.0, 2.0, 0.4),
                   three_bearing_step(line, -2.0, -3.0, 1.0)]},
        {"name": "near-degenerate: 0.05 m outside the circumcircle",
         "params": {}, "steps": [three_bearing_step(square, *near_circle, 0.2)]},
        {"name": "near-degenerate: 1e-3 m beside the line of landmarks 1 and 2 "
                 "(1/sin φ ≈ 1e3 amplifies rounding)", "tolerance": 1e-11, "params": {},
         "steps": [three_bearing_step(square, 2.0, 5.0 - 1e-3, -0.4)]},
        {"name": "degenerate: on the circumcircle gives NaN", "params": {},
         "steps": [three_bearing_step(square, *on_circle, 0.2)]},
        {"name": "degenerate: on the line of landmarks 1 and 2 gives NaN", "params": {},
         "steps": [three_bearing_step(square, 2.5, 5.0, 0.3),      # between them, φ = π
                   three_bearing_step(square, -2.0, 5.0, 0.3)]},    # beyond landmark 1, φ = 0
        {"name": "degenerate: collinear landmarks, robot on their line gives NaN",
         "params": _marks_params(line),
         "steps": [three_bearing_step(line, 12.0, 0.0, 0.5)]},
        {"name": "NaN bearing gives NaN", "params": {}, "steps": [nan_step]},
    ]
    for case in cases:
        case["dt"] = 0.02
    return {"skill": "localization.three_bearings",
            "source": "make_fix_skill_vectors.py: bearings simulated from a known pose; "
                      "expected pose by the ToTal algorithm and the circular-mean heading "
                      "(book §4.5.3, corrected 4.40–4.58), NaN where the true pose is on the "
                      "circumcircle or on the line through a landmark pair",
            "cases": cases}


# ---------------------------------------------------------------- trilateration (L14)
def trilaterate(first, second, r1, r2, prior, side, tolerance) -> tuple[float, float]:
    """Law of cosines at landmark 1; nearer the prior, else left (side ≥ 0) or right."""
    if not (math.isfinite(r1) and math.isfinite(r2)) or r1 < 0 or r2 < 0:
        return NAN, NAN
    baseline = math.dist(first, second)
    gap = max(baseline - r1 - r2, abs(r1 - r2) - baseline)
    if baseline == 0.0 or gap > tolerance:
        return NAN, NAN
    direction = math.atan2(second[1] - first[1], second[0] - first[0])
    if r1 == 0.0:
        return first
    cos_a = (r1 * r1 + baseline * baseline - r2 * r2) / (2.0 * r1 * baseline)
    if abs(cos_a) > 1.0:
        # circles that miss within the tolerance: where their radical line (equal power
        # |X − P₁|² − R₁² = |X − P₂|² − R₂²) crosses the baseline
        ex, ey = second[0] - first[0], second[1] - first[1]
        matrix = np.array([[2.0 * ex, 2.0 * ey], [-ey, ex]])
        rhs = np.array([r1 * r1 - r2 * r2 + second[0] ** 2 + second[1] ** 2
                        - first[0] ** 2 - first[1] ** 2, -ey * first[0] + ex * first[1]])
        point = np.linalg.solve(matrix, rhs)
        return float(point[0]), float(point[1])
    angle = math.acos(cos_a)
    left = (first[0] + r1 * math.cos(direction + angle),
            first[1] + r1 * math.sin(direction + angle))
    right = (first[0] + r1 * math.cos(direction - angle),
             first[1] + r1 * math.sin(direction - angle))
    use_left = side >= 0.0
    if prior is not None and all(math.isfinite(v) for v in prior):
        # a prior on the baseline's line is equidistant: the side decides
        cross = ((second[0] - first[0]) * (prior[1] - first[1])
                 - (second[1] - first[1]) * (prior[0] - first[0]))
        if cross != 0.0 and angle != 0.0 and angle != math.pi:
            use_left = cross > 0.0
    return left if use_left else right


def trilateration_step(first, second, position=None, ranges=None, prior=(NAN, NAN),
                       side=1.0, tolerance=0.0) -> dict:
    if ranges is None:
        ranges = (math.dist(position, first), math.dist(position, second))
    x, y = trilaterate(first, second, ranges[0], ranges[1], prior, side, tolerance)
    if position is not None and math.isfinite(x):
        assert math.dist((x, y), position) < 1e-6, (x, y, position)
    return {"inputs": {"range1": ranges[0], "range2": ranges[1], "prior_x": prior[0],
                       "prior_y": prior[1]}, "outputs": {"x": x, "y": y}}


def trilateration() -> dict:
    a, b = (0.0, 0.0), (4.0, 0.0)
    c, d = (1.0, 2.0), (-3.0, 5.0)
    pc = {"landmark1_x": c[0], "landmark1_y": c[1], "landmark2_x": d[0], "landmark2_y": d[1]}
    pa = {"landmark1_x": 0.0, "landmark1_y": 0.0, "landmark2_x": 4.0, "landmark2_y": 0.0}
    cases = [
        {"name": "no prior: the solution left of landmark 1 → landmark 2", "params": pa,
         "steps": [trilateration_step(a, b, (3.0, 4.0)),
                   trilateration_step(a, b, (-1.5, 2.5)),
                   trilateration_step(a, b, (6.0, 0.5))]},
        {"name": "side −1: the right solution", "params": {**pa, "side": -1.0},
         "steps": [trilateration_step(a, b, (3.0, -4.0), side=-1.0)]},
        {"name": "prior picks the nearer solution", "params": pc,
         "steps": [trilateration_step(c, d, (0.5, -1.5), prior=(0.0, -1.0)),
                   trilateration_step(c, d, (-2.0, 0.0), prior=(-2.2, 0.3)),
                   trilateration_step(c, d, (-1.0, 6.0), prior=(-0.5, 5.0))]},
        {"name": "prior on the baseline is a tie: side decides", "params": {**pa, "side": -1.0},
         "steps": [trilateration_step(a, b, (3.0, -4.0), prior=(3.0, 0.0), side=-1.0)]},
        {"name": "half a prior counts as none", "params": pa,
         "steps": [trilateration_step(a, b, (3.0, 4.0), prior=(3.0, NAN))]},
        {"name": "touching circles: robot on the baseline", "params": pa,
         "steps": [trilateration_step(a, b, ranges=(1.5, 2.5)),
                   trilateration_step(a, b, ranges=(6.0, 2.0))]},
        {"name": "near-degenerate: 1e-4 m off the baseline", "params": pa,
         "steps": [trilateration_step(a, b, (2.5, 1e-4))]},
        {"name": "noisy ranges within range_tolerance meet on the baseline",
         "params": {**pa, "range_tolerance": 0.05},
         "steps": [trilateration_step(a, b, ranges=(1.49, 2.48), tolerance=0.05),
                   trilateration_step(a, b, ranges=(7.0, 2.97), tolerance=0.05)]},
        {"name": "no intersection gives NaN", "params": pa,
         "steps": [trilateration_step(a, b, ranges=(1.49, 2.48)),      # apart
                   trilateration_step(a, b, ranges=(9.0, 2.0)),        # one inside the other
                   trilateration_step(a, b, ranges=(-1.0, 3.0))]},     # negative range
        {"name": "NaN range gives NaN", "params": pa,
         "steps": [trilateration_step(a, b, ranges=(NAN, 3.0)),
                   trilateration_step(a, b, ranges=(3.0, NAN), prior=(1.0, 1.0))]},
    ]
    for case in cases:
        case["dt"] = 0.02
    return {"skill": "localization.trilateration",
            "source": "make_fix_skill_vectors.py: ranges from a known position; expected by "
                      "the law of cosines at landmark 1 (book §4.5.4, 4.59 corrected), the "
                      "mirror solution chosen by the side of the prior",
            "cases": cases}


# ---------------------------------------------------------------- twin-laser beacon (L15)
def beacon_step(separation, period, beacon, beacon_heading, robot, heading) -> dict:
    """Pulse times of a robot at `robot`, simulated, and the outputs it should give."""
    distance = math.dist(robot, beacon)
    omega = (math.atan2(robot[1] - beacon[1], robot[0] - beacon[0]) - beacon_heading) \
        % (2.0 * math.pi)
    assert 0.0 < omega < math.pi, "robot outside the unambiguous half"
    # beam k (offset ±a/2 from the axis) passes the robot when d·sin(ω − ψ) = ±a/2; the twin
    # pair turns clockwise, ψ(t) = −2πt/T, the single beam counter-clockwise, ψ(t) = 2πt/T.
    # The twin beams pass at ψ = ω ± half; the interval is taken from the angles, not as a
    # difference of pulse times, which would cancel digits for a far robot.
    half = math.asin(0.5 * separation / distance)
    rate = 2.0 * math.pi / period
    second_twin = -(omega - half) / rate         # ψ = ω − half, the last turn before t = 0
    single = omega / rate                        # the single beam reaches ψ = ω
    inputs = {"period": period, "twin_interval": 2.0 * half / rate,
              "twin_to_single_interval": single - second_twin, "heading": heading}
    direction = beacon_heading + omega
    toward = math.atan2(beacon[1] - robot[1], beacon[0] - robot[0])
    outputs = {"distance": distance, "beacon_bearing": _angle(omega),
               "x": beacon[0] + distance * math.cos(direction),
               "y": beacon[1] + distance * math.sin(direction),
               "bearing": _angle(toward - heading) if math.isfinite(heading) else NAN}
    assert math.dist((outputs["x"], outputs["y"]), robot) < 1e-9
    return {"inputs": inputs, "outputs": outputs}


def _invalid_beacon(period, twin, single, heading=0.0) -> dict:
    return {"inputs": {"period": period, "twin_interval": twin,
                       "twin_to_single_interval": single, "heading": heading},
            "outputs": {"distance": NAN, "beacon_bearing": NAN, "x": NAN, "y": NAN,
                        "bearing": NAN}}


def twin_laser_beacon() -> dict:
    forklift = {"separation": 0.1}
    placed = {"separation": 0.1, "beacon_x": 3.0, "beacon_y": -2.0, "beacon_heading": 0.6}
    cases = [
        {"name": "forklift beacon (a = 100 mm, 5 Hz) at the origin", "params": forklift,
         "steps": [beacon_step(0.1, 0.2, (0.0, 0.0), 0.0, (5.0 * math.cos(1.0),
                                                           5.0 * math.sin(1.0)), 0.3),
                   beacon_step(0.1, 0.2, (0.0, 0.0), 0.0, (-12.0, 9.0), -2.0),
                   beacon_step(0.1, 0.2, (0.0, 0.0), 0.0, (0.4, 0.9), 1.1)]},
        {"name": "placed and turned beacon, measured period 0.21 s", "params": placed,
         "steps": [beacon_step(0.1, 0.21, (3.0, -2.0), 0.6, (1.0, 4.0), 0.0),
                   beacon_step(0.1, 0.21, (3.0, -2.0), 0.6, (0.0, 0.0), 2.0)]},
        {"name": "no heading: bearing NaN, the rest valid", "params": forklift,
         "steps": [beacon_step(0.1, 0.2, (0.0, 0.0), 0.0, (2.0, 7.0), NAN)]},
        {"name": "near-degenerate: 17 m and 1 km far, 0.051 m near", "params": forklift,
         "steps": [beacon_step(0.1, 0.2, (0.0, 0.0), 0.0, (-8.0, 15.0), 0.0),
                   beacon_step(0.1, 0.2, (0.0, 0.0), 0.0, (600.0, 800.0), 0.5),
                   beacon_step(0.1, 0.2, (0.0, 0.0), 0.0, (0.0, 0.051), 0.5)]},
        {"name": "invalid intervals give NaN", "params": forklift,
         "steps": [_invalid_beacon(0.2, 0.0, 0.05),           # no twin interval
                   _invalid_beacon(0.2, 0.11, 0.05),          # twin interval beyond T/2
                   _invalid_beacon(0.2, 0.001, -0.01),        # single before the twin pulses
                   _invalid_beacon(0.2, 0.001, 0.2),          # a whole period
                   _invalid_beacon(0.0, 0.001, 0.05)]},       # no period
        {"name": "NaN reading gives NaN", "params": forklift,
         "steps": [_invalid_beacon(NAN, 0.001, 0.05), _invalid_beacon(0.2, NAN, 0.05),
                   _invalid_beacon(0.2, 0.001, NAN)]},
    ]
    for case in cases:
        case["dt"] = 0.02
    return {"skill": "localization.twin_laser_beacon",
            "source": "make_fix_skill_vectors.py: pulse times simulated forward from a chosen "
                      "robot position (beams ±a/2 about the axis, twin pair clockwise, "
                      "single laser counter-clockwise); expected outputs are the chosen "
                      "distance, bearing and position (book §4.5.5, eqs. 4.61 exact, 4.62)",
            "cases": cases}


# ---------------------------------------------------------------- GPS (L16)
A = 6378137.0
B = A * (1.0 - 1.0 / 298.257223563)


def ecef(latitude, longitude, height) -> np.ndarray:
    """WGS-84 geodetic → ECEF, with N = a²/√(a² cos²φ + b² sin²φ)."""
    c, s = math.cos(latitude), math.sin(latitude)
    n = A * A / math.sqrt(A * A * c * c + B * B * s * s)
    return np.array([(n + height) * c * math.cos(longitude),
                     (n + height) * c * math.sin(longitude),
                     (B * B / (A * A) * n + height) * s])


def enu(origin, point) -> np.ndarray:
    """(east, north, up) of `point` about `origin`, by R_y(φ₀)·R_z(−λ₀) and a permutation."""
    lat0, lon0, _ = origin
    d = ecef(*point) - ecef(*origin)
    cz, sz = math.cos(-lon0), math.sin(-lon0)
    rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    cy, sy = math.cos(lat0), math.sin(lat0)
    ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    up, east, north = ry @ rz @ d
    return np.array([east, north, up])


def gps_step(origin, point) -> dict:
    lat, lon, h = point
    if all(math.isfinite(v) for v in point) and abs(lat) <= math.pi / 2:
        e, n, u = enu(origin, point)
    else:
        e = n = u = NAN
    return {"inputs": {"latitude": lat, "longitude": lon, "height": h},
            "outputs": {"east": e, "north": n, "up": u}}


def gps_local() -> dict:
    rad = math.radians
    kl = (rad(49.44), rad(7.77), 235.0)
    cape = (rad(-33.9), rad(18.4), 10.0)
    pole = (rad(89.9), rad(-45.0), 0.0)
    dateline = (rad(12.0), rad(179.99), 0.0)

    def params(origin):
        return {"origin_latitude": origin[0], "origin_longitude": origin[1],
                "origin_height": origin[2]}

    # sanity of the independent route: straight up is up; a small step north is the
    # meridian radius M = a(1 − e²)/(1 − e² sin²φ)^{3/2}, plus the height, times the step
    assert np.allclose(enu(kl, (kl[0], kl[1], kl[2] + 7.0)), [0.0, 0.0, 7.0], atol=1e-8)
    e2 = 1.0 - B * B / (A * A)
    meridian = A * (1.0 - e2) / (1.0 - e2 * math.sin(kl[0]) ** 2) ** 1.5
    assert abs(enu(kl, (kl[0] + 1e-7, kl[1], kl[2]))[1] - (meridian + kl[2]) * 1e-7) < 1e-7
    cases = [
        {"name": "Kaiserslautern: origin, 1e-4° north, 1e-3° east, 10 km and 500 m up",
         "params": params(kl),
         "steps": [gps_step(kl, kl),
                   gps_step(kl, (kl[0] + rad(1e-4), kl[1], kl[2])),
                   gps_step(kl, (kl[0], kl[1] + rad(1e-3), kl[2])),
                   gps_step(kl, (kl[0] - rad(0.06), kl[1] + rad(0.1), kl[2] + 500.0))]},
        {"name": "southern and western: Cape Town, 2 km around", "params": params(cape),
         "steps": [gps_step(cape, (cape[0] - rad(0.01), cape[1] - rad(0.02), 40.0)),
                   gps_step(cape, (cape[0] + rad(0.015), cape[1] + rad(0.005), -20.0))]},
        {"name": "near the pole, and the pole itself", "params": params(pole),
         "steps": [gps_step(pole, (rad(89.91), rad(-44.0), 3.0)),
                   gps_step(pole, (math.pi / 2, 0.0, 0.0))]},
        {"name": "across the antimeridian", "params": params(dateline),
         "steps": [gps_step(dateline, (rad(12.0), rad(-179.99), 0.0)),
                   gps_step(dateline, (rad(12.0), rad(-179.99) + 2 * math.pi, 0.0))]},
        {"name": "degrees passed as radians (|latitude| > π/2) give NaN", "params": params(kl),
         "steps": [gps_step(kl, (49.44, 7.77, 235.0)), gps_step(kl, (-1.6, 0.0, 0.0))]},
        {"name": "NaN input gives NaN", "params": params(kl),
         "steps": [gps_step(kl, (NAN, kl[1], 0.0)), gps_step(kl, (kl[0], kl[1], NAN))]},
    ]
    for case in cases:
        case["dt"] = 1.0
        case["tolerance"] = 2e-9
    return {"skill": "localization.gps_local",
            "source": "make_fix_skill_vectors.py: WGS-84 ECEF by the b-form of the normal "
                      "radius, ENU by R_y(φ₀)·R_z(−λ₀) (book §4.6; geodesy [X]); tolerance "
                      "2e-9 since 6.4e6 m ECEF coordinates round to about 1e-9 m",
            "cases": cases}


# ---------------------------------------------------------------- visual odometry (L7)
def _pose_matrix(x, y, theta) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def _in_frame(pose: np.ndarray, points: np.ndarray) -> np.ndarray:
    """World points (n, 2) in the robot frame of `pose`."""
    local = np.linalg.inv(pose) @ np.vstack([points.T, np.ones(len(points))])
    return local[:2].T


def kabsch_robot_motion(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    """Robot increment from point pairs b ≈ R·a + T by the 2-D SVD; NaN when undetermined."""
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    h = (a - ca).T @ (b - cb)
    if not np.any(h):
        return NAN, NAN, NAN
    u, _, vt = np.linalg.svd(h)
    v = vt.T
    r = v @ np.diag([1.0, np.sign(np.linalg.det(v @ u.T)) or 1.0]) @ u.T
    t = cb - r @ ca
    robot = np.linalg.inv(np.vstack([np.hstack([r, t[:, None]]), [0.0, 0.0, 1.0]]))
    return robot[0, 2], robot[1, 2], -math.atan2(r[1, 0], r[0, 0])


class VisualRun:
    """A simulated trajectory through a field of world features, one step per increment."""

    def __init__(self, world: np.ndarray, threshold: float = 0.2, min_features: int = 2):
        self.world = world
        self.threshold = threshold
        self.min_features = min_features
        self.pose = np.eye(3)      # true pose of the robot
        self.estimate = np.eye(3)  # the module's integrated pose
        self.theta = 0.0
        self.steps: list[dict] = []

    def step(self, dx, dy, dtheta, noise=None, moved=None, unmatched=(), prediction=None):
        previous = _in_frame(self.pose, self.world)
        self.pose = self.pose @ _pose_matrix(dx, dy, dtheta)
        current = _in_frame(self.pose, self.world)
        if noise is not None:
            current = current + noise
        if moved is not None:
            current = current + moved
        previous, current = previous.copy(), current.copy()
        for i in unmatched:
            current[i] = NAN
        keep = np.all(np.isfinite(previous), axis=1) & np.all(np.isfinite(current), axis=1)
        if prediction is not None and all(math.isfinite(v) for v in prediction):
            predicted = _in_frame(_pose_matrix(*prediction), previous)
            deviation = np.sqrt(np.sum((current - predicted) ** 2, axis=1))
            keep &= deviation <= self.threshold
        used = int(np.count_nonzero(keep))
        increment = (NAN, NAN, NAN)
        if used >= max(2, self.min_features):
            increment = kabsch_robot_motion(previous[keep], current[keep])
        if math.isfinite(increment[0]):
            self.estimate = self.estimate @ _pose_matrix(*increment)
            self.theta += increment[2]
        p = (NAN, NAN, NAN) if prediction is None else prediction
        self.steps.append({
            "inputs": {"previous_x": previous[:, 0].tolist(), "previous_y": previous[:, 1].tolist(),
                       "current_x": current[:, 0].tolist(), "current_y": current[:, 1].tolist(),
                       "predicted_dx": p[0], "predicted_dy": p[1], "predicted_dtheta": p[2]},
            "outputs": {"dx": increment[0], "dy": increment[1], "dtheta": increment[2],
                        "x": self.estimate[0, 2], "y": self.estimate[1, 2], "theta": self.theta,
                        "features_used": float(used)}})
        return increment


def visual_odometry() -> dict:
    rng = np.random.default_rng(20240607)
    field = np.array([[4.0, 1.0], [6.0, -2.0], [3.0, 3.5], [8.0, 0.5], [5.0, -4.0],
                      [7.0, 2.5]])
    cases = []

    run = VisualRun(field)
    for inc in [(0.3, 0.0, 0.0), (0.25, 0.02, 0.1), (0.2, -0.01, -0.25), (0.0, 0.0, 0.4)]:
        got = run.step(*inc)
        assert np.allclose(got, inc, atol=1e-12), (got, inc)
    cases.append({"name": "noise-free run: straight, curves, turn on the spot",
                  "params": {}, "steps": run.steps})

    run = VisualRun(field)
    for inc in [(0.3, 0.05, 0.08), (0.3, -0.02, -0.12), (0.28, 0.0, 0.05)]:
        run.step(*inc, noise=rng.normal(0.0, 2e-3, field.shape))
    cases.append({"name": "noisy features: least squares", "params": {}, "steps": run.steps})

    run = VisualRun(field)
    run.step(0.3, 0.0, 0.1, unmatched=(1, 4))
    run.step(0.3, 0.0, 0.1, unmatched=(0, 1, 2, 3, 4))   # one match left: no fit, pose holds
    run.step(0.2, 0.1, -0.1, unmatched=(5,))
    cases.append({"name": "unmatched features (NaN) are skipped; one match: NaN, pose holds",
                  "params": {}, "steps": run.steps})

    run = VisualRun(field, threshold=0.2)
    moved = np.zeros(field.shape)
    moved[3] = [0.8, 0.0]                             # a walking person
    run.step(0.3, 0.0, 0.1, moved=moved, prediction=(0.32, 0.01, 0.09))
    run.step(0.3, 0.0, 0.1, moved=moved)              # no prediction: the outlier stays
    run.step(0.3, 0.0, 0.1, moved=moved, prediction=(0.3, NAN, 0.1))  # incomplete: none
    cases.append({"name": "moving feature rejected by the odometry prediction",
                  "params": {"outlier_threshold": 0.2}, "steps": run.steps})

    run = VisualRun(field, min_features=4)
    run.step(0.3, 0.0, 0.05, unmatched=(0, 1, 2))
    run.step(0.3, 0.0, 0.05, unmatched=(0, 1))
    cases.append({"name": "min_features 4: three matches give NaN, four a fit",
                  "params": {"min_features": 4.0}, "steps": run.steps})

    run = VisualRun(np.array([[5.0, 1.0], [5.0, 1.0], [5.0, 1.0]]))
    run.step(0.3, 0.0, 0.1)
    cases.append({"name": "degenerate: all features at one point give NaN", "params": {},
                  "steps": run.steps})

    run = VisualRun(np.array([[6.0, 1.0], [6.0 + 1e-6, 1.0 - 2e-6], [6.0 - 1e-6, 1.0 + 1e-6]]))
    run.step(0.3, 0.0, 0.1)
    cases.append({"name": "near-degenerate: features 2e-6 m apart", "params": {},
                  "steps": run.steps})

    run = VisualRun(np.array([[3.0, 1.0], [5.0, -1.0]]))
    run.step(0.2, 0.05, -0.3)
    run.step(0.2, 0.05, -0.3)
    cases.append({"name": "two features, the fewest", "params": {}, "steps": run.steps})

    for case in cases:
        case["dt"] = 0.1
    return {"skill": "localization.visual_odometry",
            "source": "make_fix_skill_vectors.py: world features seen along a simulated "
                      "trajectory; increments by the 2-D SVD (Kabsch) of the kept features, "
                      "outliers by the predicted pose, pose by homogeneous matrices "
                      "(book §4.3, eqs. 4.32–4.33 corrected)",
            "cases": cases}


def render() -> dict[str, str]:
    """File name → text of every vector file this script writes."""
    files = {}
    for build in (three_bearings, trilateration, twin_laser_beacon, gps_local, visual_odometry):
        data = build()
        files[f"{data['skill']}.json"] = json.dumps(_json(data), indent=1) + "\n"
    return files


def main(argv: list[str]) -> int:
    files = render()
    if "--check" in argv:
        stale = [name for name, text in files.items()
                 if not is_fresh(HERE / name, text)]
        print("stale: " + ", ".join(stale) if stale else "up to date")
        return 1 if stale else 0
    HERE.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (HERE / name).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
