"""Drive kinematics: round trips, book worked numbers, errata, the make_drive contract."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library.kinematics.car_drives import (
    ackermann_wheel_angles,
    ackermann_wheel_speeds,
    double_ackermann_wheel_angles,
    double_ackermann_wheel_speeds,
    tricycle_rear_wheel_speeds,
)
from ib2c.library.kinematics.drives import DRIVE_KINDS, DriveKinematics, make_drive
from ib2c.library.kinematics.mecanum import MecanumDrive
from ib2c.library.kinematics.steered_drives import (
    OmniSteeredDrive,
    SteeredWheelDrive,
    cromsci_wheel_command,
    two_steered_wheels_from_icr,
)

PARAMS = {
    "differential": {"track_width": 0.5, "wheel_radius": 0.1},
    "tricycle": {"wheelbase": 1.1, "wheel_radius": 0.2},
    "ackermann": {"wheelbase": 2.5, "track_width": 1.4, "wheel_radius": 0.3},
    "double_ackermann": {"wheelbase": 2.0, "track_width": 1.2, "wheel_radius": 0.3},
    "synchro": {"wheel_radius": 0.1},
    "omni_steered": {"wheel_distance": 0.3, "wheel_radius": 0.1},
    "mecanum": {"half_length": 0.3, "half_width": 0.2, "wheel_radius": 0.05},
    "omni_two_steered": {"wheel_distance": 0.4, "wheel_radius": 0.1},
}
COMMAND_NAMES = {
    "differential": ["left", "right"],
    "tricycle": ["steer", "speed"],
    "ackermann": ["steer", "speed"],
    "double_ackermann": ["steer", "speed"],
    "synchro": ["steer", "speed"],
    "omni_steered": ["steer1", "steer2", "steer3", "speed1", "speed2", "speed3"],
    "mecanum": ["front_left", "front_right", "rear_left", "rear_right"],
    "omni_two_steered": ["steer1", "steer2", "speed1", "speed2"],
}
DOF = {"differential": 2, "tricycle": 2, "ackermann": 2, "double_ackermann": 2, "synchro": 2,
       "omni_steered": 3, "mecanum": 3, "omni_two_steered": 3}

speeds = st.floats(-3.0, 3.0, allow_nan=False)


def realisable(kind: str, vx: float, vy: float, omega: float) -> tuple[float, float, float]:
    """Project a velocity onto what the drive can do (vy = 0, or ω = 0 for synchro)."""
    if kind == "synchro":
        return vx, vy, 0.0
    if DOF[kind] == 2:
        if kind in ("ackermann", "double_ackermann") and abs(vx) < 0.05:
            vx = math.copysign(0.05, vx)
        return vx, 0.0, omega
    return vx, vy, omega


def test_catalogue_names_and_ports() -> None:
    assert DRIVE_KINDS == ("differential", "tricycle", "ackermann", "double_ackermann",
                           "synchro", "omni_steered", "mecanum", "omni_two_steered")
    for kind in DRIVE_KINDS:
        drive = make_drive(kind, **PARAMS[kind])
        assert isinstance(drive, DriveKinematics)
        assert drive.kind == kind
        assert [port.name for port in drive.commands] == COMMAND_NAMES[kind]
        assert all(port.unit in ("rad", "rad/s") for port in drive.commands)
        assert drive.dof() == DOF[kind]


@pytest.mark.parametrize("kind", DRIVE_KINDS)
@settings(max_examples=200, deadline=None)
@given(vx=speeds, vy=speeds, omega=speeds)
def test_inverse_then_forward_round_trips(kind: str, vx: float, vy: float,
                                          omega: float) -> None:
    drive = make_drive(kind, **PARAMS[kind])
    wanted = realisable(kind, vx, vy, omega)
    got = drive.forward(drive.inverse(*wanted))
    assert np.allclose(got, wanted, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("kind", DRIVE_KINDS)
def test_inverse_fills_the_callers_array(kind: str) -> None:
    drive = make_drive(kind, **PARAMS[kind])
    out = np.full(len(drive.commands), np.nan)
    assert drive.inverse(0.4, 0.0, 0.3, out=out) is out
    assert np.all(np.isfinite(out))
    with pytest.raises(ValueError):
        drive.inverse(0.4, 0.0, 0.3, out=np.zeros(len(drive.commands) + 1))


def test_make_drive_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="unknown drive kind"):
        make_drive("hovercraft")
    with pytest.raises(ValueError, match="unknown parameter"):
        make_drive("differential", track_width=0.5, wheel_radius=0.1, wheelbase=1.0)
    with pytest.raises(ValueError):
        make_drive("differential", track_width=0.5)
    with pytest.raises(ValueError):
        make_drive("mecanum", half_length=0.3, half_width=-0.2, wheel_radius=0.05)
    with pytest.raises(ValueError):
        make_drive("tricycle", wheelbase=math.inf, wheel_radius=0.1)


def test_non_holonomic_drives_drop_what_they_cannot_do() -> None:
    differential = make_drive("differential", **PARAMS["differential"])
    assert differential.forward(differential.inverse(1.0, 0.7, 0.2))[1] == 0.0
    synchro = make_drive("synchro", **PARAMS["synchro"])
    assert synchro.forward(synchro.inverse(1.0, 0.7, 0.2))[2] == 0.0


def test_steered_wheels_keep_their_angle_at_standstill() -> None:
    for kind in ("tricycle", "synchro", "omni_steered", "omni_two_steered"):
        drive = make_drive(kind, **PARAMS[kind])
        moving = drive.inverse(0.3, 0.0 if kind == "tricycle" else 0.4, 0.0).copy()
        resting = drive.inverse(0.0, 0.0, 0.0)
        steers = [i for i, p in enumerate(drive.commands) if p.name.startswith("steer")]
        speeds_ = [i for i, p in enumerate(drive.commands) if p.name.startswith("speed")]
        assert np.array_equal(resting[steers], moving[steers]), kind
        assert np.all(resting[speeds_] == 0.0), kind


def test_differential_worked_numbers() -> None:
    # Eq. 2.24 with r = 0.1 m, d = 0.25 m: ψ̇ = (5, 15) rad/s → ẋ = 1 m/s, θ̇ = 2 rad/s.
    drive = make_drive("differential", track_width=0.5, wheel_radius=0.1)
    assert drive.forward(np.array([5.0, 15.0])) == pytest.approx((1.0, 0.0, 2.0))


def test_tricycle_book_vector_and_erratum() -> None:
    # K9: l = 1 m, d = 0.3 m, φ = 30°, v' = 1 m/s → v = 0.866025404, ω = 0.5 rad/s.
    drive = make_drive("tricycle", wheelbase=1.0, wheel_radius=0.5)
    vx, _, omega = drive.forward(np.array([math.radians(30), 2.0]))
    assert (vx, omega) == pytest.approx((0.866025404, 0.5), abs=1e-9)
    left, right = tricycle_rear_wheel_speeds(1.0, math.radians(30), 1.0, 0.3)
    assert (left, right) == pytest.approx((0.716025404, 1.016025404), abs=1e-9)
    # The rear wheels of a rigid body at (0, ±d) move with vx ∓ ω d.
    assert (left, right) == pytest.approx((vx - omega * 0.3, vx + omega * 0.3))
    radius = 1.0 / math.tan(math.radians(30))
    printed_left = vx * (radius + 0.3) / radius
    assert printed_left != pytest.approx(vx - omega * 0.3, abs=1e-3)


def test_ackermann_per_wheel_forms_match_the_radius_form() -> None:
    # Eq. 2.46 as printed (valid for R ≠ 0): v_LF = √((R − d)² + l²)|tan φ|/l · v_D.
    wheelbase, track, speed = 2.5, 1.4, 3.0
    d = track / 2
    for steer in (math.radians(15), math.radians(-25)):
        radius = wheelbase / math.tan(steer)
        printed = ((radius - d) * speed / radius, (radius + d) * speed / radius,
                   math.hypot(radius - d, wheelbase) * abs(math.tan(steer)) / wheelbase * speed,
                   math.hypot(radius + d, wheelbase) * abs(math.tan(steer)) / wheelbase * speed)
        assert ackermann_wheel_speeds(speed, steer, wheelbase, track) == pytest.approx(printed)
        left, right = ackermann_wheel_angles(steer, wheelbase, track)
        assert (left, right) == pytest.approx((math.atan(wheelbase / (radius - d)),
                                               math.atan(wheelbase / (radius + d))))
    assert ackermann_wheel_speeds(speed, 0.0, wheelbase, track) == (speed,) * 4


def test_double_ackermann_book_vector() -> None:
    # K11: l = 2 m, d = 0.6 m, φ = 20°, v_D = 2 m/s.
    steer = math.radians(20)
    left, right = double_ackermann_wheel_speeds(2.0, steer, 2.0, 1.2)
    assert (left, right) == pytest.approx((1.724413883, 2.543170755), abs=1e-9)
    inner, outer = double_ackermann_wheel_angles(steer, 2.0, 1.2)
    assert (math.degrees(inner), math.degrees(outer)) == pytest.approx((24.969636, 16.632590),
                                                                       abs=1e-6)
    drive = make_drive("double_ackermann", wheelbase=2.0, track_width=1.2, wheel_radius=0.5)
    vx, _, omega = drive.forward(np.array([steer, 4.0]))
    assert omega == pytest.approx(vx / (5.494954839 / 2), rel=1e-9)  # the centre turns on R/2


def test_cromsci_book_angles_are_the_drive_steering() -> None:
    # Eqs. 2.26-2.27 give β relative to the radial line; the command is α + β − 90°.
    drive = OmniSteeredDrive(0.35, 0.09, 0.0, math.radians(120), math.radians(-120))
    for vx, vy, omega in ((0.4, 0.1, 0.6), (-0.5, 0.2, -2.0), (0.0, 0.0, 1.0)):
        commands = drive.inverse(vx, vy, omega)
        for i, angle in enumerate(drive.wheel_angles):
            beta, rate = cromsci_wheel_command(vx, vy, omega, angle, 0.35, 0.09)
            difference = commands[i] - (angle + beta - math.pi / 2)
            assert math.sin(difference) == pytest.approx(0.0, abs=1e-12)
            assert math.cos(difference) == pytest.approx(1.0)
            assert rate >= 0.0  # the atan2 branch of 2.26 gives ψ̇ = √(A² + B²)/r
            assert commands[3 + i] == pytest.approx(rate)


def test_two_steered_wheels_book_vector() -> None:
    # K13: R = 5 m, φ = 30°, v = 1 m/s, d = 0.5 m.
    angle1, radius1, speed1, angle2, radius2, speed2 = two_steered_wheels_from_icr(
        5.0, math.radians(30), 1.0, 0.5)
    assert math.degrees(angle1) == pytest.approx(24.791281, abs=1e-6)
    assert (radius1, speed1) == pytest.approx((4.769696007, 0.953939201), abs=1e-9)
    assert math.degrees(angle2) == pytest.approx(34.715004, abs=1e-6)
    assert (radius2, speed2) == pytest.approx((5.267826876, 1.053565375), abs=1e-9)


def test_mecanum_erratum_printed_forward_loses_rotation() -> None:
    drive = MecanumDrive(half_length=0.25, half_width=0.25, wheel_radius=0.05)
    front_left, front_right, rear_left, rear_right = drive.inverse(0.0, 0.0, 1.0)
    # Book numbering: 1 = FL, 2 = RL, 3 = RR, 4 = FR; d = √2 · 0.25 m.
    w1, w2, w3, w4 = front_left, rear_left, rear_right, front_right
    d = math.sqrt(2) * 0.25
    printed_omega = 0.05 / (d * math.sqrt(2)) * (w1 - w2 - w3 + w4)
    assert printed_omega == pytest.approx(0.0, abs=1e-12)
    assert drive.forward(np.array([front_left, front_right, rear_left, rear_right]))[2] == \
        pytest.approx(1.0)
    # The printed no-slip condition ψ̇₄ = ψ̇₁ + ψ̇₂ − ψ̇₃ fails for a rigid rotation.
    assert w4 != pytest.approx(w1 + w2 - w3)
    assert w1 - w2 - w3 + w4 == pytest.approx(0.0, abs=1e-12)


def test_mecanum_qualitative_book_checks() -> None:
    drive = MecanumDrive(0.3, 0.2, 0.05)
    straight = drive.forward(np.array([4.0, 4.0, 4.0, 4.0]))
    assert straight[0] > 0 and straight[1:] == pytest.approx((0.0, 0.0))
    turning = drive.forward(np.array([-4.0, 4.0, -4.0, 4.0]))
    assert turning[2] > 0 and turning[:2] == pytest.approx((0.0, 0.0))
    sideways = drive.forward(np.array([-4.0, 4.0, 4.0, -4.0]))
    assert sideways[1] > 0 and sideways[0] == pytest.approx(0.0) and sideways[2] == 0.0
    diagonal = drive.forward(np.array([0.0, 4.0, 4.0, 0.0]))
    assert diagonal[0] == pytest.approx(diagonal[1]) and diagonal[2] == pytest.approx(0.0)


def test_generalized_omnidrive_erratum_and_straight_limit() -> None:
    # K14 printed: x₀ = −R sin φ, y₀ = R cos φ, φ_i = asin((x₀ − x_i)/R_i), ψ_i = ωR_i/r.
    positions = [(0.4, 0.3), (-0.4, 0.3), (0.0, -0.5)]
    drive = SteeredWheelDrive(positions, wheel_radius=0.1)
    heading, speed = math.radians(25), 1.0
    omega = 1e-7  # nearly straight: the book states φ_i → φ, ψ_i → v/r
    commands = drive.inverse(speed * math.cos(heading), speed * math.sin(heading), omega)
    radius = speed / omega
    pivot = (-radius * math.sin(heading), radius * math.cos(heading))
    for i, (x, y) in enumerate(positions):
        assert commands[i] == pytest.approx(heading, abs=1e-6)
        assert commands[3 + i] == pytest.approx(speed / 0.1, rel=1e-6)
        distance = math.hypot(pivot[0] - x, pivot[1] - y)
        printed_angle = math.asin((pivot[0] - x) / distance)
        assert printed_angle == pytest.approx(-heading, abs=1e-6)
    # For ω < 0 the printed rate ωR_i/r is negative while our rate keeps the wheel rolling
    # forward along its steered direction.
    commands = drive.inverse(1.0, 0.0, -0.5)
    assert np.all(commands[3:] > 0)


def test_steered_forward_is_least_squares_over_all_wheel_rows() -> None:
    positions = [(0.4, 0.3), (-0.4, 0.3), (0.0, -0.5), (0.2, -0.1)]
    drive = SteeredWheelDrive(positions, wheel_radius=0.1)
    rng = np.random.default_rng(7)
    commands = np.concatenate([rng.uniform(-math.pi, math.pi, 4), rng.uniform(0, 10, 4)])
    rows, rhs = [], []
    for i, (x, y) in enumerate(positions):
        speed = 0.1 * commands[4 + i]
        rows += [[1.0, 0.0, -y], [0.0, 1.0, x]]
        rhs += [speed * math.cos(commands[i]), speed * math.sin(commands[i])]
    expected = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)[0]
    assert np.allclose(drive.forward(commands), expected, atol=1e-12)


def test_degenerate_layouts_are_rejected() -> None:
    with pytest.raises(ValueError):
        SteeredWheelDrive([(0.1, 0.2), (0.1, 0.2)], 0.1)
    with pytest.raises(ValueError):
        SteeredWheelDrive([(0.1, 0.2)], 0.1)
