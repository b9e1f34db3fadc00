"""Strapdown IMU, gravity correction, IMU calibration and stereo visual odometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.localization import imu_calibration, optical_flow, strapdown
from ib2c.library.localization.strapdown import STANDARD_GRAVITY as G


def rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_euler_read_out_matches_matrix_2_8() -> None:
    roll, pitch, yaw = 0.3, -0.4, 2.5
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    attitude = strapdown.attitude_from_euler(roll, pitch, yaw)
    assert attitude == pytest.approx(rz(yaw) @ ry @ rx, abs=1e-15)
    assert strapdown.euler_from_attitude(attitude) == pytest.approx((roll, pitch, yaw))


def test_constant_rates_integrate_to_closed_form_attitude() -> None:
    imu = strapdown.Strapdown()
    rate = np.array([0.0, 0.0, 0.5])
    for _ in range(201):
        imu.step(rate, np.array([0.0, 0.0, G]), 0.01)
    assert imu.attitude == pytest.approx(rz(1.0), abs=1e-12)
    assert np.abs(imu.velocity).max() < 1e-12


def test_rotation_uses_the_world_frame_increment_erratum() -> None:
    # Erratum 12: left-multiplying B needs σ_w = B·σ_b. Yawed by 90°, a body roll rate turns
    # about the world y axis; the printed T(σ_b)·B would turn about the world x axis.
    start = rz(math.pi / 2)
    imu = strapdown.Strapdown(attitude=start)
    angle = 0.4
    for _ in range(101):
        imu.step(np.array([angle, 0.0, 0.0]), np.array([0.0, 0.0, G]), 0.01)
    expected = start @ strapdown.rotation_about_axis(np.array([1.0, 0, 0]), angle)
    printed = strapdown.rotation_about_axis(np.array([1.0, 0, 0]), angle) @ start
    assert imu.attitude == pytest.approx(expected, abs=1e-12)
    assert np.abs(imu.attitude - printed).max() > 0.1
    assert imu.attitude @ imu.attitude.T == pytest.approx(np.eye(3), abs=1e-14)


def test_constant_acceleration_is_integrated_exactly() -> None:
    imu = strapdown.Strapdown()
    accel, dt, steps = 0.8, 0.05, 100
    for _ in range(steps + 1):
        imu.step(np.zeros(3), np.array([accel, 0.0, G]), dt)
    t = steps * dt
    assert imu.velocity == pytest.approx([accel * t, 0.0, 0.0], abs=1e-12)
    assert imu.position == pytest.approx([0.5 * accel * t * t, 0.0, 0.0], abs=1e-12)


def test_tilt_error_leaves_gravity_residue() -> None:
    tilt = math.radians(1.0)
    imu = strapdown.Strapdown(attitude=strapdown.attitude_from_euler(tilt, 0.0, 0.0))
    for _ in range(101):
        imu.step(np.zeros(3), np.array([0.0, 0.0, G]), 0.1)
    # a_w = (0, −g sin φ, g cos φ − g): the horizontal residue g·sin φ integrates like a_y.
    assert imu.velocity[1] == pytest.approx(-G * math.sin(tilt) * 10.0, rel=1e-12)


def test_gravity_correction_restores_roll_and_pitch_and_uses_pre_gravity_force() -> None:
    truth = strapdown.attitude_from_euler(0.02, -0.03, 1.2)
    force = truth.T @ np.array([0.0, 0.0, G])  # what a triad at rest reads
    estimate = strapdown.attitude_from_euler(0.07, 0.01, 1.2)
    corrected, applied = strapdown.gravity_correction(estimate, force, 0.2, 1e-4)
    assert applied
    roll, pitch, _ = strapdown.euler_from_attitude(corrected)
    assert (roll, pitch) == pytest.approx((0.02, -0.03), abs=2e-3)
    assert corrected @ force == pytest.approx([0.0, 0.0, G], abs=1e-12)
    # Erratum 12: gating on a_w = B·a_b − g (≈ 0) instead of f_w would never pass.
    residual = estimate @ force - np.array([0.0, 0.0, G])
    assert abs(np.linalg.norm(residual) - G) > 9.0
    # Accelerating: | ‖f‖ − g | beyond the tolerance, no correction.
    _, applied = strapdown.gravity_correction(estimate, force + [3.0, 0.0, 0.0], 0.2, 1e-4)
    assert not applied


def test_strapdown_with_gravity_correction_removes_initial_tilt() -> None:
    imu = strapdown.Strapdown(attitude=strapdown.attitude_from_euler(0.05, -0.04, 0.0),
                              correction_tolerance=0.1)
    for _ in range(10):
        imu.step(np.zeros(3), np.array([0.0, 0.0, G]), 0.01)
    roll, pitch, _ = strapdown.euler_from_attitude(imu.attitude)
    assert abs(roll) < 1e-12 and abs(pitch) < 1e-12


CALIBRATION_K = np.array([[1.02, 0.01, -0.005], [0.003, 0.98, 0.02], [-0.01, 0.004, 1.01]])
CALIBRATION_A = np.array([0.05, -0.1, 0.2])
SIX_POSITIONS = np.array([
    [9.565138, 0.068621, -0.104676], [-9.665138, 0.131379, -0.295324],
    [-0.148316, 10.107915, -0.240609], [0.048316, -9.907915, -0.159391],
    [-0.000453, -0.098332, 9.510830], [-0.099547, 0.298332, -9.910830]])


def test_six_position_calibration_catalogue_vector() -> None:
    truth = np.vstack([np.eye(3) * G, -np.eye(3) * G])[[0, 3, 1, 4, 2, 5]]
    assert truth[1] == pytest.approx([-G, 0, 0])
    raw = (np.linalg.inv(CALIBRATION_K) @ truth.T).T - CALIBRATION_A
    assert raw == pytest.approx(SIX_POSITIONS, abs=1e-6)
    k, a = imu_calibration.fit_linear_calibration(raw, truth)
    assert k == pytest.approx(CALIBRATION_K, abs=1e-12)
    assert a == pytest.approx(CALIBRATION_A, abs=1e-12)
    assert imu_calibration.apply_linear_calibration(raw, k, a) == pytest.approx(truth,
                                                                                 abs=1e-12)


def test_temperature_offsets_and_polynomial_model() -> None:
    offsets = imu_calibration.offset_at_temperature(
        30.0, np.array([0.0, 20.0, 40.0]), np.array([[0.0], [1.0], [5.0]]))
    assert offsets.tolist() == [3.0]
    x = np.linspace(-2.0, 2.0, 9)
    coefficients = imu_calibration.fit_error_polynomial(x, 0.2 - 0.9 * x + 0.01 * x**3, 3)
    assert coefficients == pytest.approx([0.2, -0.9, 0.0, 0.01], abs=1e-12)


POINTS_A = np.array([(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (2, -1, 0.5)], dtype=float)
POINTS_B = np.array([(1.484807753, -0.026351822, 0.1), (0.326351822, 0.784807753, 0.1),
                     (0.5, -0.2, 1.1), (1.311159575, 0.958455931, 1.1),
                     (2.643263684, -0.837511398, 0.6)])


def test_kabsch_recovers_the_catalogue_motion() -> None:
    rotation, translation = optical_flow.estimate_rigid_motion(POINTS_A, POINTS_B)
    assert rotation == pytest.approx(rz(math.radians(10.0)), abs=1e-9)
    assert translation == pytest.approx([0.5, -0.2, 0.1], abs=1e-9)
    exact_b = POINTS_A @ rz(math.radians(10.0)).T + [0.5, -0.2, 0.1]
    assert exact_b == pytest.approx(POINTS_B, abs=1e-9)
    rotation, translation = optical_flow.estimate_rigid_motion(POINTS_A, exact_b)
    assert rotation == pytest.approx(rz(math.radians(10.0)), abs=1e-14)


def test_outlier_rejection_and_robot_motion() -> None:
    moved = POINTS_B.copy()
    moved[4] += [0.8, 0.0, 0.0]
    r = rz(math.radians(10.0))
    t = np.array([0.5, -0.2, 0.1])
    deviations = optical_flow.motion_deviations(POINTS_A, moved, r, t)
    assert deviations == pytest.approx([0, 0, 0, 0, 0.8], abs=1e-8)
    robot_r, robot_t, kept = optical_flow.visual_odometry_step(POINTS_A, moved, r, t, 0.2)
    assert kept.tolist() == [True, True, True, True, False]
    assert robot_r == pytest.approx(r.T, abs=1e-8)
    assert robot_t == pytest.approx(-r.T @ t, abs=1e-8)


def test_registration_error_is_the_mean_squared_residual_erratum() -> None:
    # Erratum 13: e² = (1/N)Σ‖·‖²; the printed form without the square gives 1.5 here.
    current = np.array([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    error = optical_flow.registration_error(np.zeros((2, 3)), current, np.eye(3), np.zeros(3))
    assert error == pytest.approx(2.5)
    assert error != pytest.approx(1.5)
