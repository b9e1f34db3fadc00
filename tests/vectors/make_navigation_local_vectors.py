"""Generate the shared vectors of local navigation in `tests/vectors/navigation/local_*.json`.

One file per computation. This script imports nothing from `ib2c`, and every expected value
takes another route than the library does:

- turn profile (7.18–7.21): T and ω₀ solved from (7.19) and Δφ = ∫ω dt by Newton's method
  on T; the heading by composite Simpson integration of ω (the library: closed forms);
- S-curve: two arcs composed as complex rotations about their centres (the library: the
  closed forms d = 2r(1 − cos φ₀) …); the inverse by bisection;
- curvature-steady turns (7.23–7.29): the coefficients solved anew from the boundary
  conditions (a linear system for the quartic), the leg length as a hypotenuse, the half
  length by Simpson's rule (the library: the printed results, numeric quadrature);
- path tracker: the error law z_e'' + Q1 z_e' + Q0 z_e = 0 solved with a matrix exponential,
  checked against the library tracker driving a unicycle in a small-step simulation;
- polar histogram: candidates found by sliding a window of the valley width over the
  sectors (the library walks the runs of free sectors);
- elastic band: forces and one band update with plain Python loops over bubbles and cells;
- river foot points: the projection onto the segment with a dot product (the library: 7.1);
- vehicle corners: complex multiplication by e^{iφ} (the library: a rotation matrix);
- detour point: tangent points on the circle and the crossing of the two tangent lines from
  a 2×2 linear solve (the library: tangent angles and a ray crossing);
- generalized cones: the shores' crossing from a 2×2 linear solve.

Tolerances: 1e-9 for closed forms and geometry, 1e-6 for integrals, 2e-3 m for the
closed-loop tracker.

Run: `.venv/bin/python tests/vectors/make_navigation_local_vectors.py` (`--check` only compares).
"""

from __future__ import annotations

import cmath
import json
import math
import sys
from pathlib import Path

import numpy as np
from freshness import write_or_check  # beside this script
from scipy.linalg import expm
from vector_json import plain  # beside this script

HERE = Path(__file__).resolve().parent / "navigation"


def _simpson(f, a, b, n=2000):
    h = (b - a) / n
    total = f(a) + f(b)
    for k in range(1, n):
        total += (4 if k % 2 else 2) * f(a + k * h)
    return total * h / 3


# --------------------------------------------------------------- turn profile (C18)
def turn_profile() -> dict:
    cases = []
    for angle, limit in ((math.pi / 2, math.radians(90)), (-1.0, 2.0), (0.2, 0.5), (3.0, 4.0)):
        # Newton on T: g(T) = |Δφ|·2π/T² − limit
        duration = 1.0
        for _ in range(100):
            g = abs(angle) * 2 * math.pi / duration ** 2 - limit
            dg = -2 * abs(angle) * 2 * math.pi / duration ** 3
            duration -= g / dg
        amplitude = angle / duration
        times = [0.0, 0.17 * duration, 0.5 * duration, 0.81 * duration, duration]

        def rate(t, amplitude=amplitude, duration=duration):
            return amplitude * (1 - math.cos(2 * math.pi * t / duration))

        cases.append({
            "angle": angle, "limit": limit, "duration": duration, "amplitude": amplitude,
            "times": times,
            "rates": [rate(t) for t in times],
            "accelerations": [(rate(t + 1e-7) - rate(t - 1e-7)) / 2e-7 for t in times[1:-1]],
            "headings": [_simpson(rate, 0.0, t) if t > 0 else 0.0 for t in times],
        })
    return {"name": "local_turn_profile",
            "source": "make_navigation_local_vectors.py: Newton on (7.21), Simpson on ω(t)",
            "cases": cases}


# ------------------------------------------------------------------ S-curve (C19.2)
def _arc(position: complex, heading: float, radius: float, turn: float):
    """Drive an arc of signed turn angle; left turns for turn > 0."""
    side = 1 if turn > 0 else -1
    centre = position + radius * cmath.exp(1j * (heading + side * math.pi / 2))
    end = centre + (position - centre) * cmath.exp(1j * turn)
    return end, heading + turn


