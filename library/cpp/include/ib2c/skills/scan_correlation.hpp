// Scan correlation in the loop, header-only C++17: the rotation and shift of each scan
// against a reference scan by angle and point histograms (book 6.2.1, eqs. 6.1-6.15, with
// 6.7-6.8 corrected: scan 1 is turned by phi + delta_alpha).
//
// Mirrors ib2c.library.slam.skills_scan_correlation and the functions of
// ib2c.library.slam.scan_correlation it calls, operation for operation, so doubles agree with
// the Python class to rounding. Histograms live in fixed arrays (720 angle bins, 4 * 512 point
// bins); nothing allocates, every function is noexcept.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/feature_modules.hpp"
#include "ib2c/skills/scan_modules.hpp"

namespace ib2c {
namespace skills {

/// Network module slam.scan_correlation: (ranges[Beams]) -> (rotation, x, y) of the scan
/// against the first scan after a reset.
template <class T, std::size_t Beams>
struct ScanCorrelationModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 3;
  static constexpr std::size_t kMaxBins = 720;
  static constexpr std::size_t kMaxHalfRange = 512;
  static constexpr std::size_t kMaxPointBins = 4 * kMaxHalfRange;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T max_range = ScanConstants<T>::kInfinity;      // [m]
    T step = T(4);                                  // [1]
    T angle_bin = T(0.017453292519943295);          // [rad]
    T max_rotation = T(0.7853981633974483);         // [rad]
    T point_bin = T(0.06);                          // [m]
    T half_range = T(100);                          // [1]
    T max_shift = T(30);                            // [1]
  };
  Params params{};

