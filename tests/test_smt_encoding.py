"""The z3 encoding of expressions means what the runtime computes.

Exact operators are checked by pinning the variables to points and asking whether the term can
differ from the runtime's value there; approximated functions by asking whether their facts admit
the runtime's value (soundness) and whether they prove what the real function satisfies
everywhere (the facts the proofs rely on). Hazard sites are checked against the runtime: a
point meets a hazard exactly when the runtime's value there is NaN or infinite.
"""

from __future__ import annotations

import decimal
import itertools
import math
from fractions import Fraction

import pytest
import z3

from ib2c.designer import smt
from ib2c.designer.expressions import Name, Number, Symbol, parse, resolve
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.intervals import Interval
from ib2c.designer.proofs_model import substitute
from ib2c.library.fusion import meta_value

NAMES = ("x", "y", "z")
GRID = (-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0)
TOLERANCE = 1e-9


# The proofs substitute a parameter's value for its name: the only way to a negative literal.
PARAMETERS = {"minus_one": -1.0, "minus_two": -2.0, "minus_sixteen": -16.0,
              "minus_seventeen": -17.0}


def _tree(text: str):
    tree, _ = resolve(parse(text), lambda n: Symbol("input", n))
    return substitute(tree, lambda s: Number(PARAMETERS[s.key]) if s.key in PARAMETERS
                      else Name(s.key, s))


def _runtime(text: str, point: dict[str, float]) -> float:
    slots = {name: k for k, name in enumerate(NAMES)}
    evaluate = compile_expression(_tree(text), lambda symbol: slots[symbol.key])
    return float(evaluate([point.get(name, 0.0) for name in NAMES]))


def _encode(text: str, point: dict[str, float] | None = None, enclosed: bool = False):
    """(term, encoder, variables): variables pinned to `point` (free where it has none)."""
    point = point or {}
    variables = {name: smt.number(point[name]) if name in point else z3.Real(name)
                 for name in NAMES}
    bounds = (lambda s: Interval.point(point[s.key])) if enclosed else (lambda s: None)
    encoder = smt.Encoder(lambda s: variables[s.key], bounds)
    return encoder.real(_tree(text)), encoder, variables


def _facts(encoder: smt.Encoder) -> list[z3.BoolRef]:
    return [*encoder.side, *encoder.domain, *encoder.monotonicity()]


def _satisfiable(*facts: z3.BoolRef) -> bool:
    solver = z3.Solver()
    solver.set("timeout", 5000)
    solver.add(*facts)
    verdict = solver.check()
    assert verdict != z3.unknown
    return verdict == z3.sat


def _near(term: z3.ArithRef, value: float) -> z3.BoolRef:
    margin = TOLERANCE * (1 + abs(value))
    return z3.And(term >= smt.number(value - margin), term <= smt.number(value + margin))


def _proved(text: str, claim, *assumptions) -> bool:
    """Whether the facts about `text` (free variables) prove `claim(term, variables)`."""
    term, encoder, variables = _encode(text)
    given = [a(variables) for a in assumptions]
    return not _satisfiable(*_facts(encoder), *given, z3.Not(claim(term, variables)))


EXACT = [
    "x + y", "x - y", "x * y", "x / (y + 3)", "-x", "+x - y",
    "select(x < y, 1, 0)", "select(x <= y, 1, 0)", "select(x > y, 1, 0)",
    "select(x >= y, 1, 0)", "select(x == y, 1, 0)", "select(x != y, 1, 0)",
    "select(x > 0 and y > 0, 1, 0)", "select(x > 0 or y > 0, 1, 0)", "select(not x > y, 1, 0)",
    "select(x > y, x, y / 2)", "min(x, y)", "min(y, x, 0.25)", "max(x, y)", "max(y, x, 0.25)",
    "abs(x)", "clamp(x, y, 1)", "clamp(x, -1, y)", "ramp(x, y, 1)", "ramp(x, 1, y)",
    "floor(x)", "ceil(x)", "floor(x * 0.75)", "ceil(x * 0.75)",
    "x ** 2", "x ** 3", "x ** 0", "x ** minus_two", "(x + 0.25) ** 16", "x ** 0.5", "sqrt(x)",
    # Hazards only where the branch is evaluated.
    "select(x > 0, 1 / x, 0)", "select(x > 0, 0, 1 / x)",
    "select(x != 0 and 1 / x > 1, 1, 0)", "select(x == 0 or 1 / x > 1, 1, 0)",
    "x / y",
]


@pytest.mark.parametrize("text", EXACT)
def test_exact_operators_have_the_runtime_value_at_every_point(text: str) -> None:
    for x, y in itertools.product(GRID, GRID):
        point = {"x": x, "y": y}
        value = _runtime(text, point)
        term, encoder, _ = _encode(text, point)
        possible = _satisfiable(*_facts(encoder))
        assert possible == math.isfinite(value), (text, point, value)
        if possible:
            assert not _satisfiable(*_facts(encoder), z3.Not(_near(term, value))), \
                (text, point, value)


