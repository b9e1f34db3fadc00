"""Run-time ranges of meta expressions: which guards generated code may leave out."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.expressions import Symbol, parse, resolve, typecheck
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.runtime_ranges import UNIT, guard_kind, runtime_range

META = ("iota", "rating", "activity")
SYMBOLS = {name: Symbol("input", name) for name in (*META, "x", "y")}
SLOTS = {symbol: k for k, symbol in enumerate(SYMBOLS.values())}


def ranges(symbol: Symbol):
    return UNIT if symbol.key in META else None


def typed(text: str):
    tree, errors = resolve(parse(text), SYMBOLS.get, known_names=sorted(SYMBOLS))
    assert not errors
    return tree


@pytest.mark.parametrize(("text", "guard"), [
    ("iota * rating", ""),
    ("iota * rating * rating", ""),
    ("select(rating > 0.5, iota, iota * rating)", ""),
    ("iota * min(1, 2 * rating)", ""),
    ("activity * 0.5", ""),
    ("1 - rating", ""),
    ("rating / 2", ""),
    ("max(rating, 0.3 * iota)", ""),
    ("0.5", ""),
    ("ramp(x, 0, 1)", "nan"),
    ("iota * rating * ramp(x, 0.05, 0.3)", "nan"),
    ("max(ramp(x, 0.72, -0.91), 0.5 * ramp(y, -0.91, 0.72))", "nan"),
    ("0.5 * rating + 0.6 * iota", "range"),
    ("rating + iota", "range"),
    ("rating / x", "range"),
    ("x", "range"),
    ("iota * x", "range"),
    ("2 * rating", "range"),
    ("sqrt(rating)", "range"),  # not reasoned about: keeps its guard
    ("1.5", "range"),
])
def test_guard_kinds(text: str, guard: str) -> None:
    assert guard_kind(typed(text), ranges) == guard


_LEAF = st.sampled_from(["iota", "rating", "activity", "x", "y", "0", "1", "0.5", "2", "-1.5",
                         "0.3"])


def _combine(children):
    binary = st.tuples(children, st.sampled_from(["+", "-", "*", "/"]), children).map(
        lambda t: f"({t[0]} {t[1]} {t[2]})")
    call = st.one_of(
        st.tuples(st.sampled_from(["min", "max"]), children, children).map(
            lambda t: f"{t[0]}({t[1]}, {t[2]})"),
        st.tuples(st.sampled_from(["clamp", "ramp", "sigmoid"]), children, children,
                  children).map(lambda t: f"{t[0]}({t[1]}, {t[2]}, {t[3]})"),
        children.map(lambda c: f"abs({c})"),
        children.map(lambda c: f"-{c}"),
        st.tuples(children, children, children).map(
            lambda t: f"select({t[0]} > {t[1]}, {t[1]}, {t[2]})"))
    return st.one_of(binary, call)


EXPRESSIONS = st.recursive(_LEAF, _combine, max_leaves=8)
SENSOR = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                   st.sampled_from([0.0, -0.0, 1.0, math.nan, math.inf, 1e308]))
META_VALUE = st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, -0.0, 1.0, 5e-324]))


@settings(max_examples=400, deadline=None)
@given(EXPRESSIONS, st.lists(META_VALUE, min_size=3, max_size=3),
       st.lists(SENSOR, min_size=2, max_size=2))
def test_ranges_hold_for_any_inputs(text: str, meta: list[float], sensors: list[float]) -> None:
    tree = typed(text)
    kind, errors = typecheck(tree)
    assert not errors
    found = runtime_range(tree, ranges)
    value = compile_expression(tree, SLOTS.__getitem__)(meta + sensors)
    if math.isnan(value):
        assert found.nan, (text, meta, sensors)
    else:
        assert found.lo <= value <= found.hi, (text, meta, sensors, value, found)
