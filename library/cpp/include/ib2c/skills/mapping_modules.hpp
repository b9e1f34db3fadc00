// Network modules building maps from a laser scan and the robot pose, header-only C++17.
//
// Mirrors ib2c.library.mapping.skills_occupancy and skills_sector_map operation for operation,
// so the cells a beam marks agree exactly with the Python classes (build without contraction
// of a*b+c into fused multiply-adds, -ffp-contract=off, as the generated code is). Conventions:
//   - the grid is Columns x Rows cells of edge `resolution`, row-major: element k*Columns + i
//     covers x in [origin_x + i d, origin_x + (i+1) d), y likewise with k;
//   - laser beam j points along phi_j = (mount_yaw + first_angle) + j * angle_increment in the
//     body frame from (mount_x, mount_y); a range that is not >= 0 carries no measurement, +inf
//     or a range >= max_range is no echo;
//   - the pose (x, y, theta) is in the map frame; a non-finite pose leaves the map unchanged.
// Storage is fixed by the template sizes; nothing allocates, every function is noexcept.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ib2c/skills/scan_modules.hpp"

namespace ib2c {
namespace skills {

namespace mapping {

/// Pieces of a ray shorter than this fraction of it (a pass through a lattice corner) [1].
template <class T>
constexpr T kDegenerate = T(1e-12);

/// Placement and cell edge of a grid, the params every mapping module has.
template <class T>
struct GridPlacement {
  T origin_x = T(0);       // [m]
  T origin_y = T(0);       // [m]
  T resolution = T(0.05);  // [m]
};

/// Whether a pose may update a map: every component finite and within 1e6 [m, m, rad], beyond
/// which cell indices would leave the integers (as `pose_is_known` in grid_signature.py).
template <class T>
bool pose_is_known(T x, T y, T theta) noexcept {
  const T limit = T(1e6);
  return std::fabs(x) <= limit && std::fabs(y) <= limit && std::fabs(theta) <= limit;
}

/// The grid-line crossings of one ray along one axis, in grid units: crossing m lies at
/// t_m = (line_m - start) / delta, the lines running away from the start (grid.trace_rays).
template <class T>
struct AxisCrossings {
  T start{};
  T delta{};
  T first{};
  std::size_t count = 0;
  bool forward = false;

  AxisCrossings(T start_, T delta_) noexcept : start(start_), delta(delta_) {
    first = std::floor(start);
    count = static_cast<std::size_t>(std::fabs(std::floor(start + delta) - first));
    forward = delta > T(0);
  }

