"""Extended Kalman filter fusing differential-drive odometry with absolute fixes (§4.7).

State (x, y, θ) in the world frame. The motion model integrates the odometric speed v and
turn rate ω over one step along the mid-step heading:
x += v·Δt·cos(θ + ω·Δt/2), y += v·Δt·sin(θ + ω·Δt/2), θ += ω·Δt. Its noise enters through
(v, ω) with covariance M = diag(σ_v², σ_ω²), mapped by the Jacobian V = ∂f/∂(v, ω).

Fixes: range and bearing to a known landmark (h = (ρ, atan2(Δy, Δx) − θ)), a planar
position (a GPS fix in local coordinates, or a landmark triangulation), or a heading (a
compass, h = θ). Every correction can be gated: it is applied only when the squared
Mahalanobis distance of its innovation is at most a χ² threshold. Angles in the state and
in innovations are wrapped into (−π, π]. Everything is preallocated, and the products are
the explicit left-to-right loops of `kalman`, in the order of the C++ header
`ib2c/skills/ekf.hpp`.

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

from ib2c.library import mathfn
from ib2c.library.localization.kalman import GainWorkspace, multiply, multiply_transposed
from ib2c.library.localization.pose_filter import wrap as _wrap


class OdometryEkf:
    """Pose filter: odometry prediction; landmark, position and heading corrections.

    Args:
        speed_sigma: σ_v, standard deviation of the odometric speed [m/s].
        turn_rate_sigma: σ_ω, standard deviation of the odometric turn rate [rad/s].
        state: initial pose (x [m], y [m], θ [rad]); the origin when None.
        covariance: initial (3, 3) covariance [m², m·rad, rad²]; zero when None.
        process_noise: additive (3, 3) covariance per step (slip, unmodelled motion);
            zero when None.

    Attributes:
        control_noise: M = diag(σ_v², σ_ω²) [m²/s², rad²/s²]; may be changed in place.
        process_noise: Q added per prediction [m², m·rad, rad²]; may be changed in place.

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
        self.control_noise = np.zeros((2, 2))
        self.control_noise[0, 0] = speed_sigma * speed_sigma
        self.control_noise[1, 1] = turn_rate_sigma * turn_rate_sigma
        self.process_noise = (np.zeros((3, 3)) if process_noise is None
                              else np.array(process_noise, dtype=float))
        self.motion_jacobian = np.eye(3)
        self.noise_jacobian = np.zeros((3, 2))
        self.innovation = np.zeros(2)
        self.heading_innovation = np.zeros(1)
        self._nn = np.zeros((3, 3))
        self._n2 = np.zeros((3, 2))
        self._h_landmark = np.zeros((2, 3))
        self._r_landmark = np.zeros((2, 2))
        self._h_position = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        self._h_heading = np.array([[0.0, 0.0, 1.0]])
        self._r_heading = np.zeros((1, 1))
        self._work = GainWorkspace(3, 2)
        self._work_heading = GainWorkspace(3, 1)

    def reset(self, x: float, y: float, theta: float, position_variance: float,
              heading_variance: float) -> None:
        """Set the pose and a diagonal covariance in place (an operator's initial pose).

        Args:
            x: position x [m].
            y: position y [m].
            theta: heading [rad], wrapped into (−π, π].
            position_variance: variance of x and of y [m²].
            heading_variance: variance of θ [rad²].

        >>> ekf = OdometryEkf(0.1, 0.1)
        >>> ekf.reset(1.0, 2.0, 3.0 * math.pi, 0.25, 0.01)
        >>> ekf.state.tolist(), np.diag(ekf.covariance).tolist()
        ([1.0, 2.0, 3.141592653589793], [0.25, 0.25, 0.01])
        """
        self.state[0] = x
        self.state[1] = y
        self.state[2] = _wrap(theta)
        self.covariance[...] = 0.0
        self.covariance[0, 0] = position_variance
        self.covariance[1, 1] = position_variance
        self.covariance[2, 2] = heading_variance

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
        c, s = mathfn.cos(heading), mathfn.sin(heading)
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
        multiply(f, self.covariance, self._nn)
        multiply_transposed(self._nn, f, self.covariance)
        multiply(v, self.control_noise, self._n2)
        multiply_transposed(self._n2, v, self._nn)
        self.covariance += self._nn
        self.covariance += self.process_noise

    def update_landmark(self, landmark_x: float, landmark_y: float, measured_range: float,
                        measured_bearing: float, range_sigma: float, bearing_sigma: float,
                        gate: float = math.inf) -> float:
        """Correct with range and bearing to a landmark at a known position.

        Args:
            landmark_x: landmark x in the world frame [m].
            landmark_y: landmark y in the world frame [m].
            measured_range: ρ, measured distance [m].
            measured_bearing: measured bearing relative to the heading, CCW positive [rad].
            range_sigma: σ_ρ [m].
            bearing_sigma: σ_β [rad].
            gate: largest squared Mahalanobis distance applied (χ² of 2 degrees of freedom).

        Returns:
            the squared Mahalanobis distance of the innovation; NaN, and no correction,
            when the landmark lies at the estimated position (no bearing defined).

        >>> ekf = OdometryEkf(0.1, 0.1, covariance=np.diag([1.0, 1.0, 0.0]))
        >>> _ = ekf.update_landmark(5.0, 0.0, 4.0, 0.0, 1e-6, 1e-6)
        >>> np.round(ekf.state, 6).tolist()
        [1.0, 0.0, 0.0]
        """
        dx = landmark_x - self.state[0]
        dy = landmark_y - self.state[1]
        squared = dx * dx + dy * dy
        if not squared > 0.0:
            return math.nan
        distance = mathfn.sqrt(squared)
        h = self._h_landmark
        h[0, 0] = -dx / distance
        h[0, 1] = -dy / distance
        h[1, 0] = dy / squared
        h[1, 1] = -dx / squared
        h[1, 2] = -1.0
        self.innovation[0] = measured_range - distance
        self.innovation[1] = _wrap(measured_bearing - (mathfn.atan2(dy, dx) - self.state[2]))
        self._r_landmark[0, 0] = range_sigma * range_sigma
        self._r_landmark[1, 1] = bearing_sigma * bearing_sigma
        result = self._work.correct(self.state, self.covariance, h, self.innovation,
                                    self._r_landmark, gate)
        self.state[2] = _wrap(self.state[2])
        return result

    def update_position(self, x: float, y: float, covariance: NDArray[np.float64],
                        gate: float = math.inf, considered_heading: bool = False) -> float:
        """Correct with a planar position fix (GPS in local coordinates, triangulation).

        h = (x, y), H = [I 0]. The full EKF update also moves θ, by the gain's heading row
        P_θa·S⁻¹ (a = (x, y), S = P_aa + R): a fix that is off along the track turns the
        heading. With `considered_heading` θ is a considered state (the Schmidt–Kalman
        filter): K = [P_aa·S⁻¹; 0], the optimal gain among those whose heading row is zero.
        The Joseph form P⁺ = (I − KH)P(I − KH)ᵀ + KRKᵀ holds for any gain; with
        I − KH = [[I − K_a, 0], [0, 1]] it gives
        P_aa⁺ = (I − K_a)P_aa(I − K_a)ᵀ + K_a·R·K_aᵀ = P_aa − P_aa·S⁻¹·P_aa (as the full
        update), P_aθ⁺ = (I − K_a)P_aθ and P_θθ⁺ = P_θθ: θ and its variance stay what the
        heading fixes and the turn rate made them, while the x–θ covariance shrinks with
        the position error it belongs to (keeping it would leave P indefinite once P_aa
        shrinks far enough). d² and its gate are the full update's (the same S).

        Args:
            x: measured x [m].
            y: measured y [m].
            covariance: (2, 2) covariance of the fix [m²].
            gate: largest squared Mahalanobis distance applied (χ² of 2 degrees of freedom).
            considered_heading: correct x and y alone (Schmidt); False: the full update.

        Returns:
            the squared Mahalanobis distance of the innovation.

        >>> ekf = OdometryEkf(0.1, 0.1, covariance=np.eye(3))
        >>> ekf.update_position(2.0, 0.0, np.eye(2)), ekf.state.tolist()
        (2.0, [1.0, 0.0, 0.0])
        >>> p = [[1.0, 0.0, 0.5], [0.0, 1.0, 0.0], [0.5, 0.0, 1.0]]
        >>> full = OdometryEkf(0.1, 0.1, covariance=p)
        >>> _ = full.update_position(2.0, 0.0, np.eye(2)); full.state.tolist()
        [1.0, 0.0, 0.5]
        >>> schmidt = OdometryEkf(0.1, 0.1, covariance=p)
        >>> _ = schmidt.update_position(2.0, 0.0, np.eye(2), considered_heading=True)
        >>> schmidt.state.tolist(), schmidt.covariance[2].tolist()
        ([1.0, 0.0, 0.0], [0.25, 0.0, 1.0])
        """
        self.innovation[0] = x - self.state[0]
        self.innovation[1] = y - self.state[1]
        result = self._work.correct(self.state, self.covariance, self._h_position,
                                    self.innovation, covariance, gate,
                                    2 if considered_heading else None)
        self.state[2] = _wrap(self.state[2])
        return result

    def update_heading(self, measured_heading: float, heading_sigma: float,
                       gate: float = math.inf) -> float:
        """Correct with an absolute heading (a compass), h = θ, innovation wrapped.

        Args:
            measured_heading: θ measured in the world frame, CCW positive [rad].
            heading_sigma: σ of the measured heading [rad].
            gate: largest squared Mahalanobis distance applied (χ² of 1 degree of freedom).

        Returns:
            the squared Mahalanobis distance of the innovation.

        >>> ekf = OdometryEkf(0.1, 0.1, state=[0.0, 0.0, math.pi - 0.1],
        ...                   covariance=np.diag([1.0, 1.0, 0.01]))
        >>> round(ekf.update_heading(-math.pi + 0.05, 0.1), 12)   # 0.15 rad across ±π
        1.125
        >>> round(float(ekf.state[2]), 12)
        3.11659265359
        """
        self.heading_innovation[0] = _wrap(measured_heading - self.state[2])
        self._r_heading[0, 0] = heading_sigma * heading_sigma
        result = self._work_heading.correct(self.state, self.covariance, self._h_heading,
                                            self.heading_innovation, self._r_heading, gate)
        self.state[2] = _wrap(self.state[2])
        return result
