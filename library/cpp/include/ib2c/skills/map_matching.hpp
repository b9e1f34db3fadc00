// Scan-to-map matching in the loop, header-only C++17: a pose fix from point-to-point ICP of
// each scan on a grid of the mean scan points per cell (book 6.2.2, the 2-D closed form).
//
// Mirrors ib2c.library.slam.map_matching (PointMap, ScanMatch) and
// ib2c.library.slam.skills_map_matching (MapMatcher) operation for operation, sums in index
// order, so doubles agree with the Python classes to the last bits (their docstrings state the
// algorithm). The map has Cells cells in fixed arrays; nothing allocates, every function is
// noexcept.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/feature_modules.hpp"
#include "ib2c/skills/mapping_modules.hpp"
#include "ib2c/skills/scan_modules.hpp"

namespace ib2c {
namespace skills {

namespace slam {

/// A grid whose cells keep the count and the mean of the points inserted into them; cell
/// (row k, column i) is element k * Columns + i.
template <class T, std::size_t Columns, std::size_t Rows>
struct PointMap {
  static constexpr std::size_t kCells = Columns * Rows;
  T origin_x = T(0);      // [m]
  T origin_y = T(0);      // [m]
  T resolution = T(0.05);  // [m]
  std::array<long, kCells> hits{};
  std::array<T, kCells> sum_x{};
  std::array<T, kCells> sum_y{};
  std::array<T, kCells> mean_x{};
  std::array<T, kCells> mean_y{};

  void reset() noexcept {
    hits.fill(0);
    sum_x.fill(T(0));
    sum_y.fill(T(0));
    mean_x.fill(T(0));
    mean_y.fill(T(0));
  }

  /// Column and row of (x, y) [m]; false when farther than one cell outside the grid.
  bool column_row(T x, T y, long& column, long& row) const noexcept {
    const T c = std::isfinite(x) ? std::floor((x - origin_x) / resolution) : T(-2);
    const T r = std::isfinite(y) ? std::floor((y - origin_y) / resolution) : T(-2);
    if (!(c >= T(-1) && c <= T(Columns) && r >= T(-1) && r <= T(Rows))) return false;
    column = static_cast<long>(c);
    row = static_cast<long>(r);
    return true;
  }

  /// Add the point (x, y) [m] to its cell; a point outside the grid is dropped.
  void insert(T x, T y) noexcept {
    long column = 0, row = 0;
    if (!column_row(x, y, column, row)) return;
    if (column < 0 || column >= long(Columns) || row < 0 || row >= long(Rows)) return;
    const auto cell = static_cast<std::size_t>(row) * Columns + static_cast<std::size_t>(column);
    const long count = hits[cell] + 1;
    hits[cell] = count;
    sum_x[cell] += x;
    sum_y[cell] += y;
    mean_x[cell] = sum_x[cell] / T(count);
    mean_y[cell] = sum_y[cell] / T(count);
  }

  /// The cell of the nearest mean point among the 3 x 3 cells around (x, y) with at least
  /// min_hits points and within the squared distance limit [m^2] (rows outer, columns inner,
  /// the first of equally near ones); -1 when there is none.
  long nearest(T x, T y, long min_hits, T limit, T& best_squared) const noexcept {
    long column = 0, row = 0;
    long best = -1;
    best_squared = std::numeric_limits<T>::quiet_NaN();
    if (!column_row(x, y, column, row)) return best;
    const long first_row = row - 1 > 0 ? row - 1 : 0;
    const long last_row = row + 2 < long(Rows) ? row + 2 : long(Rows);
    const long first_column = column - 1 > 0 ? column - 1 : 0;
    const long last_column = column + 2 < long(Columns) ? column + 2 : long(Columns);
    for (long k = first_row; k < last_row; ++k) {
      for (long i = first_column; i < last_column; ++i) {
        const auto cell = static_cast<std::size_t>(k) * Columns + static_cast<std::size_t>(i);
        if (hits[cell] < min_hits) continue;
        const T dx = mean_x[cell] - x;
        const T dy = mean_y[cell] - y;
        const T squared = dx * dx + dy * dy;
        if (squared <= limit && (best < 0 || squared < best_squared)) {
          best = static_cast<long>(cell);
          best_squared = squared;
        }
      }
    }
    return best;
  }
};

/// Point-to-point ICP of up to Capacity body-frame points on a PointMap.
template <class T, std::size_t Capacity>
struct ScanMatch {
  T pose_x = std::numeric_limits<T>::quiet_NaN();      // [m]
  T pose_y = std::numeric_limits<T>::quiet_NaN();      // [m]
  T pose_theta = std::numeric_limits<T>::quiet_NaN();  // [rad]
  T rms = std::numeric_limits<T>::quiet_NaN();         // [m]

