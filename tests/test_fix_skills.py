"""The position-fix skills beyond their shared vectors: round trips, errata, state, agreement.

`localization.three_bearings`, `.trilateration`, `.twin_laser_beacon`, `.gps_local` and
`.visual_odometry` (library/localization/skills_fixes.py, ib2c/skills/fixes.hpp). The vectors
in tests/vectors/skills prove fixed cases; here poses are simulated, recovered and compared,
the printed (wrong) book formulas are shown to miss, state and live tuning are exercised, and
Python and C++ are run side by side on random and hostile inputs.
"""

from __future__ import annotations

import importlib.util
import json
import math

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.localization.gps import LocalTangentPlane
from ib2c.library.localization.optical_flow import planar_motion, planar_point_motion
from ib2c.library.signature import SkillKind
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.skill_vectors import VECTORS, agree, run_cpp, run_python

NAMES = ("localization.three_bearings", "localization.trilateration",
         "localization.twin_laser_beacon", "localization.gps_local",
         "localization.visual_odometry")
SQUARE = ((0.0, 5.0), (5.0, 5.0), (5.0, 0.0))
NAN = math.nan
needs_cpp = pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")


def module(name: str, params: dict | None = None):
    return registry.lookup(name)(params or {})


def step(instance, inputs, outputs_count: int, dt: float = 0.02) -> list[float]:
    out = [0.0] * outputs_count
    instance.step(inputs, dt, out)
    return out


def bearings_from(marks, x, y, heading) -> list[float]:
    return [math.atan2(my - y, mx - x) - heading for mx, my in marks]


# ---------------------------------------------------------------- signatures
@pytest.mark.parametrize("name", NAMES)
def test_signature_is_a_documented_sensing_module(name):
    signature = registry.signature(name)
    assert signature is not None and signature.kind is SkillKind.SENSING
    assert "§4." in signature.doc and signature.cpp_header == "ib2c/skills/fixes.hpp"
    for port in (*signature.inputs, *signature.outputs):
        assert port.unit and port.doc, (name, port.name)
    for param in signature.params:
        assert param.unit and param.doc and param.admits(param.default), (name, param.name)
    for port in signature.inputs:
        assert port.default is None or math.isnan(port.default), "optional ports mean 'none'"
    assert (VECTORS / f"{name}.json").exists()


def test_optional_ports_are_the_documented_ones():
    optional = {name: [p.name for p in registry.signature(name).inputs if p.default is not None]
                for name in NAMES}
    assert optional == {
        "localization.three_bearings": [],
        "localization.trilateration": ["prior_x", "prior_y"],
        "localization.twin_laser_beacon": ["heading"],
        "localization.gps_local": [],
        "localization.visual_odometry": ["predicted_dx", "predicted_dy", "predicted_dtheta"],
    }


def _same(a, b) -> bool:
    """JSON values equal, numbers within 1e-12 (relative, or absolute near zero)."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(b, int | float) and math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    return a == b


def test_vector_files_are_what_the_independent_script_writes():
    path = VECTORS.parent / "make_fix_skill_vectors.py"
    spec = importlib.util.spec_from_file_location("make_fix_skill_vectors", path)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    # Equal up to the last bits: the script's linear algebra may round differently in another
    # numpy build, far inside every case's tolerance.
    for name, text in script.render().items():
        assert _same(json.loads((VECTORS / name).read_text()), json.loads(text)), \
            f"{name} is stale: rerun {path.name}"
    assert "ib2c" not in path.read_text().split('"""', 2)[2].split("def ")[0], \
        "the vector script must not import the library"


