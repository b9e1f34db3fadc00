"""Localization modules for networks: tick odometry and trapezoid dead reckoning.

`localization.odometry` integrates cumulative wheel counts into a pose (eqs. 4.1–4.4, exact
arc); `localization.dead_reckoning` integrates a measured speed and yaw rate (eqs. 4.5–4.7).
Both take their first reading after a reset as the reference and start at the origin. Params
are read each cycle; nothing allocates per cycle.

>>> odo = Odometry({"ticks_per_revolution": 100, "wheel_radius": 0.5, "track_width": 1.0})
>>> out = [0.0, 0.0, 0.0]
>>> odo.step([0.0, 0.0], 0.02, out); odo.step([-25.0, 25.0], 0.02, out)
>>> [round(v, 9) for v in out]
[0.0, 0.0, 1.570796327]
"""

from __future__ import annotations

from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.localization.dead_reckoning import TrapezoidDeadReckoning
from ib2c.library.localization.odometry import arc_step, tick_increment
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.localization.skills"
_HEADER = "ib2c/skills/odometry.hpp"
_POSE = (Port("x", unit="m", doc="position x in the odometry frame"),
         Port("y", unit="m", doc="position y in the odometry frame"),
         Port("theta", unit="rad", doc="heading, CCW positive, not wrapped"))


class _PoseModule(Module):
    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Return to the origin and forget the previous reading."""
        self._x = self._y = self._theta = 0.0
        self._first = 0.0
        self._second = 0.0
        self._started = False

    def _write(self, outputs: MutableSequence[float]) -> None:
        outputs[0], outputs[1], outputs[2] = self._x, self._y, self._theta


@register
class Odometry(_PoseModule):
    """Differential-drive pose from cumulative encoder counts; track_width is the full track.

    >>> import math
    >>> odo = Odometry({"ticks_per_revolution": 4096, "wheel_radius": 0.1, "track_width": 0.5})
    >>> out = [0.0, 0.0, 0.0]
    >>> odo.step([0.0, 0.0], 0.02, out); odo.step([4000.0, 5000.0], 0.02, out)
    >>> round(math.degrees(out[2]), 9)
    17.578125
    """

    signature = Signature(
        name="localization.odometry",
        kind=SkillKind.SENSING,
        doc="Differential-drive odometry from cumulative wheel encoder counts: "
            "Δθ = (s_right − s_left)/track_width, s = (s_right + s_left)/2, integrated "
            "along the exact arc (book §4.1, eqs. 4.1–4.4 with 4.2 corrected).",
        inputs=(Port("left_ticks", unit="1", doc="cumulative count of the left wheel"),
                Port("right_ticks", unit="1", doc="cumulative count of the right wheel")),
        outputs=_POSE,
        params=(
            Param("ticks_per_revolution", 4096.0, range=(1.0, 1e7), unit="1",
                  doc="counts per wheel revolution after decoding"),
            Param("wheel_radius", 0.1, range=(1e-3, 5.0), unit="m", doc="wheel radius"),
            Param("track_width", 0.5, range=(1e-3, 10.0), unit="m",
                  doc="full distance between the two wheels"),
        ),
        python=f"{_MODULE}:Odometry",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::OdometryModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (x [m], y [m], theta [rad]) for inputs (left_ticks, right_ticks)."""
        left, right = inputs[0], inputs[1]
        if self._started:
            distance, turn = tick_increment(
                right - self._second, left - self._first, self.params["ticks_per_revolution"],
                self.params["wheel_radius"], self.params["track_width"])
            self._x, self._y, self._theta = arc_step(self._x, self._y, self._theta,
                                                     distance, turn)
        self._first, self._second = left, right
        self._started = True
        self._write(outputs)


@register
class DeadReckoning(_PoseModule):
    """Pose from a measured forward speed and yaw rate, trapezoid rule (eqs. 4.5–4.7).

    >>> dr = DeadReckoning({})
    >>> out = [0.0, 0.0, 0.0]
    >>> dr.step([1.0, 0.0], 0.5, out); dr.step([1.0, 0.0], 0.5, out); out
    [0.5, 0.0, 0.0]
    """

    signature = Signature(
        name="localization.dead_reckoning",
        kind=SkillKind.SENSING,
        doc="Dead reckoning from forward speed and yaw rate with trapezoid integration, "
            "heading first (book §4.1, eqs. 4.5–4.7).",
        inputs=(Port("v", unit="m/s", doc="forward speed"),
                Port("omega", unit="rad/s", doc="yaw rate, CCW positive")),
        outputs=_POSE,
        python=f"{_MODULE}:DeadReckoning",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::DeadReckoningModule",
    )

    def reset(self) -> None:
        """Return to the origin and forget the previous reading."""
        super().reset()
        self._integrator = TrapezoidDeadReckoning()

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (x [m], y [m], theta [rad]) for inputs (v [m/s], omega [rad/s])."""
        self._x, self._y, self._theta = self._integrator.step(inputs[0], inputs[1], dt)
        self._write(outputs)
