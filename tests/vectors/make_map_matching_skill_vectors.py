"""Write the shared vectors of slam.map_matcher from the algorithm, independently of the library.

    .venv/bin/python tests/vectors/make_map_matching_skill_vectors.py   (--check only compares)

writes `tests/vectors/skills/slam.map_matcher.json`. Nothing here imports ib2c; the room and
its ray casting are those of `make_slam_skill_vectors.py`. A robot drives through the room; the
estimate the matcher is given (last cycle's, as over a delayed edge) is the true pose of the
last step plus an error that grows, v and ω are the true motion of the step; every scan
is mapped on the next call by that estimate, as a filter's estimate after the fix. The expected
outputs are those of the algorithm below, with the map as a dictionary of cells:

- every period-th call (the first included), when the estimate is finite: the prediction
  x + vΔt·cos(θ + ωΔt/2), y + vΔt·sin(θ + ωΔt/2), θ + ωΔt (the estimate when v or ω is not
  finite); other calls: all outputs NaN, nothing changes;
- scan points: beam i at φᵢ = mount_yaw + first + i·increment, kept when 0 ≤ r < max_range,
  body point mount + r·(cos φ, sin φ);
- the points placed by the prediction, qᵢ; `iterations` times while there are ≥ 3 pairs:
  pair qᵢ moved by (θ, T) with the nearest cell mean (cells of ≥ min_hits points) among the
  3 × 3 cells around the moved point's cell (rows outer, columns inner, the first of equally
  near ones) within max_pair_distance, then θ = atan2(Σ(ãₓb̃ᵧ − ãᵧb̃ₓ), Σ(ãₓb̃ₓ + ãᵧb̃ᵧ)) of the
  centred pairs (a = q, b = mean), T = b̄ − R(θ)ā; then pair once more; matched pose
  (R(θ)(x, y) + T, θ_pred + θ), rms = √(Σd²/pairs);
- taken when pairs ≥ min_pairs, pairs/points ≥ accept_fraction, rms ≤ accept_rms, the shift
  ≤ max_correction and the turn ≤ max_turn: outputs the pose and max(rms/√pairs, min_sigma),
  else NaN;
  rms and matched_fraction always;
- the scan's points join their cells on the next call, placed by the estimate given then
  (the filter's estimate made with this fix); dropped when that estimate is not finite.

Every discrete decision (cell borders, nearest against second nearest, pair limit, gates)
must be clear by MARGIN, so rounding in other implementations cannot flip it. Tolerance 1e-9.
"""

from __future__ import annotations

import json
import math
import random
import sys
from pathlib import Path

from freshness import write_or_check  # beside this script
from make_slam_skill_vectors import ROOM, cast

OUT = Path(__file__).resolve().parent / "skills"
NAN = float("nan")
INF = float("inf")
MARGIN = 1e-9
DEFAULTS = {"max_range": INF, "period": 5.0, "iterations": 5.0, "max_pair_distance": 0.1,
            "min_hits": 2.0, "min_pairs": 30.0, "accept_fraction": 0.5, "accept_rms": 0.03,
            "max_correction": 0.2, "max_turn": 0.1, "min_sigma": 0.01}
SIZES = {"columns": 160, "rows": 110}  # beams from the scan, cells their product
GRID = {"columns": 160, "rows": 110, "origin_x": -3.5, "origin_y": -2.5, "resolution": 0.05}
GEOMETRY = {"first_angle": -math.pi / 2, "angle_increment": math.pi / 90, "mount_x": 0.08,
            "mount_y": 0.0, "mount_yaw": 0.0}
BEAMS = 91


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN (relative beyond 1) of a decision's `border`."""
    if math.isfinite(value) and math.isfinite(border) \
            and abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


class Map:
    """Cells by (column, row): [points, Σx, Σy]."""

    def __init__(self, p):
        self.p = p
        self.cells = {}

    def cell_of(self, x, y):
        p = self.p
        u, v = (x - p["origin_x"]) / p["resolution"], (y - p["origin_y"]) / p["resolution"]
        clear_of(u, round(u), "cell border x")
        clear_of(v, round(v), "cell border y")
        return math.floor(u), math.floor(v)

    def add(self, x, y):
        column, row = self.cell_of(x, y)
        if 0 <= column < self.p["columns"] and 0 <= row < self.p["rows"]:
            entry = self.cells.setdefault((column, row), [0, 0.0, 0.0])
            entry[0] += 1
            entry[1] += x
            entry[2] += y

    def mean(self, key):
        count, sx, sy = self.cells[key]
        return sx / count, sy / count

    def partner(self, x, y):
        column, row = self.cell_of(x, y)
        limit = self.p["max_pair_distance"] ** 2
        found = []
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                key = (column + dc, row + dr)
                if key in self.cells and self.cells[key][0] >= self.p["min_hits"]:
                    mx, my = self.mean(key)
                    d2 = (mx - x) ** 2 + (my - y) ** 2
                    clear_of(d2, limit, "pair distance")
                    if d2 <= limit:
                        found.append((d2, key))
        if not found:
            return None
        best = min(found, key=lambda item: item[0])  # min keeps the first of equal ones
        for d2, key in found:
            if key != best[1]:
                clear_of(d2, best[0], "second nearest")
        return best


