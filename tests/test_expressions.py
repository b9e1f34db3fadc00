"""The expression language: parsing, errors, resolution, types and rendering."""

from __future__ import annotations

import doctest
import importlib
import math
import struct

import pytest

from ib2c.designer.expressions import (
    Binary,
    Call,
    Compare,
    ExpressionError,
    Logic,
    Name,
    Number,
    Symbol,
    Type,
    Unary,
    free_symbols,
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

x, y, z = Name("x"), Name("y"), Name("z")


def num(value: float) -> Number:
    return Number(float(value))


# -- parsing -----------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("text", "tree"),
    [
        ("1", num(1)), ("0.5", num(0.5)), ("1e-3", num(0.001)), (".5", num(0.5)),
        ("2.", num(2)), ("1E+2", num(100)), ("pi", num(math.pi)),
        ("x + y * z", Binary("+", x, Binary("*", y, z))),
        ("x - y - z", Binary("-", Binary("-", x, y), z)),
        ("x / y / z", Binary("/", Binary("/", x, y), z)),
        ("x ** y ** z", Binary("**", x, Binary("**", y, z))),
        ("-x ** 2", Unary("-", Binary("**", x, num(2)))),
        ("(-x) ** 2", Binary("**", Unary("-", x), num(2))),
        ("x ** -y", Binary("**", x, Unary("-", y))),
        ("-x * y", Binary("*", Unary("-", x), y)),
        ("+x", Unary("+", x)),
        ("- -x", Unary("-", Unary("-", x))),
        ("x < y and y <= z or not z > 1",
         Logic("or", Logic("and", Compare("<", x, y), Compare("<=", y, z)),
               Unary("not", Compare(">", z, num(1))))),
        ("not x == y", Unary("not", Compare("==", x, y))),
        ("x != y + 1", Compare("!=", x, Binary("+", y, num(1)))),
        ("x or y and z", Logic("or", x, Logic("and", y, z))),
        ("(x or y) and z", Logic("and", Logic("or", x, y), z)),
        ("clamp(beta / beta_max, -1, 1)",
         Call("clamp", (Binary("/", Name("beta"), Name("beta_max")), Unary("-", num(1)), num(1)))),
        ("select(d < 0.5, 1, 0)", Call("select", (Compare("<", Name("d"), num(0.5)), num(1),
                                                  num(0)))),
        ("max(x, y, z)", Call("max", (x, y, z))),
        ("iota * max(0.2, rating)", Binary("*", Name("iota"), Call("max", (num(0.2),
                                                                           Name("rating"))))),
        ("_a1", Name("_a1")),
        (" \tx\n", x),
    ],
)
def test_parse_builds_the_python_precedence_tree(text: str, tree: object) -> None:
    assert parse(text) == tree


def test_offsets_point_into_the_source() -> None:
    text = "a + ramp(d, d0, d1)"
    tree = parse(text)
    assert (tree.start, tree.end) == (0, len(text))
    call = tree.right
    assert text[call.start:call.end] == "ramp(d, d0, d1)"
    assert text[call.args[1].start:call.args[1].end] == "d0"


def _error(text: str) -> ExpressionError:
    with pytest.raises(ExpressionError) as info:
        parse(text)
    return info.value


@pytest.mark.parametrize(
    ("text", "code", "at"),
    [
        ("'abc'", "E110", 0), ('x + "s"', "E110", 4), ("a.b", "E110", 1),
        ("(a)[0]", "E110", 3), ("a[0.5]", "E214", 2), ("a[]", "E214", 1),
        ("foo(1)", "E209", 0), ("sinn(x)", "E209", 0),
        ("(a)(b)", "E110", 3), ("x(1)", "E209", 0), ("pi(1)", "E209", 0),
        ("clamp(x, 1)", "E209", 0), ("atan2(x)", "E209", 0), ("min(x)", "E209", 0),
        ("sqrt()", "E209", 0), ("sqrt(x, y)", "E209", 0),
        ("lambda", "E110", 0), ("x if y else z", "E110", 2), ("import os", "E110", 0),
        ("__import__", "E110", 0), ("__x__ + 1", "E110", 0), ("a $ b", "E110", 2),
        ("x = 1", "E110", 2), ("x + 1 2", "E110", 6), ("x +", "E110", 3), ("", "E110", 0),
        ("   ", "E110", 0), ("(x + 1", "E110", 6), ("x + 1)", "E110", 5),
        ("min(x, y,)", "E110", 9), ("x ^ 2", "E110", 2), ("x && y", "E110", 2),
        ("2x", "E110", 0), ("1e999", "E110", 0), ("1.2.3", "E110", 0), ("a < b < c", "E110", 0),
        ("sin + 1", "E209", 0), ("x + not y", "E110", 4), ("True", "E110", 0),
        ("x\u00b2", "E110", 1), ("\u0661", "E110", 0), ("f(x=1)", "E209", 0),
        ("min(x, key=1)", "E110", 10), ("[", "E110", 0), ("x ]", "E110", 2),
        ("x % 2", "E110", 2), ("x ? 1 : 2", "E110", 2),
    ],
)
def test_parse_errors_are_positioned_and_coded(text: str, code: str, at: int) -> None:
    error = _error(text)
    assert error.code == code, error.message
    assert error.start == at, error.message
    assert error.start <= error.end <= len(text)
    assert str(error) == error.message


