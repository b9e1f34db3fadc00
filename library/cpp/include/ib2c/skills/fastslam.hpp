// FastSLAM 1.0 for a range-bearing sensor (book 6.3.2-6.3.5), header-only C++17.
//
// Mirrors ib2c.library.slam.fastslam_lists (the filter the Python skill runs: the same
// operations in the same order, so the same bits) and ib2c.library.slam.skills_fastslam (the
// network module slam.fastslam), particle by particle; the vectorised numpy filter
// ib2c.library.slam.fastslam agrees to rounding:
//   - noise: splitmix64 of (seed, step, particle, k) -> uniform (0, 1) -> Box-Muller, so the
//     same seed gives the same particles in Python;
//   - motion: velocity model, speed v + speed_sigma n and turn rate omega + turn_rate_sigma n',
//     along the arc (a straight line below 1e-9 rad/s), heading wrapped into (-pi, pi];
//   - first sighting: mu = s + r (cos, sin)(theta + b), Sigma = G R G^T (6.46-6.47), weight
//     unchanged;
//   - known landmark: corrected Jacobian (range row d/|d|, erratum 6.50-6.51),
//     S = H Sigma H^T + R, K = Sigma H^T S^-1, weight exp(-eps^T S^-1 eps / 2) / (2 pi sqrt det S)
//     with the inverse (erratum 6.53), Sigma stored symmetric; weights kept as logarithms;
//   - unknown association: per particle the seen landmark of largest likelihood, a new one in
//     the first free slot below new_landmark_likelihood (weight times that threshold);
//   - resampling: low-variance, or the book's rule (keep >= 3/4 of the mean weight, copies by
//     largest remainder).
// Storage is std::array sized by the template arguments, one particle set resampled in place;
// nothing allocates, every function is noexcept. Per particle and step the libm calls are one
// log, sqrt and sin/cos pair for the noise, one sin/cos pair for the new heading (remembered
// for the estimate and the next motion), one atan2 per observation and one log for all
// determinants of a batch of observations (observe_many), one exp for the weights.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ib2c/skills/fastslam_trig.hpp"

