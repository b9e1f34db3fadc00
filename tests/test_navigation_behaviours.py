"""Navigation behaviour skills: shared vectors (Python and C++), principles, closed loops."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.library import registry
from ib2c.library.navigation.skills_cone import SafetyCone
from ib2c.library.navigation.skills_field import PotentialField
from ib2c.library.navigation.skills_steering import PolarHistogramSteering
from ib2c.library.navigation.skills_tracking import PathTrackerBehaviour
from ib2c.library.navigation.skills_wall import WallFollowing, moment_direction
from ib2c.library.navigation.skills_wandering import WanderingStandpoint
from ib2c.library.signature import SkillKind
from ib2c.runtime.world_description import load_world
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.navigation_world import box, clearance, move, scan
from tests.skill_vectors import VECTORS, agree, case_sizes, load, number

BEHAVIOURS = {"navigation.path_tracker": PathTrackerBehaviour,
              "navigation.polar_histogram": PolarHistogramSteering,
              "navigation.potential_field": PotentialField,
              "navigation.wall_following": WallFollowing,
              "navigation.safety_cone": SafetyCone,
              "navigation.wandering_standpoint": WanderingStandpoint}
FILES = {name: VECTORS / f"{name}.json" for name in BEHAVIOURS}


def _step_inputs(signature, step: dict) -> tuple[list, float]:
    """A step's inputs in port order (a vector port as a numpy array) and its stimulation."""
    inputs = [np.array([number(v) for v in step["inputs"][p.name]]) if p.shape
              else number(step["inputs"][p.name]) for p in signature.inputs]
    return inputs, number(step["inputs"]["stimulation"])


def _flat(inputs: list) -> list[float]:
    return [float(v) for value in inputs
            for v in (value if isinstance(value, np.ndarray) else [value])]


def _expected(signature, step: dict) -> list[float]:
    return [number(step["outputs"][name]) for name in
            (*signature.output_names, "activity", "target_rating")]


def _cycle(skill, inputs, iota, dt) -> list[float]:
    """One cycle in the framework's order: transfer, rating, activity, then commit."""
    out = [math.nan] * len(skill.signature.outputs)
    skill.transfer(inputs, iota, dt, out)
    rating = skill.target_rating(inputs)
    activity = skill.activity(inputs, iota, rating)
    skill.commit(inputs, iota, dt)
    return [*out, activity, rating]


def _cases():
    return [(name, k) for name, path in FILES.items()
            for k in range(len(load(path)["cases"]))]


def test_vectors_are_up_to_date():
    script = VECTORS.parent / "make_navigation_skill_vectors.py"
    result = subprocess.run([sys.executable, str(script), "--check"], capture_output=True,
                            text=True, cwd=script.parent)
    assert result.returncode == 0, result.stderr


def test_every_navigation_behaviour_is_registered_and_declared():
    for name, cls in BEHAVIOURS.items():
        signature = registry.signature(name)
        assert signature is cls.signature and signature.kind is SkillKind.BEHAVIOUR
        assert signature.activity and signature.rating and not signature.transfer
        assert signature.properties == frozenset({"P1", "P2", "P3"})
        assert signature.cpp_header == "ib2c/skills/navigation_behaviours.hpp"


@pytest.mark.parametrize("item", _cases(), ids=lambda item: f"{item[0]}-{item[1]}")
def test_python_matches_vectors(item):
    name, k = item
    case = load(FILES[name])["cases"][k]
    sizes = case_sizes(BEHAVIOURS[name].signature, case)
    skill = BEHAVIOURS[name]({**case["params"], **sizes})
    for index, step in enumerate(case["steps"]):
        inputs, iota = _step_inputs(skill.signature, step)
        got = _cycle(skill, inputs, iota, case["dt"])
        for want, value in zip(_expected(skill.signature, step), got, strict=True):
            assert agree(want, value, case.get("tolerance", 1e-12)), (case["name"], index, got)


