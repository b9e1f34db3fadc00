"""The catalogue of callable functions: arity, types and their Python and C++ names."""

from __future__ import annotations

from dataclasses import dataclass

from ib2c.designer.expressions.ast import Type


@dataclass(frozen=True)
class FunctionSpec:
    """One function of the language.

    Attributes:
        name: the name written in expressions.
        parameters: parameter names, for messages; for variadic functions the first ones.
        variadic: True when more arguments than `parameters` are accepted (min, max fold left).
        argument_types: the type of each parameter (variadic extras are REAL).
        result: the result type.
        python_name: attribute of `ib2c.library.mathfn`, or None (select renders as
            `a if c else b`).
        cpp_name: function of `ib2c::math`, or None (select renders as `c ? a : b`).

    Examples:
        >>> spec = FUNCTIONS["clamp"]
        >>> spec.signature(), spec.accepts(3), spec.accepts(2)
        ('clamp(x, lo, hi)', True, False)
        >>> FUNCTIONS["min"].signature(), FUNCTIONS["min"].accepts(5)
        ('min(a, b, ...)', True)
    """

    name: str
    parameters: tuple[str, ...]
    variadic: bool
    argument_types: tuple[Type, ...]
    result: Type
    python_name: str | None
    cpp_name: str | None

    def accepts(self, count: int) -> bool:
        """Tell whether `count` arguments are a valid call."""
        if self.variadic:
            return count >= len(self.parameters)
        return count == len(self.parameters)

    def argument_type(self, index: int) -> Type:
        """The type expected of argument number `index` (from 0)."""
        if index < len(self.argument_types):
            return self.argument_types[index]
        return Type.REAL

    def signature(self) -> str:
        """How the call is written, e.g. "ramp(x, x0, x1)"."""
        names = ", ".join(self.parameters) + (", ..." if self.variadic else "")
        return f"{self.name}({names})"

    def arity_text(self) -> str:
        """Human wording of the accepted argument count, e.g. "3 arguments"."""
        count = len(self.parameters)
        noun = "argument" if count == 1 else "arguments"
        return f"{'at least ' if self.variadic else ''}{count} {noun}"


def _real(name: str, parameters: tuple[str, ...], python_name: str, variadic: bool = False
          ) -> FunctionSpec:
    return FunctionSpec(name, parameters, variadic, (Type.REAL,) * len(parameters), Type.REAL,
                        python_name, f"ib2c::math::{python_name}")


FUNCTIONS: dict[str, FunctionSpec] = {
    spec.name: spec
    for spec in (
        _real("min", ("a", "b"), "minimum", variadic=True),
        _real("max", ("a", "b"), "maximum", variadic=True),
        _real("abs", ("x",), "absolute"),
        _real("clamp", ("x", "lo", "hi"), "clamp"),
        _real("sqrt", ("x",), "sqrt"),
        _real("exp", ("x",), "exp"),
        _real("log", ("x",), "log"),
        _real("sin", ("x",), "sin"),
        _real("cos", ("x",), "cos"),
        _real("tan", ("x",), "tan"),
        _real("atan2", ("y", "x"), "atan2"),
        _real("hypot", ("x", "y"), "hypot"),
        _real("floor", ("x",), "floor"),
        _real("ceil", ("x",), "ceil"),
        _real("ramp", ("x", "x0", "x1"), "ramp"),
        _real("sigmoid", ("x", "x0", "x1"), "sigmoid"),
        _real("wrap_angle", ("x",), "wrap_angle"),
        FunctionSpec("select", ("cond", "a", "b"), False, (Type.BOOL, Type.REAL, Type.REAL),
                     Type.REAL, None, None),
    )
}

# Reductions of a vector to a number: `min_of(scan[0:30])` (see `ib2c.designer.vectors`).
REDUCTIONS: dict[str, str] = {
    "min_of": "the least element",
    "max_of": "the greatest element",
    "mean_of": "the mean of the elements",
}

# Names that can never refer to a user's value: the functions and the constant pi.
CONSTANTS: dict[str, float] = {"pi": 3.141592653589793}
RESERVED_NAMES = frozenset(FUNCTIONS) | frozenset(REDUCTIONS) | frozenset(CONSTANTS)
DIVISION = "div"
POWER = "power"
