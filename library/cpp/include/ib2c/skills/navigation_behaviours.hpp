// Behaviour skills of local navigation (ib2c.library.navigation.skills_tracking and
// skills_steering), header-only C++17.
//
// As in behaviours.hpp, each skill splits its work into transfer, target_rating (which never
// sees the activation, principle 3), activity and commit (the state update after the cycle's
// values are computed). The operations are those of the Python classes in the same order
// (ib2c.library.mathfn <-> ib2c/math.hpp). Nothing allocates.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/math.hpp"
#include "ib2c/skills/scan_modules.hpp"

namespace ib2c {
namespace skills {

/// The Ljapunov-stable path tracker (book 7.3, eqs. 7.35-7.43) on the current path segment.
template <class T>
struct PathTracker {
  static constexpr std::size_t kInputs = 7;   // x, y [m], heading [rad], from_x..to_y [m]
  static constexpr std::size_t kOutputs = 2;  // v [m/s], omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T q0 = T(1.0);               // [1/s^2]
    T q1 = T(2.0);               // [1/s]
    T path_speed = T(0.3);       // [m/s]
    T min_speed = T(0.05);       // [m/s]
    T max_speed = T(0.6);        // [m/s]
    T max_rate = T(1.5);         // [rad/s]
    T lead = T(0.5);             // [m]
    T error_tolerance = T(0.5);  // [m]
  };
  Params params{};
  T speed = T(0);     // the integrated speed command v (7.37) [m/s]
  T progress = T(0);  // arc length of the reference point along the segment [m]
  std::array<T, 4> segment{};

  void reset() noexcept {
    speed = math::clamp(params.min_speed, params.min_speed, params.max_speed);
    progress = T(0);
    segment.fill(std::numeric_limits<T>::quiet_NaN());
  }
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    if (!tracking(in)) {
      out[0] = out[1] = T(0);
      return;
    }
    out[0] = speed;
    out[1] = math::clamp(acceleration(in)[1], -params.max_rate, params.max_rate);
  }
  T target_rating(const Inputs& in) const noexcept {
    if (!tracking(in)) return T(1);
    const auto e = errors(in);
    return math::minimum(math::div(math::hypot(e[0], e[1]), params.error_tolerance), T(1));
  }
  T activity(const Inputs& in, T iota, T /*rating*/) const noexcept {
    return tracking(in) ? iota : T(0);
  }
  void commit(const Inputs& in, T /*iota*/, T dt) noexcept {
    if (!tracking(in)) {  // nothing to track: the next segment starts afresh
      reset();
      return;
    }
    const T dv = acceleration(in)[0];
    const auto g = geometry(in);
    const T ahead = math::minimum(g[3] + params.lead, g[2]);
    progress = math::clamp(g[4] + params.path_speed * dt, g[3], ahead);
    segment = {in[3], in[4], in[5], in[6]};
    speed = math::clamp(speed + dv * dt, params.min_speed, params.max_speed);
  }

 private:
  // A pose and a segment, all finite: a planner without a plan hands over NaN, and a fusion
  // would weigh a NaN command by the activity 0 into NaN.
  static bool tracking(const Inputs& in) noexcept {
    for (const T value : in)
      if (!std::isfinite(value)) return false;
    return true;
  }
  // (u_x, u_y, length, s_robot, s): the segment's direction and the reference's arc length.
  std::array<T, 5> geometry(const Inputs& in) const noexcept {
    const T length = math::hypot(in[5] - in[3], in[6] - in[4]);
    const T unit_x = length > T(0) ? math::div(in[5] - in[3], length) : T(0);
    const T unit_y = length > T(0) ? math::div(in[6] - in[4], length) : T(0);
    const T along = (in[0] - in[3]) * unit_x + (in[1] - in[4]) * unit_y;
    const T robot = math::clamp(along, T(0), length);
    const bool same = in[3] == segment[0] && in[4] == segment[1] && in[5] == segment[2] &&
                      in[6] == segment[3];
    return {unit_x, unit_y, length, robot, same ? progress : robot};
  }
  // (e_x, e_y, e_x', e_y') of the reference against the robot.
  std::array<T, 4> errors(const Inputs& in) const noexcept {
    const auto g = geometry(in);
    const T moving = g[4] < g[2] ? params.path_speed : T(0);
    return {in[3] + g[4] * g[0] - in[0], in[4] + g[4] * g[1] - in[1],
            moving * g[0] - speed * std::cos(in[2]), moving * g[1] - speed * std::sin(in[2])};
  }
  // (v', omega) of z'' = q1 z_e' + q0 z_e through the flat inputs (7.36, 7.38).
  std::array<T, 2> acceleration(const Inputs& in) const noexcept {
    const auto e = errors(in);
    const T wanted_x = params.q1 * e[2] + params.q0 * e[0];
    const T wanted_y = params.q1 * e[3] + params.q0 * e[1];
    const T c = std::cos(in[2]);
    const T s = std::sin(in[2]);
    return {wanted_x * c + wanted_y * s, (wanted_y * c - wanted_x * s) / speed};
  }
};

