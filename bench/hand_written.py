"""The hand-written control cycle of a network: the C++ a programmer would write for it.

The benchmark measures the generated C++ controller against this program. It is written here,
from the IR, without `ib2c.codegen`: every value is a plain `double` of a few arrays (inputs,
params, signals, state), expressions use the C++ operators, `std::min`/`std::max` and libm
directly, with no NaN guards and no sanitising of meta values, and the whole cycle is one
straight function. Fusions are written out per channel, and the sensing and actuation modules
call the library's C++ classes, as generated code does. It computes the same values as the
network whenever no value is NaN, no meta value leaves [0, 1] and no ramp is a step; the
benchmark's input traces stay within the declared ranges, so the two do the same work.
"""

from __future__ import annotations

import math

from ib2c.designer.expressions import (
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Number,
    Symbol,
    Unary,
    parse,
    resolve,
)
from ib2c.designer.ir import (
    ExpressionBehaviour,
    FusionBehaviour,
    ModuleIR,
    NetworkIR,
    Ref,
    SignalKind,
    SkillBehaviour,
)
from ib2c.library import registry

_LIBM = {"sqrt": "std::sqrt", "exp": "std::exp", "log": "std::log", "sin": "std::sin",
         "cos": "std::cos", "tan": "std::tan", "atan2": "std::atan2", "floor": "std::floor",
         "ceil": "std::ceil", "abs": "std::fabs"}

_MAIN = """
int main(int argc, char** argv) {
  std::vector<double> rows;
  for (double v; std::scanf("%lf", &v) == 1;) rows.push_back(v);
  const std::size_t n = INPUTS;
  const std::size_t count = n ? rows.size() / n : 1;
  const long cycles = argc > 1 ? std::atol(argv[1]) : 100000;
  reset();
  double sink = 0;
  double best = 1e300;
  for (int pass = 0; pass < 7; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    std::size_t r = 0;
    for (long k = 0; k < cycles; ++k) {
      for (std::size_t j = 0; j < n; ++j) in[j] = rows[r * n + j];
      r = r + 1 == count ? 0 : r + 1;
      sink += step();
    }
    const auto stop = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(stop - start).count();
    if (ns / double(cycles) < best) best = ns / double(cycles);
  }
  std::printf("%.3f %.17g\\n", best, sink);
}
"""


