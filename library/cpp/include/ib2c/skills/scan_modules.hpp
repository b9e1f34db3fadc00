// Network modules on a range scan: sector clearances and the safety fence, header-only C++17.
//
// Mirrors ib2c.library.sensing.skills_scan operation for operation, so doubles agree with the
// Python classes. Conventions (the module doc of skills_scan says more):
//   - laser beam i points along phi_i = (mount_yaw + first_angle) + i * angle_increment in the
//     body frame and starts at (mount_x, mount_y); its end point is mount + r_i (cos, sin);
//   - sonar k of a ring sits at ring_radius (cos, sin)(phi_k), phi_k = first_angle + k 2pi/N;
//   - a range that is not >= 0 (NaN, negative) carries no measurement; +inf is an open beam;
//   - clearance = |end point| - extent of the body (circle union box) along the beam, >= 0;
//   - sectors are closed, CCW from `from` to `to`, 1e-12 rad tolerance at both borders;
//   - a sector's clearance is the smallest over its measured beams, NaN when there is none.
// Nothing allocates; every function is noexcept.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/safety_fence.hpp"

namespace ib2c {
namespace skills {

template <class T>
struct ScanConstants {
  static constexpr T kPi = T(3.141592653589793238462643383279502884L);
  static constexpr T kTwoPi = T(2) * kPi;
  static constexpr T kSectorTolerance = T(1e-12);  // [rad]
  static constexpr T kAxisTolerance = T(1e-12);    // [1]
  static constexpr T kNaN = std::numeric_limits<T>::quiet_NaN();
  static constexpr T kInfinity = std::numeric_limits<T>::infinity();
};

namespace scan {

/// Python's float remainder value % divisor: the sign of the divisor.
template <class T>
T floor_mod(T value, T divisor) noexcept {
  T remainder = std::fmod(value, divisor);
  if (remainder != T(0)) {
    if ((divisor < T(0)) != (remainder < T(0))) remainder += divisor;
  } else {
    remainder = std::copysign(T(0), divisor);
  }
  return remainder;
}

/// True when a range carries a measurement (not NaN, not negative).
template <class T>
bool has_measurement(T range) noexcept {
  return range >= T(0);
}

/// NaN-aware running minimum: a NaN `nearest` takes the value, a NaN value is never taken.
template <class T>
void keep_nearest(T& nearest, T value) noexcept {
  if (!(nearest <= value)) nearest = value;
}

/// Closed sector CCW from low to high, 1e-12 rad tolerance at both borders.
template <class T>
bool in_sector(T bearing, T low, T high) noexcept {
  using C = ScanConstants<T>;
  if (high - low >= C::kTwoPi - C::kSectorTolerance) return true;
  const T offset = floor_mod(bearing - low, C::kTwoPi);
  return offset <= floor_mod(high - low, C::kTwoPi) + C::kSectorTolerance ||
         offset >= C::kTwoPi - C::kSectorTolerance;
}

/// Distance from the body origin to the outline (circle union box) along a direction [m].
template <class T>
T body_extent(T cosine, T sine, T radius, T half_length, T half_width) noexcept {
  using C = ScanConstants<T>;
  T box = C::kInfinity;
  if (std::fabs(cosine) > C::kAxisTolerance) box = half_length / std::fabs(cosine);
  if (std::fabs(sine) > C::kAxisTolerance) {
    const T side = half_width / std::fabs(sine);
    if (side < box) box = side;
  }
  return radius < box ? box : radius;
}

/// Clearance of one measured beam (range >= 0 or +inf) [m].
template <class T>
T beam_clearance(T range, T cosine, T sine, T mount_x, T mount_y, T extent) noexcept {
  if (range == ScanConstants<T>::kInfinity) return ScanConstants<T>::kInfinity;
  const T x = mount_x + range * cosine;
  const T y = mount_y + range * sine;
  const T gap = std::sqrt(x * x + y * y) - extent;
  return gap > T(0) ? gap : T(0);
}

/// Distance [m] and bearing [rad] of a measured beam's end point from the body origin.
template <class T>
void body_polar(T range, T cosine, T sine, T mount_x, T mount_y, T& distance,
                T& bearing) noexcept {
  if (range == ScanConstants<T>::kInfinity) {
    distance = ScanConstants<T>::kInfinity;
    bearing = std::atan2(sine, cosine);
    return;
  }
  const T x = mount_x + range * cosine;
  const T y = mount_y + range * sine;
  distance = std::sqrt(x * x + y * y);
  bearing = std::atan2(y, x);
}

/// The simulator's named sectors (front, front_left, left, front_right, right, rear,
/// nearest) as from/to bearings [rad]; the literals are Python's math.radians values.
template <class T>
struct NamedSectors {
  static constexpr std::size_t kCount = 7;
  static constexpr std::array<T, kCount> kLow{
      T(-0.4363323129985824), T(0.4363323129985824), T(1.2217304763960306),
      T(-1.2217304763960306), T(-1.9198621771937625), T(2.356194490192345),
      -ScanConstants<T>::kPi};
  static constexpr std::array<T, kCount> kHigh{
      T(0.4363323129985824), T(1.2217304763960306), T(1.9198621771937625),
      T(-0.4363323129985824), T(-1.2217304763960306), T(3.9269908169872414),
      ScanConstants<T>::kPi};
};

#ifndef __cpp_inline_variables
// Before C++17 a static constexpr member that is odr-used (indexed) needs a definition.
template <class T>
constexpr std::array<T, NamedSectors<T>::kCount> NamedSectors<T>::kLow;
template <class T>
constexpr std::array<T, NamedSectors<T>::kCount> NamedSectors<T>::kHigh;
#endif

/// The geometry params every laser-scan module has: beam i points along
/// mount_yaw + first_angle + i * angle_increment from (mount_x, mount_y) in the body frame.
template <class T>
struct ScanGeometry {
  T first_angle = T(-1.5707963267948966);      // [rad]
  T angle_increment = T(0.017453292519943295);  // [rad]
  T mount_x = T(0);                             // [m]
  T mount_y = T(0);                             // [m]
  T mount_yaw = T(0);                           // [rad]
};

/// The body outline of the clearance modules: a circle and a box about the body origin.
template <class T>
struct BodyOutline {
  T body_radius = T(0);       // [m]
  T body_half_length = T(0);  // [m]
  T body_half_width = T(0);   // [m]
};

}  // namespace scan

/// Network module sensing.scan_clearances: (ranges[Beams]) -> (front, front_left, left,
/// front_right, right, rear, nearest, sectors[7]) [m]; `sectors` repeats the seven.
template <class T, std::size_t Beams>
struct ScanClearancesModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 2 * scan::NamedSectors<T>::kCount;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T>, scan::BodyOutline<T> {
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    using Sectors = scan::NamedSectors<T>;
    out.fill(ScanConstants<T>::kNaN);
    const T start = params.mount_yaw + params.first_angle;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!scan::has_measurement(range)) continue;
      const T angle = start + T(i) * params.angle_increment;
      const T c = std::cos(angle);
      const T s = std::sin(angle);
      const T extent = scan::body_extent(c, s, params.body_radius, params.body_half_length,
                                         params.body_half_width);
      const T clearance = scan::beam_clearance(range, c, s, params.mount_x, params.mount_y,
                                               extent);
      for (std::size_t k = 0; k < Sectors::kCount; ++k) {
        if (scan::in_sector(angle, Sectors::kLow[k], Sectors::kHigh[k]))
          scan::keep_nearest(out[k], clearance);
      }
    }
    for (std::size_t k = 0; k < Sectors::kCount; ++k) out[Sectors::kCount + k] = out[k];
  }
};