def body_points(ranges, p):
    out = []
    for i, r in enumerate(ranges):
        if r >= 0.0 and r < p["max_range"]:
            a = p["mount_yaw"] + p["first_angle"] + i * p["angle_increment"]
            out.append((p["mount_x"] + r * math.cos(a), p["mount_y"] + r * math.sin(a)))
    return out


def pairs_at(grid, placed, motion):
    theta, tx, ty = motion
    c, s = math.cos(theta), math.sin(theta)
    pairs = []
    for qx, qy in placed:
        found = grid.partner(c * qx - s * qy + tx, s * qx + c * qy + ty)
        if found is not None:
            pairs.append(((qx, qy), grid.mean(found[1]), found[0]))
    return pairs


def alignment(pairs):
    n = len(pairs)
    ax = sum(q[0] for q, _, _ in pairs) / n
    ay = sum(q[1] for q, _, _ in pairs) / n
    bx = sum(m[0] for _, m, _ in pairs) / n
    by = sum(m[1] for _, m, _ in pairs) / n
    cross = sum((q[0] - ax) * (m[1] - by) - (q[1] - ay) * (m[0] - bx) for q, m, _ in pairs)
    dot = sum((q[0] - ax) * (m[0] - bx) + (q[1] - ay) * (m[1] - by) for q, m, _ in pairs)
    theta = math.atan2(cross, dot)
    c, s = math.cos(theta), math.sin(theta)
    return theta, bx - (c * ax - s * ay), by - (s * ax + c * ay)


def matcher(p, steps, dt):
    """Expected outputs of every step {ranges, x, y, theta, v, omega}."""
    grid = Map(p)
    rows = []
    pending = []
    for call, step in enumerate(steps):
        out = dict.fromkeys(("x", "y", "theta", "sigma", "rms", "matched_fraction"), NAN)
        rows.append(out)
        x, y, theta = step["x"], step["y"], step["theta"]
        known = all(math.isfinite(v) for v in (x, y, theta))
        if known:
            for bx, by in pending:
                grid.add(math.cos(theta) * bx - math.sin(theta) * by + x,
                         math.sin(theta) * bx + math.cos(theta) * by + y)
        pending = []
        if call % int(p["period"]) or not known:
            continue
        v, w = step["v"], step["omega"]
        if math.isfinite(v) and math.isfinite(w):
            x, y, theta = (x + v * dt * math.cos(theta + w * dt / 2.0),
                           y + v * dt * math.sin(theta + w * dt / 2.0), theta + w * dt)
        points = body_points(step["ranges"], p)
        placed = [(math.cos(theta) * bx - math.sin(theta) * by + x,
                   math.sin(theta) * bx + math.cos(theta) * by + y) for bx, by in points]
        motion = (0.0, 0.0, 0.0)
        pairs = pairs_at(grid, placed, motion)
        for _ in range(int(p["iterations"])):
            if len(pairs) < 3:
                break
            motion = alignment(pairs)
            pairs = pairs_at(grid, placed, motion)
        a, tx, ty = motion
        mx = math.cos(a) * x - math.sin(a) * y + tx
        my = math.sin(a) * x + math.cos(a) * y + ty
        mtheta = theta + a
        rms = math.sqrt(sum(d2 for _, _, d2 in pairs) / len(pairs)) if pairs else NAN
        fraction = len(pairs) / len(points) if points else NAN
        shift = math.hypot(mx - x, my - y)
        for value, border, what in ((len(pairs), p["min_pairs"], "pairs"),
                                    (fraction, p["accept_fraction"], "fraction"),
                                    (rms, p["accept_rms"], "rms"),
                                    (shift, p["max_correction"], "shift"),
                                    (abs(a), p["max_turn"], "turn"),
                                    (rms / math.sqrt(max(len(pairs), 1)), p["min_sigma"],
                                     "sigma floor")):
            clear_of(value, border, what)
        if (len(pairs) >= p["min_pairs"] and fraction >= p["accept_fraction"]
                and rms <= p["accept_rms"] and shift <= p["max_correction"]
                and abs(a) <= p["max_turn"]):
            out.update(x=mx, y=my, theta=mtheta,
                       sigma=max(rms / math.sqrt(len(pairs)), p["min_sigma"]))
        out.update(rms=rms, matched_fraction=fraction)
        pending = points
    return rows


