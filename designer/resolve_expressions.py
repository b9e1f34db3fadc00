"""Resolution of expression behaviours: local names, params, state and the typed expressions.

A mixin of the resolver (`ib2c.designer.resolve`). Names visible in an expression are, in this
order of precedence, the behaviour's local inputs, its params, its state, the network's params,
and `iota` and `dt`; `rating` is visible in activity, derived and state expressions, `activity`
in derived and state expressions.
"""

from __future__ import annotations

import keyword
from collections.abc import Callable

from ib2c.designer import vectors as vector_uses
from ib2c.designer.diagnostics import SourcePosition
from ib2c.designer.dimensions import format_unit, handed_on, infer
from ib2c.designer.expressions import (
    FUNCTIONS,
    ExpressionError,
    Name,
    Number,
    Symbol,
    Type,
    parse,
    resolve,
    typecheck,
)
from ib2c.designer.expressions.ast import children
from ib2c.designer.expressions.balance import balance
from ib2c.designer.expressions.functions import REDUCTIONS
from ib2c.designer.ir import ExpressionBehaviour, ExprField, LocalInput, ParamIR, Ref, StateIR
from ib2c.designer.language import BehaviourSpec
from ib2c.designer.loader import locate
from ib2c.designer.scope import Scope, reserved_output
from ib2c.designer.yaml_source import YamlDocument, YScalar

ANGLE_HINT = ("pass an angle in [rad]: scale the argument into one (`d / radius` with "
              "`radius` in [m]), or correct the unit declared")
RESERVED_NAMES = frozenset({"iota", "rating", "activity", "dt", "pi", "group"})


