"""Same-shaped statements of one schedule level as numpy array operations, bit for bit.

With `vectorise`, the Python generator lays out the expression behaviours of a schedule
level (and the skills it generates inline) phase by phase: every activation, then each
output, the target ratings, the activities, the derived activities, the next states and the
states. Nodes of one level never read each other's values of the same cycle
(`ib2c.designer.schedule`), so interleaving them changes no value, and each behaviour still
computes its own statements in the interpreter's order. Within a phase the statements of
one shape — the same tree of operations, whatever the leaves read — form a group, which
runs as numpy operations over all of them at once where that is estimated to be cheaper
than the scalar code (`_pays`): each leaf is gathered into an array from the cycle loop's
locals, the operations run on whole arrays, and the result is scattered back into the locals
by unpacking `tolist()`. What reads only params and literals (a column of bounds, their
differences) is computed with the hoisted scalar values, once per param change; the same
literal in every lane stays a scalar. Other groups, and statements with an operation not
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
  zero the tie is either; `max` likewise (`max(x, +0)` is `numpy.maximum(x, 0) + 0`: adding
  +0 turns a -0 into +0 and changes nothing else), `clamp` is `min(max(x, lo), hi)`;
- `ramp(x, x0, x1)`: `clamp((x - x0) / (x1 - x0), 0, 1)` in the lanes where `x0 != x1`, the
  step (NaN for NaN) where they are equal;
- meta values are sanitised with `meta_value`'s own test, or only for NaN, or not at all,
  as the scalar code of the group's most exposed lane is (`ib2c.codegen.guards`): a test
  more than a lane needs changes nothing in it.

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
"""The fewest statements of one shape that may run as array operations."""

# What one operation costs here [ns] (2.1 GHz Xeon, CPython 3.11, numpy 2.4, process time):
# a numpy call on arrays of a few hundred doubles, a gather from a tuple of locals and a
# scatter through tolist() per lane and per array, and one bytecode of the scalar code.
_CALL = 700.0
_GATHER, _GATHER_LANE = 500.0, 16.0
_SCATTER, _SCATTER_LANE = 600.0, 13.0
_BYTECODE = 7.0
# Bytecodes a lane's scalar code runs for each kind of node, roughly (`python_expr`).
_WEIGHTS = {"leaf": 1, "neg": 2, "arithmetic": 2, "compare": 2, "logic": 2, "not": 1,
            "bool": 0, "select": 2, "min": 7, "max": 7, "clamp": 9, "ramp": 14, "abs": 4,
            "activation": 6}
_GUARDS = {"": 0, "nan": 4, "range": 8}

_CALLS = frozenset({"min", "max", "clamp", "ramp", "abs"})

Shape = tuple
Leaf = tuple[str, float | None, bool]  # text, its value if a literal, whether params only
Value = tuple[str, float | None, bool]  # the same for a computed value


@dataclass(frozen=True, eq=False)
class Part:
    """One statement of an expression behaviour, in the phase it belongs to.

    Attributes:
        stage: (phase, index): activation (0, 0), output j (1, j), target rating (2, 0),
            activity (3, 0), derived activity j (4, j), next state k (5, k), state k (6, k).
        lines: its scalar code.
        target: the local it assigns (for a group's scatter).
        expr: the expression it evaluates, or None.
        guard: the meta test its scalar code makes: `range`, `nan` or `` (none).
        renderer: reads the behaviour's names.
        activation: for an activation, the stimulation's leaf and each inhibition's.
    """

    stage: tuple[int, int]
    lines: tuple[str, ...]
    target: str = ""
    expr: Expr | None = None
    guard: str | None = None  # None: not a meta value
    renderer: PythonExpressions | None = None
    activation: tuple[Leaf, ...] = field(default=())


def _shape(part: Part) -> tuple[Shape, list[Leaf]] | None:
    """The part's shape and leaves, or None when it cannot run as array operations."""
    leaves: list[Leaf] = []
    if part.activation:
        if all(value is not None for _, value, _ in part.activation):
            return None  # every leaf a literal: no array to carry the lanes
        leaves += part.activation
        return ("activation", len(part.activation)), leaves
    if part.expr is None or part.renderer is None:
        return None
    shape = _Shapes(part.renderer, leaves).real(part.expr)
    if shape is None or shape == ("leaf",):
        return None  # a copy costs less than a gather and a scatter
    return shape, leaves


def _weight(shape: Shape) -> int:
    """Roughly the bytecodes one lane's scalar code runs for `shape`."""
    if shape[0] in ("leaf", "bool"):
        return _WEIGHTS[shape[0]]
    if shape[0] == "activation":
        return _WEIGHTS["activation"] * (shape[1] - 1) + 3
    if shape[0] == "call":
        if shape[1] == "select":
            return (_WEIGHTS["select"] + _weight(shape[2])
                    + max(_weight(shape[3]), _weight(shape[4])))
        count = len(shape) - 3 if shape[1] in ("min", "max") else 1
        return _WEIGHTS[shape[1]] * count + sum(_weight(arg) for arg in shape[2:])
    return _WEIGHTS[shape[0]] + sum(_weight(arg) for arg in shape[1:]
                                    if isinstance(arg, tuple))


class _Shapes:
    """Walks one tree into its shape, collecting the leaves in the order they are met."""

    def __init__(self, renderer: PythonExpressions, leaves: list[Leaf]) -> None:
        self.renderer = renderer
        self.leaves = leaves

    def real(self, node: Expr) -> Shape | None:
        value = self.renderer.fold(node)
        if value is not None and not isinstance(value, bool):
            self.leaves.append((literal(value), float(value), True))
            return ("leaf",)
        if isinstance(node, Name):
            assert node.symbol is not None, f"unresolved name {node.id}"
            invariant = self.renderer.invariant_of is not None and \
                self.renderer.invariant_of(node.symbol)
            self.leaves.append((self.renderer.name_of(node.symbol), None, invariant))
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
    """The array statements of one group: its lanes' leaves in, its result out.

    A value of params and literals only is hoisted (computed once per param change); the
    others are statements of the cycle, counted for the cost estimate.
    """

    def __init__(self, lanes: Sequence[list[Leaf]], hoist: Callable[[str], str]) -> None:
        self.lanes = lanes
        self.hoist = hoist
        self.position = 0
        self.lines: list[str] = []
        self.temporaries = 0
        self.calls = 0
        self.gathers = 0

    def assign(self, code: str, *operands: Value, calls: int = 1) -> Value:
        if all(invariant for _, _, invariant in operands):
            return self.hoist(code), None, True
        name = f"_v{self.temporaries}"
        self.temporaries += 1
        self.calls += calls
        self.lines.append(f"{name} = {code}")
        return name, None, False

    def leaf(self) -> Value:
        """The next leaf: a scalar when the same literal in every lane, else an array."""
        column = [lane[self.position] for lane in self.lanes]
        self.position += 1
        texts = [text for text, _, _ in column]
        if all(value is not None for _, value, _ in column) and len(set(texts)) == 1:
            return column[0]
        invariant = all(invariant for _, _, invariant in column)
        gather = f"_np.array(({', '.join(texts)},))"
        if invariant:
            return self.hoist(gather), None, True
        self.gathers += 1
        return self.assign(gather, ("", None, False), calls=0)

    def real(self, shape: Shape) -> Value:
        kind = shape[0]
        if kind == "leaf":
            return self.leaf()
        if kind == "neg":
            operand = self.real(shape[1])
            return self.assign(f"-{operand[0]}", operand)
        if kind == "arithmetic":
            left, right = self.real(shape[2]), self.real(shape[3])
            return self.assign(f"{left[0]} {shape[1]} {right[0]}", left, right)
        assert kind == "call", shape
        func = shape[1]
        if func == "select":
            condition = self.condition(shape[2])
            yes, no = self.real(shape[3]), self.real(shape[4])
            return self.assign(f"_np.where({condition[0]}, {yes[0]}, {no[0]})", condition,
                               yes, no)
        args = [self.real(arg) for arg in shape[2:]]
        if func == "abs":
            return self.assign(f"_np.abs({args[0][0]})", args[0])
        if func in ("min", "max"):
            result = self.extreme(func, args[0], args[1])
            for arg in args[2:]:
                result = self.extreme(func, result, arg)
            return result
        if func == "clamp":
            return self.extreme("min", self.extreme("max", args[0], args[1]), args[2])
        return self.ramp(*args)

    def condition(self, shape: Shape) -> Value:
        kind = shape[0]
        if kind == "bool":
            return ("_np.True_" if shape[1] else "_np.False_"), None, True
        if kind == "not":
            operand = self.condition(shape[1])
            return self.assign(f"~{operand[0]}", operand)
        if kind == "compare":
            left, right = self.real(shape[2]), self.real(shape[3])
            return self.assign(f"{left[0]} {shape[1]} {right[0]}", left, right)
        operator = "&" if shape[1] == "and" else "|"
        left, right = self.condition(shape[2]), self.condition(shape[3])
        return self.assign(f"{left[0]} {operator} {right[0]}", left, right)

    def extreme(self, func: str, a: Value, b: Value) -> Value:
        """`minimum(a, b)` (func "min") or `maximum(a, b)` on arrays, ties as the function's."""
        ufunc = "_np.minimum" if func == "min" else "_np.maximum"
        if a[1] is not None:  # ties are symmetric: keep the literal second
            a, b = b, a
        (x, _, _), (y, y_value, _) = a, b
        if y_value is not None and y_value != 0.0:
            return self.assign(f"{ufunc}({x}, {y})", a, b)  # a tie is y itself
        if y_value is not None:
            # Zeros tie: minimum gives -0 unless both are +0, maximum +0 unless both are -0.
            negative = math.copysign(1.0, y_value) < 0.0
            if func == "max" and not negative:
                return self.assign(f"{ufunc}({x}, 0.0) + 0.0", a, b, calls=2)
            tie = y if negative == (func == "min") else x
            return self.assign(f"_np.where({x} == 0.0, {tie}, {ufunc}({x}, {y}))", a, b,
                               calls=3)
        picked = f"_np.where(_np.signbit({x}), {x}, {y})" if func == "min" else \
            f"_np.where(_np.signbit({x}), {y}, {x})"
        return self.assign(f"_np.where({x} == {y}, {picked}, {ufunc}({x}, {y}))", a, b,
                           calls=5)

    def ramp(self, x: Value, x0: Value, x1: Value) -> Value:
        (low, low_value, _), (high, high_value, _) = x0, x1
        static = low_value is not None and high_value is not None
        if not (static and low_value == high_value):
            width = ((literal(high_value - low_value), None, True)  # type: ignore[operator]
                     if static else self.assign(f"{high} - {low}", x1, x0))
            quotient = self.assign(f"({x[0]} - {low}) / {width[0]}", x, x0, width, calls=2)
            inside = self.extreme("min", self.extreme("max", quotient, ("0.0", 0.0, True)),
                                  ("1.0", 1.0, True))
            if static:
                return inside
        step = (f"_np.where({x[0]} != {x[0]}, _np.nan, _np.where({x[0]} < {low}, 0.0, "
                "1.0))")
        if static:
            return self.assign(step, x, x0, calls=4)
        equal = self.assign(f"{low} == {high}", x0, x1)
        if equal[2]:
            # Bounds of params: the step is computed only while some lane has equal ones.
            some = self.hoist(f"bool({equal[0]}.any())")
            return self.assign(f"_np.where({equal[0]}, {step}, {inside[0]}) if {some} else "
                               f"{inside[0]}", x, equal, inside, calls=0)
        return self.assign(f"_np.where({equal[0]}, {step}, {inside[0]})", x, equal, inside,
                           calls=5)


def _meta(group: _Group, value: Value, guard: str) -> Value:
    """`meta_value` on every lane (kept in [0, 1], else 0), or the NaN test, or nothing."""
    if guard == "nan":
        return group.assign(f"_np.where({value[0]} == {value[0]}, {value[0]}, 0.0)", value,
                            calls=2)
    if guard == "range":
        inside = group.assign(f"({value[0]} >= 0.0) & ({value[0]} <= 1.0)", value, calls=3)
        return group.assign(f"_np.where({inside[0]}, {value[0]}, 0.0)", inside, value)
    return value


def _activation(group: _Group, inhibitions: int) -> Value:
    """ι of every lane: the interpreter's running maximum of the inhibitions from 0."""
    stimulation = group.leaf()
    strongest: Value = ("0.0", 0.0, True)
    for _ in range(inhibitions):
        value = group.leaf()
        strongest = group.assign(f"_np.where({value[0]} > {strongest[0]}, {value[0]}, "
                                 f"{strongest[0]})", value, strongest, calls=2)
    if stimulation[1] == 1.0:  # 1.0 * x is x
        return group.assign(f"1.0 - {strongest[0]}", strongest)
    return group.assign(f"{stimulation[0]} * (1.0 - {strongest[0]})", stimulation, strongest,
                        calls=2)


def _build(shape: Shape, members: Sequence[tuple[Part, list[Leaf]]],
           hoist: Callable[[str], str]) -> tuple[_Group, Value, str]:
    """The group's array statements, their result and the meta test they make."""
    group = _Group([leaves for _, leaves in members], hoist)
    guards = [part.guard for part, _ in members if part.guard is not None]
    guard = max(guards, key=list(_GUARDS).index) if guards else ""
    if shape[0] == "activation":
        return group, _activation(group, shape[1] - 1), guard
    return group, _meta(group, group.real(shape), guard), guard


def _group_lines(shape: Shape, members: Sequence[tuple[Part, list[Leaf]]],
                 hoist: Callable[[str], str]) -> list[str] | None:
    """The array statements of a group, or None where the scalar code is estimated cheaper."""
    trial: dict[str, str] = {}  # nothing is hoisted for a group that stays scalar
    group, _, guard = _build(shape, members, lambda code: trial.setdefault(code, "_trial"))
    if not _pays(group, len(members), _weight(shape) + 1 + _GUARDS[guard]):
        return None
    group, result, _ = _build(shape, members, hoist)
    targets = ", ".join(part.target for part, _ in members)
    return [f"# {len(members)} lanes", *group.lines, f"{targets}, = {result[0]}.tolist()"]


def _pays(group: _Group, lanes: int, bytecodes: int) -> bool:
    """Whether the group's array statements are estimated cheaper than its scalar code."""
    arrays = (group.calls * _CALL + group.gathers * (_GATHER + lanes * _GATHER_LANE)
              + _SCATTER + lanes * _SCATTER_LANE)
    return arrays < lanes * bytecodes * _BYTECODE * SCALAR_SHARE


SCALAR_SHARE = 1.0
"""How much of the estimated scalar cost the arrays must undercut (tests set it high)."""


def level_lines(parts: Sequence[Part], hoist: Callable[[str], str]) -> tuple[list[str], int]:
    """The statements of one level's expression behaviours, phase by phase.

    Args:
        parts: every part of the level's expression behaviours, each behaviour's in order.
        hoist: binds code of params and literals only to a local computed once per param
            change, and returns the local.

    Returns:
        The lines, and how many parts run as array operations.
    """
    lines: list[str] = []
    vectorised = 0
    for stage in sorted({part.stage for part in parts}):
        members = [(part, _shape(part)) for part in parts if part.stage == stage]
        groups: dict[Shape, list[tuple[Part, list[Leaf]]]] = {}
        for part, found in members:
            if found is not None:
                groups.setdefault(found[0], []).append((part, found[1]))
        arrays = {shape: _group_lines(shape, group, hoist) if len(group) >= MIN_LANES
                  else None for shape, group in groups.items()}
        emitted: set[Shape] = set()
        for part, found in members:
            code = None if found is None else arrays[found[0]]
            if found is None or code is None:
                lines += part.lines
            elif found[0] not in emitted:
                emitted.add(found[0])
                lines += code
                vectorised += len(groups[found[0]])
    if not vectorised:
        return lines, 0
    # Every lane is computed: IEEE results (x / 0, inf - inf) without numpy's warnings. Only
    # the level's expressions run inside, so library skills keep numpy's settings.
    return ['with _np.errstate(all="ignore"):', *("    " + line for line in lines)], vectorised
