"""Filter modules for networks: the pose EKF, a general linear Kalman filter, the corridor.

`localization.ekf` runs the library's `OdometryEkf` in a control loop: a prediction from the
odometric speed and turn rate every cycle, then whichever absolute fixes arrived (heading,
position, landmark range and bearing), each gated by its squared Mahalanobis distance.
`localization.kalman` runs `KalmanFilter` with matrices given as row-major vector params;
`localization.corridor_filter` is the book's corridor robot (§4.7, eqs. 4.72–4.76) with the
time step of the module. Params are read every cycle (live tuning takes effect at once),
except the initial values, which the filters take on the first cycle after a reset. The
per-cycle path uses the library's explicit product loops, never numpy's matmul, so it
agrees with the C++ classes of `ib2c/skills/localization_modules.hpp` to the last bits.

>>> ekf = PoseEkf({"initial_position_sigma": 1.0})
>>> out = [0.0] * 6
>>> nan = math.nan
>>> ekf.step([0.0, 0.0, nan, 2.0, 0.0, nan, nan, nan, nan, 0.0, 0.0, 0.0], 0.1, out)
>>> round(out[0], 12), round(out[3], 12)      # half way to the fix, both have σ = 1 m
(1.0, 0.707106781187)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library import mathfn
from ib2c.library.localization.ekf import OdometryEkf
from ib2c.library.localization.kalman import KalmanFilter, corridor_filter
from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module

_MODULE = "ib2c.library.localization.skills_filters"
_HEADER = "ib2c/skills/localization_modules.hpp"
_NAN = math.nan
_SIGMA = (1e-9, 1e6)


def _all_finite(values: Sequence[float]) -> bool:
    """Tell whether every element of `values` is finite (no NaN, no infinity)."""
    for value in values:
        if not math.isfinite(value):
            return False
    return True


@register
class PoseEkf(Module):
    """The pose EKF of a differential robot: odometry prediction, gated absolute fixes.

    Each cycle, in this order: on the first cycle after a reset the filter takes the start
    pose (start_x, start_y, start_theta) with the initial sigmas and does not predict (it
    waits, writing NaN, while a start input is not finite); on later cycles it predicts with
    (v, ω) over the module's dt, or holds the pose and covariance when v or ω is not finite.
    Then the heading fix, the position fix and the landmark fix are applied, each only when
    all its inputs are finite and its squared Mahalanobis distance is at most `gate`.

    >>> ekf = PoseEkf({"gate": 9.0, "position_sigma": 0.1})
    >>> out = [0.0] * 6
    >>> nan = math.nan
    >>> ekf.step([0.5, 0.0] + [nan] * 7 + [1.0, 2.0, 0.0], 0.1, out)   # start pose
    >>> ekf.step([0.5, 0.0, nan, 9.0, 9.0] + [nan] * 4 + [0.0] * 3, 0.1, out)   # outlier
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
        self._filter = OdometryEkf(0.0, 0.0)
        self._fix = np.zeros((2, 2))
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
            ekf.control_noise[0, 0] = speed * speed
            ekf.control_noise[1, 1] = turn * turn
            slip, drift = params["position_process_sigma"], params["heading_process_sigma"]
            ekf.process_noise[0, 0] = slip * slip
            ekf.process_noise[1, 1] = slip * slip
            ekf.process_noise[2, 2] = drift * drift
            ekf.predict(inputs[0], inputs[1], dt)
        gate = params["gate"]
        if math.isfinite(inputs[2]):
            ekf.update_heading(inputs[2], params["heading_sigma"], gate)
        if math.isfinite(inputs[3]) and math.isfinite(inputs[4]):
            sigma = params["position_sigma"]
            self._fix[0, 0] = sigma * sigma
            self._fix[1, 1] = sigma * sigma
            ekf.update_position(inputs[3], inputs[4], self._fix, gate)
        if (math.isfinite(inputs[5]) and math.isfinite(inputs[6]) and math.isfinite(inputs[7])
                and math.isfinite(inputs[8])):
            ekf.update_landmark(inputs[5], inputs[6], inputs[7], inputs[8],
                                params["range_sigma"], params["bearing_sigma"], gate)
        state, covariance = ekf.state, ekf.covariance
        outputs[0] = float(state[0])
        outputs[1] = float(state[1])
        outputs[2] = float(state[2])
        outputs[3] = mathfn.sqrt(float(covariance[0, 0]))
        outputs[4] = mathfn.sqrt(float(covariance[1, 1]))
        outputs[5] = mathfn.sqrt(float(covariance[2, 2]))


