"""Generate the shared test vectors for localization and behaviour skills.

The numbers come from the book's formulas (corrected where the errata say so), hand
geometry and plain numpy matrix algebra. This script deliberately imports nothing from
`ib2c`, so the vectors are an independent check on the library.

Run: `.venv/bin/python tests/vectors/make_localization_vectors.py`
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


# ---------------------------------------------------------------- behaviour skills
def _clip(x: float, lo: float, hi: float) -> float:
    return float(np.clip(x, lo, hi))


def _wrap(angle: float) -> float:
    """(−π, π] by the arctangent of the unit vector (a different route than the library)."""
    w = math.atan2(math.sin(angle), math.cos(angle))
    return math.pi if w <= -math.pi + 1e-15 else w


def _ramp(x: float, x0: float, x1: float) -> float:
    if x0 == x1:
        return 0.0 if x < x0 else 1.0
    return _clip((x - x0) / (x1 - x0), 0.0, 1.0)


def behaviour_cases() -> list[dict]:
    cases = []

    def add(skill, params, inputs, iota, outputs, rating):
        cases.append({"skill": skill, "params": params, "inputs": inputs, "iota": iota,
                      "outputs": outputs, "rating": rating, "activity": iota * rating})

    # turn to object, book eqs. 8.7-8.10, with omega = omega_max * rot
    p = {"beta_max": 0.8, "omega_max": 1.2}
    for beta, iota in [(0.0, 1.0), (0.4, 0.5), (-0.2, 1.0), (1.5, 0.7), (-3.0, 1.0),
                       (2 * math.pi + 0.1, 1.0), (0.8, 0.3)]:
        b = _wrap(beta)
        rot = -1.0 if b < -p["beta_max"] else (1.0 if b > p["beta_max"] else b / p["beta_max"])
        h = abs(b) / p["beta_max"] if abs(b) <= p["beta_max"] else 1.0
        add("behaviour.turn_to_bearing", p, [beta], iota, [p["omega_max"] * rot], h)

    p = {"d_stop": 0.3, "d_slow": 1.0}
    for d, iota in [(2.0, 1.0), (1.0, 1.0), (0.65, 0.8), (0.3, 1.0), (0.0, 0.5), (0.475, 1.0)]:
        r = 0.0 if d >= 1.0 else (1.0 if d <= 0.3 else (1.0 - d) / 0.7)
        add("behaviour.stop_at_distance", p, [d], iota, [0.0], r)

    p = {"d_target": 0.5, "side": 1.0, "k_distance": 2.0, "k_angle": 1.5, "omega_max": 1.0,
         "distance_tolerance": 0.2, "angle_tolerance": 0.5}
    for side in (1.0, -1.0):
        q = dict(p, side=side)
        for d, psi, iota in [(0.5, 0.0, 1.0), (0.6, 0.0, 1.0), (0.4, 0.1, 0.5),
                             (2.0, 0.0, 1.0), (0.5, math.pi - 0.2, 1.0), (0.55, -0.1, 0.9)]:
            psi_line = psi - math.pi * round(psi / math.pi)
            omega = _clip(side * 2.0 * (d - 0.5) + 1.5 * psi_line, -1.0, 1.0)
            r = min(1.0, max(abs(d - 0.5) / 0.2, abs(psi_line) / 0.5))
            add("behaviour.keep_wall_distance", q, [d, psi], iota, [omega], r)

    p = {"stop_distance": 0.3, "margin": 0.1}
    for ds, iota in [([2.0, 1.0, 3.0], 1.0), ([2.0, 0.25, 3.0], 1.0), ([0.35, 1.0, 3.0], 0.6),
                     ([5.0, 5.0, 0.4], 1.0), ([5.0, 5.0, 0.3], 1.0), ([math.inf] * 3, 1.0)]:
        m = min(ds)
        r = 1.0 if m <= 0.3 else (0.0 if m >= 0.4 else (0.4 - m) / 0.1)
        add("behaviour.emergency_stop", p, ds, iota, [0.0], r)
    return cases


# ---------------------------------------------------------------- localization
def corridor(p0: float) -> list[dict]:
    """The book's corridor run (4.72–4.76), update then predict, textbook gain formulas."""
    a = np.array([[1.0, 1.0], [0.0, 1.0]])
    h = np.array([[1.0, 0.0]])
    q = np.eye(2) * 1e-5
    x = np.zeros((2, 1))
    p = np.eye(2) * p0
    last = 0.0
    rows = []
    for k in range(1, 201):
        true = 0.5 * k
        hidden = 25.0 <= true < 50.0
        if not hidden:
            last = true
        r = np.array([[10.0 if hidden else 1.0]])
        gain = p @ h.T @ np.linalg.inv(h @ p @ h.T + r)
        x = x + gain @ (np.array([[last]]) - h @ x)
        p = (np.eye(2) - gain @ h) @ p
        rows.append({"k": k, "y": last, "hidden": hidden, "position": x[0, 0],
                     "speed": x[1, 0], "position_variance": p[0, 0]})
        x = a @ x
        p = a @ p @ a.T + q
    return rows