class ExpressionBuilding:
    """Builds `ExpressionBehaviour` nodes; expects a `params` list and `scalar_param`."""

    params: list[ParamIR]
    scalar_param: Callable[..., float | None]  # the resolver's: a param's one number

    def expression_behaviour(self, use, scope, name, behaviour: BehaviourSpec, common
                             ) -> ExpressionBehaviour | None:
        """A behaviour written with expressions."""
        root = use.document.root
        q = common["name"]
        where = ("behaviours", name)
        locals_: dict[str, Symbol] = {}
        inputs: list[LocalInput] = []
        vectors: dict[str, tuple[Symbol, Ref]] = {}
        failed = False
        for local, spec in behaviour.inputs.items():
            pos = locate(root, (*where, "inputs", local))
            key_pos = locate(root, (*where, "inputs", local), key=True)
            if local in RESERVED_NAMES:
                scope.error(key_pos, "E210", f"`{local}` is reserved and cannot name an input")
                failed = True
                continue
            if unusable_name(local):
                scope.error(key_pos, "E210", f"`{local}` {unusable_name(local)} and cannot name "
                            "an input", hint=f"rename it, e.g. `{local}_value`")
                failed = True
                continue
            ref = scope.resolve(spec, pos)
            symbol = Symbol("input", f"{q}.input.{local}")
            if ref is not None and ref.shape:
                # A vector is read element by element; only the elements used become inputs.
                vectors[local] = (symbol, ref)
                continue
            # Declared even when its source is unknown, so its uses raise no second error.
            locals_[local] = symbol
            if ref is None:
                failed = True
                continue
            inputs.append(LocalInput(local, ref, symbol))
        params: list[ParamIR] = []
        for pname, pspec in behaviour.params.items():
            key_pos = locate(root, (*where, "params", pname), key=True)
            if pname in locals_ or pname in RESERVED_NAMES or unusable_name(pname):
                if pname in locals_:
                    message, hint = f"param `{pname}` clashes with an input", None
                else:
                    why = "is reserved" if pname in RESERVED_NAMES else unusable_name(pname)
                    message = f"`{pname}` {why} and cannot name a param"
                    hint = f"rename it, e.g. `{pname}_value`"
                scope.error(key_pos, "E210", message, hint=hint)
                failed = True
                continue
            value = self.scalar_param(scope, pspec, locate(root, (*where, "params", pname)),
                                      pname)
            if value is None:
                failed = True
                # declared anyway, so its uses raise no second error
                locals_[pname] = Symbol("param", f"{q}.{pname}")
                continue
            ir = ParamIR(f"{q}.{pname}", pname, value, pspec.range,
                         locate(root, (*where, "params", pname)), pspec.unit)
            params.append(ir)
            self.params.append(ir)
            locals_[pname] = Symbol("param", ir.key)
        state_symbols: dict[str, Symbol] = {}
        for sname in behaviour.state:
            key_pos = locate(root, (*where, "state", sname), key=True)
            if sname in locals_ or sname in RESERVED_NAMES or unusable_name(sname):
                scope.error(key_pos, "E210", f"state `{sname}` clashes with another name")
                failed = True
                continue
            state_symbols[sname] = Symbol("state", f"{q}.state.{sname}")
        locals_.update(state_symbols)
        for pname, pir in scope.params.items():
            locals_.setdefault(pname, Symbol("param", pir.key))
        iota = Symbol("iota", f"{q}.iota")
        rating_symbol = Symbol("rating", f"{q}.target_rating")
        activity_symbol = Symbol("activity", f"{q}.activity")
        dt = Symbol("dt", "dt")
        base = {**locals_, "iota": iota, "dt": dt}
        with_rating = {**base, "rating": rating_symbol}
        with_activity = {**with_rating, "activity": activity_symbol}
        later = {"rating": "activity, derived and state", "activity": "derived and state"}

        # Units of the names, for checking that expressions combine like with like.
        units: dict[Symbol, str | None] = {iota: "1", rating_symbol: "1",
                                           activity_symbol: "1", dt: "s"}
        units.update({local.symbol: scope.unit_of(local.ref) for local in inputs})
        units.update({symbol: scope.unit_of(ref) for symbol, ref in vectors.values()})
        units.update({Symbol("param", p.key): p.unit for p in (*params,
                                                               *scope.params.values())})
        # Where each name's unit is declared, for the note of a unit mismatch.
        origins: dict[Symbol, tuple[SourcePosition, str]] = {}
        for local, ref, symbol in [(i.name, i.ref, i.symbol) for i in inputs] + [
                (local, ref, symbol) for local, (symbol, ref) in vectors.items()]:
            unit = units.get(symbol)
            declared_at = scope.declared_at(ref)
            if unit is not None and declared_at is not None:
                origins[symbol] = (declared_at, scope.origin_note(ref, unit))
            elif unit is not None:
                origins[symbol] = (locate(root, (*where, "inputs", local)),
                                   f"`{local}` reads `{ref.text}`, in [{unit}]")
        for p in (*scope.params.values(), *params):
            if p.unit is not None:
                origins[Symbol("param", p.key)] = (p.pos, f"`{p.name}` is declared in "
                                                          f"[{p.unit}] here")
        fixed = {p.name: p for p in scope.params.values()}
        fixed.update({p.name: p for p in params})
        elements: dict[str, LocalInput] = {}
        by_symbol = {symbol: (local, ref) for local, (symbol, ref) in vectors.items()}

        def element(symbol: Symbol, k: int) -> Name:
            local, ref = by_symbol[symbol]
            name = f"{local}[{k}]"
            if name not in elements:
                element_symbol = Symbol("input", f"{symbol.key}[{k}]")
                elements[name] = LocalInput(name, ref.element(k), element_symbol)
                units[element_symbol] = scope.unit_of(ref)
            return Name(name, symbol=elements[name].symbol)

        def index_of(bound) -> tuple[int | None, str | None]:
            if isinstance(bound, Number):
                return int(bound.value), None
            param = fixed.get(bound.id)
            if param is None:
                return None, f"index '{bound.id}' is not a whole number or a param"
            if param.range is not None or param.value != int(param.value) or param.value < 0:
                return None, (f"index param '{bound.id}' = {param.value:g} must be a whole "
                              "number fixed at build time (no `range`)")
            return int(param.value), None

        vector_table = {local: (symbol, ref.length) for local, (symbol, ref) in vectors.items()}

        def field(loc: tuple, names: dict[str, Symbol]) -> ExprField | None:
            return self.expression(use, scope, loc, names, later, units,
                                   (vector_table, index_of, element), origins)

        outputs = []
        for oname in behaviour.outputs or {}:
            if reserved_output(oname):
                scope.error(locate(root, (*where, "outputs", oname), key=True), "E210",
                            f"`{oname}` is a meta port name and cannot name an output")
                failed = True
                continue
            f = field((*where, "outputs", oname), base)
            failed |= f is None
            if f is not None:
                outputs.append((oname, f))
                # A dimensionless result is mostly a normalisation (`ramp(...)`) that a gain
                # downstream makes physical; only physical units and angles are handed on.
                unit = format_unit(handed_on(infer(f.expr, units.get)[0]))
                if unit is not None and name in scope.declared:
                    scope.declared[name].outputs[oname] = unit
                    scope.declared[name].origins[oname] = (
                        locate(root, (*where, "outputs", oname)), f"{name}.{oname}")
        rating = field((*where, "rating"), base)
        activity = field((*where, "activity"), with_rating)
        derived = []
        for dname in behaviour.derived:
            f = field((*where, "derived", dname), with_activity)
            failed |= f is None
            if f is not None:
                derived.append((dname, f))
        state = []
        for sname, sspec in behaviour.state.items():
            if sname not in state_symbols:
                continue
            f = field((*where, "state", sname, "next"), with_activity)
            failed |= f is None
            if f is not None:
                state.append(StateIR(sname, state_symbols[sname], sspec.init, f, sspec.range,
                                     locate(root, (*where, "state", sname), key=True)))
        if failed or rating is None or activity is None:
            return None
        inputs += elements.values()
        symbols = (("iota", iota), ("rating", rating_symbol), ("activity", activity_symbol),
                   ("dt", dt))
        return ExpressionBehaviour(**common, inputs=tuple(inputs), params=tuple(params),
                                   outputs=tuple(outputs), rating=rating, activity=activity,
                                   derived=tuple(derived), state=tuple(state), symbols=symbols)

    def expression(self, use, scope: Scope, loc: tuple, names: dict[str, Symbol],
                   later: dict[str, str],
                   units: dict[Symbol, str | None] | None = None,
                   vectors: tuple | None = None,
                   origins: dict[Symbol, tuple[SourcePosition, str]] | None = None
                   ) -> ExprField | None:
        """Parse, resolve and type-check the expression at `loc` of the document.

        `vectors` is (vector inputs, index evaluation, element naming) of the behaviour
        (`ib2c.designer.vectors`); the field's tree has its vector uses expanded to scalars.
        `origins` says where the unit of a name is declared, for a unit mismatch's notes.
        """
        root = use.document.root
        node = _node_at(use.document, loc)
        pos = locate(root, loc)
        text = str(node.value if node is not None and not isinstance(node.value, str)
                   else (node.text if node is not None else ""))
        if node is not None and not isinstance(node.value, str):
            text = node.text
        offset = 1 if node is not None and node.quoted else 0

        def at(error: ExpressionError) -> SourcePosition:
            if node is not None and "\n" in node.text:
                return pos
            return pos.shifted(offset + error.start, max(1, error.end - error.start))

        try:
            tree = balance(parse(text))
        except ExpressionError as error:
            scope.error(at(error), error.code, error.message, error.hint)
            return None
        if vectors is not None and not vectors[0] and not _may_use_vectors(text):
            vectors = None  # nothing to bind or expand: both would hand the tree on as it is
        if vectors is not None:
            tree, vector_errors = vector_uses.bind(tree, vectors[0], vectors[1])
            for problem in vector_errors:
                scope.error(at(problem), problem.code, problem.message, problem.hint)
            if vector_errors:
                return None
        resolved, errors = resolve(tree, names.get, known_names=sorted(names))
        for problem in errors:
            hint = problem.hint
            word = text[problem.start:problem.end]
            if word in later:
                hint = f"`{word}` is only available in {later[word]} expressions"
            scope.error(at(problem), problem.code, problem.message, hint)
        if errors:
            return None
        kind, type_errors = typecheck(resolved)
        for problem in type_errors:
            scope.error(at(problem), problem.code, problem.message, problem.hint)
        if type_errors:
            return None
        if kind is not Type.REAL:
            scope.error(pos, "E207", "this expression is a condition, not a number",
                        hint="use select(CONDITION, VALUE_IF_TRUE, VALUE_IF_FALSE)")
            return None
        if units is not None:
            _, collisions = infer(resolved, units.get)
            for part, message in collisions:
                span = ExpressionError(message, part.start, part.end, "E208")  # type: ignore[attr-defined]
                notes = tuple(dict.fromkeys(
                    (where.file, where.line, where.column, text)
                    for symbol in _names_in(part) if symbol in (origins or {})
                    for where, text in [(origins or {})[symbol]]))
                scope.error(at(span), "E208", f"unit mismatch: {message}", related=notes,
                            hint=ANGLE_HINT if "takes an angle" in message else
                            "convert one side (a gain param with a unit, such as "
                            "`{value: 0.5, unit: m/rad}`), or correct the unit declared")
            if collisions:
                return None
        if vectors is not None:
            resolved = vector_uses.expand(resolved, vectors[2])
        return ExprField(resolved, text, pos)


