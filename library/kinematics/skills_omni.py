"""Drive-kinematics modules of the generalized omnidrive: n steered wheels anywhere.

The wheels sit at (wheel_x[i], wheel_y[i]) in the body frame, a vector param each of the size
`wheels`; the inverse module writes the vector ports `steer` [rad] and `speed` [rad/s], the
forward module reads them. Each wheel is steered along its contact-point velocity
(vx − ω y_i, vy + ω x_i) and spun at |v_i| / r: the rigid-body form of book §2.3.6, eqs.
2.53–2.54, corrected (erratum B.5). A wheel whose velocity vanishes keeps its previous angle;
`reset()` sets every angle back to 0. The forward module is the least-squares rigid-body fit.
Inverse modules count a non-finite command as 0 and scale all spin rates together to
`max_wheel_rate`.

>>> module = GeneralizedOmniInverse({"wheel_x": [0.0, 0.0], "wheel_y": [0.5, -0.5]})
>>> steer, speed = [0.0, 0.0], [0.0, 0.0]
>>> module.step([1.0, 0.0, 0.0], 0.02, [steer, speed]); steer, speed
([0.0, 0.0], [10.0, 10.0])
"""

from __future__ import annotations

from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.kinematics.skill_support import (
    BODY_VX_VY_OMEGA,
    HEADER,
    STEER_RANGE,
    DriveInverseModule,
    SteeredForwardModule,
    TunableSteeredWheels,
    geometry_param,
    limit_params,
)
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind

_MODULE = "ib2c.library.kinematics.skills_omni"
_WHEELS = Size("wheels", doc="number of steered wheels", range=(2, 64))
_GENERAL_COMMANDS = (
    Port("steer", unit="rad", range=STEER_RANGE, shape=("wheels",),
         doc="rolling direction of every wheel from the body x-axis"),
    Port("speed", unit="rad/s", shape=("wheels",), doc="spin rate of every wheel"),
)
_GENERAL = (
    Param("wheel_x", 0.0, range=(-10.0, 10.0), unit="m", shape=("wheels",),
          doc="x of every wheel contact point in the body frame (set it: the default puts "
              "every wheel at the centre)"),
    Param("wheel_y", 0.0, range=(-10.0, 10.0), unit="m", shape=("wheels",),
          doc="y of every wheel contact point in the body frame"),
    geometry_param("wheel_radius", 0.1, "radius of all wheels"),
)


class _GeneralizedOmniDrive:
    def __init__(self, params: Mapping[str, float | list[float] | int]) -> None:
        values = dict(params)
        count = values.get("wheels")
        if count is None:
            layout = values.get("wheel_x", values.get("wheel_y"))
            if not isinstance(layout, list | tuple):
                raise ValueError("generalized_omni: set the size `wheels` or the vectors "
                                 "`wheel_x`, `wheel_y`")
            count = len(layout)
        values["wheels"] = int(count)  # type: ignore[arg-type]
        for name in ("wheel_x", "wheel_y"):
            given = values.get(name, 0.0)
            if not isinstance(given, list | tuple):
                values[name] = [float(given)] * values["wheels"]  # type: ignore[operator]
        super().__init__(values)  # type: ignore[call-arg]

    def make_drive(self) -> TunableSteeredWheels:
        """The wheels of the current params, steering angles 0."""
        params = self.params  # type: ignore[attr-defined]
        return TunableSteeredWheels(params["wheel_x"], params["wheel_y"],
                                     float(params["wheel_radius"]))

    def configure(self, drive: TunableSteeredWheels) -> None:
        """Place the wheels at (wheel_x[i], wheel_y[i])."""
        params = self.params  # type: ignore[attr-defined]
        drive.configure(params["wheel_x"], params["wheel_y"], float(params["wheel_radius"]))


