"""The activity graph of a network (book §8.3.3, §8.3.6, fig. 8.15) and what it tells.

Nodes are the behaviours (fusion behaviours and groups included) and the activity inputs;
edges are typed:

- `stimulation`: a behaviour's activity (or derived activity, or an activity input) is the
  stimulation of another;
- `inhibition`: it inhibits another;
- `transfer`: activity handed on as data — a fusion channel, a group's characteristic member,
  or an activity read as an input;
- `data`: a control value or a target rating read by another behaviour (no activity).

Activity sources (book §8.3.3): behaviours stimulated from outside (an activity input),
constantly stimulated ones, and behaviours whose activity stimulates several others. Sinks:
fusion behaviours, inhibited behaviours, and behaviours whose activity nobody receives.

>>> from ib2c.designer.check import check_network
>>> graph = activity_graph(check_network("tests/fixtures/turn_and_stop.yaml").ir)
>>> sorted((u, v) for u, v, k in graph.edges(data="kind") if k == "inhibition")
[('stop', 'cruise'), ('stop', 'turn_to_target'), ('turn_to_target', 'hold_heading')]
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import networkx as nx

from ib2c.designer.ir import (
    ExpressionBehaviour,
    FusionBehaviour,
    GroupNode,
    ModuleIR,
    NetworkIR,
    Ref,
    SignalKind,
    SkillBehaviour,
)

FLOW_KINDS = ("stimulation", "inhibition", "transfer")
_ACTIVITY = (SignalKind.ACTIVITY, SignalKind.DERIVED, SignalKind.ACTIVITY_INPUT)


def _kind_of(node) -> str:
    if isinstance(node, FusionBehaviour):
        return "fusion"
    if isinstance(node, GroupNode):
        return "group"
    if isinstance(node, SkillBehaviour):
        return "skill"
    return "behaviour"


def _source(ref: Ref) -> str | None:
    if ref.kind is SignalKind.ACTIVITY_INPUT:
        return f"input:{ref.port}"
    return ref.node


def activity_graph(ir: NetworkIR) -> nx.MultiDiGraph:
    """The typed activity graph of the network (see the module docstring)."""
    graph = nx.MultiDiGraph()
    for b in ir.behaviours:
        graph.add_node(b.name, kind=_kind_of(b), group=b.group, pos=b.pos,
                       constant=b.stimulation.constant
                       if b.stimulation.kind is SignalKind.CONSTANT else None)
    for i in ir.inputs:
        if i.kind == "activity":
            graph.add_node(f"input:{i.name}", kind="input", group=None, pos=i.pos, constant=None)

    def edge(ref: Ref, target: str, kind: str) -> None:
        source = _source(ref)
        if source is None or source not in graph:
            return
        graph.add_edge(source, target, kind=kind, delay=ref.delay, pos=ref.pos, text=ref.text)

    for b in ir.behaviours:
        if b.stimulation.kind in _ACTIVITY:
            edge(b.stimulation, b.name, "stimulation")
        for ref in b.inhibition:
            if ref.kind in _ACTIVITY:
                edge(ref, b.name, "inhibition")
        if isinstance(b, FusionBehaviour):
            for channel in b.channels:
                edge(channel.activity, b.name, "transfer")
        elif isinstance(b, GroupNode):
            graph.add_edge(b.characteristic, b.name, kind="transfer", delay=0, pos=b.pos,
                           text=b.characteristic)
            for _, ref in b.outputs:
                if ref.node is not None and ref.node != b.characteristic:
                    edge(ref, b.name, "data")
        for ref in input_refs(b):
            if ref.kind in _ACTIVITY:
                edge(ref, b.name, "transfer")
            elif ref.kind in (SignalKind.CONTROL, SignalKind.TARGET_RATING):
                edge(ref, b.name, "data")
    return graph


def input_refs(node) -> Iterable[Ref]:
    """The values a behaviour or module reads through its inputs."""
    if isinstance(node, ExpressionBehaviour):
        return [local.ref for local in node.inputs]
    if isinstance(node, SkillBehaviour | ModuleIR):
        return [ref for _, ref in node.inputs]
    return []


def flow(graph: nx.MultiDiGraph, kinds: Iterable[str] = FLOW_KINDS) -> nx.DiGraph:
    """The simple directed graph of the chosen edge kinds."""
    chosen = set(kinds)
    simple = nx.DiGraph()
    simple.add_nodes_from(graph.nodes(data=True))
    simple.add_edges_from((u, v) for u, v, k in graph.edges(data="kind") if k in chosen)
    return simple


def cycles(graph: nx.MultiDiGraph) -> list[list[str]]:
    """One cycle of activity flow per strongly connected part (oscillation risks).

    Each cycle lists its behaviours in order, starting from the first in declaration order.
    """
    simple = flow(graph)
    order = {name: k for k, name in enumerate(graph.nodes)}
    found = []
    for part in nx.strongly_connected_components(simple):
        if len(part) == 1:
            (only,) = part
            if not simple.has_edge(only, only):
                continue
        start = min(part, key=order.__getitem__)
        if len(part) == 1:
            found.append([start])
            continue
        sub = simple.subgraph(part)
        back = min(sub.predecessors(start), key=order.__getitem__)
        path = nx.shortest_path(sub, start, back)
        found.append(path)
    return sorted(found, key=lambda c: order[c[0]])


@dataclass(frozen=True)
class Relations:
    """Where a behaviour's activity comes from and where it goes.

    Attributes:
        stimulated_by: direct stimulation predecessors.
        inhibited_by: direct inhibition predecessors.
        stimulates: direct stimulation successors.
        inhibits: direct inhibition successors.
        transfers_to: behaviours that receive its activity as data (fusions, groups, inputs).
        receives_from: behaviours whose activity it receives as data.
        upstream: every behaviour whose activity reaches it (transitively).
        downstream: every behaviour its activity reaches (transitively).
        sources: the activity sources it depends on (book §8.3.3), with why.
        sinks: where its activity is reduced or lost, with why.
    """

    stimulated_by: tuple[str, ...]
    inhibited_by: tuple[str, ...]
    stimulates: tuple[str, ...]
    inhibits: tuple[str, ...]
    transfers_to: tuple[str, ...]
    receives_from: tuple[str, ...]
    upstream: tuple[str, ...]
    downstream: tuple[str, ...]
    sources: tuple[tuple[str, str], ...]
    sinks: tuple[tuple[str, str], ...]


def source_reason(graph: nx.MultiDiGraph, name: str) -> str | None:
    """Why `name` injects activity into the network, or None when it does not."""
    data = graph.nodes[name]
    if data["kind"] == "input":
        return "stimulated from outside the network (activity input)"
    if data.get("constant") is not None and data["constant"] > 0:
        return "constantly stimulated"
    stimulated = {v for _, v, k in graph.out_edges(name, data="kind") if k == "stimulation"}
    if len(stimulated) > 1:
        return f"its activity stimulates {len(stimulated)} behaviours"
    return None


def sink_reasons(graph: nx.MultiDiGraph, name: str) -> list[str]:
    """Where activity is reduced or lost at `name` (book §8.3.3)."""
    data = graph.nodes[name]
    reasons = []
    if data["kind"] == "fusion":
        reasons.append("fusion behaviour: combines several activities into one")
    if any(k == "inhibition" for _, _, k in graph.in_edges(name, data="kind")):
        reasons.append("inhibited: loses activity where it is inhibited")
    if not any(k in FLOW_KINDS for _, _, k in graph.out_edges(name, data="kind")):
        reasons.append("its activity is not received by any behaviour")
    return reasons


def relations(graph: nx.MultiDiGraph, name: str) -> Relations:
    """The activity relations of one behaviour (KeyError when it is not in the graph)."""
    if name not in graph:
        raise KeyError(name)
    order = {n: k for k, n in enumerate(graph.nodes)}

    def names(items: Iterable[str]) -> tuple[str, ...]:
        return tuple(sorted(set(items), key=order.__getitem__))

    def incoming(kind: str) -> tuple[str, ...]:
        return names(u for u, _, k in graph.in_edges(name, data="kind") if k == kind)

    def outgoing(kind: str) -> tuple[str, ...]:
        return names(v for _, v, k in graph.out_edges(name, data="kind") if k == kind)

    simple = flow(graph)
    upstream = names(nx.ancestors(simple, name))
    downstream = names(nx.descendants(simple, name))
    sources = []
    for candidate in (*upstream, name):
        reason = source_reason(graph, candidate)
        if reason is not None:
            sources.append((candidate, reason))
    sinks = [(name, r) for r in sink_reasons(graph, name)]
    for candidate in downstream:
        sinks += [(candidate, r) for r in sink_reasons(graph, candidate)]
    return Relations(incoming("stimulation"), incoming("inhibition"), outgoing("stimulation"),
                     outgoing("inhibition"), outgoing("transfer"), incoming("transfer"),
                     upstream, downstream, tuple(sources), tuple(sinks))
