"""Write the shared vectors of the slam skills from the algorithms, independently of the library.

    .venv/bin/python tests/vectors/make_slam_skill_vectors.py          (--check only compares)

writes `tests/vectors/skills/slam.scan_matcher.json` and `slam.scan_correlation.json`.
Nothing here imports ib2c. Scans are
ray-cast against the walls of a small room from a true trajectory; the odometry drifts (its
increments are scaled and its heading biased). The expected outputs are those of the
algorithm below, written out with plain Python floats and lists: nearest neighbours by brute
force over the whole keyframe (of equally near points the lowest index), the alignment from
explicitly centred coordinates (the library expands the centred sums), sums by math.fsum.

Algorithm (book §6.2.2, eqs. 6.16–6.30, 2-D closed form):
- scan points: beam i at φᵢ = mount_yaw + first + i·increment, kept when 0 ≤ r < max_range,
  body point mount + r·(cos φ, sin φ);
- first update: pose = odometry, keyframe = scan placed by it, mse = fraction = NaN;
- later: Δ = ⊖odo_prev ⊕ odo, predicted = pose_prev ⊕ Δ; the scan placed by the prediction,
  dᵢ, is moved by (θ, T) (start 0), paired with its nearest keyframe point if ‖·‖² ≤ max_pair²;
  while pairs ≥ 3, MSE > mse_threshold and fewer than `iterations` alignments:
  θ = atan2(Σ(x̃ỹ' − ỹx̃'), Σ(x̃x̃' + ỹỹ')), T = m̄ − R(θ)d̄, pair again; the aligned pose is
  (R(θ)(x, y) + T, ψ + θ), taken when pairs ≥ 3, MSE ≤ accept_mse and pairs/points ≥
  accept_fraction, else the prediction;
- keyframe replaced by the scan placed by the pose when it holds < 3 points or the pose is
  more than keyframe_distance / keyframe_angle from the keyframe's pose.

Scan correlation (book §6.2.1, eqs. 6.1–6.15, 6.7–6.8 corrected), see `correlation`: body
points' distance ρ and bearing ϑ from the body origin; angle votes of the lines through beams i
and (i + k) mod n, weight (ρᵢ + ρ_{i+k})/2, modulo π into round(π/δα) bins; the circular
correlation of the reference's and the current votes less their means, its maximum for
|m| < max_rotation/width, the positive run around it (cyclic), its centre of gravity;
then point histograms (bins ⌊v/δx⌋, −2P … 2P − 1) of ρ·cos/sin(ϑ) for the reference and of
ρ·cos/sin(ϑ + Δα) for the current scan, their shift correlation over |m| ≤ max_shift.

Every discrete decision (nearest against second nearest, pair limit, thresholds, histogram
bins, maxima, zero crossings) must be clear by MARGIN, so rounding in other implementations
cannot flip it. Tolerance 1e-9.
"""

from __future__ import annotations

import json
import math
import random
import sys
from pathlib import Path

from freshness import write_or_check  # beside this script

OUT = Path(__file__).resolve().parent / "skills"
NAN = float("nan")
INF = float("inf")
MARGIN = 1e-9
MIN_PAIRS = 3
DEFAULTS = {"max_pair_distance": 0.3, "iterations": 20.0, "mse_threshold": 1e-6,
            "accept_mse": 0.01, "accept_fraction": 0.5, "keyframe_distance": 0.5,
            "keyframe_angle": 0.3, "max_range": INF}


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN (relative beyond 1) of a decision's `border`."""
    if math.isfinite(value) and math.isfinite(border) \
            and abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


# --- world ----------------------------------------------------------------------------------

def box_walls(x0, y0, x1, y1):
    return [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]


ROOM = box_walls(-3.0, -2.0, 4.2, 2.6) + box_walls(1.1, 0.6, 1.7, 1.3) + [
    ((-1.5, -2.0), (-1.0, -1.2)), ((2.6, -2.0), (3.3, -0.9))]


def cast(walls, ox, oy, angle):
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


