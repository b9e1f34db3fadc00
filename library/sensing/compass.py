"""Magnetic compass (flux-gate) heading model (book §3.2.2).

Two crossed flux-gate slabs measure the horizontal field (B_x, B_y) in the body frame; the field
direction there is μ = atan2(B_y, B_x) and the yaw relative to magnetic north (CCW positive) is
ψ_m = −μ. Yaw relative to true north follows with the declination δ (angle from true to
magnetic north, positive east): ψ = ψ_m − δ. Metal in walls and ceilings adds a disturbing field
in the world frame; the vehicle's own iron adds a constant field in the body frame (hard iron).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the random source of a simulation; a controller needs none
    import numpy as np


def wrap_angle(angle: float) -> float:
    """Wrap an angle into (−π, π].

    Args:
        angle: any angle [rad].

    Returns:
        The equivalent angle in (−π, π] [rad].

    >>> round(wrap_angle(3.0 * math.pi / 2.0), 12)
    -1.570796326795
    """
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


def heading_from_field(field_x: float, field_y: float) -> float:
    """Yaw relative to magnetic north from the horizontal field in the body frame.

    Args:
        field_x: field component along the body x axis (forward) [T].
        field_y: field component along the body y axis (left) [T].

    Returns:
        ψ_m = −atan2(B_y, B_x), CCW positive [rad].

    >>> round(math.degrees(heading_from_field(math.cos(-math.pi / 6), math.sin(-math.pi / 6))), 9)
    30.0
    """
    return wrap_angle(-math.atan2(field_y, field_x))


def true_heading_from_magnetic(magnetic_heading: float, declination: float) -> float:
    """Yaw relative to true north from a magnetic heading.

    Args:
        magnetic_heading: yaw relative to magnetic north, CCW positive [rad].
        declination: angle from true to magnetic north, positive east [rad].

    Returns:
        ψ_m − δ wrapped into (−π, π] [rad].

    >>> round(math.degrees(true_heading_from_magnetic(0.0, math.radians(10.0))), 9)
    -10.0
    """
    return wrap_angle(magnetic_heading - declination)


class CompassModel:
    """A two-axis flux-gate compass on a level vehicle.

    The reading is computed from the field the slabs see, so disturbances bend it exactly as a
    real compass: Earth field (strength along magnetic north) plus a world-frame disturbance
    plus the vehicle's hard-iron field, plus white noise on each axis.

    Attributes:
        declination: angle from true to magnetic north, positive east [rad].
        field_strength: horizontal Earth field [T].
        hard_iron: constant field of the vehicle in the body frame, (x, y) [T].
        field_noise: standard deviation of the noise on each slab [T].
        report_true_north: when true, the reading is corrected by the declination.

    >>> compass = CompassModel(declination=math.radians(2.0), report_true_north=False)
    >>> round(math.degrees(compass.measure(math.radians(30.0), None)), 9)
    32.0
    """

    def __init__(self, declination: float = 0.0, field_strength: float = 20e-6,
                 hard_iron: tuple[float, float] = (0.0, 0.0), field_noise: float = 0.0,
                 report_true_north: bool = True) -> None:
        if field_strength <= 0.0 or field_noise < 0.0:
            raise ValueError("field_strength must be positive and field_noise non-negative")
        self.declination = float(declination)
        self.field_strength = float(field_strength)
        self.hard_iron = (float(hard_iron[0]), float(hard_iron[1]))
        self.field_noise = float(field_noise)
        self.report_true_north = bool(report_true_north)

    def body_field(self, true_heading: float,
                   disturbance: tuple[float, float] = (0.0, 0.0)) -> tuple[float, float]:
        """Noise-free horizontal field in the body frame.

        Args:
            true_heading: yaw relative to true north, CCW positive [rad].
            disturbance: extra field in the true-north world frame, (north, west) [T].

        Returns:
            (B_x, B_y) in the body frame [T].

        >>> bx, by = CompassModel().body_field(math.pi / 2)
        >>> round(bx * 1e6, 9), round(by * 1e6, 9)
        (0.0, -20.0)
        """
        # Magnetic north lies at −δ (CCW) from true north.
        north_x = self.field_strength * math.cos(-self.declination) + disturbance[0]
        north_y = self.field_strength * math.sin(-self.declination) + disturbance[1]
        c, s = math.cos(true_heading), math.sin(true_heading)
        body_x = c * north_x + s * north_y + self.hard_iron[0]
        body_y = -s * north_x + c * north_y + self.hard_iron[1]
        return body_x, body_y

    def measure(self, true_heading: float, rng: np.random.Generator | None,
                disturbance: tuple[float, float] = (0.0, 0.0)) -> float:
        """Compass heading.

        Args:
            true_heading: yaw relative to true north, CCW positive [rad].
            rng: random source; may be None when `field_noise` is 0.
            disturbance: extra field in the true-north world frame, (north, west) [T].

        Returns:
            Heading relative to true north (or magnetic north when `report_true_north` is
            false), wrapped into (−π, π] [rad].

        >>> compass = CompassModel(declination=math.radians(2.0))
        >>> round(math.degrees(compass.measure(math.radians(30.0), None)), 9)
        30.0
        """
        body_x, body_y = self.measure_field(true_heading, rng, disturbance)
        return self.heading(body_x, body_y)

    def measure_field(self, true_heading: float, rng: np.random.Generator | None,
                      disturbance: tuple[float, float] = (0.0, 0.0)) -> tuple[float, float]:
        """The field the two slabs measure, noise included: the compass's raw reading.

        Args:
            true_heading: yaw relative to true north, CCW positive [rad].
            rng: random source; may be None when `field_noise` is 0.
            disturbance: extra field in the true-north world frame, (north, west) [T].

        Returns:
            (B_x, B_y) in the body frame [T].

        >>> bx, by = CompassModel().measure_field(0.0, None)
        >>> round(bx * 1e6, 9), round(by * 1e6, 9)
        (20.0, 0.0)
        """
        body_x, body_y = self.body_field(true_heading, disturbance)
        if self.field_noise > 0.0:
            if rng is None:
                raise ValueError("a random generator is needed when field_noise > 0")
            body_x += self.field_noise * float(rng.standard_normal())
            body_y += self.field_noise * float(rng.standard_normal())
        return body_x, body_y

    def heading(self, field_x: float, field_y: float) -> float:
        """The heading this compass reports for a measured body field.

        >>> round(math.degrees(CompassModel().heading(0.0, -20e-6)), 9)
        90.0
        """
        magnetic = heading_from_field(field_x, field_y)
        return true_heading_from_magnetic(magnetic, self.declination) if self.report_true_north \
            else magnetic

