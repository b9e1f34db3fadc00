"""The drive-kinematics skills beyond their vectors: round trips, limits, live tuning, reset.

The shared vectors (tests/vectors/skills/kinematics.*.json) fix single values; these tests
check the properties every value must have: forward ∘ inverse is the identity on what a drive
can realise, the limits scale the body velocity as a whole, params are read every cycle,
`reset()` forgets the remembered steering angles, non-finite commands act as 0, and the C++
classes agree with the Python ones on random inputs and compile for float.
"""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.kinematics.drives import DRIVE_KINDS, drive_class, make_drive
from ib2c.library.kinematics.limits import CAR_LIKE_KINDS, finite_or_zero, limit_commands
from ib2c.library.kinematics.skill_support import TunableSteeredWheels
from ib2c.library.kinematics.steered_drives import SteeredWheelDrive
from ib2c.library.signature import SkillKind
from ib2c.runtime import binding
from tests.cpp_support import compile_cpp, have_compiler, run_numbers
from tests.skill_vectors import agree, cpp_program, flat_inputs, run_python

KINDS = (*DRIVE_KINDS, "generalized_omni")
FOUR = {"wheel_x": [0.4, -0.4, -0.4, 0.4], "wheel_y": [0.3, 0.3, -0.3, -0.3], "wheels": 4}
GEOMETRY = {
    "differential": {"track_width": 0.4, "wheel_radius": 0.05},
    "tricycle": {"wheelbase": 0.8, "wheel_radius": 0.12},
    "ackermann": {"wheelbase": 1.5, "wheel_radius": 0.3},
    "double_ackermann": {"wheelbase": 1.5, "wheel_radius": 0.3},
    "synchro": {"wheel_radius": 0.08},
    "omni_steered": {"wheel_distance": 0.35, "wheel_radius": 0.07, "wheel_angle1": 0.2},
    "mecanum": {"half_length": 0.3, "half_width": 0.2, "wheel_radius": 0.05},
    "omni_two_steered": {"wheel_distance": 0.45, "wheel_radius": 0.1},
    "generalized_omni": {**FOUR, "wheel_radius": 0.1},
}
STEERED = ("tricycle", "ackermann", "double_ackermann", "synchro", "omni_steered",
           "omni_two_steered", "generalized_omni")
RNG_SEED = 20240611


def inverse_module(kind: str, **params):
    cls = registry.lookup(f"kinematics.{kind}.inverse")
    return cls({**GEOMETRY[kind], **params})


def forward_module(kind: str, **params):
    cls = registry.lookup(f"kinematics.{kind}.forward")
    return cls({**GEOMETRY[kind], **params})


def buffers(module) -> tuple[list, list]:
    """Input and output lists of a module: vector ports as numpy arrays of their size."""
    size = int(module.params.get("wheels", 0))
    signature = module.signature
    inputs = [np.zeros(size) if p.shape else 0.0 for p in signature.inputs]
    outputs = [np.zeros(size) if p.shape else 0.0 for p in signature.outputs]
    return inputs, outputs


def flat(values: list) -> list[float]:
    out: list[float] = []
    for value in values:
        out += [float(v) for v in value] if isinstance(value, np.ndarray) else [float(value)]
    return out


def unflatten(module, values: list[float]) -> list:
    size = int(module.params.get("wheels", 0))
    result, k = [], 0
    for port in module.signature.inputs:
        if port.shape:
            result.append(np.array(values[k:k + size]))
            k += size
        else:
            result.append(float(values[k]))
            k += 1
    return result


def body_inputs(module, vx: float, vy: float, omega: float) -> list[float]:
    value = {"v": vx, "vx": vx, "vy": vy, "omega": omega}
    return [value[name] for name in module.signature.input_names]


def body_of(module, outputs: list) -> dict[str, float]:
    return dict(zip(module.signature.output_names, (float(v) for v in outputs), strict=True))


def run_inverse(module, vx: float, vy: float, omega: float) -> list[float]:
    inputs, outputs = buffers(module)
    module.step(body_inputs(module, vx, vy, omega), 0.02, outputs)
    return flat(outputs)


def run_forward(module, commands: list[float]) -> dict[str, float]:
    _, outputs = buffers(module)
    module.step(unflatten(module, commands), 0.02, outputs)
    return body_of(module, outputs)


