"""FastSLAM 1.0 on plain Python lists, particle by particle as the C++ `ib2c::skills::FastSlam`.

The filter of `fastslam.FastSlam` (book §6.3.2–6.3.5 with the catalogue's errata: the range
row d/|d| of the Jacobian, S⁻¹ in the weight) for a controller's cycle without numpy. Every
formula is the C++ header's (`ib2c/skills/fastslam.hpp`) in its order of operations: the
Jacobian through 1/q, the determinants of a batch multiplied in range and taken one
logarithm (`LogProduct`), every sum left to right from 0, sin/cos and atan2 of
`fastslam_trig` (the header's fdlibm forms), the noise of `counter_draws`, resampling in
place. So the particles, weights and estimates are the C++ filter's to the last bit. The
numpy filter sums and rounds in its own ways (pairwise sums, matrix products, numpy's own
exp, log and atan2) and agrees with both to rounding, not to the bit.

Storage is preallocated: per particle the pose, log weight and heading memo in lists of
floats, the landmark EKFs as one list of 5·L floats (μx, μy, Σ₀₀, Σ₀₁, Σ₁₁ per slot) and the
slots seen as a bytearray. A step allocates no list: only Python's floats and the short-lived
tuples that the trigonometric and noise functions and `innovation` return.

The book's first sighting (Table 6.2, z₁ = (29.34 m, 0.38 rad)) from its first particle,
as in `fastslam`:

>>> slam = ListFastSlam(particles=1, landmarks=1, range_sigma=0.1,
...                     bearing_sigma=math.pi / 180)
>>> slam.x[0], slam.y[0], slam.theta[0] = 7.54, 2.94, 0.37
>>> slam.observe_many([29.34], [0.38], [0], 1)
>>> [round(value, 2) for value in slam.maps[0]]
[29.01, 22.94, 0.13, -0.13, 0.15]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ib2c.library.slam.counter_draws import (
    counter_uniform_of,
    normal_pair_of_key,
    stream_key_int,
)
from ib2c.library.slam.fastslam_trig import atan2, sin_cos

PI = math.pi
TWO_PI = 2.0 * math.pi
LOG_TWO_PI = 1.8378770664093453
"""ln 2π as the C++ header writes it [1]."""
STRAIGHT_TURN_RATE = 1e-9
"""At or below this |ω| [rad/s] a motion is integrated as a straight line."""
RESAMPLING_DRAW = 2
"""The counter k of the one uniform draw of low-variance resampling (particle 0)."""
SURVIVOR_FRACTION = 0.75
"""The book's example keeps particles of at least this fraction of the mean weight [1]."""
LANDMARK_FIELDS = 5
"""Floats per landmark slot in a particle's map: μx, μy, Σ₀₀, Σ₀₁, Σ₁₁."""
_INFINITY = math.inf
# the determinants of a batch are multiplied while each lies in (1e-100, 1e100) and the
# product in (1e-200, 1e200); outside, a logarithm is taken (the header's LogProduct)
_FACTOR_LOW, _FACTOR_HIGH, _PRODUCT_LOW, _PRODUCT_HIGH = 1e-100, 1e100, 1e-200, 1e200


def wrap(angle: float) -> float:
    """The angle [rad] in (−π, π]: as it is inside, else a − 2π·⌈(a − π)/2π⌉ (the C++ wrap).

    >>> wrap(1.0), round(wrap(4.0), 6), wrap(-math.pi) == math.pi
    (1.0, -2.283185, True)
    """
    if -PI < angle <= PI:
        return angle
    if not math.isfinite(angle):  # ∞ − ∞ or NaN in C++; math.ceil would raise
        return math.nan
    return angle - float(math.ceil((angle - PI) / TWO_PI)) * TWO_PI


def _log(value: float) -> float:
    """The natural logarithm with C's results where math raises: −∞ at 0, NaN below 0."""
    if value > 0.0 or value != value:
        return math.log(value)
    return -_INFINITY if value == 0.0 else math.nan


