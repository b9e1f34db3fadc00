// FastSLAM 1.0 for a range-bearing sensor (book 6.3.2-6.3.5), header-only C++17.
//
// Mirrors ib2c.library.slam.fastslam (the filter) and ib2c.library.slam.skills_fastslam (the
// network module slam.fastslam) operation for operation, particle by particle:
//   - noise: splitmix64 of (seed, step, particle, k) -> uniform (0, 1) -> Box-Muller, so the
//     same seed gives the same particles as the vectorised Python filter;
//   - motion: velocity model, speed v + speed_sigma n and turn rate omega + turn_rate_sigma n',
//     along the arc (a straight line below 1e-9 rad/s), heading wrapped into (-pi, pi];
//   - first sighting: mu = s + r (cos, sin)(theta + b), Sigma = G R G^T (6.46-6.47), weight
//     unchanged;
//   - known landmark: corrected Jacobian (range row d/|d|, erratum 6.50-6.51),
//     S = H Sigma H^T + R, K = Sigma H^T S^-1, weight exp(-eps^T S^-1 eps / 2) / (2 pi sqrt det S)
//     with the inverse (erratum 6.53), Sigma kept symmetric; weights kept as logarithms;
//   - unknown association: per particle the seen landmark of largest likelihood, a new one in
//     the first free slot below new_landmark_likelihood (weight times that threshold);
//   - resampling: low-variance, or the book's rule (keep >= 3/4 of the mean weight, copies by
//     largest remainder).
// Storage is std::array sized by the template arguments (two particle sets, for resampling);
// nothing allocates, every function is noexcept.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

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

/// Uniform draw in (0, 1) of the counters (seed, step, particle, k).
template <class T>
T uniform(std::uint64_t seed, std::uint64_t step, std::uint64_t particle,
          std::uint64_t k) noexcept {
  const std::uint64_t h =
      splitmix64(splitmix64(splitmix64(splitmix64(seed) ^ step) ^ particle) ^ k);
  return (static_cast<T>(h >> 11) + T(0.5)) * T(1.1102230246251565e-16);  // 2^-53
}

/// Normal pair j of (seed, step, particle) by Box-Muller from k = 2j, 2j + 1: both outputs,
/// rho cos(2 pi u2) and rho sin(2 pi u2), rho = sqrt(-2 ln u1).
template <class T>
void normals(std::uint64_t seed, std::uint64_t step, std::uint64_t particle, std::uint64_t j,
             T& first, T& second) noexcept {
  const T radius = std::sqrt(std::log(uniform<T>(seed, step, particle, 2 * j)) * T(-2));
  const T angle = uniform<T>(seed, step, particle, 2 * j + 1) * Constants<T>::kTwoPi;
  first = std::cos(angle) * radius;
  second = std::sin(angle) * radius;
}

/// (-pi, pi] by a ceiling: a - 2 pi ceil((a - pi) / 2 pi).
template <class T>
T wrap(T angle) noexcept {
  using C = Constants<T>;
  return angle - std::ceil((angle - C::kPi) / C::kTwoPi) * C::kTwoPi;
}

/// One landmark EKF: mean (x, y) and symmetric covariance [[a, b], [b, c]].
template <class T>
struct Landmark {
  T x{}, y{}, a{}, b{}, c{};
};

/// One particle: a pose, its log weight and one EKF per landmark slot.
template <class T, std::size_t Landmarks>
struct Particle {
  T x{}, y{}, theta{}, log_weight{};
  std::array<Landmark<T>, Landmarks> landmarks{};
  std::array<bool, Landmarks> seen{};
};

/// The innovation of one observation against one landmark (6.48-6.53).
template <class T>
struct Innovation {
  T t11{}, t12{}, t21{}, t22{}, s11{}, s12{}, s22{}, det{}, e1{}, e2{}, log_likelihood{};
};

}  // namespace fastslam

/// The particle set of FastSLAM 1.0 (the Python class ib2c.library.slam.fastslam.FastSlam).
template <class T, std::size_t Particles, std::size_t Landmarks>
struct FastSlam {
  static_assert(Particles >= 1 && Landmarks >= 1, "at least one particle and one landmark");
  using C = fastslam::Constants<T>;
  using ParticleType = fastslam::Particle<T, Landmarks>;
  using Set = std::array<ParticleType, Particles>;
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

