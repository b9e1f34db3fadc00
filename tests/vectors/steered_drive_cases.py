"""Vector cases of the steered-wheel drives (two and three steered wheels, the generalized
omnidrive), beside make_kinematics_skill_vectors.py, which writes them; conventions there.
"""

from __future__ import annotations

import math

import numpy as np
from kinematics_vector_helpers import (  # beside this script
    DEG,
    INF,
    NAN,
    case,
    command,
    no_half_turn,
    scale_rates,
    step,
    wrap,
)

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