namespace ib2c {
namespace skills {

namespace fastslam {

template <class T>
struct Constants {
  static constexpr T kPi = T(3.141592653589793238462643383279502884L);
  static constexpr T kTwoPi = T(2) * kPi;
  static constexpr T kStraightTurnRate = T(1e-9);  // [rad/s]
  static constexpr T kSurvivorFraction = T(0.75);
  static constexpr T kNaN = std::numeric_limits<T>::quiet_NaN();
  static constexpr T kInfinity = std::numeric_limits<T>::infinity();
};

/// The splitmix64 finaliser, modulo 2^64.
constexpr std::uint64_t splitmix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// s(s(seed) ^ step), the part of the hash shared by every particle of one step.
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t step) noexcept {
  return splitmix64(splitmix64(seed) ^ step);
}

/// Uniform draw in (0, 1) of the counters (key = stream_key(seed, step), particle, k).
template <class T>
T uniform_of_key(std::uint64_t key, std::uint64_t particle, std::uint64_t k) noexcept {
  const std::uint64_t h = splitmix64(splitmix64(key ^ particle) ^ k);
  return (static_cast<T>(h >> 11) + T(0.5)) * T(1.1102230246251565e-16);  // 2^-53
}

/// Uniform draw in (0, 1) of the counters (seed, step, particle, k).
template <class T>
T uniform(std::uint64_t seed, std::uint64_t step, std::uint64_t particle,
          std::uint64_t k) noexcept {
  return uniform_of_key<T>(stream_key(seed, step), particle, k);
}

/// Normal pair j of (key = stream_key(seed, step), particle) by Box-Muller from k = 2j,
/// 2j + 1: both outputs, rho cos(2 pi u2) and rho sin(2 pi u2), rho = sqrt(-2 ln u1). The
/// particle's hash is shared by its two uniforms, as in the Python code.
template <class T>
void normals_of_key(std::uint64_t key, std::uint64_t particle, std::uint64_t j, T& first,
                    T& second) noexcept {
  const std::uint64_t base = splitmix64(key ^ particle);
  const std::uint64_t h1 = splitmix64(base ^ (2 * j)), h2 = splitmix64(base ^ (2 * j + 1));
  const T u1 = (static_cast<T>(h1 >> 11) + T(0.5)) * T(1.1102230246251565e-16);
  const T u2 = (static_cast<T>(h2 >> 11) + T(0.5)) * T(1.1102230246251565e-16);
  const T radius = std::sqrt(std::log(u1) * T(-2));
  const T angle = u2 * Constants<T>::kTwoPi;
  T sine{}, cosine{};
  sin_cos(angle, sine, cosine);
  first = cosine * radius;
  second = sine * radius;
}

/// Normal pair j of (seed, step, particle); see normals_of_key.
template <class T>
void normals(std::uint64_t seed, std::uint64_t step, std::uint64_t particle, std::uint64_t j,
             T& first, T& second) noexcept {
  normals_of_key<T>(stream_key(seed, step), particle, j, first, second);
}

/// (-pi, pi] by a ceiling: a - 2 pi ceil((a - pi) / 2 pi). An angle already inside is
/// returned as it is (the ceiling is 0 there), which keeps the division and the ceiling off
/// the usual path.
template <class T>
T wrap(T angle) noexcept {
  using C = Constants<T>;
  if (angle > -C::kPi && angle <= C::kPi) return angle;
  return angle - std::ceil((angle - C::kPi) / C::kTwoPi) * C::kTwoPi;
}

/// One landmark EKF: mean (x, y) and symmetric covariance [[a, b], [b, c]].
template <class T>
struct Landmark {
  T x{}, y{}, a{}, b{}, c{};
};

/// One particle: a pose, its log weight and one EKF per landmark slot.
///
/// heading_cos and heading_sin are cos and sin of the heading heading_of (NaN: none yet):
/// predict computes them for the new heading, and estimate and the next predict reuse them
/// while theta still equals heading_of, so a heading costs one sin/cos pair per step.
template <class T, std::size_t Landmarks>
struct Particle {
  T x{}, y{}, theta{}, log_weight{};
  T heading_of = Constants<T>::kNaN, heading_cos{}, heading_sin{};
  std::array<Landmark<T>, Landmarks> landmarks{};
  std::array<bool, Landmarks> seen{};
};

/// cos and sin of the particle's heading, from the memo when it belongs to theta.
template <class T, std::size_t Landmarks>
void heading(Particle<T, Landmarks>& p, T& cosine, T& sine) noexcept {
  if (!(p.heading_of == p.theta)) {
    sin_cos(p.theta, p.heading_sin, p.heading_cos);
    p.heading_of = p.theta;
  }
  cosine = p.heading_cos;
  sine = p.heading_sin;
}

/// The innovation of one observation against one landmark (6.48-6.53): H Sigma, S and its
/// determinant, eps; then the gain K and the Mahalanobis distance eps^T S^-1 eps.
template <class T>
struct Innovation {
  T t11{}, t12{}, t21{}, t22{}, s11{}, s12{}, s22{}, det{}, e1{}, e2{};
  T k11{}, k12{}, k21{}, k22{}, maha{};
};

/// ln of a product of determinants, multiplied in range and one logarithm at the end.
template <class T>
struct LogProduct {
  T product = T(1), logarithm = T(0);
  bool any = false;

  void add(T value) noexcept {
    any = true;
    if (!(value > T(1e-100) && value < T(1e100))) {  // far out (or NaN): its own logarithm
      logarithm += std::log(value);
      return;
    }
    product *= value;
    if (!(product > T(1e-200) && product < T(1e200))) {  // keep the product in range
      logarithm += std::log(product);
      product = T(1);
    }
  }
  T log() const noexcept { return any ? logarithm + std::log(product) : T(0); }
};

}  // namespace fastslam

/// The particle set of FastSLAM 1.0 (the Python class ib2c.library.slam.fastslam.FastSlam).
///
/// normalise() returns the normalised weights; estimate, effective_particles and the
/// resampling take them, so a step computes them once (the overloads without weights
/// compute them first).
template <class T, std::size_t Particles, std::size_t Landmarks>
struct FastSlam {
  static_assert(Particles >= 1 && Landmarks >= 1, "at least one particle and one landmark");
  using C = fastslam::Constants<T>;
  using ParticleType = fastslam::Particle<T, Landmarks>;
  using Set = std::array<ParticleType, Particles>;
  using Weights = std::array<T, Particles>;
  static constexpr T kLogTwoPi = T(1.8378770664093453);  // ln 2 pi

