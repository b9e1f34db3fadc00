// Absolute position fixes and visual odometry of ib2c.library.localization.skills_fixes,
// header-only C++17.
//
// localization.three_bearings (book 4.5.3, eqs. 4.40-4.58 corrected), localization.
// trilateration (4.5.4, 4.59 with R1/R2 swapped back), localization.twin_laser_beacon (4.5.5,
// eqs. 4.61 exact form and 4.62), localization.gps_local (4.6, WGS-84 to east-north-up) and
// localization.visual_odometry (4.3, planar closed-form rigid fit). Same operations in the
// same order as the Python modules and the library functions they call (landmarks,
// active_landmarks, gps, optical_flow); noexcept, no allocation. Angles in rad.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/kinematics_pose.hpp"

namespace ib2c {
namespace skills {
namespace fixes {

template <class T>
constexpr T kPi = T(3.141592653589793238462643383279502884L);

template <class T>
constexpr T nan() noexcept {
  return std::numeric_limits<T>::quiet_NaN();
}

/// math.remainder(angle, 2*pi): the angle in [-pi, pi] [rad].
template <class T>
T wrap(T angle) noexcept {
  return std::remainder(angle, T(2) * kPi<T>);
}

/// landmarks.bearing_circle: centre of the circle of the points that see q at `angle` CCW
/// from p; false when |sin(angle)| <= sin(min_angle) or p == q.
template <class T>
bool bearing_circle(T px, T py, T qx, T qy, T angle, T min_angle, T& centre_x,
                    T& centre_y) noexcept {
  const T chord_x = qx - px;
  const T chord_y = qy - py;
  const T length = std::sqrt(chord_x * chord_x + chord_y * chord_y);
  const T phi = wrap(angle);
  const T sin_phi = std::sin(phi);
  if (std::fabs(sin_phi) <= std::sin(min_angle) || length == T(0)) return false;
  const T normal_x = -chord_y / length;
  const T normal_y = chord_x / length;
  const T offset = T(0.5) * length * (std::cos(phi) / sin_phi);
  centre_x = T(0.5) * (px + qx) + offset * normal_x;
  centre_y = T(0.5) * (py + qy) + offset * normal_y;
  return true;
}

/// landmarks.pose_from_three_bearings: false at a singular configuration.
template <class T>
bool pose_from_three_bearings(const std::array<T, 6>& marks, T bearing1, T bearing2,
                              T bearing3, T min_centre_distance, T min_angle, T& x, T& y,
                              T& theta) noexcept {
  T c1x{}, c1y{}, c2x{}, c2y{};
  if (!bearing_circle(marks[0], marks[1], marks[2], marks[3], bearing2 - bearing1, min_angle,
                      c1x, c1y))
    return false;
  if (!bearing_circle(marks[2], marks[3], marks[4], marks[5], bearing3 - bearing2, min_angle,
                      c2x, c2y))
    return false;
  const T between_x = c2x - c1x;
  const T between_y = c2y - c1y;
  const T distance = std::sqrt(between_x * between_x + between_y * between_y);
  if (distance < min_centre_distance) return false;
  // both circles pass through landmark 2; the robot is its mirror image across M1M2
  const T axis_x = between_x / distance;
  const T axis_y = between_y / distance;
  const T offset_x = marks[2] - c1x;
  const T offset_y = marks[3] - c1y;
  const T along = offset_x * axis_x + offset_y * axis_y;
  x = c1x + T(2) * along * axis_x - offset_x;
  y = c1y + T(2) * along * axis_y - offset_y;
  theta = wrap(std::atan2(marks[1] - y, marks[0] - x) - bearing1);
  return true;
}

/// landmarks.circle_intersections for circles about p1 and p2 (p1 != p2): the point left
/// of p1 -> p2 and the one right of it, y' clamped to 0 when the circles miss.
template <class T>
void circle_intersections(T p1x, T p1y, T r1, T p2x, T p2y, T r2, T& left_x, T& left_y,
                          T& right_x, T& right_y) noexcept {
  const T axis_x = p2x - p1x;
  const T axis_y = p2y - p1y;
  const T distance = std::sqrt(axis_x * axis_x + axis_y * axis_y);
  const T ex = axis_x / distance;
  const T ey = axis_y / distance;
  const T perp_x = -ey;
  const T perp_y = ex;
  const T along = (r1 * r1 - r2 * r2 + distance * distance) / (T(2) * distance);
  const T rest = r1 * r1 - along * along;
  const T across = std::sqrt(T(0) > rest ? T(0) : rest);  // Python max(rest, 0.0)
  left_x = p1x + along * ex + across * perp_x;
  left_y = p1y + along * ey + across * perp_y;
  right_x = p1x + along * ex - across * perp_x;
  right_y = p1y + along * ey - across * perp_y;
}

/// gps.geodetic_to_ecef on WGS-84.
template <class T>
void geodetic_to_ecef(T latitude, T longitude, T height, T& x, T& y, T& z) noexcept {
  const T semi_major_axis = T(6378137.0);
  const T flattening = T(1) / T(298.257223563);
  const T e2 = flattening * (T(2) - flattening);
  const T sin_lat = std::sin(latitude);
  const T cos_lat = std::cos(latitude);
  const T normal = semi_major_axis / std::sqrt(T(1) - e2 * sin_lat * sin_lat);
  x = (normal + height) * cos_lat * std::cos(longitude);
  y = (normal + height) * cos_lat * std::sin(longitude);
  z = (normal * (T(1) - e2) + height) * sin_lat;
}

/// optical_flow.planar_point_motion: a static point (x, y) of the previous robot frame in
/// the current one after the robot moved by (dx, dy, dtheta).
template <class T>
void planar_point_motion(T dx, T dy, T dtheta, T x, T y, T& moved_x, T& moved_y) noexcept {
  const T c = std::cos(dtheta);
  const T s = std::sin(dtheta);
  const T u = x - dx;
  const T v = y - dy;
  moved_x = c * u + s * v;
  moved_y = c * v - s * u;
}

}  // namespace fixes

/// Network module localization.three_bearings: (bearing1, bearing2, bearing3) -> (x, y,
/// theta); NaN at singular configurations and for non-finite bearings.
template <class T>
struct ThreeBearingsModule {
  static constexpr std::size_t kInputs = 3;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T landmark1_x = T(0);  // [m]
    T landmark1_y = T(5);
    T landmark2_x = T(5);
    T landmark2_y = T(5);
    T landmark3_x = T(5);
    T landmark3_y = T(0);
    T min_angle = T(1e-6);            // [rad]
    T min_centre_distance = T(1e-6);  // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    T x = fixes::nan<T>(), y = fixes::nan<T>(), theta = fixes::nan<T>();
    if (std::isfinite(in[0]) && std::isfinite(in[1]) && std::isfinite(in[2])) {
      const std::array<T, 6> marks{params.landmark1_x, params.landmark1_y, params.landmark2_x,
                                   params.landmark2_y, params.landmark3_x, params.landmark3_y};
      T fx{}, fy{}, ftheta{};
      if (fixes::pose_from_three_bearings(marks, in[0], in[1], in[2],
                                          params.min_centre_distance, params.min_angle, fx, fy,
                                          ftheta)) {
        x = fx;
        y = fy;
        theta = ftheta;
      }
    }
    out[0] = x;
    out[1] = y;
    out[2] = theta;
  }
};

/// Network module localization.trilateration: (range1, range2, prior_x, prior_y) -> (x, y);
/// NaN when the circles miss by more than range_tolerance.
template <class T>
struct TrilaterationModule {
  static constexpr std::size_t kInputs = 4;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T landmark1_x = T(0);  // [m]
    T landmark1_y = T(0);
    T landmark2_x = T(5);
    T landmark2_y = T(0);
    T side = T(1);             // >= 0: left of landmark 1 -> landmark 2
    T range_tolerance = T(0);  // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T range_1 = in[0], range_2 = in[1], prior_x = in[2], prior_y = in[3];
    T x = fixes::nan<T>(), y = fixes::nan<T>();
    if (std::isfinite(range_1) && std::isfinite(range_2) && range_1 >= T(0) &&
        range_2 >= T(0)) {
      const T bx = params.landmark2_x - params.landmark1_x;
      const T by = params.landmark2_y - params.landmark1_y;
      const T baseline = std::sqrt(bx * bx + by * by);
      const T outside = baseline - (range_1 + range_2);
      const T inside = std::fabs(range_1 - range_2) - baseline;
      const T gap = outside >= inside ? outside : inside;  // Python max(outside, inside)
      if (baseline > T(0) && gap <= params.range_tolerance) {
        T left_x{}, left_y{}, right_x{}, right_y{};
        fixes::circle_intersections(params.landmark1_x, params.landmark1_y, range_1,
                                    params.landmark2_x, params.landmark2_y, range_2, left_x,
                                    left_y, right_x, right_y);
        bool use_left = params.side >= T(0);
        if (std::isfinite(prior_x) && std::isfinite(prior_y)) {
          const T lx = left_x - prior_x, ly = left_y - prior_y;
          const T rx = right_x - prior_x, ry = right_y - prior_y;
          const T to_left = lx * lx + ly * ly;
          const T to_right = rx * rx + ry * ry;
          if (to_left != to_right) use_left = to_left < to_right;
        }
        x = use_left ? left_x : right_x;
        y = use_left ? left_y : right_y;
      }
    }
    out[0] = x;
    out[1] = y;
  }
};

