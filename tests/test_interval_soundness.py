"""Every interval operation and function, held to both sides of its contract.

Soundness: for argument intervals drawn with hostile endpoints (signed zeros, subnormals, the
largest doubles, infinities), every point drawn inside them — the corners, both zeros, the
smallest subnormals, the critical points of the function and random interior points — that
the runtime evaluates to a number (a NaN is a hazard, reported elsewhere) lands inside the
enclosure. Precision: where the enclosure is meant to be the exact image (each argument read
once, the function monotone between its critical points), it is no wider than the hull of the
function's values at the corners and critical points, widened by the few ulps of outward
rounding. A bound that is loosened fails the second, a bound that is tightened the first.
"""

from __future__ import annotations

import itertools
import math
import random
import sys
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.expressions import Symbol, parse, resolve
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.intervals import PI_UP, Interval, enclose
from ib2c.library import mathfn

TINY = 5e-324
NORMAL = 2.2250738585072014e-308
HUGE = 1.7976931348623157e308
_SPECIAL = (0.0, -0.0, TINY, -TINY, NORMAL, -NORMAL, 1.0, -1.0, 0.5, 2.0, -2.0, math.pi / 2,
            -math.pi / 2, math.pi, -math.pi, 3.0, HUGE, -HUGE, math.inf, -math.inf, 709.5, 64.0)
_NAMES = ("a", "b", "c")
_SLOTS = {name: k for k, name in enumerate(_NAMES)}

endpoint = st.one_of(st.sampled_from(_SPECIAL), st.floats(-8, 8), st.floats(-1e6, 1e6),
                     st.floats(allow_nan=False))


@st.composite
def intervals(draw, points: bool = True) -> Interval:
    """An interval with hostile endpoints (sometimes a single point), never empty."""
    lo, hi = sorted((draw(endpoint), draw(endpoint)))
    if points and draw(st.integers(0, 4)) == 0:
        hi = lo
    if lo == math.inf:
        lo = HUGE
    if hi == -math.inf:
        hi = -HUGE
    return Interval(lo, hi)


def _tree(text: str):
    tree, _ = resolve(parse(text), lambda n: Symbol("input", n))
    return tree


def _inside(x: Interval, fraction: float, extra: tuple[float, ...]) -> list[float]:
    """Points of `x`: ends, zeros, subnormals, critical points and one interior point."""
    found = [x.lo, x.hi, 0.0, -0.0, TINY, -TINY, NORMAL, -NORMAL, *extra]
    if math.isfinite(x.lo) and math.isfinite(x.hi):
        found.append(x.lo + fraction * (x.hi - x.lo) if x.hi - x.lo < math.inf
                     else x.lo * (1 - fraction) + x.hi * fraction)
    return [p for p in dict.fromkeys(found) if x.contains(p)]


def _peaks(x: Interval, step: float) -> tuple[float, ...]:
    """The multiples of `step` in x (at most a few), critical points of sin, cos and tan."""
    if not (math.isfinite(x.lo) and math.isfinite(x.hi)) or x.hi - x.lo > 8 * step:
        return ()
    first = math.ceil(x.lo / step)
    return tuple(k * step for k in range(first, first + 9) if x.lo <= k * step <= x.hi) + tuple(
        math.nextafter(k * step, d) for k in range(first - 1, first + 9)
        for d in (-math.inf, math.inf))


def _defined(text: str, point: tuple[float, ...]) -> bool:
    """Points where the real function is defined (the hazards are left out by contract)."""
    a = point[0]
    if "/" in text and point[1] == 0:
        return False
    if text.startswith("log") and a <= 0:
        return False
    if "**" in text:
        exponent = point[1] if text == "a ** b" else float(text.split("**")[1])
        return not (a == 0 and exponent < 0)
    return True


# (expression, tight: whether the enclosure is the exact image, critical points of `a`)
OPERATIONS = {
    "a + b": True, "a - b": True, "-a": True, "a * b": True, "a / b": True,
    "a ** 2": True, "a ** 3": True, "a ** 4": True, "a ** -1": True, "a ** -2": True,
    "a ** 0": True, "a ** 1": True, "a ** 64": True, "a ** 65": False, "a ** 0.5": False,
    "a ** b": False, "min(a, b)": True, "max(a, b)": True, "min(a, b, c)": True,
    "max(a, b, c)": True, "abs(a)": True, "clamp(a, b, c)": True, "ramp(a, b, c)": True,
    "sigmoid(a, b, c)": False, "sqrt(a)": True, "exp(a)": True, "log(a)": True,
    "sin(a)": True, "cos(a)": True, "tan(a)": True, "atan2(a, b)": False,
    "wrap_angle(a)": True, "hypot(a, b)": True, "floor(a)": True, "ceil(a)": True,
    "select(a > b, a, c)": False, "select(a > b, b, c)": False,
}