  T range_sigma = T(0.1);                              // sigma_1 [m]
  T bearing_sigma = T(0.017453292519943295);           // sigma_2 [rad]
  T speed_sigma = T(0.05);                             // [m/s]
  T turn_rate_sigma = T(0.05);                         // [rad/s]
  std::uint64_t seed = 0;
  T new_landmark_likelihood = T(1e-3);                 // p0 [1/(m rad)]
  std::uint64_t step = 0;
  // per particle, the change of the log weight by the last observe call
  std::array<T, Particles> log_likelihood{};

  Set& particles() noexcept { return set_; }
  const Set& particles() const noexcept { return set_; }

  /// Every particle at (x, y, theta) without landmarks, equal weights; step 0.
  void reset(T x, T y, T theta) noexcept {
    for (ParticleType& p : set_) {
      p = ParticleType{};
      p.x = x;
      p.y = y;
      p.theta = theta;
    }
    log_likelihood.fill(T(0));
    step = 0;
  }

  /// Sample every pose from the velocity motion model; the step counter advances.
  void predict(T v, T omega, T dt) noexcept {
    const std::uint64_t key = fastslam::stream_key(seed, step);
    std::size_t m = 0;
    for (ParticleType& p : set_) {
      T first{}, second{}, old_cos{}, old_sin{};
      fastslam::normals_of_key<T>(key, m, 0, first, second);
      T speed = first * speed_sigma + v;
      const T turn = second * turn_rate_sigma + omega;
      const bool straight = std::fabs(turn) <= C::kStraightTurnRate;
      const T ratio = speed / (straight ? T(1) : turn);
      const T new_angle = turn * dt + p.theta;
      fastslam::heading(p, old_cos, old_sin);
      T new_sin{}, new_cos{};
      fastslam::sin_cos(new_angle, new_sin, new_cos);
      T step_x = (new_sin - old_sin) * ratio;
      T step_y = (old_cos - new_cos) * ratio;
      speed = speed * dt;
      if (straight) {
        step_x = old_cos * speed;
        step_y = old_sin * speed;
      }
      p.x = p.x + step_x;
      p.y = p.y + step_y;
      p.theta = fastslam::wrap(new_angle);
      // the wrap moves the angle by whole turns: its cos and sin stay those of new_angle
      p.heading_of = p.theta;
      p.heading_cos = new_cos;
      p.heading_sin = new_sin;
      ++m;
    }
    ++step;
  }

  /// Fuse an observation (distance [m], bearing [rad]) of landmark slot `slot`.
  void observe(T distance, T bearing, std::size_t slot) noexcept {
    observe_many(&distance, &bearing, &slot, 1);
  }

  /// Fuse `count` observations of distinct landmark slots at once: given the pose the
  /// landmark EKFs are independent, so this equals observing them one after another; each
  /// particle is visited once and takes one logarithm for all determinants.
  void observe_many(const T* distances, const T* bearings, const std::size_t* slots,
                    std::size_t count) noexcept {
    std::size_t m = 0;
    std::array<T, Landmarks> directions{};
    for (ParticleType& p : set_) {
      // the directions first: the EKF arithmetic below then runs in one stretch
      for (std::size_t j = 0; j < count; ++j) {
        const fastslam::Landmark<T>& l = p.landmarks[slots[j]];
        if (p.seen[slots[j]]) directions[j] = fastslam::atan2(l.y - p.y, l.x - p.x);
      }
      // innovations, then corrections: loops of short independent iterations, which the
      // processor overlaps (one iteration of everything is a single long dependency chain)
      for (std::size_t j = 0; j < count; ++j) {
        if (p.seen[slots[j]])
          innovation(p, p.landmarks[slots[j]], distances[j], bearings[j], directions[j],
                     innovations_[j]);
      }
      for (std::size_t j = 0; j < count; ++j)
        if (p.seen[slots[j]]) gain(innovations_[j]);
      fastslam::LogProduct<T> determinants{};
      T sum = T(0);
      for (std::size_t j = 0; j < count; ++j) {
        fastslam::Landmark<T>& l = p.landmarks[slots[j]];
        if (p.seen[slots[j]]) {
          const fastslam::Innovation<T>& n = innovations_[j];
          correct(l, n);
          sum += n.maha * T(-0.5) - kLogTwoPi;
          determinants.add(n.det);
        } else {
          initialise(p, l, distances[j], bearings[j]);
          p.seen[slots[j]] = true;
        }
      }
      // ln w = sum of -1/2 (ln det S + eps^T S^-1 eps) - ln 2 pi over the corrected ones
      log_likelihood[m] = sum + determinants.log() * T(-0.5);
      p.log_weight = p.log_weight + log_likelihood[m];
      ++m;
    }
  }

