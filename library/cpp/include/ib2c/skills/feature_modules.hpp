// Network modules for laser scan features, header-only C++17: wall direction by angle
// histogram and the box feature (book 4.4.2, L9-L10), range edges (L11) and the nearest wall
// line by split-and-merge with orthogonal regression (5.1.1, catalogue Appendix A).
//
// Mirrors ib2c.library.localization.skills_features operation for operation, sums in the same
// order, so doubles agree with the Python classes. Scan conventions as in scan_modules.hpp; a
// beam is a point only when its range is measured and below max_range. Every variable-size
// result lives in a buffer of capacity Beams (the histogram in one of kMaxBins); nothing
// allocates, every function is noexcept.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/scan_modules.hpp"

namespace ib2c {
namespace skills {

namespace scan {

/// A whole-number param: the fractional part dropped, clamped to [low, high], NaN -> low.
template <class T>
std::size_t whole(T value, std::size_t low, std::size_t high) noexcept {
  if (!(value >= T(low))) return low;
  if (value > T(high)) return high;
  return static_cast<std::size_t>(value);
}

/// Body-frame end points of a scan's measured beams nearer than max_range.
template <class T, std::size_t Beams>
struct ScanPoints {
  std::array<T, Beams> range{};
  std::array<T, Beams> x{};
  std::array<T, Beams> y{};
  std::array<bool, Beams> valid{};

  void update(const std::array<T, Beams>& ranges, T first_angle, T angle_increment, T mount_x,
              T mount_y, T mount_yaw, T max_range) noexcept {
    const T start = mount_yaw + first_angle;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T distance = ranges[i];
      range[i] = distance;
      if (distance >= T(0) && distance < max_range) {
        const T angle = start + T(i) * angle_increment;
        x[i] = mount_x + distance * std::cos(angle);
        y[i] = mount_y + distance * std::sin(angle);
        valid[i] = true;
      } else {
        x[i] = y[i] = ScanConstants<T>::kNaN;
        valid[i] = false;
      }
    }
  }
};

/// Range-weighted angle histogram (4.36-4.39) and its peak direction (4.38, bin centres).
template <class T>
struct WallHistogram {
  static constexpr std::size_t kMaxBins = 720;
  std::array<T, kMaxBins> votes{};

  /// Wall direction in [0, pi) [rad] and the share of the votes near the peak [1];
  /// both NaN when no pair votes.
  template <std::size_t Beams>
  void direction(const ScanPoints<T, Beams>& points, T step, T bin_width, T half_window,
                 T& direction_out, T& support_out) noexcept {
    using C = ScanConstants<T>;
    const std::size_t pair = whole(step, 1, Beams);
    const T quotient = C::kPi / bin_width;
    std::size_t bins = 0;
    if (!(quotient >= T(1))) {
      bins = 1;
    } else if (quotient > T(kMaxBins)) {
      bins = kMaxBins;
    } else {
      bins = static_cast<std::size_t>(std::nearbyint(quotient));  // half to even, as Python
    }
    const T width = C::kPi / T(bins);
    const std::size_t window = whole(half_window, 0, (bins - 1) / 2);
    for (std::size_t j = 0; j < bins; ++j) votes[j] = T(0);
    T total = T(0);
    for (std::size_t first = 0; first + pair < Beams; ++first) {
      const std::size_t second = first + pair;
      if (!(points.valid[first] && points.valid[second])) continue;
      const T dx = points.x[first] - points.x[second];
      const T dy = points.y[first] - points.y[second];
      if (dx == T(0) && dy == T(0)) continue;
      const T angle = floor_mod(std::atan2(dy, dx), C::kPi);
      const std::size_t index =
          static_cast<std::size_t>(std::floor(angle / width)) % bins;
      const T weight = T(0.5) * (points.range[first] + points.range[second]);
      votes[index] += weight;
      total += weight;
    }
    if (!(total > T(0))) {
      direction_out = support_out = C::kNaN;
      return;
    }
    std::size_t peak = 0;
    for (std::size_t j = 1; j < bins; ++j) {
      if (votes[j] > votes[peak]) peak = j;
    }
    T near = T(0);
    T weighted = T(0);
    const long long signed_window = static_cast<long long>(window);
    const long long signed_bins = static_cast<long long>(bins);
    for (long long offset = -signed_window; offset <= signed_window; ++offset) {
      const long long bin = static_cast<long long>(peak) + offset;
      const T vote = votes[static_cast<std::size_t>(((bin % signed_bins) + signed_bins) %
                                                    signed_bins)];
      near += vote;
      weighted += vote * ((T(bin) + T(0.5)) * width);
    }
    direction_out = floor_mod(weighted / near, C::kPi);
    support_out = near / total;
  }
};

/// Distance between the two strongest bins of sorted projection bin indices [m]; NaN
/// without points or without a second peak min_separation away.
template <class T>
T two_peak_distance(const T* indices, std::size_t count, T bin_width,
                    T min_separation) noexcept {
  T first = ScanConstants<T>::kNaN;
  std::size_t best = 0;
  for (std::size_t start = 0; start < count;) {
    std::size_t end = start;
    while (end < count && indices[end] == indices[start]) ++end;
    if (end - start > best) {
      best = end - start;
      first = indices[start];
    }
    start = end;
  }
  T second = ScanConstants<T>::kNaN;
  best = 0;
  for (std::size_t start = 0; start < count;) {
    std::size_t end = start;
    while (end < count && indices[end] == indices[start]) ++end;
    const T value = indices[start];
    if (std::fabs(value - first) * bin_width >= min_separation && end - start > best) {
      best = end - start;
      second = value;
    }
    start = end;
  }
  return best > 0 ? std::fabs(second - first) * bin_width : ScanConstants<T>::kNaN;
}

}  // namespace scan

/// Network module sensing.wall_direction: (ranges[Beams]) -> (direction [rad] in [0, pi),
/// room_heading [rad] in [0, pi/2), support [1]).
template <class T, std::size_t Beams>
struct WallDirectionModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T max_range = ScanConstants<T>::kInfinity;    // [m]
    T step = T(3);                                // pair distance k [beams]
    T bin_width = T(0.017453292519943295);        // [rad]
    T half_window = T(2);                         // [bins]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    points_.update(in, params.first_angle, params.angle_increment, params.mount_x,
                   params.mount_y, params.mount_yaw, params.max_range);
    T direction{};
    T support{};
    histogram_.direction(points_, params.step, params.bin_width, params.half_window,
                         direction, support);
    out[0] = direction;
    out[1] = std::isnan(direction)
                 ? ScanConstants<T>::kNaN
                 : scan::floor_mod(-direction, ScanConstants<T>::kPi / T(2));
    out[2] = support;
  }

 private:
  scan::ScanPoints<T, Beams> points_{};
  scan::WallHistogram<T> histogram_{};
};

