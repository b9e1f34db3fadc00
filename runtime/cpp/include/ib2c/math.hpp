// Scalar functions of the iB2C expression language, C++ counterpart of ib2c.library.mathfn.
//
// Every function repeats the Python module's formula in the same evaluation order, so that an
// expression evaluated by the Python interpreter and the same expression in generated C++
// agree to the last bit for T = double. They are templated on the scalar type so that
// generated code also compiles for float (then with float rounding, of course).
//
// Bit agreement needs plain IEEE-754 evaluation: compile with -ffp-contract=off on targets
// with fused multiply-add (aarch64, -march=native on x86-64), and never with -ffast-math.
//
// Generated controllers call these thousands of times per cycle, so the small functions are
// forced in line (`IB2C_ALWAYS_INLINE`: at 1000 behaviours GCC's inliner gives up on some of
// them otherwise) with their common case first. On SSE2 targets minimum, maximum, clamp and
// the ramp's limits are branchless selects (`minsd`/`maxsd` with the operands in the order
// that gives the IEEE-754 answer, the bits of both orders combined for ties of signed zeros
// and for NaN): random inputs would mispredict a chain of compares and branches, and fewer
// branches also compile faster. Other targets get the same answers from compares. The rare
// step ramp (x0 == x1) is an out-of-line cold function with the same tests.
#ifndef IB2C_MATH_HPP
#define IB2C_MATH_HPP

#include <cmath>
#include <limits>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#if defined(__GNUC__) || defined(__clang__)
#define IB2C_COLD __attribute__((cold, noinline))
#define IB2C_ALWAYS_INLINE [[gnu::always_inline]]
#else
#define IB2C_COLD
#define IB2C_ALWAYS_INLINE
#endif

