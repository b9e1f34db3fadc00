"""Velocity transformation between frames and propagation along a joint chain (§2.1, 2.9–2.14).

>>> transform_velocity(rotation_z_quarter(), np.array([1.0, 0.0, 0.0]),
...                    frame_velocity=np.array([0.5, 0.0, 0.0]),
...                    frame_rotation_rate=np.array([0.0, 0.0, 1.0]),
...                    point=np.array([1.0, 0.0, 0.0])).round(12).tolist()
[-0.5, 1.0, 0.0]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ib2c.library.kinematics.frames import rotation_z


def rotation_z_quarter() -> np.ndarray:
    """R_z(90°), the frame rotation of the book's worked example.

    >>> rotation_z_quarter().round(12)[0].tolist()
    [0.0, -1.0, 0.0]
    """
    return rotation_z(0.5 * np.pi)


def transform_velocity(rotation: np.ndarray, velocity: np.ndarray,
                       frame_velocity: np.ndarray | None = None,
                       frame_rotation_rate: np.ndarray | None = None,
                       point: np.ndarray | None = None) -> np.ndarray:
    """Velocity of a point Q in frame A from its velocity in frame B (eqs. 2.9–2.11).

    ᴬv_Q = ᴬv_OB + ᴬ_B R ᴮv_Q + ᴬΩ_B × (ᴬ_B R ᴮQ).

    Args:
        rotation: ᴬ_B R, orientation of B in A.
        velocity: ᴮv_Q, velocity of Q in B [m/s].
        frame_velocity: ᴬv_OB, velocity of B's origin in A [m/s]; None for 0.
        frame_rotation_rate: ᴬΩ_B, angular velocity of B in A [rad/s]; None for 0.
        point: ᴮQ, position of Q in B [m]; needed with `frame_rotation_rate`.

    Returns:
        ᴬv_Q [m/s].

    >>> transform_velocity(rotation_z_quarter(), np.array([1.0, 0.0, 0.0])).round(12).tolist()
    [0.0, 1.0, 0.0]
    """
    result = rotation @ velocity
    if frame_velocity is not None:
        result = result + frame_velocity
    if frame_rotation_rate is not None:
        if point is None:
            raise ValueError("a rotating frame needs the point's position")
        result = result + np.cross(frame_rotation_rate, rotation @ point)
    return result


def propagate_chain(rotations: Sequence[np.ndarray], segments: Sequence[np.ndarray],
                    joint_rates: Sequence[float], base_angular: np.ndarray | None = None,
                    base_linear: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Angular and linear velocity of the last link of a chain of revolute joints (2.13–2.14).

    For each joint i + 1 about its own z-axis:
    ⁱ⁺¹ω = ⁱ⁺¹_i R ⁱω + θ̇ ẑ,  ⁱ⁺¹v = ⁱ⁺¹_i R (ⁱv + ⁱω × ⁱP_{i+1}), with ⁱ⁺¹_i R = (ⁱ_{i+1}R)ᵀ.

    Args:
        rotations: ⁱ_{i+1}R, orientation of each link frame in its predecessor.
        segments: ⁱP_{i+1}, origin of each link frame in its predecessor [m].
        joint_rates: θ̇_{i+1} of each joint [rad/s].
        base_angular: angular velocity of the base in its own frame [rad/s]; None for 0.
        base_linear: linear velocity of the base origin in its own frame [m/s]; None for 0.

    Returns:
        (ω, v) of the last frame, expressed in that frame [rad/s, m/s].

    >>> omega, v = propagate_chain([np.eye(3), np.eye(3)],
    ...     [np.zeros(3), np.array([1.0, 0.0, 0.0])], [1.0, 0.0])
    >>> omega.tolist(), v.tolist()
    ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
    """
    if not len(rotations) == len(segments) == len(joint_rates):
        raise ValueError("rotations, segments and joint_rates must have equal length")
    angular = np.zeros(3) if base_angular is None else np.asarray(base_angular, dtype=float)
    linear = np.zeros(3) if base_linear is None else np.asarray(base_linear, dtype=float)
    axis = np.array([0.0, 0.0, 1.0])
    for rotation, segment, rate in zip(rotations, segments, joint_rates, strict=True):
        back = np.asarray(rotation).T
        linear = back @ (linear + np.cross(angular, segment))
        angular = back @ angular + rate * axis
    return angular, linear