def scan(pose, geometry, beams, noise, rng):
    x, y, theta = pose
    mx, my, myaw = geometry["mount_x"], geometry["mount_y"], geometry["mount_yaw"]
    ox = x + math.cos(theta) * mx - math.sin(theta) * my
    oy = y + math.sin(theta) * mx + math.cos(theta) * my
    ranges = []
    for i in range(beams):
        r = cast(ROOM, ox, oy, theta + myaw + geometry["first_angle"]
                 + i * geometry["angle_increment"])
        ranges.append(r + rng.gauss(0.0, noise) if math.isfinite(r) else r)
    return ranges


def trajectory(steps, forward, turn):
    poses = [(-1.0, -0.4, 0.2)]
    for _ in range(steps - 1):
        x, y, theta = poses[-1]
        poses.append((x + forward * math.cos(theta), y + forward * math.sin(theta),
                      theta + turn))
    return poses


def drifted(poses, scale, bias):
    """Odometry from the true increments, distance scaled and heading biased per step."""
    odometry = [(0.3, -0.2, 0.25)]
    for (x0, y0, t0), (x1, y1, t1) in zip(poses, poses[1:], strict=False):
        c, s = math.cos(t0), math.sin(t0)
        forward, left = c * (x1 - x0) + s * (y1 - y0), -s * (x1 - x0) + c * (y1 - y0)
        ox, oy, ot = odometry[-1]
        forward, left, turn = forward * scale, left * scale, (t1 - t0) + bias
        odometry.append((ox + math.cos(ot) * forward - math.sin(ot) * left,
                         oy + math.sin(ot) * forward + math.cos(ot) * left, ot + turn))
    return odometry


# --- the matcher ----------------------------------------------------------------------------

def body_points(ranges, p):
    out = []
    for i, r in enumerate(ranges):
        if r >= 0.0 and r < p["max_range"]:
            a = p["mount_yaw"] + p["first_angle"] + i * p["angle_increment"]
            out.append((p["mount_x"] + r * math.cos(a), p["mount_y"] + r * math.sin(a)))
    return out


def place(pose, points):
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return [(c * x - s * y + pose[0], s * x + c * y + pose[1]) for x, y in points]


def pair(origins, points, keyframe, limit):
    """Pairs (origin, keyframe point, squared distance) of the points within the limit.

    `points` are the `origins` moved by the current estimate; the alignment is solved from
    the origins, so it is the whole motion, not a step.
    """
    pairs = []
    for origin, (px, py) in zip(origins, points, strict=True):
        ranked = sorted(((kx - px) ** 2 + (ky - py) ** 2, k) for k, (kx, ky) in
                        enumerate(keyframe))
        best, index = ranked[0]
        clear_of(best, limit * limit, "pair distance at the limit")
        if best <= limit * limit:
            if len(ranked) > 1:
                clear_of(ranked[1][0], best, "two keyframe points equally near")
            pairs.append((origin, keyframe[index], best))
    return pairs


def align(pairs):
    n = len(pairs)
    dx = math.fsum(p[0][0] for p in pairs) / n
    dy = math.fsum(p[0][1] for p in pairs) / n
    mx = math.fsum(p[1][0] for p in pairs) / n
    my = math.fsum(p[1][1] for p in pairs) / n
    cross = math.fsum((d[0] - dx) * (m[1] - my) - (d[1] - dy) * (m[0] - mx) for d, m, _ in pairs)
    dot = math.fsum((d[0] - dx) * (m[0] - mx) + (d[1] - dy) * (m[1] - my) for d, m, _ in pairs)
    theta = math.atan2(cross, dot)
    c, s = math.cos(theta), math.sin(theta)
    return theta, mx - (c * dx - s * dy), my - (s * dx + c * dy)


def statistics(pairs):
    count = len(pairs)
    return count, (math.fsum(p[2] for p in pairs) / count if count else NAN)


