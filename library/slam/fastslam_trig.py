"""sin/cos and atan2 of the C++ header `ib2c/skills/fastslam_trig.hpp`, in plain Python.

The C++ FastSLAM takes its sin/cos pairs and atan2 from fdlibm's algorithms written inline
(Cody–Waite reduction by π/2, fdlibm's minimax polynomials, about one unit in the last place
from the true value); libm (`math`) rounds differently in the last bit now and then. These
are the same operations in the same order on doubles, so a particle filter computing with
them gets the C++ filter's bits. Outside the header's fast range (|x| > 1e3 for sin/cos;
zeros, infinities and NaN for atan2) both use libm, as the header does.

>>> sin_cos(0.5) == (math.sin(0.5), math.cos(0.5)), atan2(1.0, -1.0) == 0.75 * math.pi
(True, True)
"""

from __future__ import annotations

import math

# π/2 in two parts: the first 33 bits (so k·PIO2_HIGH is exact for |k| < 2²⁰) and the rest
PIO2_HIGH = 1.57079632673412561417e+00
PIO2_LOW = 6.07710050650619224932e-11
TWO_OVER_PI = 6.36619772367581382433e-01
FAST_RANGE = 1e3
"""Beyond this |x| [rad] sin and cos are libm's, as in the header."""
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
# atan: the reduction points atan(0.5), atan(1), atan(1.5), atan(∞) in high and low parts
_ATAN_HIGH = (4.63647609000806093515e-01, 7.85398163397448278999e-01,
              9.82793723247329054082e-01, 1.57079632679489655800e+00)
_ATAN_LOW = (2.26987774529616870924e-17, 3.06161699786838301793e-17,
             1.39033110312309984516e-17, 6.12323399573676603587e-17)
(_A0, _A1, _A2, _A3, _A4, _A5, _A6, _A7, _A8, _A9, _A10) = (
    3.33333333333329318027e-01, -1.99999999998764832476e-01, 1.42857142725034663711e-01,
    -1.11111104054623557880e-01, 9.09088713343650656196e-02, -7.69187620504482999495e-02,
    6.66107313738753120669e-02, -5.83357013379057348645e-02, 4.97687799461593236017e-02,
    -3.65315727442169155270e-02, 1.62858201153657823623e-02)
PI, PI_LOW = 3.1415926535897931160e+00, 1.2246467991473531772e-16
_INFINITY = math.inf


def sin_cos(x: float) -> tuple[float, float]:
    """The sine and cosine [1] of an angle x [rad], as the header's `sin_cos` computes them.

    >>> sine, cosine = sin_cos(-2.5)
    >>> abs(sine - math.sin(-2.5)) <= 2e-16, abs(cosine - math.cos(-2.5)) <= 2e-16
    (True, True)
    """
    if not -FAST_RANGE <= x <= FAST_RANGE:
        if x == x and abs(x) == _INFINITY:  # libm's NaN, where math raises
            return math.nan, math.nan
        return math.sin(x), math.cos(x)
    # x = k π/2 + r, |r| ≤ π/4 (to rounding); int() truncates as the C++ cast does
    k = int(x * TWO_OVER_PI + (0.5 if x >= 0.0 else -0.5))
    whole = float(k)
    r = (x - whole * PIO2_HIGH) - whole * PIO2_LOW
    z = r * r
    s = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    c = 1.0 - (0.5 * z - z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5
                                                                             + z * _C6))))))
    quadrant = k & 3  # k modulo 4, also for negative k (two's complement, as in C++)
    if quadrant == 0:
        return s, c
    if quadrant == 1:
        return c, -s
    if quadrant == 2:
        return -s, -c
    return -c, s


def atan2(y: float, x: float) -> float:
    """The angle [rad] in [−π, π] of the point (x, y), as the header's `atan2` computes it.

    >>> atan2(-1e-3, 2.0) == -atan2(1e-3, 2.0), atan2(0.0, -1.0) == math.pi
    (True, True)
    """
    ax, ay = abs(x), abs(y)
    if not (ax > 0.0 and ay > 0.0 and ax < _INFINITY and ay < _INFINITY):
        return math.atan2(y, x)
    # atan(ay/ax) by fdlibm's reduction to |t| < 7/16 around atan(0.5), atan(1), atan(1.5), ∞
    t = ay / ax
    point = -1
    if t >= 0.4375:
        if t < 1.1875:
            if t < 0.6875:
                point = 0
                t = (2.0 * t - 1.0) / (2.0 + t)
            else:
                point = 1
                t = (t - 1.0) / (t + 1.0)
        elif t < 2.4375:
            point = 2
            t = (t - 1.5) / (1.0 + 1.5 * t)
        else:
            point = 3
            t = -1.0 / t
    z = t * t
    w = z * z
    # odd and even terms of the polynomial in z = t², as fdlibm sums them
    odd = z * (_A0 + w * (_A2 + w * (_A4 + w * (_A6 + w * (_A8 + w * _A10)))))
    even = w * (_A1 + w * (_A3 + w * (_A5 + w * (_A7 + w * _A9))))
    if point < 0:
        angle = t - t * (odd + even)
    else:
        angle = _ATAN_HIGH[point] - ((t * (odd + even) - _ATAN_LOW[point]) - t)
    if not x > 0.0:
        angle = PI - (angle - PI_LOW)
    return angle if y > 0.0 else -angle
