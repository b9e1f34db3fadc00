"""Generate the shared skill vectors of the odometry and filter skills of localization.

Writes `tests/vectors/skills/NAME.json` for `localization.odometry`,
`localization.dead_reckoning`, `localization.ekf`, `localization.kalman` and
`localization.corridor_filter` (format in `tests/skill_vectors.py`).

The expected outputs come from the book's formulas (§4.1 eqs. 4.1–4.7 with 4.2 corrected,
§4.7 eqs. 4.63–4.76 with the standard gain equations) in plain Python float arithmetic on
nested lists: no numpy, nothing from `ib2c`. The routes differ from the library's on
purpose where the formula allows: the odometry chord is 2R·sin(Δθ/2) with R = s/Δθ, the
heading wrap subtracts whole turns, inverses are adjugates over determinants (3 × 3
included, where the library eliminates), the Mahalanobis distance is a double sum. So the
vectors agree with the library to rounding (about 1e-15), within the default tolerance of
1e-12. Inputs are drawn from a seeded generator, then checked to stay clear of the
decision points where rounding could flip a branch: gate thresholds (d² at least 1e-6
relative away) and the ±π seam of every wrapped angle (1e-9 away).

Run: `.venv/bin/python tests/vectors/make_filter_skill_vectors.py`
"""

from __future__ import annotations

import json
import math
import random
from pathlib import Path

OUT = Path(__file__).resolve().parent / "skills"
NAN = math.nan
INF = math.inf
Matrix = list[list[float]]


# ---------------------------------------------------------------- plain linear algebra
def zeros(rows: int, columns: int) -> Matrix:
    return [[0.0] * columns for _ in range(rows)]


def identity(size: int) -> Matrix:
    return [[1.0 if i == j else 0.0 for j in range(size)] for i in range(size)]


def diagonal(values: list[float]) -> Matrix:
    m = zeros(len(values), len(values))
    for i, v in enumerate(values):
        m[i][i] = v
    return m


def transpose(a: Matrix) -> Matrix:
    return [list(row) for row in zip(*a, strict=True)]


def mul(a: Matrix, b: Matrix) -> Matrix:
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))]
            for i in range(len(a))]


def add(a: Matrix, b: Matrix) -> Matrix:
    return [[x + y for x, y in zip(ra, rb, strict=True)] for ra, rb in zip(a, b, strict=True)]


def sub(a: Matrix, b: Matrix) -> Matrix:
    return [[x - y for x, y in zip(ra, rb, strict=True)] for ra, rb in zip(a, b, strict=True)]


def column(v: list[float]) -> Matrix:
    return [[x] for x in v]


def inverse(a: Matrix) -> Matrix | None:
    """Adjugate over determinant for sizes 1–3; None when singular."""
    n = len(a)
    if n == 1:
        return None if a[0][0] == 0.0 else [[1.0 / a[0][0]]]
    if n == 2:
        det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
        if det == 0.0:
            return None
        return [[a[1][1] / det, -a[0][1] / det], [-a[1][0] / det, a[0][0] / det]]
    if n == 3:
        cof = [[(a[(i + 1) % 3][(j + 1) % 3] * a[(i + 2) % 3][(j + 2) % 3]
                 - a[(i + 1) % 3][(j + 2) % 3] * a[(i + 2) % 3][(j + 1) % 3])
                for j in range(3)] for i in range(3)]
        det = sum(a[0][j] * cof[0][j] for j in range(3))
        if det == 0.0:
            return None
        return [[cof[j][i] / det for j in range(3)] for i in range(3)]
    raise ValueError("inverse: sizes 1-3 only")


def correct(x: list[float], p: Matrix, h: Matrix, innovation: list[float], r: Matrix,
            gate: float) -> tuple[list[float], Matrix, float, bool]:
    """Kalman correction with the gain minimising trace(P) and the Joseph update.

    Returns the new state, covariance, d² = νᵀS⁻¹ν and whether it was applied (d² ≤ gate).
    """
    pht = mul(p, transpose(h))
    s = add(mul(h, pht), r)
    s_inv = inverse(s)
    if s_inv is None:
        return x, p, NAN, False
    m = len(innovation)
    d2 = sum(innovation[i] * s_inv[i][j] * innovation[j] for i in range(m) for j in range(m))
    if math.isfinite(gate):
        assert abs(d2 - gate) > 1e-6 * gate, f"d² {d2} too close to the gate {gate}"
    if not d2 <= gate:
        return x, p, d2, False
    k = mul(pht, s_inv)
    dx = mul(k, column(innovation))
    x = [x[i] + dx[i][0] for i in range(len(x))]
    ikh = sub(identity(len(x)), mul(k, h))
    p = add(mul(mul(ikh, p), transpose(ikh)), mul(mul(k, r), transpose(k)))
    return x, p, d2, True


