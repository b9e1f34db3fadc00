"""Inertial sensing modules for networks: gyro heading and the simplified strapdown.

`sensing.gyro_heading` integrates a yaw-rate gyro into a heading (book §3.3.2, eq. 3.1) and
`sensing.strapdown` runs the simplified strapdown loop of §4.2.1 (eqs. 4.12–4.25) with the
gravity-correction heuristic of §4.2.2 (eqs. 4.26–4.29, corrected as in the catalogue's
erratum 12). Both integrate with the trapezoid rule, as eqs. 4.12 and 4.24–4.25 prescribe:
the samples are rates at the sampling instants, and the trapezoid is exact for rates that
change linearly between them where the rectangle rule lags by half a sample.

Non-finite samples: the cycle writes NaN on every output, the state holds, and the next
finite sample integrates across the whole gap (the trapezoid between the last finite sample
and it). Params are read each cycle; the state lives on the module, preallocated.

>>> module = GyroHeading({"bias": 0.01})
>>> out = [0.0, 0.0]
>>> for _ in range(11):
...     module.step([0.11], 0.1, out)
>>> [round(v, 12) for v in out]
[0.1, 0.1]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library import mathfn
from ib2c.library.localization.strapdown import (
    STANDARD_GRAVITY,
    attitude_from_euler,
    euler_from_attitude,
    orthonormalise,
    rotation_about_axis,
)
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.sensing.skills_inertial"
_HEADER = "ib2c/skills/sensing_modules.hpp"
_NAN = math.nan
_ANGLE = (-math.pi, math.pi)


class _InertialModule(Module):
    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})


@register
class GyroHeading(_InertialModule):
    """Heading ψ_k = wrap(ψ_{k−1} + (ω_{k−1} + ω_k)·Δt/2) of a bias- and scale-corrected gyro.

    The reading ω̃ = (1 + k)·ω + b (the model of `ib2c.library.sensing.inertial.GyroModel`)
    is corrected to ω = (ω̃ − b)/(1 + k). The first finite sample after a reset only stores
    ω and reports `initial_heading`.

    >>> module = GyroHeading({"scale_factor": 0.25})
    >>> out = [0.0, 0.0]
    >>> module.step([0.0], 0.5, out); module.step([1.25], 0.5, out); out
    [0.25, 1.0]
    """

    signature = Signature(
        name="sensing.gyro_heading",
        kind=SkillKind.SENSING,
        doc="Heading from a yaw-rate gyro, ψ = ∫ω dt (book §3.3.2, eq. 3.1) with the "
            "trapezoid rule of eq. 4.5; the reading is corrected for a constant bias and a "
            "scale-factor error, ω = (ω̃ − bias)/(1 + scale_factor), and the heading is "
            "wrapped into (−π, π]. A non-finite reading gives NaN; the next finite one "
            "integrates across the gap.",
        inputs=(Port("rate", unit="rad/s", doc="measured yaw rate about body z, CCW positive"),),
        outputs=(Port("heading", unit="rad", range=_ANGLE,
                      doc="integrated heading, CCW positive, in (−π, π]"),
                 Port("yaw_rate", unit="rad/s", doc="bias- and scale-corrected yaw rate")),
        params=(
            Param("bias", 0.0, range=(-1.0, 1.0), unit="rad/s",
                  doc="zero-rate output of the gyro, subtracted"),
            Param("scale_factor", 0.0, range=(-0.5, 0.5), unit="1",
                  doc="relative scale-factor error k of the reading (1 + k)·ω + b"),
            Param("initial_heading", 0.0, range=_ANGLE, unit="rad",
                  doc="heading after a reset"),
        ),
        python=f"{_MODULE}:GyroHeading",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::GyroHeadingModule",
    )

    def reset(self) -> None:
        """Return to `initial_heading` and forget the previous rate."""
        self._heading = mathfn.wrap_angle(self.params["initial_heading"])
        self._rate = 0.0
        self._elapsed = 0.0
        self._started = False

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (heading [rad], yaw_rate [rad/s]) for input (rate [rad/s])."""
        self._elapsed += dt
        reading = inputs[0]
        if not math.isfinite(reading):
            outputs[0] = _NAN
            outputs[1] = _NAN
            return
        rate = (reading - self.params["bias"]) / (1.0 + self.params["scale_factor"])
        if self._started and self._elapsed > 0.0:
            self._heading = mathfn.wrap_angle(
                self._heading + 0.5 * self._elapsed * (self._rate + rate))
        self._rate = rate
        self._elapsed = 0.0
        self._started = True
        outputs[0] = self._heading
        outputs[1] = rate