def realisable(kind: str, rng: np.random.Generator) -> tuple[float, float, float]:
    """A random body velocity the drive can realise (no projection by its inverse)."""
    vx = float(rng.uniform(0.2, 1.0) * rng.choice([-1.0, 1.0]))
    vy = float(rng.uniform(-0.8, 0.8))
    omega = float(rng.uniform(-1.5, 1.5))
    if kind in ("differential", *CAR_LIKE_KINDS):
        return vx, 0.0, omega
    if kind == "synchro":
        return vx, vy, 0.0
    return vx, vy, omega


def test_every_drive_kind_has_an_inverse_and_a_forward_skill() -> None:
    for kind in KINDS:
        inverse = registry.signature(f"kinematics.{kind}.inverse")
        forward = registry.signature(f"kinematics.{kind}.forward")
        assert inverse.kind is SkillKind.ACTUATION, kind
        assert forward.kind is SkillKind.SENSING, kind
        assert inverse.output_names == forward.input_names, kind
        assert inverse.input_names == forward.output_names, kind
        assert inverse.cpp_header == forward.cpp_header == "ib2c/skills/kinematics_modules.hpp"
        if kind != "generalized_omni":
            track = {"track_width": 1.2} if kind in ("ackermann", "double_ackermann") else {}
            drive = make_drive(kind, **GEOMETRY[kind], **track)
            assert inverse.output_names == tuple(p.name for p in drive.commands), kind
            accepted = set(inspect.signature(drive_class(kind).__init__).parameters)
            geometry = {p.name for p in forward.params}
            assert geometry <= accepted, (kind, geometry - accepted)
        limits = {p.name for p in inverse.params} - {p.name for p in forward.params}
        assert limits == ({"max_wheel_rate", "max_steer"} if kind in CAR_LIKE_KINDS
                          else {"max_wheel_rate"}), kind
        assert all(math.isinf(p.default) for p in inverse.params if p.name in limits)
    assert registry.signature("kinematics.differential.inverse").input_names == ("v", "omega")
    assert registry.signature("kinematics.generalized_omni.inverse").output_names == (
        "steer", "speed")


@pytest.mark.parametrize("kind", KINDS)
def test_forward_undoes_inverse_on_what_the_drive_realises(kind: str) -> None:
    rng = np.random.default_rng(RNG_SEED)
    inverse, forward = inverse_module(kind), forward_module(kind)
    for _ in range(40):
        vx, vy, omega = realisable(kind, rng)
        body = run_forward(forward, run_inverse(inverse, vx, vy, omega))
        want = {"v": vx, "vx": vx, "vy": vy, "omega": omega}
        for name, value in body.items():
            assert value == pytest.approx(want[name], abs=1e-12), (kind, name, vx, vy, omega)


@pytest.mark.parametrize("kind", KINDS)
def test_rate_limit_scales_the_body_velocity_as_a_whole(kind: str) -> None:
    rng = np.random.default_rng(RNG_SEED + 1)
    limit = 4.0
    free, limited = inverse_module(kind), inverse_module(kind, max_wheel_rate=limit)
    forward = forward_module(kind)
    spin = [k for k, name in enumerate(flat_names(free)) if name.startswith(SPIN_NAMES)]
    scaled = 0
    for _ in range(40):
        vx, vy, omega = (3.0 * value for value in realisable(kind, rng))
        unlimited = run_inverse(free, vx, vy, omega)
        commands = run_inverse(limited, vx, vy, omega)
        peak = max(abs(unlimited[k]) for k in spin)
        assert max(abs(commands[k]) for k in spin) <= limit * (1 + 1e-12)
        factor = min(1.0, limit / peak)
        scaled += factor < 1.0
        body = run_forward(forward, commands)
        whole = run_forward(forward, unlimited)
        for name in body:  # same curvature and direction: every component scaled alike
            assert body[name] == pytest.approx(factor * whole[name], abs=1e-12), (kind, name)
    assert scaled > 10, "the limit was hardly ever active"


SPIN_NAMES = ("left", "right", "front_", "rear_", "speed")