/// Network module localization.twin_laser_beacon: (period, twin_interval,
/// twin_to_single_interval, heading) -> (distance, beacon_bearing, x, y, bearing).
template <class T>
struct TwinLaserBeaconModule {
  static constexpr std::size_t kInputs = 4;
  static constexpr std::size_t kOutputs = 5;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T separation = T(0.1);     // [m]
    T beacon_x = T(0);         // [m]
    T beacon_y = T(0);         // [m]
    T beacon_heading = T(0);   // [rad]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T period = in[0], twin = in[1], single = in[2], heading = in[3];
    T distance = fixes::nan<T>(), beacon_bearing = fixes::nan<T>();
    T x = fixes::nan<T>(), y = fixes::nan<T>(), bearing = fixes::nan<T>();
    if (std::isfinite(period) && std::isfinite(twin) && std::isfinite(single) &&
        period > T(0) && T(0) < twin && twin <= T(0.5) * period && T(0) <= single &&
        single < period) {
      distance = params.separation / (T(2) * std::sin(fixes::kPi<T> * twin / period));
      const T omega = fixes::kPi<T> * (single + T(0.5) * twin) / period;
      beacon_bearing = fixes::wrap(omega);
      const T direction = params.beacon_heading + omega;
      x = params.beacon_x + distance * std::cos(direction);
      y = params.beacon_y + distance * std::sin(direction);
      if (std::isfinite(heading)) {
        bearing = fixes::wrap(params.beacon_heading + omega + fixes::kPi<T> - heading);
      }
    }
    out[0] = distance;
    out[1] = beacon_bearing;
    out[2] = x;
    out[3] = y;
    out[4] = bearing;
  }
};