/// Polar-histogram steering (book 7.2.7, Fig. 7.41) with one sector per beam of a scan:
/// (ranges[Beams], goal_bearing) -> (v, omega) toward the nearest wide enough free valley.
template <class T, std::size_t Beams>
struct PolarHistogramSteering {
  static constexpr std::size_t kInputs = Beams + 1;  // ranges [m], goal_bearing [rad]
  static constexpr std::size_t kOutputs = 2;         // v [m/s], omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T>, scan::BodyOutline<T> {
    T horizon = T(1.5);    // [m]
    T gap = T(0.6);        // [rad]
    T speed = T(0.3);      // [m/s]
    T beta_max = T(0.8);   // [rad]
    T omega_max = T(1.0);  // [rad/s]
  };
  Params params{};

  void reset() noexcept {}
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    T deviation;
    const T direction = steering(in, deviation);
    if (direction != direction) {
      out[0] = out[1] = T(0);
      return;
    }
    out[0] = params.speed * math::maximum(std::cos(direction), T(0));
    out[1] = params.omega_max *
             math::clamp(math::div(direction, params.beta_max), T(-1), T(1));
  }
  T target_rating(const Inputs& in) const noexcept {
    T deviation;
    steering(in, deviation);
    return deviation / ScanConstants<T>::kPi;
  }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }

  /// The control angle phi* [rad] (NaN without a valley) and |wrap(phi* - goal)| [rad].
  T steering(const Inputs& in, T& deviation) const noexcept {
    using C = ScanConstants<T>;
    std::array<bool, Beams> free{};
    const T start = params.mount_yaw + params.first_angle;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!(range >= T(0))) continue;  // no measurement: not free
      const T angle = start + T(i) * params.angle_increment;
      const T c = std::cos(angle);
      const T s = std::sin(angle);
      const T extent = scan::body_extent(c, s, params.body_radius, params.body_half_length,
                                         params.body_half_width);
      free[i] = scan::beam_clearance(range, c, s, params.mount_x, params.mount_y, extent) >=
                params.horizon;
    }
    const T goal = in[Beams];
    const T step = math::absolute(params.angle_increment);
    const T half_gap = T(0.5) * params.gap;
    std::size_t best = Beams;
    T best_deviation = C::kInfinity;
    std::size_t first = 0;
    while (first < Beams) {
      if (!free[first]) {
        ++first;
        continue;
      }
      std::size_t last = first;
      while (last + 1 < Beams && free[last + 1]) ++last;
      for (std::size_t i = first; i <= last; ++i) {
        if (T(i - first) * step >= half_gap && T(last - i) * step >= half_gap) {
          const T angle = start + T(i) * params.angle_increment;
          const T d = math::absolute(math::wrap_angle(angle - goal));
          if (d < best_deviation) {
            best = i;
            best_deviation = d;
          }
        }
      }
      first = last + 1;
    }
    if (best == Beams) {
      deviation = C::kPi;
      return C::kNaN;
    }
    if (best_deviation <= T(0.5) * step) {
      deviation = T(0);
      return math::wrap_angle(goal);
    }
    deviation = best_deviation;
    return math::wrap_angle(start + T(best) * params.angle_increment);
  }
};

