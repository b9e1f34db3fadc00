// Drive-kinematics modules of ib2c.library.kinematics (skills.py, skills_car.py,
// skills_steered.py, skills_omni.py), header-only C++17.
//
// kinematics.<kind>.inverse (actuation: body command -> limited actuator commands) and
// kinematics.<kind>.forward (sensing: measured actuator values -> body velocity) for every
// drive of kinematics_drives.hpp, with the same operations in the same order as the Python
// modules. Inverse modules count a non-finite body command as 0 (finite_or_zero), call the
// drive's inverse, then limit_commands: all wheel spin rates scaled together to
// max_wheel_rate (keeping the path's curvature), car-like steering clipped to +-max_steer
// (limits.py). Steered wheels keep their previous angle while their velocity vanishes; that
// memory lives in the module and reset() sets it to 0. Params are read each step, so live
// tuning takes effect at once; nothing allocates, nothing throws.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/kinematics_drives.hpp"

namespace ib2c {
namespace kinematics {

/// `value` when finite, else 0: a non-finite body command counts as no command.
template <class T>
T finite_or_zero(T value) noexcept {
  return std::isfinite(value) ? value : T(0);
}

/// Scale commands[spin_first .. spin_first + spin_count) together so that none exceeds
/// max_wheel_rate [rad/s] in magnitude (NaN entries are skipped when finding the peak), then
/// clip commands[steer_first .. steer_first + steer_count) to [-max_steer, max_steer] [rad].
/// Infinite limits change nothing. As limit_commands of limits.py.
template <class T, std::size_t N>
void limit_commands(std::array<T, N>& commands, std::size_t spin_first, std::size_t spin_count,
                    std::size_t steer_first, std::size_t steer_count, T max_wheel_rate,
                    T max_steer) noexcept {
  T peak = T(0);
  for (std::size_t k = spin_first; k < spin_first + spin_count; ++k) {
    const T magnitude = std::abs(commands[k]);
    if (magnitude > peak) peak = magnitude;
  }
  if (peak > max_wheel_rate) {
    const T scale = max_wheel_rate / peak;
    for (std::size_t k = spin_first; k < spin_first + spin_count; ++k) {
      commands[k] = commands[k] * scale;
    }
  }
  for (std::size_t k = steer_first; k < steer_first + steer_count; ++k) {
    commands[k] = std::min(std::max(commands[k], -max_steer), max_steer);
  }
}

namespace detail {

template <class T>
constexpr T no_limit() noexcept {
  return std::numeric_limits<T>::infinity();
}

template <class T>
constexpr T not_a_number() noexcept {
  return std::numeric_limits<T>::quiet_NaN();
}

// Sum of |p_i - c|^2 over the wheel positions, c their centroid, summed as
// SteeredWheels::forward does; 0 when all wheels coincide.
template <class T, std::size_t N>
T layout_spread(const std::array<T, N>& wheel_x, const std::array<T, N>& wheel_y) noexcept {
  T centre_x = T(0), centre_y = T(0);
  for (std::size_t i = 0; i < N; ++i) {
    centre_x += wheel_x[i];
    centre_y += wheel_y[i];
  }
  centre_x /= T(N);
  centre_y /= T(N);
  T spread = T(0);
  for (std::size_t i = 0; i < N; ++i) {
    const T dx = wheel_x[i] - centre_x, dy = wheel_y[i] - centre_y;
    spread += dx * dx + dy * dy;
  }
  return spread;
}

// The least-squares body velocity {vx, vy, omega} of steered wheels, NaN when all coincide.
template <class T, std::size_t N>
std::array<T, 3> steered_body_velocity(const SteeredWheels<T, N>& drive,
                                       const std::array<T, 2 * N>& in) noexcept {
  if (!(layout_spread(drive.wheel_x, drive.wheel_y) > T(0))) {
    return {not_a_number<T>(), not_a_number<T>(), not_a_number<T>()};
  }
  const BodyVelocity<T> body = drive.forward(in);
  return {body.vx, body.vy, body.omega};
}

// The Ackermann drives are built with a unit track width: it enters neither the centre-wheel
// commands nor the body velocity (as _CENTRE_TRACK_WIDTH in skills_car.py).
template <class T>
constexpr T centre_track_width() noexcept {
  return T(1);
}

}  // namespace detail

// ---- differential drive (book 2.2.1) --------------------------------------------------------

/// kinematics.differential.inverse: {v [m/s], omega [rad/s]} -> {left, right} [rad/s].
template <class T>
struct DifferentialInverseModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T track_width = T(0.5);                          // [m]
    T wheel_radius = T(0.1);                         // [m]
    T max_wheel_rate = detail::no_limit<T>();        // [rad/s]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const Differential<T> drive{params.track_width, params.wheel_radius};
    out = drive.inverse(finite_or_zero(in[0]), T(0), finite_or_zero(in[1]));
    limit_commands(out, 0, 2, 0, 0, params.max_wheel_rate, detail::no_limit<T>());
  }
};