/// Network module localization.gps_local: (latitude, longitude, height) -> (east, north,
/// up) about the origin params, WGS-84; NaN beyond |latitude| = pi/2.
template <class T>
struct GpsLocalModule {
  static constexpr std::size_t kInputs = 3;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T origin_latitude = T(0);   // [rad]
    T origin_longitude = T(0);  // [rad]
    T origin_height = T(0);     // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T latitude = in[0], longitude = in[1], height = in[2];
    T east = fixes::nan<T>(), north = fixes::nan<T>(), up = fixes::nan<T>();
    if (std::isfinite(latitude) && std::isfinite(longitude) && std::isfinite(height) &&
        std::fabs(latitude) <= T(0.5) * fixes::kPi<T>) {
      T ox{}, oy{}, oz{}, px{}, py{}, pz{};
      fixes::geodetic_to_ecef(params.origin_latitude, params.origin_longitude,
                              params.origin_height, ox, oy, oz);
      fixes::geodetic_to_ecef(latitude, longitude, height, px, py, pz);
      // gps.enu_rotation rows, applied as in LocalTangentPlane.ecef_to_enu
      const T sl = std::sin(params.origin_latitude), cl = std::cos(params.origin_latitude);
      const T so = std::sin(params.origin_longitude), co = std::cos(params.origin_longitude);
      const T dx = px - ox, dy = py - oy, dz = pz - oz;
      east = -so * dx + co * dy + T(0) * dz;
      north = -sl * co * dx + -sl * so * dy + cl * dz;
      up = cl * co * dx + cl * so * dy + sl * dz;
    }
    out[0] = east;
    out[1] = north;
    out[2] = up;
  }
};

