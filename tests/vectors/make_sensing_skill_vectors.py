"""Generate tests/vectors/skills/sensing.*.json for the sensing module skills.

Written without importing the library. Where possible the expected outputs come from the
truth the inputs were made from (a heading turned into a magnetic field, a distance into an
echo time, a tilt into a specific force, a known rate profile into gyro readings), so the
vectors check the conversion rather than repeat it; the strapdown is re-implemented with
unit quaternions (body-frame increments q ← q ⊗ q(σ_b), world-frame corrections
q ← q(u, α) ⊗ q, α from atan2) instead of the library's attitude matrix and acos.

The module conventions encoded here (see the skills' docs): a non-finite input gives NaN
outputs; counters and integrators keep their state and bridge the gap with the next finite
sample; range readings at or beyond `max_range` are misses (+inf, NaN scan points); the
speed of sound is 331.3 + 0.606·T m/s (catalogue S9), not the book's constant 330 m/s.

Run: .venv/bin/python tests/vectors/make_sensing_skill_vectors.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

OUT = Path(__file__).resolve().parent / "skills"
NAN = math.nan
INF = math.inf
GRAVITY = 9.80665
LIGHT = 299_792_458.0
DEG = math.pi / 180.0


# -- file format ------------------------------------------------------------------------------

def _json(value):
    """NaN as null, recursively; infinities stay (Python's json writes Infinity)."""
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, list | tuple):
        return [_json(v) for v in value]
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    return value


def case(name: str, steps: list[dict], params: dict | None = None, dt: float = 0.02,
         sizes: dict | None = None) -> dict:
    entry: dict = {"name": name}
    if params:
        entry["params"] = params
    if sizes:
        entry["sizes"] = sizes
    entry["dt"] = dt
    entry["steps"] = steps
    return entry


def step(inputs: dict, outputs: dict) -> dict:
    return {"inputs": inputs, "outputs": outputs}


def write(skill: str, source: str, cases: list[dict]) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    data = {"skill": skill, "source": source, "cases": cases}
    (OUT / f"{skill}.json").write_text(json.dumps(_json(data), indent=1) + "\n")


def finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def wrap(angle: float) -> float:
    """Into (−π, π] by counting whole turns (a different route than remainder or fmod)."""
    turns = math.floor((math.pi - angle) / (2.0 * math.pi))
    wrapped = angle + turns * 2.0 * math.pi
    return math.pi if wrapped <= -math.pi else wrapped


# -- encoders (book §3.2.1) -------------------------------------------------------------------

def encoder_speed() -> None:
    def run(ticks: list[float], n0: float, radius: float, dt: float) -> list[dict]:
        steps, last, gap = [], None, 0.0
        for n in ticks:
            gap += dt
            if not finite(n):
                steps.append(step({"ticks": n}, {"wheel_speed": NAN, "speed": NAN}))
                continue
            revolutions_per_second = 0.0 if last is None else (n - last) / n0 / gap
            wheel_speed = revolutions_per_second * 360.0 * DEG
            steps.append(step({"ticks": n}, {"wheel_speed": wheel_speed,
                                             "speed": wheel_speed * radius}))
            last, gap = n, 0.0
        return steps

    write("sensing.encoder_speed",
          "ω = revolutions per second · 2π from successive counts, speed = r·ω (book §3.2.1, "
          "s = 2π·r·n/n₀); the first finite count is the reference (0); a non-finite count "
          "gives NaN and the next finite one is differenced over the whole gap.",
          [case("forward", run([0, 10, 20, 35, 35], 100, 0.5, 0.1),
                {"ticks_per_revolution": 100, "wheel_radius": 0.5}, dt=0.1),
           case("backwards with the book's 4096-line encoder",
                run([1000, 980, 900, 900, -4000], 4096, 0.1, 0.02), dt=0.02),
           case("non-finite counts are bridged",
                run([0, 13, NAN, INF, 40, 41, -INF, 31], 500, 0.07, 0.02),
                {"ticks_per_revolution": 500, "wheel_radius": 0.07}, dt=0.02),
           case("no reference before the first finite count",
                run([NAN, 5, 10], 2048, 0.05, 0.01),
                {"ticks_per_revolution": 2048, "wheel_radius": 0.05}, dt=0.01)])