def _critical(text: str, x: Interval) -> tuple[float, ...]:
    if text.startswith(("sin", "cos")):
        return _peaks(x, math.pi / 2)
    if text.startswith("tan"):
        return _peaks(x, math.pi / 2)
    return ()


def _widened(x: Interval, ulps: int) -> Interval:
    lo, hi = x.lo, x.hi
    for _ in range(ulps):
        lo, hi = math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)
    return Interval(lo, hi)


def _values(text: str, boxes: list[Interval], fraction: float):
    """(point, runtime value) over every combination of the points of the boxes."""
    evaluate = compile_expression(_tree(text), lambda s: _SLOTS[s.key])
    axes = [_inside(box, fraction, _critical(text, box) if k == 0 else ())
            for k, box in enumerate(boxes)]
    for point in itertools.product(*axes):
        if _defined(text, point):
            yield point, evaluate(list(point))


def _exact_image(text: str, boxes: list[Interval]) -> Interval | None:
    """The hull of the values at corners and critical points, when that is the exact image."""
    a, b, c = boxes
    if not OPERATIONS[text]:
        return None
    if text == "a / b" and b.contains(0.0):
        return None  # unbounded near the pole; the enclosure is the whole line or a half
    divisor = b if text == "a / b" else a
    if text.endswith(("/ b", "** -1", "** -2")) and 0 < min(abs(divisor.lo), abs(divisor.hi)) \
            < 1e-290:
        return None  # a · (1 / b): the reciprocal of a tiny number overflows, a / b need not
    if text == "a ** -1" and a.lo == 0 < a.hi:  # the pole at an end: a half line
        return Interval(1 / a.hi, math.inf)
    if text == "a ** -1" and a.lo < 0 == a.hi:
        return Interval(-math.inf, 1 / a.lo)
    if "**" in text and "-" in text and a.contains(0.0):
        return None
    if not all(math.isfinite(v) for box in boxes for v in (box.lo, box.hi)):
        return None
    if text == "a ** 3" and a.lo < 0 < a.hi:
        return None  # x·x·x: the lower end is −max|x|³, not lo³ (the repeated product)
    if text == "clamp(a, b, c)" and b.hi > c.lo:
        return None  # limits that cross: the upper limit wins, the enclosure is not the image
    if text == "ramp(a, b, c)" and not (b.lo == b.hi and c.lo == c.hi and b.lo != c.lo):
        return None  # variable ramp ends: [0, 1] is all that is claimed
    if text == "tan(a)" and not (-1.5707963 < a.lo and a.hi < 1.5707963):
        return None
    if text == "wrap_angle(a)":  # the identity on (−π, π] over the reals
        return a if -3.14159265 < a.lo and a.hi <= 3.14159265 else None
    if max(abs(v) for box in boxes for v in (box.lo, box.hi)) > 1e100:
        return None  # one ulp below 0 times a huge end, squares that overflow: sound, not tight
    if text == "log(a)" and a.lo <= 0:
        return Interval(-math.inf, math.log(a.hi)) if a.hi > 0 else None  # the pole at 0
    if text.startswith(("sin", "cos")) and max(-a.lo, a.hi) > 1e6:
        return None  # the phase of a large argument is not resolved: sound, not tight
    if text.startswith(("sin", "cos")) and a.hi - a.lo >= 2 * math.pi:
        return Interval(-1.0, 1.0)
    corners = [Interval(box.lo, box.hi) for box in boxes]
    values = [v for _, v in _values(text, corners, 0.5) if not math.isnan(v)]
    if not values or not all(math.isfinite(v) for v in values):
        return None  # an overflow to ±inf: sound, and no finite end to be tight against
    return Interval(min(values), max(values))


