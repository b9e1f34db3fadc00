// Drive kinematics of ib2c.library.kinematics (drives.py), header-only C++17.
//
// Every drive maps a body velocity (vx forward, vy left [m/s], omega CCW [rad/s]) to a
// fixed-size command array and back, with the same commands, order and conventions as the
// Python classes: the Mecanum model is re-derived from eq. 2.21 (the printed 2.32-2.33 are
// wrong), steered wheels follow the rigid-body form of the generalized omnidrive and keep
// their previous angle when their velocity vanishes. Nothing allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "ib2c/math.hpp"
#include "ib2c/skills/kinematics_frames.hpp"
#include "ib2c/skills/kinematics_pose.hpp"

namespace ib2c {
namespace kinematics {

/// Differential drive (eqs. 2.22-2.24); commands {left, right} [rad/s].
template <class T>
struct Differential {
  static constexpr std::size_t kCommands = 2;
  using Commands = std::array<T, kCommands>;
  T track_width;   // wheel separation [m]
  T wheel_radius;  // [m]

  Commands inverse(T vx, T /*vy*/, T omega) const noexcept {
    const T half_track = T(0.5) * track_width;
    return {(vx - half_track * omega) / wheel_radius, (vx + half_track * omega) / wheel_radius};
  }
  BodyVelocity<T> forward(const Commands& c) const noexcept {
    return {T(0.5) * wheel_radius * (c[0] + c[1]), T(0),
            wheel_radius * (c[1] - c[0]) / track_width};
  }
  static constexpr int dof() noexcept { return 2; }
};

namespace detail {
// Steering angle folded into [-pi/2, pi/2] with a signed speed (car-like wheels).
template <class T>
void centre_steering(T forward, T lateral, T& steer, T& speed) noexcept {
  steer = std::atan2(lateral, forward);
  speed = ::ib2c::math::hypot(forward, lateral);
  if (steer > T(0.5) * kPi<T>) {
    steer -= kPi<T>;
    speed = -speed;
  } else if (steer < T(-0.5) * kPi<T>) {
    steer += kPi<T>;
    speed = -speed;
  }
}
}  // namespace detail

/// Tricycle (eq. 2.44); commands {steer [rad], speed [rad/s]} of the front wheel.
template <class T>
struct Tricycle {
  static constexpr std::size_t kCommands = 2;
  using Commands = std::array<T, kCommands>;
  T wheelbase;     // rear axle -> front wheel [m]
  T wheel_radius;  // front wheel [m]
  T previous_steer = T(0);

  Commands inverse(T vx, T /*vy*/, T omega) noexcept {
    if (vx == T(0) && omega == T(0)) return {previous_steer, T(0)};
    T steer, speed;
    detail::centre_steering(vx, omega * wheelbase, steer, speed);
    previous_steer = steer;
    return {steer, speed / wheel_radius};
  }
  BodyVelocity<T> forward(const Commands& c) const noexcept {
    const T front_speed = wheel_radius * c[1];
    return {front_speed * std::cos(c[0]), T(0), front_speed * std::sin(c[0]) / wheelbase};
  }
  static constexpr int dof() noexcept { return 2; }
};

/// Ackermann (eqs. 2.45-2.46) or, with centre_offset = 0.5, double Ackermann (eq. 2.47);
/// commands {steer [rad] of the virtual centre wheel, speed = v_D / r [rad/s]}.
template <class T>
struct Ackermann {
  static constexpr std::size_t kCommands = 2;
  using Commands = std::array<T, kCommands>;
  T wheelbase;     // [m]
  T track_width;   // [m]
  T wheel_radius;  // [m]
  T centre_offset = T(1);  // 1: rear-axle centre (Ackermann); 0.5: vehicle middle (double)
  T previous_steer = T(0);

  Commands inverse(T vx, T /*vy*/, T omega) noexcept {
    T steer;
    if (vx == T(0)) {
      steer = omega == T(0) ? previous_steer : std::copysign(T(0.5) * kPi<T>, omega);
    } else {
      steer = std::atan(omega * (wheelbase * centre_offset) / vx);
    }
    previous_steer = steer;
    return {steer, vx / wheel_radius};
  }
  BodyVelocity<T> forward(const Commands& c) const noexcept {
    const T speed = wheel_radius * c[1];
    return {speed, T(0), speed * std::tan(c[0]) / (wheelbase * centre_offset)};
  }
  static constexpr int dof() noexcept { return 2; }
};

template <class T>
Ackermann<T> double_ackermann(T wheelbase, T track_width, T wheel_radius) noexcept {
  return {wheelbase, track_width, wheel_radius, T(0.5), T(0)};
}

/// Synchro drive (eqs. 2.48-2.49); commands {steer [rad], speed [rad/s]}; omega is dropped.
template <class T>
struct Synchro {
  static constexpr std::size_t kCommands = 2;
  using Commands = std::array<T, kCommands>;
  T wheel_radius;  // [m]
  T previous_steer = T(0);

