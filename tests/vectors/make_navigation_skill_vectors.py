"""Write the shared vectors of the navigation behaviour skills, independently of the library.

    .venv/bin/python tests/vectors/make_navigation_skill_vectors.py [--check]

writes `tests/vectors/skills/navigation.<skill>.json`. Nothing here imports ib2c.

Path tracker (book §7.3, eqs. 7.35–7.43, with the corrected V' = −z_e'ᵀQ1 z_e'): the
reference point of a segment a → b is r = a + s·û, û = (b − a)/|b − a|, moving with
ṙ = path_speed·û until s reaches |b − a|; a new segment starts s at the robot's foot point
clamp((p − a)·û, 0, |b − a|), and after each cycle s ← clamp(s + path_speed·dt, foot,
min(foot + lead, |b − a|)). The wanted acceleration q1·(ṙ − v·h) + q0·(r − p), h the heading's
unit vector, splits into its component along h (v̇, integrated into v within [min_speed,
max_speed] after the cycle) and across h divided by v (ω, limited to ±max_rate). Rating
min(|r − p|/error_tolerance, 1), activity ι. Without a segment (a pose or segment value NaN
or infinite, a planner without a plan): v = ω = 0, rating 1, activity 0, and the tracker
starts over (v = min_speed, the next segment new). Closed-loop cases move the robot by the exact
unicycle arc of the commanded (v, ω) over dt, so the inputs of a step follow from the outputs
of the one before, as on a robot.

Polar histogram (book §7.2.7, Fig. 7.41, one sector per beam): beam i points along
φᵢ = mount_yaw + first_angle + i·Δ from the mount; it is free when it has no echo, or when its
end point lies at least horizon + extent(φᵢ) from the body origin (extent of the circle ∪ box
outline along the beam); NaN and negative ranges are not free. Valleys are maximal runs of
free beams (itertools.groupby); a beam is a candidate when gap/2 fits between it and either
end of its run; candidates are ranked by (|φᵢ − goal| folded into [0, π] with
math.remainder, index); the goal itself is the control angle when it lies within Δ/2 of the
winner. v = speed·max(cos φ*, 0), ω = omega_max·clamp(φ*/beta_max, ±1), rating = deviation/π
(1 without a candidate, v = ω = 0 then), activity ι·rating. Every decision is kept clear of
its border by 1e-9.

Potential field (book §7.2.7, Fig. 7.40): each beam's end point e = mount + r·(cos, sin) from
the body origin, |e| raised to at least 1 mm, pushes by −obstacle_gain·(ê_x/|e|)·ê when
|e| < influence and ê_x > 0 (ê = e/|e|; no echo and no measurement do not push); the goal
pulls by goal_gain·(cos β, sin β); the sum F (math.fsum per axis) gives θ = atan2(F),
v = speed·max(0, cos θ), ω = turn_gain·θ, rating max(0, 1 − |F|/goal_gain), activity ι;
|F| < stall_force: v = ω = 0, rating 1. A goal bearing NaN or infinite (no goal): v = ω = 0,
rating 1, activity 0.

Wall following (book §7.2.8, Fig. 7.56): end points e (beams with a finite range ≥ 0) at
bearing ψ = atan2(e); one with |ψ| < window/2 and |e| < front_distance is an inside corner
(v = speed/2, ω = −s·max_rate, rating 1; s = ±1 the side's sign); the points with ψ within
window of s·90° (math.remainder) are the wall's, fewer than 3: v = speed, ω = s·search_rate,
rating 1; else the principal axis of their covariance, γ = ½·atan2(2Sxy, Sxx − Syy), and the
distance of the origin from the line through their mean, d = |(0 − mean)×(cos γ, sin γ)|,
give ω = clamp(k_d·s·(d − d*) + k_h·γ, ±max_rate), v = speed, rating min(|d − d*|/d*, 1),
activity ι.

The safety cone and the wandering standpoint: `navigation_avoidance_cases.py` beside this
script.
"""

from __future__ import annotations

import itertools
import json
import math
import sys
from pathlib import Path