def test_error_hints() -> None:
    assert "and" in (_error("a < b < c").hint or "")
    assert _error("sinn(x)").hint == "did you mean 'sin'?"
    assert "==" in (_error("x = 1").hint or "")
    assert "**" in (_error("x ^ 2").hint or "")
    assert _error("clamp(x, 1)").hint == "write clamp(x, lo, hi)"
    assert "2 * x" in (_error("2x").hint or "")


def test_first_error_in_reading_order_wins() -> None:
    error = _error("x + ) $")
    assert error.start == 4


def test_length_limit() -> None:
    assert parse("x" * 4096) == Name("x" * 4096)
    error = _error("x" * 4097)
    assert error.code == "E110" and error.start == 4096


@pytest.mark.parametrize(
    "text",
    ["(" * 65 + "x" + ")" * 65, "-" * 65 + "x", "not " * 65 + "x", "+".join(["x"] * 66),
     "x" + "**x" * 65, "abs(" * 65 + "x" + ")" * 65, "(" * 2000 + "x" + ")" * 2000,
     "-" * 4000 + "x"],
)
def test_nesting_limit_is_an_error_not_a_recursion_error(text: str) -> None:
    assert _error(text).code == "E110"


def test_nesting_up_to_the_limit_is_accepted() -> None:
    assert parse("(" * 63 + "x" + ")" * 63) == x
    assert isinstance(parse("+".join(["x"] * 64)), Binary)


# -- resolution, free symbols ----------------------------------------------------------------

BETA = Symbol("input", "turn.beta")
BETA_MAX = Symbol("param", "net.beta_max")
TABLE = {"beta": BETA, "beta_max": BETA_MAX, "iota": Symbol("iota", "turn.iota")}


def test_resolve_attaches_symbols_and_leaves_the_input_tree_alone() -> None:
    tree = parse("clamp(beta / beta_max, -1, 1) * iota")
    resolved, errors = resolve(tree, TABLE.get, TABLE)
    assert errors == []
    assert resolved.left.args[0].left.symbol == BETA
    assert resolved.right.symbol == Symbol("iota", "turn.iota")
    assert tree.right.symbol is None
    assert free_symbols(resolved) == frozenset(TABLE.values())
    assert resolved.left.args[0].start == tree.left.args[0].start


def test_resolve_reports_every_unknown_name_with_a_suggestion() -> None:
    text = "beta / betamax + gamma"
    resolved, errors = resolve(parse(text), TABLE.get, TABLE)
    assert [(e.code, text[e.start:e.end], e.hint) for e in errors] == [
        ("E206", "betamax", "did you mean 'beta_max'?"), ("E206", "gamma", None)]
    assert free_symbols(resolved) == frozenset({BETA})


# -- types -------------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("text", "kind"),
    [("x + 1", Type.REAL), ("x < 1", Type.BOOL), ("not x < 1 or y == 2", Type.BOOL),
     ("select(x < 1 and y > 2, x, y)", Type.REAL), ("ramp(x, 0, 1) ** 2", Type.REAL)],
)
def test_well_typed_expressions(text: str, kind: Type) -> None:
    assert typecheck(parse(text)) == (kind, [])


@pytest.mark.parametrize(
    ("text", "culprit"),
    [("x and y", "x"), ("not x", "x"), ("(x < 1) + 2", "x < 1"), ("-(x < 1)", "x < 1"),
     ("select(x, 1, 2)", "x"), ("select(x < 1, y > 2, 0)", "y > 2"),
     ("(x < y) == (y < z)", "x < y"), ("sqrt(x > 0)", "x > 0"), ("min(1, 2, x < 1)", "x < 1")],
)
def test_type_errors_point_at_the_culprit(text: str, culprit: str) -> None:
    _, errors = typecheck(parse(text))
    assert errors, text
    assert errors[0].code == "E207"
    assert text[errors[0].start:errors[0].end] == culprit