/// Network module sensing.sector_clearance: (ranges[Beams]) -> (clearance [m]) of the sector
/// from_angle..to_angle (CCW, closed).
template <class T, std::size_t Beams>
struct SectorClearanceModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 1;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T>, scan::BodyOutline<T> {
    T from_angle = T(-0.4363323129985824);        // [rad]
    T to_angle = T(0.4363323129985824);           // [rad]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    out[0] = ScanConstants<T>::kNaN;
    const T start = params.mount_yaw + params.first_angle;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!scan::has_measurement(range)) continue;
      const T angle = start + T(i) * params.angle_increment;
      if (!scan::in_sector(angle, params.from_angle, params.to_angle)) continue;
      const T c = std::cos(angle);
      const T s = std::sin(angle);
      const T extent = scan::body_extent(c, s, params.body_radius, params.body_half_length,
                                         params.body_half_width);
      scan::keep_nearest(out[0], scan::beam_clearance(range, c, s, params.mount_x,
                                                      params.mount_y, extent));
    }
  }
};

/// Network module sensing.ring_clearances: (ranges[Count]) of a ring of radial sonars ->
/// (front, front_left, left, front_right, right, rear, nearest, sectors[7]) [m].
template <class T, std::size_t Count>
struct RingClearancesModule {
  static constexpr std::size_t kInputs = Count;
  static constexpr std::size_t kOutputs = 2 * scan::NamedSectors<T>::kCount;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::BodyOutline<T> {
    T first_angle = T(0);    // [rad]
    T ring_radius = T(0.2);  // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    using Sectors = scan::NamedSectors<T>;
    out.fill(ScanConstants<T>::kNaN);
    const T increment = ScanConstants<T>::kTwoPi / T(Count);
    for (std::size_t k = 0; k < Count; ++k) {
      const T range = in[k];
      if (!scan::has_measurement(range)) continue;
      const T angle = params.first_angle + T(k) * increment;
      const T c = std::cos(angle);
      const T s = std::sin(angle);
      const T extent = scan::body_extent(c, s, params.body_radius, params.body_half_length,
                                         params.body_half_width);
      const T clearance = scan::beam_clearance(range, c, s, params.ring_radius * c,
                                               params.ring_radius * s, extent);
      for (std::size_t j = 0; j < Sectors::kCount; ++j) {
        if (scan::in_sector(angle, Sectors::kLow[j], Sectors::kHigh[j]))
          scan::keep_nearest(out[j], clearance);
      }
    }
    for (std::size_t j = 0; j < Sectors::kCount; ++j) out[Sectors::kCount + j] = out[j];
  }
};

