// Planar pose integration of ib2c.library.kinematics.pose, header-only C++17.
//
// Body-frame velocities are rotated into the world frame (the book's eqs. 2.35-2.37 omit
// this); the exact arc uses sin(x)/x and (1 - cos x)/x with their Taylor series near 0, so
// straight driving needs no special case. Same operations in the same order as Python.
#pragma once

#include <cmath>

namespace ib2c {
namespace kinematics {

/// World pose: x [m], y [m], heading [rad].
template <class T>
struct Pose {
  T x;
  T y;
  T heading;
};

/// Body-frame velocity: vx [m/s], vy [m/s], omega [rad/s].
template <class T>
struct BodyVelocity {
  T vx;
  T vy;
  T omega;
};

template <class T>
void body_to_world_velocity(T heading, T vx, T vy, T& world_x, T& world_y) noexcept {
  const T c = std::cos(heading), s = std::sin(heading);
  world_x = vx * c - vy * s;
  world_y = vx * s + vy * c;
}

template <class T>
Pose<T> integrate_euler(const Pose<T>& pose, const BodyVelocity<T>& v, T dt) noexcept {
  T world_x, world_y;
  body_to_world_velocity(pose.heading, v.vx, v.vy, world_x, world_y);
  return {pose.x + world_x * dt, pose.y + world_y * dt, pose.heading + v.omega * dt};
}

/// Exact pose after dt at constant body velocity.
template <class T>
Pose<T> integrate_arc(const Pose<T>& pose, const BodyVelocity<T>& v, T dt) noexcept {
  const T turn = v.omega * dt;
  T along, across;
  if (std::fabs(turn) < T(1e-4)) {
    const T square = turn * turn;
    along = T(1) - square / T(6) * (T(1) - square / T(20));
    across = turn / T(2) * (T(1) - square / T(12));
  } else {
    const T half_sine = std::sin(T(0.5) * turn);
    along = std::sin(turn) / turn;
    across = T(2) * half_sine * half_sine / turn;
  }
  const T local_x = (along * v.vx - across * v.vy) * dt;
  const T local_y = (across * v.vx + along * v.vy) * dt;
  T world_x, world_y;
  body_to_world_velocity(pose.heading, local_x, local_y, world_x, world_y);
  return {pose.x + world_x, pose.y + world_y, pose.heading + turn};
}

/// Trapezoid dead reckoning (eqs. 4.5-4.7): heading first, then x and y.
template <class T>
Pose<T> integrate_trapezoid(const Pose<T>& pose, const BodyVelocity<T>& previous,
                            const BodyVelocity<T>& current, T dt) noexcept {
  const T heading = pose.heading + T(0.5) * (previous.omega + current.omega) * dt;
  T start_x, start_y, end_x, end_y;
  body_to_world_velocity(pose.heading, previous.vx, previous.vy, start_x, start_y);
  body_to_world_velocity(heading, current.vx, current.vy, end_x, end_y);
  return {pose.x + T(0.5) * (start_x + end_x) * dt, pose.y + T(0.5) * (start_y + end_y) * dt,
          heading};
}

}  // namespace kinematics
}  // namespace ib2c
