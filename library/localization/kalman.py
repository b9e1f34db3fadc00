"""The linear Kalman filter and the book's corridor example (§4.7, eqs. 4.63–4.76, L17).

System x_{k+1} = A x_k + B u_k + v_k and measurement y_k = H x_k + w_k with white Gaussian
noises of covariances Q and R. Prediction P⁻ = A P Aᵀ + Q; correction with the gain
K = P⁻Hᵀ(HP⁻Hᵀ + R)⁻¹, which minimises trace(P) (the book writes trace(K) in 4.69).
The covariance update uses the Joseph form (I − KH)P⁻(I − KH)ᵀ + KRKᵀ, equal to
(I − KH)P⁻ for the optimal gain but symmetric and positive under rounding.

All matrices are preallocated; `predict` and `update` work in place and allocate nothing
for measurements of dimension 1 or 2.

>>> kf = corridor_filter()
>>> _ = kf.update([0.5])           # the book's first corridor measurement
>>> kf.state.tolist(), kf.gain[:, 0].tolist()
([0.25, 0.0], [0.5, 0.0])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def invert_small(matrix: NDArray[np.float64], out: NDArray[np.float64]) -> NDArray[np.float64]:
    """Invert a small square matrix into `out`, closed form (no allocation) for sizes 1 and 2.

    Args:
        matrix: (m, m) invertible matrix.
        out: (m, m) array receiving the inverse.

    Returns:
        `out`.

    >>> invert_small(np.array([[2.0, 1.0], [1.0, 1.0]]), np.empty((2, 2)))
    array([[ 1., -1.],
           [-1.,  2.]])
    """
    size = matrix.shape[0]
    if size == 1:
        out[0, 0] = 1.0 / matrix[0, 0]
    elif size == 2:
        a, b, c, d = matrix[0, 0], matrix[0, 1], matrix[1, 0], matrix[1, 1]
        det = a * d - b * c
        out[0, 0] = d / det
        out[0, 1] = -b / det
        out[1, 0] = -c / det
        out[1, 1] = a / det
    else:
        out[...] = np.linalg.inv(matrix)
    return out


class GainWorkspace:
    """Preallocated buffers for one Kalman correction of an n-state, m-measurement model.

    Args:
        states: n, the state dimension.
        measurements: m, the measurement dimension.

    >>> work = GainWorkspace(1, 1)
    >>> x, p = np.array([0.0]), np.array([[1.0]])
    >>> work.correct(x, p, np.array([[1.0]]), np.array([2.0]), np.array([[1.0]]))
    2.0
    >>> x.tolist(), p.tolist()
    ([1.0], [[0.5]])
    """

    def __init__(self, states: int, measurements: int) -> None:
        n, m = states, measurements
        self.identity = np.eye(n)
        self.gain = np.zeros((n, m))
        self.innovation_covariance = np.zeros((m, m))
        self._inverse = np.zeros((m, m))
        self._pht = np.zeros((n, m))
        self._nm = np.zeros((n, m))
        self._nn = np.zeros((n, n))
        self._ikh = np.zeros((n, n))
        self._dx = np.zeros(n)
        self._weighted = np.zeros(m)

    def correct(self, state: NDArray[np.float64], covariance: NDArray[np.float64],
                observation: NDArray[np.float64], innovation: NDArray[np.float64],
                noise: NDArray[np.float64]) -> float:
        """Apply x += K·ν and the Joseph covariance update in place.

        Args:
            state: x (n,), updated in place.
            covariance: P (n, n), updated in place.
            observation: H (m, n), the (linearised) measurement matrix.
            innovation: ν = y − h(x) (m,).
            noise: R (m, m).

        Returns:
            the squared Mahalanobis distance νᵀS⁻¹ν of the innovation (for gating).

        >>> GainWorkspace(2, 1).correct(np.zeros(2), np.eye(2), np.array([[1.0, 0.0]]),
        ...                             np.array([1.0]), np.array([[3.0]]))
        0.25
        """
        np.matmul(covariance, observation.T, out=self._pht)
        np.matmul(observation, self._pht, out=self.innovation_covariance)
        self.innovation_covariance += noise
        invert_small(self.innovation_covariance, self._inverse)
        np.matmul(self._pht, self._inverse, out=self.gain)
        np.matmul(self.gain, innovation, out=self._dx)
        state += self._dx
        np.matmul(self.gain, observation, out=self._ikh)
        np.subtract(self.identity, self._ikh, out=self._ikh)
        np.matmul(self._ikh, covariance, out=self._nn)
        np.matmul(self._nn, self._ikh.T, out=covariance)
        np.matmul(self.gain, noise, out=self._nm)
        np.matmul(self._nm, self.gain.T, out=self._nn)
        covariance += self._nn
        np.matmul(self._inverse, innovation, out=self._weighted)
        return float(np.dot(innovation, self._weighted))


class KalmanFilter:
    """Linear Kalman filter with preallocated state, covariance and work buffers.

    Args:
        transition: A (n, n).
        observation: H (m, n).
        process_noise: Q (n, n), covariance of v.
        measurement_noise: R (m, m), covariance of w.
        control: B (n, p), or None without input.
        state: x₀ (n,); zero when None (the book's x*(t₀) = 0).
        covariance: P₀ (n, n); identity when None.

    >>> kf = KalmanFilter(np.eye(1), np.eye(1), np.zeros((1, 1)), np.eye(1))
    >>> _ = kf.update([2.0]); kf.predict(); kf.state.tolist(), kf.covariance.tolist()
    ([1.0], [[0.5]])
    """

    def __init__(self, transition: ArrayLike, observation: ArrayLike, process_noise: ArrayLike,
                 measurement_noise: ArrayLike, control: ArrayLike | None = None,
                 state: ArrayLike | None = None, covariance: ArrayLike | None = None) -> None:
        self.transition = np.array(transition, dtype=float)
        self.observation = np.array(observation, dtype=float)
        self.process_noise = np.array(process_noise, dtype=float)
        self.measurement_noise = np.array(measurement_noise, dtype=float)
        self.control = None if control is None else np.array(control, dtype=float)
        n, m = self.transition.shape[0], self.observation.shape[0]
        self.state = np.zeros(n) if state is None else np.array(state, dtype=float)
        self.covariance = np.eye(n) if covariance is None else np.array(covariance, dtype=float)
        self.innovation = np.zeros(m)
        self._work = GainWorkspace(n, m)
        self._x = np.zeros(n)
        self._nn = np.zeros((n, n))

    @property
    def gain(self) -> NDArray[np.float64]:
        """K of the last update (n, m).

        >>> KalmanFilter(np.eye(2), np.eye(2)[:1], np.eye(2), np.eye(1)).gain.shape
        (2, 1)
        """
        return self._work.gain

    def predict(self, control: ArrayLike | None = None) -> None:
        """Propagate x ← A x + B u and P ← A P Aᵀ + Q in place (4.68).

        Args:
            control: u (p,), ignored without B.

        >>> kf = KalmanFilter([[1.0, 1.0], [0.0, 1.0]], [[1.0, 0.0]], np.zeros((2, 2)),
        ...                   [[1.0]], state=[0.0, 2.0])
        >>> kf.predict(); kf.state.tolist()
        [2.0, 2.0]
        """
        np.matmul(self.transition, self.state, out=self._x)
        self.state[:] = self._x
        if self.control is not None and control is not None:
            np.matmul(self.control, np.asarray(control, dtype=float), out=self._x)
            self.state += self._x
        np.matmul(self.transition, self.covariance, out=self._nn)
        np.matmul(self._nn, self.transition.T, out=self.covariance)
        self.covariance += self.process_noise

    def update(self, measurement: ArrayLike,
               measurement_noise: NDArray[np.float64] | None = None) -> float:
        """Correct with a measurement, x** = x* + K(y − H x*) (4.67), in place.

        Args:
            measurement: y (m,).
            measurement_noise: R for this measurement only; the filter's R when None.

        Returns:
            the squared Mahalanobis distance of the innovation.

        >>> kf = KalmanFilter(np.eye(1), np.eye(1), np.zeros((1, 1)), np.eye(1))
        >>> kf.update([4.0]), kf.state.tolist()
        (8.0, [2.0])
        """
        np.matmul(self.observation, self.state, out=self.innovation)
        np.subtract(measurement, self.innovation, out=self.innovation)
        noise = self.measurement_noise if measurement_noise is None else measurement_noise
        return self._work.correct(self.state, self.covariance, self.observation,
                                  self.innovation, noise)


def corridor_filter(time_step: float = 1.0, initial_variance: float = 1.0,
                    process_variance: float = 1e-5,
                    measurement_variance: float = 1.0) -> KalmanFilter:
    """The book's corridor robot: state (position, speed), position measured (4.72–4.76).

    A = [[1, Δt], [0, 1]], H = [1 0], B = 0, Q = diag(v) with v = 10⁻⁵ (4.74), R = w with
    w = 1 while the ceiling cameras see the robot (4.75) and 10 in their gap (4.76; pass it
    to `update`). x₀ = 0 as in the book.

    Args:
        time_step: Δt between measurements [s].
        initial_variance: P₀ = this·I [m², (m/s)²].
        process_variance: diagonal of Q [m², (m/s)²].
        measurement_variance: R for visible measurements [m²].

    Returns:
        the filter, ready for update-then-predict cycles.

    >>> corridor_filter().transition.tolist()
    [[1.0, 1.0], [0.0, 1.0]]
    """
    return KalmanFilter(
        transition=[[1.0, time_step], [0.0, 1.0]],
        observation=[[1.0, 0.0]],
        process_noise=np.eye(2) * process_variance,
        measurement_noise=[[measurement_variance]],
        covariance=np.eye(2) * initial_variance,
    )
