"""Scan skills beyond their shared vectors: the simulator's readings, the library, live params.

The vectors (`tests/vectors/skills/sensing.*.json`) fix the formulas; here the clearances are
held against `ib2c.runtime.readings` itself on random scans laid out as the sensor suite lays
them out, the feature skills against the library functions they follow, Python against C++ on
random, ragged and degenerate scans, and every skill against live param changes and reset.
"""

from __future__ import annotations

import importlib
import math
from types import SimpleNamespace

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.localization.angle_histogram import (
    angle_histogram,
    box_feature,
    heading_in_room,
    scan_to_points,
    wall_direction,
)
from ib2c.library.localization.safety_fence import FenceState, SafetyFence
from ib2c.library.localization.scan_edges import range_edges
from ib2c.library.localization.split_and_merge import extract_lines
from ib2c.runtime import readings as runtime_readings
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.skill_vectors import agree, case_sizes, python_params, run_cpp, run_python

SCAN_SKILLS = ("sensing.scan_clearances", "sensing.ring_clearances", "sensing.sector_clearance",
               "sensing.safety_fence", "sensing.wall_direction", "sensing.box_feature",
               "sensing.scan_edges", "sensing.wall_line")
BodySpec = importlib.import_module(runtime_readings.RobotSpec.__module__).BodySpec
SECTOR_OUTPUTS = ("front", "front_left", "left", "front_right", "right", "rear", "nearest")
READING_NAMES = {"nearest": "clearance"}


def make(name: str, **params):
    """A fresh module of skill `name` with `params` (sizes included), reset."""
    cls = registry.lookup(name)
    module = cls({**cls.signature.param_defaults(), **params})
    module.reset()
    return module


def run(module, ranges) -> list[float]:
    """The scalar outputs of one step (a vector output, the `sectors` repeat, left out)."""
    out: list = [np.zeros(p.shape[0]) if p.shape else 0.0 for p in module.signature.outputs]
    module.step([np.asarray(ranges, dtype=float)], 0.02, out)
    return [v for v, p in zip(out, module.signature.outputs, strict=True) if not p.shape]


def same(first: list[float], second: list[float]) -> bool:
    return all(agree(a, b, 0.0) for a, b in zip(first, second, strict=True))


def room_ranges(beams: int, directions: np.ndarray, origin: tuple[float, float],
                heading: float) -> np.ndarray:
    """Ranges from `origin` (world) with beam `directions` (body) in a 6 m × 4 m room."""
    world = directions + heading
    c, s = np.cos(world), np.sin(world)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (3.0 - origin[0]) / c, (-3.0 - origin[0]) / c)
        ty = np.where(s > 0, (2.0 - origin[1]) / s, (-2.0 - origin[1]) / s)
    return np.minimum(np.abs(tx), np.abs(ty))


# --- the simulator's readings -----------------------------------------------------------------

class _Suite:
    """What `Readings` asks of a sensor suite: beam end points and axes, laid out like it."""

    def __init__(self, origins: np.ndarray, axes: np.ndarray) -> None:
        self.origins, self.axes = origins, axes
        self.ranges = np.zeros(len(axes))
        self.values: dict[str, float] = {}
        self.vectors: dict[str, np.ndarray] = {}

    def points(self) -> tuple[np.ndarray, np.ndarray]:
        ends = self.origins + self.ranges[:, None] * np.column_stack(
            [np.cos(self.axes), np.sin(self.axes)])
        return ends, self.axes


def _readings(body, origins: np.ndarray, axes: np.ndarray):
    robot = SimpleNamespace(body=body, readings={}, sensors={})
    world = SimpleNamespace(goals=[], goal_tolerance=0.1, start=(0.0, 0.0, 0.0))
    suite = _Suite(origins, axes)
    return runtime_readings.Readings(robot, world, suite), suite


def _far_from_borders(axes: np.ndarray) -> bool:
    """No beam within 1e-9 rad of a sector border (where the simulator's rounding decides)."""
    borders = [b for _, sector in runtime_readings.default_sectors()[:-1] for b in sector]
    offsets = np.mod(axes[:, None] - np.array(borders)[None, :] + math.pi, 2 * math.pi) - math.pi
    return bool(np.all(np.abs(offsets) > 1e-9))


def _bodies(rng):
    radius = float(rng.uniform(0.1, 0.3))
    length, width = (float(v) for v in rng.uniform(0.2, 0.6, 2))
    return [(BodySpec(shape="circle", radius=radius), {"body_radius": radius}),
            (BodySpec(shape="box", length=length, width=width),
             {"body_half_length": 0.5 * length, "body_half_width": 0.5 * width})]


