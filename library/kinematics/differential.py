"""Differential drive (book §2.2.1, eqs. 2.22–2.24): two fixed wheels on one axle.

The kinematic centre is the axle midpoint; the left wheel sits at +track_width/2 on the body
y-axis. The drive cannot move sideways, so `inverse` projects any vy away.

>>> drive = DifferentialDrive(track_width=0.5, wheel_radius=0.1)
>>> drive.inverse(1.0, 0.0, 2.0).tolist()
[5.0, 15.0]
>>> drive.forward(drive.inverse(1.0, 0.0, 2.0))
(1.0, 0.0, 2.0)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:  # numpy only for callers' arrays: a controller's per-cycle form needs none
    import numpy as np

from ib2c.library.kinematics.drive_base import DriveKinematics, require_positive
from ib2c.library.signature import Port


class DifferentialDrive(DriveKinematics):
    """Two independently driven fixed wheels on a common axle.

    Args:
        track_width: wheel separation [m] (the book's d is half of it).
        wheel_radius: radius of both wheels [m].

    >>> DifferentialDrive(0.4, 0.05).forward([10.0, 10.0])
    (0.5, 0.0, 0.0)
    """

    kind: ClassVar[str] = "differential"

    def __init__(self, track_width: float, wheel_radius: float) -> None:
        require_positive(self.kind, track_width=track_width, wheel_radius=wheel_radius)
        self.track_width = float(track_width)
        self.wheel_radius = float(wheel_radius)
        self.commands = (Port("left", "rad/s", doc="left wheel spin rate"),
                         Port("right", "rad/s", doc="right wheel spin rate"))

    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """Wheel rates ψ_l = (vx − dω)/r, ψ_r = (vx + dω)/r with d = track_width/2; vy is dropped.

        >>> DifferentialDrive(0.5, 0.1).inverse(0.0, 0.0, 1.0).tolist()
        [-2.5, 2.5]
        """
        result = self._output(out)
        half_track = 0.5 * self.track_width
        result[0] = (vx - half_track * omega) / self.wheel_radius
        result[1] = (vx + half_track * omega) / self.wheel_radius
        return result

    def forward(self, commands: np.ndarray) -> tuple[float, float, float]:
        """Body velocity from eq. 2.24: vx = r(ψ_l + ψ_r)/2, ω = r(ψ_r − ψ_l)/track_width.

        >>> DifferentialDrive(0.5, 0.1).forward([-2.5, 2.5])
        (0.0, 0.0, 1.0)
        """
        left = float(commands[0])
        right = float(commands[1])
        vx = 0.5 * self.wheel_radius * (left + right)
        omega = self.wheel_radius * (right - left) / self.track_width
        return vx, 0.0, omega

    def dof(self) -> int:
        """Two: forward speed and yaw rate (δ_m = 2, δ_s = 0).

        >>> DifferentialDrive(0.5, 0.1).dof()
        2
        """
        return 2