/// kinematics.differential.forward: {left, right} [rad/s] -> {v [m/s], omega [rad/s]}.
template <class T>
struct DifferentialForwardModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T track_width = T(0.5);   // [m]
    T wheel_radius = T(0.1);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const Differential<T> drive{params.track_width, params.wheel_radius};
    const BodyVelocity<T> body = drive.forward(in);
    out = {body.vx, body.omega};
  }
};

// ---- Mecanum drive (book 2.2.3, eq. 2.21 re-derived) ----------------------------------------

/// kinematics.mecanum.inverse: {vx, vy [m/s], omega [rad/s]} ->
/// {front_left, front_right, rear_left, rear_right} [rad/s].
template <class T>
struct MecanumInverseModule {
  static constexpr std::size_t kInputs = 3;
  static constexpr std::size_t kOutputs = 4;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T half_length = T(0.3);                     // [m]
    T half_width = T(0.2);                      // [m]
    T wheel_radius = T(0.05);                   // [m]
    T max_wheel_rate = detail::no_limit<T>();   // [rad/s]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const Mecanum<T> drive{params.half_length, params.half_width, params.wheel_radius};
    out = drive.inverse(finite_or_zero(in[0]), finite_or_zero(in[1]), finite_or_zero(in[2]));
    limit_commands(out, 0, 4, 0, 0, params.max_wheel_rate, detail::no_limit<T>());
  }
};

/// kinematics.mecanum.forward: the four wheel rates [rad/s] -> {vx, vy [m/s], omega [rad/s]}.
template <class T>
struct MecanumForwardModule {
  static constexpr std::size_t kInputs = 4;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T half_length = T(0.3);    // [m]
    T half_width = T(0.2);     // [m]
    T wheel_radius = T(0.05);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const Mecanum<T> drive{params.half_length, params.half_width, params.wheel_radius};
    const BodyVelocity<T> body = drive.forward(in);
    out = {body.vx, body.vy, body.omega};
  }
};

// ---- tricycle (book 2.3.2) ------------------------------------------------------------------

/// kinematics.tricycle.inverse: {v [m/s], omega [rad/s]} -> {steer [rad], speed [rad/s]}.
template <class T>
struct TricycleInverseModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheelbase = T(0.5);                      // [m]
    T wheel_radius = T(0.1);                   // [m]
    T max_wheel_rate = detail::no_limit<T>();  // [rad/s]
    T max_steer = detail::no_limit<T>();       // [rad]
  };
  Params params{};

  void reset() noexcept { previous_steer_ = T(0); }
  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    Tricycle<T> drive{params.wheelbase, params.wheel_radius, previous_steer_};
    out = drive.inverse(finite_or_zero(in[0]), T(0), finite_or_zero(in[1]));
    previous_steer_ = drive.previous_steer;
    limit_commands(out, 1, 1, 0, 1, params.max_wheel_rate, params.max_steer);
  }

 private:
  T previous_steer_ = T(0);
};