class _Writer:
    """Names every value of one network as an array element and writes its statements."""

    def __init__(self, ir: NetworkIR) -> None:
        self.ir = ir
        self.inputs = {spec.name: k for k, spec in enumerate(ir.inputs)}
        self.params = {spec.key: k for k, spec in enumerate(ir.params)}
        self.signals: dict[str, int] = {}
        self.state: dict[str, int] = {}  # state keys and delayed copies
        self.state_initial: list[float] = []
        self.delays: dict[int, Ref] = {}  # state slot of a delayed copy: what it copies
        self.headers: list[str] = []
        self.modules: list[str] = []  # member declarations of the module objects
        self.configure: list[str] = []
        self.locals: dict[Symbol, str] = {}  # the local inputs of the behaviour being written

    def signal(self, key: str) -> str:
        return f"s[{self.signals.setdefault(key, len(self.signals))}]"

    def state_slot(self, key: str, initial: float) -> str:
        if key not in self.state:
            self.state[key] = len(self.state)
            self.state_initial.append(initial)
        return f"x[{self.state[key]}]"

    def ref(self, ref: Ref) -> str:
        if ref.kind is SignalKind.CONSTANT:
            return _number(float(ref.constant or 0.0))
        if ref.delay:
            key = f"delayed:{ref.key}:{ref.init!r}"
            slot = self.state_slot(key, ref.init)
            self.delays[self.state[key]] = ref
            return slot
        if ref.node is None:
            return f"in[{self.inputs[ref.key]}]"
        return self.signal(ref.key)

    def expression(self, expr: Expr, name_of) -> str:
        def render(node: Expr) -> str:
            if isinstance(node, Number):
                return _number(node.value)
            if isinstance(node, Name):
                assert node.symbol is not None
                return name_of(node.symbol)
            if isinstance(node, Unary):
                operand = render(node.operand)
                return operand if node.op == "+" else \
                    f"({'!' if node.op == 'not' else '-'}{operand})"
            if isinstance(node, Binary):
                left, right = render(node.left), render(node.right)
                if node.op == "**":
                    return f"std::pow({left}, {right})"
                return f"({left} {node.op} {right})"
            if isinstance(node, Compare | Logic):
                op = {"and": "&&", "or": "||"}.get(node.op, node.op)
                return f"({render(node.left)} {op} {render(node.right)})"
            assert isinstance(node, Call), node
            args = [render(a) for a in node.args]
            return _call(node.func, args)

        return render(expr)

    def activation(self, node) -> list[str]:
        iota = self.signal(f"{node.name}.iota")
        stimulation = self.ref(node.stimulation)
        if not node.inhibition:
            return [f"{iota} = {stimulation};"]
        inhibition = "0.0"
        for ref in node.inhibition:
            inhibition = f"std::max({inhibition}, {self.ref(ref)})"
        return [f"{iota} = {stimulation} * (1.0 - {inhibition});"]

    def formulas(self, node, outputs, rating, activity, derived=(), state=()) -> list[str]:
        """Statements of a behaviour given by expressions (an expression node or a skill)."""
        q = node.name
        iota, rating_slot, activity_slot = (self.signal(f"{q}.iota"),
                                            self.signal(f"{q}.target_rating"),
                                            self.signal(f"{q}.activity"))

        def name_of(symbol: Symbol) -> str:
            if symbol.kind == "param":
                return f"p[{self.params[symbol.key]}]"
            if symbol.kind == "state":
                return self.state_slot(f"state:{symbol.key}", 0.0)
            if symbol.kind == "iota":
                return iota
            if symbol.kind == "rating":
                return rating_slot
            if symbol.kind == "activity":
                return activity_slot
            if symbol.kind == "dt":
                return _number(self.ir.dt)
            return self.locals[symbol]

        lines = self.activation(node)
        lines += [f"{self.signal(f'{q}.{name}')} = {self.expression(e, name_of)};"
                  for name, e in outputs]
        lines.append(f"{rating_slot} = {self.expression(rating, name_of)};")
        lines.append(f"{activity_slot} = {self.expression(activity, name_of)};")
        lines += [f"{self.signal(f'{q}.derived.{name}')} = {self.expression(e, name_of)};"
                  for name, e in derived]
        nexts = [(self.state_slot(f"state:{s.symbol.key}", s.init),
                  self.expression(s.next.expr, name_of)) for s in state]
        lines += [f"const double n{k} = {text};" for k, (_, text) in enumerate(nexts)]
        lines += [f"{slot} = n{k};" for k, (slot, _) in enumerate(nexts)]
        return lines

    def expression_behaviour(self, node: ExpressionBehaviour) -> list[str]:
        self.locals = {local.symbol: self.ref(local.ref) for local in node.inputs}
        for state in node.state:
            self.state_slot(f"state:{state.symbol.key}", state.init)
        return self.formulas(node, [(n, f.expr) for n, f in node.outputs], node.rating.expr,
                             node.activity.expr, [(n, f.expr) for n, f in node.derived],
                             node.state)

    def skill(self, node: SkillBehaviour) -> list[str]:
        signature = registry.signature(node.skill)
        assert signature is not None and signature.transfer, \
            f"the hand-written cycle writes formula skills only, not {node.skill}"
        names = {port: Symbol("input", f"{node.name}.{port}") for port, _ in node.inputs}
        self.locals = {names[port]: self.ref(ref) for port, ref in node.inputs}
        names |= {p.name: Symbol("param", p.key) for p in node.params}
        names |= {"iota": Symbol("iota", ""), "dt": Symbol("dt", ""),
                  "rating": Symbol("rating", "")}

        def formula(text: str) -> Expr:
            return resolve(parse(text), names.get, known_names=sorted(names))[0]

        return self.formulas(node, [(name, formula(text)) for name, text
                                    in zip(node.outputs, signature.transfer, strict=True)],
                             formula(signature.rating), formula(signature.activity))

    def fusion(self, node: FusionBehaviour) -> list[str]:
        q = node.name
        iota = self.signal(f"{q}.iota")
        a = [self.ref(c.activity) for c in node.channels]
        r = [self.ref(c.rating) for c in node.channels]
        v = [[self.ref(value) for value in c.values] for c in node.channels]
        out = [self.signal(f"{q}.{name}") for name in node.fuse]
        rating, activity = self.signal(f"{q}.target_rating"), self.signal(f"{q}.activity")
        lines = self.activation(node)
        p = len(a)
        if node.mode == "maximum":
            lines.append("{ int c = 0; double best = " + a[0] + ";")
            lines += [f"  if ({a[c]} > best) {{ best = {a[c]}; c = {c}; }}" for c in range(1, p)]
            lines.append(f"  {activity} = {iota} * best;")
            for target, values in [(rating, r)] + list(zip(out, zip(*v, strict=True),
                                                             strict=True)):
                choice = values[-1]
                for c in range(p - 2, -1, -1):
                    choice = f"c == {c} ? {values[c]} : {choice}"
                lines.append(f"  {target} = {choice};")
            return lines + ["}"]
        columns = list(zip(out, zip(*v, strict=True), strict=True))
        # With no active channel both weighted modes rate the mean; weighted_sum outputs 0.
        idle = [f"    {activity} = 0.0; {rating} = ({' + '.join(r)}) / {p}.0;"]
        if node.mode == "weighted_average":
            idle += [f"    {o} = ({' + '.join(col)}) / {p}.0;" for o, col in columns]
            lines += [f"{{ const double t = {' + '.join(a)};", "  if (t == 0.0) {", *idle,
                      "  } else {", f"    {activity} = {iota} * ({_dot(a, a)}) / t;",
                      f"    {rating} = ({_dot(a, r)}) / t;"]
            lines += [f"    {o} = ({_dot(a, col)}) / t;" for o, col in columns]
            return lines + ["  }", "}"]
        assert node.mode == "weighted_sum", node.mode
        best = "0.0"
        for x in a:
            best = f"std::max({best}, {x})"
        idle += [f"    {o} = 0.0;" for o in out]
        lines += [f"{{ const double b = {best};", "  if (b == 0.0) {", *idle, "  } else {",
                  f"    {activity} = {iota} * std::min(({_dot(a, a)}) / b, 1.0);",
                  f"    {rating} = ({_dot(a, r)}) / ({' + '.join(a)});"]
        lines += [f"    {o} = ({_dot(a, col)}) / b;" for o, col in columns]
        return lines + ["  }", "}"]

    def module(self, node: ModuleIR) -> list[str]:
        signature = registry.signature(node.skill)
        assert signature is not None and signature.cpp_class and signature.cpp_header
        if signature.cpp_header not in self.headers:
            self.headers.append(signature.cpp_header)
        ident = f"m{len(self.modules)}"
        sizes = "".join(f", {value}" for _, value in node.sizes)
        cls = f"{signature.cpp_class}<double{sizes}>"
        self.modules.append(f"static {cls} {ident};")
        for param in node.params:
            element = "" if param.element is None else f"[{param.element}]"
            self.configure.append(f"{ident}.params.{param.name}{element} = "
                                  f"p[{self.params[param.key]}];")
        self.configure.append(f"{ident}.reset();")
        lines = [f"typename {cls}::Inputs si{{}};"]
        lines += [f"si[{k}] = {self.ref(ref)};" for k, (_, ref) in enumerate(node.inputs)]
        lines += [f"typename {cls}::Outputs so{{}};",
                  f"{ident}.step(si, {_number(self.ir.dt * node.every)}, so);"]
        lines += [f"{self.signal(f'{node.name}.{o}')} = so[{k}];"
                  for k, o in enumerate(node.outputs)]
        if node.every == 1:
            return lines
        return [f"if (cycle % {node.every} == 0) {{"] + lines + ["}"]

    def node(self, name: str) -> list[str]:
        node = self.ir.node(name)
        if isinstance(node, ExpressionBehaviour):
            body = self.expression_behaviour(node)
        elif isinstance(node, SkillBehaviour):
            body = self.skill(node)
        elif isinstance(node, FusionBehaviour):
            body = self.fusion(node)
        else:
            assert isinstance(node, ModuleIR), f"no hand-written form of {name}"
            body = self.module(node)
        return ["{"] + ["  " + line for line in body] + ["}"]


