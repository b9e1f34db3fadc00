"""Property tests of the expression language on random text and random trees."""

from __future__ import annotations

import functools
import math
import random
import struct

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ib2c.designer.expressions import (
    FUNCTIONS,
    Binary,
    Call,
    Compare,
    Expr,
    ExpressionError,
    Logic,
    Name,
    Number,
    Symbol,
    Type,
    Unary,
    parse,
    resolve,
    to_cpp,
    to_python,
    to_source,
    typecheck,
)
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.library import mathfn
from tests.cpp_support import compile_cpp, have_compiler, run_numbers

NAMES = ("x", "y", "z")
SLOT = {name: index for index, name in enumerate(NAMES)}
SYMBOLS = {name: Symbol("input", name) for name in NAMES}

TOKENS = [
    "x", "y", "1", "0.5", ".5", "1e-3", "pi", "(", ")", ",", "+", "-", "*", "/", "**", "<",
    "<=", ">", "==", "!=", "and", "or", "not", "min", "max", "select", "clamp", "sqrt", "abs",
    "ramp", "atan2", "[", "]", ".", "=", "'", "if", "__x__", "$", "2x", "1e999", "\u00e9",
]

texts = st.one_of(
    st.text(max_size=60),
    st.text(alphabet=st.sampled_from("xy019.eE+-*/()<>=!, \tnotadrmipsel_"), max_size=60),
    st.lists(st.sampled_from(TOKENS), max_size=30).map(" ".join),
    st.lists(st.sampled_from(TOKENS), max_size=30).map("".join),
)

values = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(
    [0.0, -0.0, 1.0, -1.0, 0.5, math.inf, -math.inf, math.nan, 1e308, 5e-324])
value_lists = st.lists(values, min_size=len(NAMES), max_size=len(NAMES))


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(texts, value_lists)
def test_random_text_raises_only_expression_errors(text: str, numbers: list[float]) -> None:
    try:
        tree = parse(text)
    except ExpressionError as error:
        assert 0 <= error.start <= error.end <= len(text)
        assert error.code in {"E110", "E209", "E214"}
        return
    assert parse(to_source(tree)) == tree
    resolved, errors = resolve(tree, SYMBOLS.get, NAMES)
    kind, type_errors = typecheck(resolved)
    if errors or type_errors:
        assert all(isinstance(e, ExpressionError) for e in errors + type_errors)
        return
    result = compile_expression(resolved, lambda symbol: SLOT[symbol.key])(numbers)
    assert type(result) is (bool if kind is Type.BOOL else float)


# -- random trees ------------------------------------------------------------------------------

literals = st.one_of(
    st.floats(min_value=0.0, max_value=1e300, allow_nan=False).map(abs),
    st.sampled_from([0.0, 0.5, 1.0, 2.0, 3.0, math.pi, 5e-324, 1e-300, 1e16, 0.1]),
).map(Number)
names = st.sampled_from(NAMES).map(Name)
REAL_FUNCTIONS = sorted(name for name, spec in FUNCTIONS.items() if name != "select")


def _call(name: str, args: list[Expr]) -> Call:
    return Call(name, tuple(args))


@functools.cache
def reals(depth: int) -> st.SearchStrategy[Expr]:
    """Well-typed real expressions of at most `depth` levels."""
    leaves = st.one_of(literals, names)
    if depth <= 1:
        return leaves
    sub = reals(depth - 1)
    conditions = bools(depth - 1)

    def calls(name: str) -> st.SearchStrategy[Expr]:
        spec = FUNCTIONS[name]
        count = len(spec.parameters)
        sizes = st.integers(count, count + 2) if spec.variadic else st.just(count)
        return sizes.flatmap(lambda n: st.lists(sub, min_size=n, max_size=n)).map(
            lambda args: _call(name, args))

    return st.one_of(
        leaves,
        st.builds(Unary, st.sampled_from(["-", "+"]), sub),
        st.builds(Binary, st.sampled_from(["+", "-", "*", "/", "**"]), sub, sub),
        st.sampled_from(REAL_FUNCTIONS).flatmap(calls),
        st.tuples(conditions, sub, sub).map(lambda args: Call("select", args)),
    )


@functools.cache
def bools(depth: int) -> st.SearchStrategy[Expr]:
    """Well-typed conditions of at most `depth` levels (at least a comparison)."""
    sub = reals(max(depth - 1, 1))
    comparisons = st.builds(Compare, st.sampled_from(["<", "<=", ">", ">=", "==", "!="]),
                            sub, sub)
    if depth <= 2:
        return comparisons
    inner = bools(depth - 1)
    return st.one_of(
        comparisons,
        st.builds(Unary, st.just("not"), inner),
        st.builds(Logic, st.sampled_from(["and", "or"]), inner, inner),
    )


