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

#if defined(__GNUC__) || defined(__clang__)
#define IB2C_COLD __attribute__((cold, noinline))
#define IB2C_ALWAYS_INLINE [[gnu::always_inline]]
// Whether the compiler knows a value when it compiles the call (a literal, say).
#define IB2C_KNOWN(value) __builtin_constant_p(value)
#else
#define IB2C_COLD
#define IB2C_ALWAYS_INLINE
#define IB2C_KNOWN(value) false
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

#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
#define IB2C_SSE_SELECTS 1
// Branchless exact forms, one SSE instruction each on the scalar registers. `lower(a, b)` is
// minsd, `a < b ? a : b`, which gives b when the two are equal or unordered (`upper` is maxsd,
// `a > b ? a : b`). Or-ing both orders gives -0 for a tie of signed zeros and NaN when either
// is NaN (a NaN's bits or-ed with anything stay a NaN). Written as instructions rather than
// intrinsics: an intrinsic's vector clears the upper half of the register before every use
// (a `movq` per operand), and <emmintrin.h> takes every translation unit 0.06 s to read.
template <class T>
inline constexpr bool kSelects = std::is_same_v<T, double> || std::is_same_v<T, float>;

#if defined(__AVX__)
// The VEX forms: legacy SSE instructions amid AVX code would cost state transitions.
#define IB2C_SSE_ASM(operation, a, b) \
  __asm__("v" operation " {%2, %1, %0|%0, %1, %2}" : "=x"(a) : "x"(a), "x"(b))
#else
#define IB2C_SSE_ASM(operation, a, b) __asm__(operation " {%1, %0|%0, %1}" : "+x"(a) : "x"(b))
#endif

// Whether the compiler knows both operands: an instruction written out is opaque to constant
// folding, so the selects of literals (`clamp(0.25, -1, 1)`, and the libm call around it) are
// left to the compiler's own forms, which fold to the same answer.
#define IB2C_CONSTANTS(a, b) (IB2C_KNOWN(a) && IB2C_KNOWN(b))

#define IB2C_SSE_OP(name, instruction)                  \
  template <class T>                                    \
  IB2C_ALWAYS_INLINE inline T name(T a, T b) noexcept { \
    if constexpr (std::is_same_v<T, double>) {          \
      IB2C_SSE_ASM(instruction "sd", a, b);             \
    } else {                                            \
      IB2C_SSE_ASM(instruction "ss", a, b);             \
    }                                                   \
    return a;                                           \
  }

IB2C_SSE_OP(lower, "min")
IB2C_SSE_OP(upper, "max")
// All ones (a NaN) where a or b is NaN, else zero.
IB2C_SSE_OP(unordered, "cmpunord")
// All ones where neither a nor b is NaN, else zero.
IB2C_SSE_OP(ordered, "cmpord")
// All ones where a <= b (false for NaN), else zero.
IB2C_SSE_OP(at_most, "cmple")
#undef IB2C_SSE_OP

// The bits of a or b, and of a and b (packed instructions; the upper halves do not matter).
template <class T>
IB2C_ALWAYS_INLINE inline T either(T a, T b) noexcept {
  IB2C_SSE_ASM("orps", a, b);
  return a;
}

template <class T>
IB2C_ALWAYS_INLINE inline T both(T a, T b) noexcept {
  IB2C_SSE_ASM("andps", a, b);
  return a;
}
// The correctly rounded square root (IEEE-754 requires it, so it is libm's value too):
// std::sqrt must also set errno below 0, and GCC emits a plain call to libm for it wherever
// it lays a block out for size, which in the long part functions of a network it often
// did (33 calls a cycle in the heavy mix at 100 behaviours).
template <class T>
IB2C_ALWAYS_INLINE inline T root(T x) noexcept {
  T r;
#if defined(__AVX__)
  if constexpr (std::is_same_v<T, double>) {
    __asm__("vsqrtsd {%1, %1, %0|%0, %1, %1}" : "=x"(r) : "x"(x));
  } else {
    __asm__("vsqrtss {%1, %1, %0|%0, %1, %1}" : "=x"(r) : "x"(x));
  }
#else
  if constexpr (std::is_same_v<T, double>) {
    __asm__("sqrtsd {%1, %0|%0, %1}" : "=x"(r) : "x"(x));
  } else {
    __asm__("sqrtss {%1, %0|%0, %1}" : "=x"(r) : "x"(x));
  }
#endif
  return r;
}
#undef IB2C_SSE_ASM
#endif

