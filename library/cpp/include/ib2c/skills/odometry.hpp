// Odometry of ib2c.library.localization for control loops, header-only C++17.
//
// Tick odometry of a differential drive (book 4.1, eqs. 4.1-4.4 with 4.2 corrected; the
// track width is the FULL wheel distance) integrated along the exact arc, and dead
// reckoning with the trapezoid rule (eqs. 4.5-4.7). Same operations in the same order as
// the Python modules; nothing allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace ib2c {
namespace skills {

template <class T>
struct PlanarPose {
  T x{}, y{}, theta{};  // [m], [m], [rad]
};

/// Path length s [m] and heading change dtheta [rad] of one interval's ticks.
template <class T>
struct OdometryIncrement {
  T distance{};
  T turn{};
};

template <class T>
OdometryIncrement<T> tick_increment(T right_ticks, T left_ticks, T ticks_per_revolution,
                                    T wheel_radius, T track_width) noexcept {
  constexpr T kTwoPi = T(2) * T(3.141592653589793238462643383279502884L);
  const T right = kTwoPi * wheel_radius * right_ticks / ticks_per_revolution;
  const T left = kTwoPi * wheel_radius * left_ticks / ticks_per_revolution;
  return {T(0.5) * (right + left), (right - left) / track_width};
}

/// Move a pose along a circular arc of length `distance` turning by `turn`.
template <class T>
PlanarPose<T> arc_step(const PlanarPose<T>& pose, T distance, T turn) noexcept {
  const T half = T(0.5) * turn;
  // sin(h)/h loses precision near 0; its series is exact to double there.
  const T ratio = std::fabs(half) < T(1e-4) ? T(1) - half * half / T(6) : std::sin(half) / half;
  const T chord = distance * ratio;
  const T heading = pose.theta + half;
  return {pose.x + chord * std::cos(heading), pose.y + chord * std::sin(heading),
          pose.theta + turn};
}

/// Pose from cumulative encoder counts; the first reading only sets the reference.
template <class T>
struct TickOdometry {
  T ticks_per_revolution = T(4096);
  T wheel_radius = T(0.1);  // [m]
  T track_width = T(0.5);   // full wheel distance [m]
  PlanarPose<T> pose{};

  void reset(const PlanarPose<T>& start = PlanarPose<T>{}) noexcept {
    pose = start;
    started_ = false;
  }

  const PlanarPose<T>& update(T left_ticks, T right_ticks) noexcept {
    if (started_) {
      const OdometryIncrement<T> inc =
          tick_increment(right_ticks - right_, left_ticks - left_, ticks_per_revolution,
                         wheel_radius, track_width);
      pose = arc_step(pose, inc.distance, inc.turn);
    }
    left_ = left_ticks;
    right_ = right_ticks;
    started_ = true;
    return pose;
  }

 private:
  T left_ = T(0);
  T right_ = T(0);
  bool started_ = false;
};

/// Trapezoid dead reckoning; heading first, then position with both end headings.
template <class T>
struct TrapezoidDeadReckoning {
  PlanarPose<T> pose{};

  void reset(const PlanarPose<T>& start = PlanarPose<T>{}) noexcept {
    pose = start;
    started_ = false;
  }

  const PlanarPose<T>& step(T speed, T yaw_rate, T dt) noexcept {
    if (started_) {
      const T previous = pose.theta;
      pose.theta = pose.theta + T(0.5) * dt * (rate_ + yaw_rate);
      pose.x = pose.x + T(0.5) * dt * (speed_ * std::cos(previous) + speed * std::cos(pose.theta));
      pose.y = pose.y + T(0.5) * dt * (speed_ * std::sin(previous) + speed * std::sin(pose.theta));
    }
    speed_ = speed;
    rate_ = yaw_rate;
    started_ = true;
    return pose;
  }

 private:
  T speed_ = T(0);
  T rate_ = T(0);
  bool started_ = false;
};

/// Network module localization.odometry: (left_ticks, right_ticks) -> (x, y, theta).
template <class T>
struct OdometryModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T ticks_per_revolution = T(4096);
    T wheel_radius = T(0.1);  // [m]
    T track_width = T(0.5);   // full wheel distance [m]
  };
  Params params{};

  void reset() noexcept { odometry_.reset(); }

  void step(const Inputs& inputs, T /*dt*/, Outputs& outputs) noexcept {
    odometry_.ticks_per_revolution = params.ticks_per_revolution;
    odometry_.wheel_radius = params.wheel_radius;
    odometry_.track_width = params.track_width;
    const PlanarPose<T>& pose = odometry_.update(inputs[0], inputs[1]);
    outputs[0] = pose.x;
    outputs[1] = pose.y;
    outputs[2] = pose.theta;
  }

 private:
  TickOdometry<T> odometry_{};
};

/// Network module localization.dead_reckoning: (v, omega) -> (x, y, theta).
template <class T>
struct DeadReckoningModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {};
  Params params{};

  void reset() noexcept { integrator_.reset(); }

  void step(const Inputs& inputs, T dt, Outputs& outputs) noexcept {
    const PlanarPose<T>& pose = integrator_.step(inputs[0], inputs[1], dt);
    outputs[0] = pose.x;
    outputs[1] = pose.y;
    outputs[2] = pose.theta;
  }

 private:
  TrapezoidDeadReckoning<T> integrator_{};
};

}  // namespace skills
}  // namespace ib2c
