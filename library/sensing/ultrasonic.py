"""Ultrasonic time-of-flight ranging (book §3.4.2).

The range is L = c·t/2 with the speed of sound c ≈ 331.3 + 0.606·T[°C] m/s (the book uses a
constant 330 m/s). A sensor converts the echo time with the speed it assumes; air at another
temperature scales every reading. Failure modes modelled here: no echo from a smooth surface hit
beyond a critical incidence angle (specular reflection), earlier foreign echoes of other sensors
(crosstalk), and the range limits (Polaroid: 0.2–10.5 m, 30° cone).
"""

from __future__ import annotations

import math

import numpy as np

BOOK_SPEED_OF_SOUND = 330.0


def speed_of_sound(temperature: float) -> float:
    """Speed of sound in air, linearised in temperature.

    Args:
        temperature: air temperature [°C].

    Returns:
        331.3 + 0.606·T [m/s].

    >>> round(speed_of_sound(20.0), 9)
    343.42
    """
    return 331.3 + 0.606 * temperature


def range_from_time_of_flight(time_of_flight: float,
                              speed: float = BOOK_SPEED_OF_SOUND) -> float:
    """Range from an echo's round-trip time, L = c·t/2.

    Args:
        time_of_flight: round-trip time t_L [s].
        speed: propagation speed c [m/s].

    Returns:
        The range [m].

    >>> round(range_from_time_of_flight(0.02), 12)
    3.3
    """
    return 0.5 * speed * time_of_flight


def time_of_flight_from_range(distance: float, speed: float = BOOK_SPEED_OF_SOUND) -> float:
    """Round-trip time of an echo from an object at `distance`, t = 2L/c.

    Args:
        distance: range L [m].
        speed: propagation speed c [m/s].

    Returns:
        Round-trip time [s].

    >>> round(time_of_flight_from_range(3.3), 12)
    0.02
    """
    return 2.0 * distance / speed


def wavelength(frequency: float, speed: float = BOOK_SPEED_OF_SOUND) -> float:
    """Acoustic wavelength λ = c/f.

    Args:
        frequency: f [Hz].
        speed: c [m/s].

    Returns:
        λ [m].

    >>> round(wavelength(50_000.0) * 1e3, 9)
    6.6
    """
    return speed / frequency


class SonarModel:
    """An ultrasonic range sensor as a simulator uses it.

    The simulator finds the nearest object inside the beam cone (`ray_angles` gives directions
    to cast) and passes its range and the angle between the beam and the surface normal.

    Attributes:
        min_range: nearest measurable range; nearer objects read as min_range [m].
        max_range: farthest range, reported when there is no echo [m].
        beam_width: full opening angle of the cone [rad].
        specular_angle: incidence angle beyond which a smooth surface returns no echo [rad].
        sigma: standard deviation of the absolute range noise [m].
        relative_sigma: standard deviation of the noise proportional to range [1].
        assumed_temperature: temperature the sensor's speed of sound is set for [°C].
        air_temperature: actual air temperature [°C].
        crosstalk_probability: chance per reading of a foreign echo at a random range [1].

    >>> sonar = SonarModel()
    >>> sonar.measure(2.0, 0.1, None), sonar.measure(2.0, 0.6, None)
    (2.0, 10.5)
    """

    def __init__(self, min_range: float = 0.2, max_range: float = 10.5,
                 beam_width: float = math.radians(30.0),
                 specular_angle: float = math.radians(25.0), sigma: float = 0.0,
                 relative_sigma: float = 0.0, assumed_temperature: float = 20.0,
                 air_temperature: float = 20.0, crosstalk_probability: float = 0.0) -> None:
        if not 0.0 <= min_range < max_range:
            raise ValueError("need 0 <= min_range < max_range")
        if not 0.0 < beam_width < math.pi or not 0.0 < specular_angle <= math.pi / 2:
            raise ValueError("beam_width must lie in (0, π), specular_angle in (0, π/2]")
        if sigma < 0.0 or relative_sigma < 0.0 or not 0.0 <= crosstalk_probability <= 1.0:
            raise ValueError("noise must be non-negative, crosstalk_probability in [0, 1]")
        self.min_range = float(min_range)
        self.max_range = float(max_range)
        self.beam_width = float(beam_width)
        self.specular_angle = float(specular_angle)
        self.sigma = float(sigma)
        self.relative_sigma = float(relative_sigma)
        self.assumed_temperature = float(assumed_temperature)
        self.air_temperature = float(air_temperature)
        self.crosstalk_probability = float(crosstalk_probability)

    @property
    def range_scale(self) -> float:
        """Ratio reported/true range caused by the temperature mismatch [1].

        >>> round(SonarModel(assumed_temperature=20.0, air_temperature=0.0).range_scale, 9)
        1.036583157
        """
        return speed_of_sound(self.assumed_temperature) / speed_of_sound(self.air_temperature)

    def ray_angles(self, count: int) -> np.ndarray:
        """Evenly spread ray directions across the cone, relative to the sensor axis.

        Args:
            count: number of rays (≥ 1; one ray is the axis).

        Returns:
            Angles in [−beam_width/2, beam_width/2] [rad].

        >>> np.degrees(SonarModel().ray_angles(3)).round(9).tolist()
        [-15.0, 0.0, 15.0]
        """
        if count == 1:
            return np.zeros(1)
        return np.linspace(-0.5 * self.beam_width, 0.5 * self.beam_width, count)

    def in_beam(self, bearing: float) -> bool:
        """Tell whether a direction relative to the sensor axis lies in the cone.

        Args:
            bearing: angle from the sensor axis [rad].

        Returns:
            True inside the cone.

        >>> SonarModel().in_beam(math.radians(14.0)), SonarModel().in_beam(math.radians(16.0))
        (True, False)
        """
        return abs(bearing) <= 0.5 * self.beam_width

    def measure(self, true_range: float, incidence_angle: float,
                rng: np.random.Generator | None,
                foreign_echo_range: float = float("inf")) -> float:
        """Range reading of one ping.

        Args:
            true_range: distance to the nearest object in the cone, +inf if none [m].
            incidence_angle: angle between the beam and that surface's normal [rad].
            rng: random source; may be None without noise and crosstalk.
            foreign_echo_range: range at which another sensor's ping arrives as if it were an
                echo of this one (crosstalk from simultaneous firing) [m].

        Returns:
            The reported range [m]: max_range on a specular miss or without echo.

        >>> SonarModel().measure(3.0, 0.0, None, foreign_echo_range=1.2)
        1.2
        """
        needs_rng = self.sigma > 0.0 or self.relative_sigma > 0.0 \
            or self.crosstalk_probability > 0.0
        if needs_rng and rng is None:
            raise ValueError("a random generator is needed for noise or crosstalk")
        echo = true_range * self.range_scale
        if abs(incidence_angle) > self.specular_angle or not echo < self.max_range:
            echo = float("inf")
        elif rng is not None and (self.sigma > 0.0 or self.relative_sigma > 0.0):
            spread = math.hypot(self.sigma, self.relative_sigma * echo)
            echo += spread * float(rng.standard_normal())
        echo = min(echo, foreign_echo_range)
        if rng is not None and self.crosstalk_probability > 0.0 \
                and rng.random() < self.crosstalk_probability:
            echo = min(echo, float(rng.uniform(self.min_range, self.max_range)))
        if echo >= self.max_range:
            return self.max_range
        return max(echo, self.min_range)
