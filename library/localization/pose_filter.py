"""The pose EKF of `ekf.OdometryEkf` on plain Python lists, for a controller's cycle.

The same filter — odometry prediction along the mid-step heading, gated landmark, position
and heading corrections with the Joseph covariance update — computed with the same
operations in the same order: every product an explicit loop summed left to right from 0,
as `kalman.multiply` and the C++ header `ib2c/skills/ekf.hpp` sum, so its state and
covariance equal `OdometryEkf`'s to the last bit. Matrices are lists of row lists,
preallocated; a cycle allocates nothing beyond Python's floats, and the module imports no
numpy. A 3 × 3 filter is cheaper in plain floats than in numpy element access (see
`bench/README.md`, "Pure-Python skills").

>>> pose = PoseFilter()
>>> pose.reset(0.0, 0.0, 0.0, 1.0, 0.0)
>>> pose.predict(1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
>>> pose.update_position(2.0, 0.0, 1.0, math.inf), pose.state   # d² = 1²/(1 + 1)
(0.5, [1.5, 0.0, 0.0])
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ib2c.library import mathfn

Matrix = list[list[float]]


def wrap(angle: float) -> float:
    """The angle [rad] in (−π, π] (exact IEEE remainder); NaN for ±inf and NaN.

    >>> wrap(3.0 * math.pi), wrap(-math.pi), wrap(math.inf) != wrap(math.inf)
    (3.141592653589793, 3.141592653589793, True)
    """
    if not math.isfinite(angle):
        return math.nan
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


def zeros(rows: int, columns: int) -> Matrix:
    """A rows × columns matrix of zeros (a list of row lists)."""
    return [[0.0] * columns for _ in range(rows)]


def multiply(a: Matrix, b: Matrix, out: Matrix) -> None:
    """The product a·b into `out`, summed left to right from 0; `out` shares no row with a, b.

    >>> out = zeros(1, 1); multiply([[1.0, 2.0]], [[3.0], [4.0]], out); out
    [[11.0]]
    """
    inner, columns = len(b), len(b[0])
    for i, row in enumerate(a):
        target = out[i]
        for j in range(columns):
            total = 0.0
            for k in range(inner):
                total += row[k] * b[k][j]
            target[j] = total


def multiply_transposed(a: Matrix, b: Matrix, out: Matrix) -> None:
    """The product a·bᵀ into `out`, summed left to right from 0; `out` shares no row with a, b.

    >>> out = zeros(1, 1); multiply_transposed([[1.0, 2.0]], [[3.0, 4.0]], out); out
    [[11.0]]
    """
    inner = len(a[0])
    for i, row in enumerate(a):
        target = out[i]
        for j, other in enumerate(b):
            total = 0.0
            for k in range(inner):
                total += row[k] * other[k]
            target[j] = total


def multiply_vector(a: Matrix, x: Sequence[float], out: list[float]) -> None:
    """The product a·x into `out`, summed left to right from 0.

    >>> out = [0.0, 0.0]; multiply_vector([[1.0, 2.0], [0.0, 1.0]], [3.0, 4.0], out); out
    [11.0, 4.0]
    """
    inner = len(x)
    for i, row in enumerate(a):
        total = 0.0
        for k in range(inner):
            total += row[k] * x[k]
        out[i] = total


def add_into(target: Matrix, other: Matrix) -> None:
    """Add `other` to `target` in place, element by element."""
    for row, addend in zip(target, other, strict=True):
        for j, value in enumerate(addend):
            row[j] += value


def invert_into(matrix: Matrix, out: Matrix) -> bool:
    """Invert a 1 × 1 or 2 × 2 matrix into `out` in closed form; False when it is singular.

    >>> out = zeros(2, 2); invert_into([[2.0, 1.0], [1.0, 1.0]], out), out
    (True, [[1.0, -1.0], [-1.0, 2.0]])
    """
    if len(matrix) == 1:
        if matrix[0][0] == 0.0:
            return False
        out[0][0] = 1.0 / matrix[0][0]
        return True
    (a, b), (c, d) = matrix
    det = a * d - b * c
    if det == 0.0:
        return False
    out[0][0] = d / det
    out[0][1] = -b / det
    out[1][0] = -c / det
    out[1][1] = a / det
    return True


class Correction:
    """Preallocated buffers of one gated Kalman correction of the 3-state pose, m measurements.

    `kalman.GainWorkspace.correct` on lists: d² = νᵀS⁻¹ν with S = HPHᵀ + R; when d² ≤ gate,
    x += K·ν and P ← (I − KH)P(I − KH)ᵀ + KRKᵀ. A considered state (Schmidt) has its row
    of K set to zero first, as `kalman.GainWorkspace.correct` describes.

    Args:
        measurements: m, 1 or 2.
    """

    def __init__(self, measurements: int) -> None:
        m = measurements
        self.gain = zeros(3, m)
        self.innovation_covariance = zeros(m, m)
        self._inverse = zeros(m, m)
        self._pht = zeros(3, m)
        self._nm = zeros(3, m)
        self._nn = zeros(3, 3)
        self._ikh = zeros(3, 3)
        self._dx = [0.0] * 3
        self._weighted = [0.0] * m

    def correct(self, state: list[float], covariance: Matrix, observation: Matrix,
                innovation: list[float], noise: Matrix, gate: float,
                considered: int | None = None) -> float:
        """Apply the correction in place unless gated out; d² (NaN for a singular S).

        `considered`: the index of a state the correction leaves alone (its gain row zero).
        """
        s = self.innovation_covariance
        multiply_transposed(covariance, observation, self._pht)
        multiply(observation, self._pht, s)
        add_into(s, noise)
        if not invert_into(s, self._inverse):
            return math.nan
        multiply_vector(self._inverse, innovation, self._weighted)
        distance = 0.0
        for i in range(len(innovation)):
            distance += innovation[i] * self._weighted[i]
        if not distance <= gate:
            return distance
        multiply(self._pht, self._inverse, self.gain)
        if considered is not None:
            row = self.gain[considered]
            for j in range(len(row)):
                row[j] = 0.0
        multiply_vector(self.gain, innovation, self._dx)
        for i in range(3):
            state[i] += self._dx[i]
        ikh = self._ikh
        multiply(self.gain, observation, ikh)
        for i in range(3):
            row = ikh[i]
            for j in range(3):
                row[j] = (1.0 if i == j else 0.0) - row[j]
        multiply(ikh, covariance, self._nn)
        multiply_transposed(self._nn, ikh, covariance)
        multiply(self.gain, noise, self._nm)
        multiply_transposed(self._nm, self.gain, self._nn)
        add_into(covariance, self._nn)
        return distance


class PoseFilter:
    """The pose (x, y, θ) and its covariance, predicted from odometry and corrected by fixes.

    Attributes:
        state: [x [m], y [m], θ [rad]], θ in (−π, π].
        covariance: the 3 × 3 covariance [m², m·rad, rad²], a list of rows.
    """

    def __init__(self) -> None:
        self.state = [0.0, 0.0, 0.0]
        self.covariance = zeros(3, 3)
        self._motion = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        self._noise_jacobian = zeros(3, 2)
        self._control = zeros(2, 2)
        self._nn = zeros(3, 3)
        self._n2 = zeros(3, 2)
        self._innovation = [0.0, 0.0]
        self._heading_innovation = [0.0]
        self._h_landmark = zeros(2, 3)
        self._r_landmark = zeros(2, 2)
        self._h_position = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        self._r_position = zeros(2, 2)
        self._h_heading = [[0.0, 0.0, 1.0]]
        self._r_heading = zeros(1, 1)
        self._pair = Correction(2)
        self._single = Correction(1)

    def reset(self, x: float, y: float, theta: float, position_variance: float,
              heading_variance: float) -> None:
        """Set the pose [m, m, rad] and a diagonal covariance [m², m², rad²] in place."""
        self.state[0] = x
        self.state[1] = y
        self.state[2] = wrap(theta)
        for i, row in enumerate(self.covariance):
            for j in range(3):
                row[j] = 0.0
            row[i] = heading_variance if i == 2 else position_variance

    def predict(self, speed: float, turn_rate: float, dt: float, speed_variance: float,
                turn_rate_variance: float, position_process: float,
                heading_process: float) -> None:
        """P ← F P Fᵀ + V M Vᵀ + Q over one odometry step, with `OdometryEkf.predict`'s order.

        Args:
            speed: v, odometric forward speed [m/s].
            turn_rate: ω, CCW positive [rad/s].
            dt: Δt [s].
            speed_variance: σ_v² [m²/s²].
            turn_rate_variance: σ_ω² [rad²/s²].
            position_process: variance added to x and to y [m²].
            heading_process: variance added to θ [rad²].
        """
        state = self.state
        heading = state[2] + 0.5 * turn_rate * dt
        c, s = mathfn.cos(heading), mathfn.sin(heading)
        distance = speed * dt
        state[0] += distance * c
        state[1] += distance * s
        state[2] = wrap(state[2] + turn_rate * dt)
        f = self._motion
        f[0][2] = -distance * s
        f[1][2] = distance * c
        v = self._noise_jacobian
        v[0][0] = dt * c
        v[0][1] = -0.5 * distance * dt * s
        v[1][0] = dt * s
        v[1][1] = 0.5 * distance * dt * c
        v[2][1] = dt
        self._control[0][0] = speed_variance
        self._control[1][1] = turn_rate_variance
        covariance = self.covariance
        multiply(f, covariance, self._nn)
        multiply_transposed(self._nn, f, covariance)
        multiply(v, self._control, self._n2)
        multiply_transposed(self._n2, v, self._nn)
        add_into(covariance, self._nn)
        # Q is diagonal; its zeros are added too, as numpy's `+=` of the full Q adds them
        # (−0 + 0 is +0), so the bits stay those of OdometryEkf
        for i, process in enumerate((position_process, position_process, heading_process)):
            row = covariance[i]
            for j in range(3):
                row[j] += process if i == j else 0.0

    def update_landmark(self, landmark_x: float, landmark_y: float, measured_range: float,
                        measured_bearing: float, range_sigma: float, bearing_sigma: float,
                        gate: float) -> float:
        """Correct with range [m] and bearing [rad] to a landmark at a known position [m].

        Returns:
            d²; NaN and no correction when the landmark lies at the estimated position.
        """
        dx = landmark_x - self.state[0]
        dy = landmark_y - self.state[1]
        squared = dx * dx + dy * dy
        if not squared > 0.0:
            return math.nan
        distance = mathfn.sqrt(squared)
        h = self._h_landmark
        h[0][0] = -dx / distance
        h[0][1] = -dy / distance
        h[1][0] = dy / squared
        h[1][1] = -dx / squared
        h[1][2] = -1.0
        self._innovation[0] = measured_range - distance
        self._innovation[1] = wrap(measured_bearing - (mathfn.atan2(dy, dx) - self.state[2]))
        self._r_landmark[0][0] = range_sigma * range_sigma
        self._r_landmark[1][1] = bearing_sigma * bearing_sigma
        result = self._pair.correct(self.state, self.covariance, h, self._innovation,
                                    self._r_landmark, gate)
        self.state[2] = wrap(self.state[2])
        return result

    def update_position(self, x: float, y: float, variance: float, gate: float,
                        considered_heading: bool = False) -> float:
        """Correct with a position fix (x, y) [m] of `variance` per axis [m²]; d².

        With `considered_heading` θ is a considered state (the Schmidt update of
        `ekf.OdometryEkf.update_position`): x and y are corrected, θ and its variance not.
        """
        self._innovation[0] = x - self.state[0]
        self._innovation[1] = y - self.state[1]
        self._r_position[0][0] = variance
        self._r_position[1][1] = variance
        result = self._pair.correct(self.state, self.covariance, self._h_position,
                                    self._innovation, self._r_position, gate,
                                    2 if considered_heading else None)
        self.state[2] = wrap(self.state[2])
        return result

    def update_heading(self, measured_heading: float, heading_sigma: float,
                       gate: float) -> float:
        """Correct with an absolute heading [rad] of σ `heading_sigma` [rad]; d²."""
        self._heading_innovation[0] = wrap(measured_heading - self.state[2])
        self._r_heading[0][0] = heading_sigma * heading_sigma
        result = self._single.correct(self.state, self.covariance, self._h_heading,
                                      self._heading_innovation, self._r_heading, gate)
        self.state[2] = wrap(self.state[2])
        return result
