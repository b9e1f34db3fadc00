// Odometry + landmark/position EKF of ib2c.library.localization.ekf, header-only C++17.
//
// State (x, y, theta). Prediction along the mid-step heading with the noise of (v, omega)
// mapped through V = df/d(v, omega); corrections by range/bearing to a known landmark or by
// a planar position fix. No allocation.
#pragma once

#include <cmath>

#include "ib2c/skills/kalman.hpp"

namespace ib2c {
namespace skills {

template <class T>
struct OdometryEkf {
  static constexpr T kPi = T(3.141592653589793238462643383279502884L);

  Vector<T, 3> state{};
  Matrix<T, 3, 3> covariance{};
  Matrix<T, 3, 3> process_noise{};
  T speed_sigma = T(0);       // [m/s]
  T turn_rate_sigma = T(0);   // [rad/s]
  Vector<T, 2> innovation{};

  static T wrap(T angle) noexcept {
    const T wrapped = std::remainder(angle, T(2) * kPi);
    return wrapped == -kPi ? kPi : wrapped;
  }

  void predict(T speed, T turn_rate, T dt) noexcept {
    const T heading = state[2] + T(0.5) * turn_rate * dt;
    const T c = std::cos(heading), s = std::sin(heading);
    const T distance = speed * dt;
    state[0] += distance * c;
    state[1] += distance * s;
    state[2] = wrap(state[2] + turn_rate * dt);
    Matrix<T, 3, 3> f{{{T(1), T(0), -distance * s}, {T(0), T(1), distance * c},
                       {T(0), T(0), T(1)}}};
    Matrix<T, 3, 2> v{{{dt * c, T(-0.5) * distance * dt * s},
                       {dt * s, T(0.5) * distance * dt * c},
                       {T(0), dt}}};
    Matrix<T, 2, 2> m{{{speed_sigma * speed_sigma, T(0)},
                       {T(0), turn_rate_sigma * turn_rate_sigma}}};
    Matrix<T, 3, 3> fp{};
    detail::multiply(f, covariance, fp);
    detail::multiply_transposed(fp, f, covariance);
    Matrix<T, 3, 2> vm{};
    detail::multiply(v, m, vm);
    Matrix<T, 3, 3> vmv{};
    detail::multiply_transposed(vm, v, vmv);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) covariance[i][j] += vmv[i][j] + process_noise[i][j];
  }

  T update_landmark(T landmark_x, T landmark_y, T measured_range, T measured_bearing,
                    T range_sigma, T bearing_sigma) noexcept {
    const T dx = landmark_x - state[0];
    const T dy = landmark_y - state[1];
    const T squared = dx * dx + dy * dy;
    const T distance = std::sqrt(squared);
    Matrix<T, 2, 3> h{{{-dx / distance, -dy / distance, T(0)},
                       {dy / squared, -dx / squared, T(-1)}}};
    innovation[0] = measured_range - distance;
    innovation[1] = wrap(measured_bearing - (std::atan2(dy, dx) - state[2]));
    Matrix<T, 2, 2> r{{{range_sigma * range_sigma, T(0)},
                       {T(0), bearing_sigma * bearing_sigma}}};
    const T result = work_.correct(state, covariance, h, innovation, r);
    state[2] = wrap(state[2]);
    return result;
  }

  T update_position(T x, T y, const Matrix<T, 2, 2>& fix_covariance) noexcept {
    static constexpr Matrix<T, 2, 3> h{{{T(1), T(0), T(0)}, {T(0), T(1), T(0)}}};
    innovation[0] = x - state[0];
    innovation[1] = y - state[1];
    const T result = work_.correct(state, covariance, h, innovation, fix_covariance);
    state[2] = wrap(state[2]);
    return result;
  }

 private:
  GainWorkspace<T, 3, 2> work_{};
};

}  // namespace skills
}  // namespace ib2c