def schmidt_position(x: list[float], p: Matrix, innovation: list[float], r: Matrix,
                     gate: float) -> tuple[list[float], Matrix, float, bool]:
    """Position fix with θ a considered state, by the Schmidt formulas rather than Joseph's.

    a = (x, y), S = P_aa + R, K_a = P_aa·S⁻¹: x_a += K_a·ν, P_aa ← P_aa − K_a·P_aa,
    P_aθ ← (I − K_a)·P_aθ, P_θθ and θ unchanged. Returns as `correct`.
    """
    p_aa = [row[:2] for row in p[:2]]
    s_inv = inverse(add(p_aa, r))
    if s_inv is None:
        return x, p, NAN, False
    d2 = sum(innovation[i] * s_inv[i][j] * innovation[j] for i in range(2) for j in range(2))
    if math.isfinite(gate):
        assert abs(d2 - gate) > 1e-6 * gate, f"d² {d2} too close to the gate {gate}"
    if not d2 <= gate:
        return x, p, d2, False
    k = mul(p_aa, s_inv)
    dx = mul(k, column(innovation))
    p_aa = sub(p_aa, mul(k, p_aa))
    p_at = mul(sub(identity(2), k), [[p[0][2]], [p[1][2]]])
    x = [x[0] + dx[0][0], x[1] + dx[1][0], x[2]]
    p = [[p_aa[0][0], p_aa[0][1], p_at[0][0]], [p_aa[1][0], p_aa[1][1], p_at[1][0]],
         [p_at[0][0], p_at[1][0], p[2][2]]]
    return x, p, d2, True


def wrap(angle: float) -> float:
    """(−π, π] by whole turns; refuses angles within 1e-9 of the seam."""
    turn = 2.0 * math.pi
    residue = abs(math.remainder(angle + math.pi, turn))
    assert residue > 1e-9, f"angle {angle} too close to the ±π seam"
    while angle > math.pi:
        angle -= turn
    while angle <= -math.pi:
        angle += turn
    return angle


def sigmas(p: Matrix) -> list[float]:
    return [math.sqrt(p[i][i]) for i in range(len(p))]