/// Network module sensing.box_feature: (ranges[Beams]) -> (direction [rad], extent_along [m],
/// extent_across [m]).
template <class T, std::size_t Beams>
struct BoxFeatureModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T max_range = ScanConstants<T>::kInfinity;    // [m]
    T step = T(3);                                // pair distance k [beams]
    T bin_width = T(0.017453292519943295);        // [rad]
    T half_window = T(2);                         // [bins]
    T projection_bin = T(0.05);                   // [m]
    T min_separation = T(0.5);                    // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    points_.update(in, params.first_angle, params.angle_increment, params.mount_x,
                   params.mount_y, params.mount_yaw, params.max_range);
    T direction{};
    T support{};
    histogram_.direction(points_, params.step, params.bin_width, params.half_window,
                         direction, support);
    out[0] = direction;
    if (std::isnan(direction)) {
      out[1] = out[2] = ScanConstants<T>::kNaN;
      return;
    }
    const T cosine = std::cos(direction);
    const T sine = std::sin(direction);
    const T bin_width = params.projection_bin;
    std::size_t count = 0;
    for (std::size_t i = 0; i < Beams; ++i) {
      if (!points_.valid[i]) continue;
      const T x = points_.x[i];
      const T y = points_.y[i];
      along_[count] = std::floor((cosine * x + sine * y) / bin_width + T(0.5));
      across_[count] = std::floor((-sine * x + cosine * y) / bin_width + T(0.5));
      ++count;
    }
    std::sort(along_.begin(), along_.begin() + static_cast<std::ptrdiff_t>(count));
    std::sort(across_.begin(), across_.begin() + static_cast<std::ptrdiff_t>(count));
    out[1] = scan::two_peak_distance(along_.data(), count, bin_width, params.min_separation);
    out[2] = scan::two_peak_distance(across_.data(), count, bin_width, params.min_separation);
  }

 private:
  scan::ScanPoints<T, Beams> points_{};
  scan::WallHistogram<T> histogram_{};
  std::array<T, Beams> along_{};
  std::array<T, Beams> across_{};
};

