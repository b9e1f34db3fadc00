// sin/cos and atan2 inline for the argument ranges of FastSLAM, header-only C++17.
//
// Per particle and step the filter takes two sin/cos pairs and one atan2 per observation;
// through libm each is an out-of-line call that saves and restores the FP environment and
// makes the compiler spill every live FP register around it. These functions are the
// fdlibm algorithms (Sun Microsystems, 1993: k_sin.c, k_cos.c, s_atan.c, e_atan2.c) written
// inline in double precision: Cody-Waite reduction by pi/2 and the fdlibm minimax
// polynomials, errors of about one unit in the last place (near a zero of sin or cos, where
// the two-part pi/2 of the reduction limits it, about 1e-26 absolute). Outside the fast range
// (|x| above 1e3 for sin/cos, zeros, infinities, NaN for atan2) they call <cmath>.
#pragma once

#include <cmath>

namespace ib2c {
namespace skills {
namespace fastslam {

namespace trig {
// pi/2 in two parts: the first 33 bits (so k * kPio2High is exact for |k| < 2^20) and the rest
constexpr double kPio2High = 1.57079632673412561417e+00;
constexpr double kPio2Low = 6.07710050650619224932e-11;
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kFastRange = 1e3;  // [rad]
// sin(r) = r + r^3 (S1 + r^2 (S2 + ...)), cos(r) = 1 - r^2/2 + r^4 (C1 + ...) on |r| <= pi/4
constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                 kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                 kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                 kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                 kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
// atan: the reduction points atan(0.5), atan(1), atan(1.5), atan(inf) in high and low parts
constexpr double kAtanHigh[4] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                                 9.82793723247329054082e-01, 1.57079632679489655800e+00};
constexpr double kAtanLow[4] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                                1.39033110312309984516e-17, 6.12323399573676603587e-17};
constexpr double kAtan[11] = {3.33333333333329318027e-01, -1.99999999998764832476e-01,
                              1.42857142725034663711e-01, -1.11111104054623557880e-01,
                              9.09088713343650656196e-02, -7.69187620504482999495e-02,
                              6.66107313738753120669e-02, -5.83357013379057348645e-02,
                              4.97687799461593236017e-02, -3.65315727442169155270e-02,
                              1.62858201153657823623e-02};
constexpr double kPi = 3.1415926535897931160E+00, kPiLow = 1.2246467991473531772E-16;

/// atan(x) for x >= 0 (finite), by fdlibm's reduction to |x| < 7/16.
inline double atan_positive(double x) noexcept {
  int id = -1;
  if (x >= 0.4375) {
    if (x < 1.1875) {
      if (x < 0.6875) {
        id = 0;
        x = (2.0 * x - 1.0) / (2.0 + x);
      } else {
        id = 1;
        x = (x - 1.0) / (x + 1.0);
      }
    } else if (x < 2.4375) {
      id = 2;
      x = (x - 1.5) / (1.0 + 1.5 * x);
    } else {
      id = 3;
      x = -1.0 / x;
    }
  }
  const double z = x * x, w = z * z;
  // odd and even terms of the polynomial in z = x^2, as fdlibm sums them
  const double s1 =
      z * (kAtan[0] +
           w * (kAtan[2] + w * (kAtan[4] + w * (kAtan[6] + w * (kAtan[8] + w * kAtan[10])))));
  const double s2 =
      w * (kAtan[1] + w * (kAtan[3] + w * (kAtan[5] + w * (kAtan[7] + w * kAtan[9]))));
  if (id < 0) return x - x * (s1 + s2);
  return kAtanHigh[id] - ((x * (s1 + s2) - kAtanLow[id]) - x);
}
}  // namespace trig

/// sin x and cos x [1] of an angle x [rad]; <cmath> for other types than double.
template <class T>
void sin_cos(T x, T& sine, T& cosine) noexcept {
  sine = std::sin(x);
  cosine = std::cos(x);
}

/// atan2(y, x) [rad]; <cmath> for other types than double.
template <class T>
T atan2(T y, T x) noexcept {
  return std::atan2(y, x);
}

/// sin x and cos x [1] of an angle x [rad].
inline void sin_cos(double x, double& sine, double& cosine) noexcept {
  using namespace trig;
  if (!(std::fabs(x) <= kFastRange)) {
    sine = std::sin(x);
    cosine = std::cos(x);
    return;
  }
  // x = k pi/2 + r, |r| <= pi/4 (to rounding); k * kPio2High is exact
  const long k = static_cast<long>(x * kTwoOverPi + (x >= 0.0 ? 0.5 : -0.5));
  const double kd = static_cast<double>(k);
  const double r = (x - kd * kPio2High) - kd * kPio2Low;
  const double z = r * r;
  const double s = r + r * z * (kS1 + z * (kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)))));
  const double c =
      1.0 - (0.5 * z - z * z * (kC1 + z * (kC2 + z * (kC3 + z * (kC4 + z * (kC5 + z * kC6))))));
  switch (static_cast<unsigned long>(k) & 3u) {  // the quadrant, k modulo 4
    case 0:
      sine = s;
      cosine = c;
      break;
    case 1:
      sine = c;
      cosine = -s;
      break;
    case 2:
      sine = -s;
      cosine = -c;
      break;
    default:
      sine = -c;
      cosine = s;
      break;
  }
}

/// atan2(y, x) [rad] in [-pi, pi].
inline double atan2(double y, double x) noexcept {
  using namespace trig;
  const double ax = std::fabs(x), ay = std::fabs(y);
  if (!(ax > 0.0 && ay > 0.0 && ax < HUGE_VAL && ay < HUGE_VAL)) return std::atan2(y, x);
  const double z = atan_positive(ay / ax);
  const double angle = x > 0.0 ? z : kPi - (z - kPiLow);
  return y > 0.0 ? angle : -angle;
}

}  // namespace fastslam
}  // namespace skills
}  // namespace ib2c