def clean(value):
    """`value` for JSON: NaN and infinities become null (NaN in the vector format)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, list):
        return [clean(v) for v in value]
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items()}
    return value


def write(skill: str, source: str, cases: list[dict]) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{skill}.json"
    text = json.dumps({"skill": skill, "source": source, "cases": clean(cases)}, indent=1,
                      allow_nan=False)
    path.write_text(text + "\n", encoding="utf-8")
    print(f"wrote {path.relative_to(OUT.parent.parent.parent)}: {len(cases)} cases, "
          f"{sum(len(c['steps']) for c in cases)} steps")


# ---------------------------------------------------------------- odometry (L1, L2)
def odometry_case(name: str, params: dict, ticks: list[tuple[float, float]]) -> dict:
    n0, r, d = params["ticks_per_revolution"], params["wheel_radius"], params["track_width"]
    x = y = theta = 0.0
    steps, previous = [], None
    for left, right in ticks:
        if previous is not None:
            s_right = (right - previous[1]) * 2.0 * math.pi * r / n0     # 4.1
            s_left = (left - previous[0]) * 2.0 * math.pi * r / n0       # 4.2 (R − d/2)
            s = (s_right + s_left) / 2.0                                 # 4.4
            turn = (s_right - s_left) / d                                # 4.3 in radians
            if turn == 0.0:
                chord = s
            else:
                radius = s / turn
                chord = 2.0 * radius * math.sin(turn / 2.0)
            x += chord * math.cos(theta + turn / 2.0)
            y += chord * math.sin(theta + turn / 2.0)
            theta += turn
        previous = (left, right)
        steps.append({"inputs": {"left_ticks": left, "right_ticks": right},
                      "outputs": {"x": x, "y": y, "theta": theta}})
    return {"name": name, "params": params, "dt": 0.02, "steps": steps}


def odometry_cases() -> list[dict]:
    rng = random.Random(41)
    book = {"ticks_per_revolution": 4096.0, "wheel_radius": 0.1, "track_width": 0.5}
    cases = [odometry_case("catalogue L1: n1 = 5000, n2 = 4000 gives 17.578125 degrees",
                           book, [(0.0, 0.0), (4000.0, 5000.0)])]
    ticks = [(1000.0 + 40.0 * k, -300.0 + 40.0 * k) for k in range(60)]
    cases.append(odometry_case("straight from counters not at zero", book, ticks))
    ticks, left, right = [], 0.0, 0.0
    for _ in range(60):
        ticks.append((left, right))
        left, right = left + 30.0, right + 50.0
    cases.append(odometry_case("left arc", book, ticks))
    small = {"ticks_per_revolution": 2048.0, "wheel_radius": 0.05, "track_width": 0.3}
    ticks, left, right = [], 512.0, -77.0
    for k in range(80):
        ticks.append((left, right))
        if k < 20:    # turn on the spot, clockwise
            left, right = left + 25.0, right - 25.0
        elif k < 40:  # reverse with a slight right curve
            left, right = left - 40.0, right - 37.0
        else:         # random increments
            left, right = left + rng.randint(-60, 90), right + rng.randint(-60, 90)
    cases.append(odometry_case("spin, reverse, random increments", small, ticks))
    return cases


def dead_reckoning_case(name: str, dt: float, samples: list[tuple[float, float]]) -> dict:
    x = y = psi = 0.0
    steps, previous = [], None
    for v, w in samples:
        if previous is not None:
            psi_next = psi + (previous[1] + w) * dt / 2.0                                # 4.5
            x += (previous[0] * math.cos(psi) + v * math.cos(psi_next)) * dt / 2.0      # 4.6
            y += (previous[0] * math.sin(psi) + v * math.sin(psi_next)) * dt / 2.0      # 4.7
            psi = psi_next
        previous = (v, w)
        steps.append({"inputs": {"v": v, "omega": w}, "outputs": {"x": x, "y": y, "theta": psi}})
    return {"name": name, "dt": dt, "steps": steps}


def dead_reckoning_cases() -> list[dict]:
    rng = random.Random(43)
    cases = [dead_reckoning_case("straight at 1 m/s", 0.5, [(1.0, 0.0)] * 50)]
    cases.append(dead_reckoning_case("circle, 0.4 m/s at 0.8 rad/s", 0.02, [(0.4, 0.8)] * 120))
    samples = [(0.5 + 0.3 * math.sin(0.1 * k), 0.6 * math.cos(0.07 * k)) for k in range(100)]
    cases.append(dead_reckoning_case("varying speed and yaw rate", 0.05, samples))
    samples = [(rng.uniform(-0.5, 1.0), rng.uniform(-1.5, 1.5)) for _ in range(60)]
    cases.append(dead_reckoning_case("random samples, reverse included", 0.1, samples))
    return cases


# ---------------------------------------------------------------- localization.ekf
EKF_DEFAULTS = {"speed_sigma": 0.05, "turn_rate_sigma": 0.05, "heading_sigma": 0.05,
                "position_sigma": 1.0, "range_sigma": 0.1, "bearing_sigma": 0.05,
                "initial_position_sigma": 0.5, "initial_heading_sigma": 0.2,
                "position_process_sigma": 0.0, "heading_process_sigma": 0.0,
                "considered_heading": 1.0, "gate": INF}
EKF_INPUTS = ("v", "omega", "heading", "fix_x", "fix_y", "landmark_x", "landmark_y",
              "landmark_range", "landmark_bearing", "start_x", "start_y", "start_theta",
              "fix_sigma")


class PoseFilter:
    """The EKF of the skill, from the formulas: state (x, y, θ), P 3 × 3."""

    def __init__(self, params: dict) -> None:
        self.p = {**EKF_DEFAULTS, **params}
        self.started = False
        self.state = [0.0, 0.0, 0.0]
        self.cov = zeros(3, 3)
        self.rejected = 0
        self.applied = 0

    def _fix(self, h: Matrix | None, innovation: list[float], r: Matrix) -> None:
        """Correct with h; None: the position fix with θ considered (Schmidt)."""
        if h is None:
            self.state, self.cov, _, accepted = schmidt_position(self.state, self.cov,
                                                                 innovation, r, self.p["gate"])
        else:
            self.state, self.cov, _, accepted = correct(self.state, self.cov, h, innovation,
                                                        r, self.p["gate"])
        self.applied += accepted
        self.rejected += not accepted
        self.state[2] = wrap(self.state[2])

    def step(self, inputs: dict, dt: float) -> dict:
        p, finite = self.p, math.isfinite
        if not self.started:
            start = [inputs["start_x"], inputs["start_y"], inputs["start_theta"]]
            if not all(finite(v) for v in start):
                return dict.fromkeys(("x", "y", "theta", "sigma_x", "sigma_y", "sigma_theta"),
                                     NAN)
            self.state = [start[0], start[1], wrap(start[2])]
            sp, sh = p["initial_position_sigma"], p["initial_heading_sigma"]
            self.cov = diagonal([sp * sp, sp * sp, sh * sh])
            self.started = True
        elif finite(inputs["v"]) and finite(inputs["omega"]):
            v, w = inputs["v"], inputs["omega"]
            x, y, theta = self.state
            middle = theta + w * dt / 2.0
            self.state = [x + v * dt * math.cos(middle), y + v * dt * math.sin(middle),
                          wrap(theta + w * dt)]
            f = [[1.0, 0.0, -v * dt * math.sin(middle)], [0.0, 1.0, v * dt * math.cos(middle)],
                 [0.0, 0.0, 1.0]]
            jv = [[dt * math.cos(middle), -v * dt * dt * math.sin(middle) / 2.0],
                  [dt * math.sin(middle), v * dt * dt * math.cos(middle) / 2.0],
                  [0.0, dt]]
            m = diagonal([p["speed_sigma"] ** 2, p["turn_rate_sigma"] ** 2])
            q = diagonal([p["position_process_sigma"] ** 2, p["position_process_sigma"] ** 2,
                          p["heading_process_sigma"] ** 2])
            self.cov = add(add(mul(mul(f, self.cov), transpose(f)),
                               mul(mul(jv, m), transpose(jv))), q)
        if finite(inputs["heading"]):
            self._fix([[0.0, 0.0, 1.0]], [wrap(inputs["heading"] - self.state[2])],
                      [[p["heading_sigma"] ** 2]])
        if finite(inputs["fix_x"]) and finite(inputs["fix_y"]):
            own = inputs["fix_sigma"]
            sigma = own if finite(own) and own > 0.0 else p["position_sigma"]
            schmidt = p["considered_heading"] >= 0.5
            self._fix(None if schmidt else [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                      [inputs["fix_x"] - self.state[0], inputs["fix_y"] - self.state[1]],
                      diagonal([sigma ** 2] * 2))
        names = ("landmark_x", "landmark_y", "landmark_range", "landmark_bearing")
        if all(finite(inputs[k]) for k in names):
            dx = inputs["landmark_x"] - self.state[0]
            dy = inputs["landmark_y"] - self.state[1]
            rho = math.hypot(dx, dy)
            h = [[-dx / rho, -dy / rho, 0.0], [dy / rho ** 2, -dx / rho ** 2, -1.0]]
            expected = math.atan2(dy, dx) - self.state[2]
            self._fix(h, [inputs["landmark_range"] - rho,
                          wrap(inputs["landmark_bearing"] - expected)],
                      diagonal([p["range_sigma"] ** 2, p["bearing_sigma"] ** 2]))
        assert abs(abs(self.state[2]) - math.pi) > 1e-9, "θ too close to the ±π seam"
        s = sigmas(self.cov)
        return {"x": self.state[0], "y": self.state[1], "theta": self.state[2],
                "sigma_x": s[0], "sigma_y": s[1], "sigma_theta": s[2]}


def ekf_case(name: str, params: dict, dt: float, steps_inputs: list[dict],
             expect_rejected: int = 0) -> dict:
    ekf = PoseFilter(params)
    steps = []
    for inputs in steps_inputs:
        full = {**dict.fromkeys(EKF_INPUTS[2:9], NAN), "start_x": 0.0, "start_y": 0.0,
                "start_theta": 0.0, "fix_sigma": NAN, **inputs}
        steps.append({"inputs": {k: full[k] for k in EKF_INPUTS},
                      "outputs": ekf.step(full, dt)})
    assert ekf.rejected == expect_rejected, (name, ekf.rejected)
    return {"name": name, "params": params, "dt": dt, "steps": steps}


def drive(rng: random.Random, count: int, dt: float, start: tuple[float, float, float],
          speed, turn, odometry_noise: float = 0.02):
    """True poses and odometric (v, ω) of a robot driving `speed(k)`, `turn(k)`."""
    x, y, theta = start
    for k in range(count):
        v, w = speed(k), turn(k)
        middle = theta + w * dt / 2.0
        x, y, theta = x + v * dt * math.cos(middle), y + v * dt * math.sin(middle), theta + w * dt
        yield k, (x, y, theta), (v + rng.gauss(0.0, odometry_noise),
                                 w + rng.gauss(0.0, odometry_noise))


def ekf_cases() -> list[dict]:
    cases = []
    landmarks = [(6.0, 1.0), (-2.0, 5.0), (3.0, -4.0)]

    # 1: odometry only, with slip noise, a held cycle (v NaN) and one with ω infinite
    rng = random.Random(7)
    inputs = []
    for k, _, (v, w) in drive(rng, 60, 0.1, (1.0, -0.5, 0.3), lambda k: 0.6, lambda k: 0.4):
        step = {"v": v, "omega": w, "start_x": 1.0, "start_y": -0.5, "start_theta": 0.3}
        if k == 17:
            step["v"] = NAN
        if k == 33:
            step["omega"] = INF
        inputs.append(step)
    cases.append(ekf_case("odometry only, slip noise, held cycles",
                          {"position_process_sigma": 0.01, "heading_process_sigma": 0.005},
                          0.1, inputs))

    # 2: all fixes, heading crossing ±π, no gate
    rng = random.Random(11)
    inputs = []
    start = (0.5, 0.5, math.pi - 0.35)
    for k, (tx, ty, tt), (v, w) in drive(rng, 90, 0.1, start, lambda k: 0.5,
                                         lambda k: 0.3 + 0.2 * math.sin(0.2 * k)):
        step = {"v": v, "omega": w, "start_x": 0.6, "start_y": 0.4, "start_theta": start[2]}
        if k % 3 == 1:   # compass, given in (−π, π], often on the other side of the seam
            step["heading"] = wrap(tt + rng.gauss(0.0, 0.03))
        if k % 10 == 4:  # GPS
            step["fix_x"] = tx + rng.gauss(0.0, 0.5)
            step["fix_y"] = ty + rng.gauss(0.0, 0.5)
        if k % 7 == 2:   # landmark
            lx, ly = landmarks[(k // 7) % 3]
            step["landmark_x"], step["landmark_y"] = lx, ly
            step["landmark_range"] = math.hypot(lx - tx, ly - ty) + rng.gauss(0.0, 0.05)
            step["landmark_bearing"] = wrap(math.atan2(ly - ty, lx - tx) - tt
                                            + rng.gauss(0.0, 0.02))
        if k % 13 == 6 and "fix_x" not in step and "landmark_x" not in step:
            step["fix_x"] = 3.0          # incomplete fixes: ignored
            step["landmark_range"] = 2.0
        inputs.append(step)
    cases.append(ekf_case("compass, GPS and landmark fixes, heading across the seam",
                          {"position_sigma": 0.5, "heading_sigma": 0.03, "range_sigma": 0.05,
                           "bearing_sigma": 0.02, "initial_position_sigma": 0.3,
                           "initial_heading_sigma": 0.1, "position_process_sigma": 0.002,
                           "considered_heading": 0.0},
                          0.1, inputs))

    # 3: gated (χ²₂ 99 % = 9.21): GPS, compass and landmark outliers are rejected
    rng = random.Random(13)
    inputs = []
    for k, (tx, ty, tt), (v, w) in drive(rng, 70, 0.05, (-1.0, 2.0, -0.8), lambda k: 0.8,
                                         lambda k: -0.25):
        step = {"v": v, "omega": w, "start_x": -1.0, "start_y": 2.0, "start_theta": -0.8}
        if k % 5 == 0:
            step["fix_x"] = tx + rng.gauss(0.0, 0.2)
            step["fix_y"] = ty + rng.gauss(0.0, 0.2)
        if k % 4 == 1:
            step["heading"] = wrap(tt + rng.gauss(0.0, 0.02))
        if k % 6 == 3:
            lx, ly = landmarks[(k // 6) % 3]
            step["landmark_x"], step["landmark_y"] = lx, ly
            step["landmark_range"] = math.hypot(lx - tx, ly - ty) + rng.gauss(0.0, 0.05)
            step["landmark_bearing"] = wrap(math.atan2(ly - ty, lx - tx) - tt
                                            + rng.gauss(0.0, 0.02))
        if k == 25:      # multipath GPS jump
            step["fix_x"], step["fix_y"] = tx + 12.0, ty - 7.0
        if k == 41:      # compass next to a steel door
            step["heading"] = wrap(tt + 1.4)
        if k == 51:      # landmark confused with another one
            step["landmark_range"] = step["landmark_range"] + 3.0
        inputs.append(step)
    cases.append(ekf_case("gated outliers rejected",
                          {"gate": 9.21, "position_sigma": 0.25, "heading_sigma": 0.025,
                           "range_sigma": 0.07, "bearing_sigma": 0.03,
                           "position_process_sigma": 0.003, "heading_process_sigma": 0.002},
                          0.05, inputs, expect_rejected=3))

    # 4: start pose arrives late (NaN first), default params, hold on NaN odometry
    rng = random.Random(17)
    inputs = []
    for k, (tx, ty, _), (v, w) in drive(rng, 55, 0.2, (2.0, 3.0, 1.2), lambda k: 0.3,
                                        lambda k: -0.1):
        step = {"v": v, "omega": w, "start_x": 2.0, "start_y": 3.0, "start_theta": 1.2}
        if k < 3:
            step["start_x" if k != 1 else "start_theta"] = NAN
            step["fix_x"], step["fix_y"] = 5.0, 5.0   # ignored before the start
        if k % 9 == 5:
            step["fix_x"] = tx + rng.gauss(0.0, 1.0)
            step["fix_y"] = ty + rng.gauss(0.0, 1.0)
        if 20 <= k < 24:
            step["v"], step["omega"] = NAN, NAN
        inputs.append(step)
    cases.append(ekf_case("start pose late, default params", {}, 0.2, inputs))

    # 5: position fixes that bring their own sigma (a scan match's), some without one
    rng = random.Random(19)
    inputs = []
    for k, (tx, ty, tt), (v, w) in drive(rng, 60, 0.1, (0.5, -1.0, 2.0), lambda k: 0.4,
                                         lambda k: 0.15):
        step = {"v": v, "omega": w, "start_x": 0.5, "start_y": -1.0, "start_theta": 2.0}
        if k % 3 == 1:
            sigma = (0.01, 0.05, NAN, 0.0, -1.0, INF)[(k // 3) % 6]
            step["fix_x"] = tx + rng.gauss(0.0, 0.02)
            step["fix_y"] = ty + rng.gauss(0.0, 0.02)
            step["fix_sigma"] = sigma
        if k % 4 == 2:
            step["heading"] = wrap(tt + rng.gauss(0.0, 0.02))
        inputs.append(step)
    cases.append(ekf_case("position fixes with their own sigma", {"position_sigma": 0.3},
                          0.1, inputs))
    return cases


# ---------------------------------------------------------------- localization.kalman
def kalman_case(name: str, n: int, p: int, m: int, params: dict, inputs: list[dict],
                expect_rejected: int = 0) -> dict:
    a = [params["transition"][i * n:(i + 1) * n] for i in range(n)]
    b = [params["control"][i * p:(i + 1) * p] for i in range(n)]
    h = [params["observation"][i * n:(i + 1) * n] for i in range(m)]
    q = diagonal(params["process_variance"])
    r = diagonal(params["measurement_variance"])
    gate = params.get("gate", INF)
    x = list(params["initial_state"])
    cov = diagonal(params["initial_variance"])
    steps, rejected = [], 0
    for step in inputs:
        u, z = step["u"], step["z"]
        if all(math.isfinite(v) for v in z):
            hx = mul(h, column(x))
            x, cov, _, accepted = correct(x, cov, h, [z[i] - hx[i][0] for i in range(m)],
                                          r, gate)
            rejected += not accepted
        steps.append({"inputs": {"u": u, "z": z}, "outputs": {"x": list(x), "sigma": sigmas(cov)}})
        if all(math.isfinite(v) for v in u):
            ax, bu = mul(a, column(x)), mul(b, column(u))
            x = [ax[i][0] + bu[i][0] for i in range(n)]
            cov = add(mul(mul(a, cov), transpose(a)), q)
    assert rejected == expect_rejected, (name, rejected)
    sizes = {"states": n, "controls": p, "measurements": m, "transition_elements": n * n,
             "control_elements": n * p, "observation_elements": m * n}
    return {"name": name, "params": params, "sizes": sizes, "dt": 0.1, "steps": steps}


def corridor_truth(k: int) -> tuple[float, bool]:
    """The book's run: true position 0.5·k, hidden in the gap 25 m ≤ p < 50 m."""
    true = 0.5 * k
    return true, 25.0 <= true < 50.0