def _cpp_program(name: str, case: dict) -> str:
    signature = registry.signature(name)
    params = {**signature.param_defaults(), **case["params"]}
    sizes = "".join(f", {value}" for value in case_sizes(signature, case).values())
    lines = [f'#include "{signature.cpp_header}"', "#include <cstdio>", "#include <cstdlib>",
             '#include "ib2c/meta.hpp"',
             "int main() {", f"  {signature.cpp_class}<double{sizes}> s;"]
    lines += [f"  s.params.{p.name} = {params[p.name]!r};" for p in signature.params]
    lines += ["  s.reset();",
              "  typename decltype(s)::Inputs in{};",
              "  typename decltype(s)::Outputs out{};",
              "  double iota;",
              "  for (;;) {",
              "    char word[64];",
              "    for (auto& value : in) {",
              "      if (std::scanf(\"%63s\", word) != 1) return 0;",
              "      value = std::strtod(word, nullptr);",
              "    }",
              "    if (std::scanf(\"%lf\", &iota) != 1) return 2;",
              f"    s.transfer(in, iota, {case['dt']!r}, out);",
              "    const double r = s.target_rating(in);",
              "    const double a = s.activity(in, iota, r);",
              f"    ib2c::commit_skill(s, in, iota, {case['dt']!r});",
              "    for (double value : out) std::printf(\"%.17g \", value);",
              "    std::printf(\"%.17g %.17g\\n\", a, r);",
              "  }",
              "}"]
    return "\n".join(lines) + "\n"


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("name", sorted(BEHAVIOURS))
def test_cpp_matches_vectors(name):
    signature = registry.signature(name)
    for case in load(FILES[name])["cases"]:
        exe = compile_cpp(_cpp_program(name, case), ("-ffp-contract=off",))
        rows = []
        for step in case["steps"]:
            inputs, iota = _step_inputs(signature, step)
            rows.append([*_flat(inputs), iota])
        got = run_numbers(exe, rows)
        for index, (step, row) in enumerate(zip(case["steps"], got, strict=True)):
            for want, value in zip(_expected(signature, step), row, strict=True):
                assert agree(want, value, case.get("tolerance", 1e-12)), (case["name"], index, row)


# ------------------------------------------------------------------ principles P1-P3
def _params(data, signature) -> dict:
    return {p.name: data.draw(st.floats(*p.range)) for p in signature.params}


coordinates = st.floats(-50.0, 50.0, allow_nan=False)
headings = st.floats(-20.0, 20.0, allow_nan=False)
iotas = st.floats(0.0, 1.0)


def _tracker_inputs(data) -> list[float]:
    inputs = [data.draw(coordinates), data.draw(coordinates), data.draw(headings)]
    kind = data.draw(st.sampled_from(("drawn", "repeated", "none")))
    if kind == "drawn":
        return inputs + [data.draw(coordinates) for _ in range(4)]
    if kind == "none":  # a planner without a plan
        return inputs + [math.nan] * 4
    return inputs + [0.0, 0.0, 5.0, 0.0]  # a planner often repeats a segment for many cycles


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_tracker_principles_over_runs(data):
    """P1 and rating range every cycle; P3: a run under other activations rates the same."""
    signature = PathTrackerBehaviour.signature
    params = _params(data, signature)
    first, second = PathTrackerBehaviour(params), PathTrackerBehaviour(params)
    dt = data.draw(st.floats(1e-3, 0.5))
    for _ in range(data.draw(st.integers(1, 12))):
        inputs = _tracker_inputs(data)
        iota, other = data.draw(iotas), data.draw(iotas)
        a = _cycle(first, inputs, iota, dt)
        b = _cycle(second, inputs, other, dt)
        assert 0.0 <= a[-1] <= 1.0
        assert 0.0 <= a[-2] <= iota  # P1
        assert a[-1] == b[-1] and a[:2] == b[:2]  # P3: neither rating nor state sees ι
        low = min(params["min_speed"], params["max_speed"])
        assert low <= first.speed <= params["max_speed"]


