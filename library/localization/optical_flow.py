"""Stereo visual odometry: ego-motion from tracked 3D points (book §4.3, eqs. 4.32–4.33).

Tracked features give pairs of 3D points, L_i^a in the previous and L_i^b in the current
frame, with L_i^b = R·L_i^a + T + e_i. R and T minimise e² = (1/N)·Σ‖L_i^b − (R·L_i^a + T)‖²
(the book prints a stray "L −" and no square, erratum 13); the SVD solution of Kabsch/Arun
gives them in closed form. The robot moved by the inverse, (Rᵀ, −Rᵀ·T). Features whose motion
disagrees with the wheel-odometry prediction (moving people, cars, plants) are dropped first.

For a ground vehicle whose motion is a rotation about the vertical axis, `planar_motion` gives
the same least-squares optimum for points projected onto the ground plane in closed form,
without an SVD, so a C++ counterpart repeats it exactly (`localization.visual_odometry`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike


def estimate_rigid_motion(previous: np.ndarray,
                          current: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares rotation and translation mapping `previous` onto `current` points.

    Args:
        previous: L^a, shape (n, 3), n ≥ 3 not collinear [m].
        current: L^b, shape (n, 3) [m].

    Returns:
        (R, T) with current ≈ previous·Rᵀ + T; R is a proper rotation [1, m].

    >>> a = np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]])
    >>> r, t = estimate_rigid_motion(a, a + [0.5, 0.0, 0.0])
    >>> r.round(12).tolist()[0], t.round(12).tolist()
    ([1.0, 0.0, 0.0], [0.5, 0.0, 0.0])
    """
    previous = np.asarray(previous, dtype=float)
    current = np.asarray(current, dtype=float)
    previous_centroid = previous.mean(axis=0)
    current_centroid = current.mean(axis=0)
    h = (previous - previous_centroid).T @ (current - current_centroid)
    u, _, vt = np.linalg.svd(h)
    v = vt.T
    correction = np.diag([1.0, 1.0, float(np.sign(np.linalg.det(v @ u.T)) or 1.0)])
    rotation = v @ correction @ u.T
    return rotation, current_centroid - rotation @ previous_centroid


def registration_error(previous: np.ndarray, current: np.ndarray, rotation: np.ndarray,
                       translation: np.ndarray) -> float:
    """Mean squared residual e² of eq. 4.33 (corrected).

    Args:
        previous: L^a, shape (n, 3) [m].
        current: L^b, shape (n, 3) [m].
        rotation: R [1].
        translation: T [m].

    Returns:
        (1/N)·Σ‖L_i^b − (R·L_i^a + T)‖² [m²].

    >>> registration_error(np.zeros((2, 3)), np.array([[2.0, 0, 0], [0, 0, 0]]), np.eye(3),
    ...                    np.zeros(3))
    2.0
    """
    residual = np.asarray(current) - (np.asarray(previous) @ np.asarray(rotation).T
                                      + translation)
    return float(np.mean(np.sum(residual * residual, axis=1)))


def motion_deviations(previous: np.ndarray, current: np.ndarray, rotation: np.ndarray,
                      translation: np.ndarray) -> np.ndarray:
    """Distance of each current point from its predicted position R·L^a + T.

    Args:
        previous: L^a, shape (n, 3) [m].
        current: L^b, shape (n, 3) [m].
        rotation: predicted R (from wheel odometry) [1].
        translation: predicted T [m].

    Returns:
        ‖L_i^b − (R·L_i^a + T)‖ per feature [m].

    >>> motion_deviations(np.zeros((1, 3)), np.array([[0.0, 3.0, 4.0]]), np.eye(3),
    ...                   np.zeros(3)).tolist()
    [5.0]
    """
    residual = np.asarray(current) - (np.asarray(previous) @ np.asarray(rotation).T
                                      + translation)
    return np.linalg.norm(residual, axis=1)


