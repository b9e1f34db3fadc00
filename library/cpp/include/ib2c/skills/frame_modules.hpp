// Module kinematics.relative_target of ib2c.library.kinematics.skills_frames, header-only C++17.
//
// A world point seen from a pose: distance, bearing from the heading, body-frame position,
// with the functions of ib2c::math in the order of the Python module.
#pragma once

#include <array>
#include <cstddef>

#include "ib2c/math.hpp"

namespace ib2c {
namespace skills {

/// Inputs {target_x, target_y, x, y [m], theta [rad]} -> outputs {distance [m],
/// bearing [rad], body_x, body_y [m]}.
template <class T>
struct RelativeTargetModule {
  static constexpr std::size_t kInputs = 5;
  static constexpr std::size_t kOutputs = 4;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {};
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const T dx = in[0] - in[2];
    const T dy = in[1] - in[3];
    const T theta = in[4];
    const T cosine = ib2c::math::cos(theta);
    const T sine = ib2c::math::sin(theta);
    const T body_x = cosine * dx + sine * dy;
    const T body_y = cosine * dy - sine * dx;
    out[0] = ib2c::math::hypot(dx, dy);
    out[1] = ib2c::math::wrap_angle(ib2c::math::atan2(body_y, body_x));
    out[2] = body_x;
    out[3] = body_y;
  }
};

}  // namespace skills
}  // namespace ib2c