/// Network module sensing.scan_edges (L11): (ranges[Beams]) -> (discontinuities [1],
/// nearest_range [m], nearest_bearing [rad]).
template <class T, std::size_t Beams>
struct ScanEdgesModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T max_range = ScanConstants<T>::kInfinity;    // [m]
    T threshold = T(0.3);                         // tau_r [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    points_.update(in, params.first_angle, params.angle_increment, params.mount_x,
                   params.mount_y, params.mount_yaw, params.max_range);
    const T threshold = params.threshold;
    std::size_t runs = 0;
    bool previous = false;
    T nearest = ScanConstants<T>::kNaN;
    T bearing = ScanConstants<T>::kNaN;
    for (std::size_t i = 1; i + 1 < Beams; ++i) {
      bool flagged = false;
      if (points_.valid[i - 1] && points_.valid[i] && points_.valid[i + 1]) {
        const T second =
            std::fabs(points_.range[i - 1] - T(2) * points_.range[i] + points_.range[i + 1]);
        flagged = second > threshold;
      }
      if (flagged) {
        if (!previous) ++runs;
        const T x = points_.x[i];
        const T y = points_.y[i];
        const T distance = std::sqrt(x * x + y * y);
        if (!(nearest <= distance)) {
          nearest = distance;
          bearing = std::atan2(y, x);
        }
      }
      previous = flagged;
    }
    out[0] = T(runs);
    out[1] = nearest;
    out[2] = bearing;
  }

 private:
  scan::ScanPoints<T, Beams> points_{};
};