def _dot(xs, ys) -> str:
    return " + ".join(f"{x} * {y}" for x, y in zip(xs, ys, strict=True))


def _number(value: float) -> str:
    if value != value:
        return "NAN"
    if value in (math.inf, -math.inf):
        return "HUGE_VAL" if value > 0 else "(-HUGE_VAL)"
    text = repr(float(value))
    return f"({text})" if text.startswith("-") else text if "." in text or "e" in text \
        else text + ".0"


def _call(func: str, args: list[str]) -> str:
    if func in _LIBM:
        return f"{_LIBM[func]}({', '.join(args)})"
    if func in ("min", "max"):
        text = args[0]
        for arg in args[1:]:
            text = f"std::{func}({text}, {arg})"
        return text
    if func == "select":
        return f"({args[0]} ? {args[1]} : {args[2]})"
    if func == "clamp":
        return f"std::min(std::max({args[0]}, {args[1]}), {args[2]})"
    if func == "ramp":
        return f"std::min(std::max(({args[0]} - {args[1]}) / ({args[2]} - {args[1]}), 0.0), 1.0)"
    if func == "sigmoid":
        return f"(0.5 - 0.5 * std::cos(3.141592653589793 * {_call('ramp', args)}))"
    if func == "hypot":
        return f"std::sqrt({args[0]} * {args[0]} + {args[1]} * {args[1]})"
    if func == "wrap_angle":
        return (f"({args[0]} - 6.283185307179586 * std::floor(({args[0]} + 3.141592653589793)"
                " / 6.283185307179586))")
    raise ValueError(f"no hand-written form of {func}")