# ---------------------------------------------------------------- three bearings
def test_three_bearings_round_trip():
    rng = np.random.default_rng(3)
    instance = module("localization.three_bearings")
    marks = np.array(SQUARE)
    centre, radius = np.array([2.5, 2.5]), math.sqrt(12.5)
    checked = 0
    while checked < 300:
        x, y = rng.uniform(-20.0, 20.0, 2)
        heading = rng.uniform(-math.pi, math.pi)
        if abs(math.dist((x, y), centre) - radius) < 0.3:
            continue
        if min(math.dist((x, y), m) for m in marks) < 0.3:
            continue
        if min(abs(x), abs(y - 5.0), abs(x - 5.0), abs(y)) < 0.3:
            continue  # near the line through a landmark pair (or a side extended)
        x_fix, y_fix, theta = step(instance, bearings_from(marks, x, y, heading), 3)
        assert math.hypot(x_fix - x, y_fix - y) < 1e-9 * (1.0 + math.hypot(x, y)) ** 2
        assert abs(math.remainder(theta - heading, 2 * math.pi)) < 1e-9
        assert -math.pi <= theta <= math.pi
        checked += 1


def _printed_pose(marks, bearings):
    """Eqs. 4.40–4.58 exactly as printed (midpoints as half differences, centre 1 moved along
    the chord, b* with sin, R₂ without its 2, divisions by cot), intersected by 4.57/4.58."""
    (x1, y1), (x2, y2), (x3, y3) = marks
    phi12, phi23 = bearings[1] - bearings[0], bearings[2] - bearings[1]
    a_star = math.hypot(x2 - x1, y2 - y1)
    r1 = a_star / (2 * math.sin(phi12))
    z = r1 * math.cos(phi12)
    alpha1 = math.atan2(y2 - y1, x2 - x1)
    m1 = np.array([(x2 - x1) / 2 + z * math.cos(alpha1), (y2 - y1) / 2 + z * math.sin(alpha1)])
    alpha2 = math.atan2(y3 - y2, x3 - x2)
    b_star = (x3 - x2) / math.sin(alpha2)
    r2 = b_star / math.sin(phi23)
    cot = 1 / math.tan(phi23)
    m2 = np.array([(x3 - x2) / 2 - b_star / (2 * cot * math.sin(alpha2)),
                   (y3 - y2) / 2 + b_star / (2 * cot * math.cos(alpha2))])
    length = float(np.linalg.norm(m2 - m1))
    e = (m2 - m1) / length
    along = (r1 * r1 - r2 * r2 + length * length) / (2 * length)
    across = math.sqrt(max(r1 * r1 - along * along, 0.0))
    candidates = [m1 + along * e + s * across * np.array([-e[1], e[0]]) for s in (1, -1)]
    return max(candidates, key=lambda p: math.dist(p, (x2, y2)))


def test_three_bearings_erratum_15_printed_formulas_miss():
    marks = ((1.0, 6.0), (6.0, 5.0), (4.0, -1.0))
    truth = (2.0, 1.5, 0.25)
    bearings = bearings_from(marks, *truth)
    params = {f"landmark{k + 1}_{c}": marks[k][i] for k in range(3) for i, c in
              enumerate("xy")}
    x, y, theta = step(module("localization.three_bearings", params), bearings, 3)
    assert math.hypot(x - truth[0], y - truth[1]) < 1e-12 and abs(theta - truth[2]) < 1e-12
    printed = _printed_pose(marks, bearings)
    assert math.dist(printed, truth[:2]) > 0.5, "the printed form must not find the pose"


def test_three_bearings_degenerate_geometry_gives_nan():
    instance = module("localization.three_bearings")
    theta = 2.2  # a point exactly on the circumcircle of the default landmarks
    on_circle = (2.5 + math.sqrt(12.5) * math.cos(theta), 2.5 + math.sqrt(12.5) * math.sin(theta))
    for pose in [(*on_circle, 0.1), (2.5, 5.0, 0.0), (9.0, 5.0, -1.0), (5.0, -3.0, 1.0)]:
        assert all(math.isnan(v) for v in step(instance, bearings_from(SQUARE, *pose), 3)), pose
    # just off the circle the fix exists but degrades: a raised min_centre_distance rejects it
    near = (2.5 + (math.sqrt(12.5) + 0.01) * math.cos(theta),
            2.5 + (math.sqrt(12.5) + 0.01) * math.sin(theta))
    bearings = bearings_from(SQUARE, *near, 0.1)
    assert step(instance, bearings, 3)[0] == pytest.approx(near[0], abs=1e-9)
    instance.params["min_centre_distance"] = 0.5          # live tuning takes effect
    assert math.isnan(step(instance, bearings, 3)[0])