@register
class Strapdown(_InertialModule):
    """The simplified strapdown of §4.2.1 with the gravity correction of §4.2.2.

    The attitude B (columns: body axes in world coordinates, B = R_z(ψ)R_y(θ)R_x(φ)) is
    turned by σ_w = B·σ_b, σ_b = Δt·(ω_k + ω_{k−1})/2, about σ_w by |σ_w| (4.12–4.14) and
    re-orthonormalised. Gravity correction: with the measured specific force in the world
    frame f_w = B·a_b (before gravity is subtracted), when the sample changed by at most
    `correction_fluctuation` since the previous one, | ‖f_w‖ − g | ≤ `correction_tolerance`
    and the angle α between f_w and +z exceeds `correction_minimum_angle`, B is turned by
    `correction_weight`·α about f_w × g_w (4.26–4.29; weight 1 is the book's full rotation).
    Then a_w = B·a_b − (0, 0, g) (4.23), and velocity and position follow by the trapezoid
    rule (4.24–4.25) in the world frame (x, y level, z up). The first finite sample after a
    reset integrates nothing.

    >>> module = Strapdown({})
    >>> outputs = [0.0, 0.0, 0.0, np.zeros(3), np.zeros(3), 0.0]
    >>> for _ in range(11):
    ...     module.step([np.array([0.0, 0.0, 0.1]), np.array([0.0, 0.0, 9.80665])], 1.0,
    ...                 outputs)
    >>> round(outputs[2], 12), bool(np.abs(outputs[4]).max() < 1e-12), outputs[5]
    (1.0, True, 0.0)
    """

    signature = Signature(
        name="sensing.strapdown",
        kind=SkillKind.SENSING,
        doc="Simplified strapdown IMU (book §4.2.1, eqs. 4.12–4.25): body rates and specific "
            "forces integrated with the trapezoid rule into the attitude matrix, roll, pitch "
            "and yaw (4.19–4.21 with atan2), world velocity and position; with the "
            "gravity-correction heuristic of §4.2.2 (4.26–4.29, f_w = B·a_b before gravity "
            "is subtracted, erratum 12) gated by tolerance, minimum angle and fluctuation "
            "and applied with a weight. A non-finite sample gives NaN; the next finite one "
            "integrates across the gap.",
        inputs=(Port("rate", unit="rad/s", shape=(3,),
                     doc="measured turning rates about body x, y, z"),
                Port("specific_force", unit="m/s^2", shape=(3,),
                     doc="measured specific force along body x, y, z; (0, 0, +g) level at rest")),
        outputs=(Port("roll", unit="rad", range=_ANGLE, doc="roll φ (4.19)"),
                 Port("pitch", unit="rad", range=(-0.5 * math.pi, 0.5 * math.pi),
                      doc="pitch θ (4.20)"),
                 Port("yaw", unit="rad", range=_ANGLE, doc="yaw ψ (4.21), CCW positive"),
                 Port("velocity", unit="m/s", shape=(3,), doc="world velocity v_w (4.24)"),
                 Port("position", unit="m", shape=(3,),
                      doc="world position s_w since the reset (4.25)"),
                 Port("correction", unit="rad", range=(0.0, math.pi),
                      doc="angle the gravity correction turned the attitude by this cycle")),
        params=(
            Param("initial_roll", 0.0, range=_ANGLE, unit="rad", doc="roll after a reset"),
            Param("initial_pitch", 0.0, range=(-0.5 * math.pi, 0.5 * math.pi), unit="rad",
                  doc="pitch after a reset"),
            Param("initial_yaw", 0.0, range=_ANGLE, unit="rad", doc="yaw after a reset"),
            Param("gravity", STANDARD_GRAVITY, range=(9.0, 10.5), unit="m/s^2",
                  doc="magnitude g of gravity, g_w = (0, 0, g) (4.22)"),
            Param("correction_weight", 1.0, range=(0.0, 1.0), unit="1",
                  doc="fraction of the gravity-correction angle applied per cycle; 0 off, "
                      "1 the book's full rotation (4.29)"),
            Param("correction_tolerance", 0.2, range=(0.0, 10.0), unit="m/s^2",
                  doc="ε: largest | ‖f_w‖ − g | for the vehicle to count as unaccelerated "
                      "(4.26)"),
            Param("correction_minimum_angle", 0.002, range=(0.0, 1.0), unit="rad",
                  doc="deviations α up to this angle are not corrected"),
            Param("correction_fluctuation", math.inf, range=(0.0, math.inf), unit="m/s^2",
                  doc="largest change ‖a_b,k − a_b,k−1‖ of the specific force since the "
                      "previous sample for a correction; inf does not check"),
        ),
        python=f"{_MODULE}:Strapdown",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::StrapdownModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        self._attitude = np.eye(3)
        self._velocity = np.zeros(3)
        self._position = np.zeros(3)
        self._previous_velocity = np.zeros(3)
        self._rate = np.zeros(3)
        self._force = np.zeros(3)
        self._acceleration = np.zeros(3)
        self._previous_acceleration = np.zeros(3)
        self._increment = np.zeros(3)
        self._change = np.zeros(3)
        self._gravity = np.zeros(3)
        super().__init__(params)

    def reset(self) -> None:
        """Return to the initial attitude at rest at the origin; forget the previous sample."""
        self._attitude[...] = attitude_from_euler(self.params["initial_roll"],
                                                  self.params["initial_pitch"],
                                                  self.params["initial_yaw"])
        self._velocity[...] = 0.0
        self._position[...] = 0.0
        self._elapsed = 0.0
        self._started = False

    def _correct(self, force: np.ndarray) -> float:
        """Apply the gravity correction to the attitude; return the angle turned [rad]."""
        weight = self.params["correction_weight"]
        if not weight > 0.0:
            return 0.0
        if self._started:
            np.subtract(force, self._force, out=self._change)
            if float(np.linalg.norm(self._change)) > self.params["correction_fluctuation"]:
                return 0.0
        gravity = self.params["gravity"]
        force_world = self._attitude @ force
        magnitude = float(np.linalg.norm(force_world))
        if magnitude == 0.0 or abs(magnitude - gravity) > self.params["correction_tolerance"]:
            return 0.0
        cosine = float(force_world[2]) / magnitude
        angle = math.acos(max(-1.0, min(1.0, cosine)))
        if not angle > self.params["correction_minimum_angle"]:
            return 0.0
        turn = weight * angle
        # f_w × (0, 0, g) is g·(f_y, −f_x, 0); the length does not matter.
        axis = np.array([force_world[1], -force_world[0], 0.0])
        self._attitude[...] = rotation_about_axis(axis, turn) @ self._attitude
        return turn

    def step(self, inputs: Sequence[np.ndarray], dt: float, outputs: MutableSequence) -> None:
        """Write (roll, pitch, yaw [rad], velocity [m/s], position [m], correction [rad]).

        Args:
            inputs: (rate [rad/s], specific_force [m/s²]), each three body-axis values.
            dt: cycle period [s].
            outputs: the preallocated outputs in port order.
        """
        rate, force = inputs[0], inputs[1]
        self._elapsed += dt
        if not all(math.isfinite(v) for v in (rate[0], rate[1], rate[2],
                                               force[0], force[1], force[2])):
            outputs[0] = outputs[1] = outputs[2] = outputs[5] = _NAN
            outputs[3][:] = _NAN
            outputs[4][:] = _NAN
            return
        elapsed = self._elapsed
        if self._started:
            np.add(rate, self._rate, out=self._increment)
            self._increment *= 0.5 * elapsed
            angle = float(np.linalg.norm(self._increment))
            if angle > 0.0:
                world_axis = self._attitude @ self._increment
                self._attitude[...] = rotation_about_axis(world_axis, angle) @ self._attitude
                orthonormalise(self._attitude)
        correction = self._correct(force)
        self._gravity[2] = self.params["gravity"]
        np.subtract(self._attitude @ force, self._gravity, out=self._acceleration)
        if self._started:
            self._previous_velocity[...] = self._velocity
            self._velocity += 0.5 * elapsed * (self._acceleration + self._previous_acceleration)
            self._position += 0.5 * elapsed * (self._velocity + self._previous_velocity)
        self._rate[...] = rate
        self._force[...] = force
        self._previous_acceleration[...] = self._acceleration
        self._elapsed = 0.0
        self._started = True
        outputs[0], outputs[1], outputs[2] = euler_from_attitude(self._attitude)
        outputs[3][:] = self._velocity
        outputs[4][:] = self._position
        outputs[5] = correction
