"""The pose EKF module of a differential robot, on plain lists (no numpy in the cycle).

`localization.ekf` runs the filter of `ekf.OdometryEkf` — computed by `pose_filter.PoseFilter`
with the same operations in the same order — in a control loop: a prediction from the
odometric speed and turn rate every cycle, then whichever absolute fixes arrived (heading,
position, landmark range and bearing), each gated by its squared Mahalanobis distance.
Params are read every cycle (live tuning takes effect at once), except the initial values,
which the filter takes on the first cycle after a reset. The products are explicit loops
summed left to right, so the module agrees with the C++ class of
`ib2c/skills/localization_modules.hpp` to the last bits.

>>> ekf = PoseEkf({"initial_position_sigma": 1.0})
>>> out = [0.0] * 6
>>> nan = math.nan
>>> ekf.step([0.0, 0.0, nan, 2.0, 0.0, nan, nan, nan, nan, 0.0, 0.0, 0.0, nan], 0.1, out)
>>> round(out[0], 12), round(out[3], 12)      # half way to the fix, both have σ = 1 m
(1.0, 0.707106781187)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library import mathfn
from ib2c.library.localization.pose_filter import PoseFilter
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.localization.skills_pose"
_HEADER = "ib2c/skills/localization_modules.hpp"
_NAN = math.nan
_SIGMA = (1e-9, 1e6)


@register
class PoseEkf(Module):
    """The pose EKF of a differential robot: odometry prediction, gated absolute fixes.

    Each cycle, in this order: on the first cycle after a reset the filter takes the start
    pose (start_x, start_y, start_theta) with the initial sigmas and does not predict (it
    waits, writing NaN, while a start input is not finite); on later cycles it predicts with
    (v, ω) over the module's dt, or holds the pose and covariance when v or ω is not finite.
    Then the heading fix, the position fix and the landmark fix are applied, each only when
    all its inputs are finite and its squared Mahalanobis distance is at most `gate`. The
    position fix has the standard deviation `fix_sigma` per axis when that is a positive
    finite number (a fix that knows its own quality, `slam.map_matcher`), else position_sigma.
    With `considered_heading` 1 the position fix corrects x and y alone and leaves θ and its
    variance as the heading fix and the turn rate made them (θ a considered state, the
    Schmidt update of `ekf.OdometryEkf.update_position`): a fix from a map that came out
    slightly turned cannot turn the estimate away from the compass.

    >>> ekf = PoseEkf({"gate": 9.0, "position_sigma": 0.1})
    >>> out = [0.0] * 6
    >>> nan = math.nan
    >>> ekf.step([0.5, 0.0] + [nan] * 7 + [1.0, 2.0, 0.0, nan], 0.1, out)   # start pose
    >>> ekf.step([0.5, 0.0, nan, 9.0, 9.0] + [nan] * 4 + [0.0] * 3 + [nan], 0.1, out)  # outlier
    >>> [round(v, 12) for v in out[:3]]
    [1.05, 2.0, 0.0]
    """

    signature = Signature(
        name="localization.ekf",
        kind=SkillKind.SENSING,
        doc="Extended Kalman filter of a differential robot's pose (x, y, θ): prediction from "
            "odometric speed and turn rate along the mid-step heading, corrections by a "
            "compass heading, a position fix (GPS, triangulation) and range/bearing to a known "
            "landmark, each gated by its squared Mahalanobis distance (book §4.7 applied to "
            "§4.1 odometry and the fixes of §4.5–4.6).",
        inputs=(
            Port("v", unit="m/s", doc="odometric forward speed over the last period; not finite: "
                                      "no prediction this cycle"),
            Port("omega", unit="rad/s", doc="turn rate over the last period (odometry or gyro), "
                                            "CCW positive"),
            Port("heading", unit="rad", default=_NAN,
                 doc="heading fix in the world frame, CCW from its x axis (a compass when x "
                     "points to true north); NaN: none this cycle"),
            Port("fix_x", unit="m", default=_NAN, doc="position fix x (GPS in local "
                                                      "coordinates, triangulation); NaN: none"),
            Port("fix_y", unit="m", default=_NAN, doc="position fix y; NaN: none"),
            Port("landmark_x", unit="m", default=_NAN, doc="x of the sighted landmark"),
            Port("landmark_y", unit="m", default=_NAN, doc="y of the sighted landmark"),
            Port("landmark_range", unit="m", default=_NAN, doc="measured distance to it"),
            Port("landmark_bearing", unit="rad", default=_NAN,
                 doc="measured bearing to it relative to the heading, CCW positive"),
            Port("start_x", unit="m", default=0.0, doc="initial x, taken on the first cycle "
                                                       "after a reset"),
            Port("start_y", unit="m", default=0.0, doc="initial y, taken with start_x"),
            Port("start_theta", unit="rad", default=0.0, doc="initial heading, taken with "
                                                             "start_x"),
            Port("fix_sigma", unit="m", default=_NAN,
                 doc="standard deviation of this cycle's position fix per axis (a scan "
                     "match's); not a positive finite number: position_sigma"),
        ),
        outputs=(
            Port("x", unit="m", doc="estimated position x"),
            Port("y", unit="m", doc="estimated position y"),
            Port("theta", unit="rad", range=(-math.pi, math.pi),
                 doc="estimated heading in (−π, π]"),
            Port("sigma_x", unit="m", range=(0.0, math.inf), doc="standard deviation of x"),
            Port("sigma_y", unit="m", range=(0.0, math.inf), doc="standard deviation of y"),
            Port("sigma_theta", unit="rad", range=(0.0, math.inf),
                 doc="standard deviation of theta"),
        ),
        params=(
            Param("speed_sigma", 0.05, range=(0.0, 1e3), unit="m/s",
                  doc="standard deviation of the odometric speed"),
            Param("turn_rate_sigma", 0.05, range=(0.0, 1e3), unit="rad/s",
                  doc="standard deviation of the turn rate"),
            Param("heading_sigma", 0.05, range=_SIGMA, unit="rad",
                  doc="standard deviation of a heading fix"),
            Param("position_sigma", 1.0, range=_SIGMA, unit="m",
                  doc="standard deviation of a position fix, per axis"),
            Param("range_sigma", 0.1, range=_SIGMA, unit="m",
                  doc="standard deviation of a landmark range"),
            Param("bearing_sigma", 0.05, range=_SIGMA, unit="rad",
                  doc="standard deviation of a landmark bearing"),
            Param("initial_position_sigma", 0.5, range=(0.0, 1e6), unit="m",
                  doc="standard deviation of the start position, per axis"),
            Param("initial_heading_sigma", 0.2, range=(0.0, 1e3), unit="rad",
                  doc="standard deviation of the start heading"),
            Param("position_process_sigma", 0.0, range=(0.0, 1e3), unit="m",
                  doc="extra standard deviation of x and y added per prediction (slip)"),
            Param("heading_process_sigma", 0.0, range=(0.0, 1e3), unit="rad",
                  doc="extra standard deviation of theta added per prediction"),
            Param("considered_heading", 1.0, range=(0.0, 1.0), unit="1",
                  doc="1: a position fix corrects x and y and leaves θ and its variance alone "
                      "(Schmidt update, θ a considered state); 0: the full EKF update, which "
                      "also turns θ through the x–θ covariance"),
            Param("gate", math.inf, range=(0.0, math.inf), unit="1",
                  doc="largest squared Mahalanobis distance of a fix that is applied (a χ² "
                      "quantile: 1 degree of freedom for heading, 2 for position and "
                      "landmark); inf: no gate"),
        ),
        python=f"{_MODULE}:PoseEkf",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::PoseEkfModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        self._filter = PoseFilter()
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Forget the pose; the next cycle takes the start pose again."""
        self._started = False

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (x [m], y [m], theta [rad], sigma_x [m], sigma_y [m], sigma_theta [rad])."""
        params = self.params
        ekf = self._filter
        if not self._started:
            if not (math.isfinite(inputs[9]) and math.isfinite(inputs[10])
                    and math.isfinite(inputs[11])):
                for k in range(6):
                    outputs[k] = _NAN
                return
            position = params["initial_position_sigma"]
            heading = params["initial_heading_sigma"]
            ekf.reset(inputs[9], inputs[10], inputs[11], position * position, heading * heading)
            self._started = True
        elif math.isfinite(inputs[0]) and math.isfinite(inputs[1]):
            speed, turn = params["speed_sigma"], params["turn_rate_sigma"]
            slip, drift = params["position_process_sigma"], params["heading_process_sigma"]
            ekf.predict(inputs[0], inputs[1], dt, speed * speed, turn * turn, slip * slip,
                        drift * drift)
        gate = params["gate"]
        if math.isfinite(inputs[2]):
            ekf.update_heading(inputs[2], params["heading_sigma"], gate)
        if math.isfinite(inputs[3]) and math.isfinite(inputs[4]):
            sigma = inputs[12]
            if not (math.isfinite(sigma) and sigma > 0.0):
                sigma = params["position_sigma"]
            ekf.update_position(inputs[3], inputs[4], sigma * sigma, gate,
                                params["considered_heading"] >= 0.5)
        if (math.isfinite(inputs[5]) and math.isfinite(inputs[6]) and math.isfinite(inputs[7])
                and math.isfinite(inputs[8])):
            ekf.update_landmark(inputs[5], inputs[6], inputs[7], inputs[8],
                                params["range_sigma"], params["bearing_sigma"], gate)
        state, covariance = ekf.state, ekf.covariance
        outputs[0] = state[0]
        outputs[1] = state[1]
        outputs[2] = state[2]
        outputs[3] = mathfn.sqrt(covariance[0][0])
        outputs[4] = mathfn.sqrt(covariance[1][1])
        outputs[5] = mathfn.sqrt(covariance[2][2])