// Exact power of two as T; constexpr so the hypot scale factors cost nothing per call.
template <class T>
constexpr T pow2(int exponent) noexcept {
  T result = T(1);
  for (; exponent > 0; --exponent) result *= T(2);
  for (; exponent < 0; ++exponent) result /= T(2);
  return result;
}

// Scale thresholds for hypot: 2^500 and 2^600 for double, proportionally less for float.
// The products are long: 128 * 500 overflows the 16-bit int of AVR.
template <class T>
constexpr int hypot_threshold_exponent() noexcept {
  return static_cast<int>(std::numeric_limits<T>::max_exponent * 500L / 1024);
}

template <class T>
constexpr int hypot_scale_exponent() noexcept {
  return static_cast<int>(std::numeric_limits<T>::max_exponent * 600L / 1024);
}

// fmod(y, 2 pi) exactly as libm's (fmod is exact) for a 53-bit double |y| below 2^20 turns;
// libm's fmod beyond, for NaN and infinities, and for other types. glibc's fmod takes about
// 100 instructions; here the quotient n = trunc(|y| / c), c = 2 pi, is off by at most one,
// n c is the exact sum n c_high + n c_low (c split into 26 and 27 bits, so both products are
// exact for n < 2^20), and |y| - n c_high, then minus n c_low (at most 2^20 2^-24), is exact
// whenever the remainder lies in [0, c): both differences stay below 8 and are multiples of
// ulp(|y|) >= 2^-50. A result outside [0, c) shows a quotient off by one, which is corrected.
template <class T>
inline T fmod_two_pi(T y) noexcept {
  // A plain `if` (the header is C++14 for avr-g++), decided when the template is compiled.
  if (std::numeric_limits<T>::digits == 53) {
    constexpr T c = T(2) * T(3.141592653589793);
    constexpr T split = T(134217729);  // 2^27 + 1: Veltkamp's split of c
    constexpr T scaled = split * c;
    constexpr T high = scaled - (scaled - c);
    constexpr T low = c - high;
    constexpr T limit = T(1048576) * c;  // 2^20 c
    const T a = std::fabs(y);
    if (a < limit) {
      T n = static_cast<T>(static_cast<long long>(a / c));
      T r = (a - n * high) - n * low;
      if (r < T(0)) {
        n = n - T(1);
        r = (a - n * high) - n * low;
      } else if (r >= c) {
        n = n + T(1);
        r = (a - n * high) - n * low;
      }
      return std::copysign(r, y);
    }
  }
  return std::fmod(y, T(2) * static_cast<T>(3.141592653589793));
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
IB2C_ALWAYS_INLINE inline T sqrt(T x) noexcept {
#ifdef IB2C_SSE_SELECTS
  if constexpr (detail::kSelects<T>) {
    if (!IB2C_KNOWN(x)) return detail::root(x);
  }
#endif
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
// Forced in line although not small: GCC kept it out of line, and a call costs the caller
// every xmm register it holds (the heavy mix at 100 behaviours: 7 % of the cycle).
template <class T>
IB2C_ALWAYS_INLINE inline T hypot(T x, T y) noexcept {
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
    return math::sqrt(a * a + b * b) * scale_up;
  }
  if (big < small_threshold) {
    a = a * scale_up;
    b = b * scale_up;
    return math::sqrt(a * a + b * b) * scale_down;
  }
  return math::sqrt(a * a + b * b);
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
#ifdef IB2C_SSE_SELECTS
  if constexpr (detail::kSelects<T>) {
    if (!IB2C_CONSTANTS(a, b)) return detail::either(detail::lower(a, b), detail::lower(b, a));
  }
#endif
  if (a < b) return a;
  if (b < a) return b;
  return detail::minimum_unordered(a, b);
}

/// Larger of two values; NaN if either is NaN (unlike fmax), +0 above -0.
template <class T>
IB2C_ALWAYS_INLINE inline T maximum(T a, T b) noexcept {
#ifdef IB2C_SSE_SELECTS
  if constexpr (detail::kSelects<T>) {
    // And-ing both orders gives +0 for a tie of signed zeros; NaN is or-ed in afterwards.
    if (!IB2C_CONSTANTS(a, b)) {
      return detail::either(detail::both(detail::upper(a, b), detail::upper(b, a)),
                            detail::unordered(a, b));
    }
  }
#endif
  if (a > b) return a;
  if (b > a) return b;
  return detail::maximum_unordered(a, b);
}

/// clamp(q, 0, 1), the limits of a ramp: NaN stays NaN, -0 becomes +0.
template <class T>
IB2C_ALWAYS_INLINE inline T unit_interval(T q) noexcept {
#ifdef IB2C_SSE_SELECTS
  if constexpr (detail::kSelects<T>) {
    // 1 < q ? 1 : q keeps NaN, 0 > u ? 0 : u keeps it too, and + 0 turns -0 into +0 only.
    if (!__builtin_constant_p(q)) return detail::upper(T(0), detail::lower(T(1), q)) + T(0);
  }
#endif
  if (q > T(0)) return q < T(1) ? q : T(1);
  if (q != q) return q;
  return T(0);
}

/// minimum(a, b) for a b that is never NaN and never -0 (a literal, say): `b < a ? b : a`,
/// one select, since a tie then has equal bits or is +0 against a zero that is the answer.
template <class T>
IB2C_ALWAYS_INLINE inline T minimum_with_number(T a, T b) noexcept {
#ifdef IB2C_SSE_SELECTS
  if constexpr (detail::kSelects<T>) {
    if (!IB2C_CONSTANTS(a, b)) return detail::lower(b, a);
  }
#endif
  return b < a ? b : a;
}

/// maximum(a, b) for a b that is never NaN and never +0: `b > a ? b : a`, one select.
template <class T>
IB2C_ALWAYS_INLINE inline T maximum_with_number(T a, T b) noexcept {
#ifdef IB2C_SSE_SELECTS
  if constexpr (detail::kSelects<T>) {
    if (!IB2C_CONSTANTS(a, b)) return detail::upper(b, a);
  }
#endif
  return b > a ? b : a;
}

/// clamp(x, lo, hi) for an lo that is never NaN or +0 and an hi that is never NaN or -0.
template <class T>
IB2C_ALWAYS_INLINE inline T clamp_with_numbers(T x, T lo, T hi) noexcept {
  return minimum_with_number(maximum_with_number(x, lo), hi);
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
  if (x0 == x1) {
    // A step between literals is known when compiled: in line, since the cold call would
    // make the caller save every register it holds, every cycle.
    if (IB2C_KNOWN(x0) && IB2C_KNOWN(x1)) {
      if (x != x) return std::numeric_limits<T>::quiet_NaN();
      return x < x0 ? T(0) : T(1);
    }
    return detail::ramp_step(x, x0);
  }
  return unit_interval(div(x - x0, x1 - x0));
}

/// 0.5 - 0.5 cos(pi ramp(x, x0, x1)): the smooth ramp.
template <class T>
IB2C_ALWAYS_INLINE inline T sigmoid(T x, T x0, T x1) noexcept {
  const T r = ramp(x, x0, x1);
  // cos(+0) is exactly 1 (C Annex F), so below x0 the cosine need not be evaluated, nor from
  // x1 on: pi rounded to T is pi -+ d (d < 2^-52 for double, 2^-23 for float), and
  // cos(pi -+ d) = -1 + d^2 / 2 - ... lies within 2^-104 (2^-46) of -1, far inside half the
  // ulp below it (2^-54, 2^-25), so a libm correct to half an ulp there gives -1 (glibc's
  // does, which Python's math.cos calls too; tests/test_codegen_math_paths.py checks both).
  if (r == T(0)) return T(0.5) - T(0.5) * T(1);
  if (r == T(1)) return T(0.5) - T(0.5) * T(-1);
  return T(0.5) - T(0.5) * std::cos(pi<T>() * r);
}

/// Angle wrapped into (-pi, pi] [rad]; both +-pi map to pi, +-inf and NaN give NaN.
template <class T>
IB2C_ALWAYS_INLINE inline T wrap_angle(T x) noexcept {
  const T two_pi = T(2) * pi<T>();
  const T shifted = x + pi<T>();
  // fmod(y, 2 pi) is y itself for 0 < y < 2 pi (fmod is exact), the common case.
  if (shifted > T(0) && shifted < two_pi) return shifted - pi<T>();
  // Within two turns the remainder is one compare and at most one subtraction, no division:
  // fmod(y, c) is y for |y| < c (quotient 0), and y - c for c <= y < 2c, y + c for
  // -2c < y <= -c (quotient +-1), both exact by Sterbenz's lemma (|y| within [c, 2c]). The
  // one sign that can differ, fmod(-c, c) = -0 against -c + c = +0, is added to c below.
  T r;
  if (shifted > -two_pi && shifted < two_pi) {
    r = shifted;
  } else if (shifted >= two_pi && shifted < T(2) * two_pi) {
    r = shifted - two_pi;
  } else if (shifted <= -two_pi && shifted > T(-2) * two_pi) {
    r = shifted + two_pi;
  } else {
    r = detail::fmod_two_pi(shifted);
  }
  if (r <= T(0)) r = r + two_pi;
  return r - pi<T>();
}

}  // namespace math
}  // namespace ib2c

#endif  // IB2C_MATH_HPP