  /// Fuse an observation of an unidentified landmark, associated per particle.
  void observe_unknown(T distance, T bearing) noexcept {
    const T threshold = std::log(new_landmark_likelihood);
    std::size_t m = 0;
    for (ParticleType& p : set_) {
      T best_log = -C::kInfinity;
      std::size_t best = 0;
      std::size_t seen = 0;
      fastslam::Innovation<T> chosen{};
      for (std::size_t k = 0; k < Landmarks; ++k) {
        if (!p.seen[k]) continue;
        ++seen;
        fastslam::Innovation<T> n{};
        const fastslam::Landmark<T>& l = p.landmarks[k];
        innovation(p, l, distance, bearing, fastslam::atan2(l.y - p.y, l.x - p.x), n);
        gain(n);
        const T log_w = (std::log(n.det) + n.maha) * T(-0.5) - kLogTwoPi;
        if (log_w > best_log) {
          best_log = log_w;
          best = k;
          chosen = n;
        }
      }
      if (!(best_log < threshold)) {
        correct(p.landmarks[best], chosen);
        p.log_weight = p.log_weight + best_log;
        log_likelihood[m] = best_log;
      } else {
        p.log_weight = p.log_weight + threshold;
        log_likelihood[m] = threshold;
        if (seen < Landmarks) {
          initialise(p, p.landmarks[seen], distance, bearing);
          p.seen[seen] = true;
        }
      }
      ++m;
    }
  }

  /// The normalised weights w / sum w.
  void weights(Weights& out) const noexcept {
    T largest{}, total{};
    normalised(out, largest, total);
  }

  /// Store the weights normalised (as logarithms): ln w - (max + ln sum exp(ln w - max)).
  /// Returns the normalised weights (valid until the next call that changes weights).
  const Weights& normalise() noexcept {
    T largest{}, total{};
    normalised(work_, largest, total);
    const T shift = largest + std::log(total);
    for (ParticleType& p : set_) p.log_weight = p.log_weight - shift;
    return work_;
  }

  /// N_eff = 1 / sum w^2 of the normalised weights [particles].
  T effective_particles(const Weights& weights) const noexcept {
    T sum = T(0);
    for (T w : weights) sum += w * w;
    return T(1) / sum;
  }
  T effective_particles() noexcept {
    weights(work_);
    return effective_particles(work_);
  }

  /// The weighted mean pose, the heading by the circular mean.
  void estimate(T& x, T& y, T& theta, const Weights& weights) noexcept {
    T sx = T(0), sy = T(0), sc = T(0), ss = T(0);
    for (std::size_t m = 0; m < Particles; ++m) {
      ParticleType& p = set_[m];
      T cosine{}, sine{};
      fastslam::heading(p, cosine, sine);
      sx += weights[m] * p.x;
      sy += weights[m] * p.y;
      sc += weights[m] * cosine;
      ss += weights[m] * sine;
    }
    x = sx;
    y = sy;
    theta = std::atan2(ss, sc);
  }
  void estimate(T& x, T& y, T& theta) noexcept {
    weights(work_);
    estimate(x, y, theta, work_);
  }

  /// Systematic resampling with the uniform draw k = 2 of particle 0 at the current step.
  void resample_low_variance(const Weights& weights) noexcept {
    const T draw = fastslam::uniform<T>(seed, step, 0, 2);
    std::size_t i = 0;
    T cumulative = weights[0];
    for (std::size_t m = 0; m < Particles; ++m) {
      const T position = (T(m) + draw) / T(Particles);
      while (position > cumulative && i + 1 < Particles) {
        ++i;
        cumulative += weights[i];
      }
      sources_[m] = i;
    }
    copy_particles();
  }
  void resample_low_variance() noexcept {
    weights(work_);
    resample_low_variance(work_);
  }