@register
class LinearKalman(Module):
    """A linear Kalman filter whose model matrices are row-major vector params.

    Each cycle: on the first cycle after a reset the state and its (diagonal) covariance
    take `initial_state` and `initial_variance`; then the correction with z when every
    element of z is finite and its squared Mahalanobis distance is at most `gate`; the
    outputs (the posterior); then the prediction with u for the next cycle, skipped (state
    and covariance held) when an element of u is not finite. A, B, H, Q and R are read every
    cycle; the module's dt is not used (it is part of A).

    >>> kf = LinearKalman({"states": 1, "controls": 1, "measurements": 1,
    ...                    "transition_elements": 1, "control_elements": 1,
    ...                    "observation_elements": 1, "transition": [1.0], "control": [0.0],
    ...                    "observation": [1.0], "process_variance": [0.0],
    ...                    "measurement_variance": [1.0], "initial_state": [0.0],
    ...                    "initial_variance": [1.0], "gate": math.inf})
    >>> out = [np.zeros(1), np.zeros(1)]
    >>> kf.step([np.zeros(1), np.array([2.0])], 0.1, out)
    >>> out[0].tolist(), out[1].round(12).tolist()
    ([1.0], [0.707106781187])
    """

    signature = Signature(
        name="localization.kalman",
        kind=SkillKind.SENSING,
        doc="Linear Kalman filter x' = A x + B u + v, z = H x + w (book §4.7, eqs. "
            "4.63–4.69, gain minimising trace(P), Joseph covariance update): correction "
            "with z, then prediction with u; matrices row-major, Q and R diagonal.",
        inputs=(
            Port("u", shape=("controls",), doc="control vector of this cycle, used in the "
                                               "prediction for the next cycle"),
            Port("z", shape=("measurements",),
                 doc="measurement vector; any NaN element skips the correction this cycle"),
        ),
        outputs=(
            Port("x", shape=("states",), doc="posterior state estimate of this cycle"),
            Port("sigma", shape=("states",), range=(0.0, math.inf),
                 doc="standard deviation of every state element (root of P's diagonal)"),
        ),
        params=(
            Param("transition", 0.0, shape=("transition_elements",),
                  doc="A (states × states), row-major; must be set"),
            Param("control", 0.0, shape=("control_elements",),
                  doc="B (states × controls), row-major; zero: no control"),
            Param("observation", 0.0, shape=("observation_elements",),
                  doc="H (measurements × states), row-major; must be set"),
            Param("process_variance", 1e-5, range=(0.0, math.inf), shape=("states",),
                  doc="diagonal of Q, the process noise added per prediction (book 4.74)"),
            Param("measurement_variance", 1.0, range=(0.0, math.inf), shape=("measurements",),
                  doc="diagonal of R, the measurement noise (book 4.75)"),
            Param("initial_state", 0.0, shape=("states",),
                  doc="x₀, taken on the first cycle after a reset (book: 0)"),
            Param("initial_variance", 1.0, range=(0.0, math.inf), shape=("states",),
                  doc="diagonal of P₀, taken with initial_state"),
            Param("gate", math.inf, range=(0.0, math.inf),
                  doc="largest squared Mahalanobis distance of z applied (χ² quantile of "
                      "`measurements` degrees of freedom); inf: no gate"),
        ),
        sizes=(
            Size("states", doc="n, state dimension", range=(1, 12)),
            Size("controls", doc="p, control dimension (1 with a zero B when there is none)",
                 range=(1, 12)),
            Size("measurements", doc="m, measurement dimension", range=(1, 12)),
            Size("transition_elements", doc="elements of A, must equal states²",
                 range=(1, 144)),
            Size("control_elements", doc="elements of B, must equal states·controls",
                 range=(1, 144)),
            Size("observation_elements", doc="elements of H, must equal measurements·states",
                 range=(1, 144)),
        ),
        python=f"{_MODULE}:LinearKalman",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::LinearKalmanModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        missing = [z.name for z in self.signature.sizes if z.name not in merged]
        if missing:
            raise ValueError(f"localization.kalman needs the sizes {missing}")
        n, p, m = int(merged["states"]), int(merged["controls"]), int(merged["measurements"])
        for name, want in (("transition_elements", n * n), ("control_elements", n * p),
                           ("observation_elements", m * n)):
            if int(merged[name]) != want:
                raise ValueError(f"localization.kalman: {name} = {merged[name]} but the "
                                 f"sizes make it {want}")
        self._sizes = (n, p, m)
        self._filter = KalmanFilter(np.zeros((n, n)), np.zeros((m, n)), np.zeros((n, n)),
                                    np.zeros((m, m)), control=np.zeros((n, p)))
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the estimate; the next cycle takes the initial state again."""
        self._started = False

    def _load_model(self) -> None:
        """Copy A, B, H, diag Q and diag R from the params into the filter."""
        n, p, m = self._sizes
        params, kf = self.params, self._filter
        transition, control, observation = (params["transition"], params["control"],
                                            params["observation"])
        process, measurement = params["process_variance"], params["measurement_variance"]
        for i in range(n):
            for j in range(n):
                kf.transition[i, j] = transition[i * n + j]
            for j in range(p):
                kf.control[i, j] = control[i * p + j]  # type: ignore[index]
            kf.process_noise[i, i] = process[i]
        for i in range(m):
            for j in range(n):
                kf.observation[i, j] = observation[i * n + j]
            kf.measurement_noise[i, i] = measurement[i]

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Write (x, sigma) for inputs (u, z), vectors of the sizes' lengths."""
        n = self._sizes[0]
        kf = self._filter
        if not self._started:
            state, variance = self.params["initial_state"], self.params["initial_variance"]
            kf.covariance[...] = 0.0
            for i in range(n):
                kf.state[i] = state[i]
                kf.covariance[i, i] = variance[i]
            self._started = True
        self._load_model()
        if _all_finite(inputs[1]):
            kf.update(inputs[1], kf.measurement_noise, self.params["gate"])
        outputs[0][:] = kf.state
        for i in range(n):
            outputs[1][i] = mathfn.sqrt(float(kf.covariance[i, i]))
        if _all_finite(inputs[0]):
            kf.predict(inputs[0])


@register
class CorridorFilter(Module):
    """The book's corridor robot: position and speed from camera positions (eqs. 4.72–4.76).

    A = [[1, dt], [0, 1]] with the module's dt, H = [1 0], no control, Q = diag(position,
    speed process variance). Each cycle: on the first cycle after a reset the initial
    position, speed and variances; the correction with the measured position when it is
    finite (R = measurement_variance while `visible` ≥ 0.5, hidden_variance otherwise,
    NaN included: the book's cameras repeat the last position in their gap) and within the
    gate; the outputs (the posterior); the prediction for the next cycle.

    >>> kf = CorridorFilter({})
    >>> out = [0.0] * 4
    >>> kf.step([0.5, 1.0], 1.0, out); out[:2], round(out[2] ** 2, 12)   # book: k = 1
    ([0.25, 0.0], 0.5)
    """

    signature = Signature(
        name="localization.corridor_filter",
        kind=SkillKind.SENSING,
        doc="Kalman filter of the book's corridor robot, state (position, speed), position "
            "measured by ceiling cameras with a larger variance in their gap (book §4.7, eqs. "
            "4.72–4.76); the time step is the module's dt.",
        inputs=(
            Port("position", unit="m", doc="measured position; NaN: prediction only"),
            Port("visible", unit="1", range=(0.0, 1.0), default=1.0,
                 doc="1 while the cameras see the robot, 0 in their gap (hidden_variance)"),
        ),
        outputs=(
            Port("position", unit="m", doc="posterior position estimate"),
            Port("speed", unit="m/s", doc="posterior speed estimate"),
            Port("sigma_position", unit="m", range=(0.0, math.inf),
                 doc="standard deviation of the position"),
            Port("sigma_speed", unit="m/s", range=(0.0, math.inf),
                 doc="standard deviation of the speed"),
        ),
        params=(
            Param("measurement_variance", 1.0, range=(1e-12, math.inf), unit="m^2",
                  doc="R while visible (book 4.75: w = 1)"),
            Param("hidden_variance", 10.0, range=(1e-12, math.inf), unit="m^2",
                  doc="R in the camera gap (book 4.76: w = 10)"),
            Param("position_process_variance", 1e-5, range=(0.0, math.inf), unit="m^2",
                  doc="Q of the position per step (book 4.74)"),
            Param("speed_process_variance", 1e-5, range=(0.0, math.inf), unit="m^2/s^2",
                  doc="Q of the speed per step (book 4.74)"),
            Param("initial_position", 0.0, unit="m", doc="x₀ position (book: 0)"),
            Param("initial_speed", 0.0, unit="m/s", doc="x₀ speed (book: 0)"),
            Param("initial_position_variance", 1.0, range=(0.0, math.inf), unit="m^2",
                  doc="P₀ of the position"),
            Param("initial_speed_variance", 1.0, range=(0.0, math.inf), unit="m^2/s^2",
                  doc="P₀ of the speed"),
            Param("gate", math.inf, range=(0.0, math.inf),
                  doc="largest squared Mahalanobis distance applied (χ², 1 degree of "
                      "freedom); inf: no gate"),
        ),
        python=f"{_MODULE}:CorridorFilter",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::CorridorFilterModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        self._filter = corridor_filter()
        self._measurement = np.zeros(1)
        self._noise = np.zeros((1, 1))
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Forget the estimate; the next cycle takes the initial values again."""
        self._started = False

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Write (position [m], speed [m/s], sigma_position [m], sigma_speed [m/s])."""
        params, kf = self.params, self._filter
        if not self._started:
            kf.state[0] = params["initial_position"]
            kf.state[1] = params["initial_speed"]
            kf.covariance[...] = 0.0
            kf.covariance[0, 0] = params["initial_position_variance"]
            kf.covariance[1, 1] = params["initial_speed_variance"]
            self._started = True
        kf.transition[0, 1] = dt
        kf.process_noise[0, 0] = params["position_process_variance"]
        kf.process_noise[1, 1] = params["speed_process_variance"]
        if math.isfinite(inputs[0]):
            self._noise[0, 0] = (params["measurement_variance"] if inputs[1] >= 0.5
                                 else params["hidden_variance"])
            self._measurement[0] = inputs[0]
            kf.update(self._measurement, self._noise, params["gate"])
        outputs[0] = float(kf.state[0])
        outputs[1] = float(kf.state[1])
        outputs[2] = mathfn.sqrt(float(kf.covariance[0, 0]))
        outputs[3] = mathfn.sqrt(float(kf.covariance[1, 1]))
        kf.predict()
