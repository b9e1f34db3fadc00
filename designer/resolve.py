"""Resolution: a loaded network file (and the group files it uses) → one `NetworkIR`.

Groups are expanded into qualified members, references resolved to `Ref`s, expressions parsed,
resolved and type-checked, params given their final values, and the schedule computed. Every
problem becomes a diagnostic with the position of the YAML node it concerns; the IR is only
produced when there is no error.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from ib2c.designer import schedule
from ib2c.designer.diagnostics import Diagnostic, DiagnosticError, SourcePosition
from ib2c.designer.expressions import (
    ExpressionError,
    Symbol,
    Type,
    parse,
    resolve,
    typecheck,
)
from ib2c.designer.ir import (
    Channel,
    ExpressionBehaviour,
    ExprField,
    FusionBehaviour,
    GroupNode,
    InputIR,
    LocalInput,
    ModuleIR,
    NetworkIR,
    Node,
    OutputIR,
    ParamIR,
    Ref,
    SignalKind,
    SkillBehaviour,
    StateIR,
)
from ib2c.designer.language import BehaviourSpec, ModuleSpec, NetworkSpec, ParamSpec, RefSpec
from ib2c.designer.loader import locate, validate
from ib2c.designer.scope import Declared, Scope, reserved_output
from ib2c.designer.units import same_unit
from ib2c.designer.yaml_source import YamlDocument, YScalar, read_file
from ib2c.library import registry
from ib2c.library.signature import SkillKind

RESERVED_NAMES = frozenset({"iota", "rating", "activity", "dt", "pi", "group"})


@dataclass
class BuildResult:
    """What resolution produced: the IR when there was no error, and every diagnostic."""

    ir: NetworkIR | None
    diagnostics: list[Diagnostic]
    documents: dict[str, YamlDocument] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when there is no error."""
        return self.ir is not None


@dataclass
class _Use:
    """One use of a file: the document, its spec and how it is bound into its parent."""

    spec: NetworkSpec
    document: YamlDocument
    path: Path
    chain: tuple[Path, ...]


def build(path: Path | str, shown: str | None = None) -> BuildResult:
    """Load, validate and resolve the network at `path` into its IR."""
    return _Builder().build(Path(path), shown if shown is not None else str(path))


