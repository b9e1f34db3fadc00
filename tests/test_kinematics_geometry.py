"""Frames, velocity propagation, wheel constraints, mobility, pose integration, modules."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library import registry
from ib2c.library.kinematics import frames, pose
from ib2c.library.kinematics.mobility import Mobility, mobility
from ib2c.library.kinematics.skills import DifferentialForward, DifferentialInverse
from ib2c.library.kinematics.steered_drives import cromsci_wheel_command
from ib2c.library.kinematics.velocity import propagate_chain, transform_velocity
from ib2c.library.kinematics.wheel_constraints import Wheel, WheelLayout, WheelType

angles = st.floats(-math.pi, math.pi, allow_nan=False)
DEG = math.pi / 180


@settings(max_examples=200, deadline=None)
@given(yaw=angles, pitch=st.floats(-1.5, 1.5), roll=angles)
def test_rpy_is_orthonormal_and_extracts_back(yaw: float, pitch: float, roll: float) -> None:
    rotation = frames.rpy_matrix(yaw, pitch, roll)
    assert np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(rotation) == pytest.approx(1.0)
    assert np.allclose(frames.rpy_from_matrix(rotation), [yaw, pitch, roll], atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(alpha=angles, beta=st.floats(0.05, math.pi - 0.05), gamma=angles)
def test_euler_zxz_extracts_back(alpha: float, beta: float, gamma: float) -> None:
    rotation = frames.euler_zxz_matrix(alpha, beta, gamma)
    assert np.allclose(frames.euler_zxz_from_matrix(rotation), [alpha, beta, gamma], atol=1e-9)


def test_gimbal_lock_extraction_reproduces_the_rotation() -> None:
    rotation = frames.rpy_matrix(0.7, math.pi / 2, 0.2)
    assert np.allclose(frames.rpy_matrix(*frames.rpy_from_matrix(rotation)), rotation)
    rotation = frames.euler_zxz_matrix(0.7, 0.0, 0.2)
    assert np.allclose(frames.euler_zxz_matrix(*frames.euler_zxz_from_matrix(rotation)),
                       rotation)


def test_rpy_yaw_points_up() -> None:
    # Positive yaw turns the x-axis toward +y (CCW seen from above).
    assert np.allclose(frames.rpy_matrix(math.pi / 2, 0, 0) @ [1, 0, 0], [0, 1, 0])


def test_erratum_2_15_printed_inverse_is_not_an_inverse() -> None:
    x_w, y_w, alpha = 1.5, -0.5, 0.8
    transform = frames.planar_transform(x_w, y_w, alpha)
    c, s = math.cos(alpha), math.sin(alpha)
    printed = np.array([[c, s, x_w], [-s, c, y_w], [0.0, 0.0, 1.0]])
    assert not np.allclose(printed @ transform, np.eye(3))
    assert np.allclose(frames.invert_planar(transform) @ transform, np.eye(3))
    spatial = frames.homogeneous(frames.rpy_matrix(0.3, 0.2, -0.4), np.array([1.0, 2.0, 3.0]))
    assert np.allclose(frames.invert_homogeneous(spatial) @ spatial, np.eye(4))


def test_wrap_angle_range() -> None:
    for angle in (-7.0, -math.pi, 0.0, math.pi, 9.5):
        wrapped = frames.wrap_angle(angle)
        assert -math.pi <= wrapped < math.pi
        assert math.sin(wrapped) == pytest.approx(math.sin(angle))
        assert math.cos(wrapped) == pytest.approx(math.cos(angle))


def test_velocity_transformation_book_vector() -> None:
    # K2: B turned +90° about z; ᴮv_Q = (1,0,0), ᴬΩ_B = (0,0,1), ᴮQ = (1,0,0), ᴬv_OB = (0.5,0,0).
    rotation = frames.rotation_z(math.pi / 2)
    assert np.allclose(transform_velocity(rotation, np.array([1.0, 0, 0])), [0, 1, 0])
    moving = transform_velocity(rotation, np.array([1.0, 0, 0]),
                                frame_velocity=np.array([0.5, 0, 0]),
                                frame_rotation_rate=np.array([0, 0, 1.0]),
                                point=np.array([1.0, 0, 0]))
    assert np.allclose(moving, [-0.5, 1, 0])


def test_chain_propagation_matches_a_planar_two_link_arm() -> None:
    # Tip of a planar 2R arm: p = (l₁c₁ + l₂c₁₂, l₁s₁ + l₂s₁₂), differentiated by hand.
    l1, l2, q1, q2, rate1, rate2 = 0.7, 0.4, 0.5, -1.1, 0.8, 1.7
    rotations = [frames.rotation_z(q1), frames.rotation_z(q2), np.eye(3)]
    segments = [np.zeros(3), np.array([l1, 0, 0]), np.array([l2, 0, 0])]
    angular, linear = propagate_chain(rotations, segments, [rate1, rate2, 0.0])
    tip_rotation = frames.rotation_z(q1 + q2)
    expected = np.array([-l1 * math.sin(q1) * rate1 - l2 * math.sin(q1 + q2) * (rate1 + rate2),
                         l1 * math.cos(q1) * rate1 + l2 * math.cos(q1 + q2) * (rate1 + rate2),
                         0.0])
    assert np.allclose(tip_rotation @ linear, expected)
    assert np.allclose(angular, [0, 0, rate1 + rate2])


def book_differential() -> list[Wheel]:
    # §2.2.1: α_l = 90°, β_l = 0°, α_r = −90°, β_r = 180°, d = 0.25 m, r = 0.1 m.
    return [Wheel(90 * DEG, 0.25, 0.0, 0.1), Wheel(-90 * DEG, 0.25, 180 * DEG, 0.1)]


def test_wheel_constraints_reproduce_eq_2_23() -> None:
    layout = WheelLayout(book_differential())
    vx, omega = 0.8, -1.4
    assert np.allclose(layout.inverse(vx, 0.0, omega),
                       [(vx - 0.25 * omega) / 0.1, (vx + 0.25 * omega) / 0.1])
    assert np.allclose(layout.sliding_residuals(vx, 0.3, omega), [0.3, 0.3])
    assert np.allclose(layout.forward(np.array([3.0, 7.0])),
                       [0.5 * (0.3 + 0.7), 0.0, (-0.3 + 0.7) / 0.5])


def book_mecanum() -> list[Wheel]:
    # §2.2.3, (α, β, γ) of wheels 1-4, d = 0.4 m, r = 0.05 m.
    table = ((45, 45, -45), (135, -45, 45), (-135, 225, -45), (-45, 135, 45))
    return [Wheel(a * DEG, 0.4, b * DEG, 0.05, WheelType.SWEDISH, g * DEG) for a, b, g in table]


def test_erratum_2_30_rolling_rows_of_wheels_3_and_4_carry_plus_d() -> None:
    rows = [wheel.rolling_row() for wheel in book_mecanum()]
    assert [round(row[2] / 0.4, 12) for row in rows] == [-1.0, -1.0, 1.0, 1.0]


def test_swedish_constraints_give_the_rederived_mecanum_model() -> None:
    layout = WheelLayout(book_mecanum())
    vx, vy, omega, d, r = 0.3, -0.4, 0.8, 0.4, 0.05
    expected = [(vx - vy - math.sqrt(2) * d * omega) / r, (vx + vy - math.sqrt(2) * d * omega) / r,
                (vx - vy + math.sqrt(2) * d * omega) / r, (vx + vy + math.sqrt(2) * d * omega) / r]
    rates = layout.inverse(vx, vy, omega)
    assert np.allclose(rates, expected)
    assert np.allclose(layout.forward(rates), [vx, vy, omega])
    w = np.array([1.0, 2.0, 4.0, -3.0])
    assert layout.forward(w)[2] == pytest.approx(r / (4 * math.sqrt(2) * d) * (-1 - 2 + 4 - 3))


def test_castor_steering_rate_and_roller_singularity() -> None:
    castor = Wheel.at(0.3, 0.0, 0.5 * math.pi, 0.05, WheelType.CASTOR, castor_offset=0.1)
    velocity = np.array([0.2, -0.1, 0.5])
    expected = -float(castor.sliding_row() @ velocity) / 0.1
    assert castor.castor_steer_rate(velocity) == pytest.approx(expected)
    with pytest.raises(ValueError):
        WheelLayout([Wheel(0.0, 0.3, 0.0, 0.05, WheelType.SWEDISH, math.pi / 2)] * 3)


def test_layout_forward_is_least_squares_on_inconsistent_rates() -> None:
    layout = WheelLayout(book_differential() + [Wheel.at(0.5, 0.0, 0.0, 0.1)])
    rates = np.array([3.0, 7.0, 9.0])
    stacked = np.vstack([layout.rolling, layout.sliding])
    rhs = np.concatenate([rates * 0.1, np.zeros(len(layout.sliding))])
    assert np.allclose(layout.forward(rates), np.linalg.lstsq(stacked, rhs, rcond=None)[0])


def test_mobility_table_of_section_2_4() -> None:
    assert mobility(book_differential()) == Mobility(2, 0, 2)
    steer = 20 * DEG
    tricycle = [Wheel.at(0.0, 0.3, 0.0, 0.1), Wheel.at(0.0, -0.3, 0.0, 0.1),
                Wheel.at(1.0, 0.0, steer, 0.1, WheelType.STEERABLE)]
    assert mobility(tricycle) == Mobility(1, 1, 2)
    cromsci = []
    for alpha in (0.0, 120 * DEG, -120 * DEG):
        beta, _ = cromsci_wheel_command(0.3, 0.2, 0.7, alpha, 0.35, 0.1)
        cromsci.append(Wheel(alpha, 0.35, beta, 0.1, WheelType.STEERABLE))
    assert mobility(cromsci) == Mobility(1, 2, 3)
    assert mobility(book_mecanum()) == Mobility(3, 0, 3)


def test_erratum_2_35_body_velocity_must_be_rotated() -> None:
    x, y, heading = pose.integrate_euler(0.0, 0.0, math.pi / 2, 1.0, 0.0, 0.0, 0.5)
    printed = (0.0 + 1.0 * 0.5, 0.0 + 0.0 * 0.5)
    assert (x, y) == pytest.approx((0.0, 0.5), abs=1e-15)
    assert printed != pytest.approx((x, y))


@settings(max_examples=50, deadline=None)
@given(vx=st.floats(-2, 2), vy=st.floats(-2, 2), omega=st.floats(-3, 3), heading=angles)
def test_arc_is_the_limit_of_fine_euler_steps(vx: float, vy: float, omega: float,
                                              heading: float) -> None:
    steps, dt = 2000, 0.5
    state = (0.1, -0.2, heading)
    for _ in range(steps):
        # Midpoint heading makes each small step second-order accurate.
        mid = state[2] + 0.5 * omega * dt / steps
        dx, dy = pose.body_to_world_velocity(mid, vx, vy)
        state = (state[0] + dx * dt / steps, state[1] + dy * dt / steps,
                 state[2] + omega * dt / steps)
    assert np.allclose(pose.integrate_arc(0.1, -0.2, heading, vx, vy, omega, dt), state,
                       atol=1e-6)


def test_arc_near_straight_is_continuous_and_exact() -> None:
    straight = pose.integrate_arc(0.0, 0.0, 0.3, 1.0, 0.0, 0.0, 2.0)
    assert straight == pytest.approx((2 * math.cos(0.3), 2 * math.sin(0.3), 0.3))
    for omega in (5e-5, 0.99e-4 / 2.0, 1.01e-4 / 2.0, 1e-3):
        # Chord form (eqs. 2.42-2.43) with R = v/ω; no cancellation at these turns.
        turn = omega * 2.0
        chord = 2 * (1.0 / omega) * math.sin(turn / 2)
        expected = (chord * math.cos(0.3 + turn / 2), chord * math.sin(0.3 + turn / 2))
        got = pose.integrate_arc(0.0, 0.0, 0.3, 1.0, 0.0, omega, 2.0)
        assert got[:2] == pytest.approx(expected, rel=1e-14, abs=1e-15)


def test_trapezoid_follows_eqs_4_5_to_4_7() -> None:
    previous, current, dt = (1.0, 0.0, 0.2), (1.2, 0.0, 0.6), 0.1
    heading = 0.4 + (0.2 + 0.6) * dt / 2
    expected = (1.0 + (1.0 * math.cos(0.4) + 1.2 * math.cos(heading)) * dt / 2,
                2.0 + (1.0 * math.sin(0.4) + 1.2 * math.sin(heading)) * dt / 2, heading)
    assert pose.integrate_trapezoid(1.0, 2.0, 0.4, previous, current, dt) == \
        pytest.approx(expected)


def test_differential_modules_are_registered_and_compute_eq_2_24() -> None:
    assert registry.lookup("kinematics.differential.inverse") is DifferentialInverse
    assert registry.lookup("kinematics.differential.forward") is DifferentialForward
    inverse = DifferentialInverse({"track_width": 0.6, "wheel_radius": 0.15})
    out = [0.0, 0.0]
    inverse.step([0.9, -0.5], 0.02, out)
    assert out == pytest.approx([(0.9 + 0.3 * 0.5) / 0.15, (0.9 - 0.3 * 0.5) / 0.15])
    forward = DifferentialForward({"track_width": 0.6, "wheel_radius": 0.15})
    back = [0.0, 0.0]
    forward.step(out, 0.02, back)
    assert back == pytest.approx([0.9, -0.5])
    signature = DifferentialInverse.signature
    assert signature.input_names == ("v", "omega")
    assert signature.output_names == ("left", "right")
    assert set(signature.param_defaults()) == {"track_width", "wheel_radius", "max_wheel_rate"}


def test_kinematics_docstring_examples() -> None:
    import doctest
    import importlib
    import pkgutil

    import ib2c.library.kinematics as package

    for info in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
        assert result.failed == 0, info.name
        assert result.attempted > 0, info.name
