"""GPS position fixes: pseudorange solution, DOP and local planar coordinates (§4.6, L16).

Each satellite i gives √((SVᵢ − R)·(SVᵢ − R)) = Dᵢ + ΔD with the receiver clock bias ΔD
[m] common to all; four or more satellites fix R and ΔD by Gauss–Newton least squares. The
geometry's dilution of precision follows from (GᵀG)⁻¹ of the final Jacobian G.

>>> sv = np.array([[2e7, 0, 0], [0, 2e7, 0], [0, 0, 2e7], [-1.2e7, -1.2e7, 1.2e7]])
>>> receiver = np.array([1e6, 2e6, 3e6])
>>> d = np.linalg.norm(sv - receiver, axis=1) - 500.0
>>> fix = solve_pseudoranges(sv, d)
>>> np.round(fix.position, 6).tolist(), round(fix.clock_bias, 6)
([1000000.0, 2000000.0, 3000000.0], 500.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

WGS84_SEMI_MAJOR_AXIS = 6378137.0
"""a of the WGS-84 ellipsoid [m]."""
WGS84_FLATTENING = 1.0 / 298.257223563
"""f of the WGS-84 ellipsoid."""


def geodetic_to_ecef(latitude: float, longitude: float, height: float = 0.0,
                     semi_major_axis: float = WGS84_SEMI_MAJOR_AXIS,
                     flattening: float = WGS84_FLATTENING) -> NDArray[np.float64]:
    """Earth-centred, Earth-fixed coordinates of a geodetic position.

    Args:
        latitude: geodetic latitude [rad].
        longitude: longitude [rad].
        height: height above the ellipsoid [m].
        semi_major_axis: equatorial radius a [m].
        flattening: f; 0 gives a sphere of radius a.

    Returns:
        (x, y, z) [m].

    >>> geodetic_to_ecef(0.0, np.pi / 2, 0.0, 6371000.0, 0.0).round(6).tolist()
    [0.0, 6371000.0, 0.0]
    """
    e2 = flattening * (2.0 - flattening)
    sin_lat, cos_lat = math.sin(latitude), math.cos(latitude)
    normal = semi_major_axis / math.sqrt(1.0 - e2 * sin_lat * sin_lat)
    return np.array([(normal + height) * cos_lat * math.cos(longitude),
                     (normal + height) * cos_lat * math.sin(longitude),
                     (normal * (1.0 - e2) + height) * sin_lat])


def enu_rotation(latitude: float, longitude: float) -> NDArray[np.float64]:
    """Rotation taking ECEF vectors into the local east-north-up frame at a position.

    Args:
        latitude: latitude of the frame's origin [rad].
        longitude: longitude of the frame's origin [rad].

    Returns:
        (3, 3) matrix whose rows are east, north and up.

    >>> enu_rotation(0.0, 0.0).round(12) + 0.0
    array([[0., 1., 0.],
           [0., 0., 1.],
           [1., 0., 0.]])
    """
    sl, cl = math.sin(latitude), math.cos(latitude)
    so, co = math.sin(longitude), math.cos(longitude)
    return np.array([[-so, co, 0.0], [-sl * co, -sl * so, cl], [cl * co, cl * so, sl]])


class LocalTangentPlane:
    """Planar east-north coordinates around a reference point, for fusion with odometry.

    Args:
        latitude: reference latitude [rad].
        longitude: reference longitude [rad].
        height: reference height [m].
        semi_major_axis: ellipsoid a [m].
        flattening: ellipsoid f.

    >>> plane = LocalTangentPlane(np.radians(49.44), np.radians(7.77))
    >>> east, north = plane.to_plane(np.radians(49.44 + 1e-4), np.radians(7.77))
    >>> abs(round(east, 3)), round(north, 2)
    (0.0, 11.12)
    """

    def __init__(self, latitude: float, longitude: float, height: float = 0.0,
                 semi_major_axis: float = WGS84_SEMI_MAJOR_AXIS,
                 flattening: float = WGS84_FLATTENING) -> None:
        self._a = semi_major_axis
        self._f = flattening
        self.origin = geodetic_to_ecef(latitude, longitude, height, self._a, self._f)
        self.rotation = enu_rotation(latitude, longitude)

    def ecef_to_enu(self, ecef: ArrayLike) -> NDArray[np.float64]:
        """East, north, up of an ECEF point relative to the reference [m].

        The rotation is applied row by row with sums left to right (not `@`, whose BLAS
        order varies), so a C++ counterpart reproduces it bit for bit.

        Args:
            ecef: (x, y, z) [m].

        Returns:
            (east, north, up) [m].

        >>> plane = LocalTangentPlane(0.0, 0.0, 0.0, 6371000.0, 0.0)
        >>> plane.ecef_to_enu([6371001.0, 2.0, 3.0]).round(9).tolist()
        [2.0, 3.0, 1.0]
        """
        d = np.asarray(ecef, dtype=float) - self.origin
        r = self.rotation
        return np.array([r[0, 0] * d[0] + r[0, 1] * d[1] + r[0, 2] * d[2],
                         r[1, 0] * d[0] + r[1, 1] * d[1] + r[1, 2] * d[2],
                         r[2, 0] * d[0] + r[2, 1] * d[1] + r[2, 2] * d[2]])

    def to_plane(self, latitude: float, longitude: float,
                 height: float = 0.0) -> tuple[float, float]:
        """Planar (east, north) coordinates of a geodetic position [m].

        Args:
            latitude: [rad].
            longitude: [rad].
            height: [m].

        Returns:
            (east, north) [m].

        >>> LocalTangentPlane(0.0, 0.0).to_plane(0.0, 0.0)
        (0.0, 0.0)
        """
        enu = self.ecef_to_enu(geodetic_to_ecef(latitude, longitude, height, self._a, self._f))
        return float(enu[0]), float(enu[1])


@dataclass(frozen=True)
class GpsFix:
    """A pseudorange solution.

    Attributes:
        position: receiver position R, ECEF [m].
        clock_bias: ΔD, receiver clock bias as a range [m].
        iterations: Gauss–Newton iterations used.
        cofactor: (4, 4) (GᵀG)⁻¹ at the solution, ECEF position and clock [1].
    """

    position: NDArray[np.float64]
    clock_bias: float
    iterations: int
    cofactor: NDArray[np.float64]

    @property
    def gdop(self) -> float:
        """Geometric DOP, √trace((GᵀG)⁻¹).

        >>> GpsFix(np.zeros(3), 0.0, 1, np.eye(4)).gdop
        2.0
        """
        return math.sqrt(float(np.trace(self.cofactor)))

    @property
    def pdop(self) -> float:
        """Position DOP, √ of the trace of the position block.

        >>> GpsFix(np.zeros(3), 0.0, 1, np.eye(4) * 4.0).pdop
        3.4641016151377544
        """
        return math.sqrt(float(np.trace(self.cofactor[:3, :3])))

    def local_dops(self, rotation: NDArray[np.float64]) -> tuple[float, float]:
        """Horizontal and vertical DOP in a local east-north-up frame.

        Args:
            rotation: ECEF → ENU rotation, e.g. `enu_rotation(lat, lon)`.

        Returns:
            (HDOP, VDOP).

        >>> GpsFix(np.zeros(3), 0.0, 1, np.eye(4)).local_dops(np.eye(3))
        (1.4142135623730951, 1.0)
        """
        local = rotation @ self.cofactor[:3, :3] @ rotation.T
        return math.sqrt(local[0, 0] + local[1, 1]), math.sqrt(local[2, 2])

    def planar_covariance(self, rotation: NDArray[np.float64],
                          range_sigma: float) -> NDArray[np.float64]:
        """East-north covariance σ²·[(GᵀG)⁻¹]_EN of the fix, for a filter update [m²].

        Args:
            rotation: ECEF → ENU rotation.
            range_sigma: σ, the user-equivalent range error [m].

        Returns:
            (2, 2) covariance [m²].

        >>> GpsFix(np.zeros(3), 0.0, 1, np.eye(4)).planar_covariance(np.eye(3), 5.0)
        array([[25.,  0.],
               [ 0., 25.]])
        """
        local = rotation @ self.cofactor[:3, :3] @ rotation.T
        return range_sigma * range_sigma * local[:2, :2]


def solve_pseudoranges(satellites: ArrayLike, pseudoranges: ArrayLike,
                       initial: ArrayLike | None = None, max_iterations: int = 20,
                       tolerance: float = 1e-4) -> GpsFix:
    """Receiver position and clock bias from four or more pseudoranges (Gauss–Newton).

    Residual fᵢ = ρᵢ(R) − (Dᵢ + ΔD); Jacobian rows [−(SVᵢ − R)ᵀ/ρᵢ, −1]; with more than
    four satellites each step is the least-squares solution.

    Args:
        satellites: (n, 3) satellite positions SVᵢ, ECEF, n ≥ 4 [m].
        pseudoranges: (n,) measured ranges Dᵢ [m].
        initial: (4,) start (R, ΔD); the Earth's centre and no bias when None [m].
        max_iterations: iteration limit.
        tolerance: stop when the step is shorter than this [m].

    Returns:
        the fix with its DOP cofactor matrix.

    Raises:
        ValueError: with fewer than four satellites.

    >>> sv = np.array([[2e7, 0, 0], [0, 2e7, 0], [0, 0, 2e7], [1.2e7, 1.2e7, 1.2e7]])
    >>> fix = solve_pseudoranges(sv, np.linalg.norm(sv, axis=1) + 10.0)
    >>> bool(np.abs(fix.position).max() < 1e-6), round(fix.clock_bias, 6)
    (True, -10.0)
    """
    sv = np.asarray(satellites, dtype=float)
    measured = np.asarray(pseudoranges, dtype=float)
    if len(sv) < 4:
        raise ValueError("a fix needs at least four satellites")
    state = np.zeros(4) if initial is None else np.array(initial, dtype=float)
    jacobian = np.empty((len(sv), 4))
    jacobian[:, 3] = -1.0
    iterations = 0
    while iterations < max_iterations:
        iterations += 1
        offset = sv - state[:3]
        ranges = np.linalg.norm(offset, axis=1)
        residual = ranges - (measured + state[3])
        jacobian[:, :3] = -offset / ranges[:, None]
        step, *_ = np.linalg.lstsq(jacobian, -residual, rcond=None)
        state += step
        if np.linalg.norm(step) < tolerance:
            break
    offset = sv - state[:3]
    jacobian[:, :3] = -offset / np.linalg.norm(offset, axis=1)[:, None]
    cofactor = np.asarray(np.linalg.inv(jacobian.T @ jacobian), dtype=np.float64)
    return GpsFix(state[:3].copy(), float(state[3]), iterations, cofactor)


def weighted_fix(positions: ArrayLike, dops: ArrayLike,
                 range_sigma: float) -> tuple[NDArray[np.float64], float]:
    """Combine planar fixes, each weighted by 1/(σ·DOP)², into one with its variance.

    Args:
        positions: (k, 2) planar fixes [m].
        dops: (k,) their HDOPs.
        range_sigma: σ, the user-equivalent range error [m].

    Returns:
        (combined position (2,) [m], its variance per axis [m²]).

    >>> weighted_fix([[0.0, 0.0], [3.0, 0.0]], [1.0, 2.0], 1.0)
    (array([0.6, 0. ]), 0.8)
    """
    points = np.asarray(positions, dtype=float)
    weights = 1.0 / (range_sigma * np.asarray(dops, dtype=float)) ** 2
    total = float(weights.sum())
    return weights @ points / total, 1.0 / total
