"""ib2c.library.mathfn: IEEE-754 / C libm results, never an exception."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library import mathfn

INF = math.inf
NAN = math.nan


def is_negative_zero(x: float) -> bool:
    return x == 0.0 and math.copysign(1.0, x) < 0.0


def is_positive_zero(x: float) -> bool:
    return x == 0.0 and math.copysign(1.0, x) > 0.0


@pytest.mark.parametrize(
    ("a", "b", "expected"),
    [(1.0, 0.0, INF), (1.0, -0.0, -INF), (-1.0, 0.0, -INF), (-1.0, -0.0, INF),
     (INF, 0.0, INF), (-INF, -0.0, INF), (6.0, 3.0, 2.0), (1e308, 1e-308, INF)],
)
def test_div_follows_ieee(a: float, b: float, expected: float) -> None:
    assert mathfn.div(a, b) == expected


@pytest.mark.parametrize(("a", "b"), [(0.0, 0.0), (-0.0, 0.0), (NAN, 0.0), (INF, INF), (NAN, 1.0)])
def test_div_nan_cases(a: float, b: float) -> None:
    assert math.isnan(mathfn.div(a, b))


def test_div_signed_zero_results() -> None:
    assert is_negative_zero(mathfn.div(-0.0, 5.0))
    assert is_negative_zero(mathfn.div(1.0, -INF))


def test_power_c99_annex_f() -> None:
    assert math.isnan(mathfn.power(-8.0, 1.0 / 3.0))
    assert mathfn.power(0.0, -1.0) == INF
    assert mathfn.power(-0.0, -3.0) == -INF
    assert mathfn.power(-0.0, -2.0) == INF
    assert mathfn.power(-0.0, -0.5) == INF
    assert mathfn.power(0.0, -INF) == INF
    assert is_negative_zero(mathfn.power(-0.0, 3.0))
    assert is_positive_zero(mathfn.power(-0.0, 2.0))
    assert mathfn.power(NAN, 0.0) == 1.0
    assert mathfn.power(1.0, NAN) == 1.0
    assert mathfn.power(-1.0, INF) == 1.0
    assert mathfn.power(10.0, 400.0) == INF
    assert mathfn.power(-10.0, 401.0) == -INF
    assert mathfn.power(-10.0, 400.0) == INF
    assert mathfn.power(0.5, INF) == 0.0
    assert mathfn.power(-8.0, 3.0) == -512.0
    assert mathfn.power(2.0, -1074.0) == 5e-324
    assert mathfn.power(2.0, -1080.0) == 0.0


def test_sqrt_exp_log() -> None:
    assert math.isnan(mathfn.sqrt(-1.0))
    assert math.isnan(mathfn.sqrt(-INF))
    assert is_negative_zero(mathfn.sqrt(-0.0))
    assert mathfn.sqrt(INF) == INF
    assert mathfn.sqrt(6.25) == 2.5
    assert mathfn.exp(1000.0) == INF
    assert mathfn.exp(-1000.0) == 0.0
    assert mathfn.exp(-INF) == 0.0
    assert mathfn.exp(0.0) == 1.0
    assert math.isnan(mathfn.exp(NAN))
    assert mathfn.log(0.0) == -INF
    assert mathfn.log(-0.0) == -INF
    assert math.isnan(mathfn.log(-1e-300))
    assert math.isnan(mathfn.log(-INF))
    assert mathfn.log(INF) == INF
    assert mathfn.log(1.0) == 0.0


def test_trigonometry_of_infinity_is_nan() -> None:
    for fn in (mathfn.sin, mathfn.cos, mathfn.tan):
        assert math.isnan(fn(INF))
        assert math.isnan(fn(-INF))
        assert math.isnan(fn(NAN))
    assert is_negative_zero(mathfn.sin(-0.0))
    assert is_negative_zero(mathfn.tan(-0.0))
    assert mathfn.cos(-0.0) == 1.0


def test_atan2_quadrants_and_signed_zero() -> None:
    assert mathfn.atan2(0.0, -1.0) == math.pi
    assert mathfn.atan2(-0.0, -1.0) == -math.pi
    assert is_negative_zero(mathfn.atan2(-0.0, 1.0))
    assert mathfn.atan2(1.0, 1.0) == math.pi / 4.0
    assert mathfn.atan2(INF, INF) == math.pi / 4.0
    assert mathfn.atan2(-1.0, -INF) == -math.pi
    assert math.isnan(mathfn.atan2(NAN, 1.0))


def test_hypot_corners() -> None:
    assert mathfn.hypot(3.0, 4.0) == 5.0
    assert mathfn.hypot(-5.0, 12.0) == 13.0
    assert mathfn.hypot(INF, NAN) == INF
    assert mathfn.hypot(NAN, -INF) == INF
    assert math.isnan(mathfn.hypot(NAN, 1.0))
    assert mathfn.hypot(0.0, -0.0) == 0.0
    assert mathfn.hypot(3e300, 4e300) == pytest.approx(5e300, rel=4e-16)
    assert mathfn.hypot(3e-310, 4e-310) == pytest.approx(5e-310, rel=1e-6)
    assert mathfn.hypot(1e308, 1e308) == pytest.approx(1.4142135623730951e308, rel=4e-16)
    assert mathfn.hypot(5e-324, 0.0) == 5e-324


@settings(max_examples=200, deadline=None)
@given(st.floats(-1e150, 1e150), st.floats(-1e150, 1e150))
def test_hypot_within_an_ulp_or_two(x: float, y: float) -> None:
    exact = math.hypot(x, y)  # CPython's own, correctly rounded in practice
    got = mathfn.hypot(x, y)
    assert abs(got - exact) <= 2.0 * math.ulp(exact) + 5e-324


def test_floor_ceil_return_floats_with_signed_zero() -> None:
    result = mathfn.floor(-0.5)
    assert result == -1.0 and type(result) is float
    assert type(mathfn.ceil(2.0)) is float
    assert is_negative_zero(mathfn.ceil(-0.5))
    assert is_negative_zero(mathfn.floor(-0.0))
    assert is_positive_zero(mathfn.floor(0.5))
    assert mathfn.floor(INF) == INF
    assert mathfn.ceil(-INF) == -INF
    assert math.isnan(mathfn.floor(NAN))
    assert math.isnan(mathfn.ceil(NAN))
    assert mathfn.floor(1e300) == 1e300
    assert mathfn.floor(2.0**52 + 1.0) == 2.0**52 + 1.0
    assert mathfn.floor(-(2.0**51) - 0.5) == -(2.0**51) - 1.0
    assert mathfn.ceil(4503599627370495.5) == 4503599627370496.0


def test_minimum_maximum_propagate_nan_and_order_zeros() -> None:
    assert math.isnan(mathfn.minimum(NAN, 1.0))
    assert math.isnan(mathfn.minimum(1.0, NAN))
    assert math.isnan(mathfn.maximum(NAN, 1.0))
    assert math.isnan(mathfn.maximum(-INF, NAN))
    assert is_negative_zero(mathfn.minimum(0.0, -0.0))
    assert is_negative_zero(mathfn.minimum(-0.0, 0.0))
    assert is_positive_zero(mathfn.maximum(0.0, -0.0))
    assert is_positive_zero(mathfn.maximum(-0.0, 0.0))
    assert mathfn.minimum(-INF, 3.0) == -INF
    assert mathfn.maximum(-INF, 3.0) == 3.0


def test_absolute() -> None:
    assert is_positive_zero(mathfn.absolute(-0.0))
    assert mathfn.absolute(-INF) == INF
    assert mathfn.absolute(-2.0) == 2.0
    assert math.isnan(mathfn.absolute(NAN))


def test_clamp() -> None:
    assert mathfn.clamp(2.0, -1.0, 1.0) == 1.0
    assert mathfn.clamp(-2.0, -1.0, 1.0) == -1.0
    assert mathfn.clamp(0.3, -1.0, 1.0) == 0.3
    assert mathfn.clamp(INF, -1.0, 1.0) == 1.0
    assert mathfn.clamp(0.5, 2.0, 1.0) == 1.0  # lo > hi: hi wins
    for args in [(NAN, 0.0, 1.0), (0.5, NAN, 1.0), (0.5, 0.0, NAN)]:
        assert math.isnan(mathfn.clamp(*args))


def test_ramp_definition() -> None:
    assert mathfn.ramp(0.65, 1.0, 0.3) == 0.5
    assert mathfn.ramp(1.0, 1.0, 0.3) == 0.0
    assert mathfn.ramp(0.3, 1.0, 0.3) == 1.0
    assert mathfn.ramp(0.0, 1.0, 0.3) == 1.0
    assert mathfn.ramp(2.0, 1.0, 0.3) == 0.0
    assert mathfn.ramp(1.5, 1.0, 2.0) == 0.5
    assert mathfn.ramp(-INF, 0.0, 1.0) == 0.0
    assert mathfn.ramp(INF, 0.0, 1.0) == 1.0
    assert is_positive_zero(mathfn.ramp(0.0, 0.0, 1.0))
    assert is_positive_zero(mathfn.ramp(-5.0, 0.0, 1.0))


def test_ramp_step_when_ends_coincide() -> None:
    assert mathfn.ramp(0.999, 1.0, 1.0) == 0.0
    assert mathfn.ramp(1.0, 1.0, 1.0) == 1.0
    assert mathfn.ramp(7.0, 1.0, 1.0) == 1.0
    assert mathfn.ramp(-INF, 1.0, 1.0) == 0.0
    assert math.isnan(mathfn.ramp(NAN, 1.0, 1.0))
    assert math.isnan(mathfn.ramp(NAN, 0.0, 1.0))
    assert math.isnan(mathfn.ramp(0.5, NAN, 1.0))


def test_sigmoid_definition() -> None:
    assert mathfn.sigmoid(0.0, 0.0, 2.0) == 0.0
    assert mathfn.sigmoid(2.0, 0.0, 2.0) == 1.0
    assert mathfn.sigmoid(-1.0, 0.0, 2.0) == 0.0
    assert mathfn.sigmoid(1.0, 0.0, 2.0) == pytest.approx(0.5, abs=1e-15)
    # 0.5 - 0.5 cos(pi/4) at a quarter of the way
    assert mathfn.sigmoid(0.5, 0.0, 2.0) == pytest.approx(0.5 - 0.5 * math.sqrt(0.5), abs=1e-15)
    assert mathfn.sigmoid(1.0, 1.0, 1.0) == 1.0
    assert math.isnan(mathfn.sigmoid(NAN, 0.0, 1.0))


def test_wrap_angle_definition() -> None:
    assert mathfn.wrap_angle(3.0 * math.pi) == math.pi
    assert mathfn.wrap_angle(math.pi) == math.pi
    assert mathfn.wrap_angle(-math.pi) == math.pi
    assert mathfn.wrap_angle(0.5) == 0.5
    assert mathfn.wrap_angle(-0.5) == pytest.approx(-0.5, abs=1e-15)
    assert mathfn.wrap_angle(2.0 * math.pi + 1.0) == pytest.approx(1.0, abs=1e-14)
    assert mathfn.wrap_angle(-2.0 * math.pi - 1.0) == pytest.approx(-1.0, abs=1e-14)
    for x in (INF, -INF, NAN):
        assert math.isnan(mathfn.wrap_angle(x))


@settings(max_examples=200, deadline=None)
@given(st.floats(-1e6, 1e6))
def test_wrap_angle_range_and_equivalence(x: float) -> None:
    r = mathfn.wrap_angle(x)
    assert -math.pi < r <= math.pi
    turns = (x - r) / (2.0 * math.pi)
    assert abs(turns - round(turns)) < 1e-6


ALL_FUNCTIONS = [
    (mathfn.div, 2), (mathfn.power, 2), (mathfn.sqrt, 1), (mathfn.exp, 1), (mathfn.log, 1),
    (mathfn.sin, 1), (mathfn.cos, 1), (mathfn.tan, 1), (mathfn.atan2, 2), (mathfn.hypot, 2),
    (mathfn.floor, 1), (mathfn.ceil, 1), (mathfn.minimum, 2), (mathfn.maximum, 2),
    (mathfn.absolute, 1), (mathfn.clamp, 3), (mathfn.ramp, 3), (mathfn.sigmoid, 3),
    (mathfn.wrap_angle, 1),
]


@pytest.mark.parametrize(("fn", "arity"), ALL_FUNCTIONS, ids=lambda v: getattr(v, "__name__", ""))
@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_never_raises_and_returns_float(fn, arity: int, data: st.DataObject) -> None:
    args = data.draw(st.tuples(*[st.floats(allow_nan=True, allow_infinity=True)] * arity))
    result = fn(*args)
    assert type(result) is float


def test_docstring_examples() -> None:
    import doctest

    result = doctest.testmod(mathfn)
    assert result.failed == 0 and result.attempted >= 19