def test_scan_clearances_agree_with_the_simulator_readings_on_random_scans():
    rng = np.random.default_rng(20240611)
    checked = 0
    while checked < 40:
        beams = int(rng.integers(5, 400))
        fov = float(rng.uniform(0.5, 2 * math.pi - 0.1))
        pose = (float(rng.uniform(-0.3, 0.3)), float(rng.uniform(-0.2, 0.2)),
                float(rng.uniform(-math.pi, math.pi)))
        # the sensor suite's layout of a laser: linspace over the field of view plus the yaw
        axes = np.linspace(-0.5 * fov, 0.5 * fov, beams) + pose[2]
        if not _far_from_borders(axes):
            continue
        origins = np.tile(np.array(pose[:2]), (beams, 1))
        for body, body_params in _bodies(rng):
            readings, suite = _readings(body, origins, axes)
            module = make("sensing.scan_clearances", beams=beams, first_angle=-0.5 * fov,
                          angle_increment=fov / (beams - 1), mount_x=pose[0], mount_y=pose[1],
                          mount_yaw=pose[2], **body_params)
            for _ in range(3):
                suite.ranges = rng.uniform(0.05, 8.0, beams)
                expected = readings.compute(SimpleNamespace(pose=(0.0, 0.0, 0.0), time=0.0))
                got = dict(zip(SECTOR_OUTPUTS, run(module, suite.ranges), strict=True))
                for name, value in got.items():
                    reading = READING_NAMES.get(name, name)
                    if reading in expected:
                        assert value == pytest.approx(expected[reading], rel=1e-12, abs=1e-12)
                    else:  # the simulator offers no reading for a sector without beams
                        assert math.isnan(value), name
        checked += 1


def test_ring_clearances_agree_with_the_simulator_readings():
    rng = np.random.default_rng(7)
    checked = 0
    while checked < 20:
        count = int(rng.integers(3, 33))
        first, radius = float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(0.0, 0.3))
        axes = first + np.arange(count) * (2.0 * math.pi / count)
        if not _far_from_borders(axes):
            continue
        origins = np.column_stack([radius * np.cos(axes), radius * np.sin(axes)])
        for body, body_params in _bodies(rng):
            readings, suite = _readings(body, origins, axes)
            module = make("sensing.ring_clearances", count=count, first_angle=first,
                          ring_radius=radius, **body_params)
            suite.ranges = rng.uniform(0.2, 6.0, count)
            expected = readings.compute(SimpleNamespace(pose=(0.0, 0.0, 0.0), time=0.0))
            for name, value in zip(SECTOR_OUTPUTS, run(module, suite.ranges), strict=True):
                reading = READING_NAMES.get(name, name)
                if reading in expected:
                    assert value == pytest.approx(expected[reading], rel=1e-12, abs=1e-12)
                else:
                    assert math.isnan(value), name
        checked += 1


def test_a_beam_on_a_lower_border_counts_although_it_computes_just_below():
    # beam 23 of 37 from −90° every 5° is 25° − 1 ulp: the front_left sector (25°…70°) is
    # closed, so it still counts there, and in front too
    first, step = math.radians(-90.0), math.radians(5.0)
    assert first + 23 * step < math.radians(25.0)
    ranges = np.full(37, 4.0)
    ranges[23] = 1.0
    out = dict(zip(SECTOR_OUTPUTS, run(make("sensing.scan_clearances", beams=37,
                                            first_angle=first, angle_increment=step), ranges),
                   strict=True))
    assert out["front"] == out["front_left"] == pytest.approx(1.0, rel=1e-12)
    assert out["left"] == pytest.approx(4.0, rel=1e-12)


def test_nan_beams_are_ignored_and_a_sector_without_measurement_is_nan():
    module = make("sensing.sector_clearance", beams=5, first_angle=-0.2, angle_increment=0.1,
                  from_angle=-0.25, to_angle=0.25)
    assert run(module, [math.nan, 2.0, math.nan, 1.5, math.nan]) == [1.5]
    assert math.isnan(run(module, [math.nan] * 5)[0])
    assert run(module, [math.inf, math.nan, math.inf, -1.0, math.inf]) == [math.inf]


# --- the library functions the feature skills follow ----------------------------------------