def s_curve() -> dict:
    cases = []
    for radius, inclination in ((1.0, math.radians(30)), (0.7, 1.1), (2.0, 0.2)):
        end, heading = _arc(0j, 0.0, radius, inclination)
        end, heading = _arc(end, heading, radius, -inclination)
        cases.append({"radius": radius, "inclination": inclination, "offset": end.imag,
                      "advance": end.real, "length": 2 * radius * inclination})
    inverse = []
    for radius, offset in ((1.0, 0.5), (0.8, 1.9), (1.5, 0.05)):
        low, high = 0.0, math.pi
        for _ in range(200):
            middle = 0.5 * (low + high)
            shifted = _arc(_arc(0j, 0.0, radius, middle)[0], middle, radius, -middle)[0].imag
            low, high = (middle, high) if shifted < offset else (low, middle)
        inverse.append({"radius": radius, "offset": offset, "inclination": 0.5 * (low + high)})
    return {"name": "local_s_curve",
            "source": "make_navigation_local_vectors.py: two arcs as complex rotations; "
                      "bisection for the inverse",
            "cases": cases, "inverse": inverse}


# ------------------------------------------------------ curvature-steady turns (C19.4)
def curvature_turns() -> dict:
    cases = []
    for radius, alpha in ((1.0, math.radians(45)), (1.3, math.radians(25)), (2.5, 0.9)):
        t = math.tan(alpha)
        # quartic y = a x⁴ + c x² + e: y''(0) = −1/R, y'(x0) = −tan α, y''(x0) = 0, y(x0) = 0
        c = -1 / (2 * radius)
        # from y''(x0) = 12 a x0² + 2c = 0 and y'(x0) = 4 a x0³ + 2 c x0 = −t:
        # 4 a x0³ = −2c x0/3 → (2c/3 − 2c)·x0 = −t → x0 = 3t/(−4c)
        x0 = 3 * t / (-4 * c)
        a, e = np.linalg.solve([[12 * x0 ** 2, 0.0], [x0 ** 4, 1.0]], [-2 * c, -c * x0 ** 2])
        quartic_half = _simpson(
            lambda x, a=a, c=c: math.sqrt(1 + (4 * a * x ** 3 + 2 * c * x) ** 2), -x0, 0.0)
        # cosine y = A cos(kx), k = π/(2 x0): A k² = 1/R and A k = tan α
        k = 1 / (radius * t)
        cosine_x0 = math.pi / (2 * k)
        amplitude = t / k
        cosine_half = _simpson(lambda x, amplitude=amplitude, k=k: math.sqrt(
            1 + (amplitude * k * math.sin(k * x)) ** 2), -cosine_x0, 0.0)
        cases.append({
            "radius": radius, "half_angle": alpha,
            "quartic": {"half_width": x0, "amplitude": e, "quartic": a,
                        "clearance": x0 * t - e, "leg_length": math.hypot(x0, x0 * t),
                        "half_length": quartic_half},
            "cosine": {"half_width": cosine_x0, "amplitude": amplitude,
                       "clearance": cosine_x0 * t - amplitude,
                       "leg_length": math.hypot(cosine_x0, cosine_x0 * t),
                       "half_length": cosine_half},
        })
    return {"name": "local_curvature_turn",
            "source": "make_navigation_local_vectors.py: boundary conditions solved, Simpson",
            "cases": cases}


# ------------------------------------------------------------------ path tracker (C20)
def path_tracker() -> dict:
    cases = []
    for q0, q1, error, rate, duration in (((1.0, 1.0), (2.0, 2.0), (0.0, -0.3), (0.0, 0.0), 2.0),
                                          ((0.8, 0.5), (1.6, 1.2), (0.0, -0.2), (0.0, 0.0), 3.0),
                                          ((0.5, 0.9), (1.0, 1.5), (0.0, 0.25), (0.0, 0.1), 2.5)):
        final = []
        for axis in (0, 1):
            system = np.array([[0.0, 1.0], [-q0[axis], -q1[axis]]])
            final.append((expm(system * duration) @ np.array([error[axis], rate[axis]])).tolist())
        cases.append({"q0": q0, "q1": q1, "speed": 0.5, "error": error, "error_rate": rate,
                      "duration": duration, "final_error": [final[0][0], final[1][0]],
                      "final_error_rate": [final[0][1], final[1][1]]})
    return {"name": "local_path_tracker",
            "source": "make_navigation_local_vectors.py: expm of the error law (7.40–7.42) on "
                      "a straight reference x_r = 0.5 t, y_r = 0",
            "cases": cases}