def flat_names(module) -> list[str]:
    size = int(module.params.get("wheels", 0))
    names = []
    for port in module.signature.outputs:
        names += [f"{port.name}{i}" for i in range(size)] if port.shape else [port.name]
    return names


@pytest.mark.parametrize("kind", CAR_LIKE_KINDS)
def test_car_like_steering_is_clipped_and_the_speed_kept(kind: str) -> None:
    free, clipped = inverse_module(kind), inverse_module(kind, max_steer=0.3)
    for v, omega in ((0.5, 2.0), (0.5, -2.0), (-0.4, 1.0), (1.0, 0.05)):
        steer, speed = run_inverse(free, v, 0.0, omega)
        clipped_steer, clipped_speed = run_inverse(clipped, v, 0.0, omega)
        assert clipped_steer == min(max(steer, -0.3), 0.3)
        assert clipped_speed == speed


@pytest.mark.parametrize("kind", KINDS)
def test_non_finite_commands_act_as_zero(kind: str) -> None:
    module, reference = inverse_module(kind, max_wheel_rate=6.0), inverse_module(
        kind, max_wheel_rate=6.0)
    rng = np.random.default_rng(RNG_SEED + 2)
    for _ in range(30):
        body = list(realisable(kind, rng))
        spoiled = [value if rng.random() < 0.5 else float(rng.choice([math.nan, math.inf,
                                                                       -math.inf]))
                   for value in body]
        got = run_inverse(module, *spoiled)
        want = run_inverse(reference, *(v if math.isfinite(v) else 0.0 for v in spoiled))
        assert all(math.isfinite(v) for v in got), (kind, spoiled, got)
        assert got == want


@pytest.mark.parametrize("kind", KINDS)
def test_params_are_read_every_cycle(kind: str) -> None:
    inverse = inverse_module(kind)
    forward = forward_module(kind)
    vx, vy, omega = 0.4, (0.0 if kind in ("differential", *CAR_LIKE_KINDS) else 0.2), \
        (0.0 if kind == "synchro" else 0.3)
    before = run_inverse(inverse, vx, vy, omega)
    inverse.params["wheel_radius"] = 2.0 * inverse.params["wheel_radius"]
    after = run_inverse(inverse, vx, vy, omega)
    names = flat_names(inverse)
    for name, old, new in zip(names, before, after, strict=True):
        if name.startswith(SPIN_NAMES):
            assert new == pytest.approx(0.5 * old, rel=1e-14), (kind, name)
        else:
            assert new == old, (kind, name)  # steering does not depend on the radius
    body = run_forward(forward, before)
    forward.params["wheel_radius"] = 2.0 * forward.params["wheel_radius"]
    doubled = run_forward(forward, before)
    for name in body:
        assert doubled[name] == pytest.approx(2.0 * body[name], rel=1e-14, abs=1e-15)
    inverse.params["max_wheel_rate"] = 0.5 * max(abs(after[k]) for k, n in enumerate(names)
                                                 if n.startswith(SPIN_NAMES))
    limited = run_inverse(inverse, vx, vy, omega)
    assert max(abs(limited[k]) for k, n in enumerate(names) if n.startswith(SPIN_NAMES)) == \
        pytest.approx(inverse.params["max_wheel_rate"], rel=1e-14)


def test_generalized_omni_layout_is_tunable_live() -> None:
    live = inverse_module("generalized_omni")
    moved = {**GEOMETRY["generalized_omni"], "wheel_x": [0.6, -0.4, -0.4, 0.4]}
    fresh = registry.lookup("kinematics.generalized_omni.inverse")(moved)
    run_inverse(live, 0.3, 0.1, 0.5)
    live.params["wheel_x"][0] = 0.6
    assert run_inverse(live, 0.3, 0.1, 0.5) == run_inverse(fresh, 0.3, 0.1, 0.5)
    forward = forward_module("generalized_omni")
    commands = run_inverse(fresh, 0.3, 0.1, 0.5)
    forward.params["wheel_x"][0] = 0.6
    body = run_forward(forward, commands)
    assert [body["vx"], body["vy"], body["omega"]] == pytest.approx([0.3, 0.1, 0.5], abs=1e-12)