def _may_use_vectors(text: str) -> bool:
    """Whether a tree parsed from `text` can hold a subscript or a reduction.

    The parser makes a subscript only at a '[' and a reduction only at a reduction's name, so
    a text without either has none; with no vector inputs either, `vectors.bind` reports
    nothing in such a tree and, like `vectors.expand`, returns it unchanged.

    >>> _may_use_vectors("min(a, b) + c"), _may_use_vectors("v[3]"), _may_use_vectors("max_of(v)")
    (False, True, True)
    """
    return "[" in text or any(name in text for name in REDUCTIONS)


def unusable_name(name: str) -> str | None:
    """Why `name` cannot appear in an expression (`is a keyword`, `names a function`), or None.

    >>> unusable_name("and"), unusable_name("min"), unusable_name("d_stop")
    ('is a keyword', 'names a function', None)
    """
    if keyword.iskeyword(name) or name in ("and", "or", "not"):
        return "is a keyword"
    if name in FUNCTIONS:
        return "names a function"
    return None


def _names_in(expr) -> list[Symbol]:
    """The symbols `expr` reads, in the order they are written."""
    if isinstance(expr, Name):
        return [expr.symbol] if expr.symbol is not None else []
    return [symbol for child in children(expr) for symbol in _names_in(child)]


def _node_at(document: YamlDocument, loc: tuple) -> YScalar | None:
    node = document.root
    for element in loc:
        getter = getattr(node, "get", None)
        if getter is None:
            return None
        node = getter(element)
        if node is None:
            return None
    return node if isinstance(node, YScalar) else None
