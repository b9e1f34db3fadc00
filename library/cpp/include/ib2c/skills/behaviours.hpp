// Behaviour skills of ib2c.library.behaviours.reactive, header-only C++17.
//
// Each skill splits its work as the Python class does: transfer (the output vector),
// target_rating (which never sees the activation, principle 3) and activity (a = iota * r,
// so 0 <= a <= iota and a = 0 at r = 0, principles 1 and 2). The operations are the same
// as in Python and in the same order, so doubles agree to the last bit. Nothing allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace ib2c {
namespace skills {

/// Shaping functions of the expression language (spec 3.1).
template <class T>
struct Shaping {
  static constexpr T kPi = T(3.141592653589793238462643383279502884L);

  static T clamp(T value, T low, T high) noexcept {
    if (value < low) return low;
    if (value > high) return high;
    return value;
  }

  // 0 at start, 1 at end, clamped; a step at start when start == end.
  static T ramp(T value, T start, T end) noexcept {
    if (start == end) return value < start ? T(0) : T(1);
    return clamp((value - start) / (end - start), T(0), T(1));
  }

  // Into (-pi, pi]; std::remainder is exact, as is Python's math.remainder.
  static T wrap_angle(T angle) noexcept {
    const T wrapped = std::remainder(angle, T(2) * kPi);
    return wrapped == -kPi ? kPi : wrapped;
  }

  // An undirected line's direction into [-pi/2, pi/2].
  static T wrap_half_angle(T angle) noexcept { return std::remainder(angle, kPi); }

  // min as Python's builtin: keeps the first argument unless the second is smaller.
  static T min2(T first, T second) noexcept { return second < first ? second : first; }
  static T max2(T first, T second) noexcept { return second > first ? second : first; }
};

/// Turn to object (book 8.3.1): omega = omega_max * clamp(beta / beta_max, -1, 1).
template <class T>
struct TurnToBearing {
  static constexpr std::size_t kInputs = 1;   // bearing [rad]
  static constexpr std::size_t kOutputs = 1;  // omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T beta_max = T(0.8);   // [rad]
    T omega_max = T(1.0);  // [rad/s]
  };
  Params params{};

  void reset() noexcept {}
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    const T bearing = Shaping<T>::wrap_angle(in[0]);
    out[0] = params.omega_max * Shaping<T>::clamp(bearing / params.beta_max, T(-1), T(1));
  }
  T target_rating(const Inputs& in) const noexcept {
    return Shaping<T>::min2(std::fabs(Shaping<T>::wrap_angle(in[0])) / params.beta_max, T(1));
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
};

/// Standstill with a rating ramping from 0 at d_slow to 1 at d_stop.
template <class T>
struct StopAtDistance {
  static constexpr std::size_t kInputs = 1;   // distance [m]
  static constexpr std::size_t kOutputs = 1;  // v [m/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T d_stop = T(0.3);  // [m]
    T d_slow = T(1.0);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void transfer(const Inputs& /*in*/, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    out[0] = T(0);
  }
  T target_rating(const Inputs& in) const noexcept {
    return Shaping<T>::ramp(in[0], params.d_slow, params.d_stop);
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
};

/// Wall following: omega = clamp(side*k_distance*e + k_angle*psi, +-omega_max).
template <class T>
struct KeepWallDistance {
  static constexpr std::size_t kInputs = 2;   // wall_distance [m], wall_angle [rad]
  static constexpr std::size_t kOutputs = 1;  // omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T d_target = T(0.5);            // [m]
    T side = T(1.0);                // +1 wall on the left, -1 on the right
    T k_distance = T(2.0);          // [rad/(m s)]
    T k_angle = T(1.5);             // [1/s]
    T omega_max = T(1.0);           // [rad/s]
    T distance_tolerance = T(0.2);  // [m]
    T angle_tolerance = T(0.5);     // [rad]
  };
  Params params{};

  void reset() noexcept {}
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    const T error = in[0] - params.d_target;
    const T angle = Shaping<T>::wrap_half_angle(in[1]);
    const T command = params.side * params.k_distance * error + params.k_angle * angle;
    out[0] = Shaping<T>::clamp(command, -params.omega_max, params.omega_max);
  }
  T target_rating(const Inputs& in) const noexcept {
    const T distance_part = std::fabs(in[0] - params.d_target) / params.distance_tolerance;
    const T angle_part = std::fabs(Shaping<T>::wrap_half_angle(in[1])) / params.angle_tolerance;
    return Shaping<T>::min2(Shaping<T>::max2(distance_part, angle_part), T(1));
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
};

/// Emergency stop from the safety fence's sector distances (left, front, right).
template <class T>
struct EmergencyStop {
  static constexpr std::size_t kInputs = 3;   // distance_left, distance_front, distance_right [m]
  static constexpr std::size_t kOutputs = 1;  // v [m/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T stop_distance = T(0.3);  // [m]
    T margin = T(0.1);         // [m]
  };
  Params params{};

  void reset() noexcept {}
  void transfer(const Inputs& /*in*/, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    out[0] = T(0);
  }
  T target_rating(const Inputs& in) const noexcept {
    const T nearest = Shaping<T>::min2(Shaping<T>::min2(in[0], in[1]), in[2]);
    return Shaping<T>::ramp(nearest, params.stop_distance + params.margin,
                            params.stop_distance);
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
};

}  // namespace skills
}  // namespace ib2c