@settings(max_examples=150, deadline=None)
@given(data=st.data(), iota=iotas)
def test_tracker_goal_state_activity_is_the_activation(data, iota):
    """P2: on its reference (r = 0) the activity is ι whatever the pose and segment."""
    skill = PathTrackerBehaviour(_params(data, PathTrackerBehaviour.signature))
    x, y, heading = data.draw(coordinates), data.draw(coordinates), data.draw(headings)
    length, direction = data.draw(st.floats(0.0, 20.0)), data.draw(headings)
    inputs = [x, y, heading, x, y, x + length * math.cos(direction),
              y + length * math.sin(direction)]
    rating = skill.target_rating(inputs)
    assert rating == 0.0
    assert skill.activity(inputs, iota, rating) == iota


def test_rating_grows_with_the_tracking_error():
    skill = PathTrackerBehaviour({"error_tolerance": 0.4})
    ratings = [skill.target_rating([0.0, offset, 0.0, 0.0, 0.0, 5.0, 0.0])
               for offset in (0.0, 0.1, 0.2, 0.4, 2.0)]
    assert ratings == pytest.approx([0.0, 0.25, 0.5, 1.0, 1.0])


def test_error_follows_the_books_linear_law_and_ljapunov_decreases():
    """Unlimited, z_e'' = −q1 z_e' − q0 z_e, and V' = −q1|z_e'|² (not the printed −Q1 z_e'')."""
    q0, q1, dt = 0.5, 1.5, 1e-3
    skill = PathTrackerBehaviour({"q0": q0, "q1": q1, "path_speed": 0.5, "min_speed": 0.01,
                                  "max_speed": 5.0, "max_rate": 50.0, "lead": 100.0})
    skill.speed = 0.5
    pose, segment = (0.0, 0.3, 0.1), [-1.0, 0.0, 50.0, 0.0]
    history = []
    for _ in range(12000):
        inputs = [*pose, *segment]
        error_x, error_y, rate_x, rate_y = skill._errors(inputs)
        history.append((error_x, error_y, rate_x, rate_y))
        out = [0.0, 0.0]
        skill.transfer(inputs, 1.0, dt, out)
        skill.commit(inputs, 1.0, dt)
        pose = move(pose, out[0], out[1], dt)
    values = [0.5 * (q0 * (ex * ex + ey * ey) + dx * dx + dy * dy) for ex, ey, dx, dy in history]
    assert values[-1] < 0.05 * values[0]
    for k in range(100, 6000, 700):
        ex, ey, dx, dy = history[k]
        rate = (values[k + 1] - values[k - 1]) / (2 * dt)
        corrected = -q1 * (dx * dx + dy * dy)
        second_x = (history[k + 1][2] - history[k - 1][2]) / (2 * dt)
        second_y = (history[k + 1][3] - history[k - 1][3]) / (2 * dt)
        printed = -q1 * (dx * second_x + dy * second_y)
        assert rate == pytest.approx(corrected, rel=0.02, abs=1e-6)
        assert abs(rate - printed) > 0.1 * abs(corrected)
        assert second_x == pytest.approx(-q1 * dx - q0 * ex, rel=0.02, abs=1e-5)


# ------------------------------------------------------------------ in a network, closed loop
SQUARE_NETWORK = """
ib2c: 1
network: square_tour
dt: 0.05
inputs:
  x: {unit: m}
  y: {unit: m}
  heading: {unit: rad}
  from_x: {unit: m}
  from_y: {unit: m}
  to_x: {unit: m}
  to_y: {unit: m}
behaviours:
  track:
    skill: navigation.path_tracker
    stimulation: 1
    inputs: {x: x, y: y, heading: heading, from_x: from_x, from_y: from_y, to_x: to_x,
             to_y: to_y}
    params: {path_speed: 0.4, max_speed: 0.6, max_rate: 2.0, q0: 1.0, q1: 2.0}
outputs:
  v: {from: track.v, unit: m/s}
  omega: {from: track.omega, unit: rad/s}
  rating: {from: track.target_rating}
"""