def test_value_positions_need_reals() -> None:
    kind, errors = typecheck(parse("d < 0.5"), expected=Type.REAL)
    assert kind is Type.BOOL
    assert [e.code for e in errors] == ["E207"]
    assert "select" in (errors[0].hint or "")
    assert typecheck(parse("d"), expected=Type.BOOL)[1][0].code == "E207"


def test_typecheck_catches_bad_hand_built_calls() -> None:
    _, errors = typecheck(Call("ramp", (x,)))
    assert [e.code for e in errors] == ["E209"]
    _, errors = typecheck(Call("nope", (x,)))
    assert [e.code for e in errors] == ["E209"]


# -- rendering ---------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("text", "canonical"),
    [("((x))", "x"), ("(x + y) + z", "x + y + z"), ("x + (y + z)", "x + (y + z)"),
     ("(x * y) ** 2", "(x * y) ** 2"), ("x ** (y ** z)", "x ** y ** z"),
     ("(x ** y) ** z", "(x ** y) ** z"), ("-(x ** 2)", "-x ** 2"), ("(-x) ** 2", "(-x) ** 2"),
     ("(x < y) == (y < z)", "(x < y) == (y < z)"), ("not (x < 1 and y)", "not (x < 1 and y)"),
     ("(not x) and y", "not x and y"), ("- (-x)", "- -x"), ("x - (-y)", "x - -y"),
     ("2 * pi", "2 * pi"), ("1e-3 + 1.5e300", "0.001 + 1.5e+300"), ("-(not x)", "-(not x)"),
     ("(not x) < 1", "(not x) < 1"), ("x ** (not y)", "x ** (not y)")],
)
def test_to_source_uses_minimal_parentheses(text: str, canonical: str) -> None:
    assert to_source(parse(text)) == canonical
    assert parse(canonical) == parse(text)


def test_negative_literals_from_other_tools_render_in_parentheses() -> None:
    tree = Binary("-", x, Number(-2.0))
    assert to_source(tree) == "x - (-2)"
    values = resolve(tree, lambda name: Symbol("input", name))[0]
    assert to_python(values, lambda s: s.key) == "(x - (-2.0))"
    assert to_cpp(values, lambda s: s.key) == "(x - T(-2.0))"


def test_number_literals_must_be_finite() -> None:
    with pytest.raises(ValueError):
        Number(math.inf)
    with pytest.raises(ValueError):
        Number(math.nan)


def test_renderers_refuse_unresolved_names() -> None:
    with pytest.raises(ValueError):
        to_python(parse("x + 1"), str)
    with pytest.raises(ValueError):
        to_cpp(parse("x + 1"), str)
    with pytest.raises(ValueError):
        compile_expression(parse("x + 1"), lambda s: 0)


def _resolved(text: str) -> tuple[object, list[str]]:
    tree = parse(text)
    names: list[str] = []

    def lookup(name: str) -> Symbol:
        if name not in names:
            names.append(name)
        return Symbol("input", name)

    resolved, errors = resolve(tree, lookup)
    assert not errors
    return resolved, names


def test_to_python_maps_division_powers_and_functions_to_mathfn() -> None:
    tree, _ = _resolved("x / y + x ** y * hypot(x, y) - max(x, y, 1)")
    text = to_python(tree, lambda s: f"v[{s.key!r}]", module="m")
    assert "m.div(" in text and "m.power(" in text and "m.hypot(" in text
    assert text.count("m.maximum(") == 2
    assert "/" not in text and "**" not in text
    result = eval(text, {"m": mathfn, "v": {"x": 1.0, "y": 0.0}})  # test-side check only
    assert result == math.inf


def test_closure_follows_ieee_where_python_would_raise() -> None:
    tree, names = _resolved("x / y + sqrt(-x) * 0 + log(y) ** 0")
    evaluate = compile_expression(tree, lambda s: names.index(s.key))
    assert evaluate([1.0, 0.0]) is not None
    assert math.isnan(evaluate([1.0, 0.0]))  # sqrt(-1) * 0 is NaN
    tree, names = _resolved("select(x > y and not y == 0, x / y, -0.0 * x)")
    evaluate = compile_expression(tree, lambda s: names.index(s.key))
    assert evaluate([3.0, 2.0]) == 1.5
    assert math.copysign(1.0, evaluate([3.0, 0.0])) < 0.0
    tree, names = _resolved("x < y or y < x")
    evaluate = compile_expression(tree, lambda s: names.index(s.key))
    assert evaluate([1.0, 2.0]) is True
    assert evaluate([math.nan, 2.0]) is False


