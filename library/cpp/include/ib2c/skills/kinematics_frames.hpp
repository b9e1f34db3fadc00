// Rotations and planar transforms of ib2c.library.kinematics.frames, header-only C++17.
//
// Elementary rotations (book eqs. 2.3-2.5), Euler Z-X-Z (2.6), roll-pitch-yaw Z-Y-X
// (2.7-2.8) and the rigid-transform inverse [[R^T, -R^T u], [0, 1]] (2.15 corrected).
// Nothing allocates: matrices are fixed-size std::array values.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace ib2c {
namespace kinematics {

template <class T>
using Matrix3 = std::array<std::array<T, 3>, 3>;
template <class T>
using Vector3 = std::array<T, 3>;

template <class T>
constexpr T kPi = T(3.141592653589793238462643383279502884L);

/// Into [-pi, pi), as Python's (angle + pi) % (2 pi) - pi.
template <class T>
T wrap_angle(T angle) noexcept {
  const T period = T(2) * kPi<T>;
  T shifted = std::fmod(angle + kPi<T>, period);
  if (shifted < T(0)) shifted += period;
  return shifted - kPi<T>;
}

template <class T>
Matrix3<T> rotation_x(T angle) noexcept {
  const T c = std::cos(angle), s = std::sin(angle);
  return {{{T(1), T(0), T(0)}, {T(0), c, -s}, {T(0), s, c}}};
}

template <class T>
Matrix3<T> rotation_y(T angle) noexcept {
  const T c = std::cos(angle), s = std::sin(angle);
  return {{{c, T(0), s}, {T(0), T(1), T(0)}, {-s, T(0), c}}};
}

template <class T>
Matrix3<T> rotation_z(T angle) noexcept {
  const T c = std::cos(angle), s = std::sin(angle);
  return {{{c, -s, T(0)}, {s, c, T(0)}, {T(0), T(0), T(1)}}};
}

template <class T>
Matrix3<T> multiply(const Matrix3<T>& a, const Matrix3<T>& b) noexcept {
  Matrix3<T> product{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k) product[i][j] += a[i][k] * b[k][j];
  return product;
}

template <class T>
Vector3<T> multiply(const Matrix3<T>& a, const Vector3<T>& v) noexcept {
  Vector3<T> product{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < 3; ++k) product[i] += a[i][k] * v[k];
  return product;
}

template <class T>
Matrix3<T> transpose(const Matrix3<T>& a) noexcept {
  Matrix3<T> result{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) result[i][j] = a[j][i];
  return result;
}

/// Euler rotation about moving axes R_z(alpha) R_x(beta) R_z(gamma) (eq. 2.6).
template <class T>
Matrix3<T> euler_zxz_matrix(T alpha, T beta, T gamma) noexcept {
  return multiply(multiply(rotation_z(alpha), rotation_x(beta)), rotation_z(gamma));
}

/// Roll-pitch-yaw about fixed axes R_z(yaw) R_y(pitch) R_x(roll) (eqs. 2.7-2.8).
template <class T>
Matrix3<T> rpy_matrix(T yaw, T pitch, T roll) noexcept {
  return multiply(multiply(rotation_z(yaw), rotation_y(pitch)), rotation_x(roll));
}

/// (yaw, pitch, roll) with pitch in [-pi/2, pi/2]; roll = 0 at gimbal lock.
template <class T>
Vector3<T> rpy_from_matrix(const Matrix3<T>& r) noexcept {
  const T horizontal = std::hypot(r[0][0], r[1][0]);
  const T pitch = std::atan2(-r[2][0], horizontal);
  if (horizontal < T(1e-12)) return {std::atan2(-r[0][1], r[1][1]), pitch, T(0)};
  return {std::atan2(r[1][0], r[0][0]), pitch, std::atan2(r[2][1], r[2][2])};
}

/// (alpha, beta, gamma) with beta in [0, pi]; gamma = 0 at gimbal lock.
template <class T>
Vector3<T> euler_zxz_from_matrix(const Matrix3<T>& r) noexcept {
  const T sine = std::hypot(r[0][2], r[1][2]);
  const T beta = std::atan2(sine, r[2][2]);
  if (sine < T(1e-12)) return {std::atan2(r[1][0], r[0][0]), beta, T(0)};
  return {std::atan2(r[0][2], -r[1][2]), beta, std::atan2(r[2][0], r[2][1])};
}

/// A rigid transform: rotation and translation [m] (the 4x4 matrix of eq. 2.2).
template <class T>
struct Transform {
  Matrix3<T> rotation{};
  Vector3<T> translation{};

  Vector3<T> apply(const Vector3<T>& point) const noexcept {
    Vector3<T> result = multiply(rotation, point);
    for (std::size_t i = 0; i < 3; ++i) result[i] += translation[i];
    return result;
  }

  /// [[R^T, -R^T u], [0, 1]], not the book's printed 2.15.
  Transform inverse() const noexcept {
    Transform result{transpose(rotation), {}};
    const Vector3<T> back = multiply(result.rotation, translation);
    for (std::size_t i = 0; i < 3; ++i) result.translation[i] = -back[i];
    return result;
  }
};

}  // namespace kinematics
}  // namespace ib2c
