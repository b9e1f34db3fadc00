"""FastSLAM 1.0 for a range–bearing sensor, vectorised over the particles (book §6.3.2–6.3.5).

Every particle carries a pose guess s = (x, y, θ) and one 2-D EKF (μ_k, Σ_k) per landmark
(catalogue B6): arrays `poses` (P, 3), `means` (P, L, 2), `covariances` (P, L, 2, 2), `seen`
(P, L) and `log_weights` (P,). One step of the filter is

1. `predict`: sample a pose from the velocity motion model for every particle, the commanded
   speed and turn rate disturbed by counter-based normal noise (`counter_noise`), so C++
   reproduces the same particles;
2. `observe` (known association) or `observe_unknown` for every observation z = (r, b):
   a landmark seen for the first time is initialised (6.46–6.47) and leaves the weight as it
   is; a known one is corrected by its EKF (6.48–6.52) and multiplies the weight by the
   likelihood of z (6.53);
3. `estimate` and `effective_particles` on the normalised weights;
4. `resample_low_variance` when N_eff = 1/Σw² < P/2, or `resample_book`, the rule of the
   book's example (keep particles of at least ¾ of the mean weight).

Corrected forms (catalogue ERRATA): the range row of the Jacobian is d/|d|, not d/|d|² (6.50,
6.51), and the weight uses the inverse S⁻¹ of the innovation covariance (6.53). Σ is kept
symmetric by averaging its off-diagonal terms after every correction, against rounding drift.
Weights are kept as logarithms, so a long run of unlikely observations cannot underflow.

Unknown association chooses, per particle, the seen landmark of largest likelihood; when that
likelihood is below `new_landmark_likelihood` p₀ (or the particle has seen none) the
observation starts a new landmark in the particle's first free slot and the weight is
multiplied by p₀, the usual FastSLAM rule [MTKW02]; with every slot taken it is ignored.

The book's first sighting (Table 6.2, z₁ = (29.34 m, 0.38 rad)) from its first particle, whose
heading is printed rounded to 0.01 rad, which moves μ by up to 0.15 m at 29 m (the book: μ =
(28.93, 23.03), Σ as here):

>>> slam = FastSlam(particles=1, landmarks=1, range_sigma=0.1, bearing_sigma=math.pi / 180)
>>> slam.poses[0] = (7.54, 2.94, 0.37)
>>> slam.observe(29.34, 0.38, 0)
>>> slam.means[0, 0].round(2).tolist(), slam.covariances[0, 0].round(2).tolist()
([29.01, 22.94], [[0.13, -0.13], [-0.13, 0.15]])
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ib2c.library.slam.counter_noise import counter_normals, counter_uniform

TWO_PI = 2.0 * math.pi
LOG_TWO_PI = math.log(TWO_PI)
STRAIGHT_TURN_RATE = 1e-9
"""Below this |ω| [rad/s] a motion is integrated as a straight line."""
RESAMPLING_DRAW = 2
"""The counter k of the one uniform draw of low-variance resampling (particle 0); k = 0, 1 give
the normal pair of the motion."""
SURVIVOR_FRACTION = 0.75
"""The book's example keeps particles of at least this fraction of the mean weight [1]."""


