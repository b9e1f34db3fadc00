// Attitude arithmetic of ib2c.library.localization.strapdown, header-only C++17.
//
// The simplified strapdown of book 4.2.1 keeps the attitude as the matrix B whose columns
// are the body axes in world coordinates, B = D = R_z(yaw) R_y(pitch) R_x(roll) (4.18).
// Rotations about an axis use Rodrigues' formula T(u, a) = I + sin a K + (1 - cos a) K^2
// (4.14), Euler angles are read out with atan2 (4.19-4.21) and B is re-orthonormalised by
// Gram-Schmidt on two columns and a cross product. The operations follow the Python
// functions in the same order (products and sums left to right, as numpy reduces three
// elements). Nothing allocates: matrices are fixed-size std::array values.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace ib2c {
namespace strapdown {

template <class T>
using Matrix3 = std::array<std::array<T, 3>, 3>;
template <class T>
using Vector3 = std::array<T, 3>;

template <class T>
struct Constants {
  static constexpr T kStandardGravity = T(9.80665);  // [m/s^2]
};

template <class T>
Matrix3<T> identity() noexcept {
  return {{{T(1), T(0), T(0)}, {T(0), T(1), T(0)}, {T(0), T(0), T(1)}}};
}

/// a . b, summed left to right.
template <class T>
T dot(const Vector3<T>& a, const Vector3<T>& b) noexcept {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// Euclidean length sqrt(v . v), as numpy.linalg.norm of three elements.
template <class T>
T norm(const Vector3<T>& v) noexcept {
  return std::sqrt(dot(v, v));
}

/// a x b, as numpy.cross.
template <class T>
Vector3<T> cross(const Vector3<T>& a, const Vector3<T>& b) noexcept {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// m v.
template <class T>
Vector3<T> multiply(const Matrix3<T>& m, const Vector3<T>& v) noexcept {
  Vector3<T> result{};
  for (std::size_t i = 0; i < 3; ++i) {
    result[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  }
  return result;
}

/// a b.
template <class T>
Matrix3<T> multiply(const Matrix3<T>& a, const Matrix3<T>& b) noexcept {
  Matrix3<T> result{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      result[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    }
  }
  return result;
}

/// Rotation T(u, angle) about `axis` (any length) by `angle` [rad]; identity for a zero
/// axis or angle.
template <class T>
Matrix3<T> rotation_about_axis(const Vector3<T>& axis, T angle) noexcept {
  const T length = norm(axis);
  if (length == T(0) || angle == T(0)) return identity<T>();
  const T ux = axis[0] / length, uy = axis[1] / length, uz = axis[2] / length;
  const Matrix3<T> skew = {{{T(0), -uz, uy}, {uz, T(0), -ux}, {-uy, ux, T(0)}}};
  const Matrix3<T> square = multiply(skew, skew);
  const Matrix3<T> unit = identity<T>();
  const T sine = std::sin(angle);
  const T versine = T(1) - std::cos(angle);
  Matrix3<T> result{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      result[i][j] = (unit[i][j] + sine * skew[i][j]) + versine * square[i][j];
    }
  }
  return result;
}

/// B = R_z(yaw) R_y(pitch) R_x(roll) (eq. 4.18, matrix 2.8).
template <class T>
Matrix3<T> attitude_from_euler(T roll, T pitch, T yaw) noexcept {
  const T cr = std::cos(roll), sr = std::sin(roll);
  const T cp = std::cos(pitch), sp = std::sin(pitch);
  const T cy = std::cos(yaw), sy = std::sin(yaw);
  return {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
           {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
           {-sp, cp * sr, cp * cr}}};
}

template <class T>
struct Euler {
  T roll{}, pitch{}, yaw{};  // [rad]
};

/// Roll, pitch and yaw of B (eqs. 4.19-4.21 with atan2, pitch clamped into asin's domain).
template <class T>
Euler<T> euler_from_attitude(const Matrix3<T>& b) noexcept {
  return {std::atan2(b[2][1], b[2][2]),
          std::asin(std::max(T(-1), std::min(T(1), -b[2][0]))),
          std::atan2(b[1][0], b[0][0])};
}

/// Orthonormal right-handed B again: first column normalised, second made orthogonal to it
/// and normalised, third their cross product.
template <class T>
void orthonormalise(Matrix3<T>& b) noexcept {
  const Vector3<T> column0 = {b[0][0], b[1][0], b[2][0]};
  const Vector3<T> column1 = {b[0][1], b[1][1], b[2][1]};
  const T length0 = norm(column0);
  const Vector3<T> first = {column0[0] / length0, column0[1] / length0, column0[2] / length0};
  const T projection = dot(first, column1);
  Vector3<T> second = {column1[0] - projection * first[0], column1[1] - projection * first[1],
                       column1[2] - projection * first[2]};
  const T length1 = norm(second);
  for (std::size_t i = 0; i < 3; ++i) second[i] /= length1;
  const Vector3<T> third = cross(first, second);
  for (std::size_t i = 0; i < 3; ++i) {
    b[i][0] = first[i];
    b[i][1] = second[i];
    b[i][2] = third[i];
  }
}

}  // namespace strapdown
}  // namespace ib2c