from freshness import write_or_check  # beside this script
from navigation_avoidance_cases import cone_cases, wander_cases  # beside this script
from navigation_vector_helpers import (  # beside this script
    INF,
    NAN,
    clear_of,
    json_range,
    unicycle,
    wall_scan,
)

OUT = Path(__file__).resolve().parent / "skills"

TRACKER_DEFAULTS = {"q0": 1.0, "q1": 2.0, "path_speed": 0.3, "min_speed": 0.05,
                    "max_speed": 0.6, "max_rate": 1.5, "lead": 0.5, "error_tolerance": 0.5}


def _limit(value, low, high):
    """value within [low, high], the upper limit winning when low > high."""
    return min(max(value, low), high)


class Tracker:
    """An independent path tracker: vectors as tuples, the reference as a point."""

    def __init__(self, params):
        self.p = {**TRACKER_DEFAULTS, **params}
        self.v = _limit(self.p["min_speed"], self.p["min_speed"], self.p["max_speed"])
        self.s = 0.0
        self.last = None

    def _reference(self, pose, a, b):
        span = (b[0] - a[0], b[1] - a[1])
        length = math.sqrt(span[0] ** 2 + span[1] ** 2)
        direction = (span[0] / length, span[1] / length) if length > 0.0 else (0.0, 0.0)
        foot = _limit((pose[0] - a[0]) * direction[0] + (pose[1] - a[1]) * direction[1],
                      0.0, length)
        s = self.s if (a, b) == self.last else foot
        point = (a[0] + s * direction[0], a[1] + s * direction[1])
        speed = self.p["path_speed"] if s < length else 0.0
        return point, (speed * direction[0], speed * direction[1]), s, foot, length

    def cycle(self, pose, a, b, iota, dt):
        """(v, ω, activity, rating) of this cycle; then the state moves on."""
        p = self.p
        if not all(math.isfinite(value) for value in (*pose, *a, *b)):
            self.v = _limit(p["min_speed"], p["min_speed"], p["max_speed"])
            self.s, self.last = 0.0, None
            return 0.0, 0.0, 0.0, 1.0
        point, velocity, s, foot, length = self._reference(pose, a, b)
        h = (math.cos(pose[2]), math.sin(pose[2]))
        error = (point[0] - pose[0], point[1] - pose[1])
        wanted = tuple(p["q1"] * (velocity[k] - self.v * h[k]) + p["q0"] * error[k]
                       for k in range(2))
        along = wanted[0] * h[0] + wanted[1] * h[1]
        across = wanted[1] * h[0] - wanted[0] * h[1]
        omega = _limit(across / self.v, -p["max_rate"], p["max_rate"])
        rating = min(math.sqrt(error[0] ** 2 + error[1] ** 2) / p["error_tolerance"], 1.0)
        result = (self.v, omega, iota, rating)
        self.s = _limit(s + p["path_speed"] * dt, foot, min(foot + p["lead"], length))
        self.last = (a, b)
        self.v = _limit(self.v + along * dt, p["min_speed"], p["max_speed"])
        return result


def tracker_case(name, params, pose, segments, iotas, dt=0.1, closed_loop=True):
    """A case: segment k for the steps listed, pose driven by the outputs when closed_loop."""
    tracker = Tracker(params)
    steps = []
    for (a, b), iota in zip(segments, iotas, strict=True):
        v, omega, activity, rating = tracker.cycle(pose, a, b, iota, dt)
        steps.append({"inputs": {"x": pose[0], "y": pose[1], "heading": pose[2],
                                 "from_x": a[0], "from_y": a[1], "to_x": b[0], "to_y": b[1],
                                 "stimulation": iota},
                      "outputs": {"v": v, "omega": omega, "activity": activity,
                                  "target_rating": rating}})
        if closed_loop:
            pose = unicycle(pose, v, omega, dt)
    return {"name": name, "params": params, "dt": dt, "tolerance": 1e-10, "steps": steps}


