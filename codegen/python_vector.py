"""Same-shaped statements of one schedule level as numpy array operations, bit for bit.

With `vectorise`, the Python generator lays out the expression behaviours of a schedule
level (and the skills it generates inline) phase by phase: every activation, then each
output, the target ratings, the activities, the derived activities, the next states and the
states. Nodes of one level never read each other's values of the same cycle
(`ib2c.designer.schedule`), so interleaving them changes no value, and each behaviour still
computes its own statements in the interpreter's order. Within a phase the statements of
one shape — the same tree of operations, whatever the leaves read — form a group; a group
of at least `MIN_LANES` statements runs as numpy operations over all of them at once: each
leaf is gathered into an array from the cycle loop's locals (a leaf that is a literal in
every lane is an array built once, with the controller; the same literal in every lane
stays a scalar), the operations run on whole arrays, and the result is scattered back into
the locals by unpacking `tolist()`. Smaller groups, and statements with an operation not
listed below, keep their scalar code.

Only operations whose numpy form gives the bits of `ib2c.library.mathfn` are vectorised:

- `+ - * /` and unary `-` are numpy's IEEE double operations; `x / 0` is then IEEE
  division, which is what `mathfn.div` returns (a level with array operations runs its
  expressions under `errstate(all="ignore")`, so numpy does not warn);
- comparisons, `and`, `or`, `not` and `select` (both branches are evaluated; no operation
  here raises, and each lane takes its own branch with `where`);
- `abs` is `numpy.abs`, C's `fabs` like `mathfn.absolute`;
- `min(a, b)`: `numpy.minimum` for ordered values (it returns the NaN where there is one,
  as `minimum` returns NaN), and for equal values the one `minimum` picks (`a` if its sign
  bit is set, else `b`), which only differs between +0 and -0; with a literal that is not
  zero the tie is either; `max` likewise, `clamp` is `min(max(x, lo), hi)`;
- `ramp(x, x0, x1)`: `clamp((x - x0) / (x1 - x0), 0, 1)` in the lanes where `x0 != x1`, the
  step (NaN for NaN) where they are equal;
- meta values are sanitised with `meta_value`'s own test, in every lane (where the scalar
  code may leave a test out, the value passes it anyway).

Every libm function (`sin`, `exp`, `**`, `sigmoid`, `wrap_angle`, …) stays scalar: numpy's
may differ from `math`'s in the last bit. Subtrees of literals only are evaluated once, by
`mathfn`, as in the scalar renderer.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from ib2c.codegen.python_expr import PythonExpressions, literal
from ib2c.designer.expressions.ast import Binary, Call, Compare, Expr, Logic, Name, Unary

MIN_LANES = 8
"""The fewest statements of one shape that run as array operations."""

_CALLS = frozenset({"min", "max", "clamp", "ramp", "abs"})

Shape = tuple
Leaf = tuple[str, float | None]  # the Python text read, and its value when it is a literal


@dataclass(frozen=True, eq=False)
class Part:
    """One statement of an expression behaviour, in the phase it belongs to.

    Attributes:
        stage: (phase, index): activation (0, 0), output j (1, j), target rating (2, 0),
            activity (3, 0), derived activity j (4, j), next state k (5, k), state k (6, k).
        lines: its scalar code.
        target: the local it assigns (for a group's scatter).
        expr: the expression it evaluates, or None.
        meta: sanitised like `meta_value`.
        renderer: reads the behaviour's names.
        activation: for an activation, the stimulation's leaf and each inhibition's.
    """

    stage: tuple[int, int]
    lines: tuple[str, ...]
    target: str = ""
    expr: Expr | None = None
    meta: bool = False
    renderer: PythonExpressions | None = None
    activation: tuple[Leaf, ...] = field(default=())


def _shape(part: Part) -> tuple[Shape, list[Leaf]] | None:
    """The part's shape and leaves, or None when it cannot run as array operations."""
    leaves: list[Leaf] = []
    if part.activation:
        if all(value is not None for _, value in part.activation):
            return None  # every leaf a literal: no array to carry the lanes
        leaves += part.activation
        return ("activation", len(part.activation)), leaves
    if part.expr is None or part.renderer is None:
        return None
    shape = _Shapes(part.renderer, leaves).real(part.expr)
    if shape is None or shape == ("leaf",):
        return None  # a copy costs less than a gather and a scatter
    return shape, leaves


class _Shapes:
    """Walks one tree into its shape, collecting the leaves in the order they are met."""

    def __init__(self, renderer: PythonExpressions, leaves: list[Leaf]) -> None:
        self.renderer = renderer
        self.leaves = leaves

    def real(self, node: Expr) -> Shape | None:
        value = self.renderer.fold(node)
        if value is not None and not isinstance(value, bool):
            self.leaves.append((literal(value), float(value)))
            return ("leaf",)
        if isinstance(node, Name):
            assert node.symbol is not None, f"unresolved name {node.id}"
            self.leaves.append((self.renderer.name_of(node.symbol), None))
            return ("leaf",)
        if isinstance(node, Unary):
            operand = self.real(node.operand)
            if operand is None or node.op == "+":
                return operand
            return ("neg", operand)
        if isinstance(node, Binary):
            if node.op == "**":
                return None
            return self._pair("arithmetic", node.op, node.left, node.right, self.real)
        if isinstance(node, Call):
            if node.func == "select":
                condition = self.renderer.fold(node.args[0])
                if isinstance(condition, bool):
                    return self.real(node.args[1] if condition else node.args[2])
                parts = [self.condition(node.args[0])]
                if parts[0] is None:
                    return None
                parts += [self.real(node.args[1])]
                parts += [self.real(node.args[2])] if parts[-1] is not None else [None]
            elif node.func in _CALLS:
                parts = []
                for arg in node.args:
                    parts.append(self.real(arg))
                    if parts[-1] is None:
                        return None
            else:
                return None
            if any(part is None for part in parts):
                return None
            return ("call", node.func, *parts)
        return None

    def condition(self, node: Expr) -> Shape | None:
        value = self.renderer.fold(node)
        if isinstance(value, bool):
            return ("bool", value)
        if isinstance(node, Unary) and node.op == "not":
            operand = self.condition(node.operand)
            return None if operand is None else ("not", operand)
        if isinstance(node, Compare):
            return self._pair("compare", node.op, node.left, node.right, self.real)
        if isinstance(node, Logic):
            return self._pair("logic", node.op, node.left, node.right, self.condition)
        return None

    @staticmethod
    def _pair(kind: str, op: str, left: Expr, right: Expr,
              walk: Callable[[Expr], Shape | None]) -> Shape | None:
        first = walk(left)
        if first is None:
            return None
        second = walk(right)
        return None if second is None else (kind, op, first, second)


class _Group:
    """The array statements of one group: its lanes' leaves in, its result out."""

    def __init__(self, lanes: Sequence[list[Leaf]], constant: Callable[[str], str]) -> None:
        self.lanes = lanes
        self.constant = constant
        self.position = 0
        self.lines: list[str] = []
        self.temporaries = 0

    def assign(self, code: str) -> str:
        name = f"_v{self.temporaries}"
        self.temporaries += 1
        self.lines.append(f"{name} = {code}")
        return name

    def leaf(self) -> tuple[str, float | None]:
        """The next leaf: (text, value when the same literal in every lane)."""
        column = [lane[self.position] for lane in self.lanes]
        self.position += 1
        texts = [text for text, _ in column]
        values = [value for _, value in column]
        if all(value is not None for value in values):
            if len(set(texts)) == 1:
                return texts[0], values[0]
            return self.constant(f"_np.array(({', '.join(texts)},))"), None
        return self.assign(f"_np.array(({', '.join(texts)},))"), None

    def real(self, shape: Shape) -> tuple[str, float | None]:
        kind = shape[0]
        if kind == "leaf":
            return self.leaf()
        if kind == "neg":
            operand, _ = self.real(shape[1])
            return self.assign(f"-{operand}"), None
        if kind == "arithmetic":
            left, _ = self.real(shape[2])
            right, _ = self.real(shape[3])
            return self.assign(f"{left} {shape[1]} {right}"), None
        assert kind == "call", shape
        func = shape[1]
        if func == "select":
            condition = self.condition(shape[2])
            yes, _ = self.real(shape[3])
            no, _ = self.real(shape[4])
            return self.assign(f"_np.where({condition}, {yes}, {no})"), None
        args = [self.real(arg) for arg in shape[2:]]
        if func == "abs":
            return self.assign(f"_np.abs({args[0][0]})"), None
        if func in ("min", "max"):
            result = self.extreme(func, args[0], args[1])
            for arg in args[2:]:
                result = self.extreme(func, result, arg)
            return result
        if func == "clamp":
            return self.extreme("min", self.extreme("max", args[0], args[1]), args[2])
        return self.ramp(*args)

    def condition(self, shape: Shape) -> str:
        kind = shape[0]
        if kind == "bool":
            return "_np.True_" if shape[1] else "_np.False_"
        if kind == "not":
            return self.assign(f"~{self.condition(shape[1])}")
        if kind == "compare":
            left, _ = self.real(shape[2])
            right, _ = self.real(shape[3])
            return self.assign(f"{left} {shape[1]} {right}")
        operator = "&" if shape[1] == "and" else "|"
        left_condition = self.condition(shape[2])
        return self.assign(f"{left_condition} {operator} {self.condition(shape[3])}")

    def extreme(self, func: str, a: tuple[str, float | None], b: tuple[str, float | None]
                ) -> tuple[str, float | None]:
        """`minimum(a, b)` (func "min") or `maximum(a, b)` on arrays, ties as the function's."""
        ufunc = "_np.minimum" if func == "min" else "_np.maximum"
        (x, x_value), (y, y_value) = a, b
        if x_value is not None:  # ties are symmetric: keep the literal second
            x, y, y_value = y, x, x_value
        if y_value is not None and y_value != 0.0:
            return self.assign(f"{ufunc}({x}, {y})"), None  # a tie is y itself
        if y_value is not None:
            # Zeros tie: minimum gives -0 unless both are +0, maximum +0 unless both are -0.
            negative = math.copysign(1.0, y_value) < 0.0
            keep = negative if func == "min" else not negative
            tie = y if keep else x
            return self.assign(f"_np.where({x} == 0.0, {tie}, {ufunc}({x}, {y}))"), None
        picked = f"_np.where(_np.signbit({x}), {x}, {y})" if func == "min" else \
            f"_np.where(_np.signbit({x}), {y}, {x})"
        return self.assign(f"_np.where({x} == {y}, {picked}, {ufunc}({x}, {y}))"), None

    def ramp(self, x: tuple[str, float | None], x0: tuple[str, float | None],
             x1: tuple[str, float | None]) -> tuple[str, float | None]:
        (low, low_value), (high, high_value) = x0, x1
        static = low_value is not None and high_value is not None
        if not (static and low_value == high_value):
            width = (literal(high_value - low_value) if static  # type: ignore[operator]
                     else self.assign(f"{high} - {low}"))
            quotient = self.assign(f"({x[0]} - {low}) / {width}"), None
            inside = self.extreme("min", self.extreme("max", quotient, ("0.0", 0.0)),
                                  ("1.0", 1.0))
            if static:
                return inside
        step = self.assign(f"_np.where({x[0]} != {x[0]}, _np.nan, _np.where({x[0]} < {low}, "
                           "0.0, 1.0))")
        if static:
            return step, None
        return self.assign(f"_np.where({low} == {high}, {step}, {inside[0]})"), None


def _meta(group: _Group, value: str) -> str:
    """`meta_value` on every lane: kept in [0, 1], else 0 (NaN too)."""
    inside = group.assign(f"({value} >= 0.0) & ({value} <= 1.0)")
    return group.assign(f"_np.where({inside}, {value}, 0.0)")


def _activation(group: _Group, inhibitions: int) -> str:
    """ι of every lane: the interpreter's running maximum of the inhibitions from 0."""
    stimulation, stimulation_value = group.leaf()
    strongest = "0.0"
    for _ in range(inhibitions):
        value, _ = group.leaf()
        strongest = group.assign(f"_np.where({value} > {strongest}, {value}, {strongest})")
    if stimulation_value == 1.0:  # 1.0 * x is x
        return group.assign(f"1.0 - {strongest}")
    return group.assign(f"{stimulation} * (1.0 - {strongest})")


def _group_lines(shape: Shape, members: Sequence[tuple[Part, list[Leaf]]],
                 constant: Callable[[str], str]) -> list[str]:
    group = _Group([leaves for _, leaves in members], constant)
    if shape[0] == "activation":
        result = _activation(group, shape[1] - 1)
    else:
        result, _ = group.real(shape)
        if members[0][0].meta:
            result = _meta(group, result)
    targets = ", ".join(part.target for part, _ in members)
    return [f"# {len(members)} lanes", *group.lines, f"{targets}, = {result}.tolist()"]


def level_lines(parts: Sequence[Part], constant: Callable[[str], str]) -> tuple[list[str], int]:
    """The statements of one level's expression behaviours, phase by phase.

    Args:
        parts: every part of the level's expression behaviours, each behaviour's in order.
        constant: binds a literal array once, returning the local that holds it.

    Returns:
        The lines, and how many parts run as array operations.
    """
    lines: list[str] = []
    vectorised = 0
    for stage in sorted({part.stage for part in parts}):
        members = [(part, _shape(part)) for part in parts if part.stage == stage]
        groups: dict[tuple[Shape, bool], list[tuple[Part, list[Leaf]]]] = {}
        for part, found in members:
            if found is not None:
                groups.setdefault((found[0], part.meta), []).append((part, found[1]))
        emitted: set[tuple[Shape, bool]] = set()
        for part, found in members:
            key = None if found is None else (found[0], part.meta)
            if key is None or len(groups[key]) < MIN_LANES:
                lines += part.lines
            elif key not in emitted:
                emitted.add(key)
                lines += _group_lines(key[0], groups[key], constant)
                vectorised += len(groups[key])
    if not vectorised:
        return lines, 0
    # Every lane is computed: IEEE results (x / 0, inf - inf) without numpy's warnings. Only
    # the level's expressions run inside, so library skills keep numpy's settings.
    return ['with _np.errstate(all="ignore"):', *("    " + line for line in lines)], vectorised
