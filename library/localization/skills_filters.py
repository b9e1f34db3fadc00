"""Filter modules for networks: a general linear Kalman filter and the corridor.

The pose EKF (`localization.ekf`) is in `skills_pose`, on plain lists.
`localization.kalman` runs `KalmanFilter` with matrices given as row-major vector params;
`localization.corridor_filter` is the book's corridor robot (§4.7, eqs. 4.72–4.76) with the
time step of the module. Params are read every cycle (live tuning takes effect at once),
except the initial values, which the filters take on the first cycle after a reset. The
per-cycle path uses the library's explicit product loops, never numpy's matmul, so it
agrees with the C++ classes of `ib2c/skills/localization_modules.hpp` to the last bits.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library import mathfn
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
