"""What `ib2c explain NET BEHAVIOUR` says: the activity relations of one behaviour.

Direct and transitive stimulation and inhibition predecessors and successors, the activity it
receives and hands on as data, the activity sources it depends on and the sinks its activity
reaches (book §8.3.3), as text or as a JSON-ready dict.

>>> from ib2c.designer.check import check_network
>>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
>>> report = explain(ir, "cruise")
>>> report["inhibited_by"], report["sources"][0]
(['stop'], {'behaviour': 'stop', 'why': 'constantly stimulated'})
"""

from __future__ import annotations

import networkx as nx

from ib2c.designer.activity_flow import activity_graph, flow, relations
from ib2c.designer.ir import NetworkIR


def explain(ir: NetworkIR, name: str) -> dict:
    """The relations of behaviour `name` (KeyError when there is no such behaviour)."""
    graph = activity_graph(ir)
    found = relations(graph, name)
    stimulation = flow(graph, ("stimulation",))
    inhibition = flow(graph, ("inhibition",))
    order = {n: k for k, n in enumerate(graph.nodes)}

    def ordered(items) -> list[str]:
        return sorted(set(items), key=order.__getitem__)

    node = graph.nodes[name]
    return {
        "behaviour": name,
        "kind": node["kind"],
        "group": node["group"],
        "file": node["pos"].file,
        "line": node["pos"].line,
        "stimulated_by": list(found.stimulated_by),
        "inhibited_by": list(found.inhibited_by),
        "stimulates": list(found.stimulates),
        "inhibits": list(found.inhibits),
        "receives_activity_from": list(found.receives_from),
        "hands_activity_to": list(found.transfers_to),
        "stimulation_predecessors": ordered(nx.ancestors(stimulation, name)),
        "stimulation_successors": ordered(nx.descendants(stimulation, name)),
        "inhibition_predecessors": ordered(nx.ancestors(inhibition, name)),
        "inhibition_successors": ordered(nx.descendants(inhibition, name)),
        "upstream": list(found.upstream),
        "downstream": list(found.downstream),
        "sources": [{"behaviour": b, "why": why} for b, why in found.sources],
        "sinks": [{"behaviour": b, "why": why} for b, why in found.sinks],
    }


def as_text(report: dict) -> str:
    """The report for people, one relation per line."""
    def line(label: str, items: list[str]) -> str:
        return f"  {label:<28} {', '.join(items) if items else '—'}"

    where = f" in group {report['group']}" if report["group"] else ""
    lines = [f"{report['behaviour']} ({report['kind']}{where}) at "
             f"{report['file']}:{report['line']}",
             "direct:",
             line("stimulated by", report["stimulated_by"]),
             line("inhibited by", report["inhibited_by"]),
             line("stimulates", report["stimulates"]),
             line("inhibits", report["inhibits"]),
             line("receives activity from", report["receives_activity_from"]),
             line("hands activity to", report["hands_activity_to"]),
             "transitive:",
             line("stimulation predecessors", report["stimulation_predecessors"]),
             line("stimulation successors", report["stimulation_successors"]),
             line("inhibition predecessors", report["inhibition_predecessors"]),
             line("inhibition successors", report["inhibition_successors"]),
             line("activity from (upstream)", report["upstream"]),
             line("activity to (downstream)", report["downstream"]),
             "sources of activity:"]
    lines += [f"  {s['behaviour']}: {s['why']}" for s in report["sources"]] or ["  —"]
    lines.append("sinks of activity:")
    lines += [f"  {s['behaviour']}: {s['why']}" for s in report["sinks"]] or ["  —"]
    return "\n".join(lines)
