"""The drive interface: body-frame velocity ↔ actuator commands of one wheeled base.

Every drive maps a body-frame velocity (vx forward, vy left, omega counter-clockwise, origin
at the drive's kinematic centre) to actuator commands and back. `inverse` fills a caller's
preallocated array so a controller cycle allocates nothing; `forward` is the least-squares
estimate of the body velocity that explains the commands.

>>> from ib2c.library.kinematics.drives import make_drive
>>> drive = make_drive("differential", track_width=0.5, wheel_radius=0.1)
>>> isinstance(drive, DriveKinematics), drive.dof()
(True, 2)
"""

from __future__ import annotations

import abc
import math
from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:  # numpy only for callers' arrays: a controller's per-cycle form needs none
    import numpy as np

from ib2c.library.signature import Port


class DriveKinematics(abc.ABC):
    """Forward and inverse kinematics of one drive type.

    Attributes:
        kind: the name `make_drive` knows the drive by.
        commands: actuator command ports in the order of the command vector.
    """

    kind: ClassVar[str]
    commands: tuple[Port, ...]

    @abc.abstractmethod
    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """Actuator commands realising a body-frame velocity.

        Args:
            vx: forward velocity of the kinematic centre [m/s].
            vy: leftward velocity of the kinematic centre [m/s].
            omega: yaw rate, counter-clockwise positive [rad/s].
            out: preallocated array of `len(commands)` floats to fill, or None to allocate.

        Returns:
            The command vector in the order of `commands` (the array `out` if given).
        """

    @abc.abstractmethod
    def forward(self, commands: np.ndarray) -> tuple[float, float, float]:
        """Body-frame velocity (vx [m/s], vy [m/s], omega [rad/s]) produced by `commands`.

        Args:
            commands: command vector in the order of `commands` [port units].
        """

    @abc.abstractmethod
    def dof(self) -> int:
        """Number of independently controllable body degrees of freedom (2 or 3)."""

    def _output(self, out: np.ndarray | None) -> np.ndarray:
        """The array to fill: `out`, or a fresh one when the caller passed none."""
        if out is None:
            import numpy as np  # a fresh array for batch callers; a controller passes its own

            return np.zeros(len(self.commands))
        if getattr(out, "shape", (len(out),)) != (len(self.commands),):
            raise ValueError(f"{self.kind}: out must have shape ({len(self.commands)},)")
        return out


def require_positive(kind: str, **values: float) -> None:
    """Reject non-positive or non-finite geometric parameters.

    Args:
        kind: drive name used in the error message.
        **values: parameter name → value [m].

    Raises:
        ValueError: if a value is not a finite positive number.

    >>> require_positive("differential", track_width=0.5)
    >>> require_positive("differential", track_width=0.0)
    Traceback (most recent call last):
    ...
    ValueError: differential: track_width must be finite and > 0, got 0.0
    """
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{kind}: {name} must be finite and > 0, got {value!r}")
