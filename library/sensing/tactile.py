"""Tactile sensors: switch, bumper and force sensor (book §3.1).

A switch closes when the contact force exceeds a minimum; a bumper is an elastic shield whose
switches turn any contact into one event — the last-resort trigger for an emergency stop. A
force sensor (strain gauge) reports force within a range at a fixed resolution.
"""

from __future__ import annotations

import numpy as np


class SwitchModel:
    """A spring-loaded contact switch.

    Attributes:
        minimum_force: force at which the contact closes [N].

    >>> SwitchModel(minimum_force=2.0).measure(1.5), SwitchModel(2.0).measure(2.0)
    (0.0, 1.0)
    """

    def __init__(self, minimum_force: float = 1.0) -> None:
        if minimum_force < 0.0:
            raise ValueError("minimum_force must not be negative")
        self.minimum_force = float(minimum_force)

    def measure(self, force: float) -> float:
        """Switch level for a contact force.

        Args:
            force: magnitude of the contact force [N].

        Returns:
            1.0 when closed, 0.0 when open.

        >>> SwitchModel(0.5).measure(3.0)
        1.0
        """
        return 1.0 if force >= self.minimum_force else 0.0


class BumperModel:
    """A bumper: any contact with the shield closes it; the reading is a stimulation-ready level.

    Attributes:
        release_cycles: cycles the reading stays 1 after the contact ends, so a bouncing shield
            does not chatter [1].

    >>> bumper = BumperModel()
    >>> bumper.measure(True), bumper.measure(False)
    (1.0, 0.0)
    """

    def __init__(self, release_cycles: int = 0) -> None:
        if release_cycles < 0:
            raise ValueError("release_cycles must not be negative")
        self.release_cycles = int(release_cycles)
        self.reset()

    def reset(self) -> None:
        """Forget any past contact."""
        self._hold = 0

    def measure(self, contact: bool) -> float:
        """Bumper level this cycle.

        Args:
            contact: whether the shield touches an obstacle now.

        Returns:
            1.0 while pressed (or held after release), else 0.0.

        >>> bumper = BumperModel(release_cycles=1)
        >>> [bumper.measure(c) for c in (True, False, False)]
        [1.0, 1.0, 0.0]
        """
        if contact:
            self._hold = self.release_cycles
            return 1.0
        if self._hold > 0:
            self._hold -= 1
            return 1.0
        return 0.0


class ForceSensorModel:
    """A strain-gauge force sensor with range, resolution and noise.

    Defaults follow the CROMSCI wheel force sensor (vertical axis: up to 1500 N, 1 N steps).

    Attributes:
        max_force: largest magnitude reported; larger forces saturate [N].
        minimum_force: smaller magnitudes read as 0 [N].
        resolution: quantisation step [N].
        sigma: standard deviation of additive noise [N].

    >>> sensor = ForceSensorModel(max_force=1500.0, resolution=1.0)
    >>> sensor.measure(1234.4, np.random.default_rng(0)), sensor.measure(2000.0, None)
    (1234.0, 1500.0)
    """

    def __init__(self, max_force: float = 1500.0, minimum_force: float = 0.0,
                 resolution: float = 1.0, sigma: float = 0.0) -> None:
        if max_force <= 0.0 or resolution < 0.0 or sigma < 0.0 or minimum_force < 0.0:
            raise ValueError("force sensor parameters must be non-negative, max_force positive")
        self.max_force = float(max_force)
        self.minimum_force = float(minimum_force)
        self.resolution = float(resolution)
        self.sigma = float(sigma)

    def measure(self, force: float, rng: np.random.Generator | None) -> float:
        """Force reading.

        Args:
            force: true signed force along the axis [N].
            rng: random source; may be None when `sigma` is 0.

        Returns:
            The noisy, saturated, quantised force [N].

        >>> ForceSensorModel(minimum_force=5.0).measure(-3.0, None)
        0.0
        """
        value = float(force)
        if self.sigma > 0.0:
            if rng is None:
                raise ValueError("a random generator is needed when sigma > 0")
            value += self.sigma * float(rng.standard_normal())
        value = min(max(value, -self.max_force), self.max_force)
        if abs(value) < self.minimum_force:
            return 0.0
        if self.resolution > 0.0:
            value = self.resolution * round(value / self.resolution)
        return value + 0.0