def _check(text: str, boxes: list[Interval], fraction: float) -> None:
    found = enclose(_tree(text), dict(zip((Symbol("input", n) for n in _NAMES), boxes,
                                          strict=True)).get)
    assert found is not None and found.lo <= found.hi, (text, boxes, found)
    for point, value in _values(text, boxes, fraction):
        if not math.isnan(value):
            assert found.contains(value), (text, point, value, found)
    image = _exact_image(text, boxes)
    if image is not None:
        exponent = text.split("**")[1].strip() if "**" in text else "1"
        ulps = 8 + 2 * abs(int(exponent)) if exponent.lstrip("-").isdigit() else 8
        if text == "wrap_angle(a)":  # fmod(x + π, 2π) − π rounds twice, at the scale of 2π
            slack = 2.0 * math.ulp(2.0 * math.pi)
            image = Interval(image.lo - slack, image.hi + slack)
        if text == "hypot(a, b)":  # the root of a sum rounded outward to a subnormal
            image = Interval(image.lo - 1e-160, image.hi + 1e-160)
        loose = _widened(Interval(image.lo - 1e-300, image.hi + 1e-300), ulps)
        assert loose.lo <= found.lo and found.hi <= loose.hi, (text, boxes, found, image)


@settings(max_examples=2500, deadline=None)
@given(st.sampled_from(sorted(OPERATIONS)), intervals(), intervals(), intervals(),
       st.floats(0, 1))
def test_every_point_lands_inside_and_the_image_is_tight(text, a, b, c, fraction) -> None:
    _check(text, [a, b, c], fraction)


_GRID = (-math.inf, -3.0, -2.0, -1.0, -0.5, -0.0, 0.0, 0.5, 1.0, 1.5, 2.0, 4.0, math.inf)


def _grid(ends: tuple[float, ...]) -> list[Interval]:
    return [Interval(lo, hi) for lo, hi in itertools.combinations_with_replacement(ends, 2)
            if lo < math.inf and hi > -math.inf]


@pytest.mark.parametrize("text", sorted(OPERATIONS))
def test_every_operation_on_a_grid_of_intervals(text) -> None:
    # Every interval of the grid for the first argument (ends at 0, ±1, both signs, ±inf), a
    # smaller grid for the others: the boundary cases a random draw may miss.
    arity = sum(name in text for name in _NAMES)
    small = _grid((-1.0, 0.0, 0.5, 2.0))
    others = [small] * (arity - 1) + [[Interval(0.0, 0.0)]] * (3 - arity)
    for boxes in itertools.product(_grid(_GRID), *others):
        _check(text, list(boxes), 0.5)


@settings(max_examples=300, deadline=None)
@given(intervals(points=False), intervals(points=False))
def test_interval_methods_hold_their_points(x, y) -> None:
    for p in _inside(x, 0.5, ()):
        assert x.hull(y).contains(p) and x.at_least(0.0).contains(max(p, 0.0))
        for q in _inside(y, 0.5, ()):
            assert y.hull(x).contains(q) and x.hull(y).contains(q)
    assert x.hull(y) == Interval(min(x.lo, y.lo), max(x.hi, y.hi))
    assert x.at_least(1.0) == Interval(max(x.lo, 1.0), max(x.hi, 1.0))


def test_the_documented_loose_bounds() -> None:
    # Where no exact image is claimed, the bound that is claimed, and no wider.
    whole = {Symbol("input", n): Interval(-10.0, 10.0) for n in _NAMES}.get
    assert enclose(_tree("atan2(a, b)"), whole) == Interval(-PI_UP, PI_UP)
    assert enclose(_tree("wrap_angle(a)"), whole) == Interval(-PI_UP, PI_UP)
    assert enclose(_tree("sigmoid(a, b, c)"), whole) == Interval(0.0, 1.0)
    assert enclose(_tree("sigmoid(a, 20, 30)"), whole) == Interval(0.0, 0.0)
    assert enclose(_tree("sigmoid(a, 0, 1)"), whole) == Interval(0.0, 1.0)
    assert enclose(_tree("ramp(a, b, c)"), whole) == Interval(0.0, 1.0)
    assert enclose(_tree("tan(a)"), whole) == Interval.everything()
    assert enclose(_tree("a ** 0.5"), whole) == Interval.everything()
    positive = {Symbol("input", n): Interval(0.5, 10.0) for n in _NAMES}.get
    assert enclose(_tree("a ** b"), positive) == Interval(0.0, math.inf)
    from_zero = {Symbol("input", n): Interval(0.0, 10.0) for n in _NAMES}.get
    assert enclose(_tree("a ** b"), from_zero) == Interval(0.0, math.inf)
    # One exponent: monotone in a positive base, the end values rounded outward.
    assert enclose(_tree("a ** 65"), positive) == Interval(
        math.nextafter(0.5 ** 65, -math.inf), math.nextafter(math.pow(10.0, 65), math.inf))
    assert enclose(_tree("a > b"), whole) is None
    assert enclose(_tree("not (a > b)"), whole) is None
    assert enclose(_tree("a"), lambda s: None) == Interval.everything()
    assert enclose(_tree("+a"), positive) == Interval(0.5, 10.0)