  /// The rule of the book's example; true when a particle was replaced.
  bool resample_book(const Weights& weights) noexcept {
    T total = T(0);
    for (T w : weights) total += w;
    const T border = C::kSurvivorFraction * (total / T(Particles));
    std::size_t replaced = 0;
    T kept = T(0);
    for (std::size_t m = 0; m < Particles; ++m) {
      if (weights[m] >= border) {
        kept += weights[m];
      } else {
        ++replaced;
      }
    }
    for (std::size_t m = 0; m < Particles; ++m) sources_[m] = m;
    if (replaced > 0) {
      std::size_t given = 0;
      for (std::size_t m = 0; m < Particles; ++m) {
        copies_[m] = 0;
        remainder_[m] = -C::kInfinity;
        if (weights[m] < border) continue;
        const T quota = T(replaced) * weights[m] / kept;
        const T whole = std::floor(quota);
        copies_[m] = static_cast<std::size_t>(whole);
        remainder_[m] = quota - whole;
        given += copies_[m];
      }
      for (; given < replaced; ++given) {  // largest remainder, ties to the lower index
        std::size_t pick = Particles;
        for (std::size_t m = 0; m < Particles; ++m) {
          if (weights[m] >= border && (pick == Particles || remainder_[m] > remainder_[pick]))
            pick = m;
        }
        ++copies_[pick];
        remainder_[pick] = -C::kInfinity;
      }
      std::size_t source = 0;
      for (std::size_t m = 0; m < Particles; ++m) {
        if (weights[m] >= border) continue;
        while (copies_[source] == 0) ++source;
        sources_[m] = source;
        --copies_[source];
      }
      copy_particles();
    }
    for (ParticleType& p : set_) p.log_weight = T(0);
    return replaced > 0;
  }
  bool resample_book() noexcept {
    weights(work_);
    return resample_book(work_);
  }

 private:
  /// out = exp(ln w - max) / total; the largest log weight and the total.
  void normalised(Weights& out, T& largest, T& total) const noexcept {
    largest = set_[0].log_weight;
    for (const ParticleType& p : set_) largest = p.log_weight > largest ? p.log_weight : largest;
    total = T(0);
    for (std::size_t m = 0; m < Particles; ++m) {
      out[m] = std::exp(set_[m].log_weight - largest);
      total += out[m];
    }
    for (T& w : out) w = w / total;
  }

  /// `direction` is atan2(l.y - p.y, l.x - p.x) [rad].
  void innovation(const ParticleType& p, const fastslam::Landmark<T>& l, T distance,
                  T bearing, T direction, fastslam::Innovation<T>& n) const noexcept {
    const T d1 = l.x - p.x;
    const T d2 = l.y - p.y;
    const T q = d1 * d1 + d2 * d2;
    const T dist = std::sqrt(q);
    // corrected Jacobian (erratum 6.50-6.51): range row d/|d|, bearing row (-d2, d1)/|d|^2;
    // one division: 1/|d| = |d| / |d|^2, which agrees with Python to rounding
    const T inverse_q = T(1) / q;
    const T inverse_dist = dist * inverse_q;
    const T h11 = d1 * inverse_dist, h12 = d2 * inverse_dist;
    const T h21 = -(d2 * inverse_q), h22 = d1 * inverse_q;
    n.t11 = h11 * l.a + h12 * l.b;
    n.t12 = h11 * l.b + h12 * l.c;
    n.t21 = h21 * l.a + h22 * l.b;
    n.t22 = h21 * l.b + h22 * l.c;
    const T s11 = (n.t11 * h11 + n.t12 * h12) + range_sigma * range_sigma;
    const T s12 = n.t11 * h21 + n.t12 * h22;
    const T s22 = (n.t21 * h21 + n.t22 * h22) + bearing_sigma * bearing_sigma;
    n.det = s11 * s22 - s12 * s12;
    n.e1 = distance - dist;
    n.e2 = fastslam::wrap((bearing + p.theta) - direction);
    n.s11 = s11;
    n.s12 = s12;
    n.s22 = s22;
  }

