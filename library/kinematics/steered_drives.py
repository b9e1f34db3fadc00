"""Drives of independently steered and driven standard wheels, plus the synchro drive.

Every wheel i sits at (x_i, y_i) in the body frame; its contact point moves with the rigid-body
velocity (vx − ω y_i, vy + ω x_i). The inverse steers the wheel along that velocity and spins
it at |v_i| / r (the atan2 branch: speed ≥ 0); this is the rigid-body form of the book's
generalized omnidrive (eqs. 2.53–2.54, corrected) and equals eqs. 2.26–2.27 for the
three-wheel drive. The forward map is the least-squares rigid-body fit to all wheel
velocities (both rolling and no-sliding rows of eq. 2.19), in closed form so no cycle
allocates. A wheel whose velocity vanishes keeps its previous steering angle. Spin rates use
the library's `hypot` (`ib2c.library.mathfn`), whose fixed order the C++ drives repeat: Python's
and libm's `hypot` round differently in the last bit.

Every `steer*` command is the angle of the wheel's rolling direction from the body x-axis.

>>> drive = OmniSteeredDrive(wheel_distance=0.3, wheel_radius=0.1)
>>> [round(value, 12) for value in drive.forward(drive.inverse(0.2, -0.1, 0.5))]
[0.2, -0.1, 0.5]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:  # numpy only for callers' arrays: a controller's per-cycle form needs none
    import numpy as np

from ib2c.library.kinematics.drive_base import DriveKinematics, require_positive
from ib2c.library.mathfn import hypot
from ib2c.library.signature import Port


class SteeredWheelDrive(DriveKinematics):
    """Generalized omnidrive: n ≥ 2 steered, driven wheels at arbitrary positions.

    Commands: `steer1..n` [rad], then `speed1..n` [rad/s].

    Args:
        wheel_positions: (x_i, y_i) of each wheel contact point in the body frame [m].
        wheel_radius: radius of all wheels [m].

    >>> drive = SteeredWheelDrive([(0.5, 0.0), (-0.5, 0.0)], wheel_radius=0.1)
    >>> drive.inverse(0.0, 0.0, 1.0).round(12).tolist()
    [1.570796326795, -1.570796326795, 5.0, 5.0]
    """

    kind: ClassVar[str] = "generalized_omni"

    def __init__(self, wheel_positions: Sequence[tuple[float, float]],
                 wheel_radius: float) -> None:
        require_positive(self.kind, wheel_radius=wheel_radius)
        positions = [(float(x), float(y)) for x, y in wheel_positions]
        if len(positions) < 2 or not all(map(math.isfinite, (c for p in positions for c in p))):
            raise ValueError(f"{self.kind}: need at least two finite wheel positions")
        centroid = (math.fsum(x for x, _ in positions) / len(positions),
                    math.fsum(y for _, y in positions) / len(positions))
        spread = math.fsum((x - centroid[0]) ** 2 + (y - centroid[1]) ** 2
                           for x, y in positions)
        if spread <= 0.0:
            raise ValueError(f"{self.kind}: wheel positions must not all coincide")
        self.wheel_radius = float(wheel_radius)
        self.wheel_x = tuple(x for x, _ in positions)
        self.wheel_y = tuple(y for _, y in positions)
        self._centroid = centroid
        self._spread = spread
        self._steer = [0.0] * len(positions)
        count = len(positions)
        self.commands = (
            *(Port(f"steer{i + 1}", "rad", doc=f"rolling direction of wheel {i + 1}")
              for i in range(count)),
            *(Port(f"speed{i + 1}", "rad/s", doc=f"spin rate of wheel {i + 1}")
              for i in range(count)),
        )

    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """Steer each wheel along its contact velocity, spin it at |v_i| / r.

        >>> SteeredWheelDrive([(0.0, 0.5), (0.0, -0.5)], 0.1).inverse(1.0, 0.0, 0.0).tolist()
        [0.0, 0.0, 10.0, 10.0]
        """
        result = self._output(out)
        count = len(self.wheel_x)
        for i in range(count):
            wheel_vx = vx - omega * self.wheel_y[i]
            wheel_vy = vy + omega * self.wheel_x[i]
            if wheel_vx != 0.0 or wheel_vy != 0.0:
                self._steer[i] = math.atan2(wheel_vy, wheel_vx)
            result[i] = self._steer[i]
            result[count + i] = hypot(wheel_vx, wheel_vy) / self.wheel_radius
        return result

    def forward(self, commands: np.ndarray) -> tuple[float, float, float]:
        """Least-squares rigid-body velocity explaining all wheel velocities.

        With centroid c, mean wheel velocity ū and centred positions p_i − c:
        ω = Σ (p_i − c) × u_i / Σ |p_i − c|², v = ū − ω ẑ × c.

        >>> SteeredWheelDrive([(0.0, 0.5), (0.0, -0.5)], 0.1).forward(
        ...     [0.0, 0.0, 10.0, 10.0])
        (1.0, 0.0, 0.0)
        """
        count = len(self.wheel_x)
        mean_x = mean_y = moment = 0.0
        centre_x, centre_y = self._centroid
        for i in range(count):
            speed = self.wheel_radius * float(commands[count + i])
            steer = float(commands[i])
            wheel_vx = speed * math.cos(steer)
            wheel_vy = speed * math.sin(steer)
            mean_x += wheel_vx
            mean_y += wheel_vy
            moment += ((self.wheel_x[i] - centre_x) * wheel_vy
                       - (self.wheel_y[i] - centre_y) * wheel_vx)
        mean_x /= count
        mean_y /= count
        omega = moment / self._spread
        return mean_x + omega * centre_y, mean_y - omega * centre_x, omega

    def dof(self) -> int:
        """Three: every body velocity is realisable.

        >>> SteeredWheelDrive([(0.0, 0.5), (0.0, -0.5)], 0.1).dof()
        3
        """
        return 3

    def reset(self) -> None:
        """Forget the remembered steering angles (all back to 0)."""
        for i in range(len(self._steer)):
            self._steer[i] = 0.0


class OmniSteeredDrive(SteeredWheelDrive):
    """Three steered standard wheels on a circle (CROMSCI, book §2.2.2).

    Args:
        wheel_distance: centre → wheel contact point, the book's d [m].
        wheel_radius: radius of all wheels [m].
        wheel_angle1: polar angle α₁ of wheel 1 from the body x-axis [rad].
        wheel_angle2: polar angle α₂ of wheel 2 [rad].
        wheel_angle3: polar angle α₃ of wheel 3 [rad].

    >>> [port.name for port in OmniSteeredDrive(0.3, 0.1).commands]
    ['steer1', 'steer2', 'steer3', 'speed1', 'speed2', 'speed3']
    """

    kind: ClassVar[str] = "omni_steered"

    def __init__(self, wheel_distance: float, wheel_radius: float,
                 wheel_angle1: float = 0.5 * math.pi, wheel_angle2: float = 7.0 * math.pi / 6.0,
                 wheel_angle3: float = 11.0 * math.pi / 6.0) -> None:
        require_positive(self.kind, wheel_distance=wheel_distance)
        self.wheel_distance = float(wheel_distance)
        self.wheel_angles = (float(wheel_angle1), float(wheel_angle2), float(wheel_angle3))
        super().__init__([(wheel_distance * math.cos(a), wheel_distance * math.sin(a))
                          for a in self.wheel_angles], wheel_radius)


class OmniTwoSteeredDrive(SteeredWheelDrive):
    """Two steered, driven wheels at (0, ±d) plus passive castors (book §2.3.6, eqs. 2.50–2.52).

    Wheel 1 is the left one at (0, +d), wheel 2 the right one at (0, −d); the forward map
    fits three unknowns to four wheel velocity components.

    Args:
        wheel_distance: centre → each steered wheel, the book's d [m].
        wheel_radius: radius of the steered wheels [m].

    >>> OmniTwoSteeredDrive(0.5, 0.1).inverse(0.0, 1.0, 0.0).round(12).tolist()
    [1.570796326795, 1.570796326795, 10.0, 10.0]
    """

    kind: ClassVar[str] = "omni_two_steered"

    def __init__(self, wheel_distance: float, wheel_radius: float) -> None:
        require_positive(self.kind, wheel_distance=wheel_distance)
        self.wheel_distance = float(wheel_distance)
        super().__init__([(0.0, wheel_distance), (0.0, -wheel_distance)], wheel_radius)


class SynchroDrive(DriveKinematics):
    """All wheels steered and driven together; the chassis never turns (eqs. 2.48–2.49).

    Commands: `steer` φ, the common wheel direction relative to the body [rad], and `speed`,
    the common spin rate [rad/s]. The inverse drops ω, which the drive cannot realise.

    Args:
        wheel_radius: radius of all wheels [m].

    >>> SynchroDrive(0.1).inverse(0.0, 1.0, 0.0).round(12).tolist()
    [1.570796326795, 10.0]
    """

    kind: ClassVar[str] = "synchro"

    def __init__(self, wheel_radius: float) -> None:
        require_positive(self.kind, wheel_radius=wheel_radius)
        self.wheel_radius = float(wheel_radius)
        self.commands = (Port("steer", "rad", doc="common wheel direction"),
                         Port("speed", "rad/s", doc="common wheel spin rate"))
        self._steer = 0.0

    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """φ = atan2(vy, vx), speed = √(vx² + vy²) / r; φ is kept when the velocity is zero.

        >>> SynchroDrive(0.5).inverse(-1.0, 0.0, 3.0).round(12).tolist()
        [3.14159265359, 2.0]
        """
        result = self._output(out)
        if vx != 0.0 or vy != 0.0:
            self._steer = math.atan2(vy, vx)
        result[0], result[1] = self._steer, hypot(vx, vy) / self.wheel_radius
        return result

    def forward(self, commands: np.ndarray) -> tuple[float, float, float]:
        """Body velocity r ψ̇ (cos φ, sin φ) and ω = 0.

        >>> SynchroDrive(0.5).forward([0.0, 2.0])
        (1.0, 0.0, 0.0)
        """
        speed = self.wheel_radius * float(commands[1])
        steer = float(commands[0])
        return speed * math.cos(steer), speed * math.sin(steer), 0.0

    def dof(self) -> int:
        """Two: translation in any direction, no rotation.

        >>> SynchroDrive(0.5).dof()
        2
        """
        return 2


def cromsci_wheel_command(vx: float, vy: float, omega: float, wheel_angle: float,
                          wheel_distance: float, wheel_radius: float) -> tuple[float, float]:
    """Steering angle β and spin rate ψ̇ of one wheel as the book defines them (eqs. 2.26–2.27).

    β is measured from the line centre → wheel rotated by −90°, so the rolling direction in
    the body frame is α + β − 90°.

    Args:
        vx: body forward velocity [m/s].
        vy: body leftward velocity [m/s].
        omega: yaw rate [rad/s].
        wheel_angle: polar angle α of the wheel [rad].
        wheel_distance: centre → wheel d [m].
        wheel_radius: wheel radius r [m].

    Returns:
        (β [rad], ψ̇ [rad/s]).

    >>> [round(v, 12) for v in cromsci_wheel_command(1.0, 0.0, 0.0, 0.0, 0.3, 0.1)]
    [1.570796326795, 10.0]
    """
    cos_a, sin_a = math.cos(wheel_angle), math.sin(wheel_angle)
    beta = math.atan2(cos_a * vx + sin_a * vy, sin_a * vx - cos_a * vy - wheel_distance * omega)
    rate = (math.sin(wheel_angle + beta) * vx - math.cos(wheel_angle + beta) * vy
            - wheel_distance * math.cos(beta) * omega) / wheel_radius
    return beta, rate


def two_steered_wheels_from_icr(radius: float, heading: float, speed: float,
                                wheel_distance: float) -> tuple[float, float, float, float,
                                                                float, float]:
    """Wheel angles, radii and speeds of the two-steered-wheel omnidrive (eqs. 2.50–2.52).

    φ_i is the angle of the line wheel → ICR, the wheel rolls perpendicular to it; arctan is
    evaluated as atan2 so an ICR on the y-axis (x_R = 0) stays defined.

    Args:
        radius: distance centre → ICR R [m].
        heading: direction of the ICR from the centre φ [rad].
        speed: speed of the centre v [m/s].
        wheel_distance: centre → wheel d [m].

    Returns:
        (φ₁ [rad], R₁ [m], v₁ [m/s], φ₂ [rad], R₂ [m], v₂ [m/s]).

    >>> values = two_steered_wheels_from_icr(5.0, math.radians(30), 1.0, 0.5)
    >>> round(math.degrees(values[0]), 6), round(values[2], 9)
    (24.791281, 0.953939201)
    """
    icr_x = radius * math.cos(heading)
    icr_y = radius * math.sin(heading)
    angle1 = math.atan2(icr_y - wheel_distance, icr_x)
    angle2 = math.atan2(icr_y + wheel_distance, icr_x)
    radius1 = math.hypot(icr_x, icr_y - wheel_distance)
    radius2 = math.hypot(icr_x, icr_y + wheel_distance)
    return (angle1, radius1, speed * radius1 / radius, angle2, radius2, speed * radius2 / radius)
