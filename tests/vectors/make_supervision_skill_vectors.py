"""Write the shared vectors of the supervision skills (book §8.3.5), independently of the library.

    .venv/bin/python tests/vectors/make_supervision_skill_vectors.py [--check]

writes `tests/vectors/skills/behaviour.<skill>_supervision.json` and `…_detection.json`.
Nothing here imports ib2c. Every step lists its inputs and stimulation ι and the expected
outputs, activity ι·r and target rating r; the state the reference keeps is written out in
full (lists that grow, sorted copies), unlike the library's fixed-size rings.

Deadlock: the conflict is the second entry of the four activities sorted in descending order;
stuck ⇔ conflict ≥ activity_threshold, |speed| ≤ speed_tolerance, |turn_rate| ≤
turn_rate_tolerance (NaN is not stuck). The reference keeps τ, the stuck time before the
cycle, and h, the hold remaining: r = 1 if h > 0, min(τ/detection_time, 1) if stuck, else 0;
output h; then h > 0: h ← max(h − dt, 0), τ ← 0; not stuck: τ ← 0; τ ≥ detection_time:
h ← hold_time, τ ← 0; else τ ← τ + dt.

Oscillation: the side is +1 above level + band, −1 below level − band, else (NaN too) the
previous one, 0 before the first; a change from a known side at clock t (the sum of the dt of
the cycles before) is a switch at t. n = this cycle's switch (0 or 1) + the number of the last
`switches` recorded switch times ≥ t − window; r = min(n/switches, 1), frequency n/(2·window).

Risk: h = max(a₁r₁, a₂r₂, a₃r₃); outputs (ρ, max_speed·(1 − r)) with
r = min(max((ρ − tolerated_risk)/(critical_risk − tolerated_risk), 0), 1); then, for a finite
h, ρ ← ρ + (1 − e^(−dt/time_constant))·(h − ρ). The lag's exactness: after a step from 0 to h,
ρ(k·dt) = h·(1 − e^(−k·dt/time_constant)), a case checks it.

Effort: l = a₁r₁ + a₂r₂ + a₃r₃ + a₄r₄; outputs (E, l), r = E; then, for a finite l,
E ← min(max(E + dt·(l − sustainable_load)/endurance, 0), 1).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from freshness import write_or_check  # beside this script
from vector_json import plain  # beside this script

OUT = Path(__file__).resolve().parent / "skills"
NAN = math.nan
SOURCE = ("tests/vectors/make_supervision_skill_vectors.py: book §8.3.5, behaviour signal "
          "usage; ")


def _step(inputs: dict, iota: float, outputs: dict, rating: float) -> dict:
    return {"inputs": {**inputs, "stimulation": iota},
            "outputs": {**outputs, "activity": iota * rating, "target_rating": rating}}


# ------------------------------------------------------------------ deadlock
DEADLOCK_DEFAULTS = {"activity_threshold": 0.5, "speed_tolerance": 0.02,
                     "turn_rate_tolerance": 0.05, "detection_time": 1.0, "hold_time": 2.0}
DEADLOCK_PORTS = ("first_activity", "second_activity", "third_activity", "fourth_activity",
                  "speed", "turn_rate")


def deadlock_case(name: str, params: dict, dt: float, rows: list[tuple]) -> dict:
    """rows: (first, second, third, fourth activity, speed, turn_rate, ι) per cycle."""
    p = {**DEADLOCK_DEFAULTS, **params}
    stuck_time, hold = 0.0, 0.0
    steps = []
    for *values, iota in rows:
        activities = sorted(values[:4], reverse=True)
        stuck = (not any(math.isnan(v) for v in values)
                 and activities[1] >= p["activity_threshold"]
                 and abs(values[4]) <= p["speed_tolerance"]
                 and abs(values[5]) <= p["turn_rate_tolerance"])
        if hold > 0:
            rating = 1.0
        elif stuck:
            rating = min(stuck_time / p["detection_time"], 1.0)
        else:
            rating = 0.0
        steps.append(_step(dict(zip(DEADLOCK_PORTS, values, strict=True)), iota,
                           {"hold_remaining": hold}, rating))
        if hold > 0:
            hold, stuck_time = max(hold - dt, 0.0), 0.0
        elif not stuck:
            stuck_time = 0.0
        elif stuck_time >= p["detection_time"]:
            hold, stuck_time = p["hold_time"], 0.0
        else:
            stuck_time += dt
    return {"name": name, "params": params, "dt": dt, "steps": steps}


def deadlock_cases() -> list[dict]:
    """Symmetric avoidance standing still; a lone behaviour; motion; NaN; the later ports."""
    fast = {"detection_time": 0.1, "hold_time": 0.06}
    standing = (0.9, 0.85, 0.0, 0.0, 0.0, 0.0, 1.0)
    moving = (0.9, 0.85, 0.0, 0.0, 0.3, 0.0, 1.0)
    return [
        deadlock_case("two avoidances at once, standing: rises, fires, holds, re-arms", fast,
                      0.02, [standing] * 16 + [moving] * 3 + [standing] * 3),
        deadlock_case("half stimulated: the activity is half the rating", fast, 0.02,
                      [(*standing[:6], 0.5)] * 9),
        deadlock_case("one behaviour active: no conflict", fast, 0.02,
                      [(0.95, 0.3, 0.2, 0.0, 0.0, 0.0, 1.0)] * 8),
        deadlock_case("turning in place is no deadlock, nor a slow creep past the tolerance",
                      fast, 0.02, [(0.9, 0.9, 0.0, 0.0, 0.0, 0.3, 1.0)] * 4
                      + [(0.9, 0.9, 0.0, 0.0, -0.021, 0.0, 1.0)] * 4
                      + [(0.9, 0.9, 0.0, 0.0, -0.019, 0.049, 1.0)] * 4),
        deadlock_case("the third and fourth activities conflict too", fast, 0.02,
                      [(0.9, 0.0, 0.0, 0.6, 0.0, 0.0, 1.0)] * 4
                      + [(0.0, 0.1, 0.7, 0.6, 0.01, 0.0, 1.0)] * 4),
        deadlock_case("an interruption resets the count; NaN is not stuck", fast, 0.02,
                      [standing] * 3 + [(0.9, 0.4, 0.0, 0.0, 0.0, 0.0, 1.0)]
                      + [standing] * 3 + [(0.9, 0.9, 0.0, 0.0, NAN, 0.0, 1.0)]
                      + [standing] * 2),
        deadlock_case("default timing at 10 Hz: fires after one second, holds two", {}, 0.1,
                      [standing] * 36),
    ]


# ------------------------------------------------------------------ oscillation
OSCILLATION_DEFAULTS = {"level": 0.0, "band": 0.05, "window": 2.0}


def oscillation_case(name: str, params: dict, switches: int, dt: float,
                     signal: list[tuple[float, float]]) -> dict:
    """signal: (value, ι) per cycle."""
    p = {**OSCILLATION_DEFAULTS, **params}
    side, clock, times = 0, 0.0, []
    steps = []
    for value, iota in signal:
        if value > p["level"] + p["band"]:
            now = 1
        elif value < p["level"] - p["band"]:
            now = -1
        else:
            now = side
        switched = side != 0 and now != side
        kept = times[-switches:]
        count = int(switched) + sum(1 for t in kept if t >= clock - p["window"])
        rating = min(count / switches, 1.0)
        steps.append(_step({"signal": value}, iota,
                           {"frequency": count / (2 * p["window"])}, rating))
        if switched:
            times.append(clock)
        side = now
        clock += dt
    return {"name": name, "params": params, "sizes": {"switches": switches}, "dt": dt,
            "steps": steps}


def _square(period: int, cycles: int, high: float, low: float) -> list[tuple[float, float]]:
    return [(high if (k // period) % 2 == 0 else low, 1.0) for k in range(cycles)]


def oscillation_cases() -> list[dict]:
    """Fast and slow square waves, dither in the band, NaN, an activity about 0.5."""
    wave = _square(2, 30, 0.8, -0.8)
    return [
        oscillation_case("sign flipping every 0.2 s: full after four switches", {"window": 1.0},
                         4, 0.1, wave),
        oscillation_case("the same wave stops: the switches age out of the window",
                         {"window": 1.0}, 4, 0.1, wave[:10] + [(0.8, 1.0)] * 14),
        oscillation_case("a slow wave, one switch a second, in a 1.5 s window",
                         {"window": 1.5}, 3, 0.1, _square(10, 45, 0.6, -0.6)),
        oscillation_case("dither inside the band is no switch", {"band": 0.2}, 2, 0.1,
                         [(0.5, 1.0)] + [((-1) ** k * 0.15, 1.0) for k in range(12)]
                         + [(-0.5, 0.5)]),
        oscillation_case("NaN keeps the side; the ring overwrites its oldest", {"window": 5.0},
                         2, 0.1, [(1.0, 1.0), (-1.0, 1.0), (NAN, 1.0), (1.0, 1.0), (-1.0, 0.3),
                                  (1.0, 1.0), (1.0, 1.0)]),
        oscillation_case("an activity switching level about 0.5", {"level": 0.5, "band": 0.1,
                                                                   "window": 2.0},
                         6, 0.05, _square(5, 60, 0.9, 0.1)),
    ]


# ------------------------------------------------------------------ risk
RISK_DEFAULTS = {"time_constant": 1.0, "tolerated_risk": 0.2, "critical_risk": 0.6,
                 "max_speed": 0.5}
RISK_PORTS = ("first_activity", "first_rating", "second_activity", "second_rating",
              "third_activity", "third_rating")


def risk_case(name: str, params: dict, dt: float, rows: list[tuple]) -> dict:
    """rows: (a₁, r₁, a₂, r₂, a₃, r₃, ι) per cycle."""
    p = {**RISK_DEFAULTS, **params}
    risk, steps = 0.0, []
    for *values, iota in rows:
        span = p["critical_risk"] - p["tolerated_risk"]
        rating = min(max((risk - p["tolerated_risk"]) / span, 0.0), 1.0)
        steps.append(_step(dict(zip(RISK_PORTS, values, strict=True)), iota,
                           {"risk": risk, "speed_limit": p["max_speed"] * (1 - rating)},
                           rating))
        hazard = max(values[0] * values[1], values[2] * values[3], values[4] * values[5])
        if not any(math.isnan(v) for v in values):
            risk += (1 - math.exp(-dt / p["time_constant"])) * (hazard - risk)
    return {"name": name, "params": params, "dt": dt, "steps": steps}


def risk_cases() -> list[dict]:
    """A lasting slope, a short bump, the worst of three, NaN."""
    slope = (1.0, 0.9, 0.0, 0.0, 0.0, 0.0, 1.0)
    return [
        risk_case("a lasting steep slope: the risk follows 1 − exp(−t/τ)", {}, 0.1,
                  [slope] * 25),
        risk_case("a bump of 0.2 s stays below the tolerated risk", {"time_constant": 2.0},
                  0.1, [slope] * 2 + [(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)] * 5),
        risk_case("the worst of three hazards counts, activity as stimulated",
                  {"time_constant": 0.5, "tolerated_risk": 0.1, "critical_risk": 0.3}, 0.1,
                  [(0.2, 1.0, 0.9, 0.5, 0.6, 0.9, 0.7)] * 8),
        risk_case("a NaN hazard leaves the risk", {"time_constant": 0.3}, 0.1,
                  [slope] * 4 + [(NAN, 0.9, 0.0, 0.0, 0.0, 0.0, 1.0)] * 2 + [slope]),
    ]


# ------------------------------------------------------------------ effort
EFFORT_DEFAULTS = {"sustainable_load": 1.0, "endurance": 10.0}
EFFORT_PORTS = tuple(f"{ordinal}_{signal}" for ordinal in ("first", "second", "third", "fourth")
                     for signal in ("activity", "rating"))


def effort_case(name: str, params: dict, dt: float, rows: list[tuple]) -> dict:
    """rows: (a₁, r₁, …, a₄, r₄, ι) per cycle."""
    p = {**EFFORT_DEFAULTS, **params}
    effort, steps = 0.0, []
    for *values, iota in rows:
        load = sum(values[k] * values[k + 1] for k in range(0, 8, 2))
        steps.append(_step(dict(zip(EFFORT_PORTS, values, strict=True)), iota,
                           {"effort": effort, "load": load}, effort))
        if not math.isnan(load):
            effort = min(max(effort + dt * (load - p["sustainable_load"]) / p["endurance"],
                             0.0), 1.0)
    return {"name": name, "params": params, "dt": dt, "steps": steps}


def effort_cases() -> list[dict]:
    """Overload drains the budget to full, underload refills it to empty, NaN."""
    pushing = (1.0, 0.9, 1.0, 0.8, 0.0, 0.0, 0.0, 0.0, 1.0)  # two motors near their limit
    cruising = (1.0, 0.3, 1.0, 0.3, 0.0, 0.0, 0.0, 0.0, 1.0)
    four = (0.5, 1.0, 0.8, 0.5, 1.0, 0.25, 0.2, 1.0, 0.6)
    return [
        effort_case("pushing against a wall: 0.7 overload drains a 2 s budget",
                    {"endurance": 2.0}, 0.1, [pushing] * 32 + [cruising] * 8),
        effort_case("a load below the sustainable one never costs", {}, 0.1, [cruising] * 5),
        effort_case("four motors, a NaN load leaves the budget",
                    {"sustainable_load": 0.5, "endurance": 1.0}, 0.1,
                    [four] * 3 + [(NAN, *four[1:])] + [four] * 2),
    ]


def files() -> dict[str, str]:
    """File name → text of every supervision skill's vector file."""
    content = {
        "behaviour.deadlock_detection": ("deadlock detection by supervising obstacle "
                                         "detection behaviours", deadlock_cases()),
        "behaviour.oscillation_detection": ("oscillation detection by supervising activities "
                                            "over time", oscillation_cases()),
        "behaviour.risk_supervision": ("risk determination by supervising slope detection "
                                       "behaviours", risk_cases()),
        "behaviour.effort_supervision": ("effort by supervising current supervision "
                                         "behaviours", effort_cases()),
    }
    return {f"{name}.json": json.dumps(plain({"skill": name, "source": SOURCE + what,
                                              "cases": cases}), indent=1) + "\n"
            for name, (what, cases) in content.items()}


def main(argv: list[str]) -> int:
    """Write (or with `--check` compare) the files under `skills/`."""
    return write_or_check({OUT / name: text for name, text in files().items()}, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
