"""Write the shared vectors of the scan skills from the formulas, independently of the library.

    .venv/bin/python tests/vectors/make_scan_skill_vectors.py

writes `tests/vectors/skills/sensing.<skill>.json` for scan_clearances, ring_clearances,
sector_clearance, safety_fence, wall_direction, box_feature, scan_edges and wall_line.

Nothing here imports ib2c. Scans are ray-cast against wall segments of small worlds; the beam
geometry is kept in degrees, so that sector membership is decided exactly on closed intervals
(a beam on a border belongs to both sectors); sums use math.fsum, the split of
split-and-merge is recursive, clusters and histograms are built in other ways than the
library's loops. The skills must agree within the default tolerance of 1e-12.

Definitions (book sections in brackets):
- beam i: direction φᵢ = mount_yaw + first + i·increment in the body frame, from the mount;
  end point p = mount + r·(cos φ, sin φ); NaN or negative: no measurement; +inf: no echo.
- clearance (readings of the simulator): max(|p| − extent(φ), 0), extent the body outline
  circle ∪ centred box along φ; sector value: min over measured beams, NaN when none.
- safety fence (§4.4.1, L8): point (ρ, ϑ) from the body origin in the cone of reach r₀ when
  |ϑ| ≤ arctan(b/(2r₀)); state 2 if ρ < r₀₁ in cone 1, else NaN if a cone has no
  measurement, else 1 if ρ < r₀₂ in cone 2, else 0.
- wall direction (§4.4.2, L9, 4.36–4.39, bin centres in 4.38), room heading (−Φ) mod 90°,
  box feature (L10) with projection bins ⌊v/Δ + ½⌋, edges (L11) with
  |r_{i−1} − 2rᵢ + r_{i+1}| > τ, split-and-merge (§5.1.1, Appendix A) with the corrected
  orthogonal regression γ = ½·atan2(2a, Σ(dx² − dy²)).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from scan_feature_cases import (  # beside this script
    make_box_feature,
    make_scan_edges,
    make_wall_direction,
    make_wall_line,
)
from scan_vector_helpers import (  # beside this script
    INF,
    NAN,
    body_directions,
    box_walls,
    cast,
    clear_of,
    laser_params,
    laser_scan,
    wrap_degrees,
)

OUT = Path(__file__).resolve().parent / "skills"
# --- clearances -----------------------------------------------------------------------------

NAMED = {
    "front": lambda b: -25.0 <= b <= 25.0,
    "front_left": lambda b: 25.0 <= b <= 70.0,
    "left": lambda b: 70.0 <= b <= 110.0,
    "front_right": lambda b: -70.0 <= b <= -25.0,
    "right": lambda b: -110.0 <= b <= -70.0,
    "rear": lambda b: b >= 135.0 or b <= -135.0,
    "nearest": lambda b: True,
}


def extent(direction, radius, half_length, half_width):
    """Distance from the origin to the outline of circle ∪ box along a direction [m]."""
    c, s = abs(math.cos(direction)), abs(math.sin(direction))
    hits = []
    if c > 1e-12:
        hits.append(half_length / c)
    if s > 1e-12:
        hits.append(half_width / s)
    return max(radius, min(hits))


def clearance(r, direction, mount_x, mount_y, body):
    if r == INF:
        return INF
    x = mount_x + r * math.cos(direction)
    y = mount_y + r * math.sin(direction)
    return max(math.hypot(x, y) - extent(direction, *body), 0.0)


def sector_minimum(ranges, degrees, mounts, body, member):
    values = [clearance(r, math.radians(d), mx, my, body)
              for r, d, (mx, my) in zip(ranges, degrees, mounts, strict=True)
              if r >= 0.0 and member(wrap_degrees(d))]
    return min(values) if values else NAN


def named_clearances(ranges, degrees, mounts, body):
    values = {name: sector_minimum(ranges, degrees, mounts, body, member)
              for name, member in NAMED.items()}
    values["sectors"] = list(values.values())
    return values


def custom_member(from_deg, to_deg):
    if to_deg - from_deg >= 360.0:
        return lambda b: True
    width = (to_deg - from_deg) % 360.0
    return lambda b: (b - from_deg) % 360.0 <= width


def body_params(radius=0.0, half_length=0.0, half_width=0.0):
    return {"body_radius": radius, "body_half_length": half_length,
            "body_half_width": half_width}


def scan_clearance_case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0),
                        body=(0.0, 0.0, 0.0)):
    beams = len(ranges_steps[0])
    degrees = body_directions(first_deg, increment_deg, mount[2], beams)
    mounts = [(mount[0], mount[1])] * beams
    return {"name": name,
            "params": {**laser_params(first_deg, increment_deg, mount), **body_params(*body)},
            "steps": [{"inputs": {"ranges": r}, "outputs": named_clearances(r, degrees, mounts,
                                                                            body)}
                      for r in ranges_steps]}


def make_scan_clearances():
    room = box_walls(-3.0, -2.0, 3.0, 2.0)
    corridor = [((-20.0, 0.8), (20.0, 0.8)), ((-20.0, -0.8), (20.0, -0.8))]
    corner = [((1.2, -5.0), (1.2, 0.9)), ((1.2, 0.9), (-5.0, 0.9))]
    ahead = [((1.5, -10.0), (1.5, 10.0))]
    clutter = room + box_walls(1.0, 0.3, 1.4, 0.7)
    cases = [
        scan_clearance_case("wall ahead, 19 beams every 10°, point body",
                            [laser_scan(ahead, (0, 0, 0), (0, 0, 0), -90, 10, 19, 8.0)], -90, 10),
        scan_clearance_case("corridor, 37 beams every 5°, round body",
                            [laser_scan(corridor, (0, 0.1, 0), (0.1, 0, 0), -90, 5, 37, 8.0)],
                            -90, 5, (0.1, 0.0, 0.0), (0.2, 0.0, 0.0)),
        scan_clearance_case("corner, 19 beams over 270°, box body, mount ahead",
                            [laser_scan(corner, (0, 0, 0), (0.15, 0.0, 0), -135, 15, 19, 8.0)],
                            -135, 15, (0.15, 0.0, 0.0), (0.0, 0.3, 0.2)),
        scan_clearance_case("empty scan at max range, 7 beams, circle and box body",
                            [[8.0] * 7], -90, 30, (0.0, 0.0, 0.0), (0.25, 0.3, 0.2)),
        scan_clearance_case(
            "NaN, negative and open beams over two steps, 9 beams every 22.5°",
            [[1.0, NAN, 2.0, NAN, NAN, INF, -1.0, 3.0, NAN],
             [NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN]],
            -90, 22.5, (0.0, 0.0, 0.0), (0.1, 0.0, 0.0)),
        scan_clearance_case(
            "beams on borders belong to both sectors (25° computes just below front_left)",
            [[1.5 if i == 4 else 1.0 if i == 23 else 2.0 if i == 32 else 4.0
              for i in range(37)]], -90, 5),
        scan_clearance_case("full circle of 36 beams, scanner turned 90°",
                            [laser_scan(room, (0.5, -0.3, 20), (0.0, 0.05, 90), -180, 10, 36,
                                        8.0)],
                            -180, 10, (0.0, 0.05, 90.0), (0.18, 0.0, 0.0)),
        scan_clearance_case("room with a box, 181 beams, noisy",
                            [laser_scan(clutter, (0.7, -0.4, 25.25), (0.1, 0, 0), -90, 1, 181,
                                        8.0, 0.005, 1),
                             laser_scan(clutter, (0.8, -0.35, 27.0), (0.1, 0, 0), -90, 1, 181,
                                        8.0, 0.005, 2)],
                            -90, 1, (0.1, 0.0, 0.0), (0.0, 0.25, 0.18)),
    ]
    return cases


def make_ring_clearances():
    room = box_walls(-3.0, -2.0, 3.0, 2.0)
    ahead = [((1.0, -10.0), (1.0, 10.0))]

    def ring_case(name, ranges_steps, first_deg, radius, body):
        count = len(ranges_steps[0])
        degrees = [first_deg + k * 360.0 / count for k in range(count)]
        mounts = [(radius * math.cos(math.radians(d)), radius * math.sin(math.radians(d)))
                  for d in degrees]
        return {"name": name,
                "params": {"first_angle": math.radians(first_deg), "ring_radius": radius,
                           **body_params(*body)},
                "steps": [{"inputs": {"ranges": r},
                           "outputs": named_clearances(r, degrees, mounts, body)}
                          for r in ranges_steps]}

    def ring_scan(walls, pose, first_deg, radius, count):
        px, py, theta = pose[0], pose[1], math.radians(pose[2])
        out = []
        for k in range(count):
            a = theta + math.radians(first_deg + k * 360.0 / count)
            out.append(cast(walls, px + radius * math.cos(a), py + radius * math.sin(a), a, 6.0))
        return out

    return [
        ring_case("wall ahead, 8 sonars", [ring_scan(ahead, (0, 0, 0), 0, 0.2, 8)], 0, 0.2,
                  (0.25, 0.0, 0.0)),
        ring_case("room, 12 sonars from 15°, box body",
                  [ring_scan(room, (0.4, 0.5, 10), 15, 0.22, 12)], 15, 0.22, (0.0, 0.3, 0.25)),
        ring_case("NaN and open sonars, 5 sonars",
                  [[1.0, NAN, 2.0, INF, 0.5], [NAN, NAN, NAN, NAN, NAN]], 0, 0.1,
                  (0.15, 0.0, 0.0)),
        ring_case("corner, 16 sonars", [ring_scan(box_walls(-1.0, -5.0, 0.9, 0.7), (0, 0, 0),
                                                  0, 0.2, 16)], 0, 0.2, (0.2, 0.0, 0.0)),
    ]


def make_sector_clearance():
    room = box_walls(-3.0, -2.0, 3.0, 2.0)

    def case(name, ranges, first_deg, increment_deg, from_deg, to_deg, mount=(0.0, 0.0, 0.0),
             body=(0.0, 0.0, 0.0)):
        beams = len(ranges)
        degrees = body_directions(first_deg, increment_deg, mount[2], beams)
        mounts = [(mount[0], mount[1])] * beams
        return {"name": name,
                "params": {**laser_params(first_deg, increment_deg, mount), **body_params(*body),
                           "from_angle": math.radians(from_deg), "to_angle": math.radians(to_deg)},
                "steps": [{"inputs": {"ranges": ranges}, "outputs": {
                    "clearance": sector_minimum(ranges, degrees, mounts, body,
                                                custom_member(from_deg, to_deg))}}]}

    scan = laser_scan(room, (0.7, -0.4, 25.0), (0, 0, 0), -180, 10, 36, 8.0)
    return [
        case("rear sector across ±180°, 36 beams", scan, -180, 10, 150, -150),
        case("left sector 30°…60°, borders on beams", scan, -180, 10, 30, 60, (0, 0, 0),
             (0.2, 0.0, 0.0)),
        case("narrow sector between two beams", scan, -180, 10, 31, 39),
        case("a beam on the first border (25° computes just below it)",
             [1.0 if i == 23 else 3.0 for i in range(37)], -90, 5, 25, 40),
        case("full circle", scan, -180, 10, -180, 180, (0, 0, 0), (0.0, 0.3, 0.2)),
        case("wall ahead, 11 beams, NaN beam in the sector",
             [3.0, 2.5, 2.0, NAN, 1.6, 1.5, 1.6, 1.8, 2.0, 2.5, 3.0], -50, 10, -20, 20),
    ]


# --- safety fence ---------------------------------------------------------------------------

def fence(ranges, degrees, mount, width, r01, r02):
    half1, half2 = math.atan(width / (2 * r01)), math.atan(width / (2 * r02))
    cone1, cone2 = [], []
    for r, d in zip(ranges, degrees, strict=True):
        if not r >= 0.0:
            continue
        a = math.radians(d)
        if r == INF:
            rho, bearing = INF, math.radians(wrap_degrees(d))
        else:
            x, y = mount[0] + r * math.cos(a), mount[1] + r * math.sin(a)
            rho, bearing = math.hypot(x, y), math.atan2(y, x)
        clear_of(abs(bearing), half1, "bearing at the emergency cone's edge")
        clear_of(abs(bearing), half2, "bearing at the evade cone's edge")
        clear_of(rho, r01, "distance at the emergency reach")
        clear_of(rho, r02, "distance at the evade reach")
        if abs(bearing) <= half1:
            cone1.append(rho)
        if abs(bearing) <= half2:
            cone2.append(rho)
    near1 = min(cone1) if cone1 else NAN
    near2 = min(cone2) if cone2 else NAN
    if any(rho < r01 for rho in cone1):
        state = 2.0
    elif not cone1 or not cone2:
        state = NAN
    else:
        state = 1.0 if any(rho < r02 for rho in cone2) else 0.0
    return {"state": state, "nearest_in_emergency_cone": near1, "nearest_in_evade_cone": near2}


def make_safety_fence():
    def case(name, ranges_steps, first_deg, increment_deg, mount=(0.0, 0.0, 0.0), width=0.6,
             r01=0.5, r02=1.5):
        beams = len(ranges_steps[0])
        degrees = body_directions(first_deg, increment_deg, mount[2], beams)
        return {"name": name,
                "params": {**laser_params(first_deg, increment_deg, mount), "width": width,
                           "emergency_distance": r01, "evade_distance": r02},
                "steps": [{"inputs": {"ranges": r},
                           "outputs": fence(r, degrees, mount, width, r01, r02)}
                          for r in ranges_steps]}

    ahead = lambda d: [((d, -10.0), (d, 10.0))]  # noqa: E731
    room = box_walls(-3.0, -2.0, 3.0, 2.0) + box_walls(1.0, 0.3, 1.4, 0.7)
    return [
        case("walls ahead at 3 m, 1.2 m and 0.4 m, 19 beams every 10°",
             [laser_scan(ahead(d), (0, 0, 0), (0, 0, 0), -90, 10, 19, 8.0)
              for d in (3.0, 1.2, 0.4)], -90, 10),
        case("near point beside the cones only, 13 beams every 15°",
             [[3.0, 3.0, 3.0, 0.3, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0]], -90, 15),
        case("NaN beams: the evade cone unknown, then an emergency",
             [[2.0, 2.0, NAN, 2.0, 2.0], [0.4, NAN, NAN, NAN, 2.0], [NAN] * 5,
              [INF, INF, INF, INF, INF]], -20, 10),
        case("mount ahead and turned, 9 beams, wide vehicle",
             [laser_scan(ahead(1.0), (0, 0, 0), (0.3, 0.05, 10), -50, 12.5, 9, 8.0)],
             -50, 12.5, (0.3, 0.05, 10.0), 1.2, 0.8, 2.0),
        case("room with a box, 181 beams, noisy",
             [laser_scan(room, (0.7, -0.4, 25.25), (0.1, 0, 0), -90, 1, 181, 8.0, 0.005, 3),
              laser_scan(room, (0.2, 0.5, 5.0), (0.1, 0, 0), -90, 1, 181, 8.0, 0.005, 4)],
             -90, 1, (0.1, 0.0, 0.0)),
    ]


def make_clearance_fusion():
    def fused(first, second):
        values = []
        for a, b in zip(first, second, strict=True):
            measured = [v for v in (a, b) if not math.isnan(v)]
            values.append(min(measured) if measured else NAN)
        outputs = dict(zip(NAMED, values, strict=True))
        outputs["sectors"] = values
        return outputs

    pairs = [
        ("laser ahead, sonar all round",
         [1.0, 2.0, 3.0, 2.5, 0.8, NAN, 0.8], [1.2, 1.5, NAN, 2.0, 1.0, 0.6, 0.6]),
        ("neither sees the rear", [0.5, 0.5, 0.5, 0.5, 0.5, NAN, 0.5],
         [0.7, 0.4, 0.9, 0.3, 0.6, NAN, 0.3]),
        ("ties, zero and open", [0.0, INF, 2.0, 1.0, 1.0, 3.0, 0.0],
         [0.0, 4.0, 2.0, INF, 1.0, INF, 0.0]),
    ]
    return [{"name": name, "params": {}, "dt": 0.02,
             "steps": [{"inputs": {"first": a, "second": b}, "outputs": fused(a, b)},
                       {"inputs": {"first": b, "second": a}, "outputs": fused(b, a)}]}
            for name, a, b in pairs]


# --- writing --------------------------------------------------------------------------------

def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


SOURCES = {
    "scan_clearances": "clearance max(|mount + r·u(φ)| − extent(φ), 0) of the beams in each "
                       "closed sector of the simulator (front |φ| ≤ 25°, …, rear |φ| ≥ 135°), "
                       "body circle ∪ box, min over measured beams, NaN without one",
    "ring_clearances": "as scan_clearances, sonar k at ring_radius·u(φₖ), φₖ = first + k·360°/N",
    "sector_clearance": "as scan_clearances for one closed sector CCW from from_angle to "
                        "to_angle",
    "safety_fence": "book §4.4.1 / L8: cone |ϑ| ≤ arctan(b/(2r₀)) of body-frame points, "
                    "2 emergency, 1 evade, 0 free, NaN when a cone has no measurement",
    "wall_direction": "book §4.4.2 / L9 eqs. 4.34–4.39 with bin centres in 4.38; L10 heading "
                      "(−Φ) mod 90°",
    "box_feature": "book §4.4.2 / L10: projections on the axes aligned with Φ, bins "
                   "⌊v/Δ + ½⌋, distance of the two strongest bins ≥ min_separation apart",
    "scan_edges": "book §4.4.2 / L11: |r_{i−1} − 2rᵢ + r_{i+1}| > τ between three points; "
                  "runs of flagged beams; nearest flagged point",
    "clearance_fusion": "the smaller of two measured clearances per sector, NaN only when "
                        "neither is measured",
    "wall_line": "book §5.1.1 / Appendix A: Algorithm 5.1 (fixed), iterative end-point fit, "
                 "merge, orthogonal regression γ = ½·atan2(2a, b) with b corrected; the "
                 "segment passing nearest the origin",
}


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    makers = {"scan_clearances": make_scan_clearances, "ring_clearances": make_ring_clearances,
              "sector_clearance": make_sector_clearance, "safety_fence": make_safety_fence,
              "wall_direction": make_wall_direction, "box_feature": make_box_feature,
              "scan_edges": make_scan_edges, "wall_line": make_wall_line,
              "clearance_fusion": make_clearance_fusion}
    for name, make in makers.items():
        data = {"skill": f"sensing.{name}",
                "source": f"tests/vectors/make_scan_skill_vectors.py: {SOURCES[name]}",
                "cases": _clean(make())}
        text = json.dumps(data, indent=1, ensure_ascii=False)
        # JSON has no infinity; 1e999 is a valid number that every parser reads as +inf
        text = text.replace("-Infinity", "-1e999").replace("Infinity", "1e999")
        (OUT / f"sensing.{name}.json").write_text(text + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
