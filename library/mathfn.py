"""Scalar numeric functions with C / IEEE-754 semantics, shared by the interpreter and codegen.

Python's `math` module and float operators raise where C returns ±inf, NaN or a signed zero
(`1.0 / 0.0`, `math.sqrt(-1)`, `math.log(0)`, `math.exp(1000)`, `math.sin(inf)`, ...). The
functions here never raise: they return exactly what C's libm gives, so an expression evaluated
by the Python interpreter and the same expression compiled from generated C++
(`ib2c/math.hpp`) agree to the last bit. Where no libm function exists (`hypot`, `clamp`,
`ramp`, `sigmoid`, `wrap_angle`, `minimum`, `maximum`) the formula and its evaluation order are
fixed here and repeated verbatim in the C++ header.

Everything is scalar and allocation-light on purpose: these run once per expression node and
cycle. NaN propagates through every function that has no C rule saying otherwise.
"""

from __future__ import annotations

import math

_INF = math.inf
_NAN = math.nan
_PI = math.pi
_TWO_PI = 2.0 * math.pi
# Every double of at least this magnitude is an integer, so floor/ceil return it unchanged.
_INTEGRAL_FROM = 4503599627370496.0  # 2**52
# hypot scales arguments by exact powers of two so that squaring neither overflows nor
# loses precision to underflow.
_HYPOT_BIG = 2.0**500
_HYPOT_SMALL = 2.0**-500
_HYPOT_DOWN = 2.0**-600
_HYPOT_UP = 2.0**600


def _is_odd_integer(y: float) -> bool:
    """Tell whether the finite float `y` is an odd integer (C pow's sign rule needs it)."""
    return abs(y) < 9007199254740992.0 and y == math.floor(y) and math.fmod(y, 2.0) != 0.0


def div(a: float, b: float) -> float:
    """Divide like IEEE-754: a nonzero number over ±0 is ±inf, 0/0 and nan/0 are NaN.

    Args:
        a: dividend.
        b: divisor.

    Returns:
        a / b, with the sign of an infinite result the XOR of the operands' signs.

    Examples:
        >>> div(1.0, 4.0)
        0.25
        >>> div(1.0, -0.0), div(-3.0, 0.0), div(0.0, 0.0)
        (-inf, -inf, nan)
    """
    if b == 0.0:
        if a != a or a == 0.0:
            return _NAN
        negative = (math.copysign(1.0, a) < 0.0) != (math.copysign(1.0, b) < 0.0)
        return -_INF if negative else _INF
    return a / b


def power(a: float, b: float) -> float:
    """Raise `a` to the power `b` as C's `pow` does (C99 Annex F).

    A negative finite base with a non-integer exponent gives NaN (never a complex number),
    ±0 to a negative power gives ±inf, and overflow gives ±inf.

    Args:
        a: base.
        b: exponent.

    Returns:
        a ** b with C semantics.

    Examples:
        >>> power(2.0, 10.0), power(-2.0, 3.0)
        (1024.0, -8.0)
        >>> power(-8.0, 1.0 / 3.0), power(0.0, -1.0), power(-0.0, -3.0), power(10.0, 400.0)
        (nan, inf, -inf, inf)
    """
    try:
        return math.pow(a, b)
    except ValueError:
        if a == 0.0:
            # Only raised for a finite negative exponent.
            return math.copysign(_INF, a) if _is_odd_integer(b) else _INF
        return _NAN
    except OverflowError:
        if a < 0.0 and _is_odd_integer(b):
            return -_INF
        return _INF


def sqrt(x: float) -> float:
    """Square root; NaN for negative arguments, and the root of -0 is -0.

    Args:
        x: radicand.

    Returns:
        The correctly rounded square root of x.

    Examples:
        >>> sqrt(2.25), sqrt(-1.0), sqrt(-0.0), sqrt(math.inf)
        (1.5, nan, -0.0, inf)
    """
    if x < 0.0:
        return _NAN
    return math.sqrt(x)


def exp(x: float) -> float:
    """Exponential; +inf on overflow, 0 on underflow.

    Args:
        x: exponent.

    Returns:
        e ** x as C's `exp`.

    Examples:
        >>> exp(0.0), exp(1000.0), exp(-1000.0), exp(-math.inf)
        (1.0, inf, 0.0, 0.0)
    """
    try:
        return math.exp(x)
    except OverflowError:
        return _INF


def log(x: float) -> float:
    """Natural logarithm; ±0 gives -inf, negative arguments give NaN.

    Args:
        x: argument.

    Returns:
        ln x as C's `log`.

    Examples:
        >>> log(1.0), log(0.0), log(-0.0), log(-1.0), log(math.inf)
        (0.0, -inf, -inf, nan, inf)
    """
    if x == 0.0:
        return -_INF
    if x < 0.0:
        return _NAN
    return math.log(x)