def test_wall_direction_agrees_with_the_library_histogram():
    rng = np.random.default_rng(3)
    for _ in range(20):
        beams = int(rng.integers(90, 400))
        first, step = -math.pi, 2 * math.pi / beams
        directions = first + np.arange(beams) * step
        heading = float(rng.uniform(-math.pi, math.pi))
        origin = (float(rng.uniform(-2, 2)), float(rng.uniform(-1.5, 1.5)))
        ranges = room_ranges(beams, directions, origin, heading) + rng.normal(0, 0.003, beams)
        bin_width = math.radians(float(rng.choice([0.5, 1.0, 2.0])))
        pair = int(rng.integers(1, 6))
        module = make("sensing.wall_direction", beams=beams, first_angle=first,
                      angle_increment=step, step=float(pair), bin_width=bin_width)
        direction, room, support = run(module, ranges)
        histogram = angle_histogram(ranges, directions, pair, bin_width)
        expected = wall_direction(histogram, bin_width)
        assert direction == pytest.approx(expected, abs=1e-9)
        assert room == pytest.approx(heading_in_room(expected), abs=1e-9)
        peak = int(np.argmax(histogram))
        window = histogram[(peak + np.arange(-2, 3)) % len(histogram)].sum()
        assert support == pytest.approx(window / histogram.sum(), rel=1e-9)


def test_box_feature_agrees_with_the_library_on_room_scans():
    rng = np.random.default_rng(4)
    for _ in range(10):
        beams = 720
        first, step = -math.pi, 2 * math.pi / beams
        directions = first + np.arange(beams) * step
        heading = float(rng.uniform(-math.pi, math.pi))
        origin = (float(rng.uniform(-1.5, 1.5)), float(rng.uniform(-1.0, 1.0)))
        ranges = room_ranges(beams, directions, origin, heading)
        module = make("sensing.box_feature", beams=beams, first_angle=first,
                      angle_increment=step, bin_width=math.radians(0.5))
        direction, along, across = run(module, ranges)
        expected = box_feature(scan_to_points(ranges, directions), direction, 0.05)
        assert (along, across) == pytest.approx(expected, abs=1e-12)
        assert sorted((along, across)) == pytest.approx([4.0, 6.0], abs=0.11)