def tracker_cases():
    """Cases of navigation.path_tracker."""
    east = ((0.0, 0.0), (4.0, 0.0))
    north = ((4.0, 0.0), (4.0, 3.0))
    slanted = ((-1.0, 2.0), (2.0, -2.0))
    point = ((1.0, 1.0), (1.0, 1.0))
    none = ((NAN, NAN), (NAN, NAN))
    return [
        tracker_case("on the path, speeding up to the reference", {}, (0.0, 0.0, 0.0),
                     [east] * 8, [1.0] * 8),
        tracker_case("lateral offset and heading error, closed loop",
                     {"path_speed": 0.4, "max_speed": 0.8}, (0.5, 0.6, 0.7),
                     [east] * 25, [1.0] * 25),
        tracker_case("corner: the next segment starts at the foot point",
                     {"lead": 0.3}, (3.6, 0.1, 0.2), [east] * 6 + [north] * 10,
                     [1.0] * 16),
        tracker_case("slanted segment behind the robot, rate limited",
                     {"max_rate": 0.4, "q0": 2.0, "q1": 2.5}, (1.0, 1.0, 2.5),
                     [slanted] * 12, [1.0] * 12),
        tracker_case("segment of length zero: the reference rests on the point",
                     {"min_speed": 0.1}, (0.2, 0.3, -1.0), [point] * 8, [1.0] * 8),
        tracker_case("stimulation varies, the state does not care",
                     {"error_tolerance": 0.2}, (0.0, -0.3, 0.0), [east] * 9,
                     [1.0, 0.5, 0.0, 0.0, 0.25, 1.0, 0.75, 0.0, 1.0]),
        tracker_case("open loop: the pose stays while the reference runs to its lead",
                     {"lead": 0.25, "path_speed": 1.0, "max_speed": 2.0}, (0.0, 0.1, 0.3),
                     [east] * 6, [1.0] * 6, closed_loop=False),
        tracker_case("no plan: standing still with activity 0, then the same segment anew",
                     {"min_speed": 0.1}, (0.0, 0.2, 0.1),
                     [east] * 5 + [none] * 3 + [east] * 4 + [((0.0, 0.0), (INF, 0.0))],
                     [1.0, 1.0, 0.5, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]),
    ]


STEERING_DEFAULTS = {"first_angle": -math.pi / 2, "angle_increment": math.pi / 180.0,
                     "mount_x": 0.0, "mount_y": 0.0, "mount_yaw": 0.0, "body_radius": 0.0,
                     "body_half_length": 0.0, "body_half_width": 0.0, "horizon": 1.5,
                     "gap": 0.6, "speed": 0.3, "beta_max": 0.8, "omega_max": 1.0}
def extent(angle, p):
    """Distance from the body origin to the outline (circle ∪ centred box) along angle."""
    c, s = abs(math.cos(angle)), abs(math.sin(angle))
    box = min(p["body_half_length"] / c if c > 1e-12 else INF,
              p["body_half_width"] / s if s > 1e-12 else INF)
    return max(p["body_radius"], box)


def free_beam(distance, angle, p):
    """Whether a beam is free: no echo, or its end point beyond horizon + extent."""
    if not distance >= 0.0:
        return False
    if distance == INF:
        return True
    end = (p["mount_x"] + distance * math.cos(angle), p["mount_y"] + distance * math.sin(angle))
    reach = math.hypot(*end)
    needed = p["horizon"] + extent(angle, p)
    clear_of(reach, needed, "end point distance")
    return reach >= needed


def folded(angle):
    """|angle| folded into [0, π]."""
    return abs(math.remainder(angle, 2.0 * math.pi))


def steer(ranges, goal, p):
    """(v, ω, rating) of the polar-histogram steering."""
    start, step = p["mount_yaw"] + p["first_angle"], p["angle_increment"]
    angles = [start + i * step for i in range(len(ranges))]
    flags = [free_beam(r, a, p) for r, a in zip(ranges, angles, strict=True)]
    candidates = []
    index = 0
    for is_free, run in itertools.groupby(flags):
        length = len(list(run))
        if is_free:
            for i in range(index, index + length):
                for room in ((i - index) * abs(step), (index + length - 1 - i) * abs(step)):
                    clear_of(room, p["gap"] / 2, "room to the valley's end")
                if min(i - index, index + length - 1 - i) * abs(step) >= p["gap"] / 2:
                    candidates.append((folded(angles[i] - goal), i))
        index += length
    if not candidates:
        return 0.0, 0.0, 1.0
    candidates.sort()
    deviation, best = candidates[0]
    if len(candidates) > 1:
        clear_of(candidates[1][0], deviation, "runner-up deviation")
    clear_of(deviation, abs(step) / 2, "deviation against half a step")
    if deviation <= abs(step) / 2:
        direction, deviation = math.remainder(goal, 2.0 * math.pi), 0.0
    else:
        direction = math.remainder(angles[best], 2.0 * math.pi)
    clear_of(abs(direction), math.pi, "control angle")
    v = p["speed"] * max(math.cos(direction), 0.0)
    omega = p["omega_max"] * min(max(direction / p["beta_max"], -1.0), 1.0)
    return v, omega, deviation / math.pi