def test_products_with_an_infinite_end_stay_tight() -> None:
    # 0 · inf is 0 for a bound (approached, never reached): the finite end survives.
    def box(a, b):
        return {Symbol("input", "a"): Interval(*a), Symbol("input", "b"): Interval(*b)}.get

    found = enclose(_tree("a * b"), box((0.0, 1.0), (-math.inf, 2.0)))
    assert found.lo == -math.inf and 2.0 <= found.hi < 2.0 + 1e-15
    found = enclose(_tree("a * b"), box((-1.0, 0.0), (-math.inf, 2.0)))
    assert -2.0 - 1e-15 < found.lo <= -2.0 and found.hi == math.inf
    found = enclose(_tree("a * b"), box((0.0, 0.0), (-math.inf, math.inf)))
    assert -1e-300 < found.lo <= 0.0 <= found.hi < 1e-300


def test_never_defined_functions_give_the_point_zero() -> None:
    negative = {Symbol("input", "a"): Interval(-3.0, -1.0)}.get
    assert enclose(_tree("sqrt(a)"), negative) == Interval.point(0.0)
    assert enclose(_tree("log(a)"), negative) == Interval.point(0.0)
    at_zero = {Symbol("input", "a"): Interval(-3.0, 0.0)}.get
    assert enclose(_tree("log(a)"), at_zero) == Interval.point(0.0)
    assert enclose(_tree("0 / a"), at_zero) == Interval.point(0.0)


def test_exp_near_overflow_keeps_its_finite_value() -> None:
    # exp(709.5) ≈ 1.35e308 is a double; a cut-off at 709 gave the enclosure [1.8e308, inf].
    near = {Symbol("input", "a"): Interval(709.0, 709.5)}.get
    found = enclose(_tree("exp(a)"), near)
    assert found.contains(math.exp(709.0)) and found.contains(math.exp(709.5))
    assert found.hi < math.inf


def test_wrap_angle_of_single_points_inside_its_slack() -> None:
    # The identity on (−π, π] up to the rounding of x + π: at small x that loses up to
    # ulp(π), more than one ulp of x — a slack too small shows at single points.
    rng = random.Random(1)
    for _ in range(3000):
        x = rng.uniform(-3.14159265, 3.14159265) * rng.choice((1.0, 1e-3, 1e-8, 1e-15))
        found = enclose(_tree("wrap_angle(a)"), {Symbol("input", "a"): Interval(x, x)}.get)
        assert found.contains(mathfn.wrap_angle(x)), x


@pytest.mark.parametrize("lo, hi", [(-1.0, 0.1), (0.0, 0.0), (0.3, 0.7), (1.9, 2.5), (-3.0, 3.0),
                                    (0.5, 0.5), (2.0, 2.0)])
def test_the_sigmoid_of_a_fixed_ramp_is_bounded_by_its_values_at_the_ends(lo, hi) -> None:
    # 0.5 − 0.5 cos(π s) rises with the step s: the image is spanned by the ends' values.
    found = enclose(_tree("sigmoid(a, 0, 2)"), lambda s: Interval(lo, hi))
    inside = [lo + (hi - lo) * k / 64 for k in range(65)]
    values = [mathfn.sigmoid(x, 0.0, 2.0) for x in inside]
    assert all(found.contains(v) for v in values)
    assert min(values) - 2e-15 <= found.lo and found.hi <= max(values) + 2e-15


@pytest.mark.parametrize("lo, hi", [(2.0, 3.0), (-1.0, 0.5), (0.0, 2.0), (1.0, 1.0),
                                    (math.nextafter(1.0, 0.0), math.nextafter(1.0, 0.0))])
def test_a_ramp_with_equal_ends_is_the_step_over_an_interval(lo, hi) -> None:
    found = enclose(_tree("ramp(a, 1, 1)"), lambda s: Interval(lo, hi))
    values = {mathfn.ramp(x, 1.0, 1.0) for x in (lo, hi, (lo + hi) / 2)}
    assert found == Interval(min(values), max(values))  # 0 below 1, 1 from 1 on


def test_exact_ends_stay_exact_and_inexact_ones_are_widened() -> None:
    # A factor 0 or ±1 makes a product end exact, and an exact float sum is its own bound.
    product = Interval(1.0, 2.0) * Interval(0.3, 0.7)
    assert product.lo == 0.3 and product.hi == math.nextafter(2.0 * 0.7, math.inf)
    product = Interval(1.0, 2.0) * Interval(-0.7, -0.3)
    assert product.hi == -0.3 and product.lo == math.nextafter(-1.4, -math.inf)
    assert Interval(1.0, 1.5) + Interval(2.0, 2.25) == Interval(3.0, 3.75)
    total = Interval(0.1, 0.1) + Interval(0.2, 0.2)  # 0.1 + 0.2 rounds up
    assert total.lo < 0.1 + 0.2 < total.hi  # inexact: one ulp each way
    assert Fraction(total.lo) <= Fraction(0.1) + Fraction(0.2) <= Fraction(total.hi)