  Set& particles() noexcept { return sets_[current_]; }
  const Set& particles() const noexcept { return sets_[current_]; }

  /// Every particle at (x, y, theta) without landmarks, equal weights; step 0.
  void reset(T x, T y, T theta) noexcept {
    for (ParticleType& p : particles()) {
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
    std::size_t m = 0;
    for (ParticleType& p : particles()) {
      T first{}, second{};
      fastslam::normals<T>(seed, step, m, 0, first, second);
      T speed = first * speed_sigma + v;
      const T turn = second * turn_rate_sigma + omega;
      const bool straight = std::fabs(turn) <= C::kStraightTurnRate;
      const T ratio = speed / (straight ? T(1) : turn);
      const T new_angle = turn * dt + p.theta;
      const T old_sin = std::sin(p.theta), old_cos = std::cos(p.theta);
      T step_x = (std::sin(new_angle) - old_sin) * ratio;
      T step_y = (old_cos - std::cos(new_angle)) * ratio;
      speed = speed * dt;
      if (straight) {
        step_x = old_cos * speed;
        step_y = old_sin * speed;
      }
      p.x = p.x + step_x;
      p.y = p.y + step_y;
      p.theta = fastslam::wrap(new_angle);
      ++m;
    }
    ++step;
  }

  /// Fuse an observation (distance [m], bearing [rad]) of landmark slot `slot`.
  void observe(T distance, T bearing, std::size_t slot) noexcept {
    std::size_t m = 0;
    for (ParticleType& p : particles()) {
      fastslam::Landmark<T>& l = p.landmarks[slot];
      if (p.seen[slot]) {
        fastslam::Innovation<T> n{};
        innovation(p, l, distance, bearing, n);
        correct(l, n);
        p.log_weight = p.log_weight + n.log_likelihood;
        log_likelihood[m] = n.log_likelihood;
      } else {
        initialise(p, l, distance, bearing);
        p.seen[slot] = true;
        log_likelihood[m] = T(0);
      }
      ++m;
    }
  }

  /// Fuse an observation of an unidentified landmark, associated per particle.
  void observe_unknown(T distance, T bearing) noexcept {
    const T threshold = std::log(new_landmark_likelihood);
    std::size_t m = 0;
    for (ParticleType& p : particles()) {
      T best_log = -C::kInfinity;
      std::size_t best = 0;
      std::size_t seen = 0;
      fastslam::Innovation<T> chosen{};
      for (std::size_t k = 0; k < Landmarks; ++k) {
        if (!p.seen[k]) continue;
        ++seen;
        fastslam::Innovation<T> n{};
        innovation(p, p.landmarks[k], distance, bearing, n);
        if (n.log_likelihood > best_log) {
          best_log = n.log_likelihood;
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
  void weights(std::array<T, Particles>& out) const noexcept {
    const Set& set = particles();
    T largest = set[0].log_weight;
    for (const ParticleType& p : set) largest = p.log_weight > largest ? p.log_weight : largest;
    T total = T(0);
    for (std::size_t m = 0; m < Particles; ++m) {
      out[m] = std::exp(set[m].log_weight - largest);
      total += out[m];
    }
    for (T& w : out) w = w / total;
  }

  /// Store the weights normalised (as logarithms).
  void normalise() noexcept {
    weights(work_);
    for (std::size_t m = 0; m < Particles; ++m) particles()[m].log_weight = std::log(work_[m]);
  }

  /// N_eff = 1 / sum w^2 of the normalised weights [particles].
  T effective_particles() noexcept {
    weights(work_);
    T sum = T(0);
    for (T w : work_) sum += w * w;
    return T(1) / sum;
  }

  /// The weighted mean pose, the heading by the circular mean.
  void estimate(T& x, T& y, T& theta) noexcept {
    weights(work_);
    T sx = T(0), sy = T(0), sc = T(0), ss = T(0);
    for (std::size_t m = 0; m < Particles; ++m) {
      const ParticleType& p = particles()[m];
      sx += work_[m] * p.x;
      sy += work_[m] * p.y;
      sc += work_[m] * std::cos(p.theta);
      ss += work_[m] * std::sin(p.theta);
    }
    x = sx;
    y = sy;
    theta = std::atan2(ss, sc);
  }

  /// Systematic resampling with the uniform draw k = 2 of particle 0 at the current step.
  void resample_low_variance() noexcept {
    weights(work_);
    const T draw = fastslam::uniform<T>(seed, step, 0, 2);
    std::size_t i = 0;
    T cumulative = work_[0];
    for (std::size_t m = 0; m < Particles; ++m) {
      const T position = (T(m) + draw) / T(Particles);
      while (position > cumulative && i + 1 < Particles) {
        ++i;
        cumulative += work_[i];
      }
      sources_[m] = i;
    }
    copy_particles();
  }

  /// The rule of the book's example; true when a particle was replaced.
  bool resample_book() noexcept {
    weights(work_);
    T total = T(0);
    for (T w : work_) total += w;
    const T border = C::kSurvivorFraction * (total / T(Particles));
    std::size_t replaced = 0;
    T kept = T(0);
    for (std::size_t m = 0; m < Particles; ++m) {
      if (work_[m] >= border) {
        kept += work_[m];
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
        if (work_[m] < border) continue;
        const T quota = T(replaced) * work_[m] / kept;
        const T whole = std::floor(quota);
        copies_[m] = static_cast<std::size_t>(whole);
        remainder_[m] = quota - whole;
        given += copies_[m];
      }
      for (; given < replaced; ++given) {  // largest remainder, ties to the lower index
        std::size_t pick = Particles;
        for (std::size_t m = 0; m < Particles; ++m) {
          if (work_[m] >= border && (pick == Particles || remainder_[m] > remainder_[pick]))
            pick = m;
        }
        ++copies_[pick];
        remainder_[pick] = -C::kInfinity;
      }
      std::size_t source = 0;
      for (std::size_t m = 0; m < Particles; ++m) {
        if (work_[m] >= border) continue;
        while (copies_[source] == 0) ++source;
        sources_[m] = source;
        --copies_[source];
      }
      copy_particles();
    }
    for (ParticleType& p : particles()) p.log_weight = T(0);
    return replaced > 0;
  }

 private:
  void innovation(const ParticleType& p, const fastslam::Landmark<T>& l, T distance,
                  T bearing, fastslam::Innovation<T>& n) const noexcept {
    const T d1 = l.x - p.x;
    const T d2 = l.y - p.y;
    const T q = d1 * d1 + d2 * d2;
    const T dist = std::sqrt(q);
    // corrected Jacobian (erratum 6.50-6.51): range row d/|d|, bearing row (-d2, d1)/|d|^2;
    // reciprocals instead of divisions, which agrees with Python to rounding
    const T inverse_dist = T(1) / dist, inverse_q = T(1) / q;
    const T h11 = d1 * inverse_dist, h12 = d2 * inverse_dist;
    const T h21 = -(d2 * inverse_q), h22 = d1 * inverse_q;
    n.t11 = h11 * l.a + h12 * l.b;
    n.t12 = h11 * l.b + h12 * l.c;
    n.t21 = h21 * l.a + h22 * l.b;
    n.t22 = h21 * l.b + h22 * l.c;
    n.s11 = (n.t11 * h11 + n.t12 * h12) + range_sigma * range_sigma;
    n.s12 = n.t11 * h21 + n.t12 * h22;
    n.s22 = (n.t21 * h21 + n.t22 * h22) + bearing_sigma * bearing_sigma;
    n.det = n.s11 * n.s22 - n.s12 * n.s12;
    n.e1 = distance - dist;
    n.e2 = fastslam::wrap(bearing - (std::atan2(d2, d1) - p.theta));
    // eps^T S^-1 eps with the inverse (erratum 6.53)
    const T maha = ((n.e1 * n.e1 * n.s22 - n.e1 * n.e2 * n.s12 * T(2)) +
                    n.e2 * n.e2 * n.s11) / n.det;
    n.log_likelihood = (std::log(n.det) + maha) * T(-0.5) - kLogTwoPi;
  }

  static void correct(fastslam::Landmark<T>& l, const fastslam::Innovation<T>& n) noexcept {
    const T inverse_det = T(1) / n.det;
    const T k11 = (n.t11 * n.s22 - n.t21 * n.s12) * inverse_det;
    const T k21 = (n.t12 * n.s22 - n.t22 * n.s12) * inverse_det;
    const T k12 = (n.t21 * n.s11 - n.t11 * n.s12) * inverse_det;
    const T k22 = (n.t22 * n.s11 - n.t12 * n.s12) * inverse_det;
    const T x = (k11 * n.e1 + k12 * n.e2) + l.x;
    const T y = (k21 * n.e1 + k22 * n.e2) + l.y;
    const T a = l.a - (k11 * n.t11 + k12 * n.t21);
    const T c = l.c - (k21 * n.t12 + k22 * n.t22);
    const T b = ((k11 * n.t12 + k12 * n.t22) + (k21 * n.t11 + k22 * n.t21)) * T(-0.5) + l.b;
    l = fastslam::Landmark<T>{x, y, a, b, c};
  }

  void initialise(const ParticleType& p, fastslam::Landmark<T>& l, T distance,
                  T bearing) const noexcept {
    const T angle = p.theta + bearing;
    const T cosine = std::cos(angle);
    const T sine = std::sin(angle);
    const T along = range_sigma * range_sigma;
    const T across = bearing_sigma * bearing_sigma * distance * distance;
    l.x = cosine * distance + p.x;
    l.y = sine * distance + p.y;
    l.a = cosine * cosine * along + sine * sine * across;
    l.c = sine * sine * along + cosine * cosine * across;
    l.b = cosine * sine * along + cosine * sine * -across;
  }

  void copy_particles() noexcept {
    const std::size_t next = 1 - current_;
    for (std::size_t m = 0; m < Particles; ++m) sets_[next][m] = sets_[current_][sources_[m]];
    current_ = next;
    for (ParticleType& p : particles()) p.log_weight = T(0);
  }

  std::array<Set, 2> sets_{};
  std::size_t current_ = 0;
  std::array<T, Particles> work_{};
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
    for (std::size_t j = 0; j < Observations; ++j) {
      const T distance = in[2 + j];
      const T bearing = in[2 + Observations + j];
      const T id = in[2 + 2 * Observations + j];
      if (!(distance >= T(0) && distance < C::kInfinity && std::isfinite(bearing))) continue;
      if (unknown) {
        slam.observe_unknown(distance, bearing);
      } else if (id >= T(0) && id < T(Landmarks) && id == std::floor(id)) {
        slam.observe(distance, bearing, static_cast<std::size_t>(id));
      }
    }
    slam.normalise();
    slam.estimate(out[0], out[1], out[2]);
    write_map(unknown, out);
    const T effective = slam.effective_particles();
    out[3 + 2 * Landmarks] = effective;
    if (params.resampling >= T(0.5)) {
      slam.resample_book();
    } else if (effective < T(0.5) * T(Particles)) {
      slam.resample_low_variance();
    }
  }

  const FastSlam<T, Particles, Landmarks>& filter() const noexcept { return filter_; }

 private:
  void write_map(bool unknown, Outputs& out) noexcept {
    filter_.weights(weights_);
    const auto& set = filter_.particles();
    if (unknown) {
      std::size_t heaviest = 0;
      for (std::size_t m = 1; m < Particles; ++m)
        if (weights_[m] > weights_[heaviest]) heaviest = m;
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
        weight += weights_[m];
        sx += weights_[m] * set[m].landmarks[k].x;
        sy += weights_[m] * set[m].landmarks[k].y;
      }
      out[3 + k] = weight == T(0) ? C::kNaN : sx / weight;
      out[3 + Landmarks + k] = weight == T(0) ? C::kNaN : sy / weight;
    }
  }

  FastSlam<T, Particles, Landmarks> filter_{};
  std::array<T, Particles> weights_{};
  bool started_ = false;
};

}  // namespace skills
}  // namespace ib2c