@pytest.mark.parametrize("bad", [NAN, math.inf, -math.inf])
def test_three_bearings_non_finite_inputs_do_not_raise(bad):
    instance = module("localization.three_bearings")
    for k in range(3):
        inputs = [0.1, 1.0, 2.0]
        inputs[k] = bad
        assert all(math.isnan(v) for v in step(instance, inputs, 3))


# ---------------------------------------------------------------- trilateration
def test_trilateration_round_trip_with_and_without_a_prior():
    rng = np.random.default_rng(4)
    first, second = (1.0, 2.0), (-3.0, 5.0)
    params = {"landmark1_x": 1.0, "landmark1_y": 2.0, "landmark2_x": -3.0, "landmark2_y": 5.0}
    instance = module("localization.trilateration", params)
    direction = np.subtract(second, first)
    for _ in range(300):
        x, y = rng.uniform(-15.0, 15.0, 2)
        side = (direction[0] * (y - first[1]) - direction[1] * (x - first[0])) / 5.0
        if abs(side) < 1.0:   # metres from the baseline's line; the prior errs by σ = 0.15 m
            continue
        ranges = [math.dist((x, y), first), math.dist((x, y), second)]
        prior = rng.normal((x, y), 0.15)
        fix = step(instance, [*ranges, *prior], 2)
        assert fix == pytest.approx([x, y], abs=1e-9)
        fix = step(instance, [*ranges, NAN, NAN], 2)   # no prior: left of 1 → 2
        expected_left = side > 0
        got_left = direction[0] * (fix[1] - first[1]) - direction[1] * (fix[0] - first[0]) > 0
        assert got_left, "without a prior the left solution is taken"
        assert (fix == pytest.approx([x, y], abs=1e-9)) == expected_left


def test_trilateration_erratum_16_printed_formula_misses():
    first, second, robot = (0.0, 0.0), (6.0, 0.0), (1.5, 2.0)
    r1, r2 = math.dist(robot, first), math.dist(robot, second)
    x, y = step(module("localization.trilateration", {"landmark2_x": 6.0}), [r1, r2, NAN, NAN], 2)
    assert (x, y) == pytest.approx(robot, abs=1e-12)
    printed_x = (r2 * r2 - r1 * r1 + 36.0) / 12.0       # 4.59 as printed, R₁ and R₂ swapped
    printed = (printed_x, math.sqrt(max(r1 * r1 - printed_x ** 2, 0.0)))
    assert math.dist(printed, robot) > 1.0


def test_trilateration_tolerance_and_no_intersection():
    instance = module("localization.trilateration", {"landmark2_x": 4.0})
    assert all(math.isnan(v) for v in step(instance, [1.0, 1.0, NAN, NAN], 2))  # apart
    assert all(math.isnan(v) for v in step(instance, [10.0, 1.0, NAN, NAN], 2))  # inside
    instance.params["range_tolerance"] = 2.5
    x, y = step(instance, [1.0, 1.0, NAN, NAN], 2)
    assert (x, y) == (2.0, 0.0)   # the radical line meets the baseline at its middle
    for bad in (NAN, math.inf, -1.0):
        assert all(math.isnan(v) for v in step(instance, [bad, 3.0, 0.0, 0.0], 2))
        assert all(math.isnan(v) for v in step(instance, [3.0, bad, 0.0, 0.0], 2))
    # an infinite prior is no prior
    assert step(instance, [5.0, math.sqrt(17.0), math.inf, -3.0], 2) == [3.0, 4.0]


# ---------------------------------------------------------------- twin-laser beacon
def _beacon_times(separation, period, distance, omega):
    """Forward model (twin pair clockwise, single beam counter-clockwise): T_Zw, T_Zw−E."""
    half = math.asin(separation / (2 * distance))
    rate = 2 * math.pi / period
    return 2 * half / rate, omega / rate + (omega - half) / rate