def hand_written_program(ir: NetworkIR) -> tuple[str, tuple[str, ...]]:
    """The C++ program of `ir`'s cycle with the bench's timing `main`, and the headers it needs.

    The program reads input rows on stdin and prints the best nanoseconds per cycle, as the
    generated controller's bench program does.
    """
    writer = _Writer(ir)
    body = []
    for name in ir.order:
        body += writer.node(name)
    finish = [f"x[{slot}] = {writer.ref(_undelayed(ref))};" for slot, ref in writer.delays.items()]
    output = writer.ref(ir.outputs[0].ref) if ir.outputs else "0.0"
    includes = ["<algorithm>", "<chrono>", "<cmath>", "<cstdio>", "<cstdlib>", "<vector>"]
    includes += [f'"{header}"' for header in writer.headers]
    text = "\n".join(
        [f"#include {header}" for header in includes]
        + [f"static double in[{max(1, len(writer.inputs))}];",
           f"static double p[{max(1, len(ir.params))}] = {{"
           + ", ".join(_number(spec.value) for spec in ir.params) + "};",
           f"static double s[{max(1, len(writer.signals))}];",
           f"static double x[{max(1, len(writer.state))}] = {{"
           + ", ".join(_number(v) for v in writer.state_initial) + "};",
           "static long cycle = 0;", *writer.modules,
           "static void reset() {", *("  " + line for line in writer.configure), "}",
           "[[gnu::noinline]] static double step() {", *("  " + line for line in body),
           *("  " + line for line in finish), "  ++cycle;", f"  return {output};", "}",
           _MAIN.replace("INPUTS", str(len(writer.inputs)))])
    return text, tuple(writer.headers)


def _undelayed(ref: Ref) -> Ref:
    return Ref(ref.node, ref.port, ref.kind, ref.pos, ref.text, 0, 0.0, ref.constant, ref.shape,
               ref.index)