def visual_odometry_step(previous: np.ndarray, current: np.ndarray,
                         predicted_rotation: np.ndarray, predicted_translation: np.ndarray,
                         threshold: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reject features that contradict odometry, then estimate the robot's own motion.

    Args:
        previous: L^a in the previous camera frame, shape (n, 3) [m].
        current: L^b in the current camera frame, shape (n, 3) [m].
        predicted_rotation: point motion R predicted by wheel odometry [1].
        predicted_translation: point motion T predicted by wheel odometry [m].
        threshold: largest admissible deviation from the prediction [m].

    Returns:
        (robot rotation Rᵀ, robot translation −Rᵀ·T, mask of the features kept).

    >>> a = np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [2, -1, 0.5]])
    >>> b = a - [1.0, 0.0, 0.0]
    >>> b[4] += [0.8, 0.0, 0.0]
    >>> r, t, kept = visual_odometry_step(a, b, np.eye(3), np.array([-1.0, 0, 0]), 0.2)
    >>> t.round(12).tolist(), kept.tolist()
    ([1.0, 0.0, 0.0], [True, True, True, True, False])
    """
    kept = motion_deviations(previous, current, predicted_rotation,
                             predicted_translation) <= threshold
    if np.count_nonzero(kept) < 3:
        raise ValueError("fewer than three features agree with the odometry prediction")
    rotation, translation = estimate_rigid_motion(previous[kept], current[kept])
    return rotation.T, -rotation.T @ translation, kept


def planar_point_motion(dx: float, dy: float, dtheta: float, x: float,
                        y: float) -> tuple[float, float]:
    """Where a static point appears after the robot moved by (dx, dy, dtheta).

    The point has (x, y) in the previous robot frame; the robot's new pose in that frame is
    (dx, dy, dtheta). In the new frame the point lies at R(−dtheta)·((x, y) − (dx, dy)).

    Args:
        dx: forward motion of the robot, previous frame [m].
        dy: leftward motion of the robot, previous frame [m].
        dtheta: heading change of the robot, CCW positive [rad].
        x: point x in the previous robot frame [m].
        y: point y in the previous robot frame [m].

    Returns:
        (x, y) of the point in the current robot frame [m].

    >>> [round(v, 12) for v in planar_point_motion(1.0, 0.0, math.pi / 2, 2.0, 0.0)]
    [0.0, -1.0]
    """
    c, s = math.cos(dtheta), math.sin(dtheta)
    u, v = x - dx, y - dy
    return c * u + s * v, c * v - s * u


def planar_motion(previous: ArrayLike, current: ArrayLike) -> tuple[float, float, float]:
    """Least-squares planar robot motion from matched ground-plane points, in closed form.

    With the rotation restricted to the vertical axis, minimising eq. 4.33 (corrected) needs
    no SVD: for centred points a′ = a − ā, b′ = b − b̄ the point rotation is
    φ = atan2(Σ a′×b′, Σ a′·b′), and the robot moved by the inverse motion, dθ = −φ and
    (dx, dy) = ā − R(dθ)·b̄. Sums run left to right in scalar operations, so a C++
    counterpart reproduces the result bit for bit (the 3-D `estimate_rigid_motion` uses
    LAPACK's SVD, which C++ cannot repeat exactly).

    Args:
        previous: L^a, shape (n, 2), points in the previous robot frame, n ≥ 2 [m].
        current: L^b, shape (n, 2), the same points in the current robot frame [m].

    Returns:
        (dx [m], dy [m], dtheta [rad]): the robot's new pose in its previous frame.

    Raises:
        ValueError: with fewer than two points, or when the rotation is undetermined
            (all points coincide).

    >>> a = [[2.0, 0.0], [0.0, 1.0], [1.0, -1.0]]
    >>> b = [list(planar_point_motion(0.5, 0.1, 0.2, x, y)) for x, y in a]
    >>> [round(v, 12) for v in planar_motion(a, b)]
    [0.5, 0.1, 0.2]
    """
    points_a = np.asarray(previous, dtype=float).tolist()
    points_b = np.asarray(current, dtype=float).tolist()
    count = len(points_a)
    if count < 2 or len(points_b) != count:
        raise ValueError("a planar fit needs at least two matched points")
    sum_ax = sum_ay = sum_bx = sum_by = 0.0
    for (ax, ay), (bx, by) in zip(points_a, points_b, strict=True):
        sum_ax += ax
        sum_ay += ay
        sum_bx += bx
        sum_by += by
    mean_ax, mean_ay = sum_ax / count, sum_ay / count
    mean_bx, mean_by = sum_bx / count, sum_by / count
    cross = dot = 0.0
    for (ax, ay), (bx, by) in zip(points_a, points_b, strict=True):
        ux, uy = ax - mean_ax, ay - mean_ay
        vx, vy = bx - mean_bx, by - mean_by
        cross += uy * vx - ux * vy
        dot += ux * vx + uy * vy
    if cross == 0.0 and dot == 0.0:
        raise ValueError("rotation undetermined: the points coincide")
    dtheta = math.atan2(cross, dot)
    c, s = math.cos(dtheta), math.sin(dtheta)
    return mean_ax - (c * mean_bx - s * mean_by), mean_ay - (s * mean_bx + c * mean_by), dtheta
