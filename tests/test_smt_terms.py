"""The C-API term makers make the very terms z3's Python operators make (smt_terms.py)."""

from __future__ import annotations

import itertools
import operator

import z3

from ib2c.designer import smt_terms
from ib2c.designer.smt import number


def _operands() -> list[z3.ArithRef]:
    x, y = z3.Reals("x y")
    # a variable, a compound term, two numerals (RatNumRef, a subclass Python asks first in a
    # comparison) and a negated numeral (an application, not a numeral)
    return [x, x * y + 1, number(0.5), z3.RealVal(2), -number(3.0)]


def test_arithmetic_is_the_operators_term():
    pairs = [(smt_terms.add, operator.add), (smt_terms.subtract, operator.sub),
             (smt_terms.multiply, operator.mul), (smt_terms.divide, operator.truediv)]
    for (made, python), (a, b) in itertools.product(pairs, itertools.product(_operands(),
                                                                            repeat=2)):
        assert made(a, b).eq(python(a, b)), (made.__name__, a, b)
    for a in _operands():
        assert smt_terms.negative(a).eq(-a)


def test_comparisons_follow_pythons_dispatch():
    pairs = [(smt_terms.less, operator.lt), (smt_terms.less_equal, operator.le),
             (smt_terms.greater, operator.gt), (smt_terms.greater_equal, operator.ge),
             (smt_terms.equal, operator.eq), (smt_terms.unequal, operator.ne)]
    swapped = 0
    for (made, python), (a, b) in itertools.product(pairs, itertools.product(_operands(),
                                                                            repeat=2)):
        expected = python(a, b)
        assert made(a, b).eq(expected), (made.__name__, a, b, expected)
        swapped += expected.arg(0).eq(b) and not a.eq(b)
    assert swapped > 0  # some pairs do come out reflected


def test_a_literal_is_never_asked_first():
    pairs = [(smt_terms.less, operator.lt), (smt_terms.less_equal, operator.le),
             (smt_terms.greater, operator.gt), (smt_terms.greater_equal, operator.ge),
             (smt_terms.equal, operator.eq)]
    for (made, python), a, value in itertools.product(pairs, _operands(), (0, 1)):
        assert made(a, number(float(value)), literal=True).eq(python(a, value)), (a, value)


def test_conditions_and_branches():
    x, y = z3.Reals("x y")
    p, q = x > y, y >= 0
    r = x == 1
    assert smt_terms.conjunction(p, q).eq(z3.And(p, q))
    assert smt_terms.conjunction(p, q, r).eq(z3.And(p, q, r))
    assert smt_terms.implies(p, q).eq(z3.Implies(p, q))
    assert smt_terms.negation(p).eq(z3.Not(p))
    f = z3.Function("f", z3.RealSort(), z3.RealSort(), z3.RealSort())
    for a, b in itertools.product(_operands(), repeat=2):
        assert smt_terms.applied(f, a, b).eq(f(a, b))
    for a, b in itertools.product(_operands(), repeat=2):
        assert smt_terms.if_then_else(p, a, b).eq(z3.If(p, a, b))
