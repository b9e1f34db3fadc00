"""Mecanum drive (PRIAMOS, book §2.2.3), re-derived from the Swedish-wheel constraint 2.21.

Four wheels with 45° rollers in the X arrangement (diagonal wheels share the roller
orientation) at (±half_length, ±half_width). With k = half_length + half_width (the book's
√2·d for a square layout):

    ψ̇_FL = (vx − vy − kω)/r    ψ̇_FR = (vx + vy + kω)/r
    ψ̇_RL = (vx + vy − kω)/r    ψ̇_RR = (vx − vy + kω)/r

The forward map is the pseudo-inverse; the book's printed eqs. 2.32–2.33 have a wrong yaw row
(it is the consistency row) and a factor 4 too large.

>>> drive = MecanumDrive(half_length=0.3, half_width=0.2, wheel_radius=0.05)
>>> drive.inverse(0.0, 0.0, 1.0).round(12).tolist()
[-10.0, 10.0, -10.0, 10.0]
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:  # numpy only for callers' arrays: a controller's per-cycle form needs none
    import numpy as np

from ib2c.library.kinematics.drive_base import DriveKinematics, require_positive
from ib2c.library.signature import Port


class MecanumDrive(DriveKinematics):
    """Four Mecanum wheels; commands `front_left, front_right, rear_left, rear_right` [rad/s].

    Args:
        half_length: centre → front (and rear) axle [m].
        half_width: centre → left (and right) wheel plane [m].
        wheel_radius: radius of all wheels [m].

    >>> MecanumDrive(0.3, 0.2, 0.05).forward([-10.0, 10.0, 10.0, -10.0])
    (0.0, 0.5, 0.0)
    """

    kind: ClassVar[str] = "mecanum"

    def __init__(self, half_length: float, half_width: float, wheel_radius: float) -> None:
        require_positive(self.kind, half_length=half_length, half_width=half_width,
                         wheel_radius=wheel_radius)
        self.half_length = float(half_length)
        self.half_width = float(half_width)
        self.wheel_radius = float(wheel_radius)
        self.commands = tuple(Port(name, "rad/s", doc=f"{name.replace('_', ' ')} wheel spin rate")
                              for name in ("front_left", "front_right", "rear_left", "rear_right"))

    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """Wheel spin rates from eq. 2.21 with the book's wheel parameters.

        >>> MecanumDrive(0.3, 0.2, 0.05).inverse(1.0, 0.0, 0.0).tolist()
        [20.0, 20.0, 20.0, 20.0]
        """
        result = self._output(out)
        lever = (self.half_length + self.half_width) * omega
        result[0] = (vx - vy - lever) / self.wheel_radius
        result[1] = (vx + vy + lever) / self.wheel_radius
        result[2] = (vx + vy - lever) / self.wheel_radius
        result[3] = (vx - vy + lever) / self.wheel_radius
        return result

    def forward(self, commands: np.ndarray) -> tuple[float, float, float]:
        """Least-squares body velocity (pseudo-inverse of the inverse map).

        >>> [round(v, 12) for v in MecanumDrive(0.3, 0.2, 0.05).forward(
        ...     [-10.0, 10.0, -10.0, 10.0])]
        [0.0, 0.0, 1.0]
        """
        front_left, front_right = float(commands[0]), float(commands[1])
        rear_left, rear_right = float(commands[2]), float(commands[3])
        quarter = 0.25 * self.wheel_radius
        return (quarter * (front_left + front_right + rear_left + rear_right),
                quarter * (-front_left + front_right + rear_left - rear_right),
                quarter * (-front_left + front_right - rear_left + rear_right)
                / (self.half_length + self.half_width))

    def consistency_residual(self, commands: np.ndarray) -> float:
        """The no-slip condition ψ̇_FL + ψ̇_FR − ψ̇_RL − ψ̇_RR, zero for a rigid motion [rad/s].

        >>> drive = MecanumDrive(0.3, 0.2, 0.05)
        >>> abs(drive.consistency_residual(drive.inverse(0.4, -0.3, 0.7))) < 1e-12
        True
        """
        return (float(commands[0]) + float(commands[1])
                - float(commands[2]) - float(commands[3]))

    def dof(self) -> int:
        """Three (δ_m = 3).

        >>> MecanumDrive(0.3, 0.2, 0.05).dof()
        3
        """
        return 3