def three_bearing_cases() -> list[dict]:
    cases = []
    marks = [[0.0, 5.0], [5.0, 5.0], [5.0, 0.0]]
    for x, y, heading in [(1.0, 1.0, 0.3), (2.0, 1.5, -2.0), (0.5, 2.5, 3.0), (3.0, 3.0, 1.0)]:
        bearings = [math.atan2(my - y, mx - x) - heading for mx, my in marks]
        cases.append({"landmarks": marks, "bearings": bearings, "pose": [x, y, heading]})
    marks = [[10.0, 0.0], [-3.0, 7.0], [-4.0, -6.0]]
    for x, y, heading in [(0.0, 0.0, 0.0), (1.0, -2.0, 2.5), (-1.0, 1.0, -0.7)]:
        bearings = [math.atan2(my - y, mx - x) - heading for mx, my in marks]
        cases.append({"landmarks": marks, "bearings": bearings, "pose": [x, y, heading]})
    return cases


def two_range_cases() -> list[dict]:
    cases = []
    for p1, p2, point in [([0, 0], [4, 0], [3, 4]), ([1, 1], [6, 2], [2, -3]),
                          ([-2, 5], [3, -1], [0, 0]), ([0, 0], [10, 0], [7, 1])]:
        p1, p2, point = (np.array(v, dtype=float) for v in (p1, p2, point))
        e = (p2 - p1) / np.linalg.norm(p2 - p1)
        d = point - p1
        side = 1.0 if e[0] * d[1] - e[1] * d[0] > 0 else -1.0
        cases.append({"first": p1, "second": p2, "range_1": np.linalg.norm(point - p1),
                      "range_2": np.linalg.norm(point - p2), "side": side, "position": point})
    return cases


def ekf_run() -> dict:
    """A few EKF steps with the textbook EKF equations in plain numpy (no Joseph form)."""
    sv, sw = 0.1, 0.05
    x = np.array([0.5, -0.2, 0.1])
    p = np.diag([0.04, 0.04, 0.01])
    steps = []
    ops = [("predict", 0.5, 0.2, 0.1), ("predict", 0.5, 0.2, 0.1),
           ("landmark", 4.0, 2.0, 3.9, 0.45, 0.1, 0.02),
           ("predict", 0.8, -0.3, 0.2), ("position", 0.7, -0.1, 0.09, 0.01, 0.16),
           ("landmark", -1.0, 3.0, 3.6, 1.9, 0.2, 0.05), ("predict", 0.0, 1.0, 0.5),
           ("landmark", 0.5, -4.0, 3.8, -1.2, 0.1, 0.03)]
    for op in ops:
        if op[0] == "predict":
            _, v, w, dt = op
            m = x[2] + 0.5 * w * dt
            f = np.array([[1, 0, -v * dt * math.sin(m)], [0, 1, v * dt * math.cos(m)], [0, 0, 1]])
            jv = np.array([[dt * math.cos(m), -0.5 * v * dt * dt * math.sin(m)],
                           [dt * math.sin(m), 0.5 * v * dt * dt * math.cos(m)], [0, dt]])
            x = x + np.array([v * dt * math.cos(m), v * dt * math.sin(m), w * dt])
            p = f @ p @ f.T + jv @ np.diag([sv ** 2, sw ** 2]) @ jv.T
        else:
            if op[0] == "landmark":
                _, lx, ly, rng, brg, sr, sb = op
                dx, dy = lx - x[0], ly - x[1]
                q = dx * dx + dy * dy
                hm = np.array([[-dx / math.sqrt(q), -dy / math.sqrt(q), 0],
                               [dy / q, -dx / q, -1]])
                nu = np.array([rng - math.sqrt(q), brg - (math.atan2(dy, dx) - x[2])])
                nu[1] = math.atan2(math.sin(nu[1]), math.cos(nu[1]))
                r = np.diag([sr ** 2, sb ** 2])
            else:
                _, px, py, cxx, cxy, cyy = op
                hm = np.array([[1.0, 0, 0], [0, 1.0, 0]])
                nu = np.array([px - x[0], py - x[1]])
                r = np.array([[cxx, cxy], [cxy, cyy]])
            s = hm @ p @ hm.T + r
            k = p @ hm.T @ np.linalg.inv(s)
            x = x + k @ nu
            p = (np.eye(3) - k @ hm) @ p
        x[2] = math.atan2(math.sin(x[2]), math.cos(x[2]))
        steps.append({"op": list(op), "state": x.copy(), "covariance": p.copy()})
    return {"speed_sigma": sv, "turn_rate_sigma": sw, "state": [0.5, -0.2, 0.1],
            "covariance": np.diag([0.04, 0.04, 0.01]), "steps": steps}


