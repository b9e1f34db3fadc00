"""Car-like drives: tricycle, Ackermann and double Ackermann (book §2.3.2–§2.3.4).

All three steer a virtual centre wheel by `steer` and move on circles about an instantaneous
centre of rotation (ICR) on a lateral line; they cannot move sideways, so `inverse` projects
vy away. The yaw rate is written with the curvature κ = tan(φ)/l instead of the book's radius
R = l/tan(φ), which removes the R → ∞ singularity of straight driving. With zero commanded
velocity the steering angle is undefined and the previous command is kept.

>>> drive = AckermannDrive(wheelbase=2.0, track_width=1.2, wheel_radius=0.3)
>>> [round(value, 12) for value in drive.forward(drive.inverse(2.0, 0.0, 0.5))]
[2.0, 0.0, 0.5]
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:  # numpy only for callers' arrays: a controller's per-cycle form needs none
    import numpy as np

from ib2c.library.kinematics.drive_base import DriveKinematics, require_positive
from ib2c.library.mathfn import hypot
from ib2c.library.signature import Port


def _steer_ports() -> tuple[Port, ...]:
    return (Port("steer", "rad", doc="steering angle of the virtual centre wheel"),
            Port("speed", "rad/s", doc="spin rate of the driven (virtual) wheel"))


def _centre_steering(forward_speed: float, lateral_speed: float) -> tuple[float, float]:
    """Steering angle in [−π/2, π/2] and signed speed of a wheel moving with the given velocity.

    Folding the angle keeps a car-like wheel from flipping by π when it reverses.
    """
    steer = math.atan2(lateral_speed, forward_speed)
    speed = hypot(forward_speed, lateral_speed)
    if steer > 0.5 * math.pi:
        return steer - math.pi, -speed
    if steer < -0.5 * math.pi:
        return steer + math.pi, -speed
    return steer, speed


class TricycleDrive(DriveKinematics):
    """Steered and driven front wheel, two passive rear wheels (eq. 2.44).

    The kinematic centre is the rear-axle midpoint; the front wheel sits at (wheelbase, 0).
    Commands: `steer` φ [rad] and `speed` ψ̇ [rad/s] of the front wheel, so the front wheel
    speed is v' = r ψ̇, vx = v' cos φ and ω = v' sin φ / l.

    Args:
        wheelbase: distance rear axle → front wheel, the book's l [m].
        wheel_radius: radius of the front wheel [m].

    >>> drive = TricycleDrive(wheelbase=1.0, wheel_radius=0.5)
    >>> drive.inverse(0.0, 0.0, 1.0).round(12).tolist()
    [1.570796326795, 2.0]
    """

    kind: ClassVar[str] = "tricycle"

    def __init__(self, wheelbase: float, wheel_radius: float) -> None:
        require_positive(self.kind, wheelbase=wheelbase, wheel_radius=wheel_radius)
        self.wheelbase = float(wheelbase)
        self.wheel_radius = float(wheel_radius)
        self.commands = _steer_ports()
        self._steer = 0.0

    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """Front wheel steer and spin for (vx, ω); the front wheel moves with (vx, ω l).

        >>> TricycleDrive(1.0, 0.5).inverse(-1.0, 0.0, 0.0).tolist()
        [0.0, -2.0]
        """
        result = self._output(out)
        if vx == 0.0 and omega == 0.0:
            result[0], result[1] = self._steer, 0.0
            return result
        steer, speed = _centre_steering(vx, omega * self.wheelbase)
        self._steer = steer
        result[0], result[1] = steer, speed / self.wheel_radius
        return result

    def forward(self, commands: np.ndarray) -> tuple[float, float, float]:
        """Body velocity vx = r ψ̇ cos φ, ω = r ψ̇ sin φ / l (no singularity at φ = ±90°).

        >>> TricycleDrive(1.0, 0.5).forward([0.0, 2.0])
        (1.0, 0.0, 0.0)
        """
        steer = float(commands[0])
        front_speed = self.wheel_radius * float(commands[1])
        return (front_speed * math.cos(steer), 0.0,
                front_speed * math.sin(steer) / self.wheelbase)

    def dof(self) -> int:
        """Two (δ_m = 1, δ_s = 1).

        >>> TricycleDrive(1.0, 0.5).dof()
        2
        """
        return 2


def tricycle_rear_wheel_speeds(front_speed: float, steer: float, wheelbase: float,
                               half_track: float) -> tuple[float, float]:
    """Left and right rear wheel ground speeds of a tricycle, corrected form of eq. 2.44.

    The book prints v_l = v(R + d)/R, which makes the left wheel the outer one in a left
    curve; the rigid-body form v_l = v − ωd, v_r = v + ωd is used instead.

    Args:
        front_speed: ground speed of the front wheel v' [m/s].
        steer: front wheel steering angle φ [rad].
        wheelbase: axis distance l [m].
        half_track: distance centre → rear wheel d [m].

    Returns:
        (v_l, v_r) [m/s].

    >>> [round(v, 9) for v in tricycle_rear_wheel_speeds(1.0, math.radians(30), 1.0, 0.3)]
    [0.716025404, 1.016025404]
    """
    speed = front_speed * math.cos(steer)
    omega = front_speed * math.sin(steer) / wheelbase
    return speed - omega * half_track, speed + omega * half_track


class AckermannDrive(DriveKinematics):
    """Fixed rear axle, Ackermann-steered front axle (eqs. 2.45–2.46).

    The kinematic centre is the rear-axle midpoint. Commands: `steer`, the virtual centre
    wheel angle φ [rad], and `speed`, v_D / r [rad/s], the spin rate a wheel of radius r at
    the rear-axle centre would have. Then vx = v_D and ω = v_D tan(φ)/l. Per-wheel speeds and
    angles follow from `ackermann_wheel_speeds` and `ackermann_wheel_angles`.

    Args:
        wheelbase: rear axle → front axle, the book's l [m].
        track_width: wheel separation, twice the book's d [m].
        wheel_radius: wheel radius [m].

    >>> AckermannDrive(2.0, 1.2, 0.5).forward([0.0, 4.0])
    (2.0, 0.0, 0.0)
    """

    kind: ClassVar[str] = "ackermann"
    _centre_offset: ClassVar[float] = 1.0

    def __init__(self, wheelbase: float, track_width: float, wheel_radius: float) -> None:
        require_positive(self.kind, wheelbase=wheelbase, track_width=track_width,
                         wheel_radius=wheel_radius)
        self.wheelbase = float(wheelbase)
        self.track_width = float(track_width)
        self.wheel_radius = float(wheel_radius)
        self.commands = _steer_ports()
        self._steer = 0.0

    def _lever(self) -> float:
        """Distance kinematic centre → front axle over which φ acts [m]."""
        return self.wheelbase * self._centre_offset

    def inverse(self, vx: float, vy: float, omega: float,
                out: np.ndarray | None = None) -> np.ndarray:
        """Steer φ = atan(ω l / vx) and speed vx / r; vy is dropped.

        With vx = 0 the yaw rate cannot be realised; φ then tends to ±90° and the speed is 0.

        >>> AckermannDrive(2.0, 1.2, 0.5).inverse(1.0, 0.0, 0.5).round(12).tolist()
        [0.785398163397, 2.0]
        """
        result = self._output(out)
        if vx == 0.0:
            steer = self._steer if omega == 0.0 else math.copysign(0.5 * math.pi, omega)
        else:
            steer = math.atan(omega * self._lever() / vx)
        self._steer = steer
        result[0], result[1] = steer, vx / self.wheel_radius
        return result

    def forward(self, commands: np.ndarray) -> tuple[float, float, float]:
        """Body velocity vx = r ψ̇, ω = vx tan(φ) / l.

        >>> [round(v, 12) for v in AckermannDrive(2.0, 1.2, 0.5).forward([0.5, 2.0])]
        [1.0, 0.0, 0.273151244922]
        """
        speed = self.wheel_radius * float(commands[1])
        return speed, 0.0, speed * math.tan(float(commands[0])) / self._lever()

    def dof(self) -> int:
        """Two (δ_m = 1, δ_s = 1; the book's three DOF are not independent).

        >>> AckermannDrive(2.0, 1.2, 0.5).dof()
        2
        """
        return 2


class DoubleAckermannDrive(AckermannDrive):
    """Both axles steered by ±φ about a common pivot (eq. 2.47).

    The kinematic centre is the vehicle middle, half-way between the axles; the ICR lies on
    the lateral line through it at R/2 = l / (2 tan φ). Commands: `steer` φ of the virtual front
    centre wheel (the rear steers −φ) [rad] and `speed` v_D / r of the vehicle middle [rad/s].
    So ω = 2 v_D tan(φ) / l.

    Args:
        wheelbase: front axle → rear axle, the book's l [m].
        track_width: wheel separation, twice the book's d [m].
        wheel_radius: wheel radius [m].

    >>> DoubleAckermannDrive(2.0, 1.2, 0.5).inverse(1.0, 0.0, 1.0).round(12).tolist()
    [0.785398163397, 2.0]
    """

    kind: ClassVar[str] = "double_ackermann"
    _centre_offset: ClassVar[float] = 0.5


def ackermann_wheel_speeds(centre_speed: float, steer: float, wheelbase: float,
                           track_width: float) -> tuple[float, float, float, float]:
    """Ground speeds of the four wheels of an Ackermann car (eq. 2.46 in curvature form).

    With κ = tan(φ)/l and d = track_width/2: v_LR = v_D(1 − dκ), v_RR = v_D(1 + dκ),
    v_LF = v_D √((1 − dκ)² + (lκ)²), v_RF = v_D √((1 + dκ)² + (lκ)²); equal to the book's
    form for every R ≠ 0 and finite when driving straight.

    Args:
        centre_speed: speed of the rear-axle midpoint v_D [m/s].
        steer: virtual centre wheel angle φ [rad].
        wheelbase: l [m].
        track_width: wheel separation 2d [m].

    Returns:
        (v_LR, v_RR, v_LF, v_RF) [m/s].

    >>> ackermann_wheel_speeds(1.0, 0.0, 2.0, 1.2)
    (1.0, 1.0, 1.0, 1.0)
    """
    curvature = math.tan(steer) / wheelbase
    inner = 1.0 - 0.5 * track_width * curvature
    outer = 1.0 + 0.5 * track_width * curvature
    along = wheelbase * curvature
    return (centre_speed * inner, centre_speed * outer,
            centre_speed * math.hypot(inner, along), centre_speed * math.hypot(outer, along))


def ackermann_wheel_angles(steer: float, wheelbase: float,
                           track_width: float) -> tuple[float, float]:
    """Left and right front wheel angles φ_L = atan(l/(R − d)), φ_R = atan(l/(R + d)).

    Written as atan2(lκ, 1 ∓ dκ) so that straight driving (κ = 0) and turns tighter than
    the half-track stay well defined.

    Args:
        steer: virtual centre wheel angle φ [rad].
        wheelbase: l [m].
        track_width: wheel separation 2d [m].

    Returns:
        (φ_L, φ_R) [rad].

    >>> ackermann_wheel_angles(0.0, 2.0, 1.2)
    (0.0, 0.0)
    """
    curvature = math.tan(steer) / wheelbase
    half_track = 0.5 * track_width
    return (math.atan2(wheelbase * curvature, 1.0 - half_track * curvature),
            math.atan2(wheelbase * curvature, 1.0 + half_track * curvature))


def double_ackermann_wheel_speeds(centre_speed: float, steer: float, wheelbase: float,
                                  track_width: float) -> tuple[float, float]:
    """Ground speeds of the left (front = rear) and right wheels of a double Ackermann car.

    Eq. 2.47 in curvature form: v_L = v_D √((1 − 2dκ)² + (lκ)²), v_R likewise with +2dκ,
    κ = tan(φ)/l, d = track_width/2, v_D the speed of the vehicle middle.

    Args:
        centre_speed: speed of the vehicle middle v_D [m/s].
        steer: front virtual centre wheel angle φ [rad].
        wheelbase: l [m].
        track_width: wheel separation 2d [m].

    Returns:
        (v_left, v_right) [m/s].

    >>> [round(v, 9) for v in double_ackermann_wheel_speeds(2.0, math.radians(20), 2.0, 1.2)]
    [1.724413883, 2.543170755]
    """
    curvature = math.tan(steer) / wheelbase
    along = wheelbase * curvature
    return (centre_speed * math.hypot(1.0 - track_width * curvature, along),
            centre_speed * math.hypot(1.0 + track_width * curvature, along))


def double_ackermann_wheel_angles(steer: float, wheelbase: float,
                                  track_width: float) -> tuple[float, float]:
    """Left and right front wheel angles ±atan((l/2)/(R/2 ∓ d)); the rear ones are negated.

    Args:
        steer: front virtual centre wheel angle φ [rad].
        wheelbase: l [m].
        track_width: wheel separation 2d [m].

    Returns:
        (φ_L, φ_R) of the front wheels [rad].

    >>> [round(math.degrees(a), 6) for a in double_ackermann_wheel_angles(
    ...     math.radians(20), 2.0, 1.2)]
    [24.969636, 16.63259]
    """
    curvature = math.tan(steer) / wheelbase
    return (math.atan2(wheelbase * curvature, 1.0 - track_width * curvature),
            math.atan2(wheelbase * curvature, 1.0 + track_width * curvature))
