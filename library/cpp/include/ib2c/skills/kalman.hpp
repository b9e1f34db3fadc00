// Linear Kalman filter of fixed dimensions, header-only C++14, no allocation.
//
// Mirrors ib2c.library.localization.kalman: predict P = A P A^T + Q; update with
// K = P H^T (H P H^T + R)^-1 and the Joseph covariance form. N states, M measurements.
// Products sum left to right from zero and small inverses use the same closed forms and
// Gauss-Jordan steps as the Python module, so both agree to the last bits. A correction
// is applied only when the squared Mahalanobis distance of its innovation is <= a gate.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace ib2c {
namespace skills {

template <class T, int R, int C>
using Matrix = std::array<std::array<T, C>, R>;
template <class T, int N>
using Vector = std::array<T, N>;

namespace detail {

template <class T, std::size_t R, std::size_t K, std::size_t C>
void multiply(const Matrix<T, R, K>& a, const Matrix<T, K, C>& b, Matrix<T, R, C>& out) noexcept {
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) {
      T sum = T(0);
      for (std::size_t k = 0; k < K; ++k) sum += a[i][k] * b[k][j];
      out[i][j] = sum;
    }
}

// a * b^T
template <class T, std::size_t R, std::size_t K, std::size_t C>
void multiply_transposed(const Matrix<T, R, K>& a, const Matrix<T, C, K>& b,
                         Matrix<T, R, C>& out) noexcept {
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) {
      T sum = T(0);
      for (std::size_t k = 0; k < K; ++k) sum += a[i][k] * b[j][k];
      out[i][j] = sum;
    }
}

template <class T, std::size_t R, std::size_t C>
void multiply(const Matrix<T, R, C>& a, const Vector<T, C>& x, Vector<T, R>& out) noexcept {
  for (std::size_t i = 0; i < R; ++i) {
    T sum = T(0);
    for (std::size_t k = 0; k < C; ++k) sum += a[i][k] * x[k];
    out[i] = sum;
  }
}

// Closed form for sizes 1 and 2 (overloads rather than `if constexpr`, so that C++14 compilers
// such as avr-gcc 5 take the header), Gauss-Jordan with partial pivoting beyond; false for a
// singular matrix (zero determinant or pivot).
template <class T>
bool invert(const Matrix<T, 1, 1>& a, Matrix<T, 1, 1>& out) noexcept {
  if (a[0][0] == T(0)) return false;
  out[0][0] = T(1) / a[0][0];
  return true;
}

template <class T>
bool invert(const Matrix<T, 2, 2>& a, Matrix<T, 2, 2>& out) noexcept {
  const T det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  if (det == T(0)) return false;
  out[0][0] = a[1][1] / det;
  out[0][1] = -a[0][1] / det;
  out[1][0] = -a[1][0] / det;
  out[1][1] = a[0][0] / det;
  return true;
}

template <class T, std::size_t M>
bool invert(Matrix<T, M, M> a, Matrix<T, M, M>& out) noexcept {
  for (std::size_t i = 0; i < M; ++i)
    for (std::size_t j = 0; j < M; ++j) out[i][j] = i == j ? T(1) : T(0);
  for (std::size_t col = 0; col < M; ++col) {
    std::size_t pivot = col;
    for (std::size_t row = col + 1; row < M; ++row)
      if (std::fabs(a[row][col]) > std::fabs(a[pivot][col])) pivot = row;
    if (a[pivot][col] == T(0)) return false;
    std::swap(a[pivot], a[col]);
    std::swap(out[pivot], out[col]);
    const T scale = T(1) / a[col][col];
    for (std::size_t j = 0; j < M; ++j) {
      a[col][j] *= scale;
      out[col][j] *= scale;
    }
    for (std::size_t row = 0; row < M; ++row) {
      if (row == col) continue;
      const T factor = a[row][col];
      for (std::size_t j = 0; j < M; ++j) {
        a[row][j] -= factor * a[col][j];
        out[row][j] -= factor * out[col][j];
      }
    }
  }
  return true;
}

}  // namespace detail