def steering_case(name, params, scans, iotas):
    """A case of one or more cycles: scans as (ranges, goal_bearing)."""
    p = {**STEERING_DEFAULTS, **params}
    steps = []
    for (ranges, goal), iota in zip(scans, iotas, strict=True):
        v, omega, rating = steer(ranges, goal, p)
        steps.append({"inputs": {"ranges": [json_range(r) for r in ranges],
                                 "goal_bearing": goal, "stimulation": iota},
                      "outputs": {"v": v, "omega": omega, "activity": iota * rating,
                                  "target_rating": rating}})
    return {"name": name, "params": params, "dt": 0.02, "steps": steps}


def steering_cases():
    """Cases of navigation.polar_histogram."""
    degree = math.pi / 180.0
    ten = {"first_angle": -90 * degree, "angle_increment": 10 * degree}
    open_scan = [INF] * 19
    blocked_ahead = [INF] * 6 + [1.0] * 7 + [INF] * 6
    door = [((1.2, -3.0), (1.2, -0.3)), ((1.2, 0.45), (1.2, 3.0))]
    doorway = wall_scan(181, -90 * degree, degree, door)
    narrow = [3.0] * 8 + [INF] * 3 + [0.4] * 8
    ring = [2.0] * 36
    ring[5:9] = [INF] * 4
    return [
        steering_case("open scan: the goal bearing is free", ten,
                      [(open_scan, 0.3), (open_scan, -1.2), (open_scan, 7.0)],
                      [1.0, 0.5, 1.0]),
        steering_case("obstacle ahead: the valley edge nearest the goal", ten,
                      [(blocked_ahead, 0.05), (blocked_ahead, -0.2), (blocked_ahead, 0.9)],
                      [1.0, 0.8, 1.0]),
        steering_case("doorway in a wall, 181 beams", {"horizon": 1.4, "gap": 0.2},
                      [(doorway, 0.6), (doorway, -0.3)], [1.0, 1.0]),
        steering_case("valleys too narrow for the gap: none, or the wide one",
                      {**ten, "gap": 0.5, "horizon": 1.0},
                      [(narrow, 0.0), ([0.5] * 19, 0.0), (narrow[:11] + [INF] * 8, -0.1)],
                      [1.0, 0.6, 1.0]),
        steering_case("NaN beams and negative ranges split a valley",
                      {**ten, "gap": 0.3},
                      [([INF] * 8 + [NAN] + [INF] * 4 + [-1.0] + [INF] * 5, 0.05)], [1.0]),
        steering_case("full ring, body and mount offsets, goal behind",
                      {"first_angle": -math.pi + 5 * degree, "angle_increment": 10 * degree,
                       "mount_x": 0.1, "mount_y": -0.05, "mount_yaw": 0.02,
                       "body_radius": 0.2, "body_half_length": 0.3, "body_half_width": 0.15,
                       "horizon": 1.6, "gap": 0.5, "speed": 0.4, "beta_max": 1.2,
                       "omega_max": 1.5},
                      [(ring, 3.0), (ring, -2.0)], [1.0, 0.3]),
        steering_case("negative angle increment", {"first_angle": 90 * degree,
                                                   "angle_increment": -10 * degree},
                      [(list(reversed(blocked_ahead)), 0.05)], [1.0]),
    ]