trees = st.one_of(reals(6), bools(6))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(trees)
def test_print_then_parse_round_trips(tree: Expr) -> None:
    text = to_source(tree)
    assert parse(text) == tree, text
    assert to_source(parse(text)) == text


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(trees, value_lists)
def test_interpreter_matches_rendered_python_bit_for_bit(tree: Expr, numbers: list[float]
                                                         ) -> None:
    resolved, errors = resolve(tree, SYMBOLS.get)
    assert errors == []
    kind, type_errors = typecheck(resolved)
    assert type_errors == []
    source = to_python(resolved, lambda symbol: f"v[{SLOT[symbol.key]}]", module="_m")
    namespace: dict[str, object] = {"_m": mathfn}
    exec(f"def rendered(v):\n    return {source}\n", namespace)  # test-side oracle only
    expected = namespace["rendered"](numbers)  # type: ignore[operator]
    got = compile_expression(resolved, lambda symbol: SLOT[symbol.key])(numbers)
    assert type(got) is type(expected) is (bool if kind is Type.BOOL else float)
    if kind is Type.REAL:
        assert _same_bits(got, expected), source
    else:
        assert got == expected, source


def _same_bits(a: float, b: float) -> bool:
    if math.isnan(a) and math.isnan(b):
        return True
    return struct.pack("<d", a) == struct.pack("<d", b)


# -- random trees through g++ ------------------------------------------------------------------

def _random_real(rng: random.Random, depth: int) -> Expr:
    if depth <= 1 or rng.random() < 0.2:
        if rng.random() < 0.6:
            return Name(rng.choice(NAMES), SYMBOLS[rng.choice(NAMES)])
        return Number(rng.choice([0.0, 0.5, 1.0, 2.0, 3.0, math.pi, 1e-3, 1e300, 0.1]))
    roll = rng.random()
    if roll < 0.15:
        return Unary("-", _random_real(rng, depth - 1))
    if roll < 0.5:
        return Binary(rng.choice(["+", "-", "*", "/", "**"]), _random_real(rng, depth - 1),
                      _random_real(rng, depth - 1))
    if roll < 0.6:
        return Call("select", (_random_bool(rng, depth - 1), _random_real(rng, depth - 1),
                               _random_real(rng, depth - 1)))
    spec = FUNCTIONS[rng.choice(REAL_FUNCTIONS)]
    count = len(spec.parameters) + (rng.randint(0, 2) if spec.variadic else 0)
    return Call(spec.name, tuple(_random_real(rng, depth - 1) for _ in range(count)))


def _random_bool(rng: random.Random, depth: int) -> Expr:
    roll = rng.random()
    if depth > 2 and roll < 0.2:
        return Unary("not", _random_bool(rng, depth - 1))
    if depth > 2 and roll < 0.4:
        return Logic(rng.choice(["and", "or"]), _random_bool(rng, depth - 1),
                     _random_bool(rng, depth - 1))
    return Compare(rng.choice(["<", "<=", ">", ">=", "==", "!="]),
                   _random_real(rng, depth - 1), _random_real(rng, depth - 1))


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_random_trees_rendered_to_cpp_match_the_interpreter() -> None:
    rng = random.Random(7)
    trees_ = [_random_real(rng, 5) for _ in range(150)]
    for tree in trees_:
        assert typecheck(tree) == (Type.REAL, [])
    lines = "\n".join(
        f"  std::printf(\"%.17g \", {to_cpp(tree, lambda s: 'v[' + str(SLOT[s.key]) + ']')});"
        for tree in trees_)
    program = (
        "#include <cstdio>\n#include <cstdlib>\n#include <ib2c/math.hpp>\n"
        "template <class T> void row(const T* v) {\n"
        f"{lines}\n  std::printf(\"\\n\");\n}}\n"
        "int main() {\n  char text[3][64];\n"
        "  while (std::scanf(\"%63s %63s %63s\", text[0], text[1], text[2]) == 3) {\n"
        "    double v[3];\n    for (int i = 0; i < 3; ++i) v[i] = std::strtod(text[i], nullptr);\n"
        "    row<double>(v);\n  }\n  return 0;\n}\n")
    exe = compile_cpp(program)
    pool = [0.0, -0.0, 0.5, -2.0, 3.0, 1e-3, math.inf, -math.inf, math.nan, 1e300, 7.25]
    inputs = [[rng.choice(pool) if rng.random() < 0.5 else rng.uniform(-5, 5) for _ in NAMES]
              for _ in range(60)]
    outputs = run_numbers(exe, inputs)
    evaluators = [compile_expression(tree, lambda s: SLOT[s.key]) for tree in trees_]
    mismatches = []
    for numbers, row in zip(inputs, outputs, strict=True):
        for tree, evaluate, got in zip(trees_, evaluators, row, strict=True):
            expected = evaluate(numbers)
            if not _same_bits(expected, got):
                mismatches.append(f"{to_source(tree)} at {numbers}: {expected!r} vs {got!r}")
    assert not mismatches, "\n".join(mismatches[:10])
