"""Resolution of library skills: behaviour skills and sensing/actuation modules bound to ports.

A mixin of the resolver (`ib2c.designer.resolve`): the signature is looked up in the registry,
every input port must be connected (with a matching unit where both are known) unless it has a
default, params take the signature's defaults unless set, and values outside a param's range
are errors. Vector ports and params fix the skill's sizes (`ib2c.library.signature.Size`):
what is connected must have the length the port's shape asks for; a derived size (a product of
others) is computed, never set.
"""

from __future__ import annotations

from ib2c.designer.diagnostics import SourcePosition
from ib2c.designer.ir import ModuleIR, ParamIR, Ref, SignalKind, SkillBehaviour
from ib2c.designer.language import ModuleSpec, ParamSpec, RefSpec
from ib2c.designer.loader import locate
from ib2c.designer.scope import Scope, listed, suggest
from ib2c.designer.units import same_unit
from ib2c.library import registry
from ib2c.library.signature import ShapeError, SkillKind, infer_sizes, port_length


class SkillBinding:
    """Builds `SkillBehaviour` and `ModuleIR` nodes; expects `nodes` and `params` lists."""

    nodes: list
    params: list[ParamIR]

    def bind_ports(self, use, scope, where: tuple, signature, given: dict[str, RefSpec]
                   ) -> tuple[tuple[str, Ref], ...] | None:
        """Resolve the references connected to a skill's input ports, in port order.

        A port left unconnected that has a default reads that constant.
        """
        root = use.document.root
        owner_pos = locate(root, where, key=True)
        bound: list[tuple[str, Ref]] = []
        ok = True
        ports = {p.name: p for p in signature.inputs}
        for port_name in given:
            if port_name not in ports:
                scope.error(locate(root, (*where, "inputs", port_name), key=True), "E203",
                            f"skill `{signature.name}` has no input `{port_name}`",
                            hint=suggest(port_name, list(ports))
                            or f"its inputs: {listed(ports)}")
                ok = False
        for port in signature.inputs:
            if port.name not in given:
                if port.default is not None and not port.shape:
                    bound.append((port.name, Ref(None, "", SignalKind.CONSTANT, owner_pos,
                                                 repr(port.default), constant=port.default)))
                    continue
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
                     qualified: str, sizes: dict[str, int]) -> tuple[ParamIR, ...]:
        """The skill's params with their values: set in YAML, else the defaults.

        A vector param becomes one ParamIR per element, keyed `QUALIFIED.NAME[k]`.
        """
        root = use.document.root
        params = []
        for name in given:
            if signature.param(name) is None and signature.size(name) is None:
                scope.error(locate(root, (*where, "params", name), key=True), "E205",
                            f"skill `{signature.name}` has no param `{name}`",
                            hint=suggest(name, [p.name for p in signature.params]
                                         + [z.name for z in signature.sizes]))
        for param in signature.params:
            spec = given.get(param.name)
            key = f"{qualified}.{param.name}"
            if spec is None:
                pos = locate(root, where, key=True)
                value: float | list[float] | None = param.default
                range_ = None
            else:
                pos = locate(root, (*where, "params", param.name))
                value = self.param_value(spec, pos)  # type: ignore[attr-defined]
                range_ = spec.range
                if value is None:
                    continue
                if not param.admits(value):
                    scope.error(pos, "E106", f"param `{param.name}` = {value} lies outside "
                                f"the skill's range {list(param.range or ())}")
            if not param.shape:
                if isinstance(value, list):
                    scope.error(pos, "E213", f"param `{param.name}` of skill "
                                f"`{signature.name}` is a number, not a list")
                    continue
                ir = ParamIR(key, param.name, value, range_, pos, param.unit)
                params.append(ir)
                self.params.append(ir)
                continue
            try:
                length = port_length(param.shape, sizes)
            except KeyError:
                continue  # the size is unknown: reported with the sizes
            values = value if isinstance(value, list) else [value] * length
            for k, element in enumerate(values):
                ir = ParamIR(f"{key}[{k}]", param.name, element, range_, pos, param.unit,
                             element=k)
                params.append(ir)
                self.params.append(ir)
        return tuple(params)

    def skill_sizes(self, use, scope, where: tuple, signature, given: dict[str, ParamSpec],
                    inputs: tuple[tuple[str, Ref], ...]) -> dict[str, int] | None:
        """The skill's sizes from what is connected; None (reported) when they do not fit."""
        root = use.document.root
        explicit: dict[str, int] = {}
        for size in signature.sizes:
            spec = given.get(size.name)
            if spec is None:
                continue
            pos = locate(root, (*where, "params", size.name))
            if size.product:
                scope.error(locate(root, (*where, "params", size.name), key=True), "E214",
                            f"size `{size.name}` of skill `{signature.name}` is "
                            f"{size.formula}: it is computed and cannot be set",
                            hint="set " + " and ".join(f"`{f}`" for f in size.product))
                return None
            value = self.param_value(spec, pos)  # type: ignore[attr-defined]
            if value is None:
                return None
            if isinstance(value, list) or value != int(value):
                scope.error(pos, "E214", f"size `{size.name}` = {value} is not a whole number")
                return None
            explicit[size.name] = int(value)
        ports = {p.name: p for p in signature.inputs}
        for port_name, ref in inputs:
            if ref.shape and not ports[port_name].shape:
                scope.error(locate(root, (*where, "inputs", port_name)), "E213",
                            f"input `{port_name}` of skill `{signature.name}` is a scalar, but "
                            f"`{ref.text}` is a vector of {ref.length}",
                            hint=f"pick one element, e.g. `{ref.text}[0]`")
                return None
            if ports[port_name].shape and not ref.shape:
                what = "a constant" if ref.kind is SignalKind.CONSTANT else "a scalar"
                scope.error(locate(root, (*where, "inputs", port_name)), "E213",
                            f"input `{port_name}` of skill `{signature.name}` is a vector, but "
                            f"`{ref.text}` is {what}", hint=_shape_hint(signature))
                return None
        param_lengths = {}
        for name, spec in given.items():
            if signature.param(name) is not None and isinstance(spec.value, list):
                param_lengths[name] = len(spec.value)
        try:
            return infer_sizes(signature, explicit, {n: r.length if r.shape else 1
                                                     for n, r in inputs}, param_lengths)
        except ShapeError as error:
            scope.error(locate(root, where, key=True), "E213",
                        f"skill `{signature.name}`: {error}",
                        hint=_shape_hint(signature))
            return None

    def signature_of(self, use, scope, where: tuple, skill: str, kind: SkillKind):
        """The registered signature of `skill`, checked to be of `kind`."""
        signature = registry.signature(skill)
        pos = locate(use.document.root, (*where, "skill"))
        if signature is None:
            scope.error(pos, "E204", f"unknown skill `{skill}`",
                        hint=suggest(skill, registry.names()) or
                        "`ib2c skills` lists the library's skills")
            return None
        if signature.kind is not kind:
            scope.error(pos, "E212", f"skill `{skill}` is a {signature.kind.value} skill, "
                        f"not a {kind.value} one")
            return None
        return signature

    def skill_behaviour(self, use, scope, name, behaviour, common) -> SkillBehaviour | None:
        """A behaviour from the library."""
        where = ("behaviours", name)
        signature = self.signature_of(use, scope, where, behaviour.skill, SkillKind.BEHAVIOUR)
        if signature is None:
            return None
        inputs = self.bind_ports(use, scope, where, signature, behaviour.inputs)
        if inputs is None:
            self.skill_params(use, scope, where, signature, behaviour.params, common["name"],
                              {})
            return None
        sizes = self.skill_sizes(use, scope, where, signature, behaviour.params, inputs)
        if sizes is None:
            return None
        params = self.skill_params(use, scope, where, signature, behaviour.params,
                                   common["name"], sizes)
        return SkillBehaviour(**common, skill=signature.name, inputs=inputs, params=params,
                              outputs=signature.output_names, derived=signature.derived,
                              sizes=tuple(sizes.items()))

    def module(self, use, scope, section: str, name: str, module: ModuleSpec) -> None:
        """A sensing or actuation module; appended to the node list."""
        where = (section, name)
        kind = SkillKind.SENSING if section == "sensing" else SkillKind.ACTUATION
        signature = self.signature_of(use, scope, where, module.skill, kind)
        if signature is None:
            return
        inputs = self.bind_ports(use, scope, where, signature, module.inputs)
        qualified = scope.qualified(name)
        if inputs is None:
            self.skill_params(use, scope, where, signature, module.params, qualified, {})
            return
        sizes = self.skill_sizes(use, scope, where, signature, module.params, inputs)
        if sizes is None:
            return
        params = self.skill_params(use, scope, where, signature, module.params, qualified,
                                   sizes)
        output_shapes = tuple((port_length(p.shape, sizes),) if p.shape else ()
                              for p in signature.outputs)
        declared = scope.declared.get(name)
        if declared is not None:
            declared.shapes.update(zip(signature.output_names, output_shapes, strict=True))
        self.nodes.append(ModuleIR(
            name=qualified, pos=locate(use.document.root, where, key=True),
            group=scope.prefix[:-1] or None, doc=module.doc, section=section,
            skill=signature.name, inputs=inputs, params=params,
            outputs=signature.output_names, every=module.every, output_shapes=output_shapes,
            sizes=tuple(sizes.items())))

    def check_unit(self, scope: Scope, ref: Ref, unit: str | None, pos: SourcePosition,
                   what: str) -> None:
        """Report an E208 when both units are known and differ."""
        source = scope.unit_of(ref)
        if unit is None or source is None or same_unit(unit, source):
            return
        declared = scope.declared_at(ref)
        related = () if declared is None else (
            (declared.file, declared.line, declared.column,
             scope.origin_note(ref, source)),)
        computed = ref.node is not None and declared is not None
        hint = (f"convert `{scope.origin_name(ref)}` into [{unit}] in its expression" if computed
                else f"declare `{ref.text}` in [{unit}] if that is what it carries, or "
                f"convert it into [{unit}] before {what}")
        scope.error(pos, "E208", f"unit mismatch: `{ref.text}` is in [{source}] but {what} "
                    f"expects [{unit}]", related=related, hint=hint)


def _shape_hint(signature) -> str | None:
    """What the skill's vector ports expect, for a shape error's hint."""
    vectors = [f"`{p.name}` [{p.shape[0]}]" for p in signature.inputs if p.shape]
    if not vectors:
        return None
    return "vector inputs: " + ", ".join(vectors) + " (`ib2c skills " + signature.name + "`)"