  /// Register the first `count` body points on `grid` from the predicted pose; the pairs
  /// of the final pose (pose_* and rms are set).
  template <class Map>
  std::size_t match(const Map& grid, const std::array<T, Capacity>& body_x,
                    const std::array<T, Capacity>& body_y, std::size_t count, T x, T y,
                    T theta, std::size_t iterations, long min_hits,
                    T max_pair_distance) noexcept {
    T c = std::cos(theta), s = std::sin(theta);
    for (std::size_t i = 0; i < count; ++i) {
      placed_x_[i] = c * body_x[i] - s * body_y[i] + x;
      placed_y_[i] = s * body_x[i] + c * body_y[i] + y;
    }
    const T limit = max_pair_distance * max_pair_distance;
    T angle = T(0), shift_x = T(0), shift_y = T(0), total = T(0);
    std::size_t pairs = pair(grid, count, angle, shift_x, shift_y, min_hits, limit, total);
    for (std::size_t k = 0; k < iterations; ++k) {
      if (pairs < 3) break;
      align(grid, count, pairs, angle, shift_x, shift_y);
      pairs = pair(grid, count, angle, shift_x, shift_y, min_hits, limit, total);
    }
    c = std::cos(angle);
    s = std::sin(angle);
    pose_x = c * x - s * y + shift_x;
    pose_y = s * x + c * y + shift_y;
    pose_theta = theta + angle;
    rms = pairs > 0 ? std::sqrt(total / T(pairs)) : std::numeric_limits<T>::quiet_NaN();
    return pairs;
  }

 private:
  template <class Map>
  std::size_t pair(const Map& grid, std::size_t count, T angle, T shift_x, T shift_y,
                   long min_hits, T limit, T& total) noexcept {
    const T c = std::cos(angle), s = std::sin(angle);
    std::size_t pairs = 0;
    total = T(0);
    for (std::size_t i = 0; i < count; ++i) {
      const T px = placed_x_[i], py = placed_y_[i];
      T squared = T(0);
      partner_[i] =
          grid.nearest(c * px - s * py + shift_x, s * px + c * py + shift_y, min_hits, limit,
                       squared);
      if (partner_[i] >= 0) {
        ++pairs;
        total += squared;
      }
    }
    return pairs;
  }

  template <class Map>
  void align(const Map& grid, std::size_t count, std::size_t pairs, T& angle, T& shift_x,
             T& shift_y) const noexcept {
    T dx = T(0), dy = T(0), mx = T(0), my = T(0);
    for (std::size_t i = 0; i < count; ++i) {
      if (partner_[i] < 0) continue;
      const auto cell = static_cast<std::size_t>(partner_[i]);
      dx += placed_x_[i];
      dy += placed_y_[i];
      mx += grid.mean_x[cell];
      my += grid.mean_y[cell];
    }
    const T n = T(pairs);
    dx = dx / n;
    dy = dy / n;
    mx = mx / n;
    my = my / n;
    T cross = T(0), dot = T(0);
    for (std::size_t i = 0; i < count; ++i) {
      if (partner_[i] < 0) continue;
      const auto cell = static_cast<std::size_t>(partner_[i]);
      const T ax = placed_x_[i] - dx, ay = placed_y_[i] - dy;
      const T bx = grid.mean_x[cell] - mx, by = grid.mean_y[cell] - my;
      cross += ax * by - ay * bx;
      dot += ax * bx + ay * by;
    }
    angle = std::atan2(cross, dot);
    const T c = std::cos(angle), s = std::sin(angle);
    shift_x = mx - (c * dx - s * dy);
    shift_y = my - (s * dx + c * dy);
  }

