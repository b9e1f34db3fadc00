"""Absolute position fixes from landmarks: three bearings, or ranges to two (§4.5.3–4.5.4).

Bearings α, β, γ to three known landmarks P₁, P₂, P₃ fix the pose: the angle between two
bearings does not depend on the heading, and by the inscribed-angle theorem it puts the
vehicle on a circle through the landmark pair. Two such circles meet in P₂ and in the
vehicle's position.

The printed equations are wrong in several places (catalogue Appendix B, items 15–16): the
chord midpoints (4.42/4.43, 4.52/4.53) are sums, not differences; the centre moves along the
chord's *normal* (4.46/4.47); b* is |P₃ − P₂| (4.49); R₂ has the factor 2 (4.50); and 4.59
swaps R₁ and R₂. The corrected forms are implemented.

>>> marks = np.array([[0.0, 5.0], [5.0, 5.0], [5.0, 0.0]])
>>> true = np.array([1.0, 1.0]); heading = 0.3
>>> d = marks - true
>>> bearings = np.arctan2(d[:, 1], d[:, 0]) - heading
>>> np.round(pose_from_three_bearings(marks, bearings), 9)
array([1. , 1. , 0.3])
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)


def bearing_circle(first: ArrayLike, second: ArrayLike, angle: float,
                   min_angle: float = 0.0) -> tuple[NDArray[np.float64], float]:
    """Circle of the points that see `second` at `angle` CCW from `first` (inscribed angle).

    Centre M = m + (c/2)·cot φ·n with m the chord midpoint, c the chord length and n the
    chord's left normal; radius R = c/(2|sin φ|). Valid for either sign of φ. Lengths are
    √(x² + y²) rather than `math.hypot`, so a C++ counterpart reproduces them bit for bit.

    Args:
        first: landmark Pᵢ (x, y) [m].
        second: landmark Pⱼ (x, y) [m].
        angle: φ = bearing to Pⱼ − bearing to Pᵢ, not 0 or π [rad].
        min_angle: φ nearer than this to 0 or π (|sin φ| ≤ sin min_angle) is singular: the
            vehicle is (almost) on the line through the pair and the circle degenerates to
            that line; 0 rejects only sin φ = 0 [rad].

    Returns:
        (centre (2,) [m], radius [m]).

    Raises:
        ValueError: when φ is singular or the landmarks coincide.

    >>> centre, radius = bearing_circle([0.0, 0.0], [2.0, 0.0], np.pi / 2)
    >>> np.round(centre, 12), round(radius, 12)
    (array([1., 0.]), 1.0)
    """
    p = np.asarray(first, dtype=float)
    q = np.asarray(second, dtype=float)
    chord = q - p
    length = math.sqrt(chord[0] * chord[0] + chord[1] * chord[1])
    phi = _wrap(angle)
    sin_phi = math.sin(phi)
    if abs(sin_phi) <= math.sin(min_angle) or length == 0.0:
        raise ValueError("bearing angle 0 or π (vehicle collinear with the landmarks)")
    normal = np.array([-chord[1], chord[0]]) / length
    centre = 0.5 * (p + q) + 0.5 * length * (math.cos(phi) / sin_phi) * normal
    return centre, length / (2.0 * abs(sin_phi))


def circle_intersections(centre_1: ArrayLike, radius_1: float, centre_2: ArrayLike,
                         radius_2: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Both intersections of two circles (4.54–4.58), y' clamped to 0 when they miss.

    In the frame with origin M₁ and x' toward M₂: x' = (R₁² − R₂² + L²)/(2L),
    y' = √(R₁² − x'²); the points are M₁ + x'e ± y'e⊥ with e⊥ = e rotated by +90°.

    Args:
        centre_1: M₁ [m].
        radius_1: R₁ [m].
        centre_2: M₂ ≠ M₁ [m].
        radius_2: R₂ [m].

    Returns:
        (point left of M₁→M₂, point right of it) [m].

    >>> left, right = circle_intersections([0.0, 0.0], 5.0, [8.0, 0.0], 5.0)
    >>> left, right
    (array([4., 3.]), array([ 4., -3.]))
    """
    m1 = np.asarray(centre_1, dtype=float)
    m2 = np.asarray(centre_2, dtype=float)
    axis = m2 - m1
    distance = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1])
    if distance == 0.0:
        raise ValueError("concentric circles (vehicle on the landmarks' circumcircle)")
    e = axis / distance
    e_perp = np.array([-e[1], e[0]])
    x = (radius_1 * radius_1 - radius_2 * radius_2 + distance * distance) / (2.0 * distance)
    y = math.sqrt(max(radius_1 * radius_1 - x * x, 0.0))
    return m1 + x * e + y * e_perp, m1 + x * e - y * e_perp