/// kinematics.tricycle.forward: {steer [rad], speed [rad/s]} -> {v [m/s], omega [rad/s]}.
template <class T>
struct TricycleForwardModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheelbase = T(0.5);     // [m]
    T wheel_radius = T(0.1);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const Tricycle<T> drive{params.wheelbase, params.wheel_radius, T(0)};
    const BodyVelocity<T> body = drive.forward(in);
    out = {body.vx, body.omega};
  }
};

// ---- Ackermann and double Ackermann (book 2.3.3-2.3.4) --------------------------------------

namespace detail {

// Inverse of a car with the virtual centre wheel at centre_offset * wheelbase ahead of the
// kinematic centre (1: Ackermann, 0.5: double Ackermann).
template <class T>
struct CentreWheelInverse {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheelbase = T(0.5);                      // [m]
    T wheel_radius = T(0.1);                   // [m]
    T max_wheel_rate = detail::no_limit<T>();  // [rad/s]
    T max_steer = detail::no_limit<T>();       // [rad]
  };
  Params params{};

  void reset() noexcept { previous_steer_ = T(0); }
  void run(const Inputs& in, T centre_offset, Outputs& out) noexcept {
    Ackermann<T> drive{params.wheelbase, centre_track_width<T>(), params.wheel_radius,
                       centre_offset, previous_steer_};
    out = drive.inverse(finite_or_zero(in[0]), T(0), finite_or_zero(in[1]));
    previous_steer_ = drive.previous_steer;
    limit_commands(out, 1, 1, 0, 1, params.max_wheel_rate, params.max_steer);
  }

 private:
  T previous_steer_ = T(0);
};

template <class T>
struct CentreWheelForward {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheelbase = T(0.5);     // [m]
    T wheel_radius = T(0.1);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void run(const Inputs& in, T centre_offset, Outputs& out) const noexcept {
    const Ackermann<T> drive{params.wheelbase, centre_track_width<T>(), params.wheel_radius,
                             centre_offset, T(0)};
    const BodyVelocity<T> body = drive.forward(in);
    out = {body.vx, body.omega};
  }
};

}  // namespace detail

/// kinematics.ackermann.inverse: {v [m/s], omega [rad/s]} -> {steer [rad], speed [rad/s]}.
template <class T>
struct AckermannInverseModule : detail::CentreWheelInverse<T> {
  using typename detail::CentreWheelInverse<T>::Inputs;
  using typename detail::CentreWheelInverse<T>::Outputs;
  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept { this->run(in, T(1), out); }
};

/// kinematics.ackermann.forward: {steer [rad], speed [rad/s]} -> {v [m/s], omega [rad/s]}.
template <class T>
struct AckermannForwardModule : detail::CentreWheelForward<T> {
  using typename detail::CentreWheelForward<T>::Inputs;
  using typename detail::CentreWheelForward<T>::Outputs;
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    this->run(in, T(1), out);
  }
};

/// kinematics.double_ackermann.inverse: {v [m/s] of the vehicle middle, omega [rad/s]} ->
/// {steer [rad] of the front centre wheel, speed [rad/s]}.
template <class T>
struct DoubleAckermannInverseModule : detail::CentreWheelInverse<T> {
  using typename detail::CentreWheelInverse<T>::Inputs;
  using typename detail::CentreWheelInverse<T>::Outputs;
  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept { this->run(in, T(0.5), out); }
};

/// kinematics.double_ackermann.forward: {steer [rad], speed [rad/s]} -> {v [m/s], omega}.
template <class T>
struct DoubleAckermannForwardModule : detail::CentreWheelForward<T> {
  using typename detail::CentreWheelForward<T>::Inputs;
  using typename detail::CentreWheelForward<T>::Outputs;
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    this->run(in, T(0.5), out);
  }
};

// ---- synchro drive (book 2.3.5) -------------------------------------------------------------

