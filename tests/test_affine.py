"""Affine forms held to their contract: every runtime value inside, correlations kept.

Soundness: for expressions that read a variable more than once (where the forms differ from
intervals), boxes with hostile finite ends and points drawn inside them (the corners, zeros and
random interior points), every value the runtime computes lands in the form's range.
Precision: the correlations the forms exist for are resolved exactly, and the flow rule
proves idle behaviours that intervals alone leave to the solver.
"""

from __future__ import annotations

import itertools
import math
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.designer.activity_affine import affine_activity
from ib2c.designer.activity_ranges import local_activity
from ib2c.designer.affine import Affine, Noise, evaluate
from ib2c.designer.expressions import Symbol, parse, resolve
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.intervals import Interval
from ib2c.designer.proofs_model import Problem

_NAMES = ("a", "b", "c")
_SLOTS = {name: k for k, name in enumerate(_NAMES)}
TEXTS = (
    "a - a", "a * (1 - a)", "a * b - b * a", "(a + b) * (a - b)", "a / 3 + a * 0.1",
    "select(a > b, a - b, b - a)", "max(a, b) - min(a, b)", "clamp(a, b, c) - a",
    "abs(a) / a", "ramp(a - a, 0.5, 0.5)", "sigmoid(a, 0, 1) * b - a", "min(a, a + 1) - a",
    "select(a - a >= 0, b, c) * a", "a * a * a - a", "(a - b) * c + b * c - a * c",
    "exp(a - a) - 1", "abs(a - b) - abs(b - a)", "select(a > 1 or a <= 1, a, b) - a",
)
HUGE = 1e300
finite = st.one_of(st.sampled_from((0.0, -0.0, 1.0, -1.0, 0.5, 5e-324, 1e-300, HUGE, -HUGE)),
                   st.floats(-8, 8), st.floats(-1e6, 1e6))


def _tree(text: str):
    return resolve(parse(text), lambda n: Symbol("input", n))[0]


@st.composite
def boxes(draw) -> Interval:
    lo, hi = sorted((draw(finite), draw(finite)))
    return Interval(lo, lo if draw(st.integers(0, 4)) == 0 else hi)


def _points(box: Interval, draw: random.Random) -> list[float]:
    found = [box.lo, box.hi, 0.0, box.lo + draw.random() * (box.hi - box.lo)]
    return [p for p in dict.fromkeys(found) if box.contains(p)]


@settings(max_examples=1500, deadline=None)
@given(st.sampled_from(TEXTS), boxes(), boxes(), boxes(), st.integers(0, 2 ** 31))
def test_every_runtime_value_lands_in_the_range(text, a, b, c, seed) -> None:
    noise = Noise()
    forms = {Symbol("input", n): noise.of(box) for n, box in zip(_NAMES, (a, b, c),
                                                                  strict=True)}
    found = evaluate(_tree(text), forms.get, noise)
    if found is None:
        return  # unbounded: nothing is claimed
    box = found.range()
    run = compile_expression(_tree(text), lambda s: _SLOTS[s.key])
    draw = random.Random(seed)
    for point in itertools.product(*(_points(x, draw) for x in (a, b, c))):
        if "/" in text and point[0] == 0:
            continue  # a hazard, reported elsewhere
        value = run(list(point))
        if math.isfinite(value):
            assert box.contains(value), (text, point, value, box)


@pytest.mark.parametrize("text", ["a - a", "a * 2 - a - a", "abs(a) / a", "ramp(a - a, 1, 1)",
                                  "min(a, a + 1) - a", "exp(a - a) - 1"])
def test_correlations_cancel_exactly(text) -> None:
    noise = Noise()
    forms = {Symbol("input", n): noise.of(Interval(0.5, 1.5)) for n in _NAMES}
    found = evaluate(_tree(text), forms.get, noise).range()
    interval = Interval(found.lo, found.hi)
    assert interval.lo == interval.hi, (text, interval)


def test_a_product_keeps_its_linear_part_and_bounds_the_rest() -> None:
    noise = Noise()
    x, y = noise.of(Interval(1.0, 3.0)), noise.of(Interval(-1.0, 1.0))
    product = (x * y).range()
    # x·y over [1, 3] × [−1, 1] is [−3, 3]: 2·y ± 1·1 encloses it, within an ulp or two.
    assert product.lo <= -3.0 and product.hi >= 3.0
    assert product.lo > -3.0001 and product.hi < 3.0001
    assert (x * Affine(0.0)).range() == Interval.point(0.0)


def test_unbounded_inputs_have_no_form() -> None:
    assert Noise().of(Interval(0.0, math.inf)) is None
    noise = Noise()
    assert evaluate(_tree("a - a"), {Symbol("input", "a"): None}.get, noise) is None
    # A bounded function of an unbounded input is still bounded.
    found = evaluate(_tree("sigmoid(a, 0, 1)"), {Symbol("input", "a"): None}.get, noise)
    assert found is not None and found.range() == Interval(0.0, 1.0)
    assert Noise().of(Interval(-1.0, 3.0)).range() == Interval(-1.0, 3.0)


def _problem(rating: str, activity: str, bounds: tuple[float, float]) -> Problem:
    names = {"x": Symbol("input", "v0"), "rating": Symbol("rating", "rating"),
             "iota": Symbol("iota", "iota")}
    return Problem(variables=(("input", bounds),), iota=(0.0, 1.0), sources=None,
                   rating=resolve(parse(rating), names.get)[0],
                   activity=resolve(parse(activity), names.get)[0])


def test_an_activity_the_intervals_leave_open_is_proved_idle() -> None:
    # The rating is 1 wherever x lies: min(x / x, 1) = 1, so iota * (1 - rating) is 0.
    problem = _problem("min(abs(x) / x, 1)", "iota * (1 - rating)", (0.5, 1.5))
    assert local_activity(problem).hi > 0
    assert affine_activity(problem).hi <= 0
    # An activity that is not idle keeps a positive upper end.
    awake = _problem("min(abs(x) / 2, 1)", "iota * (1 - rating)", (0.5, 1.5))
    assert affine_activity(awake).hi > 0


def test_the_runtimes_own_rounding_lies_in_the_range() -> None:
    """0 over the reals, 5e-324 in doubles: the runtime's rounding of `a - b` at a = 5e-324."""
    noise = Noise()
    boxes = (Interval(0.0, 5e-324), Interval(0.0, 1.0), Interval(-1.0, -1.0))
    forms = {Symbol("input", n): noise.of(box) for n, box in zip(_NAMES, boxes, strict=True)}
    text = "(a - b) * c + b * c - a * c"
    found = evaluate(_tree(text), forms.get, noise).range()
    value = compile_expression(_tree(text), lambda s: _SLOTS[s.key])([5e-324, 1.0, -1.0])
    assert value == 5e-324 and found.contains(value), found


def test_exact_runtime_steps_stay_exact() -> None:
    """Doubling, Sterbenz differences and x − x add no rounding: `2a − a − a` stays 0."""
    noise = Noise()
    forms = {Symbol("input", "a"): noise.of(Interval(0.5, 1.5))}
    assert evaluate(_tree("a * 2 - a - a"), forms.get, noise).range() == Interval(0.0, 0.0)
    widened = evaluate(_tree("a * 3 - a - a - a"), forms.get, noise).range()
    assert widened.lo < 0 < widened.hi  # 3a rounds: the difference is not exact
