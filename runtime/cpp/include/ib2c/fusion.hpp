// Fusion of competing behaviours by their activities (spec 2.1), the C++ counterpart of
// ib2c.library.fusion: the same operations in the same order, so doubles agree to the last
// bit. Buffers are caller-owned flat arrays: values[c * n + j] is channel c's output j; out[0]
// receives the fused activity, out[1] the fused target rating, out[2 + j] the fused output j.
// Nothing allocates, nothing throws.
#ifndef IB2C_FUSION_HPP
#define IB2C_FUSION_HPP

#include <cstddef>

namespace ib2c {
namespace fusion {

/// The first index with the largest activity (ties -> lowest index; all zero -> 0).
template <class T>
std::size_t strongest(const T* activities, std::size_t p) noexcept {
  std::size_t k = 0;
  T best = activities[0];
  for (std::size_t c = 1; c < p; ++c) {
    if (activities[c] > best) {
      k = c;
      best = activities[c];
    }
  }
  return k;
}

/// Winner takes all: u = u_k, a = iota * a_k, r = r_k.
template <class T>
void fuse_maximum(const T* activities, const T* ratings, const T* values, std::size_t p,
                  std::size_t n, T iota, T* out) noexcept {
  const std::size_t k = strongest(activities, p);
  out[0] = iota * activities[k];
  out[1] = ratings[k];
  const std::size_t base = k * n;
  for (std::size_t j = 0; j < n; ++j) out[2 + j] = values[base + j];
}

/// u = sum a_c u_c / sum a_c, a = iota * sum a_c^2 / sum a_c, r = sum a_c r_c / sum a_c,
/// computed with the normalised weights w_c = a_c / sum a_c (u = sum w_c u_c, ...); plain
/// means of u and r when every a_c is 0.
template <class T>
void fuse_weighted_average(const T* activities, const T* ratings, const T* values,
                           std::size_t p, std::size_t n, T iota, T* out) noexcept {
  T total = T(0);
  for (std::size_t c = 0; c < p; ++c) total += activities[c];
  const T count = static_cast<T>(p);
  if (total == T(0)) {
    T rating = T(0);
    for (std::size_t c = 0; c < p; ++c) rating += ratings[c];
    out[0] = iota * T(0);
    out[1] = rating / count;
    for (std::size_t j = 0; j < n; ++j) {
      T u = T(0);
      for (std::size_t c = 0; c < p; ++c) u += values[c * n + j];
      out[2 + j] = u / count;
    }
    return;
  }
  // Normalise before multiplying: a_c * r_c underflows to 0 for a subnormal a_c and would
  // take r out of [min r_c, max r_c]; a_c / total does not.
  T squares = T(0);
  T rating = T(0);
  for (std::size_t c = 0; c < p; ++c) {
    const T w = activities[c] / total;
    squares += w * activities[c];
    rating += w * ratings[c];
  }
  out[0] = iota * squares;
  out[1] = rating;
  for (std::size_t j = 0; j < n; ++j) {
    T u = T(0);
    for (std::size_t c = 0; c < p; ++c) u += (activities[c] / total) * values[c * n + j];
    out[2 + j] = u;
  }
}

/// u = sum a_c u_c / max a_c (not clipped), a = iota * min(1, sum a_c^2 / max a_c),
/// r = sum a_c r_c / sum a_c, computed with q_c = a_c / max a_c (u = sum q_c u_c,
/// a = iota * min(1, sum q_c a_c)) and r = sum (a_c / sum a_c) r_c; u = 0 and the plain mean
/// of r when every a_c is 0.
template <class T>
void fuse_weighted_sum(const T* activities, const T* ratings, const T* values, std::size_t p,
                       std::size_t n, T iota, T* out) noexcept {
  const T largest = activities[strongest(activities, p)];
  if (largest == T(0)) {
    T rating = T(0);
    for (std::size_t c = 0; c < p; ++c) rating += ratings[c];
    out[0] = iota * T(0);
    out[1] = rating / static_cast<T>(p);
    for (std::size_t j = 0; j < n; ++j) out[2 + j] = T(0);
    return;
  }
  T total = T(0);
  for (std::size_t c = 0; c < p; ++c) total += activities[c];
  // Normalised weights, as in the weighted average, so nothing underflows.
  T ratio = T(0);
  T rating = T(0);
  for (std::size_t c = 0; c < p; ++c) {
    ratio += (activities[c] / largest) * activities[c];
    rating += (activities[c] / total) * ratings[c];
  }
  out[0] = iota * (ratio < T(1) ? ratio : T(1));
  out[1] = rating;
  for (std::size_t j = 0; j < n; ++j) {
    T u = T(0);
    for (std::size_t c = 0; c < p; ++c) u += (activities[c] / largest) * values[c * n + j];
    out[2 + j] = u;
  }
}

}  // namespace fusion
}  // namespace ib2c

#endif  // IB2C_FUSION_HPP