def sin(x: float) -> float:
    """Sine of an angle; NaN for ±inf.

    Args:
        x: angle [rad].

    Returns:
        sin x as C's `sin`.

    Examples:
        >>> sin(0.0), sin(-0.0), sin(math.inf)
        (0.0, -0.0, nan)
        >>> abs(sin(math.pi / 6.0) - 0.5) < 1e-15
        True
    """
    if x - x != 0.0:
        return _NAN
    return math.sin(x)


def cos(x: float) -> float:
    """Cosine of an angle; NaN for ±inf.

    Args:
        x: angle [rad].

    Returns:
        cos x as C's `cos`.

    Examples:
        >>> cos(0.0), cos(math.pi), cos(-math.inf)
        (1.0, -1.0, nan)
    """
    if x - x != 0.0:
        return _NAN
    return math.cos(x)


def tan(x: float) -> float:
    """Tangent of an angle; NaN for ±inf.

    Args:
        x: angle [rad].

    Returns:
        tan x as C's `tan`.

    Examples:
        >>> tan(0.0), tan(math.inf)
        (0.0, nan)
        >>> abs(tan(math.pi / 4.0) - 1.0) < 1e-15
        True
    """
    if x - x != 0.0:
        return _NAN
    return math.tan(x)


def atan2(y: float, x: float) -> float:
    """Angle of the point (x, y) in (-π, π], with C's signed-zero and infinity rules.

    Args:
        y: ordinate.
        x: abscissa.

    Returns:
        The angle [rad] as C's `atan2`.

    Examples:
        >>> atan2(1.0, 0.0) == math.pi / 2.0, atan2(0.0, -1.0) == math.pi
        (True, True)
        >>> atan2(-0.0, -1.0) == -math.pi, atan2(-0.0, 0.0)
        (True, -0.0)
    """
    return math.atan2(y, x)


def hypot(x: float, y: float) -> float:
    """Euclidean length sqrt(x² + y²) without intermediate overflow or underflow.

    Computed as `sqrt(a*a + b*b)` on the magnitudes, scaled by an exact power of two when the
    larger one is above 2**500 or below 2**-500; this fixed order (not libm's `hypot`, whose
    rounding differs between implementations) is what the C++ counterpart repeats. An infinite
    argument gives +inf even when the other is NaN, as in C.

    Args:
        x: first leg.
        y: second leg.

    Returns:
        The length, within one ulp of the exact value.

    Examples:
        >>> hypot(3.0, -4.0), hypot(1e300, 1e300) > 1e300, hypot(math.inf, math.nan)
        (5.0, True, inf)
    """
    a = abs(x)
    b = abs(y)
    if a == _INF or b == _INF:
        return _INF
    if a != a or b != b:
        return _NAN
    big = a if a > b else b
    if big > _HYPOT_BIG:
        a = a * _HYPOT_DOWN
        b = b * _HYPOT_DOWN
        return math.sqrt(a * a + b * b) * _HYPOT_UP
    if big < _HYPOT_SMALL:
        a = a * _HYPOT_UP
        b = b * _HYPOT_UP
        return math.sqrt(a * a + b * b) * _HYPOT_DOWN
    return math.sqrt(a * a + b * b)


def floor(x: float) -> float:
    """Largest integral float not above `x`; keeps -0, ±inf and NaN, always returns a float.

    Args:
        x: argument.

    Returns:
        floor x as C's `floor`.

    Examples:
        >>> floor(-0.5), floor(2.5), floor(-0.0), floor(math.inf)
        (-1.0, 2.0, -0.0, inf)
    """
    if not abs(x) < _INTEGRAL_FROM:
        return x  # already integral, infinite or NaN
    r = float(math.floor(x))
    return math.copysign(r, x) if r == 0.0 else r


def ceil(x: float) -> float:
    """Smallest integral float not below `x`; -0.5 rounds up to -0 as in C.

    Args:
        x: argument.

    Returns:
        ceil x as C's `ceil`.

    Examples:
        >>> ceil(-0.5), ceil(2.5), ceil(-math.inf)
        (-0.0, 3.0, -inf)
    """
    if not abs(x) < _INTEGRAL_FROM:
        return x  # already integral, infinite or NaN
    r = float(math.ceil(x))
    return math.copysign(r, x) if r == 0.0 else r