FIELD_DEFAULTS = {"first_angle": -math.pi / 2, "angle_increment": math.pi / 180.0,
                  "mount_x": 0.0, "mount_y": 0.0, "mount_yaw": 0.0, "goal_gain": 1.0,
                  "obstacle_gain": 0.05, "influence": 1.5, "speed": 0.3, "turn_gain": 1.0,
                  "stall_force": 1e-3}


def field(ranges, goal, p):
    """(v, ω, rating) of the potential field."""
    start, step = p["mount_yaw"] + p["first_angle"], p["angle_increment"]
    xs, ys = [p["goal_gain"] * math.cos(goal)], [p["goal_gain"] * math.sin(goal)]
    for i, r in enumerate(ranges):
        if not r >= 0.0 or r == INF:
            continue
        angle = start + i * step
        end = (p["mount_x"] + r * math.cos(angle), p["mount_y"] + r * math.sin(angle))
        norm = max(math.hypot(*end), 1e-3)
        clear_of(norm, p["influence"], "end point against the influence")
        if norm >= p["influence"] or p["obstacle_gain"] == 0.0:
            continue
        unit = (end[0] / norm, end[1] / norm) if math.hypot(*end) > 0.0 else (1.0, 0.0)
        clear_of(unit[0], 0.0, "end point beside the vehicle")
        if unit[0] <= 0.0:
            continue
        push = p["obstacle_gain"] * unit[0] / norm
        xs.append(-push * unit[0])
        ys.append(-push * unit[1])
    fx, fy = math.fsum(xs), math.fsum(ys)
    strength = math.hypot(fx, fy)
    clear_of(strength, p["stall_force"], "field strength")
    if strength < p["stall_force"]:
        return 0.0, 0.0, 1.0
    theta = math.atan2(fy, fx)
    return (p["speed"] * max(0.0, math.cos(theta)), p["turn_gain"] * theta,
            max(0.0, 1.0 - strength / p["goal_gain"]))


def field_case(name, params, scans, iotas):
    """A case of one or more cycles: scans as (ranges, goal_bearing)."""
    p = {**FIELD_DEFAULTS, **params}
    steps = []
    for (ranges, goal), iota in zip(scans, iotas, strict=True):
        goal_given = math.isfinite(goal)
        v, omega, rating = field(ranges, goal, p) if goal_given else (0.0, 0.0, 1.0)
        steps.append({"inputs": {"ranges": [json_range(r) for r in ranges],
                                 "goal_bearing": json_range(goal), "stimulation": iota},
                      "outputs": {"v": v, "omega": omega,
                                  "activity": iota if goal_given else 0.0,
                                  "target_rating": rating}})
    return {"name": name, "params": params, "dt": 0.02, "steps": steps}


def field_cases():
    """Cases of navigation.potential_field."""
    degree = math.pi / 180.0
    ten = {"first_angle": -90 * degree, "angle_increment": 10 * degree}
    corridor = wall_scan(161, -80 * degree, degree,
                         [((-1.0, 0.6), (6.0, 0.6)), ((-1.0, -0.9), (6.0, -0.9))])
    pillar = [INF] * 8 + [0.8, 0.7, 0.8] + [INF] * 8
    head_on = [INF] * 9 + [0.5] + [INF] * 9
    return [
        field_case("free field: straight to the goal", ten,
                   [([INF] * 19, 0.4), ([INF] * 19, -2.5), ([INF] * 19, 0.0)], [1.0, 0.3, 0.0]),
        field_case("corridor, 161 beams: pushed toward the middle",
                   {"first_angle": -80 * degree, "obstacle_gain": 0.01},
                   [(corridor, 0.0), (corridor, 0.3)], [1.0, 1.0]),
        field_case("pillar ahead, goal beside it", {**ten, "obstacle_gain": 0.2},
                   [(pillar, 0.2), (pillar, -0.4)], [1.0, 0.7]),
        field_case("local minimum: push equals pull head on",
                   {**ten, "obstacle_gain": 0.5, "goal_gain": 1.0},
                   [(head_on, 0.0), (head_on, 0.3)], [1.0, 1.0]),
        field_case("mount offset, NaN, negative and touching beams",
                   {**ten, "mount_x": 0.2, "mount_y": 0.05, "mount_yaw": 0.1,
                    "obstacle_gain": 0.1, "influence": 2.0, "turn_gain": 2.0, "speed": 0.5},
                   [([NAN, -1.0] + [1.2] * 5 + [0.0] + [INF] * 11, 0.5)], [1.0]),
        field_case("no goal (NaN, infinite bearing): standstill with activity 0",
                   {**ten, "obstacle_gain": 0.2},
                   [(pillar, NAN), (pillar, INF), (pillar, 0.2)], [1.0, 0.5, 1.0]),
        field_case("no push: zero gain and everything beyond the influence",
                   {**ten, "obstacle_gain": 0.0, "influence": 0.5},
                   [([0.4] * 19, 0.7), ([0.6] * 19, 0.7)], [1.0, 1.0]),
    ]


