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
min(|r − p|/error_tolerance, 1), activity ι. Closed-loop cases move the robot by the exact
unicycle arc of the commanded (v, ω) over dt, so the inputs of a step follow from the outputs
of the one before, as on a robot.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from freshness import is_fresh  # beside this script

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


def unicycle(pose, v, omega, dt):
    """The exact arc of a unicycle driving (v, ω) for dt."""
    x, y, heading = pose
    if abs(omega) < 1e-12:
        return (x + v * dt * math.cos(heading), y + v * dt * math.sin(heading), heading)
    turned = heading + omega * dt
    radius = v / omega
    return (x + radius * (math.sin(turned) - math.sin(heading)),
            y - radius * (math.cos(turned) - math.cos(heading)), turned)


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
    ]


def files() -> dict[str, str]:
    """File name → text of every navigation behaviour skill's vector file."""
    tracker = {"skill": "navigation.path_tracker",
               "source": "tests/vectors/make_navigation_skill_vectors.py: book §7.3, eqs. "
                         "7.35–7.43 with a reference point running along the segment",
               "cases": tracker_cases()}
    return {"navigation.path_tracker.json": json.dumps(tracker, indent=1) + "\n"}


def main(argv: list[str]) -> int:
    """Write (or with `--check` compare) the files under `skills/`."""
    stale = []
    for name, text in files().items():
        path = OUT / name
        if "--check" in argv:
            if not is_fresh(path, text):
                stale.append(name)
        else:
            path.write_text(text, encoding="utf-8")
    if stale:
        print("out of date: " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
