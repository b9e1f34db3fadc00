"""Units through fusion behaviours: a fused value has the unit its channels agree on.

A fusion averages or picks its channels' values, so channels that disagree in unit (an angle
fused with a distance) are an error, like a sum of the two. Where the channels that declare a
unit agree, the fused value carries it on, so a network output or a skill port that reads it
is checked too; a channel whose unit is unknown (a literal, a param without a unit) agrees
with any.
"""

from __future__ import annotations

from ib2c.designer.language import NetworkSpec
from ib2c.designer.loader import locate
from ib2c.designer.scope import Scope
from ib2c.designer.units import same_unit
from ib2c.designer.yaml_source import YamlDocument


def fused_units(spec: NetworkSpec, document: YamlDocument, scope: Scope) -> None:
    """Hand each fused value's unit on to its fusion; an E208 where channels disagree."""
    for name, behaviour in spec.behaviours.items():
        if behaviour.form != "fusion" or name not in scope.declared:
            continue
        fusion = scope.declared[name]
        for fused in behaviour.fuse or ():
            first: tuple[str, str] | None = None  # (channel, unit) of the first known unit
            for k, channel in enumerate(behaviour.channels or ()):
                local = (channel.source or "").split(".")[0]
                declared = scope.declared.get(local)
                unit = declared.outputs.get(fused) if declared is not None else None
                if unit is None:
                    continue
                if first is None:
                    first = (local, unit)
                    fusion.outputs[fused] = unit
                    fusion.origins[fused] = declared.origins.get(fused) or (locate(
                        document.root, ("behaviours", name, "channels", k)), f"{local}.{fused}")
                    continue
                if same_unit(unit, first[1]):
                    continue
                related = tuple(
                    (origin[0].file, origin[0].line, origin[0].column,
                     f"`{origin[1]}` is computed in [{channel_unit}] here")
                    for channel_name, channel_unit in (first, (local, unit))
                    if (origin := scope.declared[channel_name].origins.get(fused)) is not None)
                scope.error(locate(document.root, ("behaviours", name, "channels", k)), "E208",
                            f"unit mismatch: `{name}` fuses `{fused}` in [{first[1]}] from "
                            f"`{first[0]}` and in [{unit}] from `{local}`", related=related,
                            hint=f"convert `{local}.{fused}` into [{first[1]}]: every channel "
                            "of a fusion provides the same quantity")
                fusion.outputs[fused] = None
                break
