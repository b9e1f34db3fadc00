"""FastSLAM on lists against its C++ twin (to the bit) and the numpy filter (to rounding).

`slam.fastslam` runs `fastslam_lists.ListFastSlam`, which computes the C++ header's
operations in their order with the header's sin/cos and atan2 (`fastslam_trig`) and noise
(`counter_draws`): every output of a drive must equal the C++ `FastSlamModule`'s bit for bit,
with numpy buffers (as the interpreter steps it) and with lists in an interpreter where numpy
cannot be imported (as a generated controller steps it). The numpy `FastSlam` sums, takes
logarithms and angles in its own ways and agrees to rounding. Example 09's generated Python,
numpy blocked, replays a simulated run to the bit of the compiled controller.
"""

from __future__ import annotations

import json
import math
import random
import subprocess
import sys

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.slam import fastslam_trig
from ib2c.library.slam.counter_draws import normal_pair_of_key, stream_key_int
from ib2c.library.slam.counter_noise import counter_normals, counter_uniform, counter_uniform_of
from ib2c.library.slam.fastslam import FastSlam
from ib2c.library.slam.fastslam_lists import LANDMARK_FIELDS, ListFastSlam, wrap
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.skill_vectors import run_cpp, run_python, run_python_without_numpy
from tests.test_codegen_support import ROOT, CppController, same_bits
from tests.test_slam_fastslam import CPP_TRIG

needs_compiler = pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
SIZES = {"observations": 5, "particles": 100, "landmarks": 10}  # example 09's
SIGNATURE = registry.signature("slam.fastslam")


def _same_rows(got: list[list[float]], want: list[list[float]]) -> list[tuple[int, int]]:
    """(step, value) wherever two runs' rows differ in a bit (NaN equals NaN)."""
    assert len(got) == len(want)
    return [(step, k) for step, (a, b) in enumerate(zip(got, want, strict=True))
            for k, (x, y) in enumerate(zip(a, b, strict=True)) if not same_bits(x, y)]


def drive(steps: int, seed: int, observations: int = 5, slots: int = 10) -> list[dict]:
    """Steps of a robot among `slots` landmarks: odometry, the nearest seen with noise.

    Now and then the odometry is missing (NaN), a slot holds no observation (NaN range, id
    −1) or an id that names no slot (2.5, 99, NaN), and an observation repeats the first
    landmark of its step (which splits the batch of distinct landmarks).
    """
    rng = random.Random(seed)
    marks = [(rng.uniform(-5, 5), rng.uniform(-5, 5)) for _ in range(slots)]
    x = y = theta = 0.0
    result = []
    for _ in range(steps):
        v, omega = 0.3 + rng.uniform(-0.1, 0.1), rng.uniform(-0.6, 0.6)
        if rng.random() < 0.03:
            v = omega = math.nan
        else:
            x += 0.1 * v * math.cos(theta)
            y += 0.1 * v * math.sin(theta)
            theta = math.remainder(theta + 0.1 * omega, 2.0 * math.pi)
        nearest = sorted(range(slots), key=lambda k: math.hypot(marks[k][0] - x,
                                                                marks[k][1] - y))
        ranges, bearings, ids = [], [], []
        for k in nearest[:observations]:
            dx, dy = marks[k][0] - x, marks[k][1] - y
            if math.hypot(dx, dy) > 4.0 or rng.random() < 0.1:
                ranges.append(math.nan)
                bearings.append(0.0)
                ids.append(-1.0)
                continue
            ranges.append(math.hypot(dx, dy) + rng.gauss(0.0, 0.05))
            bearings.append(math.remainder(math.atan2(dy, dx) - theta + rng.gauss(0.0, 0.02),
                                           2.0 * math.pi))
            ids.append(float(k) if rng.random() > 0.03 else rng.choice([2.5, 99.0, math.nan]))
        if rng.random() < 0.1 and not math.isnan(ranges[0]):
            ranges[-1], bearings[-1], ids[-1] = ranges[0] + 0.01, bearings[0], ids[0]
        result.append({"inputs": {"v": v, "omega": omega, "ranges": ranges,
                                  "bearings": bearings, "ids": ids}})
    return result


CASES = {
    "known, low variance": {"seed": 4.0, "speed_sigma": 0.05, "turn_rate_sigma": 0.15,
                            "range_sigma": 0.05, "bearing_sigma": 0.02},
    "known, the book's rule": {"seed": 9.0, "resampling": 1.0, "range_sigma": 0.05,
                               "bearing_sigma": 0.02},
    "unknown association": {"seed": 2.0, "association": 1.0, "range_sigma": 0.05,
                            "bearing_sigma": 0.02, "turn_rate_sigma": 0.02,
                            "new_landmark_likelihood": 1e-3},
}


