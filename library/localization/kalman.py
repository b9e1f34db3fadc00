"""The linear Kalman filter and the book's corridor example (§4.7, eqs. 4.63–4.76, L17).

System x_{k+1} = A x_k + B u_k + v_k and measurement y_k = H x_k + w_k with white Gaussian
noises of covariances Q and R. Prediction P⁻ = A P Aᵀ + Q; correction with the gain
K = P⁻Hᵀ(HP⁻Hᵀ + R)⁻¹, which minimises trace(P) (the book writes trace(K) in 4.69).
The covariance update uses the Joseph form (I − KH)P⁻(I − KH)ᵀ + KRKᵀ, equal to
(I − KH)P⁻ for the optimal gain but symmetric and positive under rounding.

All matrices are preallocated; `predict` and `update` work in place. The products are
explicit loops that sum left to right (`multiply`, `multiply_transposed`,
`multiply_vector`), the same operations in the same order as the C++ header
`ib2c/skills/kalman.hpp`, so both agree to the last bits; numpy's matmul may call BLAS,
whose order and fused multiply-adds differ.

>>> kf = corridor_filter()
>>> _ = kf.update([0.5])           # the book's first corridor measurement
>>> kf.state.tolist(), kf.gain[:, 0].tolist()
([0.25, 0.0], [0.5, 0.0])
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray


def multiply(a: NDArray[np.float64], b: NDArray[np.float64],
             out: NDArray[np.float64]) -> NDArray[np.float64]:
    """The matrix product a·b into `out`, every element summed left to right from 0.

    Args:
        a: (r, k) matrix.
        b: (k, c) matrix.
        out: (r, c) array receiving the product; must not share memory with a or b.

    Returns:
        `out`.

    >>> multiply(np.array([[1.0, 2.0]]), np.array([[3.0], [4.0]]), np.empty((1, 1)))
    array([[11.]])
    """
    left, right = a.tolist(), b.tolist()  # Python floats: the same IEEE products, faster
    inner, columns = b.shape
    for i, row in enumerate(left):
        for j in range(columns):
            total = 0.0
            for k in range(inner):
                total += row[k] * right[k][j]
            out[i, j] = total
    return out


def multiply_transposed(a: NDArray[np.float64], b: NDArray[np.float64],
                        out: NDArray[np.float64]) -> NDArray[np.float64]:
    """The product a·bᵀ into `out`, every element summed left to right from 0.

    Args:
        a: (r, k) matrix.
        b: (c, k) matrix.
        out: (r, c) array receiving the product; must not share memory with a or b.

    Returns:
        `out`.

    >>> multiply_transposed(np.array([[1.0, 2.0]]), np.array([[3.0, 4.0]]), np.empty((1, 1)))
    array([[11.]])
    """
    left, right = a.tolist(), b.tolist()
    inner = a.shape[1]
    for i, row in enumerate(left):
        for j, other in enumerate(right):
            total = 0.0
            for k in range(inner):
                total += row[k] * other[k]
            out[i, j] = total
    return out


def multiply_vector(a: NDArray[np.float64], x: NDArray[np.float64],
                    out: NDArray[np.float64]) -> NDArray[np.float64]:
    """The product a·x of a matrix and a vector into `out`, summed left to right from 0.

    Args:
        a: (r, k) matrix.
        x: (k,) vector.
        out: (r,) array receiving the product; must not share memory with a or x.

    Returns:
        `out`.

    >>> multiply_vector(np.array([[1.0, 2.0], [0.0, 1.0]]), np.array([3.0, 4.0]), np.empty(2))
    array([11.,  4.])
    """
    left, vector = a.tolist(), x.tolist()
    inner = a.shape[1]
    for i, row in enumerate(left):
        total = 0.0
        for k in range(inner):
            total += row[k] * vector[k]
        out[i] = total
    return out


def invert_into(matrix: NDArray[np.float64], out: NDArray[np.float64],
                scratch: NDArray[np.float64]) -> bool:
    """Invert a small square matrix into `out` without allocating; tell whether it could.

    Sizes 1 and 2 in closed form (1/a; the adjugate over the determinant), larger sizes by
    Gauss–Jordan elimination with partial pivoting on a copy held in `scratch`, as the C++
    header does.

    Args:
        matrix: (m, m) matrix, left unchanged.
        out: (m, m) array receiving the inverse.
        scratch: (m, m) work array (unused for m ≤ 2).

    Returns:
        False for a singular (zero pivot or determinant) matrix; `out` is then undefined.

    >>> out = np.empty((3, 3))
    >>> invert_into(np.diag([2.0, 4.0, 8.0]), out, np.empty((3, 3))), np.diag(out).tolist()
    (True, [0.5, 0.25, 0.125])
    >>> invert_into(np.zeros((1, 1)), np.empty((1, 1)), np.empty((1, 1)))
    False
    """
    size = matrix.shape[0]
    if size == 1:
        if matrix[0, 0] == 0.0:
            return False
        out[0, 0] = 1.0 / matrix[0, 0]
        return True
    if size == 2:
        a, b, c, d = matrix[0, 0], matrix[0, 1], matrix[1, 0], matrix[1, 1]
        det = a * d - b * c
        if det == 0.0:
            return False
        out[0, 0] = d / det
        out[0, 1] = -b / det
        out[1, 0] = -c / det
        out[1, 1] = a / det
        return True
    work = scratch
    for i in range(size):
        for j in range(size):
            work[i, j] = matrix[i, j]
            out[i, j] = 1.0 if i == j else 0.0
    for column in range(size):
        pivot = column
        for row in range(column + 1, size):
            if abs(work[row, column]) > abs(work[pivot, column]):
                pivot = row
        if work[pivot, column] == 0.0:
            return False
        if pivot != column:
            for j in range(size):
                work[pivot, j], work[column, j] = work[column, j], work[pivot, j]
                out[pivot, j], out[column, j] = out[column, j], out[pivot, j]
        scale = 1.0 / work[column, column]
        for j in range(size):
            work[column, j] *= scale
            out[column, j] *= scale
        for row in range(size):
            if row == column:
                continue
            factor = work[row, column]
            for j in range(size):
                work[row, j] -= factor * work[column, j]
                out[row, j] -= factor * out[column, j]
    return True


def invert_small(matrix: NDArray[np.float64], out: NDArray[np.float64]) -> NDArray[np.float64]:
    """Invert a small square matrix into `out` (closed form for sizes 1 and 2).

    Args:
        matrix: (m, m) invertible matrix.
        out: (m, m) array receiving the inverse; NaN everywhere for a singular matrix.

    Returns:
        `out`.

    >>> invert_small(np.array([[2.0, 1.0], [1.0, 1.0]]), np.empty((2, 2)))
    array([[ 1., -1.],
           [-1.,  2.]])
    """
    if not invert_into(matrix, out, np.empty_like(matrix)):
        out[...] = math.nan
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
        self._scratch = np.zeros((m, m))
        self._pht = np.zeros((n, m))
        self._nm = np.zeros((n, m))
        self._nn = np.zeros((n, n))
        self._ikh = np.zeros((n, n))
        self._dx = np.zeros(n)
        self._weighted = np.zeros(m)

    def correct(self, state: NDArray[np.float64], covariance: NDArray[np.float64],
                observation: NDArray[np.float64], innovation: NDArray[np.float64],
                noise: NDArray[np.float64], gate: float = math.inf,
                considered: int | None = None) -> float:
        """Apply x += K·ν and the Joseph covariance update in place, unless gated out.

        The squared Mahalanobis distance d² = νᵀS⁻¹ν (S = HPHᵀ + R) is computed first; the
        correction is applied only when d² ≤ `gate`, so an outlier (d² above a χ² quantile
        of m degrees of freedom) leaves x and P unchanged. A singular S gives NaN and no
        correction; `gain` then keeps the last applied gain.

        A considered state (the Schmidt–Kalman filter) has its row of K set to zero before
        the updates: the state is not corrected, yet its covariance with the corrected
        states is kept right. The Joseph form holds for any gain, so it stays the update;
        for a measurement that does not observe the considered state (its column of H zero)
        its variance keeps its bits, since its rows of I − KH are those of I.

        Args:
            state: x (n,), updated in place.
            covariance: P (n, n), updated in place.
            observation: H (m, n), the (linearised) measurement matrix.
            innovation: ν = y − h(x) (m,).
            noise: R (m, m).
            gate: largest d² accepted; inf accepts every finite distance.
            considered: index of a considered state, whose gain row is zero; None: none.

        Returns:
            d², also when the correction was rejected (NaN for a singular S).

        >>> GainWorkspace(2, 1).correct(np.zeros(2), np.eye(2), np.array([[1.0, 0.0]]),
        ...                             np.array([1.0]), np.array([[3.0]]))
        0.25
        >>> x = np.zeros(1)
        >>> GainWorkspace(1, 1).correct(x, np.eye(1), np.eye(1), np.array([5.0]),
        ...                             np.eye(1), gate=9.0), x.tolist()
        (12.5, [0.0])
        """
        s = self.innovation_covariance
        multiply_transposed(covariance, observation, self._pht)
        multiply(observation, self._pht, s)
        s += noise
        if not invert_into(s, self._inverse, self._scratch):
            return math.nan
        multiply_vector(self._inverse, innovation, self._weighted)
        distance = 0.0
        for i in range(innovation.shape[0]):
            distance += innovation[i] * self._weighted[i]
        distance = float(distance)
        if not distance <= gate:
            return distance
        multiply(self._pht, self._inverse, self.gain)
        if considered is not None:
            self.gain[considered] = 0.0
        multiply_vector(self.gain, innovation, self._dx)
        state += self._dx
        multiply(self.gain, observation, self._ikh)
        np.subtract(self.identity, self._ikh, out=self._ikh)
        multiply(self._ikh, covariance, self._nn)
        multiply_transposed(self._nn, self._ikh, covariance)
        multiply(self.gain, noise, self._nm)
        multiply_transposed(self._nm, self.gain, self._nn)
        covariance += self._nn
        return distance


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
        self._bu = np.zeros(n)
        self._nn = np.zeros((n, n))

    @property
    def gain(self) -> NDArray[np.float64]:
        """K of the last applied update (n, m).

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
        multiply_vector(self.transition, self.state, self._x)
        if self.control is not None and control is not None:
            multiply_vector(self.control, np.asarray(control, dtype=float), self._bu)
            np.add(self._x, self._bu, out=self.state)
        else:
            self.state[:] = self._x
        multiply(self.transition, self.covariance, self._nn)
        multiply_transposed(self._nn, self.transition, self.covariance)
        self.covariance += self.process_noise

    def update(self, measurement: ArrayLike,
               measurement_noise: NDArray[np.float64] | None = None,
               gate: float = math.inf) -> float:
        """Correct with a measurement, x** = x* + K(y − H x*) (4.67), in place.

        Args:
            measurement: y (m,).
            measurement_noise: R for this measurement only; the filter's R when None.
            gate: largest squared Mahalanobis distance accepted (a χ² quantile of m degrees
                of freedom); a farther measurement leaves the filter unchanged.

        Returns:
            the squared Mahalanobis distance of the innovation.

        >>> kf = KalmanFilter(np.eye(1), np.eye(1), np.zeros((1, 1)), np.eye(1))
        >>> kf.update([4.0]), kf.state.tolist()
        (8.0, [2.0])
        """
        multiply_vector(self.observation, self.state, self.innovation)
        np.subtract(measurement, self.innovation, out=self.innovation)
        noise = self.measurement_noise if measurement_noise is None else measurement_noise
        return self._work.correct(self.state, self.covariance, self.observation,
                                  self.innovation, noise, gate)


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