CPP_EXPRESSIONS = [
    "clamp(x / y, -1, 1)", "ramp(x, y, z)", "sigmoid(x, y, z) * 2 - 1",
    "select(x < 0.5 and not y >= z, x ** y, -z / x)", "min(x, y, z) + max(x, y) - abs(x)",
    "wrap_angle(x * 3) + atan2(y, x) * hypot(x, z)", "sqrt(x) + exp(y) - log(z) * floor(x)",
    "ceil(y) - sin(x) * cos(y) / tan(z)", "x ** -y ** z", "select(x != x or y == z, 1, 0)",
    "1e-3 * x + 0.1 * pi",
]


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_rendered_cpp_agrees_with_the_interpreter_bit_for_bit() -> None:
    trees = [_resolved(text)[0] for text in CPP_EXPRESSIONS]
    slot = {"x": 0, "y": 1, "z": 2}
    bodies = "\n".join(
        f"  std::printf(\"%.17g \", static_cast<double>({to_cpp(tree, lambda s: s.key)}));"
        for tree in trees)
    program = (
        "#include <cstdio>\n#include <cstdlib>\n#include <ib2c/math.hpp>\n"
        "template <class T> void row(T x, T y, T z) {\n"
        f"{bodies}\n  std::printf(\"\\n\");\n}}\n"
        "int main() {\n  char a[64], b[64], c[64];\n"
        "  while (std::scanf(\"%63s %63s %63s\", a, b, c) == 3) {\n"
        "    const double x = std::strtod(a, nullptr), y = std::strtod(b, nullptr),"
        " z = std::strtod(c, nullptr);\n    row<double>(x, y, z);\n"
        "    row<float>(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));\n"
        "  }\n  return 0;\n}\n")
    exe = compile_cpp(program)
    specials = [0.0, -0.0, 0.5, 2.0, -1.5, 3.0, math.inf, -math.inf, math.nan, 1e300, 5e-324]
    inputs = [[a, b, c] for a in specials for b in specials[::2] for c in specials[1::3]]
    outputs = run_numbers(exe, inputs)
    assert len(outputs) == 2 * len(inputs)
    evaluators = [compile_expression(tree, lambda s: slot[s.key]) for tree in trees]
    for values, row in zip(inputs, outputs[::2], strict=True):
        for text, evaluate, got in zip(CPP_EXPRESSIONS, evaluators, row, strict=True):
            expected = float(evaluate(values))
            same = (math.isnan(expected) and math.isnan(got)) or (
                struct.pack("<d", expected) == struct.pack("<d", got))
            assert same, f"{text} at {values}: python {expected!r}, c++ {got!r}"


# -- doctests of the package -------------------------------------------------------------------

@pytest.mark.parametrize(
    "module",
    ["ast", "errors", "functions", "lexer", "parser", "typecheck", "resolve", "render"],
)
def test_expression_module_doctests(module: str) -> None:
    loaded = importlib.import_module(f"ib2c.designer.expressions.{module}")
    result = doctest.testmod(loaded, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0


def test_runtime_expression_doctests() -> None:
    import ib2c.designer.expressions.evaluate as expression

    result = doctest.testmod(expression)
    assert result.failed == 0 and result.attempted > 0


def test_nodes_reject_unknown_operators_and_symbol_kinds() -> None:
    with pytest.raises(ValueError):
        Binary("%", x, y)
    with pytest.raises(ValueError):
        Unary("!", x)
    with pytest.raises(ValueError):
        Compare("=", x, y)
    with pytest.raises(ValueError):
        Logic("&&", x, y)
    with pytest.raises(ValueError):
        Symbol("variable", "x")


def test_trees_hash_and_compare_without_offsets() -> None:
    first, second = parse("x+1"), parse("  x   +   1")
    assert first == second and hash(first) == hash(second)
    assert first.end != second.end


def test_a_text_parsed_again_is_the_same_tree_and_an_error_is_raised_again() -> None:
    text = "clamp(x / 2, 0, 1) + y"
    first = parse(text)
    assert parse(text) is first  # immutable trees: one per text is shared, not copied
    assert (first.left.start, first.left.end) == (0, 18)  # offsets count from the text
    for _ in range(2):
        with pytest.raises(ExpressionError, match="comparisons do not chain"):
            parse("a < b < c")