/// Potential-field steering (book 7.2.7, Fig. 7.40) with one obstacle per beam of a scan:
/// (ranges[Beams], goal_bearing) -> (v, omega) along goal pull plus obstacle push.
template <class T, std::size_t Beams>
struct PotentialField {
  static constexpr std::size_t kInputs = Beams + 1;  // ranges [m], goal_bearing [rad]
  static constexpr std::size_t kOutputs = 2;         // v [m/s], omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T goal_gain = T(1.0);        // [1/m]
    T obstacle_gain = T(0.05);   // [1]
    T influence = T(1.5);        // [m]
    T speed = T(0.3);            // [m/s]
    T turn_gain = T(1.0);        // [1/s]
    T stall_force = T(1e-3);     // [1/m]
  };
  Params params{};

  void reset() noexcept {}
  // A goal bearing that is not finite (a planner without a plan): no field, standstill with
  // activity 0, so a fusion weighs 0, not NaN, by it.
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    if (!std::isfinite(in[Beams])) {
      out[0] = out[1] = T(0);
      return;
    }
    field(in, out);
  }
  T target_rating(const Inputs& in) const noexcept {
    if (!std::isfinite(in[Beams])) return T(1);
    Outputs scratch{};
    return field(in, scratch);
  }
  T activity(const Inputs& in, T iota, T /*rating*/) const noexcept {
    return std::isfinite(in[Beams]) ? iota : T(0);
  }

  /// Fills (v, omega) and returns the rating, as the library's PotentialFieldSteering.
  T field(const Inputs& in, Outputs& out) const noexcept {
    const T goal = in[Beams];
    T force_x = params.goal_gain * std::cos(goal);
    T force_y = params.goal_gain * std::sin(goal);
    const T start = params.mount_yaw + params.first_angle;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!(range >= T(0))) continue;
      const T angle = start + T(i) * params.angle_increment;
      T radius;
      T bearing;
      scan::body_polar(range, std::cos(angle), std::sin(angle), params.mount_x, params.mount_y,
                       radius, bearing);
      radius = math::maximum(radius, T(1e-3));  // nearer end points push as hard as 1 mm
      if (!(radius < params.influence)) continue;
      const T distance = math::div(radius, params.obstacle_gain);
      const T ahead = std::cos(bearing);
      if (ahead <= T(0) || !std::isfinite(distance)) continue;
      const T magnitude = ahead / distance;
      force_x -= magnitude * ahead;
      force_y -= magnitude * std::sin(bearing);
    }
    const T strength = std::hypot(force_x, force_y);
    if (strength < params.stall_force) {
      out[0] = out[1] = T(0);
      return T(1);
    }
    const T direction = std::atan2(force_y, force_x);
    out[0] = params.speed * std::max(T(0), std::cos(direction));
    out[1] = params.turn_gain * direction;
    return std::max(T(0), T(1) - strength / params.goal_gain);
  }
};

namespace navigation {

/// Direction in (-pi/2, pi/2] of the orthogonal regression line from centred moments, the
/// principal axis 0.5 atan2(2 Sxy, Sxx - Syy) (the corrected 5.15), as
/// ib2c.library.navigation.skills_wall.moment_direction.
template <class T>
T moment_direction(T sxx, T sxy, T syy) noexcept {
  constexpr T kPi = ScanConstants<T>::kPi;
  const T direction = T(0.5) * std::atan2(T(2) * sxy, sxx - syy);
  return direction <= T(-0.5) * kPi ? direction + kPi : direction;
}

}  // namespace navigation

