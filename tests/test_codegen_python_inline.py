"""The inlined Python of generated controllers against the interpreter, bit for bit.

`ib2c.codegen.python_expr` writes `min`, `max`, `clamp`, `ramp`, `sigmoid`, `abs`,
`wrap_angle` and `/` as conditional expressions and folds literal-only expressions;
`ib2c.codegen.python_fusion` unrolls the three fusion modes. Random trees and channel sets,
drawn to hit ties, signed zeros, NaN, infinities and zero divisors often, must give exactly
what the interpreter's expression compiler and `ib2c.library.fusion` give.
"""

from __future__ import annotations

import functools
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ib2c.codegen.python_expr import ALIASES, LIBM, PythonExpressions
from ib2c.codegen.python_fusion import fusion_lines
from ib2c.designer.expressions import (
    FUNCTIONS,
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Number,
    Symbol,
    Unary,
)
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.library import fusion, mathfn
from tests.test_codegen_support import same_bits

NAMES = ("x", "y", "z", "c")  # c is known at generation time (a constant reference)
SYMBOLS = {name: Symbol("input", name) for name in NAMES}
SLOT = {name: k for k, name in enumerate(NAMES)}
SPECIAL = [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 0.3, math.nan, math.inf, -math.inf, 1e308, 5e-324,
           math.pi, -math.pi, 3.1415926535897936, -3.1415926535897927,
           709.0, 709.7, 709.79, 710.0, -745.2]  # where math.exp starts to overflow
values = st.sampled_from(SPECIAL) | st.floats(allow_nan=True, allow_infinity=True)
literals = st.sampled_from([0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 0.3, 1e308]).map(Number)
INLINED = ("min", "max", "clamp", "ramp", "sigmoid", "abs", "wrap_angle")
OTHERS = sorted(name for name in FUNCTIONS if name not in INLINED + ("select",))


def _call(name: str, args: list[Expr]) -> Call:
    return Call(name, tuple(args))


@functools.cache
def reals(depth: int) -> st.SearchStrategy[Expr]:
    """Real expressions weighted toward the inlined functions."""
    leaves = literals | st.sampled_from(NAMES).map(lambda n: Name(n, SYMBOLS[n]))
    if depth <= 1:
        return leaves
    sub = reals(depth - 1)

    def calls(name: str) -> st.SearchStrategy[Expr]:
        spec = FUNCTIONS[name]
        count = len(spec.parameters)
        sizes = st.integers(count, count + 2) if spec.variadic else st.just(count)
        return sizes.flatmap(lambda n: st.lists(sub, min_size=n, max_size=n)).map(
            lambda args: _call(name, args))

    conditions = st.builds(Compare, st.sampled_from(["<", "<=", ">", ">=", "==", "!="]),
                           sub, sub)
    conditions = conditions | st.builds(Logic, st.sampled_from(["and", "or"]), conditions,
                                        conditions) | st.builds(Unary, st.just("not"),
                                                                conditions)
    return st.one_of(
        leaves,
        st.builds(Unary, st.sampled_from(["-", "+"]), sub),
        st.builds(Binary, st.sampled_from(["+", "-", "*", "/", "**"]), sub, sub),
        st.sampled_from(INLINED).flatmap(calls),
        st.sampled_from(INLINED).flatmap(calls),
        st.sampled_from(OTHERS).flatmap(calls),
        st.tuples(conditions, sub, sub).map(lambda args: Call("select", args)),
    )


def _namespace() -> dict:
    return ({f"_{name}": getattr(mathfn, name) for name in ALIASES}
            | {f"_libm_{name}": getattr(math, name) for name in LIBM})


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(reals(5), st.lists(values, min_size=4, max_size=4))
def test_inlined_expressions_match_the_interpreter(tree: Expr, numbers: list[float]) -> None:
    """z is a param: what reads only z and literals is hoisted, and evaluated first."""
    expected = compile_expression(tree, lambda symbol: SLOT[symbol.key])(numbers)
    constant = numbers[SLOT["c"]]
    hoisted: dict[str, str] = {}
    renderer = PythonExpressions(
        lambda symbol: symbol.key,
        lambda symbol: constant if symbol.key == "c" and math.isfinite(constant) else None,
        lambda symbol: symbol.key == "z",
        lambda code: hoisted.setdefault(code, f"_h{len(hoisted)}"))
    code = renderer.render(tree)
    namespace = _namespace() | dict(zip(NAMES, numbers, strict=True))
    for invariant, name in hoisted.items():
        namespace[name] = eval(invariant, namespace)  # noqa: S307 - the renderer's own output
    got = eval(code, namespace)  # noqa: S307 - the renderer's own output
    assert type(got) is float, code
    assert same_bits(expected, got), (code, hoisted, numbers, expected, got)


