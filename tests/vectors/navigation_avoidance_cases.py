"""Vector cases of the navigation avoidance skills, beside make_navigation_skill_vectors.py.

Safety cone (book §7.2.6, §4.4.1): end points e of beams with a finite range ≥ 0, polar
(ρ, ψ) from the body origin; one with |ψ| ≤ arctan(b/(2r₀₁)) and ρ < r₀₁ is an emergency
(v = ω = 0, rating 1, correction kept). Else the points with |e_y| < b/2 and 0 < e_x < r₀₂
(e = ρ(cos ψ, sin ψ)) are in the corridor: f = their smallest e_x, urgency
u = min(1, max(0, (r₀₂ − f)/(r₀₂ − r₀₁))), correction c = s·turn_gain·(1 − f/r₀₂) with s = −1
when Σe_y > 0, else +1; v = v_planned·(1 − u), ω = ω_planned + c, rating u. An empty corridor:
c ← c·exp(−dt/hold_time), v = v_planned, ω = ω_planned + c, rating 0. Activity ι·rating.

Wandering standpoint (book §7.2.6, Algorithm 7.12, band r_0 < r < r_s, 360° fix): a
phase-by-phase transcription on end points (ρ, ψ) from the body origin — the summed wrapped
heading changes reset after |Σ| ≥ 2π, flipping the side and starting the preference when the
goal distance did not shrink by goal_tolerance since the last check; the corridor toward the
goal; the obstacle's run of hits around the beam nearest the goal; the tangent ψ + s(π/2 −
clamp(2(ρ − r_f)/r_f, ±π/4)) at the nearest echo. Rating 1 − exp(−D/r_s), 0 at the goal;
activity ι. The closed-loop case drives the unicycle with the outputs through a scene of
walls, ray-cast here.
"""

from __future__ import annotations

import math

from navigation_vector_helpers import (  # beside this script
    INF,
    NAN,
    clear_of,
    json_range,
    unicycle,
    wall_scan,
)

CONE_DEFAULTS = {"first_angle": -math.pi / 2, "angle_increment": math.pi / 180.0,
                 "mount_x": 0.0, "mount_y": 0.0, "mount_yaw": 0.0, "width": 0.6,
                 "emergency_distance": 0.4, "evade_distance": 1.2, "turn_gain": 1.0,
                 "hold_time": 1.0}


class Cone:
    """An independent safety-cone avoidance holding its correction."""

    def __init__(self, params):
        self.p = {**CONE_DEFAULTS, **params}
        self.c = 0.0

    def cycle(self, ranges, v_planned, omega_planned, dt):
        """(v, ω, rating); the correction moves on."""
        p = self.p
        start, step = p["mount_yaw"] + p["first_angle"], p["angle_increment"]
        half = math.atan2(p["width"], 2.0 * p["emergency_distance"])
        corridor = []
        for i, r in enumerate(ranges):
            if not (r >= 0.0 and r < INF):
                continue
            angle = start + i * step
            e = (p["mount_x"] + r * math.cos(angle), p["mount_y"] + r * math.sin(angle))
            rho, psi = math.hypot(*e), math.atan2(e[1], e[0])
            clear_of(abs(psi), half, "bearing against the emergency cone")
            clear_of(rho, p["emergency_distance"], "distance against r01")
            if abs(psi) <= half and rho < p["emergency_distance"]:
                return 0.0, 0.0, 1.0
            clear_of(abs(e[1]), p["width"] / 2, "offset against the corridor")
            clear_of(e[0], p["evade_distance"], "distance against r02")
            if abs(e[1]) < p["width"] / 2 and 0.0 < e[0] < p["evade_distance"]:
                corridor.append(e)
        if not corridor:
            self.c *= math.exp(-dt / p["hold_time"])
            return v_planned, omega_planned + self.c, 0.0
        front = min(x for x, _ in corridor)
        lateral = math.fsum(y for _, y in corridor)
        clear_of(lateral, 0.0, "side of the corridor's echoes")
        far, near = p["evade_distance"], p["emergency_distance"]
        urgency = min(1.0, max(0.0, (far - front) / (far - near)))
        self.c = (-1.0 if lateral > 0.0 else 1.0) * p["turn_gain"] * (1.0 - front / far)
        return v_planned * (1.0 - urgency), omega_planned + self.c, urgency