def _reciprocal(value: float) -> float:
    """1/value with IEEE's signed infinity at ±0, where Python raises."""
    return 1.0 / value if value else math.copysign(_INFINITY, value)


Innovation = tuple[float, float, float, float, float, float, float, float, float, float, float]
"""HΣ (t11, t12, t21, t22), S⁻¹ (i11, i12, i22; its off-diagonal entries are −i12), ε (e1,
e2), det S and εᵀS⁻¹ε of one observation against one landmark."""


def innovation(landmarks: list[float], base: int, px: float, py: float, theta: float,
               distance: float, bearing: float, along: float,
               bearing_variance: float) -> Innovation:
    """The innovation (6.48–6.53) of one observation against one landmark.

    The header's `innovation` and `gain` in their order, but for the gain K itself, which
    `correct` computes.

    Args:
        landmarks: a particle's map.
        base: where the landmark's μx, μy, Σ₀₀, Σ₀₁, Σ₁₁ start in it.
        px: x of the particle [m].
        py: y of the particle [m].
        theta: heading of the particle [rad].
        distance: r, the measured range [m].
        bearing: b, the measured bearing in the vehicle frame [rad].
        along: σ₁², the range variance [m²].
        bearing_variance: σ₂², the bearing variance [rad²].
    """
    a, b, c = landmarks[base + 2], landmarks[base + 3], landmarks[base + 4]
    d1 = landmarks[base] - px
    d2 = landmarks[base + 1] - py
    direction = atan2(d2, d1)
    # corrected Jacobian (erratum 6.50–6.51): range row d/|d|, bearing row (−d2, d1)/|d|²,
    # through one division: 1/|d| = |d|/|d|²
    q = d1 * d1 + d2 * d2
    dist = math.sqrt(q)
    inverse_q = 1.0 / q if q else _INFINITY  # q ≥ 0: a landmark at the pose
    inverse_dist = dist * inverse_q
    h11, h12 = d1 * inverse_dist, d2 * inverse_dist
    h21, h22 = -(d2 * inverse_q), d1 * inverse_q
    # T = HΣ, S = HΣHᵀ + R (6.52), Σ = [[a, b], [b, c]]
    t11 = h11 * a + h12 * b
    t12 = h11 * b + h12 * c
    t21 = h21 * a + h22 * b
    t22 = h21 * b + h22 * c
    s11 = (t11 * h11 + t12 * h12) + along
    s12 = t11 * h21 + t12 * h22
    s22 = (t21 * h21 + t22 * h22) + bearing_variance
    det = s11 * s22 - s12 * s12
    e1 = distance - dist
    e2 = (bearing + theta) - direction
    if not -PI < e2 <= PI:
        e2 = wrap(e2)
    # S⁻¹ (erratum 6.53: the inverse)
    inverse = 1.0 / det if det else _reciprocal(det)
    i11, i12, i22 = s22 * inverse, s12 * inverse, s11 * inverse
    w1 = i11 * e1 - i12 * e2
    w2 = i22 * e2 - i12 * e1
    return t11, t12, t21, t22, i11, i12, i22, e1, e2, det, e1 * w1 + e2 * w2


def correct(landmarks: list[float], base: int, innovation: Innovation) -> None:
    """μ + Kε and Σ − K(HΣ) of the landmark at landmarks[base:], K = (HΣ)ᵀ S⁻¹.

    K(HΣ) = ΣHᵀS⁻¹HΣ is symmetric: one off-diagonal term is computed, for both places.
    """
    t11, t12, t21, t22, i11, i12, i22, e1, e2, _, _ = innovation
    k11 = t11 * i11 - t21 * i12
    k12 = t21 * i22 - t11 * i12
    k21 = t12 * i11 - t22 * i12
    k22 = t22 * i22 - t12 * i12
    landmarks[base] = (k11 * e1 + k12 * e2) + landmarks[base]
    landmarks[base + 1] = (k21 * e1 + k22 * e2) + landmarks[base + 1]
    landmarks[base + 2] = landmarks[base + 2] - (k11 * t11 + k12 * t21)
    landmarks[base + 3] = landmarks[base + 3] - (k11 * t12 + k12 * t22)
    landmarks[base + 4] = landmarks[base + 4] - (k21 * t12 + k22 * t22)


