// Odometry + landmark/position/heading EKF of ib2c.library.localization.ekf, header-only C++17.
//
// State (x, y, theta). Prediction along the mid-step heading with the noise of (v, omega)
// mapped through V = df/d(v, omega); corrections by range/bearing to a known landmark, by a
// planar position fix or by a heading fix, each applied only when the squared Mahalanobis
// distance of its innovation is <= a gate. Same operations in the same order as the Python
// class. No allocation.
#pragma once

#include <cmath>
#include <limits>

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
  Vector<T, 1> heading_innovation{};

  /// (-pi, pi] by the exact IEEE remainder; NaN for infinities and NaN.
  static T wrap(T angle) noexcept {
    const T wrapped = std::remainder(angle, T(2) * kPi);
    return wrapped == -kPi ? kPi : wrapped;
  }

  /// Pose (x, y, wrapped theta) and covariance diag(position, position, heading variance).
  void reset(T x, T y, T theta, T position_variance, T heading_variance) noexcept {
    state = {x, y, wrap(theta)};
    covariance = Matrix<T, 3, 3>{};
    covariance[0][0] = position_variance;
    covariance[1][1] = position_variance;
    covariance[2][2] = heading_variance;
  }

  void predict(T speed, T turn_rate, T dt) noexcept {
    const T heading = state[2] + T(0.5) * turn_rate * dt;
    const T c = std::cos(heading), s = std::sin(heading);
    const T distance = speed * dt;
    state[0] += distance * c;
    state[1] += distance * s;
    state[2] = wrap(state[2] + turn_rate * dt);
    const Matrix<T, 3, 3> f{{{T(1), T(0), -distance * s}, {T(0), T(1), distance * c},
                             {T(0), T(0), T(1)}}};
    const Matrix<T, 3, 2> v{{{dt * c, T(-0.5) * distance * dt * s},
                             {dt * s, T(0.5) * distance * dt * c},
                             {T(0), dt}}};
    const Matrix<T, 2, 2> m{{{speed_sigma * speed_sigma, T(0)},
                             {T(0), turn_rate_sigma * turn_rate_sigma}}};
    Matrix<T, 3, 3> fp{};
    detail::multiply(f, covariance, fp);
    detail::multiply_transposed(fp, f, covariance);
    Matrix<T, 3, 2> vm{};
    detail::multiply(v, m, vm);
    Matrix<T, 3, 3> vmv{};
    detail::multiply_transposed(vm, v, vmv);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) covariance[i][j] += vmv[i][j];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) covariance[i][j] += process_noise[i][j];
  }

  /// Range/bearing to a known landmark; NaN and no correction at the landmark itself.
  T update_landmark(T landmark_x, T landmark_y, T measured_range, T measured_bearing,
                    T range_sigma, T bearing_sigma,
                    T gate = std::numeric_limits<T>::infinity()) noexcept {
    const T dx = landmark_x - state[0];
    const T dy = landmark_y - state[1];
    const T squared = dx * dx + dy * dy;
    if (!(squared > T(0))) return std::numeric_limits<T>::quiet_NaN();
    const T distance = std::sqrt(squared);
    const Matrix<T, 2, 3> h{{{-dx / distance, -dy / distance, T(0)},
                             {dy / squared, -dx / squared, T(-1)}}};
    innovation[0] = measured_range - distance;
    innovation[1] = wrap(measured_bearing - (std::atan2(dy, dx) - state[2]));
    const Matrix<T, 2, 2> r{{{range_sigma * range_sigma, T(0)},
                             {T(0), bearing_sigma * bearing_sigma}}};
    const T result = work_.correct(state, covariance, h, innovation, r, gate);
    state[2] = wrap(state[2]);
    return result;
  }

  /// Planar position fix. With considered_heading theta is a considered state (Schmidt):
  /// the gain's heading row is zero, so x and y are corrected, theta and P[2][2] keep their
  /// bits and the x-theta covariance becomes (I - K_a) P_a,theta (see the Python docstring).
  T update_position(T x, T y, const Matrix<T, 2, 2>& fix_covariance,
                    T gate = std::numeric_limits<T>::infinity(),
                    bool considered_heading = false) noexcept {
    static constexpr Matrix<T, 2, 3> h{{{T(1), T(0), T(0)}, {T(0), T(1), T(0)}}};
    innovation[0] = x - state[0];
    innovation[1] = y - state[1];
    const T result = work_.correct(state, covariance, h, innovation, fix_covariance, gate,
                                   considered_heading ? 2 : -1);
    state[2] = wrap(state[2]);
    return result;
  }

  /// Absolute heading (compass), h = theta, innovation wrapped into (-pi, pi].
  T update_heading(T measured_heading, T heading_sigma,
                   T gate = std::numeric_limits<T>::infinity()) noexcept {
    static constexpr Matrix<T, 1, 3> h{{{T(0), T(0), T(1)}}};
    heading_innovation[0] = wrap(measured_heading - state[2]);
    const Matrix<T, 1, 1> r{{{heading_sigma * heading_sigma}}};
    const T result = work_heading_.correct(state, covariance, h, heading_innovation, r, gate);
    state[2] = wrap(state[2]);
    return result;
  }

 private:
  GainWorkspace<T, 3, 2> work_{};
  GainWorkspace<T, 3, 1> work_heading_{};
};

}  // namespace skills
}  // namespace ib2c