def test_values_of_params_only_are_hoisted() -> None:
    z = Name("z", SYMBOLS["z"])
    hoisted: dict[str, str] = {}
    renderer = PythonExpressions(lambda symbol: symbol.key, lambda symbol: None,
                                 lambda symbol: symbol.key == "z",
                                 lambda code: hoisted.setdefault(code, f"_h{len(hoisted)}"))
    code = renderer.render(Binary("+", Name("x", SYMBOLS["x"]),
                                  _call("exp", [Binary("*", Number(2.0), z)])))
    assert code == "(x + _h0)" and list(hoisted) == ["(_libm_exp(_t0) if (_t0 := (2.0 * z)) "
                                                     "< 709.0 else _exp(_t0))"]
    ramp = renderer.render(_call("ramp", [Name("x", SYMBOLS["x"]), z, Number(3.0)]))
    assert "_h1" in ramp and hoisted["(3.0 - z)"] == "_h1"  # the width, once


def test_literal_expressions_are_folded_and_ones_dropped() -> None:
    renderer = PythonExpressions(lambda symbol: symbol.key, lambda symbol: None)
    folded = renderer.render(_call("ramp", [Number(0.5), Number(0.0), Number(2.0)]))
    assert folded == "0.25"
    product = renderer.render(Binary("*", Number(1.0), Name("x", SYMBOLS["x"])))
    assert product == "x"
    assert "_minimum" in renderer.render(_call("min", [Name("x", SYMBOLS["x"]), Number(1.0)]))


activities = st.sampled_from([0.0, -0.0, 0.25, 0.5, 1.0]) | st.floats(0.0, 1.0)
anything = st.sampled_from([0.0, -0.0, 1.0, 0.5, math.nan, math.inf]) | st.floats()


@settings(max_examples=400, deadline=None)
@given(st.sampled_from(sorted(fusion.FUSION_MODES)), st.integers(1, 5), st.integers(1, 3),
       st.data())
def test_unrolled_fusion_matches_the_library(mode: str, p: int, n: int, data) -> None:
    acts = data.draw(st.lists(activities, min_size=p, max_size=p))
    rates = data.draw(st.lists(activities, min_size=p, max_size=p))
    flat = data.draw(st.lists(anything, min_size=p * n, max_size=p * n))
    iota = data.draw(activities)
    expected = [0.0] * (2 + n)
    fusion.FUSION_MODES[mode](acts, rates, flat, n, iota, expected)
    names = {"i": iota} | {f"a{c}": v for c, v in enumerate(acts)}
    names |= {f"r{c}": v for c, v in enumerate(rates)}
    names |= {f"v{c}_{j}": flat[c * n + j] for c in range(p) for j in range(n)}
    lines = fusion_lines(mode, "i", [f"a{c}" for c in range(p)], [f"r{c}" for c in range(p)],
                         [[f"v{c}_{j}" for j in range(n)] for c in range(p)],
                         [f"u{j}" for j in range(n)])
    exec("\n".join(lines), names)  # noqa: S102 - the generator's own output
    got = [names["_fa"], names["_fr"]] + [names[f"u{j}"] for j in range(n)]
    assert all(same_bits(a, b) for a, b in zip(expected, got, strict=True)), (lines, got)


def test_math_calls_answer_as_mathfn_at_their_edges() -> None:
    """Each function of `math` called directly, at every value where it could raise."""
    x = Name("x", SYMBOLS["x"])
    renderer = PythonExpressions(lambda symbol: symbol.key, lambda symbol: None)
    edges = SPECIAL + [-1e-310, 709.782712893384, 709.7827128933841, math.nextafter(0.0, -1.0)]
    for name in LIBM:
        args = [x, Name("y", SYMBOLS["y"])] if name == "atan2" else [x]
        code = renderer.render(_call(name, args))
        assert "_libm_" in code, code
        for value in edges:
            namespace = _namespace() | {"x": value, "y": -value}
            expected = getattr(mathfn, name)(*([value, -value] if name == "atan2" else [value]))
            got = eval(code, namespace)  # noqa: S307 - the renderer's own output
            assert same_bits(expected, got), (name, value, expected, got)