def test_a_product_end_that_rounds_down_is_widened_even_where_an_exact_one_ties() -> None:
    # x·y rounds down to p, and 1·p = p exactly: the upper end must be above p, not p.
    x, y = 0.7598342360329905, 0.40756368999564874
    p = x * y
    assert Fraction(x) * Fraction(y) > Fraction(p)
    found = Interval(-x, 1.0) * Interval(-y, p)
    assert Fraction(found.hi) >= Fraction(x) * Fraction(y)


def test_infinite_and_overflowing_sums() -> None:
    # An infinite end of an operand stays infinite; a finite sum that overflows keeps the
    # largest double as its lower end (the real sum is finite).
    assert (Interval(math.inf, math.inf) + Interval(1.0, 2.0)).lo == math.inf
    assert (Interval(1.0, 2.0) + Interval(math.inf, math.inf)).lo == math.inf
    assert (Interval(-math.inf, -math.inf) + Interval(1.0, 2.0)).hi == -math.inf
    big = Interval(1e308, 1e308) + Interval(1e308, 1e308)
    assert big.lo == sys.float_info.max and big.hi == math.inf


def test_functions_at_the_ends_of_their_exact_branches() -> None:
    def at(text: str, lo: float, hi: float) -> Interval:
        return enclose(_tree(text), {Symbol("input", "a"): Interval(lo, hi)}.get)

    assert at("sqrt(a)", -1.0, 0.0) == Interval.point(0.0)  # defined at 0 alone
    assert at("sqrt(a)", 0.0, 0.0) == Interval.point(0.0)
    edge = 1.5707963  # just inside π/2
    found = at("tan(a)", -edge, edge)
    assert math.isfinite(found.lo) and math.isfinite(found.hi)
    assert found.contains(math.tan(edge)) and found.contains(math.tan(-edge))
    wrapped = at("wrap_angle(a)", 0.0, 3.14159265)  # the identity up to its upper end
    assert -1e-12 < wrapped.lo and wrapped.hi < 3.141592651
    assert wrapped.contains(mathfn.wrap_angle(3.14159265))


def test_ends_that_are_exact_stay_exact() -> None:
    # Where the real value is exactly 0 or 1, an ulp of outward rounding would leave a
    # behaviour's activity above 0 and the question to the solver.
    def over(text: str, a: Interval, b: Interval | None = None) -> Interval:
        b = b if b is not None else Interval(0.5, 1.5)
        return enclose(_tree(text), {Symbol("input", "a"): a, Symbol("input", "b"): b}.get)

    assert over("ramp(a, 0, 1)", Interval(-1.0, 0.0)) == Interval.point(0.0)
    assert over("ramp(a, 0, 1)", Interval(1.0, 2.0)) == Interval.point(1.0)
    assert over("ramp(a, 1, 0)", Interval(1.0, 2.0)) == Interval.point(0.0)
    assert over("ramp(a, 1, 0)", Interval(-1.0, 0.0)) == Interval.point(1.0)
    assert over("sigmoid(a, 0, 1)", Interval(-1.0, 0.0)) == Interval.point(0.0)
    assert over("sigmoid(a, 0, 1)", Interval(1.0, 2.0)) == Interval.point(1.0)
    assert over("ramp(a, 0, 1)", Interval(-1.0, 0.5)).hi > 0.5  # not past an end: the slope
    # A quotient is widened even where its double is exact: the solver reads 0.11 as 11/100.
    assert over("a / b", Interval(0.11, 0.11), Interval(1.5, 1.5)).lo < 0.11 / 1.5
    assert over("exp(a)", Interval.point(0.0)) == Interval.point(1.0)
    assert over("log(a)", Interval.point(1.0)) == Interval.point(0.0)
    root = over("a ** 0.5", Interval.point(1.5))
    assert root.lo <= math.sqrt(1.5) <= root.hi and root.hi - root.lo < 1e-15
    falling = over("a ** b", Interval(1.0, 4.0), Interval.point(-0.5))
    assert falling.lo <= 0.5 and falling.hi >= 1.0 and falling.hi - falling.lo < 0.5 + 1e-15