def encoder_distance() -> None:
    def run(ticks: list[float], n0: float, radius: float) -> list[dict]:
        steps, reference = [], None
        for n in ticks:
            if not finite(n):
                steps.append(step({"ticks": n}, {"wheel_angle": NAN, "distance": NAN}))
                continue
            if reference is None:
                reference = n
            turns = (n - reference) / n0
            steps.append(step({"ticks": n}, {"wheel_angle": turns * 360.0 * DEG,
                                             "distance": turns * 2.0 * math.pi * radius}))
        return steps

    write("sensing.encoder_distance",
          "Turns n/n₀ counted from the first finite reading, angle = turns·360°, distance = "
          "turns·2π·r (book §3.2.1); a non-finite count gives NaN and keeps the reference.",
          [case("trip from the first reading", run([20, 45, -30, 20], 100, 0.5),
                {"ticks_per_revolution": 100, "wheel_radius": 0.5}),
           case("book encoder, revolutions", run([0, 4096, 9216, 1], 4096, 0.1)),
           case("non-finite counts keep the reference",
                run([NAN, 100, INF, NAN, 300, -INF, -700], 360, 0.25),
                {"ticks_per_revolution": 360, "wheel_radius": 0.25})])


# -- compass (book §3.2.2) --------------------------------------------------------------------

def compass_heading() -> None:
    def field(heading: float, strength: float, declination: float,
              hard_iron: tuple[float, float]) -> tuple[float, float]:
        # Magnetic north lies at −δ from true north; the body is turned by the heading.
        direction = -declination - heading
        return (strength * math.cos(direction) + hard_iron[0],
                strength * math.sin(direction) + hard_iron[1])

    def run(headings: list[float], strength: float, declination: float,
            hard_iron: tuple[float, float]) -> list[dict]:
        steps = []
        for heading in headings:
            bx, by = field(heading, strength, declination, hard_iron)
            steps.append(step({"field_x": bx, "field_y": by},
                              {"heading": wrap(heading), "field_strength": strength}))
        return steps

    level = [30 * DEG, -45 * DEG, 120 * DEG, -170 * DEG, 0.0, 179 * DEG, -90 * DEG]
    offsets = (5e-6, -3e-6)
    nothing = {"heading": NAN, "field_strength": NAN}
    bad = [step({"field_x": NAN, "field_y": 1e-5}, nothing),
           step({"field_x": 1e-5, "field_y": INF}, nothing),
           step({"field_x": -INF, "field_y": -INF}, nothing)]
    edges = [step({"field_x": -2e-5, "field_y": 0.0}, {"heading": math.pi,
                                                       "field_strength": 2e-5}),
             *bad, step({"field_x": 0.0, "field_y": 0.0}, nothing)]
    # With hard iron, a reading equal to the offsets is a zero field.
    offset_edges = [*bad, step({"field_x": offsets[0], "field_y": offsets[1]}, nothing)]
    write("sensing.compass_heading",
          "Field made from a true heading ψ: B·(cos(−δ−ψ), sin(−δ−ψ)) + hard iron in the body "
          "frame; expected ψ wrapped into (−π, π] and the horizontal strength B (book §3.2.2, "
          "catalogue S3). Edges: field along −x reads π; non-finite or zero corrected field "
          "gives NaN.",
          [case("level vehicle, no offsets", run(level, 20e-6, 0.0, (0.0, 0.0))),
           case("hard iron and declination",
                run(level, 48e-6, 2.5 * DEG, offsets),
                {"hard_iron_x": offsets[0], "hard_iron_y": offsets[1],
                 "declination": 2.5 * DEG}),
           case("western declination", run([10 * DEG, 175 * DEG], 30e-6, -12 * DEG, (0, 0)),
                {"declination": -12 * DEG}),
           case("edges", edges),
           case("edges with hard iron", offset_edges,
                {"hard_iron_x": offsets[0], "hard_iron_y": offsets[1]})])


# -- inclinometer (book §3.2.3) ---------------------------------------------------------------