def test_tracker_drives_a_square_in_a_network(tmp_path: Path):
    """The interpreter runs the tracker; the loop plays the planner handing on waypoints."""
    path = tmp_path / "square.yaml"
    path.write_text(SQUARE_NETWORK, encoding="utf-8")
    result = build(path)
    assert result.ir is not None, [d.message for d in result.diagnostics if d.is_error]
    network = Interpreter(result.ir)
    corners = [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0), (0.0, 0.0)]
    pose, leg, worst, dt = (0.0, -0.4, 0.5), 0, 0.0, 0.05
    for _ in range(int(60.0 / dt)):
        (ax, ay), (bx, by) = corners[leg], corners[leg + 1]
        if math.hypot(bx - pose[0], by - pose[1]) < 0.3:
            leg += 1
            if leg == len(corners) - 1:
                break
            continue
        outputs = network.step({"x": pose[0], "y": pose[1], "heading": pose[2],
                                "from_x": ax, "from_y": ay, "to_x": bx, "to_y": by})
        pose = move(pose, outputs["v"], outputs["omega"], dt)
        if leg > 0 or pose[0] > 1.5:  # once the start offset is made good
            worst = max(worst, _distance_to_segment(pose, (ax, ay), (bx, by)))
    assert leg == len(corners) - 1, f"stopped on leg {leg} at {pose}"
    assert worst < 0.35


FUSED_NETWORK = SQUARE_NETWORK.split("outputs:")[0].replace(
    "network: square_tour", "network: track_or_look") + """
  look_round:
    stimulation: 1
    outputs: {v: 0, omega: 0.6}
    rating: 0
    activity: 0.1 * iota
  fuse:
    fusion: weighted_average
    channels: [track, look_round]
    fuse: [v, omega]
    stimulation: 1
outputs:
  v: {from: fuse.v, unit: m/s}
  omega: {from: fuse.omega, unit: rad/s}
"""


def test_tracker_without_a_segment_stands_aside_in_a_fusion(tmp_path: Path):
    """No plan (a NaN segment): a command of 0 with activity 0, so the weighted average turns
    with the other channel, where 0 · NaN made the fused command NaN and the robot stand."""
    path = tmp_path / "fused.yaml"
    path.write_text(FUSED_NETWORK, encoding="utf-8")
    result = build(path)
    assert result.ir is not None, [d.message for d in result.diagnostics if d.is_error]
    network = Interpreter(result.ir)
    pose = {"x": 0.0, "y": 0.1, "heading": 0.0}
    segment = {"from_x": 0.0, "from_y": 0.0, "to_x": 3.0, "to_y": 0.0}
    planned = network.step({**pose, **segment})
    lost = network.step({**pose, **{name: math.nan for name in segment}})
    again = network.step({**pose, **segment})
    assert planned["v"] > 0.0 and planned["omega"] < 0.6
    assert lost == {"v": 0.0, "omega": pytest.approx(0.6)}
    assert again == planned


def _distance_to_segment(pose, a, b) -> float:
    ex, ey = b[0] - a[0], b[1] - a[1]
    t = min(1.0, max(0.0, ((pose[0] - a[0]) * ex + (pose[1] - a[1]) * ey) / (ex * ex + ey * ey)))
    return math.hypot(pose[0] - a[0] - t * ex, pose[1] - a[1] - t * ey)


# ------------------------------------------------------------------ polar histogram
ranges = st.one_of(st.floats(0.0, 5.0), st.just(math.inf), st.just(math.nan),
                   st.floats(-1.0, -1e-6))


def _scan_params(data, cls) -> dict:
    params = _params(data, cls.signature)
    # a scan spans at most a full turn
    beams = data.draw(st.integers(2, 40))
    params["angle_increment"] = data.draw(st.floats(-2 * math.pi / beams, 2 * math.pi / beams))
    params["beams"] = beams
    return params


def _steering_params(data) -> dict:
    return _scan_params(data, PolarHistogramSteering)