class ListFastSlam:
    """The particle set of FastSLAM 1.0 on preallocated lists (see the module doc).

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

    Attributes:
        x: x of every particle [m].
        y: y of every particle [m].
        theta: heading of every particle [rad].
        log_weights: ln w of every particle [1].
        maps: per particle, μx, μy, Σ₀₀, Σ₀₁, Σ₁₁ of every slot [m, m², rad-free].
        seen: per particle, 1 for every slot initialised.
        step: the step counter of the noise, advanced by `predict`.
        log_likelihood: per particle, the change of the log weight by the last `observe*`
            call [1].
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
        self.particles, self.landmarks = particles, landmarks
        self.x, self.y, self.theta = [0.0] * particles, [0.0] * particles, [0.0] * particles
        self.log_weights = [0.0] * particles
        # cos and sin of the heading `heading_of` (NaN: none), as the C++ particle's memo
        self.heading_of = [math.nan] * particles
        self.heading_cos, self.heading_sin = [0.0] * particles, [0.0] * particles
        self.maps = [[0.0] * (LANDMARK_FIELDS * landmarks) for _ in range(particles)]
        self.seen = [bytearray(landmarks) for _ in range(particles)]
        self.log_likelihood = [0.0] * particles
        self.step = 0
        self._weights = [0.0] * particles
        self._sources = list(range(particles))
        self._copies = [0] * particles
        self._remainders = [0.0] * particles
        self._zeros = [0.0] * particles

    def reset(self, x: float = 0.0, y: float = 0.0, theta: float = 0.0) -> None:
        """Every particle at (x [m], y [m], theta [rad]) without landmarks, equal weights."""
        count = self.particles
        self.x[:] = [x] * count
        self.y[:] = [y] * count
        self.theta[:] = [theta] * count
        self.log_weights[:] = [0.0] * count
        self.heading_of[:] = [math.nan] * count
        self.heading_cos[:] = [0.0] * count
        self.heading_sin[:] = [0.0] * count
        for landmarks, seen in zip(self.maps, self.seen, strict=True):
            landmarks[:] = [0.0] * len(landmarks)
            seen[:] = bytes(len(seen))
        self.log_likelihood[:] = [0.0] * count
        self.step = 0

    # --- motion --------------------------------------------------------------------------
    def predict(self, v: float, omega: float, dt: float) -> None:
        """Sample every particle's next pose from the velocity motion model.

        The speed and turn rate are n·σ_v + v and n'·σ_ω + ω with the counter-based normal
        pair j = 0 of (seed, step, particle); the pose moves along the arc of radius v/ω (a
        straight line when |ω| ≤ 1e-9 rad/s) and θ is wrapped into (−π, π]. The step
        counter advances.

        Args:
            v: commanded speed [m/s].
            omega: commanded turn rate [rad/s].
            dt: duration of the motion [s].
        """
        key = stream_key_int(self.seed, self.step)
        speed_sigma, turn_rate_sigma = self.speed_sigma, self.turn_rate_sigma
        xs, ys, thetas = self.x, self.y, self.theta
        heading_of, heading_cos, heading_sin = self.heading_of, self.heading_cos, self.heading_sin
        for m in range(self.particles):
            first, second = normal_pair_of_key(key, m, 0)
            speed = first * speed_sigma + v
            turn = second * turn_rate_sigma + omega
            theta = thetas[m]
            new_angle = turn * dt + theta
            if heading_of[m] == theta:
                old_cos, old_sin = heading_cos[m], heading_sin[m]
            else:
                old_sin, old_cos = sin_cos(theta)
            new_sin, new_cos = sin_cos(new_angle)
            if abs(turn) <= STRAIGHT_TURN_RATE:  # straight line: Δ = v dt (cos θ, sin θ)
                speed = speed * dt
                xs[m] = xs[m] + old_cos * speed
                ys[m] = ys[m] + old_sin * speed
            else:  # arc: Δx = v/ω (sin(θ + ω dt) − sin θ), Δy = v/ω (cos θ − cos(θ + ω dt))
                ratio = speed / turn
                xs[m] = xs[m] + (new_sin - old_sin) * ratio
                ys[m] = ys[m] + (old_cos - new_cos) * ratio
            theta = new_angle if -PI < new_angle <= PI else wrap(new_angle)  # no call inside
            thetas[m] = theta
            # the wrap moves the angle by whole turns: its cos and sin stay those of new_angle
            heading_of[m], heading_cos[m], heading_sin[m] = theta, new_cos, new_sin
        self.step += 1

    # --- landmark EKFs -------------------------------------------------------------------
    def observe_many(self, distances: Sequence[float], bearings: Sequence[float],
                     slots: Sequence[int], count: int) -> None:
        """Fuse `count` observations of distinct known landmark slots into every particle.

        A slot seen for the first time is initialised (6.46–6.47) and leaves the weight; a
        seen one is corrected by its EKF (6.48–6.52) and multiplies the weight by the
        likelihood (6.53). Given the pose the slots are independent, so this equals fusing
        them one after another up to the rounding of the log weight's sum.

        Args:
            distances: r of every observation [m].
            bearings: b of every observation, vehicle frame [rad].
            slots: the slot of every observation, all different.
            count: how many of the entries to fuse.
        """
        along = self.range_sigma * self.range_sigma
        bearing_variance = self.bearing_sigma * self.bearing_sigma
        xs, ys, thetas, log_weights = self.x, self.y, self.theta, self.log_weights
        log_likelihood = self.log_likelihood
        for m in range(self.particles):
            px, py, theta = xs[m], ys[m], thetas[m]
            landmarks, seen = self.maps[m], self.seen[m]
            total = 0.0
            product, logarithm, multiplied = 1.0, 0.0, False
            for j in range(count):
                slot = slots[j]
                base = LANDMARK_FIELDS * slot
                distance = distances[j]
                if not seen[slot]:
                    self._initialise(landmarks, base, px, py, theta, distance, bearings[j])
                    seen[slot] = 1
                    continue
                update = innovation(landmarks, base, px, py, theta, distance, bearings[j], along,
                                    bearing_variance)
                correct(landmarks, base, update)
                det, maha = update[9], update[10]
                total += maha * -0.5 - LOG_TWO_PI
                multiplied = True
                if not (_FACTOR_LOW < det < _FACTOR_HIGH):  # far out (or NaN): its own log
                    logarithm += _log(det)
                    continue
                product *= det
                if not (_PRODUCT_LOW < product < _PRODUCT_HIGH):
                    logarithm += math.log(product)
                    product = 1.0
            # ln w = Σ −½ (ln det S + εᵀS⁻¹ε) − ln 2π over the corrected slots
            change = total + ((logarithm + math.log(product)) if multiplied else 0.0) * -0.5
            log_likelihood[m] = change
            log_weights[m] = log_weights[m] + change

    def _initialise(self, landmarks: list[float], base: int, px: float, py: float,
                    theta: float, distance: float, bearing: float) -> None:
        """Write μ (6.46) and Σ = G R Gᵀ (6.47) of a first sighting at landmarks[base:]."""
        sine, cosine = sin_cos(bearing + theta)
        along = self.range_sigma * self.range_sigma
        across = distance * distance * (self.bearing_sigma * self.bearing_sigma)
        landmarks[base] = cosine * distance + px
        landmarks[base + 1] = sine * distance + py
        landmarks[base + 2] = cosine * cosine * along + sine * sine * across
        landmarks[base + 3] = cosine * sine * along - cosine * sine * across
        landmarks[base + 4] = sine * sine * along + cosine * cosine * across

    def observe_unknown(self, distance: float, bearing: float) -> None:
        """Fuse one observation of an unidentified landmark, associated per particle.

        Each particle takes its seen slot of largest likelihood (the first of equal ones);
        below `new_landmark_likelihood` (or with none seen) the observation starts a
        landmark in the first free slot and the weight is multiplied by that threshold.

        Args:
            distance: r, the measured range [m].
            bearing: b, the measured bearing in the vehicle frame [rad].
        """
        threshold = math.log(self.new_landmark_likelihood)
        along = self.range_sigma * self.range_sigma
        bearing_variance = self.bearing_sigma * self.bearing_sigma
        slots = self.landmarks
        for m in range(self.particles):
            px, py, theta = self.x[m], self.y[m], self.theta[m]
            landmarks, seen = self.maps[m], self.seen[m]
            best_log, best, count = -_INFINITY, 0, 0
            chosen: Innovation | None = None
            for k in range(slots):
                if not seen[k]:
                    continue
                count += 1
                candidate = innovation(landmarks, LANDMARK_FIELDS * k, px, py, theta, distance,
                                       bearing, along, bearing_variance)
                det = candidate[9]
                log_w = ((math.log(det) if det > 0.0 else _log(det)) + candidate[10]) * -0.5
                log_w -= LOG_TWO_PI
                if log_w > best_log:
                    best_log, best, chosen = log_w, k, candidate
            if not best_log < threshold and chosen is not None:
                correct(landmarks, LANDMARK_FIELDS * best, chosen)
                change = best_log
            else:
                change = threshold
                if count < slots:  # a new landmark in the first free slot
                    self._initialise(landmarks, LANDMARK_FIELDS * count, px, py, theta,
                                     distance, bearing)
                    seen[count] = 1
            self.log_weights[m] = self.log_weights[m] + change
            self.log_likelihood[m] = change

    # --- weights, estimate, resampling ---------------------------------------------------
    def normalise(self) -> list[float]:
        """Store the weights normalised (as logarithms): ln w − (max + ln Σ exp(ln w − max)).

        Returns:
            The normalised weights w/Σw [1], a buffer overwritten by the next call, to hand
            to `estimate`, `effective_particles` and the resampling of this step.
        """
        log_weights, weights = self.log_weights, self._weights
        largest = log_weights[0]
        for value in log_weights:
            largest = value if value > largest else largest
        total = 0.0
        for m in range(self.particles):
            weight = math.exp(log_weights[m] - largest)
            weights[m] = weight
            total += weight
        for m in range(self.particles):
            weights[m] = weights[m] / total
        shift = largest + math.log(total)
        for m in range(self.particles):
            log_weights[m] = log_weights[m] - shift
        return weights

    def effective_particles(self, weights: Sequence[float]) -> float:
        """N_eff = 1/Σw² of the normalised weights [particles]."""
        total = 0.0
        for weight in weights:
            total += weight * weight
        return _reciprocal(total)

    def estimate(self, weights: Sequence[float]) -> tuple[float, float, float]:
        """The weighted mean pose: x [m], y [m] and θ [rad] by the circular mean.

        Args:
            weights: the normalised weights [1] (`normalise` returns them).
        """
        sx = sy = sc = ss = 0.0
        xs, ys, thetas = self.x, self.y, self.theta
        heading_of, heading_cos, heading_sin = self.heading_of, self.heading_cos, self.heading_sin
        for m in range(self.particles):
            if not heading_of[m] == thetas[m]:  # θ written from outside: refresh the memo
                heading_sin[m], heading_cos[m] = sin_cos(thetas[m])
                heading_of[m] = thetas[m]
            weight = weights[m]
            sx += weight * xs[m]
            sy += weight * ys[m]
            sc += weight * heading_cos[m]
            ss += weight * heading_sin[m]
        return sx, sy, math.atan2(ss, sc)

    def resample_low_variance(self, weights: Sequence[float]) -> None:
        """Systematic (low-variance) resampling with one uniform draw; weights become equal.

        Particle m is copied from the first i with Σ_{j≤i} w_j ≥ (m + u)/M, summed left to
        right, u the uniform draw k = 2 of particle 0 at the current step.
        """
        count, sources = self.particles, self._sources
        draw = counter_uniform_of(self.seed, self.step, 0, RESAMPLING_DRAW)
        i, cumulative, size = 0, weights[0], float(count)
        for m in range(count):
            position = (float(m) + draw) / size
            while position > cumulative and i + 1 < count:
                i += 1
                cumulative += weights[i]
            sources[m] = i
        self._copy_particles()

    def resample_book(self, weights: Sequence[float]) -> bool:
        """The rule of the book's example: replace the particles below ¾ of the mean weight.

        Survivor j receives g·w_j/Σw_survivors of the g replaced slots, apportioned by
        largest remainder (ties: lower index first); the replaced slots are filled in
        ascending order with the copies of the survivors in ascending index order. The
        weights become equal.

        Returns:
            True when a particle was replaced.
        """
        count, sources, copies = self.particles, self._sources, self._copies
        remainders = self._remainders
        total = 0.0
        for weight in weights:
            total += weight
        border = SURVIVOR_FRACTION * (total / float(count))
        replaced, kept = 0, 0.0
        for m in range(count):
            if weights[m] >= border:
                kept += weights[m]
            else:
                replaced += 1
        for m in range(count):
            sources[m] = m
        # kept is 0 only for NaN weights, where the C++ code's floor of NaN is undefined:
        # nothing is replaced then
        if replaced and kept > 0.0:
            given = 0
            for m in range(count):
                copies[m], remainders[m] = 0, -_INFINITY
                if weights[m] < border:
                    continue
                quota = float(replaced) * weights[m] / kept
                whole = math.floor(quota)
                copies[m], remainders[m] = whole, quota - float(whole)
                given += whole
            while given < replaced:  # largest remainder, ties to the lower index
                pick = count
                for m in range(count):
                    if weights[m] >= border and (pick == count
                                                 or remainders[m] > remainders[pick]):
                        pick = m
                copies[pick] += 1
                remainders[pick] = -_INFINITY
                given += 1
            source = 0
            for m in range(count):
                if weights[m] >= border:
                    continue
                while copies[source] == 0:
                    source += 1
                sources[m] = source
                copies[source] -= 1
            self._copy_particles()
        self.log_weights[:] = self._zeros
        return replaced > 0

    def _copy_particles(self) -> None:
        """Particle m becomes particle sources[m], in place; weights become equal.

        The sources are nondecreasing (low variance) or a particle's own index (the book's
        rule), so a particle read has not been overwritten yet: first those taken from a
        later index, ascending, then those taken from an earlier one, descending (C++).
        """
        sources, count = self._sources, self.particles
        for m in range(count):
            if sources[m] > m:
                self._copy(sources[m], m)
        for m in range(count - 1, -1, -1):
            if sources[m] < m:
                self._copy(sources[m], m)
        self.log_weights[:] = self._zeros

    def _copy(self, source: int, target: int) -> None:
        """Particle `target` becomes a copy of particle `source`."""
        for values in (self.x, self.y, self.theta, self.heading_of, self.heading_cos,
                       self.heading_sin):
            values[target] = values[source]
        self.maps[target][:] = self.maps[source]
        self.seen[target][:] = self.seen[source]