APPROXIMATED = {
    "sqrt(x)": [0.0, 0.25, 2.0, 4.0], "x ** 0.5": [0.0, 4.0],
    "exp(x)": [-2.0, -1.0, 0.0, 1.0, 3.0], "log(x)": [0.25, 1.0, 2.0, 10.0],
    "sin(x)": [-3.0, -1.0, 0.0, 1.0, 3.0], "cos(x)": [-3.0, 0.0, 1.0, 3.0],
    "tan(x)": [-1.0, 0.0, 1.0], "atan2(x, y)": [-2.0, 0.0, 1.0],
    "hypot(x, y)": [-3.0, 0.0, 4.0], "sigmoid(x, y, 1)": [-1.0, 0.0, 0.5, 1.0, 2.0],
    "sigmoid(x, 1, y)": [-1.0, 0.5, 1.0], "wrap_angle(x)": [-7.0, -3.0, 0.0, 1.0, 3.0, 7.0],
    "x ** y": [-2.0, 0.0, 0.3, 1.0, 2.0], "(x ** y) ** z": [0.0, 1.0, 2.0],
    "x ** 17": [-1.0, 0.0, 1.0],
}


@pytest.mark.parametrize("text", sorted(APPROXIMATED))
@pytest.mark.parametrize("enclosed", [False, True], ids=["free", "enclosed"])
def test_approximated_facts_admit_the_runtime_value(text: str, enclosed: bool) -> None:
    grid = APPROXIMATED[text]
    for x, y in itertools.product(grid, [-1.0, 0.0, 1.0, 3.0] if "y" in text else [0.0]):
        point = {"x": x, "y": y, "z": 2.0}
        value = _runtime(text, point)
        term, encoder, _ = _encode(text, point, enclosed)
        if not math.isfinite(value):
            assert not _satisfiable(*_facts(encoder)), (text, point)
            continue
        # An exact value must be admitted exactly: a strict fact at such a point is unsound.
        target = term == smt.number(value) if Fraction(value).denominator <= 4 \
            and not enclosed else _near(term, value)
        assert _satisfiable(*_facts(encoder), target), (text, point, value)


def test_a_power_with_a_literal_exponent_past_sixteen_is_approximated() -> None:
    assert "**" not in _encode("x ** 16")[1].approximated
    assert "**" not in _encode("x ** minus_sixteen")[1].approximated
    assert "**" in _encode("x ** 17")[1].approximated
    assert "**" in _encode("x ** minus_seventeen")[1].approximated
    assert "**" in _encode("x ** 1.5")[1].approximated