@pytest.mark.parametrize("cls", [PolarHistogramSteering, PotentialField, WallFollowing,
                                 SafetyCone], ids=lambda cls: cls.signature.name)
@settings(max_examples=200, deadline=None)
@given(data=st.data(), iota=iotas, other_iota=iotas)
def test_scan_behaviours_principles_one_and_three_and_rating_range(cls, data, iota,
                                                                   other_iota):
    params = _scan_params(data, cls)
    skill = cls(params)
    scan = np.array(data.draw(st.lists(ranges, min_size=params["beams"],
                                       max_size=params["beams"])))
    inputs = [scan] if cls is WallFollowing else [scan, data.draw(headings)]
    if cls is SafetyCone:
        inputs[1:] = [data.draw(st.floats(0.0, 2.0)), data.draw(headings)]
        twin = SafetyCone(params)  # P3 for a stateful skill: runs under other activations
        for _ in range(data.draw(st.integers(0, 4))):
            scan_before = np.array(data.draw(st.lists(ranges, min_size=params["beams"],
                                                      max_size=params["beams"])))
            before = [scan_before, *inputs[1:]]
            _cycle(skill, before, data.draw(iotas), 0.02)
            _cycle(twin, before, data.draw(iotas), 0.02)
    else:
        twin = skill
    first = _cycle(skill, inputs, iota, 0.02)
    second = _cycle(twin, inputs, other_iota, 0.02)
    assert 0.0 <= first[-1] <= 1.0
    assert 0.0 <= first[-2] <= iota  # P1
    assert first[-1] == second[-1] and first[:2] == second[:2]  # P3
    if cls is SafetyCone:  # the plan's speed, slowed down or stopped
        assert 0.0 <= first[0] <= inputs[1]
    else:
        assert 0.0 <= first[0] <= params["speed"]
    if cls is PolarHistogramSteering:
        assert abs(first[1]) <= params["omega_max"]
    elif cls is PotentialField:
        assert abs(first[1]) <= params["turn_gain"] * math.pi
    elif cls is WallFollowing:
        assert abs(first[1]) <= max(params["max_rate"], params["search_rate"])


@settings(max_examples=200, deadline=None)
@given(data=st.data(), iota=iotas)
def test_field_goal_state_activity_is_the_activation(data, iota):
    """P2: wherever the field is strong (r = 0) the activity is ι."""
    params = _scan_params(data, PotentialField)
    skill = PotentialField(params)
    scan = np.array(data.draw(st.lists(ranges, min_size=params["beams"],
                                       max_size=params["beams"])))
    inputs = [scan, data.draw(headings)]
    rating = skill.target_rating(inputs)
    assert skill.activity(inputs, iota, rating) == iota
    open_scan = [np.full(params["beams"], math.inf), data.draw(headings)]
    rating = skill.target_rating(open_scan)
    if params["goal_gain"] > params["stall_force"] * (1.0 + 1e-9):
        assert rating <= 1e-12  # the pull alone, |F_g| = goal_gain up to rounding
    elif params["goal_gain"] < params["stall_force"] * (1.0 - 1e-9):
        assert rating == 1.0  # a pull too weak to have a direction


@settings(max_examples=200, deadline=None)
@given(data=st.data(), iota=iotas)
def test_steering_goal_state_is_inactive(data, iota):
    """P2: when the goal bearing is free (r = 0) the activity is 0 whatever the scan."""
    params = _steering_params(data)
    skill = PolarHistogramSteering(params)
    scan = np.array(data.draw(st.lists(ranges, min_size=params["beams"],
                                       max_size=params["beams"])))
    inputs = [scan, data.draw(headings)]
    rating = skill.target_rating(inputs)
    if rating == 0.0:
        assert skill.activity(inputs, iota, rating) == 0.0
    # an open scan always is a goal state for a goal inside it
    skill.params["gap"] = 0.0
    open_scan = [np.full(params["beams"], math.inf), skill._beams.angles[-1]]
    assert skill.target_rating(open_scan) == 0.0
    assert skill.activity(open_scan, iota, 0.0) == 0.0


