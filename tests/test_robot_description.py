import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.robot_description import RobotSpec, load_robot, validate
from ib2c.designer.yaml_source import parse_text
from ib2c.library.kinematics.drives import DRIVE_KINDS

DRIVES = {
    "differential": {"track_width": 0.4, "wheel_radius": 0.05},
    "tricycle": {"wheelbase": 0.5, "wheel_radius": 0.08},
    "ackermann": {"wheelbase": 0.6, "track_width": 0.4, "wheel_radius": 0.1},
    "double_ackermann": {"wheelbase": 0.6, "track_width": 0.4, "wheel_radius": 0.1},
    "synchro": {"wheel_radius": 0.05},
    "omni_steered": {"wheel_distance": 0.25, "wheel_radius": 0.05},
    "mecanum": {"half_length": 0.25, "half_width": 0.2, "wheel_radius": 0.05},
    "omni_two_steered": {"wheel_distance": 0.25, "wheel_radius": 0.05},
}
# The body velocities each drive can realise (the rest is projected away by its inverse).
REALISABLE = {"differential": "vx omega", "tricycle": "vx omega", "ackermann": "vx omega",
              "double_ackermann": "vx omega", "synchro": "vx vy", "omni_steered": "vx vy omega",
              "mecanum": "vx vy omega", "omni_two_steered": "vx vy omega"}


def robot(kind: str) -> RobotSpec:
    return RobotSpec.model_validate({"robot": "r", "drive": {"kind": kind, **DRIVES[kind]},
                                     "body": {"radius": 0.3}})


def test_every_drive_kind_can_be_described():
    assert set(DRIVES) == set(DRIVE_KINDS) - {"generalized_omni"}


@pytest.mark.parametrize("kind", sorted(DRIVES))
@settings(max_examples=60, deadline=None)
@given(vx=st.floats(-1.0, 1.0), vy=st.floats(-1.0, 1.0), omega=st.floats(-2.0, 2.0))
def test_inverse_then_forward_round_trips(kind, vx, vy, omega):
    drive = robot(kind).kinematics()
    free = REALISABLE[kind].split()
    wanted = (vx if "vx" in free else 0.0, vy if "vy" in free else 0.0,
              omega if "omega" in free else 0.0)
    if kind in ("tricycle", "ackermann", "double_ackermann") and abs(wanted[0]) < 1e-3:
        wanted = (0.0, 0.0, 0.0) if kind != "tricycle" else wanted
    back = drive.forward(drive.inverse(*wanted))
    assert np.allclose(back, wanted, atol=1e-9), (kind, wanted, back)


def test_differential_wheel_rates_follow_from_the_geometry():
    # ψ = (v ∓ ω·b/2)/r with b = 0.4 m, r = 0.05 m.
    rates = robot("differential").kinematics().inverse(0.5, 0.0, 1.0)
    assert rates.tolist() == pytest.approx([(0.5 - 0.2) / 0.05, (0.5 + 0.2) / 0.05])


def test_unknown_key_is_reported_at_its_position_with_a_suggestion():
    text = ("robot: r\ndrive: {kind: differential, track_width: 0.3, wheel_radius: 0.05}\n"
            "body: {radius: 0.2}\nsensors:\n  laser: {type: laser, beems: 90}\n")
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text(text, "r.yaml"))
    [diagnostic] = error.value.diagnostics
    assert (diagnostic.code, diagnostic.line, diagnostic.column) == ("E102", 5, 24)
    assert diagnostic.hint == "did you mean `beams`?"


def test_drive_parameters_are_those_of_the_kind():
    text = "robot: r\ndrive: {kind: mecanum, track_width: 0.3, wheel_radius: 0.05}\n" \
           "body: {radius: 0.2}\n"
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text(text, "r.yaml"))
    codes = {(d.code, d.line) for d in error.value.diagnostics}
    assert ("E102", 2) in codes and ("E104", 2) in codes


def test_box_body_needs_its_dimensions():
    text = "robot: r\ndrive: {kind: synchro, wheel_radius: 0.05}\nbody: {shape: box, length: 1}\n"
    with pytest.raises(DiagnosticError) as error:
        validate(parse_text(text, "r.yaml"))
    assert error.value.diagnostics[0].line == 3


def test_body_extent_of_a_box():
    spec = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "synchro",
                                                            "wheel_radius": 0.05},
                                     "body": {"shape": "box", "length": 0.8, "width": 0.4}})
    assert spec.body.extent(0.0) == pytest.approx(0.4)
    assert spec.body.extent(math.pi / 2) == pytest.approx(0.2)
    assert spec.body.extent(math.atan2(0.2, 0.4)) == pytest.approx(math.hypot(0.4, 0.2))


@pytest.mark.parametrize("path", ["examples/robots/diff_small.yaml",
                                  "examples/robots/diff_explorer.yaml",
                                  "examples/01_turn_and_stop/robot.yaml",
                                  "examples/02_priority_arbitration/robot.yaml"])
def test_example_robots_load(path):
    assert load_robot(path).drive.kind == "differential"