  std::array<T, Capacity> placed_x_{};
  std::array<T, Capacity> placed_y_{};
  std::array<long, Capacity> partner_{};
};

}  // namespace slam

/// Network module slam.map_matcher: (ranges[Beams], x, y, theta, v, omega) -> (x, y, theta,
/// sigma, rms, matched_fraction); see ib2c.library.slam.skills_map_matching.
template <class T, std::size_t Beams, std::size_t Columns, std::size_t Rows, std::size_t Cells>
struct MapMatcherModule {
  static_assert(Cells == Columns * Rows, "cells must be columns * rows");
  static constexpr std::size_t kInputs = Beams + 5;
  static constexpr std::size_t kOutputs = 6;
  static constexpr std::size_t kMaxPeriod = 1000;
  static constexpr std::size_t kMaxIterations = 50;
  static constexpr std::size_t kMaxHits = 1000;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T>, mapping::GridPlacement<T> {
    T max_range = ScanConstants<T>::kInfinity;  // [m]
    T period = T(5);                            // [cycles]
    T iterations = T(5);                        // [1]
    T max_pair_distance = T(0.1);               // [m]
    T min_hits = T(2);                          // [1]
    T min_pairs = T(30);                        // [1]
    T accept_fraction = T(0.5);                 // [1]
    T accept_rms = T(0.03);                     // [m]
    T max_correction = T(0.2);                  // [m]
    T max_turn = T(0.1);                        // [rad]
    T min_sigma = T(0.01);                      // [m]
  };
  Params params{};

  void reset() noexcept {
    grid_.reset();
    calls_ = 0;
    pending_ = 0;
  }

  void step(const Inputs& in, T dt, Outputs& out) noexcept {
    const Params& p = params;
    const std::size_t call = calls_++;
    for (std::size_t k = 0; k < kOutputs; ++k) out[k] = ScanConstants<T>::kNaN;
    T x = in[Beams], y = in[Beams + 1], theta = in[Beams + 2];
    const bool known = std::isfinite(x) && std::isfinite(y) && std::isfinite(theta);
    grid_.origin_x = p.origin_x;
    grid_.origin_y = p.origin_y;
    grid_.resolution = p.resolution;
    if (pending_ > 0 && known) {
      // the last call's scan, placed by the estimate the filter made with its fix
      const T c = std::cos(theta), s = std::sin(theta);
      for (std::size_t i = 0; i < pending_; ++i)
        grid_.insert(c * body_x_[i] - s * body_y_[i] + x, s * body_x_[i] + c * body_y_[i] + y);
    }
    pending_ = 0;
    if (call % scan::whole(p.period, 1, kMaxPeriod) != 0 || !known) return;
    const T speed = in[Beams + 3], turn = in[Beams + 4];
    if (std::isfinite(speed) && std::isfinite(turn)) {
      const T heading = theta + T(0.5) * turn * dt;
      const T distance = speed * dt;
      x += distance * std::cos(heading);
      y += distance * std::sin(heading);
      theta += turn * dt;
    }
    for (std::size_t i = 0; i < Beams; ++i) ranges_[i] = in[i];
    points_.update(ranges_, p.first_angle, p.angle_increment, p.mount_x, p.mount_y,
                   p.mount_yaw, p.max_range);
    std::size_t count = 0;
    for (std::size_t i = 0; i < Beams; ++i) {
      if (!points_.valid[i]) continue;
      body_x_[count] = points_.x[i];
      body_y_[count] = points_.y[i];
      ++count;
    }
    const std::size_t pairs = match_.match(
        grid_, body_x_, body_y_, count, x, y, theta, scan::whole(p.iterations, 0, kMaxIterations),
        static_cast<long>(scan::whole(p.min_hits, 1, kMaxHits)), p.max_pair_distance);
    const T fraction = count > 0 ? T(pairs) / T(count) : ScanConstants<T>::kNaN;
    const T dx = match_.pose_x - x, dy = match_.pose_y - y;
    const T limit = p.max_correction;
    if (T(pairs) >= p.min_pairs && fraction >= p.accept_fraction &&
        match_.rms <= p.accept_rms && dx * dx + dy * dy <= limit * limit &&
        std::fabs(match_.pose_theta - theta) <= p.max_turn) {
      out[0] = match_.pose_x;
      out[1] = match_.pose_y;
      out[2] = match_.pose_theta;
      const T error = match_.rms / std::sqrt(T(pairs));
      out[3] = error < p.min_sigma ? p.min_sigma : error;
    }
    out[4] = match_.rms;
    out[5] = fraction;
    pending_ = count;
  }

 private:
  std::size_t calls_ = 0;
  std::size_t pending_ = 0;  // points of the last call's scan, inserted on this call
  std::array<T, Beams> ranges_{};
  scan::ScanPoints<T, Beams> points_{};
  std::array<T, Beams> body_x_{};
  std::array<T, Beams> body_y_{};
  slam::PointMap<T, Columns, Rows> grid_{};
  slam::ScanMatch<T, Beams> match_{};
};

}  // namespace skills
}  // namespace ib2c