@register
class GeneralizedOmniInverse(_GeneralizedOmniDrive, DriveInverseModule):
    """n steered wheels anywhere: φ_i = atan2(vy + ω x_i, vx − ω y_i), ψ̇_i = |v_i| / r.

    The rigid-body form of eqs. 2.53–2.54 (erratum B.5: the printed φ_i has the wrong sign in
    the straight limit and ψ_i the wrong sign for ω < 0). All spin rates are scaled together to
    `max_wheel_rate` [rad/s]; a wheel at the ICR keeps its angle.

    >>> module = GeneralizedOmniInverse({"wheel_x": [0.5, -0.5], "wheel_y": [0.0, 0.0],
    ...                                  "wheel_radius": 0.1})
    >>> steer, speed = [0.0, 0.0], [0.0, 0.0]
    >>> module.step([0.0, 0.0, 1.0], 0.02, [steer, speed])
    >>> [round(v, 12) for v in steer], speed
    ([1.570796326795, -1.570796326795], [5.0, 5.0])
    """

    signature = Signature(
        name="kinematics.generalized_omni.inverse",
        kind=SkillKind.ACTUATION,
        doc="Inverse kinematics of the generalized omnidrive, n steered and driven wheels at "
            "(wheel_x[i], wheel_y[i]): body velocity to every wheel's rolling direction and "
            "spin rate (book §2.3.6, eqs. 2.53–2.54 in the corrected rigid-body form, erratum "
            "B.5); spin rates scaled together to max_wheel_rate, a wheel at the ICR keeps its "
            "angle, a non-finite command counts as 0.",
        inputs=BODY_VX_VY_OMEGA,
        outputs=_GENERAL_COMMANDS,
        params=(*_GENERAL, *limit_params(False)),
        sizes=(_WHEELS,),
        python=f"{_MODULE}:GeneralizedOmniInverse",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::GeneralizedOmniInverseModule",
    )

    def write(self, outputs: MutableSequence) -> None:
        """Copy the command buffer to the vector ports `steer` and `speed`."""
        count = len(self.commands) // 2
        steer, speed = outputs[0], outputs[1]
        for i in range(count):
            steer[i] = float(self.commands[i])
            speed[i] = float(self.commands[count + i])


@register
class GeneralizedOmniForward(_GeneralizedOmniDrive, SteeredForwardModule):
    """Least-squares body velocity of n measured wheel velocities.

    With centroid c, mean wheel velocity ū and centred positions p_i − c:
    ω = Σ (p_i − c) × u_i / Σ |p_i − c|², v = ū − ω ẑ × c. NaN when all wheels coincide.

    >>> module = GeneralizedOmniForward({"wheel_x": [0.0, 0.0], "wheel_y": [0.5, -0.5],
    ...                                  "wheel_radius": 0.1})
    >>> out = [0.0] * 3
    >>> module.step([[0.0, 0.0], [10.0, 10.0]], 0.02, out); out
    [1.0, 0.0, 0.0]
    """

    signature = Signature(
        name="kinematics.generalized_omni.forward",
        kind=SkillKind.SENSING,
        doc="Forward kinematics of the generalized omnidrive for odometry: the least-squares "
            "rigid-body velocity of the measured wheel velocities of n steered wheels at "
            "(wheel_x[i], wheel_y[i]) (book §2.3.6); NaN when all wheels coincide.",
        inputs=_GENERAL_COMMANDS,
        outputs=BODY_VX_VY_OMEGA,
        params=_GENERAL,
        sizes=(_WHEELS,),
        python=f"{_MODULE}:GeneralizedOmniForward",
        cpp_header=HEADER,
        cpp_class="ib2c::kinematics::GeneralizedOmniForwardModule",
    )

    def read(self, inputs: Sequence) -> None:
        """Copy the vector ports `steer` and `speed` to the command buffer."""
        count = len(self.commands) // 2
        steer, speed = inputs[0], inputs[1]
        for i in range(count):
            self.commands[i] = steer[i]
            self.commands[count + i] = speed[i]
