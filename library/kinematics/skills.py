"""Actuation modules for networks: differential-drive inverse and forward kinematics.

`kinematics.differential.inverse` turns a fused (v, omega) command into wheel rates;
`kinematics.differential.forward` turns measured wheel rates back into (v, omega). Both
read their params each cycle so live tuning takes effect at once, and allocate nothing.

>>> module = DifferentialInverse({"track_width": 0.5, "wheel_radius": 0.1})
>>> out = [0.0, 0.0]
>>> module.step([1.0, 2.0], 0.02, out); out
[5.0, 15.0]
"""

from __future__ import annotations

from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.kinematics.skills"
_HEADER = "ib2c/skills/kinematics_modules.hpp"
_GEOMETRY = (
    Param("track_width", 0.5, range=(1e-3, 10.0), unit="m", doc="wheel separation"),
    Param("wheel_radius", 0.1, range=(1e-3, 5.0), unit="m", doc="wheel radius"),
)
_BODY = (Port("v", unit="m/s", doc="forward speed of the axle midpoint"),
         Port("omega", unit="rad/s", doc="yaw rate, CCW positive"))
_WHEELS = (Port("left", unit="rad/s", doc="left wheel spin rate"),
           Port("right", unit="rad/s", doc="right wheel spin rate"))


class _DifferentialModule(Module):
    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})


@register
class DifferentialInverse(_DifferentialModule):
    """Wheel rates left = (v − ω·b/2)/r, right = (v + ω·b/2)/r (eq. 2.24 inverted).

    b is `track_width` [m], r `wheel_radius` [m].

    >>> out = [0.0, 0.0]
    >>> DifferentialInverse({}).step([0.0, 1.0], 0.02, out); out
    [-2.5, 2.5]
    """

    signature = Signature(
        name="kinematics.differential.inverse",
        kind=SkillKind.ACTUATION,
        doc="Differential-drive inverse kinematics: body speed and yaw rate to wheel spin "
            "rates (book §2.2.1).",
        inputs=_BODY,
        outputs=_WHEELS,
        params=_GEOMETRY,
        python=f"{_MODULE}:DifferentialInverse",
        cpp_header=_HEADER,
        cpp_class="ib2c::kinematics::DifferentialInverseModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (left, right) [rad/s] for inputs (v [m/s], omega [rad/s])."""
        half_track = 0.5 * self.params["track_width"]
        radius = self.params["wheel_radius"]
        outputs[0] = (inputs[0] - half_track * inputs[1]) / radius
        outputs[1] = (inputs[0] + half_track * inputs[1]) / radius


@register
class DifferentialForward(_DifferentialModule):
    """Body motion v = r(left + right)/2, ω = r(right − left)/b (eq. 2.24).

    >>> out = [0.0, 0.0]
    >>> DifferentialForward({}).step([-2.5, 2.5], 0.02, out); out
    [0.0, 1.0]
    """

    signature = Signature(
        name="kinematics.differential.forward",
        kind=SkillKind.ACTUATION,
        doc="Differential-drive forward kinematics: wheel spin rates to body speed and yaw "
            "rate (book eq. 2.24).",
        inputs=_WHEELS,
        outputs=_BODY,
        params=_GEOMETRY,
        python=f"{_MODULE}:DifferentialForward",
        cpp_header=_HEADER,
        cpp_class="ib2c::kinematics::DifferentialForwardModule",
    )

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (v [m/s], omega [rad/s]) for inputs (left, right) [rad/s]."""
        radius = self.params["wheel_radius"]
        outputs[0] = 0.5 * radius * (inputs[0] + inputs[1])
        outputs[1] = radius * (inputs[1] - inputs[0]) / self.params["track_width"]