def kalman_cases() -> list[dict]:
    cases = []
    # 1: the corridor matrices; the gap as missing measurements (NaN) instead of w = 10
    inputs = []
    for k in range(1, 201):
        true, hidden = corridor_truth(k)
        inputs.append({"u": [0.0], "z": [NAN] if hidden else [true]})
    cases.append(kalman_case(
        "corridor matrices, gap as missing measurements", 2, 1, 1,
        {"transition": [1.0, 1.0, 0.0, 1.0], "control": [0.0, 0.0], "observation": [1.0, 0.0],
         "process_variance": [1e-5, 1e-5], "measurement_variance": [1.0],
         "initial_state": [0.0, 0.0], "initial_variance": [1.0, 1.0]}, inputs))

    # 2: position, speed and sensor bias; accelerations and bias drift as controls; three
    # measurements (S is 3 × 3); NaN controls hold, NaN measurements skip; gated χ²₃ 99 %
    rng = random.Random(23)
    dt = 0.1
    truth = [0.0, 0.4, 0.3]
    inputs = []
    for k in range(80):
        u = [0.2 * math.sin(0.15 * k), 0.001 * math.cos(0.3 * k)]
        z = [truth[0] + truth[2] + rng.gauss(0.0, 0.3), truth[1] + rng.gauss(0.0, 0.1),
             truth[0] + rng.gauss(0.0, 1.0)]
        if k in (12, 47):
            z[0] += 6.0   # outliers
        if k % 11 == 3:
            z[1] = NAN
        step = {"u": list(u), "z": z}
        if k % 17 == 8:
            step["u"][0] = NAN
        else:
            truth = [truth[0] + dt * truth[1] + 0.5 * dt * dt * u[0], truth[1] + dt * u[0],
                     truth[2] + u[1]]
        inputs.append(step)
    cases.append(kalman_case(
        "3 states, 2 controls, 3 measurements, gated", 3, 2, 3,
        {"transition": [1.0, dt, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
         "control": [0.5 * dt * dt, 0.0, dt, 0.0, 0.0, 1.0],
         "observation": [1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0],
         "process_variance": [1e-4, 1e-3, 1e-6], "measurement_variance": [0.09, 0.01, 1.0],
         "initial_state": [0.5, 0.0, 0.0], "initial_variance": [4.0, 1.0, 0.25],
         "gate": 11.34}, inputs, expect_rejected=2))

    # 3: a random walk with a control, scalar everything, gated χ²₁ 99 %
    rng = random.Random(29)
    truth_value, inputs = 1.0, []
    for k in range(60):
        u = [rng.uniform(-0.2, 0.2)]
        z = [truth_value + rng.gauss(0.0, 0.5)]
        if k == 30:
            z = [truth_value + 9.0]
        inputs.append({"u": u, "z": z})
        truth_value += 2.0 * u[0] + rng.gauss(0.0, 0.05)
    cases.append(kalman_case(
        "scalar random walk with control, gated", 1, 1, 1,
        {"transition": [1.0], "control": [2.0], "observation": [1.0],
         "process_variance": [0.0025], "measurement_variance": [0.25], "initial_state": [0.0],
         "initial_variance": [10.0], "gate": 6.63}, inputs, expect_rejected=1))

    # 4: planar constant velocity (4 states), position measured, no control
    rng = random.Random(31)
    dt, truth4, inputs = 0.5, [0.0, 0.0, 1.0, -0.5], []
    for k in range(60):
        truth4 = [truth4[0] + dt * truth4[2], truth4[1] + dt * truth4[3], truth4[2], truth4[3]]
        z = [truth4[0] + rng.gauss(0.0, 0.4), truth4[1] + rng.gauss(0.0, 0.4)]
        if k % 8 == 7:
            z[0] = NAN
        inputs.append({"u": [0.0], "z": z})
    cases.append(kalman_case(
        "planar constant velocity, 4 states", 4, 1, 2,
        {"transition": [1.0, 0.0, dt, 0.0, 0.0, 1.0, 0.0, dt, 0.0, 0.0, 1.0, 0.0,
                        0.0, 0.0, 0.0, 1.0],
         "control": [0.0, 0.0, 0.0, 0.0], "observation": [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
         "process_variance": [1e-4, 1e-4, 1e-3, 1e-3], "measurement_variance": [0.16, 0.16],
         "initial_state": [0.0, 0.0, 0.0, 0.0], "initial_variance": [1.0, 1.0, 4.0, 4.0]},
        inputs))
    return cases


# ---------------------------------------------------------------- corridor_filter
CORRIDOR_DEFAULTS = {"measurement_variance": 1.0, "hidden_variance": 10.0,
                     "position_process_variance": 1e-5, "speed_process_variance": 1e-5,
                     "initial_position": 0.0, "initial_speed": 0.0,
                     "initial_position_variance": 1.0, "initial_speed_variance": 1.0,
                     "gate": INF}

# The catalogue's table (skills-ch2-4.md, L17): k, p**, s**, P_pp with P₀ = I.
CORRIDOR_TABLE = [(1, 0.25, 0.0, 0.5), (2, 0.700001, 0.299999, 0.600002),
                  (10, 5.028985, 0.515161, 0.327462), (20, 10.029293, 0.505315, 0.180011),
                  (49, 24.513628, 0.500817, 0.087429), (50, 25.009621, 0.500626, 0.093772),
                  (75, 33.335371, 0.393873, 0.310443), (99, 32.129655, 0.184994, 0.418653),
                  (100, 37.707075, 0.310484, 0.304909), (120, 59.540987, 0.596914, 0.080056),
                  (200, 100.014399, 0.496062, 0.076520)]


def corridor_case(name: str, params: dict, dt: float, inputs: list[dict],
                  expect_rejected: int = 0) -> dict:
    p = {**CORRIDOR_DEFAULTS, **params}
    a = [[1.0, dt], [0.0, 1.0]]
    h = [[1.0, 0.0]]
    q = diagonal([p["position_process_variance"], p["speed_process_variance"]])
    x = [p["initial_position"], p["initial_speed"]]
    cov = diagonal([p["initial_position_variance"], p["initial_speed_variance"]])
    steps, rejected = [], 0
    for step in inputs:
        if math.isfinite(step["position"]):
            r = p["measurement_variance"] if step["visible"] >= 0.5 else p["hidden_variance"]
            x, cov, _, accepted = correct(x, cov, h, [step["position"] - x[0]], [[r]], p["gate"])
            rejected += not accepted
        s = sigmas(cov)
        steps.append({"inputs": dict(step), "outputs": {
            "position": x[0], "speed": x[1], "sigma_position": s[0], "sigma_speed": s[1]}})
        x = [x[0] + dt * x[1], x[1]]
        cov = add(mul(mul(a, cov), transpose(a)), q)
    assert rejected == expect_rejected, (name, rejected)
    return {"name": name, "params": params, "dt": dt, "steps": steps}


def corridor_cases() -> list[dict]:
    cases = []
    inputs, last = [], 0.0
    for k in range(1, 201):
        true, hidden = corridor_truth(k)
        if not hidden:
            last = true
        inputs.append({"position": last, "visible": 0.0 if hidden else 1.0})
    book = corridor_case("book: 200 measurements, camera gap 25-50 m", {}, 1.0, inputs)
    for k, position, speed, variance in CORRIDOR_TABLE:   # the catalogue's [C] numbers
        out = book["steps"][k - 1]["outputs"]
        assert abs(out["position"] - position) < 2e-6, (k, out)
        assert abs(out["speed"] - speed) < 2e-6, (k, out)
        assert abs(out["sigma_position"] ** 2 - variance) < 2e-6, (k, out)
    cases.append(book)

    rng = random.Random(38)
    inputs, true, speed = [], 2.0, 0.8
    for k in range(70):
        true += 0.5 * speed
        step = {"position": true + rng.gauss(0.0, 0.3), "visible": 1.0}
        if k % 9 == 4:
            step["position"] = NAN                     # no camera image
        if 30 <= k < 38:
            step["visible"] = 0.0 if k % 2 else NAN    # gap: hidden, NaN counts as hidden
        if k in (20, 55):
            step["position"] = true + 8.0              # reflections, gated out
        inputs.append(step)
    cases.append(corridor_case(
        "P0 = 100, dt = 0.5 s, missing images, outliers gated",
        {"initial_position_variance": 100.0, "initial_speed_variance": 100.0,
         "measurement_variance": 0.16, "hidden_variance": 4.0, "initial_position": 1.0,
         "speed_process_variance": 1e-4, "gate": 6.63}, 0.5, inputs, expect_rejected=2))
    return cases


def main() -> None:
    write("localization.odometry",
          "Tick odometry from the book's §4.1 formulas: wheel arcs s_i = 2πr·Δn_i/n₀ (4.1, "
          "4.2 corrected to R − d/2), s = (s₁ + s₂)/2 (4.4), Δθ = (s₁ − s₂)/d with d the full "
          "track (4.3), pose moved along the exact arc: chord 2R·sin(Δθ/2), R = s/Δθ, along "
          "θ + Δθ/2; the first reading sets the reference. Case 1 is the catalogue vector "
          "(L1: 17.578125°, 0.690291355 m). Plain Python floats, "
          "tests/vectors/make_filter_skill_vectors.py.", odometry_cases())
    write("localization.dead_reckoning",
          "Trapezoid dead reckoning (book §4.1, eqs. 4.5–4.7): heading first, "
          "ψ_i = ψ_{i−1} + (ω_{i−1} + ω_i)Δt/2, then x and y with the headings at both ends; "
          "the first sample only stores v_0, ω_0. Plain Python floats, "
          "tests/vectors/make_filter_skill_vectors.py.", dead_reckoning_cases())
    write("localization.ekf",
          "Pose EKF from the formulas: prediction x += vΔt·cos(θ + ωΔt/2), y likewise, θ += ωΔt, "
          "P = FPFᵀ + VMVᵀ + Q with F = ∂f/∂(x, y, θ), V = ∂f/∂(v, ω), M = diag(σ_v², σ_ω²), "
          "Q = diag(σ_p², σ_p², σ_θ²); then heading (h = θ), position (h = (x, y), σ = "
          "fix_sigma when positive and finite, else position_sigma; with considered_heading "
          "1 θ a considered state: the Schmidt formulas K_a = P_aa S⁻¹, P_aa −= K_a P_aa, "
          "P_aθ = (I − K_a) P_aθ, θ and P_θθ unchanged; case 2 the full update) and "
          "landmark (h = (ρ, atan2(Δy, Δx) − θ)) fixes with K = PHᵀS⁻¹ and the Joseph update, "
          "each applied when all its inputs are finite and νᵀS⁻¹ν ≤ gate; innovations and θ "
          "wrapped into (−π, π]. First cycle: the start pose with diagonal P, no prediction; "
          "NaN outputs while the start pose is not finite; a non-finite v or ω holds. Inputs "
          "simulated with a seeded generator (true drive plus Gaussian noise, outliers "
          "injected). Plain Python floats on nested lists, independent inverse and wrap, "
          "tests/vectors/make_filter_skill_vectors.py; agreement to rounding (1e-12).",
          ekf_cases())
    write("localization.kalman",
          "Linear Kalman filter from the formulas (book §4.7, 4.63–4.68, gain equations of "
          "L17): per cycle the correction K = PHᵀ(HPHᵀ + R)⁻¹, x += K(z − Hx), Joseph update, "
          "when z is finite and νᵀS⁻¹ν ≤ gate; the outputs (x, √diag P); then x = Ax + Bu, "
          "P = APAᵀ + Q when u is finite. Inverses by adjugate (3 × 3 included). Case 1 is the "
          "book's corridor with the camera gap as missing measurements. Plain Python floats, "
          "tests/vectors/make_filter_skill_vectors.py.", kalman_cases())
    write("localization.corridor_filter",
          "The book's corridor robot (§4.7, 4.72–4.76): A = [[1, Δt], [0, 1]] with the "
          "module's dt, H = [1 0], Q = diag(10⁻⁵, 10⁻⁵), R = 1 visible, 10 in the camera gap "
          "(25 m ≤ p < 50 m, the cameras repeat the last position), x₀ = 0, P₀ = I; update "
          "then predict, outputs the posterior. Case 1 reproduces the catalogue's table of "
          "skills-ch2-4.md L17 to its six printed digits (checked by the script). Plain Python "
          "floats, tests/vectors/make_filter_skill_vectors.py.", corridor_cases())


if __name__ == "__main__":
    main()