def test_twin_laser_beacon_round_trip():
    rng = np.random.default_rng(5)
    params = {"separation": 0.1, "beacon_x": -2.0, "beacon_y": 4.0, "beacon_heading": -0.4}
    instance = module("localization.twin_laser_beacon", params)
    for _ in range(200):
        distance = rng.uniform(0.06, 40.0)
        # outside the zone where the single pulse comes before the second twin pulse
        omega = rng.uniform(0.5 * math.asin(0.05 / distance) + 0.05, math.pi - 0.05)
        heading = rng.uniform(-math.pi, math.pi)
        period = rng.uniform(0.15, 0.25)
        twin, single = _beacon_times(0.1, period, distance, omega)
        out = step(instance, [period, twin, single, heading], 5)
        robot = (-2.0 + distance * math.cos(omega - 0.4), 4.0 + distance * math.sin(omega - 0.4))
        assert out[0] == pytest.approx(distance, rel=1e-12)
        assert out[1] == pytest.approx(omega, abs=1e-12)
        assert out[2:4] == pytest.approx(robot, abs=1e-10)
        toward = math.atan2(4.0 - robot[1], -2.0 - robot[0]) - heading
        assert math.remainder(out[4] - toward, 2 * math.pi) == pytest.approx(0.0, abs=1e-10)


def test_twin_laser_beacon_erratum_17_printed_distance_only_first_order():
    twin, single = _beacon_times(0.1, 0.2, 5.0, 1.0)
    out = step(module("localization.twin_laser_beacon"), [0.2, twin, single, NAN], 5)
    assert out[0] == pytest.approx(5.0, abs=1e-12)
    printed = 0.1 / (2 * math.sin(twin / 0.2) * math.pi)   # 4.61 as printed
    # 4.999925 (the catalogue's L15 prints 4.999967, which this formula does not give)
    assert printed == pytest.approx(4.999925, abs=1e-6)
    assert abs(printed - 5.0) > 1e-5                        # the module is not the printed form


def test_twin_laser_beacon_invalid_readings():
    instance = module("localization.twin_laser_beacon")
    for reading in ([0.2, 0.0, 0.05], [0.2, 0.1000001, 0.05], [0.2, 0.01, -1e-9],
                    [0.2, 0.01, 0.2], [-0.2, 0.01, 0.05], [math.inf, 0.01, 0.05],
                    [0.2, math.inf, 0.05], [0.2, 0.01, NAN]):
        assert all(math.isnan(v) for v in step(instance, [*reading, 0.0], 5)), reading
    out = step(instance, [0.2, 0.1, 0.05, math.inf], 5)     # twin = T/2: d = a/2, no heading
    assert out[0] == pytest.approx(0.05) and math.isnan(out[4])


# ---------------------------------------------------------------- GPS
def test_gps_local_agrees_with_the_library_plane_and_retunes():
    rad = math.radians
    origin = (rad(49.44), rad(7.77), 235.0)
    instance = module("localization.gps_local", dict(zip(
        ("origin_latitude", "origin_longitude", "origin_height"), origin, strict=True)))
    assert step(instance, list(origin), 3, 1.0) == [0.0, 0.0, 0.0]
    assert step(instance, [origin[0], origin[1], 245.0], 3) == pytest.approx([0, 0, 10.0],
                                                                            abs=1e-8)
    plane = LocalTangentPlane(*origin)
    point = [rad(49.45), rad(7.76), 300.0]
    east, north = plane.to_plane(*point)
    assert step(instance, point, 3)[:2] == pytest.approx([east, north], abs=1e-9)
    instance.params["origin_latitude"] = rad(49.45)          # live tuning of the origin
    instance.params["origin_longitude"] = rad(7.76)
    instance.params["origin_height"] = 300.0
    assert step(instance, point, 3) == [0.0, 0.0, 0.0]


