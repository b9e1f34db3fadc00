"""Write the shared vectors of slam.scan_matcher from the algorithm, independently of the library.

    .venv/bin/python tests/vectors/make_slam_skill_vectors.py          (--check only compares)

writes `tests/vectors/skills/slam.scan_matcher.json`. Nothing here imports ib2c. Scans are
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

Every discrete decision (nearest against second nearest, pair limit, thresholds) must be clear
by MARGIN, so rounding in other implementations cannot flip it. Tolerance 1e-9.
"""

from __future__ import annotations

import json
import math
import random
import sys
from pathlib import Path

OUT = Path(__file__).resolve().parent / "skills" / "slam.scan_matcher.json"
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


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def render() -> str:
    data = {"skill": "slam.scan_matcher",
            "source": "tests/vectors/make_slam_skill_vectors.py: ICP of the scan placed by the "
                      "odometry prediction on a keyframe scan (book §6.2.2, eqs. 6.16–6.30, "
                      "2-D closed form), brute-force nearest neighbours, acceptance and "
                      "keyframe rules as in its docstring",
            "cases": _clean(cases())}
    text = json.dumps(data, indent=1, ensure_ascii=False)
    # JSON has no infinity; 1e999 is a valid number that every parser reads as +inf
    return text.replace("-Infinity", "-1e999").replace("Infinity", "1e999") + "\n"


def main() -> None:
    text = render()
    if "--check" in sys.argv[1:]:
        if not OUT.exists() or OUT.read_text(encoding="utf-8") != text:
            raise SystemExit(f"{OUT.name} is out of date: run {Path(__file__).name}")
        return
    OUT.write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