def test_scan_edges_count_the_runs_of_the_library_edges():
    rng = np.random.default_rng(5)
    for _ in range(30):
        beams = int(rng.integers(5, 200))
        ranges = np.repeat(rng.uniform(0.5, 5.0, beams // 4 + 1), 4)[:beams]
        ranges = ranges + rng.normal(0, 0.01, beams)
        module = make("sensing.scan_edges", beams=beams, first_angle=-1.0,
                      angle_increment=2.0 / beams, threshold=0.3)
        runs, nearest, bearing = run(module, ranges)
        flagged = range_edges(ranges, 0.3)
        assert runs == float(np.count_nonzero(np.diff(flagged) != 1) + (len(flagged) > 0))
        if len(flagged):
            index = flagged[np.argmin(ranges[flagged])]
            assert nearest == pytest.approx(ranges[index], rel=1e-12)
            assert bearing == pytest.approx(-1.0 + index * 2.0 / beams, abs=1e-12)
        else:
            assert math.isnan(nearest) and math.isnan(bearing)


def test_wall_line_is_the_nearest_library_segment():
    rng = np.random.default_rng(6)
    for _ in range(20):
        beams = 361
        first, step = -math.pi / 2, math.pi / 360
        directions = first + np.arange(beams) * step
        ranges = room_ranges(beams, directions, (float(rng.uniform(-2, 2)),
                                                 float(rng.uniform(-1.5, 1.5))),
                             float(rng.uniform(-math.pi, math.pi)))
        ranges = ranges + rng.normal(0, 0.005, beams)
        module = make("sensing.wall_line", beams=beams, first_angle=first,
                      angle_increment=step, max_gap=0.3, tolerance=0.05, min_length=0.0)
        distance, angle, length, count = run(module, ranges)
        points = scan_to_points(ranges, directions)
        segments = extract_lines(points, max_gap=0.3, tolerance=0.05, min_points=5)
        assert count == len(segments) > 0

        def reach(segment):
            start, end = np.array(segment.start), np.array(segment.end)
            along = end - start
            share = np.clip(-start @ along / (along @ along), 0.0, 1.0)
            return float(np.linalg.norm(start + share * along))

        best = min(segments, key=reach)
        gamma = best.direction
        assert distance == pytest.approx(abs(best.centroid[0] * math.sin(gamma)
                                             - best.centroid[1] * math.cos(gamma)), abs=1e-9)
        assert math.remainder(angle - gamma, math.pi) == pytest.approx(0.0, abs=1e-9)
        assert -math.pi / 2 < angle <= math.pi / 2
        assert length == pytest.approx(best.length, abs=1e-9)


def test_wall_line_side_selects_the_left_or_the_right_corridor_wall():
    beams = 181
    first, step = -math.pi / 2, math.pi / 180
    directions = first + np.arange(beams) * step
    with np.errstate(divide="ignore"):
        ranges = np.minimum(np.abs(np.where(np.sin(directions) > 0, 0.7, -1.1)
                                   / np.sin(directions)), 8.0)
    outputs = {side: run(make("sensing.wall_line", beams=beams, first_angle=first,
                              angle_increment=step, side=side, max_range=8.0), ranges)
               for side in (1.0, -1.0, 0.0)}
    assert outputs[1.0][0] == pytest.approx(0.7, abs=1e-9)
    assert outputs[-1.0][0] == pytest.approx(1.1, abs=1e-9)
    assert outputs[0.0][0] == pytest.approx(0.7, abs=1e-9) and outputs[0.0][3] == 2.0
    assert all(abs(out[1]) < 1e-9 for out in outputs.values())


def test_safety_fence_grades_like_the_library_fence():
    rng = np.random.default_rng(8)
    directions = np.radians(np.arange(-90.0, 90.5, 1.0)) + 0.003  # clear of the cone edges
    library = SafetyFence(0.6, 0.5, 1.5, directions)
    module = make("sensing.safety_fence", beams=181, first_angle=float(directions[0]),
                  angle_increment=math.radians(1.0))
    seen = set()
    for _ in range(200):
        ranges = rng.uniform(rng.uniform(0.3, 2.0), 4.0, 181)
        state, nearest_emergency, nearest_evade = run(module, ranges)
        expected = library.classify(ranges)
        seen.add(expected)
        assert state == float(expected)
        near = np.abs(directions) <= math.atan2(0.6, 1.0)
        assert nearest_emergency == pytest.approx(ranges[near].min(), rel=1e-12)
    assert seen == set(FenceState)


# --- Python and C++ on scans the vectors do not hold ----------------------------------------

def _ragged_scans(rng, beams: int) -> list[list[float]]:
    smooth = room_ranges(beams, np.linspace(-math.pi, math.pi, beams, endpoint=False),
                         (0.4, -0.3), 0.7)
    zigzag = [1.0 + 0.3 * (i % 2) for i in range(beams)]  # every point splits the line
    holes = [math.nan if i % 3 == 0 else r for i, r in enumerate(smooth)]
    wild = rng.uniform(-0.5, 9.0, beams).tolist()
    wild[::7] = [math.inf] * len(wild[::7])
    return [smooth.tolist(), zigzag, holes, wild, [0.0] * beams, [math.inf] * beams]


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("name", SCAN_SKILLS)
def test_python_and_cpp_agree_on_ragged_scans(name):
    signature = registry.signature(name)
    rng = np.random.default_rng(9)
    beams = 64
    first, step = (0.3, 2 * math.pi / beams) if name != "sensing.ring_clearances" else (0.3, 0.0)
    params = {"first_angle": first, "angle_increment": step, "mount_x": 0.05,
              "mount_yaw": 0.1, "body_radius": 0.1, "body_half_length": 0.2,
              "body_half_width": 0.15, "ring_radius": 0.1, "min_points": 3.0,
              "max_gap": 0.4, "tolerance": 0.02, "min_length": 0.1}
    case = {"name": "ragged", "params": {k: v for k, v in params.items() if signature.param(k)},
            "steps": [{"inputs": {"ranges": scan}, "outputs": {}}
                      for scan in _ragged_scans(rng, beams)]}
    if name == "sensing.ring_clearances":
        case["sizes"] = {"count": beams}
    python, cpp = run_python(signature, case), run_cpp(signature, case)
    for row_python, row_cpp in zip(python, cpp, strict=True):
        for a, b in zip(row_python, row_cpp, strict=True):
            assert agree(a, b, 1e-12), (row_python, row_cpp)


FLOAT_PROGRAM = r"""
#include <cmath>
#include <cstdio>
#include "ib2c/skills/scan_modules.hpp"
#include "ib2c/skills/feature_modules.hpp"
template <class Module>
void print(const typename Module::Inputs& in) {
  Module module{};
  module.params.first_angle = -1.2f;
  module.reset();
  typename Module::Outputs out{};
  module.step(in, 0.02f, out);
  for (float v : out) std::printf("%.9g ", static_cast<double>(v));
  std::printf("\n");
}
int main() {
  using namespace ib2c::skills;
  std::array<float, 13> in{};
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 1.5f / std::cos(-1.2f + 0.2f * i);
  print<ScanClearancesModule<float, 13>>(in);
  print<RingClearancesModule<float, 13>>(in);
  print<SectorClearanceModule<float, 13>>(in);
  print<ScanSafetyFenceModule<float, 13>>(in);
  print<WallDirectionModule<float, 13>>(in);
  print<BoxFeatureModule<float, 13>>(in);
  print<ScanEdgesModule<float, 13>>(in);
  print<WallLineModule<float, 13>>(in);
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_the_modules_compile_and_run_for_float():
    rows = run_numbers(compile_cpp(FLOAT_PROGRAM), [[]])
    ranges = [1.5 / math.cos(-1.2 + 0.2 * i) for i in range(13)]
    for name, row in zip(SCAN_SKILLS, rows, strict=True):
        size = "count" if name == "sensing.ring_clearances" else "beams"
        expected = run(make(name, **{size: 13, "first_angle": -1.2}), ranges)
        row = row[:len(expected)]  # the scalars; a `sectors` vector repeats them
        for a, b in zip(row, expected, strict=True):
            assert (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, rel=1e-4,
                                                                         abs=1e-4), name


# --- live params and reset ------------------------------------------------------------------

LIVE = {
    "sensing.scan_clearances": {"first_angle": -1.0, "body_radius": 0.3, "mount_x": 0.1},
    "sensing.ring_clearances": {"first_angle": 0.4, "ring_radius": 0.3, "body_half_length": 0.2,
                                "body_half_width": 0.1},
    "sensing.sector_clearance": {"from_angle": 0.2, "to_angle": 1.0, "angle_increment": 0.02},
    "sensing.safety_fence": {"width": 1.5, "evade_distance": 3.0, "mount_yaw": 0.2},
    "sensing.wall_direction": {"step": 5.0, "bin_width": 0.05, "mount_yaw": 0.3},
    "sensing.box_feature": {"projection_bin": 0.1, "first_angle": -2.0},
    "sensing.scan_edges": {"threshold": 0.05, "mount_x": 0.2},
    "sensing.wall_line": {"tolerance": 0.2, "min_length": 1.0, "side": -1.0},
}


@pytest.mark.parametrize("name", SCAN_SKILLS)
def test_live_param_changes_take_effect_at_the_next_step(name):
    size = "count" if name == "sensing.ring_clearances" else "beams"
    beams = 90
    directions = -math.pi / 2 + np.arange(beams) * (math.pi / 89)
    ranges = room_ranges(beams, directions, (0.5, 0.2), 0.4)
    base = {size: beams, "first_angle": -math.pi / 2, "angle_increment": math.pi / 89}
    module = make(name, **base)
    before = run(module, ranges)
    module.params.update(LIVE[name])
    after = run(module, ranges)
    fresh = run(make(name, **{**base, **LIVE[name]}), ranges)
    assert same(after, fresh)
    assert not same(before, after), "the changed params must change the outputs"


@pytest.mark.parametrize("name", SCAN_SKILLS)
def test_reset_gives_the_outputs_of_a_fresh_module(name):
    size = "count" if name == "sensing.ring_clearances" else "beams"
    rng = np.random.default_rng(10)
    scans = [rng.uniform(0.3, 5.0, 40) for _ in range(3)]
    module = make(name, **{size: 40})
    for scan in scans:
        run(module, scan)
    module.reset()
    assert same(run(module, scans[0]), run(make(name, **{size: 40}), scans[0]))


def test_signatures_take_the_scan_as_a_vector_port_of_their_size():
    for name in SCAN_SKILLS:
        signature = registry.signature(name)
        (port,) = signature.inputs
        (size,) = signature.sizes
        assert port.shape == (size.name,) and port.unit == "m"
        assert signature.kind.value == "sensing" and "§" in signature.doc
        assert all(p.unit for p in (*signature.outputs, *signature.params))
        case = {"steps": [{"inputs": {"ranges": [1.0] * 7}}]}
        assert case_sizes(signature, case) == {size.name: 7}
        assert set(python_params(signature, case, {size.name: 7})) \
            == {p.name for p in signature.params} | {size.name}