# What the real functions satisfy everywhere, which the proofs need the facts to say.
TRUTHS = [
    ("exp(x)", lambda t, v: t > 0),
    ("exp(x)", lambda t, v: t >= 1 + v["x"]),
    ("log(x)", lambda t, v: t <= v["x"] - 1, lambda v: v["x"] > 0),
    ("log(x)", lambda t, v: t == 0, lambda v: v["x"] == 1),
    ("log(x)", lambda t, v: t >= -1, lambda v: v["x"] >= 0.5),
    ("sin(x)", lambda t, v: z3.And(t >= -1, t <= 1)),
    ("sin(x)", lambda t, v: t <= v["x"], lambda v: v["x"] >= 0),
    ("sin(x)", lambda t, v: t >= v["x"], lambda v: v["x"] <= 0),
    ("sin(x)", lambda t, v: t == 0, lambda v: v["x"] == 0),
    ("cos(x)", lambda t, v: z3.And(t >= -1, t <= 1)),
    ("cos(x)", lambda t, v: t >= 0.49, lambda v: v["x"] >= -1, lambda v: v["x"] <= 1),
    ("tan(x)", lambda t, v: t == 0, lambda v: v["x"] == 0),
    ("atan2(x, y)", lambda t, v: z3.And(t >= -3.1416, t <= 3.1416)),
    ("wrap_angle(x)", lambda t, v: z3.And(t >= -3.1416, t <= 3.1416)),
    ("wrap_angle(x)", lambda t, v: t == v["x"], lambda v: v["x"] >= -3.14,
     lambda v: v["x"] <= 3.14),
    ("hypot(x, y)", lambda t, v: t >= 0),
    ("hypot(x, y)", lambda t, v: t == 5, lambda v: v["x"] == 3, lambda v: v["y"] == -4),
    ("sqrt(x)", lambda t, v: t == 3, lambda v: v["x"] == 9),
    ("sqrt(x)", lambda t, v: t == 0, lambda v: v["x"] == 0),
    ("sigmoid(x, 0, 1)", lambda t, v: z3.And(t >= 0, t <= 1)),
    ("sigmoid(x, 0, 1)", lambda t, v: t == 0, lambda v: v["x"] <= 0),
    ("sigmoid(x, 0, 1)", lambda t, v: t == 1, lambda v: v["x"] >= 1),
    ("x ** y", lambda t, v: t > 0, lambda v: v["x"] > 0),
    ("x ** y", lambda t, v: t == 1, lambda v: v["y"] == 0),
    ("x ** y", lambda t, v: t == v["x"], lambda v: v["y"] == 1),
    # A function's facts come on top of those of what was encoded before it.
    ("exp(z) + sigmoid(x, 0, 1)", lambda t, v: t > 0),
    ("exp(z) + log(x)", lambda t, v: t > 0, lambda v: v["x"] == 1),
    ("exp(z) + sin(x)", lambda t, v: t > -1),
    ("exp(z) + atan2(x, y)", lambda t, v: t > -3.1416),
    ("exp(z) + hypot(x, y)", lambda t, v: t > 0),
    # Monotone functions keep the order of their arguments, whatever comes between.
    ("sin(z) + exp(x) - exp(y)", lambda t, v: t <= 1, lambda v: v["x"] <= v["y"]),
    ("sin(z) + exp(y) - exp(x)", lambda t, v: t <= 1, lambda v: v["x"] >= v["y"]),
    ("sqrt(x) - sqrt(y) + log(z) - log(z)", lambda t, v: t <= 0, lambda v: v["x"] <= v["y"],
     lambda v: v["x"] >= 0, lambda v: v["z"] > 0),
    ("sigmoid(x, 0, 2) - sigmoid(y, 0, 2)", lambda t, v: t >= 0, lambda v: v["x"] >= v["y"]),
    # Every two applications are ordered, not only neighbours (here the first and the third).
    ("exp(x) + 0 * exp(y) - exp(z) + 0 * exp(y + 1)", lambda t, v: t <= 0,
     lambda v: v["x"] <= v["z"]),
    # wrap_angle's range (−π, π] is closed above: the identity holds up to the encoder's
    # rational just below π, inclusive.
    ("wrap_angle(x)", lambda t, v: t == v["x"], lambda v: v["x"] == smt._symbols().pi_down),
]


@pytest.mark.parametrize("truth", TRUTHS, ids=[f"{k}:{t[0]}" for k, t in enumerate(TRUTHS)])
def test_the_facts_prove_what_the_function_satisfies(truth) -> None:
    text, claim, *assumptions = truth
    assert _proved(text, claim, *assumptions)


@pytest.mark.parametrize(("text", "values"), [
    ("sin(x)", (-1, 1)), ("cos(x)", (-1, 1)), ("atan2(x, y)", (-3.14159, 3.14159)),
    ("wrap_angle(x)", (-3.14159, 3.14159)), ("sigmoid(x, y, z)", (0, 1)),
])
def test_the_facts_admit_the_ends_of_a_functions_range(text: str, values) -> None:
    # The real function reaches these (or comes within 3e-6 of ±π): no fact may exclude them.
    term, encoder, _ = _encode(text)
    for value in values:
        assert _satisfiable(*_facts(encoder), term == value), (text, value)


def test_facts_of_a_monotone_function_admit_equal_arguments_and_no_other_function_is_ordered(
        ) -> None:
    # exp(x) − exp(y) at x = y is 0; sin is not monotone: sin(1) > sin(3) although 1 < 3.
    term, encoder, variables = _encode("exp(x) - exp(y) + sin(z) - sin(y)")
    assert _satisfiable(*_facts(encoder), variables["x"] == 0.5, variables["y"] == 0.5,
                        term == 0)
    assert _satisfiable(*_facts(encoder), variables["z"] == 1, variables["y"] == 3,
                        variables["x"] == 3, _near(term, math.sin(1) - math.sin(3)))


@pytest.mark.parametrize(("text", "kind"), [
    ("x / y", "division by zero"), ("x ** minus_one", "division by zero"),
    ("sqrt(x)", "square root of a negative"), ("x ** 0.5", "square root of a negative"),
    ("log(x)", "logarithm of a non-positive number"), ("x ** y", "power without a real value"),
])
def test_a_hazard_occurs_where_the_runtime_value_is_not_finite(text: str, kind: str) -> None:
    for x, y in itertools.product([-8.0, -1.0, 0.0, 0.5, 2.0], [-1.0, 0.0, 1 / 3, 0.5, 3.0]):
        point = {"x": x, "y": y}
        _, encoder, _ = _encode(text, point)
        assert [h.kind for h in encoder.hazards] == [kind]
        met = _satisfiable(encoder.hazards[0].condition)
        assert met == (not math.isfinite(_runtime(text, point))), (text, point)