def pose_from_three_bearings(landmarks: ArrayLike, bearings: ArrayLike,
                             min_centre_distance: float = 1e-9,
                             min_angle: float = 0.0) -> NDArray[np.float64]:
    """Position and heading from bearings to three landmarks (4.40–4.58, corrected).

    The position is P₂ mirrored across the line of the circle centres M₁M₂; every length
    and dot product is written out in scalar operations so that a C++ counterpart
    (`ib2c/skills/fixes.hpp`) reproduces the result bit for bit.

    Args:
        landmarks: (3, 2) positions P₁, P₂, P₃, not collinear [m].
        bearings: (3,) bearings α, β, γ relative to the vehicle axis, CCW positive [rad].
        min_centre_distance: below this distance of the circle centres the vehicle is on
            the landmarks' circumcircle and the fix is undetermined [m].
        min_angle: passed to `bearing_circle` for both landmark pairs [rad].

    Returns:
        (x [m], y [m], θ [rad]) with θ in [−π, π].

    Raises:
        ValueError: at a singular configuration (on the circumcircle, or collinear with a
            landmark pair).

    >>> pose = pose_from_three_bearings([[4, 0], [0, 4], [-4, 0]], [-np.pi / 2, 0.0, np.pi / 2])
    >>> [round(float(v), 9) + 0.0 for v in pose]
    [0.0, 0.0, 1.570796327]
    """
    marks = np.asarray(landmarks, dtype=float)
    angles = np.asarray(bearings, dtype=float)
    centre_1, _ = bearing_circle(marks[0], marks[1], angles[1] - angles[0], min_angle)
    centre_2, _ = bearing_circle(marks[1], marks[2], angles[2] - angles[1], min_angle)
    between = centre_2 - centre_1
    distance = math.sqrt(between[0] * between[0] + between[1] * between[1])
    if distance < min_centre_distance:
        raise ValueError("vehicle on the landmarks' circumcircle: position undetermined")
    # both circles pass through P₂; the position is P₂ mirrored across the line M₁M₂
    axis = between / distance
    offset = marks[1] - centre_1
    along = float(offset[0] * axis[0] + offset[1] * axis[1])
    position = centre_1 + 2.0 * along * axis - offset
    to_first = marks[0] - position
    heading = _wrap(math.atan2(to_first[1], to_first[0]) - angles[0])
    return np.array([position[0], position[1], heading])


def position_from_two_ranges(first: ArrayLike, second: ArrayLike, range_1: float,
                             range_2: float, side: float = 1.0) -> NDArray[np.float64]:
    """Trilateration from ranges to two landmarks (4.59–4.60, with 4.59's R₁/R₂ swap fixed).

    x' = (R₁² − R₂² + L²)/(2L) and y' = √(R₁² − x'²) in the frame with origin P₁ and x'
    toward P₂; y' is clamped to 0 when noisy ranges leave the circles apart.

    Args:
        first: landmark P₁ [m].
        second: landmark P₂ ≠ P₁ [m].
        range_1: R₁, measured distance to P₁ [m].
        range_2: R₂, measured distance to P₂ [m].
        side: +1 for the solution left of P₁→P₂, −1 for the mirror one (prior knowledge).

    Returns:
        position (x, y) [m].

    >>> position_from_two_ranges([0.0, 0.0], [4.0, 0.0], 5.0, np.sqrt(17.0))
    array([3., 4.])
    """
    left, right = circle_intersections(first, range_1, second, range_2)
    return left if side >= 0.0 else right