def test_gps_local_round_trip_east_north():
    # a small loop: walking east then north by the local metric returns the right offsets
    lat0, lon0 = math.radians(-33.9), math.radians(18.4)
    instance = module("localization.gps_local", {"origin_latitude": lat0,
                                                 "origin_longitude": lon0})
    a, e2 = 6378137.0, (1 / 298.257223563) * (2 - 1 / 298.257223563)
    normal = a / math.sqrt(1 - e2 * math.sin(lat0) ** 2)
    meridian = a * (1 - e2) / (1 - e2 * math.sin(lat0) ** 2) ** 1.5
    east = step(instance, [lat0, lon0 + 1e-6, 0.0], 3)
    north = step(instance, [lat0 + 1e-6, lon0, 0.0], 3)
    assert east[0] == pytest.approx(normal * math.cos(lat0) * 1e-6, rel=1e-6)
    assert north[1] == pytest.approx(meridian * 1e-6, rel=1e-6)
    assert abs(east[1]) < 1e-5 and abs(north[0]) < 1e-9   # a parallel leaves the plane


@pytest.mark.parametrize("reading", [[49.44, 0.1, 0.0], [NAN, 0.1, 0.0], [0.1, math.inf, 0.0],
                                     [0.1, 0.1, -math.inf], [1.5708, 0.0, 0.0]])
def test_gps_local_rejects_degrees_and_non_finite(reading):
    out = step(module("localization.gps_local"), reading, 3)
    assert all(math.isnan(v) for v in out)


# ---------------------------------------------------------------- visual odometry
FIELD = np.array([[4.0, 1.0], [6.0, -2.0], [3.0, 3.5], [8.0, 0.5], [5.0, -4.0]])


def _frames(increment, field=FIELD):
    previous = field
    current = np.array([planar_point_motion(*increment, x, y) for x, y in previous])
    return [previous[:, 0].copy(), previous[:, 1].copy(), current[:, 0].copy(),
            current[:, 1].copy()]


def test_visual_odometry_closed_loop_and_reset():
    instance = module("localization.visual_odometry", {"features": len(FIELD)})
    side = (1.0, 0.0, math.pi / 2)   # a unit square driven as four sides and corners
    for _ in range(4):
        out = step(instance, [*_frames(side), NAN, NAN, NAN], 7, 0.1)
        assert out[:3] == pytest.approx(side, abs=1e-12) and out[6] == len(FIELD)
    assert out[3:6] == pytest.approx([0.0, 0.0, 2 * math.pi], abs=1e-12)  # not wrapped
    instance.reset()
    out = step(instance, [*_frames((0.0, 0.0, 0.0)), NAN, NAN, NAN], 7)
    assert out[:6] == [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]


def test_visual_odometry_holds_without_a_fit_and_filters_outliers():
    instance = module("localization.visual_odometry", {"features": len(FIELD)})
    frames = _frames((0.3, 0.0, 0.1))
    step(instance, [*frames, NAN, NAN, NAN], 7)
    held = step(instance, [*[np.full(len(FIELD), NAN)] * 4, NAN, NAN, NAN], 7)
    assert all(math.isnan(v) for v in held[:3]) and held[6] == 0.0
    assert held[3:6] == pytest.approx([0.3, 0.0, 0.1], abs=1e-12)
    infinite = [f.copy() for f in frames]
    infinite[2][0] = math.inf
    out = step(instance, [*infinite, math.inf, 0.0, 0.0], 7)   # inf: skipped, no prediction
    assert out[6] == len(FIELD) - 1 and out[:3] == pytest.approx([0.3, 0.0, 0.1], abs=1e-12)
    moved = [f.copy() for f in frames]
    moved[2][1] += 0.8                                          # a walking person
    out = step(instance, [*moved, 0.31, 0.0, 0.1], 7)
    assert out[6] == len(FIELD) - 1 and out[:3] == pytest.approx([0.3, 0.0, 0.1], abs=1e-12)
    out = step(instance, [*moved, NAN, NAN, NAN], 7)           # without prediction it skews
    assert out[6] == len(FIELD) and abs(out[0] - 0.3) > 1e-3
    before = out[3:6]
    huge = [np.full(len(FIELD), 1.5e308), np.full(len(FIELD), -1.5e308)] * 2
    out = step(instance, [*huge, NAN, NAN, NAN], 7)            # finite, but the sums overflow
    assert all(math.isnan(v) for v in out[:3]) and out[3:6] == before