def test_only_real_expressions_are_terms_and_only_conditions_are_conditions() -> None:
    encoder = smt.Encoder(lambda s: z3.Real(s.key))
    with pytest.raises(TypeError):
        encoder.real(_tree("x > 1"))
    for text in ("x + 1", "x", "abs(x)"):
        with pytest.raises(TypeError):
            encoder.boolean(_tree(text))


def test_within_states_the_exact_ends_and_nothing_for_an_infinite_one() -> None:
    x = z3.Real("x")
    assert smt.within(x, -math.inf, math.inf) == []
    assert len(smt.within(x, -math.inf, 0.1)) == len(smt.within(x, 0.1, math.inf)) == 1
    facts = smt.within(x, -0.1, 0.3)
    low, high = Fraction(-0.1), Fraction(0.3)  # the doubles, not the decimals
    for value, inside in [(low, True), (high, True), (low - Fraction(1, 10**30), False),
                          (high + Fraction(1, 10**30), False), (Fraction(3, 10), False)]:
        pinned = x == z3.Q(value.numerator, value.denominator)
        assert _satisfiable(*facts, pinned) == inside, value


@pytest.mark.parametrize("raw", [-0.5, 0.0, 0.25, 1.0, 1.5])
def test_meta_is_the_runtime_meta_value(raw: float) -> None:
    assert z3.simplify(smt.meta(smt.number(raw))) == smt.number(meta_value(raw))


@pytest.mark.parametrize(("x", "lo", "hi"), list(itertools.product(
    [-1.0, 0.0, 0.5, 2.0], [0.0, 0.5], [0.5, 1.0])))
def test_clamp_and_ramp_are_the_runtime_functions(x: float, lo: float, hi: float) -> None:
    from ib2c.library import mathfn

    terms = [smt.number(v) for v in (x, lo, hi)]
    assert z3.simplify(smt.clamp(*terms)) == smt.number(mathfn.clamp(x, lo, hi))
    assert z3.simplify(smt.ramp(*terms)) == smt.number(mathfn.ramp(x, lo, hi))
    assert z3.simplify(smt.ramp(terms[0], terms[2], terms[1])) == \
        smt.number(mathfn.ramp(x, hi, lo))


def test_value_of_reads_rationals_and_algebraic_numbers() -> None:
    x, y = z3.Reals("x y")
    solver = z3.Solver()
    solver.add(x * x == 2, x > 0, y * 3 == -2)
    assert solver.check() == z3.sat
    assert smt.value_of(solver.model(), y) == -2 / 3
    assert abs(smt.value_of(solver.model(), x) - math.sqrt(2)) <= 1e-15
    assert smt.value_of(solver.model(), x * 0 + 7) == 7.0
    # A variable the model leaves free has a value all the same.
    assert smt.value_of(solver.model(), z3.Real("free") + 1) == 1.0


def test_value_of_is_the_nearest_double_of_a_small_algebraic_number() -> None:
    x = z3.Real("x")
    solver = z3.Solver()
    solver.add(x * x == z3.Q(2, 10**42), x > 0)
    assert solver.check() == z3.sat
    with decimal.localcontext() as context:
        context.prec = 60
        root = decimal.Decimal(2).sqrt().scaleb(-21)
    assert smt.value_of(solver.model(), x) == float(root)


def test_the_enclosure_over_the_bounds_bounds_what_the_facts_leave_free() -> None:
    # tan has no range fact, exp no upper one, log a lower one of −3 here: only the interval
    # image bounds them as tightly.
    for text, function in [("tan(x)", math.tan), ("exp(x)", math.exp), ("log(x)", math.log)]:
        variable = z3.Real("x")
        encoder = smt.Encoder(lambda s, v=variable: v, lambda s: Interval(0.25, 0.5))
        term = encoder.real(_tree(text))
        facts = [*_facts(encoder), variable >= 0.25, variable <= 0.5]
        low, high = function(0.25) - 1e-9, function(0.5) + 1e-9
        assert not _satisfiable(*facts, term < low), text
        assert not _satisfiable(*facts, term > high), text


def test_own_default_context_is_the_default_inside_and_restores_the_outer_one() -> None:
    outside = z3.Real("outside")
    before = z3.main_ctx()
    with smt.own_default_context() as context:
        assert z3.main_ctx() is context and context is not before
        term, encoder, _ = _encode("exp(x) + sqrt(y)")
        assert term.ctx is context
        assert not _satisfiable(*_facts(encoder), term < 0)
    assert z3.main_ctx() is before
    assert id(context) not in smt._SYMBOLS
    term, encoder, _ = _encode("exp(x)")
    assert _satisfiable(*_facts(encoder), outside > 1, term > outside)
