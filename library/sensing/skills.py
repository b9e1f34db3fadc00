"""Sensing modules for networks: wheel speeds from encoder counts.

`sensing.encoder_speed` differentiates a cumulative tick count over the module's cycle; the
first cycle after a reset only stores the reference count and reports zero. Params are read
each cycle, so live tuning takes effect at once; nothing allocates per cycle.

>>> module = EncoderSpeed({"ticks_per_revolution": 100, "wheel_radius": 0.5})
>>> out = [0.0, 0.0]
>>> module.step([0.0], 0.1, out); module.step([10.0], 0.1, out); [round(v, 9) for v in out]
[6.283185307, 3.141592654]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.sensing.skills"
_HEADER = "ib2c/skills/sensing.hpp"
TWO_PI = 2.0 * math.pi


@register
class EncoderSpeed(Module):
    """Wheel spin rate 2π·Δn/(n₀·Δt) and rim speed r·ω from a cumulative tick count.

    >>> module = EncoderSpeed({})
    >>> out = [0.0, 0.0]
    >>> module.step([5.0], 0.02, out); out
    [0.0, 0.0]
    """

    signature = Signature(
        name="sensing.encoder_speed",
        kind=SkillKind.SENSING,
        doc="Wheel spin rate and rim speed from a cumulative encoder count, differentiated "
            "over the module's cycle (book §3.2.1, s = 2π·r·n/n₀).",
        inputs=(Port("ticks", unit="1", doc="cumulative encoder count"),),
        outputs=(Port("wheel_speed", unit="rad/s", doc="wheel spin rate"),
                 Port("speed", unit="m/s", doc="speed of the wheel rim over the ground")),
        params=(
            Param("ticks_per_revolution", 4096.0, range=(1.0, 1e7), unit="1",
                  doc="counts per wheel revolution after decoding"),
            Param("wheel_radius", 0.1, range=(1e-3, 5.0), unit="m", doc="wheel radius"),
        ),
        python=f"{_MODULE}:EncoderSpeed",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::EncoderSpeedModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Forget the reference count."""
        self._previous = 0.0
        self._started = False

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (wheel_speed [rad/s], speed [m/s]) for input (ticks [1])."""
        ticks = inputs[0]
        if self._started and dt > 0.0:
            wheel_speed = TWO_PI * (ticks - self._previous) / (
                self.params["ticks_per_revolution"] * dt)
        else:
            wheel_speed = 0.0
        outputs[0] = wheel_speed
        outputs[1] = self.params["wheel_radius"] * wheel_speed
        self._previous = ticks
        self._started = True