def run(p, inputs):
    """Outputs of every step of a case."""
    rows = []
    started = False
    pose = odometry_prev = key_pose = (0.0, 0.0, 0.0)
    keyframe = []
    for ranges, odometry in inputs:
        body = body_points(ranges, p)
        mse = fraction = NAN
        if not started:
            pose, started = odometry, True
        else:
            c, s = math.cos(odometry_prev[2]), math.sin(odometry_prev[2])
            ddx, ddy = odometry[0] - odometry_prev[0], odometry[1] - odometry_prev[1]
            forward, left = c * ddx + s * ddy, -s * ddx + c * ddy
            c, s = math.cos(pose[2]), math.sin(pose[2])
            predicted = (pose[0] + c * forward - s * left, pose[1] + s * forward + c * left,
                         pose[2] + odometry[2] - odometry_prev[2])
            aligned, pairs, mse = predicted, 0, NAN
            if body and keyframe:
                placed = place(predicted, body)
                increment = (0.0, 0.0, 0.0)
                found = pair(placed, placed, keyframe, p["max_pair_distance"])
                pairs, mse = statistics(found)
                done = 0
                while pairs >= MIN_PAIRS and done < int(p["iterations"]):
                    clear_of(mse, p["mse_threshold"], "MSE at mse_threshold")
                    if mse <= p["mse_threshold"]:
                        break
                    theta, tx, ty = align(found)
                    increment = (tx, ty, theta)
                    done += 1
                    found = pair(placed, place(increment, placed), keyframe,
                                 p["max_pair_distance"])
                    pairs, mse = statistics(found)
                c, s = math.cos(increment[2]), math.sin(increment[2])
                aligned = (c * predicted[0] - s * predicted[1] + increment[0],
                           s * predicted[0] + c * predicted[1] + increment[1],
                           predicted[2] + increment[2])
            fraction = pairs / len(body) if body else NAN
            clear_of(mse, p["accept_mse"], "MSE at accept_mse")
            clear_of(fraction, p["accept_fraction"], "fraction at accept_fraction")
            good = pairs >= MIN_PAIRS and mse <= p["accept_mse"] \
                and fraction >= p["accept_fraction"]
            pose = aligned if good else predicted
        odometry_prev = odometry
        moved = math.hypot(pose[0] - key_pose[0], pose[1] - key_pose[1])
        turned = abs(pose[2] - key_pose[2])
        clear_of(moved, p["keyframe_distance"], "keyframe distance")
        clear_of(turned, p["keyframe_angle"], "keyframe angle")
        if len(keyframe) < MIN_PAIRS or moved > p["keyframe_distance"] \
                or turned > p["keyframe_angle"]:
            keyframe, key_pose = place(pose, body), pose
        rows.append({"x": pose[0], "y": pose[1], "theta": pose[2], "mse": mse,
                     "matched_fraction": fraction})
    return rows


# --- cases ----------------------------------------------------------------------------------

def case(name, geometry, beams, steps, forward, turn, scale, bias, noise, seed, params=None,
         edit=None):
    rng = random.Random(seed)
    truth = trajectory(steps, forward, turn)
    odometry = drifted(truth, scale, bias)
    scans = [scan(pose, geometry, beams, noise, rng) for pose in truth]
    if edit:
        scans = edit(scans)
    p = {**DEFAULTS, **geometry, **(params or {})}
    rows = run(p, list(zip(scans, odometry, strict=True)))
    given = {**geometry, **(params or {})}
    return {"name": name, "params": given, "dt": 0.1, "tolerance": 1e-9,
            "steps": [{"inputs": {"ranges": r, "x": o[0], "y": o[1], "theta": o[2]},
                       "outputs": out} for r, o, out in zip(scans, odometry, rows, strict=True)]}


def geometry(first_deg, increment_deg, mount=(0.0, 0.0, 0.0)):
    return {"first_angle": math.radians(first_deg), "angle_increment": math.radians(increment_deg),
            "mount_x": mount[0], "mount_y": mount[1], "mount_yaw": math.radians(mount[2])}


def holes(scans):
    """Every 7th beam without a measurement, one scan wholly NaN, negative ranges."""
    out = []
    for k, ranges in enumerate(scans):
        if k == 4:
            out.append([NAN] * len(ranges))
            continue
        out.append([NAN if i % 7 == 0 else (-1.0 if i % 11 == 0 else r)
                    for i, r in enumerate(ranges)])
    return out


