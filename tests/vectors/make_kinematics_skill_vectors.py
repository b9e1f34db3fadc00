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
from kinematics_vector_helpers import (  # beside this script
    DEG,
    INF,
    NAN,
    case,
    clip,
    command,
    cosine,
    json_ready,
    scale_rates,
    sine,
    step,
    tangent,
)
from steered_drive_cases import (  # beside this script
    generalized_files,
    three_steered_files,
    two_steered_files,
)

OUTPUT = Path(__file__).resolve().parent / "skills"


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
