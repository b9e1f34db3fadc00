"""Resolution: a loaded network file (and the group files it uses) → one `NetworkIR`.

Groups are expanded into qualified members, references resolved to `Ref`s, expressions parsed,
resolved and type-checked, params given their final values, and the schedule computed. Every
problem becomes a diagnostic with the position of the YAML node it concerns; the IR is only
produced when there is no error.
"""

from __future__ import annotations

import difflib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from ib2c.designer import schedule
from ib2c.designer.constants import evaluate
from ib2c.designer.diagnostics import Diagnostic, DiagnosticError, Severity, SourcePosition
from ib2c.designer.fused_units import fused_units
from ib2c.designer.inclusion import Inclusion, with_inclusion
from ib2c.designer.ir import (
    Channel,
    FusionBehaviour,
    GroupNode,
    InputIR,
    ModuleIR,
    NetworkIR,
    Node,
    OutputIR,
    ParamIR,
    Ref,
    SignalKind,
    SkillBehaviour,
)
from ib2c.designer.language import BehaviourSpec, NetworkSpec, ParamSpec
from ib2c.designer.loader import locate, validate
from ib2c.designer.missing_files import missing_file_hint
from ib2c.designer.plain_yaml import dialect_diagnostics
from ib2c.designer.resolve_expressions import ExpressionBuilding
from ib2c.designer.resolve_skills import SkillBinding
from ib2c.designer.robot_values import RobotValues
from ib2c.designer.scope import Declared, Scope, listed, suggest
from ib2c.designer.unit_names import unit_diagnostics
from ib2c.designer.yaml_source import YamlDocument, read_file
from ib2c.library import registry

# A vector is a fixed buffer in every engine and a run records every element of every cycle:
# laser scans have some thousand beams; longer vectors belong to skills, not to the network.
MAX_VECTOR_LENGTH = 65_536
MAX_INPUT_ELEMENTS = 262_144


@dataclass
class BuildResult:
    """What resolution produced: the IR when there was no error, and every diagnostic."""

    ir: NetworkIR | None
    diagnostics: list[Diagnostic]
    documents: dict[str, YamlDocument] = field(default_factory=dict)
    read: dict[str, str] = field(default_factory=dict)
    """Every network and group file read, by resolved path: its bytes' sha256."""
    robot_file: Path | None = None
    """The robot file whose values `robot.PATH` reads, when the network has one."""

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


def build(path: Path | str, shown: str | None = None,
          robot: Path | str | None = None, allow_outside: bool = False) -> BuildResult:
    """Load, validate and resolve the network at `path` into its IR.

    Args:
        path: the network file.
        shown: how diagnostics name it (default: `path`).
        robot: the robot file whose values `robot.PATH` reads (default: the network's
            `robot:`).
        allow_outside: let group files lie outside the network's folder.
    """
    return _Builder(robot, allow_outside).build(Path(path),
                                                shown if shown is not None else str(path))