def cases():
    full = geometry(-180.0, 3.0, (0.12, 0.0, 0.0))
    return [
        case("drifting odometry corrected, 120 beams all round, keyframes replaced", full, 120,
             10, 0.15, 0.05, 1.06, 0.012, 0.003, 1),
        case("match never good enough: the odometry increments pass through", full, 120, 5,
             0.15, 0.05, 1.06, 0.012, 0.003, 2, {"accept_mse": 1e-7}),
        case("holes, negative ranges, a blind scan and max_range, 90 beams ahead, mounted "
             "turned", geometry(-135.0, 3.0, (0.2, 0.05, 10.0)), 91, 8, 0.12, -0.04, 0.95,
             -0.01, 0.002, 3, {"max_range": 5.5, "iterations": 12.0,
                               "max_pair_distance": 0.25}, holes),
        case("few iterations, tight keyframes", full, 120, 6, 0.1, 0.08, 1.03, 0.008, 0.003,
             4, {"iterations": 3.0, "keyframe_distance": 0.15, "keyframe_angle": 0.1}),
    ]


# --- scan correlation -------------------------------------------------------------------------

CORRELATION_DEFAULTS = {"step": 4.0, "angle_bin": math.pi / 180.0, "max_rotation": math.pi / 4,
                        "point_bin": 0.06, "half_range": 100.0, "max_shift": 30.0,
                        "max_range": INF}


def clear_whole(value, what):
    if math.isfinite(value):
        clear_of(value, float(round(value)), what)


def polar(ranges, p):
    out = []
    for i, r in enumerate(ranges):
        if r >= 0.0 and r < p["max_range"]:
            a = p["mount_yaw"] + p["first_angle"] + i * p["angle_increment"]
            x, y = p["mount_x"] + r * math.cos(a), p["mount_y"] + r * math.sin(a)
            out.append((math.hypot(x, y), math.atan2(y, x)))
        else:
            out.append(None)
    return out