  /// K = (H Sigma)^T S^-1 and eps^T S^-1 eps from innovation()'s S.
  static void gain(fastslam::Innovation<T>& n) noexcept {
    const T s11 = n.s11, s12 = n.s12, s22 = n.s22;
    // S^-1 (erratum 6.53: the inverse) and K = (H Sigma)^T S^-1
    const T inverse = T(1) / n.det;
    const T i11 = s22 * inverse, i12 = s12 * inverse, i22 = s11 * inverse;
    n.k11 = n.t11 * i11 - n.t21 * i12;
    n.k12 = n.t21 * i22 - n.t11 * i12;
    n.k21 = n.t12 * i11 - n.t22 * i12;
    n.k22 = n.t22 * i22 - n.t12 * i12;
    const T w1 = i11 * n.e1 - i12 * n.e2, w2 = i22 * n.e2 - i12 * n.e1;
    n.maha = n.e1 * w1 + n.e2 * w2;
  }

  static void correct(fastslam::Landmark<T>& l, const fastslam::Innovation<T>& n) noexcept {
    const T x = (n.k11 * n.e1 + n.k12 * n.e2) + l.x;
    const T y = (n.k21 * n.e1 + n.k22 * n.e2) + l.y;
    const T a = l.a - (n.k11 * n.t11 + n.k12 * n.t21);
    const T c = l.c - (n.k21 * n.t12 + n.k22 * n.t22);
    // K (H Sigma) is symmetric: one off-diagonal term, stored for both
    const T b = l.b - (n.k11 * n.t12 + n.k12 * n.t22);
    l = fastslam::Landmark<T>{x, y, a, b, c};
  }

  void initialise(const ParticleType& p, fastslam::Landmark<T>& l, T distance,
                  T bearing) const noexcept {
    T sine{}, cosine{};
    fastslam::sin_cos(bearing + p.theta, sine, cosine);
    const T along = range_sigma * range_sigma;
    const T across = distance * distance * (bearing_sigma * bearing_sigma);
    l.x = cosine * distance + p.x;
    l.y = sine * distance + p.y;
    l.a = cosine * cosine * along + sine * sine * across;
    l.c = sine * sine * along + cosine * cosine * across;
    l.b = cosine * sine * along - cosine * sine * across;
  }

  /// Particle m becomes particle sources_[m], in place. The sources are nondecreasing (low
  /// variance) or copy themselves (the book's rule), so a particle read has not been
  /// overwritten yet: first those taken from a later index, in ascending order, then those
  /// taken from an earlier one, in descending order.
  void copy_particles() noexcept {
    for (std::size_t m = 0; m < Particles; ++m)
      if (sources_[m] > m) set_[m] = set_[sources_[m]];
    for (std::size_t m = Particles; m-- > 0;)
      if (sources_[m] < m) set_[m] = set_[sources_[m]];
    for (ParticleType& p : set_) p.log_weight = T(0);
  }

  Set set_{};
  std::array<fastslam::Innovation<T>, Landmarks> innovations_{};
  Weights work_{};
  std::array<T, Particles> remainder_{};
  std::array<std::size_t, Particles> sources_{};
  std::array<std::size_t, Particles> copies_{};
};

/// Network module slam.fastslam: (v, omega, ranges[O], bearings[O], ids[O]) ->
/// (x, y, theta, landmark_x[L], landmark_y[L], effective_particles). Template arguments in
/// the signature's size order: observations, particles, landmarks. The module holds two
/// particle sets of Particles * (5 Landmarks + 4) numbers: give it static storage when large.
template <class T, std::size_t Observations, std::size_t Particles, std::size_t Landmarks>
struct FastSlamModule {
  static constexpr std::size_t kInputs = 2 + 3 * Observations;
  static constexpr std::size_t kOutputs = 4 + 2 * Landmarks;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  using C = fastslam::Constants<T>;
  struct Params {
    T range_sigma = T(0.1);                       // [m]
    T bearing_sigma = T(0.017453292519943295);    // [rad]
    T speed_sigma = T(0.05);                      // [m/s]
    T turn_rate_sigma = T(0.05);                  // [rad/s]
    T seed = T(0);                                // whole number
    T association = T(0);                         // 0 known, 1 unknown
    T new_landmark_likelihood = T(1e-3);          // p0 [1/(m rad)]
    T resampling = T(0);                          // 0 low variance, 1 the book's rule
    T start_x = T(0);                             // [m]
    T start_y = T(0);                             // [m]
    T start_theta = T(0);                         // [rad]
  };
  Params params{};