  Commands inverse(T vx, T vy, T /*omega*/) noexcept {
    if (vx != T(0) || vy != T(0)) previous_steer = std::atan2(vy, vx);
    return {previous_steer, ::ib2c::math::hypot(vx, vy) / wheel_radius};
  }
  BodyVelocity<T> forward(const Commands& c) const noexcept {
    const T speed = wheel_radius * c[1];
    return {speed * std::cos(c[0]), speed * std::sin(c[0]), T(0)};
  }
  static constexpr int dof() noexcept { return 2; }
};

/// Mecanum drive, X rollers at 45 deg (eq. 2.21 re-derived); commands {front_left,
/// front_right, rear_left, rear_right} [rad/s].
template <class T>
struct Mecanum {
  static constexpr std::size_t kCommands = 4;
  using Commands = std::array<T, kCommands>;
  T half_length;   // [m]
  T half_width;    // [m]
  T wheel_radius;  // [m]

  Commands inverse(T vx, T vy, T omega) const noexcept {
    const T lever = (half_length + half_width) * omega;
    return {(vx - vy - lever) / wheel_radius, (vx + vy + lever) / wheel_radius,
            (vx + vy - lever) / wheel_radius, (vx - vy + lever) / wheel_radius};
  }
  BodyVelocity<T> forward(const Commands& c) const noexcept {
    const T quarter = T(0.25) * wheel_radius;
    return {quarter * (c[0] + c[1] + c[2] + c[3]), quarter * (-c[0] + c[1] + c[2] - c[3]),
            quarter * (-c[0] + c[1] - c[2] + c[3]) / (half_length + half_width)};
  }
  static constexpr int dof() noexcept { return 3; }
};

/// Generalized omnidrive of N steered, driven wheels at (x_i, y_i) [m]; commands
/// {steer_1..N [rad], speed_1..N [rad/s]}; forward is the least-squares rigid-body fit.
template <class T, std::size_t N>
struct SteeredWheels {
  static constexpr std::size_t kCommands = 2 * N;
  using Commands = std::array<T, kCommands>;
  std::array<T, N> wheel_x{};
  std::array<T, N> wheel_y{};
  T wheel_radius = T(1);
  std::array<T, N> previous_steer{};

  Commands inverse(T vx, T vy, T omega) noexcept {
    Commands result{};
    for (std::size_t i = 0; i < N; ++i) {
      const T wheel_vx = vx - omega * wheel_y[i];
      const T wheel_vy = vy + omega * wheel_x[i];
      if (wheel_vx != T(0) || wheel_vy != T(0)) previous_steer[i] = std::atan2(wheel_vy, wheel_vx);
      result[i] = previous_steer[i];
      result[N + i] = ::ib2c::math::hypot(wheel_vx, wheel_vy) / wheel_radius;
    }
    return result;
  }
  BodyVelocity<T> forward(const Commands& c) const noexcept {
    T centre_x = T(0), centre_y = T(0);
    for (std::size_t i = 0; i < N; ++i) {
      centre_x += wheel_x[i];
      centre_y += wheel_y[i];
    }
    centre_x /= T(N);
    centre_y /= T(N);
    T spread = T(0), mean_x = T(0), mean_y = T(0), moment = T(0);
    for (std::size_t i = 0; i < N; ++i) {
      const T dx = wheel_x[i] - centre_x, dy = wheel_y[i] - centre_y;
      spread += dx * dx + dy * dy;
      const T speed = wheel_radius * c[N + i];
      const T wheel_vx = speed * std::cos(c[i]);
      const T wheel_vy = speed * std::sin(c[i]);
      mean_x += wheel_vx;
      mean_y += wheel_vy;
      moment += dx * wheel_vy - dy * wheel_vx;
    }
    mean_x /= T(N);
    mean_y /= T(N);
    const T omega = moment / spread;
    return {mean_x + omega * centre_y, mean_y - omega * centre_x, omega};
  }
  static constexpr int dof() noexcept { return 3; }
};

/// Three steered wheels on a circle of radius wheel_distance at polar angles a1..a3 [rad].
template <class T>
SteeredWheels<T, 3> omni_steered(T wheel_distance, T wheel_radius, T a1 = T(0.5) * kPi<T>,
                                 T a2 = T(7) * kPi<T> / T(6),
                                 T a3 = T(11) * kPi<T> / T(6)) noexcept {
  SteeredWheels<T, 3> drive{};
  const std::array<T, 3> angles{a1, a2, a3};
  for (std::size_t i = 0; i < 3; ++i) {
    drive.wheel_x[i] = wheel_distance * std::cos(angles[i]);
    drive.wheel_y[i] = wheel_distance * std::sin(angles[i]);
  }
  drive.wheel_radius = wheel_radius;
  return drive;
}

/// Two steered wheels at (0, +d) (wheel 1) and (0, -d) (wheel 2) (eqs. 2.50-2.52).
template <class T>
SteeredWheels<T, 2> omni_two_steered(T wheel_distance, T wheel_radius) noexcept {
  SteeredWheels<T, 2> drive{};
  drive.wheel_x = {T(0), T(0)};
  drive.wheel_y = {wheel_distance, -wheel_distance};
  drive.wheel_radius = wheel_radius;
  return drive;
}

}  // namespace kinematics
}  // namespace ib2c
