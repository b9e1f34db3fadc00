"""Generate tests/vectors/skills/kinematics.*.json, the drive-kinematics skill vectors.

Every expected value is computed here from the formulas of Berns & von Puttkamer ch. 2 in
their corrected forms (`/work/shared/reference/skills-ch2-4.md`, K4–K14, Appendix B), never
from ib2c, and where possible along a route different from the library's:

- differential: the wheel constraints 2.23 and their solution 2.24 with d = track_width/2;
- Mecanum: the Swedish-wheel constraint 2.21 evaluated per wheel with its (α, β, γ, d) for a
  rectangular layout (book numbering FL, RL, RR, FR; erratum B.2), the forward map as the
  numerical pseudo-inverse of those rows;
- tricycle, Ackermann, double Ackermann: the radius forms R = v/ω, φ = atan(l/R) (2.44, 2.45)
  and R/2 for the double Ackermann (2.47), v' = v/cos φ;
- synchro: 2.48–2.49 with atan2;
- three steered wheels (CROMSCI): β_i of eq. 2.26 and ψ̇_i of eq. 2.27, the rolling direction
  α_i + β_i − 90° (K3);
- two steered wheels: the ICR geometry of 2.50–2.52 (line wheel → ICR, speed v·R_i/R);
- generalized omnidrive: the ICR form of 2.53–2.54 with the corrections of erratum B.5
  (rolling direction perpendicular to the line ICR → wheel, speed |ω|·R_i/r);
- steered-wheel forward maps: a numerical least-squares solve of the rigid-body rows.

The limits are applied as the brief states them: every spin command scaled by one factor so
the largest is max_wheel_rate, car-like steering clipped to ±max_steer; a non-finite body
command counts as 0; a steering angle whose wheel velocity vanishes is kept from the last
cycle. Run it to rewrite the files: `python tests/vectors/make_kinematics_skill_vectors.py`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

OUTPUT = Path(__file__).resolve().parent / "skills"
DEG = math.pi / 180.0
NAN = math.nan
INF = math.inf


# ---- shared rules ------------------------------------------------------------------------------

def command(value: float) -> float:
    """A body command as the kinematics sees it: a non-finite one is no command (0)."""
    return value if math.isfinite(value) else 0.0


def scale_rates(rates: list[float], max_rate: float) -> list[float]:
    """All spin rates times one factor so that the largest magnitude is max_rate."""
    finite = [abs(rate) for rate in rates if not math.isnan(rate)]
    peak = max(finite) if finite else 0.0
    if peak <= max_rate:
        return list(rates)
    return [rate * (max_rate / peak) for rate in rates]


def clip(angle: float, limit: float) -> float:
    """A steering angle within ±limit."""
    return max(-limit, min(limit, angle))


def wrap(angle: float) -> float:
    """An angle in (−π, π]."""
    return math.pi - ((math.pi - angle) % (2.0 * math.pi))


def cosine(angle: float) -> float:
    """cos with IEEE semantics: NaN for a non-finite angle (as C's cos)."""
    return math.cos(angle) if math.isfinite(angle) else NAN


def sine(angle: float) -> float:
    """sin with IEEE semantics."""
    return math.sin(angle) if math.isfinite(angle) else NAN


def tangent(angle: float) -> float:
    """tan with IEEE semantics."""
    return math.tan(angle) if math.isfinite(angle) else NAN


def case(name: str, params: dict, steps: list[dict], **extra) -> dict:
    """One vector case."""
    return {"name": name, "params": params, **extra, "dt": 0.02, "steps": steps}


def step(inputs: dict, outputs: dict) -> dict:
    """One step of a case."""
    return {"inputs": inputs, "outputs": outputs}


def json_ready(value):
    """NaN as null (the vector format's NaN); lists element by element."""
    if isinstance(value, dict):
        return {key: json_ready(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [json_ready(item) for item in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def no_half_turn(angles: list[float]) -> None:
    """Refuse expected rolling directions at ±π, where (−π, π] and atan2's −π may differ."""
    for angle in angles:
        if abs(abs(angle) - math.pi) < 1e-9:
            raise AssertionError(f"rolling direction {angle} lies at ±π; pick other inputs")


# ---- differential drive (K4, eqs. 2.23–2.24) ----------------------------------------------------

def differential_inverse(v: float, omega: float, track: float, radius: float,
                         max_rate: float = INF) -> dict:
    d = 0.5 * track
    v, omega = command(v), command(omega)
    # Eq. 2.23: ẋ − dθ̇ = r ψ̇_l, ẋ + dθ̇ = r ψ̇_r.
    left, right = scale_rates([(v - d * omega) / radius, (v + d * omega) / radius], max_rate)
    return {"left": left, "right": right}


def differential_files() -> dict[str, dict]:
    geometry = {"track_width": 0.4, "wheel_radius": 0.05}
    track, radius = 0.4, 0.05

    def inverse_case(name, pairs, params=geometry, max_rate=INF):
        t, r = params.get("track_width", 0.5), params.get("wheel_radius", 0.1)
        return case(name, params, [step({"v": v, "omega": w},
                                        differential_inverse(v, w, t, r, max_rate))
                                   for v, w in pairs])

    inverse = [
        inverse_case("straight", [(0.5, 0.0), (-0.3, 0.0)]),
        inverse_case("turn on the spot", [(0.0, 1.0), (0.0, -2.0)]),
        inverse_case("arcs left and right, forward and reverse",
                     [(0.4, 0.5), (0.4, -0.5), (-0.25, 0.8)]),
        inverse_case("limit scaling keeps the curvature", [(0.5, 1.0), (-0.3, -3.0), (0.1, 0.2)],
                     {**geometry, "max_wheel_rate": 5.0}, 5.0),
        inverse_case("non-finite commands count as 0",
                     [(NAN, 0.5), (0.3, INF), (-INF, NAN)]),
        inverse_case("defaults: track 0.5 m, radius 0.1 m", [(1.0, 2.0)], {}),
    ]

    def forward(left, right, t=track, r=radius):
        d = 0.5 * t
        # Eq. 2.24: ẋ = (r ψ̇_l + r ψ̇_r)/2, θ̇ = (−r ψ̇_l + r ψ̇_r)/(2d).
        return {"v": 0.5 * (r * left + r * right), "omega": (-r * left + r * right) / (2 * d)}

    forward_cases = [
        case("straight", geometry, [step({"left": 10.0, "right": 10.0}, forward(10.0, 10.0))]),
        case("turn on the spot", geometry, [step({"left": -4.0, "right": 4.0},
                                                 forward(-4.0, 4.0))]),
        case("arcs", geometry, [step({"left": a, "right": b}, forward(a, b))
                                for a, b in ((6.0, 14.0), (9.0, -3.0), (-5.0, -2.0))]),
        case("NaN and infinite readings", geometry,
             [step({"left": NAN, "right": 3.0}, {"v": NAN, "omega": NAN}),
              step({"left": 2.0, "right": INF}, forward(2.0, INF)),
              step({"left": INF, "right": INF}, {"v": INF, "omega": NAN})]),
    ]
    source_i = ("Eq. 2.23 solved for the wheel rates, d = track_width/2 (book §2.2.1, K4); "
                "rates scaled together to max_wheel_rate; non-finite commands as 0.")
    source_f = "Eq. 2.24 with d = track_width/2 (book §2.2.1, K4)."
    return {"kinematics.differential.inverse": {"source": source_i, "cases": inverse},
            "kinematics.differential.forward": {"source": source_f, "cases": forward_cases}}


# ---- Mecanum drive (K6, eq. 2.21 re-derived) ----------------------------------------------------

def mecanum_rows(half_length: float, half_width: float, radius: float) -> np.ndarray:
    """Eq. 2.21 per wheel, rows ordered FL, FR, RL, RR: ψ̇_i = row · (ẋ, ẏ, θ̇)."""
    # Book numbering 1 = FL, 2 = RL, 3 = RR, 4 = FR with rollers γ = −45°, 45°, −45°, 45°;
    # every wheel rolls along +x: α + β = 90°.
    wheels = {"front_left": (half_length, half_width, -45 * DEG),
              "rear_left": (-half_length, half_width, 45 * DEG),
              "rear_right": (-half_length, -half_width, -45 * DEG),
              "front_right": (half_length, -half_width, 45 * DEG)}
    rows = []
    for name in ("front_left", "front_right", "rear_left", "rear_right"):
        x, y, gamma = wheels[name]
        alpha = math.atan2(y, x)
        beta = 0.5 * math.pi - alpha
        d = math.hypot(x, y)
        scale = 1.0 / (radius * math.cos(gamma))
        rows.append([math.sin(alpha + beta + gamma) * scale,
                     -math.cos(alpha + beta + gamma) * scale,
                     -math.cos(beta + gamma) * d * scale])
    return np.array(rows)


MECANUM_PORTS = ("front_left", "front_right", "rear_left", "rear_right")


def mecanum_files() -> dict[str, dict]:
    geometry = {"half_length": 0.3, "half_width": 0.2, "wheel_radius": 0.05}
    rows = mecanum_rows(0.3, 0.2, 0.05)

    def inverse(vx, vy, omega, max_rate=INF, matrix=rows):
        body = np.array([command(vx), command(vy), command(omega)])
        rates = scale_rates([float(value) for value in matrix @ body], max_rate)
        return dict(zip(MECANUM_PORTS, rates, strict=True))

    def inverse_case(name, triples, params=geometry, max_rate=INF, matrix=rows):
        return case(name, params, [step({"vx": a, "vy": b, "omega": c},
                                        inverse(a, b, c, max_rate, matrix))
                                   for a, b, c in triples])

    inverse_cases = [
        inverse_case("straight", [(1.0, 0.0, 0.0), (-0.4, 0.0, 0.0)]),
        inverse_case("sideways", [(0.0, 0.5, 0.0), (0.0, -0.2, 0.0)]),
        inverse_case("turn on the spot", [(0.0, 0.0, 1.0), (0.0, 0.0, -0.3)]),
        inverse_case("diagonal: two wheels still", [(0.3, 0.3, 0.0), (0.3, -0.3, 0.0)]),
        inverse_case("arcs with sideways drift", [(0.4, -0.3, 0.7), (-0.2, 0.1, -1.1)]),
        inverse_case("limit scaling", [(1.0, 0.5, 1.0), (0.1, 0.0, 0.1)],
                     {**geometry, "max_wheel_rate": 12.0}, 12.0),
        inverse_case("non-finite commands count as 0", [(NAN, 0.5, 0.2), (0.3, -INF, NAN)]),
        inverse_case("square book layout, d = 0.25·√2", [(0.2, 0.1, 0.5)],
                     {"half_length": 0.25, "half_width": 0.25, "wheel_radius": 0.05},
                     matrix=mecanum_rows(0.25, 0.25, 0.05)),
    ]
    pseudo_inverse = np.linalg.pinv(rows)

    def forward(rates):
        body = pseudo_inverse @ np.array(rates)
        return {"vx": float(body[0]), "vy": float(body[1]), "omega": float(body[2])}

    def forward_step(rates):
        return step(dict(zip(MECANUM_PORTS, rates, strict=True)), forward(rates))

    forward_cases = [
        case("straight", geometry, [forward_step([20.0, 20.0, 20.0, 20.0])]),
        case("sideways", geometry, [forward_step([-10.0, 10.0, 10.0, -10.0])]),
        case("turn on the spot", geometry, [forward_step([-10.0, 10.0, -10.0, 10.0])]),
        case("diagonal", geometry, [forward_step([0.0, 12.0, 12.0, 0.0])]),
        case("slipping wheels: least squares", geometry,
             [forward_step([5.0, 7.0, -2.0, 3.0]), forward_step([1.0, 0.0, 0.0, 0.0])]),
        case("NaN reading", geometry,
             [step(dict(zip(MECANUM_PORTS, [NAN, 1.0, 1.0, 1.0], strict=True)),
                   {"vx": NAN, "vy": NAN, "omega": NAN})]),
    ]
    source_i = ("Eq. 2.21 per wheel with (α, β, γ) of the book's layout generalised to "
                "(±half_length, ±half_width), book §2.2.3, K6 re-derived (erratum B.2); "
                "rates scaled together to max_wheel_rate; non-finite commands as 0.")
    source_f = "Numerical pseudo-inverse of the eq. 2.21 rows (book §2.2.3, K6, erratum B.2)."
    return {"kinematics.mecanum.inverse": {"source": source_i, "cases": inverse_cases},
            "kinematics.mecanum.forward": {"source": source_f, "cases": forward_cases}}


# ---- car-like drives (K9–K11) -------------------------------------------------------------------

class CarInverse:
    """The radius form of a car: R = v/ω is the radius of the kinematic centre.

    `centre_ratio` is the ratio of the centre's radius to the book's R = l/tan φ: 1 for the
    tricycle and the Ackermann car (R about the rear-axle midpoint), ½ for the double
    Ackermann car (its middle turns on R/2, eq. 2.47).
    """

    def __init__(self, kind: str, wheelbase: float, radius: float, centre_ratio: float = 1.0,
                 max_rate: float = INF, max_steer: float = INF) -> None:
        self.kind, self.wheelbase, self.radius = kind, wheelbase, radius
        self.centre_ratio, self.max_rate, self.max_steer = centre_ratio, max_rate, max_steer
        self.steer = 0.0

    def __call__(self, v: float, omega: float) -> dict:
        v, omega = command(v), command(omega)
        if v == 0.0 and omega == 0.0:
            steer, speed = self.steer, 0.0  # no motion: the angle is undefined, keep it
        elif v == 0.0:
            # Turning on the spot: R → 0, φ → ±90°. The tricycle's front wheel then rolls at
            # v' = ω·l; an Ackermann car cannot turn on the spot (its speed v_D is 0).
            steer = math.copysign(0.5 * math.pi, omega)
            speed = abs(omega) * self.wheelbase if self.kind == "tricycle" else 0.0
        else:
            book_radius = (v / omega) / self.centre_ratio if omega != 0.0 else INF
            steer = math.atan(self.wheelbase / book_radius)  # R = l / tan φ
            # Tricycle: the driven front wheel rolls at v' = v / cos φ (eq. 2.44); the
            # Ackermann speed command is v_D itself.
            speed = v / math.cos(steer) if self.kind == "tricycle" else v
        self.steer = steer
        (spin,) = scale_rates([speed / self.radius], self.max_rate)
        return {"steer": clip(steer, self.max_steer), "speed": spin}


def car_forward(kind: str, steer: float, spin: float, wheelbase: float, radius: float,
                centre_ratio: float = 1.0) -> dict:
    wheel_speed = radius * spin
    if kind == "tricycle":
        # Eq. 2.44: v = v' cos φ, ω = v / R = v' sin φ / l.
        return {"v": wheel_speed * cosine(steer), "omega": wheel_speed * sine(steer) / wheelbase}
    # Eqs. 2.45, 2.47: ω = v / (centre_ratio · R) with R = l / tan φ.
    return {"v": wheel_speed, "omega": wheel_speed * tangent(steer) / (centre_ratio * wheelbase)}


def car_files(kind: str, centre_ratio: float, book: tuple[float, float, float, float]
              ) -> dict[str, dict]:
    """Vectors of one car-like drive; `book` is (l, r, v, ω) of a worked book example."""
    wheelbase, radius = 1.0, 0.5
    geometry = {"wheelbase": wheelbase, "wheel_radius": radius}

    def inverse_case(name, pairs, params=None, max_rate=INF, max_steer=INF):
        params = dict(geometry if params is None else params)
        if math.isfinite(max_rate):
            params["max_wheel_rate"] = max_rate
        if math.isfinite(max_steer):
            params["max_steer"] = max_steer
        model = CarInverse(kind, params.get("wheelbase", 0.5), params.get("wheel_radius", 0.1),
                           centre_ratio, max_rate, max_steer)
        return case(name, params, [step({"v": v, "omega": w}, model(v, w)) for v, w in pairs])

    book_l, book_r, book_v, book_w = book
    inverse = [
        inverse_case("worked book example", [(book_v, book_w)],
                     {"wheelbase": book_l, "wheel_radius": book_r}),
        inverse_case("straight, forward and reverse", [(1.0, 0.0), (-0.5, 0.0)]),
        inverse_case("arcs left and right, forward and reverse",
                     [(0.8, 0.4), (0.8, -0.6), (-0.5, 0.3), (-0.4, -0.9)]),
        inverse_case("turn on the spot", [(0.0, 1.0), (0.0, -0.5)]),
        inverse_case("steering clip", [(0.5, 1.0), (0.5, -1.0), (1.0, 0.1)], max_steer=0.5),
        inverse_case("limit scaling", [(1.0, 0.5), (-2.0, 0.2), (0.2, 0.1)], max_rate=1.5),
        inverse_case("no command keeps the steering angle",
                     [(1.0, 0.5), (0.0, 0.0), (0.0, -0.0), (0.6, -0.3), (0.0, 0.0)]),
        inverse_case("non-finite commands count as 0",
                     [(0.7, 0.2), (NAN, NAN), (INF, 0.5), (0.5, -INF)]),
        inverse_case("defaults", [(0.6, 0.4)], {}),
    ]

    def forward_case(name, pairs, params=geometry):
        length, r = params["wheelbase"], params["wheel_radius"]
        return case(name, params, [step({"steer": s, "speed": p},
                                        car_forward(kind, s, p, length, r, centre_ratio))
                                   for s, p in pairs])

    forward = [
        forward_case("straight", [(0.0, 2.0), (0.0, -1.0)]),
        forward_case("arcs", [(30 * DEG, 2.0), (-20 * DEG, 3.0), (0.4, -1.5)]),
        forward_case("worked book steering angle", [(30 * DEG, 2.0 / 0.5), (20 * DEG, 4.0)],
                     {"wheelbase": 2.0, "wheel_radius": 0.5}),
        forward_case("NaN and infinite readings", [(NAN, 2.0), (0.3, NAN), (INF, 1.0)]),
    ]
    if kind == "tricycle":
        forward.append(forward_case("steering at 90°: turning on the spot",
                                    [(0.5 * math.pi, 2.0)]))
    return {"inverse": inverse, "forward": forward}


# ---- synchro drive (K12) ------------------------------------------------------------------------

class SynchroInverse:
    def __init__(self, radius: float, max_rate: float = INF) -> None:
        self.radius, self.max_rate, self.steer = radius, max_rate, 0.0

    def __call__(self, vx: float, vy: float) -> dict:
        vx, vy = command(vx), command(vy)
        # Eq. 2.49: Δs = √(Δx² + Δy²), φ = atan2(Δy, Δx); φ kept when Δs = 0.
        if vx != 0.0 or vy != 0.0:
            self.steer = math.atan2(vy, vx)
        (spin,) = scale_rates([math.sqrt(vx * vx + vy * vy) / self.radius], self.max_rate)
        return {"steer": self.steer, "speed": spin}


def synchro_files() -> dict[str, dict]:
    geometry = {"wheel_radius": 0.1}

    def inverse_case(name, pairs, params=geometry, max_rate=INF):
        model = SynchroInverse(params.get("wheel_radius", 0.1), max_rate)
        return case(name, params, [step({"vx": a, "vy": b}, model(a, b)) for a, b in pairs])

    inverse = [
        inverse_case("straight and reverse", [(1.0, 0.0), (-0.5, 0.0)]),
        inverse_case("sideways", [(0.0, 0.4), (0.0, -0.4)]),
        inverse_case("diagonals in all quadrants",
                     [(0.3, 0.4), (-0.3, 0.4), (-0.3, -0.4), (0.3, -0.4)]),
        inverse_case("limit scaling", [(1.2, 0.5), (0.1, 0.1)], {**geometry,
                                                                  "max_wheel_rate": 8.0}, 8.0),
        inverse_case("no command keeps the direction", [(0.2, 0.3), (0.0, 0.0), (-0.0, 0.0)]),
        inverse_case("non-finite commands count as 0",
                     [(0.2, -0.1), (NAN, NAN), (INF, 0.3), (0.4, NAN)]),
    ]

    def forward(steer, spin, r=0.1):
        # Eq. 2.48 per unit time: (ẋ, ẏ) = r ψ̇ (cos φ, sin φ); the chassis does not turn.
        return {"vx": r * spin * cosine(steer), "vy": r * spin * sine(steer)}

    forward_cases = [
        case("straight", geometry, [step({"steer": 0.0, "speed": 10.0}, forward(0.0, 10.0))]),
        case("directions", geometry, [step({"steer": s, "speed": p}, forward(s, p))
                                      for s, p in ((0.5 * math.pi, 4.0), (2.5, 3.0),
                                                   (-1.0, 6.0), (0.3, -2.0))]),
        case("NaN and infinite readings", geometry,
             [step({"steer": NAN, "speed": 1.0}, {"vx": NAN, "vy": NAN}),
              step({"steer": INF, "speed": 1.0}, {"vx": NAN, "vy": NAN}),
              step({"steer": 0.2, "speed": NAN}, {"vx": NAN, "vy": NAN})]),
    ]
    return {"kinematics.synchro.inverse": {
                "source": "Eq. 2.49 with atan2 (book §2.3.5, K12); the speed scaled to "
                          "max_wheel_rate; the direction kept at rest; non-finite as 0.",
                "cases": inverse},
            "kinematics.synchro.forward": {
                "source": "Eq. 2.48 per unit time (book §2.3.5, K12).", "cases": forward_cases}}


# ---- steered wheels: forward by least squares ---------------------------------------------------

def steered_forward(positions: list[tuple[float, float]], steers: list[float],
                    spins: list[float], radius: float) -> dict:
    """Least-squares rigid-body velocity: v_i = (vx − ω y_i, vy + ω x_i) for every wheel."""
    values = [*steers, *spins]
    if not all(math.isfinite(value) for value in values):
        return {"vx": NAN, "vy": NAN, "omega": NAN}
    rows, measured = [], []
    for (x, y), steer, spin in zip(positions, steers, spins, strict=True):
        rows += [[1.0, 0.0, -y], [0.0, 1.0, x]]
        measured += [radius * spin * math.cos(steer), radius * spin * math.sin(steer)]
    solution, _, rank, _ = np.linalg.lstsq(np.array(rows), np.array(measured), rcond=None)
    if rank < 3:
        return {"vx": NAN, "vy": NAN, "omega": NAN}
    return {"vx": float(solution[0]), "vy": float(solution[1]), "omega": float(solution[2])}


def steered_outputs(steers: list[float], spins: list[float], vector: bool) -> dict:
    if vector:
        return {"steer": steers, "speed": spins}
    count = len(steers)
    return {**{f"steer{i + 1}": steers[i] for i in range(count)},
            **{f"speed{i + 1}": spins[i] for i in range(count)}}


# ---- two steered wheels (K13, eqs. 2.50–2.52) ---------------------------------------------------

class TwoSteeredInverse:
    """Wheel 1 at (0, +d), wheel 2 at (0, −d); the ICR route of eqs. 2.50–2.52."""

    def __init__(self, distance: float, radius: float, max_rate: float = INF) -> None:
        self.distance, self.radius, self.max_rate = distance, radius, max_rate
        self.steers = [0.0, 0.0]

    def __call__(self, vx: float, vy: float, omega: float) -> dict:
        vx, vy, omega = command(vx), command(vy), command(omega)
        speed = math.hypot(vx, vy)
        wheel_speeds = [0.0, 0.0]
        if omega == 0.0:
            # R → ∞: straight driving, both wheels parallel to the motion at the centre speed.
            if speed > 0.0:
                self.steers = [math.atan2(vy, vx)] * 2
                wheel_speeds = [speed, speed]
        else:
            # The ICR (x_R, y_R) = (R cos φ, R sin φ) of eq. 2.50 lies at (−vy/ω, vx/ω).
            icr_x, icr_y = -vy / omega, vx / omega
            for i, offset in enumerate((self.distance, -self.distance)):
                # Eqs. 2.51–2.52: φ_i is the angle of the line wheel → ICR, R_i its length;
                # the wheel rolls perpendicular to it at v·R_i/R = |ω|·R_i.
                line = math.atan2(icr_y - offset, icr_x)
                wheel_radius = math.hypot(icr_x, icr_y - offset)
                if wheel_radius > 0.0:
                    self.steers[i] = wrap(line - math.copysign(0.5 * math.pi, omega))
                wheel_speeds[i] = abs(omega) * wheel_radius
        spins = scale_rates([s / self.radius for s in wheel_speeds], self.max_rate)
        return steered_outputs(list(self.steers), spins, vector=False)


def two_steered_files() -> dict[str, dict]:
    distance, radius = 0.5, 0.1
    geometry = {"wheel_distance": distance, "wheel_radius": radius}

    def inverse_case(name, triples, params=geometry, max_rate=INF, check=True):
        model = TwoSteeredInverse(params.get("wheel_distance", 0.3),
                                  params.get("wheel_radius", 0.1), max_rate)
        steps = []
        for a, b, c in triples:
            outputs = model(a, b, c)
            if check:
                no_half_turn([outputs["steer1"], outputs["steer2"]])
            steps.append(step({"vx": a, "vy": b, "omega": c}, outputs))
        return case(name, params, steps)

    # Book example K13: R = 5 m, φ = 30°, v = 1 m/s: ω = v/R, centre velocity ω ẑ × (−ICR).
    book_omega = 1.0 / 5.0
    book_x, book_y = 5.0 * math.cos(30 * DEG), 5.0 * math.sin(30 * DEG)
    inverse = [
        inverse_case("worked book example (R = 5 m, φ = 30°, v = 1 m/s)",
                     [(book_omega * book_y, -book_omega * book_x, book_omega)]),
        inverse_case("straight and sideways", [(1.0, 0.0, 0.0), (0.0, 0.6, 0.0),
                                               (0.3, -0.4, 0.0)]),
        inverse_case("turn on the spot", [(0.0, 0.0, 1.0)], check=False),
        inverse_case("arcs", [(0.8, 0.2, 0.5), (-0.3, 0.5, -1.2)]),
        inverse_case("limit scaling", [(0.8, 0.2, 0.5), (0.1, 0.0, 0.05)],
                     {**geometry, "max_wheel_rate": 6.0}, 6.0),
        inverse_case("ICR at wheel 1: it keeps its angle",
                     [(0.2, 0.3, 0.0), (0.5, 0.0, 1.0), (0.0, 0.0, 0.0), (0.4, 0.1, 0.3)]),
        inverse_case("non-finite commands count as 0",
                     [(0.3, 0.1, 0.2), (NAN, NAN, NAN), (0.5, INF, 0.0), (0.2, 0.3, -INF)]),
    ]
    positions = [(0.0, distance), (0.0, -distance)]

    def forward_case(name, rows):
        steps = []
        for steers, spins in rows:
            inputs = {"steer1": steers[0], "steer2": steers[1],
                      "speed1": spins[0], "speed2": spins[1]}
            steps.append(step(inputs, steered_forward(positions, steers, spins, radius)))
        return case(name, geometry, steps)

    forward = [
        forward_case("straight and sideways", [([0.0, 0.0], [10.0, 10.0]),
                                               ([0.5 * math.pi, 0.5 * math.pi], [4.0, 4.0])]),
        forward_case("turn on the spot and arcs", [([math.pi, 0.0], [5.0, 5.0]),
                                                   ([0.3, 0.1], [8.0, 12.0])]),
        forward_case("slipping wheels: least squares", [([0.2, -0.4], [6.0, 3.0])]),
        forward_case("NaN and infinite readings", [([NAN, 0.0], [1.0, 1.0]),
                                                   ([0.0, INF], [1.0, 1.0]),
                                                   ([0.0, 0.0], [NAN, 1.0])]),
    ]
    return {"kinematics.omni_two_steered.inverse": {
                "source": "ICR geometry of eqs. 2.50–2.52 (book §2.3.6, K13) with atan2, the "
                          "wheel rolling perpendicular to the line wheel → ICR; rates scaled "
                          "to max_wheel_rate; angle kept at the ICR; non-finite as 0.",
                "cases": inverse},
            "kinematics.omni_two_steered.forward": {
                "source": "Numerical least-squares rigid-body fit to the wheel velocities.",
                "cases": forward}}


# ---- three steered wheels, CROMSCI (K5, eqs. 2.26–2.27) -----------------------------------------

class ThreeSteeredInverse:
    def __init__(self, distance: float, radius: float, angles: tuple[float, float, float],
                 max_rate: float = INF) -> None:
        self.distance, self.radius, self.angles = distance, radius, angles
        self.max_rate = max_rate
        self.steers = [0.0, 0.0, 0.0]

    def __call__(self, vx: float, vy: float, omega: float) -> dict:
        vx, vy, omega = command(vx), command(vy), command(omega)
        spins = []
        for i, alpha in enumerate(self.angles):
            first = math.cos(alpha) * vx + math.sin(alpha) * vy
            second = math.sin(alpha) * vx - math.cos(alpha) * vy - self.distance * omega
            if first == 0.0 and second == 0.0:
                spins.append(0.0)  # ICR at the wheel: β undefined, keep it
                continue
            beta = math.atan2(first, second)  # eq. 2.26
            spins.append((math.sin(alpha + beta) * vx - math.cos(alpha + beta) * vy
                          - self.distance * math.cos(beta) * omega) / self.radius)  # eq. 2.27
            self.steers[i] = wrap(alpha + beta - 0.5 * math.pi)  # rolling direction (K3)
        no_half_turn(self.steers)
        return steered_outputs(list(self.steers), scale_rates(spins, self.max_rate),
                               vector=False)


def three_steered_files() -> dict[str, dict]:
    distance, radius = 0.3, 0.1
    library_angles = (0.5 * math.pi, 7.0 * math.pi / 6.0, 11.0 * math.pi / 6.0)
    book_angles = (0.0, 120 * DEG, -120 * DEG)
    geometry = {"wheel_distance": distance, "wheel_radius": radius}
    book = {**geometry, "wheel_angle1": book_angles[0], "wheel_angle2": book_angles[1],
            "wheel_angle3": book_angles[2]}

    def inverse_case(name, triples, params=geometry, max_rate=INF):
        angles = tuple(params.get(f"wheel_angle{i + 1}", library_angles[i]) for i in range(3))
        model = ThreeSteeredInverse(params.get("wheel_distance", 0.3),
                                    params.get("wheel_radius", 0.1), angles, max_rate)
        return case(name, params, [step({"vx": a, "vy": b, "omega": c}, model(a, b, c))
                                   for a, b, c in triples])

    inverse = [
        inverse_case("straight and sideways", [(0.6, 0.0, 0.0), (0.0, 0.4, 0.0),
                                               (0.3, -0.2, 0.0)]),
        inverse_case("turn on the spot (book layout)", [(0.0, 0.0, 1.0), (0.0, 0.0, -2.0)],
                     book),
        inverse_case("arcs", [(0.5, 0.2, 0.8), (-0.2, 0.4, -0.6)]),
        inverse_case("book layout α = 0°, 120°, −120°", [(0.5, 0.2, 0.8), (0.1, 0.3, 0.0)],
                     book),
        inverse_case("limit scaling", [(0.5, 0.2, 0.8), (0.05, 0.0, 0.1)],
                     {**geometry, "max_wheel_rate": 4.0}, 4.0),
        inverse_case("ICR at wheel 1 (book layout): it keeps its angle",
                     [(0.2, 0.3, 0.5), (0.0, -0.3, 1.0), (0.0, 0.0, 0.0), (0.4, 0.0, 0.0)],
                     book),
        inverse_case("non-finite commands count as 0",
                     [(0.3, 0.1, 0.2), (NAN, NAN, NAN), (INF, 0.2, 0.0), (0.1, 0.2, NAN)]),
    ]
    positions = [(distance * math.cos(a), distance * math.sin(a)) for a in library_angles]

    def forward_case(name, rows):
        steps = []
        for steers, spins in rows:
            inputs = {**{f"steer{i + 1}": steers[i] for i in range(3)},
                      **{f"speed{i + 1}": spins[i] for i in range(3)}}
            steps.append(step(inputs, steered_forward(positions, steers, spins, radius)))
        return case(name, geometry, steps)

    forward = [
        forward_case("straight", [([0.0, 0.0, 0.0], [10.0, 10.0, 10.0])]),
        forward_case("turn on the spot", [([math.pi, -math.pi / 3.0, math.pi / 3.0],
                                           [3.0, 3.0, 3.0])]),
        forward_case("slipping wheels: least squares", [([0.1, 0.2, -0.3], [5.0, 6.0, 4.0]),
                                                        ([1.0, 0.0, 0.0], [2.0, 0.0, 0.0])]),
        forward_case("NaN readings", [([NAN, 0.0, 0.0], [1.0, 1.0, 1.0]),
                                      ([0.0, 0.0, 0.0], [1.0, INF, 1.0])]),
    ]
    return {"kinematics.omni_steered.inverse": {
                "source": "Eqs. 2.26–2.27 per wheel (book §2.2.2, K5), rolling direction "
                          "α + β − 90° (K3); rates scaled to max_wheel_rate; angle kept at "
                          "the ICR; non-finite as 0.",
                "cases": inverse},
            "kinematics.omni_steered.forward": {
                "source": "Numerical least-squares rigid-body fit to the wheel velocities, "
                          "wheels at d·(cos α_i, sin α_i).",
                "cases": forward}}


# ---- generalized omnidrive (K14, eqs. 2.53–2.54 corrected) --------------------------------------

class GeneralizedInverse:
    def __init__(self, positions: list[tuple[float, float]], radius: float,
                 max_rate: float = INF) -> None:
        self.positions, self.radius, self.max_rate = positions, radius, max_rate
        self.steers = [0.0] * len(positions)

    def __call__(self, vx: float, vy: float, omega: float) -> dict:
        vx, vy, omega = command(vx), command(vy), command(omega)
        speed = math.hypot(vx, vy)
        heading = math.atan2(vy, vx)  # φ, the direction of travel
        # Eq. 2.53: R = v/ω, pivot (x₀, y₀) = (−R sin φ, R cos φ) = (−vy/ω, vx/ω).
        pivot_x, pivot_y = (-vy / omega, vx / omega) if omega != 0.0 else (INF, INF)
        wheel_speeds = []
        for i, (x, y) in enumerate(self.positions):
            if omega == 0.0:
                # Straight driving (R → ∞): φ_i = φ and ψ_i = v/r (book).
                if speed > 0.0:
                    self.steers[i] = heading
                wheel_speeds.append(speed)
                continue
            # Eq. 2.54, corrected (erratum B.5): R_i = |p_i − pivot|, ψ_i = |ω| R_i / r, the
            # wheel rolling perpendicular to pivot → wheel, turned by +90° for ω > 0.
            distance = math.hypot(x - pivot_x, y - pivot_y)
            if distance > 0.0:
                self.steers[i] = wrap(math.atan2(y - pivot_y, x - pivot_x)
                                      + math.copysign(0.5 * math.pi, omega))
            wheel_speeds.append(abs(omega) * distance)
        no_half_turn(self.steers)
        spins = scale_rates([s / self.radius for s in wheel_speeds], self.max_rate)
        return steered_outputs(list(self.steers), spins, vector=True)


def generalized_files() -> dict[str, dict]:
    four = [(0.4, 0.3), (-0.4, 0.3), (-0.4, -0.3), (0.4, -0.3)]
    three = [(0.5, 0.0), (-0.25, 0.4), (-0.25, -0.4)]

    def layout(positions, radius=0.1, **extra):
        return {"wheel_x": [x for x, _ in positions], "wheel_y": [y for _, y in positions],
                "wheel_radius": radius, **extra}

    def inverse_case(name, positions, triples, radius=0.1, max_rate=INF):
        extra = {"max_wheel_rate": max_rate} if math.isfinite(max_rate) else {}
        model = GeneralizedInverse(positions, radius, max_rate)
        return case(name, layout(positions, radius, **extra),
                    [step({"vx": a, "vy": b, "omega": c}, model(a, b, c))
                     for a, b, c in triples])

    inverse = [
        inverse_case("straight and sideways, four wheels", four,
                     [(0.7, 0.0, 0.0), (0.0, -0.5, 0.0), (0.2, 0.3, 0.0)]),
        inverse_case("turn on the spot, four wheels", four, [(0.0, 0.0, 1.0), (0.0, 0.0, -0.5)]),
        inverse_case("arcs, three wheels", three, [(0.5, 0.2, 0.7), (-0.3, 0.1, -0.9)], 0.08),
        inverse_case("limit scaling", four, [(0.8, 0.3, 1.2), (0.1, 0.0, 0.0)], 0.1, 7.0),
        inverse_case("ICR at wheel 1: it keeps its angle", four,
                     [(0.3, 0.2, 0.0), (0.3, -0.4, 1.0), (0.0, 0.0, 0.0), (-0.2, 0.5, 0.4)]),
        inverse_case("non-finite commands count as 0", three,
                     [(0.3, 0.1, 0.4), (NAN, NAN, NAN), (0.2, INF, 0.0), (0.1, 0.2, -INF)]),
    ]

    def forward_case(name, positions, rows, radius=0.1):
        return case(name, layout(positions, radius),
                    [step({"steer": steers, "speed": spins},
                          steered_forward(positions, steers, spins, radius))
                     for steers, spins in rows])

    forward = [
        forward_case("straight, four wheels", four, [([0.0] * 4, [10.0] * 4)]),
        forward_case("sideways and turning, four wheels", four,
                     [([0.5 * math.pi] * 4, [4.0] * 4),
                      ([wrap(math.atan2(y, x) + 0.5 * math.pi) for x, y in four], [5.0] * 4)]),
        forward_case("slipping wheels, three wheels", three,
                     [([0.1, 0.5, -0.2], [6.0, 5.0, 7.0]), ([0.0, 1.0, 2.0], [1.0, -2.0, 3.0])],
                     0.08),
        forward_case("NaN and infinite readings", three,
                     [([NAN, 0.0, 0.0], [1.0] * 3), ([0.0] * 3, [1.0, INF, 1.0])]),
        case("coincident wheels: rotation undetermined", {"wheel_x": [0.2, 0.2],
                                                          "wheel_y": [0.1, 0.1]},
             [step({"steer": [0.0, 0.0], "speed": [1.0, 1.0]},
                   {"vx": NAN, "vy": NAN, "omega": NAN})]),
    ]
    return {"kinematics.generalized_omni.inverse": {
                "source": "ICR form of eqs. 2.53–2.54 (book §2.3.6, K14) corrected per erratum "
                          "B.5; rates scaled to max_wheel_rate; angle kept at the ICR; "
                          "non-finite as 0.",
                "cases": inverse},
            "kinematics.generalized_omni.forward": {
                "source": "Numerical least-squares rigid-body fit to the wheel velocities.",
                "cases": forward}}


# ---- output -------------------------------------------------------------------------------------

def all_files() -> dict[str, dict]:
    files: dict[str, dict] = {}
    files.update(differential_files())
    files.update(mecanum_files())
    # Worked examples: K9 (l = 1 m, φ = 30°, v' = 1 m/s → v = cos 30°, ω = 0.5), K10/K11
    # (l = 2 m, φ = 20°, v_D = 2 m/s → ω = v_D / R, for the double Ackermann v_D / (R/2)).
    tricycle = car_files("tricycle", 1.0, (1.0, 0.5, math.cos(30 * DEG), 0.5))
    ackermann = car_files("ackermann", 1.0, (2.0, 0.3, 2.0, 2.0 * math.tan(20 * DEG) / 2.0))
    double = car_files("double_ackermann", 0.5,
                       (2.0, 0.3, 2.0, 2.0 / (0.5 * 2.0 / math.tan(20 * DEG))))
    for kind, cases, section in (("tricycle", tricycle, "§2.3.2, K9, eq. 2.44 with erratum "
                                  "B.4's sign convention"),
                                 ("ackermann", ackermann, "§2.3.3, K10, eqs. 2.45–2.46"),
                                 ("double_ackermann", double, "§2.3.4, K11, eq. 2.47")):
        files[f"kinematics.{kind}.inverse"] = {
            "source": f"Radius form R = v/ω, φ = atan(l/R) (book {section}); the speed "
                      "scaled to max_wheel_rate, the angle clipped to ±max_steer and kept "
                      "while the command is zero; non-finite commands as 0.",
            "cases": cases["inverse"]}
        files[f"kinematics.{kind}.forward"] = {
            "source": f"ω = v/R with R = l/tan φ (book {section}).", "cases": cases["forward"]}
    files.update(synchro_files())
    files.update(two_steered_files())
    files.update(three_steered_files())
    files.update(generalized_files())
    return files


def main() -> None:
    OUTPUT.mkdir(parents=True, exist_ok=True)
    for name, content in sorted(all_files().items()):
        data = {"skill": name, **content}
        text = json.dumps(json_ready(data), indent=1, ensure_ascii=False)
        (OUTPUT / f"{name}.json").write_text(text + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