@settings(max_examples=100, deadline=None)
@given(data=st.data(), iota=iotas)
def test_wall_following_activity_is_the_activation(data, iota):
    """P2 (and P1): a = ι in every state, the goal state (r = 0) among them."""
    params = _scan_params(data, WallFollowing)
    skill = WallFollowing(params)
    scan = np.array(data.draw(st.lists(ranges, min_size=params["beams"],
                                       max_size=params["beams"])))
    rating = skill.target_rating([scan])
    assert skill.activity([scan], iota, rating) == iota


@settings(max_examples=200, deadline=None)
@given(points=st.lists(st.tuples(st.integers(-500, 500), st.integers(-500, 500)).map(
    lambda p: (p[0] / 100.0, p[1] / 100.0)), min_size=3, max_size=12))
def test_moment_direction_is_the_regression_line_of_mapping(points):
    """The principal axis is the line of `mapping.lines.regression_line` (its roots of 5.15).

    Coordinates on a 1 cm grid: regression_line's quadratic formula divides by 4a², which
    underflows for subnormal correlations.
    """
    from ib2c.library.mapping.lines import regression_line

    xs, ys = np.array(points).T
    dx, dy = xs - xs.mean(), ys - ys.mean()
    sxx, sxy, syy = float(dx @ dx), float(dx @ dy), float(dy @ dy)
    if sxx + syy < 1e-6 or abs(sxx - syy) + abs(sxy) < 1e-6 * (sxx + syy):
        return  # (nearly) one point, or isotropic: every direction fits equally
    ours = moment_direction(sxx, sxy, syy)
    theirs = regression_line(points).direction
    assert -math.pi / 2 < ours <= math.pi / 2
    difference = math.remainder(ours - theirs, math.pi)
    assert abs(difference) < 1e-6
    # and it is the principal axis of the scatter
    assert abs(math.remainder(ours - 0.5 * math.atan2(2 * sxy, sxx - syy), math.pi)) < 1e-6


@settings(max_examples=200, deadline=None)
@given(data=st.data(), iota=iotas)
def test_cone_goal_state_is_inactive(data, iota):
    """P2: with nothing in the way (r = 0) the activity is 0, whatever the plan."""
    params = _scan_params(data, SafetyCone)
    skill = SafetyCone(params)
    inputs = [np.full(params["beams"], math.inf), data.draw(st.floats(0.0, 2.0)),
              data.draw(headings)]
    rating = skill.target_rating(inputs)
    assert rating == 0.0 and skill.activity(inputs, iota, rating) == 0.0


def test_cone_correction_fades_with_the_hold_time():
    skill = SafetyCone({"beams": 3, "first_angle": -0.2, "angle_increment": 0.2,
                        "hold_time": 0.5})
    blocked, free = [np.array([math.inf, 0.8, math.inf]), 0.5, 0.0], \
        [np.full(3, math.inf), 0.5, 0.0]
    first = _cycle(skill, blocked, 1.0, 0.1)
    later = [_cycle(skill, free, 1.0, 0.1)[1] for _ in range(3)]
    assert first[1] == pytest.approx(1.0 - 0.8 / 1.2)
    assert later == pytest.approx([first[1] * math.exp(-0.2 * k) for k in (1, 2, 3)])


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_wandering_principles_over_runs(data):
    """P1 and the rating range each cycle; P3: a run under other activations rates and
    decides the same; P2: at the goal (r = 0) a = ι."""
    params = _scan_params(data, WanderingStandpoint)
    first, second = WanderingStandpoint(params), WanderingStandpoint(params)
    beams = params["beams"]
    for _ in range(data.draw(st.integers(1, 10))):
        scan = np.array(data.draw(st.lists(ranges, min_size=beams, max_size=beams)))
        inputs = [scan, *(data.draw(coordinates) for _ in range(2)), data.draw(headings),
                  *(data.draw(coordinates) for _ in range(2))]
        iota, other = data.draw(iotas), data.draw(iotas)
        a = _cycle(first, inputs, iota, 0.05)
        b = _cycle(second, inputs, other, 0.05)
        assert 0.0 <= a[-1] <= 1.0 and 0.0 <= a[-2] <= iota
        assert a[-1] == b[-1] and a[:2] == b[:2] and first.memory == second.memory
        assert 0.0 <= a[0] <= params["speed"]
    at_goal = [np.full(beams, math.inf), 1.0, 2.0, 0.3, 1.0, 2.0]
    iota = data.draw(iotas)
    assert _cycle(first, at_goal, iota, 0.05)[-2:] == [iota, 0.0]