# -------------------------------------------------------------- polar histogram (C18)
def polar_histogram() -> dict:
    rng = np.random.default_rng(718)
    cases = []
    for count, min_width in ((12, 1), (18, 3), (24, 4), (36, 5), (9, 2)):
        start, width = -math.pi / 2, math.pi / count
        density = np.where(rng.random(count) < 0.35, rng.uniform(0.1, 1.0, count), 0.0)
        for goal in rng.uniform(-math.pi, math.pi, 3):
            margin = (min_width - 1) // 2
            candidates = set()
            for j in range(count - min_width + 1):
                if np.all(density[j:j + min_width] == 0.0):
                    candidates.update(range(j + margin, j + min_width - margin))
            best, best_distance = -1, math.inf
            for i in sorted(candidates):
                centre = start + (i + 0.5) * width
                distance = abs(math.remainder(centre - goal, 2 * math.pi))
                if distance < best_distance - 1e-15:
                    best, best_distance = i, distance
            cases.append({"start": start, "width": width, "count": count,
                          "min_width": min_width, "density": density.tolist(), "goal": goal,
                          "index": best})
    return {"name": "local_polar_histogram",
            "source": "make_navigation_local_vectors.py: sliding windows of the valley width",
            "cases": cases}


# ---------------------------------------------------------------- elastic band (C9)
def elastic_band() -> dict:
    rng = np.random.default_rng(709)
    cases = []
    p = {"shortest": 2.0, "longest": 8.0, "masking": 0.3, "radius_limit": 1.6,
         "internal_gain": 0.01, "external_gain": 10.0, "epsilon": 0.05, "step_limit": 0.5}
    for _ in range(4):
        centres = [[0.4 * i, float(rng.uniform(-0.1, 0.1))] for i in range(8)]
        obstacles = rng.uniform([0.0, -1.2], [3.0, 1.2], (25, 2)).tolist()
        moved = [list(c) for c in centres]
        radii = []
        lengths = [0.0]  # arc positions at the start of the cycle
        for i in range(1, len(centres)):
            lengths.append(lengths[-1] + math.dist(centres[i - 1], centres[i]))
        for i in range(len(moved)):
            length = lengths[i]
            fraction = min(1.0, max(0.0, (length - p["shortest"]) / (p["longest"] - p["shortest"])))
            masking = p["masking"] * fraction
            best, radius = None, math.inf
            for o in obstacles:
                d = math.dist(moved[i], o)
                if d > masking and d < radius:
                    best, radius = o, d
            radii.append(radius)
            if i in (0, len(moved) - 1):
                continue
            step = [0.0, 0.0]
            for j in (i - 1, i + 1):
                d = math.dist(moved[i], moved[j])
                if d > p["epsilon"]:
                    for axis in (0, 1):
                        step[axis] += p["internal_gain"] * (moved[j][axis] - moved[i][axis]) / d
            if best is not None and p["epsilon"] < radius < p["radius_limit"]:
                for axis in (0, 1):
                    step[axis] += (p["external_gain"] * (p["radius_limit"] - radius) / radius
                                   * (moved[i][axis] - best[axis]))
            agility = 1.0 if radius > p["radius_limit"] else radius / p["radius_limit"]
            step = [agility * s for s in step]
            size = math.hypot(*step)
            if size > p["step_limit"] * radius:
                step = [s * p["step_limit"] * radius / size for s in step]
            moved[i] = [moved[i][0] + step[0], moved[i][1] + step[1]]
        cases.append({"parameters": p, "centres": centres, "obstacles": obstacles,
                      "moved": moved, "radii": radii})
    return {"name": "local_elastic_band",
            "source": "make_navigation_local_vectors.py: one pass of Algorithm 7.6, plain loops; "
                      "bubbles move in order, each seeing its moved predecessor",
            "cases": cases}


# ---------------------------------------------------------------- river foot points (C7)
def river_feet() -> dict:
    rng = np.random.default_rng(701)
    cases = []
    for _ in range(8):
        point, first, second = rng.uniform(-3, 3, (3, 2))
        direction = second - first
        t = float((point - first) @ direction / (direction @ direction))
        foot = first + t * direction
        cases.append({"point": point.tolist(), "first": first.tolist(),
                      "second": second.tolist(), "foot": foot.tolist(),
                      "within": bool(0.0 <= t <= 1.0)})
    return {"name": "local_river_feet",
            "source": "make_navigation_local_vectors.py: projection with a dot product",
            "cases": cases}


