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
3. `normalise`, then `estimate` and `effective_particles` on the normalised weights it
   returns;
4. `resample_low_variance` when N_eff = 1/Σw² < P/2, or `resample_book`, the rule of the
   book's example (keep particles of at least ¾ of the mean weight).

Corrected forms (catalogue ERRATA): the range row of the Jacobian is d/|d|, not d/|d|² (6.50,
6.51), and the weight uses the inverse S⁻¹ of the innovation covariance (6.53). Σ stays exactly
symmetric: a correction computes one off-diagonal term and stores it in both places.
Weights are kept as logarithms, so a long run of unlikely observations cannot underflow.

The skill `slam.fastslam` runs the list form `fastslam_lists.ListFastSlam`, which computes the
C++ header's operations in their order (its particles are the C++ ones to the bit); this
vectorised form sums, takes logarithms and divides in numpy's ways and agrees with both to
rounding. It stays for batch use and the benchmark.

Unknown association chooses, per particle, the seen landmark of largest likelihood; when that
likelihood is below `new_landmark_likelihood` p₀ (or the particle has seen none) the
observation starts a new landmark in the particle's first free slot and the weight is
multiplied by p₀, the usual FastSLAM rule [MTKW02]; with every slot taken it is ignored.

The arrays are stored component first — poses as (3, P), the landmark EKFs as (6, P, L) rows
μx, μy, Σ₀₀, Σ₀₁, Σ₁₀, Σ₁₁ — so every EKF quantity of a batch is one contiguous (P, n) array
and each formula is one numpy call on it; the (P, …) arrays above are views of that storage.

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

from ib2c.library.slam.counter_noise import counter_normals_of_steps, counter_uniform_of

TWO_PI = 2.0 * math.pi
LOG_TWO_PI = math.log(TWO_PI)
STRAIGHT_TURN_RATE = 1e-9
"""Below this |ω| [rad/s] a motion is integrated as a straight line."""
RESAMPLING_DRAW = 2
"""The counter k of the one uniform draw of low-variance resampling (particle 0); k = 0, 1 give
the normal pair of the motion."""
SURVIVOR_FRACTION = 0.75
"""The book's example keeps particles of at least this fraction of the mean weight [1]."""
NOISE_PARTICLE_STEPS = 4096
"""The motion noise is drawn for about this many particle-steps at once, at least one step
[1]: a draw depends on its counters only, so the coming steps' noise can be made ahead and
the numpy calls of the hash are shared by several steps."""
# 0-d arrays: numpy converts a Python float operand on every call, a 0-d array it takes as is
_PI, _TWO_PI = np.array(math.pi), np.array(TWO_PI)
_ONE, _MINUS_HALF, _LOG_TWO_PI = np.array(1.0), np.array(-0.5), np.array(LOG_TWO_PI)
_STRAIGHT = np.array(STRAIGHT_TURN_RATE)

add, subtract, multiply, divide = np.add, np.subtract, np.multiply, np.divide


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
    subtract(angles, _PI, work)
    divide(work, _TWO_PI, work)
    np.ceil(work, work)
    multiply(work, _TWO_PI, work)
    subtract(angles, work, out)
    return out


def _sum_of_products(out: NDArray, p: NDArray, q: NDArray, r: NDArray, s: NDArray,
                     work: NDArray) -> None:
    """Write p·q + r·s into `out`, element by element."""
    multiply(p, q, out)
    multiply(r, s, work)
    add(out, work, out)


def _difference_of_products(out: NDArray, p: NDArray, q: NDArray, r: NDArray, s: NDArray,
                            work: NDArray) -> None:
    """Write p·q − r·s into `out`, element by element."""
    multiply(p, q, out)
    multiply(r, s, work)
    subtract(out, work, out)