def inclinometer() -> None:
    def from_tilt(roll: float, pitch: float, gravity: float = GRAVITY) -> dict:
        force = (-gravity * math.sin(pitch), gravity * math.cos(pitch) * math.sin(roll),
                 gravity * math.cos(pitch) * math.cos(roll))
        return step({"force_x": force[0], "force_y": force[1], "force_z": force[2]},
                    {"roll": roll, "pitch": pitch})

    tilts = [(0.0, 0.0), (10 * DEG, 0.0), (0.0, -15 * DEG), (25 * DEG, 30 * DEG),
             (-60 * DEG, 45 * DEG), (170 * DEG, -20 * DEG), (-100 * DEG, 70 * DEG)]
    # The catalogue's [C] numbers, rounded to nine digits: expected from the formula itself.
    fx, fy, fz = -0.854705865, 0.0, 9.769332736
    printed = step({"force_x": fx, "force_y": fy, "force_z": fz},
                   {"roll": math.atan2(fy, fz),
                    "pitch": math.atan2(-fx, math.sqrt(fy * fy + fz * fz))})
    bad = [step({"force_x": NAN, "force_y": 0.0, "force_z": 9.8}, {"roll": NAN, "pitch": NAN}),
           step({"force_x": 0.0, "force_y": -INF, "force_z": 9.8}, {"roll": NAN, "pitch": NAN}),
           step({"force_x": 0.0, "force_y": 0.0, "force_z": 0.0}, {"roll": NAN, "pitch": NAN})]
    write("sensing.inclinometer",
          "Specific force at rest made from a tilt, g·(−sin θ, cos θ sin φ, cos θ cos φ); "
          "expected (φ, θ) (catalogue S4, consistent with eq. 4.18). The catalogue's test "
          "f = (−0.854705865, 0, 9.769332736) ≈ 5° pitch is evaluated by the formula. "
          "Non-finite or zero specific force gives NaN.",
          [case("tilts at standard gravity", [from_tilt(r, p) for r, p in tilts]),
           case("the magnitude does not matter",
                [from_tilt(r, p, 3.0) for r, p in tilts[:4]]),
           case("catalogue S4 test", [printed]),
           case("non-finite and free fall", bad)])


# -- gyro heading (book §3.3.2, eq. 3.1) ------------------------------------------------------

def gyro_heading() -> None:
    def run(readings: list[float], truth_rates: list[float], dt: float,
            initial: float = 0.0) -> list[dict]:
        """Expected heading: the trapezoid over the true rates (bridging non-finite gaps)."""
        steps, heading, last, gap = [], initial, None, 0.0
        for reading, rate in zip(readings, truth_rates, strict=True):
            gap += dt
            if not finite(reading):
                steps.append(step({"rate": reading}, {"heading": NAN, "yaw_rate": NAN}))
                continue
            if last is not None:
                heading += gap * (last + rate) / 2.0
            last, gap = rate, 0.0
            assert abs(abs(wrap(heading)) - math.pi) > 1e-9  # clear of the ±π seam
            steps.append(step({"rate": reading}, {"heading": wrap(heading), "yaw_rate": rate}))
        return steps

    dt = 0.1
    ramp_truth = [0.2 * k * dt for k in range(11)]
    ramp = run(ramp_truth, ramp_truth, dt)
    for k, entry in enumerate(ramp):  # the trapezoid is exact for a ramp: ψ = 0.1·t²
        assert abs(entry["outputs"]["heading"] - 0.1 * (k * dt) ** 2) < 1e-15
    bias = 0.01 * DEG
    minute_truth = [0.0] * 61
    minute_reading = [bias] * 61
    drift = run(minute_reading, [bias] * 61, 1.0)
    assert abs(drift[-1]["outputs"]["heading"] - 0.6 * DEG) < 1e-15  # catalogue S6: 0.6°
    scale = 0.02
    profile = [1.5 * math.sin(0.7 * k * dt) + 0.3 for k in range(30)]
    corrected = [(1.0 + scale) * w + bias for w in profile]
    gap_truth = [0.5] * 9
    gap_reading = [0.5, 0.5, NAN, INF, 0.5, 0.5, -INF, 0.5, 0.5]
    write("sensing.gyro_heading",
          "ψ_k = ψ_{k−1} + (ω_{k−1} + ω_k)·Δt/2 over the true rates ω, the readings made as "
          "(1 + k)·ω + b (book eq. 3.1 with the trapezoid of eq. 4.5; catalogue S6: 0.01°/s "
          "bias drifts 0.6° in a minute); wrapped into (−π, π]; non-finite readings give NaN "
          "and the next finite one integrates across the gap.",
          [case("ramp rate, trapezoid exact", ramp, dt=dt),
           case("uncorrected bias drifts 0.6° per minute", drift, dt=1.0),
           case("corrected bias does not drift", run(minute_reading, minute_truth, 1.0),
                {"bias": bias}, dt=1.0),
           case("bias and scale factor across ±π",
                run(corrected, profile, dt, initial=2.5),
                {"bias": bias, "scale_factor": scale, "initial_heading": 2.5}, dt=dt),
           case("non-finite readings are bridged", run(gap_reading, gap_truth, 0.25),
                dt=0.25),
           case("backwards from a negative initial heading",
                run([-0.8] * 6, [-0.8] * 6, 0.5, initial=-2.9),
                {"initial_heading": -2.9}, dt=0.5)])


