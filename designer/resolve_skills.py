"""Resolution of library skills: behaviour skills and sensing/actuation modules bound to ports.

A mixin of the resolver (`ib2c.designer.resolve`): the signature is looked up in the registry,
every input port must be connected (with a matching unit where both are known), params take
the signature's defaults unless set, and values outside a param's range are errors.
"""

from __future__ import annotations

from ib2c.designer.diagnostics import SourcePosition
from ib2c.designer.ir import ModuleIR, ParamIR, Ref, SkillBehaviour
from ib2c.designer.language import ModuleSpec, ParamSpec, RefSpec
from ib2c.designer.loader import locate
from ib2c.designer.scope import Scope, suggest
from ib2c.designer.units import same_unit
from ib2c.library import registry
from ib2c.library.signature import SkillKind


class SkillBinding:
    """Builds `SkillBehaviour` and `ModuleIR` nodes; expects `nodes` and `params` lists."""

    nodes: list
    params: list[ParamIR]

    def bind_ports(self, use, scope, where: tuple, signature, given: dict[str, RefSpec]
                   ) -> tuple[tuple[str, Ref], ...] | None:
        """Resolve the references connected to a skill's input ports, in port order."""
        root = use.document.root
        owner_pos = locate(root, where, key=True)
        bound: list[tuple[str, Ref]] = []
        ok = True
        ports = {p.name: p for p in signature.inputs}
        for port_name in given:
            if port_name not in ports:
                scope.error(locate(root, (*where, "inputs", port_name), key=True), "E203",
                            f"skill `{signature.name}` has no input `{port_name}`",
                            hint=suggest(port_name, list(ports)))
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
        """The skill's params with their values: set in YAML, else the defaults."""
        root = use.document.root
        params = []
        for name in given:
            if signature.param(name) is None:
                scope.error(locate(root, (*where, "params", name), key=True), "E205",
                            f"skill `{signature.name}` has no param `{name}`",
                            hint=suggest(name, [p.name for p in signature.params]))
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
        params = self.skill_params(use, scope, where, signature, behaviour.params,
                                   common["name"])
        if inputs is None:
            return None
        return SkillBehaviour(**common, skill=signature.name, inputs=inputs, params=params,
                              outputs=signature.output_names, derived=signature.derived)

    def module(self, use, scope, section: str, name: str, module: ModuleSpec) -> None:
        """A sensing or actuation module; appended to the node list."""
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

    def check_unit(self, scope: Scope, ref: Ref, unit: str | None, pos: SourcePosition,
                   what: str) -> None:
        """Report an E208 when both units are known and differ."""
        source = scope.unit_of(ref)
        if unit is None or source is None or same_unit(unit, source):
            return
        scope.error(pos, "E208", f"unit mismatch: `{ref.text}` is in [{source}] but {what} "
                    f"expects [{unit}]")