class _ParticleSet:
    """Poses, landmark EKFs (6, P, L) and `seen` (P, L), with the API's (P, …) views.

    `pose` (6, P) holds the rows x, y, θ and a memo: the heading `heading_of` whose cos and
    sin the last two rows hold (NaN: none), which the motion computes for the new heading
    and the estimate and the next motion reuse while θ is unchanged.
    """

    def __init__(self, particles: int, landmarks: int) -> None:
        self.pose = np.zeros((6, particles))
        self.pose[3] = math.nan
        self.map = np.zeros((6, particles, landmarks))
        self.seen = np.zeros((particles, landmarks), dtype=bool)
        self.poses = self.pose[0:3].T
        self.means = self.map[0:2].transpose(1, 2, 0)
        self.covariances = self.map[2:6].reshape(2, 2, particles, landmarks).transpose(2, 3, 0, 1)
        self.pose_column = self.pose[0:3, :, None]
        self.position = self.pose[0:2]
        self.x, self.y, self.theta, self.heading_of, self.cosine, self.sine = self.pose
        self.heading = self.pose[4:6]
        self.rows = tuple(self.map)


class _Batch:
    """Work arrays for the EKFs of n landmarks of every particle, each (P, n), allocated once.

    `gathered` holds the n landmarks' rows of the map, `pose` the poses and `measured` the
    ranges and bearings, both repeated to (P, n); `updated` receives the corrected and
    `initial` the first-sighting map rows.
    """

    _SCALARS = ("q", "dist", "h11", "h12", "h21", "h22", "t11", "t12", "t21", "t22", "s11",
                "s12", "s22", "det", "inverse", "i11", "i12", "i22", "e1", "e2", "w1", "w2",
                "maha", "log_likelihood", "k11", "k12", "k21", "k22", "base", "cosine",
                "sine", "across", "tmp", "spare")

    def __init__(self, particles: int, count: int) -> None:
        shape = (particles, count)
        self.gathered = np.zeros((6, *shape))
        self.updated = np.zeros((6, *shape))
        self.initial = np.zeros((6, *shape))
        self.pose = np.zeros((3, *shape))
        self.measured = np.zeros((2, *shape))
        self.measurement = np.zeros((2, 1, count))
        self.difference = np.zeros((2, *shape))
        self.squares = np.zeros((2, *shape))
        self.seen = np.zeros(shape, dtype=bool)
        self.unseen = np.zeros(shape, dtype=bool)
        self.mask = np.zeros(shape, dtype=bool)
        self.ones = np.ones(count)
        self.rows = tuple(np.zeros((len(self._SCALARS), *shape)))
        (self.q, self.dist, self.h11, self.h12, self.h21, self.h22, self.t11, self.t12,
         self.t21, self.t22, self.s11, self.s12, self.s22, self.det, self.inverse, self.i11,
         self.i12, self.i22, self.e1, self.e2, self.w1, self.w2, self.maha,
         self.log_likelihood, self.k11, self.k12, self.k21, self.k22, self.base, self.cosine,
         self.sine, self.across, self.tmp, self.spare) = self.rows
        self.position, self.pose_position = self.gathered[0:2], self.pose[0:2]
        self.distance, self.bearing = self.measured
        self.updated_rows, self.initial_rows = tuple(self.updated), tuple(self.initial)
        self.gathered_rows = tuple(self.gathered)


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
        self._set, self._spare = _ParticleSet(count, slots), _ParticleSet(count, slots)
        self._use(self._set)
        self.log_weights = np.zeros(count)
        self.log_likelihood = np.zeros(count)
        self._batches: dict[int, _Batch] = {}
        self.step = 0
        self._indices = np.arange(count, dtype=np.uint64)
        ahead = max(1, NOISE_PARTICLE_STEPS // count)
        self._noise = np.zeros((ahead, 2, count))
        self._noise_work = (np.zeros((ahead, count)),
                            *np.zeros((2, ahead, 2, count), dtype=np.uint64),
                            np.zeros((ahead, 1), dtype=np.uint64))
        self._noise_from: tuple[int, int] | None = None  # (seed, first step) of self._noise
        self._scaled_noise = np.zeros_like(self._noise)
        self._noise_scale = np.zeros((2, 1))
        self._noise_sigmas: tuple[float, float] | None = None  # the scale of _scaled_noise
        self._slots = np.arange(slots)
        self._weights = np.zeros(count)
        self._ones = np.ones(count)
        self._float = [np.zeros(count) for _ in range(4)]
        self._new_heading = np.zeros((2, count))
        self._steps = np.zeros((2, count))
        self._straight = np.zeros(count, dtype=bool)
        self._scalars = tuple(np.zeros(()) for _ in range(3))
        self._range_variance, self._bearing_variance = np.zeros(()), np.zeros(())
        self._pair = np.zeros((2, count))
        self._flag = np.zeros(count, dtype=bool)
        self._new = np.zeros(count, dtype=bool)
        self._best = np.zeros(count, dtype=np.intp)
        self._best_log = np.zeros(count)
        self._free = np.zeros(count, dtype=np.intp)
        self._cumulative = np.zeros(count)
        self._resampled = np.zeros(count, dtype=np.intp)
        self._positions = np.arange(count, dtype=np.float64)
        self._sums = np.zeros(6)

    def _use(self, particle_set: _ParticleSet) -> None:
        """Make `particle_set` the current one and its views the public arrays."""
        self._set = particle_set
        self.poses, self.means = particle_set.poses, particle_set.means
        self.covariances, self.seen = particle_set.covariances, particle_set.seen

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
        particle_set = self._set
        particle_set.x.fill(x)
        particle_set.y.fill(y)
        particle_set.theta.fill(theta)
        particle_set.heading_of.fill(math.nan)
        particle_set.map.fill(0.0)
        self.seen.fill(False)
        self.log_weights.fill(0.0)
        self.log_likelihood.fill(0.0)
        self.step = 0

    def _heading(self, particle_set: _ParticleSet) -> None:
        """Bring the memo of cos θ and sin θ up to date where θ has changed."""
        stale = self._flag
        np.not_equal(particle_set.theta, particle_set.heading_of, stale)
        if np.count_nonzero(stale):
            np.cos(particle_set.theta, particle_set.cosine)
            np.sin(particle_set.theta, particle_set.sine)
            np.copyto(particle_set.heading_of, particle_set.theta)

    # --- motion --------------------------------------------------------------------------
    def _motion_noise(self) -> NDArray[np.float64]:
        """σ_v·n and σ_ω·n' (2, P) of the current step's normal pair j = 0 [m/s, rad/s].

        The normals are drawn ahead for several steps and kept scaled by the sigmas of the
        first step that uses them; a change of sigma rescales what is left.
        """
        ahead = len(self._noise)
        drawn = self._noise_from
        sigmas = (self.speed_sigma, self.turn_rate_sigma)
        if drawn is None or drawn[0] != self.seed or not 0 <= self.step - drawn[1] < ahead:
            counter_normals_of_steps(self.seed, self.step, self._indices, 0, self._noise,
                                     *self._noise_work)
            drawn = self._noise_from = (self.seed, self.step)
            self._noise_sigmas = None
        if self._noise_sigmas != sigmas:
            self._noise_scale[:, 0] = sigmas
            multiply(self._noise, self._noise_scale, self._scaled_noise)
            self._noise_sigmas = sigmas
        return self._scaled_noise[self.step - drawn[1]]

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
        ratio, new_angle, scratch = self._float[0], self._float[1], self._float[2]
        particle_set, new_heading, steps = self._set, self._new_heading, self._steps
        old_cos, old_sin, theta = particle_set.cosine, particle_set.sine, particle_set.theta
        speed_mean, turn_mean, duration = self._scalars
        speed_mean[()], turn_mean[()], duration[()] = v, omega, dt
        noise = self._motion_noise()
        speed, turn = self._pair
        add(noise[0], speed_mean, speed)  # the noise is scaled by the sigmas already
        add(noise[1], turn_mean, turn)
        np.abs(turn, scratch)
        np.less_equal(scratch, _STRAIGHT, self._straight)
        straight = bool(np.count_nonzero(self._straight))
        if straight:  # rare: a turn rate of (nearly) zero divides by 1 instead
            np.copyto(ratio, turn)
            np.copyto(ratio, 1.0, where=self._straight)
            divide(speed, ratio, ratio)
        else:
            divide(speed, turn, ratio)
        multiply(turn, duration, new_angle)
        add(new_angle, theta, new_angle)
        # arc: Δx = v/ω (sin(θ + ω dt) − sin θ), Δy = v/ω (cos θ − cos(θ + ω dt))
        self._heading(particle_set)
        np.cos(new_angle, new_heading[0])
        np.sin(new_angle, new_heading[1])
        subtract(new_heading[1], old_sin, steps[0])
        multiply(steps[0], ratio, steps[0])
        subtract(old_cos, new_heading[0], steps[1])
        multiply(steps[1], ratio, steps[1])
        if straight:  # straight line: Δ = v dt (cos θ, sin θ)
            multiply(speed, duration, speed)
            multiply(old_cos, speed, scratch)
            np.copyto(steps[0], scratch, where=self._straight)
            multiply(old_sin, speed, scratch)
            np.copyto(steps[1], scratch, where=self._straight)
        add(particle_set.position, steps, particle_set.position)
        wrap_angle(new_angle, theta, scratch)
        # the wrap moves the angle by whole turns: its cos and sin stay those of new_angle
        np.copyto(particle_set.heading_of, theta)
        np.copyto(particle_set.heading, new_heading)
        self.step += 1

    # --- landmark EKFs -------------------------------------------------------------------
    def _spread(self, w: _Batch) -> None:
        """Repeat the poses over the batch and add θ + b, the world bearing [rad]; σ₁², σ₂²."""
        self._range_variance[()] = self.range_sigma * self.range_sigma
        self._bearing_variance[()] = self.bearing_sigma * self.bearing_sigma
        np.copyto(w.pose, self._set.pose_column)
        np.copyto(w.measured, w.measurement)
        add(w.measured[1], w.pose[2], w.base)

    def _ekf(self, w: _Batch, rows: tuple, position: NDArray[np.float64]) -> None:
        """Fill w.updated and w.log_likelihood with the EKF update of every entry (6.48–6.53).

        `rows` are the (P, n) rows μx, μy, Σ₀₀, Σ₀₁, Σ₁₀, Σ₁₁ of the landmarks and `position`
        the first two stacked; w.pose, w.measured and w.base hold the rest.
        """
        mx, my, a, b, _, c = rows
        (q, dist, h11, h12, h21, h22, t11, t12, t21, t22, s11, s12, s22, det, inverse, i11, i12,
         i22, e1, e2, w1, w2, maha, log_likelihood, k11, k12, k21, k22, _, _, _, _, tmp,
         spare) = w.rows
        d1, d2 = w.difference
        subtract(position, w.pose_position, w.difference)
        multiply(w.difference, w.difference, w.squares)
        add(w.squares[0], w.squares[1], q)
        np.sqrt(q, dist)
        # corrected Jacobian (erratum 6.50–6.51): range row d/|d|, bearing row (−d2, d1)/|d|²
        divide(d1, dist, h11)
        divide(d2, dist, h12)
        divide(d2, q, h21)  # −h21: the sign goes into the differences below, exactly
        divide(d1, q, h22)
        # T = HΣ, then S = HΣHᵀ + R (6.52); Σ symmetric [[a, b], [b, c]]
        _sum_of_products(t11, h11, a, h12, b, tmp)
        _sum_of_products(t12, h11, b, h12, c, tmp)
        _difference_of_products(t21, h22, b, h21, a, tmp)
        _difference_of_products(t22, h22, c, h21, b, tmp)
        _sum_of_products(s11, t11, h11, t12, h12, tmp)
        add(s11, self._range_variance, s11)
        _difference_of_products(s12, t12, h22, t11, h21, tmp)
        _difference_of_products(s22, t22, h22, t21, h21, tmp)
        add(s22, self._bearing_variance, s22)
        _difference_of_products(det, s11, s22, s12, s12, tmp)
        # ε = z − ẑ (6.49), the bearing (θ + b) − atan2(d2, d1) wrapped
        subtract(w.distance, dist, e1)
        np.arctan2(d2, d1, e2)
        subtract(w.base, e2, e2)
        wrap_angle(e2, e2, tmp)
        # S⁻¹ = [[i11, −i12], [−i12, i22]] (erratum 6.53: the inverse), K = (HΣ)ᵀ S⁻¹
        divide(_ONE, det, inverse)
        multiply(s22, inverse, i11)
        multiply(s12, inverse, i12)
        multiply(s11, inverse, i22)
        _difference_of_products(k11, t11, i11, t21, i12, tmp)
        _difference_of_products(k12, t21, i22, t11, i12, tmp)
        _difference_of_products(k21, t12, i11, t22, i12, tmp)
        _difference_of_products(k22, t22, i22, t12, i12, tmp)
        # ln w = −½ (ln det S + εᵀS⁻¹ε) − ln 2π
        _difference_of_products(w1, i11, e1, i12, e2, tmp)
        _difference_of_products(w2, i22, e2, i12, e1, tmp)
        _sum_of_products(maha, e1, w1, e2, w2, tmp)
        np.log(det, log_likelihood)
        add(log_likelihood, maha, log_likelihood)
        multiply(log_likelihood, _MINUS_HALF, log_likelihood)
        subtract(log_likelihood, _LOG_TWO_PI, log_likelihood)
        # μ + Kε, Σ − K(HΣ); K(HΣ) = ΣHᵀS⁻¹HΣ is symmetric, so one off-diagonal term is
        # computed and stored in both places, which keeps Σ exactly symmetric
        new_x, new_y, new_a, new_b, new_b_lower, new_c = w.updated_rows
        _sum_of_products(new_x, k11, e1, k12, e2, tmp)
        add(new_x, mx, new_x)
        _sum_of_products(new_y, k21, e1, k22, e2, tmp)
        add(new_y, my, new_y)
        _sum_of_products(new_a, k11, t11, k12, t21, tmp)
        subtract(a, new_a, new_a)
        _sum_of_products(new_c, k21, t12, k22, t22, tmp)
        subtract(c, new_c, new_c)
        _sum_of_products(new_b, k11, t12, k12, t22, tmp)
        subtract(b, new_b, new_b)
        np.copyto(new_b_lower, new_b)

    def _initialise(self, w: _Batch, where: NDArray[np.bool_]) -> None:
        """Fill w.initial where `where` holds with μ (6.46) and Σ = G R Gᵀ (6.47).

        G R Gᵀ = σ₁² (c, s)(c, s)ᵀ + σ₂² r² (−s, c)(−s, c)ᵀ with c, s of θ + b; σ₂² r² is
        the variance across the beam. Other entries get finite values of no meaning.
        """
        cosine, sine, across, tmp = w.cosine, w.sine, w.across, w.tmp
        distance = w.measured[0]
        new_x, new_y, new_a, new_b, new_b_lower, new_c = w.initial
        np.cos(w.base, cosine, where=where)
        np.sin(w.base, sine, where=where)
        multiply(cosine, distance, new_x)
        add(new_x, w.pose[0], new_x)
        multiply(sine, distance, new_y)
        add(new_y, w.pose[1], new_y)
        multiply(distance, distance, across)
        multiply(across, self._bearing_variance, across)
        along = self._range_variance
        multiply(cosine, cosine, w.spare)
        multiply(sine, sine, w.k11)
        multiply(cosine, sine, w.k12)
        # the squares c², s² and the product c·s are reused for both diagonal terms
        _sum_of_products(new_a, w.spare, along, w.k11, across, tmp)
        _sum_of_products(new_c, w.k11, along, w.spare, across, tmp)
        _difference_of_products(new_b, w.k12, along, w.k12, across, tmp)
        np.copyto(new_b_lower, new_b)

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
        particle_set = self._set
        w = self._batch(len(landmarks))
        particle_set.map.take(landmarks, 2, w.gathered)
        particle_set.seen.take(landmarks, 1, w.seen)
        seen = np.count_nonzero(w.seen)
        w.measurement[0, 0] = distances
        w.measurement[1, 0] = bearings
        self._spread(w)
        if seen < w.seen.size:
            np.logical_not(w.seen, w.unseen)
            self._initialise(w, w.unseen)
            particle_set.seen[:, landmarks] = True
            if not seen:  # nothing to correct: every landmark of the batch is new
                particle_set.map[:, :, landmarks] = w.initial
                self.log_likelihood.fill(0.0)
                return
            # the EKF then runs on the initial values, well defined, and they are kept
            np.copyto(w.gathered, w.initial, where=w.unseen)
        with np.errstate(divide="ignore", invalid="ignore"):  # a landmark at the pose
            self._ekf(w, w.gathered_rows, w.position)
        if seen < w.seen.size:
            np.copyto(w.updated, w.initial, where=w.unseen)
            np.copyto(w.log_likelihood, 0.0, where=w.unseen)  # a first sighting keeps w
        np.matmul(w.log_likelihood, w.ones, self.log_likelihood)
        add(self.log_weights, self.log_likelihood, self.log_weights)
        particle_set.map[:, :, landmarks] = w.updated

    def _batch(self, count: int) -> _Batch:
        """The work arrays of a batch of `count` landmarks, allocated once per length."""
        work = self._batches.get(count)
        if work is None:
            work = _Batch(self.particles, count)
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
        particle_set = self._set
        w = self._batch(self.landmarks)
        w.measurement[0] = distance
        w.measurement[1] = bearing
        self._spread(w)
        with np.errstate(divide="ignore", invalid="ignore"):  # unseen slots at the pose
            self._ekf(w, particle_set.rows, particle_set.map[0:2])
        log_likelihood = w.log_likelihood
        np.logical_not(self.seen, w.mask)
        np.copyto(log_likelihood, -math.inf, where=w.mask)
        np.isnan(log_likelihood, w.mask)
        np.copyto(log_likelihood, -math.inf, where=w.mask)
        best, free, best_log, new = self._best, self._free, self._best_log, self._new
        np.argmax(log_likelihood, axis=1, out=best)
        np.max(log_likelihood, axis=1, out=best_log)
        threshold = math.log(self.new_landmark_likelihood)
        np.less(best_log, threshold, new)
        np.equal(self._slots, best[:, None], w.mask)
        np.logical_not(new, self._flag)
        np.logical_and(w.mask, self._flag[:, None], w.mask)
        np.copyto(particle_set.map, w.updated, where=w.mask)
        np.copyto(best_log, threshold, where=new)
        add(self.log_weights, best_log, self.log_weights)
        np.copyto(self.log_likelihood, best_log)
        # a new landmark goes to the first free slot; a particle without one ignores z
        np.sum(self.seen, axis=1, out=free)
        np.equal(self._slots, free[:, None], w.mask)
        np.logical_and(w.mask, new[:, None], w.mask)
        self._initialise(w, w.mask)
        np.copyto(particle_set.map, w.initial, where=w.mask)
        np.logical_or(self.seen, w.mask, self.seen)

    # --- weights, estimate, resampling ---------------------------------------------------
    def weights(self) -> NDArray[np.float64]:
        """The normalised weights w/Σw [1] (a view of a buffer overwritten by the next call)."""
        self._normalised()
        return self._weights

    def _normalised(self) -> tuple[float, float]:
        """Write w/Σw into the weights buffer; the largest log weight and Σ exp(ln w − max)."""
        weights = self._weights
        largest = float(np.maximum.reduce(self.log_weights))
        subtract(self.log_weights, largest, weights)
        np.exp(weights, weights)
        total = float(np.dot(weights, self._ones))
        divide(weights, total, weights)
        return largest, total

    def normalise(self) -> NDArray[np.float64]:
        """Store the weights normalised (as logarithms), which the book does every step.

        ln(w/Σw) is ln w − (max + ln Σ exp(ln w − max)), a subtraction instead of a logarithm
        per particle.

        Returns:
            The normalised weights [1], as `weights` returns them, to hand to `estimate`,
            `effective_particles` and the resampling of this step.
        """
        largest, total = self._normalised()
        subtract(self.log_weights, largest + math.log(total), self.log_weights)
        return self._weights

    def effective_particles(self, weights: NDArray[np.float64] | None = None) -> float:
        """N_eff = 1/Σw² of the normalised weights [particles].

        Args:
            weights: the current normalised weights [1] when known (`normalise` returns
                them); computed when None.
        """
        if weights is None:
            weights = self.weights()
        return 1.0 / float(np.dot(weights, weights))

    def estimate(self, weights: NDArray[np.float64] | None = None) -> tuple[float, float, float]:
        """The weighted mean pose: x [m], y [m] and θ [rad] by the circular mean.

        Args:
            weights: the current normalised weights [1] when known; computed when None.
        """
        if weights is None:
            weights = self.weights()
        self._heading(self._set)
        sums = self._sums
        np.matmul(self._set.pose, weights, sums)  # Σw·x, Σw·y, …, Σw·cos θ, Σw·sin θ
        return float(sums[0]), float(sums[1]), math.atan2(float(sums[5]), float(sums[4]))

    def resample_low_variance(self, weights: NDArray[np.float64] | None = None) -> None:
        """Systematic (low-variance) resampling with one uniform draw; weights become equal.

        Particle m is copied from the first i with Σ_{j≤i} w_j ≥ (u + m)/M, u the uniform
        draw k = 2 of particle 0 at the current step.

        Args:
            weights: the current normalised weights [1] when known; computed when None.
        """
        count = self.particles
        if weights is None:
            weights = self.weights()
        weights.cumsum(out=self._cumulative)
        draw = counter_uniform_of(self.seed, self.step, 0, RESAMPLING_DRAW)
        positions = self._float[3]
        add(self._positions, draw, positions)
        divide(positions, count, positions)
        indices = np.searchsorted(self._cumulative, positions, side="left")
        if positions[-1] > self._cumulative[-1]:  # Σw rounded below the last position
            np.minimum(indices, count - 1, out=indices)
        self._copy_particles(indices)

    def resample_book(self, weights: NDArray[np.float64] | None = None) -> bool:
        """The rule of the book's example: replace the particles below ¾ of the mean weight.

        Survivor j receives g·w_j/Σw_survivors of the g replaced slots, apportioned by
        largest remainder (ties: lower index first); the replaced slots are filled in
        ascending order with the copies of the survivors in ascending index order. The
        weights become equal.

        Args:
            weights: the current normalised weights [1] when known; computed when None.

        Returns:
            True when a particle was replaced.
        """
        if weights is None:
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
        source, target = self._set, self._spare
        source.pose.take(indices, 1, target.pose)
        source.map.take(indices, 1, target.map)
        source.seen.take(indices, 0, target.seen)
        self._spare = source
        self._use(target)
        self.log_weights.fill(0.0)
