// Obstacle cone / safety fence from a laser scan (book 4.4.1), header-only C++17.
//
// Mirrors ib2c.library.localization.safety_fence: a beam at angle phi is inside the cone of
// reach r0 when |phi| <= atan2(b, 2 r0); an obstacle there nearer than r0 triggers the level.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ib2c {
namespace skills {

enum class FenceState : int { kFree = 0, kEvade = 1, kEmergencyStop = 2 };

/// Half the opening angle of the obstacle cone, alpha/2 = atan2(b, 2 r0) [rad].
template <class T>
T cone_half_angle(T width, T reach) noexcept {
  return std::atan2(width, T(2) * reach);
}

template <class T, std::size_t Beams>
struct SafetyFence {
  T width = T(0.6);               // b [m]
  T emergency_distance = T(0.5);  // r01 [m]
  T evade_distance = T(1.5);      // r02 [m]
  std::array<T, Beams> angles{};  // beam angles, 0 = driving direction, CCW [rad]

  FenceState classify(const std::array<T, Beams>& ranges) const noexcept {
    const T emergency_half = cone_half_angle(width, emergency_distance);
    const T evade_half = cone_half_angle(width, evade_distance);
    bool evade = false;
    for (std::size_t i = 0; i < Beams; ++i) {
      const T magnitude = std::fabs(angles[i]);
      if (magnitude <= emergency_half && ranges[i] < emergency_distance)
        return FenceState::kEmergencyStop;
      if (magnitude <= evade_half && ranges[i] < evade_distance) evade = true;
    }
    return evade ? FenceState::kEvade : FenceState::kFree;
  }

  // Nearest range left of, inside and right of the evade cone (infinity where empty).
  void sector_distances(const std::array<T, Beams>& ranges,
                        std::array<T, 3>& out) const noexcept {
    const T evade_half = cone_half_angle(width, evade_distance);
    out.fill(std::numeric_limits<T>::infinity());
    for (std::size_t i = 0; i < Beams; ++i) {
      const std::size_t sector =
          std::fabs(angles[i]) <= evade_half ? 1 : (angles[i] > T(0) ? 0 : 2);
      if (ranges[i] < out[sector]) out[sector] = ranges[i];
    }
  }
};

}  // namespace skills
}  // namespace ib2c