/// Wall following (book 7.2.8, Fig. 7.56) on the end points of a scan:
/// (ranges[Beams]) -> (v, omega).
template <class T, std::size_t Beams>
struct WallFollowing {
  static constexpr std::size_t kInputs = Beams;  // ranges [m]
  static constexpr std::size_t kOutputs = 2;     // v [m/s], omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  static constexpr std::size_t kMinWallPoints = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T side = T(1.0);                     // >= 0 wall on the left, < 0 on the right
    T distance = T(0.5);                 // [m]
    T speed = T(0.3);                    // [m/s]
    T distance_gain = T(1.0);            // [1/(m s)]
    T heading_gain = T(2.0);             // [1/s]
    T max_rate = T(1.0);                 // [rad/s]
    T front_distance = T(0.6);           // [m]
    T search_rate = T(0.3);              // [rad/s]
    T window = T(1.0471975511965976);    // [rad]
  };
  Params params{};

  void reset() noexcept {}
  void transfer(const Inputs& in, T /*iota*/, T /*dt*/, Outputs& out) const noexcept {
    follow(in, out);
  }
  T target_rating(const Inputs& in) const noexcept {
    Outputs scratch{};
    return follow(in, scratch);
  }
  T activity(const Inputs& /*in*/, T iota, T /*rating*/) const noexcept { return iota; }

  /// Fills (v, omega) and returns the rating.
  T follow(const Inputs& in, Outputs& out) const noexcept {
    std::array<T, Beams> xs{};
    std::array<T, Beams> ys{};
    std::array<bool, Beams> wall{};
    const T side = params.side >= T(0) ? T(1) : T(-1);
    const T half_window = T(0.5) * params.window;
    const T start = params.mount_yaw + params.first_angle;
    std::size_t count = 0;
    T sum_x = T(0);
    T sum_y = T(0);
    bool corner = false;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!(range >= T(0) && range < ScanConstants<T>::kInfinity)) continue;
      const T angle = start + T(i) * params.angle_increment;
      const T c = std::cos(angle);
      const T s = std::sin(angle);
      T radius;
      T bearing;
      scan::body_polar(range, c, s, params.mount_x, params.mount_y, radius, bearing);
      if (math::absolute(bearing) < half_window && radius < params.front_distance) corner = true;
      if (math::absolute(math::wrap_angle(bearing - side * T(0.5) * ScanConstants<T>::kPi)) <=
          params.window) {
        xs[i] = params.mount_x + range * c;
        ys[i] = params.mount_y + range * s;
        wall[i] = true;
        ++count;
        sum_x += xs[i];
        sum_y += ys[i];
      }
    }
    if (corner) {
      out[0] = T(0.5) * params.speed;
      out[1] = -side * params.max_rate;
      return T(1);
    }
    if (count < kMinWallPoints) {
      out[0] = params.speed;
      out[1] = side * params.search_rate;
      return T(1);
    }
    const T mean_x = sum_x / T(count);
    const T mean_y = sum_y / T(count);
    T sxx = T(0);
    T sxy = T(0);
    T syy = T(0);
    for (std::size_t i = 0; i < Beams; ++i) {
      if (!wall[i]) continue;
      const T dx = xs[i] - mean_x;
      const T dy = ys[i] - mean_y;
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
    }
    const T direction = navigation::moment_direction(sxx, sxy, syy);
    const T wall_distance =
        math::absolute(mean_y * std::cos(direction) - mean_x * std::sin(direction));
    const T error = wall_distance - params.distance;
    const T rate = params.distance_gain * side * error + params.heading_gain * direction;
    out[0] = params.speed;
    out[1] = math::clamp(rate, -params.max_rate, params.max_rate);
    return math::minimum(math::div(math::absolute(error), params.distance), T(1));
  }
};

/// Obstacle avoidance with the safety cone (book 7.2.6, 4.4.1) correcting a planned motion:
/// (ranges[Beams], v_planned, omega_planned) -> (v, omega).
template <class T, std::size_t Beams>
struct SafetyCone {
  static constexpr std::size_t kInputs = Beams + 2;  // ranges [m], v_planned, omega_planned
  static constexpr std::size_t kOutputs = 2;         // v [m/s], omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T width = T(0.6);               // [m]
    T emergency_distance = T(0.4);  // [m]
    T evade_distance = T(1.2);      // [m]
    T turn_gain = T(1.0);           // [rad/s]
    T hold_time = T(1.0);           // [s]
  };
  Params params{};
  T correction = T(0);  // the last correction of the turn rate [rad/s]

  void reset() noexcept { correction = T(0); }
  void transfer(const Inputs& in, T /*iota*/, T dt, Outputs& out) const noexcept {
    const Correction c = correct(in, dt);
    if (c.emergency) {
      out[0] = out[1] = T(0);
      return;
    }
    out[0] = in[Beams] * (T(1) - c.urgency);
    out[1] = in[Beams + 1] + c.rate;
  }
  T target_rating(const Inputs& in) const noexcept { return correct(in, T(0)).urgency; }
  T activity(const Inputs& /*in*/, T iota, T rating) const noexcept { return iota * rating; }
  void commit(const Inputs& in, T /*iota*/, T dt) noexcept { correction = correct(in, dt).rate; }

 private:
  struct Correction {
    bool emergency;
    T urgency;
    T rate;
  };
  Correction correct(const Inputs& in, T dt) const noexcept {
    const T near = params.emergency_distance;
    const T far = params.evade_distance;
    const T half_width = T(0.5) * params.width;
    const T emergency_half = cone_half_angle(params.width, near);
    const T start = params.mount_yaw + params.first_angle;
    T front = ScanConstants<T>::kInfinity;
    T lateral = T(0);
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!(range >= T(0) && range < ScanConstants<T>::kInfinity)) continue;
      const T angle = start + T(i) * params.angle_increment;
      T radius;
      T bearing;
      scan::body_polar(range, std::cos(angle), std::sin(angle), params.mount_x, params.mount_y,
                       radius, bearing);
      if (math::absolute(bearing) <= emergency_half && radius < near)
        return {true, T(1), correction};
      const T along = radius * std::cos(bearing);
      const T across = radius * std::sin(bearing);
      if (math::absolute(across) < half_width && along > T(0) && along < far) {
        if (along < front) front = along;
        lateral += across;
      }
    }
    if (front == ScanConstants<T>::kInfinity)
      return {false, T(0), correction * std::exp(-dt / params.hold_time)};
    const T side = lateral > T(0) ? T(-1) : T(1);
    return {false, math::ramp(front, far, near), side * params.turn_gain * (T(1) - front / far)};
  }
};