def scan(pose, noise, rng):
    x, y, theta = pose
    ox = x + math.cos(theta) * GEOMETRY["mount_x"]
    oy = y + math.sin(theta) * GEOMETRY["mount_x"]
    ranges = []
    for i in range(BEAMS):
        r = cast(ROOM, ox, oy, theta + GEOMETRY["first_angle"] + i * GEOMETRY["angle_increment"])
        ranges.append(round(r + rng.gauss(0.0, noise), 6) if math.isfinite(r) else r)
    return ranges


def drive(count, dt, speed, turn):
    """True poses and (v, ω) of a robot driving at constant speed and turn rate."""
    poses = [(-1.2, -0.5, 0.3)]
    for _ in range(count):
        x, y, theta = poses[-1]
        middle = theta + turn * dt / 2.0
        poses.append((x + speed * dt * math.cos(middle), y + speed * dt * math.sin(middle),
                      theta + turn * dt))
    return poses


def case(name, params, count, dt, speed, turn, drift, seed, edit=None):
    """Steps of a drive: the scan of every true pose, the estimate of the step before it."""
    rng = random.Random(seed)
    poses = drive(count, dt, speed, turn)
    steps = []
    for k in range(1, count + 1):
        tx, ty, tt = poses[k - 1]
        error = drift(k)
        steps.append({"ranges": scan(poses[k], 0.003, rng), "x": tx + error[0],
                      "y": ty + error[1], "theta": tt + error[2], "v": speed, "omega": turn})
    if edit:
        edit(steps)
    given = {**GEOMETRY, **{k: v for k, v in GRID.items() if k not in SIZES}, **params}
    rows = matcher({**DEFAULTS, **GRID, **given}, steps, dt)
    return {"name": name, "sizes": SIZES, "params": given, "dt": dt, "tolerance": 1e-9,
            "steps": [{"inputs": step, "outputs": out}
                      for step, out in zip(steps, rows, strict=True)]}


def spoil(steps):
    """A blind scan, a NaN estimate, NaN odometry, an estimate 0.5 m off along x (the
    walls along x let ICP slide; the match is taken with 60 % of the points paired)."""
    steps[8]["ranges"] = [NAN] * BEAMS
    steps[10]["x"] = NAN
    steps[12]["v"] = NAN
    steps[14]["x"] += 0.5


def cases():
    return [
        case("a drive through the room, the estimate drifting away", {"period": 2.0,
             "max_range": 6.0}, 24, 0.05, 0.4, 0.3,
             lambda k: (0.002 * k, -0.0015 * k, 0.0008 * k), 3),
        case("spoilt inputs, every call matched, one hit per cell, looser gates",
             {"period": 1.0, "min_hits": 1.0, "min_pairs": 20.0, "accept_rms": 0.05,
              "iterations": 3.0}, 18, 0.1, 0.3, -0.2,
             lambda k: (0.004 * k, 0.003 * k, -0.001 * k), 4, spoil),
        case("no alignment (0 iterations), tight gates refuse", {"period": 3.0,
             "iterations": 0.0, "accept_rms": 0.004, "max_range": 6.0}, 15, 0.1, 0.2, 0.1,
             lambda k: (0.003 * k, 0.0, 0.0), 5),
    ]


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def render() -> dict[str, str]:
    data = {"skill": "slam.map_matcher",
            "source": "tests/vectors/make_map_matching_skill_vectors.py: ICP of each scan on "
                      "the cell means of a map of the scans before (book §6.2.2, 2-D closed "
                      "form), a dictionary of cells and plain loops, as in its docstring",
            "cases": _clean(cases())}
    text = json.dumps(data, indent=1, ensure_ascii=False)
    # JSON has no infinity; 1e999 is a valid number that every parser reads as +inf
    return {"slam.map_matcher.json": text.replace("-Infinity", "-1e999").replace(
        "Infinity", "1e999") + "\n"}


def main(argv: list[str]) -> int:
    return write_or_check({OUT / name: text for name, text in render().items()}, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
