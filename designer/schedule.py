"""The evaluation schedule: data and meta dependencies, algebraic loops, topological generations.

A node depends on every node whose value it reads through a reference without `delay: 1`.
A cycle of such dependencies is an algebraic loop (`E301`), never broken silently; otherwise
the schedule is the topological generations, each in declaration order. The graph is a plain
mapping: every build needs it, and networkx (whose import takes longer than the whole build of
a network) is imported only to describe the loops of a network that has some.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING

from ib2c.designer.diagnostics import Diagnostic
from ib2c.designer.ir import (
    BehaviourBase,
    ExpressionBehaviour,
    FusionBehaviour,
    GroupNode,
    ModuleIR,
    Node,
    Ref,
    SkillBehaviour,
)

if TYPE_CHECKING:
    import networkx as nx

# (source, consumer) → the references the consumer reads of the source (none for a group's
# characteristic), the edges in the order they were found.
Graph = dict[tuple[str, str], list[Ref]]


def node_refs(node: Node) -> Iterator[Ref]:
    """Every reference a node reads, delayed or not."""
    if isinstance(node, BehaviourBase):
        yield node.stimulation
        yield from node.inhibition
    if isinstance(node, ExpressionBehaviour):
        yield from (local.ref for local in node.inputs)
    elif isinstance(node, SkillBehaviour | ModuleIR):
        yield from (ref for _, ref in node.inputs)
    elif isinstance(node, FusionBehaviour):
        for channel in node.channels:
            yield channel.activity
            yield channel.rating
            yield from channel.values
    elif isinstance(node, GroupNode):
        yield from (ref for _, ref in node.outputs)


def node_reads(nodes: Sequence[Node]) -> dict[str, frozenset[str]]:
    """The nodes each node reads, delayed references and a group's characteristic included."""
    reads: dict[str, frozenset[str]] = {}
    for node in nodes:
        sources = {ref.node for ref in node_refs(node) if ref.node}
        if isinstance(node, GroupNode):
            sources.add(node.characteristic)
        reads[node.name] = frozenset(sources)
    return reads


def read_closure(reads: dict[str, frozenset[str]], names: Iterable[str]) -> set[str]:
    """`names` and every node they read, transitively (`reads` from `node_reads`).

    Delayed references and a group's characteristic member count as reads, so the closure
    decides the values of `names` in every cycle, not only in the first.

    Examples:
        >>> from ib2c.designer.resolve import build
        >>> reads = node_reads(build("tests/fixtures/turn_and_stop.yaml").ir.nodes)
        >>> sorted(read_closure(reads, ["stop"])), len(read_closure(reads, []))
        (['stop'], 0)
    """
    found: set[str] = set()
    pending = list(names)
    while pending:
        name = pending.pop()
        if name not in found:
            found.add(name)
            pending.extend(reads.get(name, ()))
    return found


def dependency_graph(nodes: Sequence[Node]) -> Graph:
    """Edges source → consumer for every non-delayed reference, with the references read."""
    names = {n.name for n in nodes}
    graph: Graph = {}
    for node in nodes:
        sources = [(ref.node, ref) for ref in node_refs(node) if ref.node and not ref.delay]
        if isinstance(node, GroupNode):
            sources.append((node.characteristic, None))
        for source, ref in sources:
            if source not in names:
                continue
            refs = graph.setdefault((source, node.name), [])
            if ref is not None:
                refs.append(ref)
    return graph


def _layers(nodes: Sequence[Node], graph: Graph) -> list[list[str]]:
    """Kahn's generations: the nodes nothing feeds, then those only they feed, and so on.

    Nodes on a cycle (or fed by one) are in none of them.
    """
    feeding = {n.name: 0 for n in nodes}
    consumers: dict[str, list[str]] = {n.name: [] for n in nodes}
    for source, consumer in graph:
        feeding[consumer] += 1
        consumers[source].append(consumer)
    layer = [name for name, count in feeding.items() if count == 0]
    layers = []
    while layer:
        layers.append(layer)
        following = []
        for name in layer:
            for consumer in consumers[name]:
                feeding[consumer] -= 1
                if feeding[consumer] == 0:
                    following.append(consumer)
        layer = following
    return layers


def algebraic_loops(nodes: Sequence[Node], graph: Graph) -> list[Diagnostic]:
    """One `E301` per strongly connected set of nodes that feed each other in the same cycle."""
    if sum(map(len, _layers(nodes, graph))) == len(nodes):
        return []  # every node scheduled: no cycle, and no need of networkx
    import networkx as nx

    loops = nx.DiGraph()  # nodes and edges in the order found, as its searches visit them
    loops.add_nodes_from(n.name for n in nodes)
    loops.add_edges_from((source, consumer, {"refs": refs})
                         for (source, consumer), refs in graph.items())
    return _loop_diagnostics(nodes, loops)


def _loop_diagnostics(nodes: Sequence[Node], graph: nx.DiGraph) -> list[Diagnostic]:
    """The `E301`s of `algebraic_loops`, on the graph as networkx's (edge attribute `refs`)."""
    import networkx as nx

    order = {n.name: i for i, n in enumerate(nodes)}
    diagnostics = []
    components = [c for c in nx.strongly_connected_components(graph)
                  if len(c) > 1 or graph.has_edge(next(iter(c)), next(iter(c)))]
    for component in sorted(components, key=lambda c: min(order[n] for n in c)):
        start = min(component, key=order.__getitem__)
        cycle = _cycle_through(graph.subgraph(component), start)
        edges = list(zip(cycle, cycle[1:], strict=False))
        refs = [next((r for r in graph.edges[u, v]["refs"]), None) for u, v in edges]
        first = next((r for r in refs if r is not None), None)
        path = " → ".join(cycle)
        reads = ", ".join(f"{v} reads {r.text}" for (u, v), r in zip(edges, refs, strict=True)
                          if r is not None)
        if first is None:
            continue
        # Report at the reference the earliest-declared consumer reads.
        consumer_refs = sorted(((order[v], r) for (u, v), r in zip(edges, refs, strict=True)
                                if r is not None), key=lambda t: t[0])
        at = consumer_refs[0][1]
        related = tuple((r.pos.file, r.pos.line, r.pos.column, f"{v} reads {r.text}")
                        for (u, v), r in zip(edges, refs, strict=True) if r is not None)
        diagnostics.append(at.pos.diagnostic(
            "E301", f"algebraic loop: {path} ({reads})",
            hint=f"break it with a delayed edge, e.g. `{{from: {at.text}, delay: 1}}`",
            related=related))
    return diagnostics


def _cycle_through(graph: nx.DiGraph, start: str) -> list[str]:
    """A simple cycle through `start` as a node list that ends where it begins."""
    import networkx as nx

    if graph.has_edge(start, start):
        return [start, start]
    # Shortest path from each successor back to start closes the shortest cycle through start.
    best: list[str] | None = None
    for successor in sorted(graph.successors(start)):
        try:
            path = nx.shortest_path(graph, successor, start)
        except nx.NetworkXNoPath:
            continue
        if best is None or len(path) < len(best) - 1:
            best = [start, *path]
    return best if best is not None else [start, start]


def generations(nodes: Sequence[Node], graph: Graph) -> tuple[tuple[str, ...], ...]:
    """Topological generations, each sorted by declaration order (the graph has no cycle)."""
    order = {n.name: i for i, n in enumerate(nodes)}
    return tuple(tuple(sorted(g, key=order.__getitem__)) for g in _layers(nodes, graph))