def gps_case() -> dict:
    """Catalogue L16 vector: spherical Earth, receiver at 49.44°N 7.77°E, bias 3000 m."""
    earth = 6371000.0

    def ecef(lat, lon, radius):
        la, lo = math.radians(lat), math.radians(lon)
        return np.array([radius * math.cos(la) * math.cos(lo),
                         radius * math.cos(la) * math.sin(lo), radius * math.sin(la)])

    receiver = ecef(49.44, 7.77, earth)
    sats = np.array([ecef(la, lo, earth + 20200e3)
                     for la, lo in [(70, 0), (30, 40), (25, -30), (55, 60)]])
    d = np.linalg.norm(sats - receiver, axis=1) - 3000.0
    g = np.c_[-(sats - receiver) / np.linalg.norm(sats - receiver, axis=1)[:, None],
              -np.ones(4)]
    cof = np.linalg.inv(g.T @ g)
    return {"satellites": sats, "pseudoranges": d, "receiver": receiver, "clock_bias": 3000.0,
            "gdop": math.sqrt(np.trace(cof)), "pdop": math.sqrt(np.trace(cof[:3, :3])),
            "catalogue": {"receiver": [4104669.301065, 560080.382016, 4840210.831625],
                          "pseudoranges": [20740587.005643, 21367987.595035,
                                           21910070.961827, 21411126.268389],
                          "gdop": 12.595, "pdop": 10.125}}


def twin_laser_case() -> dict:
    """Beams ±a/2 about the rotation axis: sin(π·T_Zw/T) = a/(2d) at distance d."""
    a, period, d = 0.1, 0.2, 5.0
    twin = period / math.pi * math.asin(a / (2 * d))
    printed = a / (2 * math.sin(twin / period) * math.pi)  # 4.61 as printed
    return {"separation": a, "period": period, "distance": d, "twin_interval": twin,
            "printed_distance": printed}


def localization() -> dict:
    return {
        "corridor": corridor(1.0),
        "corridor_p0_100": corridor(100.0),
        "corridor_catalogue": [
            [1, 0.250000, 0.000000, 0.500000], [2, 0.700001, 0.299999, 0.600002],
            [10, 5.028985, 0.515161, 0.327462], [20, 10.029293, 0.505315, 0.180011],
            [49, 24.513628, 0.500817, 0.087429], [50, 25.009621, 0.500626, 0.093772],
            [75, 33.335371, 0.393873, 0.310443], [99, 32.129655, 0.184994, 0.418653],
            [100, 37.707075, 0.310484, 0.304909], [120, 59.540987, 0.596914, 0.080056],
            [200, 100.014399, 0.496062, 0.076520]],
        "three_bearings": three_bearing_cases(),
        "circumcircle": {"landmarks": [[0.0, 5.0], [5.0, 5.0], [5.0, 0.0]],
                         "position": [-0.981821, 1.886061]},
        "two_ranges": two_range_cases(),
        "twin_laser": twin_laser_case(),
        "edges": {"ranges": [2, 2, 2, 2, 1, 1, 1, 2, 2, 2], "threshold": 0.5,
                  "indices": [3, 4, 6, 7]},
        "split": [
            {"points": [[0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3]],
             "tolerance": 0.1, "pieces": [[0, 3], [3, 6]], "h_of_3": -2.121320},
            {"points": [[0, 0], [1, 0.05], [2, -0.04], [3, 0.02], [4, 1], [5, 2], [6, 3]],
             "tolerance": 0.1, "pieces": [[0, 3], [3, 6]]}],
        "regression": [
            {"points": [[0, 1], [1, 2], [2, 3], [3, 4]], "centroid": [1.5, 2.5], "degrees": 45.0},
            {"points": [[0, 0], [1, 0.1], [2, -0.1], [3, 0]], "centroid": [1.5, 0.0],
             "degrees": -1.149900},
            {"points": [[1, 0], [1, 1], [1, 2]], "centroid": [1.0, 1.0], "degrees": 90.0},
            {"points": [[0, 0], [1, 0.5], [2, 0.9], [3, 1.6], [4, 2.0]], "centroid": [2.0, 1.0],
             "degrees": 27.056578}],
        "gps": gps_case(),
        "ekf": ekf_run(),
    }


def _clean(obj):
    """JSON has no infinity: encode ±inf as the strings "inf"/"-inf"."""
    if isinstance(obj, float) and math.isinf(obj):
        return "inf" if obj > 0 else "-inf"
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (np.floating, np.bool_)):
        return obj.item()
    return obj


def main() -> None:
    (HERE / "localization.json").write_text(json.dumps(_clean(localization()), indent=1) + "\n")
    (HERE / "behaviours.json").write_text(
        json.dumps(_clean({"cases": behaviour_cases()}), indent=1) + "\n")


if __name__ == "__main__":
    main()