/// Network module sensing.safety_fence (book 4.4.1): (ranges[Beams]) -> (state: 0 free,
/// 1 evade, 2 emergency stop, NaN unknown; nearest_in_emergency_cone [m];
/// nearest_in_evade_cone [m]). Points are taken from the body origin.
template <class T, std::size_t Beams>
struct ScanSafetyFenceModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kOutputs = 3;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T width = T(0.6);                             // b [m]
    T emergency_distance = T(0.5);                // r01 [m]
    T evade_distance = T(1.5);                    // r02 [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T start = params.mount_yaw + params.first_angle;
    const T emergency_reach = params.emergency_distance;
    const T evade_reach = params.evade_distance;
    const T emergency_half = cone_half_angle(params.width, emergency_reach);
    const T evade_half = cone_half_angle(params.width, evade_reach);
    T nearest_emergency = ScanConstants<T>::kNaN;
    T nearest_evade = ScanConstants<T>::kNaN;
    bool emergency = false;
    bool evade = false;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!scan::has_measurement(range)) continue;
      const T angle = start + T(i) * params.angle_increment;
      T distance{};
      T bearing{};
      scan::body_polar(range, std::cos(angle), std::sin(angle), params.mount_x,
                       params.mount_y, distance, bearing);
      const T magnitude = std::fabs(bearing);
      if (magnitude <= emergency_half) {
        scan::keep_nearest(nearest_emergency, distance);
        if (distance < emergency_reach) emergency = true;
      }
      if (magnitude <= evade_half) {
        scan::keep_nearest(nearest_evade, distance);
        if (distance < evade_reach) evade = true;
      }
    }
    if (emergency) {
      out[0] = T(2);
    } else if (std::isnan(nearest_emergency) || std::isnan(nearest_evade)) {
      out[0] = ScanConstants<T>::kNaN;
    } else {
      out[0] = evade ? T(1) : T(0);
    }
    out[1] = nearest_emergency;
    out[2] = nearest_evade;
  }
};

/// Network module sensing.clearance_fusion: (first[7], second[7]) -> (front, front_left,
/// left, front_right, right, rear, nearest, sectors[7]) [m], the nearer of the two in each
/// sector; a NaN (not measured) gives way to the other.
template <class T>
struct ClearanceFusionModule {
  static constexpr std::size_t kSectors = 7;
  static constexpr std::size_t kInputs = 2 * kSectors;
  static constexpr std::size_t kOutputs = 2 * kSectors;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {};
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    for (std::size_t k = 0; k < kSectors; ++k) {
      const T first = in[k];
      const T second = in[kSectors + k];
      T value;
      if (first != first) {
        value = second;
      } else if (second != second) {
        value = first;
      } else {
        value = first <= second ? first : second;
      }
      out[k] = value;
      out[kSectors + k] = value;
    }
  }
};

}  // namespace skills
}  // namespace ib2c
