"""A module for networks: where a world point lies as the robot sees it (book §2.1, frames).

`kinematics.relative_target` transforms a point given in the world frame — a goal, a
landmark — into the body frame of a pose estimate: `x_b = R(θ)ᵀ (p − t)` (eqs. 2.1–2.8 for
the planar case), and gives its distance and its bearing from the heading. It is how a network
turns a mission's goal and its own localization into the goal bearing its behaviours steer
by. The functions are those of `ib2c.library.mathfn`, which the C++ counterpart repeats.

>>> module = RelativeTarget({})
>>> out = [0.0] * 4
>>> module.step([1.0, 1.0, 0.0, 0.0, 0.0], 0.02, out)
>>> [round(v, 12) for v in out]
[1.414213562373, 0.785398163397, 1.0, 1.0]
"""

from __future__ import annotations

from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library import mathfn
from ib2c.library.registry import register
from ib2c.library.signature import Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.kinematics.skills_frames"
_HEADER = "ib2c/skills/frame_modules.hpp"


@register
class RelativeTarget(Module):
    """Distance, bearing and body-frame position of a world point seen from a pose.

    With d = p − t: the body-frame coordinates x_b = (cos θ·d_x + sin θ·d_y,
    cos θ·d_y − sin θ·d_x), distance |d|, bearing the angle of x_b (0 at the point itself).

    >>> module = RelativeTarget({})
    >>> out = [0.0] * 4
    >>> module.step([0.0, 2.0, 0.0, 0.0, 1.5707963267948966], 0.02, out)
    >>> [round(v, 12) for v in out]
    [2.0, 0.0, 2.0, 0.0]
    """

    signature = Signature(
        name="kinematics.relative_target",
        kind=SkillKind.SENSING,
        doc="A point of the world frame (a goal, a landmark) seen from a pose: its distance, "
            "its bearing from the heading in (−π, π] and its position in the body frame, "
            "x_b = R(θ)ᵀ(p − t) (book §2.1, eqs. 2.1–2.8 in the plane).",
        inputs=(Port("target_x", unit="m", doc="the point's x in the world frame"),
                Port("target_y", unit="m", doc="the point's y in the world frame"),
                Port("x", unit="m", doc="the pose's x in the world frame"),
                Port("y", unit="m", doc="the pose's y in the world frame"),
                Port("theta", unit="rad", doc="the pose's heading, CCW from the world x axis")),
        outputs=(Port("distance", unit="m", range=(0.0, float("inf")),
                      doc="distance from the pose to the point"),
                 Port("bearing", unit="rad", range=(-3.141592653589793, 3.141592653589793),
                      doc="direction of the point from the heading, CCW positive"),
                 Port("body_x", unit="m", doc="the point ahead (+) or behind (−) the robot"),
                 Port("body_y", unit="m", doc="the point to the left (+) or right (−)")),
        python=f"{_MODULE}:RelativeTarget",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::RelativeTargetModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        super().__init__(params)

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (distance [m], bearing [rad], body_x [m], body_y [m])."""
        dx = inputs[0] - inputs[2]
        dy = inputs[1] - inputs[3]
        theta = inputs[4]
        cosine, sine = mathfn.cos(theta), mathfn.sin(theta)
        body_x = cosine * dx + sine * dy
        body_y = cosine * dy - sine * dx
        outputs[0] = mathfn.hypot(dx, dy)
        outputs[1] = mathfn.wrap_angle(mathfn.atan2(body_y, body_x))
        outputs[2] = body_x
        outputs[3] = body_y