def test_planar_fit_is_the_least_squares_optimum_of_4_33():
    rng = np.random.default_rng(6)
    a = rng.uniform(-5.0, 5.0, (12, 2))
    b = np.array([planar_point_motion(0.4, -0.1, 0.3, x, y) for x, y in a])
    b += rng.normal(0.0, 0.05, b.shape)
    dx, dy, dtheta = planar_motion(a, b)

    def error(motion):
        predicted = np.array([planar_point_motion(*motion, x, y) for x, y in a])
        return float(np.mean(np.sum((b - predicted) ** 2, axis=1)))

    best = error((dx, dy, dtheta))
    for k in range(3):
        for delta in (1e-4, -1e-4):
            moved = [dx, dy, dtheta]
            moved[k] += delta
            assert error(moved) > best
    with pytest.raises(ValueError):
        planar_motion([[1.0, 1.0], [1.0, 1.0]], [[2.0, 0.0], [2.0, 0.0]])


# ---------------------------------------------------------------- Python and C++ side by side
def _random_case(name: str, rng: np.random.Generator) -> dict:
    """Random steps, including degenerate and non-finite readings; outputs are not needed."""
    steps = []
    if name == "localization.three_bearings":
        for k in range(60):
            pose = rng.uniform(-10, 10, 2)
            if k % 10 == 0:  # on or near the circumcircle
                angle = rng.uniform(0, 2 * math.pi)
                pose = 2.5 + (math.sqrt(12.5) + 10.0 ** -rng.integers(2, 12)) * np.array(
                    [math.cos(angle), math.sin(angle)])
            b = bearings_from(SQUARE, *pose, rng.uniform(-3, 3))
            if k % 17 == 0:
                b[k % 3] = [NAN, math.inf, -math.inf][k % 3]
            steps.append({"bearing1": b[0], "bearing2": b[1], "bearing3": b[2]})
        params = {}
    elif name == "localization.trilateration":
        for k in range(60):
            r = rng.uniform(0, 6, 2) if k % 3 else rng.uniform(0.5, 1.5) + np.array([0.0, 3.5])
            prior = rng.uniform(-5, 5, 2) if k % 2 else (NAN, NAN)
            steps.append({"range1": r[0], "range2": r[1], "prior_x": prior[0],
                          "prior_y": prior[1]})
        steps.append({"range1": math.inf, "range2": 1.0, "prior_x": 0.0, "prior_y": 0.0})
        params = {"landmark2_x": 4.0, "landmark2_y": 1.0, "range_tolerance": 0.1, "side": -1.0}
    elif name == "localization.twin_laser_beacon":
        for _ in range(60):
            steps.append({"period": rng.uniform(0.1, 0.3), "twin_interval": rng.uniform(0, 0.16),
                          "twin_to_single_interval": rng.uniform(-0.05, 0.3),
                          "heading": rng.uniform(-4, 4)})
        steps.append({"period": math.inf, "twin_interval": 0.01,
                      "twin_to_single_interval": 0.02, "heading": 0.0})
        params = {"beacon_x": 1.5, "beacon_y": -2.0, "beacon_heading": 2.0, "separation": 0.2}
    elif name == "localization.gps_local":
        for _ in range(60):
            steps.append({"latitude": rng.uniform(-1.7, 1.7), "longitude": rng.uniform(-4, 4),
                          "height": rng.uniform(-100, 1e4)})
        steps.append({"latitude": 0.3, "longitude": -math.inf, "height": 0.0})
        params = {"origin_latitude": 0.8, "origin_longitude": -2.0, "origin_height": 120.0}
    else:
        n = 7
        world = rng.uniform(-8, 8, (n, 2))
        for k in range(40):
            increment = rng.normal(0, [0.2, 0.05, 0.2])
            a = world + rng.normal(0, 0.01, world.shape)
            b = np.array([planar_point_motion(*increment, x, y) for x, y in a])
            b += rng.normal(0, 0.01, b.shape)
            if k % 4 == 0:
                b[rng.integers(n)] = NAN
            if k % 9 == 0:
                b[rng.integers(n)] += 1.0
            prediction = increment + rng.normal(0, 0.01, 3) if k % 2 else (NAN, NAN, NAN)
            steps.append({"previous_x": a[:, 0].tolist(), "previous_y": a[:, 1].tolist(),
                          "current_x": b[:, 0].tolist(), "current_y": b[:, 1].tolist(),
                          "predicted_dx": prediction[0], "predicted_dy": prediction[1],
                          "predicted_dtheta": prediction[2]})
        huge = [1.5e308] * n
        steps.append({"previous_x": huge, "previous_y": huge, "current_x": huge,
                      "current_y": [-1.5e308] * n, "predicted_dx": NAN, "predicted_dy": NAN,
                      "predicted_dtheta": NAN})
        params = {"outlier_threshold": 0.3, "min_features": 3.0}
    return {"name": "random", "params": params, "dt": 0.05,
            "steps": [{"inputs": s, "outputs": {}} for s in steps]}


