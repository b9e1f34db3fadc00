"""Write the shared vectors of the basic-ability skills (book §7.2.8), independently of ib2c.

    .venv/bin/python tests/vectors/make_ability_skill_vectors.py [--check]

writes `tests/vectors/skills/navigation.{change_direction,s_curve,curvature_turn,
avoid_wall}.json`. Nothing here imports ib2c.

Every skill is a manoeuvre: idle, it outputs (speed, 0) with rating 0; after a cycle whose
stimulation reaches start_threshold — with the stimulation below it the cycle before (or
at the first cycle), except for avoid_wall — the next cycle starts the manoeuvre with the
command of the triggering cycle, which then runs to its end whatever the stimulation does.
The time t (or the curve's progress) is summed cycle by cycle from 0; the manoeuvre ends
after the cycle where the sum reaches its end. Activity = stimulation throughout.

- change of direction by Δφ (7.18–7.21, 2π/T): T = √(2π|Δφ|/a_max), φ(t) = (Δφ/T)·(t −
  T·sin(2πt/T)/(2π)); ω = (φ(min(t + Δt, T)) − φ(t))/Δt; rating 1 − φ(t)/Δφ;
- S-curve by d (r = |v|/ω₀): d limited to ±4r, φ₀ = arccos(1 − |d|/(2r)), two arcs of
  φ₀/ω₀ each, φ(t) = ±ω₀·(t, or 2t₁ − t on the second arc); ω as above; rating 1 − t/(2t₁);
- curvature-steady turn by 2α (trigonometric curve, 7.23–7.24, K with the exponent 3/2):
  α = min(|Δφ|/2, 1.4), x from −x0 to x0, x0 = (π/2)R tan α, A = R tan²α; ω = ±v·|K(x)|
  for y = A cos(πx/(2x0)); x += vΔt/√(1 + y'²); rating (x0 − x)/(2x0);
- avoiding a wall: the trigger also needs distance − vΔt ≤ v/ω₀ + margin; φ(t) = ±ω₀t up
  to T = (π/2)/ω₀; rating 1 − t/T.

Closed-loop cases of avoid_wall drive a unicycle (the exact arc of each cycle's (v, ω))
toward a wall x = X, the distance ahead being (X − x)/cos φ (inf for cos φ ≤ 0).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from freshness import write_or_check  # beside this script
from navigation_vector_helpers import clear_of, unicycle  # beside this script

OUT = Path(__file__).resolve().parent / "skills"
INF = float("inf")
NAN = float("nan")

DEFAULTS = {
    "navigation.change_direction": {"speed": 0.3, "max_acceleration": 1.0,
                                    "start_threshold": 0.5},
    "navigation.s_curve": {"speed": 0.3, "rate": 0.5, "start_threshold": 0.5},
    "navigation.curvature_turn": {"speed": 0.3, "radius": 1.0, "start_threshold": 0.5},
    "navigation.avoid_wall": {"speed": 0.3, "rate": 0.5, "margin": 0.2, "side": 1.0,
                              "start_threshold": 0.5},
}
PORT = {"navigation.change_direction": "angle", "navigation.s_curve": "offset",
        "navigation.curvature_turn": "angle", "navigation.avoid_wall": "distance"}


class Timed:
    """A manoeuvre in time with a heading schedule."""

    def __init__(self, end, heading, rating):
        self.end, self.heading, self.rating, self.t = end, heading, rating, 0.0

    def omega(self, p, dt):
        return (self.heading(min(self.t + dt, self.end)) - self.heading(self.t)) / dt

    def advance(self, p, dt):
        self.t += dt
        clear_of(self.t, self.end, "time against the end")
        return self.t < self.end


class Curve:
    """The trigonometric curve, x from −x0 to x0."""

    def __init__(self, p, angle):
        alpha = min(abs(angle) / 2.0, 1.4)
        self.s = math.copysign(1.0, angle) if angle != 0.0 else 1.0
        self.x0 = math.pi / 2.0 * p["radius"] * math.tan(alpha)
        self.a = p["radius"] * math.tan(alpha) ** 2
        self.x = -self.x0
        self.p = p

    def _derivatives(self):
        k = math.pi / (2.0 * self.x0)
        return -self.a * k * math.sin(k * self.x), -self.a * k * k * math.cos(k * self.x)

    def omega(self, p, dt):
        first, second = self._derivatives()
        return self.s * p["speed"] * abs(second) / (1.0 + first ** 2) ** 1.5

    def rating(self, _):
        return (self.x0 - self.x) / (2.0 * self.x0)

    @property
    def t(self):
        return self.x

    def advance(self, p, dt):
        first, _ = self._derivatives()
        self.x += p["speed"] * dt / math.hypot(1.0, first)
        clear_of(self.x, self.x0, "x against x0")
        return self.x < self.x0


def plan(skill, p, command, dt):
    """The manoeuvre the command starts, or None."""
    if skill == "navigation.change_direction":
        if command != command or command in (0.0, INF, -INF):
            return None
        duration = math.sqrt(2.0 * math.pi * abs(command) / p["max_acceleration"])
        omega0 = command / duration

        def turned(t):
            return omega0 * (t - duration * math.sin(2.0 * math.pi * t / duration)
                             / (2.0 * math.pi))
        return Timed(duration, turned, lambda t: 1.0 - turned(t) / command)
    if skill == "navigation.s_curve":
        radius = abs(p["speed"]) / p["rate"]
        offset = max(-4.0 * radius, min(4.0 * radius, command))
        if offset == 0.0 or offset != offset:
            return None
        arc = math.acos(max(-1.0, 1.0 - abs(offset) / (2.0 * radius))) / p["rate"]
        side = math.copysign(p["rate"], offset)
        return Timed(2.0 * arc, lambda t: side * (t if t <= arc else 2.0 * arc - t),
                     lambda t: 1.0 - t / (2.0 * arc))
    if skill == "navigation.curvature_turn":
        if command == 0.0 or command != command:
            return None
        return Curve(p, command)
    reach = p["speed"] / p["rate"] + p["margin"]
    clear_of(command - p["speed"] * dt, reach, "distance against the reach")
    if not command - p["speed"] * dt <= reach:
        return None
    duration = math.pi / 2.0 / p["rate"]
    rate = p["rate"] if p["side"] >= 0.0 else -p["rate"]
    return Timed(duration, lambda t: rate * t, lambda t: 1.0 - t / duration)


class Runner:
    """Cycles of one skill: outputs from the manoeuvre, then the trigger and the advance."""

    def __init__(self, skill, params):
        self.skill, self.p = skill, {**DEFAULTS[skill], **params}
        self.active, self.below = None, True

    def cycle(self, command, iota, dt):
        p = self.p
        if self.active is None:
            omega, rating = 0.0, 0.0
        else:
            omega = self.active.omega(p, dt)
            rating = min(1.0, max(0.0, self.active.rating(self.active.t)))
        result = {"v": p["speed"], "omega": omega, "activity": iota, "target_rating": rating}
        clear_of(iota, p["start_threshold"], "stimulation against the threshold")
        high = iota >= p["start_threshold"]
        if self.active is not None:
            if not self.active.advance(p, dt):
                self.active = None
        elif high and (self.below or self.skill == "navigation.avoid_wall"):
            self.active = plan(self.skill, p, command, dt)
        self.below = not high
        return result


def _json(value):
    return None if value != value else value


def case(skill, name, params, commands, iotas, dt=0.05, tolerance=1e-10):
    """A case of cycles with the given commands and stimulations."""
    runner = Runner(skill, params)
    steps = []
    for command, iota in zip(commands, iotas, strict=True):
        outputs = runner.cycle(command, iota, dt)
        steps.append({"inputs": {PORT[skill]: _json(command), "stimulation": iota},
                      "outputs": {k: _json(v) for k, v in outputs.items()}})
    return {"name": name, "params": params, "dt": dt, "tolerance": tolerance, "steps": steps}


def wall_loop(name, params, wall, count, dt=0.05):
    """avoid_wall driving a unicycle from the origin toward the wall x = wall."""
    runner = Runner("navigation.avoid_wall", params)
    pose, steps = (0.0, 0.0, 0.0), []
    for _ in range(count):
        c = math.cos(pose[2])
        distance = (wall - pose[0]) / c if c > 1e-9 else INF
        outputs = runner.cycle(distance, 1.0, dt)
        steps.append({"inputs": {"distance": distance, "stimulation": 1.0},
                      "outputs": outputs})
        pose = unicycle(pose, outputs["v"], outputs["omega"], dt)
    return {"name": name, "params": params, "dt": dt, "tolerance": 1e-9, "steps": steps}


def _pulse(low, high, *runs):
    """Stimulations: alternating runs of `low` and `high` of the given lengths."""
    out = []
    for k, length in enumerate(runs):
        out += [low if k % 2 == 0 else high] * length
    return out


def change_direction_cases():
    skill = "navigation.change_direction"
    quarter = math.pi / 2.0
    return [
        case(skill, "a quarter turn left after ι rises", {}, [quarter] * 50,
             _pulse(0.0, 1.0, 3, 47)),
        case(skill, "a turn right on the spot, the command changing meanwhile",
             {"speed": 0.0, "max_acceleration": 2.3}, [-1.1] * 4 + [0.4] * 30,
             [1.0] * 34),
        case(skill, "ι drops during the turn, stays high after it, then a second turn",
             {"max_acceleration": 4.0, "start_threshold": 0.3},
             [0.7] * 30 + [-0.5] * 30, _pulse(0.2, 0.9, 1, 3, 10, 25, 4, 17)),
        case(skill, "zero and NaN commands start nothing", {},
             [0.0, 0.0, NAN, NAN, 0.3, 0.3, 0.3], [1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0]),
    ]


def s_curve_cases():
    skill = "navigation.s_curve"
    return [
        case(skill, "half a metre to the left", {"speed": 0.5, "rate": 0.8}, [0.5] * 60,
             _pulse(0.0, 1.0, 2, 58)),
        case(skill, "docking backwards to the right", {"speed": -0.3, "rate": 0.6},
             [-0.2] * 50, [1.0] * 50),
        case(skill, "an offset beyond 4r is limited", {"speed": 0.2, "rate": 1.0},
             [3.0] * 35, [0.7] * 35),
        case(skill, "no offset, no curve; a later rise starts one",
             {"start_threshold": 0.8}, [0.0] * 3 + [0.1] * 25,
             _pulse(0.5, 1.0, 0, 2, 1, 25)),
    ]


def curvature_cases():
    skill = "navigation.curvature_turn"
    return [
        case(skill, "a 90° turn to the left", {"speed": 0.5, "radius": 0.6},
             [math.pi / 2.0] * 70, _pulse(0.0, 1.0, 1, 69)),
        case(skill, "a 60° turn to the right, tight", {"speed": 0.3, "radius": 0.4},
             [-math.pi / 3.0] * 45, [1.0] * 45),
        case(skill, "a turn beyond 2.8 rad is limited", {"speed": 1.0, "radius": 0.2},
             [3.1] * 50, [1.0] * 50),
        case(skill, "zero command, then a small turn", {}, [0.0] * 3 + [0.2] * 20,
             [1.0, 1.0, 0.0] + [1.0] * 20),
    ]


def wall_cases():
    skill = "navigation.avoid_wall"
    return [
        case(skill, "no wall, a far wall, then a near one", {},
             [INF, 5.0, 2.0, 0.7, 0.6, 0.6] + [INF] * 64, [1.0] * 70),
        case(skill, "below the threshold no turn, above it one", {"start_threshold": 0.8},
             [0.3] * 5 + [0.3] * 40, [0.5] * 5 + [0.9] * 40),
        case(skill, "turning right", {"side": -0.5, "rate": 0.9, "margin": 0.1},
             [0.4] * 40, [1.0] * 40),
        wall_loop("closed loop: 1 m/s, 0.7 rad/s toward a wall 3 m ahead",
                  {"speed": 1.0, "rate": 0.7, "margin": 0.3}, 3.0, 90),
    ]


def files() -> dict[str, str]:
    """File name → text of every basic-ability skill's vector file."""
    source = "tests/vectors/make_ability_skill_vectors.py: book §7.2.8, "
    tables = {"navigation.change_direction": ("eqs. 7.18–7.21 with 2π/T",
                                              change_direction_cases()),
              "navigation.s_curve": ("Figs. 7.43–7.45 with r = v/ω₀", s_curve_cases()),
              "navigation.curvature_turn": ("eqs. 7.22–7.31 corrected, trigonometric curve",
                                            curvature_cases()),
              "navigation.avoid_wall": ("Fig. 7.46, 4/π", wall_cases())}
    return {f"{skill}.json": json.dumps({"skill": skill, "source": source + what,
                                         "cases": cases}, indent=1) + "\n"
            for skill, (what, cases) in tables.items()}


def main(argv: list[str]) -> int:
    """Write (or with `--check` compare) the files under `skills/`."""
    return write_or_check({OUT / name: text for name, text in files().items()}, argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