class _Builder(SkillBinding, ExpressionBuilding):
    def __init__(self, robot: Path | str | None = None, allow_outside: bool = False) -> None:
        self.robot_override = None if robot is None else Path(robot)
        self.allow_outside = allow_outside
        self.root_dir = Path(".").resolve()
        self.robot_values = RobotValues(None)
        self.diagnostics: list[Diagnostic] = []
        self.nodes: list[Node] = []
        self.params: list[ParamIR] = []
        self.documents: dict[str, YamlDocument] = {}
        self.sources: dict[str, str] = {}
        self.loaded: dict[Path, tuple[NetworkSpec, YamlDocument] | None] = {}
        self.included: dict[str, Inclusion] = {}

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
        self.diagnostics.extend(unit_diagnostics(spec, document))
        self.diagnostics.extend(dialect_diagnostics(document))
        self.loaded[key] = (spec, document)
        return self.loaded[key]

    def build(self, path: Path, shown: str) -> BuildResult:
        loaded = self.load(path, shown)
        if loaded is None:
            return BuildResult(None, self.diagnostics, self.documents)
        spec, document = loaded
        try:
            self.root_dir = path.resolve().parent
        except (OSError, RuntimeError):
            self.root_dir = path.absolute().parent
        if self.robot_override is not None:
            self.robot_values = RobotValues(self.robot_override)
        elif spec.robot is not None:
            self.robot_values = RobotValues(path.parent / spec.robot,
                                            _relative(shown, spec.robot))
            self.check_robot_file(path.parent / spec.robot, spec.robot, document)
        use = _Use(spec, document, path, (path.resolve(),))
        inputs = [self._input(name, s, spec, document) for name, s in spec.inputs.items()]
        elements = sum(math.prod(i.shape) for i in inputs)
        if elements > MAX_INPUT_ELEMENTS:
            self.diagnostics.append(locate(document.root, ("inputs",), key=True).diagnostic(
                "E214", f"the inputs have {elements} elements; a network reads at most "
                f"{MAX_INPUT_ELEMENTS} per cycle"))
            return BuildResult(None, sorted(self.diagnostics, key=Diagnostic.sort_key),
                               self.documents)
        uses_group = any(b.stimulation.source == "group" for b in spec.behaviours.values())
        bindings = {i.name: Ref(None, i.name, SignalKind.ACTIVITY_INPUT if i.kind == "activity"
                                else SignalKind.SENSOR, i.pos, i.name, shape=i.shape)
                    for i in inputs}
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
            # `locate` stops at the deepest node that exists: the scalar of `v: REF`, or the
            # `from:` value of `v: {from: REF}`.
            pos = locate(document.root, ("outputs", name, "from"))
            ref = scope.resolve(out.source, pos)
            if ref is None:
                continue
            self.check_unit(scope, ref, out.unit, pos, f"network output `{name}`")
            outputs.append(OutputIR(name, ref, out.unit, locate(document.root, ("outputs", name),
                                                                   key=True)))
        if spec.interface is not None:
            self.check_characteristic(use, scope)
        self.diagnostics.extend(scope.diagnostics)
        self.diagnostics.extend(self.robot_values.diagnostics)
        graph = schedule.dependency_graph(self.nodes)
        self.diagnostics.extend(schedule.algebraic_loops(self.nodes, graph))
        diagnostics = sorted(with_inclusion(self.diagnostics, self.included),
                             key=Diagnostic.sort_key)
        if any(d.is_error for d in diagnostics):
            return BuildResult(None, diagnostics, self.documents)
        ir = NetworkIR(
            name=spec.network, file=shown, sha256=document.sha256,
            sources=tuple(self.sources.items()), dt=spec.dt, inputs=tuple(inputs),
            params=tuple(self.params), nodes=tuple(self.nodes), outputs=tuple(outputs),
            schedule=schedule.generations(self.nodes, graph), doc=spec.doc,
            robot=_relative(shown, spec.robot) if spec.robot else None,
            snapshots=tuple(n.name for n in self.nodes if isinstance(n, ModuleIR | SkillBehaviour)
                            and registry.takes_snapshots(n.skill)))
        read = {str(file): loaded[1].sha256 for file, loaded in self.loaded.items() if loaded}
        robot_file = self.robot_override if self.robot_override is not None else \
            path.parent / spec.robot if spec.robot is not None else None
        return BuildResult(ir, diagnostics, self.documents, read, robot_file)

    def check_robot_file(self, path: Path, written: str, document: YamlDocument) -> None:
        """An E216 at `robot:` when the robot file it names cannot be read."""
        if path.is_file():
            return
        self.robot_values = RobotValues(path, written, missing_reported=True)
        pos = locate(document.root, ("robot",))
        self.diagnostics.append(pos.diagnostic(
            "E216", f"robot file `{written}` not found (looked for {path})",
            hint=missing_file_hint(path, written, "the network file")))

    def _input(self, name: str, spec, network: NetworkSpec, document: YamlDocument) -> InputIR:
        pos = locate(document.root, ("inputs", name), key=True)
        shape: tuple[int, ...] = ()
        if spec.shape is not None:
            length = self.extent(spec.shape[0], network, locate(document.root,
                                                                 ("inputs", name, "shape", 0)))
            shape = (length,) if length is not None else (1,)
        return InputIR(name, spec.kind, spec.unit, spec.range, pos, spec.doc, shape=shape)

    def extent(self, written: int | str, network: NetworkSpec, pos: SourcePosition
               ) -> int | None:
        """The length a `shape:` entry stands for: a literal, a fixed param or a computed value.

        A computed value reads the robot file: `robot.sensors.laser.beams`.
        """
        if isinstance(written, int):
            if written > MAX_VECTOR_LENGTH:
                self.diagnostics.append(pos.diagnostic(
                    "E214", f"{written} elements; a vector has at most {MAX_VECTOR_LENGTH}"))
                return None
            return written
        if written not in network.params:
            value = evaluate(written, pos, self.robot_values)
            if isinstance(value, list):
                self.diagnostics.append(pos.diagnostic(
                    "E214", f"`{written}` is a list, not a number of elements"))
                return None
            what = f"`{written}`"
        else:
            param = network.params.get(written)
            if param is None:
                self.diagnostics.append(pos.diagnostic(
                    "E205", f"unknown param `{written}` as a length",
                    hint=suggest(written, list(network.params))))
                return None
            if param.range is not None:
                self.diagnostics.append(pos.diagnostic(
                    "E214", f"param `{written}` has a range; a length is fixed at build time",
                    hint="drop its `range`"))
                return None
            value = self.param_value(param, pos)
            what = f"param `{written}`"
        if value is None:
            return None
        if not isinstance(value, int | float) or value != int(value) or value < 1:
            self.diagnostics.append(pos.diagnostic(
                "E214", f"{what} = {value} is not a whole number of elements"))
            return None
        if value > MAX_VECTOR_LENGTH:
            self.diagnostics.append(pos.diagnostic(
                "E214", f"{what} = {int(value)} elements; a vector has at most "
                f"{MAX_VECTOR_LENGTH}"))
            return None
        return int(value)

    def param_value(self, spec: ParamSpec, pos: SourcePosition) -> float | list[float] | None:
        """A param's written value, a computed value (robot values) evaluated."""
        if spec.computed is not None:
            return evaluate(spec.computed, pos, self.robot_values)
        return spec.value  # type: ignore[return-value]

    def scalar_param(self, scope: Scope, spec: ParamSpec, pos: SourcePosition,
                     name: str) -> float | None:
        """A param that must be one number: a list is an error."""
        value = self.param_value(spec, pos)
        if isinstance(value, list):
            scope.error(pos, "E213", f"param `{name}` is a number, not a list",
                        hint="only a skill's vector params take lists")
            return None
        if value is not None and not math.isfinite(value):
            scope.error(pos, "E106", f"param `{name}` = {value} must be a finite number",
                        hint="only a skill's params may be infinite (no limit)")
            return None
        if spec.computed is not None and value is not None and spec.range is not None \
                and not spec.range[0] <= value <= spec.range[1]:
            scope.error(pos, "E106", f"`{spec.computed}` = {value} lies outside the range "
                        f"{list(spec.range)} of `{name}`")
        return value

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
            value, range_, at = self.scalar_param(scope, param, pos, name), param.range, pos
            if name in overrides:
                override, at = overrides[name]
                value = self.scalar_param(scope, override, at, name)
                range_ = override.range if override.range is not None else param.range
                if value is not None and range_ is not None and \
                        not range_[0] <= value <= range_[1]:
                    scope.error(at, "E106", f"value {value} for `{name}` lies outside its "
                                f"declared range {list(range_)}")
            if value is None:
                value = 0.0  # reported; declared anyway so its uses raise no second error
            ir = ParamIR(prefix + name, name, value, range_, at, param.unit)
            scope.params[name] = ir
            self.params.append(ir)
        for name, (_, at) in overrides.items():
            if name not in spec.params:
                scope.error(at, "E205", f"the group has no param `{name}`",
                            hint=suggest(name, list(spec.params)))
        self.declare(use, scope)
        for name, module in spec.sensing.items():
            self.module(use, scope, "sensing", name, module)
        for name, behaviour in spec.behaviours.items():
            self.behaviour(use, scope, name, behaviour)
        fused_units(spec, document, scope)
        for name, module in spec.actuation.items():
            self.module(use, scope, "actuation", name, module)
        return scope

    def declare(self, use: _Use, scope: Scope) -> None:
        spec = use.spec
        for section, modules in (("sensing", spec.sensing), ("actuation", spec.actuation)):
            for name, module in modules.items():
                signature = registry.signature(module.skill)
                outputs = {p.name: p.unit for p in signature.outputs} if signature else {}
                # A length that depends on a size is known once the module is resolved.
                shapes = {p.name: (p.shape if all(isinstance(e, int) for e in p.shape)
                                   else None) for p in signature.outputs} if signature else {}
                scope.declared[name] = Declared(name, section, outputs, shapes=shapes)
        for name, behaviour in spec.behaviours.items():
            if name in scope.declared:
                pos = locate(use.document.root, ("behaviours", name), key=True)
                scope.error(pos, "E210", f"`{name}` names both a module and a behaviour")
            form = behaviour.form
            known = True
            if form == "expression":
                outputs = {o: None for o in (behaviour.outputs or {})}
                derived = tuple(behaviour.derived)
            elif form == "skill":
                signature = registry.signature(behaviour.skill or "")
                outputs = {p.name: p.unit for p in signature.outputs} if signature else {}
                derived = signature.derived if signature else ()
                known = signature is not None
            elif form == "fusion":
                outputs, derived = {o: None for o in (behaviour.fuse or [])}, ()
            else:
                child = self.child(use, name, behaviour, report=False)
                outputs = {o: s.unit for o, s in child.spec.outputs.items()} if child else {}
                derived = ()
                known = child is not None
            scope.declared[name] = Declared(name, "group" if form == "group" else "behaviour",
                                            outputs, derived, known=known)

    def child(self, use: _Use, name: str, behaviour: BehaviourSpec,
              report: bool = True) -> _Use | None:
        """Load the group file a behaviour names (cycle and existence checked)."""
        assert behaviour.group is not None
        pos = locate(use.document.root, ("behaviours", name, "group"))
        path = use.path.parent / behaviour.group
        shown = _relative(use.document.file, behaviour.group)
        problem = self.unreadable(path)
        if problem is not None:
            if report:
                self.diagnostics.append(pos.diagnostic(
                    "E303", f"group file `{behaviour.group[:120]}` {problem[0]}", hint=problem[1]))
            return None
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
        self.included.setdefault(shown, (pos.file, pos.line, pos.column))
        loaded = self.load(path, shown)
        if loaded is None:
            if report:
                self.diagnostics.append(pos.diagnostic(
                    "E303", f"group file `{behaviour.group}` has errors (reported above)"))
            return None
        return _Use(loaded[0], loaded[1], path, (*use.chain, path.resolve()))

    def unreadable(self, path: Path) -> tuple[str, str] | None:
        """Why a file a network names may not be read, or None: (problem, hint).

        A group must be a YAML file inside the root network's folder (symbolic links
        followed) unless the caller allows more, so a network cannot make the checker read,
        and quote, a file elsewhere on the machine.
        """
        if path.suffix.lower() not in (".yaml", ".yml"):
            return "is not a YAML file", "group files end in .yaml or .yml"
        try:
            resolved = path.resolve()
        except (OSError, RuntimeError) as error:  # a name too long, a loop of links
            return (f"cannot be opened: {getattr(error, 'strerror', None) or error}",
                    "name a group file of the network's folder")
        if not self.allow_outside and self.root_dir not in resolved.parents:
            return (f"lies outside the network's folder {self.root_dir}",
                    "move it into the folder, or allow it with --allow-outside")
        try:
            resolved.stat()
        except FileNotFoundError:
            return None  # reported as not found, with where it was looked for
        except OSError as error:
            return (f"cannot be opened: {error.strerror or error}",
                    "name a group file of the network's folder")
        return None

    # -- nodes ---------------------------------------------------------------------------
    def meta(self, use: _Use, scope: Scope, name: str, behaviour: BehaviourSpec
             ) -> tuple[Ref, tuple[Ref, ...]] | None:
        root = use.document.root
        stim_pos = locate(root, ("behaviours", name, "stimulation", "from"))
        stimulation = scope.resolve(behaviour.stimulation, stim_pos, allow_group=True)
        if stimulation is not None and stimulation.shape:
            scope.error(stim_pos, "E213", f"stimulation `{stimulation.text}` is a vector of "
                        f"{stimulation.length}; meta signals are numbers")
            stimulation = None
        if stimulation is not None and stimulation.kind is SignalKind.CONSTANT:
            value = stimulation.constant
            if value is None or not 0.0 <= value <= 1.0:
                scope.error(stim_pos, "E106", f"a constant stimulation must lie in [0, 1], "
                            f"not {value}")
        inhibition = []
        for k, spec in enumerate(behaviour.inhibition):
            at = locate(root, ("behaviours", name, "inhibition", k))
            ref = scope.resolve(spec, at)
            if ref is not None and ref.shape:
                scope.error(at, "E213", f"inhibition `{ref.text}` is a vector of {ref.length}; "
                            "meta signals are numbers")
            elif ref is not None:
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
        resolved: list[tuple[SourcePosition, Ref, str, Declared]] = []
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
            if not scope.declared[local].known:
                continue  # its group file or skill is in error, reported there
            resolved.append((pos, ref, local, scope.declared[local]))
        absent = self.absent_fused(root, scope, name, fuse, resolved)
        if len(resolved) == 1 and len(behaviour.channels or ()) == 1:
            scope.diagnostics.append(locate(root, ("behaviours", name, "channels")).diagnostic(
                "W407", f"fusion behaviour `{name}` has one channel, `{resolved[0][2]}`: it "
                "passes that channel through and fuses nothing", severity=Severity.WARNING,
                hint=f"add the other behaviours that provide {', '.join(fuse) or 'the values'} "
                f"as channels, or read `{resolved[0][2]}` directly"))
        for pos, ref, local, declared in resolved:
            missing = [f for f in fuse if f not in declared.outputs and f not in absent]
            if missing:
                scope.error(pos, "E302", f"channel `{local}` has no output "
                            f"{', '.join(f'`{m}`' for m in missing)} to fuse",
                            hint=f"every channel of `{name}` must provide "
                                 f"{', '.join(fuse)}; {_outputs_hint(local, declared, missing)}")
                continue
            if absent:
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

    @staticmethod
    def absent_fused(root, scope: Scope, name: str, fuse: tuple[str, ...],
                     resolved: list[tuple[SourcePosition, Ref, str, Declared]]) -> set[str]:
        """The fused names no channel provides, each an E302 at its `fuse:` entry."""
        if not resolved:
            return set()
        provided = sorted({o for *_, declared in resolved for o in declared.outputs})
        absent = set()
        for k, fused in enumerate(fuse):
            if any(fused in declared.outputs for *_, declared in resolved):
                continue
            absent.add(fused)
            scope.error(locate(root, ("behaviours", name, "fuse", k)), "E302",
                        f"no channel of `{name}` has an output `{fused}` to fuse",
                        hint=suggest(fused, provided) or (
                            f"the channels provide {', '.join(f'`{o}`' for o in provided)}"
                            if provided else "the channels provide no outputs"))
        return absent

    def group(self, use, scope, name, behaviour: BehaviourSpec, meta, pos) -> None:
        root = use.document.root
        child = self.child(use, name, behaviour)
        if child is None or meta is None:
            return
        stimulation, inhibition = meta
        qualified = scope.qualified(name)
        characteristic = self.check_characteristic(child, scope, at=pos)
        bindings: dict[str, Ref] = {}
        for input_name, spec in behaviour.inputs.items():
            at = locate(root, ("behaviours", name, "inputs", input_name))
            if input_name not in child.spec.inputs:
                scope.error(locate(root, ("behaviours", name, "inputs", input_name), key=True),
                            "E202", f"group `{name}` has no input `{input_name}`",
                            hint=suggest(input_name, list(child.spec.inputs))
                            or f"its inputs: {listed(child.spec.inputs)}; a value the group "
                               "reads is declared in its file's `inputs:`")
                continue
            ref = scope.resolve(spec, at)
            if ref is not None:
                self.check_unit(scope, ref, child.spec.inputs[input_name].unit, at,
                                f"group input `{input_name}`")
                declared = child.spec.inputs[input_name].shape
                length = (self.extent(declared[0], child.spec, at) if declared is not None
                          else 1)
                if length is not None and (ref.length != length
                                           or bool(ref.shape) != (declared is not None)):
                    want = f"a vector of {length}" if declared is not None else "a scalar"
                    have = f"a vector of {ref.length}" if ref.shape else "a scalar"
                    scope.error(at, "E213", f"group input `{input_name}` is {want}, but "
                                f"`{ref.text}` is {have}")
                    continue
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
            if ref is not None and ref.shape:
                inner.error(opos, "E213", f"output `{oname}` of a group is a behaviour output "
                            f"and a scalar, but `{ref.text}` is a vector of {ref.length}",
                            hint="pass vectors to the modules of the network that uses the "
                                 "group, or pick an element")
            elif ref is not None:
                outputs.append((oname, ref))
        self.diagnostics.extend(inner.diagnostics)
        members = tuple(inner.qualified(m) for m in child.spec.behaviours)
        self.nodes.insert(index, GroupNode(
            name=qualified, pos=pos, group=scope.prefix[:-1] or None, doc=behaviour.doc,
            stimulation=stimulation, inhibition=inhibition, source=child.document.file,
            characteristic=inner.qualified(characteristic), members=members,
            outputs=tuple(outputs)))

    def check_characteristic(self, use: _Use, scope: Scope,
                             at: SourcePosition | None = None) -> str | None:
        """The characteristic member named by the file's interface, or None (with an E305)."""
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
                        hint=suggest(name, list(spec.behaviours)))
            return None
        if member.stimulation.source != "group":
            scope.error(pos, "E305", f"characteristic `{name}` must declare `stimulation: group`",
                        hint="otherwise the group's activity could exceed its activation")
            return None
        return name


def _relative(parent_shown: str, path: str) -> str:
    return os.path.normpath(os.path.join(os.path.dirname(parent_shown), path))


def _outputs_hint(local: str, declared: Declared, missing: list[str]) -> str:
    """What the channel `local` provides instead, and the typing mistake it most likely has."""
    own = sorted(declared.outputs)
    if not own:
        return f"`{local}` has no outputs"
    typos = [f"`{close[0]}` for `{m}`" for m in missing
             if (close := difflib.get_close_matches(m, own, n=1))]
    return f"`{local}` has {', '.join(f'`{o}`' for o in own)}" + (
        f" (a typing mistake: {', '.join(typos)}?)" if typos else "")