@needs_cpp
@pytest.mark.parametrize("name", NAMES)
def test_python_and_cpp_agree_on_random_and_hostile_inputs(name):
    signature = registry.signature(name)
    case = _random_case(name, np.random.default_rng(100 + NAMES.index(name)))
    python_rows, cpp_rows = run_python(signature, case), run_cpp(signature, case)
    assert len(python_rows) == len(cpp_rows) == len(case["steps"])
    finite = 0
    for index, (py, cc) in enumerate(zip(python_rows, cpp_rows, strict=True)):
        for k, (a, b) in enumerate(zip(py, cc, strict=True)):
            assert agree(a, b, 1e-12), (name, index, k, a, b)
            finite += math.isfinite(a)
    assert finite > len(python_rows), "the random case must contain real fixes"


@needs_cpp
def test_cpp_modules_compile_and_work_for_float():
    source = """#include "ib2c/skills/fixes.hpp"
#include <cstdio>
#include <limits>
int main() {
  ib2c::skills::TrilaterationModule<float> tri{};
  tri.params.landmark2_x = 4.0f;
  tri.reset();
  ib2c::skills::TrilaterationModule<float>::Outputs t{};
  tri.step({5.0f, 4.1231056f, 2.0f, -3.0f}, 0.02f, t);
  ib2c::skills::ThreeBearingsModule<float> three{};
  three.params.landmark1_x = 4.0f; three.params.landmark1_y = 0.0f;
  three.params.landmark2_x = 0.0f; three.params.landmark2_y = 4.0f;
  three.params.landmark3_x = -4.0f; three.params.landmark3_y = 0.0f;
  ib2c::skills::ThreeBearingsModule<float>::Outputs b{};
  three.step({-1.5707964f, 0.0f, 1.5707964f}, 0.02f, b);
  ib2c::skills::TwinLaserBeaconModule<float> beacon{};
  ib2c::skills::TwinLaserBeaconModule<float>::Outputs l{};
  beacon.step({0.2f, 0.1f, 0.0f, 0.0f}, 0.02f, l);
  ib2c::skills::GpsLocalModule<float> gps{};
  ib2c::skills::GpsLocalModule<float>::Outputs g{};
  gps.step({0.0f, 0.0f, 10.0f}, 1.0f, g);
  ib2c::skills::VisualOdometryModule<float, 3> vo{};
  vo.reset();
  ib2c::skills::VisualOdometryModule<float, 3>::Outputs v{};
  vo.step({2.0f, 0.0f, 1.0f, 0.0f, 1.0f, -1.0f, 1.5f, -0.5f, 0.5f, 0.0f, 1.0f, -1.0f,
           std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f}, 0.1f, v);
  std::printf("%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\\n", t[0], t[1], b[0], b[1], b[2],
              l[0], g[2], v[0], v[2]);
  return 0;
}
"""
    (row,) = run_numbers(compile_cpp(source), [0.0])
    expected = [3.0, -4.0, 0.0, 0.0, math.pi / 2, 0.05, 10.0, 0.5, 0.0]
    assert row[:6] + row[7:] == pytest.approx(expected[:6] + expected[7:], abs=2e-5)
    assert row[6] == pytest.approx(10.0, abs=1.0)   # float ECEF coordinates step by 0.5 m