  void reset() noexcept { have_reference_ = false; }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    using C = ScanConstants<T>;
    points_.update(in, params.first_angle, params.angle_increment, params.mount_x,
                   params.mount_y, params.mount_yaw, params.max_range);
    for (std::size_t i = 0; i < Beams; ++i) {
      if (points_.valid[i]) {
        const T x = points_.x[i], y = points_.y[i];
        distance_[i] = std::sqrt(x * x + y * y);
        bearing_[i] = std::atan2(y, x);
      } else {
        distance_[i] = bearing_[i] = C::kNaN;
      }
    }
    if (!have_reference_) {
      reference_distance_ = distance_;
      reference_bearing_ = bearing_;
      have_reference_ = true;
    }
    const std::size_t half_range = scan::whole(params.half_range, 1, kMaxHalfRange);
    const std::size_t pair = scan::whole(params.step, 1, Beams - 1);
    const T angle_bin = params.angle_bin > C::kPi / T(kMaxBins) ? params.angle_bin
                                                                : C::kPi / T(kMaxBins);
    std::size_t bins = static_cast<std::size_t>(std::nearbyint(C::kPi / angle_bin));
    if (bins < 1) bins = 1;
    if (bins > kMaxBins) bins = kMaxBins;
    histogram(reference_distance_, reference_bearing_, pair, bins, votes_0_);
    histogram(distance_, bearing_, pair, bins, votes_1_);
    const T width = C::kPi / T(bins);
    const T centre = rotation_lag(bins, width);
    if (std::isnan(centre)) {
      out[0] = out[1] = out[2] = C::kNaN;
      return;
    }
    const T rotation = centre * width;
    const std::size_t max_shift = scan::whole(params.max_shift, 1, 4 * half_range - 1);
    out[0] = rotation;
    out[1] = T(shift(reference_distance_, reference_bearing_, 0, rotation, half_range,
                     max_shift)) * params.point_bin;
    out[2] = T(shift(reference_distance_, reference_bearing_, 1, rotation, half_range,
                     max_shift)) * params.point_bin;
  }

 private:
  /// Angle histogram modulo pi of the lines through beams i and (i + pair) mod Beams.
  void histogram(const std::array<T, Beams>& distance, const std::array<T, Beams>& bearing,
                 std::size_t pair, std::size_t bins, std::array<T, kMaxBins>& votes) noexcept {
    using C = ScanConstants<T>;
    for (std::size_t j = 0; j < bins; ++j) votes[j] = T(0);
    const T width = C::kPi / T(bins);
    for (std::size_t i = 0; i < Beams; ++i) {
      const std::size_t k = (i + pair) % Beams;
      const T dx = distance[k] * std::cos(bearing[k]) - distance[i] * std::cos(bearing[i]);
      const T dy = distance[k] * std::sin(bearing[k]) - distance[i] * std::sin(bearing[i]);
      if (!std::isfinite(dx) || !std::isfinite(dy) || (dx == T(0) && dy == T(0))) continue;
      const T line = scan::floor_mod(std::atan2(dy, dx), C::kPi);
      const long index = static_cast<long>(std::floor(line / width));
      const long wrapped = ((index % long(bins)) + long(bins)) % long(bins);
      votes[static_cast<std::size_t>(wrapped)] += T(0.5) * (distance[i] + distance[k]);
    }
  }

  /// The refined lag m_a of the correlation peak (6.3-6.4); NaN without a positive peak.
  T rotation_lag(std::size_t bins, T width) noexcept {
    const long count = long(bins);
    T mean_0 = T(0), mean_1 = T(0);
    for (std::size_t j = 0; j < bins; ++j) {
      mean_0 += votes_0_[j];
      mean_1 += votes_1_[j];
    }
    mean_0 /= T(bins);
    mean_1 /= T(bins);
    const long first = -(count / 2);
    for (long row = 0; row < count; ++row) {  // lag m = first + row
      const long m = first + row;
      T sum = T(0);
      for (long k = 0; k < count; ++k) {
        const long j = (((k - m) % count) + count) % count;
        sum += (votes_1_[std::size_t(j)] - mean_1) * (votes_0_[std::size_t(k)] - mean_0);
      }
      correlation_[std::size_t(row)] = sum / (T(2) * T(count));
    }
    // the peak is searched where |m| below max_rotation / width, as Python does
    const T max_lag = params.max_rotation / width;
    long peak = -1;
    for (long row = 0; row < count; ++row) {
      const T lag = std::fabs(T(first + row));
      if (!(lag < max_lag)) continue;
      if (peak < 0 || correlation_[std::size_t(row)] > correlation_[std::size_t(peak)])
        peak = row;
    }
    if (peak < 0) return ScanConstants<T>::kNaN;
    T weighted = T(0), total = T(0);
    auto take = [&](long row) {
      const long unwrapped = (first + peak) + ((((row - peak + count / 2) % count) + count) %
                                               count - count / 2);
      weighted += correlation_[std::size_t(row)] * T(unwrapped);
      total += correlation_[std::size_t(row)];
    };
    take(peak);
    for (long direction = -1; direction <= 1; direction += 2) {
      long at = peak;
      for (long n = 0; n < count - 1; ++n) {
        const long next = (((at + direction) % count) + count) % count;
        if (correlation_[std::size_t(next)] <= T(0) || next == peak) break;
        take(next);
        at = next;
      }
    }
    if (!(total > T(0))) return ScanConstants<T>::kNaN;
    return weighted / total;
  }

  /// The shift m of the current scan's point histogram along `axis` (6.9-6.14).
  long shift(const std::array<T, Beams>& distance, const std::array<T, Beams>& bearing,
             int axis, T rotation, std::size_t half_range, std::size_t max_shift) noexcept {
    const std::size_t half_bins = 2 * half_range;
    const std::size_t count = 2 * half_bins;
    point_histogram(distance, bearing, axis, T(0), half_bins, histogram_0_);
    point_histogram(distance_, bearing_, axis, rotation, half_bins, histogram_1_);
    T mean_0 = T(0), mean_1 = T(0);
    for (std::size_t n = 0; n < count; ++n) {
      mean_0 += histogram_0_[n];
      mean_1 += histogram_1_[n];
    }
    mean_0 /= T(count);
    mean_1 /= T(count);
    long best_shift = 0;
    T best = -ScanConstants<T>::kInfinity;
    const long size = long(count);
    for (long m = -long(max_shift); m <= long(max_shift); ++m) {
      const long low = m > 0 ? m : 0;
      const long high = size + m < size ? size + m : size;
      T sum = T(0);
      for (long n = low; n < high; ++n) {
        sum += (histogram_0_[std::size_t(n)] - mean_0) *
               (histogram_1_[std::size_t(n - m)] - mean_1);
      }
      const T value = sum / (T(2) * T(half_range));
      if (value > best) {
        best = value;
        best_shift = m;
      }
    }
    return best_shift;
  }

  /// Counts of the bins n dx <= v < (n + 1) dx, n = -half_bins ... half_bins - 1, of the
  /// points r (cos, sin)(phi + rotation) along `axis`.
  void point_histogram(const std::array<T, Beams>& distance, const std::array<T, Beams>& bearing,
                       int axis, T rotation, std::size_t half_bins,
                       std::array<T, kMaxPointBins>& counts) noexcept {
    const std::size_t count = 2 * half_bins;
    for (std::size_t n = 0; n < count; ++n) counts[n] = T(0);
    for (std::size_t i = 0; i < Beams; ++i) {
      const T angle = bearing[i] + rotation;
      const T value = distance[i] * (axis == 0 ? std::cos(angle) : std::sin(angle));
      if (!std::isfinite(value)) continue;
      const T bin = std::floor(value / params.point_bin) + T(half_bins);
      if (!(bin >= T(0) && bin < T(count))) continue;
      counts[static_cast<std::size_t>(bin)] += T(1);
    }
  }

  bool have_reference_ = false;
  scan::ScanPoints<T, Beams> points_{};
  std::array<T, Beams> distance_{};
  std::array<T, Beams> bearing_{};
  std::array<T, Beams> reference_distance_{};
  std::array<T, Beams> reference_bearing_{};
  std::array<T, kMaxBins> votes_0_{};
  std::array<T, kMaxBins> votes_1_{};
  std::array<T, kMaxBins> correlation_{};
  std::array<T, kMaxPointBins> histogram_0_{};
  std::array<T, kMaxPointBins> histogram_1_{};
};

}  // namespace skills
}  // namespace ib2c