def votes(scan_polar, step, bins):
    width = math.pi / bins
    table = [0.0] * bins
    n = len(scan_polar)
    for i in range(n):
        first, second = scan_polar[i], scan_polar[(i + step) % n]
        if first is None or second is None:
            continue
        dx = second[0] * math.cos(second[1]) - first[0] * math.cos(first[1])
        dy = second[0] * math.sin(second[1]) - first[0] * math.sin(first[1])
        if dx == 0.0 and dy == 0.0:
            continue
        line = math.atan2(dy, dx) % math.pi
        clear_whole(line / width, "line direction on a bin border")
        clear_of(line, math.pi, "line direction at π")
        table[int(line // width) % bins] += 0.5 * (first[0] + second[0])
    return table


def refined_lag(h0, h1, max_lag):
    k = len(h0)
    a = [v - math.fsum(h0) / k for v in h0]
    b = [v - math.fsum(h1) / k for v in h1]
    value = {m: math.fsum(a[j] * b[(j - m) % k] for j in range(k)) / (2 * k)
             for m in range(-(k // 2), k - k // 2)}
    inside = sorted((value[m], m) for m in value if abs(m) < max_lag)
    for m in value:
        clear_of(float(abs(m)), max_lag, "a lag at max_rotation")
    if not inside or not inside[-1][0] > 0.0:
        return NAN
    if len(inside) > 1:
        clear_of(inside[-2][0], inside[-1][0], "two equal correlation maxima")
    peak = inside[-1][1]
    run = [peak]
    for direction in (-1, 1):
        at = peak
        for _ in range(k - 1):
            nxt = at + direction
            wrapped = (nxt + k // 2) % k - k // 2
            if wrapped == peak:
                break
            clear_of(value[wrapped], 0.0, "a correlation value at zero")
            if value[wrapped] <= 0.0:
                break
            run.append(nxt)
            at = nxt
    weights = [value[(m + k // 2) % k - k // 2] for m in run]
    return math.fsum(w * m for w, m in zip(weights, run, strict=True)) / math.fsum(weights)


def best_shift(reference, current, turn, axis, bin_width, half_range, max_shift):
    half_bins = 2 * half_range
    count = 2 * half_bins

    def histogram(scan_polar, rotation):
        counts = [0] * count
        for point in scan_polar:
            if point is None:
                continue
            angle = point[1] + rotation
            v = point[0] * (math.cos(angle) if axis == 0 else math.sin(angle))
            clear_whole(v / bin_width, "a point on a histogram border")
            n = math.floor(v / bin_width) + half_bins
            if 0 <= n < count:
                counts[n] += 1
        return counts

    h0, h1 = histogram(reference, 0.0), histogram(current, turn)
    m0, m1 = sum(h0) / count, sum(h1) / count
    scores = []
    for m in range(-max_shift, max_shift + 1):
        total = math.fsum((h0[n] - m0) * (h1[n - m] - m1)
                          for n in range(max(0, m), min(count, count + m)))
        scores.append((total / (2 * half_range), -m))
    scores.sort()
    clear_of(scores[-2][0], scores[-1][0], "two equal shift maxima")
    return -scores[-1][1]


def correlation(p, scans):
    rows = []
    reference = None
    bins = max(1, round(math.pi / max(p["angle_bin"], math.pi / 720)))
    clear_of(math.pi / p["angle_bin"] % 1.0, 0.5, "half a bin")
    width = math.pi / bins
    half_range = int(p["half_range"])
    for ranges in scans:
        current = polar(ranges, p)
        if reference is None:
            reference = current
        step = int(p["step"])
        centre = refined_lag(votes(reference, step, bins), votes(current, step, bins),
                             p["max_rotation"] / width)
        if math.isnan(centre):
            rows.append({"rotation": NAN, "x": NAN, "y": NAN})
            continue
        turn = centre * width
        shifts = [best_shift(reference, current, turn, axis, p["point_bin"], half_range,
                             int(p["max_shift"])) for axis in (0, 1)]
        rows.append({"rotation": turn, "x": shifts[0] * p["point_bin"],
                     "y": shifts[1] * p["point_bin"]})
    return rows


def correlation_case(name, geometry_params, beams, poses, noise, seed, params=None, edit=None):
    rng = random.Random(seed)
    scans = [scan(pose, geometry_params, beams, noise, rng) for pose in poses]
    if edit:
        scans = edit(scans)
    # the default max_rotation, 45° = 45 bins of 1°, puts a lag on its border
    given = {**geometry_params, "max_rotation": 0.7, **(params or {})}
    rows = correlation({**CORRELATION_DEFAULTS, **given}, scans)
    return {"name": name, "params": given, "dt": 0.1,
            "tolerance": 1e-9,
            "steps": [{"inputs": {"ranges": r}, "outputs": out}
                      for r, out in zip(scans, rows, strict=True)]}


def correlation_cases():
    full = geometry(-179.5, 1.0)  # no beam along an axis: its point would sit on a bin border
    start = (-0.8, -0.3, 0.23)
    path = [start, (-0.6, -0.25, 0.29), (-0.45, -0.1, 0.37), (-0.3, 0.05, 0.18),
            (-0.9, -0.5, 0.05)]
    return [
        correlation_case("a walk in the room, 360 beams all round", full, 360, path, 0.003, 5),
        correlation_case("mounted ahead and turned, 240 beams, coarse bins, max_range",
                         geometry(-120.0, 1.0, (0.15, 0.05, 3.0)), 240, path[:4], 0.002, 6,
                         {"angle_bin": math.radians(2.0), "point_bin": 0.08, "step": 3.0,
                          "max_range": 6.0, "half_range": 80.0, "max_shift": 20.0}),
        correlation_case("a blind scan gives NaN, then the room again", full, 360,
                         path[:3], 0.003, 7, edit=lambda s: [s[0], [NAN] * len(s[1]), s[2]]),
    ]


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


SOURCES = {
    "scan_matcher": "ICP of the scan placed by the odometry prediction on a keyframe scan "
                    "(book §6.2.2, eqs. 6.16–6.30, 2-D closed form), brute-force nearest "
                    "neighbours, acceptance and keyframe rules as in its docstring",
    "scan_correlation": "book §6.2.1, eqs. 6.1–6.15 with 6.7–6.8 corrected: angle and point "
                        "histograms by dictionaries and plain loops, as in its docstring",
}


def render() -> dict[str, str]:
    texts = {}
    for name, make in (("scan_matcher", cases), ("scan_correlation", correlation_cases)):
        data = {"skill": f"slam.{name}",
                "source": f"tests/vectors/make_slam_skill_vectors.py: {SOURCES[name]}",
                "cases": _clean(make())}
        text = json.dumps(data, indent=1, ensure_ascii=False)
        # JSON has no infinity; 1e999 is a valid number that every parser reads as +inf
        texts[f"slam.{name}.json"] = text.replace("-Infinity", "-1e999").replace(
            "Infinity", "1e999") + "\n"
    return texts


def main(argv: list[str]) -> int:
    return write_or_check({OUT / name: text for name, text in render().items()}, argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
