// Supervision skills of ib2c.library.behaviours.skills_supervision (book 8.3.5, behaviour
// signal usage), header-only C++17.
//
// As in behaviours.hpp, each skill splits its work into transfer, target_rating (which reads
// the state the previous cycle left and this cycle's inputs, never dt or iota: principle 3),
// activity (a = iota * r, principles 1 and 2) and commit (the state update after the cycle's
// values are computed). The operations are those of the Python classes in the same order
// (ib2c.library.mathfn <-> ib2c/math.hpp). Nothing allocates: the oscillation detector's
// ring of switch times is a std::array of Switches elements.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "ib2c/math.hpp"

namespace ib2c {
namespace skills {

/// The second largest of four values.
template <class T>
T second_largest(T a, T b, T c, T d) noexcept {
  return math::maximum(math::minimum(math::maximum(a, b), math::maximum(c, d)),
                       math::maximum(math::minimum(a, b), math::minimum(c, d)));
}

/// Deadlock detection: two of four activities at or above activity_threshold while the robot
/// neither drives nor turns, for detection_time; the full rating then held for hold_time.
template <class T>
struct DeadlockDetection {
  static constexpr std::size_t kInputs = 6;   // four activities, speed [m/s], turn_rate [rad/s]
  static constexpr std::size_t kOutputs = 1;  // hold_remaining [s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T activity_threshold = T(0.5);    // [1]
    T speed_tolerance = T(0.02);      // [m/s]
    T turn_rate_tolerance = T(0.05);  // [rad/s]
    T detection_time = T(1.0);        // [s]
    T hold_time = T(2.0);             // [s]
  };
  Params params{};
  T stuck_time = T(0);      // [s] stuck before this cycle
  T hold_remaining = T(0);  // [s]

  void reset() noexcept { stuck_time = hold_remaining = T(0); }
  bool is_stuck(const Inputs& in) const noexcept {
    const T conflict = second_largest(in[0], in[1], in[2], in[3]);
    return conflict >= params.activity_threshold &&
           math::absolute(in[4]) <= params.speed_tolerance &&
           math::absolute(in[5]) <= params.turn_rate_tolerance;
  }
  void transfer(const Inputs& /*in*/, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    out[0] = hold_remaining;
  }
  T target_rating(const Inputs& in) const noexcept {
    if (hold_remaining > T(0)) return T(1);
    if (is_stuck(in)) return math::minimum(math::div(stuck_time, params.detection_time), T(1));
    return T(0);
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
  void commit(const Inputs& in, T /*iota*/, T dt) noexcept {
    if (hold_remaining > T(0)) {
      hold_remaining = math::maximum(hold_remaining - dt, T(0));
      stuck_time = T(0);
    } else if (!is_stuck(in)) {
      stuck_time = T(0);
    } else if (stuck_time >= params.detection_time) {
      hold_remaining = params.hold_time;
      stuck_time = T(0);
    } else {
      stuck_time += dt;
    }
  }
};

/// Oscillation detection: the switches of a signal between above level + band and below
/// level - band within the last window seconds, kept in a ring of Switches times.
template <class T, std::size_t Switches>
struct OscillationDetection {
  static_assert(Switches >= 1, "the ring holds at least one switch");
  static constexpr std::size_t kInputs = 1;   // signal [1]
  static constexpr std::size_t kOutputs = 1;  // frequency [Hz]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T level = T(0.0);   // [1]
    T band = T(0.05);   // [1]
    T window = T(2.0);  // [s]
  };
  Params params{};
  std::array<T, Switches> times{};  // [s] of the kept switches
  std::size_t head = 0;             // where the next switch is written
  std::size_t stored = 0;
  T side = T(0);   // +1 high, -1 low, 0 not yet known
  T clock = T(0);  // [s] since the reset, at the start of this cycle

  void reset() noexcept {
    head = stored = 0;
    side = clock = T(0);
  }
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    out[0] = T(count(in)) / (T(2) * params.window);
  }
  T target_rating(const Inputs& in) const noexcept {
    return math::minimum(T(count(in)) / T(Switches), T(1));
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
  void commit(const Inputs& in, T /*iota*/, T dt) noexcept {
    const T now = side_of(in[0]);
    if (now != side && side != T(0)) {
      times[head] = clock;
      head = (head + 1) % Switches;
      stored = stored + 1 < Switches ? stored + 1 : Switches;
    }
    side = now;
    clock += dt;
  }

 private:
  T side_of(T value) const noexcept {
    if (value > params.level + params.band) return T(1);
    if (value < params.level - params.band) return T(-1);
    return side;
  }
  std::size_t count(const Inputs& in) const noexcept {
    const T now = side_of(in[0]);
    std::size_t n = now != side && side != T(0) ? 1 : 0;
    const T start = clock - params.window;
    for (std::size_t i = 0; i < stored; ++i)
      if (times[i] >= start) ++n;
    return n;
  }
};

/// Risk determination: the hazard max(a * r) of three hazard detecting behaviours through a
/// first-order lag; rating ramp(risk, tolerated_risk, critical_risk).
template <class T>
struct RiskSupervision {
  static constexpr std::size_t kInputs = 6;   // (activity, rating) of three behaviours
  static constexpr std::size_t kOutputs = 2;  // risk [1], speed_limit [m/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T time_constant = T(1.0);   // [s]
    T tolerated_risk = T(0.2);  // [1]
    T critical_risk = T(0.6);   // [1]
    T max_speed = T(0.5);       // [m/s]
  };
  Params params{};
  T risk = T(0);

  void reset() noexcept { risk = T(0); }
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    out[0] = risk;
    out[1] = params.max_speed * (T(1) - target_rating(in));
  }
  T target_rating(const Inputs& /*in*/) const noexcept {
    return math::ramp(risk, params.tolerated_risk, params.critical_risk);
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
  void commit(const Inputs& in, T /*iota*/, T dt) noexcept {
    const T hazard =
        math::maximum(math::maximum(in[0] * in[1], in[2] * in[3]), in[4] * in[5]);
    if (hazard == hazard) {
      const T gain = T(1) - std::exp(-dt / params.time_constant);
      risk += gain * (hazard - risk);
    }
  }
};

/// Effort: a budget drained by the load sum(a * r) of four current supervising behaviours
/// beyond sustainable_load, in endurance seconds per motor of overload; rating the budget used.
template <class T>
struct EffortSupervision {
  static constexpr std::size_t kInputs = 8;   // (activity, rating) of four behaviours
  static constexpr std::size_t kOutputs = 2;  // effort [1], load [1]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T sustainable_load = T(1.0);  // [1] in full motors
    T endurance = T(10.0);        // [s]
  };
  Params params{};
  T effort = T(0);

  void reset() noexcept { effort = T(0); }
  static T load(const Inputs& in) noexcept {
    return in[0] * in[1] + in[2] * in[3] + in[4] * in[5] + in[6] * in[7];
  }
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    out[0] = effort;
    out[1] = load(in);
  }
  T target_rating(const Inputs& /*in*/) const noexcept { return effort; }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
  void commit(const Inputs& in, T /*iota*/, T dt) noexcept {
    const T current = load(in);
    if (current == current) {
      const T change = dt * (current - params.sustainable_load) / params.endurance;
      effort = math::clamp(effort + change, T(0), T(1));
    }
  }
};

}  // namespace skills
}  // namespace ib2c