  T at(std::size_t m) const noexcept {
    const T line = forward ? (first + T(1)) + T(m) : first - T(m);
    return (line - start) / delta;
  }
};

/// Every cell the ray from (u0x, u0y) to (u0x + dx, u0y + dy) (grid units) passes through, in
/// order; visit(i, k, last) for each one, last for the cell holding the end point. The x and y
/// crossings are merged by the sort key 2 ray + t of grid.trace_rays (x first on ties), so the
/// pieces and their midpoints are those of the Python traversal bit for bit.
template <class T, class Visit>
void trace_ray(std::size_t ray, T u0x, T u0y, T dx, T dy, Visit&& visit) noexcept {
  const AxisCrossings<T> along_x(u0x, dx);
  const AxisCrossings<T> along_y(u0y, dy);
  const T base = T(2) * T(ray);
  std::size_t mx = 0;
  std::size_t my = 0;
  // the next crossing of each axis and its sort key, recomputed only when it is taken
  T next_x = mx < along_x.count ? along_x.at(0) : T(0);
  T next_y = my < along_y.count ? along_y.at(0) : T(0);
  T key_x = base + next_x;
  T key_y = base + next_y;
  T t = T(0);
  for (;;) {
    const bool more_x = mx < along_x.count;
    const bool more_y = my < along_y.count;
    const bool more = more_x || more_y;
    T next = T(1);
    if (more_x && (!more_y || key_x <= key_y)) {
      next = next_x;
      if (++mx < along_x.count) {
        next_x = along_x.at(mx);
        key_x = base + next_x;
      }
    } else if (more_y) {
      next = next_y;
      if (++my < along_y.count) {
        next_y = along_y.at(my);
        key_y = base + next_y;
      }
    }
    if (next - t > kDegenerate<T> || !more) {
      const T middle = T(0.5) * (t + next);
      visit(std::floor(u0x + middle * dx), std::floor(u0y + middle * dy), !more);
    }
    if (!more) return;
    t = next;
  }
}

/// P = 1 - 1 / (1 + e^L), the probability of occupied from log-odds.
template <class T>
T log_odds_probability(T log_odds) noexcept {
  return T(1) - T(1) / (T(1) + std::exp(log_odds));
}

/// Sector of a bearing, floor(((phi - start) mod 2pi) / width); -1 outside every sector.
template <class T>
long sector_index(T bearing, T start, T width, std::size_t count) noexcept {
  const T index = std::floor(scan::floor_mod(bearing - start, ScanConstants<T>::kTwoPi) / width);
  return index < T(count) ? static_cast<long>(index) : -1L;
}

/// The index of cell (i, k) given as floors, or -1 outside a Columns x Rows grid.
template <std::size_t Columns, std::size_t Rows, class T>
long cell_index(T i, T k) noexcept {
  if (!(i >= T(0) && i < T(Columns) && k >= T(0) && k < T(Rows))) return -1L;
  return static_cast<long>(k) * static_cast<long>(Columns) + static_cast<long>(i);
}

}  // namespace mapping

/// Network module mapping.occupancy_grid (book 5.2): (ranges[Beams], x, y, theta) ->
/// (occupancy[Cells], known). Each measured beam is traced exactly; a beam's end cell is a hit
/// when it has an echo, the cells before it misses; a cell's log-odds move once per scan by
/// hits * hit_log_odds + misses * miss_log_odds and are clamped.
template <class T, std::size_t Beams, std::size_t Columns, std::size_t Rows, std::size_t Cells>
struct OccupancyGridModule {
  static_assert(Cells == Columns * Rows, "cells must be columns * rows");
  static constexpr std::size_t kInputs = Beams + 3;
  static constexpr std::size_t kOutputs = Cells + 1;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T>, mapping::GridPlacement<T> {
    T max_range = T(8);             // [m]
    T hit_log_odds = T(0.85);       // l_occ [1]
    T miss_log_odds = T(-0.4);      // l_free [1]
    T lowest_log_odds = T(-4);      // [1]
    T highest_log_odds = T(4);      // [1]
  };
  Params params{};

  void reset() noexcept {
    log_odds_.fill(T(0));
    probability_.fill(T(0.5));
    hit_count_.fill(0);
    miss_count_.fill(0);
    observed_.fill(false);
    observed_count_ = 0;
  }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T x = in[Beams];
    const T y = in[Beams + 1];
    const T theta = in[Beams + 2];
    if (mapping::pose_is_known(x, y, theta)) update(in, x, y, theta);
    for (std::size_t cell = 0; cell < Cells; ++cell) out[cell] = probability_[cell];
    out[Cells] = T(observed_count_) / T(Cells);
  }

  /// The log-odds of cell (row k, column i) [1].
  T log_odds(std::size_t k, std::size_t i) const noexcept { return log_odds_[k * Columns + i]; }

 private:
  void count(long cell, bool hit) noexcept {
    if (cell < 0) return;
    const auto index = static_cast<std::size_t>(cell);
    if (hit_count_[index] == 0 && miss_count_[index] == 0) touched_[touched_count_++] =
        static_cast<std::uint32_t>(index);
    if (hit) {
      ++hit_count_[index];
    } else {
      ++miss_count_[index];
    }
  }

