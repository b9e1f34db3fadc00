"""IMU calibration: the linear model x = K·(a + x̃) fitted in closed form (§4.2.2).

x̃ is the raw triad reading, K a 3×3 scale and cross-axis matrix, a an offset vector: 12
unknowns per triad. The book fits them by random-perturbation hill climbing; writing
x = [K | K·a]·[x̃; 1] turns the fit into linear least squares, solved exactly here. Gyro
offsets depend on temperature and are interpolated linearly between calibration points.
"""

from __future__ import annotations

import numpy as np


def fit_linear_calibration(measured: np.ndarray,
                           reference: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares K and a of x = K·(a + x̃) from paired readings.

    Args:
        measured: raw readings x̃, shape (n, 3), n ≥ 4 in general position [sensor unit].
        reference: true values x, shape (n, 3) [physical unit].

    Returns:
        (K, a): the 3×3 matrix [physical unit/sensor unit] and the offset [sensor unit].

    >>> raw = np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]) - 0.5
    >>> k, a = fit_linear_calibration(raw, 2.0 * (raw + 0.5))
    >>> (k.round(12) + 0.0).tolist()[0], (a.round(12) + 0.0).tolist()  # + 0.0: no signed zeros
    ([2.0, 0.0, 0.0], [0.5, 0.5, 0.5])
    """
    measured = np.asarray(measured, dtype=float)
    design = np.hstack([measured, np.ones((measured.shape[0], 1))])
    solution, *_ = np.linalg.lstsq(design, np.asarray(reference, dtype=float), rcond=None)
    scale = solution[:3].T
    offset = np.linalg.solve(scale, solution[3])
    return scale, offset


def apply_linear_calibration(measured: np.ndarray, scale: np.ndarray,
                             offset: np.ndarray) -> np.ndarray:
    """Calibrated values x = K·(a + x̃) (eq. 4.31), for one reading or rows of readings.

    Args:
        measured: x̃, shape (3,) or (n, 3) [sensor unit].
        scale: K [physical unit/sensor unit].
        offset: a [sensor unit].

    Returns:
        x of the same shape [physical unit].

    >>> apply_linear_calibration(np.array([1.0, 2.0, 3.0]), 2.0 * np.eye(3), np.ones(3)).tolist()
    [4.0, 6.0, 8.0]
    """
    return (np.asarray(measured, dtype=float) + offset) @ np.asarray(scale).T


def fit_error_polynomial(true_values: np.ndarray, measured: np.ndarray,
                         degree: int) -> np.ndarray:
    """Coefficients e_n of the polynomial error model x̃ = Σ e_n·xⁿ (eq. 4.30) for one axis.

    Args:
        true_values: x [physical unit].
        measured: x̃ [sensor unit].
        degree: highest power n.

    Returns:
        e_0 … e_degree, lowest power first.

    >>> x = np.linspace(-1.0, 1.0, 5)
    >>> fit_error_polynomial(x, 0.1 + 1.02 * x + 0.03 * x**2, 2).round(12).tolist()
    [0.1, 1.02, 0.03]
    """
    vandermonde = np.vander(np.asarray(true_values, dtype=float), degree + 1, increasing=True)
    coefficients, *_ = np.linalg.lstsq(vandermonde, np.asarray(measured, dtype=float),
                                       rcond=None)
    return coefficients


def offset_at_temperature(temperature: float, temperatures: np.ndarray,
                          offsets: np.ndarray) -> np.ndarray:
    """Offsets linearly interpolated between calibration temperatures (clamped at the ends).

    Args:
        temperature: current sensor temperature [°C].
        temperatures: calibration temperatures, increasing, shape (m,) [°C].
        offsets: offsets measured there, shape (m, axes) [sensor unit].

    Returns:
        Interpolated offset per axis [sensor unit].

    >>> offset_at_temperature(15.0, np.array([10.0, 20.0]), np.array([[0.0, 1.0], [1.0, 3.0]]))
    array([0.5, 2. ])
    """
    offsets = np.asarray(offsets, dtype=float)
    return np.array([np.interp(temperature, temperatures, offsets[:, i])
                     for i in range(offsets.shape[1])])