def cone_case(name, params, steps_in, dt=0.1):
    """A case of cycles (ranges, v_planned, omega_planned, stimulation)."""
    cone = Cone(params)
    steps = []
    for ranges, v_planned, omega_planned, iota in steps_in:
        v, omega, rating = cone.cycle(ranges, v_planned, omega_planned, dt)
        steps.append({"inputs": {"ranges": [json_range(r) for r in ranges],
                                 "v_planned": v_planned, "omega_planned": omega_planned,
                                 "stimulation": iota},
                      "outputs": {"v": v, "omega": omega, "activity": iota * rating,
                                  "target_rating": rating}})
    return {"name": name, "params": params, "dt": dt, "steps": steps}


def cone_cases():
    """Cases of navigation.safety_cone."""
    degree = math.pi / 180.0
    ten = {"first_angle": -90 * degree, "angle_increment": 10 * degree}
    free = [INF] * 19
    right_box = wall_scan(19, -90 * degree, 10 * degree, [((0.8, -0.25), (0.8, 0.05))])
    left_box = wall_scan(19, -90 * degree, 10 * degree, [((0.9, -0.05), (0.9, 0.28))])
    close = [INF] * 9 + [0.3] + [INF] * 9
    edge = [INF] * 4 + [0.3] + [INF] * 14
    return [
        cone_case("free corridor: the plan passes unchanged", ten,
                  [(free, 0.4, 0.1, 1.0), (free, 0.3, -0.2, 0.5)]),
        cone_case("obstacle right of centre: turn left, slow down, then fade", ten,
                  [(right_box, 0.5, 0.0, 1.0), (right_box, 0.5, 0.2, 0.8)]
                  + [(free, 0.5, 0.0, 1.0)] * 4),
        cone_case("obstacle left of centre while turning", {**ten, "turn_gain": 2.0,
                                                            "hold_time": 0.3},
                  [(left_box, 0.3, 0.4, 1.0), (free, 0.3, 0.4, 1.0), (free, 0.3, 0.4, 1.0)]),
        cone_case("emergency stop keeps the correction for afterwards", ten,
                  [(right_box, 0.5, 0.0, 1.0), (close, 0.5, 0.0, 0.6), (free, 0.5, 0.0, 1.0)]),
        cone_case("at the corridor's edge outside the emergency cone: urgent, no stop", ten,
                  [(edge, 0.4, 0.0, 1.0)]),
        cone_case("mount offset, NaN and negative beams, 181 beams",
                  {"mount_x": 0.15, "mount_y": -0.03, "mount_yaw": 0.02, "width": 0.5,
                   "emergency_distance": 0.3, "evade_distance": 1.0},
                  [([NAN, -1.0] + wall_scan(179, -88 * degree, degree,
                                            [((0.7, -0.3), (0.75, 0.12))]), 0.6, -0.1, 1.0)],
                  dt=0.05),
    ]


WANDER_DEFAULTS = {"first_angle": -math.pi / 2, "angle_increment": math.pi / 180.0,
                   "mount_x": 0.0, "mount_y": 0.0, "mount_yaw": 0.0, "sensor_range": 3.0,
                   "follow_distance": 0.6, "width": 0.4, "speed": 0.3, "turn_gain": 2.0,
                   "goal_tolerance": 0.1, "gap": 0.3, "preference_time": 20.0}


def wrap(angle):
    """angle in (−π, π] (math.remainder gives [−π, π]; −π becomes π)."""
    value = math.remainder(angle, 2.0 * math.pi)
    return math.pi if value == -math.pi else value


