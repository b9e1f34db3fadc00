// Behaviour skills of ib2c.library.behaviours.reactive, header-only C++17.
//
// Each skill splits its work as the Python class does: transfer (the output vector),
// target_rating (which never sees the activation, principle 3) and activity (a = iota * r,
// so 0 <= a <= iota and a = 0 at r = 0, principles 1 and 2). The operations are the same
// as in Python (ib2c.library.mathfn <-> ib2c/math.hpp) in the same order, so doubles agree to
// the last bit. Nothing allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "ib2c/math.hpp"

namespace ib2c {
namespace skills {

/// Operations of the expression language shared with generated code (ib2c/math.hpp).
template <class T>
struct Shaping {
  // An undirected line's direction into (-pi/2, pi/2]: wrap_angle(2 psi) / 2.
  static T line_angle(T angle) noexcept { return math::wrap_angle(T(2) * angle) / T(2); }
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
    const T bearing = math::wrap_angle(in[0]);
    out[0] = params.omega_max * math::clamp(math::div(bearing, params.beta_max), T(-1), T(1));
  }
  T target_rating(const Inputs& in) const noexcept {
    const T magnitude = math::absolute(math::wrap_angle(in[0]));
    return math::minimum(math::div(magnitude, params.beta_max), T(1));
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
    return math::ramp(in[0], params.d_slow, params.d_stop);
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
    const T angle = Shaping<T>::line_angle(in[1]);
    const T command = params.side * params.k_distance * error + params.k_angle * angle;
    out[0] = math::clamp(command, -params.omega_max, params.omega_max);
  }
  T target_rating(const Inputs& in) const noexcept {
    const T distance_part =
        math::div(math::absolute(in[0] - params.d_target), params.distance_tolerance);
    const T angle_part =
        math::div(math::absolute(Shaping<T>::line_angle(in[1])), params.angle_tolerance);
    return math::minimum(math::maximum(distance_part, angle_part), T(1));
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
    const T nearest = math::minimum(math::minimum(in[0], in[1]), in[2]);
    return math::ramp(nearest, params.stop_distance + params.margin,
                            params.stop_distance);
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
};

}  // namespace skills
}  // namespace ib2c
