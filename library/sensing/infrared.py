"""Infrared triangulation range sensor, Sharp type (book §3.4.1).

The emitter and a position-sensitive detector sit a baseline l apart; the echo spot lands at
x = f·l/d on the detector (f the lens focal length), so d = f·l/x. Far objects put the spot
near x = 0 and leave the range; objects nearer than the minimum range push the spot past the
detector's peak response, where the output folds back and reads like a farther object.
"""

from __future__ import annotations

import numpy as np


def triangulation_range(spot_position: float, focal_length: float, baseline: float) -> float:
    """Range from the spot position, d = f·l/x.

    Args:
        spot_position: x, spot offset on the detector [m].
        focal_length: f [m].
        baseline: l, emitter–detector distance [m].

    Returns:
        The range [m]; +inf for x ≤ 0 (no spot, out of range).

    >>> round(triangulation_range(0.2e-3, 0.01, 0.02), 12)
    1.0
    """
    if spot_position <= 0.0:
        return float("inf")
    return focal_length * baseline / spot_position


def spot_position(distance: float, focal_length: float, baseline: float) -> float:
    """Spot offset on the detector for an object at `distance`, x = f·l/d.

    Args:
        distance: d [m], positive.
        focal_length: f [m].
        baseline: l [m].

    Returns:
        x [m].

    >>> round(spot_position(0.5, 0.01, 0.02) * 1e3, 12)
    0.4
    """
    return focal_length * baseline / distance


class InfraredModel:
    """A Sharp-type triangulating infrared sensor.

    Noise is white on the spot position, so the range error grows as d² like the real part.
    Below `min_range` the spot position folds back about its peak value f·l/min_range (the
    ambiguous near range); beyond `max_range`, or with no target, the reading is `max_range`.

    Attributes:
        min_range: nearest unambiguous range [m] (Sharp: 0.08).
        max_range: farthest range [m] (Sharp: 0.8).
        focal_length: f [m].
        baseline: l [m].
        spot_sigma: standard deviation of the spot position [m].

    >>> ir = InfraredModel()
    >>> ir.measure(0.3, None), ir.measure(2.0, None), round(ir.measure(0.06, None), 6)
    (0.3, 0.8, 0.12)
    """

    def __init__(self, min_range: float = 0.08, max_range: float = 0.8,
                 focal_length: float = 0.01, baseline: float = 0.02,
                 spot_sigma: float = 0.0) -> None:
        if not 0.0 < min_range < max_range:
            raise ValueError("need 0 < min_range < max_range")
        if focal_length <= 0.0 or baseline <= 0.0 or spot_sigma < 0.0:
            raise ValueError("focal_length and baseline must be positive, spot_sigma >= 0")
        self.min_range = float(min_range)
        self.max_range = float(max_range)
        self.focal_length = float(focal_length)
        self.baseline = float(baseline)
        self.spot_sigma = float(spot_sigma)

    def range_sigma(self, distance: float) -> float:
        """First-order standard deviation of the range reading at `distance`.

        Args:
            distance: d [m].

        Returns:
            σ_d = d²·σ_x/(f·l) [m].

        >>> model = InfraredModel(focal_length=0.01, baseline=0.02, spot_sigma=2e-6)
        >>> round(model.range_sigma(0.5), 12)
        0.0025
        """
        return distance * distance * self.spot_sigma / (self.focal_length * self.baseline)

    def measure(self, true_range: float, rng: np.random.Generator | None) -> float:
        """Range reading.

        Args:
            true_range: distance to the nearest object on the beam, +inf if none [m].
            rng: random source; may be None when `spot_sigma` is 0.

        Returns:
            The reported range in [min_range, max_range] [m].

        >>> InfraredModel().measure(float("inf"), None)
        0.8
        """
        if not true_range > 0.0 or true_range == float("inf"):
            return self.max_range
        product = self.focal_length * self.baseline
        peak = product / self.min_range
        spot = product / true_range
        if spot > peak:
            spot = 2.0 * peak - spot
        if self.spot_sigma > 0.0:
            if rng is None:
                raise ValueError("a random generator is needed when spot_sigma > 0")
            spot += self.spot_sigma * float(rng.standard_normal())
        if spot <= product / self.max_range:
            return self.max_range
        return min(product / spot, self.max_range) if spot < peak else self.min_range