def test_steering_aims_inside_the_valley_not_at_its_edge():
    """With gap g the chosen beam lies g/2 inside the last free beam of its valley."""
    degree = math.pi / 180.0
    skill = PolarHistogramSteering({"beams": 181, "first_angle": -90 * degree,
                                    "angle_increment": degree, "gap": 20 * degree,
                                    "horizon": 1.0})
    scan = np.full(181, math.inf)
    scan[60:121] = 0.5  # blocked from −30° to +30°
    direction, deviation = skill.steering([scan, 0.0])
    # the free runs end at ∓31°; 10° inside them, and both equally far from the goal
    assert abs(math.degrees(direction)) == pytest.approx(41.0)
    assert deviation == pytest.approx(41 * degree)
    skill.params["gap"] = 0.0
    assert math.degrees(skill.steering([scan, 0.0])[0]) == pytest.approx(-31.0)


def test_behaviour_skill_ports_check_shapes(tmp_path: Path):
    text = """ib2c: 1
network: shapes
dt: 0.05
inputs:
  scan: {unit: m, shape: [5]}
  goal: {unit: rad}
behaviours:
  steer:
    skill: navigation.polar_histogram
    stimulation: 1
    inputs: {ranges: goal, goal_bearing: goal}
  turn:
    skill: behaviour.turn_to_bearing
    stimulation: 1
    inputs: {bearing: scan}
outputs:
  w: {from: turn.omega, unit: rad/s}
"""
    path = tmp_path / "shapes.yaml"
    path.write_text(text, encoding="utf-8")
    errors = [d for d in build(path).diagnostics if d.is_error and d.code != "E208"]
    assert [e.code for e in errors] == ["E213", "E213"]  # E208: the units do not fit either
    assert "is a vector, but `goal` is a scalar" in errors[0].message
    assert "is a scalar, but `scan` is a vector of 5" in errors[1].message


DOORWAY_NETWORK = """
ib2c: 1
network: doorway
dt: 0.05
inputs:
  scan: {unit: m, shape: [181]}
  goal_bearing: {unit: rad}
behaviours:
  steer:
    skill: navigation.polar_histogram
    stimulation: 1
    inputs: {ranges: scan, goal_bearing: goal_bearing}
    params: {horizon: 1.0, gap: 0.8, speed: 0.4, beta_max: 0.6, omega_max: 1.5,
             body_radius: 0.2}
outputs:
  v: {from: steer.v, unit: m/s}
  omega: {from: steer.omega, unit: rad/s}
"""


def test_histogram_steering_passes_the_doorway_of_two_rooms(tmp_path: Path):
    """Blocked toward the goal by the middle wall, the valley of the doorway leads through."""
    world = load_world("examples/worlds/two_rooms.yaml")
    walls = [(*w.start, *w.end) for w in world.walls]
    path = tmp_path / "doorway.yaml"
    path.write_text(DOORWAY_NETWORK, encoding="utf-8")
    result = build(path)
    assert result.ir is not None, [d.message for d in result.diagnostics if d.is_error]
    network = Interpreter(result.ir)
    angles = np.radians(np.arange(-90.0, 90.5, 1.0))
    goal, pose, dt = (5.5, 2.0), (1.0, 1.0, 0.0), 0.05
    nearest = math.inf
    for _ in range(int(60.0 / dt)):
        if math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.3:
            break
        bearing = math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - pose[2]
        outputs = network.step({"scan": scan(pose, angles, walls, 8.0).tolist(),
                                "goal_bearing": bearing})
        pose = move(pose, outputs["v"], outputs["omega"], dt)
        nearest = min(nearest, clearance(pose[:2], walls))
    assert math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.3, f"stuck at {pose}"
    assert nearest > 0.2  # the body (radius 0.2 m) never touched a wall