/// Network module localization.visual_odometry: matched features of two frames -> motion
/// increment (dx, dy, dtheta), integrated pose (x, y, theta) and the features used.
template <class T, std::size_t Features>
struct VisualOdometryModule {
  static_assert(Features >= 1, "at least one feature slot");
  static constexpr std::size_t kPreviousX = 0;
  static constexpr std::size_t kPreviousY = Features;
  static constexpr std::size_t kCurrentX = 2 * Features;
  static constexpr std::size_t kCurrentY = 3 * Features;
  static constexpr std::size_t kPredictedDx = 4 * Features;
  static constexpr std::size_t kPredictedDy = 4 * Features + 1;
  static constexpr std::size_t kPredictedDtheta = 4 * Features + 2;
  static constexpr std::size_t kInputs = 4 * Features + 3;
  static constexpr std::size_t kOutputs = 7;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T outlier_threshold = T(0.2);  // [m]
    T min_features = T(2);
  };
  Params params{};

  void reset() noexcept {
    x_ = T(0);
    y_ = T(0);
    theta_ = T(0);
  }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T pdx = in[kPredictedDx], pdy = in[kPredictedDy], pdtheta = in[kPredictedDtheta];
    const bool predicted = std::isfinite(pdx) && std::isfinite(pdy) && std::isfinite(pdtheta);
    const T limit = params.outlier_threshold * params.outlier_threshold;
    std::size_t count = 0;
    T sum_ax = T(0), sum_ay = T(0), sum_bx = T(0), sum_by = T(0);
    for (std::size_t i = 0; i < Features; ++i) {
      const T ax = in[kPreviousX + i], ay = in[kPreviousY + i];
      const T bx = in[kCurrentX + i], by = in[kCurrentY + i];
      kept_[i] = false;
      if (!(std::isfinite(ax) && std::isfinite(ay) && std::isfinite(bx) && std::isfinite(by)))
        continue;
      if (predicted) {
        T qx{}, qy{};
        fixes::planar_point_motion(pdx, pdy, pdtheta, ax, ay, qx, qy);
        const T ex = bx - qx, ey = by - qy;
        if (!(ex * ex + ey * ey <= limit)) continue;
      }
      kept_[i] = true;
      ++count;
      sum_ax += ax;
      sum_ay += ay;
      sum_bx += bx;
      sum_by += by;
    }
    T dx = fixes::nan<T>(), dy = fixes::nan<T>(), dtheta = fixes::nan<T>();
    const T used = static_cast<T>(count);
    if (count >= 2 && used >= params.min_features) {
      const T mean_ax = sum_ax / used, mean_ay = sum_ay / used;
      const T mean_bx = sum_bx / used, mean_by = sum_by / used;
      T cross = T(0), dot = T(0);
      for (std::size_t i = 0; i < Features; ++i) {
        if (!kept_[i]) continue;
        const T ux = in[kPreviousX + i] - mean_ax, uy = in[kPreviousY + i] - mean_ay;
        const T vx = in[kCurrentX + i] - mean_bx, vy = in[kCurrentY + i] - mean_by;
        cross += uy * vx - ux * vy;
        dot += ux * vx + uy * vy;
      }
      if (!(cross == T(0) && dot == T(0))) {
        dtheta = std::atan2(cross, dot);
        const T c = std::cos(dtheta), s = std::sin(dtheta);
        dx = mean_ax - (c * mean_bx - s * mean_by);
        dy = mean_ay - (s * mean_bx + c * mean_by);
      }
      if (std::isfinite(dx) && std::isfinite(dy) && std::isfinite(dtheta)) {
        T world_x{}, world_y{};
        kinematics::body_to_world_velocity(theta_, dx, dy, world_x, world_y);
        x_ += world_x;
        y_ += world_y;
        theta_ += dtheta;
      } else {  // sums overflowed: no fit either
        dx = fixes::nan<T>();
        dy = fixes::nan<T>();
        dtheta = fixes::nan<T>();
      }
    }
    out[0] = dx;
    out[1] = dy;
    out[2] = dtheta;
    out[3] = x_;
    out[4] = y_;
    out[5] = theta_;
    out[6] = used;
  }

 private:
  std::array<bool, Features> kept_{};
  T x_ = T(0);
  T y_ = T(0);
  T theta_ = T(0);
};

}  // namespace skills
}  // namespace ib2c