/// Network module sensing.wall_line (Appendix A): (ranges[Beams]) -> (distance [m],
/// angle [rad] in (-pi/2, pi/2], length [m], segments [1]) of the nearest wall segment.
template <class T, std::size_t Beams>
struct WallLineModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 4;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T max_range = ScanConstants<T>::kInfinity;    // [m]
    T max_gap = T(0.3);                           // d [m]
    T tolerance = T(0.05);                        // epsilon [m]
    T min_points = T(5);                          // [points]
    T min_length = T(0.3);                        // [m]
    T side = T(0);                                // 1 left, -1 right, 0 either
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    using C = ScanConstants<T>;
    points_.update(in, params.first_angle, params.angle_increment, params.mount_x,
                   params.mount_y, params.mount_yaw, params.max_range);
    const T max_gap = params.max_gap;
    const T tolerance = params.tolerance;
    const std::size_t min_points = scan::whole(params.min_points, 1, Beams);
    const T min_length = params.min_length;
    const T side = params.side;
    std::size_t segments = 0;
    T best_reach = C::kNaN;
    T best_distance = C::kNaN;
    T best_angle = C::kNaN;
    T best_length = C::kNaN;
    std::size_t index = 0;
    while (index < Beams) {
      std::size_t size = 1;
      members_[0] = index;
      while (index + 1 < Beams) {
        if (near(index, index + 1, max_gap)) {
          index += 1;
        } else if (index + 2 < Beams && near(index, index + 2, max_gap)) {
          index += 2;  // index + 1 is a bridged outlier (a corner), not a member
        } else {
          break;
        }
        members_[size] = index;
        ++size;
      }
      ++index;
      if (!points_.valid[members_[0]] || size < min_points) continue;
      for (std::size_t k = 0; k < size; ++k) {
        cluster_x_[k] = points_.x[members_[k]];
        cluster_y_[k] = points_.y[members_[k]];
      }
      const std::size_t pieces = merge(split(size - 1, tolerance), tolerance);
      for (std::size_t k = 0; k < pieces; ++k) {
        const std::size_t q = piece_first_[k];
        const std::size_t r = piece_last_[k];
        if (r == q) continue;
        T mean_x{};
        T mean_y{};
        T gamma{};
        fit(q, r, mean_x, mean_y, gamma);
        const T normal_x = -std::sin(gamma);
        const T normal_y = std::cos(gamma);
        T offset = (cluster_x_[q] - mean_x) * normal_x + (cluster_y_[q] - mean_y) * normal_y;
        const T start_x = cluster_x_[q] - offset * normal_x;
        const T start_y = cluster_y_[q] - offset * normal_y;
        offset = (cluster_x_[r] - mean_x) * normal_x + (cluster_y_[r] - mean_y) * normal_y;
        const T along_x = cluster_x_[r] - offset * normal_x - start_x;
        const T along_y = cluster_y_[r] - offset * normal_y - start_y;
        const T squared = along_x * along_x + along_y * along_y;
        const T length = std::sqrt(squared);
        if (!(length >= min_length)) continue;
        T share = T(0);
        if (squared > T(0)) {
          share = -(start_x * along_x + start_y * along_y) / squared;
          if (share < T(0)) {
            share = T(0);
          } else if (share > T(1)) {
            share = T(1);
          }
        }
        const T closest_x = start_x + share * along_x;
        const T closest_y = start_y + share * along_y;
        if ((side > T(0.5) && !(closest_y > T(0))) || (side < T(-0.5) && !(closest_y < T(0))))
          continue;
        ++segments;
        const T reach = std::sqrt(closest_x * closest_x + closest_y * closest_y);
        if (!(best_reach <= reach)) {
          best_reach = reach;
          best_distance = std::fabs(mean_x * std::sin(gamma) - mean_y * std::cos(gamma));
          best_angle = gamma <= -(C::kPi / T(2)) ? gamma + C::kPi : gamma;
          best_length = length;
        }
      }
    }
    out[0] = best_distance;
    out[1] = best_angle;
    out[2] = best_length;
    out[3] = T(segments);
  }

 private:
  bool near(std::size_t i, std::size_t j, T max_gap) const noexcept {
    if (!(points_.valid[i] && points_.valid[j])) return false;
    const T dx = points_.x[i] - points_.x[j];
    const T dy = points_.y[i] - points_.y[j];
    return std::sqrt(dx * dx + dy * dy) < max_gap;
  }

  // Centroid and direction gamma = atan2(2a, b)/2 of cluster points first..last (5.8-5.16).
  void fit(std::size_t first, std::size_t last, T& mean_x, T& mean_y, T& gamma) const noexcept {
    const T count = T(last - first + 1);
    T sum_x = T(0);
    T sum_y = T(0);
    for (std::size_t k = first; k <= last; ++k) {
      sum_x += cluster_x_[k];
      sum_y += cluster_y_[k];
    }
    mean_x = sum_x / count;
    mean_y = sum_y / count;
    T product = T(0);
    T square_x = T(0);
    T square_y = T(0);
    for (std::size_t k = first; k <= last; ++k) {
      const T dx = cluster_x_[k] - mean_x;
      const T dy = cluster_y_[k] - mean_y;
      product += dx * dy;
      square_x += dx * dx;
      square_y += dy * dy;
    }
    gamma = T(0.5) * std::atan2(T(2) * product, square_x - square_y);
  }

  // Largest distance of cluster points first..last from their regression line [m].
  T line_deviation(std::size_t first, std::size_t last) const noexcept {
    T mean_x{};
    T mean_y{};
    T gamma{};
    fit(first, last, mean_x, mean_y, gamma);
    const T cosine = std::cos(gamma);
    const T sine = std::sin(gamma);
    T worst = T(0);
    for (std::size_t k = first; k <= last; ++k) {
      const T distance =
          std::fabs((cluster_y_[k] - mean_y) * cosine - (cluster_x_[k] - mean_x) * sine);
      if (distance > worst) worst = distance;
    }
    return worst;
  }

  // Iterative end-point fit of cluster points 0..last into pieces; returns their number.
  std::size_t split(std::size_t last, T tolerance) noexcept {
    std::size_t pieces = 0;
    stack_first_[0] = 0;
    stack_last_[0] = last;
    std::size_t top = 1;
    while (top > 0) {
      --top;
      const std::size_t q = stack_first_[top];
      const std::size_t r = stack_last_[top];
      if (r - q < 2) {
        piece_first_[pieces] = q;
        piece_last_[pieces] = r;
        ++pieces;
        continue;
      }
      const T psi = std::atan2(cluster_y_[r] - cluster_y_[q], cluster_x_[r] - cluster_x_[q]);
      const T cosine = std::cos(psi);
      const T sine = std::sin(psi);
      std::size_t worst = q + 1;
      T worst_distance = T(-1);
      for (std::size_t k = q + 1; k < r; ++k) {
        const T distance = std::fabs((cluster_y_[k] - cluster_y_[q]) * cosine -
                                     (cluster_x_[k] - cluster_x_[q]) * sine);
        if (distance > worst_distance) {
          worst = k;
          worst_distance = distance;
        }
      }
      if (worst_distance > tolerance) {
        stack_first_[top] = worst;
        stack_last_[top] = r;
        stack_first_[top + 1] = q;
        stack_last_[top + 1] = worst;
        top += 2;
      } else {
        piece_first_[pieces] = q;
        piece_last_[pieces] = r;
        ++pieces;
      }
    }
    return pieces;
  }

  // Joins neighbouring pieces in place while one line fits them; returns the merged number.
  std::size_t merge(std::size_t pieces, T tolerance) noexcept {
    std::size_t merged = 0;
    for (std::size_t k = 0; k < pieces; ++k) {
      const std::size_t q = piece_first_[k];
      const std::size_t r = piece_last_[k];
      if (merged > 0 && piece_last_[merged - 1] + 1 >= q &&
          line_deviation(piece_first_[merged - 1], r) <= tolerance) {
        piece_last_[merged - 1] = r;
        continue;
      }
      piece_first_[merged] = q;
      piece_last_[merged] = r;
      ++merged;
    }
    return merged;
  }

  scan::ScanPoints<T, Beams> points_{};
  std::array<std::size_t, Beams> members_{};
  std::array<T, Beams> cluster_x_{};
  std::array<T, Beams> cluster_y_{};
  std::array<std::size_t, Beams> stack_first_{};
  std::array<std::size_t, Beams> stack_last_{};
  std::array<std::size_t, Beams> piece_first_{};
  std::array<std::size_t, Beams> piece_last_{};
};

}  // namespace skills
}  // namespace ib2c