def _network(tmp_path: Path, name: str, skill: str, inputs: dict[str, str], params: str):
    """An interpreter for a one-behaviour network driving (v, omega) from a skill."""
    declared = "\n".join(f"  {key}: {shape}" for key, shape in inputs.items())
    connected = ", ".join(f"{key}: {key}" for key in inputs)
    text = f"""ib2c: 1
network: {name}
dt: 0.05
inputs:
{declared}
behaviours:
  drive:
    skill: {skill}
    stimulation: 1
    inputs: {{{connected}}}
    params: {params}
outputs:
  v: {{from: drive.v, unit: m/s}}
  omega: {{from: drive.omega, unit: rad/s}}
  rating: {{from: drive.target_rating}}
"""
    path = tmp_path / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    result = build(path)
    assert result.ir is not None, [d.message for d in result.diagnostics if d.is_error]
    return Interpreter(result.ir)


@pytest.mark.parametrize("obstacle_gain, passes", [(0.02, True), (0.005, False)])
def test_potential_field_passes_a_wall_or_reports_its_local_minimum(tmp_path, obstacle_gain,
                                                                    passes):
    """Strong enough, the push leads past a wall segment; too weak, the robot stalls in front
    of it, and the rating rises toward 1 so that a network can hand over."""
    network = _network(tmp_path, "field", "navigation.potential_field",
                       {"ranges": "{unit: m, shape: [181]}", "goal_bearing": "{unit: rad}"},
                       f"{{obstacle_gain: {obstacle_gain}, influence: 1.0, speed: 0.4}}")
    walls = box(0.0, 0.0, 6.0, 4.0) + [(3.0, 1.6, 3.0, 2.5)]
    angles = np.radians(np.arange(-90.0, 90.5, 1.0))
    goal, pose, dt, nearest, outputs = (5.0, 2.3), (1.0, 2.0, 0.0), 0.05, math.inf, {}
    for _ in range(int(40.0 / dt)):
        if math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.3:
            break
        bearing = math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - pose[2]
        outputs = network.step({"ranges": scan(pose, angles, walls, 8.0).tolist(),
                                "goal_bearing": bearing})
        pose = move(pose, outputs["v"], outputs["omega"], dt)
        nearest = min(nearest, clearance(pose[:2], walls))
    reached = math.hypot(goal[0] - pose[0], goal[1] - pose[1]) < 0.3
    assert reached is passes, pose
    assert nearest > 0.15
    if not passes:
        assert pose[0] < 3.0 and outputs["rating"] > 0.9


def test_wall_following_goes_round_a_room_at_its_distance(tmp_path):
    network = _network(tmp_path, "walls", "navigation.wall_following",
                       {"ranges": "{unit: m, shape: [72]}"},
                       "{first_angle: -3.141592653589793, angle_increment: 0.0872664625997, "
                       "distance: 0.6, front_distance: 0.7}")
    room = box(0.0, 0.0, 4.0, 3.0)
    angles = -math.pi + 0.0872664625997 * np.arange(72)
    pose, dt, distances = (1.0, 2.4, 0.0), 0.05, []
    for cycle in range(int(60.0 / dt)):
        outputs = network.step({"ranges": scan(pose, angles, room, 8.0).tolist()})
        pose = move(pose, outputs["v"], outputs["omega"], dt)
        if cycle * dt > 10.0:  # once it has settled on the wall
            distances.append(clearance(pose[:2], room))
    assert abs(pose[2]) > 2 * math.pi  # at least one lap, turning at every inside corner
    assert 0.4 < min(distances) and max(distances) < 0.75