  void update(const Inputs& in, T x, T y, T theta) noexcept {
    const Params& p = params;
    const T c = std::cos(theta);
    const T s = std::sin(theta);
    const T start_x = x + (c * p.mount_x - s * p.mount_y);
    const T start_y = y + (s * p.mount_x + c * p.mount_y);
    const T d = p.resolution;
    const T u0x = (start_x - p.origin_x) / d;
    const T u0y = (start_y - p.origin_y) / d;
    const T first = p.mount_yaw + p.first_angle;
    touched_count_ = 0;
    std::size_t ray = 0;
    for (std::size_t j = 0; j < Beams; ++j) {
      const T range = in[j];
      if (!(range >= T(0))) continue;
      const bool echo = range < p.max_range;
      const T reach = echo ? range : p.max_range;
      const T angle = first + T(j) * p.angle_increment;
      const T cos_phi = std::cos(angle);
      const T sin_phi = std::sin(angle);
      const T world_cos = cos_phi * c - sin_phi * s;
      const T world_sin = cos_phi * s + sin_phi * c;
      const T end_x = world_cos * reach + start_x;
      const T end_y = world_sin * reach + start_y;
      const T dx = (end_x - p.origin_x) / d - u0x;
      const T dy = (end_y - p.origin_y) / d - u0y;
      mapping::trace_ray(ray++, u0x, u0y, dx, dy, [&](T i, T k, bool last) noexcept {
        count(mapping::cell_index<Columns, Rows>(i, k), last && echo);
      });
    }
    for (std::size_t n = 0; n < touched_count_; ++n) {
      const std::size_t cell = touched_[n];
      T value = log_odds_[cell] + T(hit_count_[cell]) * p.hit_log_odds;
      value = value + T(miss_count_[cell]) * p.miss_log_odds;
      if (value < p.lowest_log_odds) value = p.lowest_log_odds;
      if (value > p.highest_log_odds) value = p.highest_log_odds;
      log_odds_[cell] = value;
      probability_[cell] = mapping::log_odds_probability(value);
      hit_count_[cell] = 0;
      miss_count_[cell] = 0;
      if (!observed_[cell]) {
        observed_[cell] = true;
        ++observed_count_;
      }
    }
  }

  std::array<T, Cells> log_odds_{};
  std::array<T, Cells> probability_{};
  std::array<std::uint32_t, Cells> hit_count_{};   // of the scan being added
  std::array<std::uint32_t, Cells> miss_count_{};  // of the scan being added
  std::array<std::uint32_t, Cells> touched_{};     // cells counted in this scan
  std::array<bool, Cells> observed_{};
  std::size_t touched_count_ = 0;
  std::size_t observed_count_ = 0;
};

/// Network module mapping.sector_map (book 5.3): (ranges[Beams], x, y, theta) ->
/// (clearances[Sectors], bearings[Sectors], nearest, nearest_bearing, counters[Cells]). The
/// polar sector map about the body origin and the ARTOS two-step update of the hit/miss
/// counters: each sector's echo cell a hit, each window cell centre nearer than its measured
/// sector's echo (max_range without one) a miss; counters are hits - misses.
template <class T, std::size_t Beams, std::size_t Sectors, std::size_t Columns, std::size_t Rows,
          std::size_t Cells>
struct SectorMapModule {
  static_assert(Cells == Columns * Rows, "cells must be columns * rows");
  static constexpr std::size_t kInputs = Beams + 3;
  static constexpr std::size_t kOutputs = 2 * Sectors + 2 + Cells;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T>, scan::BodyOutline<T>, mapping::GridPlacement<T> {
    T span = T(4.1887902047863905);  // 240 deg [rad]
    T max_range = T(8);              // [m]
    T window_x = T(3);               // [m]
    T window_y = T(3);               // [m]
  };
  Params params{};