def wrap_angle(angles: NDArray[np.float64], out: NDArray[np.float64],
               work: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angles wrapped into (−π, π] by a ceiling, the same operations as the C++ code.

    Args:
        angles: angles [rad].
        out: where to write (may be `angles`).
        work: scratch of the same shape.

    Returns:
        `out`, a − 2π·⌈(a − π)/2π⌉ [rad].

    >>> a = np.array([math.pi, -math.pi, 4.0]); w = np.empty(3)
    >>> wrap_angle(a, a, w).round(6).tolist()
    [3.141593, 3.141593, -2.283185]
    """
    np.subtract(angles, math.pi, out=work)
    np.divide(work, TWO_PI, out=work)
    np.ceil(work, out=work)
    np.multiply(work, TWO_PI, out=work)
    np.subtract(angles, work, out=out)
    return out


class _Work:
    """Scratch arrays of one shape for the landmark EKFs, allocated once.

    A batch of observations (`FastSlam.observe_many`) adds the gathered landmarks `means`,
    `covariances` and `seen` with views `mx`, `my`, `a`, `b`, `c` into them, and the
    across-beam variances; otherwise those are empty.
    """

    def __init__(self, shape: tuple[int, ...], batch: bool = False) -> None:
        self.d1 = np.zeros(shape)
        self.d2 = np.zeros(shape)
        self.q = np.zeros(shape)
        self.dist = np.zeros(shape)
        self.h11 = np.zeros(shape)
        self.h12 = np.zeros(shape)
        self.h21 = np.zeros(shape)
        self.h22 = np.zeros(shape)
        self.t11 = np.zeros(shape)
        self.t12 = np.zeros(shape)
        self.t21 = np.zeros(shape)
        self.t22 = np.zeros(shape)
        self.s11 = np.zeros(shape)
        self.s12 = np.zeros(shape)
        self.s22 = np.zeros(shape)
        self.det = np.zeros(shape)
        self.e1 = np.zeros(shape)
        self.e2 = np.zeros(shape)
        self.maha = np.zeros(shape)
        self.log_likelihood = np.zeros(shape)
        self.k11 = np.zeros(shape)
        self.k12 = np.zeros(shape)
        self.k21 = np.zeros(shape)
        self.k22 = np.zeros(shape)
        self.new_x = np.zeros(shape)
        self.new_y = np.zeros(shape)
        self.new_a = np.zeros(shape)
        self.new_b = np.zeros(shape)
        self.new_c = np.zeros(shape)
        self.tmp = np.zeros(shape)
        self.mask = np.zeros(shape, dtype=bool)
        extent = shape if batch else (0,) * len(shape)
        self.means = np.zeros((*extent, 2))
        self.covariances = np.zeros((*extent, 2, 2))
        self.seen = np.zeros(extent, dtype=bool)
        self.mx, self.my = self.means[..., 0], self.means[..., 1]
        self.a, self.b = self.covariances[..., 0, 0], self.covariances[..., 0, 1]
        self.c = self.covariances[..., 1, 1]
        self.across = np.zeros(extent[-1:] if batch else (0,))
        self.negative_across = np.zeros_like(self.across)


class FastSlam:
    """The particle set of FastSLAM 1.0 with preallocated work arrays.

    Args:
        particles: M, the number of particles.
        landmarks: the landmark slots of every particle.
        range_sigma: σ₁, the range noise [m].
        bearing_sigma: σ₂, the bearing noise [rad].
        speed_sigma: standard deviation of the speed in the motion model [m/s].
        turn_rate_sigma: standard deviation of the turn rate in the motion model [rad/s].
        seed: the seed of the counter-based noise.
        new_landmark_likelihood: p₀, the likelihood below which an observation starts a
            new landmark under unknown association [1/(m·rad)].

    The per-step methods work in preallocated arrays; only resampling allocates its index
    arrays (numpy's `searchsorted` and `argsort` take no `out`).

    Attributes:
        step: the step counter of the noise, advanced by `predict`.
        log_likelihood: per particle, the change of the log weight by the last `observe*`
            call: ln of the likelihood (6.53), summed over a batch, 0 for a first sighting
            under known association.
    """

    def __init__(self, particles: int, landmarks: int, range_sigma: float = 0.1,
                 bearing_sigma: float = math.pi / 180.0, speed_sigma: float = 0.05,
                 turn_rate_sigma: float = 0.05, seed: int = 0,
                 new_landmark_likelihood: float = 1e-3) -> None:
        if particles < 1 or landmarks < 1:
            raise ValueError("FastSLAM needs at least one particle and one landmark slot")
        self.range_sigma = range_sigma
        self.bearing_sigma = bearing_sigma
        self.speed_sigma = speed_sigma
        self.turn_rate_sigma = turn_rate_sigma
        self.seed = seed
        self.new_landmark_likelihood = new_landmark_likelihood
        count, slots = particles, landmarks
        self.poses = np.zeros((count, 3))
        self.means = np.zeros((count, slots, 2))
        self.covariances = np.zeros((count, slots, 2, 2))
        self.seen = np.zeros((count, slots), dtype=bool)
        self.log_weights = np.zeros(count)
        self.log_likelihood = np.zeros(count)
        self._batches: dict[int, _Work] = {}
        self.step = 0
        self._spares = (np.zeros_like(self.poses), np.zeros_like(self.means),
                        np.zeros_like(self.covariances), np.zeros_like(self.seen))
        self._indices = np.arange(count, dtype=np.uint64)
        self._slots = np.arange(slots)
        self._one = _Work((count,))
        self._all = _Work((count, slots))
        self._weights = np.zeros(count)
        self._float = [np.zeros(count) for _ in range(6)]
        self._uint = [np.zeros((2, count), dtype=np.uint64) for _ in range(2)]
        self._pair = np.zeros((2, count))
        self._flag = np.zeros(count, dtype=bool)
        self._best = np.zeros(count, dtype=np.intp)
        self._free = np.zeros(count, dtype=np.intp)
        self._cumulative = np.zeros(count)
        self._resampled = np.zeros(count, dtype=np.intp)
        self._positions = np.arange(count, dtype=np.float64)

    @property
    def particles(self) -> int:
        """M, the number of particles."""
        return int(self.poses.shape[0])

    @property
    def landmarks(self) -> int:
        """The landmark slots of every particle."""
        return int(self.means.shape[1])

    def reset(self, x: float = 0.0, y: float = 0.0, theta: float = 0.0) -> None:
        """Put every particle at (x [m], y [m], theta [rad]) without landmarks, equal weights."""
        self.poses[:, 0] = x
        self.poses[:, 1] = y
        self.poses[:, 2] = theta
        self.means.fill(0.0)
        self.covariances.fill(0.0)
        self.seen.fill(False)
        self.log_weights.fill(0.0)
        self.log_likelihood.fill(0.0)
        self.step = 0

    # --- motion --------------------------------------------------------------------------
    def predict(self, v: float, omega: float, dt: float) -> None:
        """Sample every particle's next pose from the velocity motion model.

        The speed and turn rate are v + σ_v·n and ω + σ_ω·n' with the counter-based normal
        pair j = 0 of (seed, step, particle); the pose moves along the arc of radius
        v/ω (a straight line when |ω| < 1e-9 rad/s) and θ is wrapped into (−π, π]. The step
        counter advances.

        Args:
            v: commanded speed [m/s].
            omega: commanded turn rate [rad/s].
            dt: duration of the motion [s].
        """
        old_sin, old_cos, ratio, new_angle, step_x, step_y = self._float
        x, y, theta = self.poses[:, 0], self.poses[:, 1], self.poses[:, 2]
        counter_normals(self.seed, self.step, self._indices, 0, self._pair, step_x,
                        *self._uint)
        speed, turn = self._pair
        np.multiply(speed, self.speed_sigma, out=speed)
        np.add(speed, v, out=speed)
        np.multiply(turn, self.turn_rate_sigma, out=turn)
        np.add(turn, omega, out=turn)
        straight = self._flag
        np.abs(turn, out=step_x)
        np.less_equal(step_x, STRAIGHT_TURN_RATE, out=straight)
        np.copyto(ratio, turn)
        np.copyto(ratio, 1.0, where=straight)
        np.divide(speed, ratio, out=ratio)
        np.multiply(turn, dt, out=new_angle)
        np.add(new_angle, theta, out=new_angle)
        # arc: Δx = v/ω (sin(θ + ω dt) − sin θ), Δy = v/ω (cos θ − cos(θ + ω dt))
        np.sin(theta, out=old_sin)
        np.cos(theta, out=old_cos)
        np.sin(new_angle, out=step_x)
        np.subtract(step_x, old_sin, out=step_x)
        np.multiply(step_x, ratio, out=step_x)
        np.cos(new_angle, out=step_y)
        np.subtract(old_cos, step_y, out=step_y)
        np.multiply(step_y, ratio, out=step_y)
        # straight line: Δ = v dt (cos θ, sin θ)
        np.multiply(speed, dt, out=speed)
        np.multiply(old_cos, speed, out=old_cos)
        np.copyto(step_x, old_cos, where=straight)
        np.multiply(old_sin, speed, out=old_sin)
        np.copyto(step_y, old_sin, where=straight)
        np.add(x, step_x, out=x)
        np.add(y, step_y, out=y)
        wrap_angle(new_angle, theta, turn)
        self.step += 1

    # --- landmark EKFs -------------------------------------------------------------------
    def _innovation(self, w: _Work, pose: tuple, mean: tuple, cov: tuple,
                    distance: float | NDArray, bearing: float | NDArray) -> None:
        """Fill w with the geometry, S, the innovation and log-likelihood of z (6.48–6.53)."""
        x, y, theta = pose
        mx, my = mean
        a, b, c = cov
        np.subtract(mx, x, out=w.d1)
        np.subtract(my, y, out=w.d2)
        np.multiply(w.d1, w.d1, out=w.q)
        np.multiply(w.d2, w.d2, out=w.tmp)
        np.add(w.q, w.tmp, out=w.q)
        np.sqrt(w.q, out=w.dist)
        # corrected Jacobian (erratum 6.50–6.51): range row d/|d|, bearing row (−d2, d1)/|d|²
        np.divide(w.d1, w.dist, out=w.h11)
        np.divide(w.d2, w.dist, out=w.h12)
        np.divide(w.d2, w.q, out=w.h21)
        np.negative(w.h21, out=w.h21)
        np.divide(w.d1, w.q, out=w.h22)
        # HΣ, then S = HΣHᵀ + R (6.52); Σ symmetric [[a, b], [b, c]]
        self._row(w.t11, w.h11, a, w.h12, b, w.tmp)
        self._row(w.t12, w.h11, b, w.h12, c, w.tmp)
        self._row(w.t21, w.h21, a, w.h22, b, w.tmp)
        self._row(w.t22, w.h21, b, w.h22, c, w.tmp)
        self._row(w.s11, w.t11, w.h11, w.t12, w.h12, w.tmp)
        np.add(w.s11, self.range_sigma * self.range_sigma, out=w.s11)
        self._row(w.s12, w.t11, w.h21, w.t12, w.h22, w.tmp)
        self._row(w.s22, w.t21, w.h21, w.t22, w.h22, w.tmp)
        np.add(w.s22, self.bearing_sigma * self.bearing_sigma, out=w.s22)
        np.multiply(w.s11, w.s22, out=w.det)
        np.multiply(w.s12, w.s12, out=w.tmp)
        np.subtract(w.det, w.tmp, out=w.det)
        # ε = z − ẑ (6.49), bearing wrapped
        np.subtract(distance, w.dist, out=w.e1)
        np.arctan2(w.d2, w.d1, out=w.e2)
        np.subtract(w.e2, theta, out=w.e2)
        np.subtract(bearing, w.e2, out=w.e2)
        wrap_angle(w.e2, w.e2, w.tmp)
        # εᵀS⁻¹ε with the inverse (erratum 6.53) = (e1² s22 − 2 e1 e2 s12 + e2² s11)/det
        np.multiply(w.e1, w.e1, out=w.maha)
        np.multiply(w.maha, w.s22, out=w.maha)
        np.multiply(w.e1, w.e2, out=w.tmp)
        np.multiply(w.tmp, w.s12, out=w.tmp)
        np.multiply(w.tmp, 2.0, out=w.tmp)
        np.subtract(w.maha, w.tmp, out=w.maha)
        np.multiply(w.e2, w.e2, out=w.tmp)
        np.multiply(w.tmp, w.s11, out=w.tmp)
        np.add(w.maha, w.tmp, out=w.maha)
        np.divide(w.maha, w.det, out=w.maha)
        # ln w = −½ εᵀS⁻¹ε − ln 2π − ½ ln det S
        np.log(w.det, out=w.log_likelihood)
        np.add(w.log_likelihood, w.maha, out=w.log_likelihood)
        np.multiply(w.log_likelihood, -0.5, out=w.log_likelihood)
        np.subtract(w.log_likelihood, LOG_TWO_PI, out=w.log_likelihood)

    @staticmethod
    def _row(out: NDArray, p: NDArray, q: NDArray, r: NDArray, s: NDArray, tmp: NDArray,
             first: float | NDArray | None = None,
             second: float | NDArray | None = None) -> None:
        """Write first·p·q + second·r·s into `out` element by element (None: a factor 1)."""
        np.multiply(p, q, out=out)
        if first is not None:
            np.multiply(out, first, out=out)
        np.multiply(r, s, out=tmp)
        if second is not None:
            np.multiply(tmp, second, out=tmp)
        np.add(out, tmp, out=out)

    def _correct(self, w: _Work, mean: tuple, cov: tuple) -> None:
        """Fill w.new_* with the EKF update μ + Kε, Σ − K(HΣ), K = ΣHᵀS⁻¹."""
        mx, my = mean
        a, b, c = cov
        # K = (HΣ)ᵀ S⁻¹ with S⁻¹ = [[s22, −s12], [−s12, s11]]/det
        for out, first, second in ((w.k11, w.t11, w.t21), (w.k21, w.t12, w.t22)):
            np.multiply(first, w.s22, out=out)
            np.multiply(second, w.s12, out=w.tmp)
            np.subtract(out, w.tmp, out=out)
            np.divide(out, w.det, out=out)
        for out, first, second in ((w.k12, w.t11, w.t21), (w.k22, w.t12, w.t22)):
            np.multiply(second, w.s11, out=out)
            np.multiply(first, w.s12, out=w.tmp)
            np.subtract(out, w.tmp, out=out)
            np.divide(out, w.det, out=out)
        self._row(w.new_x, w.k11, w.e1, w.k12, w.e2, w.tmp)
        np.add(w.new_x, mx, out=w.new_x)
        self._row(w.new_y, w.k21, w.e1, w.k22, w.e2, w.tmp)
        np.add(w.new_y, my, out=w.new_y)
        self._row(w.new_a, w.k11, w.t11, w.k12, w.t21, w.tmp)
        np.subtract(a, w.new_a, out=w.new_a)
        self._row(w.new_c, w.k21, w.t12, w.k22, w.t22, w.tmp)
        np.subtract(c, w.new_c, out=w.new_c)
        # the two off-diagonal terms of (I − KH)Σ, averaged to keep Σ symmetric
        self._row(w.new_b, w.k11, w.t12, w.k12, w.t22, w.tmp)
        self._row(w.maha, w.k21, w.t11, w.k22, w.t21, w.tmp)
        np.add(w.new_b, w.maha, out=w.new_b)
        np.multiply(w.new_b, -0.5, out=w.new_b)
        np.add(w.new_b, b, out=w.new_b)

    def _initialise(self, w: _Work, pose: tuple, distance: float | NDArray,
                    bearing: float | NDArray, across: float | NDArray,
                    negative_across: float | NDArray) -> None:
        """Fill w.new_* with μ (6.46) and Σ = G R Gᵀ (6.47) of a first sighting.

        `across` is σ₂²·r² [m²], the variance across the beam, and `negative_across` its
        negative; arrays for several observations at once.
        """
        x, y, theta = pose
        cosine, sine = w.h11, w.h12
        np.add(theta, bearing, out=w.tmp)
        np.cos(w.tmp, out=cosine)
        np.sin(w.tmp, out=sine)
        np.multiply(cosine, distance, out=w.new_x)
        np.add(w.new_x, x, out=w.new_x)
        np.multiply(sine, distance, out=w.new_y)
        np.add(w.new_y, y, out=w.new_y)
        # G R Gᵀ = σ1² (c, s)(c, s)ᵀ + σ2² r² (−s, c)(−s, c)ᵀ, with c, s of θ + b
        along = self.range_sigma * self.range_sigma
        self._row(w.new_a, cosine, cosine, sine, sine, w.tmp, along, across)
        self._row(w.new_c, sine, sine, cosine, cosine, w.tmp, along, across)
        self._row(w.new_b, cosine, sine, cosine, sine, w.tmp, along, negative_across)

    def _store(self, w: _Work, mean: tuple, cov: tuple, where: NDArray[np.bool_]) -> None:
        """Copy w.new_* into the landmark arrays where `where` holds."""
        mx, my = mean
        a, b, c, b_lower = cov
        for target, source in ((mx, w.new_x), (my, w.new_y), (a, w.new_a), (b, w.new_b),
                               (b_lower, w.new_b), (c, w.new_c)):
            np.copyto(target, source, where=where)

    def observe(self, distance: float, bearing: float, landmark: int) -> None:
        """Fuse one observation of a landmark of known index into every particle.

        Args:
            distance: r, the measured range [m].
            bearing: b, the measured bearing in the vehicle frame [rad].
            landmark: the landmark's slot, 0 ≤ landmark < `landmarks`.
        """
        self.observe_many(np.array([distance]), np.array([bearing]),
                          np.array([landmark], dtype=np.intp))

    def observe_many(self, distances: NDArray[np.float64], bearings: NDArray[np.float64],
                     landmarks: NDArray[np.intp]) -> None:
        """Fuse observations of distinct known landmarks at once.

        Given the pose the landmark EKFs are independent, so observations of different
        landmarks give the same result in one batch as one after another (up to the order
        in which the log weights are summed). Work arrays are allocated on the first batch of
        each length.

        Args:
            distances: r of every observation [m].
            bearings: b of every observation, vehicle frame [rad].
            landmarks: the slot of every observation, all different.
        """
        w = self._batch(len(landmarks))
        slots = (w.mx, w.my, w.a, w.b, w.c)
        np.take(self.means, landmarks, axis=1, out=w.means)
        np.take(self.covariances, landmarks, axis=1, out=w.covariances)
        np.take(self.seen, landmarks, axis=1, out=w.seen)
        np.logical_not(w.seen, out=w.mask)
        pose = (self.poses[:, 0:1], self.poses[:, 1:2], self.poses[:, 2:3])
        mean, cov = (w.mx, w.my), (w.a, w.b, w.c)
        with np.errstate(divide="ignore", invalid="ignore"):  # unseen: μ may sit at the pose
            self._innovation(w, pose, mean, cov, distances, bearings)
            self._correct(w, mean, cov)
        np.copyto(w.log_likelihood, 0.0, where=w.mask)  # a first sighting keeps the weight
        np.sum(w.log_likelihood, axis=1, out=self.log_likelihood)
        np.add(self.log_weights, self.log_likelihood, out=self.log_weights)
        for target, source in zip(slots, (w.new_x, w.new_y, w.new_a, w.new_b, w.new_c),
                                  strict=True):
            np.copyto(target, source, where=w.seen)
        np.multiply(distances, distances, out=w.across)
        np.multiply(w.across, self.bearing_sigma * self.bearing_sigma, out=w.across)
        np.negative(w.across, out=w.negative_across)
        self._initialise(w, pose, distances, bearings, w.across, w.negative_across)
        for target, source in zip(slots, (w.new_x, w.new_y, w.new_a, w.new_b, w.new_c),
                                  strict=True):
            np.copyto(target, source, where=w.mask)
        np.copyto(w.covariances[..., 1, 0], w.b)
        self.means[:, landmarks] = w.means
        self.covariances[:, landmarks] = w.covariances
        self.seen[:, landmarks] = True

    def _batch(self, count: int) -> _Work:
        """The work arrays of a batch of `count` observations, allocated once per length."""
        work = self._batches.get(count)
        if work is None:
            work = _Work((self.particles, count), batch=True)
            self._batches[count] = work
        return work

    def observe_unknown(self, distance: float, bearing: float) -> None:
        """Fuse one observation of an unidentified landmark, associated per particle.

        Each particle takes its seen landmark of largest likelihood; below
        `new_landmark_likelihood` (or with none seen) the observation starts a landmark in
        the first free slot and the weight is multiplied by that threshold.

        Args:
            distance: r, the measured range [m].
            bearing: b, the measured bearing in the vehicle frame [rad].
        """
        w, one = self._all, self._one
        pose = (self.poses[:, 0:1], self.poses[:, 1:2], self.poses[:, 2:3])
        mean = (self.means[..., 0], self.means[..., 1])
        cov = (self.covariances[..., 0, 0], self.covariances[..., 0, 1],
               self.covariances[..., 1, 1], self.covariances[..., 1, 0])
        with np.errstate(divide="ignore", invalid="ignore"):  # unseen slots at the pose
            self._innovation(w, pose, mean, cov[:3], distance, bearing)
            self._correct(w, mean, cov[:3])
        np.logical_not(self.seen, out=w.mask)
        np.copyto(w.log_likelihood, -math.inf, where=w.mask)
        np.isnan(w.log_likelihood, out=w.mask)
        np.copyto(w.log_likelihood, -math.inf, where=w.mask)
        best, free = self._best, self._free
        np.argmax(w.log_likelihood, axis=1, out=best)
        best_log = one.log_likelihood
        np.max(w.log_likelihood, axis=1, out=best_log)
        threshold = math.log(self.new_landmark_likelihood)
        new = one.mask
        np.less(best_log, threshold, out=new)
        np.equal(self._slots, best[:, None], out=w.mask)
        np.logical_not(new, out=self._flag)
        np.logical_and(w.mask, self._flag[:, None], out=w.mask)
        self._store(w, mean, cov, w.mask)
        np.copyto(one.tmp, best_log)
        np.copyto(one.tmp, threshold, where=new)
        np.add(self.log_weights, one.tmp, out=self.log_weights)
        np.copyto(self.log_likelihood, one.tmp)
        # a new landmark goes to the first free slot; a particle without one ignores z
        np.sum(self.seen, axis=1, out=free)
        np.equal(self._slots, free[:, None], out=w.mask)
        np.logical_and(w.mask, new[:, None], out=w.mask)
        across = self.bearing_sigma * self.bearing_sigma * (distance * distance)
        self._initialise(one, (self.poses[:, 0], self.poses[:, 1], self.poses[:, 2]),
                         distance, bearing, across, -across)
        for target, source in ((mean[0], one.new_x), (mean[1], one.new_y),
                               (cov[0], one.new_a), (cov[1], one.new_b), (cov[3], one.new_b),
                               (cov[2], one.new_c)):
            np.copyto(target, source[:, None], where=w.mask)
        np.logical_or(self.seen, w.mask, out=self.seen)

    # --- weights, estimate, resampling ---------------------------------------------------
    def weights(self) -> NDArray[np.float64]:
        """The normalised weights w/Σw [1] (a view of a buffer overwritten by the next call)."""
        weights = self._weights
        np.subtract(self.log_weights, np.max(self.log_weights), out=weights)
        np.exp(weights, out=weights)
        np.divide(weights, np.sum(weights), out=weights)
        return weights

    def normalise(self) -> None:
        """Store the weights normalised (as logarithms), which the book does every step."""
        np.log(self.weights(), out=self.log_weights)

    def effective_particles(self) -> float:
        """N_eff = 1/Σw² of the normalised weights [particles]."""
        weights = self.weights()
        return 1.0 / float(np.dot(weights, weights))

    def estimate(self) -> tuple[float, float, float]:
        """The weighted mean pose: x [m], y [m] and θ [rad] by the circular mean."""
        weights = self.weights()
        x = float(np.dot(weights, self.poses[:, 0]))
        y = float(np.dot(weights, self.poses[:, 1]))
        work = self._float[5]
        np.cos(self.poses[:, 2], out=work)
        cosine = float(np.dot(weights, work))
        np.sin(self.poses[:, 2], out=work)
        sine = float(np.dot(weights, work))
        return x, y, math.atan2(sine, cosine)

    def resample_low_variance(self) -> None:
        """Systematic (low-variance) resampling with one uniform draw; weights become equal.

        Particle m is copied from the first i with Σ_{j≤i} w_j ≥ (u + m)/M, u the uniform
        draw k = 2 of particle 0 at the current step.
        """
        count = self.particles
        weights = self.weights()
        np.cumsum(weights, out=self._cumulative)
        draw = counter_uniform(self.seed, self.step, self._indices[:1], RESAMPLING_DRAW)
        positions = self._float[5]
        np.add(self._positions, float(draw[0]), out=positions)
        np.divide(positions, count, out=positions)
        indices = np.searchsorted(self._cumulative, positions, side="left")
        np.minimum(indices, count - 1, out=self._resampled)
        self._copy_particles(self._resampled)

    def resample_book(self) -> bool:
        """The rule of the book's example: replace the particles below ¾ of the mean weight.

        Survivor j receives g·w_j/Σw_survivors of the g replaced slots, apportioned by
        largest remainder (ties: lower index first); the replaced slots are filled in
        ascending order with the copies of the survivors in ascending index order. The
        weights become equal.

        Returns:
            True when a particle was replaced.
        """
        weights = self.weights()
        survivors = weights >= SURVIVOR_FRACTION * float(np.mean(weights))
        replaced = np.flatnonzero(~survivors)
        if replaced.size:
            kept = np.flatnonzero(survivors)
            quota = replaced.size * weights[kept] / float(np.sum(weights[kept]))
            copies = np.floor(quota).astype(np.intp)
            remainder = quota - copies
            order = np.argsort(-remainder, kind="stable")
            copies[order[:replaced.size - int(np.sum(copies))]] += 1
            self._resampled[:] = np.arange(self.particles)
            self._resampled[replaced] = np.repeat(kept, copies)
            self._copy_particles(self._resampled)
        self.log_weights.fill(0.0)
        return bool(replaced.size)

    def _copy_particles(self, indices: NDArray[np.intp]) -> None:
        """Replace particle m by particle indices[m]; weights become equal."""
        poses, means, covariances, seen = self._spares
        np.take(self.poses, indices, axis=0, out=poses)
        np.take(self.means, indices, axis=0, out=means)
        np.take(self.covariances, indices, axis=0, out=covariances)
        np.take(self.seen, indices, axis=0, out=seen)
        self._spares = (self.poses, self.means, self.covariances, self.seen)
        self.poses, self.means, self.covariances, self.seen = poses, means, covariances, seen
        self.log_weights.fill(0.0)