WALL_DEFAULTS = {"first_angle": -math.pi / 2, "angle_increment": math.pi / 180.0,
                 "mount_x": 0.0, "mount_y": 0.0, "mount_yaw": 0.0, "side": 1.0,
                 "distance": 0.5, "speed": 0.3, "distance_gain": 1.0, "heading_gain": 2.0,
                 "max_rate": 1.0, "front_distance": 0.6, "search_rate": 0.3,
                 "window": math.radians(60.0)}


def follow_wall(ranges, p):
    """(v, ω, rating) of the wall following."""
    side = 1.0 if p["side"] >= 0.0 else -1.0
    start, step = p["mount_yaw"] + p["first_angle"], p["angle_increment"]
    points, corner = [], False
    for i, r in enumerate(ranges):
        if not (r >= 0.0 and r < INF):
            continue
        angle = start + i * step
        e = (p["mount_x"] + r * math.cos(angle), p["mount_y"] + r * math.sin(angle))
        psi = math.atan2(e[1], e[0])
        clear_of(abs(psi), p["window"] / 2, "bearing against the front window")
        if abs(psi) < p["window"] / 2:
            clear_of(math.hypot(*e), p["front_distance"], "front point distance")
            if math.hypot(*e) < p["front_distance"]:
                corner = True
        offset = abs(math.remainder(psi - side * math.pi / 2, 2.0 * math.pi))
        clear_of(offset, p["window"], "bearing against the wall window")
        if offset <= p["window"]:
            points.append(e)
    if corner:
        return 0.5 * p["speed"], -side * p["max_rate"], 1.0
    if len(points) < 3:
        return p["speed"], side * p["search_rate"], 1.0
    mx = math.fsum(x for x, _ in points) / len(points)
    my = math.fsum(y for _, y in points) / len(points)
    sxx = math.fsum((x - mx) ** 2 for x, _ in points)
    syy = math.fsum((y - my) ** 2 for _, y in points)
    sxy = math.fsum((x - mx) * (y - my) for x, y in points)
    gamma = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    clear_of(abs(gamma), math.pi / 2, "wall direction")
    distance = abs(-mx * math.sin(gamma) + my * math.cos(gamma))
    error = distance - p["distance"]
    rate = p["distance_gain"] * side * error + p["heading_gain"] * gamma
    for limit in (-p["max_rate"], p["max_rate"]):
        clear_of(rate, limit, "turn rate against its limit")
    return (p["speed"], min(max(rate, -p["max_rate"]), p["max_rate"]),
            min(abs(error) / p["distance"], 1.0))


def wall_case(name, params, scans, iotas):
    """A case of one or more cycles of scans."""
    p = {**WALL_DEFAULTS, **params}
    steps = []
    for ranges, iota in zip(scans, iotas, strict=True):
        v, omega, rating = follow_wall(ranges, p)
        steps.append({"inputs": {"ranges": [json_range(r) for r in ranges],
                                 "stimulation": iota},
                      "outputs": {"v": v, "omega": omega, "activity": iota,
                                  "target_rating": rating}})
    return {"name": name, "params": params, "dt": 0.02, "steps": steps}