  void reset() noexcept { started_ = false; }

  void step(const Inputs& in, T dt, Outputs& out) noexcept {
    FastSlam<T, Particles, Landmarks>& slam = filter_;
    slam.range_sigma = params.range_sigma;
    slam.bearing_sigma = params.bearing_sigma;
    slam.speed_sigma = params.speed_sigma;
    slam.turn_rate_sigma = params.turn_rate_sigma;
    slam.seed = static_cast<std::uint64_t>(params.seed);
    slam.new_landmark_likelihood = params.new_landmark_likelihood;
    if (!started_) {
      slam.reset(params.start_x, params.start_y, params.start_theta);
      started_ = true;
    }
    const T v = in[0], omega = in[1];
    if (std::isfinite(v) && std::isfinite(omega)) {
      slam.predict(v, omega, dt);
    } else {
      ++slam.step;
    }
    const bool unknown = params.association >= T(0.5);
    taken_.fill(false);
    std::size_t size = 0;
    for (std::size_t j = 0; j < Observations; ++j) {
      const T distance = in[2 + j];
      const T bearing = in[2 + Observations + j];
      const T id = in[2 + 2 * Observations + j];
      if (!(distance >= T(0) && distance < C::kInfinity && std::isfinite(bearing))) continue;
      if (unknown) {
        slam.observe_unknown(distance, bearing);
      } else if (id >= T(0) && id < T(Landmarks) && id == std::floor(id)) {
        // batches of distinct landmarks, as the Python skill fuses them
        const std::size_t slot = static_cast<std::size_t>(id);
        if (taken_[slot]) {
          slam.observe_many(distances_.data(), bearings_.data(), slots_.data(), size);
          taken_.fill(false);
          size = 0;
        }
        distances_[size] = distance;
        bearings_[size] = bearing;
        slots_[size] = slot;
        taken_[slot] = true;
        ++size;
      }
    }
    if (size > 0) slam.observe_many(distances_.data(), bearings_.data(), slots_.data(), size);
    const auto& weights = slam.normalise();
    slam.estimate(out[0], out[1], out[2], weights);
    write_map(unknown, weights, out);
    const T effective = slam.effective_particles(weights);
    out[3 + 2 * Landmarks] = effective;
    if (params.resampling >= T(0.5)) {
      slam.resample_book(weights);
    } else if (effective < T(0.5) * T(Particles)) {
      slam.resample_low_variance(weights);
    }
  }

  const FastSlam<T, Particles, Landmarks>& filter() const noexcept { return filter_; }

 private:
  void write_map(bool unknown, const std::array<T, Particles>& weights,
                 Outputs& out) noexcept {
    const auto& set = filter_.particles();
    if (unknown) {
      std::size_t heaviest = 0;
      for (std::size_t m = 1; m < Particles; ++m)
        if (weights[m] > weights[heaviest]) heaviest = m;
      for (std::size_t k = 0; k < Landmarks; ++k) {
        const bool seen = set[heaviest].seen[k];
        out[3 + k] = seen ? set[heaviest].landmarks[k].x : C::kNaN;
        out[3 + Landmarks + k] = seen ? set[heaviest].landmarks[k].y : C::kNaN;
      }
      return;
    }
    for (std::size_t k = 0; k < Landmarks; ++k) {
      T weight = T(0), sx = T(0), sy = T(0);
      for (std::size_t m = 0; m < Particles; ++m) {
        if (!set[m].seen[k]) continue;
        weight += weights[m];
        sx += weights[m] * set[m].landmarks[k].x;
        sy += weights[m] * set[m].landmarks[k].y;
      }
      out[3 + k] = weight == T(0) ? C::kNaN : sx / weight;
      out[3 + Landmarks + k] = weight == T(0) ? C::kNaN : sy / weight;
    }
  }

  FastSlam<T, Particles, Landmarks> filter_{};
  std::array<T, Observations> distances_{}, bearings_{};
  std::array<std::size_t, Observations> slots_{};
  std::array<bool, Landmarks> taken_{};
  bool started_ = false;
};

}  // namespace skills
}  // namespace ib2c