/// Kalman correction workspace: d2 = nu^T S^-1 nu first; when d2 <= gate, x += K nu and the
/// Joseph update of P. Returns d2 (NaN and no correction for a singular S). A considered
/// state (Schmidt; index `considered`, -1 for none) has its gain row zeroed first.
template <class T, int N, int M>
struct GainWorkspace {
  Matrix<T, N, M> gain{};
  Matrix<T, M, M> innovation_covariance{};

  T correct(Vector<T, N>& x, Matrix<T, N, N>& p, const Matrix<T, M, N>& h,
            const Vector<T, M>& innovation, const Matrix<T, M, M>& noise,
            T gate = std::numeric_limits<T>::infinity(), int considered = -1) noexcept {
    detail::multiply_transposed(p, h, pht_);
    detail::multiply(h, pht_, innovation_covariance);
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < M; ++j) innovation_covariance[i][j] += noise[i][j];
    if (!detail::invert(innovation_covariance, inverse_))
      return std::numeric_limits<T>::quiet_NaN();
    detail::multiply(inverse_, innovation, weighted_);
    T distance = T(0);
    for (int i = 0; i < M; ++i) distance += innovation[i] * weighted_[i];
    if (!(distance <= gate)) return distance;
    detail::multiply(pht_, inverse_, gain);
    if (considered >= 0 && considered < N)
      for (int j = 0; j < M; ++j) gain[considered][j] = T(0);
    detail::multiply(gain, innovation, dx_);
    for (int i = 0; i < N; ++i) x[i] += dx_[i];
    detail::multiply(gain, h, ikh_);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) ikh_[i][j] = (i == j ? T(1) : T(0)) - ikh_[i][j];
    detail::multiply(ikh_, p, nn_);
    detail::multiply_transposed(nn_, ikh_, p);
    detail::multiply(gain, noise, nm_);
    detail::multiply_transposed(nm_, gain, nn_);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) p[i][j] += nn_[i][j];
    return distance;
  }

 private:
  Matrix<T, M, M> inverse_{};
  Vector<T, M> weighted_{};
  Matrix<T, N, M> pht_{};
  Matrix<T, N, M> nm_{};
  Matrix<T, N, N> nn_{};
  Matrix<T, N, N> ikh_{};
  Vector<T, N> dx_{};
};

/// Linear Kalman filter x' = A x + B u + v, y = H x + w (book 4.63-4.68).
template <class T, int N, int M, int P = 1>
struct KalmanFilter {
  Matrix<T, N, N> transition{};        // A
  Matrix<T, M, N> observation{};       // H
  Matrix<T, N, N> process_noise{};     // Q
  Matrix<T, M, M> measurement_noise{}; // R
  Matrix<T, N, P> control{};           // B (zero: no input)
  Vector<T, N> state{};                // x
  Matrix<T, N, N> covariance{};        // P
  Vector<T, M> innovation{};

  const Matrix<T, N, M>& gain() const noexcept { return work_.gain; }

  void predict() noexcept {
    Vector<T, P> none{};
    predict(none);
  }

  void predict(const Vector<T, P>& u) noexcept {
    detail::multiply(transition, state, x_);
    detail::multiply(control, u, bu_);
    for (int i = 0; i < N; ++i) state[i] = x_[i] + bu_[i];
    detail::multiply(transition, covariance, nn_);
    detail::multiply_transposed(nn_, transition, covariance);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) covariance[i][j] += process_noise[i][j];
  }

  T update(const Vector<T, M>& y) noexcept { return update(y, measurement_noise); }

  /// Correct with y and the noise R of this measurement; rejected when d2 > gate.
  T update(const Vector<T, M>& y, const Matrix<T, M, M>& noise,
           T gate = std::numeric_limits<T>::infinity()) noexcept {
    detail::multiply(observation, state, innovation);
    for (int i = 0; i < M; ++i) innovation[i] = y[i] - innovation[i];
    return work_.correct(state, covariance, observation, innovation, noise, gate);
  }

 private:
  GainWorkspace<T, N, M> work_{};
  Vector<T, N> x_{};
  Vector<T, N> bu_{};
  Matrix<T, N, N> nn_{};
};

}  // namespace skills
}  // namespace ib2c