class _Builder:
    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []
        self.nodes: list[Node] = []
        self.params: list[ParamIR] = []
        self.documents: dict[str, YamlDocument] = {}
        self.sources: dict[str, str] = {}
        self.loaded: dict[Path, tuple[NetworkSpec, YamlDocument] | None] = {}

    # -- loading -------------------------------------------------------------------------
    def load(self, path: Path, shown: str) -> tuple[NetworkSpec, YamlDocument] | None:
        key = path.resolve()
        if key in self.loaded:
            return self.loaded[key]
        try:
            document = read_file(path, shown)
            self.documents[shown] = document
            spec = validate(document)
        except DiagnosticError as exc:
            self.diagnostics.extend(exc.diagnostics)
            self.loaded[key] = None
            return None
        self.sources.setdefault(shown, document.sha256)
        self.loaded[key] = (spec, document)
        return self.loaded[key]

    def build(self, path: Path, shown: str) -> BuildResult:
        loaded = self.load(path, shown)
        if loaded is None:
            return BuildResult(None, self.diagnostics, self.documents)
        spec, document = loaded
        use = _Use(spec, document, path, (path.resolve(),))
        inputs = [self._input(name, s, document) for name, s in spec.inputs.items()]
        uses_group = any(b.stimulation.source == "group" for b in spec.behaviours.values())
        bindings = {i.name: Ref(None, i.name, SignalKind.ACTIVITY_INPUT if i.kind == "activity"
                                else SignalKind.SENSOR, i.pos, i.name) for i in inputs}
        group_ref = None
        if uses_group and "group" not in spec.inputs:
            pos = SourcePosition(shown, 1, 1)
            inputs.append(InputIR("group", "activity", None, None, pos,
                                  "the group's stimulation when the group runs on its own",
                                  implicit=True))
            group_ref = Ref(None, "group", SignalKind.ACTIVITY_INPUT, pos, "group")
        units = {name: s.unit for name, s in spec.inputs.items()}
        scope = self.expand(use, "", bindings, units, {}, group_ref, ())
        outputs = []
        for name, out in spec.outputs.items():
            pos = locate(document.root, ("outputs", name, "from")) if isinstance(
                document.root.plain().get("outputs", {}).get(name), dict) else locate(
                document.root, ("outputs", name))
            ref = scope.resolve(out.source, pos)
            if ref is None:
                continue
            self.check_unit(scope, ref, out.unit, pos, f"network output `{name}`")
            outputs.append(OutputIR(name, ref, out.unit, locate(document.root, ("outputs", name),
                                                                   key=True)))
        self.diagnostics.extend(scope.diagnostics)
        if spec.interface is not None:
            self.check_characteristic(use, scope, standalone=True)
            self.diagnostics.extend(scope.diagnostics[len(scope.diagnostics):])
        graph = schedule.dependency_graph(self.nodes)
        self.diagnostics.extend(schedule.algebraic_loops(self.nodes, graph))
        diagnostics = sorted(self.diagnostics, key=Diagnostic.sort_key)
        if any(d.is_error for d in diagnostics):
            return BuildResult(None, diagnostics, self.documents)
        ir = NetworkIR(
            name=spec.network, file=shown, sha256=document.sha256,
            sources=tuple(self.sources.items()), dt=spec.dt, inputs=tuple(inputs),
            params=tuple(self.params), nodes=tuple(self.nodes), outputs=tuple(outputs),
            schedule=schedule.generations(self.nodes, graph), doc=spec.doc,
            robot=_relative(shown, spec.robot) if spec.robot else None)
        return BuildResult(ir, diagnostics, self.documents)

    def _input(self, name: str, spec, document: YamlDocument) -> InputIR:
        pos = locate(document.root, ("inputs", name), key=True)
        return InputIR(name, spec.kind, spec.unit, spec.range, pos, spec.doc)

    # -- one use of a file ---------------------------------------------------------------
    def expand(self, use: _Use, prefix: str, bindings: dict[str, Ref],
               units: dict[str, str | None], overrides: dict[str, tuple[ParamSpec, SourcePosition]],
               group_stimulation: Ref | None, group_inhibition: tuple[Ref, ...]) -> Scope:
        spec, document = use.spec, use.document
        scope = Scope(document.file, prefix, dict(bindings), dict(units),
                      group_stimulation=group_stimulation, group_inhibition=group_inhibition)
        root = document.root
        for name, param in spec.params.items():
            pos = locate(root, ("params", name))
            value, range_, at = param.value, param.range, pos
            if name in overrides:
                override, at = overrides[name]
                value = override.value
                range_ = override.range if override.range is not None else param.range
                if range_ is not None and not range_[0] <= value <= range_[1]:
                    scope.error(at, "E106", f"value {value} for `{name}` lies outside its "
                                f"declared range {list(range_)}")
            ir = ParamIR(prefix + name, name, value, range_, at, param.unit)
            scope.params[name] = ir
            self.params.append(ir)
        for name, (_, at) in overrides.items():
            if name not in spec.params:
                scope.error(at, "E205", f"the group has no param `{name}`",
                            hint=_suggest_text(name, list(spec.params)))
        self.declare(use, scope)
        for name, module in spec.sensing.items():
            self.module(use, scope, "sensing", name, module)
        for name, behaviour in spec.behaviours.items():
            self.behaviour(use, scope, name, behaviour)
        for name, module in spec.actuation.items():
            self.module(use, scope, "actuation", name, module)
        return scope

    def declare(self, use: _Use, scope: Scope) -> None:
        spec = use.spec
        for section, modules in (("sensing", spec.sensing), ("actuation", spec.actuation)):
            for name, module in modules.items():
                signature = registry.signature(module.skill)
                outputs = {p.name: p.unit for p in signature.outputs} if signature else {}
                scope.declared[name] = Declared(name, section, outputs)
        for name, behaviour in spec.behaviours.items():
            if name in scope.declared:
                pos = locate(use.document.root, ("behaviours", name), key=True)
                scope.error(pos, "E210", f"`{name}` names both a module and a behaviour")
            form = behaviour.form
            if form == "expression":
                outputs = {o: None for o in (behaviour.outputs or {})}
                derived = tuple(behaviour.derived)
            elif form == "skill":
                signature = registry.signature(behaviour.skill or "")
                outputs = {p.name: p.unit for p in signature.outputs} if signature else {}
                derived = signature.derived if signature else ()
            elif form == "fusion":
                outputs, derived = {o: None for o in (behaviour.fuse or [])}, ()
            else:
                child = self.child(use, name, behaviour, report=False)
                outputs = {o: s.unit for o, s in child.spec.outputs.items()} if child else {}
                derived = ()
            scope.declared[name] = Declared(name, "group" if form == "group" else "behaviour",
                                            outputs, derived)

    def child(self, use: _Use, name: str, behaviour: BehaviourSpec,
              report: bool = True) -> _Use | None:
        """Load the group file a behaviour names (cycle and existence checked)."""
        assert behaviour.group is not None
        pos = locate(use.document.root, ("behaviours", name, "group"))
        path = use.path.parent / behaviour.group
        shown = _relative(use.document.file, behaviour.group)
        if path.resolve() in use.chain:
            if report:
                chain = " → ".join(p.name for p in (*use.chain, path.resolve()))
                self.diagnostics.append(pos.diagnostic(
                    "E304", f"group `{name}` includes itself: {chain}",
                    hint="a group cannot contain itself, directly or through other groups"))
            return None
        if not path.is_file():
            if report:
                self.diagnostics.append(pos.diagnostic(
                    "E303", f"group file `{behaviour.group}` not found (looked for {shown})",
                    hint="group paths are relative to the file that uses them"))
            return None
        if path.resolve() in self.loaded and self.loaded[path.resolve()] is None:
            return None
        loaded = self.load(path, shown)
        if loaded is None:
            if report:
                self.diagnostics.append(pos.diagnostic(
                    "E303", f"group file `{behaviour.group}` has errors (reported above)"))
            return None
        return _Use(loaded[0], loaded[1], path, (*use.chain, path.resolve()))

    # -- nodes ---------------------------------------------------------------------------
    def meta(self, use: _Use, scope: Scope, name: str, behaviour: BehaviourSpec
             ) -> tuple[Ref, tuple[Ref, ...]] | None:
        root = use.document.root
        stim_pos = locate(root, ("behaviours", name, "stimulation"))
        if isinstance(root.plain()["behaviours"][name]["stimulation"], dict):
            stim_pos = locate(root, ("behaviours", name, "stimulation", "from"))
        stimulation = scope.resolve(behaviour.stimulation, stim_pos, allow_group=True)
        if stimulation is not None and stimulation.kind is SignalKind.CONSTANT:
            value = stimulation.constant
            if value is None or not 0.0 <= value <= 1.0:
                scope.error(stim_pos, "E106", f"a constant stimulation must lie in [0, 1], "
                            f"not {value}")
        inhibition = []
        for k, spec in enumerate(behaviour.inhibition):
            ref = scope.resolve(spec, locate(root, ("behaviours", name, "inhibition", k)))
            if ref is not None:
                inhibition.append(ref)
        if behaviour.stimulation.source == "group":
            inhibition.extend(scope.group_inhibition)
        if stimulation is None:
            return None
        return stimulation, tuple(inhibition)

    def behaviour(self, use: _Use, scope: Scope, name: str, behaviour: BehaviourSpec) -> None:
        meta = self.meta(use, scope, name, behaviour)
        qualified = scope.qualified(name)
        pos = locate(use.document.root, ("behaviours", name), key=True)
        group = scope.prefix[:-1] or None
        form = behaviour.form
        if form == "group":
            self.group(use, scope, name, behaviour, meta, pos)
            return
        if meta is None:
            return
        stimulation, inhibition = meta
        common = dict(name=qualified, pos=pos, group=group, doc=behaviour.doc,
                      stimulation=stimulation, inhibition=inhibition)
        if form == "fusion":
            node = self.fusion(use, scope, name, behaviour, common)
        elif form == "skill":
            node = self.skill_behaviour(use, scope, name, behaviour, common)
        else:
            node = self.expression_behaviour(use, scope, name, behaviour, common)
        if node is not None:
            self.nodes.append(node)

    def fusion(self, use, scope, name, behaviour, common) -> FusionBehaviour | None:
        root = use.document.root
        channels: list[Channel] = []
        seen: set[str] = set()
        fuse = tuple(behaviour.fuse or ())
        if not behaviour.channels:
            scope.error(locate(root, ("behaviours", name, "channels")), "E306",
                        f"fusion behaviour `{name}` has no channels")
        for k, spec in enumerate(behaviour.channels or ()):
            pos = locate(root, ("behaviours", name, "channels", k))
            ref = scope.resolve(spec, pos)
            if ref is None:
                continue
            if ref.kind not in (SignalKind.ACTIVITY, SignalKind.DERIVED) or ref.node is None:
                scope.error(pos, "E306", f"channel `{ref.text}` is not a behaviour",
                            hint="a channel is a behaviour B or one of its derived activities "
                                 "B.derived.NAME")
                continue
            if ref.text in seen:
                scope.error(pos, "E306", f"channel `{ref.text}` appears twice")
                continue
            seen.add(ref.text)
            local = ref.node[len(scope.prefix):]
            declared = scope.declared[local]
            missing = [f for f in fuse if f not in declared.outputs]
            if missing:
                scope.error(pos, "E302", f"channel `{local}` has no output "
                            f"{', '.join(f'`{m}`' for m in missing)} to fuse",
                            hint=f"every channel of `{name}` must provide "
                                 f"{', '.join(fuse)}")
                continue
            rating = Ref(ref.node, "target_rating", SignalKind.TARGET_RATING, pos, ref.text,
                         ref.delay, ref.init)
            values = tuple(Ref(ref.node, f, SignalKind.CONTROL, pos, ref.text, ref.delay,
                               ref.init) for f in fuse)
            channels.append(Channel(ref.node, ref, rating, values))
        if not channels:
            return None
        return FusionBehaviour(**common, mode=behaviour.fusion or "maximum",
                               channels=tuple(channels), fuse=fuse)

    def bind_ports(self, use, scope, where: tuple, signature, given: dict[str, RefSpec]
                   ) -> tuple[tuple[str, Ref], ...] | None:
        root = use.document.root
        owner_pos = locate(root, where, key=True)
        bound: list[tuple[str, Ref]] = []
        ok = True
        ports = {p.name: p for p in signature.inputs}
        for port_name in given:
            if port_name not in ports:
                scope.error(locate(root, (*where, "inputs", port_name), key=True), "E203",
                            f"skill `{signature.name}` has no input `{port_name}`",
                            hint=_suggest_text(port_name, list(ports)))
                ok = False
        for port in signature.inputs:
            if port.name not in given:
                scope.error(owner_pos, "E202", f"input `{port.name}` of skill "
                            f"`{signature.name}` is not connected",
                            hint=f"add `inputs: {{{port.name}: REF}}` [{port.unit}]")
                ok = False
                continue
            pos = locate(root, (*where, "inputs", port.name))
            ref = scope.resolve(given[port.name], pos)
            if ref is None:
                ok = False
                continue
            self.check_unit(scope, ref, port.unit, pos, f"input `{port.name}`")
            bound.append((port.name, ref))
        return tuple(bound) if ok else None

    def skill_params(self, use, scope, where: tuple, signature, given: dict[str, ParamSpec],
                     qualified: str) -> tuple[ParamIR, ...]:
        root = use.document.root
        params = []
        for name in given:
            if signature.param(name) is None:
                scope.error(locate(root, (*where, "params", name), key=True), "E205",
                            f"skill `{signature.name}` has no param `{name}`",
                            hint=_suggest_text(name, [p.name for p in signature.params]))
        for param in signature.params:
            spec = given.get(param.name)
            if spec is None:
                pos = locate(root, where, key=True)
                ir = ParamIR(f"{qualified}.{param.name}", param.name, param.default, None,
                             pos, param.unit)
            else:
                pos = locate(root, (*where, "params", param.name))
                if not param.admits(spec.value):
                    scope.error(pos, "E106", f"param `{param.name}` = {spec.value} lies outside "
                                f"the skill's range {list(param.range or ())}")
                ir = ParamIR(f"{qualified}.{param.name}", param.name, spec.value, spec.range,
                             pos, param.unit)
            params.append(ir)
            self.params.append(ir)
        return tuple(params)

    def signature_of(self, use, scope, where: tuple, skill: str, kind: SkillKind):
        signature = registry.signature(skill)
        pos = locate(use.document.root, (*where, "skill"))
        if signature is None:
            scope.error(pos, "E204", f"unknown skill `{skill}`",
                        hint=_suggest_text(skill, registry.names()) or
                        "`ib2c skills` lists the library's skills")
            return None
        if signature.kind is not kind:
            scope.error(pos, "E212", f"skill `{skill}` is a {signature.kind.value} skill, "
                        f"not a {kind.value} one")
            return None
        return signature

    def skill_behaviour(self, use, scope, name, behaviour, common) -> SkillBehaviour | None:
        where = ("behaviours", name)
        signature = self.signature_of(use, scope, where, behaviour.skill, SkillKind.BEHAVIOUR)
        if signature is None:
            return None
        inputs = self.bind_ports(use, scope, where, signature, behaviour.inputs)
        params = self.skill_params(use, scope, where, signature, behaviour.params,
                                   common["name"])
        if inputs is None:
            return None
        return SkillBehaviour(**common, skill=signature.name, inputs=inputs, params=params,
                              outputs=signature.output_names, derived=signature.derived)

    def module(self, use, scope, section: str, name: str, module: ModuleSpec) -> None:
        where = (section, name)
        kind = SkillKind.SENSING if section == "sensing" else SkillKind.ACTUATION
        signature = self.signature_of(use, scope, where, module.skill, kind)
        if signature is None:
            return
        inputs = self.bind_ports(use, scope, where, signature, module.inputs)
        qualified = scope.qualified(name)
        params = self.skill_params(use, scope, where, signature, module.params, qualified)
        if inputs is None:
            return
        self.nodes.append(ModuleIR(
            name=qualified, pos=locate(use.document.root, where, key=True),
            group=scope.prefix[:-1] or None, doc=module.doc, section=section,
            skill=signature.name, inputs=inputs, params=params,
            outputs=signature.output_names, every=module.every))

    def expression_behaviour(self, use, scope, name, behaviour: BehaviourSpec, common
                             ) -> ExpressionBehaviour | None:
        root = use.document.root
        q = common["name"]
        where = ("behaviours", name)
        locals_: dict[str, Symbol] = {}
        inputs: list[LocalInput] = []
        failed = False
        for local, spec in behaviour.inputs.items():
            pos = locate(root, (*where, "inputs", local))
            key_pos = locate(root, (*where, "inputs", local), key=True)
            if local in RESERVED_NAMES:
                scope.error(key_pos, "E210", f"`{local}` is reserved and cannot name an input")
                failed = True
                continue
            ref = scope.resolve(spec, pos)
            if ref is None:
                failed = True
                continue
            symbol = Symbol("input", f"{q}.input.{local}")
            locals_[local] = symbol
            inputs.append(LocalInput(local, ref, symbol))
        params: list[ParamIR] = []
        for pname, pspec in behaviour.params.items():
            key_pos = locate(root, (*where, "params", pname), key=True)
            if pname in locals_ or pname in RESERVED_NAMES:
                scope.error(key_pos, "E210", f"param `{pname}` clashes with "
                            f"{'a reserved name' if pname in RESERVED_NAMES else 'an input'}")
                failed = True
                continue
            ir = ParamIR(f"{q}.{pname}", pname, pspec.value, pspec.range,
                         locate(root, (*where, "params", pname)), pspec.unit)
            params.append(ir)
            self.params.append(ir)
            locals_[pname] = Symbol("param", ir.key)
        state_symbols: dict[str, Symbol] = {}
        for sname in behaviour.state:
            key_pos = locate(root, (*where, "state", sname), key=True)
            if sname in locals_ or sname in RESERVED_NAMES:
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

        def field(loc: tuple, names: dict[str, Symbol]) -> ExprField | None:
            return self.expression(use, scope, loc, names, later)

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
        symbols = (("iota", iota), ("rating", rating_symbol), ("activity", activity_symbol),
                   ("dt", dt))
        return ExpressionBehaviour(**common, inputs=tuple(inputs), params=tuple(params),
                                   outputs=tuple(outputs), rating=rating, activity=activity,
                                   derived=tuple(derived), state=tuple(state), symbols=symbols)

    def expression(self, use: _Use, scope: Scope, loc: tuple, names: dict[str, Symbol],
                   later: dict[str, str]) -> ExprField | None:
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
            tree = parse(text)
        except ExpressionError as error:
            scope.error(at(error), error.code, error.message, error.hint)
            return None
        resolved, errors = resolve(tree, names.get, known_names=sorted(names))
        for error in errors:
            hint = error.hint
            word = text[error.start:error.end]
            if word in later:
                hint = f"`{word}` is only available in {later[word]} expressions"
            scope.error(at(error), error.code, error.message, hint)
        if errors:
            return None
        kind, type_errors = typecheck(resolved)
        for error in type_errors:
            scope.error(at(error), error.code, error.message, error.hint)
        if type_errors:
            return None
        if kind is not Type.REAL:
            scope.error(pos, "E207", "this expression is a condition, not a number",
                        hint="use select(CONDITION, VALUE_IF_TRUE, VALUE_IF_FALSE)")
            return None
        return ExprField(resolved, text, pos)

    def group(self, use, scope, name, behaviour: BehaviourSpec, meta, pos) -> None:
        root = use.document.root
        child = self.child(use, name, behaviour)
        if child is None or meta is None:
            return
        stimulation, inhibition = meta
        qualified = scope.qualified(name)
        characteristic = self.check_characteristic(child, scope, standalone=False, at=pos)
        bindings: dict[str, Ref] = {}
        for input_name, spec in behaviour.inputs.items():
            at = locate(root, ("behaviours", name, "inputs", input_name))
            if input_name not in child.spec.inputs:
                scope.error(locate(root, ("behaviours", name, "inputs", input_name), key=True),
                            "E202", f"group `{name}` has no input `{input_name}`",
                            hint=_suggest_text(input_name, list(child.spec.inputs)))
                continue
            ref = scope.resolve(spec, at)
            if ref is not None:
                self.check_unit(scope, ref, child.spec.inputs[input_name].unit, at,
                                f"group input `{input_name}`")
                bindings[input_name] = ref
        missing = [i for i in child.spec.inputs if i not in behaviour.inputs]
        for input_name in missing:
            scope.error(pos, "E202", f"input `{input_name}` of group `{name}` is not connected",
                        hint=f"add `{input_name}: REF` to its `inputs:`")
        if missing or len(bindings) != len(behaviour.inputs) or characteristic is None:
            return
        overrides = {p: (s, locate(root, ("behaviours", name, "params", p)))
                     for p, s in behaviour.params.items()}
        units = {i: s.unit for i, s in child.spec.inputs.items()}
        index = len(self.nodes)
        inner = self.expand(child, qualified + ".", bindings, units, overrides, stimulation,
                            inhibition)
        outputs = []
        for oname, out in child.spec.outputs.items():
            opos = locate(child.document.root, ("outputs", oname))
            ref = inner.resolve(out.source, opos)
            if ref is not None:
                outputs.append((oname, ref))
        self.diagnostics.extend(inner.diagnostics)
        members = tuple(inner.qualified(m) for m in child.spec.behaviours)
        self.nodes.insert(index, GroupNode(
            name=qualified, pos=pos, group=scope.prefix[:-1] or None, doc=behaviour.doc,
            stimulation=stimulation, inhibition=inhibition, source=child.document.file,
            characteristic=inner.qualified(characteristic), members=members,
            outputs=tuple(outputs)))

    def check_characteristic(self, use: _Use, scope: Scope, *, standalone: bool,
                             at: SourcePosition | None = None) -> str | None:
        spec = use.spec
        root = use.document.root
        if spec.interface is None:
            scope.error(at or root.position, "E305",
                        f"`{use.document.file}` has no `interface: {{characteristic: NAME}}` "
                        "and cannot be used as a group",
                        hint="name the member whose activity and rating are the group's")
            return None
        name = spec.interface.characteristic
        pos = locate(root, ("interface", "characteristic"))
        member = spec.behaviours.get(name)
        if member is None:
            scope.error(pos, "E305", f"characteristic `{name}` is not a behaviour of the group",
                        hint=_suggest_text(name, list(spec.behaviours)))
            return None
        if member.stimulation.source != "group":
            scope.error(pos, "E305", f"characteristic `{name}` must declare `stimulation: group`",
                        hint="otherwise the group's activity could exceed its activation")
            return None
        return name

    def check_unit(self, scope: Scope, ref: Ref, unit: str | None, pos: SourcePosition,
                   what: str) -> None:
        source = scope.unit_of(ref)
        if unit is None or source is None or same_unit(unit, source):
            return
        scope.error(pos, "E208", f"unit mismatch: `{ref.text}` is in [{source}] but {what} "
                    f"expects [{unit}]")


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


def _relative(parent_shown: str, path: str) -> str:
    return os.path.normpath(os.path.join(os.path.dirname(parent_shown), path))


def _suggest_text(name: str, known: list[str]) -> str | None:
    import difflib

    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    return f"did you mean `{close[0]}`?" if close else None