# -------------------------------------------------------- rectangular vehicle (C19.5)
def vehicle_corners() -> dict:
    rng = np.random.default_rng(1952)
    cases = [{"pose": [1.0, 2.0, math.radians(30)], "length": 1.0, "width": 0.6,
              "rear_offset": 0.2}]
    for _ in range(4):
        cases.append({"pose": rng.uniform([-3, -3, -math.pi], [3, 3, math.pi]).tolist(),
                      "length": float(rng.uniform(0.5, 4)), "width": float(rng.uniform(0.3, 2)),
                      "rear_offset": float(rng.uniform(0, 0.5))})
    for case in cases:
        x, y, heading = case["pose"]
        front, rear = case["length"] - case["rear_offset"], -case["rear_offset"]
        half = 0.5 * case["width"]
        turn = cmath.exp(1j * heading)
        world = [complex(x, y) + complex(cx, cy) * turn
                 for cx, cy in ((front, half), (front, -half), (rear, -half), (rear, half))]
        case["corners"] = [[w.real, w.imag] for w in world]
    assert np.allclose(cases[0]["corners"], [[1.5428, 2.6598], [1.8428, 2.1402],
                                             [0.9768, 1.6402], [0.6768, 2.1598]], atol=1e-4)
    return {"name": "local_vehicle_corners",
            "source": "make_navigation_local_vectors.py: complex multiplication; the first case "
                      "is the catalogue's (C19.5)",
            "cases": cases}


# --------------------------------------------------------------- detour point (C4)
def detour_points() -> dict:
    cases = []
    for start, end, centre, radius, side in (((0, 0), (4, 0), (2, 0), 1.0, 1.0),
                                             ((0, 0), (6, 1), (3, 1.2), 0.8, 1.0),
                                             ((1, -1), (5, 3), (3.5, 0.5), 0.6, -1.0),
                                             ((-2, 0), (3, -1), (0.5, -0.2), 0.5, -1.0)):
        s, e, c = (np.array(v, dtype=float) for v in (start, end, centre))
        lines = []
        for origin, sign in ((s, side), (e, -side)):
            offset = c - origin
            distance = float(np.hypot(*offset))
            # tangent point T with |CT| = r and CT ⟂ OT; sign picks the rotation of OT from OC
            beta = math.asin(radius / distance)
            angle = math.atan2(offset[1], offset[0]) + sign * beta
            touch = origin + math.sqrt(distance ** 2 - radius ** 2) * np.array(
                [math.cos(angle), math.sin(angle)])
            lines.append((origin, touch - origin))
        (o1, d1), (o2, d2) = lines
        t = np.linalg.solve(np.column_stack([d1, -d2]), o2 - o1)
        point = o1 + t[0] * d1
        cases.append({"start": list(start), "end": list(end), "centre": list(centre),
                      "radius": radius, "side": side, "point": point.tolist()})
    return {"name": "local_detour_point",
            "source": "make_navigation_local_vectors.py: tangent points, 2×2 linear solve",
            "cases": cases}


# ------------------------------------------------------------- generalized cones (C10)
def cone_intersections() -> dict:
    rng = np.random.default_rng(710)
    cases = []
    for _ in range(6):
        p1, p2 = rng.uniform(-2, 2, (2, 2))
        a1, a2 = rng.uniform(-math.pi, math.pi, 2)
        u = np.array([math.cos(a1), math.sin(a1)])
        w = np.array([math.cos(a2), math.sin(a2)])
        t = np.linalg.solve(np.column_stack([u, -w]), p2 - p1)
        cases.append({"first": p1.tolist(), "first_angle": a1, "second": p2.tolist(),
                      "second_angle": a2, "crossing": (p1 + t[0] * u).tolist()})
    return {"name": "local_cone_intersection",
            "source": "make_navigation_local_vectors.py: 2×2 linear solve of the shore lines",
            "cases": cases}


def render() -> dict[str, str]:
    """File name → text of every vector file this script writes."""
    files = {}
    for build in (turn_profile, s_curve, curvature_turns, path_tracker, polar_histogram,
                  elastic_band, river_feet, vehicle_corners, detour_points, cone_intersections):
        data = build()
        files[f"{data['name']}.json"] = json.dumps(plain(data), indent=1) + "\n"
    return files


def main(argv: list[str]) -> int:
    return write_or_check({HERE / name: text for name, text in render().items()}, argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
