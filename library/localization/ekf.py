"""Extended Kalman filter fusing differential-drive odometry with absolute fixes (§4.7).

State (x, y, θ) in the world frame. The motion model integrates the odometric speed v and
turn rate ω over one step along the mid-step heading:
x += v·Δt·cos(θ + ω·Δt/2), y += v·Δt·sin(θ + ω·Δt/2), θ += ω·Δt. Its noise enters through
(v, ω) with covariance M = diag(σ_v², σ_ω²), mapped by the Jacobian V = ∂f/∂(v, ω).

Fixes: range and bearing to a known landmark (h = (ρ, atan2(Δy, Δx) − θ)), or a planar
position (a GPS fix in local coordinates, or a landmark triangulation). Angles in the
state and in innovations are wrapped into (−π, π]. Everything is preallocated; a cycle
allocates nothing.

>>> ekf = OdometryEkf(speed_sigma=0.05, turn_rate_sigma=0.02)
>>> ekf.predict(1.0, 0.0, 1.0)
>>> ekf.state.tolist()
[1.0, 0.0, 0.0]
>>> _ = ekf.update_position(1.5, 0.0, np.eye(2) * 1e-12)
>>> round(float(ekf.state[0]), 9)
1.5
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ib2c.library.localization.kalman import GainWorkspace


def _wrap(angle: float) -> float:
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


class OdometryEkf:
    """Pose filter: odometry prediction, landmark range/bearing and position corrections.

    Args:
        speed_sigma: σ_v, standard deviation of the odometric speed [m/s].
        turn_rate_sigma: σ_ω, standard deviation of the odometric turn rate [rad/s].
        state: initial pose (x [m], y [m], θ [rad]); the origin when None.
        covariance: initial (3, 3) covariance [m², m·rad, rad²]; zero when None.
        process_noise: additive (3, 3) covariance per step (slip, unmodelled motion);
            zero when None.

    >>> ekf = OdometryEkf(0.1, 0.1, covariance=np.eye(3))
    >>> d2 = ekf.update_landmark(3.0, 4.0, 5.0, math.atan2(4.0, 3.0), 0.1, 0.01)
    >>> round(d2, 12)
    0.0
    """

    def __init__(self, speed_sigma: float, turn_rate_sigma: float,
                 state: ArrayLike | None = None, covariance: ArrayLike | None = None,
                 process_noise: ArrayLike | None = None) -> None:
        self.state = np.zeros(3) if state is None else np.array(state, dtype=float)
        self.covariance = (np.zeros((3, 3)) if covariance is None
                           else np.array(covariance, dtype=float))
        self.control_noise = np.diag([speed_sigma ** 2, turn_rate_sigma ** 2])
        self.process_noise = (np.zeros((3, 3)) if process_noise is None
                              else np.array(process_noise, dtype=float))
        self.motion_jacobian = np.eye(3)
        self.noise_jacobian = np.zeros((3, 2))
        self.innovation = np.zeros(2)
        self._nn = np.zeros((3, 3))
        self._n2 = np.zeros((3, 2))
        self._h_landmark = np.zeros((2, 3))
        self._r_landmark = np.zeros((2, 2))
        self._h_position = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        self._work = GainWorkspace(3, 2)

    def predict(self, speed: float, turn_rate: float, dt: float) -> None:
        """Propagate the pose and covariance over one odometry step, in place.

        P ← F P Fᵀ + V M Vᵀ + Q with F = ∂f/∂(x, y, θ) and V = ∂f/∂(v, ω).

        Args:
            speed: v, odometric forward speed [m/s].
            turn_rate: ω, odometric turn rate, CCW positive [rad/s].
            dt: Δt, step duration [s].

        >>> ekf = OdometryEkf(0.0, 0.0, state=[0.0, 0.0, 0.0])
        >>> ekf.predict(math.pi / 2, math.pi / 2, 1.0)   # along the mid-step heading π/4
        >>> np.round(ekf.state, 6).tolist()
        [1.110721, 1.110721, 1.570796]
        """
        heading = self.state[2] + 0.5 * turn_rate * dt
        c, s = math.cos(heading), math.sin(heading)
        distance = speed * dt
        self.state[0] += distance * c
        self.state[1] += distance * s
        self.state[2] = _wrap(self.state[2] + turn_rate * dt)
        f = self.motion_jacobian
        f[0, 2] = -distance * s
        f[1, 2] = distance * c
        v = self.noise_jacobian
        v[0, 0] = dt * c
        v[0, 1] = -0.5 * distance * dt * s
        v[1, 0] = dt * s
        v[1, 1] = 0.5 * distance * dt * c
        v[2, 1] = dt
        np.matmul(f, self.covariance, out=self._nn)
        np.matmul(self._nn, f.T, out=self.covariance)
        np.matmul(v, self.control_noise, out=self._n2)
        np.matmul(self._n2, v.T, out=self._nn)
        self.covariance += self._nn
        self.covariance += self.process_noise

    def update_landmark(self, landmark_x: float, landmark_y: float, measured_range: float,
                        measured_bearing: float, range_sigma: float,
                        bearing_sigma: float) -> float:
        """Correct with range and bearing to a landmark at a known position.

        Args:
            landmark_x: landmark x in the world frame [m].
            landmark_y: landmark y in the world frame [m].
            measured_range: ρ, measured distance [m].
            measured_bearing: measured bearing relative to the heading, CCW positive [rad].
            range_sigma: σ_ρ [m].
            bearing_sigma: σ_β [rad].

        Returns:
            the squared Mahalanobis distance of the innovation (gate with χ²₂).

        >>> ekf = OdometryEkf(0.1, 0.1, covariance=np.diag([1.0, 1.0, 0.0]))
        >>> _ = ekf.update_landmark(5.0, 0.0, 4.0, 0.0, 1e-6, 1e-6)
        >>> np.round(ekf.state, 6).tolist()
        [1.0, 0.0, 0.0]
        """
        dx = landmark_x - self.state[0]
        dy = landmark_y - self.state[1]
        squared = dx * dx + dy * dy
        distance = math.sqrt(squared)
        h = self._h_landmark
        h[0, 0] = -dx / distance
        h[0, 1] = -dy / distance
        h[1, 0] = dy / squared
        h[1, 1] = -dx / squared
        h[1, 2] = -1.0
        self.innovation[0] = measured_range - distance
        self.innovation[1] = _wrap(measured_bearing - (math.atan2(dy, dx) - self.state[2]))
        self._r_landmark[0, 0] = range_sigma * range_sigma
        self._r_landmark[1, 1] = bearing_sigma * bearing_sigma
        result = self._work.correct(self.state, self.covariance, h, self.innovation,
                                    self._r_landmark)
        self.state[2] = _wrap(self.state[2])
        return result

    def update_position(self, x: float, y: float, covariance: NDArray[np.float64]) -> float:
        """Correct with a planar position fix (GPS in local coordinates, triangulation).

        Args:
            x: measured x [m].
            y: measured y [m].
            covariance: (2, 2) covariance of the fix [m²].

        Returns:
            the squared Mahalanobis distance of the innovation.

        >>> ekf = OdometryEkf(0.1, 0.1, covariance=np.eye(3))
        >>> ekf.update_position(2.0, 0.0, np.eye(2)), ekf.state.tolist()
        (2.0, [1.0, 0.0, 0.0])
        """
        self.innovation[0] = x - self.state[0]
        self.innovation[1] = y - self.state[1]
        result = self._work.correct(self.state, self.covariance, self._h_position,
                                    self.innovation, covariance)
        self.state[2] = _wrap(self.state[2])
        return result