/// The wandering standpoint algorithm (book 7.2.6, Algorithm 7.12, corrected band and the
/// 360-degree fix): (ranges[Beams], x, y, heading, goal_x, goal_y) -> (v, omega).
template <class T, std::size_t Beams>
struct WanderingStandpoint {
  static constexpr std::size_t kInputs = Beams + 5;
  static constexpr std::size_t kOutputs = 2;  // v [m/s], omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  enum Phase : int { kToGoal = 0, kFollow = 1, kArrived = 2 };
  struct Params : scan::ScanGeometry<T> {
    T sensor_range = T(3.0);      // [m]
    T follow_distance = T(0.6);   // [m]
    T width = T(0.4);             // [m]
    T speed = T(0.3);             // [m/s]
    T turn_gain = T(2.0);         // [1/s]
    T goal_tolerance = T(0.1);    // [m]
    T gap = T(0.3);               // [m]
    T preference_time = T(20.0);  // [s]
  };
  struct Memory {
    int state;
    T side;          // +1: obstacle kept on the right
    T turning;       // [rad] since the last check
    T checkpoint;    // goal distance at the last check [m]
    T larger_for;    // [s]
    T last_heading;  // [rad], NaN before the first cycle
  };
  Params params{};
  Memory memory{};

  void reset() noexcept {
    memory = {kToGoal, T(1), T(0), ScanConstants<T>::kNaN, T(0), ScanConstants<T>::kNaN};
  }
  void transfer(const Inputs& in, T /*iota*/, T dt, Outputs& out) const noexcept {
    if (!heading_for_goal(in)) {
      out[0] = out[1] = T(0);
      return;
    }
    Memory next{};
    cycle(in, dt, next, out);
  }
  T target_rating(const Inputs& in) const noexcept {
    if (!heading_for_goal(in)) return T(1);
    const T distance = std::hypot(in[Beams + 3] - in[Beams], in[Beams + 4] - in[Beams + 1]);
    if (distance <= params.goal_tolerance) return T(0);
    return T(1) - std::exp(-distance / params.sensor_range);
  }
  T activity(const Inputs& in, T iota, T /*rating*/) const noexcept {
    return heading_for_goal(in) ? iota : T(0);
  }
  void commit(const Inputs& in, T /*iota*/, T dt) noexcept {
    if (!heading_for_goal(in)) return;  // no pose or goal: the memory as it was
    Memory next{};
    Outputs out{};
    cycle(in, dt, next, out);
    memory = next;
  }