namespace ib2c {
namespace math {

namespace detail {

// minimum/maximum when neither argument is below the other: equal (signed zeros) or NaN.
template <class T>
inline T minimum_unordered(T a, T b) noexcept {
  if (a == b) return std::signbit(a) ? a : b;
  return std::numeric_limits<T>::quiet_NaN();
}

template <class T>
inline T maximum_unordered(T a, T b) noexcept {
  if (a == b) return std::signbit(a) ? b : a;
  return std::numeric_limits<T>::quiet_NaN();
}

// ramp with x0 == x1: a step, NaN for NaN.
template <class T>
IB2C_COLD T ramp_step(T x, T x0) noexcept {
  if (x != x) return std::numeric_limits<T>::quiet_NaN();
  return x < x0 ? T(0) : T(1);
}

#if defined(__SSE2__)
// Branchless exact forms in one SSE lane; _mm_min_sd(a, b) is `a < b ? a : b`, which gives b
// when the two are equal or unordered. Or-ing both orders gives -0 for a tie of signed zeros
// and NaN when either is NaN (a NaN's bits or-ed with anything stay a NaN).
template <class T>
inline constexpr bool kLane = std::is_same_v<T, double> || std::is_same_v<T, float>;

IB2C_ALWAYS_INLINE inline __m128d lane(double x) noexcept { return _mm_set_sd(x); }
IB2C_ALWAYS_INLINE inline __m128 lane(float x) noexcept { return _mm_set_ss(x); }
IB2C_ALWAYS_INLINE inline double scalar(__m128d x) noexcept { return _mm_cvtsd_f64(x); }
IB2C_ALWAYS_INLINE inline float scalar(__m128 x) noexcept { return _mm_cvtss_f32(x); }
IB2C_ALWAYS_INLINE inline __m128d lower(__m128d a, __m128d b) noexcept { return _mm_min_sd(a, b); }
IB2C_ALWAYS_INLINE inline __m128 lower(__m128 a, __m128 b) noexcept { return _mm_min_ss(a, b); }
IB2C_ALWAYS_INLINE inline __m128d upper(__m128d a, __m128d b) noexcept { return _mm_max_sd(a, b); }
IB2C_ALWAYS_INLINE inline __m128 upper(__m128 a, __m128 b) noexcept { return _mm_max_ss(a, b); }
IB2C_ALWAYS_INLINE inline __m128d either(__m128d a, __m128d b) noexcept { return _mm_or_pd(a, b); }
IB2C_ALWAYS_INLINE inline __m128 either(__m128 a, __m128 b) noexcept { return _mm_or_ps(a, b); }
IB2C_ALWAYS_INLINE inline __m128d both(__m128d a, __m128d b) noexcept { return _mm_and_pd(a, b); }
IB2C_ALWAYS_INLINE inline __m128 both(__m128 a, __m128 b) noexcept { return _mm_and_ps(a, b); }
// All ones (a NaN) where a or b is NaN, else zero.
IB2C_ALWAYS_INLINE inline __m128d unordered(__m128d a, __m128d b) noexcept {
  return _mm_cmpunord_sd(a, b);
}
IB2C_ALWAYS_INLINE inline __m128 unordered(__m128 a, __m128 b) noexcept {
  return _mm_cmpunord_ss(a, b);
}
// All ones where neither a nor b is NaN, else zero.
IB2C_ALWAYS_INLINE inline __m128d ordered(__m128d a, __m128d b) noexcept {
  return _mm_cmpord_sd(a, b);
}
IB2C_ALWAYS_INLINE inline __m128 ordered(__m128 a, __m128 b) noexcept {
  return _mm_cmpord_ss(a, b);
}
// All ones where lo <= x <= hi (false for NaN), else zero.
IB2C_ALWAYS_INLINE inline __m128d within(__m128d x, __m128d lo, __m128d hi) noexcept {
  return _mm_and_pd(_mm_cmple_sd(lo, x), _mm_cmple_sd(x, hi));
}
IB2C_ALWAYS_INLINE inline __m128 within(__m128 x, __m128 lo, __m128 hi) noexcept {
  return _mm_and_ps(_mm_cmple_ss(lo, x), _mm_cmple_ss(x, hi));
}
IB2C_ALWAYS_INLINE inline __m128d add(__m128d a, __m128d b) noexcept { return _mm_add_sd(a, b); }
IB2C_ALWAYS_INLINE inline __m128 add(__m128 a, __m128 b) noexcept { return _mm_add_ss(a, b); }
#endif

// clamp(q, 0, 1) of a ramp: NaN stays NaN, -0 becomes +0.
template <class T>
IB2C_ALWAYS_INLINE inline T unit_interval(T q) noexcept {
#if defined(__SSE2__)
  if constexpr (kLane<T>) {
    // 1 < q ? 1 : q keeps NaN, 0 > u ? 0 : u keeps it too, and + 0 turns -0 into +0 only.
    const auto zero = lane(T(0));
    return scalar(add(upper(zero, lower(lane(T(1)), lane(q))), zero));
  }
#endif
  if (q > T(0)) return q < T(1) ? q : T(1);
  if (q != q) return q;
  return T(0);
}

// Exact power of two as T; constexpr so the hypot scale factors cost nothing per call.
template <class T>
constexpr T pow2(int exponent) noexcept {
  T result = T(1);
  for (; exponent > 0; --exponent) result *= T(2);
  for (; exponent < 0; ++exponent) result /= T(2);
  return result;
}

// Scale thresholds for hypot: 2^500 and 2^600 for double, proportionally less for float.
template <class T>
constexpr int hypot_threshold_exponent() noexcept {
  return std::numeric_limits<T>::max_exponent * 500 / 1024;
}

template <class T>
constexpr int hypot_scale_exponent() noexcept {
  return std::numeric_limits<T>::max_exponent * 600 / 1024;
}

}  // namespace detail

/// pi rounded to T.
template <class T>
constexpr T pi() noexcept {
  return static_cast<T>(3.141592653589793);
}

/// IEEE-754 division: nonzero / +-0 is +-inf, 0/0 is NaN.
template <class T>
IB2C_ALWAYS_INLINE inline T div(T a, T b) noexcept {
  return a / b;
}

/// C pow: negative base with non-integer exponent is NaN, +-0 to a negative power is +-inf.
template <class T>
inline T power(T a, T b) noexcept {
  return std::pow(a, b);
}

/// Square root; NaN for negative arguments.
template <class T>
inline T sqrt(T x) noexcept {
  return std::sqrt(x);
}

/// Exponential; +inf on overflow.
template <class T>
inline T exp(T x) noexcept {
  return std::exp(x);
}

/// Natural logarithm; -inf at +-0, NaN below 0.
template <class T>
inline T log(T x) noexcept {
  return std::log(x);
}

/// Sine [rad]; NaN for +-inf.
template <class T>
inline T sin(T x) noexcept {
  return std::sin(x);
}

/// Cosine [rad]; NaN for +-inf.
template <class T>
inline T cos(T x) noexcept {
  return std::cos(x);
}

/// Tangent [rad]; NaN for +-inf.
template <class T>
inline T tan(T x) noexcept {
  return std::tan(x);
}

/// Angle of (x, y) in (-pi, pi] [rad].
template <class T>
inline T atan2(T y, T x) noexcept {
  return std::atan2(y, x);
}

/// sqrt(x^2 + y^2) with power-of-two scaling; the fixed order of ib2c.library.mathfn.hypot
/// (not libm's hypot, whose rounding differs between implementations).
template <class T>
inline T hypot(T x, T y) noexcept {
  constexpr T infinity = std::numeric_limits<T>::infinity();
  constexpr T big_threshold = detail::pow2<T>(detail::hypot_threshold_exponent<T>());
  constexpr T small_threshold = detail::pow2<T>(-detail::hypot_threshold_exponent<T>());
  constexpr T scale_down = detail::pow2<T>(-detail::hypot_scale_exponent<T>());
  constexpr T scale_up = detail::pow2<T>(detail::hypot_scale_exponent<T>());
  T a = std::fabs(x);
  T b = std::fabs(y);
  if (a == infinity || b == infinity) return infinity;
  if (a != a || b != b) return std::numeric_limits<T>::quiet_NaN();
  const T big = a > b ? a : b;
  if (big > big_threshold) {
    a = a * scale_down;
    b = b * scale_down;
    return std::sqrt(a * a + b * b) * scale_up;
  }
  if (big < small_threshold) {
    a = a * scale_up;
    b = b * scale_up;
    return std::sqrt(a * a + b * b) * scale_down;
  }
  return std::sqrt(a * a + b * b);
}

/// Largest integral value not above x.
template <class T>
inline T floor(T x) noexcept {
  return std::floor(x);
}

/// Smallest integral value not below x.
template <class T>
inline T ceil(T x) noexcept {
  return std::ceil(x);
}

/// Smaller of two values; NaN if either is NaN (unlike fmin), -0 below +0.
template <class T>
IB2C_ALWAYS_INLINE inline T minimum(T a, T b) noexcept {
#if defined(__SSE2__)
  if constexpr (detail::kLane<T>) {
    const auto x = detail::lane(a);
    const auto y = detail::lane(b);
    return detail::scalar(detail::either(detail::lower(x, y), detail::lower(y, x)));
  }
#endif
  if (a < b) return a;
  if (b < a) return b;
  return detail::minimum_unordered(a, b);
}

/// Larger of two values; NaN if either is NaN (unlike fmax), +0 above -0.
template <class T>
IB2C_ALWAYS_INLINE inline T maximum(T a, T b) noexcept {
#if defined(__SSE2__)
  if constexpr (detail::kLane<T>) {
    // And-ing both orders gives +0 for a tie of signed zeros; NaN is or-ed in afterwards.
    const auto x = detail::lane(a);
    const auto y = detail::lane(b);
    return detail::scalar(detail::either(detail::both(detail::upper(x, y), detail::upper(y, x)),
                                         detail::unordered(x, y)));
  }
#endif
  if (a > b) return a;
  if (b > a) return b;
  return detail::maximum_unordered(a, b);
}

/// Magnitude.
template <class T>
IB2C_ALWAYS_INLINE inline T absolute(T x) noexcept {
  return std::fabs(x);
}

/// minimum(maximum(x, lo), hi); NaN in any argument gives NaN, lo > hi gives hi.
template <class T>
IB2C_ALWAYS_INLINE inline T clamp(T x, T lo, T hi) noexcept {
  return minimum(maximum(x, lo), hi);
}

/// clamp((x - x0) / (x1 - x0), 0, 1); a step (0 below x0, 1 from x0 on) when x0 == x1.
template <class T>
IB2C_ALWAYS_INLINE inline T ramp(T x, T x0, T x1) noexcept {
  if (x0 == x1) return detail::ramp_step(x, x0);
  return detail::unit_interval(div(x - x0, x1 - x0));
}

/// 0.5 - 0.5 cos(pi ramp(x, x0, x1)): the smooth ramp.
template <class T>
IB2C_ALWAYS_INLINE inline T sigmoid(T x, T x0, T x1) noexcept {
  const T r = ramp(x, x0, x1);
  // cos(+0) is exactly 1 (C Annex F), so below x0 the cosine need not be evaluated.
  const T c = r == T(0) ? T(1) : std::cos(pi<T>() * r);
  return T(0.5) - T(0.5) * c;
}

/// Angle wrapped into (-pi, pi] [rad]; both +-pi map to pi, +-inf and NaN give NaN.
template <class T>
IB2C_ALWAYS_INLINE inline T wrap_angle(T x) noexcept {
  const T two_pi = T(2) * pi<T>();
  const T shifted = x + pi<T>();
  // fmod(y, 2 pi) is y itself for 0 < y < 2 pi (fmod is exact), the common case.
  if (shifted > T(0) && shifted < two_pi) return shifted - pi<T>();
  T r = std::fmod(shifted, two_pi);
  if (r <= T(0)) r = r + two_pi;
  return r - pi<T>();
}

}  // namespace math
}  // namespace ib2c

#endif  // IB2C_MATH_HPP
