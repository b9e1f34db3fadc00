// Actuation modules of ib2c.library.kinematics.skills, header-only C++17.
//
// kinematics.differential.inverse / .forward with the same operations in the same order as
// the Python modules. Params are read each step, so live tuning takes effect at once.
#pragma once

#include <array>
#include <cstddef>

namespace ib2c {
namespace kinematics {


/// Inputs {v [m/s], omega [rad/s]} -> outputs {left, right} [rad/s].
template <class T>
struct DifferentialInverseModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T track_width = T(0.5);   // [m]
    T wheel_radius = T(0.1);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const T half_track = T(0.5) * params.track_width;
    out[0] = (in[0] - half_track * in[1]) / params.wheel_radius;
    out[1] = (in[0] + half_track * in[1]) / params.wheel_radius;
  }
};

/// Inputs {left, right} [rad/s] -> outputs {v [m/s], omega [rad/s]}.
template <class T>
struct DifferentialForwardModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T track_width = T(0.5);   // [m]
    T wheel_radius = T(0.1);  // [m]
  };
  Params params{};

  void reset() noexcept {}
  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    out[0] = T(0.5) * params.wheel_radius * (in[0] + in[1]);
    out[1] = params.wheel_radius * (in[1] - in[0]) / params.track_width;
  }
};

}  // namespace kinematics
}  // namespace ib2c