  void reset() noexcept {
    hits_.fill(0);
    misses_.fill(0);
  }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    using C = ScanConstants<T>;
    const Params& p = params;
    const T start = T(-0.5) * p.span;
    const T width = p.span / T(Sectors);
    sectors(in, start, width);
    T nearest = C::kNaN;
    T nearest_bearing = C::kNaN;
    for (std::size_t s = 0; s < Sectors; ++s) {
      T clearance;
      T bearing;
      if (!measured_[s]) {
        clearance = bearing = C::kNaN;
      } else if (nearest_[s] == C::kInfinity) {
        clearance = C::kInfinity;
        bearing = start + width * (T(s) + T(0.5));
      } else {
        bearing = bearing_[s];
        const T gap = nearest_[s] - scan::body_extent(std::cos(bearing), std::sin(bearing),
                                                      p.body_radius, p.body_half_length,
                                                      p.body_half_width);
        clearance = gap > T(0) ? gap : T(0);
      }
      out[s] = clearance;
      out[Sectors + s] = bearing;
      if (!(nearest <= clearance) && clearance == clearance) {
        nearest = clearance;
        nearest_bearing = bearing;
      }
    }
    out[2 * Sectors] = nearest;
    out[2 * Sectors + 1] = nearest_bearing;
    const T x = in[Beams];
    const T y = in[Beams + 1];
    const T theta = in[Beams + 2];
    if (mapping::pose_is_known(x, y, theta)) {
      mark_echoes(x, y, theta);
      clear_window(x, y, theta, start, width);
    }
    for (std::size_t cell = 0; cell < Cells; ++cell)
      out[2 * Sectors + 2 + cell] = T(static_cast<long>(hits_[cell]) -
                                      static_cast<long>(misses_[cell]));
  }

 private:
  void sectors(const Inputs& in, T start, T width) noexcept {
    const Params& p = params;
    nearest_.fill(ScanConstants<T>::kInfinity);
    measured_.fill(false);
    const T first = p.mount_yaw + p.first_angle;
    for (std::size_t j = 0; j < Beams; ++j) {
      const T range = in[j];
      if (!(range >= T(0))) continue;
      const T angle = first + T(j) * p.angle_increment;
      T radius{};
      T bearing{};
      scan::body_polar(range, std::cos(angle), std::sin(angle), p.mount_x, p.mount_y, radius,
                       bearing);
      const long sector = mapping::sector_index(bearing, start, width, Sectors);
      if (sector < 0) continue;
      const auto s = static_cast<std::size_t>(sector);
      measured_[s] = true;
      if (range < p.max_range && radius < nearest_[s]) {
        nearest_[s] = radius;
        bearing_[s] = bearing;
      }
    }
  }

  void mark_echoes(T x, T y, T theta) noexcept {
    const Params& p = params;
    for (std::size_t s = 0; s < Sectors; ++s) {
      const T radius = nearest_[s];
      if (radius == ScanConstants<T>::kInfinity) continue;
      const T world = bearing_[s] + theta;
      const T i = std::floor((x + radius * std::cos(world) - p.origin_x) / p.resolution);
      const T k = std::floor((y + radius * std::sin(world) - p.origin_y) / p.resolution);
      const long cell = mapping::cell_index<Columns, Rows>(i, k);
      if (cell >= 0) ++hits_[static_cast<std::size_t>(cell)];
    }
  }

  void clear_window(T x, T y, T theta, T start, T width) noexcept {
    const Params& p = params;
    for (std::size_t s = 0; s < Sectors; ++s) {
      const T limit = nearest_[s] == ScanConstants<T>::kInfinity ? p.max_range : nearest_[s];
      squared_limit_[s] = measured_[s] ? limit * limit : ScanConstants<T>::kNaN;
    }
    for (std::size_t k = 0; k < Rows; ++k) {
      const T dy = (p.origin_y + (T(k) + T(0.5)) * p.resolution) - y;
      if (!(std::fabs(dy) <= p.window_y)) continue;
      for (std::size_t i = 0; i < Columns; ++i) {
        const T dx = (p.origin_x + (T(i) + T(0.5)) * p.resolution) - x;
        if (!(std::fabs(dx) <= p.window_x)) continue;
        const long s = mapping::sector_index(std::atan2(dy, dx) - theta, start, width,
                                             Sectors);
        if (s < 0) continue;
        if (dx * dx + dy * dy < squared_limit_[static_cast<std::size_t>(s)])
          ++misses_[k * Columns + i];
      }
    }
  }

  std::array<T, Sectors> nearest_{};
  std::array<T, Sectors> bearing_{};
  std::array<T, Sectors> squared_limit_{};
  std::array<bool, Sectors> measured_{};
  std::array<std::int32_t, Cells> hits_{};
  std::array<std::int32_t, Cells> misses_{};
};

}  // namespace skills
}  // namespace ib2c