# -- strapdown (book §4.2.1–4.2.2), re-implemented with quaternions ---------------------------

def _multiply(p: tuple, q: tuple) -> tuple:
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return (pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw)


def _axis_angle(axis: tuple, angle: float) -> tuple:
    length = math.sqrt(sum(a * a for a in axis))
    half = 0.5 * angle
    s = math.sin(half) / length
    return (math.cos(half), axis[0] * s, axis[1] * s, axis[2] * s)


def _normalised(q: tuple) -> tuple:
    length = math.sqrt(sum(c * c for c in q))
    return tuple(c / length for c in q)


def _rotate(q: tuple, v: tuple) -> tuple:
    w, x, y, z = _multiply(_multiply(q, (0.0, *v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


def _from_euler(roll: float, pitch: float, yaw: float) -> tuple:
    return _multiply(_multiply(_axis_angle((0, 0, 1), yaw), _axis_angle((0, 1, 0), pitch)),
                     _axis_angle((1, 0, 0), roll))


def _euler(q: tuple) -> tuple[float, float, float]:
    w, x, y, z = q
    b00 = 1.0 - 2.0 * (y * y + z * z)
    b10 = 2.0 * (x * y + w * z)
    b20 = 2.0 * (x * z - w * y)
    b21 = 2.0 * (y * z + w * x)
    b22 = 1.0 - 2.0 * (x * x + y * y)
    return (math.atan2(b21, b22), math.asin(max(-1.0, min(1.0, -b20))), math.atan2(b10, b00))


class QuaternionStrapdown:
    """The strapdown of eqs. 4.12–4.29 with the module's gates, on a unit quaternion."""

    MARGIN = 1e-7  # gate decisions must not lie nearer their thresholds than this

    def __init__(self, params: dict) -> None:
        self.p = {"initial_roll": 0.0, "initial_pitch": 0.0, "initial_yaw": 0.0,
                  "gravity": GRAVITY, "correction_weight": 1.0, "correction_tolerance": 0.2,
                  "correction_minimum_angle": 0.002, "correction_fluctuation": INF, **params}
        self.q = _from_euler(self.p["initial_roll"], self.p["initial_pitch"],
                             self.p["initial_yaw"])
        self.v, self.s = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        self.rate = self.force = self.acceleration = None
        self.gap = 0.0

    def _correct(self, force: tuple) -> float:
        p = self.p
        if not p["correction_weight"] > 0.0:
            return 0.0
        if self.force is not None:
            change = math.dist(force, self.force)
            assert abs(change - p["correction_fluctuation"]) > self.MARGIN
            if change > p["correction_fluctuation"]:
                return 0.0
        fw = _rotate(self.q, force)
        magnitude = math.sqrt(fw[0] ** 2 + fw[1] ** 2 + fw[2] ** 2)
        deviation = abs(magnitude - p["gravity"])
        assert abs(deviation - p["correction_tolerance"]) > self.MARGIN
        if deviation > p["correction_tolerance"]:
            return 0.0
        angle = math.atan2(math.hypot(fw[0], fw[1]), fw[2])
        assert abs(angle - p["correction_minimum_angle"]) > self.MARGIN
        if angle <= p["correction_minimum_angle"]:
            return 0.0
        turn = p["correction_weight"] * angle
        self.q = _normalised(_multiply(_axis_angle((fw[1], -fw[0], 0.0), turn), self.q))
        return turn

    def step(self, rate: tuple, force: tuple, dt: float) -> dict:
        self.gap += dt
        if not finite(*rate, *force):
            return {"roll": NAN, "pitch": NAN, "yaw": NAN, "velocity": [NAN] * 3,
                    "position": [NAN] * 3, "correction": NAN}
        if self.rate is not None:
            increment = tuple(self.gap * (a + b) / 2.0
                              for a, b in zip(rate, self.rate, strict=True))
            angle = math.sqrt(sum(c * c for c in increment))
            if angle > 0.0:
                self.q = _normalised(_multiply(self.q, _axis_angle(increment, angle)))
        correction = self._correct(force)
        fw = _rotate(self.q, force)
        acceleration = (fw[0], fw[1], fw[2] - self.p["gravity"])
        if self.acceleration is not None:
            v = tuple(v0 + self.gap * (a + a0) / 2.0
                      for v0, a, a0 in zip(self.v, acceleration, self.acceleration, strict=True))
            self.s = tuple(s0 + self.gap * (v1 + v0) / 2.0
                           for s0, v1, v0 in zip(self.s, v, self.v, strict=True))
            self.v = v
        self.rate, self.force, self.acceleration, self.gap = rate, force, acceleration, 0.0
        roll, pitch, yaw = _euler(self.q)
        return {"roll": roll, "pitch": pitch, "yaw": yaw, "velocity": list(self.v),
                "position": list(self.s), "correction": correction}


def strapdown() -> None:
    def run(samples: list[tuple[tuple, tuple]], params: dict, dt: float) -> list[dict]:
        model = QuaternionStrapdown(params)
        return [step({"rate": list(rate), "specific_force": list(force)},
                     model.step(rate, force, dt)) for rate, force in samples]

    level = (0.0, 0.0, GRAVITY)
    turning = [((0.0, 0.0, 0.1), level)] * 11
    yaw_steps = run(turning, {}, 1.0)
    for k, entry in enumerate(yaw_steps):  # a constant yaw rate: ψ = 0.1·t
        assert abs(entry["outputs"]["yaw"] - 0.1 * k) < 1e-14
    # A constant body rate from a tilted start, the specific force of the true attitude
    # (no correction fires): truth by a closed-form rotation.
    omega = (0.3, -0.2, 0.5)
    start = {"initial_roll": 0.1, "initial_pitch": -0.2, "initial_yaw": 0.3}
    truth_q = _from_euler(0.1, -0.2, 0.3)
    samples = []
    for k in range(12):
        t = 0.05 * k
        norm = math.sqrt(sum(w * w for w in omega))
        q = _multiply(truth_q, _axis_angle(omega, norm * t))
        conjugate = (q[0], -q[1], -q[2], -q[3])
        samples.append((omega, _rotate(conjugate, level)))
    tumbling = run(samples, start, 0.05)
    accelerating = [((0.0, 0.0, 0.0), (0.5, 0.0, GRAVITY))] * 8
    accelerate = run(accelerating, {"correction_weight": 0.0}, 0.25)
    for k, entry in enumerate(accelerate):  # v = a·t, s = a·t²/2
        t = 0.25 * k
        assert abs(entry["outputs"]["velocity"][0] - 0.5 * t) < 1e-14
        assert abs(entry["outputs"]["position"][0] - 0.25 * t * t) < 1e-14
    still = [((0.0, 0.0, 0.0), level)] * 7
    half = run(still, {"initial_roll": 0.05, "correction_weight": 0.5}, 0.02)
    for k, entry in enumerate(half[:5]):  # the tilt halves each cycle until below 0.002
        assert abs(entry["outputs"]["roll"] - 0.05 * 0.5 ** (k + 1)) < 1e-12
    gated = [((0.0, 0.0, 0.0), (0.0, 0.0, GRAVITY + 0.5)), ((0.0, 0.0, 0.0), level),
             ((0.0, 0.0, 0.0), level), ((0.0, 0.0, 0.0), level)]
    mixed = []
    for k in range(16):
        t = 0.1 * k
        rate = (0.2 * math.sin(t), 0.1 * math.cos(1.3 * t), 0.4 - 0.05 * t)
        force = (0.3 * math.cos(t), -0.2 + 0.1 * t, GRAVITY + 0.05 * math.sin(2.0 * t))
        mixed.append((rate, force))
    gap = [((0.0, 0.0, 0.2), level), ((0.0, 0.0, 0.2), level),
           ((NAN, 0.0, 0.2), level), ((0.0, 0.0, 0.2), (0.0, INF, GRAVITY)),
           ((0.0, 0.0, 0.2), level), ((0.0, 0.0, 0.2), level)]
    write("sensing.strapdown",
          "Simplified strapdown (book §4.2.1, eqs. 4.12–4.25) with the gravity correction of "
          "§4.2.2 (4.26–4.29 with f_w = B·a_b, erratum 12), re-implemented on a unit "
          "quaternion: q ← q ⊗ q(σ_b) with σ_b = Δt(ω_k + ω_{k−1})/2, correction q ← "
          "q(f_w × g, w·α) ⊗ q with α = atan2(|f_w,xy|, f_w,z), gated by ‖a_b,k − a_b,k−1‖ ≤ "
          "fluctuation, | ‖f_w‖ − g | ≤ ε and α > α_min; a_w = f_w − (0, 0, g), trapezoid v "
          "and s; Euler angles by atan2/asin of the quaternion's matrix. Closed-form truths "
          "checked where they exist (constant yaw rate, constant body rate, constant "
          "acceleration, the halving tilt). Non-finite samples give NaN and are bridged.",
          [case("constant yaw rate", yaw_steps, dt=1.0),
           case("constant body rate from a tilted start", tumbling, start, dt=0.05),
           case("constant forward acceleration, correction off", accelerate,
                {"correction_weight": 0.0}, dt=0.25),
           case("full correction of a wrong initial roll", run(still[:3], {"initial_roll": 0.05},
                                                             0.02),
                {"initial_roll": 0.05}, dt=0.02),
           case("half-weight correction halves the tilt", half,
                {"initial_roll": 0.05, "correction_weight": 0.5}, dt=0.02),
           case("tolerance and fluctuation gates",
                run(gated, {"initial_pitch": -0.08, "initial_yaw": 1.0,
                            "correction_fluctuation": 0.1}, 0.1),
                {"initial_pitch": -0.08, "initial_yaw": 1.0, "correction_fluctuation": 0.1},
                dt=0.1),
           case("turning and accelerating, correction off",
                run(mixed, {"correction_weight": 0.0}, 0.1), {"correction_weight": 0.0},
                dt=0.1),
           case("turning and accelerating, weighted correction",
                run(mixed, {"correction_weight": 0.3, "correction_tolerance": 0.3}, 0.1),
                {"correction_weight": 0.3, "correction_tolerance": 0.3}, dt=0.1),
           case("non-finite samples are bridged", run(gap, {}, 0.5), dt=0.5)])


# -- ranges (book §3.4.1, §3.4.2, §3.4.4) -----------------------------------------------------

def infrared_range() -> None:
    def from_distance(distance: float, focal: float, baseline: float, max_range: float) -> dict:
        spot = focal * baseline / distance
        return step({"spot_position": spot},
                    {"range": distance if distance < max_range else INF})

    typical = [from_distance(d, 0.01, 0.02, 0.8) for d in (0.08, 0.1, 0.25, 0.5, 0.79, 0.95)]
    edges = [step({"spot_position": 0.0}, {"range": INF}),
             step({"spot_position": -1e-4}, {"range": INF}),
             step({"spot_position": NAN}, {"range": NAN}),
             step({"spot_position": INF}, {"range": NAN}),
             step({"spot_position": -INF}, {"range": NAN})]
    exact = [step({"spot_position": 2.0 ** -6}, {"range": INF}),  # exactly max_range
             step({"spot_position": 2.0 ** -5}, {"range": 0.25})]
    write("sensing.infrared_range",
          "Spot position made from a distance, x = f·l/d; expected d (book §3.4.1, catalogue "
          "S8); no spot (x ≤ 0) or d at or beyond max_range gives +inf, non-finite x NaN.",
          [case("Sharp-type defaults", typical),
           case("edges", edges),
           case("exactly at max_range is a miss", exact,
                {"focal_length": 0.0625, "baseline": 0.125, "max_range": 0.5}),
           case("other optics", [from_distance(d, 0.004, 0.05, 3.0) for d in (0.3, 1.7, 2.9)],
                {"focal_length": 0.004, "baseline": 0.05, "max_range": 3.0})])


def _speed_of_sound(temperature: float) -> float:
    return 331.3 + 0.606 * temperature  # catalogue S9, in place of the book's 330 m/s


def _echo_time(distance: float, temperature: float) -> float:
    return 2.0 * distance / _speed_of_sound(temperature)


def sonar_range() -> None:
    def from_distance(distance: float, temperature: float, max_range: float = 10.5) -> dict:
        return step({"time_of_flight": _echo_time(distance, temperature),
                     "temperature": temperature},
                    {"range": distance if distance < max_range else INF})

    typical = [from_distance(d, t) for d, t in ((1.0, 20.0), (3.3, 20.0), (0.2, 0.0),
                                                 (10.4, -10.0), (5.0, 35.0), (12.0, 20.0))]
    bad = [step({"time_of_flight": NAN, "temperature": 20.0}, {"range": NAN}),
           step({"time_of_flight": 0.01, "temperature": NAN}, {"range": NAN}),
           step({"time_of_flight": -0.001, "temperature": 20.0}, {"range": NAN}),
           step({"time_of_flight": INF, "temperature": 20.0}, {"range": NAN}),
           step({"time_of_flight": 0.01, "temperature": -INF}, {"range": NAN}),
           step({"time_of_flight": 0.0, "temperature": 20.0}, {"range": 0.0})]
    write("sensing.sonar_range",
          "Echo time made from a distance, t = 2d/c(T) with c(T) = 331.3 + 0.606·T m/s "
          "(catalogue S9, not the book's constant 330 m/s); expected d, +inf at or beyond "
          "max_range, NaN for a non-finite or negative time or a non-finite temperature.",
          [case("temperatures and the Polaroid range", typical),
           case("bad inputs", bad),
           case("short range setting",
                [from_distance(d, 25.0, 4.0) for d in (0.5, 3.9, 4.1)], {"max_range": 4.0})])


def sonar_ring() -> None:
    def ring(distances: list[float], temperature: float, max_range: float = 10.5) -> dict:
        times = [_echo_time(d, temperature) if finite(d) else d for d in distances]
        ranges = [(d if d < max_range else INF) if finite(d) else NAN for d in distances]
        return step({"times_of_flight": times, "temperature": temperature},
                    {"ranges": ranges})

    write("sensing.sonar_ring",
          "Each sensor as sensing.sonar_range: t = 2d/c(T), c(T) = 331.3 + 0.606·T m/s "
          "(catalogue S9); expected d, +inf at or beyond max_range, NaN for bad times.",
          [case("eight sensors, two temperatures",
                [ring([0.5, 2.0, 11.0, 0.25, 7.0, 3.3, 10.0, 1.2], 25.0),
                 ring([0.6, 2.1, 9.0, 0.3, 6.5, 3.0, 10.6, 1.0], -5.0)]),
           case("bad times",
                [step({"times_of_flight": [NAN, -0.002, INF, 0.0], "temperature": 20.0},
                      {"ranges": [NAN, NAN, NAN, 0.0]}),
                 step({"times_of_flight": [0.01, 0.02, 0.03, 0.04], "temperature": NAN},
                      {"ranges": [NAN, NAN, NAN, NAN]})]),
           case("one sensor, short range", [ring([1.5], 15.0, 2.0), ring([2.5], 15.0, 2.0)],
                {"max_range": 2.0})])


def laser_range() -> None:
    def from_distance(distance: float, max_range: float = 8.0) -> dict:
        return step({"time_of_flight": 2.0 * distance / LIGHT},
                    {"range": distance if distance < max_range else INF})

    write("sensing.laser_range",
          "Pulse time made from a distance, t = 2d/c with c = 299 792 458 m/s (book §3.4.4); "
          "expected d, +inf at or beyond max_range, NaN for a non-finite or negative time. "
          "1 ns round trip is 0.1499 m (15 cm out and back).",
          [case("8 m setting", [from_distance(d) for d in (1.0, 0.15, 0.05, 7.5, 8.5)]
                + [step({"time_of_flight": 1e-9}, {"range": 0.5e-9 * LIGHT})]),
           case("80 m setting", [from_distance(d, 80.0) for d in (7.99, 30.0, 79.9, 81.0)],
                {"max_range": 80.0}),
           case("bad times", [step({"time_of_flight": v}, {"range": r}) for v, r in
                              ((NAN, NAN), (-1e-9, NAN), (INF, NAN), (0.0, 0.0))])])


def scan_points() -> None:
    def scan(ranges: list[float], first: float, increment: float, mount: tuple,
             max_range: float) -> dict:
        xs, ys = [], []
        for i, r in enumerate(ranges):
            if not (finite(r) and 0.0 <= r < max_range):
                xs.append(NAN)
                ys.append(NAN)
                continue
            # Angle addition instead of a rotation matrix: p = m + r·e^{i(ψ_m + φ_i)}.
            direction = mount[2] + first + i * increment
            xs.append(mount[0] + r * math.cos(direction))
            ys.append(mount[1] + r * math.sin(direction))
        return step({"ranges": ranges}, {"x": xs, "y": ys})

    quarter = {"first_angle": -math.pi / 2, "angle_increment": math.pi / 4,
               "mount_x": 0.2, "mount_y": -0.1, "mount_yaw": 0.3}
    mount = (0.2, -0.1, 0.3)
    default_ranges = [1.0 + 0.01 * i for i in range(361)]
    write("sensing.scan_points",
          "Body-frame points p = mount + r·(cos(ψ_m + φ_i), sin(ψ_m + φ_i)), φ_i = first_angle "
          "+ i·angle_increment (book §3.4.4 with eqs. 4.34–4.35, catalogue S11 beam "
          "convention); a non-finite or negative range or one at or beyond max_range gives a "
          "NaN point.",
          [case("five beams, mounted ahead and turned",
                [scan([1.0, 2.0, 3.0, 4.0, 5.0], -math.pi / 2, math.pi / 4, mount, 8.0),
                 scan([0.5, 0.5, 7.9, 0.5, 0.5], -math.pi / 2, math.pi / 4, mount, 8.0)],
                quarter),
           case("misses and bad ranges",
                [scan([NAN, INF, -1.0, 8.0, 7.99, 0.0], -math.pi / 2, math.pi / 4, mount, 8.0)],
                quarter),
           case("Sick 361 beams at 0.5°, defaults",
                [scan(default_ranges, -math.pi / 2, math.pi / 360, (0.0, 0.0, 0.0), 8.0)]),
           case("rear scanner, 32 m setting",
                [scan([10.0, 20.0, 31.0, 33.0], math.pi / 2, math.pi / 3, (-0.4, 0.0, math.pi),
                      32.0)],
                {"first_angle": math.pi / 2, "angle_increment": math.pi / 3, "mount_x": -0.4,
                 "mount_yaw": math.pi, "max_range": 32.0})])


def main() -> None:
    encoder_speed()
    encoder_distance()
    compass_heading()
    inclinometer()
    gyro_heading()
    strapdown()
    infrared_range()
    sonar_range()
    sonar_ring()
    laser_range()
    scan_points()


if __name__ == "__main__":
    main()
