"""Simplified strapdown IMU and the gravity-correction heuristic (book §4.2, eqs. 4.10–4.29).

The attitude is kept as the matrix B whose columns are the body axes in world coordinates
(body → world, B = D = R_z(ψ)R_y(θ)R_x(φ)). Per step k, with step duration t:

- σ_b = t·(ω_b^k + ω_b^{k−1})/2 (4.12), σ_w = B·σ_b (4.13), B ← T(σ_w, |σ_w|)·B (4.14). The
  world-frame vector is the one to use when multiplying from the left (erratum 12).
- a_w = B·a_b − g_w with g_w = (0, 0, 9.80665) (4.22, 4.23); a level sensor at rest reads
  a_b = (0, 0, +g).
- v and s follow by trapezoid integration (4.24, 4.25).

Gravity correction (4.26–4.29): while the vehicle does not accelerate, the measured specific
force f_w = B·a_b (before subtracting g — the book writes a_w, erratum 12) should point along
+z; if | ‖f_w‖ − g | ≤ ε and the angle α between them exceeds a threshold, B is rotated by α
about f_w × g_w. Only roll and pitch are observable this way.
"""

from __future__ import annotations

import math

import numpy as np

STANDARD_GRAVITY = 9.80665


def rotation_about_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix T(u, α) about an axis by an angle (Rodrigues' formula).

    Args:
        axis: rotation axis (any length; normalised here) [1].
        angle: α, right-handed [rad].

    Returns:
        The 3×3 rotation matrix; the identity when the axis or the angle is zero.

    >>> rotation_about_axis(np.array([0.0, 0.0, 2.0]), math.pi / 2).round(12).tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    norm = float(np.linalg.norm(axis))
    if norm == 0.0 or angle == 0.0:
        return np.eye(3)
    ux, uy, uz = np.asarray(axis, dtype=float) / norm
    cross = np.array([[0.0, -uz, uy], [uz, 0.0, -ux], [-uy, ux, 0.0]])
    return np.eye(3) + math.sin(angle) * cross + (1.0 - math.cos(angle)) * (cross @ cross)


def attitude_from_euler(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Attitude matrix D = R_z(ψ)·R_y(θ)·R_x(φ) (eq. 4.18).

    Args:
        roll: φ [rad].
        pitch: θ [rad].
        yaw: ψ [rad].

    Returns:
        B, body → world.

    >>> attitude_from_euler(0.0, 0.0, math.pi / 2).round(12).tolist()[0]
    [0.0, -1.0, 0.0]
    """
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def euler_from_attitude(attitude: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch and yaw read out of B (eqs. 4.19–4.21 with atan2).

    Args:
        attitude: B, body → world.

    Returns:
        (φ, θ, ψ) [rad]; at θ = ±90° roll and yaw are not separable (gimbal lock).

    >>> [round(a, 12) for a in euler_from_attitude(attitude_from_euler(0.1, -0.2, 0.3))]
    [0.1, -0.2, 0.3]
    """
    roll = math.atan2(attitude[2, 1], attitude[2, 2])
    pitch = math.asin(max(-1.0, min(1.0, -attitude[2, 0])))
    yaw = math.atan2(attitude[1, 0], attitude[0, 0])
    return roll, pitch, yaw


def orthonormalise(attitude: np.ndarray) -> None:
    """Restore an orthonormal right-handed B in place (Gram–Schmidt on two axes, third by cross).

    Args:
        attitude: B, nearly orthonormal; overwritten.

    >>> b = np.array([[1.0, 0.01, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    >>> orthonormalise(b); bool(np.allclose(b @ b.T, np.eye(3)))
    True
    """
    first = attitude[:, 0] / np.linalg.norm(attitude[:, 0])
    second = attitude[:, 1] - np.dot(first, attitude[:, 1]) * first
    second /= np.linalg.norm(second)
    attitude[:, 0] = first
    attitude[:, 1] = second
    attitude[:, 2] = np.cross(first, second)


def gravity_correction(attitude: np.ndarray, specific_force: np.ndarray,
                       tolerance: float, minimum_angle: float,
                       gravity: float = STANDARD_GRAVITY) -> tuple[np.ndarray, bool]:
    """One application of the gravity-correction heuristic (eqs. 4.26–4.29, corrected).

    Args:
        attitude: B, body → world.
        specific_force: a_b, measured specific force in the body frame [m/s²].
        tolerance: ε, admissible | ‖f_w‖ − g | for the vehicle to count as unaccelerated
            [m/s²].
        minimum_angle: corrections smaller than this are skipped [rad].
        gravity: g [m/s²].

    Returns:
        (corrected B, whether a correction was applied).

    >>> tilted = attitude_from_euler(0.05, 0.0, 0.0)
    >>> corrected, applied = gravity_correction(tilted, np.array([0.0, 0.0, 9.80665]), 0.5, 1e-3)
    >>> applied, [round(a, 12) + 0.0 for a in euler_from_attitude(corrected)]
    (True, [0.0, 0.0, 0.0])
    """
    force_world = attitude @ np.asarray(specific_force, dtype=float)
    magnitude = float(np.linalg.norm(force_world))
    if magnitude == 0.0 or abs(magnitude - gravity) > tolerance:
        return attitude, False
    cosine = force_world[2] / magnitude
    angle = math.acos(max(-1.0, min(1.0, cosine)))
    if angle <= minimum_angle:
        return attitude, False
    axis = np.array([force_world[1], -force_world[0], 0.0])  # f_w × (0, 0, g), up to g
    return rotation_about_axis(axis, angle) @ attitude, True


class Strapdown:
    """The simplified strapdown loop of §4.2.1 with optional gravity correction.

    The first sample after `reset()` only stores ω and a_w (nothing to integrate yet).

    Attributes:
        attitude: B, body → world.
        velocity: v_w [m/s].
        position: s_w [m].
        gravity: g [m/s²].
        correction_tolerance: ε of the gravity correction [m/s²]; None disables it.
        correction_minimum_angle: smallest angle worth correcting [rad].

    >>> imu = Strapdown()
    >>> for _ in range(101):
    ...     imu.step(np.array([0.0, 0.0, 0.1]), np.array([0.0, 0.0, STANDARD_GRAVITY]), 0.1)
    >>> round(euler_from_attitude(imu.attitude)[2], 9), bool(np.abs(imu.position).max() < 1e-9)
    (1.0, True)
    """

    def __init__(self, attitude: np.ndarray | None = None, gravity: float = STANDARD_GRAVITY,
                 correction_tolerance: float | None = None,
                 correction_minimum_angle: float = 1e-3) -> None:
        self.gravity = float(gravity)
        self.correction_tolerance = correction_tolerance
        self.correction_minimum_angle = float(correction_minimum_angle)
        self.attitude = np.eye(3)
        self.velocity = np.zeros(3)
        self.position = np.zeros(3)
        self._gravity_world = np.array([0.0, 0.0, self.gravity])
        self._rate = np.zeros(3)
        self._acceleration = np.zeros(3)
        self._increment = np.zeros(3)
        self._previous_velocity = np.zeros(3)
        self.reset(attitude)

    def reset(self, attitude: np.ndarray | None = None) -> None:
        """Zero velocity and position, set the attitude and forget the previous sample.

        Args:
            attitude: initial B (identity when omitted).
        """
        self.attitude[...] = np.eye(3) if attitude is None else attitude
        self.velocity[...] = 0.0
        self.position[...] = 0.0
        self._started = False

    def step(self, rate: np.ndarray, specific_force: np.ndarray, dt: float) -> None:
        """Integrate one IMU sample.

        Args:
            rate: ω_b, measured turning rates about the body axes [rad/s].
            specific_force: a_b, measured specific force in the body frame [m/s²].
            dt: step duration t^k [s].

        >>> imu = Strapdown()
        >>> imu.step(np.zeros(3), np.array([1.0, 0.0, STANDARD_GRAVITY]), 1.0)
        >>> imu.step(np.zeros(3), np.array([1.0, 0.0, STANDARD_GRAVITY]), 1.0)
        >>> imu.velocity.tolist(), imu.position.tolist()
        ([1.0, 0.0, 0.0], [0.5, 0.0, 0.0])
        """
        if self._started:
            np.add(rate, self._rate, out=self._increment)
            self._increment *= 0.5 * dt
            angle = float(np.linalg.norm(self._increment))
            if angle > 0.0:
                world_axis = self.attitude @ self._increment
                self.attitude[...] = rotation_about_axis(world_axis, angle) @ self.attitude
                orthonormalise(self.attitude)
        if self.correction_tolerance is not None:
            corrected, applied = gravity_correction(
                self.attitude, specific_force, self.correction_tolerance,
                self.correction_minimum_angle, self.gravity)
            if applied:
                self.attitude[...] = corrected
        acceleration = self.attitude @ specific_force - self._gravity_world
        if self._started:
            self._previous_velocity[...] = self.velocity
            self.velocity += 0.5 * dt * (acceleration + self._acceleration)
            self.position += 0.5 * dt * (self.velocity + self._previous_velocity)
        self._rate[...] = rate
        self._acceleration[...] = acceleration
        self._started = True