class Wanderer:
    """An independent transcription of the wandering standpoint algorithm."""

    def __init__(self, params):
        self.p = {**WANDER_DEFAULTS, **params}
        self.phase, self.side, self.turned, self.check = "goal", 1.0, 0.0, None
        self.prefer, self.previous = 0.0, None

    def _points(self, ranges):
        p = self.p
        start, step = p["mount_yaw"] + p["first_angle"], p["angle_increment"]
        points = []
        for i, r in enumerate(ranges):
            angle = start + i * step
            if r >= 0.0 and r < INF:
                e = (p["mount_x"] + r * math.cos(angle), p["mount_y"] + r * math.sin(angle))
                points.append((math.hypot(*e), math.atan2(e[1], e[0])))
            else:
                points.append((INF, angle))
        return points

    def cycle(self, ranges, pose, goal, dt):
        """(v, ω, rating); the memory moves on."""
        p = self.p
        if not all(math.isfinite(value) for value in (*pose, *goal)):
            return 0.0, 0.0, 1.0  # no pose or no goal: standstill, the memory as it was
        distance = math.hypot(goal[0] - pose[0], goal[1] - pose[1])
        bearing = wrap(math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - pose[2])
        if self.previous is None:
            self.previous, self.check = pose[2], distance
        self.turned += wrap(pose[2] - self.previous)
        self.previous = pose[2]
        clear_of(abs(self.turned), 2.0 * math.pi, "turning against a full turn")
        if abs(self.turned) >= 2.0 * math.pi:
            self.turned = 0.0
            clear_of(distance, self.check - p["goal_tolerance"], "progress at the check")
            if distance >= self.check - p["goal_tolerance"]:
                self.prefer, self.side = p["preference_time"], -self.side
            self.check = distance
        self.prefer = max(0.0, self.prefer - dt)
        clear_of(distance, p["goal_tolerance"], "goal distance")
        rating = 0.0 if distance <= p["goal_tolerance"] else \
            1.0 - math.exp(-distance / p["sensor_range"])
        if distance <= p["goal_tolerance"]:
            self.phase = "arrived"
            return 0.0, 0.0, rating
        points = self._points(ranges)
        reach = min(p["sensor_range"], distance)
        blocking = INF
        for rho, psi in points:
            if rho == INF:
                continue
            along, lateral = rho * math.cos(psi - bearing), rho * math.sin(psi - bearing)
            clear_of(along, reach, "corridor reach")
            clear_of(abs(lateral), p["width"] / 2, "corridor width")
            if 0.0 < along < reach and abs(lateral) < p["width"] / 2:
                blocking = min(blocking, along)
        if self.phase == "follow":
            if blocking == INF:
                self.phase = "goal"
        else:
            clear_of(blocking, p["follow_distance"], "block against the following distance")
            if blocking <= p["follow_distance"]:
                self._choose(points, bearing)
                self.phase = "follow"
            else:
                self.phase = "goal"
        direction = bearing
        if self.phase == "follow":
            finite = [(rho, k) for k, (rho, _) in enumerate(points) if rho < INF]
            if finite:
                finite.sort()
                if len(finite) > 1:
                    clear_of(finite[1][0], finite[0][0], "nearest echo")
                rho, k = finite[0]
                r_f = p["follow_distance"]
                correction = min(max(2.0 * (rho - r_f) / r_f, -math.pi / 4), math.pi / 4)
                direction = wrap(points[k][1] + self.side * (math.pi / 2 - correction))
        return (p["speed"] * max(0.0, math.cos(direction)), p["turn_gain"] * direction,
                rating)

    def _choose(self, points, bearing):
        p = self.p
        offsets = sorted((abs(wrap(psi - bearing)), k) for k, (_, psi) in enumerate(points))
        clear_of(offsets[1][0], offsets[0][0], "beam nearest the goal")
        centre = offsets[0][1]

        def hit(k):
            clear_of(points[k][0], p["sensor_range"], "echo against r_s")
            return points[k][0] < p["sensor_range"]

        if not hit(centre):
            return
        ends = []
        for direction in (1, -1):
            k = centre
            while 0 <= k + direction < len(points) and hit(k + direction):
                jump = abs(points[k + direction][0] - points[k][0])
                clear_of(jump, p["gap"], "range jump")
                if jump >= p["gap"]:
                    break
                k += direction
            ends.append(k)
        left = wrap(points[ends[0]][1] - bearing)
        right = wrap(bearing - points[ends[1]][1])
        clear_of(left, right, "edge angles")
        self.side = 1.0 if (left <= right) != (self.prefer > 0.0) else -1.0


