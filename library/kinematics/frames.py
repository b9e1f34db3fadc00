"""Frames and rotations (book §2.1, eqs. 2.1–2.8, 2.15).

Elementary rotations, the book's Euler (Z-X-Z, moving axes) and roll–pitch–yaw (Z-Y-X,
fixed axes, yaw about +z up) matrices, their extraction, homogeneous transforms and their
inverse. The book's printed inverse (eq. 2.15) mixes translation into a rotation; the
inverse here is [[Rᵀ, −Rᵀu], [0, 1]].

>>> rpy_from_matrix(rpy_matrix(0.3, -0.2, 0.1)).round(12).tolist()
[0.3, -0.2, 0.1]
"""

from __future__ import annotations

import math

import numpy as np


def wrap_angle(angle: float) -> float:
    """Map an angle to [−π, π) [rad].

    >>> wrap_angle(3.0 * math.pi)
    -3.141592653589793
    """
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def rotation_x(angle: float) -> np.ndarray:
    """Rotation about x by `angle` [rad] (eq. 2.4).

    >>> rotation_x(math.pi / 2).round(12).tolist()
    [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]
    """
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_y(angle: float) -> np.ndarray:
    """Rotation about y by `angle` [rad] (eq. 2.5).

    >>> rotation_y(math.pi / 2).round(12).tolist()
    [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]
    """
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_z(angle: float) -> np.ndarray:
    """Rotation about z by `angle` [rad] (eq. 2.3).

    >>> rotation_z(math.pi / 2).round(12).tolist()
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def euler_zxz_matrix(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """Euler rotation about moving axes R_z(α) R_x(β) R_z(γ) (eq. 2.6) [rad].

    >>> euler_zxz_matrix(0.0, 0.0, 0.5).round(12).tolist() == rotation_z(0.5).round(12).tolist()
    True
    """
    return rotation_z(alpha) @ rotation_x(beta) @ rotation_z(gamma)


def euler_zxz_from_matrix(rotation: np.ndarray) -> np.ndarray:
    """Angles (α, β, γ) [rad] with β ∈ [0, π] of an Euler Z-X-Z rotation.

    At gimbal lock (β = 0 or π) only α ± γ is defined; γ is then set to 0.

    >>> euler_zxz_from_matrix(euler_zxz_matrix(0.4, 1.0, -0.7)).round(12).tolist()
    [0.4, 1.0, -0.7]
    """
    beta = math.atan2(math.hypot(rotation[0, 2], rotation[1, 2]), rotation[2, 2])
    if math.hypot(rotation[0, 2], rotation[1, 2]) < 1e-12:
        return np.array([math.atan2(rotation[1, 0], rotation[0, 0]), beta, 0.0])
    alpha = math.atan2(rotation[0, 2], -rotation[1, 2])
    gamma = math.atan2(rotation[2, 0], rotation[2, 1])
    return np.array([alpha, beta, gamma])


def rpy_matrix(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Roll–pitch–yaw about fixed axes R_z(yaw) R_y(pitch) R_x(roll) (eqs. 2.7–2.8) [rad].

    >>> rpy_matrix(0.0, 0.0, 0.5).round(12).tolist() == rotation_x(0.5).round(12).tolist()
    True
    """
    return rotation_z(yaw) @ rotation_y(pitch) @ rotation_x(roll)


def rpy_from_matrix(rotation: np.ndarray) -> np.ndarray:
    """Angles (yaw, pitch, roll) [rad] with pitch ∈ [−π/2, π/2] of a Z-Y-X rotation.

    At gimbal lock (pitch = ±π/2) only yaw ∓ roll is defined; roll is then set to 0.

    >>> rpy_from_matrix(rotation_z(1.0)).round(12).tolist()
    [1.0, -0.0, 0.0]
    """
    pitch = math.atan2(-rotation[2, 0], math.hypot(rotation[0, 0], rotation[1, 0]))
    if math.hypot(rotation[0, 0], rotation[1, 0]) < 1e-12:
        return np.array([math.atan2(-rotation[0, 1], rotation[1, 1]), pitch, 0.0])
    yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    roll = math.atan2(rotation[2, 1], rotation[2, 2])
    return np.array([yaw, pitch, roll])


def homogeneous(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """The 4×4 transform [[R, u], [0 0 0, 1]] (eq. 2.2); u in [m].

    >>> (homogeneous(rotation_z(math.pi / 2), np.array([1.0, 0.0, 0.0])) @ [1.0, 0, 0, 1]).round(
    ...     12).tolist()
    [1.0, 1.0, 0.0, 1.0]
    """
    transform = np.eye(4)
    transform[:3, :3] = rotation
    transform[:3, 3] = translation
    return transform


def invert_homogeneous(transform: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform, [[Rᵀ, −Rᵀu], [0, 1]] (eq. 2.15 corrected).

    >>> t = homogeneous(rotation_z(0.3), np.array([1.0, 2.0, 3.0]))
    >>> bool(np.allclose(invert_homogeneous(t) @ t, np.eye(4)))
    True
    """
    rotation_t = transform[:3, :3].T
    return homogeneous(rotation_t, -rotation_t @ transform[:3, 3])


def planar_transform(x: float, y: float, heading: float) -> np.ndarray:
    """The 3×3 homogeneous transform of a planar pose (x [m], y [m], heading [rad]).

    >>> (planar_transform(1.0, 2.0, math.pi / 2) @ [1.0, 0.0, 1.0]).round(12).tolist()
    [1.0, 3.0, 1.0]
    """
    c, s = math.cos(heading), math.sin(heading)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def invert_planar(transform: np.ndarray) -> np.ndarray:
    """Inverse of a planar homogeneous transform, [[Rᵀ, −Rᵀt], [0, 1]].

    >>> t = planar_transform(1.0, 2.0, 0.7)
    >>> bool(np.allclose(invert_planar(t) @ t, np.eye(3)))
    True
    """
    rotation_t = transform[:2, :2].T
    inverse = np.eye(3)
    inverse[:2, :2] = rotation_t
    inverse[:2, 2] = -rotation_t @ transform[:2, 2]
    return inverse