@pytest.mark.parametrize("kind", STEERED)
def test_steering_is_remembered_at_rest_and_forgotten_on_reset(kind: str) -> None:
    module = inverse_module(kind)
    moving = run_inverse(module, 0.2, 0.3, 0.4) if kind not in CAR_LIKE_KINDS else \
        run_inverse(module, 0.2, 0.0, 0.4)
    names = flat_names(module)
    steer = [k for k, name in enumerate(names) if name.startswith("steer")]
    assert any(moving[k] != 0.0 for k in steer)
    resting = run_inverse(module, 0.0, 0.0, 0.0)
    assert [resting[k] for k in steer] == [moving[k] for k in steer]
    assert all(resting[k] == 0.0 for k, name in enumerate(names) if k not in steer)
    module.reset()
    assert all(value == 0.0 for value in run_inverse(module, 0.0, 0.0, 0.0))


def test_a_wheel_at_the_icr_keeps_its_angle_alone() -> None:
    module = inverse_module("omni_two_steered")  # wheel 1 at (0, 0.45)
    first = run_inverse(module, 0.1, 0.2, 0.0)
    steer1, steer2, speed1, speed2 = run_inverse(module, 0.45, 0.0, 1.0)
    assert (steer1, speed1) == (first[0], 0.0)
    assert steer2 != first[1] and speed2 == pytest.approx(0.9 / 0.1)


def test_tunable_steered_wheels_match_the_library_drive() -> None:
    positions = [(0.4, 0.3), (-0.4, 0.3), (-0.2, -0.5)]
    library = SteeredWheelDrive(positions, wheel_radius=0.1)
    tunable = TunableSteeredWheels([0.0, 1.0, 2.0], [0.0, 0.0, 0.0], 0.3)
    tunable.configure([x for x, _ in positions], [y for _, y in positions], 0.1)
    rng = np.random.default_rng(RNG_SEED + 3)
    for _ in range(20):
        body = rng.uniform(-1.0, 1.0, 3)
        commands = library.inverse(*body)
        assert np.array_equal(tunable.inverse(*body), commands)
        assert tunable.forward(commands) == pytest.approx(library.forward(commands), abs=1e-14)


def test_limit_commands_scales_spin_rates_together_and_clips_steering() -> None:
    commands = [0.9, -8.0, 4.0, math.nan]
    limit_commands(commands, spin=(1, 2, 3), steer=(0,), max_wheel_rate=2.0, max_steer=0.5)
    assert commands[:3] == [0.5, -2.0, 1.0] and math.isnan(commands[3])
    untouched = [3.0, -1.0]
    assert limit_commands(untouched, (0, 1), (), 3.0, 0.1) == [3.0, -1.0]
    assert finite_or_zero(-math.inf) == 0.0 and finite_or_zero(-2.5) == -2.5


@pytest.mark.parametrize("kind", ["differential", "ackermann", "omni_steered"])
def test_binding_limits_through_the_library(kind: str) -> None:
    drive = {"differential": {"track_width": 0.4, "wheel_radius": 0.1},
             "ackermann": {"wheelbase": 0.6, "track_width": 0.4, "wheel_radius": 0.1},
             "omni_steered": {"wheel_distance": 0.25, "wheel_radius": 0.05}}[kind]
    robot = binding.RobotSpec.model_validate({
        "robot": "r", "drive": {"kind": kind, **drive}, "body": {"radius": 0.3},
        "limits": {"max_wheel_rate": 6.0, "max_steer": 0.4, "max_speed": 5.0,
                   "max_omega": 5.0}})
    actuation = binding.Actuation(robot, ("vx", "vy", "omega"))
    params = {k: v for k, v in drive.items() if k != "track_width" or kind == "differential"}
    limits = {"max_wheel_rate": 6.0, **({"max_steer": 0.4} if kind in CAR_LIKE_KINDS else {})}
    inverse = registry.lookup(f"kinematics.{kind}.inverse")({**params, **limits})
    for vx, vy, omega in ((1.5, 0.0, 2.0), (0.3, 0.6, -1.0), (-2.0, 0.0, 0.5)):
        got = actuation.commands({"vx": vx, "vy": vy, "omega": omega}).tolist()
        assert got == pytest.approx(run_inverse(inverse, vx, vy, omega), abs=1e-12)


# ---- C++ ------------------------------------------------------------------------------------