def wander_steps(wanderer, scans_poses, goal, dt, iotas, goals=None):
    """Steps for given (ranges, pose) pairs; `goals` gives a goal per step instead of `goal`."""
    steps = []
    for n, ((ranges, pose), iota) in enumerate(zip(scans_poses, iotas, strict=True)):
        target = goals[n] if goals else goal
        v, omega, rating = wanderer.cycle(ranges, pose, target, dt)
        given = all(math.isfinite(value) for value in (*pose, *target))
        steps.append({"inputs": {"ranges": [json_range(r) for r in ranges],
                                 "x": json_range(pose[0]), "y": json_range(pose[1]),
                                 "heading": json_range(pose[2]),
                                 "goal_x": json_range(target[0]),
                                 "goal_y": json_range(target[1]), "stimulation": iota},
                      "outputs": {"v": v, "omega": omega, "activity": iota if given else 0.0,
                                  "target_rating": rating}})
    return steps


def wander_closed_loop(name, params, walls, pose, goal, count, dt=0.05):
    """A case driving the unicycle through `walls` with the outputs (a full-circle scan)."""
    wanderer = Wanderer(params)
    p = wanderer.p
    beams = round(2.0 * math.pi / p["angle_increment"])
    steps = []
    for _ in range(count):
        ranges = wall_scan(beams, p["first_angle"], p["angle_increment"], walls, pose)
        ranges = [r if r < p["sensor_range"] else INF for r in ranges]
        (step,) = wander_steps(wanderer, [(ranges, pose)], goal, dt, [1.0])
        steps.append(step)
        pose = unicycle(pose, step["outputs"]["v"], step["outputs"]["omega"], dt)
    return {"name": name, "params": params, "dt": dt, "tolerance": 1e-9, "steps": steps}


def wander_cases():
    """Cases of navigation.wandering_standpoint."""
    degree = math.pi / 180.0
    five = {"first_angle": -90 * degree, "angle_increment": 5 * degree}
    free = [INF] * 37
    # a wall across the goal line, its left end nearer the line than its right end
    block = wall_scan(37, -90 * degree, 5 * degree, [((0.5, -0.9), (0.5, 0.35))])
    spin = Wanderer(five)
    spin_poses = [((0.0, 0.0, 0.52 * k)) for k in range(14)]
    spin_steps = wander_steps(spin, [(free, q) for q in spin_poses] + [(block, spin_poses[-1])],
                              (5.0, 0.2), 0.1, [1.0] * 15)
    near = Wanderer(five)
    near_steps = wander_steps(near, [(block, (0.0, 0.0, 0.0)), (free, (0.0, 0.0, 0.0)),
                                     (block, (0.0, 0.0, 0.0))], (5.0, 0.2), 0.1, [1.0, 0.3, 1.0])
    return [
        wander_closed_loop("around a box to the goal, closed loop",
                           {"first_angle": -177.5 * degree, "angle_increment": 5 * degree,
                            "speed": 0.4},
                           [((2.0, -1.0), (3.0, -1.0)), ((3.0, -1.0), (3.0, 0.7)),
                            ((3.0, 0.7), (2.0, 0.7)), ((2.0, 0.7), (2.0, -1.0))],
                           (0.007, 0.0, 0.0), (5.0, 0.1), 420),
        {"name": "blocked: follow on the nearer edge's side, free again: to the goal",
         "params": five, "dt": 0.1, "tolerance": 1e-9, "steps": near_steps},
        {"name": "a full turn without progress flips the side and prefers the larger angle",
         "params": five, "dt": 0.1, "tolerance": 1e-9, "steps": spin_steps},
        {"name": "no goal or no pose (NaN): standstill with activity 0, the memory kept",
         "params": five, "dt": 0.1, "tolerance": 1e-9,
         "steps": wander_steps(Wanderer(five), [(block, (0.0, 0.0, 0.0))] * 2
                               + [(block, (0.0, 0.0, NAN)), (block, (0.0, 0.0, 0.0))],
                               None, 0.1, [1.0] * 4,
                               goals=[(5.0, 0.2), (NAN, NAN), (5.0, 0.2), (5.0, 0.2)])},
        {"name": "at the goal: standstill and rating 0",
         "params": five, "dt": 0.1, "tolerance": 1e-9,
         "steps": wander_steps(Wanderer(five), [(block, (1.0, 1.0, 0.3))], (1.05, 0.97), 0.1,
                               [0.7])},
    ]