@needs_compiler
@pytest.mark.parametrize("name", list(CASES))
def test_the_skill_computes_the_cpp_module_bit_for_bit(name) -> None:
    case = {"name": name, "params": CASES[name], "sizes": SIZES, "dt": 0.1,
            "steps": drive(150, seed=len(name))}
    cpp = run_cpp(SIGNATURE, case)
    assert _same_rows(run_python(SIGNATURE, case), cpp) == []
    (lists,) = run_python_without_numpy(SIGNATURE, [case])
    assert _same_rows(lists, cpp) == []
    # the drive resamples, and the estimate moves (the comparison is not of constants)
    assert min(row[-1] for row in cpp) < 0.5 * SIZES["particles"]
    assert len({row[0] for row in cpp}) > 100


@needs_compiler
def test_a_landmark_at_the_pose_gives_the_cpp_nans_without_raising() -> None:
    """Range 0 twice from a pose that does not move: q = 0, 1/q = ∞, NaN weights (C++)."""
    steps = [{"inputs": {"v": 0.0, "omega": 0.0, "ranges": [0.0], "bearings": [0.0],
                         "ids": [0.0]}}] * 3
    case = {"name": "at the pose", "params": {"speed_sigma": 0.0, "turn_rate_sigma": 0.0},
            "sizes": {"observations": 1, "particles": 3, "landmarks": 2}, "dt": 0.1,
            "steps": steps}
    cpp = run_cpp(SIGNATURE, case)
    assert any(math.isnan(value) for value in cpp[1])
    assert _same_rows(run_python(SIGNATURE, case), cpp) == []


@needs_compiler
def test_sin_cos_and_atan2_are_the_header_s_to_the_bit() -> None:
    rng = random.Random(11)
    xs = ([rng.uniform(-20.0, 20.0) for _ in range(3000)]
          + [rng.uniform(-1e-3, 1e-3) for _ in range(300)]
          + [0.0, -0.0, math.pi, -math.pi, math.pi / 2, 1e3, -1e3, 1000.5, 1e-300, -5e-324,
             math.inf, math.nan])
    ys = [rng.gauss(0.0, 10.0) for _ in range(len(xs) - 6)] + [0.0, -0.0, 1e-300, math.inf,
                                                               -3.0, math.nan]
    got = run_numbers(compile_cpp(CPP_TRIG), [[x, y] for x, y in zip(xs, ys, strict=True)])
    libm_differs = 0
    for x, y, (sine, cosine, angle) in zip(xs, ys, got, strict=True):
        ours = (*fastslam_trig.sin_cos(x), fastslam_trig.atan2(y, x))
        assert all(same_bits(a, b) for a, b in zip(ours, (sine, cosine, angle), strict=True)), x
        if math.isfinite(x):
            libm = (math.sin(x), math.cos(x), math.atan2(y, x))
            libm_differs += any(not same_bits(a, b) for a, b in zip(libm, ours, strict=True))
    assert libm_differs > 100  # math's last bits would not do


def test_the_draws_are_counter_noise_s() -> None:
    particles = np.arange(64, dtype=np.uint64)
    uniforms = counter_uniform(5, 17, particles, 2)
    assert [counter_uniform_of(5, 17, m, 2) for m in range(64)] == uniforms.tolist()
    first, second = counter_normals(5, 17, particles, 0)
    key = stream_key_int(5, 17)
    for m in range(64):  # numpy's log, cos and sin round on their own: within a few ulp
        a, b = normal_pair_of_key(key, m, 0)
        assert a == pytest.approx(float(first[m]), rel=1e-15, abs=1e-15)
        assert b == pytest.approx(float(second[m]), rel=1e-15, abs=1e-15)


def test_wrap_keeps_inside_angles_and_turns_outside_ones_in() -> None:
    assert wrap(math.pi) == math.pi and wrap(-math.pi) == math.pi and wrap(-0.5) == -0.5
    for angle in (3.5, -3.5, 7.0, -20.0, 1e4):
        wrapped = wrap(angle)
        assert -math.pi < wrapped <= math.pi
        assert math.remainder(wrapped - angle, 2.0 * math.pi) == pytest.approx(0.0, abs=1e-12)
    assert math.isnan(wrap(math.inf)) and math.isnan(wrap(math.nan))


@pytest.mark.parametrize("unknown", [False, True])
def test_the_list_filter_follows_the_numpy_filter_to_rounding(unknown) -> None:
    params = {"range_sigma": 0.05, "bearing_sigma": 0.02, "speed_sigma": 0.05,
              "turn_rate_sigma": 0.1, "seed": 3}
    lists, arrays = ListFastSlam(50, 10, **params), FastSlam(50, 10, **params)
    lists.reset(0.5, -0.2, 0.3)
    arrays.reset(0.5, -0.2, 0.3)
    resampled = 0
    for step in drive(80, seed=21):
        v, omega = step["inputs"]["v"], step["inputs"]["omega"]
        if math.isfinite(v):
            lists.predict(v, omega, 0.1)
            arrays.predict(v, omega, 0.1)
        else:
            lists.step += 1
            arrays.step += 1
        seen = [(r, b, int(k)) for r, b, k in zip(*(step["inputs"][n] for n in
                                                    ("ranges", "bearings", "ids")), strict=True)
                if math.isfinite(r) and k in range(10)]
        for r, b, k in seen:  # one at a time: no batch, whatever the ids
            if unknown:
                lists.observe_unknown(r, b)
                arrays.observe_unknown(r, b)
            else:
                lists.observe_many([r], [b], [k], 1)
                arrays.observe(r, b, k)
        weights, numpy_weights = lists.normalise(), arrays.normalise()
        assert weights == pytest.approx(numpy_weights.tolist(), rel=1e-9, abs=1e-12)
        assert lists.estimate(weights) == pytest.approx(arrays.estimate(numpy_weights),
                                                        abs=1e-9)
        assert [bytes(s) for s in lists.seen] == [bytes(s) for s in
                                                  arrays.seen.astype(np.uint8)]
        means = np.array(lists.maps).reshape(50, 10, LANDMARK_FIELDS)[:, :, :2]
        assert np.allclose(np.where(arrays.seen[:, :, None], means, 0.0),
                           np.where(arrays.seen[:, :, None], arrays.means, 0.0), atol=1e-9)
        effective = lists.effective_particles(weights)
        assert effective == pytest.approx(arrays.effective_particles(numpy_weights), rel=1e-9)
        if effective < 25:
            lists.resample_low_variance(weights)
            arrays.resample_low_variance(numpy_weights)
            resampled += 1
    assert resampled >= 5
    assert lists.x == pytest.approx(arrays.poses[:, 0].tolist(), abs=1e-9)