def random_case(kind: str, direction: str, rng: np.random.Generator) -> dict:
    """A case of random steps (inputs only) with occasional zero and non-finite commands."""
    signature = registry.signature(f"kinematics.{kind}.{direction}")
    params = {k: v for k, v in GEOMETRY[kind].items() if k != "wheels"}
    if direction == "inverse":
        params["max_wheel_rate"] = 9.0
        if kind in CAR_LIKE_KINDS:
            params["max_steer"] = 0.9
    steps = []
    for k in range(30):
        values = {}
        for port in signature.inputs:
            count = 4 if port.shape else 1
            numbers = list(rng.uniform(-2.0, 2.0, count))
            if k % 7 == 3:
                numbers = [0.0] * count
            if k % 11 == 5:
                numbers[0] = float(rng.choice([math.nan, math.inf, -math.inf]))
            values[port.name] = numbers if port.shape else numbers[0]
        steps.append({"inputs": values, "outputs": {}})
    return {"name": f"random {kind} {direction}", "params": params, "steps": steps}


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("direction", ["inverse", "forward"])
@pytest.mark.parametrize("kind", KINDS)
def test_cpp_agrees_with_python_on_random_steps(kind: str, direction: str) -> None:
    signature = registry.signature(f"kinematics.{kind}.{direction}")
    case = random_case(kind, direction, np.random.default_rng(RNG_SEED + len(kind)))
    exe = compile_cpp(cpp_program(signature, case), ("-ffp-contract=off",))
    cpp_rows = run_numbers(exe, [flat_inputs(signature, step) for step in case["steps"]])
    for index, (want, got) in enumerate(zip(run_python(signature, case), cpp_rows,
                                            strict=True)):
        assert all(agree(w, g, 1e-12) for w, g in zip(want, got, strict=True)), (index, want,
                                                                                  got)


FLOAT_PROGRAM = """#include "ib2c/skills/kinematics_modules.hpp"
#include <cstdio>
using namespace ib2c::kinematics;
template <class M>
void show(M module) {
  module.reset();
  using T = typename M::Inputs::value_type;
  typename M::Inputs in{};
  for (std::size_t k = 0; k < M::kInputs; ++k) in[k] = T(0.1 * double(k + 1));
  typename M::Outputs out{};
  module.step(in, T(0.02), out);
  for (std::size_t k = 0; k < M::kOutputs; ++k) std::printf("%.9g ", static_cast<double>(out[k]));
  std::printf("\\n");
}
template <class T>
void all() {
  show(DifferentialInverseModule<T>{}); show(DifferentialForwardModule<T>{});
  show(TricycleInverseModule<T>{}); show(TricycleForwardModule<T>{});
  show(AckermannInverseModule<T>{}); show(AckermannForwardModule<T>{});
  show(DoubleAckermannInverseModule<T>{}); show(DoubleAckermannForwardModule<T>{});
  show(SynchroInverseModule<T>{}); show(SynchroForwardModule<T>{});
  show(OmniSteeredInverseModule<T>{}); show(OmniSteeredForwardModule<T>{});
  show(MecanumInverseModule<T>{}); show(MecanumForwardModule<T>{});
  show(OmniTwoSteeredInverseModule<T>{}); show(OmniTwoSteeredForwardModule<T>{});
  GeneralizedOmniInverseModule<T, 4> inverse{};
  inverse.params.wheel_x = {T(0.4), T(-0.4), T(-0.4), T(0.4)};
  inverse.params.wheel_y = {T(0.3), T(0.3), T(-0.3), T(-0.3)};
  show(inverse);
  GeneralizedOmniForwardModule<T, 4> forward{};
  forward.params.wheel_x = inverse.params.wheel_x;
  forward.params.wheel_y = inverse.params.wheel_y;
  show(forward);
}
int main() {
  all<double>();
  all<float>();
}
"""


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_cpp_modules_compile_and_agree_for_float() -> None:
    rows = run_numbers(compile_cpp(FLOAT_PROGRAM), [[]])
    assert len(rows) == 36
    for double_row, float_row in zip(rows[:18], rows[18:], strict=True):
        assert float_row == pytest.approx(double_row, rel=1e-5, abs=1e-6)
