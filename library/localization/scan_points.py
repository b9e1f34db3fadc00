"""The body-frame points of a laser scan's beams, for the feature and scan-matching skills.

What `localization.skills_features` and `slam.scan_matcher` read of a scan: the end point of
every measured beam nearer than max_range, in the body frame, on preallocated lists (no numpy,
so a controller matching scans on lists loads none).

>>> [param.name for param in FEATURE_SCAN_PARAMS][-1]
'max_range'
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from ib2c.library.sensing.skills_scan import SCAN_PARAMS, BeamDirections
from ib2c.library.signature import Param

_NAN = math.nan

FEATURE_SCAN_PARAMS: tuple[Param, ...] = SCAN_PARAMS + (
    Param("max_range", math.inf, range=(0.0, math.inf), unit="m",
          doc="ranges at or beyond it are no echo, not points (+inf: none)"),
)
"""The scan geometry of the feature skills: that of every scan skill plus max_range."""


def _whole(value: float, low: int, high: int) -> int:
    """A whole-number param: the fractional part dropped, clamped to [low, high], NaN → low."""
    if not value >= low:
        return low
    if value > high:
        return high
    return int(value)


class ScanPoints:
    """Body-frame end points of a scan's measured beams nearer than max_range, preallocated.

    Args:
        count: number of beams.

    >>> points = ScanPoints(4)
    >>> points.update([1.0, math.nan, math.inf, 8.0], 0.0, 0.0, 0.5, 0.0, 0.0, 8.0)
    >>> points.valid, points.x[0]
    ([True, False, False, False], 1.5)
    """

    def __init__(self, count: int) -> None:
        self.count = count
        self.beams = BeamDirections(count)
        self.range: list[float] = [_NAN] * count
        self.x: list[float] = [_NAN] * count
        self.y: list[float] = [_NAN] * count
        self.valid: list[bool] = [False] * count

    def update(self, ranges: Sequence[float], first_angle: float, angle_increment: float,
               mount_x: float, mount_y: float, mount_yaw: float,
               max_range: float = math.inf) -> None:
        """Compute the points of `ranges` [m] for the scan geometry [rad, rad, m, m, rad, m]."""
        beams = self.beams
        beams.update(mount_yaw + first_angle, angle_increment)
        for index in range(self.count):
            distance = float(ranges[index])
            self.range[index] = distance
            if distance >= 0.0 and distance < max_range:
                self.x[index] = mount_x + distance * beams.cos[index]
                self.y[index] = mount_y + distance * beams.sin[index]
                self.valid[index] = True
            else:
                self.x[index] = self.y[index] = _NAN
                self.valid[index] = False

    def update_from(self, ranges: Sequence[float], params: Mapping[str, float]) -> None:
        """`update` with the scan geometry taken from a module's params."""
        self.update(ranges, params["first_angle"], params["angle_increment"], params["mount_x"],
                    params["mount_y"], params["mount_yaw"], params["max_range"])