/// kinematics.synchro.inverse: {vx, vy} [m/s] -> {steer [rad], speed [rad/s]}.
template <class T>
struct SynchroInverseModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheel_radius = T(0.1);                   // [m]
    T max_wheel_rate = detail::no_limit<T>();  // [rad/s]
  };
  Params params{};

  void reset() noexcept { previous_steer_ = T(0); }
  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    Synchro<T> drive{params.wheel_radius, previous_steer_};
    out = drive.inverse(finite_or_zero(in[0]), finite_or_zero(in[1]), T(0));
    previous_steer_ = drive.previous_steer;
    limit_commands(out, 1, 1, 0, 0, params.max_wheel_rate, detail::no_limit<T>());
  }

 private:
  T previous_steer_ = T(0);
};

/// kinematics.synchro.forward: {steer [rad], speed [rad/s]} -> {vx, vy} [m/s].
template <class T>
struct SynchroForwardModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheel_radius = T(0.1);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const Synchro<T> drive{params.wheel_radius, T(0)};
    const BodyVelocity<T> body = drive.forward(in);
    out = {body.vx, body.vy};
  }
};

// ---- steered wheels: two (2.3.6), three (CROMSCI, 2.2.2), n anywhere (2.3.6) -----------------

namespace detail {

// Inverse of N steered wheels whose layout the derived module sets before each step; the
// drive keeps the remembered steering angles.
template <class T, std::size_t N>
struct SteeredInverse {
  static constexpr std::size_t kInputs = 3;
  static constexpr std::size_t kOutputs = 2 * N;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;

  void reset() noexcept { drive_.previous_steer.fill(T(0)); }

 protected:
  void run(const Inputs& in, T wheel_radius, T max_wheel_rate, Outputs& out) noexcept {
    drive_.wheel_radius = wheel_radius;
    out = drive_.inverse(finite_or_zero(in[0]), finite_or_zero(in[1]), finite_or_zero(in[2]));
    limit_commands(out, N, N, 0, 0, max_wheel_rate, no_limit<T>());
  }
  SteeredWheels<T, N> drive_{};
};

}  // namespace detail

/// kinematics.omni_two_steered.inverse: {vx, vy [m/s], omega [rad/s]} ->
/// {steer1, steer2 [rad], speed1, speed2 [rad/s]}; wheel 1 at (0, +d), wheel 2 at (0, -d).
template <class T>
struct OmniTwoSteeredInverseModule : detail::SteeredInverse<T, 2> {
  using typename detail::SteeredInverse<T, 2>::Inputs;
  using typename detail::SteeredInverse<T, 2>::Outputs;
  struct Params {
    T wheel_distance = T(0.3);                 // [m]
    T wheel_radius = T(0.1);                   // [m]
    T max_wheel_rate = detail::no_limit<T>();  // [rad/s]
  };
  Params params{};

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    this->drive_.wheel_x = {T(0), T(0)};
    this->drive_.wheel_y = {params.wheel_distance, -params.wheel_distance};
    this->run(in, params.wheel_radius, params.max_wheel_rate, out);
  }
};

/// kinematics.omni_two_steered.forward: {steer1, steer2, speed1, speed2} ->
/// {vx, vy [m/s], omega [rad/s]}, the least-squares rigid-body fit.
template <class T>
struct OmniTwoSteeredForwardModule {
  static constexpr std::size_t kInputs = 4;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheel_distance = T(0.3);  // [m]
    T wheel_radius = T(0.1);    // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    SteeredWheels<T, 2> drive{};
    drive.wheel_x = {T(0), T(0)};
    drive.wheel_y = {params.wheel_distance, -params.wheel_distance};
    drive.wheel_radius = params.wheel_radius;
    out = detail::steered_body_velocity(drive, in);
  }
};

namespace detail {

template <class T>
void place_on_circle(SteeredWheels<T, 3>& drive, T wheel_distance, T angle1, T angle2,
                     T angle3) noexcept {
  const std::array<T, 3> angles{angle1, angle2, angle3};
  for (std::size_t i = 0; i < 3; ++i) {
    drive.wheel_x[i] = wheel_distance * std::cos(angles[i]);
    drive.wheel_y[i] = wheel_distance * std::sin(angles[i]);
  }
}

}  // namespace detail