 private:
  // The pose and the goal all finite; a planner without a plan hands over NaN, and a fusion
  // would weigh a NaN command by the activity 0 into NaN.
  static bool heading_for_goal(const Inputs& in) noexcept {
    for (std::size_t i = Beams; i < Beams + 5; ++i)
      if (!std::isfinite(in[i])) return false;
    return true;
  }
  struct Polar {
    std::array<T, Beams> radius;
    std::array<T, Beams> bearing;
  };
  void polar(const Inputs& in, Polar& points) const noexcept {
    const T start = params.mount_yaw + params.first_angle;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T angle = start + T(i) * params.angle_increment;
      const T range = in[i];
      if (range >= T(0) && range < ScanConstants<T>::kInfinity) {
        scan::body_polar(range, std::cos(angle), std::sin(angle), params.mount_x,
                         params.mount_y, points.radius[i], points.bearing[i]);
      } else {
        points.radius[i] = ScanConstants<T>::kInfinity;
        points.bearing[i] = angle;
      }
    }
  }
  T corridor(const Polar& points, T goal_bearing, T goal_distance) const noexcept {
    const T reach = std::min(params.sensor_range, goal_distance);
    T nearest = ScanConstants<T>::kInfinity;
    for (std::size_t i = 0; i < Beams; ++i) {
      if (points.radius[i] == ScanConstants<T>::kInfinity) continue;
      const T along = points.radius[i] * std::cos(points.bearing[i] - goal_bearing);
      const T lateral = points.radius[i] * std::sin(points.bearing[i] - goal_bearing);
      if (along > T(0) && along < reach && math::absolute(lateral) < T(0.5) * params.width &&
          along < nearest)
        nearest = along;
    }
    return nearest;
  }
  bool hit(const Polar& points, std::size_t i) const noexcept {
    return points.radius[i] < params.sensor_range;
  }
  // (alpha_l, alpha_r) of the obstacle around the beam nearest the goal; NaN: none.
  void edges(const Polar& points, T goal_bearing, T& left_angle, T& right_angle) const noexcept {
    std::size_t centre = 0;
    T best = ScanConstants<T>::kInfinity;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T offset = math::absolute(math::wrap_angle(points.bearing[i] - goal_bearing));
      if (offset < best) {
        centre = i;
        best = offset;
      }
    }
    if (!hit(points, centre)) {
      left_angle = right_angle = ScanConstants<T>::kNaN;
      return;
    }
    std::size_t left = centre;
    while (left + 1 < Beams && hit(points, left + 1) &&
           math::absolute(points.radius[left + 1] - points.radius[left]) < params.gap)
      ++left;
    std::size_t right = centre;
    while (right > 0 && hit(points, right - 1) &&
           math::absolute(points.radius[right - 1] - points.radius[right]) < params.gap)
      --right;
    left_angle = math::wrap_angle(points.bearing[left] - goal_bearing);
    right_angle = math::wrap_angle(goal_bearing - points.bearing[right]);
  }
  T boundary(const Polar& points, T side, T goal_bearing) const noexcept {
    constexpr T kPi = ScanConstants<T>::kPi;
    std::size_t index = Beams;
    T nearest = ScanConstants<T>::kInfinity;
    for (std::size_t i = 0; i < Beams; ++i) {
      if (points.radius[i] < nearest) {
        index = i;
        nearest = points.radius[i];
      }
    }
    if (index == Beams) return goal_bearing;
    const T follow = params.follow_distance;
    const T correction =
        math::clamp(T(2) * (nearest - follow) / follow, T(-0.25) * kPi, T(0.25) * kPi);
    return math::wrap_angle(points.bearing[index] + side * (T(0.5) * kPi - correction));
  }
  void cycle(const Inputs& in, T dt, Memory& next, Outputs& out) const noexcept {
    constexpr T kFullTurn = T(2) * ScanConstants<T>::kPi;
    next = memory;
    const T x = in[Beams];
    const T y = in[Beams + 1];
    const T heading = in[Beams + 2];
    const T goal_distance = std::hypot(in[Beams + 3] - x, in[Beams + 4] - y);
    const T goal_bearing =
        math::wrap_angle(std::atan2(in[Beams + 4] - y, in[Beams + 3] - x) - heading);
    if (next.last_heading != next.last_heading) {
      next.last_heading = heading;
      next.checkpoint = goal_distance;
    }
    const T change = math::wrap_angle(heading - next.last_heading);
    if (change == change) next.turning += change;
    if (math::absolute(next.turning) >= kFullTurn) {
      next.turning = T(0);
      if (!(goal_distance < next.checkpoint - params.goal_tolerance)) {
        next.larger_for = params.preference_time;
        next.side = -next.side;
      }
      next.checkpoint = goal_distance;
    }
    next.larger_for = math::maximum(T(0), next.larger_for - dt);
    next.last_heading = heading;
    if (goal_distance <= params.goal_tolerance) {
      next.state = kArrived;
      out[0] = out[1] = T(0);
      return;
    }
    Polar points;
    polar(in, points);
    const T blocking = corridor(points, goal_bearing, goal_distance);
    if (next.state == kFollow) {
      if (blocking == ScanConstants<T>::kInfinity) next.state = kToGoal;
    } else if (blocking <= params.follow_distance) {
      T left;
      T right;
      edges(points, goal_bearing, left, right);
      if (left == left) {
        const bool turn_left = (left <= right) != (next.larger_for > T(0));
        next.side = turn_left ? T(1) : T(-1);
      }
      next.state = kFollow;
    } else {
      next.state = kToGoal;
    }
    const T direction =
        next.state == kFollow ? boundary(points, next.side, goal_bearing) : goal_bearing;
    out[0] = params.speed * math::maximum(T(0), std::cos(direction));
    out[1] = params.turn_gain * direction;
  }
};

}  // namespace skills
}  // namespace ib2c
