"""The layers of a drawn network: per degree of freedom, its behaviours level by level.

Book §8.3.5 builds a network degree of freedom (DOF) by DOF: one fusion behaviour per DOF, and
each layer's behaviours inhibit those of the layer above that would drive the other way. Fig.
8.15 draws it so: the behaviours of one DOF and level side by side, inhibitions pointing up to
the level they suppress, the fusion below them all. Here a DOF is a fusion behaviour (named by
the outputs it fuses), its behaviours are its channels, and a channel's level is how long the
chain of channels of the same fusion inhibiting it is: a channel nobody inhibits sits on the
lowest level, next to its fusion, and one inhibited sits above its highest inhibitor. A channel
of several fusions is placed with the first of them.

>>> from ib2c.designer.check import check_network
>>> for layer in layers(check_network("tests/fixtures/turn_and_stop.yaml").ir):
...     print(layer.fusion, layer.degree, layer.level, layer.members)
fuse_v v 0 ('cruise',)
fuse_v v 1 ('stop',)
fuse_rot rot 0 ('hold_heading',)
fuse_rot rot 1 ('turn_to_target',)
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx

from ib2c.designer.ir import FusionBehaviour, NetworkIR, SignalKind

_ACTIVITY = (SignalKind.ACTIVITY, SignalKind.DERIVED)


@dataclass(frozen=True)
class Layer:
    """One rank of the drawing: behaviours of one DOF on one level.

    Attributes:
        fusion: the fusion behaviour of the DOF.
        degree: the DOF's name, the outputs the fusion fuses (`v`, `v, omega`).
        level: 0 for the topmost level (inhibited by the most), counting down to the fusion.
        members: the channels on this level, in the fusion's channel order.
    """

    fusion: str
    degree: str
    level: int
    members: tuple[str, ...]


def layers(ir: NetworkIR) -> list[Layer]:
    """Every DOF's levels, fusions in declaration order, each from the top down."""
    placed: set[str] = set()
    nodes = {b.name: b for b in ir.behaviours}
    result: list[Layer] = []
    for fusion in ir.behaviours:
        if not isinstance(fusion, FusionBehaviour):
            continue
        channels = [c.behaviour for c in fusion.channels
                    if c.behaviour not in placed and c.behaviour in nodes]
        placed.update(channels)
        inhibition = nx.DiGraph()
        inhibition.add_nodes_from(channels)
        for name in channels:
            for ref in nodes[name].inhibition:
                if ref.kind in _ACTIVITY and ref.node in inhibition and ref.node != name:
                    inhibition.add_edge(ref.node, name)
        # Mutual inhibition would leave no order: such channels share one level.
        parts = nx.condensation(inhibition)
        height: dict[int, int] = {}
        for part in nx.topological_sort(parts):
            height[part] = max((height[p] + 1 for p in parts.predecessors(part)), default=0)
        top = max(height.values(), default=0)
        levels: dict[int, list[str]] = {}
        for name in channels:
            level = top - height[parts.graph["mapping"][name]]
            levels.setdefault(level, []).append(name)
        degree = ", ".join(fusion.fuse)
        result += [Layer(fusion.name, degree, level, tuple(levels[level]))
                   for level in sorted(levels)]
    return result