def minimum(a: float, b: float) -> float:
    """The smaller of two numbers; NaN if either is NaN, and -0 is below +0.

    Unlike C's `fmin`, a NaN argument is not ignored: a missing value must not be hidden.

    Args:
        a: first value.
        b: second value.

    Returns:
        min(a, b), NaN-propagating.

    Examples:
        >>> minimum(1.0, 2.0), minimum(0.0, -0.0), minimum(1.0, math.nan)
        (1.0, -0.0, nan)
    """
    if a < b:
        return a
    if b < a:
        return b
    if a == b:
        return a if math.copysign(1.0, a) < 0.0 else b
    return _NAN


def maximum(a: float, b: float) -> float:
    """The larger of two numbers; NaN if either is NaN, and +0 is above -0.

    Args:
        a: first value.
        b: second value.

    Returns:
        max(a, b), NaN-propagating.

    Examples:
        >>> maximum(1.0, 2.0), maximum(-0.0, 0.0), maximum(math.nan, 1.0)
        (2.0, 0.0, nan)
    """
    if a > b:
        return a
    if b > a:
        return b
    if a == b:
        return a if math.copysign(1.0, a) > 0.0 else b
    return _NAN


def absolute(x: float) -> float:
    """Magnitude of `x`; -0 becomes +0, NaN stays NaN.

    Args:
        x: argument.

    Returns:
        |x| as C's `fabs`.

    Examples:
        >>> absolute(-2.5), absolute(-0.0), absolute(-math.inf)
        (2.5, 0.0, inf)
    """
    return math.fabs(x)


def clamp(x: float, lo: float, hi: float) -> float:
    """Limit `x` to [lo, hi] as `minimum(maximum(x, lo), hi)`; NaN in any argument gives NaN.

    With lo > hi the result is hi (the upper limit wins).

    Args:
        x: value.
        lo: lower limit.
        hi: upper limit.

    Returns:
        x limited to the interval.

    Examples:
        >>> clamp(1.5, -1.0, 1.0), clamp(-3.0, -1.0, 1.0), clamp(0.25, 0.0, 1.0)
        (1.0, -1.0, 0.25)
        >>> clamp(math.nan, 0.0, 1.0), clamp(0.5, 0.0, math.nan)
        (nan, nan)
    """
    return minimum(maximum(x, lo), hi)


def ramp(x: float, x0: float, x1: float) -> float:
    """Linear ramp from 0 at `x0` to 1 at `x1`: `clamp(div(x - x0, x1 - x0), 0, 1)`.

    `x0` may exceed `x1` (a falling ramp). For x0 == x1 it is a step: 0 for x < x0 and 1 for
    x ≥ x0. NaN in any argument gives NaN.

    Args:
        x: value.
        x0: where the ramp is 0.
        x1: where the ramp is 1.

    Returns:
        The ramp value in [0, 1].

    Examples:
        >>> ramp(0.5, 0.0, 2.0), ramp(0.65, 1.0, 0.3), ramp(5.0, 1.0, 0.3)
        (0.25, 0.5, 0.0)
        >>> ramp(0.99, 1.0, 1.0), ramp(1.0, 1.0, 1.0), ramp(math.nan, 1.0, 1.0)
        (0.0, 1.0, nan)
    """
    if x0 == x1:
        if x != x:
            return _NAN
        return 0.0 if x < x0 else 1.0
    return clamp(div(x - x0, x1 - x0), 0.0, 1.0)


def sigmoid(x: float, x0: float, x1: float) -> float:
    """Smooth step from 0 at `x0` to 1 at `x1`: `0.5 - 0.5 * cos(π * ramp(x, x0, x1))`.

    Args:
        x: value.
        x0: where the step is 0.
        x1: where the step is 1.

    Returns:
        The smooth step value in [0, 1].

    Examples:
        >>> sigmoid(0.0, 0.0, 2.0), sigmoid(2.0, 0.0, 2.0), sigmoid(3.0, 2.0, 0.0)
        (0.0, 1.0, 0.0)
        >>> abs(sigmoid(1.0, 0.0, 2.0) - 0.5) < 1e-15
        True
    """
    return 0.5 - 0.5 * cos(_PI * ramp(x, x0, x1))


def wrap_angle(x: float) -> float:
    """Wrap an angle into (-π, π]; both ±π map to π, ±inf and NaN give NaN.

    Computed as `r = fmod(x + π, 2π); if r <= 0: r += 2π; return r - π`.

    Args:
        x: angle [rad].

    Returns:
        The equivalent angle [rad] in (-π, π].

    Examples:
        >>> wrap_angle(3.0 * math.pi) == math.pi, wrap_angle(-math.pi) == math.pi
        (True, True)
        >>> wrap_angle(0.5), wrap_angle(math.inf)
        (0.5, nan)
    """
    if x - x != 0.0:
        return _NAN
    r = math.fmod(x + _PI, _TWO_PI)
    if r <= 0.0:
        r = r + _TWO_PI
    return r - _PI