/// kinematics.omni_steered.inverse: {vx, vy [m/s], omega [rad/s]} ->
/// {steer1..3 [rad], speed1..3 [rad/s]}; wheel i at wheel_distance * (cos a_i, sin a_i).
template <class T>
struct OmniSteeredInverseModule : detail::SteeredInverse<T, 3> {
  using typename detail::SteeredInverse<T, 3>::Inputs;
  using typename detail::SteeredInverse<T, 3>::Outputs;
  struct Params {
    T wheel_distance = T(0.3);                        // [m]
    T wheel_radius = T(0.1);                          // [m]
    T wheel_angle1 = T(0.5) * kPi<T>;                 // [rad]
    T wheel_angle2 = T(7) * kPi<T> / T(6);            // [rad]
    T wheel_angle3 = T(11) * kPi<T> / T(6);           // [rad]
    T max_wheel_rate = detail::no_limit<T>();         // [rad/s]
  };
  Params params{};

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    detail::place_on_circle(this->drive_, params.wheel_distance, params.wheel_angle1,
                            params.wheel_angle2, params.wheel_angle3);
    this->run(in, params.wheel_radius, params.max_wheel_rate, out);
  }
};

/// kinematics.omni_steered.forward: {steer1..3, speed1..3} -> {vx, vy [m/s], omega [rad/s]}.
template <class T>
struct OmniSteeredForwardModule {
  static constexpr std::size_t kInputs = 6;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T wheel_distance = T(0.3);               // [m]
    T wheel_radius = T(0.1);                 // [m]
    T wheel_angle1 = T(0.5) * kPi<T>;        // [rad]
    T wheel_angle2 = T(7) * kPi<T> / T(6);   // [rad]
    T wheel_angle3 = T(11) * kPi<T> / T(6);  // [rad]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    SteeredWheels<T, 3> drive{};
    detail::place_on_circle(drive, params.wheel_distance, params.wheel_angle1,
                            params.wheel_angle2, params.wheel_angle3);
    drive.wheel_radius = params.wheel_radius;
    out = detail::steered_body_velocity(drive, in);
  }
};

/// kinematics.generalized_omni.inverse: {vx, vy [m/s], omega [rad/s]} ->
/// {steer[Wheels] [rad], speed[Wheels] [rad/s]}; wheel i at (wheel_x[i], wheel_y[i]).
template <class T, std::size_t Wheels>
struct GeneralizedOmniInverseModule : detail::SteeredInverse<T, Wheels> {
  using typename detail::SteeredInverse<T, Wheels>::Inputs;
  using typename detail::SteeredInverse<T, Wheels>::Outputs;
  struct Params {
    std::array<T, Wheels> wheel_x{};            // [m]
    std::array<T, Wheels> wheel_y{};            // [m]
    T wheel_radius = T(0.1);                    // [m]
    T max_wheel_rate = detail::no_limit<T>();   // [rad/s]
  };
  Params params{};

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    this->drive_.wheel_x = params.wheel_x;
    this->drive_.wheel_y = params.wheel_y;
    this->run(in, params.wheel_radius, params.max_wheel_rate, out);
  }
};

/// kinematics.generalized_omni.forward: {steer[Wheels] [rad], speed[Wheels] [rad/s]} ->
/// {vx, vy [m/s], omega [rad/s]}, the least-squares rigid-body fit; NaN when all wheels
/// coincide.
template <class T, std::size_t Wheels>
struct GeneralizedOmniForwardModule {
  static constexpr std::size_t kInputs = 2 * Wheels;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    std::array<T, Wheels> wheel_x{};  // [m]
    std::array<T, Wheels> wheel_y{};  // [m]
    T wheel_radius = T(0.1);          // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    SteeredWheels<T, Wheels> drive{};
    drive.wheel_x = params.wheel_x;
    drive.wheel_y = params.wheel_y;
    drive.wheel_radius = params.wheel_radius;
    out = detail::steered_body_velocity(drive, in);
  }
};

}  // namespace kinematics
}  // namespace ib2c