# --- example 09's controller ---------------------------------------------------------------

_REPLAY_WITHOUT_NUMPY = """
import json, sys
for name in ("numpy", "scipy", "z3", "pybullet", "pymunk", "matplotlib"):
    sys.modules[name] = None
from ib2c.library.slam.skills_fastslam import FastSlamSkill
calls = []
original = FastSlamSkill.step
def recorded(self, inputs, dt, outputs):
    original(self, inputs, dt, outputs)
    flat = lambda values: [repr(float(v)) for value in values
                           for v in (value if isinstance(value, list) else [value])]
    calls.append({{"params": {{k: repr(float(v)) for k, v in self.params.items()}},
                  "dt": dt, "inputs": flat(inputs), "outputs": flat(outputs)}})
FastSlamSkill.step = recorded
import {module} as controller
machine = controller.Controller()
rows = []
for values in json.loads(sys.stdin.read()):
    machine.step_values([float(v) for v in values])
    rows.append([repr(float(v)) for v in machine.row()])
print(json.dumps({{"rows": rows, "calls": calls}}))
"""


@needs_compiler
def test_example_09_s_generated_python_without_numpy_replays_the_cpp_controller(tmp_path):
    """A 20 s run of 09: the controller's trace and every FastSLAM call, against C++.

    The trace (wheel commands and behaviour signals) follows the FastSLAM pose through the
    goal's bearing and distance; the module's own inputs and outputs are compared as well,
    each call's inputs fed to the C++ FastSlamModule with the example's params.
    """
    from ib2c.cli.main import main
    from tests.idiom_runs import simulate

    run = simulate("09_fastslam", "09_fastslam/robot.yaml", "worlds/two_rooms_pillars.yaml",
                   seconds=20.0)
    inputs = [[float(v) for v in row] for row in run.result.inputs]
    assert main(["generate", str(ROOT / "examples" / "09_fastslam" / "network.yaml"),
                 "--lang", "python", "-o", str(tmp_path), "-q"]) == 0
    (path,) = tmp_path.glob("*.py")
    result = subprocess.run([sys.executable, "-c",
                             _REPLAY_WITHOUT_NUMPY.format(module=path.stem)],
                            input=json.dumps([[repr(v) for v in row] for row in inputs]),
                            cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    replay = json.loads(result.stdout)
    python = [[float(v) for v in row] for row in replay["rows"]]
    cpp = CppController(run.ir)
    try:
        compiled = []
        for values in inputs:
            cpp.step_values(values)
            compiled.append(cpp.row())
    finally:
        cpp.close()
    assert len(compiled) == 1000
    assert _same_rows(python, compiled) == []
    assert _same_rows([list(row) for row in run.result.trace], compiled) == []  # interpreter
    calls = replay["calls"]
    assert len(calls) == 200  # every 5 cycles
    params = {k: float(v) for k, v in calls[0]["params"].items()}
    sizes = {name: int(params.pop(name)) for name in ("observations", "particles", "landmarks")}
    assert sizes == {"observations": 5, "particles": 100, "landmarks": 10}
    names = [port.name for port in SIGNATURE.inputs]
    steps = []
    for call in calls:
        flat = [float(v) for v in call["inputs"]]
        ports = [flat[0:1], flat[1:2], flat[2:7], flat[7:12], flat[12:17]]
        steps.append({"inputs": {name: values if len(values) > 1 else values[0]
                                 for name, values in zip(names, ports, strict=True)}})
    case = {"name": "09", "params": params, "sizes": sizes, "dt": calls[0]["dt"],
            "steps": steps}
    fastslam = [[float(v) for v in call["outputs"]] for call in calls]
    assert _same_rows(fastslam, run_cpp(SIGNATURE, case)) == []
    assert len({row[0] for row in fastslam}) > 100  # the estimate moved
    assert sum(not math.isnan(row[3]) for row in fastslam) > 100  # landmarks were seen