def wall_cases():
    """Cases of navigation.wall_following."""
    degree = math.pi / 180.0
    ten = {"first_angle": -175 * degree, "angle_increment": 10 * degree}

    def scene(walls, pose=(0.0, 0.0, 0.0)):
        return wall_scan(36, -175 * degree, 10 * degree, walls, pose)

    left = scene([((-5.0, 0.5), (5.0, 0.5))])
    far_left = scene([((-5.0, 0.8), (5.0, 0.8))])
    converging = scene([((-5.0, 1.0), (5.0, 0.2))])
    corner = scene([((-5.0, 0.5), (0.45, 0.5)), ((0.45, 0.5), (0.45, -5.0))])
    right = scene([((-5.0, -0.4), (5.0, -0.7))], pose=(0.0, 0.0, 0.05))
    corridor = wall_scan(181, -90 * degree + 0.3 * degree, degree,
                         [((-1.0, 0.7), (6.0, 0.55)), ((-1.0, -0.6), (6.0, -0.6))])
    noisy = list(right)
    noisy[3], noisy[5], noisy[30] = NAN, -1.0, INF
    return [
        wall_case("wall on the left at the wanted distance", ten, [left], [1.0]),
        wall_case("wall too far, then converging", ten, [far_left, converging], [1.0, 0.4]),
        wall_case("inside corner ahead", ten, [corner], [1.0]),
        wall_case("no wall: search toward the side", {**ten, "side": -1.0},
                  [[INF] * 36, [3.0] * 3 + [INF] * 33], [1.0, 0.2]),
        wall_case("wall on the right, mount offset, NaN and negative ranges",
                  {**ten, "side": -0.5, "mount_x": 0.1, "mount_y": 0.02, "mount_yaw": 0.01,
                   "distance": 0.45, "distance_gain": 2.0, "heading_gain": 1.0,
                   "max_rate": 2.0},
                  [right, noisy], [1.0, 1.0]),
        wall_case("corridor, 181 beams, rate limited",
                  {"first_angle": -90 * degree + 0.3 * degree, "distance": 0.3,
                   "distance_gain": 3.0, "max_rate": 0.5, "front_distance": 0.3},
                  [corridor], [1.0]),
    ]


def files() -> dict[str, str]:
    """File name → text of every navigation behaviour skill's vector file."""
    tracker = {"skill": "navigation.path_tracker",
               "source": "tests/vectors/make_navigation_skill_vectors.py: book §7.3, eqs. "
                         "7.35–7.43 with a reference point running along the segment",
               "cases": tracker_cases()}
    steering = {"skill": "navigation.polar_histogram",
                "source": "tests/vectors/make_navigation_skill_vectors.py: book §7.2.7, "
                          "Fig. 7.41, one histogram sector per beam",
                "cases": steering_cases()}
    potential = {"skill": "navigation.potential_field",
                 "source": "tests/vectors/make_navigation_skill_vectors.py: book §7.2.7, "
                           "Fig. 7.40, one obstacle per beam",
                 "cases": field_cases()}
    wall = {"skill": "navigation.wall_following",
            "source": "tests/vectors/make_navigation_skill_vectors.py: book §7.2.8, "
                      "Fig. 7.56, regression line of §5.1.1 as the covariance's principal "
                      "axis",
            "cases": wall_cases()}
    cone = {"skill": "navigation.safety_cone",
            "source": "tests/vectors/make_navigation_skill_vectors.py: book §7.2.6 and "
                      "§4.4.1, the safety cone and the vehicle's corridor",
            "cases": cone_cases()}
    wander = {"skill": "navigation.wandering_standpoint",
              "source": "tests/vectors/make_navigation_skill_vectors.py: book §7.2.6, "
                        "Algorithm 7.12 with the corrected band and the 360° fix",
              "cases": wander_cases()}
    return {"navigation.path_tracker.json": json.dumps(tracker, indent=1) + "\n",
            "navigation.wandering_standpoint.json": json.dumps(wander, indent=1) + "\n",
            "navigation.safety_cone.json": json.dumps(cone, indent=1) + "\n",
            "navigation.wall_following.json": json.dumps(wall, indent=1) + "\n",
            "navigation.potential_field.json": json.dumps(potential, indent=1) + "\n",
            "navigation.polar_histogram.json": json.dumps(steering, indent=1) + "\n"}


def main(argv: list[str]) -> int:
    """Write (or with `--check` compare) the files under `skills/`."""
    return write_or_check({OUT / name: text for name, text in files().items()}, argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
